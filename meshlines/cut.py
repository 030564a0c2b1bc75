"""Cutting a mesh along a surface curve into two meshes (the paper's decomposition and resection use case).

The curve's points become vertices: every edge point is inserted into its edge, the faces the curve crosses
are split along the curve's segments, and the refined mesh is separated into the faces on the curve's left
and on its right. The refinement is exact: each original face is partitioned into planar triangles in its own
plane, so the two parts' areas sum to the mesh's area and their shared boundary is the curve, point for
point.

Procedure (per original face, vectorised where it matters)
----------------------------------------------------------
1. Vertex points keep their vertex; edge points get a new vertex on their edge (points of one edge closer
   than ``tol`` in the edge parameter are one vertex).
2. A face's boundary polygon lists its corners and the new vertices on its edges in counter-clockwise order.
   Each curve segment that lies inside exactly one face is a *chord* of that face's polygon; chords of a
   simple curve do not cross, so they cut the (convex) polygon into convex pieces.
3. Each piece is fanned from a corner whose fan has no zero-area triangle, or, if no corner has one, from a
   new vertex at the piece's centroid (pieces of a triangle with points on all three edges may need it).
4. The faces are grouped into connected components across edges that are not curve segments. The face
   with the directed halfedge ``(u, w)`` of a curve segment ``u → w`` lies on the curve's *left* (for an
   outward-oriented mesh seen from outside); the curve separates the mesh when all left faces form one
   component and all right faces another.

Examples
--------
>>> import numpy as np
>>> from meshlines.testing import icosphere
>>> from meshlines.initial_curves import plane_cut_curve
>>> m = icosphere(2)
>>> c = plane_cut_curve(m, (0, 0, 0.3), (0, 0, 1))
>>> cut = cut_mesh(m, c)
>>> bool(np.isclose(cut.left.face_areas.sum() + cut.right.face_areas.sum(), m.face_areas.sum()))
True
>>> len(cut.left.boundary_loops), len(cut.right.boundary_loops)
(1, 1)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .mesh import Mesh, require_manifold
from .surface_curve import FACE, VERTEX, CurveError, SurfaceCurve, point_faces

__all__ = ["cut_mesh", "CutResult"]


class CutResult(NamedTuple):
    """The outcome of :func:`cut_mesh`.

    Attributes
    ----------
    left, right : Mesh
        The faces on the curve's left and right (for an outward-oriented mesh seen from outside, walking along
        the curve), each with its own vertex numbering.
    V : (n', 3) ndarray of float
    F : (m', 3) ndarray of int
        The refined mesh: the input with the curve's points inserted as vertices.
    side : (m',) ndarray of int
        Per refined face: 0 left, 1 right, -1 in a component the curve does not touch.
    curve_vertices : (p,) ndarray of int
        The refined-mesh vertex of each curve point, in curve order (repeated points removed).
    left_vertices, right_vertices : ndarray of int
        For each vertex of ``left`` / ``right``, its id in the refined mesh.
    """

    left: Mesh
    right: Mesh
    V: np.ndarray
    F: np.ndarray
    side: np.ndarray
    curve_vertices: np.ndarray
    left_vertices: np.ndarray
    right_vertices: np.ndarray


def _tri_area2(P, a, b, c):
    return float(np.linalg.norm(np.cross(P[b] - P[a], P[c] - P[a])))


def _split_polygon(poly, u, w):
    """Split polygon ``poly`` (vertex list) along the chord ``u–w``; None if the chord is a polygon side."""
    i, j = poly.index(u), poly.index(w)
    n = len(poly)
    if (j - i) % n in (1, n - 1):
        return None
    if i > j:
        i, j = j, i
    return [poly[i : j + 1], poly[j:] + poly[: i + 1]]


def _fan(poly, P, min_area2):
    """Triangles of a convex polygon without zero-area ones, or None if no corner's fan avoids them."""
    n = len(poly)
    for s in range(n):
        tris = [(poly[s], poly[(s + i) % n], poly[(s + i + 1) % n]) for i in range(1, n - 1)]
        if all(_tri_area2(P, *t) > min_area2 for t in tris):
            return tris
    return None


def _check_curve(mesh, curve):
    if not isinstance(curve, SurfaceCurve):
        raise TypeError(f"curve: expected a meshlines.SurfaceCurve, got {type(curve).__name__}")
    if curve.mesh is not mesh:
        if curve.mesh.n_vertices != mesh.n_vertices or not np.array_equal(curve.mesh.F, mesh.F):
            raise CurveError("curve: the curve lives on a different mesh")
        curve = SurfaceCurve(mesh, curve.points, closed=curve.closed)
    for i, p in enumerate(curve.points):
        if p.kind == FACE:
            raise CurveError(
                f"curve: points[{i}] lies inside face {p.face}; cutting needs vertex and edge points "
                "(snap the curve with meshlines.initial_curves.snap_polyline)"
            )
    if not curve.closed:
        bv = mesh.is_boundary_vertex
        be = mesh.is_boundary_edge

        def on_boundary(p):
            if p.kind == VERTEX:
                return bool(bv[p.verts[0]])
            return bool(be[mesh.edge_id(*p.verts)])

        if not (on_boundary(curve.points[0]) and on_boundary(curve.points[-1])):
            raise CurveError(
                "curve: an open curve must start and end on the mesh boundary to cut the mesh; "
                "close it or extend it to the boundary"
            )
    return curve


def cut_mesh(mesh: Mesh, curve: SurfaceCurve, *, tol: float = 1e-9) -> CutResult:
    """Split ``mesh`` along ``curve`` into the parts on the curve's left and right.

    Parameters
    ----------
    mesh : Mesh
        A manifold, consistently oriented triangle mesh.
    curve : SurfaceCurve
        A simple curve of vertex and edge points on ``mesh``: closed, or open from boundary to boundary.
    tol : float, optional
        Edge points of one edge whose parameters differ by less than ``tol`` are one vertex; fan triangles
        with less than ``tol²`` times the face's doubled area count as zero-area. Default 1e-9.

    Returns
    -------
    CutResult

    Raises
    ------
    CurveError
        The curve is not on ``mesh``, has face points, is open without both ends on the boundary, passes
        through a point twice (not simple), or does not separate the mesh.

    Notes
    -----
    See the module docs. Points of the curve are shared by both parts; each part's boundary (together with
    any mesh boundary) contains the curve as a loop or an arc.
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    mesh = require_manifold(mesh, what="cutting")
    tol = float(tol)
    if not (np.isfinite(tol) and 0 < tol < 1e-2):
        raise ValueError(f"tol: expected a small positive number, got {tol!r}")
    curve = _check_curve(mesh, curve)
    V0, F0 = mesh.V, mesh.F
    n0 = len(V0)
    new_pos: list[np.ndarray] = []
    edge_pts: dict[tuple[int, int], list[tuple[float, int]]] = {}  # (a, b) -> list of (s, vid)

    def vid_of(p):
        if p.kind == VERTEX:
            return p.verts[0]
        a, b = p.verts
        s = p.s
        lst = edge_pts.setdefault((a, b), [])
        for s2, v2 in lst:
            if abs(s2 - s) < tol:
                return v2
        v = n0 + len(new_pos)
        new_pos.append((1 - s) * V0[a] + s * V0[b])
        lst.append((s, v))
        return v

    pts = curve.points
    vids = [vid_of(p) for p in pts]
    # drop consecutive repeats (points merged by tol)
    keep = [i for i in range(len(vids)) if i == 0 or vids[i] != vids[i - 1]]
    if curve.closed and len(keep) > 1 and vids[keep[-1]] == vids[keep[0]]:
        keep.pop()
    pts = [pts[i] for i in keep]
    vids = [vids[i] for i in keep]
    if len(set(vids)) != len(vids):
        seen: dict[int, int] = {}
        for i, v in enumerate(vids):
            if v in seen:
                raise CurveError(
                    f"curve: points[{seen[v]}] and points[{i}] coincide; the curve is not simple"
                )
            seen[v] = i
    need = 3 if curve.closed else 2
    if len(vids) < need:
        raise CurveError(f"curve: needs at least {need} distinct points to cut, got {len(vids)}")
    P = np.vstack([V0, np.asarray(new_pos).reshape(-1, 3)]) if new_pos else V0.copy()

    # chords per face, and the cut edges
    n_seg = len(vids) if curve.closed else len(vids) - 1
    chords: dict[int, list[tuple[int, int]]] = {}
    cut_edges = []
    for i in range(n_seg):
        j = (i + 1) % len(vids)
        u, w = vids[i], vids[j]
        cut_edges.append((u, w))
        common = point_faces(mesh, pts[i]) & point_faces(mesh, pts[j])
        if len(common) == 1:
            chords.setdefault(next(iter(common)), []).append((u, w))
        elif not common:
            raise CurveError(f"curve: points[{keep[i]}] and points[{keep[j]}] share no face")

    touched = set(chords)
    for a, b in edge_pts:
        e = mesh.edge_id(a, b)
        touched.update(int(f) for f in mesh.edge_faces[e] if f >= 0)
    touched = np.array(sorted(touched), dtype=np.int64)
    keep_face = np.ones(len(F0), dtype=bool)
    keep_face[touched] = False
    new_faces = [F0[keep_face]]
    extra: list[list[int]] = []
    face_area2 = 2 * mesh.face_areas
    for f in touched.tolist():
        poly = []
        for k in range(3):
            a, b = int(F0[f, k]), int(F0[f, (k + 1) % 3])
            poly.append(a)
            key = (a, b) if a < b else (b, a)
            on = edge_pts.get(key, [])
            # parameter measured from a
            on = sorted(((s if a < b else 1 - s), v) for s, v in on)
            poly.extend(v for _, v in on)
        pieces = [poly]
        for u, w in chords.get(f, []):
            for k, pc in enumerate(pieces):
                if u in pc and w in pc:
                    split = _split_polygon(pc, u, w)
                    if split is not None:
                        pieces[k : k + 1] = split
                    break
            else:
                raise CurveError(
                    f"curve: the segment between vertices {u} and {w} crosses another in face {f}"
                )
        min_area2 = tol * tol * face_area2[f]
        for pc in pieces:  # pieces hold corners and edge points only, all in P (centroids are never reused)
            tris = _fan(pc, P, min_area2)
            if tris is None:  # fan from the centroid instead
                c = len(P) + len(extra)
                extra.append(P[pc].mean(axis=0))
                tris = [(c, pc[i], pc[(i + 1) % len(pc)]) for i in range(len(pc))]
            new_faces.append(np.asarray(tris, dtype=np.int64).reshape(-1, 3))
    if extra:
        P = np.vstack([P, np.asarray(extra)])
    F = np.vstack(new_faces)

    # face components across edges that are not cut
    m = len(F)
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    hf = np.tile(np.arange(m), 3)
    nV = len(P)
    key = np.minimum(he[:, 0], he[:, 1]) * nV + np.maximum(he[:, 0], he[:, 1])
    cut_keys = np.array([min(u, w) * nV + max(u, w) for u, w in cut_edges], dtype=np.int64)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    same = ks[1:] == ks[:-1]
    pa, pb = hf[order[:-1][same]], hf[order[1:][same]]
    open_ = ~np.isin(ks[:-1][same], cut_keys)
    adj = coo_matrix((np.ones(int(open_.sum())), (pa[open_], pb[open_])), shape=(m, m))
    _, comp = connected_components(adj, directed=False)

    # the face holding halfedge (u, w) is on the left of u -> w
    he_key = he[:, 0] * nV + he[:, 1]
    lookup = dict(zip(he_key.tolist(), hf.tolist()))
    left_c, right_c = set(), set()
    for u, w in cut_edges:
        fl = lookup.get(u * nV + w)
        fr = lookup.get(w * nV + u)
        if fl is not None:
            left_c.add(int(comp[fl]))
        if fr is not None:
            right_c.add(int(comp[fr]))
    if len(left_c) != 1 or len(right_c) != 1 or left_c == right_c:
        raise CurveError(
            "curve: does not separate the mesh into a left and a right part "
            f"(left side in {len(left_c)} component(s), right side in {len(right_c)}, shared: "
            f"{bool(left_c & right_c)})"
        )
    lc, rc = left_c.pop(), right_c.pop()
    side = np.full(m, -1, dtype=np.int64)
    side[comp == lc] = 0
    side[comp == rc] = 1

    def part(mask):
        Fp = F[mask]
        used = np.unique(Fp)
        remap = np.full(nV, -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        return Mesh(P[used], remap[Fp], name=f"{mesh.name}-part"), used

    left, lv = part(side == 0)
    right, rv = part(side == 1)
    return CutResult(left, right, P, F, side, np.asarray(vids, dtype=np.int64), lv, rv)
