"""Compiled (numba) engine of the Lawonn et al. (2014) smoother: the algorithm of ``lawonn2014._Run`` on arrays.

``lawonn2014._Run`` is the readable reference: surface points are :class:`SurfacePoint` objects in a Python
list, every curvature goes through :func:`meshlines.geometry.geodesic_curvature`. This module runs the same
main loop (sweep, testAbortCriteria, handleCriticalVertices, the whole-iteration growth guard) on arrays, in
one compiled function per call, and gives **bit-identical** results: every floating-point operation of the
reference is done in the same order with the same rounding:

* positions as ``point_xyz`` forms them (``0.0 + w0·x_a + w1·x_b``), 2D unfoldings as ``unfold_point``;
* the numpy reductions of the reference (``d @ e`` and ``np.linalg.norm`` of 3-vectors in the edge
  unfolding and the spoke lengths) through the same BLAS ``ddot`` (numba's ``np.dot``);
* ``math.dist`` / ``math.hypot`` as CPython 3.11 computes them (``vector_norm``: power-of-two scaling,
  exact squares, compensated sum, one correction of the square root), not as ``sqrt(x² + y²)``;
* Python's float ``%``, ``min``/``max`` tie rules, left-to-right ``sum`` and stable sorts;
* the iteration order of the small ``set`` of indices in ``_Run._range_abs`` for closed curves (CPython's
  open-addressing table, emulated), since it fixes the order of a floating-point sum;
* one quirk of ``_Run._merge_fans``: after a rejected fan merge at the first vertex of an edge point the
  second vertex is examined on the list as it was before the rejected merge was undone (the loop keeps a
  reference to the mutated list); see :func:`_merge_fans`.

Whatever the engine does not handle (face points, degenerate one-rings, internal errors of the reference,
list indices the reference would wrap or clamp in that quirk) makes the call return ``STATUS_FALLBACK``; the
caller then runs the reference from the start, so results never depend on the engine.

Curve layout (``cap`` rows, the first ``n`` in use): ``Pi[i] = (kind, a, b, edge id, fixed)`` with kind 0 =
vertex (``b = e = -1``), 1 = edge ``(a < b)``; ``Pf[i] = (w0, w1, origin xyz, T, κ_d, start xyz)``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = []

# Typed constants for call arguments: numba compiles a separate specialization of a function for every
# integer or bool *literal* it is called with (and again while type inference still sees a counter's initial
# literal value), which doubled the compile time; numpy scalars are not literals.
_0, _1, _NONE, _N2, _N3 = np.int64(0), np.int64(1), np.int64(-1), np.int64(2), np.int64(3)
_TRUE, _FALSE = np.bool_(True), np.bool_(False)

# point kinds and the columns of the curve arrays
VERTEX, EDGE = np.int64(0), np.int64(1)
KIND, PA, PB, PE, FIX = 0, 1, 2, 3, 4
W0, W1, OX, OY, OZ, TT, KD, SX, SY, SZ = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
NI, NF = 5, 10

# integer state St: length, statistics, counters, outcome
S_N, S_MOVES, S_SPLITS, S_MERGES, S_DELS, S_STALLED, S_ITERS, S_REASON = range(8)
N_ST = 8
# float state Sf: K of the last completed iteration, largest accepted local increase, current per-move tolerance
F_KPREV, F_MLI, F_SGTOL = range(3)
N_SF = 3

# parameters prm (float64)
(
    P_T,
    P_TAU,
    P_TAUMODE,
    P_STEP,
    P_DAMP,
    P_MAXSTEP,
    P_REGION,
    P_BAND,
    P_SGTOL,
    P_GROWTH,
    P_LEMMA2,
    P_PATIENCE,
    P_DESIRED,
    P_CLOSED,
    P_K0,
    P_L0,
) = range(16)
N_PRM = 16

STEP_CODES = {"desired": 0, "full": 1, "damped": 2, "fixed": 3, "bounded": 4}
DESIRED_CODES = {"per_point": 0, "length_weighted": 1, "uniform": 2}
REASONS = ("max_iterations", "target_reached", "no_decrease", "allowable_region", "curvature_increase")
R_MAX, R_TARGET, R_STALL, R_REGION, R_GROWTH, R_NONE = 0, 1, 2, 3, 4, 5

STATUS_OK, STATUS_STOP, STATUS_FALLBACK = 0, 1, 2

_EPS_S = 1e-6
_EPS_THETA = 1e-6
_EPS_KAPPA = 1e-9
_BISECT = 40

# mesh tuple M
(
    M_V,
    M_F,
    M_VFP,
    M_VFI,
    M_UKEY,
    M_EF,
    M_BND,
    M_CA,
    M_RDONE,
    M_RNS,
    M_RNF,
    M_RTH,
    M_RBND,
    M_RSP,
    M_RFC,
    M_RPHI,
    M_RLEN,
    M_EDONE,
    M_EELL,
    M_EX,
    M_EY,
    M_INFO,
) = range(22)
I_NV, I_MAXDEG = 0, 1

# Two decorators: ``_jit`` for the few functions that allocate arrays, ``_hot`` for everything else. The hot
# functions are compiled without numba's reference counting (``_nrt=False``, the option numba's own
# ``register_jitable`` documents): every array or tuple of arrays passed to a compiled function otherwise costs
# an atomic incref/decref pair per array per call, which made the first version of this engine no faster
# than the Python reference (one |κ| evaluation took ~4 µs, now ~80 ns). Hot functions never allocate; their
# scratch arrays come from ``_scratch``.
_jit = nb.njit(cache=True, _nrt=True)  # explicit: a callee otherwise inherits its caller's flags
_hot = nb.njit(cache=True, _nrt=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)


def mesh_tables(mesh):
    """Per-mesh arrays for the engine: topology, corner angles, and empty lazily filled caches of one-rings
    and edge unfoldings (``np.zeros`` pages are committed only where the curve goes)."""
    V = np.ascontiguousarray(mesh.V, dtype=np.float64)
    F = np.ascontiguousarray(mesh.F, dtype=np.int64)
    vfp, vfi = mesh._vertex_face_csr
    vfp = np.ascontiguousarray(vfp, dtype=np.int64)
    vfi = np.ascontiguousarray(vfi, dtype=np.int64)
    E = np.asarray(mesh.edges, dtype=np.int64)
    ukey = np.ascontiguousarray(E[:, 0] * V.shape[0] + E[:, 1])  # sorted keys: edge id = row of mesh.edges
    EF = np.ascontiguousarray(mesh.edge_faces, dtype=np.int64)
    bnd = np.ascontiguousarray(mesh.is_boundary_vertex, dtype=np.bool_)
    CA = np.ascontiguousarray(mesh.corner_angles, dtype=np.float64)
    nv, ne = V.shape[0], EF.shape[0]
    L = vfi.shape[0] + nv  # ring slots: faces of v plus one spoke for open fans, at offset vfp[v] + v
    deg = np.diff(vfp)
    maxdeg = int(deg.max()) + 1 if deg.size else 1
    return (
        V,
        F,
        vfp,
        vfi,
        ukey,
        EF,
        bnd,
        CA,
        np.zeros(nv, np.int8),  # ring done
        np.zeros(nv, np.int64),  # ring spoke count
        np.zeros(nv, np.int64),  # ring face count
        np.zeros(nv, np.float64),  # ring theta
        np.zeros(nv, np.int8),  # ring open (boundary fan)
        np.zeros(L, np.int64),  # spokes
        np.zeros(L, np.int64),  # faces
        np.zeros(L, np.float64),  # phi
        np.zeros(L, np.float64),  # spoke lengths
        np.zeros(ne, np.int8),  # edge done
        np.zeros(ne, np.float64),  # edge length
        np.zeros((ne, 2), np.float64),  # unfolded x of the third vertex of face slot 0, 1
        np.zeros((ne, 2), np.float64),  # its unfolded y (y > 0 for the face running a -> b)
        np.array([nv, maxdeg], np.int64),
    )


# ====================================================================================================
# CPython arithmetic


@_hot
def _two_prod(x, y):
    """Exact product x*y = z + zz (Dekker's split; the same bits as CPython's fma-based dl_mul)."""
    z = x * y
    c = 134217729.0 * x
    xh = c - (c - x)
    xl = x - xh
    c = 134217729.0 * y
    yh = c - (c - y)
    yl = y - yh
    zz = ((xh * yh - z) + xh * yl + xl * yh) + xl * yl
    return z, zz


@_hot
def _vector_norm(a0, a1, a2, n):
    """CPython 3.11 ``vector_norm`` of n <= 3 absolute values (math.dist, math.hypot)."""
    mx = 0.0
    if a0 > mx:
        mx = a0
    if n > 1 and a1 > mx:
        mx = a1
    if n > 2 and a2 > mx:
        mx = a2
    if mx == 0.0 or n <= 1:
        return mx
    _m, e = math.frexp(mx)
    if e < -1023:  # subnormal maximum: not reached by mesh coordinates; keep the plain formula
        return math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    scale = math.ldexp(1.0, -e)
    csum = 1.0
    frac1 = 0.0
    frac2 = 0.0
    for i in range(n):
        x = a0 if i == 0 else (a1 if i == 1 else a2)
        x = x * scale
        hi, lo = _two_prod(x, x)
        s = csum + hi
        sl = (csum - s) + hi
        csum = s
        frac1 += lo
        frac2 += sl
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_prod(-h, h)
    s = csum + hi
    sl = (csum - s) + hi
    csum = s
    frac1 += lo
    frac2 += sl
    x = csum - 1.0 + (frac1 + frac2)
    h += x / (2.0 * h)
    return h / scale


@_hot
def _dist3(p0, p1, p2, q0, q1, q2):
    """math.dist of two 3-tuples."""
    return _vector_norm(abs(p0 - q0), abs(p1 - q1), abs(p2 - q2), _N3)


@_hot
def _hypot2(x, y):
    """math.hypot(x, y)."""
    return _vector_norm(abs(x), abs(y), 0.0, _N2)


@_hot
def _pymin(a, b):
    """Python's min(a, b): a unless b < a."""
    return b if b < a else a


