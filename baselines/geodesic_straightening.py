"""Geodesic straightening with potpourri3d's edge-flip geodesics (the t = 0 reference).

The initial curve must be a vertex path (e.g. a Dijkstra curve). potpourri3d's ``EdgeFlipGeodesicSolver``
shortens it by intrinsic edge flips (Sharp & Crane, "You can find geodesic paths in triangle meshes by just
flipping edges", 2020) into a locally shortest geodesic with the same end points, in the same homotopy class
(``find_geodesic_path_poly`` for open curves, ``find_geodesic_loop`` for closed ones). That is the limit the
smoothing method approaches for t = τ = 0 ("straightest geodesic"), and the reference of d % in
``docs/method.md`` §3.1; on a mesh without spherical vertices the two notions coincide away from
vertices.

The solver returns a 3D polyline whose points lie on mesh edges or vertices. Each point is converted to an
exact :class:`~meshlines.SurfacePoint` by a local search: among the vertices and edges of the faces around the
previous point (then their neighbours, then the whole mesh) take the nearest, preferring a vertex within
1e-7 mean edge lengths. Consecutive points that do not share a triangle (not expected) are joined by the plane
walk of :mod:`meshlines.baselines._trace`. A closed loop that shrinks to a point (a contractible loop on a
sphere) raises :class:`~meshlines.CurveError`.

potpourri3d is part of the ``test`` extra (``pip install meshlines[test]``), not of ``geometry``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_int
from meshlines.surface_curve import VERTEX, CurveError, SurfacePoint, point_faces

from ._common import check_curve, check_mesh, clean_input, finish
from ._deps import import_potpourri3d
from ._trace import snap_edge_point, trace_points

if TYPE_CHECKING:
    from meshlines.mesh import Mesh
    from meshlines.surface_curve import SurfaceCurve

    from ._result import BaselineResult

__all__ = ["EdgeFlipStraightener", "edgeflip_geodesic", "EdgeFlipGeodesic"]

_VERTEX_TOL = 1e-7  # in mean edge lengths
_EDGE_TOL = 1e-6


def _seg_dist(p, A, B):
    d = B - A
    dd = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", p - A, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    Q = A + t[:, None] * d
    return np.linalg.norm(Q - p, axis=1), t


class EdgeFlipStraightener:
    """Reusable edge-flip geodesic baseline for one mesh (the potpourri3d solver is built once).

    Parameters
    ----------
    mesh : Mesh
        A manifold triangle mesh.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.initial_curves import dijkstra_curve
    >>> n = 10
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> c0 = dijkstra_curve(mesh, [1 * n + 1, 3 * n + 8])
    >>> res = EdgeFlipStraightener(mesh).straighten(c0)
    >>> chord = float(np.linalg.norm(mesh.V[3 * n + 8] - mesh.V[1 * n + 1]))
    >>> abs(res.curve.length - chord) < 1e-9, round(res.K, 9)
    (True, 0.0)
    """

    def __init__(self, mesh: Mesh) -> None:
        self.mesh = check_mesh(mesh, what="the edge-flip geodesic baseline")
        self._solver = None

    @property
    def solver(self) -> Any:
        if self._solver is None:
            pp3d = import_potpourri3d()
            # potpourri3d refuses unreferenced vertices: build it on the referenced ones and renumber
            ref = np.flatnonzero(self.mesh.is_referenced)
            self._index = -np.ones(self.mesh.n_vertices, dtype=np.int64)
            self._index[ref] = np.arange(ref.size)
            self._solver = pp3d.EdgeFlipGeodesicSolver(
                np.asarray(self.mesh.V)[ref], self._index[np.asarray(self.mesh.F)]
            )
        return self._solver

    def straighten(
        self, curve: SurfaceCurve | Sequence[int], *, max_iterations: int | None = None, closed: bool = False
    ) -> BaselineResult:
        """Shorten the vertex path ``curve`` to a locally shortest geodesic with the same end points.

        Parameters
        ----------
        curve : SurfaceCurve or sequence of int
            A curve of vertex points only (or control vertices joined by Dijkstra paths).
        max_iterations : int >= 1, optional
            Cap on potpourri3d's flip iterations (default: until converged).

        Returns
        -------
        BaselineResult
            ``info``: ``n_polyline`` (points returned by potpourri3d), ``n_snapped_far`` (points that needed
            the global search), ``max_snap_error`` (largest distance of a returned point from its surface
            point, in mean edge lengths), ``trace``, ``distance``, ``setup_seconds``.

        Raises
        ------
        ValueError
            If the curve has edge or face points, or a closed loop collapses.
        """
        tic = time.perf_counter()
        mesh = self.mesh
        if max_iterations is not None:
            max_iterations = check_int(max_iterations, name="max_iterations", minimum=1)
        initial = check_curve(mesh, curve, closed=closed)
        curve, input_cleanup = clean_input(initial)
        closed = curve.closed
        bad = [i for i, p in enumerate(curve.points) if p.kind != VERTEX]
        if bad:
            raise ValueError(
                f"curve: the edge-flip baseline needs a vertex path (e.g. a Dijkstra curve); points "
                f"{bad[:10]} are edge or face points"
            )
        params = dict(max_iterations=max_iterations)
        t0 = time.perf_counter()
        solver = self.solver
        setup = time.perf_counter() - t0
        verts = [int(self._index[p.verts[0]]) for p in curve.points]
        if closed:
            P = solver.find_geodesic_loop(verts, max_iterations=max_iterations)
        else:
            P = solver.find_geodesic_path_poly(verts, max_iterations=max_iterations)
        P = np.asarray(P, dtype=float)
        if closed and len(P) > 1 and np.linalg.norm(P[0] - P[-1]) <= 1e-12 * (1 + np.abs(P).max()):
            P = P[:-1]
        pts, far, err = self._snap(P, curve.points[0])
        if not closed:
            pts[0], pts[-1] = curve.points[0], curve.points[-1]
        else:
            distinct = {p for p in pts}
            if len(distinct) < 3:
                raise CurveError(
                    "curve: the closed curve collapsed under geodesic shortening (a contractible loop); "
                    "the edge-flip baseline has no loop to return"
                )
        X = np.array([p.position(mesh.V) for p in pts])
        chain, stats = trace_points(mesh, pts, X, closed=closed)
        info = dict(
            input_cleanup=input_cleanup,
            n_polyline=len(P),
            n_snapped_far=far,
            max_snap_error=float(err),
            trace=stats,
            setup_seconds=setup,
        )
        return finish(
            mesh, initial, chain, params=params, info=info, seconds=time.perf_counter() - tic, closed=closed
        )

    # ------------------------------------------------------------------------------------------------
    def _candidates(self, faces):
        F = self.mesh.F
        tri = F[list(faces)]
        verts = np.unique(tri.ravel())
        E = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        E = np.unique(E, axis=0)
        return verts, E

    def _nearest(self, p, verts, E):
        V = self.mesh.V
        dv = np.linalg.norm(V[verts] - p, axis=1)
        iv = int(np.argmin(dv))
        de, t = _seg_dist(p, V[E[:, 0]], V[E[:, 1]])
        ie = int(np.argmin(de))
        return dv[iv], int(verts[iv]), de[ie], (int(E[ie, 0]), int(E[ie, 1]), float(t[ie]))

    def _snap(self, P, first):
        mesh = self.mesh
        h = mesh.mean_edge_length
        tv, te = _VERTEX_TOL * h, _EDGE_TOL * h
        out, far, worst = [], 0, 0.0
        cur = first
        for p in P:
            faces = set(point_faces(mesh, cur))
            sp = None
            for level in range(3):
                if level == 2:
                    verts, E = np.flatnonzero(mesh.is_referenced), mesh.edges
                    far += 1
                else:
                    verts, E = self._candidates(faces)
                dv, v, de, (a, b, t) = self._nearest(p, verts, E)
                if dv <= tv:
                    sp, err = SurfacePoint.vertex(v), dv
                elif de <= te:
                    sp, err = snap_edge_point(a, b, t), de
                if sp is not None:
                    break
                if level == 0:  # widen to the neighbouring faces
                    vs = np.unique(mesh.F[list(faces)].ravel())
                    faces = set(np.concatenate([mesh.vertex_faces(u) for u in vs]).tolist())
            if sp is None:
                raise CurveError(
                    f"curve: potpourri3d returned a point {p.tolist()} that lies on no mesh edge "
                    f"(distance {min(dv, de):.3g})"
                )
            worst = max(worst, err / h)
            if not out or sp != out[-1]:
                out.append(sp)
            cur = sp
        return out, far, worst


def edgeflip_geodesic(mesh: Mesh, curve: SurfaceCurve | Sequence[int], **params: Any) -> BaselineResult:
    """Straighten a vertex-path curve into a locally shortest geodesic (potpourri3d edge flips), in one call.

    Builds an :class:`EdgeFlipStraightener` and calls :meth:`EdgeFlipStraightener.straighten`.

    References
    ----------
    N. Sharp, K. Crane. You can find geodesic paths in triangle meshes by just flipping edges.
    ACM Trans. Graph. 39(6) (2020) 249. doi:10.1145/3414685.3417839.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.initial_curves import dijkstra_curve
    >>> n = 8
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> c0 = dijkstra_curve(mesh, [1, 6 * n + 3])
    >>> res = edgeflip_geodesic(mesh, c0)
    >>> res.curve.length <= c0.length
    True
    """
    return EdgeFlipStraightener(mesh).straighten(curve, **params)


# ====================================================================================================
# registry adapter
from meshlines.registry import SolverEntry as _SolverEntry  # noqa: E402


class EdgeFlipGeodesic(_SolverEntry):
    """Registry entry ``edgeflip_geodesic``: :func:`edgeflip_geodesic` (needs potpourri3d)."""

    solver_class = EdgeFlipStraightener
    solve_method = "straighten"
    name = "edgeflip_geodesic"
    role = "smoother"
    description = "Locally shortest geodesic by intrinsic edge flips (potpourri3d), the t = 0 reference"
    parameters = {}
    defaults = dict(max_iterations=None)
    requirements = ("potpourri3d",)

    def skip(self, mesh: Mesh | None = None, curve: Any = None, **problem: Any) -> tuple[bool, str]:
        if mesh is not None and not mesh.manifold_checked:
            return True, "edgeflip_geodesic needs a manifold mesh"
        if curve is not None and hasattr(curve, "points") and any(p.kind != VERTEX for p in curve.points):
            return True, "edgeflip_geodesic needs a vertex-path initial curve (e.g. a Dijkstra curve)"
        missing = self.missing_requirements()
        if missing:
            return True, f"edgeflip_geodesic needs {missing}: pip install meshlines[test]"
        return False, ""
