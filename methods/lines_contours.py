"""Contours (silhouettes) of a mesh for a camera (``docs/feature-lines.md`` §4.1, dissertation 4.2.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_choice, check_vec3
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, mesh_edge_lines, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["contours", "view_vectors", "front_facing", "Contours"]

_KINDS = ("smooth", "mesh")


def _check_vec(x, name):
    return check_vec3(x, name=name)


def _camera(view, camera):
    if camera is not None:
        return None, _check_vec(camera, "camera")
    v = _check_vec(view, "view")
    nv = np.linalg.norm(v)
    if nv == 0:
        raise ValueError("view: the view direction must be non-zero")
    return v / nv, None


def view_vectors(
    points: ArrayLike, *, view: ArrayLike = (0.0, 0.0, 1.0), camera: ArrayLike | None = None
) -> np.ndarray:
    """Unit vectors from ``points`` towards the viewer.

    Parameters
    ----------
    points : (k, 3) array_like of float
    view : (3,) array_like of float, optional
        Orthographic camera: the direction *towards* the viewer (the negated viewing direction), used when
        ``camera`` is None. Default +z (looking down the −z axis).
    camera : (3,) array_like of float, optional
        Perspective camera position; ``v = (camera − p)/|camera − p|``.

    Returns
    -------
    (k, 3) ndarray of float

    Examples
    --------
    >>> view_vectors([[0.0, 0, 0]], camera=[0, 0, 2.0]).tolist()
    [[0.0, 0.0, 1.0]]
    """
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    v, c = _camera(view, camera)
    if c is None:
        return np.broadcast_to(v, P.shape).copy()
    d = c - P
    n = np.sqrt(np.einsum("ij,ij->i", d, d))[:, None]  # faster than np.linalg.norm(axis=1) on (n, 3)
    return np.divide(d, n, out=np.zeros_like(d), where=n > 0)


def front_facing(
    mesh: Mesh, *, view: ArrayLike = (0.0, 0.0, 1.0), camera: ArrayLike | None = None
) -> np.ndarray:
    """(m,) bool: faces with ``⟨N_f, v⟩ > 0`` (front facing); the others, including edge-on faces, are back.

    For a perspective camera ``v`` is taken at the face's first vertex; the sign of ``⟨N_f, c − p⟩`` is the
    same for every point ``p`` of the face's plane.
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    v, c = _camera(view, camera)
    N = mesh.face_normals
    if c is None:
        return N @ v > 0
    return np.einsum("ij,ij->i", N, c - mesh.V[mesh.F[:, 0]]) > 0


_STRENGTHS = ("radius", "unit")


def _radius_strength(mesh, geo, N, Vv, s, camera, idx=None):
    """Per vertex: the radius of curvature across the contour, ``1/|κ_r|``, over the distance to the eye
    (perspective), clipped to the bounding-box diagonal (see :func:`contours`).

    ``idx``: compute it at these vertices only (``N``, ``Vv``, ``s`` are then given at them); the others get
    0. Every value is computed by the same element-wise formulas either way."""
    w = Vv - s[:, None] * N
    wn = np.linalg.norm(w, axis=1)
    w = w / np.where(wn > 0, wn, 1.0)[:, None]
    if idx is None:
        kr = np.abs(geo.normal_curvature(w))
    else:
        from meshlines.diffgeo import _dot, quadratic_form

        u, v = geo.frames
        kr = np.abs(quadratic_form(geo.curvature_tensor[idx], _dot(w, u[idx]), _dot(w, v[idx])))
    bb = mesh.bounding_box
    diag = float(np.linalg.norm(bb[1] - bb[0])) or 1.0
    rad = np.minimum(np.divide(1.0, kr, out=np.full_like(kr, diag), where=kr > 1.0 / diag), diag)
    if camera is not None:
        d = np.linalg.norm((mesh.V if idx is None else mesh.V[idx]) - camera, axis=1)
        rad = rad / np.where(d > 0, d, 1.0) * diag  # dimension of a length, like the orthographic case
    if idx is None:
        return rad
    out = np.zeros(mesh.n_vertices)
    out[idx] = rad
    return out


