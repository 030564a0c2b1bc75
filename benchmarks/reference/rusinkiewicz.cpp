// Single-threaded C++17 reference implementation of
//   S. Rusinkiewicz, "Estimating curvatures and their derivatives on triangle meshes", 3DPVT 2004,
// written for benchmarks/bench_lines.py as an independent yardstick for meshlines' compiled curvature kernel
// (meshlines/_kernels.py driven by meshlines/diffgeo.py DiffGeo with its default normals="corrected").
// It computes the same quantities with the same definitions, but was written from the mathematics, not
// transcribed from the Python (loop structure, arithmetic order and some closed forms differ; the results
// agree to rounding, see tests/lines/test_cpp_reference.py). Standard library only, no threads.
//
// Build:   g++ -O2 -std=c++17 rusinkiewicz.cpp -o rusinkiewicz
// Run:     rusinkiewicz V.bin F.bin [--repeats N] [--normals corrected|max] [--out results.bin]
//
// Input    V.bin: n x 3 float64, F.bin: m x 3 int32 (raw little-endian, row-major, no header; n and m follow
//          from the file sizes). Faces counter-clockwise seen from the side the normals point to.
// Output   stdout: one line of JSON, {"n_vertices", "n_faces", "normals", "repeats", "times" (seconds, one per
//          run), "median", "phases" (per phase, seconds per run: face_geometry, point_areas, normals,
//          curvature (frames, tensor, principal), derivatives)}. Each run is the whole computation from the
//          V and F arrays in memory (all buffers allocated in the run), timed with std::chrono::steady_clock;
//          reading and writing files are not timed.
//          --out: the results of the last run as raw float64, concatenated in this order:
//          normals (n x 3), point areas (n), k1 (n), k2 (n), d1 (n x 3), d2 (n x 3), frame u (n x 3),
//          frame v (n x 3), II = (A, B, C) in (u, v) (n x 3), C = (a, b, c, d) in (u, v) (n x 4).
//
// Definitions (notation: face f with corners p_0, p_1, p_2, edge e_k = p_{k+2} - p_{k+1} opposite corner k,
// indices mod 3; "zero" lengths/areas/weights are those <= 1e-300):
//  * face geometry: c = (p_1 - p_0) x (p_2 - p_0), area |c|/2, unit normal N_f = c/|c| (0 if |c| = 0), corner
//    angle at k = atan2(|c|, (p_{k+1} - p_k).(p_{k+2} - p_k)).
//  * point areas (Meyer, Desbrun, Schroeder, Barr 2003, mixed Voronoi): in a face with an obtuse angle the
//    obtuse corner gets area/2 and the others area/4; otherwise corner k gets
//    (|e_{k+1}|^2 cot(angle_{k+1}) + |e_{k+2}|^2 cot(angle_{k+2})) / 8. The vertex area A_i sums its corners;
//    the corner weight of (f, k) is its corner area / A_i (0 if A_i is zero).
//  * Max (1999) vertex normals: sum over the corners of the face area vector 2 area N_f divided by the squared
//    lengths of the two edges at the corner, normalised.
//  * "corrected" normals (meshlines' default): with the tensor II1 of a first curvature pass on the Max
//    normals, each corner (i; j, k) predicts n_i as N_f + g_x u_i + g_y v_i, where g solves
//    g.x_j = -II1(x_j)/2, g.x_k = -II1(x_k)/2 with x_j, x_k the coordinates of p_j - p_i, p_k - p_i in the
//    frame (u_i, v_i) (g = 0 if |det| <= 1e-12 (|x_j|^2 + |x_k|^2) + 1e-300); the unit predictions are
//    averaged with corner-angle weights and normalised; where that fails (not finite, or |sum| < 0.5 after
//    normalising) the Max normal is kept.
//  * vertex frames: u = unit(n x a) with a the coordinate axis least aligned with n (first of x, y, z on
//    ties), v = n x u.
//  * curvature tensor: per face, in the frame t = e_0/|e_0|, b = N_f x t, the second fundamental form
//    [[e, f], [f, g]] fits II (x_k, y_k) = (dn_k.t, dn_k.b) for the three edges (x_k, y_k) = (e_k.t, e_k.b),
//    dn_k = n_{k+2} - n_{k+1}, by least squares (3 x 3 tridiagonal normal equations, elimination without
//    pivoting; a pivot <= 1e-12 max|diagonal| means a degenerate face, whose tensor is zero). Per corner,
//    the vertex frame is brought into the face plane by the smallest rotation taking n_i to N_f (Rodrigues;
//    reflection through the plane normal to n_i when 1 + n_i.N_f <= 1e-12), the face tensor is expressed in
//    the rotated (u', v'), and the vertex tensor II = (A, B, C) is the corner-weighted sum.
//  * principal curvatures: k1,2 = (A + C)/2 +- hypot((A - C)/2, B) (k1 >= k2), d1 = cos(t) u + sin(t) v with
//    t = atan2(2B, A - C)/2 in [-pi/2, pi/2] (computed without trigonometric calls; d1 = u at umbilics),
//    d2 = n x d1.
//  * derivative tensor C(w, w, w) = a x^3 + 3 b x^2 y + 3 c x y^2 + d y^3: per face, each corner's II is
//    expressed in the face frame, and (a, b, c, d) fits the differences dII_k = II_{k+2} - II_{k+1} along the
//    edges: x a + y b = de, x b + y c = df (counted twice), x c + y d = dg (4 x 4 tridiagonal normal equations,
//    solved as above); the face tensor is expressed in each rotated vertex frame and corner-weighted summed.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kTiny = 1e-300;       // lengths, areas and weights at or below this count as zero
constexpr double kPivotTol = 1e-12;    // relative pivot threshold of the least-squares solves
constexpr double kRotationTol = 1e-12; // 1 + cos(angle between the normals) below which we reflect
constexpr double kHalfPi = 1.57079632679489661923;
constexpr int kNext[3] = {1, 2, 0};
constexpr int kPrev[3] = {2, 0, 1};

