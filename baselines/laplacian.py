"""Laplacian smoothing of the curve points with reprojection onto the surface (the naive baseline).

Each iteration moves every free point towards the midpoint of its two neighbours,

    x_i ← x_i + λ ((x_{i−1} + x_{i+1}) / 2 − x_i),

simultaneously for all points (Jacobi), and projects the moved points back to the closest surface point. Open
curves keep their two end points; closed curves move every point. The points are the initial curve's own
points (no resampling), so the method is the textbook umbrella-operator smoother the source's method refines
("an iterative Laplacian smoothing with a careful construction of the linear operator", Sec. 3.2.10).

Projection (``projection``): ``"aabb"`` (default) queries a CGAL AABB tree over all faces, except that a
foot point further from the point's previous position than its move plus one mean edge length (a jump to
another sheet of the surface, e.g. from a leg to the belly) is replaced by the local projection
(``info["n_sheet_jumps"]`` counts them); ``"local"``
searches only the faces within ``search_rings`` rings of the faces holding the point before the move (numpy,
no CGAL needed; on strongly folded surfaces it can differ from the global closest point).

The moved points are in general not in a common triangle with their neighbours any more; they are joined
into a valid surface curve of edge crossings by the plane walk of :mod:`meshlines.baselines._trace` (the same
routine the manifold spline uses), and the projected points themselves are kept only where needed.

Hyper-parameters ([DERIVED]): λ = 0.5, 10 iterations. Measured [CHECKED] on 40 × 40 cubic height fields with
parametric noise of 0.2 grid spacings (a Dijkstra curve through three control vertices): K/K0 = 0.10–0.13 at
a Hausdorff distance of 1.3–1.6 mean edge lengths; the curve also shrinks (corners are cut), as umbrella
smoothing does.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.curve_cleanup import clean_points as clean_hairpins
from meshlines.metrics.self_intersections import count_self_intersections
from meshlines.surface_curve import SurfaceCurve

from ._common import check_curve, check_mesh, clean_input, finish
from ._project import (
    SurfaceProjector,
    barycentric,
    closest_points_on_triangles,
    surface_point_from_barycentric,
)
from ._trace import clean_points, trace_points

if TYPE_CHECKING:
    from meshlines.mesh import Mesh

    from ._result import BaselineResult

__all__ = ["LaplacianSmoother", "laplacian_smooth", "Laplacian"]

PROJECTIONS = ("aabb", "local")


class LaplacianSmoother:
    """Reusable Laplacian-smoothing baseline for one mesh (the AABB tree is built once, convention 8).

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
    >>> V = np.c_[x.ravel(), y.ravel(), 0.2 * x.ravel() ** 2]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> c0 = dijkstra_curve(mesh, [1 * n + 1, 4 * n + 10, 10 * n + 9])
    >>> res = LaplacianSmoother(mesh).smooth(c0, lam=0.5, iterations=10)
    >>> res.K < res.K0, res.curve.points[0] == c0.points[0]
    (True, True)
    """

    def __init__(self, mesh: Mesh) -> None:
        self.mesh = check_mesh(mesh, what="the Laplacian baseline")
        self._projector: SurfaceProjector | None = None
        self._locals: dict[int, _LocalProjector] = {}

    def _local(self, rings):
        hit = self._locals.get(rings)
        if hit is None:
            hit = self._locals[rings] = _LocalProjector(self.mesh, rings)
        return hit

    @property
    def projector(self) -> SurfaceProjector:
        if self._projector is None:
            self._projector = SurfaceProjector(self.mesh.V, self.mesh.F)
        return self._projector

    def smooth(
        self,
        curve: SurfaceCurve | Sequence[int],
        *,
        lam: float = 0.5,
        iterations: int = 10,
        projection: str = "aabb",
        search_rings: int = 2,
        closed: bool = False,
    ) -> BaselineResult:
        """Smooth ``curve`` by ``iterations`` umbrella steps of size ``lam``, each followed by projection.

        Parameters
        ----------
        curve : SurfaceCurve or sequence of int
            The initial curve (or control vertices joined by Dijkstra paths; ``closed`` closes them).
        lam : float in (0, 1]
            Step factor λ.
        iterations : int >= 1
            Number of smoothing steps.
        projection : {"aabb", "local"}
            Global AABB-tree projection or a search among nearby faces.
        search_rings : int >= 1
            Face rings searched by ``projection="local"``.

        Returns
        -------
        BaselineResult
            ``info``: ``iterations``, ``iterations_used`` (fewer when later iterates touched or crossed
            themselves more often than the input: then ``status`` is ``"degraded"`` and ``status_reason``
            says so), ``max_move`` (largest point move in the last step, in mean edge lengths), ``trace``
            (walk statistics), ``input_cleanup`` and ``cleanup`` (hairpins removed), ``distance``,
            ``setup_seconds``.
        """
        tic = time.perf_counter()
        mesh = self.mesh
        lam = check_in_range(lam, 0.0, 1.0, name="lam", lo_open=True)
        iterations = check_int(iterations, name="iterations", minimum=1)
        projection = check_choice(projection, PROJECTIONS, name="projection")
        search_rings = check_int(search_rings, name="search_rings", minimum=1)
        initial = check_curve(mesh, curve, closed=closed)
        curve, input_cleanup = clean_input(initial)
        closed = curve.closed
        params = dict(lam=lam, iterations=iterations, projection=projection, search_rings=search_rings)
        t0 = time.perf_counter()
        if projection == "aabb":
            locate = self.projector.locate
        else:
            locate = _LocalProjector(mesh, search_rings).locate
        setup = time.perf_counter() - t0

        pts = list(curve.points)
        X = curve.positions
        N = len(X)
        free = np.ones(N, dtype=bool)
        if not closed:
            free[0] = free[-1] = False
        max_move = 0.0
        n_jumps = 0
        h = mesh.mean_edge_length
        states = [(list(pts), X.copy())]
        for _ in range(iterations):
            prev = np.roll(X, 1, axis=0)
            nxt = np.roll(X, -1, axis=0)
            Y = X + lam * (0.5 * (prev + nxt) - X)
            Y[~free] = X[~free]
            if projection == "aabb":
                new_pts, new_X = locate(Y[free])  # type: ignore[call-arg]  # the AABB projector's locate
                # a foot point far from where the point was (further than its move plus an edge length) is
                # on another sheet of the surface (a leg next to the belly): project it locally instead
                prev_X = X[free]
                jump = np.linalg.norm(new_X - prev_X, axis=1) > np.linalg.norm(Y[free] - prev_X, axis=1) + h
                if jump.any():
                    fi = np.flatnonzero(free)
                    loc_pts, loc_X = self._local(search_rings).locate(Y[fi[jump]], [pts[i] for i in fi[jump]])
                    new_pts = list(new_pts)
                    for k2, j2 in enumerate(np.flatnonzero(jump)):
                        new_pts[j2] = loc_pts[k2]
                    new_X = np.array(new_X, dtype=float)
                    new_X[jump] = loc_X
                    n_jumps += int(jump.sum())
            else:
                new_pts, new_X = locate(Y[free], [p for p, f in zip(pts, free) if f])  # type: ignore[call-arg]
            k = 0
            for i in np.flatnonzero(free):
                pts[i] = new_pts[k]
                k += 1
            Xn = X.copy()
            Xn[free] = new_X
            max_move = float(np.max(np.linalg.norm(Xn - X, axis=1))) / h
            X = Xn
            states.append((list(pts), X.copy()))

        glob = self.projector.locate if projection == "aabb" else None

        def chain_of(k):
            pk, Xk = states[k]
            pk = list(pk)
            if not closed:
                pk[0], pk[-1] = curve.points[0], curve.points[-1]
            return trace_points(mesh, pk, Xk, closed=closed, locate=glob)

        chain, stats = chain_of(iterations)
        used, status, status_reason = iterations, "ok", ""
        # umbrella steps can pull two arms of a curve onto one saddle vertex or across each other: keep
        # the last iterate that touches itself no more often than the input did
        si0 = count_self_intersections(curve)
        if _self_contacts(mesh, chain, closed) > si0:
            lo, hi = 0, iterations  # lo: no more contacts than the input (the input itself), hi: more
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if _self_contacts(mesh, chain_of(mid)[0], closed) > si0:
                    hi = mid
                else:
                    lo = mid
            used = lo
            chain, stats = chain_of(lo)
            status = "degraded"
            status_reason = (
                f"stopped after {lo} of {iterations} iterations: iteration {hi} made the curve touch or "
                f"cross itself ({si0} contacts in the input)"
            )
        info = dict(
            input_cleanup=input_cleanup,
            status=status,
            status_reason=status_reason,
            iterations_used=used,
            iterations=iterations,
            max_move=max_move,
            trace=stats,
            setup_seconds=setup,
        )
        return finish(
            mesh, initial, chain, params=params, info=info, seconds=time.perf_counter() - tic, closed=closed
        )


def _self_contacts(mesh, chain, closed):
    """Self-intersections of the cleaned chain (as :func:`finish` will clean it)."""
    pts, _ = clean_hairpins(mesh, clean_points(mesh, chain, closed=closed), closed=closed)
    if len(pts) < (3 if closed else 2):
        return 0
    return count_self_intersections(SurfaceCurve(mesh, pts, closed=closed))


class _LocalProjector:
    """Closest points among the faces near a point's previous position (numpy only)."""

    def __init__(self, mesh, rings):
        self.mesh = mesh
        self.rings = rings
        self._memo = {}

    def _faces_near(self, p):
        key = p.verts
        hit = self._memo.get(key)
        if hit is None:
            m = self.mesh
            verts = list(p.verts)
            for _ in range(self.rings):
                faces = np.unique(np.concatenate([m.vertex_faces(v) for v in verts]))
                verts = np.unique(m.F[faces]).tolist()
            hit = np.unique(np.concatenate([m.vertex_faces(v) for v in verts]))
            self._memo[key] = hit
        return hit

    def locate(self, Y, previous):
        m = self.mesh
        V, F = m.V, m.F
        pts, pos = [], np.empty_like(Y)
        for i, (y, p) in enumerate(zip(Y, previous)):
            faces = self._faces_near(p)
            Q, _ = closest_points_on_triangles(y, V[F[faces, 0]], V[F[faces, 1]], V[F[faces, 2]])
            j = int(np.argmin(np.linalg.norm(Q - y, axis=1)))
            f = int(faces[j])
            sp = surface_point_from_barycentric(F, f, barycentric(Q[j], *V[F[f]]))
            pts.append(sp)
            pos[i] = sp.position(V)
        return pts, pos


