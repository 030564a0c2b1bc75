"""Hausdorff distance between two polylines in R³, exact up to a stated tolerance.

For compact sets A, B ⊂ R³ the directed Hausdorff distance is h(A, B) = sup_{a∈A} d(a, B) with
d(a, B) = min_{b∈B} ‖a − b‖, and the (symmetric) Hausdorff distance is H(A, B) = max(h(A, B), h(B, A)).
Here A and B are polylines taken as point sets, i.e. the union of their segments (``docs/method.md`` §3.1,
the metric d of Table 1).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._polyline import _as_polyline, _distance_to_polyline, _resolve_step, _sample_blocks

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from meshlines.surface_curve import SurfaceCurve

__all__ = ["hausdorff_distance", "directed_hausdorff_distance"]


def _directed(A, B, step):
    best = 0.0
    for X, _ in _sample_blocks(A, step, midpoints=False):
        best = max(best, float(_distance_to_polyline(X, B).max()))
    return best


def directed_hausdorff_distance(
    A: SurfaceCurve | ArrayLike,
    B: SurfaceCurve | ArrayLike,
    *,
    tol: float | None = None,
    h: float | None = None,
) -> float:
    """Directed Hausdorff distance sup_{a∈A} min_{b∈B} ‖a − b‖ from polyline A to polyline B.

    Parameters
    ----------
    A, B : SurfaceCurve or (k, 3) array_like of float
        Polylines as point sets (all their segments). A :class:`~meshlines.SurfaceCurve` that is closed
        includes its closing segment; a plain array of k points has k − 1 segments (repeat the first point to
        close it). A single point (k = 1) is allowed and stands for that point.
    tol : float, optional
        Sampling step on A, > 0. The result is within ``tol / 2`` of the exact value (see Notes). Default:
        1e-3 × the diagonal of the bounding box of A ∪ B.
    h : float, optional
        Grid spacing of the protocol in ``docs/method.md`` §3.1; sets ``tol = h / 20``. Pass at most one
        of ``tol`` and ``h``.

    Returns
    -------
    float
        A value ĥ with ĥ ≤ h(A, B) ≤ ĥ + tol / 2.

    Raises
    ------
    ValueError
        An empty polyline, a wrong shape, NaN/inf coordinates (naming ``A`` or ``B``), ``tol`` or ``h`` not
        positive, or both given.

    Notes
    -----
    The function a ↦ d(a, B) is 1-Lipschitz, and A is the union of its segments. Every segment of A of
    length ℓ is split into ⌈ℓ / tol⌉ equal pieces, so every point of A is within tol / 2 of a sample (the
    vertices of A are samples). At each sample, d(·, B) is computed *exactly* as the minimum of closed-form
    point-to-segment distances over the segments of B (a KD-tree on points along B discards segments that
    cannot be nearest, without changing the result). The maximum over the samples is therefore a lower bound
    of h(A, B) that is at most tol / 2 too small, and it is exact whenever the supremum is attained at a
    sample, e.g. at a vertex of A. The work grows like (length of A / tol) × log(size of B).

    Examples
    --------
    >>> A = [[0, 0, 0], [2, 0, 0]]
    >>> B = [[0, 1, 0], [1, 1, 0]]
    >>> round(directed_hausdorff_distance(A, B), 12)  # from (2, 0, 0) to (1, 1, 0)
    1.414213562373
    >>> directed_hausdorff_distance(B, A)
    1.0
    >>> directed_hausdorff_distance([[0.5, 0, 0]], A)  # a point on A
    0.0
    """
    A = _as_polyline(A, name="A")
    B = _as_polyline(B, name="B")
    step = _resolve_step(tol, h, A, B)
    return _directed(A, B, step)


def hausdorff_distance(
    A: SurfaceCurve | ArrayLike,
    B: SurfaceCurve | ArrayLike,
    *,
    tol: float | None = None,
    h: float | None = None,
) -> float:
    """Symmetric Hausdorff distance max(h(A, B), h(B, A)) between two polylines in R³.

    Parameters
    ----------
    A, B : SurfaceCurve or (k, 3) array_like of float
        Polylines as point sets, as in :func:`directed_hausdorff_distance` (closed
        :class:`~meshlines.SurfaceCurve` objects include their closing segment; single points allowed).
    tol : float, optional
        Sampling step on both polylines, > 0; the result is within ``tol / 2`` of the exact value. Default:
        1e-3 × the diagonal of the bounding box of A ∪ B.
    h : float, optional
        Grid spacing; sets ``tol = h / 20`` as in ``docs/method.md`` §3.1 (h = 0.05 there, so
        tol = 0.0025). Pass at most one of ``tol`` and ``h``.

    Returns
    -------
    float
        A value Ĥ with Ĥ ≤ H(A, B) ≤ Ĥ + tol / 2.

    Raises
    ------
    ValueError
        An empty polyline, a wrong shape, NaN/inf coordinates (naming ``A`` or ``B``), ``tol`` or ``h`` not
        positive, or both given.

    Notes
    -----
    Implements d of ``docs/method.md`` §3.1,

        H(A, B) = max( sup_{a∈A} min_{b∈B} ‖a − b‖, sup_{b∈B} min_{a∈A} ‖a − b‖ ),

    with each directed term computed as in :func:`directed_hausdorff_distance`: samples with step ≤ tol on the
    first polyline, exact point-to-segment distances to the second. Because d(·, B) is 1-Lipschitz the
    sampling error of each term, and so of the maximum, is at most tol / 2, and never makes the result too
    large. The spec's protocol samples with step ≤ h / 20; pass ``h=`` to follow it. The result is
    symmetric in A and B and invariant under rigid motions applied to both (up to rounding; the default
    ``tol`` depends on the axis-aligned bounding box, so pass ``tol`` explicitly for exact invariance).

    References
    ----------
    F. Hausdorff, *Grundzüge der Mengenlehre*, Veit, Leipzig, 1914.

    Examples
    --------
    A shifted copy is at distance ‖shift‖:

    >>> import numpy as np
    >>> A = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 1, 1]], dtype=float)
    >>> round(hausdorff_distance(A, A + [0.3, 0.4, 0.0]), 12)
    0.5

    Parallel segments of different lengths:

    >>> round(hausdorff_distance([[0, 0, 0], [2, 0, 0]], [[0, 1, 0], [1, 1, 0]]), 12)
    1.414213562373
    """
    A = _as_polyline(A, name="A")
    B = _as_polyline(B, name="B")
    step = _resolve_step(tol, h, A, B)
    return max(_directed(A, B, step), _directed(B, A, step))