struct Vec3 {
    double x, y, z;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 unit_or_zero(const Vec3& a) {
    const double len = std::sqrt(dot(a, a));
    return len > kTiny ? Vec3{a.x / len, a.y / len, a.z / len} : Vec3{0.0, 0.0, 0.0};
}

// rows of packed (k x 3) arrays
inline Vec3 row3(const double* a, std::size_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
inline void set_row3(double* a, std::size_t i, const Vec3& v) {
    a[3 * i] = v.x;
    a[3 * i + 1] = v.y;
    a[3 * i + 2] = v.z;
}
inline void add_row3(double* a, std::size_t i, const Vec3& v) {
    a[3 * i] += v.x;
    a[3 * i + 1] += v.y;
    a[3 * i + 2] += v.z;
}

struct Mesh {
    std::size_t nv = 0, nf = 0;
    std::vector<double> V;   // nv x 3
    std::vector<int32_t> F;  // nf x 3
};

struct Result {
    // per face / per corner
    std::vector<double> face_normal;    // nf x 3
    std::vector<double> face_area;      // nf
    std::vector<double> corner_angle;   // nf x 3
    std::vector<double> corner_weight;  // nf x 3
    // per vertex
    std::vector<double> point_area;  // nv
    std::vector<double> normal;      // nv x 3
    std::vector<double> u, v;        // nv x 3, tangent frame
    std::vector<double> II;          // nv x 3, (A, B, C) in (u, v)
    std::vector<double> k1, k2;      // nv
    std::vector<double> d1, d2;      // nv x 3
    std::vector<double> C;           // nv x 4, (a, b, c, d) in (u, v)
};

// The three corners of face f: vertex ids and positions.
struct Corners {
    std::size_t id[3];
    Vec3 p[3];
};

inline Corners corners(const Mesh& M, std::size_t f) {
    Corners c;
    const double* V = M.V.data();
    for (int k = 0; k < 3; ++k) {
        c.id[k] = static_cast<std::size_t>(M.F[3 * f + k]);
        c.p[k] = row3(V, c.id[k]);
    }
    return c;
}

// Orthonormal face frame (t, b) and the edge coordinates x_k = e_k.t, y_k = e_k.b.
struct FaceFrame {
    Vec3 t, b;
    double x[3], y[3];
};

inline FaceFrame face_frame(const Vec3 (&p)[3], const Vec3& nf) {
    FaceFrame fr;
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    fr.t = unit_or_zero(e[0]);
    fr.b = cross(nf, fr.t);
    for (int k = 0; k < 3; ++k) {
        fr.x[k] = dot(e[k], fr.t);
        fr.y[k] = dot(e[k], fr.b);
    }
    return fr;
}

// Smallest rotation taking the unit vector a to the unit vector b, applied to x (Rodrigues' formula with
// axis w = a x b, cos = a.b); a reflection through the plane normal to a when a and b are (nearly) opposite.
inline Vec3 rotate_between(const Vec3& x, const Vec3& a, const Vec3& b) {
    const Vec3 w = cross(a, b);
    const double c = dot(a, b);
    const double den = 1.0 + c;
    if (den > kRotationTol) return c * x + cross(w, x) + (dot(w, x) / den) * w;
    return x - (2.0 * dot(x, a)) * a;
}

// Solves the symmetric tridiagonal system (diagonal d, off-diagonal o) by elimination without pivoting;
// returns false (and x = 0) when a pivot is not above kPivotTol times the largest diagonal entry.
template <int K>
inline bool solve_tridiagonal(const double (&d)[K], const double (&o)[K - 1], const double (&r)[K], double (&x)[K]) {
    double scale = 0.0;
    for (int j = 0; j < K; ++j) scale = std::max(scale, std::fabs(d[j]));
    const double tol = kPivotTol * (scale + kTiny);
    double piv[K], rhs[K];
    piv[0] = d[0];
    rhs[0] = r[0];
    bool ok = std::fabs(piv[0]) > tol;
    for (int j = 1; ok && j < K; ++j) {
        const double m = o[j - 1] / piv[j - 1];
        piv[j] = d[j] - m * o[j - 1];
        rhs[j] = r[j] - m * rhs[j - 1];
        ok = std::fabs(piv[j]) > tol;
    }
    if (!ok) {
        for (int j = 0; j < K; ++j) x[j] = 0.0;
        return false;
    }
    x[K - 1] = rhs[K - 1] / piv[K - 1];
    for (int j = K - 2; j >= 0; --j) x[j] = (rhs[j] - o[j] * x[j + 1]) / piv[j];
    return true;
}

// ---------------------------------------------------------------------------------------------------------
// passes

void face_geometry(const Mesh& M, Result& R) {
    const std::size_t m = M.nf;
    R.face_normal.assign(3 * m, 0.0);
    R.face_area.assign(m, 0.0);
    R.corner_angle.assign(3 * m, 0.0);
    double* Nf = R.face_normal.data();
    double* area = R.face_area.data();
    double* ang = R.corner_angle.data();
    for (std::size_t f = 0; f < m; ++f) {
        const Corners c = corners(M, f);
        const Vec3 n = cross(c.p[1] - c.p[0], c.p[2] - c.p[0]);
        const double len = std::sqrt(dot(n, n));
        area[f] = 0.5 * len;
        if (len > 0.0) set_row3(Nf, f, Vec3{n.x / len, n.y / len, n.z / len});
        for (int k = 0; k < 3; ++k) {
            const double cosine_part = dot(c.p[kNext[k]] - c.p[k], c.p[kPrev[k]] - c.p[k]);
            ang[3 * f + k] = std::atan2(len, cosine_part);
        }
    }
}

void point_areas(const Mesh& M, Result& R) {
    const std::size_t m = M.nf, n = M.nv;
    R.point_area.assign(n, 0.0);
    R.corner_weight.assign(3 * m, 0.0);
    const double* area = R.face_area.data();
    const double* ang = R.corner_angle.data();
    double* A = R.point_area.data();
    double* W = R.corner_weight.data();  // corner areas first, divided by the vertex areas at the end
    for (std::size_t f = 0; f < m; ++f) {
        const double* a = ang + 3 * f;
        double ca[3];
        if (a[0] > kHalfPi || a[1] > kHalfPi || a[2] > kHalfPi) {
            for (int k = 0; k < 3; ++k) ca[k] = a[k] > kHalfPi ? 0.5 * area[f] : 0.25 * area[f];
        } else {
            const Corners c = corners(M, f);
            const Vec3 e[3] = {c.p[2] - c.p[1], c.p[0] - c.p[2], c.p[1] - c.p[0]};
            const double two_area = 2.0 * area[f];
            double l2[3], cot[3];
            for (int k = 0; k < 3; ++k) {
                l2[k] = dot(e[k], e[k]);
                // the edges at corner k are -e_{k+1} and e_{k+2}; cot = cos/sin = (their dot) / (2 area)
                const double ct = -dot(e[kNext[k]], e[kPrev[k]]) / two_area;
                cot[k] = std::isfinite(ct) ? ct : 0.0;
            }
            for (int k = 0; k < 3; ++k) {
                const int j = kNext[k], i = kPrev[k];
                ca[k] = (l2[j] * cot[j] + l2[i] * cot[i]) / 8.0;
            }
        }
        for (int k = 0; k < 3; ++k) {
            W[3 * f + k] = ca[k];
            A[M.F[3 * f + k]] += ca[k];
        }
    }
    for (std::size_t q = 0; q < 3 * m; ++q) {
        const double Ai = A[M.F[q]];
        W[q] = Ai > kTiny ? W[q] / Ai : 0.0;
    }
}

void normalize_rows(std::vector<double>& X) {
    const std::size_t n = X.size() / 3;
    double* p = X.data();
    for (std::size_t i = 0; i < n; ++i) set_row3(p, i, unit_or_zero(row3(p, i)));
}

// Max (1999) weights: face area vector / (|e1|^2 |e2|^2) at each corner.
void max_normals(const Mesh& M, const Result& R, std::vector<double>& N) {
    N.assign(3 * M.nv, 0.0);
    const double* Nf = R.face_normal.data();
    double* out = N.data();
    for (std::size_t f = 0; f < M.nf; ++f) {
        const Corners c = corners(M, f);
        const Vec3 e[3] = {c.p[2] - c.p[1], c.p[0] - c.p[2], c.p[1] - c.p[0]};
        const double l2[3] = {dot(e[0], e[0]), dot(e[1], e[1]), dot(e[2], e[2])};
        const Vec3 area_vector = (2.0 * R.face_area[f]) * row3(Nf, f);
        for (int k = 0; k < 3; ++k) {
            const double den = l2[kNext[k]] * l2[kPrev[k]];  // the two edges at corner k
            if (den > kTiny) add_row3(out, c.id[k], (1.0 / den) * area_vector);
        }
    }
    normalize_rows(N);
}

void tangent_frames(const std::vector<double>& N, std::vector<double>& U, std::vector<double>& Vt) {
    const std::size_t n = N.size() / 3;
    U.assign(3 * n, 0.0);
    Vt.assign(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 nn = row3(N.data(), i);
        const double ax = std::fabs(nn.x), ay = std::fabs(nn.y), az = std::fabs(nn.z);
        Vec3 u;
        if (ax <= ay && ax <= az)
            u = {0.0, nn.z, -nn.y};  // n x e_x
        else if (ay <= az)
            u = {-nn.z, 0.0, nn.x};  // n x e_y
        else
            u = {nn.y, -nn.x, 0.0};  // n x e_z
        u = unit_or_zero(u);
        set_row3(U.data(), i, u);
        set_row3(Vt.data(), i, cross(nn, u));
    }
}

// Per-vertex II = (A, B, C) in the frames (U, n x U), from the normals N.
void curvature_tensor(const Mesh& M, const Result& R, const std::vector<double>& Nv, const std::vector<double>& Uv,
                      std::vector<double>& II) {
    II.assign(3 * M.nv, 0.0);
    const double* Nf = R.face_normal.data();
    const double* W = R.corner_weight.data();
    const double* N = Nv.data();
    const double* U = Uv.data();
    double* out = II.data();
    for (std::size_t f = 0; f < M.nf; ++f) {
        const Corners c = corners(M, f);
        const Vec3 nf = row3(Nf, f);
        const FaceFrame fr = face_frame(c.p, nf);
        const Vec3 n[3] = {row3(N, c.id[0]), row3(N, c.id[1]), row3(N, c.id[2])};
        double sxx = 0.0, sxy = 0.0, syy = 0.0, r[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; ++k) {
            const Vec3 dn = n[kPrev[k]] - n[kNext[k]];
            const double dt = dot(dn, fr.t), db = dot(dn, fr.b);
            const double x = fr.x[k], y = fr.y[k];
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
            r[0] += x * dt;
            r[1] += y * dt + x * db;
            r[2] += y * db;
        }
        const double diag[3] = {sxx, sxx + syy, syy};
        const double off[2] = {sxy, sxy};
        double efg[3];
        solve_tridiagonal<3>(diag, off, r, efg);
        const double e = efg[0], ff = efg[1], g = efg[2];
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = c.id[k];
            const Vec3 ur = rotate_between(row3(U, i), n[k], nf);
            // u' = a t + s b and v' = N_f x u' = -s t + a b
            const double a = dot(ur, fr.t), s = dot(ur, fr.b);
            const double w = W[3 * f + k];
            const double A = e * a * a + 2.0 * ff * a * s + g * s * s;
            const double B = (g - e) * a * s + ff * (a * a - s * s);
            const double C = e * s * s - 2.0 * ff * a * s + g * a * a;
            add_row3(out, i, Vec3{w * A, w * B, w * C});
        }
    }
}

void corrected_normals(const Mesh& M, const Result& R, const std::vector<double>& N1, const std::vector<double>& U1,
                       const std::vector<double>& V1, const std::vector<double>& II1, std::vector<double>& N) {
    N.assign(3 * M.nv, 0.0);
    const double* Nf = R.face_normal.data();
    const double* ang = R.corner_angle.data();
    double* acc = N.data();
    for (std::size_t f = 0; f < M.nf; ++f) {
        const Corners c = corners(M, f);
        const Vec3 nf = row3(Nf, f);
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = c.id[k];
            const Vec3 u = row3(U1.data(), i), v = row3(V1.data(), i);
            const Vec3 pj = c.p[kNext[k]] - c.p[k], pk = c.p[kPrev[k]] - c.p[k];
            const double a1 = dot(pj, u), b1 = dot(pj, v), a2 = dot(pk, u), b2 = dot(pk, v);
            const double A = II1[3 * i], B = II1[3 * i + 1], C = II1[3 * i + 2];
            const double r1 = -0.5 * (A * a1 * a1 + 2.0 * B * a1 * b1 + C * b1 * b1);
            const double r2 = -0.5 * (A * a2 * a2 + 2.0 * B * a2 * b2 + C * b2 * b2);
            const double det = a1 * b2 - a2 * b1;
            double gx = 0.0, gy = 0.0;
            if (std::fabs(det) > 1e-12 * (a1 * a1 + b1 * b1 + a2 * a2 + b2 * b2) + kTiny) {
                gx = (r1 * b2 - r2 * b1) / det;
                gy = (a1 * r2 - a2 * r1) / det;
            }
            const Vec3 est = nf + gx * u + gy * v;
            const double len = std::sqrt(dot(est, est));
            if (len > kTiny) add_row3(acc, i, (ang[3 * f + k] / len) * est);
        }
    }
    for (std::size_t i = 0; i < M.nv; ++i) {
        const Vec3 s = row3(acc, i);
        const double len = std::sqrt(dot(s, s));  // NaN if s is not finite
        Vec3 out = len > kTiny ? Vec3{s.x / len, s.y / len, s.z / len} : Vec3{0.0, 0.0, 0.0};
        const bool good = std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z) &&
                          std::sqrt(dot(out, out)) >= 0.5;
        set_row3(acc, i, good ? out : row3(N1.data(), i));
    }
}

