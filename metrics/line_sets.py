"""Metrics for sets of feature lines: matching, distances, fragmentation, robustness and frame coherence.

A *line set* is a finite union of straight segments, given as a :class:`~meshlines.lines.LineSet` (its
``positions``, ``(s, 2, 3)``) or as a plain ``(s, 2, d)`` array of segment end points with ``d = 3`` (object
space) or ``d = 2`` (image space, e.g. pixel coordinates). Segments need not be chained or ordered; the metrics
see the set as a point set with its arc-length measure (``docs/feature-lines.md`` §2, "Output": one segment per face,
optionally chained into polylines). Zero-length segments carry no arc length and are ignored, except by
:func:`fragment_statistics`, which counts them as the extraction chained them.

=====================================  =======================================================================
:func:`line_precision_recall`          length-weighted precision, recall and F1 at a tolerance (exact)
:func:`line_chamfer_distance`          symmetrised arc-length mean distance (point-to-segment)
:func:`line_hausdorff_distance`        symmetric Hausdorff distance (point-to-segment)
:func:`fragment_statistics`            total length, number of fragments (polylines), mean fragment length
:func:`line_robustness`                all of the above for lines from a noisy mesh against a clean one
:func:`project_lines`                  segments in pixel coordinates for a :class:`~meshlines.camera.Camera`
:func:`frame_change`                   how much a line set changes between two frames
:func:`frame_coherence`                :func:`frame_change` for an extractor over small camera orbits
=====================================  =======================================================================

All functions are deterministic. The tolerance ``tol`` and the sampling ``spacing`` are dimensionless numbers
times a length scale ``scale``: ``"reference"`` (the bounding-box diagonal of the reference set),
``"union"`` (of both sets), a :class:`~meshlines.Mesh` (its bounding-box diagonal, as
:func:`meshlines.lines.length_scale` ``(mesh, "bbox")``), or a positive number (``scale=1.0`` makes ``tol`` and
``spacing`` absolute, e.g. in pixels). The functions live in one module because they share one input coercion,
one sampling rule and one KD-tree distance kernel, and are used together (as in scikit-image's
``metrics/set_metrics.py``).

Distances are exact point-to-*segment* distances, never point-to-sample distances: a KD-tree over the
midpoints of short pieces of the segments proposes candidates, and the closed-form distance to every
candidate that can be nearest is evaluated, so the metrics scale to 10⁵–10⁶ segments.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from meshlines._validation import check_choice, check_in_range
from meshlines.camera import Camera
from meshlines.lines import LineSet
from meshlines.mesh import Mesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "LineMatch",
    "FragmentStats",
    "LineComparison",
    "FrameCoherence",
    "line_precision_recall",
    "line_chamfer_distance",
    "line_hausdorff_distance",
    "fragment_statistics",
    "line_robustness",
    "project_lines",
    "frame_change",
    "frame_coherence",
]

_SCALES = ("reference", "union")
_SPACES = ("object", "image")
# Below this many (point, segment) pairs distances are computed densely, without a KD-tree.
_BRUTE_LIMIT = 1 << 18
# Number of (point, segment) or (piece, piece) pairs evaluated at once.
_PAIR_CHUNK = 1 << 20


class LineMatch(NamedTuple):
    """Length-weighted matching of a candidate line set against a reference (:func:`line_precision_recall`).

    ``precision = matched_candidate_length / candidate_length``,
    ``recall = matched_reference_length / reference_length``, ``f1`` their harmonic mean. The lengths (in the
    units of the input) allow micro-averaging over many meshes.
    """

    precision: float
    recall: float
    f1: float
    matched_candidate_length: float
    candidate_length: float
    matched_reference_length: float
    reference_length: float


class FragmentStats(NamedTuple):
    """Fragmentation of a line set (:func:`fragment_statistics`).

    ``mean_fragment_length = total_length / n_fragments`` (NaN for an empty set).
    """

    total_length: float
    n_fragments: int
    mean_fragment_length: float
    n_segments: int


class LineComparison(NamedTuple):
    """Matching and distances between two line sets (:func:`line_robustness`, :func:`frame_change`).

    Precision, recall and F1 as in :class:`LineMatch` (1 is perfect); Chamfer and Hausdorff distances as in
    :func:`line_chamfer_distance` and :func:`line_hausdorff_distance` (0 is perfect), in the units of the
    compared coordinates.
    """

    precision: float
    recall: float
    f1: float
    chamfer: float
    hausdorff: float


class FrameCoherence(NamedTuple):
    """One camera rotation of :func:`frame_coherence`: the angle in degrees and the fields of
    :class:`LineComparison` between the lines of the rotated and of the original camera."""

    angle: float
    precision: float
    recall: float
    f1: float
    chamfer: float
    hausdorff: float


# ------------------------------------------------------------------------------------------------------------
# input coercion


def _as_segments(lines, *, name):
    """A new ``(s, 2, d)`` float64 array (``d`` in {2, 3}, or ``d = 0`` for an untyped empty input)."""
    if isinstance(lines, LineSet):
        return np.array(lines.positions, dtype=np.float64)
    if isinstance(lines, (str, bytes, dict, Mesh)) or lines is None:
        raise TypeError(
            f"{name}: expected a LineSet or an (s, 2, d) array of segments, got {type(lines).__name__}"
        )
    try:
        arr = np.array(lines, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a LineSet or an (s, 2, d) array of segments ({e})") from e
    if arr.size == 0 and arr.ndim == 1:
        return np.zeros((0, 2, 0))
    if arr.ndim != 3 or arr.shape[1] != 2 or arr.shape[2] not in (2, 3):
        raise ValueError(
            f"{name}: expected shape (s, 2, 3) or (s, 2, 2) of segment end points, got {arr.shape}"
        )
    bad = np.flatnonzero(~np.isfinite(arr).all(axis=(1, 2)))
    if bad.size:
        raise ValueError(
            f"{name}: {bad.size} segments with NaN/inf coordinates, first ids {bad[:10].tolist()}"
        )
    return arr


def _dims(arrays, names):
    dims = {a.shape[2] for a in arrays if a.shape[2]}
    if len(dims) > 1:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"{', '.join(names)}: segments must all be 2-D or all be 3-D, got {shapes}")
    d = dims.pop() if dims else 3
    return [a if a.shape[2] else np.zeros((0, 2, d)) for a in arrays], d


def _positive(S):
    """The segments of positive length (the others carry no arc length)."""
    return S[np.linalg.norm(S[:, 1] - S[:, 0], axis=1) > 0]


def _pair(A, B, names) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    (A, B), d = _dims([_as_segments(A, name=names[0]), _as_segments(B, name=names[1])], names)
    return _positive(A), _positive(B), d


def _diag(*sets):
    P = np.concatenate([S.reshape(-1, S.shape[2]) for S in sets])
    if not P.shape[0]:
        return 0.0
    return float(np.linalg.norm(P.max(axis=0) - P.min(axis=0)))


def _resolve_scale(scale, A, B, d):
    """The length ``L`` behind relative tolerances; ``B`` is the reference."""
    if isinstance(scale, str):
        check_choice(scale, _SCALES, name="scale")
        L = _diag(B) if scale == "reference" else _diag(A, B)
        if L == 0.0:  # no reference (or nothing at all): fall back to whatever there is
            L = _diag(A, B)
        return L if L > 0 else 1.0
    if isinstance(scale, Mesh):
        if d != 3:
            raise ValueError("scale: a Mesh scale needs 3-D segments; pass a number for 2-D (image) segments")
        bb = scale.bounding_box
        return float(np.linalg.norm(bb[1] - bb[0])) or 1.0
    if isinstance(scale, numbers.Real) and not isinstance(scale, bool):
        return check_in_range(scale, 0.0, None, lo_open=True, name="scale")
    raise TypeError(
        f"scale: expected one of {list(_SCALES)}, a Mesh or a positive number, got {type(scale).__name__}"
    )


def _relative(value, *, name):
    return check_in_range(value, 0.0, None, lo_open=True, name=name)


# ------------------------------------------------------------------------------------------------------------
# sampling and pieces


def _subdivide(S, h):
    """Split every segment into ``ceil(L / h)`` equal pieces: returns ``(P0, D, n)`` with the pieces
    ``P0 + t D`` and the number of pieces per segment."""
    D = S[:, 1] - S[:, 0]
    L = np.linalg.norm(D, axis=1)
    n = (
        np.maximum(np.ceil(L / h), 1).astype(np.int64)
        if math.isfinite(h)
        else np.ones(L.size, dtype=np.int64)
    )
    seg = np.repeat(np.arange(S.shape[0]), n)
    k = np.arange(seg.size) - np.repeat(np.cumsum(n) - n, n)
    Dp = D[seg] / n[seg, None]
    return S[seg, 0] + k[:, None] * Dp, Dp, n


def _nodes(S, h):
    """Points ``t = k / n`` (k = 0 .. n) of every segment split into ``n = ceil(L / h)`` equal pieces, and
    their composite-trapezoid weights (``L / n``, halved at the segment end points)."""
    D = S[:, 1] - S[:, 0]
    L = np.linalg.norm(D, axis=1)
    n = (
        np.maximum(np.ceil(L / h), 1).astype(np.int64)
        if math.isfinite(h)
        else np.ones(L.size, dtype=np.int64)
    )
    seg = np.repeat(np.arange(S.shape[0]), n + 1)
    k = np.arange(seg.size) - np.repeat(np.cumsum(n + 1) - (n + 1), n + 1)
    t = k / n[seg]
    X = S[seg, 0] + t[:, None] * D[seg]
    w = (L / n)[seg] * np.where((k == 0) | (k == n[seg]), 0.5, 1.0)
    return X, w


# ------------------------------------------------------------------------------------------------------------
# exact point-to-segment distances


def _point_segment(X, P0, D, DD):
    """Element-wise exact distance from ``X[i]`` to the segment ``P0[i] + t D[i]``, t in [0, 1]."""
    W = X - P0
    t = np.clip(np.einsum("...k,...k->...", W, D) / DD, 0.0, 1.0)
    R = W - t[..., None] * D
    return np.sqrt(np.einsum("...k,...k->...", R, R))


def _distances(X, S):
    """(n,) exact distances from the points ``X`` (n, d) to the union of the segments ``S`` (m, 2, d)."""
    m = S.shape[0]
    out = np.empty(X.shape[0])
    if X.shape[0] * m <= _BRUTE_LIMIT:
        P0, D = S[:, 0], S[:, 1] - S[:, 0]
        DD = np.einsum("mk,mk->m", D, D)
        c = max(1, _PAIR_CHUNK // m)
        for i in range(0, X.shape[0], c):
            out[i : i + c] = _point_segment(X[i : i + c, None, :], P0, D, DD).min(axis=1)
        return out
    # KD-tree over the midpoints of pieces of length <= s. Every piece meets the union, so the distance d(x)
    # is at most r0, the distance to the nearest midpoint; the piece holding the nearest point b* of the union
    # has its midpoint within d(x) + s/2 <= r0 + s/2 of x. All pieces whose midpoints lie in that ball are
    # candidates, and the minimum of their exact distances is d(x).
    L = np.linalg.norm(S[:, 1] - S[:, 0], axis=1)
    P0, D, _ = _subdivide(S, float(np.median(L)))
    DD = np.einsum("mk,mk->m", D, D)
    half = 0.5 * float(np.sqrt(DD.max()))
    tree = cKDTree(P0 + 0.5 * D)
    npieces = P0.shape[0]
    block = max(1, _PAIR_CHUNK // 16)
    for i in range(0, X.shape[0], block):
        Xb = X[i : i + block]
        res = np.empty(Xb.shape[0])
        todo = np.arange(Xb.shape[0])
        k = min(8, npieces)
        while todo.size:
            dist, idx = tree.query(Xb[todo], k=k)
            dist, idx = dist.reshape(todo.size, k), idx.reshape(todo.size, k)
            bound = (dist[:, :1] + half) * (1.0 + 1e-12)
            cand = dist <= bound
            exact = _point_segment(Xb[todo, None, :], P0[idx], D[idx], DD[idx])
            res[todo] = np.where(cand, exact, np.inf).min(axis=1)
            more = cand[:, -1] & (k < npieces)  # the ball may hold more pieces than were fetched
            todo = todo[more]
            k = min(2 * k, npieces)
        out[i : i + block] = res
    return out


def _directed(A, B, h):
    """(mean, max) of d(·, B) over A: trapezoid rule on pieces of length <= h, maximum over their end points."""
    X, w = _nodes(A, h)
    d = _distances(X, B)
    return math.fsum(w * d) / math.fsum(w), float(d.max())


def _distance_pair(A, B, h):
    """(Chamfer, Hausdorff) of two non-empty sets of positive-length segments."""
    mab, hab = _directed(A, B, h)
    mba, hba = _directed(B, A, h)
    return 0.5 * (mab + mba), max(hab, hba)


def _empty_distance(A, B):
    if not A.shape[0] and not B.shape[0]:
        return 0.0
    return math.inf


# ------------------------------------------------------------------------------------------------------------
# exact coverage within a tolerance


def _quad_le0(a, b, c):
    """Interval ``{t : a t² + 2 b t + c <= 0}`` for ``a >= 0`` as ``(lo, hi)``; empty when ``lo > hi``."""
    lo = np.full(a.shape, np.inf)
    hi = np.full(a.shape, -np.inf)
    disc = b * b - a * c
    quad = (a > 0) & (disc >= 0)
    sq = np.sqrt(np.where(quad, disc, 0.0))
    q = -(b + np.where(b >= 0, sq, -sq))  # numerically stable roots q / a and c / q
    with np.errstate(divide="ignore", invalid="ignore"):
        r1 = np.where(quad, q / np.where(a > 0, a, 1.0), 0.0)
        r2 = np.where(quad & (q != 0), c / np.where(q != 0, q, 1.0), r1)
    lo = np.where(quad, np.minimum(r1, r2), lo)
    hi = np.where(quad, np.maximum(r1, r2), hi)
    flat = a == 0  # then b == 0 as well in every use below: a constant c
    lo = np.where(flat & (c <= 0), -np.inf, lo)
    hi = np.where(flat & (c <= 0), np.inf, hi)
    return lo, hi


def _capsule_intervals(A0, U, C0, V, tol):
    """``{t in [0, 1] : d(A0 + t U, [C0, C0 + V]) <= tol}`` per pair, as ``(lo, hi)`` (empty if lo >= hi).

    The set of points within ``tol`` of a segment is a capsule: two balls at the end points and the part of
    the infinite cylinder of radius ``tol`` between the two planes through the end points perpendicular to
    the segment. The capsule is convex, so its intersection with a line is one interval, the hull of the
    intersections with the three parts.
    """
    tol2 = tol * tol
    UU = np.einsum("pk,pk->p", U, U)
    lo = np.full(UU.shape, np.inf)
    hi = np.full(UU.shape, -np.inf)
    for C in (C0, C0 + V):
        W = A0 - C
        l, h = _quad_le0(UU, np.einsum("pk,pk->p", U, W), np.einsum("pk,pk->p", W, W) - tol2)
        ok = l <= h
        lo, hi = np.where(ok, np.minimum(lo, l), lo), np.where(ok, np.maximum(hi, h), hi)
    LV = np.sqrt(np.einsum("pk,pk->p", V, V))
    Vh = V / LV[:, None]
    W = A0 - C0
    upar, wpar = np.einsum("pk,pk->p", U, Vh), np.einsum("pk,pk->p", W, Vh)
    Up, Wp = U - upar[:, None] * Vh, W - wpar[:, None] * Vh
    l, h = _quad_le0(
        np.einsum("pk,pk->p", Up, Up), np.einsum("pk,pk->p", Up, Wp), np.einsum("pk,pk->p", Wp, Wp) - tol2
    )
    # slab 0 <= wpar + t upar <= |V|
    with np.errstate(divide="ignore", invalid="ignore"):
        s0 = np.where(upar != 0, -wpar / upar, 0.0)
        s1 = np.where(upar != 0, (LV - wpar) / upar, 0.0)
    inside = (wpar >= 0) & (wpar <= LV)
    sl = np.where(upar != 0, np.minimum(s0, s1), np.where(inside, -np.inf, np.inf))
    sh = np.where(upar != 0, np.maximum(s0, s1), np.where(inside, np.inf, -np.inf))
    l, h = np.maximum(l, sl), np.minimum(h, sh)
    ok = l <= h
    lo, hi = np.where(ok, np.minimum(lo, l), lo), np.where(ok, np.maximum(hi, h), hi)
    return np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0)


def _union_measure(group, lo, hi, n_groups):
    """(n_groups,) measure of the union of the intervals ``[lo, hi]`` of each group (sweep over end points)."""
    keep = hi > lo
    group, lo, hi = group[keep], lo[keep], hi[keep]
    x = np.concatenate([lo, hi])
    g = np.concatenate([group, group])
    step = np.concatenate([np.ones(lo.size, dtype=np.int64), -np.ones(hi.size, dtype=np.int64)])
    order = np.lexsort((-step, x, g))  # by group, then position, openings first
    x, g, step = x[order], g[order], step[order]
    depth = np.cumsum(step)  # every group closes all it opens, so the running sum restarts at 0
    gap = np.diff(x)
    use = (depth[:-1] > 0) & (g[1:] == g[:-1])
    return np.bincount(g[:-1][use], weights=gap[use], minlength=n_groups)


def _near_pairs(A0, AU, la, B0, BV, lb, tol):
    """Yield ``(rows, i, j)``: consecutive blocks ``rows`` of pieces of A with every pair ``(i, j)`` of a
    piece ``i`` in the block and a piece ``j`` of B that may lie within ``tol`` of it."""
    na, nb = A0.shape[0], B0.shape[0]
    if na * nb <= _BRUTE_LIMIT:
        i, j = np.divmod(np.arange(na * nb), nb)
        yield np.arange(na), i, j
        return
    # two pieces within tol of each other have midpoints within tol + la/2 + lb/2
    radius = (tol + 0.5 * (la.max() + lb.max())) * (1.0 + 1e-12)
    tree_b = cKDTree(B0 + 0.5 * BV)
    mid_a = A0 + 0.5 * AU
    counts = np.asarray(tree_b.query_ball_point(mid_a, radius, return_length=True), dtype=np.int64)
    ends = np.cumsum(counts)
    start = 0
    while start < na:
        base = ends[start - 1] if start else 0
        stop = max(int(np.searchsorted(ends, base + _PAIR_CHUNK, side="right")), start + 1)
        rows = np.arange(start, min(stop, na))
        pairs = cKDTree(mid_a[rows]).sparse_distance_matrix(tree_b, radius, output_type="ndarray")
        yield rows, rows[pairs["i"]], pairs["j"].astype(np.int64)
        start = rows[-1] + 1


def _covered_fraction(A, B, tol):
    """Share of the length of A within distance ``tol`` of B (both non-empty, positive-length segments)."""
    LA = np.linalg.norm(A[:, 1] - A[:, 0], axis=1)
    LB = np.linalg.norm(B[:, 1] - B[:, 0], axis=1)
    s = max(tol, float(np.median(np.concatenate([LA, LB]))))
    A0, AU, _ = _subdivide(A, s)
    B0, BV, _ = _subdivide(B, s)
    la = np.linalg.norm(AU, axis=1)
    lb = np.linalg.norm(BV, axis=1)
    parts = []
    for rows, i, j in _near_pairs(A0, AU, la, B0, BV, lb, tol):
        lo, hi = _capsule_intervals(A0[i], AU[i], B0[j], BV[j], tol)
        frac = _union_measure(i - rows[0], lo, hi, rows.size)
        parts.append(np.minimum(frac, 1.0) * la[rows])
    # the share of A's pieces that is covered (exactly 1.0 when all are), in units of A's length
    return min(math.fsum(np.concatenate(parts)) / math.fsum(la), 1.0)


# ------------------------------------------------------------------------------------------------------------
# public metrics


def line_precision_recall(
    candidate: LineSet | ArrayLike,
    reference: LineSet | ArrayLike,
    *,
    tol: float = 0.01,
    scale: str | Mesh | float = "reference",
) -> LineMatch:
    """Length-weighted precision, recall and F1 of a candidate line set against a reference.

    Parameters
    ----------
    candidate, reference : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float
        The two line sets (s segments each, any order and orientation), both 3-D or both 2-D.
    tol : float, optional
        Matching tolerance, > 0, in units of ``scale``; a point matches if it lies within distance
        ``tol · L`` of the other set (closed ball). Default 0.01.
    scale : {'reference', 'union'} or Mesh or float, optional
        The length ``L``: the bounding-box diagonal of the reference set (default) or of both sets, the
        bounding-box diagonal of a mesh (3-D only; pass the reference mesh), or a positive number (``1.0``:
        ``tol`` is absolute).

    Returns
    -------
    LineMatch
        ``precision`` = length of the candidate within ``tol·L`` of the reference / candidate length;
        ``recall`` = length of the reference within ``tol·L`` of the candidate / reference length;
        ``f1 = 2 P R / (P + R)`` (0 when P + R = 0); and the four lengths.

    Raises
    ------
    ValueError
        A wrong shape, NaN/inf coordinates, mixed 2-D and 3-D inputs (naming the argument), ``tol`` or a
        numeric ``scale`` not positive, an unknown ``scale`` string, a Mesh scale for 2-D segments.
    TypeError
        An input that is not a LineSet or an array of numbers, a ``scale`` of the wrong type.

    Notes
    -----
    With A the candidate, B the reference and N_τ(X) = {p : d(p, X) ≤ τ},

        P = |A ∩ N_τ(B)| / |A|,    R = |B ∩ N_τ(A)| / |B|,    F1 = 2 P R / (P + R),

    where |·| is arc length. The matched lengths are computed **exactly** (up to rounding), not by sampling:
    the points within τ of one segment form a convex capsule, so on another segment they form one parameter
    interval, found in closed form from the two end balls and the cylinder between them; the matched part of
    a segment is the union of these intervals over the nearby segments of the other set (a sweep over the
    interval end points). A KD-tree over the midpoints of pieces of the segments (length ≤ max(τ, median
    segment length)) proposes the nearby pairs; two pieces within τ have midpoints within τ plus their half
    lengths. The work grows with the number of segment pairs within τ.

    Edge cases: when both sets are empty (no positive-length segment) P = R = F1 = 1: nothing was to be found
    and nothing spurious was found, so an extraction that correctly finds no lines (a sphere has no ridges)
    scores as perfect. When exactly one set is empty, P = R = F1 = 0. Precision of A against B equals recall
    of B against A for the same absolute tolerance. With a relative ``scale`` the result is invariant under
    translations and uniform scaling (and axis permutations) of both sets; the axis-aligned bounding box is
    not rotation invariant, so compare rotated data with a numeric or Mesh scale.

    This is the line-set counterpart of edge-detection precision/recall with a distance tolerance, used for
    the feature-line requirements of ``docs/feature-lines.md`` §1.3 (smoothing, filtering) on the segment output
    of §2.

    References
    ----------
    .. [1] D. R. Martin, C. C. Fowlkes, J. Malik, "Learning to detect natural image boundaries using local
       brightness, color, and texture cues", IEEE TPAMI 26(5), 2004, doi:10.1109/TPAMI.2004.1273918.

    Examples
    --------
    A candidate [0, 2] against a reference [1, 4] on the x-axis, at an absolute tolerance of 0.5: the
    candidate matches on [0.5, 2] and the reference on [1, 2.5].

    >>> cand = [[[0, 0, 0], [2, 0, 0]]]
    >>> ref = [[[1, 0, 0], [4, 0, 0]]]
    >>> m = line_precision_recall(cand, ref, tol=0.5, scale=1.0)
    >>> m.precision, m.recall, round(m.f1, 12)
    (0.75, 0.5, 0.6)
    >>> line_precision_recall([], []).f1, line_precision_recall(cand, []).f1
    (1.0, 0.0)
    """
    A, B, d = _pair(candidate, reference, ("candidate", "reference"))
    tol = _relative(tol, name="tol")
    L = _resolve_scale(scale, A, B, d)
    la = math.fsum(np.linalg.norm(A[:, 1] - A[:, 0], axis=1))
    lb = math.fsum(np.linalg.norm(B[:, 1] - B[:, 0], axis=1))
    if not A.shape[0] and not B.shape[0]:
        return LineMatch(1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    if not A.shape[0] or not B.shape[0]:
        return LineMatch(0.0, 0.0, 0.0, 0.0, la, 0.0, lb)
    p = _covered_fraction(A, B, tol * L)
    r = _covered_fraction(B, A, tol * L)
    ma, mb = p * la, r * lb
    f1 = 2 * p * r / (p + r) if p + r > 0 else 0.0
    return LineMatch(p, r, f1, ma, la, mb, lb)


def line_chamfer_distance(
    A: LineSet | ArrayLike,
    B: LineSet | ArrayLike,
    *,
    spacing: float = 1e-3,
    scale: str | Mesh | float = "union",
) -> float:
    """Chamfer distance between two line sets: the mean of the two directed arc-length mean distances.

    Parameters
    ----------
    A, B : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float
        The two line sets, both 3-D or both 2-D.
    spacing : float, optional
        Quadrature step, > 0, in units of ``scale`` (default 1e-3).
    scale : {'union', 'reference'} or Mesh or float, optional
        The length ``L`` that ``spacing`` is relative to: the bounding-box diagonal of both sets (default), of
        ``B``, of a mesh, or a positive number (``1.0``: ``spacing`` is absolute).

    Returns
    -------
    float
        ``(m(A, B) + m(B, A)) / 2`` with ``m(A, B) = (1/|A|) ∫_A d(a, B) ds(a)``; 0 when both sets are
        empty, ``inf`` when exactly one is.

    Raises
    ------
    ValueError
        A wrong shape, NaN/inf coordinates, mixed 2-D and 3-D inputs, ``spacing`` or a numeric ``scale`` not
        positive, an unknown ``scale`` string.
    TypeError
        An input that is not a LineSet or an array of numbers, a ``scale`` of the wrong type.

    Notes
    -----
    Convention: the symmetrised *mean* (not the sum, and not of squared distances), each set weighted by its
    normalised arc length, as :func:`meshlines.metrics.mean_distance` does for polylines; so two parallel
    segments of equal extent at distance δ are at Chamfer distance δ. d(a, B) is the exact distance from a to
    the union of the segments of B (closed-form point-to-segment distance, KD-tree candidate search). Every
    segment of A is split into ⌈ℓ / h⌉ equal pieces, h = ``spacing`` · L, and the integral is evaluated with
    the composite trapezoid rule. Since d(·, B) is 1-Lipschitz, the result is within h / 2 of the exact value
    (exact when d(·, B) is affine along each piece, e.g. constant). The value is symmetric in A and B and, for
    an absolute spacing, invariant under rigid motions. It is not a metric (no triangle inequality).
    Supplementary metric for the feature-line requirements of ``docs/feature-lines.md`` §1.3 on the segments of
    §2.

    References
    ----------
    .. [1] H. G. Barrow, J. M. Tenenbaum, R. C. Bolles, H. C. Wolf, "Parametric correspondence and chamfer
       matching: two new techniques for image matching", IJCAI 1977, pp. 659–663.

    Examples
    --------
    Two parallel unit segments 0.3 apart, and a segment against a longer one:

    >>> round(line_chamfer_distance([[[0, 0, 0], [1, 0, 0]]], [[[0, 0.3, 0], [1, 0.3, 0]]]), 12)
    0.3
    >>> round(line_chamfer_distance([[[0, 0], [1, 0]]], [[[0, 0], [2, 0]]], spacing=0.01, scale=1.0), 12)
    0.125
    """
    A, B, d = _pair(A, B, ("A", "B"))
    spacing = _relative(spacing, name="spacing")
    L = _resolve_scale(scale, A, B, d)
    if not A.shape[0] or not B.shape[0]:
        return _empty_distance(A, B)
    mab, _ = _directed(A, B, spacing * L)
    mba, _ = _directed(B, A, spacing * L)
    return 0.5 * (mab + mba)


def line_hausdorff_distance(
    A: LineSet | ArrayLike,
    B: LineSet | ArrayLike,
    *,
    spacing: float = 1e-3,
    scale: str | Mesh | float = "union",
) -> float:
    """Symmetric Hausdorff distance between two line sets (as point sets).

    Parameters
    ----------
    A, B : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float
        The two line sets, both 3-D or both 2-D.
    spacing : float, optional
        Sampling step, > 0, in units of ``scale`` (default 1e-3).
    scale : {'union', 'reference'} or Mesh or float, optional
        The length ``L`` that ``spacing`` is relative to, as in :func:`line_chamfer_distance`.

    Returns
    -------
    float
        A value Ĥ with Ĥ ≤ H(A, B) ≤ Ĥ + h / 2, h = ``spacing`` · L; 0 when both sets are empty, ``inf``
        when exactly one is.

    Raises
    ------
    ValueError
        A wrong shape, NaN/inf coordinates, mixed 2-D and 3-D inputs, ``spacing`` or a numeric ``scale`` not
        positive, an unknown ``scale`` string.
    TypeError
        An input that is not a LineSet or an array of numbers, a ``scale`` of the wrong type.

    Notes
    -----
    H(A, B) = max(sup_{a∈A} d(a, B), sup_{b∈B} d(b, A)). Each segment of A is split into ⌈ℓ / h⌉ equal pieces
    and d(·, B) is evaluated exactly (point-to-segment, KD-tree candidate search) at the piece end points,
    segment end points included. As d(·, B) is 1-Lipschitz every point of A is within h / 2 of a sample, so
    the sampled maximum is a lower bound at most h / 2 too small, and exact when the supremum is attained at a
    sample (e.g. at a segment end point). Symmetric; satisfies the triangle inequality (up to the sampling
    bound); invariant under rigid motions for an absolute spacing. Supplementary metric for
    ``docs/feature-lines.md`` §1.3 on the segments of §2.

    References
    ----------
    F. Hausdorff, *Grundzüge der Mengenlehre*, Veit, Leipzig, 1914.

    Examples
    --------
    >>> line_hausdorff_distance([[[0, 0, 0], [1, 0, 0]]], [[[0, 0.3, 0], [1, 0.3, 0]]])
    0.3
    >>> line_hausdorff_distance([[[0, 0], [1, 0]]], [[[0, 0], [2, 0]]])  # from (2, 0) to (1, 0)
    1.0
    """
    A, B, d = _pair(A, B, ("A", "B"))
    spacing = _relative(spacing, name="spacing")
    L = _resolve_scale(scale, A, B, d)
    if not A.shape[0] or not B.shape[0]:
        return _empty_distance(A, B)
    _, hab = _directed(A, B, spacing * L)
    _, hba = _directed(B, A, spacing * L)
    return max(hab, hba)


def _fragments(S):
    """Number of chains of a segment array: segments sharing an end point (exactly equal coordinates) are
    chained, chains stop at points shared by more than two segments (the rule of ``LineSet.polylines``)."""
    k = S.shape[0]
    if not k:
        return 0
    P = S.reshape(2 * k, S.shape[2])  # np.unique compares values: -0.0 and 0.0 are one point
    _, inv = np.unique(P, axis=0, return_inverse=True)
    nodes = inv.reshape(k, 2)
    n = int(nodes.max()) + 1
    loop = nodes[:, 0] == nodes[:, 1]
    deg = np.bincount(nodes[~loop].ravel(), minlength=n)
    split = (deg[nodes] != 2) | loop[:, None]
    nodes = nodes.copy()
    nodes[split] = n + np.arange(int(split.sum()))
    n += int(split.sum())
    G = coo_matrix((np.ones(k), (nodes[:, 0], nodes[:, 1])), shape=(n, n))
    _, lab = connected_components(G, directed=False)
    return int(np.unique(lab[nodes[:, 0]]).size)


def fragment_statistics(lines: LineSet | ArrayLike) -> FragmentStats:
    """Total length, number of fragments (polylines) and mean fragment length of a line set.

    Parameters
    ----------
    lines : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float

    Returns
    -------
    FragmentStats
        ``total_length`` (sum of segment lengths), ``n_fragments``, ``mean_fragment_length =
        total_length / n_fragments`` (NaN when there is no fragment) and ``n_segments``.

    Raises
    ------
    ValueError
        A wrong shape or NaN/inf coordinates (naming ``lines``).
    TypeError
        An input that is not a LineSet or an array of numbers.

    Notes
    -----
    A fragment is a chain of segments: for a :class:`~meshlines.lines.LineSet` its polylines
    (:attr:`~meshlines.lines.LineSet.n_polylines`, chained by surface-point identity and line type and split
    at junctions). For a plain array, segments are chained where their end points have exactly equal
    coordinates, by the same rule: chains stop at points shared by more than two segments, so a "T" is three
    fragments and a closed loop one. Zero-length segments are kept here (each is a fragment unless chained).
    Many short fragments at equal total length indicate noisy, flickering lines (``docs/feature-lines.md`` §1.3,
    items 1 and 3; the polylines of §2).

    Examples
    --------
    A closed square, and a "T" made of three segments:

    >>> square = [[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]], [[0, 1], [0, 0]]]
    >>> fragment_statistics(square)
    FragmentStats(total_length=4.0, n_fragments=1, mean_fragment_length=4.0, n_segments=4)
    >>> fragment_statistics([[[0, 0], [1, 0]], [[1, 0], [2, 0]], [[1, 0], [1, 1]]]).n_fragments
    3
    """
    if isinstance(lines, LineSet):
        total, n, k = float(lines.total_length), int(lines.n_polylines), len(lines)
    else:
        S = _as_segments(lines, name="lines")
        total = float(np.linalg.norm(S[:, 1] - S[:, 0], axis=1).sum()) if S.shape[2] else 0.0
        n, k = _fragments(S) if S.shape[2] else 0, int(S.shape[0])
    return FragmentStats(total, n, total / n if n else math.nan, k)


def _compare(A, B, d, *, tol, scale, spacing):
    L = _resolve_scale(scale, A, B, d)
    m = line_precision_recall(A, B, tol=tol, scale=L)
    if not A.shape[0] or not B.shape[0]:
        ch = hd = _empty_distance(A, B)
    else:
        ch, hd = _distance_pair(A, B, spacing * L)
    return LineComparison(m.precision, m.recall, m.f1, ch, hd)


def line_robustness(
    clean: LineSet | ArrayLike,
    noisy: LineSet | ArrayLike,
    *,
    tol: float = 0.01,
    scale: str | Mesh | float = "reference",
    spacing: float = 1e-3,
) -> LineComparison:
    """Agreement of lines extracted on a noisy mesh with the lines of the clean mesh.

    Parameters
    ----------
    clean : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float
        Lines of the method on the clean mesh (the reference).
    noisy : LineSet or (s, 2, 3) or (s, 2, 2) array_like of float
        Lines of the same method, same parameters, on the noisy (or perturbed, re-meshed, smoothed) mesh (the
        candidate).
    tol : float, optional
        Matching tolerance in units of ``scale`` (default 0.01), as in :func:`line_precision_recall`.
    scale : {'reference', 'union'} or Mesh or float, optional
        The length behind ``tol`` and ``spacing``; default the bounding-box diagonal of the clean lines. Pass
        the clean mesh to use its diagonal, or ``1.0`` for absolute values.
    spacing : float, optional
        Quadrature step of the distances in units of ``scale`` (default 1e-3).

    Returns
    -------
    LineComparison
        ``precision`` (share of the noisy lines near clean lines: low means spurious lines), ``recall``
        (share of the clean lines recovered: low means lost lines), ``f1``, ``chamfer`` and ``hausdorff``
        (in input units).

    Raises
    ------
    ValueError, TypeError
        As :func:`line_precision_recall` and :func:`line_chamfer_distance`, naming ``clean`` or ``noisy``.

    Notes
    -----
    A thin wrapper: :func:`line_precision_recall` (noisy as candidate, clean as reference),
    :func:`line_chamfer_distance` and :func:`line_hausdorff_distance` with one length scale. It measures the
    smoothing requirement of ``docs/feature-lines.md`` §1.3 item 1: third-order lines on noisy meshes give
    spurious lines (low precision) and broken lines (low recall). The noise must not move the mesh so much
    that the comparison is dominated by the displacement itself; compare with the noise amplitude.

    Examples
    --------
    The noisy lines are the clean ones moved by 0.001 plus a spurious unit segment:

    >>> clean = [[[0, 0, 0], [3, 0, 0]]]
    >>> noisy = [[[0, 0.001, 0], [3, 0.001, 0]], [[0, 2, 0], [1, 2, 0]]]
    >>> r = line_robustness(clean, noisy, tol=0.01)
    >>> r.precision, r.recall
    (0.75, 1.0)
    """
    A, B, d = _pair(noisy, clean, ("noisy", "clean"))
    return _compare(
        A, B, d, tol=_relative(tol, name="tol"), scale=scale, spacing=_relative(spacing, name="spacing")
    )


def project_lines(lines: LineSet | ArrayLike, camera: Camera) -> NDArray[np.float64]:
    """Segments in pixel coordinates: the projection of a 3-D line set by a camera.

    Parameters
    ----------
    lines : LineSet or (s, 2, 3) array_like of float
    camera : Camera

    Returns
    -------
    (s', 2, 2) ndarray of float
        Pixel coordinates (``x`` right, ``y`` down, :meth:`~meshlines.camera.Camera.project`) of the end
        points; for a perspective camera the segments with an end point at depth ≤ 0 (at or behind the eye)
        are dropped, so s' ≤ s.

    Raises
    ------
    ValueError
        A wrong shape (2-D input included) or NaN/inf coordinates, naming ``lines``.
    TypeError
        ``camera`` not a :class:`~meshlines.camera.Camera`, or ``lines`` of the wrong type.

    Notes
    -----
    Central and parallel projections map straight segments to straight segments, so projecting the end
    points projects the whole segment (for perspective, if it lies in front of the eye). Occlusion is not
    handled: pass only the visible lines. The image-space metrics are the functions of this module applied to
    the result, e.g. to compare an image-space baseline's pixel edges with projected object-space lines
    (``docs/feature-lines.md`` §2, "Visibility"; pass ``scale=1.0`` for tolerances in pixels).

    Examples
    --------
    >>> cam = Camera(position=(0, 0, 5), focal_point=(0, 0, 0), width=200, height=100, parallel=True)
    >>> project_lines([[[0, 0, 0], [1, 0, 0]]], cam).tolist()  # 50 pixels per unit
    [[[100.0, 50.0], [150.0, 50.0]]]
    """
    if not isinstance(camera, Camera):
        raise TypeError(f"camera: expected meshlines.camera.Camera, got {type(camera).__name__}")
    S = _as_segments(lines, name="lines")
    if not S.shape[2]:
        return np.zeros((0, 2, 2))
    if S.shape[2] != 3:
        raise ValueError(f"lines: expected 3-D segments (s, 2, 3) to project, got {S.shape}")
    xy, depth = camera.project(S.reshape(-1, 3))
    xy, depth = xy.reshape(-1, 2, 2), depth.reshape(-1, 2)
    if not camera.parallel:
        xy = xy[(depth > 0).all(axis=1)]
    return np.ascontiguousarray(xy)


def frame_change(
    lines0: LineSet | ArrayLike,
    lines1: LineSet | ArrayLike,
    *,
    camera: Camera | None = None,
    tol: float = 0.01,
    scale: str | Mesh | float = "reference",
    spacing: float = 1e-3,
) -> LineComparison:
    """How much a line set changes between two frames: matching and distances of the second to the first.

    Parameters
    ----------
    lines0 : LineSet or (s, 2, 3) array_like of float
        Lines of the first frame (the reference); 2-D arrays are allowed when ``camera`` is None.
    lines1 : LineSet or (s, 2, 3) array_like of float
        Lines of the second frame (the candidate), e.g. for the camera rotated by a small angle.
    camera : Camera, optional
        None (default): compare in object space. A camera: project *both* sets with this one camera (the
        first frame's) and compare in pixels.
    tol : float, optional
        Matching tolerance in units of ``scale`` (default 0.01).
    scale : {'reference', 'union'} or Mesh or float, optional
        The length behind ``tol`` and ``spacing``; default the bounding-box diagonal of ``lines0`` (projected
        when ``camera`` is given). A Mesh means its bounding-box diagonal, or with ``camera`` the diagonal of
        the bounding box of its projected vertices in pixels.
    spacing : float, optional
        Quadrature step of the distances in units of ``scale`` (default 1e-3).

    Returns
    -------
    LineComparison
        F1 = 1 and Chamfer = Hausdorff = 0 mean the lines did not change; ``1 − recall`` is the share of the
        first frame's lines that disappeared ("popped out"), ``1 − precision`` the share of the second's that
        appeared ("popped in").

    Raises
    ------
    ValueError, TypeError
        As :func:`line_robustness`, naming ``lines0`` or ``lines1``; ``camera`` not a Camera.

    Notes
    -----
    Frame coherence (``docs/feature-lines.md`` §1.3 item 2: lines must not pop in or out between frames) is
    measured by comparing the lines of consecutive frames **as drawn on the same object**: in object space by
    default, or in the image of one common camera. Both are 0 (perfect) for view-independent lines (ridges,
    creases), whatever the camera motion. Projecting each set with its *own* camera would instead count the
    camera motion itself as change, even for lines fixed on the surface. Object space measures sliding of the
    lines on the surface in scene units; the common-camera image measures what the viewer sees in pixels,
    and ignores motion along the viewing rays.

    Examples
    --------
    >>> a = [[[0, 0, 0], [1, 0, 0]]]
    >>> frame_change(a, a)
    LineComparison(precision=1.0, recall=1.0, f1=1.0, chamfer=0.0, hausdorff=0.0)
    >>> two = [[[0, 0, 0], [1, 0, 0]], [[0, 5, 0], [1, 5, 0]]]
    >>> r = frame_change(two, a)  # the second line popped out
    >>> r.precision, r.recall, round(r.chamfer, 12), round(r.hausdorff, 12)
    (1.0, 0.5, 1.25, 5.0)
    """
    names = ("lines1", "lines0")
    if camera is not None:
        if not isinstance(camera, Camera):
            raise TypeError(f"camera: expected meshlines.camera.Camera or None, got {type(camera).__name__}")
        lines1 = project_lines(_as_3d(lines1, "lines1"), camera)
        lines0 = project_lines(_as_3d(lines0, "lines0"), camera)
        if isinstance(scale, Mesh):
            xy, depth = camera.project(scale.V[scale.is_referenced])
            xy = xy[depth > 0] if not camera.parallel else xy
            scale = float(np.linalg.norm(xy.max(axis=0) - xy.min(axis=0))) if xy.shape[0] else 1.0
            scale = scale or 1.0
    A, B, d = _pair(lines1, lines0, names)
    return _compare(
        A, B, d, tol=_relative(tol, name="tol"), scale=scale, spacing=_relative(spacing, name="spacing")
    )


def _as_3d(lines, name):
    S = _as_segments(lines, name=name)
    if S.shape[2] == 2:
        raise ValueError(f"{name}: expected 3-D segments (s, 2, 3) to project with camera, got {S.shape}")
    return S if S.shape[2] else np.zeros((0, 2, 3))


def frame_coherence(
    extract: Callable[[Mesh, Camera], LineSet | ArrayLike],
    mesh: Mesh,
    camera: Camera,
    *,
    angles: Sequence[float] = (1.0, 2.0, 5.0),
    axis: ArrayLike | None = None,
    space: str = "object",
    tol: float = 0.01,
    spacing: float = 1e-3,
) -> tuple[FrameCoherence, ...]:
    """Frame coherence of a line extractor: how much its lines change when the camera orbits a little.

    Parameters
    ----------
    extract : callable
        ``extract(mesh, camera) -> LineSet`` (or an ``(s, 2, 3)`` segment array): the lines for a camera, e.g.
        ``lambda m, c: contours(m, **c.lines_kwargs())``.
    mesh : Mesh
    camera : Camera
        The first frame.
    angles : sequence of float, optional
        Rotation angles in degrees (default 1°, 2°, 5°); each frame is ``camera.orbit(angle, axis)``.
    axis : (3,) array_like of float, optional
        Orbit axis through the focal point; default the camera's ``view_up``.
    space : {'object', 'image'}, optional
        Compare in object space (default) or in the image of the first camera (pixels), see
        :func:`frame_change`.
    tol : float, optional
        Matching tolerance relative to the mesh's bounding-box diagonal (object space) or to the diagonal of
        the bounding box of its projection in pixels (image space). Default 0.01.
    spacing : float, optional
        Quadrature step of the distances, relative as ``tol`` (default 1e-3).

    Returns
    -------
    tuple of FrameCoherence
        One record per angle, in the order given: the angle and :func:`frame_change` of the rotated camera's
        lines against the first camera's lines. Chamfer and Hausdorff distances are in scene units (object)
        or pixels (image).

    Raises
    ------
    TypeError
        ``extract`` not callable or returning something else than line segments, ``mesh`` not a Mesh,
        ``camera`` not a Camera.
    ValueError
        ``angles`` empty or not finite, an unknown ``space``, ``tol`` or ``spacing`` not positive.

    Notes
    -----
    Implements a measurement of ``docs/feature-lines.md`` §1.3 item 2 ("lines must not pop in or out between
    frames"). For view-dependent lines (contours, suggestive contours, apparent ridges, §1.2) the change
    should shrink with the angle; popping shows as an F1 well below 1 at small angles, or as a Hausdorff
    distance that does not shrink. View-independent lines give F1 = 1 and zero distances at every angle.
    ``extract`` is called ``len(angles) + 1`` times.

    Examples
    --------
    Lines that do not depend on the view (the zero set of z on a sphere) are perfectly coherent:

    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> from meshlines.lines import zero_crossings
    >>> s = dg.sphere(1.0, subdivisions=2)
    >>> m = Mesh(s.V, s.F)
    >>> cam = Camera.fit(m.V, direction=(0, 0, 1))
    >>> res = frame_coherence(lambda mesh, c: zero_crossings(mesh, mesh.V[:, 2]), m, cam, angles=(2,))
    >>> res[0].angle, res[0].f1, round(res[0].hausdorff, 12)
    (2.0, 1.0, 0.0)
    """
    if not callable(extract):
        raise TypeError(f"extract: expected a callable extract(mesh, camera), got {type(extract).__name__}")
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    if not isinstance(camera, Camera):
        raise TypeError(f"camera: expected meshlines.camera.Camera, got {type(camera).__name__}")
    check_choice(space, _SPACES, name="space")
    try:
        ang = np.asarray(angles, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as e:
        raise TypeError(f"angles: expected a sequence of numbers ({e})") from e
    if not ang.size or not np.all(np.isfinite(ang)):
        raise ValueError(f"angles: expected a non-empty sequence of finite angles in degrees, got {angles!r}")
    tol = _relative(tol, name="tol")
    spacing = _relative(spacing, name="spacing")
    cams = [camera.orbit(float(a), axis) for a in ang]

    def run(c):
        out = extract(mesh, c)
        try:
            return _as_3d(out, "extract")
        except (TypeError, ValueError) as e:
            raise TypeError(f"extract: must return a LineSet or an (s, 2, 3) segment array ({e})") from e

    base = run(camera)
    view = camera if space == "image" else None
    res = []
    for a, c in zip(ang, cams):
        r = frame_change(base, run(c), camera=view, tol=tol, scale=mesh, spacing=spacing)
        res.append(FrameCoherence(float(a), *r))
    return tuple(res)
