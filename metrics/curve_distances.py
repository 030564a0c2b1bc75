"""Mean and root-mean-square distance between two polylines, averaged over arc length.

For a polyline A of length L_A and a polyline B, the directed mean distance is
m(A, B) = (1 / L_A) ∫_A d(a, B) ds(a) and the directed mean square is q(A, B) = (1 / L_A) ∫_A d(a, B)² ds(a),
with d(a, B) the Euclidean distance from a to the point set B. Both metrics are **symmetrised by giving each
curve half the weight**:

* ``mean_distance(A, B) = (m(A, B) + m(B, A)) / 2``;
* ``rms_distance(A, B) = sqrt((q(A, B) + q(B, A)) / 2)``.

They are the mean and the RMS of the same distance field under the same measure (half the normalised arc
length of each curve), so mean ≤ RMS ≤ Hausdorff distance always holds. They complement the Hausdorff
distance of ``docs/method.md`` §3.1, which sees only the worst point.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ._polyline import _as_polyline, _distance_to_polyline, _resolve_step, _sample_blocks

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from meshlines.surface_curve import SurfaceCurve

__all__ = ["mean_distance", "rms_distance"]


def _directed_moments(A, B, step):
    """Midpoint-rule estimates of (1/L_A)∫d ds and (1/L_A)∫d² ds; a zero-length A is its first point."""
    s1 = s2 = total = 0.0
    for X, w in _sample_blocks(A, step, midpoints=True):
        d = _distance_to_polyline(X, B)
        s1 += float(w @ d)
        s2 += float(w @ (d * d))
        total += float(w.sum())
    if total == 0.0:  # all points of A coincide: A is a point
        d0 = float(_distance_to_polyline(A[:1], B)[0])
        return d0, d0 * d0
    return s1 / total, s2 / total


def _both(A, B, tol):
    A = _as_polyline(A, name="A")
    B = _as_polyline(B, name="B")
    step = _resolve_step(tol, None, A, B)
    return _directed_moments(A, B, step), _directed_moments(B, A, step)


def mean_distance(
    A: SurfaceCurve | ArrayLike, B: SurfaceCurve | ArrayLike, *, tol: float | None = None
) -> float:
    """Symmetrised arc-length mean of the distance between two polylines.

    Parameters
    ----------
    A, B : SurfaceCurve or (k, 3) array_like of float
        Polylines as point sets. A closed :class:`~meshlines.SurfaceCurve` includes its closing segment; a
        plain array of k points has k − 1 segments. A polyline of zero length (a single point) stands for
        that point.
    tol : float, optional
        Quadrature step, > 0; the result is within ``tol / 2`` of the exact value. Default: 1e-3 × the
        diagonal of the bounding box of A ∪ B.

    Returns
    -------
    float
        (m(A, B) + m(B, A)) / 2 with m(A, B) = (1 / L_A) ∫_A d(a, B) ds(a).

    Raises
    ------
    ValueError
        An empty polyline, a wrong shape, NaN/inf coordinates (naming ``A`` or ``B``) or ``tol`` not positive.

    Notes
    -----
    Each segment of A is split into ⌈ℓ / tol⌉ equal pieces and ∫_A d(a, B) ds is evaluated with the composite
    midpoint rule, with d(a, B) computed exactly from closed-form point-to-segment distances. The rule is the
    exact integral of a step function g that equals d(·, B) at each piece's midpoint; since d(·, B) is
    1-Lipschitz, |d − g| ≤ tol / 2 everywhere, so the mean is within tol / 2 (in fact tol / 4) of the exact
    value. A polyline of length 0 has no arc-length measure and is replaced by its point (a Dirac measure).
    This is a supplementary metric next to the Hausdorff distance of ``docs/method.md`` §3.1.

    Examples
    --------
    Two parallel lines 0.3 apart:

    >>> A = [[0, 0, 0], [1, 0, 0]]
    >>> B = [[0, 0.3, 0], [0.5, 0.3, 0], [1, 0.3, 0]]
    >>> round(mean_distance(A, B), 12)
    0.3

    A unit segment and one of its end points: m(A, B) = 1/2 and m(B, A) = 0.

    >>> round(mean_distance(A, [[0, 0, 0]]), 12)
    0.25
    """
    (mA, _), (mB, _) = _both(A, B, tol)
    return 0.5 * (mA + mB)


def rms_distance(
    A: SurfaceCurve | ArrayLike, B: SurfaceCurve | ArrayLike, *, tol: float | None = None
) -> float:
    """Symmetrised arc-length root-mean-square distance between two polylines.

    Parameters
    ----------
    A, B : SurfaceCurve or (k, 3) array_like of float
        Polylines as point sets, as in :func:`mean_distance`.
    tol : float, optional
        Quadrature step, > 0; the result is within ``tol / 2`` of the exact value. Default: 1e-3 × the
        diagonal of the bounding box of A ∪ B.

    Returns
    -------
    float
        sqrt((q(A, B) + q(B, A)) / 2) with q(A, B) = (1 / L_A) ∫_A d(a, B)² ds(a).

    Raises
    ------
    ValueError
        An empty polyline, a wrong shape, NaN/inf coordinates (naming ``A`` or ``B``) or ``tol`` not positive.

    Notes
    -----
    The quadrature is the composite midpoint rule of :func:`mean_distance`: the exact L² norm of a step
    function g with |d − g| ≤ tol / 2 pointwise, so by the triangle (Minkowski) inequality of the L² norm the
    RMS is within tol / 2 of the exact value. Averaging the squares (rather than the two directed RMS values)
    makes this the RMS of the same distance field whose mean is :func:`mean_distance`, so
    ``mean_distance ≤ rms_distance ≤ hausdorff_distance`` (Jensen). Supplementary to
    ``docs/method.md`` §3.1.

    Examples
    --------
    >>> A = [[0, 0, 0], [1, 0, 0]]
    >>> round(rms_distance(A, [[0, 0, 0.3], [1, 0, 0.3]]), 12)
    0.3

    A unit segment and one of its end points: q(A, B) = 1/3 and q(B, A) = 0, so the RMS is sqrt(1/6).

    >>> bool(abs(rms_distance(A, [[0, 0, 0]]) - (1 / 6) ** 0.5) < 1e-6)
    True
    """
    (_, qA), (_, qB) = _both(A, B, tol)
    return math.sqrt(0.5 * (qA + qB))
