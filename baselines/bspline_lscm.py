"""B-spline least-squares fitting in an LSCM parameterisation (the paper's comparison method).

The source (dissertation Sec. 3.2.9.3) emulates Hofer & Pottmann's splines in manifolds by a global surface
parameterisation (least-squares conformal maps), a least-squares fit of a cubic B-spline with a uniform knot
vector, and a regularisation that penalises length and linearised curvature; the initial curve is projected
into the parameter domain, fitted, and mapped back. ``docs/method.md`` §5.2 turns this into a recipe,
which this module implements step by step:

1. **Patch.** The whole mesh if it is a topological disk (one component, one boundary loop, Euler
   characteristic 1). Otherwise the faces touching the ``rings``-ring of the curve's vertices, with every
   complementary region except the largest added back (this fills holes, and turns the band around a closed
   curve into a disk); grown ring by ring until the patch is a manifold disk, else ``ValueError``.
   A curve without a disk patch is refused with the likely cause: a closed loop that does not separate the
   surface winds around a handle; one that separates it but overlaps itself needs to be drawn simple.
2. **LSCM** with libigl (``igl.lscm``), pinning ``b`` = two boundary vertices far apart (a double sweep of
   farthest points along the boundary loop, started at the boundary vertex farthest from the boundary
   centroid, so the choice does not depend on vertex numbering) to ``bc`` = (0, 0) and (d, 0), d their 3D
   distance, so the parameter domain has roughly the surface's scale. LSCM can fold the map (flipped uv
   triangles, where a straight uv segment maps to a zig-zag on the surface). With ``uv_map="auto"``
   (default) a patch with flipped triangles within 2 rings of the curve gets a flip-free map instead:
   Tutte's embedding refined by libigl's SLIM (:func:`slim_uv`); flips further away (in filled-in regions)
   do not touch the fit and LSCM is kept. ``info`` reports ``uv_map``, ``uv_flipped`` (in the patch),
   ``uv_flipped_near`` (within 2 rings of the curve) and ``uv_flipped_lscm``. When no flip-free
   start exists (Tutte's map of a long tubular patch underflows), LSCM is kept and the result is marked
   ``status = "degraded"``.
3. **Projection** of the curve points to uv (vertex → its uv, edge and face points → the same barycentric
   combination).
4. **Fit.** Parameters u_j by chord length in uv (``parameterization``), normalised to [0, 1]. Cubic
   B-spline with m control points on clamped uniform knots (periodic uniform knots for closed curves),
   minimising

       Σ_j ‖c(u_j) − q_j‖² + α ∫ ‖c'‖² du + β ∫ ‖c''‖² du,    α = a·M, β = b·M

   (M data points). The Gram matrices ∫N_k'N_l' and ∫N_k''N_l'' are integrated exactly by 3-point
   Gauss–Legendre per knot span. Open curves interpolate their end points: c_0 = q_1 and c_{m−1} = q_M are
   eliminated from the normal equations. The default m is round(M / 4), at least 4.
5. **Map back.** The spline is sampled with a uv step of at most ¼ of the mean uv edge length; each sample is
   located in the uv mesh (closest point on the uv triangles, found by the uniform-grid point location of
   :mod:`meshlines.baselines._planar`); consecutive samples are joined by the exact straight walk across the
   uv triangulation (:mod:`meshlines.baselines._trace` with the +z normal), which gives the crossings of the
   uv polyline with the uv mesh edges as edge (or vertex) points. Since the uv map is affine on each
   triangle, these are surface points of the 3D mesh with the same edge parameters, and the adjacency
   invariant carries over. **Samples outside the uv domain are clamped** to the closest point of the
   patch boundary; ``info["n_clamped"]`` counts them and the result is ``info["status"] = "degraded"`` with
   ``info["status_reason"]`` saying so (the curve follows the patch boundary there). Every result is
   cleaned of zero-width hairpins and sub-tolerance segments (:mod:`meshlines.curve_cleanup`), and so is the
   input before the fit (a retraced spur of a Dijkstra curve carries no shape).
6. **Matched mode** (``match_distance=d*``): one scalar, a common factor s on both weights (``match_knob=
   "scale"``, default: α = s·a·M, β = s·b·M) or on β alone (``"beta"``), is tuned on log10 s so that the
   Hausdorff distance (``match_measure="hausdorff"``) or the mean distance (``"mean"``) between the initial
   and the mapped-back curve equals d* within ``match_rtol``: geometric bracketing (steps of 10², stopping
   on a plateau), then nlopt's ``LN_BOBYQA`` on the bracket next to the closest fit (the distance need not
   be monotone in s) minimising (ln(d/d*))², then bisection if BOBYQA stops short. Unless ``n_control`` is
   given, the number of control points is chosen too: doubled (up to M) when even the weakest weights
   stay further than d*, halved when even the strongest stay closer, raised by a quarter when d jumps
   across d*. The search compares KD-tree sampled distances; the fit returned is measured with the metric.
   A target out of reach returns the closest fit with ``matched = False``, a ``match_status`` saying why,
   and ``status = "degraded"``. A singular normal system (too few data per knot span) is never refused:
   the smallest length + curvature ridge that brings its condition below 1e12 is added
   (``info["regularised"]``).

Hyper-parameters ([DERIVED]: the source gives none): a = 1e-5, b = 1e-7, m = M/4 (see the ``defaults``
of :class:`BSplineLSCM`). Measured [CHECKED] on 40 × 40 cubic height fields with parametric noise of 0.2
grid spacings (a Dijkstra curve through three control vertices): K/K0 = 0.10–0.15 at a Hausdorff distance of
0.9–1.4 mean edge lengths. On the noise-free regular grid the Dijkstra path is already straight between a
few corners (K0 small) and the default fit gives K/K0 ≈ 1.17: it spreads the corner turns over many small
ones. For comparisons with the smoothing method use matched mode, as the source does ("the spline curve is
slightly closer to the initial curve").
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.mesh import Mesh
from meshlines.surface_curve import EDGE, VERTEX, SurfacePoint

from ._common import check_curve, check_mesh, check_weight, clean_input, distance_tol, finish
from ._deps import import_igl, import_nlopt
from ._planar import PlanarLocator
from ._trace import trace_points

if TYPE_CHECKING:
    from meshlines.surface_curve import SurfaceCurve

    from ._result import BaselineResult

__all__ = ["BSplineLSCMFitter", "fit_bspline_lscm", "BSplineLSCM"]

PARAMETERIZATIONS = ("chord", "centripetal", "uniform")
MATCH_KNOBS = ("scale", "beta")
MATCH_MEASURES = ("hausdorff", "mean")
UV_MAPS = ("auto", "lscm", "slim")
MAP_BACKS = ("uv", "surface")

# 3-point Gauss–Legendre nodes and weights on [0, 1]
_GL_X = 0.5 + 0.5 * np.array([-math.sqrt(3.0 / 5.0), 0.0, math.sqrt(3.0 / 5.0)])
_GL_W = 0.5 * np.array([5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])


# ====================================================================================================
# patch extraction
class _Patch:
    """A disk-topology sub-mesh with index maps back to the input mesh."""

    def __init__(self, mesh, faces, rings, whole, filled):
        self.faces = np.asarray(faces, dtype=np.int64)  # patch face -> input face
        # patch vertex -> input vertex; the whole mesh with every vertex used: identities (np.unique would
        # give the same, at the cost of a sort)
        self.identity = whole and bool(mesh.is_referenced.all())
        if self.identity:
            self.verts = np.arange(mesh.n_vertices)
        else:
            self.verts, Fp = np.unique(mesh.F[self.faces], return_inverse=True)
            Fp = Fp.reshape(-1, 3)
        self.vinv = -np.ones(mesh.n_vertices, dtype=np.int64)
        self.vinv[self.verts] = np.arange(self.verts.size)
        self.finv = -np.ones(mesh.n_faces, dtype=np.int64)
        self.finv[self.faces] = np.arange(self.faces.size)
        if self.identity:
            self.mesh = mesh
        else:
            self.mesh = Mesh(mesh.V[self.verts], Fp, allow_degenerate=True, name="patch")
        self.rings = rings
        self.whole = whole
        self.filled = filled

    # input mesh <-> patch surface points
    def to_patch(self, p):
        if self.identity:
            return p
        if p.kind == VERTEX:
            return SurfacePoint.vertex(self.vinv[p.verts[0]])
        if p.kind == EDGE:
            return SurfacePoint.edge(self.vinv[p.verts[0]], self.vinv[p.verts[1]], p.weights[1])
        return SurfacePoint.face_point(self.finv[p.face], [self.vinv[v] for v in p.verts], p.weights)

    def to_mesh(self, p):
        if self.identity:
            return p
        if p.kind == VERTEX:
            return SurfacePoint.vertex(self.verts[p.verts[0]])
        if p.kind == EDGE:
            return SurfacePoint.edge(self.verts[p.verts[0]], self.verts[p.verts[1]], p.weights[1])
        return SurfacePoint.face_point(self.faces[p.face], [self.verts[v] for v in p.verts], p.weights)


def is_disk(mesh):
    """True if ``mesh`` is a topological disk: one component, one boundary loop, Euler characteristic 1."""
    return mesh.n_components == 1 and len(mesh.boundary_loops) == 1 and mesh.euler_characteristic == 1


def _fill(mesh, inside):
    """Add every complementary face region except the largest to ``inside`` (bool per face)."""
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    out = ~inside
    ef = mesh.edge_faces
    both = (ef[:, 0] >= 0) & (ef[:, 1] >= 0)
    ef = ef[both]
    keep = out[ef[:, 0]] & out[ef[:, 1]]
    ef = ef[keep]
    n = mesh.n_faces
    A = sp.coo_matrix((np.ones(len(ef)), (ef[:, 0], ef[:, 1])), shape=(n, n))
    _, lab = csgraph.connected_components(A, directed=False)
    lab = np.where(out, lab, -1)
    comps = np.unique(lab[lab >= 0])
    if comps.size <= 1:
        return inside, 0
    sizes = np.array([np.sum(lab == c) for c in comps])
    outside = comps[np.argmax(sizes)]  # ties: the component with the smallest label (deterministic)
    add = out & (lab != outside)
    return inside | add, int(add.sum())


def extract_disk_patch(mesh, vertices, *, rings=2, max_rings=None):
    """A disk-topology patch of ``mesh`` around ``vertices`` (or the whole mesh if it is a disk).

    Parameters
    ----------
    mesh : Mesh
    vertices : sequence of int
        Seed vertices (e.g. all vertices of the curve's points).
    rings : int >= 0
        Initial margin: the patch is the set of faces touching the ``rings``-ring of the seeds.
    max_rings : int, optional
        Largest margin tried (default ``rings + 30``).

    Returns
    -------
    _Patch
        With ``mesh`` (the sub-mesh), ``faces`` and ``verts`` (maps to the input ids), ``rings`` (the
        margin used), ``whole`` (the input mesh was used as is) and ``filled`` (faces added by hole filling).

    Raises
    ------
    ValueError
        If no margin up to ``max_rings`` yields a disk (e.g. a curve around the handle of a torus).
    """
    if is_disk(mesh):
        return _Patch(mesh, np.arange(mesh.n_faces), 0, True, 0)
    rings = check_int(rings, name="rings", minimum=0)
    max_rings = rings + 30 if max_rings is None else check_int(max_rings, name="max_rings", minimum=rings)
    A = mesh.vertex_adjacency
    seeds = np.unique(np.asarray(vertices, dtype=np.int64))
    region = np.zeros(mesh.n_vertices, dtype=bool)
    region[seeds] = True
    for _ in range(rings):
        region |= (A @ region.astype(float)) > 0
    last = None
    for k in range(rings, max_rings + 1):
        inside = region[mesh.F].any(axis=1)
        if inside.all():
            break
        inside, filled = _fill(mesh, inside)
        if not inside.all():
            faces = np.flatnonzero(inside)
            try:
                patch = _Patch(mesh, faces, k, False, filled)
            except ValueError as e:  # a pinched (non-manifold) patch: grow further
                last = str(e)
            else:
                if is_disk(patch.mesh):
                    return patch
                pm = patch.mesh
                last = (
                    f"{pm.n_components} component(s), {len(pm.boundary_loops)} boundary loop(s), "
                    f"Euler characteristic {pm.euler_characteristic}"
                )
        region |= (A @ region.astype(float)) > 0
    raise ValueError(
        f"mesh: no disk-topology patch around the curve up to {max_rings} rings (last attempt: "
        f"{last or 'the patch covers the whole closed mesh'}); the curve may wind around a handle or the "
        "mesh may be too small; the LSCM baseline needs a disk"
    )


def _pin_vertices(patch_mesh):
    """Two boundary vertices far apart: a double sweep of farthest points on the boundary loop, started at the
    boundary vertex farthest from the boundary's centroid (so the choice is geometric: LSCM depends slightly
    on the pins, and the result should not depend on the vertex numbering)."""
    loop = np.asarray(patch_mesh.boundary_loops[0], dtype=np.int64)
    V = patch_mesh.V
    start = loop[np.argmax(np.linalg.norm(V[loop] - V[loop].mean(axis=0), axis=1))]
    i0 = loop[np.argmax(np.linalg.norm(V[loop] - V[start], axis=1))]
    i1 = loop[np.argmax(np.linalg.norm(V[loop] - V[i0], axis=1))]
    return int(i0), int(i1), float(np.linalg.norm(V[i1] - V[i0]))


def lscm_uv(V, F, b, bc):
    """LSCM parameterisation with libigl: ``(n, 2)`` uv coordinates pinning vertices ``b`` to ``bc``."""
    igl = import_igl()
    V = np.ascontiguousarray(V, dtype=np.float64)
    F = np.ascontiguousarray(F, dtype=np.int64)
    b = np.ascontiguousarray(b, dtype=np.int64)
    bc = np.ascontiguousarray(bc, dtype=np.float64)
    out = igl.lscm(V, F, b, bc)
    uv = np.asarray(out[0] if isinstance(out, tuple) else out, dtype=float)
    if uv.shape != (V.shape[0], 2) or not np.all(np.isfinite(uv)):
        raise ValueError("mesh: the LSCM parameterisation failed (non-finite uv); is the patch degenerate?")
    return uv


# ====================================================================================================
# spline spaces
def bspline_design(t, u, k=3, nu=0):
    """Dense design matrix ``D[r, j] = N_{j,k}^{(nu)}(u_r)`` of the B-spline basis on knots ``t``.

    Cox–de Boor on the k + 1 basis functions that are non-zero on each parameter's knot span, then ``nu``
    derivative steps ``N'_{j,d} = d (N_{j,d-1}/(t_{j+d} − t_j) − N_{j+1,d-1}/(t_{j+d+1} − t_{j+1}))``
    (0/0 counts as 0). Parameters outside ``[t_k, t_n]`` give zero rows; ``u = t_n`` belongs to the last
    span. The same values as ``scipy.interpolate.BSpline(t, eye(n), k, extrapolate=False)`` (tested), without
    importing scipy.interpolate, whose first import costs about a third of a second.

    Parameters
    ----------
    t : (n + k + 1,) ndarray of float
        Non-decreasing knots.
    u : (r,) array_like of float
    k : int, optional
        Degree (default 3).
    nu : int, optional
        Derivative order, ``0 <= nu <= k``.

    Returns
    -------
    (r, n) ndarray of float
    """
    t = np.asarray(t, dtype=float)
    u = np.atleast_1d(np.asarray(u, dtype=float))
    n = len(t) - k - 1
    span = np.clip(np.searchsorted(t, u, side="right") - 1, k, n - 1)
    N = np.ones((len(u), 1))

    def step(N, d, derivative):
        out = np.zeros((len(u), d + 1))
        for s in range(d + 1):
            j = span - d + s
            if s >= 1:  # N_{j, d-1}
                den = t[j + d] - t[j]
                num = d if derivative else u - t[j]
                c = np.divide(num, den, out=np.zeros(len(u)), where=den > 0)
                out[:, s] += c * N[:, s - 1]
            if s <= d - 1:  # N_{j+1, d-1}
                den = t[j + d + 1] - t[j + 1]
                num = -d if derivative else t[j + d + 1] - u
                c = np.divide(num, den, out=np.zeros(len(u)), where=den > 0)
                out[:, s] += c * N[:, s]
        return out

    for d in range(1, k + 1):
        N = step(N, d, derivative=d > k - nu)
    D = np.zeros((len(u), n))
    rows = np.arange(len(u))[:, None]
    D[rows, span[:, None] - k + np.arange(k + 1)] = N
    D[(u < t[k]) | (u > t[n]) | ~np.isfinite(u)] = 0.0
    return D


class _SplineSpace:
    """Cubic B-spline space with m control points on [0, 1]: clamped uniform (open) or periodic (closed)."""

    def __init__(self, m, closed):
        self.m, self.closed = m, closed
        if closed:
            h = 1.0 / m
            t = h * np.arange(-3, m + 4)
        else:
            t = np.r_[[0.0] * 3, np.linspace(0.0, 1.0, m - 2), [1.0] * 3]
        self.knots = t
        self.breaks = np.unique(t[(t >= 0.0) & (t <= 1.0)])

    def _fold(self, A):
        if not self.closed:
            return A
        m = self.m
        out = A[:, :m].copy()
        out[:, :3] += A[:, m:]
        return out

    def basis(self, u, nu=0):
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        if self.closed:
            u = np.where(u >= 1.0, 0.0, u)
        return self._fold(bspline_design(self.knots, u, 3, nu))

    def gram(self, nu):
        """∫_0^1 N_k^(nu) N_l^(nu) du, exact by 3-point Gauss–Legendre per knot span."""
        a, b = self.breaks[:-1], self.breaks[1:]
        x = (a[:, None] + (b - a)[:, None] * _GL_X[None, :]).ravel()
        w = ((b - a)[:, None] * _GL_W[None, :]).ravel()
        D = self.basis(x, nu)
        return D.T @ (w[:, None] * D)


class _FitSystem:
    """Normal equations of one fit (data fixed), solvable for any regularisation weights."""

    def __init__(self, q, u, m, closed):
        self.q, self.u, self.m, self.closed = q, u, m, closed
        self.space = _SplineSpace(m, closed)
        B = self.space.basis(u)
        self.BtB = B.T @ B
        self.Btq = B.T @ q
        self.G1 = self.space.gram(1)
        self.G2 = self.space.gram(2)

    def solve(self, alpha, beta):
        A = self.BtB + alpha * self.G1 + beta * self.G2
        rhs = self.Btq.copy()
        m = self.m
        if self.closed:
            free = np.arange(m)
            C = np.zeros((m, 2))
        else:
            free = np.arange(1, m - 1)
            C = np.zeros((m, 2))
            C[0], C[-1] = self.q[0], self.q[-1]
            rhs = rhs - A[:, [0, m - 1]] @ C[[0, m - 1]]
        Aff = A[np.ix_(free, free)]
        cond = np.linalg.cond(Aff)
        self.regularised = None
        if not np.isfinite(cond) or cond > 1e12:
            # too few data per knot span (Schoenberg–Whitney) for the weights asked: add the smallest length
            # and curvature ridge that makes the system well posed instead of failing
            R = (self.G1 + self.G2)[np.ix_(free, free)]
            eps = 1e-12 * max(float(np.trace(Aff)), 1e-300) / max(float(np.trace(R)), 1e-300)
            for _ in range(40):
                B = Aff + eps * R
                cond = np.linalg.cond(B)
                if np.isfinite(cond) and cond <= 1e12:
                    break
                eps *= 10.0
            Aff = B
            rhs = rhs.copy()
            if not self.closed:  # the fixed end points enter the ridge's right-hand side as well
                Rfull = self.G1 + self.G2
                rhs = rhs - eps * (Rfull[:, [0, m - 1]] @ C[[0, m - 1]])
            self.regularised = {"ridge": float(eps), "condition": float(cond)}
        C[free] = np.linalg.solve(Aff, rhs[free])
        return C

    def evaluate(self, C, u):
        return self.space.basis(u) @ C


def _parameters(q, closed, kind):
    Q = np.vstack([q, q[:1]]) if closed else q
    d = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    if kind == "centripetal":
        d = np.sqrt(d)
    elif kind == "uniform":
        d = np.ones_like(d)
    tot = float(d.sum())
    if tot <= 0:
        raise ValueError("curve: all curve points map to one uv point; the parameterisation is degenerate")
    u = np.r_[0.0, np.cumsum(d)] / tot
    return u[:-1] if closed else u


# ====================================================================================================
class BSplineLSCMFitter:
    """Reusable B-spline/LSCM baseline for one mesh (convention 8).

    The disk patch, its LSCM parameterisation and the point-location grid over the uv triangles are computed
    once per patch and cached, so fitting many curves or weights in one region pays for them once.

    Parameters
    ----------
    mesh : Mesh
        A manifold triangle mesh.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.initial_curves import dijkstra_curve
    >>> n = 12
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> fitter = BSplineLSCMFitter(mesh)
    >>> c0 = dijkstra_curve(mesh, [1 * n + 1, 4 * n + 10, 10 * n + 9])
    >>> res = fitter.fit(c0)
    >>> res.K < res.K0, res.info["m"], res.curve.points[0] == c0.points[0]
    (True, 4, True)
    >>> res = fitter.fit(c0, match_distance=0.2)  # tune the weights to a Hausdorff distance of 0.2
    >>> res.info["converged"], abs(res.info["distance"] / 0.2 - 1) < 0.02
    (True, True)
    """

    def __init__(self, mesh: Mesh) -> None:
        self.mesh = check_mesh(mesh, what="the B-spline/LSCM baseline")
        self._patches: dict[Any, Any] = {}

    # ------------------------------------------------------------------------------------------------
    def patch_for(self, curve: SurfaceCurve, *, rings: int = 2, uv_map: str = "auto") -> Any:
        """The cached disk patch (with ``uv``, ``uv_mesh`` and ``uv_locator``) for ``curve``.

        ``uv_map``: ``"lscm"`` (the paper's map, flips counted in ``n_flipped``), ``"slim"`` (a flip-free
        map: Tutte's embedding with uniform weights on a circle, which cannot flip a triangle of a disk,
        improved by libigl's SLIM on the symmetric Dirichlet energy, whose barrier keeps it flip-free), or
        ``"auto"`` (LSCM when it has no flipped triangle, else SLIM)."""
        m = self.mesh
        whole = is_disk(m)
        seeds = sorted({v for p in curve.points for v in p.verts})
        key = ("whole" if whole else (rings, tuple(seeds)), uv_map)
        hit = self._patches.get(key)
        if hit is not None:
            return hit, 0.0
        tic = time.perf_counter()
        try:
            patch = extract_disk_patch(m, seeds, rings=rings)
        except ValueError as e:
            raise ValueError(_refusal_reason(m, curve, str(e))) from None
        pm = patch.mesh
        i0, i1, d = _pin_vertices(pm)
        patch.b = np.array([i0, i1], dtype=np.int64)
        patch.bc = np.array([[0.0, 0.0], [d, 0.0]])
        patch.n_flipped_lscm = None
        uv = None
        near = _faces_near(pm, [patch.vinv[v] for v in seeds if patch.vinv[v] >= 0], rings=2)
        patch.n_flipped_near_lscm = None
        if uv_map in ("lscm", "auto"):
            uv = lscm_uv(pm.V, pm.F, patch.b, patch.bc)
            patch.n_flipped_lscm = _n_flipped(uv, pm.F)
            patch.n_flipped_near_lscm = _n_flipped(uv, pm.F, faces=near)
            patch.uv_map = "lscm"
        # flips far from the curve (in filled-in regions) do not touch the fit: LSCM is kept there
        if uv_map == "slim" or (uv_map == "auto" and patch.n_flipped_near_lscm):
            flip_free = slim_uv(pm)
            if flip_free is not None:
                uv, patch.uv_map = flip_free, "slim"
            elif uv is None:
                uv = lscm_uv(pm.V, pm.F, patch.b, patch.bc)
                patch.n_flipped_lscm = _n_flipped(uv, pm.F)
                patch.uv_map = "lscm"
        patch.uv = uv
        patch.uv_mesh = _uv_mesh(pm, patch.uv)
        patch.uv_locator = PlanarLocator(
            patch.uv, pm.F, boundary_vertices=np.flatnonzero(pm.is_boundary_vertex)
        )
        patch.n_flipped = _n_flipped(patch.uv, pm.F)
        patch.n_flipped_near = _n_flipped(patch.uv, pm.F, faces=near)
        self._patches[key] = patch
        return patch, time.perf_counter() - tic

    # ------------------------------------------------------------------------------------------------
    def fit(
        self,
        curve: SurfaceCurve | Sequence[int],
        *,
        n_control: int | None = None,
        a: float = 1e-5,
        b: float = 1e-7,
        parameterization: str = "chord",
        rings: int = 2,
        closed: bool = False,
        match_distance: float | None = None,
        match_knob: str = "scale",
        match_rtol: float = 0.01,
        match_maxeval: int = 60,
        match_measure: str = "hausdorff",
        uv_map: str = "auto",
        map_back: str = "uv",
    ) -> BaselineResult:
        """Fit a regularised cubic B-spline to ``curve`` in the LSCM domain and map it back.

        Parameters
        ----------
        curve : SurfaceCurve or sequence of int
            The initial curve (or control vertices joined by Dijkstra paths; ``closed`` closes them).
        n_control : int >= 4, optional
            Number m of control points (default round(M / 4), at least 4, for M curve points).
        a, b : float >= 0
            Length and curvature weights per data point: α = a·M, β = b·M.
        parameterization : {"chord", "centripetal", "uniform"}
            Data parameters u_j from uv chord lengths, their square roots, or uniform.
        rings : int >= 0
            Margin of the disk patch on meshes that are not disks.
        match_distance : float > 0, optional
            Matched mode: tune the weights so that the Hausdorff distance to the initial curve equals this.
        match_knob : {"scale", "beta"}
            What matched mode tunes: a common factor on (a, b), or b alone.
        match_rtol : float in (0, 0.5]
            Relative tolerance of matched mode.
        match_maxeval : int >= 5
            Budget of fits in matched mode per number of control points tried.
        match_measure : {"hausdorff", "mean"}
            The distance matched: the Hausdorff distance (the paper's) or the mean distance
            (:func:`meshlines.metrics.mean_distance`, which one excursion does not dominate).
        map_back : {"uv", "surface"}
            How the spline returns to the surface: ``"uv"`` (the recipe) walks straight across the uv
            triangles between dense samples, which bends at every mesh edge where the map's Jacobian jumps;
            ``"surface"`` joins every 8th sample (about two uv edge lengths apart) by plane walks on the
            surface instead, which leaves far less of the map's distortion in the curve.
        uv_map : {"auto", "lscm", "slim"}
            The parameterisation: ``"lscm"`` as in the paper; ``"slim"`` a flip-free map (Tutte's embedding
            refined by SLIM); ``"auto"`` (default) LSCM unless it flips triangles of the patch, then SLIM.

        Returns
        -------
        BaselineResult
            ``info`` holds ``M``, ``m``, ``a``, ``b``, ``alpha``, ``beta`` (the weights finally used),
            ``distance`` (Hausdorff distance to the initial curve; outside matched mode it is computed on
            first access), ``n_samples``, ``n_clamped``, ``patch_faces``, ``patch_rings``, ``whole_mesh``,
            ``patch_filled``, ``uv_map``, ``uv_flipped``, ``uv_flipped_lscm``, ``regularised``, ``trace``
            (walk statistics), ``input_cleanup`` and ``cleanup`` (hairpins removed), ``status`` (``"ok"`` or
            ``"degraded"``) and ``status_reason``, ``setup_seconds``; in matched mode also ``target``,
            ``match_measure``, ``rel_error``, ``scale``, ``iterations`` (fits evaluated), ``match_stages``
            (fits per stage), ``n_control_tried``, ``matched`` (= ``converged``) and ``match_status``.
        """
        tic = time.perf_counter()
        mesh = self.mesh
        a = check_weight(a, name="a")
        b = check_weight(b, name="b")
        parameterization = check_choice(parameterization, PARAMETERIZATIONS, name="parameterization")
        match_knob = check_choice(match_knob, MATCH_KNOBS, name="match_knob")
        rings = check_int(rings, name="rings", minimum=0)
        match_rtol = check_in_range(match_rtol, 0.0, 0.5, name="match_rtol", lo_open=True)
        match_maxeval = check_int(match_maxeval, name="match_maxeval", minimum=5)
        uv_map = check_choice(uv_map, UV_MAPS, name="uv_map")
        match_measure = check_choice(match_measure, MATCH_MEASURES, name="match_measure")
        map_back = check_choice(map_back, MAP_BACKS, name="map_back")
        if match_distance is not None:
            match_distance = check_weight(match_distance, name="match_distance", positive=True)
            if match_knob == "scale" and a == 0 and b == 0:
                raise ValueError("a, b: matched mode with match_knob='scale' needs a > 0 or b > 0")
            if match_knob == "beta" and b == 0:
                raise ValueError("b: matched mode with match_knob='beta' needs b > 0")
        initial = check_curve(mesh, curve, closed=closed)
        curve, input_cleanup = clean_input(initial)
        closed = curve.closed
        M = len(curve)
        auto_m = n_control is None
        if n_control is None:
            n_control = max(4, int(round(M / 4)))
        n_control = check_int(n_control, name="n_control", minimum=4)
        params = dict(
            n_control=n_control,
            a=a,
            b=b,
            parameterization=parameterization,
            rings=rings,
            match_distance=match_distance,
            match_knob=match_knob,
            match_rtol=match_rtol,
            match_maxeval=match_maxeval,
            match_measure=match_measure,
            uv_map=uv_map,
            map_back=map_back,
        )

        patch, setup = self.patch_for(curve, rings=rings, uv_map=uv_map)
        ppts = [patch.to_patch(p) for p in curve.points]
        q = np.array([_uv_of(patch, p) for p in ppts])
        u = _parameters(q, closed, parameterization)
        systems = {}
        h_uv = patch.uv_mesh.mean_edge_length

        def system_for(mm):
            if mm not in systems:
                systems[mm] = _FitSystem(q, u, mm, closed)
            return systems[mm]

        def run(alpha, beta, mm=n_control):
            system = system_for(mm)
            C = system.solve(alpha, beta)
            chain, n_s, n_cl, stats = self._map_back(patch, system, C, ppts, closed, h_uv, map_back)
            return chain, dict(n_samples=n_s, n_clamped=n_cl, trace=stats, regularised=system.regularised)

        info = dict(
            input_cleanup=input_cleanup,
            M=M,
            m=n_control,
            patch_faces=int(patch.faces.size),
            patch_rings=patch.rings,
            whole_mesh=patch.whole,
            patch_filled=patch.filled,
            uv_map=patch.uv_map,
            uv_flipped=patch.n_flipped,
            uv_flipped_near=patch.n_flipped_near,
            uv_flipped_lscm=patch.n_flipped_lscm,
            setup_seconds=setup,
        )

        def status_of(extra, info):
            reasons = []
            if extra["n_clamped"]:
                reasons.append(
                    f"{extra['n_clamped']} of {extra['n_samples']} spline samples left the parameter domain and "
                    "were clamped to the patch boundary (the result follows the boundary there)"
                )
            if patch.n_flipped_near:
                reasons.append(
                    f"the {patch.uv_map} map has {patch.n_flipped_near} flipped triangles within 2 rings of the "
                    f"curve ({patch.n_flipped} in the patch)"
                )
            return ("degraded", "; ".join(reasons)) if reasons else ("ok", "")

        if match_distance is None:
            chain, extra = run(a * M, b * M)
            info.update(a=a, b=b, alpha=a * M, beta=b * M, **extra)
            info["status"], info["status_reason"] = status_of(extra, info)
            return finish(
                mesh,
                initial,
                chain,
                params=params,
                info=info,
                seconds=time.perf_counter() - tic,
                closed=closed,
            )

        # ---- matched mode ----
        # Hausdorff sampling step (the estimate is at most tol / 2 low): target / 100, i.e. 0.5 %, but between
        # 1/200 and 1/50 mean edge lengths; the floor only matters for targets below h / 2 (then the bound is
        # h / 400, still <= 2 % for targets >= h / 8) and keeps unreachable tiny targets cheap
        h = mesh.mean_edge_length
        tol = max(min(distance_tol(mesh), match_distance / 100.0), h / 200.0)
        memo = {}

        def weights(x):
            s = 10.0**x
            return (s * a, s * b) if match_knob == "scale" else (a, s * b)

        # the search compares sampled distances (both curves sampled with step tol, KD-trees; within tol / 2
        # of the exact Hausdorff distance); the fit returned is measured exactly
        ref = _Samples(initial.polyline(), tol)

        def dist_for(mm):
            def dist(x):
                x = float(x)
                if (mm, x) not in memo:
                    wa, wb = weights(x)
                    chain, extra = run(wa * M, wb * M, mm)
                    res = finish(
                        mesh, initial, chain, params=params, info={}, seconds=0.0, closed=closed, tol=tol
                    )
                    other = _Samples(res.curve.polyline(), tol)
                    d = ref.hausdorff(other) if match_measure == "hausdorff" else ref.mean(other)
                    memo[(mm, x)] = (d, chain, extra)
                return memo[(mm, x)][0]

            return dist

        def err(key):
            return abs(math.log(max(memo[key][0], 1e-300) / match_distance))

        # the number of control points is chosen too unless the caller fixed it: more when even the weakest
        # regularisation stays further than the target, fewer when the strongest stays closer, another one
        # when the distance jumps across the target
        m_max = max(
            4, M
        )  # up to one control point per data point (a zig-zag needs them; the ridge keeps it posed)
        tried, stages = [], {"bracket": 0, "bobyqa": 0, "bisection": 0}
        m_cur = n_control
        while True:
            _, st = _match_log_weight(dist_for(m_cur), match_distance, match_rtol, match_maxeval)
            for k2, v2 in st.items():
                stages[k2] += v2
            tried.append(m_cur)
            best_key = min(memo, key=err)
            if abs(memo[best_key][0] / match_distance - 1.0) <= match_rtol or not auto_m:
                break
            ds = [v[0] for k2, v in memo.items() if k2[0] == m_cur]
            if min(ds) > match_distance:
                nxt = min(m_max, max(m_cur + 1, 2 * m_cur))
            elif max(ds) < match_distance:
                nxt = max(4, m_cur // 2)
            else:
                nxt = min(m_max, m_cur + max(1, m_cur // 4))
            if nxt in tried or len(tried) >= 6:
                break
            m_cur = nxt
        best_m, best = best_key
        _, chain, extra = memo[best_key]
        final = finish(mesh, initial, chain, params=params, info={}, seconds=0.0, closed=closed, tol=tol)
        if match_measure == "hausdorff":
            d = final.info["distance"]  # the exact sampled Hausdorff distance of the metric
        else:
            from meshlines.metrics import mean_distance

            d = float(mean_distance(initial, final.curve, tol=tol))
            info["mean_distance"] = d
        wa, wb = weights(best)
        rel = abs(d / match_distance - 1.0)
        matched = bool(rel <= match_rtol)
        info.update(m=best_m, a=wa, b=wb, alpha=wa * M, beta=wb * M, **extra)
        if matched:
            match_status = "matched"
        else:
            all_d = [v[0] for v in memo.values()]
            if min(all_d) > match_distance:
                why = f"even the closest fit is at {min(all_d):.4g} > target {match_distance:.4g}"
            elif max(all_d) < match_distance:
                why = f"even the smoothest fit is at {max(all_d):.4g} < target {match_distance:.4g}"
            else:
                why = "the distance jumps across the target between neighbouring weights"
            match_status = f"not matched: {why}; the closest fit (relative error {rel:.3g}) is returned"
        info.update(
            target=match_distance,
            match_measure=match_measure,
            scale=10.0**best,
            iterations=len(memo),
            match_stages=stages,
            n_control_tried=tried,
            rel_error=rel,
            converged=matched,
            matched=matched,
            match_status=match_status,
        )
        status, reason = status_of(extra, info)
        if not matched:
            status, reason = "degraded", "; ".join(r for r in (match_status, reason) if r)
        info["status"], info["status_reason"] = status, reason
        return finish(
            mesh,
            initial,
            chain,
            params=params,
            info=info,
            seconds=time.perf_counter() - tic,
            closed=closed,
            tol=tol,
            # the same chain and tol as the measure above: the same Hausdorff distance
            distance=d if match_measure == "hausdorff" else None,
        )

    # ------------------------------------------------------------------------------------------------
    def _map_back(self, patch, system, C, ppts, closed, h_uv, map_back="uv"):
        # dense samples: uv step <= h_uv / 4 (control polygon length bounds the spline length)
        poly = np.vstack([C, C[:1]]) if closed else C
        L = float(np.linalg.norm(np.diff(poly, axis=0), axis=1).sum())
        n_s = int(min(max(4 * len(ppts), math.ceil(4.0 * L / max(h_uv, 1e-300)) + 1), 200000))
        us = np.linspace(0.0, 1.0, n_s, endpoint=not closed)
        S = system.evaluate(C, us)
        X = np.c_[S, np.zeros(n_s)]
        pts, pos = patch.uv_locator.locate(X)
        n_clamped = int(np.sum(np.linalg.norm(pos - X, axis=1) > 1e-9 * max(h_uv, 1e-300)))
        if not closed:
            pts[0], pts[-1] = ppts[0], ppts[-1]
            pos[0] = ppts[0].position(patch.uv_mesh.V)
            pos[-1] = ppts[-1].position(patch.uv_mesh.V)
        if map_back == "surface":
            # every 8th sample (about 2 uv edge lengths apart), joined by plane walks on the surface: the
            # straight uv walk bends at every edge where the map's Jacobian jumps, which adds curvature
            keep = list(range(0, n_s, 8))
            if not closed and keep[-1] != n_s - 1:
                keep.append(n_s - 1)
            sub = [pts[i] for i in keep]
            P3 = np.array([p.position(patch.mesh.V) for p in sub])
            chain, stats = trace_points(patch.mesh, sub, P3, closed=closed)
        else:
            chain, stats = trace_points(
                patch.uv_mesh, pts, pos, closed=closed, normal=(0.0, 0.0, 1.0), locate=patch.uv_locator.locate
            )
        if not patch.identity:
            chain = [patch.to_mesh(p) for p in chain]
        return chain, n_s, n_clamped, stats


def _match_log_weight(dist, target, rtol, maxeval):
    """Find x = log10(scale) with dist(x) = target within ``rtol`` (dist memoised by the caller, roughly
    increasing in x). Returns ``(best x, evaluations per stage)``."""
    evals = {"bracket": 0, "bobyqa": 0, "bisection": 0}
    seen = {}

    def f(x, stage):
        x = float(x)
        if x not in seen:
            seen[x] = dist(x)
            evals[stage] += 1
        return seen[x]

    def err(x):
        return abs(math.log(max(seen[x], 1e-300) / target))

    def ok(x):
        return err(x) <= math.log1p(rtol) and abs(seen[x] / target - 1.0) <= rtol

    # 1. geometric bracketing in steps of 10^2
    lo = hi = 0.0
    x_min, x_max, step = -14.0, 14.0, 2.0
    # (towards weaker weights stop on a plateau: once a step of 10^2 lowers the distance by less than 2 %,
    # the fit is at its least-squares limit and further steps cannot reach the target either)
    if f(0.0, "bracket") < target:
        while f(hi, "bracket") < target and hi < x_max and len(seen) < maxeval:
            lo, hi = hi, hi + step
    else:
        prev = None
        while f(lo, "bracket") > target and lo > x_min and len(seen) < maxeval:
            if prev is not None and seen[lo] >= prev / 1.02:
                break
            prev = seen[lo]
            hi, lo = lo, lo - step
    best = min(seen, key=err)
    if ok(best):
        return best, evals
    # the distance need not be monotone in the weight: bracket the crossing next to the closest fit
    xs = sorted(seen)
    pairs = [(x0, x1) for x0, x1 in zip(xs[:-1], xs[1:]) if (seen[x0] - target) * (seen[x1] - target) <= 0]
    if not pairs:
        return best, evals  # the target is out of reach at these weights (the closest is returned)
    lo, hi = min(pairs, key=lambda p: min(err(p[0]), err(p[1])))
    # 2. nlopt BOBYQA on the bracket, minimising the squared log ratio
    nlopt = import_nlopt()
    opt = nlopt.opt(nlopt.LN_BOBYQA, 1)
    opt.set_lower_bounds([lo])
    opt.set_upper_bounds([hi])
    opt.set_min_objective(lambda x, grad: math.log(max(f(x[0], "bobyqa"), 1e-300) / target) ** 2)
    opt.set_stopval(math.log1p(0.5 * rtol) ** 2)
    opt.set_xtol_abs(1e-6)
    opt.set_initial_step([0.25 * (hi - lo)])
    opt.set_maxeval(max(1, (maxeval - len(seen)) // 2))
    try:
        opt.optimize([0.5 * (lo + hi)])
    except (nlopt.RoundoffLimited, nlopt.runtime_error):  # pragma: no cover - BOBYQA gave up early
        pass
    best = min(seen, key=err)
    # 3. bisection on the tightest bracket seen, as a safeguard (on the sign of d - target at lo)
    s_lo = seen[lo] <= target
    for x in sorted(seen):
        if lo < x < hi:
            if (seen[x] <= target) == s_lo:
                lo = x
            else:
                hi = x
                break
    while not ok(best) and len(seen) < maxeval and hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        if (f(mid, "bisection") <= target) == s_lo:
            lo = mid
        else:
            hi = mid
        if err(mid) < err(best):
            best = mid
    return best, evals


class _Samples:
    """A polyline sampled with step <= ``step`` and a KD-tree on the samples."""

    def __init__(self, P, step):
        from scipy.spatial import cKDTree

        P = np.asarray(P, dtype=float)
        seg = P[1:] - P[:-1]
        L = np.linalg.norm(seg, axis=1)
        n = np.maximum(np.ceil(L / step).astype(np.int64), 1)
        idx = np.repeat(np.arange(len(seg)), n)
        k = np.arange(idx.size) - np.repeat(np.cumsum(n) - n, n)
        X = P[idx] + (k / n[idx])[:, None] * seg[idx]
        self.X = np.vstack([X, P[-1:]])
        self.tree = cKDTree(self.X)

    def mean(self, other):
        d1, _ = other.tree.query(self.X, k=1)
        d2, _ = self.tree.query(other.X, k=1)
        return float(0.5 * (d1.mean() + d2.mean()))

    def hausdorff(self, other):
        d1, _ = other.tree.query(self.X, k=1)
        d2, _ = self.tree.query(other.X, k=1)
        return float(max(d1.max(), d2.max()))


def _uv_of(patch, p):
    w = np.asarray(p.weights)
    return w @ patch.uv[list(p.verts)]


# topology caches of a Mesh (functools.cached_property values in its __dict__) that depend on F alone
_TOPOLOGY = ("_edge_data", "_halfedge_twin", "_vertex_face_csr", "is_referenced", "is_boundary_edge")


def _uv_mesh(pm, uv):
    """The uv image of the patch mesh ``pm`` as a Mesh in the plane z = 0.

    The patch is manifold (checked when it was cut out), so its uv image needs no second check, and it has
    the same faces: the topology ``pm`` has already derived is handed over instead of being recomputed."""
    X = np.c_[uv, np.zeros(len(uv))]
    m = Mesh(X, pm.F, allow_degenerate=True, allow_nonmanifold=True, name="uv")
    for name in _TOPOLOGY:
        if name in pm.__dict__ and name not in m.__dict__:
            m.__dict__[name] = pm.__dict__[name]
    return m


def _signed_areas(uv, F):
    a, b, c = uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def _n_flipped(uv, F, faces=None):
    """Triangles whose uv orientation differs from the majority's (or that are degenerate in uv); with
    ``faces``, only those among them are counted."""
    sa = _signed_areas(uv, F)
    major = 1.0 if np.sum(sa > 0) >= np.sum(sa < 0) else -1.0
    bad = sa * major <= 0
    return int(np.sum(bad if faces is None else bad[faces]))


def _faces_near(pm, verts, *, rings):
    """Faces of ``pm`` touching the ``rings``-ring of ``verts``."""
    region = np.zeros(pm.n_vertices, dtype=bool)
    region[np.asarray(verts, dtype=np.int64)] = True
    A = pm.vertex_adjacency
    for _ in range(rings):
        region |= (A @ region.astype(float)) > 0
    return np.flatnonzero(region[pm.F].any(axis=1))


def slim_uv(pm, *, iterations=20):
    """A flip-free parameterisation of the disk ``pm``, or None when there is none to start from.

    Tutte's embedding (uniform weights, boundary on a circle by arc length; no triangle flips for a
    3-connected disk, Floater 1997), scaled to the surface's area and refined by libigl's SLIM on the
    symmetric Dirichlet energy (Rabinovich et al. 2017; the energy is infinite on a flipped triangle, so the
    map stays flip-free). On long tubular patches Tutte's map squeezes triangles below round-off; then there
    is no flip-free start and None is returned."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    igl = import_igl()
    V = np.ascontiguousarray(pm.V, dtype=np.float64)
    F = np.ascontiguousarray(pm.F, dtype=np.int64)
    loop = np.asarray(pm.boundary_loops[0], dtype=np.int64)
    n = len(V)
    bnd_uv = np.asarray(igl.map_vertices_to_circle(V, loop.astype(np.int32)), dtype=float)
    E = pm.edges
    A = sp.coo_matrix((np.ones(2 * len(E)), (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])), shape=(n, n))
    L = sp.diags(np.asarray(A.sum(axis=1)).ravel()) - A.tocsr()
    inner = np.setdiff1d(np.arange(n), loop)
    uv = np.zeros((n, 2))
    uv[loop] = bnd_uv
    if inner.size:
        Lii = L[inner][:, inner].tocsc()
        rhs = -(L[inner][:, loop] @ bnd_uv)
        uv[inner] = np.c_[spla.spsolve(Lii, rhs[:, 0]), spla.spsolve(Lii, rhs[:, 1])]
    area3 = float(pm.face_areas.sum())
    area2 = abs(float(_signed_areas(uv, F).sum()))
    if area2 > 0:
        uv *= math.sqrt(area3 / area2)
    if _n_flipped(uv, F):  # Tutte's theorem needs a 3-connected patch (no edge joining two boundary vertices
        return None  # across the inside): no flip-free start, the caller keeps LSCM
    try:
        data = igl.slim_precompute(
            V,
            F.astype(np.int32),
            np.asfortranarray(uv),
            igl.MappingEnergyType.SYMMETRIC_DIRICHLET,
            np.zeros(0, dtype=np.int32),
            np.zeros((0, 2)),
            0.0,
        )
        out = np.asarray(igl.slim_solve(data, iterations), dtype=float)[:, :2]
    except (RuntimeError, ValueError, TypeError, AttributeError):  # pragma: no cover - keep Tutte's map
        return uv
    if not np.all(np.isfinite(out)) or _n_flipped(out, F):
        return uv
    return out


