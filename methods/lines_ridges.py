"""Ridges and valleys: extrema of the dominant principal curvature along its own direction
(``docs/feature-lines.md`` §4.3, dissertation 4.2.3, Ohtake et al. 2004)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.diffgeo import DiffGeo, face_orientation_signs
from meshlines.lines import (
    LineSet,
    _dedupe_edge_segments,
    length_scale,
    near_boundary,
    zero_crossings_unsigned,
)
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_presets import preset_params

__all__ = ["ridges_valleys", "ridge_fields", "RidgeFields", "RidgesValleys"]

_KINDS = ("both", "ridges", "valleys")
_CHUNK = 1 << 18  # faces per chunk of the per-face passes (bounded temporaries, the same numbers)
_DERIVATIVES = ("tensor", "gradient")


class RidgeFields(NamedTuple):
    """Per-vertex fields of :func:`ridge_fields`.

    ``kappa1``, ``kappa2`` (``|kappa1| ≥ |kappa2|``) and ``dir1`` the dominant principal curvature and its
    direction; ``e = D_{dir1} kappa1`` (sign follows ``dir1``); ``e2 = D_{dir1} D_{dir1} kappa1``
    (sign-invariant); ``anisotropy = (|kappa1| − |kappa2|) / |kappa1|`` in ``[0, 1]`` (0 at umbilics, where
    ``dir1`` is undefined).
    """

    kappa1: np.ndarray
    kappa2: np.ndarray
    dir1: np.ndarray
    e: np.ndarray
    e2: np.ndarray
    anisotropy: np.ndarray


def ridge_fields(mesh: Mesh, *, derivative: str = "tensor") -> RidgeFields:
    """The per-vertex fields ridges and valleys are extracted from.

    Parameters
    ----------
    mesh : Mesh
    derivative : {'tensor', 'gradient'}, optional
        How ``e = D_{k1} κ1`` is computed: ``"tensor"`` (default) ``e = C(k1, k1, k1)`` from the curvature
        derivative tensor (Rusinkiewicz 2004, rtsc's route); ``"gradient"`` ``e = ⟨∇κ1, k1⟩`` with the vertex
        gradient of the per-vertex ``κ1`` (the dissertation's route, docs/feature-lines.md §3.4).

    Returns
    -------
    RidgeFields

    Notes
    -----
    The second derivative is ``e2 = ⟨∇e, k1⟩``, computed per face after orienting ``k1`` consistently at the
    face's three vertices (flipping ``e`` with it, :func:`~meshlines.diffgeo.face_orientation_signs`), so it
    is independent of the arbitrary sign of ``k1``; the per-face values are averaged to the vertices with the
    mixed Voronoi weights. ``e2`` is even in ``k1``.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> e = dg.ellipsoid(3.0, 2.0, 1.0, resolution=4)
    >>> rf = ridge_fields(Mesh(e.V, e.F))
    >>> i = int(np.argmax(e.V[:, 0]))  # (3, 0, 0): κ1 = a/c² = 3 is a maximum along k1 (the z direction)
    >>> bool(abs(rf.kappa1[i] - 3.0) < 0.15), bool(rf.e2[i] < 0), bool(abs(rf.dir1[i, 2]) > 0.99)
    (True, True, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    check_choice(derivative, _DERIVATIVES, name="derivative")
    geo = DiffGeo.of(mesh)
    if derivative == "tensor":
        _ = geo.derivative_tensor  # before the dominant frame: its kernel's accumulators are the peak
    kap1, kap2, d1, _ = geo.dominant
    if derivative == "tensor":
        e = np.array(geo.dominant_derivative)
    else:
        e = np.einsum("ij,ij->i", geo.vertex_gradient(kap1), d1)
    F = mesh.F
    # per chunk of faces (the same per-face numbers; the (m, 3, 3) temporaries of all faces at once would be
    # 200 bytes a face): e2 per face from the gradient of the consistently oriented e
    e2_face = np.empty(F.shape[0])
    for a in range(0, F.shape[0], _CHUNK):
        f = F[a : a + _CHUNK]
        sg = face_orientation_signs(d1, f)
        grad_e = np.einsum("fk,fkj->fj", e[f] * sg, geo._face_edge_perp_rows(a, a + _CHUNK))
        dface = np.einsum("fk,fkj->fj", sg, d1[f])  # mean oriented direction in the face (unnormalised)
        nrm = np.linalg.norm(dface, axis=1)
        e2_face[a : a + f.shape[0]] = np.einsum("ij,ij->i", grad_e, dface) / np.where(nrm > 0, nrm, 1.0)
    e2 = geo.vertex_average(e2_face)
    del e2_face
    a1 = np.abs(kap1)
    aniso = np.divide(a1 - np.abs(kap2), a1, out=np.zeros_like(a1), where=a1 > 0)
    return RidgeFields(kap1, kap2, d1, e, e2, aniso)


def ridges_valleys(
    mesh: Mesh,
    *,
    threshold: float = 1.0,
    kind: str = "both",
    derivative: str = "tensor",
    umbilic: float = 0.05,
    max_angle: float | None = 45.0,
    boundary_rings: int = 2,
    min_strength: float = 0.0,
    scale: str | float = "feature_size",
    preset: str | None = None,
) -> LineSet:
    """Ridges and valleys of ``mesh``: ``D_{k1} κ1 = 0`` with the extremum and sign conditions (docs/feature-lines.md
    §4.3).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces; curvature sign as in
        :mod:`meshlines.diffgeo` (convex = positive with outward normals).
    threshold : float, optional
        Line-integral filter (dissertation 4.2.3, Ohtake): a polyline is kept iff ``∫ |κ1| ds ≥ threshold``
        (default 1). The integral of a curvature along a length is dimensionless, so the threshold is
        scale-invariant; 1 keeps lines at least as long as their radius of curvature. 0 keeps everything.
    kind : {'both', 'ridges', 'valleys'}, optional
        Which lines to extract (default both; labels ``"ridge"`` and ``"valley"``).
    derivative : {'tensor', 'gradient'}, optional
        How ``D_{k1} κ1`` is computed, see :func:`ridge_fields`.
    umbilic : float, optional
        Skip faces with a vertex of relative anisotropy ``(|κ1| − |κ2|)/|κ1|`` below this value (default
        0.05): the principal direction is undefined at umbilics, where ``D_{k1} κ1`` is noise. In ``[0, 1]``.
    max_angle : float or None, optional
        Skip faces in which the oriented principal directions at the corners differ by more than this many
        degrees (default 45°, rtsc's consistency limit); None disables the test.
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2), where the
        one-sided curvature and its derivative are unreliable (:func:`~meshlines.lines.near_boundary`); −1
        keeps all faces.
    min_strength : float, optional
        Per-segment filter (rtsc's): a segment is dropped when ``|κ1|`` is below ``min_strength / L`` at both
        end points (default 0: off).
    scale : {'feature_size', 'rtsc', 'bbox', 'edge'} or float, optional
        The length ``L`` of ``min_strength`` (:func:`meshlines.lines.length_scale`; default
        ``"feature_size"``).
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's filtering, replacing the parameters above
        (:data:`~meshlines.methods.lines_presets.RTSC`): ``min_strength=0.1, scale="rtsc"`` is its per-segment
        ``|κ1| > rv_thresh / feature_size`` with ``rv_thresh = 0.1`` (``draw_segment_ridge``), ``threshold=0``
        since it has no line integral, ``umbilic=0`` and ``max_angle=None`` since ``draw_face_ridges`` tests
        neither, ``boundary_rings=-1``, and ``derivative="tensor"`` (its ``dcurv[0]``). rtsc also skips faces
        that are back-facing at all three corners while drawing; here the drawing's hidden-line removal
        does that. The default line-integral filter keeps 59–67 % of what rtsc draws on scans (it removes
        short fragments, which is why it is the default). Default None.

    Returns
    -------
    LineSet
        Segments labelled ``"ridge"`` or ``"valley"``; strength ``|κ1|`` interpolated to the end points.

    Notes
    -----
    With ``|κ1| ≥ |κ2|`` (dissertation Eq. 22):

    * ridge: ``D_{k1} κ1 = 0``, ``D_{k1} D_{k1} κ1 < 0`` and ``κ1 > 0``;
    * valley: ``D_{k1} κ1 = 0``, ``D_{k1} D_{k1} κ1 > 0`` and ``κ1 < 0``.

    Discretisation: only faces whose three vertices satisfy the sign condition on ``κ1`` (and the umbilic and
    direction-consistency tests) are processed; the zero set of ``e = D_{k1} κ1`` is extracted with
    :func:`~meshlines.lines.zero_crossings_unsigned` (the sign of ``k1`` is resolved per edge), and the parts
    where the interpolated ``D_{k1} D_{k1} κ1`` has the wrong sign are cut away (a gate). Segments are chained
    into polylines and filtered by the line integral.

    Surfaces on which ``κ1`` is constant along its lines of curvature (cylinders, tori) have a degenerate
    ridge field (``e ≡ 0``): what is extracted there is discretisation noise.

    References
    ----------
    .. [1] Y. Ohtake, A. Belyaev, H.-P. Seidel, "Ridge-valley lines on meshes via implicit surface fitting",
       SIGGRAPH 2004, doi:10.1145/1186562.1015768.
    .. [2] K. Lawonn, Illustrative Visualization of Medical Data Sets, dissertation, Magdeburg 2014,
       Sec. 4.2.3.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> e = dg.ellipsoid(3.0, 2.0, 1.0, resolution=3)
    >>> ls = ridges_valleys(Mesh(e.V, e.F))  # one ridge: the ellipse in the plane z = 0
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2]).max() < 1e-9), len(ls.select("valley"))
    (1, True, 0)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params(
        "ridges_valleys",
        preset,
        {
            "threshold": threshold,
            "derivative": derivative,
            "umbilic": umbilic,
            "max_angle": max_angle,
            "boundary_rings": boundary_rings,
            "min_strength": min_strength,
            "scale": scale,
        },
    )
    threshold, derivative, umbilic, max_angle = (
        kw["threshold"],
        kw["derivative"],
        kw["umbilic"],
        kw["max_angle"],
    )
    boundary_rings, min_strength, scale = kw["boundary_rings"], kw["min_strength"], kw["scale"]
    thr = check_in_range(threshold, 0.0, None, name="threshold")
    ms = check_in_range(min_strength, 0.0, None, name="min_strength")
    tau = ms / length_scale(mesh, scale) if ms > 0 else 0.0
    check_choice(kind, _KINDS, name="kind")
    umb = check_in_range(umbilic, 0.0, 1.0, name="umbilic")
    if max_angle is not None:
        max_angle = check_in_range(max_angle, 0.0, 180.0, name="max_angle")
    rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
    rf = ridge_fields(mesh, derivative=derivative)
    F = mesh.F

    def all_corners(vertex_mask):  # (m,) bool: the mask holds at the three corners (column gathers)
        return vertex_mask[F[:, 0]] & vertex_mask[F[:, 1]] & vertex_mask[F[:, 2]]

    ok = all_corners(rf.anisotropy >= umb)
    if rings >= 0 and mesh.is_boundary_vertex.any():  # near_boundary marks nothing on a closed mesh
        ok &= all_corners(~near_boundary(mesh, rings))
    params = {
        "threshold": thr,
        "kind": kind,
        "derivative": derivative,
        "umbilic": umb,
        "max_angle": max_angle,
        "boundary_rings": rings,
        "min_strength": ms,
        "scale": scale if isinstance(scale, str) else float(scale),
        "preset": preset,
    }
    meta = {"method": "ridges_valleys", "params": params, "min_strength_abs": tau}
    parts = [LineSet.empty(mesh, ("ridge", "valley"), meta=meta)]  # both labels, in this order, always
    strength = np.abs(rf.kappa1)
    for label, sigma in (("ridge", 1.0), ("valley", -1.0)):
        if kind != "both" and kind != label + "s":
            continue
        ids = np.flatnonzero(ok & all_corners(sigma * rf.kappa1 > 0))
        gate = -sigma * rf.e2
        # in chunks of faces, joined in face order: the segments of one call on all faces (a segment along a
        # mesh edge found by two faces in different chunks is kept once, as one call does)
        pieces = [
            zero_crossings_unsigned(
                mesh,
                rf.e,
                rf.dir1,
                faces=ids[a : a + _CHUNK],
                strength=strength,
                gate=gate,
                max_angle=max_angle,
                label=label,
                meta=meta,
            )
            for a in range(0, max(ids.size, 1), _CHUNK)
        ]
        ls = pieces[0] if len(pieces) == 1 else _dedupe_edge_segments(LineSet.concatenate(pieces, meta=meta))
        del pieces
        if tau > 0 and len(ls):
            ls = ls.filter_strength(tau)
        parts.append(ls.filter_integral(thr))
    return LineSet.concatenate(parts, meta=meta)


class RidgesValleys(_Entry):
    """Registry entry ``ridges_valleys`` (:func:`ridges_valleys`)."""

    name = "ridges_valleys"
    role = "lines"
    description = "Ridges and valleys: D_k1 k1 = 0 with extremum and sign tests, line-integral filter (4.2.3)"
    parameters = {"threshold": [0.5, 1.0, 2.0]}
    defaults = {
        "threshold": 1.0,
        "kind": "both",
        "derivative": "tensor",
        "umbilic": 0.05,
        "max_angle": 45.0,
        "boundary_rings": 2,
        "min_strength": 0.0,
        "scale": "feature_size",
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return ridges_valleys(mesh, **self.check_params(params))