def contours(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    kind: str = "smooth",
    trim_inside: bool = False,
    strength: str = "radius",
    preset: str | None = None,
) -> LineSet:
    """Contours of ``mesh`` seen from an orthographic direction or a perspective camera.

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: unit direction towards the viewer (default ``(0, 0, 1)``; normalised here).
        Ignored when ``camera`` is given.
    camera : (3,) array_like of float, optional
        Perspective camera position.
    kind : {'smooth', 'mesh'}, optional
        ``"smooth"`` (default): the zero set of ``s_i = ⟨n_i, v_i⟩`` interpolated linearly in each face
        (Hertzmann & Zorin 2000), with ``n_i`` the :class:`~meshlines.diffgeo.DiffGeo` vertex normals and
        ``v_i`` the unit vector from vertex ``i`` to the viewer. ``"mesh"``: the mesh edges between a
        front-facing and a back-facing face (``⟨N_f, v⟩ > 0`` versus ``≤ 0``), the dissertation's discrete
        contour.
    trim_inside : bool, optional
        Smooth contours only: drop the parts where the radial curvature is negative (``κ_r sin²θ < 0``), the
        contour generator's hidden, "inside" part on a smooth surface (rtsc's trimming). Default False.
    strength : {'radius', 'unit'}, optional
        The strength that drawings turn into stroke weight (contours are never filtered by it).
        ``"radius"`` (default): the radius of curvature of the surface across the contour, ``1/|κ_r|`` in
        the direction of the projected view vector, divided by the distance to the eye for a perspective
        camera (times the bounding-box diagonal, so it stays a length) and clipped to the bounding-box
        diagonal. Reason: the image-space distance between the contour and the nearby isophotes grows with
        this radius, so strokes are thick where the surface turns away slowly (the body of an animal) and
        thin at tight folds (ears, gyri), the "isophote distance" rule of Goodwin et al. 2007 [3]_, and a
        drawing's widths vary instead of being uniform. ``"unit"``: strength 1 (constant width).
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's contours, replacing ``kind``, ``trim_inside`` and ``strength``: smooth
        contours drawn only where ``κ_r > 0`` (its ``test_c``, ``draw_isolines(ndotv, kr, ...)``), in one
        width. Default None.

    Returns
    -------
    LineSet
        Label ``"contour"``, strength as chosen by ``strength``. Mesh contours attribute each edge to its
        front face (strength: the mean of its two vertices).

    Notes
    -----
    View-dependent and first order. Boundary edges are not mesh contours (they have one face).

    References
    ----------
    .. [1] A. Hertzmann, D. Zorin, "Illustrating smooth surfaces", SIGGRAPH 2000, doi:10.1145/344779.345074.
    .. [2] K. Lawonn, Illustrative Visualization of Medical Data Sets, dissertation, Magdeburg 2014,
       Sec. 4.2.1.
    .. [3] T. Goodwin, I. Vollick, A. Hertzmann, "Isophote distance: a shading approach to artistic stroke
       thickness", NPAR 2007, doi:10.1145/1274871.1274878.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=3)
    >>> ls = contours(Mesh(s.V, s.F), view=(0, 0, 1))  # the equator z = 0
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2]).max() < 0.01)
    (1, True)
    >>> mesh_ls = contours(Mesh(s.V, s.F), view=(0, 0, 1), kind="mesh")
    >>> mesh_ls.n_polylines
    1
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    from .lines_presets import preset_params

    kw = preset_params("contours", preset, {"kind": kind, "trim_inside": trim_inside, "strength": strength})
    kind, trim_inside, strength = kw["kind"], kw["trim_inside"], kw["strength"]
    check_choice(kind, _KINDS, name="kind")
    check_choice(strength, _STRENGTHS, name="strength")
    v, c = _camera(view, camera)
    params = {
        "view": None if v is None else v.tolist(),
        "camera": None if c is None else c.tolist(),
        "kind": kind,
        "trim_inside": bool(trim_inside),
        "strength": strength,
        "preset": preset,
    }
    geo = DiffGeo.of(mesh)
    N = geo.normals
    Vv = view_vectors(mesh.V, view=view, camera=camera)
    s = np.einsum("ij,ij->i", N, Vv)
    sv = None
    if strength == "radius" and (kind == "mesh" or trim_inside):
        sv = _radius_strength(mesh, geo, N, Vv, s, c)
    elif strength == "radius":
        # the strength is read at the corners of the faces the contour crosses only: compute it there
        F = mesh.F
        neg = (s < 0).view(np.uint8)
        cnt = neg[F[:, 0]] + neg[F[:, 1]] + neg[F[:, 2]]
        idx = np.unique(F[(cnt != 0) & (cnt != 3)])
        sv = _radius_strength(mesh, geo, N[idx], Vv[idx], s[idx], c, idx=idx)
    meta = {"method": "contours", "params": params}
    if kind == "mesh":
        front = front_facing(mesh, view=view, camera=camera)
        ef = mesh.edge_faces
        inner = (ef >= 0).all(axis=1)
        fa = front[np.maximum(ef[:, 0], 0)]
        fb = front[np.maximum(ef[:, 1], 0)]
        ids = np.flatnonzero(inner & (fa != fb))
        if not ids.size:
            return LineSet.empty(mesh, ("contour",), meta=meta)
        face = np.where(fa[ids], ef[ids, 0], ef[ids, 1])
        es = None if sv is None else sv[mesh.edges[ids]].mean(axis=1)
        return mesh_edge_lines(mesh, ids, strength=es, faces=face, label="contour", meta=meta)
    gate = None
    if trim_inside:
        w = Vv - s[:, None] * N  # projected view vector, |w| = sin θ
        gate = geo.normal_curvature(w)  # κ_r sin²θ
    return zero_crossings(mesh, s, gate=gate, strength=sv, label="contour", meta=meta)


class Contours(_Entry):
    """Registry entry ``contours`` (:func:`contours`)."""

    name = "contours"
    role = "lines"
    description = "Contours: zero set of n·v (smooth) or front/back face edges (mesh), dissertation 4.2.1"
    parameters = {"kind": ["smooth", "mesh"]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "kind": "smooth",
        "trim_inside": False,
        "strength": "radius",
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return contours(mesh, **self.check_params(params))
