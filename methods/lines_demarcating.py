"""Demarcating curves: zero set of the normal curvature in the direction of largest curvature change
(``docs/feature-lines.md`` §4.7, Kolomenkin, Shimshoni & Tal 2008)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from meshlines._validation import check_in_range, check_int
from meshlines.diffgeo import DiffGeo, demarcating_direction, quadratic_form
from meshlines.lines import LineSet, length_scale, near_boundary, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

__all__ = ["demarcating_curves", "demarcating_fields", "DemarcatingFields", "DemarcatingCurves"]


class DemarcatingFields(NamedTuple):
    """Per-vertex fields of :func:`demarcating_fields`.

    ``direction`` (n, 3) the unit tangent ``g_p = argmax_{|w|=1} C(w, w, w)``; ``change`` (n,) the maximum
    ``C(g_p, g_p, g_p) ≥ 0``; ``curvature`` (n,) the normal curvature ``κ_n(g_p) = II(g_p, g_p)``, whose zero
    set is the demarcating curve.
    """

    direction: np.ndarray
    change: np.ndarray
    curvature: np.ndarray


def demarcating_fields(mesh: Mesh) -> DemarcatingFields:
    """Per-vertex ``g_p``, ``C(g_p, g_p, g_p)`` and ``κ_n(g_p)`` from the curvature-derivative tensor.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    DemarcatingFields

    Notes
    -----
    ``g_p`` maximises the cubic form ``C(w, w, w)`` of :attr:`~meshlines.diffgeo.DiffGeo.derivative_tensor`
    over unit tangents (:func:`~meshlines.diffgeo.demarcating_direction`, docs/feature-lines.md §4.7). ``κ_n(g_p)`` is
    evaluated with the full tensor ``II`` in the vertex frame, so it stays well defined at umbilics and planar
    points.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> t = dg.torus(1.0, 0.5, n_major=64, n_minor=32)
    >>> fld = demarcating_fields(Mesh(t.V, t.F))
    >>> j = 24 * 64  # v = 3π/2 (bottom of the tube): κ1 = 1/r = 2 along the meridian, κ2 = 0
    >>> bool(abs(fld.curvature[j] - 2 / 3) < 0.05)  # cos²φ = 1/3 from C = 3 c x y²: κ_n = κ1/3
    True
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    geo = DiffGeo.of(mesh)
    u, v = geo.frames
    phi, cmax = demarcating_direction(geo.derivative_tensor)
    c, s = np.cos(phi), np.sin(phi)
    g = c[:, None] * u + s[:, None] * v
    kn = quadratic_form(geo.curvature_tensor, c, s)
    return DemarcatingFields(g, cmax, kn)


