"""Largest displacement of the curve points relative to their allowable radius.

Each point i of a smoothed curve carries an origin o_i (the position of its initial vertex) and a radius T_i,
the maximum k-neighbourhood distance of ``docs/method.md`` §2.6. The per-point allowable-region test is
‖x_i − o_i‖ ≤ T_i; this metric reports max_i ‖x_i − o_i‖ / T_i, which is ≤ 1 exactly when every point respects
its region.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_vertices
from meshlines.surface_curve import SurfaceCurve

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["max_relative_displacement"]


def _points(X, name):
    if isinstance(X, SurfaceCurve):
        X = X.positions
    try:
        arr = np.asarray(X, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot convert to a float array ({e})") from e
    if arr.ndim == 2 and arr.shape[0] == 0:
        raise ValueError(f"{name}: no points; at least one is needed")
    return check_vertices(arr, name=name)


def max_relative_displacement(
    positions: SurfaceCurve | ArrayLike, origins: ArrayLike, radii: ArrayLike
) -> float:
    """Largest ratio ‖x_i − o_i‖ / T_i of point displacement to allowable radius.

    Parameters
    ----------
    positions : (n, 3) array_like of float or SurfaceCurve
        Current point positions x_i (for a :class:`~meshlines.SurfaceCurve`, its ``positions``, without the
        repeated closing point).
    origins : (n, 3) array_like of float
        Origins o_i of the allowable regions, one per point.
    radii : (n,) array_like of float or float
        Allowable radii T_i > 0, one per point, or one radius for all points.

    Returns
    -------
    float
        max_i ‖x_i − o_i‖ / T_i ≥ 0. A value ≤ 1 means every point lies in its allowable ball.

    Raises
    ------
    ValueError
        ``positions`` or ``origins`` empty, not of shape (n, 3), with NaN/inf, or of different lengths;
        ``radii`` of the wrong length, not finite, or with a radius ≤ 0 (each message names the argument).
    TypeError
        An argument that cannot be converted to a float array.

    Notes
    -----
    ``docs/method.md`` §2.6 stores for every point its origin o_i = x_{v_i} and radius
    T_i = max_{u ∈ N_k(v_i)} ‖x_u − x_{v_i}‖ and tests ‖x(p_i) − o_i‖ ≤ T_i per point (split points copy both,
    merged points take the largest T). The metric is the largest of the normalised displacements, so it
    measures how close the smoothed curve comes to violating the abort criterion of §2.11.

    Examples
    --------
    >>> X = [[0.1, 0, 0], [1, 0.5, 0], [2, 0, 0]]
    >>> O = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    >>> max_relative_displacement(X, O, [0.2, 1.0, 0.3])
    0.5
    >>> max_relative_displacement(X, O, 0.25)
    2.0
    """
    X = _points(positions, "positions")
    O = _points(origins, "origins")
    if O.shape[0] != X.shape[0]:
        raise ValueError(
            f"origins: expected one origin per point ({X.shape[0]} points in positions), got {O.shape[0]}"
        )
    try:
        T = np.array(radii, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"radii: cannot convert to a float array ({e})") from e
    if T.ndim == 0:
        T = np.full(X.shape[0], float(T))
    if T.shape != (X.shape[0],):
        raise ValueError(f"radii: expected shape ({X.shape[0]},) or a scalar, got {T.shape}")
    bad = np.flatnonzero(~np.isfinite(T))
    if bad.size:
        raise ValueError(f"radii: {bad.size} radii are NaN/inf, first ids {bad[:10].tolist()}")
    bad = np.flatnonzero(T <= 0)
    if bad.size:
        raise ValueError(
            f"radii: allowable radii must be > 0, got {float(T[bad[0]])!r} at ids {bad[:10].tolist()}"
        )
    return float((np.linalg.norm(X - O, axis=1) / T).max())