void principal(Result& R) {
    const std::size_t n = R.point_area.size();
    R.k1.assign(n, 0.0);
    R.k2.assign(n, 0.0);
    R.d1.assign(3 * n, 0.0);
    R.d2.assign(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double A = R.II[3 * i], B = R.II[3 * i + 1], C = R.II[3 * i + 2];
        const double H = 0.5 * (A + C), h = 0.5 * (A - C);
        const double r = std::hypot(h, B);
        R.k1[i] = H + r;
        R.k2[i] = H - r;
        // (c, s) = (cos t, sin t) with cos 2t = h/r, sin 2t = B/r, t in [-pi/2, pi/2]
        double c = 1.0, s = 0.0;
        if (r > 0.0) {
            if (h >= 0.0) {
                c = std::sqrt(0.5 * (1.0 + h / r));
                s = B / (2.0 * r * c);
            } else {
                s = std::copysign(std::sqrt(0.5 * (1.0 - h / r)), B);
                c = B / (2.0 * r * s);
            }
        }
        const Vec3 d1 = c * row3(R.u.data(), i) + s * row3(R.v.data(), i);
        set_row3(R.d1.data(), i, d1);
        set_row3(R.d2.data(), i, cross(row3(R.normal.data(), i), d1));
    }
}

// C(p, q, r) of the symmetric 2-D 3-tensor (a, b, c, d) on vectors p, q, r given by their coordinates.
inline double trilinear(const double (&T)[4], double p0, double p1, double q0, double q1, double r0, double r1) {
    return T[0] * p0 * q0 * r0 + T[1] * (p0 * q0 * r1 + p0 * q1 * r0 + p1 * q0 * r0) +
           T[2] * (p0 * q1 * r1 + p1 * q0 * r1 + p1 * q1 * r0) + T[3] * p1 * q1 * r1;
}

