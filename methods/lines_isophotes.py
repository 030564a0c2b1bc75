"""Isophotes: level sets of the Lambertian illumination ``n·l`` (``docs/feature-lines.md`` §4.9, rtsc's
``draw_isophotes``)."""

from __future__ import annotations

import numbers
from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_int
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_contours import _camera, _check_vec
from .lines_presets import preset_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["isophotes", "isophote_levels", "isophote_label", "Isophotes"]


def isophote_levels(levels: int | ArrayLike = 20) -> np.ndarray:
    """The illumination levels ``c`` of :func:`isophotes`, sorted and unique.

    Parameters
    ----------
    levels : int or array_like of float, optional
        An integer ``k ≥ 1`` gives rtsc's ``2k − 1`` evenly spaced levels ``j/k`` for ``j = −(k − 1), ..., k −
        1`` (default 20: 39 levels, ``0`` and ``±0.05, ..., ±0.95``). An array gives the levels themselves,
        each in ``[−1, 1]``.

    Returns
    -------
    (L,) ndarray of float

    Examples
    --------
    >>> isophote_levels(2).tolist()
    [-0.5, 0.0, 0.5]
    >>> isophote_levels([0.5, -0.25, 0.5]).tolist()
    [-0.25, 0.5]
    """
    if isinstance(levels, numbers.Integral) and not isinstance(levels, bool):
        k = check_int(levels, name="levels", minimum=1)
        return np.arange(-(k - 1), k, dtype=np.float64) / k
    if isinstance(levels, (bool, str)) or np.ndim(levels) != 1:
        raise TypeError(f"levels: expected an int or a 1-D array of floats, got {levels!r}")
    try:
        c = np.asarray(levels, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"levels: expected an int or a 1-D array of floats, got {levels!r}") from e
    if c.size == 0:
        raise ValueError("levels: at least one level is needed")
    if not np.all(np.isfinite(c)) or np.any(np.abs(c) > 1):
        raise ValueError(f"levels: n·l levels must be finite and lie in [-1, 1], got {c.tolist()!r}")
    return np.unique(c) + 0.0  # + 0.0 turns −0.0 into 0.0


def isophote_label(level: float) -> str:
    """The line-type label of the isophote ``n·l = level``, e.g. ``'isophote[0.25]'``.

    Examples
    --------
    >>> isophote_label(0.25), isophote_label(-0.5), isophote_label(1 / 3)
    ('isophote[0.25]', 'isophote[-0.5]', 'isophote[0.333333333333]')
    """
    return f"isophote[{float(level) + 0.0:.12g}]"


def _illumination(mesh, light, view, camera):
    N = DiffGeo.of(mesh).normals
    if light is not None:
        lv = _check_vec(light, "light")
        nrm = np.linalg.norm(lv)
        if nrm == 0:
            raise ValueError("light: the light direction must be non-zero")
        return N @ (lv / nrm), lv / nrm
    v, c = _camera(view, camera)  # headlight: l = v, the unit vector towards the viewer
    if c is None:
        return N @ v, None
    D = c - mesh.V
    nrm = np.sqrt(np.einsum("ij,ij->i", D, D))
    inv = np.divide(1.0, nrm, out=np.zeros_like(nrm), where=nrm > 0)
    return np.einsum("ij,ij->i", N, D) * inv, None


