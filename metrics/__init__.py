"""meshlines.metrics: numbers that describe curves on surfaces and compare them.

Every metric takes plain data (``(k, 3)`` polylines, arrays, floats) or a :class:`~meshlines.SurfaceCurve` and
returns Python floats (or small arrays / named tuples where documented). The definitions follow
``docs/method.md`` §3.1 (κ_g, κ_g'/κ_g, d, d %), with supplementary metrics for robustness studies.

=====================================  =======================================================================
:func:`total_curvature`                K = Σ|κ_i|, total discrete geodesic curvature (§2.3(d))
:func:`curvature_ratio`                K'/K0 (§3.1)
:func:`hausdorff_distance`             symmetric Hausdorff distance d of two polylines, exact up to tol / 2
:func:`directed_hausdorff_distance`    sup_{a∈A} d(a, B)
:func:`distance_percent`               d % = 100 · d(t) / d(t = 0) (§3.1)
:func:`distance_percent_by_group`      d % over a results table, one reference row per group
:func:`mean_distance`                  symmetrised arc-length mean distance of two polylines
:func:`rms_distance`                   symmetrised arc-length RMS distance of two polylines
:func:`length_ratio`                   L'/L0
:func:`max_relative_displacement`      max_i ‖x_i − o_i‖ / T_i for the allowable region (§2.6)
:func:`count_self_intersections`       number of touching or crossing pairs of non-adjacent segments
:func:`geodesic_gap`                   local-optimality certificate as a geodesic (0 = locally shortest)
:func:`curvature_error`                max / mean / RMS / relative RMS error of a per-vertex field
:func:`line_precision_recall`          length-weighted precision / recall / F1 of a line set at a tolerance
:func:`line_chamfer_distance`          mean of the two directed mean distances between line sets
:func:`line_hausdorff_distance`        symmetric Hausdorff distance between line sets (point-to-segment)
:func:`fragment_statistics`            total length, fragment count, mean fragment length
:func:`line_robustness`                lines on a noisy mesh against those on the clean mesh
:func:`project_lines`                  line segments in a camera's pixel coordinates
:func:`frame_change`                   how much two line sets (two nearby views) differ
:func:`frame_coherence`                frame change of an extractor under small camera rotations
=====================================  =======================================================================
"""

from .curvature import curvature_ratio, total_curvature
from .curvature_error import CurvatureErrorStats, curvature_error
from .curve_distances import mean_distance, rms_distance
from .displacement import max_relative_displacement
from .distance_percent import distance_percent, distance_percent_by_group
from .geodesic_gap import GeodesicGap, geodesic_gap
from .hausdorff import directed_hausdorff_distance, hausdorff_distance
from .length_ratio import length_ratio
from .line_sets import (
    FragmentStats,
    FrameCoherence,
    LineComparison,
    LineMatch,
    fragment_statistics,
    frame_change,
    frame_coherence,
    line_chamfer_distance,
    line_hausdorff_distance,
    line_precision_recall,
    line_robustness,
    project_lines,
)
from .self_intersections import count_self_intersections

__all__ = [
    "total_curvature",
    "curvature_ratio",
    "hausdorff_distance",
    "directed_hausdorff_distance",
    "distance_percent",
    "distance_percent_by_group",
    "mean_distance",
    "rms_distance",
    "length_ratio",
    "max_relative_displacement",
    "count_self_intersections",
    "geodesic_gap",
    "GeodesicGap",
    "curvature_error",
    "CurvatureErrorStats",
    "line_precision_recall",
    "line_chamfer_distance",
    "line_hausdorff_distance",
    "fragment_statistics",
    "line_robustness",
    "project_lines",
    "frame_change",
    "frame_coherence",
    "LineMatch",
    "FragmentStats",
    "LineComparison",
    "FrameCoherence",
]
