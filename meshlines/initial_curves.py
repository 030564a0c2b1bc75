"""Initial surface curves, drawn the way the method's users draw them.

* :func:`dijkstra_curve`: control vertices joined by shortest edge paths (Dijkstra with Euclidean edge
  lengths), open or closed (``docs/method.md`` §2.4);
* :func:`plane_cut_curve`: the intersection of the mesh with a plane (CGAL ``Polygon_mesh_slicer``), snapped to
  a surface curve of edge points;
* :func:`snap_polyline`: an arbitrary 3D polyline near the surface, snapped to the nearest vertices and joined
  by Dijkstra paths.

The shortest paths use :func:`scipy.sparse.csgraph.dijkstra` on the mesh's edge graph, so the core needs no
compiled geometry library; the tests compare the path lengths with libigl's ``dijkstra``.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
from scipy.sparse import csgraph

from ._validation import check_choice, check_int
from .surface_curve import CurveError, SurfaceCurve, SurfacePoint

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .mesh import Mesh

__all__ = [
    "dijkstra_path",
    "dijkstra_curve",
    "find_hairpins",
    "farthest_point_picks",
    "HairpinWarning",
    "plane_cut_curve",
    "snap_polyline",
    "curve_on_mesh",
]


def _check_vertex(mesh, v, name):
    v = check_int(v, name=name, minimum=0)
    if v >= mesh.n_vertices:
        raise ValueError(f"{name}: vertex {v} out of range [0, {mesh.n_vertices})")
    if not mesh.is_referenced[v]:
        raise ValueError(f"{name}: vertex {v} belongs to no face")
    return v


def dijkstra_path(mesh: Mesh, source: int, target: int) -> list[int]:
    """Shortest edge path from ``source`` to ``target`` as a list of vertex ids (both included).

    Raises
    ------
    ValueError
        If the vertices lie on different connected components (no path exists).
    """
    source = _check_vertex(mesh, source, "source")
    target = _check_vertex(mesh, target, "target")
    if source == target:
        return [source]
    if mesh.components[source] != mesh.components[target]:
        raise ValueError(
            f"control vertices {source} and {target} lie on different connected components "
            f"({mesh.components[source]} and {mesh.components[target]}): no edge path joins them"
        )
    _, pred = csgraph.dijkstra(
        mesh.vertex_adjacency, indices=source, return_predecessors=True, min_only=False
    )
    path = [target]
    while path[-1] != source:
        p = int(pred[path[-1]])
        if p < 0:  # pragma: no cover - excluded by the component check
            raise ValueError(f"no edge path from {source} to {target}")
        path.append(p)
    return path[::-1]


class HairpinWarning(UserWarning):
    """:func:`dijkstra_curve` pruned a retraced spur (a leg that runs back along the previous one)."""


HAIRPINS = ("prune", "keep")


def find_hairpins(points: Sequence[SurfacePoint], *, closed: bool = False) -> list[tuple[int, int]]:
    """Hairpins of a point sequence: tips ``i`` whose two neighbours coincide (``p[i-1] == p[i+1]``).

    At such a tip the curve turns back on itself (|κ| = π, zero width). The *depth* of a hairpin is the
    number of edges the curve retraces: the largest r with ``p[i-j] == p[i+j]`` for j = 1..r.

    Parameters
    ----------
    points : sequence
        Vertex ids or :class:`SurfacePoint` objects (anything comparable with ``==``).
    closed : bool, optional
        Whether the sequence is a closed loop (indices wrap).

    Returns
    -------
    list of (int, int)
        ``(tip index, depth)`` per hairpin, by tip index.

    Examples
    --------
    >>> find_hairpins([0, 1, 2, 3, 2, 1, 5])
    [(3, 2)]
    """
    p = list(points)
    n = len(p)
    out = []
    for i in range(n) if closed else range(1, n - 1):
        r = 0
        while 2 * (r + 1) < n + (0 if closed else 1):
            j = r + 1
            a, b = i - j, i + j
            if not closed and (a < 0 or b >= n):
                break
            if p[a % n] != p[b % n]:
                break
            r = j
        if r:
            out.append((i, r))
    return out


def _prune_spurs(path, picks, closed):
    """Remove every retraced spur of a vertex path: the excursion to the tip and back is cut, the curve
    turns where the legs part. ``picks`` is a list of (control index, path index). Returns the new path,
    the surviving picks and one (tip control index or None, lost control indices, turn vertex, depth) per
    spur."""
    path = list(path)
    tags = [-1] * len(path)  # control index of each path position (-1: not a pick)
    for c, k in picks:
        tags[k] = c
    spurs = []
    while len(path) >= (3 if closed else 2):
        found = find_hairpins(path, closed=closed)
        if not found:
            break
        i, r = found[0]
        n = len(path)
        keep, twin = (i - r) % n, (i + r) % n  # the same vertex: where the legs part
        if tags[keep] < 0 and tags[twin] >= 0:
            tags[keep] = tags[twin]
        drop = {(i + d) % n for d in range(-r + 1, r + 1)}
        lost = sorted(tags[k] for k in drop if tags[k] >= 0 and k not in (twin, i))
        spurs.append((tags[i] if tags[i] >= 0 else None, lost, int(path[keep]), r))
        path = [v for k, v in enumerate(path) if k not in drop]
        tags = [c for k, c in enumerate(tags) if k not in drop]
    return path, [(c, k) for k, c in enumerate(tags) if c >= 0], spurs


def dijkstra_curve(
    mesh: Mesh, control_vertices: Sequence[int], *, closed: bool = False, hairpins: str = "prune"
) -> SurfaceCurve:
    """Join control vertices by Dijkstra shortest edge paths into a surface curve of vertex points.

    Parameters
    ----------
    mesh : Mesh
    control_vertices : sequence of int
        At least two vertex ids (three for a closed curve); consecutive ones must differ.
    closed : bool, optional
        Also join the last control vertex back to the first.
    hairpins : {"prune", "keep"}, optional
        A leg that starts by running back along the previous one makes a *hairpin*: a zero-width
        excursion to the pick and back, where a point's two neighbours coincide and |κ| = π.
        ``"prune"`` (default) cuts every such spur back to the vertex where the two legs part, so the
        curve no longer reaches that pick, and warns (:class:`HairpinWarning`) naming the pick.
        ``"keep"`` returns the raw joined path.

    Returns
    -------
    SurfaceCurve
        Vertex points only; junction vertices appear once. ``curve.picks`` holds the curve indices of the
        control vertices still on the curve; ``curve.hairpins`` reports ``found`` (``(tip index, depth)``
        per hairpin of the raw path, see :func:`find_hairpins`) and ``pruned`` (one dict per pruned spur:
        the control index of its tip pick or None, the vertex where the curve now turns, the depth).

    Raises
    ------
    TypeError
        If a control vertex id is not an integer.
    ValueError
        If an id is out of range or unreferenced, two consecutive ids are equal, the vertices lie on different
        connected components, or an open curve's joined path has fewer than 3 points (it would have no
        interior point to measure or smooth).

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]],
    ...          [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
    >>> [p.verts[0] for p in dijkstra_curve(m, [0, 2])]
    [0, 1, 2]
    """
    # check each id: casting with dtype=int64 would silently truncate 1.5 to 1 (integral floats are accepted)
    cv = [
        check_int(int(v) if isinstance(v, float) and v.is_integer() else v, name=f"control_vertices[{i}]")
        for i, v in enumerate(np.asarray(control_vertices).ravel().tolist())
    ]
    need = 3 if closed else 2
    if len(cv) < need:
        raise ValueError(f"control_vertices: need at least {need} vertices, got {len(cv)}")
    for i, v in enumerate(cv):
        _check_vertex(mesh, v, f"control_vertices[{i}]")
    hairpins = check_choice(hairpins, HAIRPINS, name="hairpins")
    legs = list(zip(cv[:-1], cv[1:])) + ([(cv[-1], cv[0])] if closed else [])
    path = [cv[0]]
    picks = [(0, 0)]
    for i, (a, b) in enumerate(legs):
        if a == b:
            raise ValueError(f"control_vertices[{i}] and its successor are the same vertex {a}")
        leg = dijkstra_path(mesh, a, b)
        path.extend(leg[1:])
        if i + 1 < len(cv):
            picks.append((i + 1, len(path) - 1))
    if closed:
        path = path[:-1]
    found = find_hairpins(path, closed=closed)
    pruned = []
    if found and hairpins == "prune":
        path, picks, spurs = _prune_spurs(path, picks, closed)
        for tag, lost, turn, depth in spurs:
            pruned.append(
                dict(
                    control_index=tag,
                    pick=None if tag is None else cv[tag],
                    lost=[cv[c] for c in lost],
                    turn=turn,
                    depth=depth,
                )
            )
        what = "; ".join(
            (f"pick {d['pick']}" if d["pick"] is not None else "a spur")
            + f" (retraced {d['depth']} edge(s); the curve now turns at vertex {d['turn']}"
            + (f", picks {d['lost']} are off the curve)" if d["lost"] else ")")
            for d in pruned
        )
        warnings.warn(
            f"dijkstra_curve: pruned retraced leg(s): {what}; pass hairpins='keep' for the raw path",
            HairpinWarning,
            stacklevel=2,
        )
    if len(path) < need or (not closed and len(path) < 3):
        why = " after pruning its retraced legs (hairpins='keep' keeps them)" if pruned else ""
        raise ValueError(
            f"control_vertices: the joined path has only {len(path)} points{why}; need at least 3"
        )
    curve = SurfaceCurve(
        mesh, [SurfacePoint.vertex(v) for v in path], closed=closed, picks=sorted(k for _, k in picks)
    )
    curve.hairpins = dict(found=found, pruned=pruned)
    return curve


def farthest_point_picks(mesh, k, *, rng):
    """``k`` control vertices spread over the mesh by farthest-point sampling, as users' picks in tests.

    Graph distance over the mesh edges (Euclidean lengths); the first pick is
    ``numpy.random.default_rng(rng).integers(n_vertices)``, each next one the vertex farthest from all
    earlier picks (on its connected component); ``docs/method.md`` §3.5. One definition for the studies, the
    scripts and the tests, so a seed gives the picks the project's reports quote (cow, seed 1: 1306, 2735,
    2440, 2576).

    Parameters
    ----------
    mesh : Mesh
    k : int >= 1
    rng : int or numpy.random.Generator
        The seed (or generator) of the first pick.

    Returns
    -------
    list of int
    """
    import scipy.sparse as sp

    k = check_int(k, name="k", minimum=1)
    V, E = mesh.V, mesh.edges
    w = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    G = sp.coo_matrix((w, (E[:, 0], E[:, 1])), shape=(len(V), len(V))).tocsr()
    G = G + G.T
    picks = [int(np.random.default_rng(rng).integers(len(V)))]
    d = csgraph.dijkstra(G, indices=picks[0])
    for _ in range(k - 1):
        d[~np.isfinite(d)] = -1
        picks.append(int(np.argmax(d)))
        d = np.minimum(d, csgraph.dijkstra(G, indices=picks[-1]))
    return picks


def snap_polyline(mesh: Mesh, polyline: ArrayLike, *, closed: bool = False) -> SurfaceCurve:
    """Snap a 3D polyline near the surface to the nearest mesh vertices and join them by Dijkstra paths.

    Consecutive polyline points that snap to the same vertex are merged.
    """
    from scipy.spatial import cKDTree

    P = np.asarray(polyline, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
        raise ValueError(f"polyline: expected shape (k, 3) with k >= 2, got {P.shape}")
    if not np.all(np.isfinite(P)):
        raise ValueError("polyline: contains NaN or inf")
    ref = np.flatnonzero(mesh.is_referenced)
    tree = cKDTree(mesh.V[ref])
    _, idx = tree.query(P)
    verts = ref[idx]
    cv = [int(verts[0])]
    for v in verts[1:]:
        if v != cv[-1]:
            cv.append(int(v))
    if closed and len(cv) > 1 and cv[-1] == cv[0]:
        cv.pop()
    return dijkstra_curve(mesh, cv, closed=closed)


def plane_cut_curve(
    mesh: Mesh,
    origin: ArrayLike,
    normal: ArrayLike,
    *,
    component: int | None = None,
    seed: ArrayLike | None = None,
) -> SurfaceCurve:
    """The intersection of the mesh with a plane, as a surface curve of edge (and vertex) points.

    The intersection polylines come from CGAL's ``Polygon_mesh_slicer``; every point is snapped to the mesh
    edge it lies on, so the result is an exact surface curve.

    Parameters
    ----------
    mesh : Mesh
    origin, normal : (3,) array_like
        A point of the plane and its normal.
    component : int, optional
        Only consider polylines on this connected component (a label of :attr:`Mesh.components`).
    seed : (3,) array_like, optional
        When the plane cuts several polylines, return the one closest to this point (default: the longest).

    Raises
    ------
    ValueError
        If the plane misses the mesh (or the selected component), or an argument is malformed.
    ImportError
        If the CGAL bindings (extra ``geometry``) are not installed.
    """
    try:
        from CGAL.CGAL_Kernel import Plane_3, Point_3, Vector_3
        from CGAL.CGAL_Polygon_mesh_processing import Polygon_mesh_slicer, Polylines
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("plane_cut_curve needs CGAL: pip install meshlines[geometry]") from e
    o = np.asarray(origin, dtype=float).ravel()
    nrm = np.asarray(normal, dtype=float).ravel()
    if o.shape != (3,) or nrm.shape != (3,) or not np.all(np.isfinite(np.r_[o, nrm])):
        raise ValueError("origin, normal: expected finite 3-vectors")
    if np.linalg.norm(nrm) == 0:
        raise ValueError("normal: must be non-zero")
    if seed is not None:
        seed = np.asarray(seed, dtype=float).ravel()
        if seed.shape != (3,) or not np.all(np.isfinite(seed)):
            raise ValueError(f"seed: expected a finite 3-vector, got {seed.tolist()}")
    if component is not None:
        component = check_int(component, name="component", minimum=0, maximum=mesh.n_components - 1)
    from ._cgal import to_polyhedron

    P = to_polyhedron(mesh)
    slicer = Polygon_mesh_slicer(P)
    polys = Polylines()
    slicer.slice(Plane_3(Point_3(*o), Vector_3(*nrm)), polys)
    lines = [np.array([[q.x(), q.y(), q.z()] for q in line]) for line in polys]
    lines = [ln for ln in lines if len(ln) >= 2]
    if not lines:
        raise ValueError("origin, normal: the plane does not intersect the mesh")
    if component is not None:

        def on_component(ln):  # the component of the edge (or vertex) the polyline's first point lies on
            return mesh.components[_snap_to_plane_crossings(mesh, ln[:1], o, nrm)[0].verts[0]] == component

        lines = [ln for ln in lines if on_component(ln)]
        if not lines:
            raise ValueError(f"component: the plane does not intersect component {component}")
    if seed is not None:
        line = min(lines, key=lambda ln: float(np.min(np.linalg.norm(ln - seed, axis=1))))
    else:
        line = max(lines, key=lambda ln: float(np.linalg.norm(np.diff(ln, axis=0), axis=1).sum()))
    closed = bool(np.linalg.norm(line[0] - line[-1]) <= 1e-12 * (1 + np.abs(line).max()))
    if closed:
        line = line[:-1]
    pts = _snap_to_plane_crossings(mesh, line, o, nrm)
    dedup = [pts[0]]
    for p in pts[1:]:
        if p != dedup[-1]:
            dedup.append(p)
    if closed and len(dedup) > 1 and dedup[0] == dedup[-1]:
        dedup.pop()
    return SurfaceCurve(mesh, dedup, closed=closed and len(dedup) >= 3)


def _snap_to_plane_crossings(mesh, line, o, nrm):
    """Map slicer points to the exact plane crossings of mesh edges (vertex points where the plane hits one)."""
    from scipy.spatial import cKDTree

    nrm = nrm / np.linalg.norm(nrm)
    d = (mesh.V - o) @ nrm
    scale = mesh.mean_edge_length
    on = np.abs(d) <= 1e-12 * scale
    E = mesh.edges
    da, db = d[E[:, 0]], d[E[:, 1]]
    cross = (np.sign(da) * np.sign(db) < 0) & ~on[E[:, 0]] & ~on[E[:, 1]]
    cand_pts, cand = [], []
    for e in np.flatnonzero(cross):
        a, b = int(E[e, 0]), int(E[e, 1])
        s = da[e] / (da[e] - db[e])
        cand.append(SurfacePoint.edge(a, b, s))
        cand_pts.append((1 - s) * mesh.V[a] + s * mesh.V[b])
    for v in np.flatnonzero(on & mesh.is_referenced):
        cand.append(SurfacePoint.vertex(int(v)))
        cand_pts.append(mesh.V[v])
    if not cand:
        raise CurveError("plane cut: no mesh edge crosses the plane")
    tree = cKDTree(np.asarray(cand_pts))
    dist, idx = tree.query(line)
    if np.max(dist) > 1e-6 * scale:
        raise CurveError("plane cut: slicer output does not lie on mesh edges (mesh and slicer disagree)")
    return [cand[i] for i in idx]


def curve_on_mesh(mesh: Mesh, curve: Any, *, closed: bool = False) -> SurfaceCurve:
    """The curve a smoother works on: a :class:`SurfaceCurve` on ``mesh`` (rebound when it lives on a mesh
    with the same connectivity), or control vertex ids joined by Dijkstra paths (``closed`` closes the loop).

    Raises
    ------
    CurveError
        If the curve lives on a mesh with other connectivity, or has fewer than 3 points.
    """
    if isinstance(curve, SurfaceCurve):
        if curve.mesh is not mesh:
            if curve.mesh.n_vertices != mesh.n_vertices or not np.array_equal(curve.mesh.F, mesh.F):
                raise CurveError("curve: the curve lives on a different mesh than the solver's")
            curve = SurfaceCurve(mesh, curve.points, closed=curve.closed)
    else:
        curve = dijkstra_curve(mesh, curve, closed=closed)
    if len(curve) < 3:
        raise CurveError(f"curve: needs at least 3 points to be smoothed, got {len(curve)}")
    return curve
