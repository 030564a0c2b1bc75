"""The differential-geometry kernel (meshlines.diffgeo): operators, curvature and its derivative against
analytic truth and against libigl's quadric-fitting estimate.

Sign convention under test: S = dn, so a sphere with outward normals has k1 = k2 = +1/R and a graph with
upward normals that is convex from below has negative curvature.
"""

import functools
import math

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.diffgeo import (
    DiffGeo,
    change_cubic_basis,
    cubic_form,
    demarcating_direction,
    face_orientation_signs,
    rotate_between,
)

CUBIC = [0.3, 0.1, -0.2, 0.25, -0.1, 0.15, 0.05]  # a generic cubic height field (no symmetry)


def geo_of(s):
    return DiffGeo.of(Mesh(s.V, s.F))


def principal_error(geo, s, mask):
    k1, k2, _, _ = geo.principal
    return float(np.sqrt(np.mean(((k1 - s.k1) ** 2 + (k2 - s.k2) ** 2)[mask])))


def igl_error(s, mask):
    igl = pytest.importorskip("igl")
    _, _, pv1, pv2, _ = igl.principal_curvature(s.V, s.F, radius=2)
    return float(np.sqrt(np.mean(((pv1 - s.k1) ** 2 + (pv2 - s.k2) ** 2)[mask])))


def interior(s, margin=0.8):
    return (np.abs(s.V[:, 0]) < margin) & (np.abs(s.V[:, 1]) < margin)


# ---------------------------------------------------------------------------------------------- operators


def test_voronoi_areas_partition_the_surface():
    for s in (
        dg.sphere(1.3, subdivisions=3),
        dg.ellipsoid(3, 2, 1, resolution=2),
        dg.polynomial_graph(CUBIC, n=9),
    ):
        m = Mesh(s.V, s.F)
        geo = DiffGeo(m)
        assert np.isclose(geo.vertex_areas.sum(), m.face_areas.sum(), rtol=1e-12)
        assert np.allclose(geo.corner_areas.sum(axis=1), m.face_areas, rtol=1e-12)
        assert np.all(geo.corner_areas > 0)
        w = np.zeros(m.n_vertices)
        np.add.at(w, m.F.ravel(), geo.corner_weights.ravel())
        assert np.allclose(w, 1.0)


def test_mixed_area_obtuse_rule():
    # one obtuse triangle: the obtuse corner gets half the area, the others a quarter each
    m = Mesh([[0, 0, 0], [4, 0, 0], [2, 0.5, 0]], [[0, 1, 2]])
    A = m.face_areas[0]
    assert np.allclose(DiffGeo(m).corner_areas[0], [A / 4, A / 4, A / 2])


def test_cotan_laplacian_matches_libigl_and_kills_constants():
    igl = pytest.importorskip("igl")
    s = dg.ellipsoid(2, 1.5, 1, resolution=2)
    geo = DiffGeo(Mesh(s.V, s.F))
    L = geo.cotan_laplacian
    ref = igl.cotmatrix(s.V, s.F)
    assert abs(L - ref).max() < 1e-12
    assert np.abs(L @ np.ones(L.shape[0])).max() < 1e-12
    assert abs(L - L.T).max() < 1e-15


def test_laplace_beltrami_of_coordinates_is_mean_curvature_normal():
    # Δx = −2 H n on a sphere with outward normals (H = 1/R): Δx = −(2/R) n
    s = dg.sphere(2.0, subdivisions=4)
    geo = geo_of(s)
    lap = geo.laplace_beltrami(s.V)
    assert np.abs(lap + (2 / 2.0) * s.normals).max() < 0.02


