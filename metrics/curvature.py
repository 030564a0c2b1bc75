"""Total discrete geodesic curvature of a surface curve, and its ratio before and after smoothing.

K(curve) = Σ_i |κ_i|, the sum of the absolute discrete geodesic curvatures (Polthier & Schmies) over the
interior points of an open curve and over all points of a closed one (``docs/method.md`` §2.3(d)). The
metrics κ_g = K0 (initial curve), κ_g' = K' (smoothed curve) and the ratio K'/K0 are those of §3.1.
"""

from __future__ import annotations

import numbers

from meshlines.geometry import total_geodesic_curvature
from meshlines.surface_curve import SurfaceCurve

__all__ = ["total_curvature", "curvature_ratio"]


def total_curvature(curve: SurfaceCurve) -> float:
    """Total absolute discrete geodesic curvature K = Σ|κ_i| of a curve on a mesh, in radians.

    Parameters
    ----------
    curve : SurfaceCurve
        The curve. Geodesic curvature is measured *on the surface* (angles in the one-ring of vertex points,
        unfolded turning angles at edge points), so the mesh is needed and a plain polyline is refused.

    Returns
    -------
    float
        K ≥ 0 in radians.

    Raises
    ------
    TypeError
        ``curve`` is not a :class:`~meshlines.SurfaceCurve`.

    Notes
    -----
    Delegates to :func:`meshlines.geometry.total_geodesic_curvature`, which implements
    ``docs/method.md`` §2.3(b)–(d): κ_i = ζ_i (unfolded turning angle) at an edge point and
    κ_i = (2π/θ)(θ/2 − θ_l) at a vertex point with angle sum θ and left side angle θ_l. The end points of an
    open curve carry no curvature. The sum is of absolute values, so K is the κ_g metric of §3.1.

    References
    ----------
    K. Polthier and M. Schmies, "Straightest geodesics on polyhedral surfaces", in *Mathematical
    Visualization*, H.-C. Hege and K. Polthier (eds.), Springer, 1998; reprinted in *Discrete Differential
    Geometry: An Applied Introduction*, SIGGRAPH 2006 course notes.

    Examples
    --------
    A vertex path on a flat 3 × 3 grid of unit squares that turns by 90° at the centre vertex:

    >>> import numpy as np
    >>> from meshlines import Mesh, SurfaceCurve, SurfacePoint
    >>> V = [[i, j, 0.0] for j in range(3) for i in range(3)]
    >>> F = [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [3, 4, 7], [3, 7, 6], [4, 5, 8], [4, 8, 7]]
    >>> m = Mesh(V, F)
    >>> c = SurfaceCurve(m, [SurfacePoint.vertex(v) for v in (3, 4, 7)])
    >>> bool(np.isclose(total_curvature(c), np.pi / 2))
    True
    """
    if not isinstance(curve, SurfaceCurve):
        raise TypeError(
            f"curve: total geodesic curvature is measured on the mesh and needs a SurfaceCurve, "
            f"got {type(curve).__name__}"
        )
    return float(total_geodesic_curvature(curve))


def _curvature_value(x, name):
    if isinstance(x, SurfaceCurve):
        return float(total_geodesic_curvature(x))
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(
            f"{name}: expected a SurfaceCurve or a total curvature (a real number), got {type(x).__name__}"
        )
    v = float(x)
    if not v >= 0.0 or v == float("inf"):
        raise ValueError(f"{name}: a total curvature must be finite and >= 0, got {x!r}")
    return v


def curvature_ratio(curve: SurfaceCurve | float, initial: SurfaceCurve | float) -> float:
    """Ratio K'/K0 of the total geodesic curvature of a curve to that of the initial curve.

    Parameters
    ----------
    curve : SurfaceCurve or float
        The smoothed curve, or its total curvature K' (e.g. a mean over surfaces).
    initial : SurfaceCurve or float
        The initial curve, or its total curvature K0.

    Returns
    -------
    float
        K'/K0. Smoothing towards a fraction t of the initial curvature should give a ratio near t.

    Raises
    ------
    ValueError
        K0 == 0 (an initial curve without curvature: the ratio is undefined), or a number that is negative,
        NaN or infinite (naming the argument).
    TypeError
        An argument that is neither a :class:`~meshlines.SurfaceCurve` nor a real number.

    Notes
    -----
    The ratio column κ_g'/κ_g of ``docs/method.md`` §3.1, with K = Σ_i |κ_i| as in
    :func:`total_curvature` (§2.3(d)). Table 1 divides the means over 50 surfaces, mean(K')/mean(K0), which is
    what passing two means gives; a mean of per-surface ratios is a different statistic.

    Examples
    --------
    >>> curvature_ratio(6.7, 13.4)
    0.5
    >>> curvature_ratio(1.0, 0.0)
    Traceback (most recent call last):
        ...
    ValueError: initial: total curvature K0 is 0, so the ratio K'/K0 is undefined
    """
    k1 = _curvature_value(curve, "curve")
    k0 = _curvature_value(initial, "initial")
    if k0 == 0.0:
        raise ValueError("initial: total curvature K0 is 0, so the ratio K'/K0 is undefined")
    return k1 / k0
