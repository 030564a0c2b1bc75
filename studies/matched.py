"""The matched-distance B-spline of the spline comparison (Fig. 23) as a registry entry: ``bspline_matched``.

The source compares the smoothing method with a B-spline fit and notes that "the spline curve is slightly
closer to the initial curve"; a fair comparison therefore fixes the distance and compares the smoothness
(``docs/method.md`` §5.2, step 8). :class:`BSplineMatched` does this inside one trial:

1. run ``lawonn2014`` on the trial's mesh and curve with the entry's ``t``, ``tau``, ``iterations`` and
   ``rings`` (every other smoothing parameter at the registry default), exactly the configuration the study
   runs as ``lawonn2014[t=...,iterations=...]`` on the same dataset draw;
2. measure its Hausdorff distance d* to the initial curve (sampling step mean edge length / 50);
3. fit ``bspline_lscm`` in matched mode with ``match_distance = d*``.

Running the reference inside the trial keeps trials independent (any order, any executor, resumable) at the
price of one extra smoothing run per trial, which is cheap next to the matched fit. The result is the
B-spline's :class:`~meshlines.baselines.BaselineResult`; its ``info`` also holds ``reference`` (the
reference's configuration id), ``reference_distance``, ``reference_K``, ``reference_ratio`` and
``reference_seconds``, which the ``reference_hausdorff`` / ``reference_ratio`` metrics store.

``bspline_matched_mean`` does the same at the reference's *mean* distance (:func:`meshlines.metrics.mean_distance`,
sampling step mean edge length / 50): the Hausdorff distance of a Dijkstra curve is often set by one
excursion, so matching it can leave the spline several times further away on average.

Studies use it with ``imports = ["meshlines.studies.matched"]`` (so every worker registers it and the
``mean_distance`` and ``reference_mean_distance`` metrics) and methods such as
``"bspline_matched[t=0.5|0.1|0.0]"``.
"""

from __future__ import annotations

import time

from meshlines.baselines.bspline_lscm import BSplineLSCM
from meshlines.methods.lawonn2014 import Lawonn2014
from meshlines.registry import Entry, config_id, get, register

from .datasets import SkipTrial

__all__ = ["BSplineMatched", "BSplineMatchedMean"]


class BSplineMatched(Entry):
    """Registry entry ``bspline_matched``: ``bspline_lscm`` matched to the distance of a ``lawonn2014`` run.

    Parameters (of the configuration)
    ---------------------------------
    t, tau, iterations, rings
        The reference ``lawonn2014`` run.
    a, b, n_control, match_knob, match_rtol, match_maxeval
        Passed to ``bspline_lscm`` (its defaults).
    """

    name = "bspline_matched"
    role = "smoother"
    description = "bspline_lscm in matched mode at the Hausdorff distance of lawonn2014 on the same problem"
    parameters = {"t": [0.5, 0.1, 0.0]}
    _REFERENCE_KEYS = ("t", "tau", "iterations", "rings")
    _SPLINE_KEYS = ("a", "b", "n_control", "match_knob", "match_rtol", "match_maxeval")
    measure = "hausdorff"
    # the defaults are those of the two entries it combines, so they cannot drift apart
    defaults = {
        **{k: Lawonn2014.defaults[k] for k in _REFERENCE_KEYS},
        **{k: BSplineLSCM.defaults[k] for k in _SPLINE_KEYS},
    }
    requirements = ("igl", "CGAL", "nlopt")

    def __init__(self):
        self._smoother = get("lawonn2014")
        self._spline = get("bspline_lscm")

    def skip(self, **problem):
        for entry in (self._smoother, self._spline):
            skip, reason = entry.skip(**problem)
            if skip:
                return skip, reason
        return False, ""

    def run(self, mesh, curve, **params):
        from meshlines import SurfaceCurve
        from meshlines.initial_curves import dijkstra_curve
        from meshlines.metrics import hausdorff_distance, mean_distance

        p = self.check_params(params)
        if not isinstance(curve, SurfaceCurve):  # control vertices, like the other entries accept
            curve = dijkstra_curve(mesh, curve)
        ref_params = {k: p[k] for k in self._REFERENCE_KEYS}
        # the reference's id lists only what differs from the lawonn2014 defaults, like the study's ids
        shown = {k: v for k, v in ref_params.items() if self._smoother.defaults.get(k) != v or k == "t"}
        ref_id = config_id("lawonn2014", shown)
        tic = time.perf_counter()
        ref = self._smoother.run(mesh, curve, **ref_params)
        ref_seconds = time.perf_counter() - tic
        tol = mesh.mean_edge_length / 50.0
        d_h = float(hausdorff_distance(curve, ref.curve, tol=tol))
        d_m = float(mean_distance(curve, ref.curve, tol=tol))
        d = d_h if self.measure == "hausdorff" else d_m
        if not d > 0:
            raise SkipTrial(f"{ref_id} left the curve where it was (distance 0): nothing to match")
        spline_params = {k: p[k] for k in self._SPLINE_KEYS}
        res = self._spline.run(mesh, curve, match_distance=d, match_measure=self.measure, **spline_params)
        res.info.update(
            reference=ref_id,
            reference_distance=d_h,
            reference_mean_distance=d_m,
            reference_reason=str(getattr(ref, "reason", "")),
            reference_iterations=int(getattr(ref, "iterations", 0) or 0),
            reference_K=float(ref.K),
            reference_ratio=float(ref.ratio),
            reference_seconds=ref_seconds,
        )
        res.params = dict(res.params, reference=ref_id)
        return res


class BSplineMatchedMean(BSplineMatched):
    """Registry entry ``bspline_matched_mean``: ``bspline_lscm`` matched to the mean distance of a
    ``lawonn2014`` run (see the module notes)."""

    name = "bspline_matched_mean"
    description = "bspline_lscm in matched mode at the mean distance of lawonn2014 on the same problem"
    measure = "mean"


register(BSplineMatched)
register(BSplineMatchedMean)


def _mean_distance_metric(problem, result):
    """Symmetrised mean distance between the initial and the result curve, step mean edge length / 50."""
    from meshlines.metrics import mean_distance

    return float(mean_distance(problem.curve, result.curve, tol=problem.mesh.mean_edge_length / 50.0))


def _register_metrics():
    from .metrics_map import METRICS, _info, register_metric

    if "mean_distance" not in METRICS:
        register_metric("mean_distance", _mean_distance_metric)
    if "reference_mean_distance" not in METRICS:
        register_metric("reference_mean_distance", _info("reference_mean_distance"))
    if "reference_iterations" not in METRICS:
        register_metric("reference_iterations", _info("reference_iterations", int))
    if "match_matched" not in METRICS:
        register_metric("match_matched", _info("matched", lambda v: int(bool(v))))
    if "result_status" not in METRICS:  # "status" is the trial's own column
        register_metric("result_status", _info("status", str))


_register_metrics()
