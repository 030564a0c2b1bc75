"""Closest-point projection onto a triangle mesh and conversion of the foot points to surface points.

Two back-ends with the same output:

* :class:`SurfaceProjector` queries a CGAL AABB tree over the triangles (``AABB_tree_Triangle_3_soup``, whose
  primitives are numbered in insertion order, so the returned primitive *is* the face id);
* :func:`closest_points_on_triangles` is a vectorised numpy version for a given set of candidate faces (used
  for local projection and as the brute-force oracle in the tests).

A foot point becomes a vertex point when two of its barycentric coordinates vanish, an edge point when one
does (relative tolerance ``snap``), and a face point otherwise.
"""

from __future__ import annotations

import numpy as np

from meshlines.surface_curve import FACE, SurfacePoint

from ._deps import import_aabb

__all__ = [
    "SurfaceProjector",
    "closest_points_on_triangles",
    "surface_point_from_barycentric",
    "surface_points_from_barycentric",
    "barycentric",
    "barycentric_rows",
]

SNAP = 1e-9


def barycentric(p, A, B, C):
    """Barycentric coordinates of ``p`` (projected onto the plane of the triangle ``A, B, C``)."""
    v0, v1, v2 = B - A, C - A, p - A
    d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
    d20, d21 = v2 @ v0, v2 @ v1
    den = d00 * d11 - d01 * d01
    if den <= 0:
        return np.array([1.0, 0.0, 0.0])
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    return np.array([1.0 - v - w, v, w])


def barycentric_rows(P, A, B, C):
    """:func:`barycentric` for each row: ``(k, 3)`` coordinates of ``P[i]`` in the triangle ``A[i], B[i],
    C[i]`` (all ``(k, 3)``).

    The dot products are stacked ``(1, 3) @ (3, 1)`` matrix products, which numpy evaluates with the same
    kernel as the 1-D ``@`` of :func:`barycentric`, so the values are the same to the last bit (tested)."""
    P, A, B, C = (np.asarray(X, dtype=float).reshape(-1, 3) for X in (P, A, B, C))
    v0, v1, v2 = B - A, C - A, P - A

    def dot(a, b):
        return np.matmul(a[:, None, :], b[:, :, None])[:, 0, 0]

    d00, d01, d11 = dot(v0, v0), dot(v0, v1), dot(v1, v1)
    d20, d21 = dot(v2, v0), dot(v2, v1)
    den = d00 * d11 - d01 * d01
    ok = den > 0
    with np.errstate(divide="ignore", invalid="ignore"):  # rows with den <= 0 are overwritten
        v = (d11 * d20 - d01 * d21) / den
        w = (d00 * d21 - d01 * d20) / den
        out = np.c_[1.0 - v - w, v, w]
    out[~ok] = (1.0, 0.0, 0.0)
    return out


def surface_points_from_barycentric(F, faces, bary, *, snap=SNAP):
    """:func:`surface_point_from_barycentric` for many points: faces ``(k,)``, barycentrics ``(k, 3)``.

    The snapping and normalisation are vectorised with the same floating-point operations, so the points
    are equal to those of the scalar function (tested); the rare rows it handles recursively (and invalid
    input) are passed to it."""
    F = np.asarray(F)
    faces = np.asarray(faces, dtype=np.int64)
    bary = np.asarray(bary, dtype=float).reshape(-1, 3)
    w = np.clip(bary, 0.0, None)
    w[w < snap] = 0.0
    tot = w.sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = w / tot[:, None]
    nz = w > 0
    wf = w.copy()
    wf[:, 2] = 1.0 - w[:, 0] - w[:, 1]  # the weights of a face point
    # the checks of SurfacePoint.face_point, for all rows at once (rows that fail go through it and raise)
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(wf).all(axis=1) & (wf.min(axis=1) >= 0) & (np.abs(wf.sum(axis=1) - 1) <= 1e-9)
    out = []
    rows = zip(F[faces].tolist(), faces.tolist(), w.tolist(), wf.tolist(), nz.tolist(), valid.tolist())
    for i, (t, f, wi, wfi, nzi, ok) in enumerate(rows):
        c = nzi[0] + nzi[1] + nzi[2]
        if tot[i] <= 0:
            out.append(SurfacePoint.vertex(t[0]))
        elif c == 3 and ok:  # what SurfacePoint.face_point builds, without its per-point checks
            out.append(SurfacePoint(FACE, tuple(t), tuple(wfi), f))
        elif c == 2:
            a, b = [k for k in range(3) if nzi[k]]
            out.append(SurfacePoint.edge(t[a], t[b], wi[b]))
        elif c == 1:
            out.append(SurfacePoint.vertex(t[nzi.index(True)]))
        else:  # the third weight rounded below 0 (its recursion), or invalid input: the scalar version
            out.append(surface_point_from_barycentric(F, f, bary[i], snap=snap))
    return out