def test_gradient_of_linear_field_is_exact_on_a_curved_mesh(random_rotation):
    rng = np.random.default_rng(3)
    s = dg.polynomial_graph(CUBIC, n=11)
    R = random_rotation(rng)
    m = Mesh(s.V @ R.T, s.F)
    geo = DiffGeo(m)
    a = rng.standard_normal(3)
    g = geo.face_gradient(m.V @ a)
    # the face gradient of a linear function is its tangential part in each face
    N = m.face_normals
    expect = a - (N @ a)[:, None] * N
    assert np.allclose(g, expect, atol=1e-12)
    # per-vertex gradients are tangent to the vertex normals
    gv = geo.vertex_gradient(m.V @ a)
    assert np.abs(np.einsum("ij,ij->i", gv, geo.normals)).max() < 1e-12
    # several fields at once agree with one at a time
    both = geo.face_gradient(np.c_[m.V @ a, m.V[:, 0]])
    assert np.allclose(both[:, 0], g) and np.allclose(both[:, 1], geo.face_gradient(m.V[:, 0]))


def test_gradient_inputs_are_validated():
    s = dg.sphere(1.0, subdivisions=1)
    geo = geo_of(s)
    with pytest.raises(ValueError, match="values"):
        geo.face_gradient(np.zeros(5))
    with pytest.raises(ValueError, match="values"):
        geo.vertex_gradient(np.full(len(s.V), np.nan))
    with pytest.raises(ValueError, match="values"):
        geo.corner_gradient(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="normals"):
        DiffGeo(Mesh(s.V, s.F), normals="bogus")
    with pytest.raises(ValueError, match="normals"):
        DiffGeo(Mesh(s.V, s.F), normals=np.zeros((2, 3)))
    with pytest.raises(TypeError, match="mesh"):
        DiffGeo.of((s.V, s.F))


def test_of_caches_per_mesh_and_normal_weighting():
    s = dg.sphere(1.0, subdivisions=1)
    m = Mesh(s.V, s.F)
    g = DiffGeo.of(m)
    assert DiffGeo.of(m) is g
    assert DiffGeo.of(m, normals="angle") is not g
    assert DiffGeo.of(m, normals="angle").normals is m.vertex_normals
    assert DiffGeo.of(Mesh(s.V, s.F)) is not g