@_hot
def _pymax(a, b):
    """Python's max(a, b): a unless b > a."""
    return b if b > a else a


@_hot
def _set_order(keys, nk, out, table, new):
    """Iteration order of ``{keys[0], ..., keys[nk-1]}`` (distinct small non-negative ints, inserted in this
    order) in CPython 3.11's set table: hash(k) = k, linear probes of 9, perturbation shift 5, growth to
    4·used when fill·5 >= mask·3."""
    size = 8
    for s in range(8):
        table[s] = -1
    fill = 0
    for t in range(nk):
        key = keys[t]
        mask = size - 1
        i = key & mask
        perturb = key
        placed = False
        while not placed:
            probes = 9 if i + 9 <= mask else 0
            j = i
            while True:
                if table[j] < 0:
                    table[j] = key
                    placed = True
                    break
                if probes == 0:
                    break
                probes -= 1
                j += 1
            if not placed:
                perturb >>= 5
                i = (i * 5 + 1 + perturb) & mask
        fill += 1
        if not fill * 5 < mask * 3:
            minused = fill * 4
            newsize = 8
            while newsize <= minused:
                newsize <<= 1
            for s in range(newsize):
                new[s] = -1
            nmask = newsize - 1
            for s in range(size):
                k2 = table[s]
                if k2 < 0:
                    continue
                i2 = k2 & nmask
                perturb2 = k2
                done = False
                while not done:
                    if new[i2] < 0:
                        new[i2] = k2
                        break
                    if i2 + 9 <= nmask:
                        for jj in range(1, 10):
                            if new[i2 + jj] < 0:
                                new[i2 + jj] = k2
                                done = True
                                break
                    if not done:
                        perturb2 >>= 5
                        i2 = (i2 * 5 + 1 + perturb2) & nmask
            for s in range(newsize):
                table[s] = new[s]
            size = newsize
    m = _0
    for s in range(size):
        if table[s] >= 0:
            out[m] = table[s]
            m += 1
    return m


# ====================================================================================================
# mesh queries


@_hot
def _edge_id(M, a, b):
    nv = M[M_INFO][I_NV]
    if a > b:
        a, b = b, a
    if a < 0 or b >= nv or a == b:
        return -1
    key = a * nv + b
    ukey = M[M_UKEY]
    lo, hi = 0, ukey.shape[0]
    while lo < hi:  # np.searchsorted(ukey, key)
        mid = (lo + hi) >> 1
        if ukey[mid] < key:
            lo = mid + 1
        else:
            hi = mid
    if lo < ukey.shape[0] and ukey[lo] == key:
        return lo
    return -1


@_hot
def _in_face(M, kind, a, e, f):
    """Face f is one of point_faces(point)."""
    if kind == VERTEX:
        F = M[M_F]
        return F[f, 0] == a or F[f, 1] == a or F[f, 2] == a
    EF = M[M_EF]
    return EF[e, 0] == f or EF[e, 1] == f


@_hot
def _share(M, k1, a1, e1, k2, a2, e2):
    """point_faces(p) & point_faces(q) is not empty."""
    if k1 == EDGE:
        EF = M[M_EF]
        for s in range(2):
            f = EF[e1, s]
            if f >= 0 and _in_face(M, k2, a2, e2, f):
                return True
        return False
    if k2 == EDGE:
        EF = M[M_EF]
        for s in range(2):
            f = EF[e2, s]
            if f >= 0 and _in_face(M, k1, a1, e1, f):
                return True
        return False
    vfp, vfi = M[M_VFP], M[M_VFI]
    for t in range(vfp[a1], vfp[a1 + 1]):
        if _in_face(M, k2, a2, e2, vfi[t]):
            return True
    return False


@_hot
def _share3(M, k1, a1, e1, k2, a2, e2, k3, a3, e3):
    """point_faces(p) & point_faces(q) & point_faces(r) is not empty."""
    if k1 == EDGE:
        EF = M[M_EF]
        for s in range(2):
            f = EF[e1, s]
            if f >= 0 and _in_face(M, k2, a2, e2, f) and _in_face(M, k3, a3, e3, f):
                return True
        return False
    vfp, vfi = M[M_VFP], M[M_VFI]
    for t in range(vfp[a1], vfp[a1 + 1]):
        f = vfi[t]
        if _in_face(M, k2, a2, e2, f) and _in_face(M, k3, a3, e3, f):
            return True
    return False


@_jit
def _ensure_ring(M, v):
    """mesh.one_ring(v), stored at offset vfp[v] + v; returns False for an empty or degenerate fan."""
    if M[M_RDONE][v]:
        return True
    F, vfp, vfi, CA = M[M_F], M[M_VFP], M[M_VFI], M[M_CA]
    s0, s1 = vfp[v], vfp[v + 1]
    m = s1 - s0
    if m == 0:
        return False
    keys = np.empty(m, np.int64)
    vals = np.empty(m, np.int64)
    fof = np.empty(m, np.int64)
    ang = np.empty(m, np.float64)
    nk = _0
    for t in range(s0, s1):
        f = vfi[t]
        k = 0
        while F[f, k] != v:
            k += 1
        a = F[f, (k + 1) % 3]
        b = F[f, (k + 2) % 3]
        pos = -1
        for q in range(nk):  # dict semantics: a repeated key keeps its place, takes the new value
            if keys[q] == a:
                pos = q
                break
        if pos < 0:
            pos = nk
            keys[nk] = a
            nk += 1
        vals[pos] = b
        fof[pos] = f
        ang[pos] = CA[f, k]
    boundary = False
    w = -1
    for q in range(nk):
        isval = False
        for r in range(nk):
            if vals[r] == keys[q]:
                isval = True
                break
        if not isval:
            if not boundary or keys[q] < w:
                w = keys[q]
            boundary = True
    if not boundary:
        w = keys[0]
        for q in range(1, nk):
            if keys[q] < w:
                w = keys[q]
    off = s0 + v
    sp, fc, phi, rl = M[M_RSP], M[M_RFC], M[M_RPHI], M[M_RLEN]
    angles = np.empty(m, np.float64)
    sp[off] = w
    ns = 1
    nf = _0
    for _ in range(m):
        pos = -1
        for q in range(nk):
            if keys[q] == w:
                pos = q
                break
        if pos < 0:
            break
        fc[off + nf] = fof[pos]
        angles[nf] = ang[pos]
        nf += 1
        w = vals[pos]
        if not boundary and w == sp[off]:
            break
        sp[off + ns] = w
        ns += 1
    # phi = concatenate([0], cumsum(angles))[: len(spokes)], theta = its last entry
    acc = 0.0
    phi[off] = 0.0
    for k in range(nf):
        acc = angles[k] if k == 0 else acc + angles[k]
        if k + 1 < ns:
            phi[off + k + 1] = acc
    theta = acc if nf > 0 else 0.0
    V = M[M_V]
    for k in range(ns):
        d = V[sp[off + k]] - V[v]
        rl[off + k] = math.sqrt(0.0 + np.dot(d, d))  # float(np.linalg.norm(V[w] - V[v]))
    M[M_RNS][v] = ns
    M[M_RNF][v] = nf
    M[M_RTH][v] = theta
    M[M_RBND][v] = 1 if boundary else 0
    M[M_RDONE][v] = 1
    return True


@_jit
def _ensure_edge(M, e, a, b):
    """geometry.edge_unfolding(mesh, a, b) for a < b: ℓ and the unfolded third vertex of each face slot."""
    if M[M_EDONE][e]:
        return
    V, F, EF = M[M_V], M[M_F], M[M_EF]
    xa = V[a]
    ev = V[b] - xa
    ell = math.sqrt(0.0 + np.dot(ev, ev))
    u = ev / ell
    for s in range(2):
        f = EF[e, s]
        if f < 0:
            continue
        c = -1
        k = -1
        for q in range(3):
            w = F[f, q]
            if c < 0 and w != a and w != b:
                c = w
            if k < 0 and w == a:
                k = q
        ccw = F[f, (k + 1) % 3] == b
        d = V[c] - xa
        x = 0.0 + np.dot(d, u)
        r = d - x * u
        y = math.sqrt(0.0 + np.dot(r, r))
        M[M_EX][e, s] = x
        M[M_EY][e, s] = y if ccw else -y
    M[M_EELL][e] = ell
    M[M_EDONE][e] = 1


# ====================================================================================================
# geometry of surface points


@_hot
def _xyz(M, kind, a, b, w0, w1):
    """geometry.point_xyz."""
    V = M[M_V]
    if kind == VERTEX:
        return V[a, 0], V[a, 1], V[a, 2]
    x = 0.0
    y = 0.0
    z = 0.0
    x += w0 * V[a, 0]
    y += w0 * V[a, 1]
    z += w0 * V[a, 2]
    x += w1 * V[b, 0]
    y += w1 * V[b, 1]
    z += w1 * V[b, 2]
    return x, y, z


@_hot
def _unf_coord(M, e, s, a, b, v):
    """2D coordinates of vertex v in the unfolding of edge e (a -> (0, 0), b -> (ℓ, 0)), face slot s."""
    if v == a:
        return 0.0, 0.0
    if v == b:
        return M[M_EELL][e], 0.0
    return M[M_EX][e, s], M[M_EY][e, s]


@_hot
def _unfold(M, e, s, a, b, kind, qa, qb, w0, w1):
    """geometry.unfold_point of point q in face slot s of the unfolding of edge e."""
    x = 0.0
    y = 0.0
    cx, cy = _unf_coord(M, e, s, a, b, qa)
    if kind == VERTEX:
        x += 1.0 * cx
        y += 1.0 * cy
        return x, y
    x += w0 * cx
    y += w0 * cy
    cx, cy = _unf_coord(M, e, s, a, b, qb)
    x += w1 * cx
    y += w1 * cy
    return x, y