def surface_point_from_barycentric(F, f, bary, *, snap=SNAP):
    """The surface point of face ``f`` with barycentrics ``bary``, snapped to an edge or vertex when a
    coordinate is below ``snap``."""
    w = np.clip(np.asarray(bary, dtype=float), 0.0, None)
    w[w < snap] = 0.0
    tot = w.sum()
    tri = [int(x) for x in F[f]]
    if tot <= 0:
        return SurfacePoint.vertex(tri[0])
    w = w / tot
    nz = np.flatnonzero(w > 0)
    if nz.size == 1:
        return SurfacePoint.vertex(tri[nz[0]])
    if nz.size == 2:
        i, j = int(nz[0]), int(nz[1])
        return SurfacePoint.edge(tri[i], tri[j], float(w[j]))
    # make the three weights sum to 1 exactly enough for SurfacePoint.face_point
    w[2] = 1.0 - w[0] - w[1]
    if w[2] < 0:
        w[2] = 0.0
        return surface_point_from_barycentric(F, f, w, snap=snap)
    return SurfacePoint.face_point(int(f), tri, w)


class SurfaceProjector:
    """Closest points on a triangle mesh through a CGAL AABB tree (built once).

    Parameters
    ----------
    V : (n, 3) array_like of float
    F : (m, 3) array_like of int

    Examples
    --------
    >>> import numpy as np
    >>> V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    >>> F = np.array([[0, 1, 3], [0, 3, 2]])
    >>> proj = SurfaceProjector(V, F)
    >>> X, faces = proj.closest([[0.9, 0.2, 0.5]])
    >>> X.round(6).tolist(), faces.tolist()
    ([[0.9, 0.2, 0.0]], [0])
    """

    def __init__(self, V, F):
        aabb, kernel = import_aabb()
        self.V = np.asarray(V, dtype=float)
        self.F = np.asarray(F, dtype=np.int64)
        self._Point_3 = kernel.Point_3
        tris = self.V[self.F].reshape(-1, 9)
        self._tree = aabb.AABB_tree_Triangle_3_soup()
        self._tree.insert_from_array(tris.tolist())
        self._tree.accelerate_distance_queries()

    def closest(self, X):
        """Closest surface points ``(k, 3)`` and their faces ``(k,)`` for query points ``X`` ``(k, 3)``."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        out = np.empty_like(X)
        faces = np.empty(len(X), dtype=np.int64)
        P3 = self._Point_3
        for i, (x, y, z) in enumerate(X):
            p, f = self._tree.closest_point_and_primitive(P3(float(x), float(y), float(z)))
            out[i] = (p.x(), p.y(), p.z())
            faces[i] = f
        return out, faces

    def locate(self, X, *, snap=SNAP):
        """Project ``X`` and return ``(surface points, positions)``; positions are recomputed from the
        snapped surface points, so they lie exactly on the mesh."""
        P, faces = self.closest(X)
        pts, pos = [], np.empty_like(P)
        for i, (p, f) in enumerate(zip(P, faces)):
            A, B, C = self.V[self.F[f]]
            sp = surface_point_from_barycentric(self.F, f, barycentric(p, A, B, C), snap=snap)
            pts.append(sp)
            pos[i] = sp.position(self.V)
        return pts, pos


def closest_points_on_triangles(p, A, B, C):
    """Closest points on each triangle ``(A[k], B[k], C[k])`` to the point ``p`` (vectorised over k).

    Returns ``(Q, bary)``: the ``(k, 3)`` closest points and their ``(k, 3)`` barycentric coordinates. Voronoi
    regions of the vertices, edges and interior are tested in turn (the classical case analysis).
    """
    p = np.asarray(p, dtype=float)
    A, B, C = (np.atleast_2d(np.asarray(X, dtype=float)) for X in (A, B, C))
    k = A.shape[0]
    ab, ac, ap = B - A, C - A, p - A
    d1 = np.einsum("ij,ij->i", ab, ap)
    d2 = np.einsum("ij,ij->i", ac, ap)
    bp = p - B
    d3 = np.einsum("ij,ij->i", ab, bp)
    d4 = np.einsum("ij,ij->i", ac, bp)
    cp = p - C
    d5 = np.einsum("ij,ij->i", ab, cp)
    d6 = np.einsum("ij,ij->i", ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    bary = np.zeros((k, 3))
    done = np.zeros(k, dtype=bool)

    def put(mask, w):
        nonlocal done
        m = mask & ~done
        bary[m] = w[m]
        done |= m

    one = np.ones(k)
    zero = np.zeros(k)
    put((d1 <= 0) & (d2 <= 0), np.c_[one, zero, zero])
    put((d3 >= 0) & (d4 <= d3), np.c_[zero, one, zero])
    with np.errstate(divide="ignore", invalid="ignore"):
        v = d1 / (d1 - d3)
        put((vc <= 0) & (d1 >= 0) & (d3 <= 0), np.c_[1 - v, v, zero])
        put((d6 >= 0) & (d5 <= d6), np.c_[zero, zero, one])
        w = d2 / (d2 - d6)
        put((vb <= 0) & (d2 >= 0) & (d6 <= 0), np.c_[1 - w, zero, w])
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        put((va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0), np.c_[zero, 1 - w, w])
        den = va + vb + vc
        v = vb / den
        w = vc / den
        put(np.ones(k, dtype=bool), np.c_[1 - v - w, v, w])
    bary = np.nan_to_num(bary, nan=1.0 / 3.0)
    Q = bary[:, :1] * A + bary[:, 1:2] * B + bary[:, 2:] * C
    return Q, bary
