"""Turn a sequence of located points on a mesh into a valid surface curve of edge crossings.

The baselines produce their results as points *on* the surface that are not necessarily in a common triangle
(spline samples, projected optimisation variables, smoothed and re-projected points, geodesic polylines). This
module joins consecutive points by a walk across the faces in between:

* **plane walk.** For points P, Q take the plane through P that contains the chord Q − P and the surface
  normal n (the mean face normal at P and Q, or a fixed normal, e.g. +z for a parameter-domain mesh). Start in
  the faces of P; in every face containing the current point, intersect the plane with the face's edges and
  step to the intersection that goes furthest along the chord. Stop when the current point shares a triangle
  with Q. On a planar mesh this is the exact straight segment PQ; on a curved mesh it is the normal section
  through P and Q, which is what closest-point projection of the chord gives for short chords.
* **subdivision.** If the walk fails (it passes Q without reaching Q's faces, hits the boundary, or the chord
  is parallel to the normal), the chord is split at the projection of its midpoint (when a projector is given)
  and both halves are traced, to a fixed depth.
* **strip fallback.** If that fails too, the faces of P and Q are joined by a shortest path in the dual graph
  (face centroids, searched within a few chord lengths), and P and Q by the shortest path through that strip of
  triangles (the funnel algorithm of :func:`meshlines.sleeve.strip_shortest_path`): a locally straight path,
  so it does not wander along mesh edges that other parts of the curve use.
* **vertex fallback.** If no such strip exists, P and Q are joined through the nearest vertices of their faces
  and a Dijkstra edge path; this always succeeds on a connected mesh, so the output is always a valid curve.

:func:`clean_points` then removes what the joining leaves behind: consecutive duplicates, interior face points
whose neighbours already share a triangle (the input samples), and back-and-forth spikes ``x, y, x``.
Every step preserves the adjacency invariant of :class:`~meshlines.SurfaceCurve`.
"""

from __future__ import annotations

import numpy as np

from meshlines.initial_curves import dijkstra_path
from meshlines.surface_curve import EDGE, FACE, VERTEX, SurfacePoint, point_faces

__all__ = ["trace_points", "clean_points", "snap_edge_point", "chain_kinds"]

_SNAP_T = 1e-10  # edge parameters this close to 0 or 1 become vertex points


def snap_edge_point(a, b, t):
    """Edge point ``(1 - t) x_a + t x_b`` snapped to a vertex when ``t`` is within 1e-10 of 0 or 1."""
    if t <= _SNAP_T:
        return SurfacePoint.vertex(a)
    if t >= 1.0 - _SNAP_T:
        return SurfacePoint.vertex(b)
    return SurfacePoint.edge(a, b, t)


def _shares(mesh, p, q):
    return bool(point_faces(mesh, p) & point_faces(mesh, q))


def _mean_normal(mesh, p, q):
    faces = list(point_faces(mesh, p) | point_faces(mesh, q))
    n = mesh.face_normals[faces].sum(axis=0)
    nn = float(np.linalg.norm(n))
    return n / nn if nn > 0 else None


