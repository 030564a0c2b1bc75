"""The metrics a study can record, by name, mapped to :mod:`meshlines.metrics` and the method's result.

Each metric is a function ``fn(problem, result) -> float, int, str or None`` of the trial's
:class:`~meshlines.studies.Problem` and the method's result object (which has at least ``curve``; the
curve smoothers also have ``K0``, ``K``, ``iterations``, ``reason``, ``seconds`` ...). A value the result does
not provide is ``None``.

=========================  ===================================================================================
``K0``                     total absolute geodesic curvature of the initial curve (``result.K0`` when given)
``K``                      the same for the result curve
``ratio``                  K / K0 (:func:`~meshlines.metrics.curvature_ratio`)
``hausdorff``              Hausdorff distance initial ↔ result, sampling step h / 20 when the grid spacing h
                           is known (``docs/method.md`` §3.1)
``length_ratio``           L' / L0
``max_rel_displacement``   max_i ‖x_i − o_i‖ / T_i (needs ``result.origins`` and ``result.radii``)
``self_intersections``     number of touching or crossing pairs of non-adjacent segments of the result
``n_points``               number of points of the result curve
``iterations``             ``result.iterations``
``reason``                 ``result.reason`` (why the method stopped)
``seconds``                ``result.seconds`` (the method's own timing; a timing metric)
``ratio_history``          JSON list of K_i / K0 per completed iteration (from ``result.history``)
``distance_history``       JSON list of the Hausdorff distance to the initial curve per iteration (re-runs the
                           smoother with a callback: about twice the cost of the trial)
``hausdorff_edges``        ``hausdorff`` divided by the mesh's mean edge length
``problem_info``           JSON of the dataset's plain facts (control vertices, planes, file ...)
``reference_hausdorff``    matched B-spline: distance of the reference ``lawonn2014`` run it was matched to
``reference_ratio``        matched B-spline: K'/K0 of that reference run
``match_rel_error``        matched B-spline: |d / d* − 1| of the matched fit
``match_converged``        matched B-spline: 1 when the fit met the distance within ``match_rtol``
=========================  ===================================================================================

:data:`TIMING_METRICS` names the metrics that measure time and so differ between runs; everything else is a
deterministic function of the trial's seeds.
"""

from __future__ import annotations

import math
import re

__all__ = ["METRICS", "TIMING_METRICS", "available_metrics", "compute_metrics", "register_metric"]


def _total_curvature(curve):
    from meshlines.metrics import total_curvature

    return total_curvature(curve)


def _k0(problem, result):
    v = getattr(result, "K0", None)
    return float(v) if v is not None else _total_curvature(problem.curve)


def _k(problem, result):
    v = getattr(result, "K", None)
    return float(v) if v is not None else _total_curvature(result.curve)


def _ratio(problem, result):
    from meshlines.metrics import curvature_ratio

    k0 = _k0(problem, result)
    if not k0 > 0:
        return None
    return float(curvature_ratio(_k(problem, result), k0))


def _hausdorff(problem, result):
    from meshlines.metrics import hausdorff_distance

    if problem.h is not None:
        return float(hausdorff_distance(problem.curve, result.curve, h=problem.h))
    return float(hausdorff_distance(problem.curve, result.curve))


def _length_ratio(problem, result):
    from meshlines.metrics import length_ratio

    return float(length_ratio(result.curve, problem.curve))


def _max_rel_displacement(problem, result):
    from meshlines.metrics import max_relative_displacement

    origins = getattr(result, "origins", None)
    radii = getattr(result, "radii", None)
    if origins is None or radii is None:
        return None
    return float(max_relative_displacement(result.curve, origins, radii))


def _self_intersections(problem, result):
    from meshlines.metrics import count_self_intersections

    return int(count_self_intersections(result.curve))


def _attr(name, kind):
    def get(problem, result):
        v = getattr(result, name, None)
        return None if v is None else kind(v)

    get.__name__ = f"_{name}"
    return get


#: name -> ``fn(problem, result)``
METRICS = {
    "K0": _k0,
    "K": _k,
    "ratio": _ratio,
    "hausdorff": _hausdorff,
    "length_ratio": _length_ratio,
    "max_rel_displacement": _max_rel_displacement,
    "self_intersections": _self_intersections,
    "n_points": lambda problem, result: len(result.curve),
    "iterations": _attr("iterations", int),
    "reason": _attr("reason", str),
    "seconds": _attr("seconds", float),
}

#: Metrics that measure time (excluded when tables from different runs are compared).
TIMING_METRICS = {"seconds"}

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


#: Metrics of feature-line trials (their result is a :class:`~meshlines.studies.lines_study.LinesResult`);
#: the others describe smoothing results. A metric of the other kind is recorded as missing (None).
LINE_METRICS = set()
#: Metrics that apply to every trial.
COMMON_METRICS = {"seconds", "problem_info"}


def register_metric(name, fn, *, timing=False, replace=False, lines=False):
    """Add a metric ``fn(problem, result)`` under ``name`` (an identifier); ``timing=True`` marks a time,
    ``lines=True`` a metric of feature-line trials."""
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"name: metric names are identifiers, got {name!r}")
    if not callable(fn):
        raise TypeError(f"fn: expected a callable, got {type(fn).__name__}")
    if name in METRICS and not replace:
        raise ValueError(f"name: metric {name!r} is already defined")
    METRICS[name] = fn
    if timing:
        TIMING_METRICS.add(name)
    if lines:
        LINE_METRICS.add(name)
    return fn


def available_metrics():
    """Names of the metrics, in table order.

    Examples
    --------
    >>> available_metrics()[:3]
    ['K0', 'K', 'ratio']
    """
    return list(METRICS)


