"""Laplacian lines: zero crossings of the Laplacian of the illumination (``docs/feature-lines.md`` §4.8,
Zhang et al. 2009/2011)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_in_range, check_int
from meshlines.lines import SCALES, LineSet, length_scale, near_boundary, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_pel import illumination

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["laplacian_lines", "LaplacianLines"]


_RELATIVE = ("median", "max")


def _tau(mesh, threshold, scale, magnitude):
    """The absolute threshold: ``threshold · median|∇f|`` (``scale='median'``), ``threshold · max|∇f|``
    (``'max'``) or ``threshold / L``."""
    if threshold == 0:
        return 0.0
    if isinstance(scale, str) and scale == "max":
        return threshold * float(magnitude.max(initial=0.0))
    if isinstance(scale, str) and scale == "median":
        ref = mesh.is_referenced
        return threshold * (float(np.median(magnitude[ref])) if np.any(ref) else 0.0)
    return threshold / length_scale(mesh, scale)


def laplacian_lines(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    light: ArrayLike | None = None,
    clamp: bool = False,
    smoothing: int = 3,
    gradient: str = "fit",
    threshold: float = 1.0,
    scale: str | float = "median",
    boundary_rings: int = 2,
) -> LineSet:
    """Laplacian lines of ``mesh``: ``Δf = 0`` where ``|∇f| > τ``, for the illumination ``f = n·l`` (§4.8).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: the direction towards the viewer (default ``(0, 0, 1)``); used when ``camera``
        is None. With an explicit ``light`` the lines do not depend on the camera.
    camera : (3,) array_like of float, optional
        Perspective camera position.
    light : (3,) array_like of float, optional
        Direction towards a directional light; None (default) is a headlight (see
        :func:`~meshlines.methods.lines_pel.illumination`).
    clamp : bool, optional
        Illumination ``max(0, n·l)`` instead of ``n·l`` (default False; clamping breaks
        ``Δf = (Δn)·l`` and puts a kink, hence a spurious line, on the terminator).
    smoothing : int, optional
        Passes of 1-ring smoothing of the illumination before differentiation (see
        :func:`~meshlines.methods.lines_pel.illumination`; about ``0.5 √k`` median edge lengths of blur).
        Default 3, the same as :func:`~meshlines.methods.lines_pel.photic_extremum_lines` (they then share
        the cached smoothed normals). Reason: the Laplacian of ``n·l`` is a second derivative of the normals,
        and on scanned meshes its zero set without smoothing follows the scanner noise (Zhang et al. smooth
        the normals too, docs/feature-lines.md §4.8); 3 passes remove the triangle-scale noise and keep features a few
        edges
        wide. 0 differentiates the raw illumination.
    gradient : {'fit', 'voronoi'}, optional
        Estimator of ``∇f`` for the threshold (default ``"fit"``; see
        :func:`~meshlines.methods.lines_pel.illumination`).
    threshold : float, optional
        Gradient-magnitude filter ``τ`` in the unit ``scale``: only the parts of the lines where the
        interpolated ``|∇f|`` exceeds ``τ`` are kept (default 1 median). 0 keeps everything.
    scale : {'median', 'max', 'bbox', 'edge', 'feature_size', 'rtsc'} or float, optional
        Unit of ``threshold``: ``"median"`` (default) the median ``|∇f|`` over the vertices, ``"max"`` the
        largest; otherwise ``1/L`` with the length ``L`` of :func:`meshlines.lines.length_scale` (``∇f`` has
        units of 1/length). Reason for the median: Laplacian zero crossings also run through flat, weakly
        shaded regions, and the gate should drop those and keep the shading edges; a robust statistic of
        ``|∇f|`` itself separates the two on any mesh, whereas the maximum is set by one outlier (on a
        scanned cow the former ``0.1 · max`` kept 9 segments) and feature-size units differ by a factor
        four between scans (the median ``|∇f|`` times rtsc's feature size is 0.05 on the bunny, 0.17 on
        the brain). Keeping the upper half of the gradients keeps roughly half of the zero crossings.
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2): the cotangent
        Laplacian of a boundary vertex is not a Laplace–Beltrami estimate, and its zero crossings would trace
        the boundary. −1 keeps all faces.

    Returns
    -------
    LineSet
        Label ``"laplacian"``; strength ``|∇f|`` interpolated to the end points.

    Notes
    -----
    The surface analogue of the Laplacian-of-Gaussian edge detector (docs/feature-lines.md §4.8): the zero set of the
    Laplace–Beltrami of the illumination, with the cotangent formula of docs/feature-lines.md §3.5,
    ``(Δf)_i = (1/(2A_i)) Σ_j (cot α_ij + cot β_ij)(f_j − f_i)``. For a constant light ``Δf = (Δn)·l``
    with ``Δn`` precomputed once per mesh (Zhang et al.'s trick), so a new light costs one dot product per
    vertex plus the extraction; a perspective headlight ``l_i = v_i`` is applied to ``f`` directly. Zero
    crossings of a Laplacian also appear in flat, weakly shaded regions, so the lines are gated by
    ``|∇f| > τ``, interpolated linearly along each segment and cut where it crosses ``τ`` (docs/feature-lines.md §3.6,
    gated zero sets). Compared with photic extremum lines: ``D_ŵ|∇f| = ∇²f(ŵ, ŵ)`` while
    ``Δf = ∇²f(ŵ, ŵ) + ∇²f(ŵ⊥, ŵ⊥)``, so the two agree where the illumination varies in one direction only
    (a generalised cylinder lit across its rulings), and Laplacian lines have no extremum test, so they also
    pass through minima of ``|∇f|`` along the gradient.

    References
    ----------
    .. [1] L. Zhang, Y. He, X. Xie, W. Chen, "Laplacian lines for real-time shape illustration", ACM
       Symposium on Interactive 3D Graphics and Games (I3D) 2009.
    .. [2] L. Zhang, Y. He, J. Xia, X. Xie, W. Chen, "Real-time shape illustration using Laplacian lines",
       IEEE TVCG 17(7), 2011, doi:10.1109/TVCG.2010.118.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> ls = laplacian_lines(Mesh(s.V, s.F), light=(0, 0, 1))  # Δz = −2z: the terminator z = 0
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2]).max() < 0.01)
    (1, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    thr = check_in_range(threshold, 0.0, None, name="threshold")
    if not isinstance(scale, str):
        scale = length_scale(mesh, scale)  # validates a numeric scale
    elif scale not in _RELATIVE and scale not in SCALES:
        raise ValueError(f"scale: unknown option {scale!r}; choose one of {sorted(SCALES + _RELATIVE)}")
    rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
    il = illumination(
        mesh, view=view, camera=camera, light=light, clamp=clamp, smoothing=smoothing, gradient=gradient
    )
    gmag = np.linalg.norm(il.gradient, axis=1)
    tau = _tau(mesh, thr, scale, gmag)

    def tl(x):
        return None if x is None else [float(t) for t in np.asarray(x, dtype=np.float64).reshape(-1)]

    params = {
        "view": tl(view),
        "camera": tl(camera),
        "light": tl(light),
        "clamp": bool(clamp),
        "smoothing": int(smoothing),
        "gradient": gradient,
        "threshold": thr,
        "scale": scale,
        "boundary_rings": rings,
    }
    meta = {"method": "laplacian_lines", "params": params}
    key = ("lines_laplacian.interior_faces", rings)
    if key not in mesh._cache:  # view-independent
        mask = ~near_boundary(mesh, rings)[mesh.F].any(axis=1)
        mask.flags.writeable = False
        mesh._cache[key] = mask
    faces = mesh._cache[key]
    gate = gmag - tau if tau > 0 else None
    ls = zero_crossings(
        mesh, il.laplacian, faces=faces, strength=gmag, gate=gate, label="laplacian", meta=meta
    )
    return ls if len(ls) else LineSet.empty(mesh, ("laplacian",), meta=meta)


class LaplacianLines(_Entry):
    """Registry entry ``laplacian_lines`` (:func:`laplacian_lines`)."""

    name = "laplacian_lines"
    role = "lines"
    description = (
        "Laplacian lines: zero set of the Laplacian of n·l where |grad(n·l)| > tau (Zhang 2009/2011)"
    )
    parameters = {"threshold": [0.0, 1.0, 2.0]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "light": None,
        "clamp": False,
        "smoothing": 3,
        "gradient": "fit",
        "threshold": 1.0,
        "scale": "median",
        "boundary_rings": 2,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return laplacian_lines(mesh, **self.check_params(params))
