"""Length ratio L'/L0 of a curve to its initial curve.

L(curve) is the Euclidean length of the polyline, Σ_i ‖x_{i+1} − x_i‖, including the closing segment of a
closed curve. Smoothing a curve on a surface shortens it, so the ratio is a cheap companion to the curvature
ratio of ``docs/method.md`` §3.1.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._polyline import _as_polyline

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from meshlines.surface_curve import SurfaceCurve

__all__ = ["length_ratio"]


def _length(P):
    return float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())


def length_ratio(curve: SurfaceCurve | ArrayLike, initial: SurfaceCurve | ArrayLike) -> float:
    """Ratio L'/L0 of the length of ``curve`` to that of ``initial``.

    Parameters
    ----------
    curve : SurfaceCurve or (k, 3) array_like of float
        The (smoothed) curve. A closed :class:`~meshlines.SurfaceCurve` includes its closing segment; a plain
        array of k points has k − 1 segments (repeat the first point to close it).
    initial : SurfaceCurve or (k0, 3) array_like of float
        The initial curve, in the same form.

    Returns
    -------
    float
        L'/L0 ≥ 0.

    Raises
    ------
    ValueError
        ``initial`` has length 0 (a single point, or all points equal), or either argument is empty, has a
        wrong shape or NaN/inf coordinates (naming the argument).

    Notes
    -----
    L = Σ_{i=0}^{k−2} ‖x_{i+1} − x_i‖ over the polyline x_0 … x_{k−1} (closing point repeated for closed
    curves). The ratio is invariant under rigid motions and scales by s under a scaling of ``curve`` by s.
    Supplementary to the metrics of ``docs/method.md`` §3.1.

    Examples
    --------
    >>> import numpy as np
    >>> P = np.array([[0, 0, 0], [1, 0, 0], [1, 2, 0]], dtype=float)
    >>> length_ratio(2.5 * P, P)
    2.5
    >>> length_ratio(P[:2], P)
    0.3333333333333333
    """
    P1 = _as_polyline(curve, name="curve")
    P0 = _as_polyline(initial, name="initial")
    L0 = _length(P0)
    if L0 == 0.0:
        raise ValueError("initial: the initial curve has length 0, so the ratio L'/L0 is undefined")
    return _length(P1) / L0
