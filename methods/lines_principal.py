"""Principal highlights (DeCarlo & Rusinkiewicz 2007) and the zero sets of the Gaussian and mean curvature:
the cheap line kinds of rtsc 1.6 beyond the survey (``docs/feature-lines.md`` §4.9)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, length_scale, near_boundary, zero_crossings, zero_crossings_unsigned
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_contours import _camera, view_vectors
from .lines_presets import preset_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["principal_highlights", "curvature_zero_lines", "PrincipalHighlights", "CurvatureZeroLines"]

_PH_KINDS = ("both", "ridges", "valleys")
_KH_KINDS = ("both", "gaussian", "mean")


def _faces_ok(mesh, rings):
    F = mesh.F
    near = near_boundary(mesh, rings)
    return ~(near[F[:, 0]] | near[F[:, 1]] | near[F[:, 2]])


def principal_highlights(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    threshold: float = 0.005,
    scale: str | float = "feature_size",
    kind: str = "both",
    max_angle: float | None = 45.0,
    cull_backfaces: bool = True,
    boundary_rings: int = 2,
    preset: str | None = None,
) -> LineSet:
    """Principal highlights of ``mesh`` for one view: where the view vector is orthogonal to ``e1``
    (docs/feature-lines.md §4.9).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction towards the viewer (default ``(0, 0, 1)``). Ignored when ``camera`` is
        given.
    camera : (3,) array_like of float, optional
        Perspective camera position.
    threshold : float, optional
        Strength filter: a segment is dropped when ``(κ1² − κ2²) cos θ`` is at most ``threshold / L²`` at
        both end points (default 0.005, with ``L`` the feature size). Reason: principal highlights are sparse
        by nature (about 300 segments on the bunny and the cow without any filter), and rtsc's
        ``ph_thresh = 0.04`` (``preset="rtsc"``) keeps only a third of them on scans (90 on the bunny, 124
        on the 37k-face brain); 0.005 removes the faint ones along nearly umbilic regions and keeps 65–80 %.
    scale : {'feature_size', 'rtsc', 'bbox', 'edge'} or float, optional
        The length ``L`` (:func:`meshlines.lines.length_scale`; default ``"feature_size"``).
    kind : {'both', 'ridges', 'valleys'}, optional
        Ridge highlights need ``κ1 ≥ 0`` at the three corners of a face, valley highlights ``κ1 ≤ 0``
        (labels ``"principal_highlight_ridge"``, ``"principal_highlight_valley"``; default both).
    max_angle : float or None, optional
        Skip faces whose aligned principal directions differ by more than this many degrees (default 45,
        rtsc's limit).
    cull_backfaces : bool, optional
        Skip faces with ``n·v ≤ 0`` at all three corners (default True, as rtsc).
    boundary_rings : int, optional
        Skip faces within this many edge hops of the boundary (default 2); −1 keeps all.
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's ``draw_face_ph`` parameters (``threshold=0.04`` over its sampled feature size
        squared, ``max_angle=45``, back faces culled, no boundary rings). Default None.

    Returns
    -------
    LineSet
        Strength ``(κ1² − κ2²) cos θ`` interpolated to the end points.

    Notes
    -----
    With ``|κ1| ≥ |κ2|`` and ``e1`` the dominant principal direction, the lines are the zero set of
    ``v·e1`` (the view vector has no component along ``e1``: one looks along the other principal direction),
    found with :func:`~meshlines.lines.zero_crossings_unsigned` because ``e1`` has no sign (rtsc flips the three
    directions of a face to the one with the largest ``|κ1|`` and gives up beyond 45°; the per-edge alignment
    used here is the same when the directions agree within 45°). A highlight of a headlight runs along a
    cylinder-like ridge where one looks across it. The strength grows with the anisotropy of the curvature and
    fades towards the contour.

    References
    ----------
    .. [1] D. DeCarlo, S. Rusinkiewicz, "Highlight lines for conveying shape", NPAR 2007, 63-70,
       doi:10.1145/1274871.1274882.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> c = dg.cylinder(1.0, 2.0, n_around=48, n_along=9)  # e1 is the circumferential direction
    >>> ls = principal_highlights(Mesh(c.V, c.F), view=(1, 0, 0), threshold=0, boundary_rings=-1)
    >>> P = ls.positions.reshape(-1, 3)  # v·e1 = 0 on the generator facing the viewer, y = 0
    >>> bool(len(ls) > 0), bool(np.abs(P[:, 1]).max() < 1e-9)
    (True, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params(
        "principal_highlights",
        preset,
        {
            "threshold": threshold,
            "scale": scale,
            "kind": kind,
            "max_angle": max_angle,
            "cull_backfaces": cull_backfaces,
            "boundary_rings": boundary_rings,
        },
    )
    thr = check_in_range(kw["threshold"], 0.0, None, name="threshold")
    kind = kw["kind"]
    check_choice(kind, _PH_KINDS, name="kind")
    ma = kw["max_angle"]
    if ma is not None:
        ma = check_in_range(ma, 0.0, 180.0, name="max_angle")
    rings = check_int(kw["boundary_rings"], name="boundary_rings", minimum=-1)
    cull = bool(kw["cull_backfaces"])
    L = length_scale(mesh, kw["scale"])
    tau = thr / L**2
    v, c = _camera(view, camera)
    geo = DiffGeo.of(mesh)
    kap1, kap2, d1, _ = geo.dominant
    Vv = view_vectors(mesh.V, view=view, camera=camera)
    ndotv = np.einsum("ij,ij->i", geo.normals, Vv)
    e = np.einsum("ij,ij->i", Vv, d1)
    strength = (kap1**2 - kap2**2) * ndotv
    F = mesh.F
    ok = _faces_ok(mesh, rings)
    if cull:
        pos = ndotv > 0
        ok &= pos[F[:, 0]] | pos[F[:, 1]] | pos[F[:, 2]]
    params = {
        "view": None if v is None else v.tolist(),
        "camera": None if c is None else c.tolist(),
        "threshold": thr,
        "scale": kw["scale"] if isinstance(kw["scale"], str) else float(kw["scale"]),
        "kind": kind,
        "max_angle": ma,
        "cull_backfaces": cull,
        "boundary_rings": rings,
        "preset": preset,
    }
    names = ("principal_highlight_ridge", "principal_highlight_valley")
    meta = {"method": "principal_highlights", "params": params, "length_scale": L}
    parts = [LineSet.empty(mesh, names, meta=meta)]
    for label, sigma in zip(names, (1.0, -1.0), strict=True):
        if kind != "both" and kind != label.rsplit("_", 1)[1] + "s":
            continue
        s1 = sigma * kap1
        faces = ok & (s1[F[:, 0]] >= 0) & (s1[F[:, 1]] >= 0) & (s1[F[:, 2]] >= 0)
        ls = zero_crossings_unsigned(
            mesh, e, d1, faces=faces, strength=strength, max_angle=ma, label=label, meta=meta
        )
        if len(ls):
            ls = ls.subset(ls.strength.max(axis=1) > tau)
        parts.append(ls)
    return LineSet.concatenate(parts, meta=meta)


def curvature_zero_lines(
    mesh: Mesh,
    *,
    kind: str = "both",
    min_strength: float = 0.0,
    scale: str | float = "feature_size",
    boundary_rings: int = 2,
    preset: str | None = None,
) -> LineSet:
    """The zero sets of the Gaussian curvature ``K = κ1 κ2`` (parabolic lines) and of the mean curvature ``H``.

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    kind : {'both', 'gaussian', 'mean'}, optional
        ``K = 0`` (label ``"gaussian_zero"``), ``H = 0`` (label ``"mean_zero"``) or both (default).
    min_strength : float, optional
        Drop segments whose strength ``|κ1|`` is at most ``min_strength / L`` at both end points (default 0:
        keep all, as rtsc, whose ``draw_misc`` does not filter them).
    scale : {'feature_size', 'rtsc', 'bbox', 'edge'} or float, optional
        The length ``L`` of ``min_strength`` (default ``"feature_size"``).
    boundary_rings : int, optional
        Skip faces within this many edge hops of the boundary (default 2; −1 keeps all): the one-sided
        curvature of boundary vertices draws spurious zero crossings along the boundary.
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc's ``draw_misc`` (no filter, no boundary rings). Default None.

    Returns
    -------
    LineSet
        Strength ``|κ1|`` (the dominant principal curvature, the one that does not vanish on the line)
        interpolated to the end points.

    Notes
    -----
    Second order and view-independent: the separation of elliptic from hyperbolic regions (``K = 0``; the
    inflection lines of the shading of a cylinder-like bend) and the curves where the surface is locally
    minimal (``H = 0``, where a convex and a concave bend of equal size meet). Zero crossings of the per-vertex
    values by linear interpolation (docs/feature-lines.md §3.6). rtsc draws both in red on its ``K`` and ``H`` keys and
    culls
    back faces while drawing; here the drawing's hidden-line removal does that.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> t = dg.torus(2.0, 0.7, n_major=96, n_minor=48)
    >>> ls = curvature_zero_lines(Mesh(t.V, t.F), kind="gaussian")
    >>> P = ls.positions.reshape(-1, 3)  # K = 0 on the top and bottom circles, x² + y² = R², |z| = r
    >>> ls.n_polylines, bool(np.abs(np.hypot(P[:, 0], P[:, 1]) - 2.0).max() < 0.02)
    (2, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params(
        "curvature_zero_lines",
        preset,
        {"min_strength": min_strength, "scale": scale, "boundary_rings": boundary_rings},
    )
    check_choice(kind, _KH_KINDS, name="kind")
    ms = check_in_range(kw["min_strength"], 0.0, None, name="min_strength")
    rings = check_int(kw["boundary_rings"], name="boundary_rings", minimum=-1)
    tau = ms / length_scale(mesh, kw["scale"]) if ms > 0 else 0.0
    geo = DiffGeo.of(mesh)
    kap1, kap2, _, _ = geo.dominant
    ok = _faces_ok(mesh, rings)
    params = {
        "kind": kind,
        "min_strength": ms,
        "scale": kw["scale"] if isinstance(kw["scale"], str) else float(kw["scale"]),
        "boundary_rings": rings,
        "preset": preset,
    }
    meta = {"method": "curvature_zero_lines", "params": params}
    names = ("gaussian_zero", "mean_zero")
    parts = [LineSet.empty(mesh, names, meta=meta)]
    strength = np.abs(kap1)
    for label, field in (("gaussian_zero", kap1 * kap2), ("mean_zero", 0.5 * (kap1 + kap2))):
        if kind != "both" and not label.startswith(kind):
            continue
        ls = zero_crossings(mesh, field, faces=ok, strength=strength, label=label, meta=meta)
        if tau > 0 and len(ls):
            ls = ls.subset(ls.strength.max(axis=1) > tau)
        parts.append(ls)
    return LineSet.concatenate(parts, meta=meta)


class PrincipalHighlights(_Entry):
    """Registry entry ``principal_highlights`` (:func:`principal_highlights`)."""

    name = "principal_highlights"
    role = "lines"
    description = (
        "Principal highlights: v·e1 = 0 with (k1² − k2²)cosθ > t, DeCarlo & Rusinkiewicz 2007 (rtsc)"
    )
    parameters = {"threshold": [0.0, 0.005, 0.04]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "threshold": 0.005,
        "scale": "feature_size",
        "kind": "both",
        "max_angle": 45.0,
        "cull_backfaces": True,
        "boundary_rings": 2,
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return principal_highlights(mesh, **self.check_params(params))


class CurvatureZeroLines(_Entry):
    """Registry entry ``curvature_zero_lines`` (:func:`curvature_zero_lines`)."""

    name = "curvature_zero_lines"
    role = "lines"
    description = "K = 0 (parabolic) and H = 0 lines: zero sets of the Gaussian and mean curvature (rtsc)"
    parameters = {"kind": ["both", "gaussian", "mean"]}
    defaults = {
        "kind": "both",
        "min_strength": 0.0,
        "scale": "feature_size",
        "boundary_rings": 2,
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return curvature_zero_lines(mesh, **self.check_params(params))