def _refusal_reason(mesh, curve, message):
    """The refusal of a curve without a disk patch, naming the likely cause: a loop that does not separate the
    surface (it winds around a handle) or one that does but overlaps itself."""
    from meshlines.curve_cleanup import find_hairpins
    from meshlines.metrics import count_self_intersections

    genus = (
        (2 - mesh.euler_characteristic - len(mesh.boundary_loops)) // 2 if mesh.n_components == 1 else None
    )
    separating = _separates(mesh, curve) if curve.closed else None
    overlaps = count_self_intersections(curve)
    hp = len(find_hairpins(curve))
    head = message.split("; the curve may wind around a handle")[0]
    if curve.closed and separating and (overlaps or hp):
        why = (
            f"the loop separates the surface but overlaps itself ({overlaps} touching segment pairs, {hp} "
            "zero-width hairpins), so the band around it is not a disk; draw a simple loop"
        )
    elif curve.closed and separating is False:
        why = (
            f"the loop does not separate the surface (genus {genus}): it winds around a handle, and no disk "
            "contains it"
        )
    elif genus == 0 and not overlaps:
        why = "the mesh is too small or too coarse around the curve for a disk patch"
    else:
        why = f"the curve overlaps itself ({overlaps} touching segment pairs) or the mesh has genus {genus}"
    return f"{head}; {why}; the LSCM baseline needs a disk"