@_hot
def _turning(px, py, xx, xy, qx, qy):
    """geometry.turning_angle_2d."""
    d1x, d1y = xx - px, xy - py
    d2x, d2y = qx - xx, qy - xy
    return math.atan2(d1x * d2y - d1y * d2x, d1x * d2x + d1y * d2y)


@_hot
def _edge_slot(M, e, kind, qa, qe):
    """Face slot of min(point_faces(q) & edge faces), or -1."""
    EF = M[M_EF]
    best = -1
    fbest = -1
    for s in range(2):
        f = EF[e, s]
        if f >= 0 and _in_face(M, kind, qa, qe, f) and (fbest < 0 or f < fbest):
            fbest = f
            best = s
    return best


@_hot
def _neighbours_unfolded(M, pa, pb, pe, k1, a1, b1, e1, u1, v1, k3, a3, b3, e3, u3, v3, err):
    """P and Q: the neighbours unfolded around edge point (pa, pb)."""
    if not M[M_EDONE][pe]:
        _ensure_edge(M, pe, pa, pb)
    s1 = _edge_slot(M, pe, k1, a1, e1)
    s3 = _edge_slot(M, pe, k3, a3, e3)
    if s1 < 0 or s3 < 0:
        err[0] = 1
        return 0.0, 0.0, 0.0, 0.0
    px, py = _unfold(M, pe, s1, pa, pb, k1, a1, b1, u1, v1)
    qx, qy = _unfold(M, pe, s3, pa, pb, k3, a3, b3, u3, v3)
    return px, py, qx, qy


@_hot
def _angcoord(M, v, kind, qa, qb, qe, w0, w1, err):
    """geometry.angular_coordinate of point q in the (built) one-ring of v."""
    off = M[M_VFP][v] + v
    ns = M[M_RNS][v]
    sp = M[M_RSP]
    phi = M[M_RPHI]
    if kind == VERTEX:
        for k in range(ns):
            if sp[off + k] == qa:
                return phi[off + k]
    elif qa == v or qb == v:
        w = qb if qa == v else qa
        for k in range(ns):
            if sp[off + k] == w:
                return phi[off + k]
        err[0] = 1
        return 0.0
    nf = M[M_RNF][v]
    fc = M[M_RFC]
    fmin = -1
    jmin = -1
    for j in range(nf):
        f = fc[off + j]
        if _in_face(M, kind, qa, qe, f) and (fmin < 0 or f < fmin):
            fmin = f
            jmin = j
    if fmin < 0:
        err[0] = 1
        return 0.0
    V = M[M_V]
    o0, o1, o2 = V[v, 0], V[v, 1], V[v, 2]
    ws = sp[off + jmin]
    x, y, z = _xyz(M, kind, qa, qb, w0, w1)
    u0, u1, u2 = V[ws, 0] - o0, V[ws, 1] - o1, V[ws, 2] - o2
    d0, d1, d2 = x - o0, y - o1, z - o2
    cx = u1 * d2 - u2 * d1
    cy = u2 * d0 - u0 * d2
    cz = u0 * d1 - u1 * d0
    dot = u0 * d0 + u1 * d1 + u2 * d2
    return phi[off + jmin] + math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), dot)


@_hot
def _kap(M, k1, a1, b1, e1, u1, v1, k2, a2, b2, e2, u2, v2, k3, a3, b3, e3, u3, v3, err):
    """|geodesic_curvature(prev, p, nxt)| for vertex and edge points p."""
    if k2 == EDGE:
        px, py, qx, qy = _neighbours_unfolded(
            M, a2, b2, e2, k1, a1, b1, e1, u1, v1, k3, a3, b3, e3, u3, v3, err
        )
        return abs(_turning(px, py, v2 * M[M_EELL][e2], 0.0, qx, qy))
    v = a2
    if not M[M_RDONE][v] and not _ensure_ring(M, v):
        err[0] = 1
        return 0.0
    ap = _angcoord(M, v, k1, a1, b1, e1, u1, v1, err)
    an = _angcoord(M, v, k3, a3, b3, e3, u3, v3, err)
    th = M[M_RTH][v]
    if not th > 0:
        err[0] = 1
        return 0.0
    if not M[M_RBND][v]:
        left = (ap - an) % th
    else:
        if ap >= an:
            left = ap - an
        else:
            right = an - ap
            left = 2 * math.pi - right
        th = 2 * math.pi
    return abs((2 * math.pi / th) * (th / 2 - left))


# ====================================================================================================
# curve access


@_hot
def _kap_at(M, Pi, Pf, n, closed, i, err):
    """_Run.abs_kappa_at(i)."""
    if not closed and (i == 0 or i == n - 1):
        return 0.0
    h = (i - 1) % n
    j = (i + 1) % n
    return _kap(
        M,
        Pi[h, KIND],
        Pi[h, PA],
        Pi[h, PB],
        Pi[h, PE],
        Pf[h, W0],
        Pf[h, W1],
        Pi[i, KIND],
        Pi[i, PA],
        Pi[i, PB],
        Pi[i, PE],
        Pf[i, W0],
        Pf[i, W1],
        Pi[j, KIND],
        Pi[j, PA],
        Pi[j, PB],
        Pi[j, PE],
        Pf[j, W0],
        Pf[j, W1],
        err,
    )


@_hot
def _total(M, Pi, Pf, n, closed, err):
    """_Run.total()."""
    tot = 0.0
    for i in range(n):
        tot += _kap_at(M, Pi, Pf, n, closed, i, err)
    return tot


@_hot
def _same(Pi, Pf, i, Qi, Qf, j):
    """SurfacePoint equality of row i of (Pi, Pf) and row j of (Qi, Qf)."""
    return (
        Pi[i, KIND] == Qi[j, KIND]
        and Pi[i, PA] == Qi[j, PA]
        and Pi[i, PB] == Qi[j, PB]
        and Pf[i, W0] == Qf[j, W0]
        and Pf[i, W1] == Qf[j, W1]
    )


@_hot
def _share_rows(M, Pi, i, Qi, j):
    return _share(M, Pi[i, KIND], Pi[i, PA], Pi[i, PE], Qi[j, KIND], Qi[j, PA], Qi[j, PE])


@_hot
def _row_xyz(M, Pi, Pf, i):
    return _xyz(M, Pi[i, KIND], Pi[i, PA], Pi[i, PB], Pf[i, W0], Pf[i, W1])


@_hot
def _in_region_row(M, Pi, Pf, i, Qi, Qf, j):
    """_Run.in_region(cp = row i of the curve, sp = row j of (Qi, Qf))."""
    x, y, z = _row_xyz(M, Qi, Qf, j)
    return _dist3(x, y, z, Pf[i, OX], Pf[i, OY], Pf[i, OZ]) <= Pf[i, TT] * (1 + 1e-12)


@_hot
def _set_point(Qi, Qf, j, kind, a, b, e, w0, w1):
    Qi[j, KIND] = kind
    Qi[j, PA] = a
    Qi[j, PB] = b
    Qi[j, PE] = e
    Qf[j, W0] = w0
    Qf[j, W1] = w1


@_hot
def _edge_or_vertex(M, a, b, s, Qi, Qf, j):
    """_Run._edge_or_vertex(a, b, s) written to row j; False for None. NaN s is an error (-1)."""
    bnd = M[M_BND]
    if s <= _EPS_S:
        if bnd[a]:
            return 0
        _set_point(Qi, Qf, j, VERTEX, a, _NONE, _NONE, 1.0, 0.0)
        return 1
    if s >= 1 - _EPS_S:
        if bnd[b]:
            return 0
        _set_point(Qi, Qf, j, VERTEX, b, _NONE, _NONE, 1.0, 0.0)
        return 1
    if not (s >= 0.0 and s <= 1.0):
        return -1  # SurfacePoint.edge would raise
    if a > b:
        a, b, s = b, a, 1.0 - s
    e = _edge_id(M, a, b)
    if e < 0:
        return -1
    _set_point(Qi, Qf, j, EDGE, a, b, e, 1.0 - s, s)
    return 1


@_hot
def _copy_row(Ai, Af, i, Bi, Bf, j):
    """Row i of (Ai, Af) to row j of (Bi, Bf) (explicit loops: no temporaries)."""
    for c in range(NI):
        Bi[j, c] = Ai[i, c]
    for c in range(NF):
        Bf[j, c] = Af[i, c]


@_hot
def _splice(Pi, Pf, n, i0, i1, Ni, Nf, k):
    """pts[i0 : i1 + 1] = k new rows; returns the new length (capacity checked by the caller)."""
    d = k - (i1 - i0 + 1)
    if d > 0:
        for r in range(n - 1, i1, -1):
            _copy_row(Pi, Pf, r, Pi, Pf, r + d)
    elif d < 0:
        for r in range(i1 + 1, n):
            _copy_row(Pi, Pf, r, Pi, Pf, r + d)
    for t in range(k):
        _copy_row(Ni, Nf, t, Pi, Pf, i0 + t)
    return n + d


@_hot
def _delete(Pi, Pf, n, i):
    for r in range(i + 1, n):
        _copy_row(Pi, Pf, r, Pi, Pf, r - 1)
    return n - 1


# ====================================================================================================
# safeguard and tests


@_hot
def _accept(Sf, before, after):
    """_Run.accept."""
    tol = Sf[F_SGTOL] * _pymax(before, 1e-12)
    if after <= before + tol:
        if after > before:
            Sf[F_MLI] = _pymax(Sf[F_MLI], (after - before) / _pymax(before, 1e-12))
        return True
    return False


@_hot
def _tau_test(prm, kappa, kd, inner_angle, has_inner, theta):
    """_Run.tau_test."""
    tau = prm[P_TAU]
    if prm[P_TAUMODE] == 0:
        if kd <= 0.0:
            return kappa > _EPS_KAPPA
        return kappa > kd and kappa - kd > tau * kd
    phi = (theta / 2) * (1 - kd / math.pi)
    if not has_inner:
        inner_angle = (theta / 2) * (1 - kappa / math.pi)
    return inner_angle < phi and (phi - inner_angle) > tau * phi


