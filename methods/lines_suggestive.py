"""Suggestive contours and suggestive highlights: zeros of the radial curvature with a derivative test
(``docs/feature-lines.md`` §4.4 and §4.9; DeCarlo et al. 2003, 2004; DeCarlo & Rusinkiewicz 2007)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, hermite_crossings, length_scale, near_boundary, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_contours import _camera
from .lines_presets import preset_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "suggestive_fields",
    "SuggestiveFields",
    "suggestive_contours",
    "suggestive_highlights",
    "SuggestiveContours",
    "SuggestiveHighlights",
]

_INTERPOLATIONS = ("linear", "hermite")
_TINY = 1e-200  # below this sin²θ the view is head-on and ŵ is undefined


class SuggestiveFields(NamedTuple):
    """Per-vertex, per-view fields of :func:`suggestive_fields`, each (n,).

    ``ndotv`` is ``cos θ = n·v``; ``kr`` is ``κ_r sin²θ``, the radial curvature times ``sin²θ`` (same zero set
    as ``κ_r``, bounded as ``θ → 0``); ``dwkr`` is ``D_ŵ κ_r sin θ``, the derivative of the radial curvature
    along the projected view direction ``ŵ`` times ``sin θ`` (0 where the view is exactly head-on).
    """

    ndotv: np.ndarray
    kr: np.ndarray
    dwkr: np.ndarray


def _view_dots(geo, mesh, v, c):
    """``n·v``, ``d1·v`` and ``d2·v`` per vertex for a unit direction ``v`` or an eye position ``c``."""
    N = geo.normals
    _, _, d1, d2 = geo.principal
    if c is None:
        return N @ v, d1 @ v, d2 @ v
    D = c - mesh.V
    nrm = np.sqrt(np.einsum("ij,ij->i", D, D))
    inv = np.divide(1.0, nrm, out=np.zeros_like(nrm), where=nrm > 0)
    dots = [np.einsum("ij,ij->i", X, D) * inv for X in (N, d1, d2)]
    return dots[0], dots[1], dots[2]


def suggestive_fields(
    mesh: Mesh, *, view: ArrayLike = (0.0, 0.0, 1.0), camera: ArrayLike | None = None
) -> SuggestiveFields:
    """Radial curvature and its radial derivative for one view, per vertex (docs/feature-lines.md §4.4).

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction *towards* the viewer (default ``(0, 0, 1)``; normalised here). Ignored
        when ``camera`` is given.
    camera : (3,) array_like of float, optional
        Perspective camera (eye) position.

    Returns
    -------
    SuggestiveFields
        ``ndotv``, ``kr`` and ``dwkr``, each (n,) for the n vertices.

    Notes
    -----
    With ``v_i`` the unit vector from vertex ``i`` to the viewer, ``θ`` the angle between ``n_i`` and ``v_i``,
    ``x = v·d1`` and ``y = v·d2`` in the principal frame (so ``x² + y² = sin²θ``) and ``w = x d1 + y d2`` the
    projected view vector:

    * ``kr = κ1 x² + κ2 y² = κ_r sin²θ``;
    * ``dwkr = C(w, w, w)/sin²θ − 2 cos θ τ_r² = D_ŵ κ_r sin θ``, with ``C`` the curvature-derivative tensor
      (:attr:`~meshlines.diffgeo.DiffGeo.derivative_principal`) and ``τ_r = (κ2 − κ1) x y / sin²θ`` the
      geodesic torsion in ``ŵ`` (docs/feature-lines.md §4.4, rtsc's ``compute_perview``).

    ``D_ŵ κ_r = C(ŵ, ŵ, ŵ) − 2 τ_r² cot θ`` holds for perspective views as well: moving along ``ŵ`` changes
    the eye direction only within the plane of ``n`` and ``ŵ``, so ``ŵ`` turns by ``−τ_r cot θ`` per unit
    length in both cases. The perspective term of the spec (``∝ 1/|c − p|``) belongs to the derivative across
    ``ŵ`` and to the gradient of ``kr`` (from ``sin²θ``), neither of which the line test uses.

    The curvatures, directions and ``C`` are cached per mesh by :class:`~meshlines.diffgeo.DiffGeo`; the
    per-view work is a few dot products per vertex.

    References
    ----------
    .. [1] D. DeCarlo, A. Finkelstein, S. Rusinkiewicz, A. Santella, "Suggestive contours for conveying shape",
       ACM Trans. Graph. 22(3) (SIGGRAPH 2003), 848-855, doi:10.1145/882262.882354.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(2.0, subdivisions=3)
    >>> fld = suggestive_fields(Mesh(s.V, s.F), view=(0, 0, 1))
    >>> i = int(np.argmax(s.V[:, 0]))  # (2, 0, 0): seen edge-on, κ_r = 1/R = 0.5, no curvature change
    >>> bool(abs(fld.ndotv[i]) < 1e-9), round(float(fld.kr[i]), 2), bool(abs(fld.dwkr[i]) < 0.01)
    (True, 0.5, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    v, c = _camera(view, camera)
    geo = DiffGeo.of(mesh)
    k1, k2, _, _ = geo.principal
    ndotv, x, y = _view_dots(geo, mesh, v, c)
    xx, yy = x * x, y * y
    s2 = xx + yy
    kr = k1 * xx + k2 * yy
    inv = np.divide(1.0, s2, out=np.zeros_like(s2), where=s2 > _TINY)
    tr = (k2 - k1) * x * y * inv
    Cp = geo.derivative_principal
    # C(w, w, w) = a x³ + 3b x²y + 3c xy² + d y³, in products (numpy's float powers are slow)
    cw = xx * (Cp[:, 0] * x + 3.0 * Cp[:, 1] * y) + yy * (3.0 * Cp[:, 2] * x + Cp[:, 3] * y)
    dwkr = cw * inv - 2.0 * ndotv * tr * tr
    return SuggestiveFields(ndotv, kr, dwkr)


def _clip_positive(F, faces, bary, field):
    """Keep the parts of segments (faces (k,), bary (k, 2, 3)) where the linear interpolant of the per-vertex
    ``field`` is > 0; a segment crossing its zero is cut there (the cut point is a face point)."""
    if not faces.size:
        return faces, bary
    g = field[F[faces]]
    a = np.einsum("kc,kc->k", bary[:, 0], g)
    b = np.einsum("kc,kc->k", bary[:, 1], g)
    pa, pb = a > 0, b > 0
    keep = pa | pb
    faces, bary, a, b, pa, pb = faces[keep], bary[keep].copy(), a[keep], b[keep], pa[keep], pb[keep]
    cut = pa != pb
    if np.any(cut):
        u = a[cut] / (a[cut] - b[cut])  # in [0, 1]: the two values have different signs (or one is 0)
        B = bary[cut]
        P = B[:, 0] + u[:, None] * (B[:, 1] - B[:, 0])
        P = np.clip(P, 0.0, None)
        P /= P.sum(axis=1, keepdims=True)
        end = np.where(pa[cut], 1, 0)  # replace the end point on the non-positive side
        B[np.arange(B.shape[0]), end] = P
        bary[cut] = B
    return faces, bary


def _interp(F, faces, bary, field):
    """(k, 2) values of a per-vertex field at both end points of each segment."""
    return np.einsum("kpc,kc->kp", bary, field[F[faces]])


def _gated_radial_zeros(mesh, sign, *, label, method, view, camera, preset, **kw):
    """Shared extraction of suggestive contours (``sign = +1``) and highlights (``sign = −1``)."""
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params(method, preset, kw)
    threshold, fade, scale = kw["threshold"], kw["fade"], kw["scale"]
    min_angle, boundary_rings, interpolation = kw["min_angle"], kw["boundary_rings"], kw["interpolation"]
    check_choice(interpolation, _INTERPOLATIONS, name="interpolation")
    thr = check_in_range(threshold, 0.0, None, name="threshold")
    fd = check_in_range(fade, 0.0, None, name="fade")
    ma = check_in_range(min_angle, 0.0, 90.0, name="min_angle", hi_open=True)
    rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
    L = length_scale(mesh, scale)
    t, f = thr / L**2, fd / L**2
    v, c = _camera(view, camera)
    params = {
        "view": None if v is None else v.tolist(),
        "camera": None if c is None else c.tolist(),
        "threshold": thr,
        "fade": fd,
        "scale": scale if isinstance(scale, str) else float(scale),
        "min_angle": ma,
        "boundary_rings": rings,
        "interpolation": interpolation,
        "preset": preset,
    }
    meta = {"method": method, "params": params, "length_scale": L}
    fields = suggestive_fields(mesh, view=view, camera=camera)
    F = mesh.F
    ndotv = fields.ndotv
    # rtsc's test as num/den: num = ±D_ŵκ_r sinθ − t cosθ, den = cosθ, so num/den = ±D_ŵκ_r tanθ − t
    num = sign * fields.dwkr - t * ndotv
    # back-face culling of faces with n·v ≤ 0 at all three vertices (column gathers, not any(axis=1))
    pos = ndotv > 0
    ok = pos[F[:, 0]] | pos[F[:, 1]] | pos[F[:, 2]]
    near = near_boundary(mesh, rings)
    if near.any():
        ok &= ~(near[F[:, 0]] | near[F[:, 1]] | near[F[:, 2]])
    ls = zero_crossings(mesh, fields.kr, faces=ok, gate=num, label=label)
    faces, bary = ls.faces, ls.bary
    if interpolation == "hermite" and faces.size:
        grad = DiffGeo.of(mesh).vertex_gradient(fields.kr)
        bary = hermite_crossings(mesh, faces, bary, fields.kr, grad)
    # keep the front-facing parts (num > 0 and den > 0, hence num/den > 0) ...
    faces, bary = _clip_positive(F, faces, bary, ndotv)
    if ma > 0:  # ... and, optionally, DeCarlo 2003's θ > θ_c (cos θ < cos θ_c)
        faces, bary = _clip_positive(F, faces, bary, np.cos(np.radians(ma)) - ndotv)
    if not faces.size:
        return LineSet.empty(mesh, (label,), meta=meta)
    if f > 0:  # rtsc's fade, alpha = num/(num + fade·den) from the interpolated num and den
        n_e = np.maximum(_interp(F, faces, bary, num), 0.0)
        d_e = _interp(F, faces, bary, ndotv)
        den = n_e + f * d_e
        strength = np.divide(n_e, den, out=np.ones_like(den), where=den > 0)
        strength = np.clip(strength, 0.0, 1.0)
    else:
        strength = np.ones((faces.size, 2))
    return LineSet.from_mesh(mesh, faces, bary, strength=strength, type_names=(label,), meta=meta)


def suggestive_contours(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    threshold: float = 0.01,
    fade: float = 0.03,
    scale: str | float = "feature_size",
    min_angle: float = 0.0,
    boundary_rings: int = 2,
    interpolation: str = "linear",
    preset: str | None = None,
) -> LineSet:
    """Suggestive contours of ``mesh`` for one view: ``κ_r = 0`` with ``D_ŵ κ_r > 0`` (docs/feature-lines.md §4.4).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction *towards* the viewer (default ``(0, 0, 1)``; normalised here). Ignored
        when ``camera`` is given (see :meth:`meshlines.camera.Camera.lines_kwargs`).
    camera : (3,) array_like of float, optional
        Perspective camera (eye) position.
    threshold : float, optional
        Derivative test: keep points with ``D_ŵ κ_r tan θ > threshold / L²`` (default 0.01, rtsc's
        ``sug_thresh``; 0 keeps every point with ``D_ŵ κ_r > 0``).
    fade : float, optional
        Soft threshold (rtsc): the strength is ``alpha = num / (num + (fade / L²) den)`` with
        ``num = D_ŵ κ_r sin θ − (threshold / L²) cos θ`` and ``den = cos θ`` interpolated to the end points,
        so lines fade in from 0 at the threshold (default 0.03; 0 gives strength 1).
    scale : {'feature_size', 'bbox', 'edge'} or float, optional
        The length ``L`` of :func:`meshlines.lines.length_scale` (default ``"feature_size"``, the scale rtsc's
        default thresholds are defined in). A number makes the thresholds absolute (``L = scale``).
    min_angle : float, optional
        DeCarlo et al. 2003's ``θ_c`` in degrees: also drop points with ``θ ≤ min_angle``, i.e. seen nearly
        head-on where ``ŵ`` is unstable (default 0, off). In ``[0, 90)``.
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2), where the
        curvature derivative is one-sided (:func:`~meshlines.lines.near_boundary`); −1 keeps all faces.
    interpolation : {'linear', 'hermite'}, optional
        Where the zero crossings lie on the edges: ``"linear"`` (default) interpolates ``κ_r sin²θ``
        linearly; ``"hermite"`` takes the root of the cubic Hermite interpolant with the per-vertex gradients
        (:func:`~meshlines.lines.hermite_crossings`; rtsc's ``use_hermite`` option, which uses the analytic
        gradient where this uses :meth:`DiffGeo.vertex_gradient <meshlines.diffgeo.DiffGeo.vertex_gradient>`),
        smoother curves on coarse meshes; the gate cuts stay where the linear segment put them.
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's parameters, replacing the ones above (:data:`~meshlines.methods.lines_presets.RTSC`:
        ``threshold=0.01`` is its ``sug_thresh``, ``fade=0.03`` its fade divided by ``fs²``,
        ``scale="rtsc"`` its sampled feature size, ``boundary_rings=-1`` and ``min_angle=0`` since it has
        neither, linear zero finding since ``use_hermite`` is off). Default None.

    Returns
    -------
    LineSet
        Label ``"suggestive_contour"``; strength the fade ``alpha`` in ``[0, 1]`` (1 with ``fade=0``).

    Notes
    -----
    The suggestive contour generator is the set of points where the radial curvature ``κ_r = II(ŵ, ŵ)``
    vanishes and increases towards the viewer's projected direction, ``D_ŵ κ_r > 0`` (equivalently, the minima
    of ``n·v`` along ``w``); ``θ`` is the angle between ``n`` and ``v``. Discretisation (docs/feature-lines.md §4.4,
    §3.6):

    1. per vertex, ``κ_r sin²θ`` and ``D_ŵ κ_r sin θ`` from :func:`suggestive_fields`;
    2. zero crossings of ``κ_r sin²θ`` (linear interpolation on the edges), skipping faces with ``n·v ≤ 0`` at
       all three vertices (rtsc's back-face culling) and faces near the boundary;
    3. the gate ``num > 0`` with ``num = D_ŵ κ_r sin θ − (threshold / L²) cos θ``, and the clip ``cos θ > 0``,
       both interpolated linearly along each segment, which cuts segments where either changes sign. Together
       they are rtsc's test ``num / cos θ > 0``, i.e. ``D_ŵ κ_r tan θ > threshold / L²``, restricted to the
       front-facing side (rtsc also keeps pieces with ``num < 0`` and ``cos θ < 0`` in faces that straddle
       the contour; there ``D_ŵ κ_r < 0``, so they are not suggestive contours).

    Third order: needs a smooth mesh. Convex regions (``κ_r > 0`` in every direction) have none, e.g. spheres
    and ellipsoids from every view.

    References
    ----------
    .. [1] D. DeCarlo, A. Finkelstein, S. Rusinkiewicz, A. Santella, "Suggestive contours for conveying shape",
       ACM Trans. Graph. 22(3) (SIGGRAPH 2003), 848-855, doi:10.1145/882262.882354.
    .. [2] D. DeCarlo, A. Finkelstein, S. Rusinkiewicz, "Interactive rendering of suggestive contours with
       temporal coherence", NPAR 2004, 15-24, doi:10.1145/987657.987661.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> t = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    >>> ls = suggestive_contours(Mesh(t.V, t.F), view=(0, 0.87, 0.5))  # 60° from the axis
    >>> P = ls.positions.reshape(-1, 3)
    >>> ls.n_polylines, bool((np.hypot(P[:, 0], P[:, 1]) < 2.0).all())  # two arcs on the inner, saddle half
    (2, True)
    >>> s = dg.sphere(1.0, subdivisions=3)
    >>> len(suggestive_contours(Mesh(s.V, s.F), view=(0, 0.6, 0.8)))
    0
    """
    return _gated_radial_zeros(
        mesh,
        1.0,
        threshold=threshold,
        fade=fade,
        scale=scale,
        min_angle=min_angle,
        boundary_rings=boundary_rings,
        interpolation=interpolation,
        preset=preset,
        label="suggestive_contour",
        method="suggestive_contours",
        view=view,
        camera=camera,
    )


def suggestive_highlights(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    threshold: float = 0.02,
    fade: float = 0.03,
    scale: str | float = "feature_size",
    min_angle: float = 0.0,
    boundary_rings: int = 2,
    interpolation: str = "linear",
    preset: str | None = None,
) -> LineSet:
    """Suggestive highlights of ``mesh`` for one view: ``κ_r = 0`` with ``D_ŵ κ_r < 0`` (docs/feature-lines.md §4.9).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction *towards* the viewer (default ``(0, 0, 1)``; normalised here). Ignored
        when ``camera`` is given (see :meth:`meshlines.camera.Camera.lines_kwargs`).
    camera : (3,) array_like of float, optional
        Perspective camera (eye) position.
    threshold : float, optional
        Derivative test: keep points with ``−D_ŵ κ_r tan θ > threshold / L²`` (default 0.02, rtsc's
        ``sh_thresh``; 0 keeps every point with ``D_ŵ κ_r < 0``).
    fade : float, optional
        Soft threshold, as in :func:`suggestive_contours` with ``num = −D_ŵ κ_r sin θ − (threshold / L²)
        cos θ`` (default 0.03; 0 gives strength 1).
    scale : {'feature_size', 'bbox', 'edge'} or float, optional
        The length ``L`` of :func:`meshlines.lines.length_scale` (default ``"feature_size"``).
    min_angle : float, optional
        Drop points with ``θ ≤ min_angle`` degrees (default 0, off). In ``[0, 90)``.
    boundary_rings : int, optional
        Skip faces within this many edge hops of the boundary (default 2); −1 keeps all faces.
    interpolation : {'linear', 'hermite'}, optional
        Zero finding on the edges, as in :func:`suggestive_contours`.
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's parameters (``threshold=0.02`` its ``sh_thresh``, ``fade=0.03``,
        ``scale="rtsc"``, no boundary rings, no angle limit, linear zero finding). Default None.

    Returns
    -------
    LineSet
        Label ``"suggestive_highlight"``; strength the fade ``alpha`` in ``[0, 1]``.

    Notes
    -----
    DeCarlo & Rusinkiewicz (2007): the zero set of ``κ_r`` where ``κ_r`` *decreases* towards the viewer's
    projected direction, the maxima of ``n·v`` along ``w`` (drawn in white, they read as highlights of a
    headlight). rtsc's test is the negated suggestive-contour test with its own threshold,
    ``−D_ŵ κ_r tan θ > t_sh / L²``; the extraction is that of :func:`suggestive_contours` with the sign of
    the derivative reversed. On a torus seen obliquely they lie on the inner half, next to the suggestive
    contours, where the radial curvature changes sign the other way.

    References
    ----------
    .. [1] D. DeCarlo, S. Rusinkiewicz, "Highlight lines for conveying shape", NPAR 2007, 63-70,
       doi:10.1145/1274871.1274882.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> t = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    >>> ls = suggestive_highlights(Mesh(t.V, t.F), view=(0, 0.87, 0.5))
    >>> ls.n_polylines, ls.type_names
    (2, ('suggestive_highlight',))
    """
    return _gated_radial_zeros(
        mesh,
        -1.0,
        threshold=threshold,
        fade=fade,
        scale=scale,
        min_angle=min_angle,
        boundary_rings=boundary_rings,
        interpolation=interpolation,
        preset=preset,
        label="suggestive_highlight",
        method="suggestive_highlights",
        view=view,
        camera=camera,
    )


class SuggestiveContours(_Entry):
    """Registry entry ``suggestive_contours`` (:func:`suggestive_contours`)."""

    name = "suggestive_contours"
    role = "lines"
    description = (
        "Suggestive contours: κ_r = 0 with D_w κ_r tanθ > t (rtsc test and fade), DeCarlo et al. 2003"
    )
    parameters = {"threshold": [0.0, 0.01, 0.05]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "threshold": 0.01,
        "fade": 0.03,
        "scale": "feature_size",
        "min_angle": 0.0,
        "boundary_rings": 2,
        "interpolation": "linear",
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return suggestive_contours(mesh, **self.check_params(params))


class SuggestiveHighlights(_Entry):
    """Registry entry ``suggestive_highlights`` (:func:`suggestive_highlights`)."""

    name = "suggestive_highlights"
    role = "lines"
    description = "Suggestive highlights: κ_r = 0 with −D_w κ_r tanθ > t, DeCarlo & Rusinkiewicz 2007"
    parameters = {"threshold": [0.0, 0.02, 0.1]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "threshold": 0.02,
        "fade": 0.03,
        "scale": "feature_size",
        "min_angle": 0.0,
        "boundary_rings": 2,
        "interpolation": "linear",
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return suggestive_highlights(mesh, **self.check_params(params))
