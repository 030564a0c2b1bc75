"""Self-intersections of a polyline (a curve on a surface), counted as pairs of touching segments.

A smoothed curve should stay simple. This metric counts the pairs of non-adjacent segments of the polyline
whose Euclidean distance in R³ is at most a tolerance. For a curve on a triangle mesh this is the same as
crossing on the surface: each segment lies in one closed triangle, so two segments meet in R³ exactly when
they meet inside a common triangle or at a common point of an edge or vertex (assuming the mesh itself does
not self-intersect).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial import cKDTree

from meshlines._validation import check_in_range
from meshlines.surface_curve import SurfaceCurve

from ._polyline import _as_polyline, _bbox_diagonal, _segment_segment_distance

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["count_self_intersections"]


def _points_and_closure(curve, closed):
    """Curve points without a repeated closing point, and whether the curve is closed."""
    if isinstance(curve, SurfaceCurve):
        P = _as_polyline(curve, closed, name="curve")
        return (P[:-1] if curve.closed else P), curve.closed
    P = _as_polyline(curve, name="curve")
    repeats = P.shape[0] >= 2 and np.array_equal(P[0], P[-1])
    if closed is None:
        closed = bool(repeats and P.shape[0] >= 4)
    elif not isinstance(closed, (bool, np.bool_)):
        raise TypeError(f"closed: expected None or a bool, got {type(closed).__name__}")
    closed = bool(closed)
    if closed and repeats:
        P = P[:-1]
    return P, closed


def _collapse(P, closed, tol):
    """Drop points within ``tol`` of the previously kept point (and, when closed, of the first point)."""
    step = np.linalg.norm(np.diff(P, axis=0), axis=1)
    if P.shape[0] > 1 and np.any(step <= tol):
        keep = [0]
        for i in range(1, P.shape[0]):
            if np.linalg.norm(P[i] - P[keep[-1]]) > tol:
                keep.append(i)
        P = P[keep]
    if closed:
        while P.shape[0] > 1 and np.linalg.norm(P[-1] - P[0]) <= tol:
            P = P[:-1]
    return P


def _self_intersection_pairs(P, closed, tol):
    """(p, 2) index pairs ``i < j`` of non-adjacent segments of ``P`` at distance ``<= tol``.

    Segment i joins ``P[i]`` and ``P[i + 1]`` (and, when closed, segment n − 1 joins ``P[n − 1]`` and
    ``P[0]``). ``P`` must not contain consecutive points within ``tol`` of each other (see :func:`_collapse`).
    """
    Q = np.vstack([P, P[:1]]) if closed else P
    S0, S1 = Q[:-1], Q[1:]
    m = S0.shape[0]
    if m < (4 if closed else 3):  # every pair of segments is adjacent
        return np.empty((0, 2), dtype=np.int64)
    L = np.linalg.norm(S1 - S0, axis=1)
    # Broad phase: cut segments into pieces of length <= ell; two pieces within tol of each other have
    # midpoints within ell + tol (each piece lies within half its length of its midpoint).
    ell = max(float(np.median(L)), float(L.sum()) / (4.0 * m))
    cnt = np.maximum(np.ceil(L / ell).astype(np.int64), 1)
    lab = np.repeat(np.arange(m), cnt)
    k = np.arange(lab.shape[0]) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    t = (k + 0.5) / cnt[lab]
    mids = S0[lab] + t[:, None] * (S1[lab] - S0[lab])
    cand = cKDTree(mids).query_pairs((ell + tol) * (1.0 + 1e-9) + 1e-300, output_type="ndarray")
    i = np.minimum(lab[cand[:, 0]], lab[cand[:, 1]])
    j = np.maximum(lab[cand[:, 0]], lab[cand[:, 1]])
    ok = j - i > 1
    if closed:
        ok &= ~((i == 0) & (j == m - 1))
    keys = np.unique(i[ok] * m + j[ok])
    i, j = keys // m, keys % m
    # Narrow phase: exact segment-segment distance.
    d = _segment_segment_distance(S0[i], S1[i], S0[j], S1[j])
    hit = d <= tol
    return np.stack([i[hit], j[hit]], axis=1)


def count_self_intersections(
    curve: SurfaceCurve | ArrayLike, *, tol: float | None = None, closed: bool | None = None
) -> int:
    """Number of pairs of non-adjacent segments of a polyline that touch or cross (distance ≤ ``tol``).

    Parameters
    ----------
    curve : SurfaceCurve or (k, 3) array_like of float
        The curve. For a :class:`~meshlines.SurfaceCurve` closure comes from the curve.
    tol : float, optional
        Contact distance, ≥ 0. Default: 1e-9 × the diagonal of the curve's bounding box. It should be much
        smaller than the shortest segment; ``tol=0`` finds only contacts that are exact in floating point.
    closed : bool, optional
        Closure of a plain array. ``None`` (default) treats an array whose last point repeats the first as
        closed (with at least 3 distinct points) and any other array as open. ``True`` closes it (the
        repeated point is optional). ``False`` keeps it open, so a last point equal to the first is a contact.

    Returns
    -------
    int
        The number of segment pairs {i, j}, i and j not adjacent, with dist(segment i, segment j) ≤ tol. 0
        means the curve is simple.

    Raises
    ------
    ValueError
        ``curve`` empty, of the wrong shape or with NaN/inf (naming ``curve``); ``tol`` negative or not
        finite; ``closed=False`` for a closed :class:`~meshlines.SurfaceCurve`.

    Notes
    -----
    Segments i and i + 1 share a point and are never counted; for a closed curve neither are the last and the
    first segment (the wrap-around pair). Consecutive points within ``tol`` of each other are merged first, so
    a zero-length segment does not make its two neighbours touch. Every other pair at distance ≤ tol counts,
    whether the segments cross or merely touch.

    What is counted is *segment pairs*, not crossing events: a transversal crossing inside two segments gives
    1; a crossing or touching at a vertex of one branch that lies inside a segment of the other gives 2 (both
    segments at that vertex touch the other segment); a curve passing twice through the same point, as vertex
    paths on meshes do, gives 4.

    On a surface mesh every segment of a :class:`~meshlines.SurfaceCurve` lies in one closed triangle, so two
    segments meet in R³ exactly when they lie in the same triangle and intersect there, or share a point of an
    edge or a vertex. The 3D test is therefore the surface test (unless the mesh itself self-intersects or has
    sheets closer than ``tol``).

    Broad phase: segments are cut into pieces of length ≤ ℓ (about the median segment length) and a KD-tree
    returns the piece pairs whose midpoints are within ℓ + tol, which contain every pair of pieces within tol.
    Narrow phase: the exact segment-to-segment distance (the minimum of a convex quadratic over the parameter
    square, checked at its interior critical point and on the four edges). A 10 000-segment curve takes a few
    hundredths of a second. Supplementary to the metrics of ``docs/method.md`` §3.1.

    Examples
    --------
    A figure eight (a bow tie) crosses itself once; a square does not, and its wrap-around pair is adjacent:

    >>> bow_tie = [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]]
    >>> count_self_intersections(bow_tie, closed=True)
    1
    >>> square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]]
    >>> count_self_intersections(square)
    0
    >>> count_self_intersections(square, closed=False)  # open: the end touches the start
    1
    """
    P, is_closed = _points_and_closure(curve, closed)
    if tol is None:
        tol = 1e-9 * _bbox_diagonal(P)
    else:
        tol = check_in_range(tol, 0.0, None, name="tol")
    P = _collapse(P, is_closed, tol)
    return int(_self_intersection_pairs(P, is_closed, tol).shape[0])