def _cross(a, b):
    """``np.cross`` of two 3-vectors (the same products and differences, without its overhead)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _row_dots(X, y):
    """``[x @ y for x in X]`` as floats: stacked ``(1, 3) @ (3, 1)`` products, which numpy evaluates with
    the kernel of the 1-D ``@`` (the same values to the last bit), in one call."""
    return np.matmul(X[:, None, :], y[:, None])[:, 0, 0].tolist()


def _walk(mesh, sp, P, sq, Q, normal):
    """Plane walk from ``sp`` (at P) to ``sq`` (at Q): the crossings strictly between them, or None."""
    V, F = mesh.V, mesh.F
    d = Q - P
    dd = float(d @ d)
    if dd == 0.0:
        return None
    n = normal if normal is not None else _mean_normal(mesh, sp, sq)
    if n is None:
        return None
    pn = _cross(d, n)
    pl = float(np.linalg.norm(pn))
    if pl <= 1e-12 * np.sqrt(dd):
        return None
    pn = pn / pl
    eps = 1e-12 * mesh.mean_edge_length
    target = point_faces(mesh, sq)
    out = []
    cur, prog = sp, 0.0
    for _ in range(mesh.n_faces + 8):
        if point_faces(mesh, cur) & target:
            return out
        best, best_prog = None, prog + 1e-12
        for f in point_faces(mesh, cur):
            tri = F[f].tolist()
            s = _row_dots(V[tri] - P, pn)
            cands = []
            for k in range(3):
                if abs(s[k]) <= eps:
                    cands.append((SurfacePoint.vertex(tri[k]), V[tri[k]]))
            for k in range(3):
                i, j = k, (k + 1) % 3
                si, sj = s[i], s[j]
                if abs(si) <= eps or abs(sj) <= eps or (si > 0) == (sj > 0):
                    continue
                t = si / (si - sj)
                x = snap_edge_point(tri[i], tri[j], t)
                cands.append((x, x.position(V)))
            for x, pos in cands:
                if x == cur:
                    continue
                pr = float((pos - P) @ d) / dd
                if pr > best_prog:
                    best, best_prog = x, pr
        if best is None or best_prog > 1.0 + 1e-9:
            return None
        out.append(best)
        cur, prog = best, best_prog
    return None  # pragma: no cover - progress is strictly monotone, so the loop ends earlier


def _vertex_fallback(mesh, sp, P, sq, Q):
    """Join sp and sq through the nearest vertices of their faces and a Dijkstra edge path."""
    V, F = mesh.V, mesh.F

    def nearest(s, X):
        verts = np.unique(F[list(point_faces(mesh, s))].ravel())
        return int(verts[np.argmin(np.linalg.norm(V[verts] - X, axis=1))])

    u = sp.verts[0] if sp.kind == VERTEX else nearest(sp, P)
    w = sq.verts[0] if sq.kind == VERTEX else nearest(sq, Q)
    path = dijkstra_path(mesh, u, w)
    return [SurfacePoint.vertex(v) for v in path]


def _dual_graph(mesh):
    """Face adjacency across interior edges, weighted by centroid distance (memoised per mesh)."""
    hit = mesh._cache.get("trace_dual_graph")
    if hit is None:
        import scipy.sparse as sps

        ef = mesh.edge_faces
        inner = np.flatnonzero((ef[:, 0] >= 0) & (ef[:, 1] >= 0))
        C = mesh.V[mesh.F].mean(axis=1)
        f0, f1 = ef[inner, 0], ef[inner, 1]
        w = np.linalg.norm(C[f0] - C[f1], axis=1) + 1e-300
        n = mesh.n_faces
        G = sps.coo_matrix((np.r_[w, w], (np.r_[f0, f1], np.r_[f1, f0])), shape=(n, n)).tocsr()
        hit = (G, mesh.edges[inner], f0, f1)
        mesh._cache["trace_dual_graph"] = hit
    return hit


def _strip_fallback(mesh, sp, P, sq, Q):
    """Shortest path from sp to sq through a strip of faces found in the dual graph, or None."""
    from scipy.sparse import csgraph

    from meshlines.sleeve import strip_shortest_path

    G, _, _, _ = _dual_graph(mesh)
    src = sorted(point_faces(mesh, sp))
    dst = set(point_faces(mesh, sq))
    if not src or not dst:
        return None
    limit = 4.0 * float(np.linalg.norm(Q - P)) + 4.0 * mesh.mean_edge_length
    dist, pred, origin = csgraph.dijkstra(
        G, indices=src, min_only=True, return_predecessors=True, limit=limit
    )
    goal = min(dst, key=lambda f: dist[f])
    if not np.isfinite(dist[goal]):
        return None
    faces = [int(goal)]
    while pred[faces[-1]] >= 0:
        faces.append(int(pred[faces[-1]]))
    faces.reverse()
    edges = []
    for f, g in zip(faces[:-1], faces[1:], strict=True):
        common = sorted(set(mesh.F[f].tolist()) & set(mesh.F[g].tolist()))
        if len(common) != 2:
            return None
        edges.append(tuple(common))
    if not edges:
        return None
    try:
        crossing = strip_shortest_path(mesh, sp, edges, sq)
    except (ValueError, ZeroDivisionError):  # pragma: no cover - a degenerate strip
        return None
    if crossing is None:
        return None
    out = []
    for x in crossing:
        if x != sp and x != sq and (not out or out[-1] != x):
            out.append(x)
    chain = [sp] + out + [sq]
    if all(_shares(mesh, a, b) or a == b for a, b in zip(chain[:-1], chain[1:], strict=True)):
        return out
    return None


def _trace_pair(mesh, sp, P, sq, Q, normal, locate, depth, stats):
    if sp == sq or _shares(mesh, sp, sq):
        return [sq]
    mid = _walk(mesh, sp, P, sq, Q, normal)
    if mid is not None:
        stats["walked"] += 1
        return mid + [sq]
    strip = _strip_fallback(mesh, sp, P, sq, Q)
    if strip is not None:
        stats["strip"] += 1
        return strip + [sq]
    if locate is not None and depth > 0:
        mid_x = 0.5 * (P + Q)
        pts, pos = locate(mid_x)
        sm, M = pts[0], pos[0]
        # a foot point further from the chord's midpoint than half the chord is on another sheet of the
        # surface (the chord cuts through a thin part): do not subdivide there
        near = float(np.linalg.norm(M - mid_x)) <= 0.5 * float(np.linalg.norm(Q - P))
        if near and sm != sp and sm != sq:
            stats["subdivided"] += 1
            left = _trace_pair(mesh, sp, P, sm, M, normal, locate, depth - 1, stats)
            right = _trace_pair(mesh, sm, M, sq, Q, normal, locate, depth - 1, stats)
            return left + right
    stats["fallback"] += 1
    return _vertex_fallback(mesh, sp, P, sq, Q) + [sq]


def trace_points(mesh, points, positions, *, closed=False, normal=None, locate=None, max_depth=8):
    """Join located surface points into a chain of surface points with the adjacency invariant.

    Parameters
    ----------
    mesh : Mesh
    points : sequence of SurfacePoint
        The located points, in order.
    positions : (k, 3) array_like of float
        Their positions on ``mesh``.
    closed : bool
        Also join the last point back to the first.
    normal : (3,) array_like, optional
        A fixed normal for the walk plane (``(0, 0, 1)`` for a mesh in the xy plane); default: the mean face
        normal around each pair.
    locate : callable, optional
        ``locate(X) -> (points, positions)`` projecting ``(k, 3)`` query points onto ``mesh``; enables the
        subdivision step.
    max_depth : int
        Subdivision depth before the vertex fallback.

    Returns
    -------
    (list of SurfacePoint, dict)
        The chain (for a closed curve the first point is not repeated; it still needs
        :func:`clean_points`), and counts ``walked``, ``strip``, ``subdivided``, ``fallback``.
    """
    pts = list(points)
    X = np.asarray(positions, dtype=float)
    if normal is not None:
        normal = np.asarray(normal, dtype=float)
    stats = {"walked": 0, "strip": 0, "subdivided": 0, "fallback": 0}
    out = [pts[0]]
    n = len(pts)
    for i in range(n if closed else n - 1):
        j = (i + 1) % n
        out += _trace_pair(mesh, pts[i], X[i], pts[j], X[j], normal, locate, max_depth, stats)
    if closed:
        out.pop()  # the walk ended at the first point again
    return out, stats


def clean_points(mesh, points, *, closed=False):
    """Remove consecutive duplicates, redundant interior face points and ``x, y, x`` spikes.

    The two end points of an open chain are never removed. The result keeps the adjacency invariant if the
    input has it.
    """
    pts = list(points)
    changed = True
    while changed:
        changed = False
        # consecutive duplicates
        dedup = [pts[0]]
        for p in pts[1:]:
            if p != dedup[-1]:
                dedup.append(p)
        if closed:
            while len(dedup) > 1 and dedup[-1] == dedup[0]:
                dedup.pop()
        if len(dedup) != len(pts):
            changed = True
        pts = dedup
        n = len(pts)
        if n < 3:
            break
        keep = [True] * n
        idx = range(n) if closed else range(1, n - 1)
        for i in idx:
            if not keep[i]:
                continue
            prev = (i - 1) % n
            while not keep[prev]:
                prev = (prev - 1) % n
            nxt = (i + 1) % n
            if prev == i or nxt == i or prev == nxt:
                continue
            p, a, b = pts[i], pts[prev], pts[nxt]
            if p.kind == FACE and _shares(mesh, a, b) and a != b:
                keep[i] = False
                changed = True
                continue
            # spike a, p, a: drop p and the second a (never an end point of an open chain)
            if a == b and (closed or nxt != n - 1):
                keep[i] = False
                keep[nxt] = False
                changed = True
        pts = [p for p, k in zip(pts, keep) if k]
        if closed and len(pts) < 3:
            break
    return pts


def chain_kinds(points):
    """Counts of vertex, edge and face points in a chain (for ``info``)."""
    out = {VERTEX: 0, EDGE: 0, FACE: 0}
    for p in points:
        out[p.kind] += 1
    return out
