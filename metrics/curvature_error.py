"""Error statistics of an estimated per-vertex field against analytic values.

Meant for comparing estimated principal curvatures (or mean/Gaussian curvature, or any per-vertex scalar or
small vector field) with the analytic values of a synthetic surface, e.g. the polynomial height fields of
``docs/method.md`` §3.2 or a sphere with κ = 1/R.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["curvature_error", "CurvatureErrorStats"]


class CurvatureErrorStats(NamedTuple):
    """Error statistics returned by :func:`curvature_error` (all Python floats)."""

    max_abs: float
    """Largest absolute error over the used entries."""
    mean_abs: float
    """Weighted mean absolute error."""
    rms: float
    """Weighted root-mean-square error."""
    relative_rms: float
    """``rms`` divided by the weighted RMS of ``exact`` (NaN when ``exact`` is zero on every used entry)."""


def _as_float(x, name):
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot convert to a float array ({e})") from e


def curvature_error(
    estimated: ArrayLike, exact: ArrayLike, *, weights: ArrayLike | None = None, ignore_nan: bool = False
) -> CurvatureErrorStats:
    """Maximum, mean, RMS and relative RMS error of an estimated per-vertex field.

    Parameters
    ----------
    estimated : (n,) or (n, c) array_like of float
        Estimated values per vertex, e.g. the two principal curvatures as c = 2 columns.
    exact : (n,) or (n, c) array_like of float
        Analytic values, same shape as ``estimated``, finite.
    weights : (n,) array_like of float, optional
        Non-negative weight per vertex (row), e.g. vertex areas, applied to every column. Rows with weight 0
        are left out of every statistic, including ``max_abs``. Default: equal weights.
    ignore_nan : bool, optional
        If True, entries where ``estimated`` is NaN (e.g. an estimator that fails at boundary vertices) are
        left out. If False (default) any NaN in ``estimated`` raises.

    Returns
    -------
    CurvatureErrorStats
        Named tuple ``(max_abs, mean_abs, rms, relative_rms)`` of floats.

    Raises
    ------
    ValueError
        Shapes that differ or are not 1-D/2-D; NaN in ``estimated`` (unless ``ignore_nan``); ±inf in
        ``estimated``; NaN/inf in ``exact``; weights of the wrong shape, negative or not finite; no entry left
        with positive weight. Each message names the argument.
    TypeError
        An argument that cannot be converted to floats.

    Notes
    -----
    With errors e_ij = estimated_ij − exact_ij, weights w_i and the used set U (w_i > 0 and, with
    ``ignore_nan``, estimated_ij not NaN):

    * max_abs = max_U |e_ij|;
    * mean_abs = Σ_U w_i |e_ij| / Σ_U w_i;
    * rms = sqrt(Σ_U w_i e_ij² / Σ_U w_i);
    * relative_rms = rms / sqrt(Σ_U w_i exact_ij² / Σ_U w_i).

    relative_rms is NaN when ``exact`` vanishes on U (a planar surface has zero curvature); use ``rms``
    there. A supporting metric for the curvature estimates that drive feature lines and the synthetic
    surfaces of ``docs/method.md`` §3.2; it is not one of the §3.1 table metrics.

    Examples
    --------
    >>> err = curvature_error([1.0, 2.0, 3.0, 4.0], [1.0, 1.0, 1.0, 1.0])
    >>> err.max_abs, err.mean_abs, round(err.rms, 6), round(err.relative_rms, 6)
    (3.0, 1.5, 1.870829, 1.870829)
    >>> curvature_error([1.0, float("nan")], [1.0, 2.0], ignore_nan=True).max_abs
    0.0
    """
    est = _as_float(estimated, "estimated")
    ex = _as_float(exact, "exact")
    if est.ndim not in (1, 2) or est.size == 0:
        raise ValueError(f"estimated: expected a non-empty (n,) or (n, c) array, got shape {est.shape}")
    if ex.shape != est.shape:
        raise ValueError(f"exact: expected the shape of estimated {est.shape}, got {ex.shape}")
    if not isinstance(ignore_nan, (bool, np.bool_)):
        raise TypeError(f"ignore_nan: expected a bool, got {type(ignore_nan).__name__}")
    n = est.shape[0]
    bad = ~np.isfinite(ex)
    if bad.any():
        rows = np.argwhere(bad)[:5, 0].tolist()
        raise ValueError(f"exact: {int(bad.sum())} NaN/inf value(s), first rows {rows}")
    if np.isinf(est).any():
        rows = np.argwhere(np.isinf(est))[:5, 0].tolist()
        raise ValueError(f"estimated: values are infinite at rows {rows}")
    nan = np.isnan(est)
    if nan.any() and not ignore_nan:
        rows = np.argwhere(nan)[:5, 0].tolist()
        raise ValueError(
            f"estimated: {int(nan.sum())} NaN value(s), first rows {rows}; pass ignore_nan=True to skip them"
        )
    if weights is None:
        w = np.ones(n)
    else:
        w = _as_float(weights, "weights")
        if w.shape != (n,):
            raise ValueError(f"weights: expected shape ({n},), one weight per row, got {w.shape}")
        bad = np.flatnonzero(~(np.isfinite(w) & (w >= 0)))
        if bad.size:
            raise ValueError(
                f"weights: must be finite and >= 0, got {float(w[bad[0]])!r} at row {int(bad[0])}"
            )
    W = np.broadcast_to(w.reshape((n,) + (1,) * (est.ndim - 1)), est.shape).copy()
    W[nan] = 0.0
    used = W > 0
    if not used.any():
        raise ValueError("weights: no entry has a positive weight (after leaving out NaN estimates)")
    e = np.where(used, np.where(nan, 0.0, est) - ex, 0.0)
    total = float(W.sum())
    abs_e = np.abs(e)
    rms = math.sqrt(float((W * e * e).sum()) / total)
    ref = math.sqrt(float((W * ex * ex).sum()) / total)
    return CurvatureErrorStats(
        max_abs=float(abs_e[used].max()),
        mean_abs=float((W * abs_e).sum()) / total,
        rms=rms,
        relative_rms=rms / ref if ref > 0 else math.nan,
    )