void derivative_tensor(const Mesh& M, Result& R) {
    R.C.assign(4 * M.nv, 0.0);
    const double* Nf = R.face_normal.data();
    const double* W = R.corner_weight.data();
    const double* N = R.normal.data();
    const double* U = R.u.data();
    const double* II = R.II.data();
    double* out = R.C.data();
    for (std::size_t f = 0; f < M.nf; ++f) {
        const Corners c = corners(M, f);
        const Vec3 nf = row3(Nf, f);
        const FaceFrame fr = face_frame(c.p, nf);
        double ua[3], us[3], E[3], Fm[3], G[3];
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = c.id[k];
            const Vec3 ur = rotate_between(row3(U, i), row3(N, i), nf);
            const double a = dot(ur, fr.t), s = dot(ur, fr.b);
            ua[k] = a;
            us[k] = s;
            // II at corner k in the face frame: t = a u' - s v', b = s u' + a v'
            const double A = II[3 * i], B = II[3 * i + 1], C = II[3 * i + 2];
            E[k] = A * a * a - 2.0 * B * a * s + C * s * s;
            Fm[k] = (A - C) * a * s + B * (a * a - s * s);
            G[k] = A * s * s + 2.0 * B * a * s + C * a * a;
        }
        double sxx = 0.0, sxy = 0.0, syy = 0.0, r[4] = {0.0, 0.0, 0.0, 0.0};
        for (int k = 0; k < 3; ++k) {
            const int p = kPrev[k], q = kNext[k];
            const double de = E[p] - E[q], df = Fm[p] - Fm[q], dg = G[p] - G[q];
            const double x = fr.x[k], y = fr.y[k];
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
            r[0] += x * de;
            r[1] += y * de + 2.0 * x * df;
            r[2] += 2.0 * y * df + x * dg;
            r[3] += y * dg;
        }
        const double diag[4] = {sxx, 2.0 * sxx + syy, sxx + 2.0 * syy, syy};
        const double off[3] = {sxy, 2.0 * sxy, sxy};
        double T[4];
        solve_tridiagonal<4>(diag, off, r, T);
        for (int k = 0; k < 3; ++k) {
            // rotated vertex frame in face coordinates: u' = (a, s), v' = (-s, a)
            const double u0 = ua[k], u1 = us[k], v0 = -us[k], v1 = ua[k];
            const double w = W[3 * f + k];
            double* o = out + 4 * c.id[k];
            o[0] += w * trilinear(T, u0, u1, u0, u1, u0, u1);
            o[1] += w * trilinear(T, u0, u1, u0, u1, v0, v1);
            o[2] += w * trilinear(T, u0, u1, v0, v1, v0, v1);
            o[3] += w * trilinear(T, v0, v1, v0, v1, v0, v1);
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// driver

enum Phase { kFaceGeometry, kPointAreas, kNormals, kCurvature, kDerivatives, kPhases };
const char* const kPhaseNames[kPhases] = {"face_geometry", "point_areas", "normals", "curvature", "derivatives"};

using Clock = std::chrono::steady_clock;

void compute(const Mesh& M, bool corrected, Result& R, double (&phase)[kPhases]) {
    auto t = Clock::now();
    auto lap = [&t, &phase](Phase p) {
        const auto now = Clock::now();
        phase[p] = std::chrono::duration<double>(now - t).count();
        t = now;
    };
    face_geometry(M, R);
    lap(kFaceGeometry);
    point_areas(M, R);
    lap(kPointAreas);
    if (corrected) {
        std::vector<double> N1, U1, V1, II1;
        max_normals(M, R, N1);
        tangent_frames(N1, U1, V1);
        curvature_tensor(M, R, N1, U1, II1);
        corrected_normals(M, R, N1, U1, V1, II1, R.normal);
    } else {
        max_normals(M, R, R.normal);
    }
    lap(kNormals);
    tangent_frames(R.normal, R.u, R.v);
    curvature_tensor(M, R, R.normal, R.u, R.II);
    principal(R);
    lap(kCurvature);
    derivative_tensor(M, R);
    lap(kDerivatives);
}

std::vector<char> read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw std::runtime_error("cannot open " + path);
    const std::streamsize size = in.tellg();
    std::vector<char> buf(static_cast<std::size_t>(size));
    in.seekg(0);
    if (size > 0 && !in.read(buf.data(), size)) throw std::runtime_error("cannot read " + path);
    return buf;
}

Mesh read_mesh(const std::string& vpath, const std::string& fpath) {
    Mesh M;
    const std::vector<char> vb = read_file(vpath), fb = read_file(fpath);
    if (vb.size() % (3 * sizeof(double)) != 0) throw std::runtime_error(vpath + ": size is not a multiple of 24 bytes");
    if (fb.size() % (3 * sizeof(int32_t)) != 0) throw std::runtime_error(fpath + ": size is not a multiple of 12 bytes");
    M.nv = vb.size() / (3 * sizeof(double));
    M.nf = fb.size() / (3 * sizeof(int32_t));
    M.V.resize(3 * M.nv);
    M.F.resize(3 * M.nf);
    if (!vb.empty()) std::memcpy(M.V.data(), vb.data(), vb.size());
    if (!fb.empty()) std::memcpy(M.F.data(), fb.data(), fb.size());
    for (double x : M.V)
        if (!std::isfinite(x)) throw std::runtime_error(vpath + ": non-finite coordinate");
    for (std::size_t q = 0; q < M.F.size(); ++q)
        if (M.F[q] < 0 || static_cast<std::size_t>(M.F[q]) >= M.nv)
            throw std::runtime_error(fpath + ": vertex index " + std::to_string(M.F[q]) + " out of range [0, " +
                                     std::to_string(M.nv) + ")");
    return M;
}

void write_results(const std::string& path, const Result& R) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("cannot open " + path + " for writing");
    for (const std::vector<double>* a : {&R.normal, &R.point_area, &R.k1, &R.k2, &R.d1, &R.d2, &R.u, &R.v, &R.II, &R.C})
        out.write(reinterpret_cast<const char*>(a->data()), static_cast<std::streamsize>(a->size() * sizeof(double)));
    if (!out) throw std::runtime_error("cannot write " + path);
}