@_hot
def _window_sum(M, Pi, Pf, n, closed, i, Ri, Rf, nr, Wi, Wf, Wv, err):
    """_Run._sum_window(*_Run.window(i, replacement)): Σ|κ| over p_{i-1}, the replacement and p_{i+1}."""
    m = _0
    nb = _0
    for d in (2, 1):
        j = i - d
        if closed or j >= 0:
            nb += 1
    for _ in range(2 - nb):
        Wv[m] = 0
        m += 1
    for d in (2, 1):
        j = i - d
        if closed or j >= 0:
            jj = j % n
            for c in range(4):
                Wi[m, c] = Pi[jj, c]
            Wf[m, 0] = Pf[jj, W0]
            Wf[m, 1] = Pf[jj, W1]
            Wv[m] = 1
            m += 1
    for t in range(nr):
        for c in range(4):
            Wi[m, c] = Ri[t, c]
        Wf[m, 0] = Rf[t, W0]
        Wf[m, 1] = Rf[t, W1]
        Wv[m] = 1
        m += 1
    na = _0
    for d in (1, 2):
        j = i + d
        if closed or j < n:
            jj = j % n
            for c in range(4):
                Wi[m, c] = Pi[jj, c]
            Wf[m, 0] = Pf[jj, W0]
            Wf[m, 1] = Pf[jj, W1]
            Wv[m] = 1
            m += 1
            na += 1
    for _ in range(2 - na):
        Wv[m] = 0
        m += 1
    left_end = (not closed) and i - 1 == 0
    right_end = (not closed) and i + 1 == n - 1
    total = 0.0
    last = m - 2
    for j in range(1, m - 1):
        if not Wv[j - 1] or not Wv[j + 1] or not Wv[j]:
            continue
        if (j == 1 and left_end) or (j == last and right_end):
            continue
        total += _kap(
            M,
            Wi[j - 1, KIND],
            Wi[j - 1, PA],
            Wi[j - 1, PB],
            Wi[j - 1, PE],
            Wf[j - 1, 0],
            Wf[j - 1, 1],
            Wi[j, KIND],
            Wi[j, PA],
            Wi[j, PB],
            Wi[j, PE],
            Wf[j, 0],
            Wf[j, 1],
            Wi[j + 1, KIND],
            Wi[j + 1, PA],
            Wi[j + 1, PB],
            Wi[j + 1, PE],
            Wf[j + 1, 0],
            Wf[j + 1, 1],
            err,
        )
    return total


@_hot
def _adjacent_ok(M, Pi, Pf, n, i, Ri, Rf, nr):
    """_Run._adjacent_ok(i, replacement)."""
    ia = (i - 1) % n
    ib = (i + 1) % n
    # pairs (prev, R0), (R0, R1), ..., (R_last, next); with nr = 0 the pair (prev, next)
    if nr == 0:
        return not _same(Pi, Pf, ia, Pi, Pf, ib) and _share_rows(M, Pi, ia, Pi, ib)
    if _same(Pi, Pf, ia, Ri, Rf, _0) or not _share_rows(M, Pi, ia, Ri, _0):
        return False
    for t in range(nr - 1):
        if _same(Ri, Rf, t, Ri, Rf, t + 1) or not _share_rows(M, Ri, t, Ri, t + 1):
            return False
    if _same(Ri, Rf, nr - 1, Pi, Pf, ib) or not _share_rows(M, Ri, nr - 1, Pi, ib):
        return False
    return True


@_hot
def _edge_window(prm, Pi, n, closed, i):
    """_Run._edge_window."""
    if prm[P_LEMMA2] == 0:
        return False
    if not closed and (i < 2 or i > n - 3):
        return False
    if n < 5:
        return False
    for d in (-2, -1, 0, 1, 2):
        if Pi[(i + d) % n, KIND] != EDGE:
            return False
    return True


@_hot
def _range_abs(M, Pi, Pf, n, closed, lo, hi, Sc, err):
    """_Run._range_abs(lo, hi): Σ|κ| over lo..hi, for closed curves in the order of the Python set."""
    total = 0.0
    keys, order = Sc[10], Sc[11]
    if closed:
        if hi - lo + 1 < n:
            nk = _0
            for k in range(lo, hi + 1):
                keys[nk] = k % n
                nk += 1
            m = _set_order(keys, nk, order, Sc[16], Sc[17])
            for t in range(m):
                total += _kap_at(M, Pi, Pf, n, closed, order[t], err)
        else:
            for k in range(n):
                total += _kap_at(M, Pi, Pf, n, closed, k, err)
    else:
        for k in range(max(lo, 0), min(hi, n - 1) + 1):
            total += _kap_at(M, Pi, Pf, n, closed, k, err)
    return total


# ====================================================================================================
# relocatePoint for vertex points: getNeighborSets, selectNeighbor, split


@_hot
def _sides(M, Pi, Pf, n, i, v, Ls, Lp, Rs, Rp, err):
    """_Run.get_neighbor_sets_vertex: (theta_l, n_left, theta_r, n_right), sides sorted by psi (stable)."""
    ia = (i - 1) % n
    ib = (i + 1) % n
    ap = _angcoord(M, v, Pi[ia, KIND], Pi[ia, PA], Pi[ia, PB], Pi[ia, PE], Pf[ia, W0], Pf[ia, W1], err)
    an = _angcoord(M, v, Pi[ib, KIND], Pi[ib, PA], Pi[ib, PB], Pi[ib, PE], Pf[ib, W0], Pf[ib, W1], err)
    th = M[M_RTH][v]
    theta_l = (ap - an) % th
    theta_r = th - theta_l
    eps = 1e-12 * th
    off = M[M_VFP][v] + v
    ns = M[M_RNS][v]
    phi = M[M_RPHI]
    nl = _0
    nr = _0
    for k in range(ns):  # the sides hold spoke positions k (the vertex is sp[off + k])
        phw = phi[off + k]
        psi_l = (ap - phw) % th
        psi_r = (phw - ap) % th
        if eps < psi_l and psi_l < theta_l - eps:
            t = nl  # stable insertion by psi
            while t > 0 and Lp[t - 1] > psi_l:
                Ls[t] = Ls[t - 1]
                Lp[t] = Lp[t - 1]
                t -= 1
            Ls[t] = k
            Lp[t] = psi_l
            nl += 1
        elif eps < psi_r and psi_r < theta_r - eps:
            t = nr
            while t > 0 and Rp[t - 1] > psi_r:
                Rs[t] = Rs[t - 1]
                Rp[t] = Rp[t - 1]
                t -= 1
            Rs[t] = k
            Rp[t] = psi_r
            nr += 1
    return theta_l, nl, theta_r, nr


@_hot
def _split_chain(M, v, a, b, theta_s, Ss, Sp, ns, sig):
    """_Run._split_chain: spoke parameters σ_w; False when a denominator is not positive."""
    off = M[M_VFP][v] + v
    rl = M[M_RLEN]
    sth = math.sin(theta_s)
    for t in range(ns):
        r = rl[off + Ss[t]]
        psi = Sp[t]
        den = a * math.sin(psi) + b * math.sin(theta_s - psi)
        if den <= 0 or r <= 0:
            return False
        sig[t] = a * b * sth / den / r
    return True


@_hot
def _chain_pts(M, v, a, b, theta_s, Ss, Sp, ns, sig, lam, X, Y):
    """_Run._chain_points_2d: P', the chain at scale λ, Q' (ns + 2 points)."""
    off = M[M_VFP][v] + v
    rl = M[M_RLEN]
    X[0] = a
    Y[0] = 0.0
    for t in range(ns):
        r = rl[off + Ss[t]]
        psi = Sp[t]
        x = r * math.cos(psi)
        y = r * math.sin(psi)
        s = _pymin(lam * sig[t], 1.0)
        X[t + 1] = s * x
        Y[t + 1] = s * y
    X[ns + 1] = b * math.cos(theta_s)
    Y[ns + 1] = b * math.sin(theta_s)


@_hot
def _chain_length(M, v, a, b, theta_s, Ss, Sp, ns, sig, lam, X, Y):
    _chain_pts(M, v, a, b, theta_s, Ss, Sp, ns, sig, lam, X, Y)
    tot = 0.0
    for k in range(ns + 1):
        tot += _hypot2(X[k + 1] - X[k], Y[k + 1] - Y[k])
    return tot


@_hot
def _chain_turning(M, v, a, b, theta_s, Ss, Sp, ns, sig, lam, X, Y):
    _chain_pts(M, v, a, b, theta_s, Ss, Sp, ns, sig, lam, X, Y)
    tot = 0.0
    for k in range(1, ns + 1):
        tot += abs(_turning(X[k - 1], Y[k - 1], X[k], Y[k], X[k + 1], Y[k + 1]))
    return tot