def _separates(mesh, curve):
    """Whether cutting the faces along the edges of a closed vertex/edge loop splits them into >= 2 parts."""
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    if any(p.kind != VERTEX for p in curve.points):
        return None
    vs = [p.verts[0] for p in curve.points]
    cut = {tuple(sorted((a, b))) for a, b in zip(vs, vs[1:] + vs[:1], strict=True)}
    ef = mesh.edge_faces
    E = mesh.edges
    keep = [
        i
        for i in range(len(E))
        if ef[i, 0] >= 0 and ef[i, 1] >= 0 and (int(E[i, 0]), int(E[i, 1])) not in cut
    ]
    keep = np.asarray(keep, dtype=np.int64)
    n = mesh.n_faces
    G = sp.coo_matrix((np.ones(len(keep)), (ef[keep, 0], ef[keep, 1])), shape=(n, n))
    k, _ = csgraph.connected_components(G, directed=False)
    return k >= 2


def fit_bspline_lscm(mesh: Mesh, curve: SurfaceCurve | Sequence[int], **params: Any) -> BaselineResult:
    """Smooth a surface curve by a regularised B-spline fit in an LSCM parameterisation, in one call.

    Builds a :class:`BSplineLSCMFitter` for ``mesh`` and calls :meth:`BSplineLSCMFitter.fit`; see there for
    the keyword-only parameters (``n_control``, ``a``, ``b``, ``parameterization``, ``rings``,
    ``match_distance``, ``match_knob`` ...).

    Notes
    -----
    ``docs/method.md`` §5 (the recipe) and dissertation Sec. 3.2.9.3 (the comparison it emulates).

    References
    ----------
    M. Hofer, H. Pottmann. Energy-minimizing splines in manifolds. ACM Trans. Graph. 23(3) (2004) 284–293.
    doi:10.1145/1015706.1015716.
    B. Lévy, S. Petitjean, N. Ray, J. Maillot. Least squares conformal maps for automatic texture atlas
    generation. ACM Trans. Graph. 21(3) (2002) 362–371. doi:10.1145/566654.566590.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> n = 10
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> res = fit_bspline_lscm(Mesh(V, F), [1 * n + 1, 2 * n + 8], b=1e4)  # strong curvature weight
    >>> res.K < 1e-6  # on a plane the fit becomes the straight chord
    True
    """
    return BSplineLSCMFitter(mesh).fit(curve, **params)


# ====================================================================================================
# registry adapter
from meshlines.registry import SolverEntry as _SolverEntry  # noqa: E402


class BSplineLSCM(_SolverEntry):
    """Registry entry ``bspline_lscm``: :func:`fit_bspline_lscm`."""

    solver_class = BSplineLSCMFitter
    solve_method = "fit"
    name = "bspline_lscm"
    role = "smoother"
    description = "Cubic B-spline least squares with length/curvature regularisation in an LSCM domain"
    parameters = {"b": [1e-8, 1e-7, 1e-6]}
    defaults = dict(
        n_control=None,
        a=1e-5,
        b=1e-7,
        parameterization="chord",
        rings=2,
        match_distance=None,
        match_knob="scale",
        match_rtol=0.01,
        match_maxeval=60,
        match_measure="hausdorff",
        uv_map="auto",
        map_back="uv",
    )
    requirements = ("igl", "nlopt")