def laplacian_smooth(mesh: Mesh, curve: SurfaceCurve | Sequence[int], **params: Any) -> BaselineResult:
    """Laplacian (umbrella) smoothing of a surface curve with reprojection, in one call.

    Builds a :class:`LaplacianSmoother` and calls :meth:`LaplacianSmoother.smooth`; see there for the
    keyword-only parameters (``lam``, ``iterations``, ``projection``, ``search_rings``).

    Notes
    -----
    The naive baseline that the curve-smoothing method of ``docs/method.md`` improves on (its
    conclusions call it a Laplacian smoothing with a carefully constructed operator).

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> n = 10
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> res = laplacian_smooth(Mesh(V, F), [1 * n + 1, 2 * n + 8], lam=1.0, iterations=2000)
    >>> res.K < 1e-6  # on a plane, many steps straighten the curve
    True
    """
    return LaplacianSmoother(mesh).smooth(curve, **params)


# ====================================================================================================
# registry adapter
from meshlines.registry import SolverEntry as _SolverEntry  # noqa: E402


class Laplacian(_SolverEntry):
    """Registry entry ``laplacian``: :func:`laplacian_smooth`."""

    solver_class = LaplacianSmoother
    solve_method = "smooth"
    name = "laplacian"
    role = "smoother"
    description = "Umbrella-operator smoothing of the curve points with closest-point reprojection"
    parameters = {"iterations": [5, 20, 100]}
    defaults = dict(lam=0.5, iterations=10, projection="aabb", search_rings=2)
    requirements = ("CGAL",)
