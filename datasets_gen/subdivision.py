"""Mesh refinement: 1-to-4 midpoint subdivision (Fig. 18 of the source) and CGAL isotropic remeshing."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_in_range, check_int, check_mesh_arrays

from ._mesh_utils import face_normals_unnormalised, manifold_problems, unique_edges

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["remesh_isotropic", "subdivide_midpoint"]


def subdivide_midpoint(V: ArrayLike, F: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Split every triangle into four by inserting one shared midpoint per edge.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertices.
    F : (m, 3) array_like of int
        Triangles.

    Returns
    -------
    V2 : (n + e, 3) ndarray of float64
        The old vertices (same indices) followed by the e edge midpoints. Midpoint ``n + k`` belongs to
        the k-th undirected edge ``(a, b)``, ``a < b``, in lexicographic order.
    F2 : (4m, 3) ndarray of int64
        Face ``f = (a, b, c)`` with midpoints ``ab, bc, ca`` becomes rows ``4f .. 4f+3``:
        ``(a, ab, ca)``, ``(ab, b, bc)``, ``(ca, bc, c)``, ``(ab, bc, ca)``; orientation is preserved.

    Notes
    -----
    No vertex moves (no smoothing), so the refined mesh is the same piecewise-linear surface: planar input
    stays planar and the area is unchanged. Counts: n + e vertices, 4m faces, 2e + 3m edges. Used for the
    subdivided column of Fig. 18 (``docs/method.md`` §3.4).

    Examples
    --------
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> V2, F2 = subdivide_midpoint(V, [[0, 1, 2]])
    >>> V2[3:].tolist()  # midpoints of edges (0, 1), (0, 2), (1, 2)
    [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.5, 0.5, 0.0]]
    >>> F2.tolist()
    [[0, 3, 4], [3, 1, 5], [4, 5, 2], [3, 5, 4]]
    """
    V, F = check_mesh_arrays(V, F, name="")
    n = V.shape[0]
    E, _ = unique_edges(F)
    mid = 0.5 * (V[E[:, 0]] + V[E[:, 1]])
    # edge id of each face side via a sorted key search
    key = E[:, 0] * n + E[:, 1]

    def side(a, b):
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        return n + np.searchsorted(key, lo * n + hi)

    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    ab, bc, ca = side(a, b), side(b, c), side(c, a)
    F2 = np.empty((4 * F.shape[0], 3), dtype=np.int64)
    F2[0::4] = np.stack([a, ab, ca], axis=1)
    F2[1::4] = np.stack([ab, b, bc], axis=1)
    F2[2::4] = np.stack([ca, bc, c], axis=1)
    F2[3::4] = np.stack([ab, bc, ca], axis=1)
    return np.vstack([V, mid]), F2


def _import_cgal():
    try:
        from CGAL import CGAL_Polygon_mesh_processing as PMP
        from CGAL.CGAL_Kernel import Point_3
        from CGAL.CGAL_Polyhedron_3 import Polyhedron_3
    except ImportError as e:
        raise ImportError(
            "remesh_isotropic needs the CGAL Python bindings; install the 'geometry' extra: "
            "pip install meshlines[geometry]"
        ) from e
    return PMP, Point_3, Polyhedron_3


