"""Hausdorff distance relative to the straightest-geodesic result, in percent.

``docs/method.md`` §3.1 reports d % = 100 · d(t) / d(t = 0): the Hausdorff distance between initial and
smoothed curve at target ratio t, relative to the distance reached with t = 0 (the straightest geodesic),
within the same (#iteration, δ, noise) group. The t = 0 row is therefore 100 by definition.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["distance_percent", "distance_percent_by_group"]


def _float_array(x, name):
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot convert to a float array ({e})") from e


def distance_percent(d: ArrayLike, d_geodesic: ArrayLike) -> float | NDArray[np.float64]:
    """Distance as a percentage of the straightest-geodesic distance, 100 · d / d(t = 0).

    Parameters
    ----------
    d : float or array_like of float
        Hausdorff distance(s) d(t) ≥ 0.
    d_geodesic : float or array_like of float
        The distance d(t = 0) > 0 of the straightest-geodesic result; broadcast against ``d``.

    Returns
    -------
    float or ndarray of float
        100 · d / d_geodesic; a Python float when both inputs are scalars, else an array of the broadcast
        shape.

    Raises
    ------
    ValueError
        ``d`` negative, NaN or infinite; ``d_geodesic`` not finite and > 0; shapes that do not broadcast.
    TypeError
        An argument that cannot be converted to floats.

    Notes
    -----
    The d % column of ``docs/method.md`` §3.1. Table 1 computes it from the group means,
    100 · mean(d(t)) / mean(d(0)); pass means to reproduce it. For whole result tables use
    :func:`distance_percent_by_group`.

    Examples
    --------
    >>> round(distance_percent(0.82, 1.40), 2)
    58.57
    >>> distance_percent([0.5, 1.0], 2.0).tolist()
    [25.0, 50.0]
    >>> distance_percent(1.0, 0.0)
    Traceback (most recent call last):
        ...
    ValueError: d_geodesic: must be finite and > 0 (the distance of the t = 0 result), got 0.0
    """
    dd = _float_array(d, "d")
    d0 = _float_array(d_geodesic, "d_geodesic")
    if not np.all(np.isfinite(dd)) or np.any(dd < 0):
        bad = dd[~(np.isfinite(dd) & (dd >= 0))].ravel()[0]
        raise ValueError(f"d: distances must be finite and >= 0, got {float(bad)!r}")
    if not np.all(np.isfinite(d0)) or np.any(d0 <= 0):
        bad = d0[~(np.isfinite(d0) & (d0 > 0))].ravel()[0]
        raise ValueError(
            f"d_geodesic: must be finite and > 0 (the distance of the t = 0 result), got {float(bad)!r}"
        )
    try:
        out = 100.0 * dd / d0
    except ValueError as e:
        raise ValueError(f"d, d_geodesic: shapes {dd.shape} and {d0.shape} do not broadcast") from e
    return float(out) if out.ndim == 0 else out


def _group_ids(groups, n):
    g = np.asarray(groups)
    if g.ndim == 0 or g.shape[0] != n or g.ndim > 2:
        raise ValueError(f"groups: expected shape ({n},) or ({n}, k) of group labels, got {g.shape}")
    if g.ndim == 1:
        try:
            labels, inv = np.unique(g, return_inverse=True)
            return labels.tolist(), inv.reshape(-1)
        except TypeError:
            pass  # unorderable mixed labels: fall back to hashing
        rows = g.tolist()
    else:
        rows = [tuple(r) for r in g.tolist()]
    index = {}
    inv = np.fromiter((index.setdefault(r, len(index)) for r in rows), dtype=np.int64, count=n)
    labels = list(index)
    return labels, inv


def distance_percent_by_group(
    values: ArrayLike, groups: ArrayLike, is_reference: ArrayLike
) -> NDArray[np.float64]:
    """100 · d / d_ref within each group of a results table, with exactly one reference row per group.

    Parameters
    ----------
    values : (n,) array_like of float
        One distance per row, ≥ 0. NaN marks a missing result and gives NaN, except in a reference row.
    groups : (n,) or (n, k) array_like
        Group label per row (any comparable or hashable values), or k key columns whose combination is the
        group, e.g. (#iteration, δ, noise).
    is_reference : (n,) array_like of bool
        True for the one reference row of each group (the t = 0 run).

    Returns
    -------
    (n,) ndarray of float
        100 · values[i] / values[r(i)] with r(i) the reference row of row i's group; reference rows are 100.

    Raises
    ------
    ValueError
        Shapes that do not match, ``is_reference`` not boolean, a group with no reference row or with several
        (the message lists the groups), a reference value that is not finite and > 0, or a negative or
        infinite value (each message names the argument).

    Notes
    -----
    The d % column of ``docs/method.md`` §3.1 for a whole table. Groups are found with
    :func:`numpy.unique` (with a hashing fallback for unorderable labels), the reference count per group with
    :func:`numpy.bincount`, and the division is one vectorised operation.

    Examples
    --------
    >>> d = [1.40, 0.82, 3.86, 0.82]
    >>> g = ["a", "a", "b", "b"]
    >>> ref = [True, False, True, False]
    >>> distance_percent_by_group(d, g, ref).round(2).tolist()
    [100.0, 58.57, 100.0, 21.24]
    """
    v = _float_array(values, "values")
    if v.ndim != 1:
        raise ValueError(f"values: expected a 1-D array, got shape {v.shape}")
    n = v.shape[0]
    r = np.asarray(is_reference)
    if r.shape != (n,):
        raise ValueError(f"is_reference: expected shape ({n},), got {r.shape}")
    if r.dtype != np.bool_:
        raise ValueError(f"is_reference: expected booleans, got dtype {r.dtype}")
    labels, inv = _group_ids(groups, n)
    counts = np.bincount(inv[r], minlength=len(labels))
    missing = np.flatnonzero(counts == 0)
    if missing.size:
        names = [labels[i] for i in missing[:10]]
        raise ValueError(f"is_reference: no reference row in {missing.size} group(s), e.g. {names}")
    several = np.flatnonzero(counts > 1)
    if several.size:
        names = [labels[i] for i in several[:10]]
        raise ValueError(f"is_reference: several reference rows in {several.size} group(s), e.g. {names}")
    if np.any(np.isinf(v)) or np.any(v < 0):
        i = int(np.flatnonzero(np.isinf(v) | (v < 0))[0])
        raise ValueError(f"values: distances must be >= 0 and not infinite, got {float(v[i])!r} at row {i}")
    ref = np.empty(len(labels))
    ref[inv[r]] = v[r]
    bad = np.flatnonzero(~(np.isfinite(ref) & (ref > 0)))
    if bad.size:
        rows = np.flatnonzero(r)[np.isin(inv[r], bad)]
        raise ValueError(
            f"values: reference values must be finite and > 0, got {float(v[rows[0]])!r} at row {int(rows[0])}"
        )
    return 100.0 * v / ref[inv]
