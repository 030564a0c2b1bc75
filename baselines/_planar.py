"""Point location and closest points in a planar triangulation (a uv parameter domain) with numpy.

:class:`PlanarLocator` answers the same queries as :class:`~meshlines.baselines._project.SurfaceProjector`
(``closest`` and ``locate``) for a triangle mesh that lies in the plane z = 0, without building a CGAL tree:

* **grid.** Each triangle is filed under the grid cell of the lower-left corner of its bounding box, in the
  finest level of a hierarchy of uniform grids (cell sizes ``c·2^l``, c about the 90th percentile of the
  triangles' box sizes) whose cells are at least as large as the box. A box then lies in a 2 × 2 block of
  cells of its level, so the triangles that can contain a point are those filed in the point's cell and its
  left, lower and lower-left neighbours, on every level. Building it is one sort of the triangles.
* **inside.** A point inside (or on the boundary of) some non-degenerate triangle is its own closest point;
  among several containing triangles (a point on an edge or vertex) the one with the largest smallest
  barycentric coordinate wins, ties to the lower face id.
* **outside.** For the other points the distance d to the nearest boundary vertex bounds the distance to
  the triangulation from above, so only triangles whose box is within d of the point can hold the closest
  point; those are found in the grid and searched exactly with
  :func:`~meshlines.baselines._project.closest_points_on_triangles`.

The answers are those of the brute-force search over all triangles (tested), which the AABB tree gives too.
"""

from __future__ import annotations

import numpy as np

from ._project import SNAP, barycentric_rows, closest_points_on_triangles, surface_points_from_barycentric

__all__ = ["PlanarLocator"]

_PAD = 1.0 + 1e-6  # cells are this much larger than the boxes filed in them (rounding of the cell index)
_CHUNK = 8192  # query points per vectorised batch


