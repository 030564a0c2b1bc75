"""Discrete differential geometry of curves on meshes: unfolding and discrete geodesic curvature.

Implements ``docs/method.md`` §2.3 (Polthier & Schmies' discrete geodesic curvature):

* at an **edge point** (θ = 2π) the two triangles at the edge are unfolded into the plane and the signed
  turning angle ζ of the unfolded polyline is the curvature;
* at a **vertex point** the side angles θ_l, θ_r are measured *on the surface*, by angular coordinates in the
  vertex's one-ring, and κ = (2π/θ)(θ/2 − θ_l) with θ the vertex angle sum;
* at a **face point** the face is planar and κ is the planar turning angle.

Sign convention: κ > 0 means the curve turns left, i.e. counter-clockwise seen from the side the face normals
point to. With this sign a simple closed curve traversed counter-clockwise around a region R satisfies the
discrete Gauss–Bonnet theorem Σκ = 2π − Σ_{v ∈ R} (2π − θ(v)). Polthier's own formula, written with the right
side angle, is the negative of ours; totals use |κ| and do not depend on the sign.

Boundary vertices have no full angle. There the side that does not contain the boundary gap is measured on
the surface and the other side is completed to 2π (θ := 2π), i.e. the vertex is treated as flat. This is a
convention for evaluation only; the smoothing method never moves points onto the boundary.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .surface_curve import EDGE, FACE, VERTEX, CurveError, point_faces

if TYPE_CHECKING:
    from .mesh import Mesh
    from .surface_curve import SurfaceCurve, SurfacePoint

__all__ = [
    "geodesic_curvature",
    "geodesic_curvatures",
    "total_geodesic_curvature",
    "edge_unfolding",
    "vertex_side_angles",
]


def edge_unfolding(mesh: Mesh, a: int, b: int) -> Any:
    """Unfold the two triangles at edge ``(a, b)`` isometrically into the plane.

    ``a`` maps to (0, 0) and ``b`` to (ℓ, 0). The face that runs the edge as ``a -> b`` (counter-clockwise) has
    its third vertex above the line (y > 0), the other below, so the 2D plane is oriented like the surface.

    Returns
    -------
    dict
        ``length``, and for each incident face id its 2D vertex coordinates ``{vertex id: (x, y)}`` under
        ``"faces"``.
    """
    cache = mesh._cache.setdefault("edge_unfolding", {})
    key = (a, b) if a < b else (b, a)
    hit = cache.get(key)
    if hit is not None and key == (a, b):
        return hit
    V = mesh.V
    xa, xb = V[a], V[b]
    ev = xb - xa
    ell = float(np.sqrt(ev @ ev))
    e = ev / ell
    out: dict[str, Any] = {"length": ell, "faces": {}}
    for f in mesh.edge_faces[mesh.edge_id(a, b)]:
        if f < 0:
            continue
        tri = mesh.F[f].tolist()
        c = [v for v in tri if v != a and v != b][0]
        k = tri.index(a)
        ccw = tri[(k + 1) % 3] == b  # face runs a -> b
        d = V[c] - xa
        x = float(d @ e)
        y = float(np.linalg.norm(d - x * e))
        out["faces"][int(f)] = {a: (0.0, 0.0), b: (ell, 0.0), c: (x, y if ccw else -y)}
    if key == (a, b):  # results are cached per mesh (meshes are immutable) in canonical orientation
        cache[key] = out
    return out


def unfold_point(coords, p):
    """2D image of surface point ``p`` whose vertices all have 2D coordinates in ``coords``."""
    x = y = 0.0
    for v, w in zip(p.verts, p.weights):
        cx, cy = coords[v]
        x += w * cx
        y += w * cy
    return x, y


def _face_of(mesh, p, q, candidates):
    common = point_faces(mesh, q) & candidates
    if not common:
        raise CurveError(f"points {p.to_dict()} and {q.to_dict()} share no triangle")
    return min(common)


def turning_angle_2d(P, X, Q):
    """Signed planar turning angle at X of the polyline P -> X -> Q (counter-clockwise positive)."""
    d1x, d1y = X[0] - P[0], X[1] - P[1]
    d2x, d2y = Q[0] - X[0], Q[1] - X[1]
    return math.atan2(d1x * d2y - d1y * d2x, d1x * d2x + d1y * d2y)


def _edge_point_curvature(mesh, prev, p, nxt):
    a, b = p.verts
    unf = edge_unfolding(mesh, a, b)
    faces = set(unf["faces"])
    fp = _face_of(mesh, p, prev, faces)
    fq = _face_of(mesh, p, nxt, faces)
    P = unfold_point(unf["faces"][fp], prev)
    Q = unfold_point(unf["faces"][fq], nxt)
    X = (p.weights[1] * unf["length"], 0.0)
    return turning_angle_2d(P, X, Q)


def _face_point_curvature(mesh, prev, p, nxt):
    f = p.face
    tri = mesh.F[f].tolist()
    V = mesh.V
    o = V[tri[0]]
    e1 = V[tri[1]] - o
    ell = float(np.linalg.norm(e1))
    ex = e1 / ell
    d = V[tri[2]] - o
    x = float(d @ ex)
    y = float(np.linalg.norm(d - x * ex))
    coords = {tri[0]: (0.0, 0.0), tri[1]: (ell, 0.0), tri[2]: (x, y)}
    for q in (prev, nxt):
        if f not in point_faces(mesh, q):
            raise CurveError(f"points {p.to_dict()} and {q.to_dict()} share no triangle")
    return turning_angle_2d(unfold_point(coords, prev), unfold_point(coords, p), unfold_point(coords, nxt))


def angular_coordinate(mesh, ring, q):
    """Angle of surface point ``q`` in the one-ring ``ring``, measured on the surface from spoke 0."""
    v = ring.vertex
    if q.kind == VERTEX:
        w = q.verts[0]
        if w in ring.spokes:
            return ring.phi[ring.spokes.index(w)]
    elif q.kind == EDGE and v in q.verts:
        w = q.verts[1] if q.verts[0] == v else q.verts[0]
        return ring.phi[ring.spokes.index(w)]
    common = point_faces(mesh, q) & set(ring.faces)
    if not common:
        raise CurveError(f"point {q.to_dict()} is not in the one-ring of vertex {v}")
    f = min(common)
    j = ring.faces.index(f)
    # scalar arithmetic on Python floats: this runs for every vertex point of every curve evaluation
    VL = vertex_list(mesh)
    o = VL[v]
    w = VL[ring.spokes[j]]
    x, y, z = point_xyz(VL, q)
    u = (w[0] - o[0], w[1] - o[1], w[2] - o[2])
    d = (x - o[0], y - o[1], z - o[2])
    cx = u[1] * d[2] - u[2] * d[1]
    cy = u[2] * d[0] - u[0] * d[2]
    cz = u[0] * d[1] - u[1] * d[0]
    dot = u[0] * d[0] + u[1] * d[1] + u[2] * d[2]
    return ring.phi[j] + math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), dot)


def vertex_list(mesh):
    """The vertex positions as a list of Python float triples, cached on the mesh (for scalar kernels)."""
    VL = mesh._cache.get("vertex_list")
    if VL is None:
        VL = mesh.V.tolist()
        mesh._cache["vertex_list"] = VL
    return VL


def point_xyz(VL, p):
    """Position of surface point ``p`` as a float triple, from :func:`vertex_list` (cheaper than numpy)."""
    if p.kind == VERTEX:
        return tuple(VL[p.verts[0]])
    x = y = z = 0.0
    for vid, wt in zip(p.verts, p.weights):
        P = VL[vid]
        x += wt * P[0]
        y += wt * P[1]
        z += wt * P[2]
    return (x, y, z)


def vertex_side_angles(
    mesh: Mesh, prev: SurfacePoint, v: int, nxt: SurfacePoint
) -> tuple[float, float, float]:
    """Surface side angles ``(theta_l, theta_r, theta)`` at vertex ``v`` for the path ``prev -> v -> nxt``.

    The left angle is the counter-clockwise sweep from the direction of ``nxt`` to that of ``prev``.
    """
    ring = mesh.one_ring(v)
    ap = angular_coordinate(mesh, ring, prev)
    an = angular_coordinate(mesh, ring, nxt)
    if not ring.theta > 0:
        raise CurveError(f"vertex {v}: its faces have zero angle sum (degenerate one-ring)")
    if not ring.boundary:
        th = ring.theta
        left = (ap - an) % th
        return left, th - left, th
    # open fan: the side between the two directions inside the fan is measured, the other completes 2π
    if ap >= an:
        left = ap - an
        return left, 2 * math.pi - left, 2 * math.pi
    right = an - ap
    return 2 * math.pi - right, right, 2 * math.pi


def geodesic_curvature(mesh: Mesh, prev: SurfacePoint, p: SurfacePoint, nxt: SurfacePoint) -> float:
    """Signed discrete geodesic curvature (radians) at surface point ``p`` between ``prev`` and ``nxt``.

    See the module notes for the definition and the sign.
    """
    if p.kind == EDGE:
        return _edge_point_curvature(mesh, prev, p, nxt)
    if p.kind == VERTEX:
        left, _right, th = vertex_side_angles(mesh, prev, p.verts[0], nxt)
        return (2 * math.pi / th) * (th / 2 - left)
    if p.kind == FACE:
        return _face_point_curvature(mesh, prev, p, nxt)
    raise CurveError(f"p: unknown point kind {p.kind!r}")


def geodesic_curvatures(curve: SurfaceCurve) -> np.ndarray:
    """(N,) signed curvature at every point of ``curve``; 0 at the two end points of an open curve."""
    pts = curve.points
    n = len(pts)
    out = np.zeros(n)
    idx = range(n) if curve.closed else range(1, n - 1)
    for i in idx:
        out[i] = geodesic_curvature(curve.mesh, pts[i - 1], pts[i], pts[(i + 1) % n])
    return out


def total_geodesic_curvature(curve: SurfaceCurve, *, signed: bool = False) -> float:
    """Total discrete geodesic curvature K = Σ|κ_i| (interior points of open curves, all of closed ones).

    Parameters
    ----------
    curve : SurfaceCurve
    signed : bool, optional
        Return Σκ_i instead of Σ|κ_i| (for Gauss–Bonnet checks).

    Examples
    --------
    >>> from meshlines import Mesh, SurfaceCurve, SurfacePoint
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], [[0, 1, 3], [0, 3, 2]])
    >>> c = SurfaceCurve(m, [SurfacePoint.vertex(v) for v in (1, 3, 2)])
    >>> round(total_geodesic_curvature(c), 6)  # a right-angle turn at vertex 3 (θ = π/2, a boundary corner)
    1.570796
    """
    k = geodesic_curvatures(curve)
    return float(k.sum() if signed else np.abs(k).sum())