def isophotes(
    mesh: Mesh,
    *,
    light: ArrayLike | None = None,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    levels: int | ArrayLike = 4,
    cull_back: bool = False,
    preset: str | None = None,
) -> LineSet:
    """Isophotes of ``mesh``: the curves ``n·l = c`` for several illumination levels ``c`` (docs/feature-lines.md §4.9).

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    light : (3,) array_like of float, optional
        Direction *towards* a distant light (normalised here). Default None: a headlight, ``l = v`` with
        ``v`` the unit vector towards the viewer given by ``view`` or ``camera`` (rtsc's light relative to the
        camera).
    view : (3,) array_like of float, optional
        Orthographic camera: direction towards the viewer (default ``(0, 0, 1)``). Used for the headlight and
        for ``cull_back``; ignored when ``camera`` is given.
    camera : (3,) array_like of float, optional
        Perspective camera (eye) position; the headlight is then a point light at the eye.
    levels : int or array_like of float, optional
        The levels, see :func:`isophote_levels`. Default 4: the 7 levels ``j/4``, ``|j| < 4``, of which a
        headlight shows ``0`` (the contour), ``0.25``, ``0.5`` and ``0.75``. Reason: a drawing should read
        as a few bands of shading; rtsc's 39 levels (``levels=20``) put 174k segments on a 52k-face scan
        and take about 30 s to draw, and neighbouring levels merge into grey. The drawings give all
        isophote levels one colour (the ``"isophote"`` family of
        :func:`meshlines.reports.drawings.line_family`).
    cull_back : bool, optional
        Skip faces with ``n·v ≤ 0`` at all three vertices, as rtsc does (default False: isophotes are then
        independent of the view when ``light`` is given).
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's ``draw_isophotes``, replacing ``levels`` and ``cull_back``: ``niso = 20``
        levels ``j/20`` and faces skipped when back-facing at all three corners. rtsc's light is directional
        along the camera axis by default (``light_wrt_camera``); for a perspective camera pass
        ``light=-camera.forward`` to match it (the headlight here is a point light at the eye). Default None.

    Returns
    -------
    LineSet
        One line type per level, labelled :func:`isophote_label` (``'isophote[c]'``), in increasing order of
        ``c`` (levels that produce no segment keep their label); strength the level ``c`` at both end points.

    Notes
    -----
    Per vertex ``f_i = n_i·l`` with the :class:`~meshlines.diffgeo.DiffGeo` vertex normals (the same normals
    as :func:`~meshlines.methods.lines_contours.contours`), and for each level the zero crossings of
    ``f − c``, interpolated linearly on the edges (docs/feature-lines.md §3.6; 0 counts as positive). The level ``c =
    0`` of a
    headlight is the smooth contour. With a distant light, an isophote on a sphere is the circle of points
    whose normal makes the angle ``arccos c`` with ``l``.

    Each level is its own line type, so that two levels crossing one mesh edge are not chained together. All
    levels are extracted together: each face is processed once per level crossing it, in as many passes as
    the largest number of levels crossing one face (one or two on fine meshes).

    References
    ----------
    .. [1] T. Poeschl, "Detecting surface irregularities using isophotes", Computer Aided Geometric Design
       1(2), 1984, 163-168.
    .. [2] rtsc (S. Rusinkiewicz, D. DeCarlo), ``draw_isophotes``: the levels ``j/k`` and the back-face culling
       used here (docs/feature-lines.md §4.9).

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> ls = isophotes(Mesh(s.V, s.F), light=(0, 0, 1), levels=[0.5])  # the circle z = 1/2
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2] - 0.5).max() < 0.01)
    (1, True)
    >>> len(isophotes(Mesh(s.V, s.F), view=(0, 0, 1), levels=4).type_names)
    7
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params("isophotes", preset, {"levels": levels, "cull_back": cull_back})
    levels, cull_back = kw["levels"], kw["cull_back"]
    c = isophote_levels(levels)
    f, lv = _illumination(mesh, light, view, camera)
    v, cam = _camera(view, camera)
    params = {
        "light": None if lv is None else lv.tolist(),
        "view": None if v is None else v.tolist(),
        "camera": None if cam is None else cam.tolist(),
        "levels": c.tolist(),
        "cull_back": bool(cull_back),
        "preset": preset,
    }
    meta = {"method": "isophotes", "params": params}
    names = tuple(isophote_label(x) for x in c)
    if len(set(names)) < len(names):
        raise ValueError(
            f"levels: levels must differ in their first 12 significant digits, got {c.tolist()!r}"
        )
    F = mesh.F
    fc = f[F]
    ok = np.ones(F.shape[0], dtype=bool)
    if cull_back:
        ndotv = _illumination(mesh, None, view, camera)[0]
        ok = (ndotv[F] > 0).any(axis=1)
    # a face is crossed by the levels c with min f < c <= max f (zero counts as positive): indices [i0, i1)
    # (column-wise minimum/maximum: much faster than min/max over axis 1 of an (m, 3) array)
    i0 = np.searchsorted(c, np.minimum(np.minimum(fc[:, 0], fc[:, 1]), fc[:, 2]), side="right")
    i1 = np.searchsorted(c, np.maximum(np.maximum(fc[:, 0], fc[:, 1]), fc[:, 2]), side="right")
    count = np.where(ok, i1 - i0, 0)
    from meshlines.lines import _compiled

    K = _compiled()
    if K is not None:
        return _isophotes_compiled(mesh, K, f, c, i0, count, names, meta)
    faces, bary, types = [], [], []
    for rank in range(int(count.max(initial=0))):
        sel = count > rank
        lev = np.minimum(i0 + rank, c.size - 1)
        vals = np.where(sel[:, None], fc - c[lev][:, None], 1.0)  # per corner: f − c for the face's level
        ls = zero_crossings(mesh, vals, faces=sel)
        faces.append(ls.faces)
        bary.append(ls.bary)
        types.append(lev[ls.faces])
    if not faces:
        return LineSet.empty(mesh, names, meta=meta)
    faces, bary, types = np.concatenate(faces), np.concatenate(bary), np.concatenate(types)
    # a level running exactly along a mesh edge is found by both faces of the edge, possibly in different
    # passes: keep one copy (as zero_crossings does within one pass)
    single = (bary > 0).sum(axis=2) == 1  # end points that are mesh vertices
    along = single.all(axis=1)
    if np.any(along):
        idx = np.flatnonzero(along)
        ends = np.sort(np.take_along_axis(F[faces[idx]], np.argmax(bary[idx], axis=2), axis=1), axis=1)
        _, first = np.unique(np.c_[ends, types[idx]], axis=0, return_index=True)
        keep = ~along
        keep[idx[first]] = True
        faces, bary, types = faces[keep], bary[keep], types[keep]
    order = np.lexsort((np.arange(faces.size), faces, types))
    faces, bary, types = faces[order], bary[order], types[order]
    strength = np.repeat(c[types][:, None], 2, axis=1)
    return LineSet.from_mesh(mesh, faces, bary, strength=strength, types=types, type_names=names, meta=meta)


def _isophotes_compiled(mesh, K, f, c, i0, count, names, meta):
    """The per-level passes of :func:`isophotes` in one compiled loop
    (:func:`meshlines._kernels_lines.level_segments`), then the same de-duplication and order."""
    F = mesh.F
    if not np.isfinite(f).all() and not np.isfinite(f[F[count > 0]]).all():
        raise ValueError("values: contains NaN or inf")
    faces, bary, types, passes = K.level_segments(
        np.ascontiguousarray(F), np.ascontiguousarray(f, dtype=np.float64), np.ascontiguousarray(c),
        np.ascontiguousarray(i0, dtype=np.int64), np.ascontiguousarray(count, dtype=np.int64),
    )  # fmt: skip
    along = K.vertex_segments(bary) if faces.size else np.zeros(0, dtype=bool)
    if np.any(along):
        idx = np.flatnonzero(along)
        ends = np.sort(np.take_along_axis(F[faces[idx]], np.argmax(bary[idx], axis=2), axis=1), axis=1)
        # within a pass, zero_crossings keeps the first copy of a segment along an edge (whatever its level)
        _, first = np.unique(np.c_[passes[idx], ends], axis=0, return_index=True)
        sel = np.sort(first)
        idx, ends = idx[sel], ends[sel]
        # then one copy per edge and level over all passes, as in the numpy route
        _, first = np.unique(np.c_[ends, types[idx]], axis=0, return_index=True)
        keep = ~along
        keep[idx[first]] = True
        faces, bary, types = faces[keep], bary[keep], types[keep]
    # the order of the numpy route's lexsort by (level, face, position): one stable sort of one integer key
    order = np.argsort(types * np.int64(mesh.n_faces) + faces, kind="stable")
    faces, bary, types = faces[order], bary[order], types[order]
    strength = np.repeat(c[types][:, None], 2, axis=1)
    return LineSet.from_mesh(mesh, faces, bary, strength=strength, types=types, type_names=names, meta=meta)


class Isophotes(_Entry):
    """Registry entry ``isophotes`` (:func:`isophotes`)."""

    name = "isophotes"
    role = "lines"
    description = "Isophotes: level sets n·l = c of the Lambertian shading (headlight by default), rtsc"
    parameters = {"levels": [4, 10, 20]}
    defaults = {
        "light": None,
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "levels": 4,
        "cull_back": False,
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return isophotes(mesh, **self.check_params(params))