def _sharp_edges(V, F, angle_deg):
    """Interior edges whose two face normals differ by more than ``angle_deg`` (the feature angle)."""
    Nf = face_normals_unnormalised(V, F)
    Nf = Nf / np.linalg.norm(Nf, axis=1, keepdims=True)
    m = F.shape[0]
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(m), 3)
    key = np.sort(he, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    ks = key[order]
    same = np.all(ks[1:] == ks[:-1], axis=1)
    fa = face[order[:-1][same]]
    fb = face[order[1:][same]]
    cosang = np.clip(np.einsum("ij,ij->i", Nf[fa], Nf[fb]), -1.0, 1.0)
    sharp = cosang < np.cos(np.deg2rad(angle_deg))
    return ks[:-1][same][sharp]


def remesh_isotropic(
    V: ArrayLike,
    F: ArrayLike,
    target_edge_length: float,
    *,
    iterations: int = 3,
    protect_angle_deg: float | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Isotropic remeshing towards a target edge length with CGAL's Polygon Mesh Processing.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertices.
    F : (m, 3) array_like of int
        Triangles of an oriented 2-manifold (boundaries allowed), without zero-area faces.
    target_edge_length : float
        Target edge length (> 0), in the units of ``V``.
    iterations : int, optional
        Number of split / collapse / flip / smooth rounds (≥ 1).
    protect_angle_deg : float, optional
        If given, every interior edge whose two face normals differ by more than this angle (in degrees, in
        (0, 180)) is passed to CGAL as a constrained edge, so sharp creases survive as polylines (constrained
        edges may still be split or collapsed along themselves, never flipped or smoothed away).

    Returns
    -------
    V2 : (k, 3) ndarray of float64
        New vertices.
    F2 : (l, 3) ndarray of int64
        New triangles, with the orientation of the input.

    Notes
    -----
    Builds a ``Polyhedron_3`` from the polygon soup (``polygon_soup_to_polygon_mesh``), calls
    ``isotropic_remeshing(faces, target, P, iterations, constrained_halfedges, False)`` and reads the result
    back. CGAL keeps boundary edges as constrained polylines, so a mesh's border stays in place (its vertices
    stay on the old border). What the binding offers and what it does not: the overload takes a face
    range, the target, the mesh, the iteration count, a halfedge range of constrained edges and the
    ``protect_constraints`` flag; there is no per-vertex constraint map, no sizing field and no
    ``relax_constraints`` option, so only constrained *edges* are supported. ``protect_constraints`` is
    left False because CGAL requires protected edges to be shorter than 4/3 of the target already.

    The input is checked in Python first (CGAL aborts the interpreter on non-manifold soups).
    ``PMP.compute_face_normals`` is never called: it corrupts memory in this binding.

    Examples
    --------
    >>> from meshlines.datasets_gen import cubic_polynomial_surface
    >>> s = cubic_polynomial_surface([0] * 7, n=6)  # flat 6 x 6 grid over [-1, 1]^2, spacing 0.4
    >>> V2, F2 = remesh_isotropic(s.V, s.F, 0.1)
    >>> bool(np.all(V2[:, 2] == 0)), bool(F2.shape[0] > 4 * s.F.shape[0])
    (True, True)
    """
    V, F = check_mesh_arrays(V, F, name="")
    target = check_in_range(target_edge_length, 0.0, None, name="target_edge_length", lo_open=True)
    iterations = check_int(iterations, name="iterations", minimum=1)
    if protect_angle_deg is not None:
        protect_angle_deg = check_in_range(
            protect_angle_deg, 0.0, 180.0, name="protect_angle_deg", lo_open=True, hi_open=True
        )
    area2 = np.linalg.norm(face_normals_unnormalised(V, F), axis=1)
    bad = np.flatnonzero(area2 <= 0)
    if bad.size:
        raise ValueError(f"F: {bad.size} faces have zero area, first ids {bad[:10].tolist()}")
    problems = manifold_problems(F, V.shape[0])
    if problems:
        raise ValueError("F: remeshing needs an oriented 2-manifold; " + "; ".join(problems))
    # drop unused vertices (a Polyhedron_3 cannot hold isolated vertices)
    used = np.unique(F)
    remap = np.full(V.shape[0], -1, dtype=np.int64)
    remap[used] = np.arange(used.size)
    V = V[used]
    F = remap[F]

    PMP, Point_3, Polyhedron_3 = _import_cgal()
    points = PMP.Point_3_Vector()
    for x, y, z in V.tolist():
        points.append(Point_3(x, y, z))
    polygons = PMP.Polygon_Vector()
    for tri in F.tolist():
        ids = PMP.Int_Vector()
        for k in tri:
            ids.append(k)
        polygons.append(ids)
    P = Polyhedron_3()
    PMP.polygon_soup_to_polygon_mesh(points, polygons, P)
    if P.size_of_facets() != F.shape[0] or P.size_of_vertices() != V.shape[0]:
        raise RuntimeError(
            f"CGAL built {P.size_of_vertices()} vertices / {P.size_of_facets()} faces from a soup of "
            f"{V.shape[0]} / {F.shape[0]}"
        )
    verts = list(P.vertices())
    for k, vh in enumerate(verts):
        vh.set_id(k)
    Vp = np.array([[vh.point().x(), vh.point().y(), vh.point().z()] for vh in verts])
    if not np.array_equal(Vp, V):  # the binding inserts the soup's points in order; check, do not assume
        lookup = {tuple(p): k for k, p in enumerate(V.tolist())}
        perm = np.array([lookup[tuple(p)] for p in Vp.tolist()])
        for vh, k in zip(verts, perm.tolist(), strict=True):
            vh.set_id(k)

    constrained = []
    if protect_angle_deg is not None:
        sharp = _sharp_edges(V, F, protect_angle_deg)
        if sharp.shape[0]:
            wanted = set(map(tuple, sharp.tolist()))
            for h in P.halfedges():
                a, b = h.opposite().vertex().id(), h.vertex().id()
                k = (a, b) if a < b else (b, a)
                if k in wanted:
                    constrained.append(h)
                    wanted.discard(k)
    PMP.isotropic_remeshing(list(P.facets()), target, P, iterations, constrained, False)

    verts = list(P.vertices())
    for k, vh in enumerate(verts):
        vh.set_id(k)
    V2 = np.array([[vh.point().x(), vh.point().y(), vh.point().z()] for vh in verts], dtype=np.float64)
    F2 = np.empty((P.size_of_facets(), 3), dtype=np.int64)
    for r, fh in enumerate(P.facets()):
        h = fh.halfedge()
        F2[r] = (h.vertex().id(), h.next().vertex().id(), h.next().next().vertex().id())
    return V2, F2
