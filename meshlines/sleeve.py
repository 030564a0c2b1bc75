"""Shortest path through the triangle strip ("sleeve") that a surface curve crosses.

A run of consecutive edge points p_1 … p_m between two anchor points A and B crosses the triangles
T_0, T_1, …, T_m, where T_{i-1} and T_i are the two faces of the edge carrying p_i. That strip develops
isometrically into the plane (each triangle unfolded across the edge it shares with its predecessor); there
the edges carrying the points are the *portals* of a simple polygon, and the shortest path from A to B that
stays inside the strip is found by the funnel algorithm (Lee & Preparata 1984; Hershberger & Snoeyink 1994)
in one pass over the portals. The path is straight except at strip vertices where it wraps around the
funnel's inner side; those become vertex points of the new run. :func:`strip_shortest_path` takes any
sequence of portal edges whose consecutive members share one face (the smoothing method adds the spokes of
a vertex point's inner side, so the strip fans round it); portal end points at the funnel's apex vertex
constrain nothing.

Within its strip this path is the limit of the smoothing method's t = 0 sweeps on the run with A and B held:
each edge move of the method puts a point onto the unfolded straight line of its neighbours, and the fixed
point of those moves (with points allowed to reach the strip's vertices) is the shortest path in the strip.
:class:`meshlines.methods.CurveSmoother` uses it for ``straighten="sleeve"``.

Examples
--------
>>> from meshlines import SurfacePoint
>>> from meshlines.testing import graph_grid
>>> mesh = graph_grid(6, extent=2.5)  # flat, spacing 1: vertex j*6 + i at (i - 2.5, j - 2.5)
>>> a, b = SurfacePoint.vertex(0), SurfacePoint.vertex(8)  # (0, 0) -> (2, 1) in grid units
>>> [(p.kind, p.verts, round(p.s, 12), idx) for p, idx in sleeve_shortest_path(
...     mesh, a, [SurfacePoint.edge(1, 7, 0.2)], b)]
[('edge', (1, 7), 0.5, [0])]
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Sequence

from .geometry import unfold_point
from .surface_curve import EDGE, SurfacePoint, point_faces

if TYPE_CHECKING:
    from .mesh import Mesh

#: a point of the developed strip
XY = tuple[float, float]
#: a portal as ``(left_vertex, left_xy, right_vertex, right_xy)``
Portal = tuple[int, XY, int, XY]
#: a bend of the path as ``(portal index, vertex, xy)``
Bend = tuple[int, int | None, XY]

__all__ = ["strip_faces", "unfold_strip", "funnel", "strip_shortest_path", "sleeve_shortest_path"]

_EPS_S = 1e-6  # snapping of edge parameters to a vertex, relative to the edge (as the smoothing method)


def _edge_faces(mesh, u, w):
    return {int(f) for f in mesh.edge_faces[mesh.edge_id(u, w)] if f >= 0}


def strip_faces(
    mesh: Mesh, a: SurfacePoint, edges: Sequence[Sequence[int]], b: SurfacePoint
) -> list[int] | None:
    """Faces T_0 … T_m of the strip whose portals are ``edges`` (m mesh edges as vertex pairs, in order)
    from anchor ``a`` to anchor ``b``, or None when they do not form a strip: a boundary edge, two
    consecutive portals not sharing exactly one face, or an anchor outside its end triangle.
    """
    m = len(edges)
    if m == 0:
        return None
    fs = [_edge_faces(mesh, u, w) for u, w in edges]
    if any(len(f) != 2 for f in fs):
        return None
    faces: list[Any] = [None] * (m + 1)  # every slot is set to a face id before it is returned
    for i in range(1, m):
        common = fs[i - 1] & fs[i]
        if len(common) != 1:
            return None
        faces[i] = next(iter(common))
    fa, fb = point_faces(mesh, a), point_faces(mesh, b)
    if m == 1:
        f0, f1 = sorted(fs[0])
        if f0 in fa and f1 in fb:
            faces[0], faces[1] = f0, f1
        elif f1 in fa and f0 in fb:
            faces[0], faces[1] = f1, f0
        else:
            return None
    else:
        rest0 = fs[0] - {faces[1]}
        rest1 = fs[-1] - {faces[m - 1]}
        if len(rest0) != 1 or len(rest1) != 1:
            return None
        faces[0], faces[m] = next(iter(rest0)), next(iter(rest1))
    if faces[0] not in fa or faces[m] not in fb:
        return None
    if any(faces[i] == faces[i + 1] for i in range(m)):
        return None
    return faces


def _third(F, f, u, w):
    for v in F[f]:
        v = int(v)
        if v != u and v != w:
            return v
    raise ValueError("degenerate face")


def _place(P, Q, dp, dq, other):
    """The point at distances dp from P and dq from Q on the side of line PQ opposite to ``other``."""
    ex, ey = Q[0] - P[0], Q[1] - P[1]
    L = math.hypot(ex, ey)
    x = (dp * dp - dq * dq + L * L) / (2 * L)
    y = math.sqrt(max(dp * dp - x * x, 0.0))
    ux, uy = ex / L, ey / L
    side = (other[0] - P[0]) * (-uy) + (other[1] - P[1]) * ux  # other's coordinate along the normal
    if side > 0:
        y = -y
    return (P[0] + x * ux - y * uy, P[1] + x * uy + y * ux)


def unfold_strip(
    mesh: Mesh, a: SurfacePoint, edges: Sequence[Sequence[int]], faces: Sequence[int], b: SurfacePoint
) -> tuple[XY, XY, list[Portal]]:
    """Develop the strip (portals ``edges``, triangles ``faces`` from :func:`strip_faces`) into the plane.

    Returns ``(A, B, portals)``: the 2D images of the anchors, and per portal
    ``(left_vertex, left_xy, right_vertex, right_xy)`` as seen when walking from ``a`` to ``b``.
    """
    V, F = mesh.V, mesh.F

    def dist(u, w):
        d = V[u] - V[w]
        return math.sqrt(float(d @ d))

    u0, w0 = edges[0]
    c0 = _third(F, faces[0], u0, w0)
    coords = {u0: (0.0, 0.0), w0: (dist(u0, w0), 0.0)}
    coords[c0] = _place(coords[u0], coords[w0], dist(c0, u0), dist(c0, w0), (0.0, -1.0))
    A = unfold_point(coords, a)
    portals = []
    for i, (u, w) in enumerate(edges):
        behind = _third(F, faces[i], u, w)
        U, W, O = coords[u], coords[w], coords[behind]
        # walking forward crosses from the side of ``behind`` to the other side of the portal
        if (W[0] - U[0]) * (O[1] - U[1]) - (W[1] - U[1]) * (O[0] - U[0]) < 0:
            portals.append((u, U, w, W))
        else:
            portals.append((w, W, u, U))
        ahead = _third(F, faces[i + 1], u, w)
        coords = {u: U, w: W, ahead: _place(U, W, dist(ahead, u), dist(ahead, w), O)}
    B = unfold_point(coords, b)
    return A, B, portals


def _cross(o, p, q):
    """z of (p − o) × (q − o): positive when q is to the left of the ray o → p."""
    return (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])


def funnel(A: XY, B: XY, portals: Sequence[Portal]) -> list[Bend]:
    """Bends of the shortest path from A to B through the portals, as ``(portal index, vertex, xy)``.

    The funnel is the pair of chains from the current apex to the tightest left and right portal end points
    seen so far. A new end point that would cross the other chain makes that chain's tip the next bend
    (apex), and the scan restarts after the portal where the tip was found.
    """
    ends = list(portals) + [(None, B, None, B)]
    bends: list[Bend] = []
    apex_v: int | None
    left_v: int | None
    right_v: int | None
    apex, apex_i, apex_v = A, -1, None
    left, left_i, left_v = A, -1, None
    right, right_i, right_v = A, -1, None
    i = 0
    while i < len(ends):
        lv, L, rv, R = ends[i]
        # a chain whose tip is the apex itself (just restarted, or a fan around the apex vertex) is empty
        left_empty = left_i == apex_i or (apex_v is not None and left_v == apex_v)
        right_empty = right_i == apex_i or (apex_v is not None and right_v == apex_v)
        # an end point that is the apex vertex itself (the strip fans round the apex) constrains nothing
        r_at_apex = apex_v is not None and rv == apex_v
        l_at_apex = apex_v is not None and lv == apex_v
        # the right chain: tighten when R is not to the right of it
        if not r_at_apex and (right_empty or _cross(apex, right, R) >= 0):
            if left_empty or _cross(apex, left, R) < 0:
                right, right_i, right_v = R, i, rv
            else:
                # R crosses the left chain: the left chain's tip is the next bend
                bends.append((left_i, left_v, left))
                apex, apex_i, apex_v = left, left_i, left_v
                right, right_i, right_v = left, left_i, left_v
                i = apex_i + 1
                continue
            right_empty = right_i == apex_i or (apex_v is not None and right_v == apex_v)
        # the left chain, symmetrically
        if not l_at_apex and (left_empty or _cross(apex, left, L) <= 0):
            if right_empty or _cross(apex, right, L) > 0:
                left, left_i, left_v = L, i, lv
            else:
                bends.append((right_i, right_v, right))
                apex, apex_i, apex_v = right, right_i, right_v
                left, left_i, left_v = right, right_i, right_v
                i = apex_i + 1
                continue
        i += 1
    # the goal itself can end up as a chain's tip in the last step; it is not a bend
    return [bd for bd in bends if bd[0] < len(portals)]


def _param_on(U, W, S, E):
    """Parameter along U → W where the segment S → E meets the line UW (clamped to [0, 1])."""
    dx, dy = E[0] - S[0], E[1] - S[1]
    ex, ey = W[0] - U[0], W[1] - U[1]
    den = dx * ey - dy * ex
    if den == 0.0:
        return None
    t = ((U[0] - S[0]) * dy - (U[1] - S[1]) * dx) / den
    return min(max(t, 0.0), 1.0)


def strip_shortest_path(
    mesh: Mesh, a: SurfacePoint, edges: Sequence[Sequence[int]], b: SurfacePoint
) -> list[SurfacePoint] | None:
    """Shortest path from ``a`` to ``b`` through the strip with portals ``edges``: per portal the surface
    point where the path crosses it (an edge point, or a vertex point where it passes through a portal end
    point: at a bend, or within ε_s of it), or None if the portals do not form a strip.
    """
    faces = strip_faces(mesh, a, edges, b)
    if faces is None:
        return None
    A, B, portals = unfold_strip(mesh, a, edges, faces, b)
    bends = funnel(A, B, portals)
    # the path's corners: A, the bends, B, each with the portal index where it sits
    corners = [(-1, None, A)] + bends + [(len(edges), None, B)]
    out = []
    k = 0
    for i, (lv, L, rv, R) in enumerate(portals):
        while k + 1 < len(corners) - 1 and corners[k + 1][0] < i:
            k += 1
        S, E = corners[k], corners[k + 1]
        on_vertex = None
        for c in (S, E):
            if c[1] is not None and c[1] in (lv, rv):
                on_vertex = c[1]
        if on_vertex is None:
            s = _param_on(L, R, S[2], E[2])
            if s is None:
                return None
            if s <= _EPS_S:
                on_vertex = lv
            elif s >= 1 - _EPS_S:
                on_vertex = rv
        if on_vertex is not None:
            out.append(SurfacePoint.vertex(on_vertex))
        else:
            # the portal runs lv -> rv with parameter s; SurfacePoint.edge wants the canonical order
            out.append(SurfacePoint.edge(lv, rv, s) if lv < rv else SurfacePoint.edge(rv, lv, 1.0 - s))
    return out


def sleeve_shortest_path(
    mesh: Mesh, a: SurfacePoint, run: Sequence[SurfacePoint], b: SurfacePoint
) -> list[tuple[SurfacePoint, list[int]]] | None:
    """Shortest path from ``a`` to ``b`` inside the strip crossed by ``run`` (edge points), as a list of
    ``(SurfacePoint, [indices of the run points it replaces])``, or None if the run is not a strip.

    Portals crossed at the same vertex give one vertex point; points that reach an anchor are dropped.
    """
    if not run or any(p.kind != EDGE for p in run):
        return None
    crossing = strip_shortest_path(mesh, a, [p.verts for p in run], b)
    if crossing is None:
        return None
    out: list[tuple[SurfacePoint, list[int]]] = []
    for i, sp in enumerate(crossing):
        if sp == a or sp == b:
            continue
        if out and out[-1][0] == sp:
            out[-1][1].append(i)
        else:
            out.append((sp, [i]))
    return out