def check_metric_names(names):
    """Return ``names`` as a list after checking each is a known metric (``ValueError`` naming it)."""
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise TypeError(f"metrics: expected a list of metric names, got {names!r}")
    for n in names:
        if n not in METRICS:
            raise ValueError(f"metrics: unknown metric {n!r}; available: {available_metrics()}")
    if len(set(names)) != len(names):
        raise ValueError(f"metrics: duplicate names in {list(names)}")
    return list(names)


def _clean(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def compute_metrics(names, problem, result):
    """``{name: value}`` for the metrics ``names``; NaN and infinite values become ``None``.

    An exception from a metric is re-raised as ``RuntimeError`` naming the metric (chained to the cause).
    """
    out = {}
    is_lines = hasattr(result, "run_on") and hasattr(result, "lines")
    for name in names:
        if name not in COMMON_METRICS and (name in LINE_METRICS) != is_lines:
            out[name] = None  # a smoothing metric of a line trial, or the other way round
            continue
        try:
            out[name] = _clean(METRICS[name](problem, result))
        except Exception as e:
            raise RuntimeError(f"metric {name!r}: {type(e).__name__}: {e}") from e
    return out


# ------------------------------------------------------------------------------------------------------------
# Metrics of the paper's experiments (convergence histories, provenance of the problem, matched B-splines).
# Histories are stored as compact JSON text (one value per completed iteration, index 0 = the initial
# curve), so they fit the store's one-value-per-metric rows; the reports decode them.


def _json_text(value):
    import json

    return json.dumps(value, separators=(",", ":"), allow_nan=False)


def _history(result):
    hist = getattr(result, "history", None)
    if not isinstance(hist, (list, tuple)) or not hist or not all(isinstance(h, dict) for h in hist):
        return None
    return sorted(hist, key=lambda h: h.get("iteration", 0))


def _ratio_history(problem, result):
    """K_i / K0 after each completed iteration i (entry 0 is 1) as JSON, from ``result.history``."""
    hist = _history(result)
    if hist is None:
        return None
    K0 = float(hist[0]["K"])
    if not K0 > 0:
        return None
    return _json_text([round(float(h["K"]) / K0, 10) for h in hist])


def _rerun_with_callback(problem, result, callback):
    """Re-run the smoothing that produced ``result`` (same solver class and parameters) with a per-iteration
    callback; returns the re-run's result, or None when the result does not say how to re-run it."""
    import inspect

    from meshlines.methods import CurveSmoother

    params = getattr(result, "params", None)
    if not isinstance(params, dict) or not hasattr(result, "history"):
        return None
    accepted = inspect.signature(CurveSmoother.smooth).parameters
    if "callback" not in accepted:
        return None
    kw = {k: v for k, v in params.items() if k in accepted and k not in ("callback", "curve")}
    return CurveSmoother(problem.mesh).smooth(problem.curve, **kw, callback=callback)


def _distance_history(problem, result):
    """Hausdorff distance to the initial curve after each completed iteration (entry 0 is 0) as JSON.

    The smoother's history holds K per iteration but not the curves, so the run is repeated with a callback
    that measures each intermediate curve (the method is deterministic; the repeat's K history must equal
    the stored one, else the metric is ``None``). This doubles the cost of a trial: use it in studies of
    short curves such as the convergence experiment.
    """
    from meshlines.metrics import hausdorff_distance

    hist = _history(result)
    if hist is None:
        return None
    dists = [0.0]

    def measure(iteration, curve):
        if problem.h is not None:
            dists.append(float(hausdorff_distance(problem.curve, curve, h=problem.h)))
        else:
            dists.append(float(hausdorff_distance(problem.curve, curve)))

    again = _rerun_with_callback(problem, result, measure)
    if again is None:
        return None
    same = len(again.history) == len(hist) and all(
        math.isclose(float(a["K"]), float(b["K"]), rel_tol=1e-9, abs_tol=1e-12)
        for a, b in zip(again.history, hist, strict=True)
    )
    if not same or len(dists) != len(hist):
        return None
    return _json_text([round(d, 10) for d in dists])


def _plain(value):
    """``value`` if it is plain JSON data (numbers, strings, bools, short lists of them), else None."""
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, (list, tuple)) and len(value) <= 64:
        items = [_plain(v) for v in value]
        return items if all(i is not None or v is None for i, v in zip(items, value, strict=True)) else None
    return None


def _problem_info(problem, result):
    """The plain facts of ``problem.info`` (control vertices, planes, files ...) as JSON; arrays and long
    lists are left out."""
    info = {}
    for k, v in sorted((problem.info or {}).items()):
        p = _plain(v)
        if p is not None:
            info[str(k)] = p
    return _json_text(info)


def _info(key, kind=float):
    def get(problem, result):
        v = (getattr(result, "info", None) or {}).get(key)
        return None if v is None else kind(v)

    get.__name__ = f"_info_{key}"
    return get


register_metric("ratio_history", _ratio_history)
register_metric("distance_history", _distance_history)
register_metric("problem_info", _problem_info)
#: of the matched B-spline (``bspline_matched``): the reference run's distance and K'/K0, and how closely
#: the spline met that distance
register_metric("reference_hausdorff", _info("reference_distance"))
register_metric("reference_ratio", _info("reference_ratio"))
register_metric("match_rel_error", _info("rel_error"))
register_metric("match_converged", _info("converged", lambda v: int(bool(v))))


def _hausdorff_edges(problem, result):
    """The Hausdorff distance in mean edge lengths of the mesh: comparable across meshes of any scale."""
    h = float(problem.mesh.mean_edge_length)
    return _hausdorff(problem, result) / h if h > 0 else None


register_metric("hausdorff_edges", _hausdorff_edges)