class PlanarLocator:
    """Closest points on a triangle mesh in the plane z = 0 (the uv image of a patch).

    Parameters
    ----------
    uv : (n, 2) or (n, 3) array_like of float
        Vertex positions (a third column is ignored; the mesh is taken to lie in z = 0).
    F : (m, 3) array_like of int
        Triangles.
    boundary_vertices : array_like of int, optional
        Vertices on the boundary of the domain. Only used to bound the search for points outside the
        domain, so any set of vertices gives the same answers (the boundary is the fastest; vertices that
        are not used by ``F`` are ignored; default, or if none is left: every vertex used by ``F``).

    Examples
    --------
    >>> import numpy as np
    >>> uv = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], float)
    >>> loc = PlanarLocator(uv, [[0, 1, 3], [0, 3, 2]])
    >>> P, faces = loc.closest([[0.9, 0.2, 0.0], [2.0, 0.5, 0.0]])
    >>> P.tolist(), faces.tolist()
    ([[0.9, 0.2, 0.0], [1.0, 0.5, 0.0]], [0, 0])
    >>> pts, pos = loc.locate([[0.5, 0.5, 0.0]])
    >>> pts[0].kind, pts[0].verts
    ('edge', (0, 3))
    """

    def __init__(self, uv, F, *, boundary_vertices=None):
        uv = np.asarray(uv, dtype=float)
        self.F = np.ascontiguousarray(F, dtype=np.int64).reshape(-1, 3)
        self.uv = np.ascontiguousarray(uv[:, :2])
        self.V = np.c_[self.uv, np.zeros(len(self.uv))]  # 3D positions, z = 0
        m = len(self.F)
        if m == 0:
            raise ValueError("F: the triangulation has no triangles")
        used = np.zeros(len(self.uv), dtype=bool)
        used[self.F.ravel()] = True
        bverts = np.asarray([] if boundary_vertices is None else boundary_vertices, dtype=np.int64).ravel()
        bverts = bverts[used[bverts]]  # only vertices of triangles bound the distance
        self._bverts = bverts if bverts.size else np.flatnonzero(used)
        # per-triangle corner coordinates as contiguous columns (fast elementwise operations)
        Ft = self.F.T.copy()
        ux, uy = self.uv[:, 0].copy(), self.uv[:, 1].copy()
        self._x = [ux[Ft[k]] for k in range(3)]
        self._y = [uy[Ft[k]] for k in range(3)]
        (x0, x1, x2), (y0, y1, y2) = self._x, self._y
        lox, hix = np.minimum(np.minimum(x0, x1), x2), np.maximum(np.maximum(x0, x1), x2)
        loy, hiy = np.minimum(np.minimum(y0, y1), y2), np.maximum(np.maximum(y0, y1), y2)
        self._box = (lox, loy, hix, hiy)
        # signed doubled areas: orientation of each triangle (0 for degenerate ones)
        self._area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
        self._origin = np.array([lox.min(), loy.min()])
        span = np.array([hix.max(), hiy.max()]) - self._origin
        ext = np.maximum(hix - lox, hiy - loy)
        c = float(np.quantile(ext, 0.9))
        if not c > 0:
            c = float(span.max()) if span.max() > 0 else 1.0
        level = np.zeros(m, dtype=np.int64)
        big = ext > c
        if big.any():
            level[big] = np.ceil(np.log2(ext[big] / c)).astype(np.int64)
            level += ext > c * 2.0**level  # rounding of log2
        self._levels = []  # (level, cell size, nx, ny, key offset)
        key = np.empty(m, dtype=np.int64)
        offset = 0
        for lev in np.unique(level):
            cs = c * 2.0 ** int(lev) * _PAD
            nx, ny = (np.floor(span / cs).astype(np.int64) + 1).tolist()
            sel = level == lev
            ij = self._cell(np.c_[lox[sel], loy[sel]], cs, nx, ny)
            key[sel] = offset + ij[:, 1] * nx + ij[:, 0]
            self._levels.append((int(lev), cs, nx, ny, offset))
            offset += nx * ny
        order = np.argsort(key, kind="stable")  # stable: increasing face ids within a cell
        self._idx = order
        self._ptr = np.zeros(offset + 1, dtype=np.int64)
        np.cumsum(np.bincount(key, minlength=offset), out=self._ptr[1:])

    # ------------------------------------------------------------------------------------------------
    def _cell(self, X, cs, nx, ny):
        ij = np.floor((X - self._origin) / cs)
        return np.c_[np.clip(ij[:, 0], 0, nx - 1), np.clip(ij[:, 1], 0, ny - 1)].astype(np.int64)

    def _gather(self, cells_lo, cells_hi, offset, nx):
        """Triangle ids filed in the cell rectangles ``[cells_lo, cells_hi]`` (inclusive, per query) of one
        level: returns ``(query index, face)`` pairs."""
        q_all, f_all = [], []
        rows = cells_hi[:, 1] - cells_lo[:, 1] + 1
        for dy in range(int(rows.max(initial=0))):
            ok = np.flatnonzero(rows > dy)
            y = cells_lo[ok, 1] + dy
            start = self._ptr[offset + y * nx + cells_lo[ok, 0]]
            stop = self._ptr[offset + y * nx + cells_hi[ok, 0] + 1]
            cnt = stop - start
            tot = int(cnt.sum())
            if tot == 0:
                continue
            q = np.repeat(ok, cnt)
            first = np.cumsum(cnt) - cnt
            pos = np.repeat(start - first, cnt) + np.arange(tot)
            q_all.append(q)
            f_all.append(self._idx[pos])
        if not q_all:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        return np.concatenate(q_all), np.concatenate(f_all)

    def containing_faces(self, X):
        """For each point of ``X`` ``(k, 2 or 3)``: a triangle containing it (closed), or -1 if none does."""
        X = np.atleast_2d(np.asarray(X, dtype=float))[:, :2]
        out = np.full(len(X), -1, dtype=np.int64)
        for i in range(0, len(X), _CHUNK):  # bounded memory for the (point, candidate) pairs
            out[i : i + _CHUNK] = self._containing(X[i : i + _CHUNK])
        return out

    def _containing(self, X):
        out = np.full(len(X), -1, dtype=np.int64)
        q_parts, f_parts = [], []
        for _, cs, nx, ny, offset in self._levels:
            hi = self._cell(X, cs, nx, ny)
            lo = np.maximum(hi - 1, 0)
            q, f = self._gather(lo, hi, offset, nx)
            q_parts.append(q)
            f_parts.append(f)
        q = np.concatenate(q_parts)
        f = np.concatenate(f_parts)
        if q.size == 0:
            return out
        px, py = X[q, 0], X[q, 1]
        xs = [c[f] for c in self._x]
        ys = [c[f] for c in self._y]
        # edge functions: area2 * barycentric coordinate of the opposite vertex
        s = np.empty((len(q), 3))
        for k_, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
            s[:, k_] = (xs[j] - xs[i]) * (py - ys[i]) - (ys[j] - ys[i]) * (px - xs[i])
        A2 = self._area2[f]
        sign = np.sign(A2)
        inside = (sign != 0) & np.all(s * sign[:, None] >= 0, axis=1)
        if not inside.any():
            return out
        q, f = q[inside], f[inside]
        score = (s[inside] / A2[inside, None]).min(axis=1)
        order = np.lexsort((f, -score, q))  # per query: largest smallest barycentric, then lowest face
        q, f = q[order], f[order]
        first = np.r_[True, q[1:] != q[:-1]]
        out[q[first]] = f[first]
        return out

    def closest(self, X):
        """Closest points ``(k, 3)`` on the triangulation and their faces ``(k,)`` for query points ``X``
        ``(k, 3)`` (or ``(k, 2)``; the z coordinate is ignored, the closest points have z = 0)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        k = len(X)
        P = np.zeros((k, 3))
        P[:, :2] = X[:, :2]
        faces = self.containing_faces(X)
        for i in np.flatnonzero(faces < 0):
            P[i], faces[i] = self._closest_outside(P[i])
        return P, faces

    def _closest_outside(self, x):
        Vb = self.uv[self._bverts]
        r2 = float(((Vb - x[:2]) ** 2).sum(axis=1).min())  # the squared distance bounds the distance's
        r = np.sqrt(r2) * (1.0 + 1e-12)  # (with a little slack for the cells)
        f = []
        for _, cs, nx, ny, offset in self._levels:
            lo = np.maximum(self._cell((x[:2] - r)[None], cs, nx, ny) - 1, 0)
            hi = self._cell((x[:2] + r)[None], cs, nx, ny)
            f.append(self._gather(lo, hi, offset, nx)[1])
        f = np.sort(np.concatenate(f))
        lox, loy, hix, hiy = (b[f] for b in self._box)
        dx = np.maximum(np.maximum(lox - x[0], x[0] - hix), 0.0)
        dy = np.maximum(np.maximum(loy - x[1], x[1] - hiy), 0.0)
        f = f[dx * dx + dy * dy <= r2]  # boxes farther than the bound hold no closer point (exact: the
        # nearest vertex's triangles pass, as dx, dy <= its coordinate differences in floating point too)
        tri = self.V[self.F[f]]
        Q, _ = closest_points_on_triangles(x, tri[:, 0], tri[:, 1], tri[:, 2])
        j = int(np.argmin(((Q - x) ** 2).sum(axis=1)))  # ties: the lowest face id
        return Q[j], int(f[j])

    def locate(self, X, *, snap=SNAP):
        """Closest points of ``X`` as ``(surface points, positions)``, like
        :meth:`SurfaceProjector.locate <meshlines.baselines._project.SurfaceProjector.locate>`: snapped to
        vertices and edges (relative tolerance ``snap``), positions recomputed from the surface points."""
        P, faces = self.closest(X)
        tri = self.V[self.F[faces]]
        bary = barycentric_rows(P, tri[:, 0], tri[:, 1], tri[:, 2])
        pts = surface_points_from_barycentric(self.F, faces, bary, snap=snap)
        pos = np.empty_like(P)
        for i, sp in enumerate(pts):
            pos[i] = sp.position(self.V)
        return pts, pos