@_hot
def _apply_split(M, prm, Pi, Pf, St, Sf, closed, i, v, a, b, theta_s, Ss, Sp, ns, sig, guard, Wk, Sc, err):
    """_Run._apply_split; returns the number of points that replaced p_i (0: no split)."""
    X, Y, Ci, Cf = Sc[0], Sc[1], Sc[2], Sc[3]
    n = St[S_N]
    kd = Pf[i, KD]
    step = prm[P_STEP]
    if step == 1 or kd <= 0.0:
        lam = 1.0
    else:
        if _chain_turning(M, v, a, b, theta_s, Ss, Sp, ns, sig, 1.0, X, Y) >= kd:
            lam = 1.0
        else:
            lo, hi = 0.0, 1.0
            for _ in range(_BISECT):
                mid = 0.5 * (lo + hi)
                if _chain_turning(M, v, a, b, theta_s, Ss, Sp, ns, sig, mid, X, Y) > kd:
                    lo = mid
                else:
                    hi = mid
            lam = hi
    if step == 2:
        lam *= prm[P_DAMP]
    elif step == 3:
        lam = _pymin(lam, prm[P_DAMP])
    elif step == 4:
        top = 0.0
        if ns > 0:
            top = sig[0]
            for t in range(1, ns):
                top = _pymax(top, sig[t])
        if top > 0:
            lam = _pymin(lam, prm[P_MAXSTEP] / top)
    off = M[M_VFP][v] + v
    spk = M[M_RSP]
    for _ in range(5):
        nc = _0
        ok = True
        for t in range(ns):
            w = spk[off + Ss[t]]
            s = _pymin(lam * sig[t], 1.0)
            if s <= _EPS_S:
                ok = False
                break
            if v < w:
                r = _edge_or_vertex(M, v, w, s, Ci, Cf, nc)
            else:
                r = _edge_or_vertex(M, w, v, 1.0 - s, Ci, Cf, nc)
            if r < 0:
                err[0] = 1
                return 0
            if r == 0:
                ok = False
                break
            if nc == 0 or not _same(Ci, Cf, nc - 1, Ci, Cf, nc):
                nc += 1
        if ok and nc > 0:
            ok_region = True
            if prm[P_REGION] == 1:
                for t in range(nc):
                    if not _in_region_row(M, Pi, Pf, i, Ci, Cf, t):
                        ok_region = False
                        break
            if ok_region and _adjacent_ok(M, Pi, Pf, n, i, Ci, Cf, nc):
                before, after = 0.0, 0.0
                if guard:
                    # _Run.local_change(i, chain)
                    before = _window_sum(M, Pi, Pf, n, closed, i, Pi[i : i + 1], Pf[i : i + 1], _1, *Wk, err)
                    after = _window_sum(M, Pi, Pf, n, closed, i, Ci, Cf, nc, *Wk, err)
                if _accept(Sf, before, after):
                    for t in range(nc):
                        Ci[t, FIX] = 0
                        for c in (OX, OY, OZ, TT, SX, SY, SZ):
                            Cf[t, c] = Pf[i, c]
                        Cf[t, KD] = kd / nc
                    St[S_N] = _splice(Pi, Pf, n, i, i, Ci, Cf, nc)
                    St[S_SPLITS] += 1
                    return nc
        lam *= 0.5
    return 0


@_hot
def _relocate_vertex(M, prm, Pi, Pf, St, Sf, closed, i, guard, Wk, Sc, err):
    """_Run.relocate_vertex_point."""
    n = St[S_N]
    v = Pi[i, PA]
    if M[M_BND][v]:
        return 0
    if not M[M_RDONE][v] and not _ensure_ring(M, v):
        err[0] = 1
        return 0
    Ls, Lp, Rs, Rp, sigL, sigR = Sc[4], Sc[5], Sc[6], Sc[7], Sc[8], Sc[9]
    theta_l, nl, theta_r, nr = _sides(M, Pi, Pf, n, i, v, Ls, Lp, Rs, Rp, err)
    th = M[M_RTH][v]
    inner = _pymin(theta_l, theta_r)
    kappa = abs((2 * math.pi / th) * (th / 2 - inner))
    if not _tau_test(prm, kappa, Pf[i, KD], inner, _TRUE, th):
        return 0
    adm_l = theta_l < math.pi - _EPS_THETA and nl > 0
    adm_r = theta_r < math.pi - _EPS_THETA and nr > 0
    if not adm_l and not adm_r:
        return 0
    ia = (i - 1) % n
    ib = (i + 1) % n
    V = M[M_V]
    x, y, z = _row_xyz(M, Pi, Pf, ia)
    a = _dist3(x, y, z, V[v, 0], V[v, 1], V[v, 2])
    x, y, z = _row_xyz(M, Pi, Pf, ib)
    b = _dist3(x, y, z, V[v, 0], V[v, 1], V[v, 2])
    ok_l = adm_l and _split_chain(M, v, a, b, theta_l, Ls, Lp, nl, sigL)
    ok_r = adm_r and _split_chain(M, v, a, b, theta_r, Rs, Rp, nr, sigR)
    if not ok_l and not ok_r:
        return 0
    X, Y = Sc[0], Sc[1]
    use_left = ok_l
    if ok_l and ok_r:  # stable sort of the two candidates by chain length at λ = 1
        len_l = _chain_length(M, v, a, b, theta_l, Ls, Lp, nl, sigL, 1.0, X, Y)
        len_r = _chain_length(M, v, a, b, theta_r, Rs, Rp, nr, sigR, 1.0, X, Y)
        use_left = not (len_r < len_l)
    if use_left:
        return _apply_split(
            M, prm, Pi, Pf, St, Sf, closed, i, v, a, b, theta_l, Ls, Lp, nl, sigL, guard, Wk, Sc, err
        )
    return _apply_split(
        M, prm, Pi, Pf, St, Sf, closed, i, v, a, b, theta_r, Rs, Rp, nr, sigR, guard, Wk, Sc, err
    )


# ====================================================================================================
# the compound move through a vertex (critical vertices, fan merges)


@_hot
def _replace_via_vertex(M, prm, Pi, Pf, St, Sf, closed, i0, i1, v, Wk, Sc, Stale, err):
    """_Run.replace_via_vertex(i0, i1, v): returns the number of inserted points, or -1 (None).

    On a rejection after the curve was changed, the changed curve is copied to ``Stale`` (arrays and
    length), because :func:`_merge_fans` examines the second vertex on it (see there)."""
    n = St[S_N]
    bnd = M[M_BND]
    if bnd[v]:
        return -1
    lo, hi = i0 - 1, i1 + 1
    if not closed and (lo < 0 or hi > n - 1):
        return -1
    jl = lo % n
    jh = hi % n
    if (Pi[jl, KIND] == VERTEX and Pi[jl, PA] == v) or (Pi[jh, KIND] == VERTEX and Pi[jh, PA] == v):
        return -1
    if not _share(M, Pi[jl, KIND], Pi[jl, PA], Pi[jl, PE], VERTEX, v, _NONE):
        return -1
    if not _share(M, Pi[jh, KIND], Pi[jh, PA], Pi[jh, PE], VERTEX, v, _NONE):
        return -1
    if i1 >= n or i0 >= n or i0 < 0:
        err[0] = 1  # list slicing beyond the end: leave it to the reference
        return -1
    # save what a rejection restores: the rows i0..i1 (the rest of the list is untouched), stats, mli
    L = i1 - i0 + 1
    Bi, Bf = Sc[18], Sc[19]
    for t in range(L):
        _copy_row(Pi, Pf, i0 + t, Bi, Bf, t)
    st_moves, st_splits, st_merges, st_dels = St[S_MOVES], St[S_SPLITS], St[S_MERGES], St[S_DELS]
    mli_save = Sf[F_MLI]
    before = _range_abs(M, Pi, Pf, n, closed, lo - 1, hi + 1, Sc, err)
    # keep = copy of pts[i0] merged with pts[i0+1 .. i1]: T = first max, origin of it, κ_d summed, fixed any
    best = _0
    for t in range(1, L):
        if Bf[t, TT] > Bf[best, TT]:
            best = t
    kdsum = 0.0
    fixed = _0
    for t in range(L):
        kdsum += Bf[t, KD]
        if Bi[t, FIX]:
            fixed = 1
    Ki = Sc[12]
    Kf = Sc[13]
    _copy_row(Bi, Bf, _0, Ki, Kf, _0)
    Kf[0, OX] = Bf[best, OX]
    Kf[0, OY] = Bf[best, OY]
    Kf[0, OZ] = Bf[best, OZ]
    Kf[0, TT] = Bf[best, TT]
    Kf[0, KD] = kdsum
    Ki[0, FIX] = fixed
    _set_point(Ki, Kf, _0, VERTEX, v, _NONE, _NONE, 1.0, 0.0)
    St[S_N] = _splice(Pi, Pf, n, i0, i1, Ki, Kf, _1)
    inserted = _relocate_vertex(M, prm, Pi, Pf, St, Sf, closed, i0, _FALSE, Wk, Sc, err)
    if inserted == 0:
        inserted = 1
    n2 = St[S_N]
    after = _range_abs(M, Pi, Pf, n2, closed, lo - 1, i0 + inserted + 1, Sc, err)
    inside = True
    for t in range(i0, i0 + inserted):
        if not _in_region_row(M, Pi, Pf, t, Pi, Pf, t):
            inside = False
            break
    if inside and _accept(Sf, before, after):
        if i1 > i0:
            St[S_MERGES] += 1
        return inserted
    # rejected: remember the changed list for _merge_fans, then restore
    SPi, SPf, Sn = Stale[0], Stale[1], Stale[2]
    if SPi.shape[0] >= n2:
        for t in range(n2):
            _copy_row(Pi, Pf, t, SPi, SPf, t)
        Sn[0] = n2
    else:
        Sn[0] = -1  # no room: _merge_fans falls back if it needs the stale list
    St[S_N] = _splice(Pi, Pf, n2, i0, i0 + inserted - 1, Bi, Bf, L)
    St[S_MOVES], St[S_SPLITS], St[S_MERGES], St[S_DELS] = st_moves, st_splits, st_merges, st_dels
    Sf[F_MLI] = mli_save
    return -1


# ====================================================================================================
# relocatePoint for edge points


@_hot
def _desired_crossing(px, py, qx, qy, ell, s, s_end, kd):
    """lawonn2014._desired_crossing; returns (found, u)."""
    beta = math.pi - kd
    sb = math.sin(beta)
    if sb <= 1e-12:
        return False, 0.0
    dx, dy = qx - px, qy - py
    L = _hypot2(dx, dy)
    if L <= 0:
        return False, 0.0
    mx, my = 0.5 * (px + qx), 0.5 * (py + qy)
    nx, ny = -dy / L, dx / L
    X0 = s * ell
    side = 1.0 if nx * (X0 - mx) + ny * (0.0 - my) >= 0 else -1.0
    g = 0.5 * L * math.cos(beta) / sb
    cx, cy = mx + side * nx * g, my + side * ny * g
    R = 0.5 * L / sb
    disc = R * R - cy * cy
    if disc < 0:
        return False, 0.0
    if s <= s_end:
        lo, hi = s, s_end
    else:
        lo, hi = s_end, s
    tol = 1e-12
    found = False
    best = 0.0
    for k in range(2):
        x = cx - math.sqrt(disc) if k == 0 else cx + math.sqrt(disc)
        u = x / ell
        if lo - tol <= u and u <= hi + tol:
            u = _pymin(_pymax(u, lo), hi)
            if not found or abs(u - s) < abs(best - s):
                best = u
                found = True
    return found, best