def test_rotate_between_is_a_rotation():
    rng = np.random.default_rng(0)
    a = rng.standard_normal((50, 3))
    b = rng.standard_normal((50, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    v = rng.standard_normal((50, 3))
    Rv = rotate_between(v, a, b)
    assert np.allclose(rotate_between(a, a, b), b)
    assert np.allclose(np.linalg.norm(Rv, axis=1), np.linalg.norm(v, axis=1))
    assert np.allclose(np.einsum("ij,ij->i", Rv, b), np.einsum("ij,ij->i", v, a))


# ---------------------------------------------------------------------------------------------- curvature


def test_sphere_curvature_sign_and_value():
    for R in (0.5, 2.0):
        s = dg.sphere(R, subdivisions=3)
        geo = geo_of(s)
        k1, k2, d1, d2 = geo.principal
        assert np.abs(k1 - 1 / R).max() < 2e-3 / R and np.abs(k2 - 1 / R).max() < 2e-3 / R
        assert np.allclose(geo.mean_curvature, 1 / R, rtol=2e-3)
        assert np.all(k1 >= k2)
        assert np.allclose(np.cross(geo.normals, d1), d2)


def test_graph_curvature_sign_bowl_is_negative():
    s = dg.polynomial_graph([0.5, 0, 0.5, 0, 0, 0, 0], n=21)  # z = (x² + y²)/2, upward normals
    geo = geo_of(s)
    i = 10 * 21 + 10
    k1, k2, _, _ = geo.principal
    assert abs(k1[i] + 1.0) < 0.03 and abs(k2[i] + 1.0) < 0.03


def test_sphere_converges_and_beats_libigl():
    errs, ref = [], []
    for level in (2, 3, 4):
        s = dg.sphere(2.0, subdivisions=level)
        mask = np.ones(len(s.V), dtype=bool)
        errs.append(principal_error(geo_of(s), s, mask))
        ref.append(igl_error(s, mask))
    assert errs[0] > errs[1] > errs[2]
    assert all(e <= r for e, r in zip(errs, ref, strict=True))


def test_torus_equators_converge_and_beat_libigl():
    R, r = 2.0, 0.7
    errs, ref = [], []
    for nu, nv in ((24, 12), (48, 24), (96, 48)):
        s = dg.torus(R, r, n_major=nu, n_minor=nv)
        outer = np.arange(nu)  # v = 0
        inner = (nv // 2) * nu + np.arange(nu)  # v = π
        k1, k2, _, _ = geo_of(s).principal
        assert np.allclose(s.k2[outer], 1 / (R + r)) and np.allclose(s.k2[inner], -1 / (R - r))
        e = max(
            np.abs(k1[outer] - 1 / r).max(),
            np.abs(k2[outer] - 1 / (R + r)).max(),
            np.abs(k1[inner] - 1 / r).max(),
            np.abs(k2[inner] + 1 / (R - r)).max(),
        )
        errs.append(e)
        mask = np.zeros(len(s.V), dtype=bool)
        mask[outer] = mask[inner] = True
        ref.append(igl_error(s, mask))
        assert principal_error(geo_of(s), s, mask) <= ref[-1]
    assert errs[0] / errs[1] > 3 and errs[1] / errs[2] > 3  # second order on the regular grid


def test_ellipsoid_converges_and_is_within_factor_of_libigl():
    # a stretched icosphere (anisotropic, irregular triangles): libigl's quadric fit is slightly more accurate
    # here; we allow at most a factor 2.5 (measured: 1.9, 1.6, 1.3 at levels 3, 4, 5)
    errs = []
    for level in (3, 4, 5):
        s = dg.ellipsoid(3.0, 2.0, 1.0, resolution=level)
        mask = np.ones(len(s.V), dtype=bool)
        e = principal_error(geo_of(s), s, mask)
        errs.append(e)
        assert e <= 2.5 * igl_error(s, mask)
    assert errs[0] / errs[1] > 2.5 and errs[1] / errs[2] > 2.5
    # the largest error decreases too (it does not with plain Max-weighted normals, see DiffGeo Notes)
    s = dg.ellipsoid(3.0, 2.0, 1.0, resolution=5)
    k1, k2, _, _ = geo_of(s).principal
    assert max(np.abs(k1 - s.k1).max(), np.abs(k2 - s.k2).max()) < 0.05
    plain = DiffGeo(Mesh(s.V, s.F), normals="max").principal
    assert max(np.abs(plain.k1 - s.k1).max(), np.abs(plain.k2 - s.k2).max()) > 0.2


def test_polynomial_graph_converges_and_is_within_factor_of_libigl():
    errs = []
    for n in (21, 41, 81):
        s = dg.polynomial_graph(CUBIC, n=n)
        mask = interior(s)
        e = principal_error(geo_of(s), s, mask)
        errs.append(e)
        assert e <= 2.5 * igl_error(s, mask)  # measured ratio 1.7
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5


def test_principal_directions_match_on_the_ellipsoid():
    s = dg.ellipsoid(3.0, 2.0, 1.0, resolution=4)
    geo = geo_of(s)
    ok = (s.k1 - s.k2) > 0.3  # well away from the umbilics
    cos = np.abs(np.einsum("ij,ij->i", geo.principal.d1, s.d1))[ok]
    assert np.percentile(cos, 5) > 0.99


def test_dominant_ordering_by_magnitude():
    s = dg.saddle(n=21, scale=-0.3)
    geo = geo_of(s)
    kap1, kap2, e1, e2 = geo.dominant
    assert np.all(np.abs(kap1) >= np.abs(kap2))
    k1, k2, _, _ = geo.principal
    assert np.allclose(np.sort(np.c_[kap1, kap2], axis=1), np.sort(np.c_[k1, k2], axis=1))
    assert np.allclose(np.cross(geo.normals, e1), e2)


def test_curvature_is_invariant_under_rigid_motion_and_reindexing(random_rotation):
    rng = np.random.default_rng(5)
    s = dg.polynomial_graph(CUBIC, n=15)
    m = Mesh(s.V, s.F)
    R = random_rotation(rng)
    perm = rng.permutation(len(s.V))
    inv = np.argsort(perm)
    m2 = Mesh((s.V @ R.T + [1.0, -2.0, 0.5])[perm], inv[s.F])
    a, b = DiffGeo.of(m), DiffGeo.of(m2)
    assert np.allclose(a.principal.k1, b.principal.k1[inv], atol=1e-10)
    assert np.allclose(a.principal.k2, b.principal.k2[inv], atol=1e-10)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", a.principal.d1 @ R.T, b.principal.d1[inv])), 1, atol=1e-8)
    # C(w, w, w) of a rotated tangent vector is the same
    w = a.principal.d1
    assert np.allclose(a.curvature_change(w), b.curvature_change((w @ R.T)[perm])[inv], atol=1e-8)


# ---------------------------------------------------------------------------------------------- derivative


def test_curvature_derivative_converges_on_a_polynomial_graph():
    errs = []
    for n in (21, 41, 81):
        s = dg.polynomial_graph(CUBIC, n=n)
        geo = geo_of(s)
        _, _, d1, d2 = geo.principal
        Cp = geo.derivative_principal
        sign1 = np.sign(np.einsum("ij,ij->i", d1, s.d1))  # D_{d1} k1 changes sign with d1
        ok = interior(s, 0.7) & np.isfinite(s.dk1) & ((s.k1 - s.k2) > 0.05)
        errs.append(float(np.sqrt(np.mean((Cp[:, 0] * sign1 - s.dk1)[ok] ** 2))))
        scale = np.abs(s.dk1[ok]).max()
    assert errs[-1] < 0.01 * scale
    assert errs[0] / errs[1] > 3 and errs[1] / errs[2] > 3  # measured: ~3.8 per halving (second order)


def test_cylinder_has_zero_curvature_derivative():
    s = dg.cylinder(0.5, 2.0, n_around=48, n_along=25)
    geo = geo_of(s)
    far = np.abs(s.V[:, 2]) < 0.6  # two rings and more from the open ends
    assert np.abs(geo.derivative_tensor[far]).max() < 1e-8
    assert np.allclose(geo.principal.k1[far], 2.0, rtol=1e-3)
    assert np.abs(geo.principal.k2[far]).max() < 1e-3


def test_torus_derivative_tensor_matches_the_surface_of_revolution():
    # in the frame (meridian d1, parallel d2): a = D_{d1} κ1 = 0, d = D_{d2} κ2 = 0, b = 0 and
    # c = C(d1, d2, d2) = D_{d1} κ2 = (1/r) d/dv [cos v / (R + r cos v)] = −R sin v / (r (R + r cos v)²)
    R, r = 1.0, 0.5
    s = dg.torus(R, r, n_major=128, n_minor=64)
    geo = geo_of(s)
    u, v = geo.frames
    x1, y1 = np.einsum("ij,ij->i", s.d1, u), np.einsum("ij,ij->i", s.d1, v)
    x2, y2 = np.einsum("ij,ij->i", s.d2, u), np.einsum("ij,ij->i", s.d2, v)
    C = change_cubic_basis(geo.derivative_tensor, np.c_[x1, y1], np.c_[x2, y2])
    vv = np.arctan2(s.V[:, 2], np.hypot(s.V[:, 0], s.V[:, 1]) - R)
    c_exact = -R * np.sin(vv) / (r * (R + r * np.cos(vv)) ** 2)
    assert np.abs(C[:, [0, 1, 3]]).max() < 0.02 * np.abs(c_exact).max()
    assert np.abs(C[:, 2] - c_exact).max() < 0.01 * np.abs(c_exact).max()


def test_demarcating_direction_matches_brute_force():
    rng = np.random.default_rng(11)
    C = rng.standard_normal((300, 4))
    C[:20, 0] = 0.0  # leading coefficient −c of the cubic vanishes: quadratic and linear cases
    C[:10, 2] = 0.0
    C[10:15] = [0.0, 0.0, 0.0, 2.0]
    phi, cmax = demarcating_direction(C)
    grid = np.linspace(0, 2 * np.pi, 20001)
    vals = cubic_form(C[:, None, :], np.cos(grid), np.sin(grid))
    assert np.allclose(cmax, vals.max(axis=1), atol=1e-6)
    assert np.allclose(cubic_form(C, np.cos(phi), np.sin(phi)), cmax, atol=1e-9)


def test_face_orientation_signs_make_directions_agree():
    rng = np.random.default_rng(2)
    s = dg.ellipsoid(3, 2, 1, resolution=3)
    m = Mesh(s.V, s.F)
    D = DiffGeo.of(m).principal.d1 * rng.choice([-1.0, 1.0], size=(len(s.V), 1))
    sg = face_orientation_signs(D, m.F)
    oriented = D[m.F] * sg[..., None]
    assert np.all(sg[:, 0] == 1)
    assert np.all(np.einsum("fj,fj->f", oriented[:, 0], oriented[:, 1]) >= 0)
    assert np.all(np.einsum("fj,fj->f", oriented[:, 0], oriented[:, 2]) >= 0)


# ------------------------------------------------------------------ compiled kernels vs the numpy reference
# DiffGeo._kernels switches between the compiled loops (meshlines._kernels, meshlines._kernels_lines) and the
# vectorised numpy reference; both must give the same numbers (bit for bit on the development machine, where
# the kernels follow numpy's order of operations; to 1e-12 here so that other CPUs pass too).


def _kernel_meshes():
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(5)
    e = dg.ellipsoid(3.0, 2.0, 1.0, resolution=3)
    g = dg.polynomial_graph(CUBIC, n=17)  # open: boundary vertices
    t = dg.torus(1.0, 0.4, n_major=24, n_minor=12)
    # an irregular height field (obtuse triangles) with a zero-area face on its rim and an unreferenced vertex
    xy = rng.uniform(-1, 1, (80, 2))
    F = Delaunay(xy).simplices
    p, q = xy[F[:, 1]] - xy[F[:, 0]], xy[F[:, 2]] - xy[F[:, 0]]
    cw = p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0] < 0
    F[cw] = F[cw][:, [0, 2, 1]]  # counter-clockwise seen from +z
    V = np.c_[xy, 0.3 * xy[:, 0] ** 2 - 0.2 * xy[:, 0] * xy[:, 1] + 0.1 * xy[:, 1] ** 3]
    he = {(int(a), int(b)) for tri in F for a, b in zip(tri, np.roll(tri, -1))}
    a, b = next(h for h in sorted(he) if h[::-1] not in he)  # a rim edge, run a -> b by its face
    V = np.vstack([V, 0.5 * (V[a] + V[b]), [[5.0, 5.0, 5.0]]])
    F = np.vstack([F, [[b, a, 80]]])  # zero area: vertex 80 lies on the edge (a, b)
    pv = rng.permutation(len(V))  # shuffle vertex and face ids: nothing may depend on a structured order
    inv = np.argsort(pv)
    return {
        "ellipsoid": (e.V, e.F),
        "graph": (g.V, g.F),
        "torus": (t.V, t.F),
        "irregular": (V[pv], inv[F][rng.permutation(len(F))]),
    }


KERNEL_MESHES = _kernel_meshes()


def _pair(name, normals="corrected"):
    V, F = KERNEL_MESHES[name]
    fast = DiffGeo(Mesh(V, F, allow_degenerate=True), normals=normals)
    ref = DiffGeo(Mesh(V, F, allow_degenerate=True), normals=normals)  # separate meshes: separate caches
    ref._kernels = False
    return fast, ref


def _close(a, b, rtol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    scale = max(float(np.abs(b).max(initial=0.0)), 1e-300)
    assert float(np.abs(a - b).max(initial=0.0)) <= rtol * scale


@pytest.mark.parametrize("name", sorted(KERNEL_MESHES))
@pytest.mark.parametrize("normals", ["corrected", "max", "area", "angle", "explicit"])
def test_compiled_kernel_matches_numpy_reference(name, normals):
    if normals == "explicit":
        V, _ = KERNEL_MESHES[name]
        normals = np.random.default_rng(1).standard_normal(V.shape) * 0.1 + [0.0, 0.0, 1.0]
    fast, ref = _pair(name, normals)
    for attr in ("normals", "corner_areas", "vertex_areas", "corner_weights", "curvature_tensor"):
        _close(getattr(fast, attr), getattr(ref, attr))
    for a, b in zip(fast.frames, ref.frames):
        _close(a, b)
    _close(fast.derivative_tensor, ref.derivative_tensor, rtol=1e-10)  # a third derivative: more rounding
    _close(fast._face_edge_perp, ref._face_edge_perp)
    for a, b in zip(fast.principal, ref.principal):
        _close(a, b, rtol=1e-9)  # directions: up to the conditioning of the eigenvectors


@functools.lru_cache(maxsize=1)
def _numpy_reproduces_the_scalar_code():
    """Whether numpy computes here what the compiled kernels' scalar code computes, on random samples: the
    three-product sums of ``np.einsum`` as ``(p0 + p2) + p1`` and ``np.arctan2``, ``np.hypot`` as numba's
    ``math.atan2`` and ``math.hypot`` (libm's). Where they do (the development machine), the compiled kernels
    must equal the numpy reference bit for bit; a platform with other (SIMD) variants of these functions gets
    the 1e-12 comparison above only."""
    from numba import njit

    @njit(cache=False)
    def scalar(a, b):
        n = a.shape[0]
        out = np.empty((n, 3))
        for i in range(n):
            out[i, 0] = (a[i, 0] * b[i, 0] + a[i, 2] * b[i, 2]) + a[i, 1] * b[i, 1]
            out[i, 1] = math.atan2(a[i, 0], b[i, 0])
            out[i, 2] = math.hypot(a[i, 0], b[i, 0])
        return out

    rng = np.random.default_rng(3)
    a, b = rng.standard_normal((2, 4000, 3)) * np.exp(rng.uniform(-20, 20, (2, 4000, 1)))
    y, x = a[:, 0], b[:, 0]
    ref = np.stack([np.einsum("...i,...i->...", a, b), np.arctan2(y, x), np.hypot(y, x)], axis=1)
    return bool(np.array_equal(scalar(a, b), ref))


@pytest.mark.parametrize("name", sorted(KERNEL_MESHES))
@pytest.mark.parametrize("normals", ["corrected", "max", "area", "explicit"])
def test_compiled_kernel_is_bit_identical_to_the_numpy_reference(name, normals):
    """The compiled kernels follow the reference's order of operations (corner sums in face order,
    cotangents ``(u·w)/(2A)``, the half-angle principal frame): the same numbers, not merely close ones."""
    if not _numpy_reproduces_the_scalar_code():
        pytest.skip("numpy's einsum, arctan2 or hypot differ from the scalar code here: 1e-12 check only")
    if normals == "explicit":
        V, _ = KERNEL_MESHES[name]
        normals = np.random.default_rng(1).standard_normal(V.shape) * 0.1 + [0.0, 0.0, 1.0]
    fast, ref = _pair(name, normals)
    for attr in ("normals", "corner_areas", "vertex_areas", "corner_weights", "curvature_tensor"):
        assert np.array_equal(getattr(fast, attr), getattr(ref, attr)), attr
    assert np.array_equal(fast.derivative_tensor, ref.derivative_tensor)
    for a, b in zip((*fast.frames, *fast.principal), (*ref.frames, *ref.principal)):
        assert np.array_equal(a, b)
    assert np.array_equal(fast.dominant_derivative, ref.dominant_derivative)


def test_compiled_kernel_handles_unreferenced_and_degenerate_parts():
    fast, ref = _pair("irregular")
    m = fast.mesh
    assert (m.face_areas < 1e-12).sum() == 1
    lone = np.flatnonzero(~m.is_referenced)
    assert lone.size == 1
    assert np.all(fast.normals[lone] == 0) and np.all(fast.curvature_tensor[lone] == 0)
    assert np.all(np.isfinite(fast.derivative_tensor)) and np.all(np.isfinite(ref.derivative_tensor))


def test_compiled_kernels_are_cached_on_disk():
    from numba.core.caching import NullCache

    from meshlines import _kernels, _kernels_lines

    for mod in (_kernels, _kernels_lines):
        for name in mod.__all__:
            assert not isinstance(getattr(mod, name)._cache, NullCache), f"{mod.__name__}.{name}"


def test_compiled_demarcating_direction_matches_the_companion_matrix_roots():
    rng = np.random.default_rng(3)
    C = rng.standard_normal((4000, 4)) * 10.0 ** rng.uniform(-8, 8, (4000, 1))
    C[:300][rng.random((300, 4)) < 0.5] = 0.0  # vanishing coefficients: quadratic, linear, constant rows
    C[300:310] = [
        [0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0, 1.0],
    ] * 2 + [
        [3.0, 1.0, 1.0, 3.0],
        [1e-14, 0.0, 1.0, 0.0],
    ]
    phi, cmax = demarcating_direction(C)
    try:
        DiffGeo._kernels = False
        phi0, cmax0 = demarcating_direction(C)
    finally:
        DiffGeo._kernels = True
    scale = np.abs(C).max(axis=1) + 1e-300
    assert np.all(np.abs(cmax - cmax0) <= 1e-13 * scale)
    assert np.all(np.abs(cubic_form(C, np.cos(phi), np.sin(phi)) - cmax) <= 1e-13 * scale)  # a maximiser
    assert np.all((phi >= 0) & (phi < 2 * np.pi))
    # the same direction except where two directions give the same maximum
    v0 = cubic_form(C, np.cos(phi0), np.sin(phi0))
    differ = np.abs(np.angle(np.exp(1j * (phi - phi0)))) > 1e-9
    assert np.all(np.abs(v0[differ] - cmax[differ]) <= 1e-13 * scale[differ])
    assert differ.mean() < 0.05


def test_compiled_face_orientation_signs_match_reference():
    rng = np.random.default_rng(4)
    D = rng.standard_normal((500, 3))
    F = rng.integers(0, 500, (2000, 3))
    s = face_orientation_signs(D, F)
    try:
        DiffGeo._kernels = False
        s0 = face_orientation_signs(D, F)
    finally:
        DiffGeo._kernels = True
    assert np.array_equal(s, s0)


@pytest.mark.parametrize("name", ["ellipsoid", "graph", "irregular"])
def test_compiled_zero_crossings_match_reference(name):
    from meshlines.lines import zero_crossings, zero_crossings_unsigned

    V, F = KERNEL_MESHES[name]
    m = Mesh(V, F, allow_degenerate=True)
    geo = DiffGeo.of(m)
    k1, _, d1, _ = geo.principal
    rng = np.random.default_rng(6)
    sel = rng.random(m.n_faces) < 0.7
    corner = (m.V[:, 2] - np.median(m.V[:, 2]))[m.F] + 1e-3 * rng.standard_normal((m.n_faces, 3))
    cases = [
        lambda: zero_crossings(m, m.V[:, 0] - 0.1, faces=sel, strength=np.abs(k1), gate=m.V[:, 1]),
        lambda: zero_crossings(m, corner, gate=(m.V[:, 0], m.V[:, 1] + 0.2), label="c"),
        lambda: zero_crossings_unsigned(m, geo.curvature_change(d1), d1, strength=np.abs(k1), max_angle=40.0),
        lambda: zero_crossings_unsigned(
            m, geo.curvature_change(d1), d1, faces=np.flatnonzero(sel), gate=m.V[:, 0]
        ),
    ]
    for case in cases:
        a = case()
        try:
            DiffGeo._kernels = False
            b = case()
        finally:
            DiffGeo._kernels = True
        assert len(a) == len(b) > 0
        assert np.array_equal(a.faces, b.faces) and np.array_equal(a.types, b.types)
        _close(a.bary, b.bary)
        _close(a.strength, b.strength)
        assert a.n_polylines == b.n_polylines
