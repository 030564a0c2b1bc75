"""Local-optimality certificate of a surface curve as a geodesic (the limit of t = 0 smoothing)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from meshlines._validation import check_in_range
from meshlines.geometry import angular_coordinate, geodesic_curvature
from meshlines.surface_curve import EDGE, VERTEX

if TYPE_CHECKING:
    from meshlines.surface_curve import SurfaceCurve

__all__ = ["GeodesicGap", "geodesic_gap"]


class GeodesicGap(NamedTuple):
    """Result of :func:`geodesic_gap`.

    gap : float
        The largest violation (radians) over the free points; 0 for a locally shortest curve.
    per_point : (N,) ndarray of float
        The violation per point (0 at fixed points, NaN at face points, which are not certified).
    worst : int
        Index of the point with the largest violation (-1 when there is no free point).
    certified : bool
        ``gap <= tol``.
    tol : float
        The tolerance used.
    """

    gap: float
    per_point: np.ndarray
    worst: int
    certified: bool
    tol: float


def geodesic_gap(
    curve: SurfaceCurve, *, fixed: Sequence[bool] | Sequence[int] | None = None, tol: float = 1e-6
) -> GeodesicGap:
    """How far a surface curve is from a locally shortest (geodesic) path, as an angle.

    Parameters
    ----------
    curve : SurfaceCurve
    fixed : sequence of bool or int, optional
        Points that are held (a boolean mask of length N or point indices), besides the end points of an
        open curve.
    tol : float, optional
        Certification tolerance in radians (default 1e-6).

    Returns
    -------
    GeodesicGap

    Notes
    -----
    A piecewise-straight curve on a triangle mesh is locally shortest, with its fixed points held, exactly
    when (Polthier & Schmies' characterisation of shortest geodesics, dissertation §3.2): every *edge*
    point lies on the straight line of its two neighbours in the unfolding of the two faces of its edge
    (turning angle 0), and at every interior *vertex* point both side angles are at least π (no shortcut
    around the vertex on either side). At a boundary vertex only the side inside the fan can be shortcut.
    The violation of a point is its turning angle |κ_i| (edge point) or ``π − min side angle`` when that is
    positive (vertex point); fixed points (the end points of an open curve, pinned points) have none.
    This is the certificate of a t = 0, τ = 0 smoothing result (``SmoothingResult.geodesic_gap``).

    Examples
    --------
    >>> from meshlines.testing import graph_grid
    >>> from meshlines.initial_curves import dijkstra_curve
    >>> m = graph_grid(5)
    >>> geodesic_gap(dijkstra_curve(m, [0, 4])).certified  # a straight row of the grid
    True
    """
    tol = check_in_range(tol, 0.0, None, name="tol")
    mesh, pts, n, closed = curve.mesh, curve.points, len(curve), curve.closed
    held = np.zeros(n, bool)
    if fixed is not None:
        f = np.asarray(fixed)
        if f.dtype == bool:
            if f.shape != (n,):
                raise ValueError(f"fixed: a boolean mask must have length {n}, got shape {f.shape}")
            held |= f
        elif f.size:
            if not np.issubdtype(f.dtype, np.integer) or f.min() < 0 or f.max() >= n:
                raise ValueError(f"fixed: expected point indices in [0, {n}), got {f.tolist()}")
            held[f] = True
    if not closed:
        held[0] = held[-1] = True
    gaps = np.zeros(n)
    for i in range(n):
        if held[i]:
            continue
        prev, p, nxt = pts[(i - 1) % n], pts[i], pts[(i + 1) % n]
        if p.kind == EDGE:
            gaps[i] = abs(geodesic_curvature(mesh, prev, p, nxt))
        elif p.kind == VERTEX:
            ring = mesh.one_ring(p.verts[0])
            ap = angular_coordinate(mesh, ring, prev)
            an = angular_coordinate(mesh, ring, nxt)
            if ring.boundary:
                inner = abs(ap - an)  # the side inside the open fan
            else:
                left = (ap - an) % ring.theta
                inner = min(left, ring.theta - left)
            gaps[i] = max(0.0, math.pi - inner)
        else:
            gaps[i] = np.nan
    free = ~held & np.isfinite(gaps)
    worst = int(np.flatnonzero(free)[np.argmax(gaps[free])]) if free.any() else -1
    gap = float(gaps[worst]) if worst >= 0 else 0.0
    return GeodesicGap(gap, gaps, worst, bool(gap <= tol), tol)