@_hot
def _kap_on_edge(px, py, qx, qy, u, ell):
    return abs(_turning(px, py, u * ell, 0.0, qx, qy))


@_hot
def _relocate_edge(M, prm, Pi, Pf, St, Sf, closed, i, Wk, Sc, Stale, err):
    """_Run.relocate_edge_point."""
    n = St[S_N]
    ia = (i - 1) % n
    ib = (i + 1) % n
    a, b, e = Pi[i, PA], Pi[i, PB], Pi[i, PE]
    px, py, qx, qy = _neighbours_unfolded(
        M,
        a,
        b,
        e,
        Pi[ia, KIND],
        Pi[ia, PA],
        Pi[ia, PB],
        Pi[ia, PE],
        Pf[ia, W0],
        Pf[ia, W1],
        Pi[ib, KIND],
        Pi[ib, PA],
        Pi[ib, PB],
        Pi[ib, PE],
        Pf[ib, W0],
        Pf[ib, W1],
        err,
    )
    ell = M[M_EELL][e]
    s = Pf[i, W1]
    kappa = abs(_turning(px, py, s * ell, 0.0, qx, qy))
    kd = Pf[i, KD]
    if not _tau_test(prm, kappa, kd, 0.0, _FALSE, 2 * math.pi):
        return 0
    if abs(py) <= 1e-15 * ell:
        s_q = px / ell
    elif abs(qy) <= 1e-15 * ell:
        s_q = qx / ell
    elif py * qy < 0:
        s_q = (px * qy - qx * py) / ((qy - py) * ell)
    else:
        return 0
    s_end = _pymin(_pymax(s_q, 0.0), 1.0)
    if s_end == s:
        return 0
    step = prm[P_STEP]
    if step == 1 or kd <= 0.0 or _kap_on_edge(px, py, qx, qy, s_end, ell) >= kd:
        s_star = s_end
    else:
        found, s_star = _desired_crossing(px, py, qx, qy, ell, s, s_end, kd)
        if not found or abs(_kap_on_edge(px, py, qx, qy, s_star, ell) - kd) > 1e-9 * _pymax(kd, 1.0):
            lo, hi = s, s_end
            for _ in range(_BISECT):
                mid = 0.5 * (lo + hi)
                if _kap_on_edge(px, py, qx, qy, mid, ell) > kd:
                    lo = mid
                else:
                    hi = mid
            s_star = hi
    lam = 1.0
    if step == 2:
        lam = prm[P_DAMP]
    elif step == 3 and abs(s_star - s) > prm[P_DAMP] * abs(s_end - s):
        lam = prm[P_DAMP] * abs(s_end - s) / abs(s_star - s)
    elif step == 4 and abs(s_star - s) > prm[P_MAXSTEP]:
        lam = prm[P_MAXSTEP] / abs(s_star - s)
    Ni, Nf = Sc[14], Sc[15]
    freeze = prm[P_REGION] == 1
    for _ in range(11):
        s_new = s + lam * (s_star - s)
        r = _edge_or_vertex(M, a, b, s_new, Ni, Nf, _0)
        if r < 0:
            err[0] = 1
            return 0
        if r == 1 and Ni[0, KIND] == VERTEX:
            if not freeze or _in_region_row(M, Pi, Pf, i, Ni, Nf, _0):
                done = _replace_via_vertex(
                    M, prm, Pi, Pf, St, Sf, closed, i, i, Ni[0, PA], Wk, Sc, Stale, err
                )
                if done >= 0:
                    St[S_MOVES] += 1
                    return done
            lam *= 0.5
            continue
        if r == 1 and not _same(Ni, Nf, _0, Pi, Pf, i):
            ok_region = not freeze or _in_region_row(M, Pi, Pf, i, Ni, Nf, _0)
            if ok_region and _adjacent_ok(M, Pi, Pf, n, i, Ni, Nf, _1):
                ok = _edge_window(prm, Pi, n, closed, i)
                if not ok:
                    before = _window_sum(M, Pi, Pf, n, closed, i, Pi[i : i + 1], Pf[i : i + 1], _1, *Wk, err)
                    after = _window_sum(M, Pi, Pf, n, closed, i, Ni, Nf, _1, *Wk, err)
                    ok = _accept(Sf, before, after)
                if ok:
                    Pi[i, KIND] = Ni[0, KIND]
                    Pi[i, PA] = Ni[0, PA]
                    Pi[i, PB] = Ni[0, PB]
                    Pi[i, PE] = Ni[0, PE]
                    Pf[i, W0] = Nf[0, W0]
                    Pf[i, W1] = Nf[0, W1]
                    St[S_MOVES] += 1
                    return 1
        lam *= 0.5
    return 0


# ====================================================================================================
# redundancy, the sweep and handleCriticalVertices


@_hot
def _redundant(M, Pi, Pf, n, closed, i):
    """_Run.redundant."""
    if (closed and n <= 3) or (not closed and n <= 2):
        return False
    a = (i - 1) % n
    b = (i + 1) % n
    if not closed and (i == 0 or i == n - 1):
        return False
    if not _share3(
        M,
        Pi[a, KIND],
        Pi[a, PA],
        Pi[a, PE],
        Pi[b, KIND],
        Pi[b, PA],
        Pi[b, PE],
        Pi[i, KIND],
        Pi[i, PA],
        Pi[i, PE],
    ):
        return False
    return not _same(Pi, Pf, a, Pi, Pf, b)


@_hot
def _try_delete(M, prm, Pi, Pf, St, Sf, closed, i, Wk, Sc, err):
    """_Run.try_delete."""
    n = St[S_N]
    if not _tau_test(prm, _kap_at(M, Pi, Pf, n, closed, i, err), Pf[i, KD], 0.0, _FALSE, 2 * math.pi):
        return False
    before = _window_sum(M, Pi, Pf, n, closed, i, Pi[i : i + 1], Pf[i : i + 1], _1, *Wk, err)
    after = _window_sum(M, Pi, Pf, n, closed, i, Sc[14], Sc[15], _0, *Wk, err)
    if not _accept(Sf, before, after):
        return False
    a = (i - 1) % n
    b = (i + 1) % n
    kd = Pf[i, KD]
    nfree = (0 if Pi[a, FIX] else 1) + (0 if Pi[b, FIX] else 1)
    if not Pi[a, FIX]:
        Pf[a, KD] += kd / nfree
    if not Pi[b, FIX]:
        Pf[b, KD] += kd / nfree
    St[S_N] = _delete(Pi, Pf, n, i)
    St[S_DELS] += 1
    return True


@_hot
def _snap(M, Pi, Pf, n):
    """(H1) _Run._snap."""
    bnd = M[M_BND]
    for i in range(n):
        if Pi[i, KIND] == EDGE:
            s = Pf[i, W1]
            if s <= _EPS_S and not bnd[Pi[i, PA]]:
                _set_point(Pi, Pf, i, VERTEX, Pi[i, PA], _NONE, _NONE, 1.0, 0.0)
            elif s >= 1 - _EPS_S and not bnd[Pi[i, PB]]:
                _set_point(Pi, Pf, i, VERTEX, Pi[i, PB], _NONE, _NONE, 1.0, 0.0)


@_hot
def _merge_duplicates(Pi, Pf, St, closed):
    """(H2) _Run._merge_duplicates."""
    i = _0
    while St[S_N] > (3 if closed else 2) and i < St[S_N]:
        n = St[S_N]
        j = (i + 1) % n if closed else i + 1
        if j >= n or j == i:
            break
        if _same(Pi, Pf, i, Pi, Pf, j):
            if Pi[j, FIX]:
                keep, drop = j, i
            else:
                keep, drop = i, j
            # _merge_into(keep, [drop]): T first max, origin of it, κ_d sum, fixed any
            if Pf[drop, TT] > Pf[keep, TT]:
                Pf[keep, OX] = Pf[drop, OX]
                Pf[keep, OY] = Pf[drop, OY]
                Pf[keep, OZ] = Pf[drop, OZ]
                Pf[keep, TT] = Pf[drop, TT]
            Pf[keep, KD] = 0.0 + Pf[keep, KD] + Pf[drop, KD]
            if Pi[drop, FIX]:
                Pi[keep, FIX] = 1
            St[S_N] = _delete(Pi, Pf, n, drop)
            St[S_MERGES] += 1
            continue
        i += 1


@_hot
def _remove_hairpins(M, prm, Pi, Pf, St, closed, err):
    """(H2b) _Run._remove_hairpins."""
    i = _0
    while True:
        n = St[S_N]
        if n < (5 if closed else 3) or i >= n:
            return
        if (not closed and (i == 0 or i == n - 1)) or Pi[i, FIX]:
            i += 1
            continue
        a = (i - 1) % n
        b = (i + 1) % n
        if not _same(Pi, Pf, a, Pi, Pf, b) or not _tau_test(
            prm, _kap_at(M, Pi, Pf, n, closed, i, err), Pf[i, KD], 0.0, _FALSE, 2 * math.pi
        ):
            i += 1
            continue
        kd = Pf[a, KD] + Pf[i, KD] + Pf[b, KD]
        # _merge_into(keep=a, [b]): T first max, origin of it, fixed any; then κ_d of all three
        if Pf[b, TT] > Pf[a, TT]:
            Pf[a, OX] = Pf[b, OX]
            Pf[a, OY] = Pf[b, OY]
            Pf[a, OZ] = Pf[b, OZ]
            Pf[a, TT] = Pf[b, TT]
        if Pi[b, FIX]:
            Pi[a, FIX] = 1
        Pf[a, KD] = kd
        if b > i:
            n = _delete(Pi, Pf, n, b)
            n = _delete(Pi, Pf, n, i)
        else:
            n = _delete(Pi, Pf, n, i)
            n = _delete(Pi, Pf, n, b)
        St[S_N] = n
        St[S_DELS] += 1
        St[S_MERGES] += 1
        i = max(min(a, n - 1) - 1, 0)