double median(std::vector<double> x) {
    if (x.empty()) return 0.0;
    std::sort(x.begin(), x.end());
    const std::size_t h = x.size() / 2;
    return x.size() % 2 ? x[h] : 0.5 * (x[h - 1] + x[h]);
}

int usage(const char* argv0) {
    std::fprintf(stderr, "usage: %s V.bin F.bin [--repeats N] [--normals corrected|max] [--out results.bin]\n", argv0);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> pos;
    int repeats = 1;
    std::string normals = "corrected", out_path;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if ((arg == "--repeats" || arg == "--normals" || arg == "--out") && a + 1 < argc) {
            const std::string val = argv[++a];
            if (arg == "--repeats") {
                char* end = nullptr;
                const long r = std::strtol(val.c_str(), &end, 10);
                if (*end != '\0' || r < 1 || r > 1000000) return usage(argv[0]);
                repeats = static_cast<int>(r);
            } else if (arg == "--normals") {
                if (val != "corrected" && val != "max") return usage(argv[0]);
                normals = val;
            } else {
                out_path = val;
            }
        } else if (!arg.empty() && arg[0] == '-') {
            return usage(argv[0]);
        } else {
            pos.push_back(arg);
        }
    }
    if (pos.size() != 2) return usage(argv[0]);
    try {
        const Mesh M = read_mesh(pos[0], pos[1]);
        std::vector<double> times, cpu_times, cpu_face_times;  // wall clock; CPU time of the process
        std::vector<double> phase_times[kPhases];
        Result R;
        for (int rep = 0; rep < repeats; ++rep) {
            R = Result();  // every run allocates its buffers afresh
            double phase[kPhases] = {};
            const std::clock_t c0 = std::clock();
            const auto t0 = Clock::now();
            compute(M, normals == "corrected", R, phase);
            times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            cpu_times.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
            // the face pass alone, timed in CPU seconds (for the like-for-like "without face geometry" ratio)
            {
                Result Rf;
                const std::clock_t c1 = std::clock();
                face_geometry(M, Rf);
                cpu_face_times.push_back(double(std::clock() - c1) / CLOCKS_PER_SEC);
            }
            for (int p = 0; p < kPhases; ++p) phase_times[p].push_back(phase[p]);
        }
        if (!out_path.empty()) write_results(out_path, R);
        std::printf("{\"n_vertices\": %zu, \"n_faces\": %zu, \"normals\": \"%s\", \"repeats\": %d, \"times\": [", M.nv,
                    M.nf, normals.c_str(), repeats);
        for (std::size_t q = 0; q < times.size(); ++q) std::printf("%s%.9g", q ? ", " : "", times[q]);
        std::printf("], \"median\": %.9g, \"cpu_times\": [", median(times));
        for (std::size_t q = 0; q < cpu_times.size(); ++q) std::printf("%s%.9g", q ? ", " : "", cpu_times[q]);
        std::printf("], \"cpu_face_geometry\": [");
        for (std::size_t q = 0; q < cpu_face_times.size(); ++q)
            std::printf("%s%.9g", q ? ", " : "", cpu_face_times[q]);
        std::printf("], \"phases\": {");
        for (int p = 0; p < kPhases; ++p) {
            std::printf("%s\"%s\": [", p ? ", " : "", kPhaseNames[p]);
            for (std::size_t q = 0; q < phase_times[p].size(); ++q)
                std::printf("%s%.9g", q ? ", " : "", phase_times[p][q]);
            std::printf("]");
        }
        std::printf("}}\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rusinkiewicz: %s\n", e.what());
        return 1;
    }
    return 0;
}