def demarcating_curves(
    mesh: Mesh,
    *,
    threshold: float = 10.0,
    scale: str | float = "bbox",
    angle_tol: float = 45.0,
    boundary_rings: int = 2,
) -> LineSet:
    """Demarcating curves of ``mesh``: ``κ_n(g_p) = 0``, ``g_p`` the direction of largest curvature change.

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with consistently oriented faces.
    threshold : float, optional
        Strength filter: a segment is dropped if ``|C(g_p, g_p, g_p)| < threshold / L²`` at both end points
        (default 10; 0 keeps all). ``|C|`` is the curvature derivative across the curve, in units of
        1/length², hence the normalisation by ``L²``. The default is a noise floor for smooth analytic
        surfaces (it removes the lines where ``C`` vanishes and ``g_p`` is undefined); on scanned meshes
        the median of ``|C| L²`` is typically 10²–10³ (bunny 640, cow 1300), so salient lines need a
        threshold of that order.
    scale : {'bbox', 'edge', 'feature_size'} or float, optional
        The length ``L`` of the normalisation, see :func:`meshlines.lines.length_scale` (default the
        bounding-box diagonal).
    angle_tol : float, optional
        Consistency test of ``g_p`` inside a face, in degrees (default 45°, as in Kolomenkin et al.'s
        extractor): corner directions within ``angle_tol`` of each other are "similar".
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2), where the
        one-sided derivative tensor is unreliable (:func:`~meshlines.lines.near_boundary`); −1 keeps all.

    Returns
    -------
    LineSet
        Label ``"demarcating"``; strength ``C(g_p, g_p, g_p)`` interpolated to the end points.

    Notes
    -----
    Per face (Kolomenkin et al. Sec. 3.2, as paraphrased in docs/feature-lines.md §4.7): if no two corner directions are
    similar the face is discarded; if exactly one pair is similar, the derivative tensors of that pair are
    transported into the third vertex's frame, averaged, and ``g_p`` and ``κ_n(g_p)`` (with the third vertex's
    own ``II``) are recomputed there, for this face only; otherwise the vertex values are used. The zero
    crossings of the resulting per-corner ``κ_n(g_p)`` are found by linear interpolation on the edges
    (:func:`~meshlines.lines.zero_crossings` with per-corner values). View-independent, third order.

    References
    ----------
    .. [1] M. Kolomenkin, I. Shimshoni, A. Tal, "Demarcating curves for shape illustration", ACM TOG 27(5)
       (SIGGRAPH Asia 2008).

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> # z = f(x) with f = 0.15 x² + 0.5 x³ bends from concave to convex at f'' = 0, i.e. x = −0.1
    >>> g = dg.polynomial_graph([0.15, 0, 0, 0.5, 0, 0, 0], n=41)
    >>> ls = demarcating_curves(Mesh(g.V, g.F))
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 0] + 0.1).max() < 0.01)
    (1, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    thr = check_in_range(threshold, 0.0, None, name="threshold")
    tol = check_in_range(angle_tol, 0.0, 180.0, name="angle_tol")
    rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
    L = length_scale(mesh, scale)
    geo = DiffGeo.of(mesh)
    fld = demarcating_fields(mesh)
    F = mesh.F
    G = fld.direction[F]  # (m, 3, 3)
    cos_tol = np.cos(np.radians(tol))
    pairs = ((0, 1), (1, 2), (2, 0))
    sim = np.stack([np.einsum("ij,ij->i", G[:, a], G[:, b]) >= cos_tol - 1e-12 for a, b in pairs], axis=1)
    npairs = sim.sum(axis=1)
    KN = fld.curvature[F].copy()
    ST = fld.change[F].copy()
    fix = np.flatnonzero(npairs == 1)
    if fix.size:
        which = np.argmax(sim[fix], axis=1)  # the similar pair: (0,1) -> odd corner 2, (1,2) -> 0, (2,0) -> 1
        odd = (which + 2) % 3
        ca, cb = (odd + 1) % 3, (odd + 2) % 3
        vo, va, vb = F[fix, odd], F[fix, ca], F[fix, cb]
        Cavg = 0.5 * (geo.transport_derivative_tensor(va, vo) + geo.transport_derivative_tensor(vb, vo))
        phi, cmax = demarcating_direction(Cavg)
        KN[fix, odd] = quadratic_form(geo.curvature_tensor[vo], np.cos(phi), np.sin(phi))
        ST[fix, odd] = cmax
    faces = (npairs >= 1) & ~near_boundary(mesh, rings)[F].any(axis=1)
    params = {
        "threshold": thr,
        "scale": scale if isinstance(scale, str) else float(scale),
        "angle_tol": tol,
        "boundary_rings": rings,
    }
    meta = {"method": "demarcating_curves", "params": params, "length_scale": L}
    ls = zero_crossings(mesh, KN, faces=faces, strength=ST, label="demarcating", meta=meta)
    if thr > 0 and len(ls):
        ls = ls.filter_strength(thr / L**2)
    return ls if len(ls) else LineSet.empty(mesh, ("demarcating",), meta=meta)


class DemarcatingCurves(_Entry):
    """Registry entry ``demarcating_curves`` (:func:`demarcating_curves`)."""

    name = "demarcating_curves"
    role = "lines"
    description = "Demarcating curves: zero set of II(g_p, g_p), g_p = argmax C(w,w,w) (Kolomenkin 2008)"
    parameters = {"threshold": [0.0, 10.0, 100.0]}
    defaults = {"threshold": 10.0, "scale": "bbox", "angle_tol": 45.0, "boundary_rings": 2}

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return demarcating_curves(mesh, **self.check_params(params))