@_hot
def _pyidx(k, qn, err):
    """Python list indexing of a list of length qn: negative from the end; beyond the end an error."""
    if k < 0:
        k += qn
    if k < 0 or k >= qn:
        err[0] = 1
        return 0
    return k


@_hot
def _fan_examine(M, prm, Pi, Pf, St, Sf, closed, Qi, Qf, qn, n, i, v, Wk, Sc, Stale, err):
    """One vertex v of _Run._merge_fans at index i, reading the curve from (Qi, Qf) of length qn with the
    loop's length n (the same arrays as the curve except after a rejected merge, see _merge_fans).
    Returns 1 (merged: break), 0 (go on), -1 (rejected after changing the curve)."""

    if M[M_BND][v]:
        return 0
    if i > 0 or closed:
        ip = _pyidx(i - 1, qn, err)
        if err[0]:
            return 0
        if Qi[ip, KIND] == EDGE and (Qi[ip, PA] == v or Qi[ip, PB] == v) and not Qi[ip, FIX]:
            if i > 0:
                return 0
    j = i
    r0 = i
    while j < n:
        jj = _pyidx(j, qn, err)
        if err[0]:
            return 0
        if Qi[jj, KIND] == EDGE and (Qi[jj, PA] == v or Qi[jj, PB] == v) and not Qi[jj, FIX]:
            j += 1
        else:
            break
    run_len_n = j - r0
    if run_len_n == 0:
        return 0
    r1 = j - 1
    wants = False
    for k in range(r0, r1 + 1):
        kk = _pyidx(k, qn, err)
        if err[0]:
            return 0
        if _tau_test(prm, _kap_at(M, Qi, Qf, qn, closed, kk, err), Qf[kk, KD], 0.0, _FALSE, 2 * math.pi):
            wants = True
            break
    if not wants:
        return 0
    ia = r0 - 1
    ib = r1 + 1
    if not closed and (ia < 0 or ib >= n):
        return 0
    if closed and run_len_n >= n - 1:
        return 0
    ia %= n
    ib %= n
    ja = _pyidx(ia, qn, err)
    jb = _pyidx(ib, qn, err)
    if err[0]:
        return 0
    if (Qi[ja, KIND] == VERTEX and Qi[ja, PA] == v) or (Qi[jb, KIND] == VERTEX and Qi[jb, PA] == v):
        return 0
    if not _share(M, Qi[ja, KIND], Qi[ja, PA], Qi[ja, PE], VERTEX, v, _NONE):
        return 0
    if not _share(M, Qi[jb, KIND], Qi[jb, PA], Qi[jb, PE], VERTEX, v, _NONE):
        return 0
    # run length along prev -> run -> next, and via v
    x0, y0, z0 = _row_xyz(M, Qi, Qf, ja)
    px, py, pz = x0, y0, z0
    run_len = 0.0
    for k in range(r0, r1 + 1):
        kk = _pyidx(k, qn, err)
        if err[0]:
            return 0
        x, y, z = _row_xyz(M, Qi, Qf, kk)
        run_len += _dist3(px, py, pz, x, y, z)
        px, py, pz = x, y, z
    x, y, z = _row_xyz(M, Qi, Qf, jb)
    run_len += _dist3(px, py, pz, x, y, z)
    V = M[M_V]
    via_v = _dist3(V[v, 0], V[v, 1], V[v, 2], x0, y0, z0) + _dist3(x, y, z, V[v, 0], V[v, 1], V[v, 2])
    if via_v >= run_len:
        return 0
    Sn = Stale[2]
    Sn[0] = 0
    done = _replace_via_vertex(M, prm, Pi, Pf, St, Sf, closed, r0, r1, v, Wk, Sc, Stale, err)
    if done >= 0:
        return 1
    return -1 if Sn[0] != 0 else 0


@_hot
def _merge_fans(M, prm, Pi, Pf, St, Sf, closed, Wk, Sc, Stale, err, grow):
    """(H3) _Run._merge_fans.

    The reference binds ``pts = self.pts`` and ``n`` once per index i. A rejected replace_via_vertex changes
    that list in place before it rebinds ``self.pts`` to a restored copy, so when the first vertex of an
    edge point was rejected, the second vertex is examined on the changed list (with the old n), while a
    merge it finds is applied to the restored curve. This is reproduced here with the stale copy."""
    i = _0
    while i < St[S_N]:
        n = St[S_N]
        if Pi.shape[0] < n + grow:
            return False
        if Pi[i, KIND] != EDGE or Pi[i, FIX]:
            i += 1
            continue
        va, vb = Pi[i, PA], Pi[i, PB]
        r = _fan_examine(M, prm, Pi, Pf, St, Sf, closed, Pi, Pf, n, n, i, va, Wk, Sc, Stale, err)
        if err[0]:
            return True
        if r == 0:
            r = _fan_examine(M, prm, Pi, Pf, St, Sf, closed, Pi, Pf, n, n, i, vb, Wk, Sc, Stale, err)
        elif r == -1:
            SPi, SPf, Sn, Qi, Qf = Stale
            qn = Sn[0]
            if qn < 0:
                err[0] = 1
                return True
            for t in range(qn):  # the second examination may overwrite the stale copy: work on another
                _copy_row(SPi, SPf, t, Qi, Qf, t)
            r = _fan_examine(M, prm, Pi, Pf, St, Sf, closed, Qi, Qf, qn, n, i, vb, Wk, Sc, Stale, err)
        if err[0]:
            return True
        i += 1
    return True


@_hot
def _remove_redundant(M, prm, Pi, Pf, St, Sf, closed, Wk, Sc, err):
    """(H4) _Run._remove_redundant."""
    i = _0
    while i < St[S_N]:
        n = St[S_N]
        if not Pi[i, FIX] and _redundant(M, Pi, Pf, n, closed, i):
            if _try_delete(M, prm, Pi, Pf, St, Sf, closed, i, Wk, Sc, err):
                i = max(i - 1, 0)
                continue
        i += 1


@_hot
def _validate(M, Pi, Pf, n, closed):
    """(H5) _Run._validate: False where the reference raises."""
    for k in range(n if closed else n - 1):
        j = (k + 1) % n
        if _same(Pi, Pf, k, Pi, Pf, j) or not _share_rows(M, Pi, k, Pi, j):
            return False
    return True


@_jit
def _desired_length_weighted(M, prm, Pi, Pf, n, closed):
    """_Run.compute_desired_angles for desired="length_weighted" (numpy positions, BLAS norms)."""
    t, K0, L0 = prm[P_T], prm[P_K0], prm[P_L0]
    dens = t * K0 / L0 if L0 > 0 else 0.0
    V = M[M_V]
    X = np.empty((n, 3))
    for i in range(n):
        a = Pi[i, PA]
        if Pi[i, KIND] == VERTEX:
            X[i] = V[a]
        else:
            X[i] = Pf[i, W0] * V[a] + Pf[i, W1] * V[Pi[i, PB]]
    for i in range(n):
        if Pi[i, FIX]:
            Pf[i, KD] = 0.0
            continue
        ia = (i - 1) % n if (i > 0 or closed) else i
        ib = (i + 1) % n if (i < n - 1 or closed) else i
        d1 = X[i] - X[ia]
        d2 = X[ib] - X[i]
        Pf[i, KD] = dens * 0.5 * (math.sqrt(0.0 + np.dot(d1, d1)) + math.sqrt(0.0 + np.dot(d2, d2)))


@_hot
def _max_disp(M, Pi, Pf, n):
    d = 0.0
    for i in range(n):
        x, y, z = _row_xyz(M, Pi, Pf, i)
        d = _pymax(d, _dist3(x, y, z, Pf[i, SX], Pf[i, SY], Pf[i, SZ]))
    return d


@_jit
def _scratch(maxdeg, cap):
    """Work arrays sized for one chain (at most maxdeg points) and the local windows."""
    m = maxdeg + 8
    X = np.empty(m + 2)
    Y = np.empty(m + 2)
    Ci = np.zeros((m, NI), np.int64)
    Cf = np.zeros((m, NF))
    Ls = np.empty(m, np.int64)
    Lp = np.empty(m)
    Rs = np.empty(m, np.int64)
    Rp = np.empty(m)
    sigL = np.empty(m)
    sigR = np.empty(m)
    keys = np.empty(cap + 8, np.int64)
    order = np.empty(cap + 8, np.int64)
    Ki = np.zeros((1, NI), np.int64)
    Kf = np.zeros((1, NF))
    Ni = np.zeros((1, NI), np.int64)
    Nf = np.zeros((1, NF))
    tsize = 8
    while tsize <= 4 * (cap + 8):
        tsize <<= 1
    table = np.empty(tsize, np.int64)  # set-order emulation
    new = np.empty(tsize, np.int64)
    Bi = np.zeros((cap, NI), np.int64)  # rows saved by _replace_via_vertex
    Bf = np.zeros((cap, NF))
    return (X, Y, Ci, Cf, Ls, Lp, Rs, Rp, sigL, sigR, keys, order, Ki, Kf, Ni, Nf, table, new, Bi, Bf)


@_hot
def _restore(Pi, Pf, St, Sf, Sv):
    """_Run._restore(saved)."""
    Spi, Spf, Sst, Smli = Sv
    n = Sst[S_N]
    for i in range(n):
        _copy_row(Spi, Spf, i, Pi, Pf, i)
    for k in range(N_ST):
        St[k] = Sst[k]
    Sf[F_MLI] = Smli[0]


