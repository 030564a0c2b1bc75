"""Helpers shared by the baselines: input checks, resampling and assembling the result."""

from __future__ import annotations

import numbers

import numpy as np

# the shared input checks of every smoother live in the kernel; the baselines use them under these names
from meshlines.curve_cleanup import clean_curve
from meshlines.curve_cleanup import clean_points as clean_hairpins
from meshlines.initial_curves import curve_on_mesh as check_curve
from meshlines.mesh import require_manifold as check_mesh
from meshlines.surface_curve import CurveError, SurfaceCurve

from ._result import BaselineResult, LazyInfo
from ._trace import chain_kinds, clean_points

__all__ = [
    "check_mesh",
    "check_curve",
    "check_weight",
    "clean_input",
    "finish",
    "resample_polyline",
    "distance_tol",
]


def clean_input(curve):
    """The curve a baseline smooths: ``curve`` without zero-width hairpins and sub-tolerance segments
    (:func:`meshlines.curve_cleanup.clean_curve`; a retraced spur of a Dijkstra curve carries no shape, and
    smoothing across it would keep it), and the clean-up's summary for ``info["input_cleanup"]``."""
    work, rep = clean_curve(curve)
    return work, rep.as_dict()


def check_weight(value, *, name, positive=False):
    """A finite weight >= 0 (> 0 with ``positive``), as float."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a real number, got {type(value).__name__}")
    v = float(value)
    if not np.isfinite(v) or v < 0 or (positive and v == 0):
        raise ValueError(f"{name}: must be {'> 0' if positive else '>= 0'} and finite, got {value!r}")
    return v


def distance_tol(mesh):
    """Sampling tolerance of the Hausdorff distances the baselines report (1/50 of the mean edge length)."""
    return mesh.mean_edge_length / 50.0


def resample_polyline(P, spacing, *, closed):
    """Points spaced about ``spacing`` apart along the polyline ``P`` (its own end points kept exactly).

    For a closed polyline (first point not repeated) the points are spread evenly around the loop, starting
    at ``P[0]``. Returns ``(X, s)``: positions and the arc-length parameters along ``P``.
    """
    P = np.asarray(P, dtype=float)
    Q = np.vstack([P, P[:1]]) if closed else P
    seg = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    cum = np.r_[0.0, np.cumsum(seg)]
    L = float(cum[-1])
    k = max(int(np.ceil(L / spacing)), 3 if closed else 2)
    s = np.linspace(0.0, L, k + 1)
    if closed:
        s = s[:-1]
    idx = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(seg[idx] > 0, (s - cum[idx]) / seg[idx], 0.0)
    X = Q[idx] + t[:, None] * (Q[idx + 1] - Q[idx])
    X[0] = P[0]
    if not closed:
        X[-1] = P[-1]
    return X, s


def _hausdorff(initial, curve, tol):
    from meshlines.metrics import hausdorff_distance

    return float(hausdorff_distance(initial, curve, tol=tol))


#: a result point turning by more than this (|κ|, radians) is a spike of the mapping, not of the curve
SPIKE_TURN = 0.9 * np.pi


def _cut_spikes(mesh, chain, closed):
    """Remove points with |κ| > :data:`SPIKE_TURN` whose two neighbours share a triangle (the tip of a
    needle-thin spike left by mapping a smooth curve back onto the mesh: the cut stays within that triangle
    and shortens the curve), repeatedly; returns the chain and the number of points removed."""
    from meshlines.geometry import geodesic_curvature
    from meshlines.surface_curve import point_faces

    pts = list(chain)
    removed = 0
    changed = True
    while changed and len(pts) >= (4 if closed else 3):
        changed = False
        n = len(pts)
        for i in range(n) if closed else range(1, n - 1):
            a, p, b = pts[i - 1], pts[i], pts[(i + 1) % n]
            if a == b or not point_faces(mesh, a) & point_faces(mesh, b):
                continue
            try:
                k = abs(geodesic_curvature(mesh, a, p, b))
            except (ValueError, ZeroDivisionError):  # pragma: no cover - a degenerate corner
                continue
            if k > SPIKE_TURN:
                del pts[i]
                removed += 1
                changed = True
                break
    return pts, removed


def finish(mesh, initial, chain, *, params, info, seconds, closed, tol=None, distance=None):
    """Clean ``chain``, put back the exact end points of an open curve, validate, and build the result.

    The clean-up removes consecutive duplicates, redundant face points, and every zero-width hairpin and
    sub-tolerance segment (:func:`meshlines.curve_cleanup.clean_points`, summarised in ``info["cleanup"]``),
    so no baseline returns a curve that reverses onto itself.

    ``info["distance"]`` is the Hausdorff distance to the initial curve, sampled with ``tol`` (default
    :func:`distance_tol`). It is computed on first access (``info`` is a :class:`LazyInfo`), so callers that
    never read it do not pay for it; ``distance`` passes a value the caller has already computed for this
    very chain and ``tol``."""
    chain = list(chain)
    if not closed:
        chain[0] = initial.points[0]
        chain[-1] = initial.points[-1]
    chain = clean_points(mesh, chain, closed=closed)
    if len(chain) >= 2:
        chain, rep = clean_hairpins(mesh, chain, closed=closed)
        cleanup = rep.as_dict()
        chain, n_spikes = _cut_spikes(mesh, chain, closed)
        cleanup["n_spikes"] = n_spikes
    else:
        cleanup = None
    if closed and len(chain) < 3:
        raise CurveError(
            f"curve: the closed result collapsed to {len(chain)} point(s) (a contractible loop shrank away)"
        )
    curve = SurfaceCurve(mesh, chain, closed=closed)
    info = dict(info)
    if cleanup is not None:
        info["cleanup"] = cleanup
    info.setdefault("status", "ok")
    info.setdefault("status_reason", "")
    info["n_points"] = len(curve)
    info.update({f"n_{k}_points": v for k, v in chain_kinds(curve.points).items()})
    tol = distance_tol(mesh) if tol is None else tol
    if distance is not None:
        info["distance"] = float(distance)
    info = LazyInfo(info, lazy={"distance": lambda: _hausdorff(initial, curve, tol)})
    info["length"] = curve.length
    info["initial_length"] = initial.length
    return BaselineResult(
        curve=curve,
        initial=initial,
        params=dict(params),
        seconds=seconds,
        info=info,
    )