@_jit
def _buffers(maxdeg, Pi, Pf):
    m = maxdeg + 8
    Wk = (np.zeros((m + 8, NI), np.int64), np.zeros((m + 8, 2)), np.zeros(m + 8, np.int8))
    Stale = (
        np.zeros_like(Pi),
        np.zeros_like(Pf),
        np.zeros(1, np.int64),
        np.zeros_like(Pi),
        np.zeros_like(Pf),
    )
    return _scratch(maxdeg, Pi.shape[0]), Wk, Stale


@_jit
def run(M, prm, Pi, Pf, St, Sf, it0, it1, H):
    """Iterations it0..it1 of _Run.execute on the curve (Pi, Pf) with state St, Sf.

    Returns ``(Pi, Pf, status)``; the arrays are new ones when the curve outgrew them. History rows
    ``H[it - it0 + 1] = (K, n, moves, splits, merges, deletions, max displacement)`` (H has it1 − it0 + 2 rows,
    so a caller can run a long budget in chunks); St[S_REASON] holds the stop
    reason (R_MAX if none), St[S_ITERS] the completed iterations.

    The body of the reference's loop is written out here rather than in callees: numba links every callee
    into its caller and optimises the result again, so each level of calls repeats the compile work below it.
    """
    closed = prm[P_CLOSED] != 0
    maxdeg = M[M_INFO][I_MAXDEG]
    grow = maxdeg + 4
    err = np.zeros(1, np.int64)
    Sc, Wk, Stale = _buffers(maxdeg, Pi, Pf)
    move_tol = prm[P_SGTOL]
    for it in range(it0, it1 + 1):
        if prm[P_DESIRED] == 1:
            _desired_length_weighted(M, prm, Pi, Pf, St[S_N], closed)
        # saved = the curve and bookkeeping at the start of the iteration
        n = St[S_N]
        Sv = (Pi[:n].copy(), Pf[:n].copy(), St.copy(), np.array([Sf[F_MLI]]))
        while True:  # redone from `saved` on bigger arrays when the curve outgrows them (deterministic)
            need_room = False
            reason = R_NONE
            K = 0.0
            for _attempt in range(2):
                n = St[S_N]
                for i in range(n):
                    x, y, z = _row_xyz(M, Pi, Pf, i)
                    Pf[i, SX] = x
                    Pf[i, SY] = y
                    Pf[i, SZ] = z
                # the sweep (_Run.sweep_sequential)
                i = _0
                while i < St[S_N]:
                    n = St[S_N]
                    if Pi.shape[0] < n + grow:
                        need_room = True
                        break
                    if Pi[i, FIX] or n < 3:
                        i += 1
                        continue
                    if _redundant(M, Pi, Pf, n, closed, i):
                        if _try_delete(M, prm, Pi, Pf, St, Sf, closed, i, Wk, Sc, err):
                            i = max(i - 1, 0)
                            continue
                    # relocatePoint
                    if Pi[i, KIND] == EDGE:
                        inserted = _relocate_edge(M, prm, Pi, Pf, St, Sf, closed, i, Wk, Sc, Stale, err)
                    else:
                        inserted = _relocate_vertex(M, prm, Pi, Pf, St, Sf, closed, i, _TRUE, Wk, Sc, err)
                    if err[0]:
                        break
                    i += max(inserted, 1)
                if need_room or err[0]:
                    break
                # testAbortCriteria
                n = St[S_N]
                reason = R_NONE
                if prm[P_REGION] == 0:
                    for i in range(n):
                        if not _in_region_row(M, Pi, Pf, i, Pi, Pf, i):
                            reason = R_REGION
                            break
                if reason == R_NONE:
                    K = _total(M, Pi, Pf, n, closed, err)
                    band = prm[P_TAU] if prm[P_BAND] == 0 else 0.0
                    if K <= (1 + band) * prm[P_T] * prm[P_K0] + 1e-12:
                        reason = R_TARGET
                    else:
                        St[S_STALLED] = St[S_STALLED] + 1 if K >= Sf[F_KPREV] - 1e-6 * prm[P_K0] else 0
                        if St[S_STALLED] >= prm[P_PATIENCE]:
                            reason = R_STALL
                if reason == R_REGION:
                    break
                # handleCriticalVertices
                _snap(M, Pi, Pf, St[S_N])
                _merge_duplicates(Pi, Pf, St, closed)
                _remove_hairpins(M, prm, Pi, Pf, St, closed, err)
                if not _merge_fans(M, prm, Pi, Pf, St, Sf, closed, Wk, Sc, Stale, err, grow):
                    need_room = True
                    break
                if err[0]:
                    break
                _remove_redundant(M, prm, Pi, Pf, St, Sf, closed, Wk, Sc, err)
                if not _validate(M, Pi, Pf, St[S_N], closed):
                    err[0] = 1
                if err[0]:
                    break
                K = _total(M, Pi, Pf, St[S_N], closed, err)
                if K <= Sf[F_KPREV] * (1 + prm[P_GROWTH]) + 1e-12:
                    break
                # undo the iteration and redo it once with the strict per-move tolerance
                _restore(Pi, Pf, St, Sf, Sv)
                reason = R_GROWTH
                Sf[F_SGTOL] = _pymin(move_tol, prm[P_GROWTH])
            Sf[F_SGTOL] = move_tol
            if not need_room:
                break
            cap = 2 * Pi.shape[0] + 4 * grow
            Pi = np.zeros((cap, NI), np.int64)
            Pf = np.zeros((cap, NF))
            _restore(Pi, Pf, St, Sf, Sv)
            Sc, Wk, Stale = _buffers(maxdeg, Pi, Pf)
        if err[0]:
            return Pi, Pf, STATUS_FALLBACK
        if reason == R_REGION or reason == R_GROWTH:
            _restore(Pi, Pf, St, Sf, Sv)
            St[S_REASON] = reason
            return Pi, Pf, STATUS_STOP
        St[S_ITERS] = it
        Sf[F_KPREV] = K
        n = St[S_N]
        H[it - it0 + 1, 0] = K
        H[it - it0 + 1, 1] = n
        H[it - it0 + 1, 2] = St[S_MOVES]
        H[it - it0 + 1, 3] = St[S_SPLITS]
        H[it - it0 + 1, 4] = St[S_MERGES]
        H[it - it0 + 1, 5] = St[S_DELS]
        H[it - it0 + 1, 6] = _max_disp(M, Pi, Pf, n)
        if reason != R_NONE:
            St[S_REASON] = reason
            return Pi, Pf, STATUS_STOP
    return Pi, Pf, STATUS_OK


@_jit
def total(M, Pi, Pf, n, closed):
    """Σ|κ| of the curve (_Run.total); NaN where the reference would raise."""
    err = np.zeros(1, np.int64)
    K = _total(M, Pi, Pf, n, closed, err)
    return np.nan if err[0] else K


# ====================================================================================================
# computeAllowableRegion


@_jit
def allowable_radii(indptr, indices, V, src, X, k):
    """``CurveSmoother.allowable_radius`` for many points at once: for point p, the largest distance from
    ``X[p]`` to the vertices within ``k`` edge hops of its vertices ``src[p]`` (-1 padded), by a breadth-first
    search (the union of the k-rings of a point's vertices is the k-ring of the set). The distances are
    formed as ``np.linalg.norm(V[ring] - x, axis=1)`` forms them: ``sqrt((dx² + dy²) + dz²)``."""
    nv = V.shape[0]
    npts = src.shape[0]
    mark = np.zeros(nv, np.int64)
    queue = np.empty(nv, np.int64)
    out = np.empty(npts)
    for p in range(npts):
        stamp = p + 1
        qt = 0
        for c in range(src.shape[1]):
            s = src[p, c]
            if s >= 0 and mark[s] != stamp:
                mark[s] = stamp
                queue[qt] = s
                qt += 1
        qh = 0
        for _ in range(k):
            if qh == qt:
                break
            level_end = qt
            while qh < level_end:
                u = queue[qh]
                qh += 1
                for t in range(indptr[u], indptr[u + 1]):
                    w = indices[t]
                    if mark[w] != stamp:
                        mark[w] = stamp
                        queue[qt] = w
                        qt += 1
        r = 0.0
        x0, x1, x2 = X[p, 0], X[p, 1], X[p, 2]
        for q in range(qt):
            w = queue[q]
            d0 = V[w, 0] - x0
            d1 = V[w, 1] - x1
            d2 = V[w, 2] - x2
            d = math.sqrt((d0 * d0 + d1 * d1) + d2 * d2)
            if q == 0 or d > r:
                r = d
        out[p] = r
    return out


@_jit
def initial_state(M, Pi, Pf, n, closed, t, desired, pin):
    """``pin[i]`` = 1 holds point i (``pinned=``) like an end point.

    _Run.initialize on the arrays (point kinds, weights and radii set): origins, fixed end points, κ⁰,
    K0 and the desired curvatures (per point t·|κ⁰_i|, uniform t·K0/N_free; length-weighted ones are set at
    the start of every iteration). Returns K0, or NaN where the reference would raise."""
    err = np.zeros(1, np.int64)
    for i in range(n):
        x, y, z = _row_xyz(M, Pi, Pf, i)
        Pf[i, OX] = x
        Pf[i, OY] = y
        Pf[i, OZ] = z
        Pi[i, FIX] = 0
        Pf[i, KD] = 0.0
    if not closed:
        Pi[0, FIX] = 1
        Pi[n - 1, FIX] = 1
    for i in range(n):
        if pin[i]:
            Pi[i, FIX] = 1
    kap = np.empty(n)
    K0 = 0.0
    for i in range(n):
        kap[i] = _kap_at(M, Pi, Pf, n, closed, i, err)
        K0 += kap[i]
    if err[0]:
        return np.nan
    if desired == 0:
        for i in range(n):
            Pf[i, KD] = t * kap[i]
    elif desired == 2:
        nfree = 0
        for i in range(n):
            if not Pi[i, FIX]:
                nfree += 1
        if nfree == 0:
            nfree = 1
        for i in range(n):
            Pf[i, KD] = 0.0 if Pi[i, FIX] else t * K0 / nfree
    return K0
