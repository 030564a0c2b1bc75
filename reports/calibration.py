"""Calibration of the reconstructed method against the published Table 1: score, rank and report variants.

The method sections of the source were not available, so several parts of ``lawonn2014`` are reconstruction
choices (``docs/method.md`` §2.15), and so are the initial curve and the noise protocol of the synthetic
experiment (§3.2–3.3). The ``calibration`` study runs the Table 1 protocol for a grid of such choices; this
module turns its results table into a ranking.

Variants
--------
A *variant* is everything that defines a run except the Table 1 keys: the method configuration without
``t`` and ``iterations`` (and without the step parameter its step rule ignores: ``damping`` only matters
for ``step="damped"``/``"fixed"``, ``max_step`` only for ``"bounded"``), plus the dataset parameters other
than ``delta`` and the two noise levels (the initial ``curve``, ``fix_curve``, the grid size). Its label
names the step rule, then every other method option that differs from the registry's current defaults,
then the protocol (``curve=…``, and ``fix_curve`` when set).

Score
-----
For a variant, :func:`~meshlines.reports.table1_comparison` gives its Table 1 (means over the surfaces of
each row). Every cell ``c`` of a value column is compared with the paper by a logarithmic relative error
with a floor::

    e_c = ln( max(ours_c, floor_column) / max(paper_c, floor_column) )

ln is symmetric (a factor 2 too high or too low counts the same, ≈ ±0.69) and, for small errors, equals the
relative error (ours − paper)/paper; the floor makes values below it count as equal (a t = 0 ratio of 0.01
and the paper's 0.03 are both "converged" at the ratio floor 0.02), so that near-zero paper values do not
dominate. The value columns and their floors (:data:`DEFAULT_FLOORS`) are ``kappa_before`` (κ_g = K0, floor
1 rad), ``kappa_after`` (κ_g', 0.25 rad), ``ratio`` (κ_g'/κ_g, 0.02), ``hausdorff_x100`` (d·10², 0.1) and
``hausdorff_percent`` (d %, 5; the t = 0 rows are 100 by definition and are not scored). The column
``dynamics`` scores, for each t of the clean δ = 0.25 rows, the change from n = 20 to n = 100 of the ratio
and of d·10², which is what tells a run that stops early (the paper's t = 0.5) from one still converging
(t = 0.1 and 0); changes can be 0 or negative, so these cells use the linear error
``(Δours − Δpaper) / max(|Δpaper|, floor)`` with floors 0.1 (ratio) and 0.5 (d·10²). A column's term is the
mean of ``e_c²`` over the cells the variant has results for; the **score** is the weighted mean of the
column terms (weights 1 by default, :data:`DEFAULT_WEIGHTS`): 0 is a perfect match, 0.01 means errors of
about 10 % on average. With the logarithmic error, the K' error of a cell is the sum of its K0 and ratio
errors (above the floors), so curvature counts through three related columns; the weights can rebalance
that. Scores are comparable between variants scored on the same rows; :func:`rank_variants` therefore takes
the set of Table 1 rows to score (``rows_scored=``), and the report ranks all variants on the clean rows
1–6 and the variants that have them on rows 1–12 (rows 13–15 when present). The K0 column is the same for
all method variants on one protocol (they share their surfaces) and ranks protocols only.

The score uses the point estimates of the rows. ``rank_variants(..., bootstrap=N)`` adds a paired cluster
bootstrap over the surfaces (score interval and P(best), the share of resamples in which a variant scores
lowest), and how many cells lie outside the 95 % interval (paper value ± its rounding, the ``*`` cells of
:func:`table1_comparison`) is reported as ``n_outside``. K0 is computed before smoothing, so the report
ranks protocols by the K0 term alone and the method variants on the protocol that wins there (see
:func:`write_calibration_report`).

Public functions: :func:`variant_of`, :func:`split_variants`, :func:`variant_tables`, :func:`score_table1`,
:func:`rank_variants`, :func:`write_calibration_report`; ``python -m meshlines.reports.calibration STORE
--out DIR`` writes the report from a results store.
"""

from __future__ import annotations

import html
import json
import math
import os
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ._rows import get_field, is_ok, load, method_name, method_of, provenance, to_float
from .table import Table

__all__ = [
    "DEFAULT_FLOORS",
    "DEFAULT_WEIGHTS",
    "SCORE_COLUMNS",
    "CalibrationReport",
    "rank_variants",
    "score_table1",
    "split_variants",
    "variant_of",
    "variant_tables",
    "write_calibration_report",
]

#: Scored columns: the paper's value columns of Table 1 and the n = 20 → 100 dynamics.
SCORE_COLUMNS = ("kappa_before", "kappa_after", "ratio", "hausdorff_x100", "hausdorff_percent", "dynamics")
#: Floors of the relative errors (the denominator is max(|paper value|, floor)).
DEFAULT_FLOORS = {
    "kappa_before": 1.0,
    "kappa_after": 0.25,
    "ratio": 0.02,
    "hausdorff_x100": 0.1,
    "hausdorff_percent": 5.0,
    "dynamics_ratio": 0.1,
    "dynamics_hausdorff_x100": 0.5,
}
#: Weights of the column terms in the score.
DEFAULT_WEIGHTS = {c: 1.0 for c in SCORE_COLUMNS}

_TABLE1_DATASET_KEYS = ("delta", "parametric_noise", "geometric_noise", "gamma_p", "gamma_g")
_RUN_KEYS = ("t", "iterations", "max_iter")
#: Method parameters that only matter for some step rules.
_STEP_PARAMS = {
    "damping": ("damped", "fixed"),
    "max_step": ("bounded", "bounded_full"),
    "full_below": ("bounded", "bounded_full"),
}
_CLEAN_ROWS = (1, 2, 3, 4, 5, 6)


# ------------------------------------------------------------------------------------------------------------
# variants


def _params(row, container):
    """A row's method or dataset parameters: the JSON/dict column, else flattened ``method.x`` columns, else
    the config id."""
    v = row.get(container)
    if isinstance(v, str):
        try:
            v = json.loads(v)
        except json.JSONDecodeError:
            v = None
    if isinstance(v, dict):
        return dict(v)
    prefix = "method." if container == "method_params" else "dataset."
    flat = {k[len(prefix) :]: val for k, val in row.items() if k.startswith(prefix)}
    if flat or container != "method_params":
        return flat
    from meshlines.registry import parse_config_id

    try:
        return dict(parse_config_id(method_of(row))[1])
    except ValueError:
        return {}


def _fmt_value(v):
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _method_defaults(name):
    try:
        from meshlines.registry import get

        return dict(getattr(get(name), "defaults", {}) or {})
    except (KeyError, ValueError, ImportError):
        return {}


def variant_of(row, *, defaults=None):
    """``(key, label, method_config, protocol)`` of a result row's variant.

    Parameters
    ----------
    row : dict
        A tidy result row (``method_params`` / ``dataset_params`` as dicts or JSON, or flattened
        ``method.*`` / ``dataset.*`` columns, or a config id).
    defaults : dict, optional
        The method defaults the label is written against (default: the registry entry's ``defaults``).

    Returns
    -------
    tuple
        ``key`` (a canonical JSON string identifying the variant), ``label`` (readable), ``method_config``
        (the relevant method parameters) and ``protocol`` (the dataset parameters that are not Table 1 keys).

    Examples
    --------
    >>> row = {"method_id": "lawonn2014[t=0.1,iterations=20,step=bounded,max_step=0.02,damping=0.07]",
    ...        "dataset_params": {"delta": 0.25, "curve": "hhdd9"}}
    >>> key, label, cfg, proto = variant_of(row, defaults={"step": "damped", "damping": 0.07, "rings": 2})
    >>> label, cfg, proto
    ('bounded(max_step=0.02) · curve=hhdd9', {'max_step': 0.02, 'step': 'bounded'}, {'curve': 'hhdd9'})
    """
    name = method_name(row) or "method"
    if defaults is None:
        defaults = _method_defaults(name)
    mp = {k: v for k, v in sorted(_params(row, "method_params").items()) if k not in _RUN_KEYS and k != "rng"}
    step = mp.get("step", defaults.get("step"))
    for p, steps in _STEP_PARAMS.items():
        if p in mp and step not in steps:
            del mp[p]
    dp = {k: v for k, v in _params(row, "dataset_params").items() if k not in _TABLE1_DATASET_KEYS}
    key = json.dumps({"method": name, "config": mp, "protocol": dp}, sort_keys=True, default=str)
    parts = []
    if step is not None:
        sp = [
            f"{p}={_fmt_value(mp.get(p, defaults.get(p)))}"
            for p, steps in _STEP_PARAMS.items()
            if step in steps and (p in mp or p in defaults) and not (p == "full_below" and not mp.get(p))
        ]
        parts.append(f"{step}({', '.join(sp)})" if sp else str(step))
    for k in sorted(mp):
        if k == "step" or k in _STEP_PARAMS:
            continue
        if k not in defaults or defaults[k] != mp[k]:
            parts.append(f"{k}={_fmt_value(mp[k])}")
    if name != "lawonn2014":
        parts.insert(0, name)
    for k in sorted(dp):
        if k == "fix_curve" and not dp[k]:
            continue
        if k == "n" and dp[k] == 41:
            continue
        parts.append(f"{k}={_fmt_value(dp[k])}")
    return key, " · ".join(parts) or name, mp, dp


def split_variants(rows, *, method="lawonn2014", defaults=None):
    """Group result rows by variant (see :func:`variant_of`), in order of first appearance.

    Parameters
    ----------
    rows : iterable of dict
    method : str or None, optional
        Keep rows of this registry method only (``None``: all).
    defaults : dict, optional
        Passed to :func:`variant_of`.

    Returns
    -------
    dict
        ``{label: {"key", "label", "config", "protocol", "rows"}}``.
    """
    out = {}
    by_key = {}
    for r in rows:
        if method is not None and method_name(r) not in ("", method):
            continue
        key, label, cfg, proto = variant_of(r, defaults=defaults)
        if key not in by_key:
            if label in out:  # two keys with one label cannot happen for labels built from differences,
                label = f"{label} [{len(out)}]"  # but keep them apart if a caller's defaults make it so
            by_key[key] = label
            out[label] = {"key": key, "label": label, "config": cfg, "protocol": proto, "rows": []}
        out[by_key[key]]["rows"].append(r)
    return out


# ------------------------------------------------------------------------------------------------------------
# score


def _log_err(ours, paper, floor):
    """ln(max(ours, floor) / max(paper, floor)); NaN for missing values."""
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return math.nan
    return math.log(max(ours, floor) / max(paper, floor))


def _lin_err(ours, paper, floor):
    """(ours − paper) / max(|paper|, floor); NaN for missing values."""
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return math.nan
    return (ours - paper) / max(abs(paper), floor)


def score_table1(t1, *, rows=None, weights=None, floors=None):
    """Distance of one variant's Table 1 (a :func:`table1_comparison` result) to the paper.

    Parameters
    ----------
    t1 : Table or list of dict
        Rows with ``row``, ``iterations``, ``t``, ``delta``, ``parametric_noise``, ``geometric_noise``, ``n``
        and, per value column ``m``, ``m`` (ours), ``m_paper`` and ``m_outside``.
    rows : iterable of int, optional
        The Table 1 row numbers to score (default: every row with results, ``n > 0``).
    weights : dict, optional
        ``{column: weight}`` overrides of :data:`DEFAULT_WEIGHTS`; a weight 0 drops a column.
    floors : dict, optional
        Overrides of :data:`DEFAULT_FLOORS`.

    Returns
    -------
    dict
        ``score`` (weighted mean of the column terms; NaN without cells), ``terms`` (``{column: mean e²}``,
        NaN for a column without cells), ``n_cells`` (per column), ``rows`` (the scored row numbers),
        ``n_outside`` (scored value cells whose paper value lies outside our interval) and ``cells`` (one
        dict per scored cell: ``column``, ``row``, ``ours``, ``paper``, ``error``).

    Examples
    --------
    >>> t1 = [{"row": 4, "iterations": 100, "t": 0.5, "delta": 0.25, "parametric_noise": 0.0,
    ...        "geometric_noise": 0.0, "n": 8, "ratio": 0.53, "ratio_paper": 0.48, "ratio_outside": True}]
    >>> s = score_table1(t1, weights={"kappa_before": 0, "kappa_after": 0, "hausdorff_x100": 0,
    ...                               "hausdorff_percent": 0, "dynamics": 0})
    >>> round(s["score"], 6), s["n_outside"], s["rows"]
    (0.009819, 1, [4])
    """
    w = dict(DEFAULT_WEIGHTS)
    if weights:
        unknown = set(weights) - set(SCORE_COLUMNS)
        if unknown:
            raise ValueError(f"weights: unknown column(s) {sorted(unknown)}; known: {list(SCORE_COLUMNS)}")
        w.update(weights)
    f = dict(DEFAULT_FLOORS)
    if floors:
        unknown = set(floors) - set(DEFAULT_FLOORS)
        if unknown:
            raise ValueError(f"floors: unknown name(s) {sorted(unknown)}; known: {sorted(DEFAULT_FLOORS)}")
        f.update(floors)
    t1 = list(t1)
    present = [r for r in t1 if (r.get("n") or 0) > 0]
    if rows is not None:
        wanted = {int(x) for x in rows}
        present = [r for r in present if int(r["row"]) in wanted]
    cells = []
    n_outside = 0
    for r in present:
        for col in SCORE_COLUMNS[:-1]:
            if w.get(col, 0) == 0:
                continue
            if col == "hausdorff_percent" and float(r["t"]) == 0.0:
                continue
            ours, paper = to_float(r.get(col)), to_float(r.get(f"{col}_paper"))
            e = _log_err(ours, paper, f[col])
            if math.isfinite(e):
                cells.append({"column": col, "row": int(r["row"]), "ours": ours, "paper": paper, "error": e})
                n_outside += bool(r.get(f"{col}_outside"))
    if w.get("dynamics", 0) != 0:
        by_key = {
            (int(r["iterations"]), float(r["t"])): r
            for r in present
            if float(r["delta"]) == 0.25
            and float(r["parametric_noise"]) == 0.0
            and float(r["geometric_noise"]) == 0.0
        }
        for t in sorted({k[1] for k in by_key}, reverse=True):
            a, b = by_key.get((20, t)), by_key.get((100, t))
            if a is None or b is None:
                continue
            for col, floor in (
                ("ratio", f["dynamics_ratio"]),
                ("hausdorff_x100", f["dynamics_hausdorff_x100"]),
            ):
                ours = to_float(b.get(col)) - to_float(a.get(col))
                paper = to_float(b.get(f"{col}_paper")) - to_float(a.get(f"{col}_paper"))
                e = _lin_err(ours, paper, floor)
                if math.isfinite(e):
                    cells.append(
                        {
                            "column": "dynamics",
                            "row": f"{int(a['row'])}→{int(b['row'])} ({col})",
                            "ours": ours,
                            "paper": paper,
                            "error": e,
                        }
                    )
    terms, counts = {}, {}
    for col in SCORE_COLUMNS:
        errs = [c["error"] ** 2 for c in cells if c["column"] == col]
        counts[col] = len(errs)
        terms[col] = float(np.mean(errs)) if errs else math.nan
    num = sum(w[c] * terms[c] for c in SCORE_COLUMNS if w.get(c, 0) and counts[c])
    den = sum(w[c] for c in SCORE_COLUMNS if w.get(c, 0) and counts[c])
    return {
        "score": float(num / den) if den > 0 else math.nan,
        "terms": terms,
        "n_cells": counts,
        "rows": sorted({int(r["row"]) for r in present}),
        "n_outside": n_outside,
        "cells": cells,
    }


def _structure_and_spread(t1):
    """(structural checks holding, checks decided, smallest K0-spread p-value) of a variant's Table 1."""
    from .table1_score import k0_spread, structural_checks

    recs = list(getattr(t1, "rows", t1))
    checks = structural_checks(recs)
    decided = [c for c in checks if c["pass"] is not None]
    spread = k0_spread(recs)
    noisy = [x["p"] for x in spread if not x["setting"].startswith("clean")]
    return sum(c["pass"] for c in decided), len(decided), (min(noisy) if noisy else math.nan)


def _scorecard_count(t1, rows):
    """(rows passing all three scorecard tolerances, rows judged) among the Table 1 rows ``rows`` of ``t1``."""
    from .table1_score import table1_verdicts

    wanted = {int(r) for r in rows}
    recs = [r for r in getattr(t1, "rows", t1) if int(r["row"]) in wanted and (r.get("n") or 0) > 0]
    verdicts = table1_verdicts(recs) if recs else []
    return sum(v["pass_all"] is True for v in verdicts), len(verdicts)


def _rows_text(nums):
    """'1-6, 10-12' for a sorted list of row numbers."""
    nums = sorted(set(nums))
    out, start, prev = [], None, None
    for x in nums:
        if start is None:
            start = prev = x
        elif x == prev + 1:
            prev = x
        else:
            out.append(f"{start}-{prev}" if prev > start else str(start))
            start = prev = x
    if start is not None:
        out.append(f"{start}-{prev}" if prev > start else str(start))
    return ", ".join(out)


def _is_default(cfg, defaults):
    """True when a variant's method configuration equals the method defaults on every given option."""
    if not defaults:
        return False
    step = cfg.get("step", defaults.get("step"))
    for k, v in defaults.items():
        if k in _RUN_KEYS or (k in _STEP_PARAMS and step not in _STEP_PARAMS[k]):
            continue
        if cfg.get(k, v) != v:
            return False
    return True


def _canon(d):
    return json.dumps(d, sort_keys=True, default=str)


def _point_table1(cells, paper, reps):
    """Table 1 point estimates (the columns of :func:`table1_comparison`) from per-surface values.

    ``cells`` maps a Table 1 key to ``{repetition: (K0, K, d)}``; ``reps`` is the (resampled) list of
    repetition indices to average over. Returns rows with the estimates and the paper's values.
    """

    def means(key):
        vals = [cells[key][r] for r in reps if r in cells.get(key, {})]
        if not vals:
            return None
        a = np.asarray(vals, dtype=float)
        return a.mean(axis=0)

    out = []
    for prow in paper:
        key = tuple(
            float(prow[k]) for k in ("iterations", "t", "delta", "parametric_noise", "geometric_noise")
        )
        m = means(key)
        rec = {
            "row": prow["row"],
            "iterations": prow["iterations"],
            "t": prow["t"],
            "delta": prow["delta"],
            "parametric_noise": prow["parametric_noise"],
            "geometric_noise": prow["geometric_noise"],
            "n": 0 if m is None else len(reps),
        }
        for col in ("kappa_before", "kappa_after", "ratio", "hausdorff_x100", "hausdorff_percent"):
            rec[f"{col}_paper"] = float(prow[col])
            rec[col] = math.nan
        if m is not None:
            K0, K, d = m
            rec["kappa_before"], rec["kappa_after"] = K0, K
            rec["ratio"] = K / K0 if K0 > 0 else math.nan
            rec["hausdorff_x100"] = 100 * d
            ref = means(key[:1] + (0.0,) + key[2:])
            rec["hausdorff_percent"] = 100 * d / ref[2] if ref is not None and ref[2] > 0 else math.nan
        out.append(rec)
    return out


def _bootstrap_scores(out, tables, wanted, n_boot, seed, weights, floors):
    """Add ``score_lo``, ``score_hi`` and ``p_best`` to the ranking records ``out`` (in place)."""
    from .paper import paper_table1
    from .tables import TABLE1_FIELDS

    paper = list(paper_table1())
    cells, reps_all = {}, set()
    for rec in out:
        by_key = {}
        for r in tables[rec["variant"]]["rows"]:
            key = []
            for k in ("iterations", "t", "delta", "parametric_noise", "geometric_noise"):
                v = get_field(r, TABLE1_FIELDS[k], None)
                key.append(0.0 if v is None and k.endswith("noise") else to_float(v))
            rep = r.get("repetition")
            vals = tuple(to_float(get_field(r, TABLE1_FIELDS[m], None)) for m in ("K0", "K", "hausdorff"))
            if rep is None or not all(math.isfinite(x) for x in key + list(vals)):
                continue
            by_key.setdefault(tuple(key), {})[int(rep)] = vals
            reps_all.add(int(rep))
        cells[rec["variant"]] = by_key
    reps_all = sorted(reps_all)
    rng = np.random.default_rng(seed)
    scores = np.full((n_boot, len(out)), np.nan)
    for b in range(n_boot):
        draw = [reps_all[i] for i in rng.integers(0, len(reps_all), len(reps_all))]
        for j, rec in enumerate(out):
            t1 = _point_table1(cells[rec["variant"]], paper, draw)
            scores[b, j] = score_table1(t1, rows=wanted, weights=weights, floors=floors)["score"]
    best = np.nanargmin(np.where(np.isnan(scores), np.inf, scores), axis=1)
    for j, rec in enumerate(out):
        col = scores[:, j][np.isfinite(scores[:, j])]
        rec["score_lo"] = float(np.percentile(col, 2.5)) if col.size else math.nan
        rec["score_hi"] = float(np.percentile(col, 97.5)) if col.size else math.nan
        rec["p_best"] = float(np.mean(best == j))


def rank_variants(
    rows,
    *,
    method="lawonn2014",
    rows_scored=None,
    require_all=True,
    weights=None,
    floors=None,
    confidence=0.95,
    defaults=None,
    bootstrap=0,
    seed=0,
    protocol=None,
    config=None,
    variants=None,
    sort_by="score",
):
    """Score every variant of a results table against the paper's Table 1 and rank them.

    Parameters
    ----------
    rows : iterable of dict
        Tidy result rows (e.g. :func:`meshlines.studies.load_results` of the ``calibration`` study).
    method : str, optional
        Registry method whose rows are scored.
    rows_scored : iterable of int, optional
        Table 1 row numbers to score (default: each variant's rows with results).
    require_all : bool, optional
        With ``rows_scored``, leave out variants that lack results for one of those rows (default), so
        that every ranked score covers the same cells.
    weights, floors : dict, optional
        See :func:`score_table1`.
    confidence : float, optional
        Coverage of the intervals behind ``n_outside``.
    defaults : dict, optional
        Method defaults for the labels and the ``default`` flag (default: the registry's).
    bootstrap : int, optional
        Number of bootstrap resamples of the surfaces (0: none). Each resample draws the repetition indices
        with replacement, the same draw for every variant and Table 1 row, so variants that share their
        surfaces are compared paired (a cluster bootstrap over surfaces); the scores are recomputed from the
        resampled row means.
    seed : int, optional
        Seed of the bootstrap.
    protocol, config : dict, optional
        Rank only the variants with this protocol (dataset parameters other than the Table 1 keys, e.g.
        ``{"curve": "hhdd9", "n": 41}``) or with this method configuration (see :func:`variant_of`).
    variants : dict, optional
        A precomputed :func:`variant_tables` result for ``rows`` (saves recomputing it).
    sort_by : str, optional
        The column that ranks: ``"score"`` (default) or a column term such as ``"term_kappa_before"`` (how
        protocols are told apart, K0 being the one column that does not depend on the method).

    Returns
    -------
    Table
        One row per variant, best first: ``rank``, ``variant`` (label), ``default`` (its method
        configuration equals the current defaults), ``rows`` (the scored Table 1 rows, as text),
        ``n_trials``, ``score``, one ``term_<column>`` per scored column, ``n_outside``, ``n_cells``,
        ``config`` and ``protocol`` (JSON); with ``bootstrap``, also ``score_lo`` and ``score_hi`` (2.5 and
        97.5 % bootstrap percentiles) and ``p_best`` (share of resamples in which the variant has the
        lowest score of the table). :func:`variant_tables` gives the per-variant Table 1s.
    """
    tables = variants
    if tables is None:
        tables = variant_tables(rows, method=method, confidence=confidence, defaults=defaults)
    if defaults is None:
        defaults = _method_defaults(method or "lawonn2014")
    wanted = None if rows_scored is None else sorted({int(x) for x in rows_scored})
    out = []
    for label, v in tables.items():
        if protocol is not None and _canon(v["protocol"]) != _canon(protocol):
            continue
        if config is not None and _canon(v["config"]) != _canon(config):
            continue
        t1 = v["table1"]
        have = {int(r["row"]) for r in t1 if (r.get("n") or 0) > 0}
        if wanted is not None and require_all and not set(wanted) <= have:
            continue
        s = score_table1(t1, rows=wanted, weights=weights, floors=floors)
        if not s["rows"]:
            continue
        n_pass, n_rows = _scorecard_count(t1, s["rows"])
        held, decided, spread_p = _structure_and_spread(t1)
        rec = {
            "variant": label,
            "default": _is_default(v["config"], defaults),
            "rows": _rows_text(s["rows"]),
            "n_trials": len(v["rows"]),
            "score": s["score"],
            "n_pass": n_pass,
            "scorecard": f"{n_pass}/{n_rows}",
            "structure": f"{held}/{decided}" if decided else "",
            "k0_spread_p": spread_p,
            "n_outside": s["n_outside"],
            "n_cells": sum(s["n_cells"].values()),
            "config": json.dumps(v["config"], sort_keys=True, default=str),
            "protocol": json.dumps(v["protocol"], sort_keys=True, default=str),
        }
        for c in SCORE_COLUMNS:
            rec[f"term_{c}"] = s["terms"][c]
        out.append(rec)
    if bootstrap and out:
        _bootstrap_scores(out, tables, wanted, int(bootstrap), seed, weights, floors)
    if sort_by != "score" and sort_by not in {f"term_{c}" for c in SCORE_COLUMNS}:
        raise ValueError(f"sort_by: expected 'score' or a term_<column>, got {sort_by!r}")
    out.sort(key=lambda r: (math.isnan(r[sort_by]), r[sort_by], r["score"]))
    for i, r in enumerate(out, start=1):
        r["rank"] = i
    columns = ["rank", "variant", "default", "rows", "n_trials", "score", "n_pass", "scorecard", "structure",
               "k0_spread_p"]  # fmt: skip
    if bootstrap and out:
        columns += ["score_lo", "score_hi", "p_best"]
    columns += [f"term_{c}" for c in SCORE_COLUMNS] + ["n_outside", "n_cells", "config", "protocol"]
    short = {
        "kappa_before": "K0",
        "kappa_after": "K'",
        "ratio": "K'/K0",
        "hausdorff_x100": "d",
        "hausdorff_percent": "d %",
        "dynamics": "n 20→100",
    }
    display = [
        {"label": "#", "key": "rank"},
        {"label": "variant", "key": "variant"},
        {"label": "default", "key": "default"},
        {"label": "rows", "key": "rows"},
        {"label": "score", "key": "score", "digits": 3},
    ]
    if bootstrap and out:
        display += [
            {"label": "score 95 % (bootstrap)", "mean": "score", "ci": ("score_lo", "score_hi"), "digits": 3},
            {"label": "P(best)", "key": "p_best", "digits": 2},
        ]
    display += [{"label": "rows pass", "key": "scorecard"}, {"label": "structure", "key": "structure"},
                {"label": "K0 spread p", "key": "k0_spread_p", "digits": 2}]  # fmt: skip
    display += [{"label": short[c], "key": f"term_{c}", "digits": 3} for c in SCORE_COLUMNS]
    display += [{"label": "cells *", "key": "n_outside"}, {"label": "cells", "key": "n_cells"}]
    scope = "each variant's rows" if wanted is None else f"Table 1 rows {_rows_text(wanted)}"
    if sort_by != "score":
        scope += f", sorted by {sort_by}"
    boot = (
        f" Bootstrap: {int(bootstrap)} paired resamples of the surfaces; P(best) = share of resamples in "
        "which the variant scores lowest."
        if bootstrap and out
        else ""
    )
    return Table(
        out,
        columns=columns,
        title=f"Variants ranked by their distance to the paper ({scope})",
        caption=(
            "score = weighted mean over the columns of the mean squared error ln(max(ours, floor)/max(paper, "
            "floor)); column terms beside it (K0, K', K'/K0, d·10², d % without the t = 0 rows, and the "
            "n = 20 → 100 change of K'/K0 and d, as a linear relative error); 'rows pass': scored Table 1 "
            "rows that pass the scorecard (K'/K0 within ±0.05, d within a factor 1.5, K0 within 5 %, "
            ":mod:`meshlines.reports.table1_score`); 'structure': structural checks of the paper's Table 1 that "
            "hold, of those the variant's rows decide (rows 2/3 within 3 %, rows 1/4 equal, t = 0.5 rows below "
            "0.5, noisy d below clean d); 'K0 spread p': the smallest p-value of the χ² test of the paper's K0 "
            "row means under the variant's per-surface sd, over the noise settings it ran; 'cells *': scored "
            "cells whose "
            f"paper value lies outside our {100 * confidence:g} % interval; 'default': the method "
            "configuration equals the current lawonn2014 defaults." + boot
        ),
        display=display,
    )


def variant_tables(rows, *, method="lawonn2014", confidence=0.95, defaults=None):
    """Each variant's Table 1: ``{label: {"table1", "rows", "config", "protocol", "key"}}``."""
    from .tables import table1_comparison

    groups = split_variants([r for r in rows if is_ok(r)], method=method, defaults=defaults)
    out = {}
    for label, v in groups.items():
        t1 = table1_comparison(v["rows"], method=method, confidence=confidence)
        t1.title = f"Table 1: {label} vs. Lawonn et al. (2014)"
        out[label] = {**v, "table1": t1}
    return out


# ------------------------------------------------------------------------------------------------------------
# replay and figures


def _replay_histories(vrows, *, surfaces, ts=(0.5, 0.1, 0.0), iterations=100):
    """Rerun the first ``surfaces`` clean δ = 0.25 surfaces of a variant at ``iterations`` for each t;
    returns ``({t: [history, ...]}, notes)``."""
    from meshlines.registry import get
    from meshlines.studies import build_dataset

    notes = []
    out = {t: [] for t in ts}
    for t in ts:
        picked = []
        for r in vrows:
            mp = _params(r, "method_params")
            dp = _params(r, "dataset_params")
            if not (r.get("dataset_generator") and r.get("dataset_seed") is not None):
                continue
            if int(to_float(mp.get("iterations"))) != iterations or float(to_float(mp.get("t"))) != t:
                continue
            if (
                to_float(dp.get("delta")) != 0.25
                or to_float(dp.get("parametric_noise", 0.0))
                or to_float(dp.get("geometric_noise", 0.0))
            ):
                continue
            picked.append((r, mp, dp))
            if len(picked) >= surfaces:
                break
        for r, mp, dp in picked:
            problem = build_dataset(r["dataset_generator"], dp, rng=r["dataset_seed"])
            entry = get(method_name(r))
            res = entry.run(problem.mesh, problem.curve, **mp)
            stored = to_float(r.get("K"))
            if math.isfinite(stored) and abs(stored - res.K) > 1e-6 * max(1.0, abs(stored)):
                notes.append(
                    f"replay of {r.get('trial_key', '?')}: stored K {stored:.6g}, replayed {res.K:.6g}"
                )
            out[t].append(res.history)
    return out, notes


_PAPER_DYNAMICS = {0.5: {20: 0.48, 100: 0.48}, 0.1: {20: 0.37, 100: 0.11}, 0.0: {20: 0.37, 100: 0.03}}


def plot_calibration_convergence(histories, path, *, caption="", size=(8.0, 4.2), dpi=100):
    """K/K0 per iteration for leading variants, one panel per t, with the paper's n = 20 and n = 100 values.

    ``histories`` is ``{label: {t: [history, ...]}}`` (histories as in ``SmoothingResult.history``); each
    line is the mean over the replayed surfaces (a run that stopped early keeps its last value).
    """
    from .plots import _CYCLE, _figure, _save

    fig = _figure(size, dpi, None, caption)
    ts = (0.5, 0.1, 0.0)
    axes = fig.subplots(1, len(ts), sharey=True)
    for ax, t in zip(axes, ts, strict=True):
        for i, (label, by_t) in enumerate(histories.items()):
            runs = [h for h in by_t.get(t, []) if h]
            if not runs:
                continue
            n = max(len(h) for h in runs)
            Y = []
            for h in runs:
                y = [to_float(e["K"]) / to_float(h[0]["K"]) for e in h]
                Y.append(y + [y[-1]] * (n - len(y)))
            ax.plot(
                np.arange(n),
                np.mean(Y, axis=0),
                color=_CYCLE[i % len(_CYCLE)],
                lw=1.5,
                label=f"{i + 1}: {label}" if t == ts[0] else None,
            )
        pts = _PAPER_DYNAMICS[t]
        ax.plot(
            list(pts), list(pts.values()), "k*", ms=9, label="paper (n = 20, 100)" if t == ts[0] else None
        )
        ax.axhline(t, color="#888888", ls="--", lw=0.8)
        ax.set_title(f"t = {t:g}", fontsize=10)
        ax.set_xlabel("iteration")
        ax.grid(True, alpha=0.3)
        ax.set_ylim(0.0, 1.02)
    axes[0].set_ylabel("K / K0")
    fig.legend(
        loc="outside upper center",
        fontsize=6,
        ncol=2,
        title_fontsize=9,
        title="K/K0 per iteration: leading variants vs. the paper",
    )
    return _save(fig, path, dpi)


def plot_calibration_tradeoff(tables, path, *, caption="", size=(8.0, 4.2), dpi=100):
    """K'/K0 against d·10² on the clean δ = 0.25 rows (1–6) for leading variants and the paper.

    ``tables`` is ``{label: table1 Table}``; filled markers are n = 100, open markers n = 20.
    """
    from .plots import _CYCLE, _figure, _save

    fig = _figure(size, dpi, "Curvature vs. distance on rows 1-6 (open: n = 20, filled: n = 100)", caption)
    ax = fig.add_subplot()
    for i, (label, t1) in enumerate(tables.items()):
        c = _CYCLE[i % len(_CYCLE)]
        for r in t1:
            if int(r["row"]) not in _CLEAN_ROWS or not (r.get("n") or 0):
                continue
            filled = int(r["iterations"]) == 100
            ax.plot(
                [r["ratio"]],
                [r["hausdorff_x100"]],
                "o",
                ms=6,
                color=c,
                mfc=c if filled else "none",
                label=None,
            )
            ax.annotate(
                f"{r['t']:g}",
                (r["ratio"], r["hausdorff_x100"]),
                fontsize=6,
                color=c,
                xytext=(3, 3),
                textcoords="offset points",
            )
        ax.plot([], [], "o", color=c, label=f"{i + 1}: {label}")
    first = next(iter(tables.values()), [])
    for r in first:
        if int(r["row"]) in _CLEAN_ROWS:
            filled = int(r["iterations"]) == 100
            ax.plot(
                [r["ratio_paper"]],
                [r["hausdorff_x100_paper"]],
                "*",
                ms=11,
                color="k",
                mfc="k" if filled else "none",
            )
            ax.annotate(
                f"{r['t']:g}",
                (r["ratio_paper"], r["hausdorff_x100_paper"]),
                fontsize=6,
                xytext=(4, -9),
                textcoords="offset points",
            )
    ax.plot([], [], "k*", label="paper")
    ax.set_xlabel("K'/K0")
    ax.set_ylabel("d · 10²")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    return _save(fig, path, dpi)


# ------------------------------------------------------------------------------------------------------------
# report


class CalibrationReport(NamedTuple):
    """What :func:`write_calibration_report` wrote: folder, pages, tables, figures, the rankings and notes."""

    out_dir: Path
    html: Path
    markdown: Path
    tables: dict
    figures: dict
    ranking_clean: Table
    ranking_full: Table
    ranking_methods: Table
    ranking_protocols: Table
    best: str | None
    notes: list


def write_calibration_report(
    rows,
    meta,
    out_dir,
    *,
    method="lawonn2014",
    top=5,
    replay_top=3,
    replay_surfaces=2,
    weights=None,
    floors=None,
    confidence=0.95,
    embed_images=True,
    bootstrap=200,
):
    """Write the calibration report: rankings, the best variant's Table 1 beside the paper's, figures.

    Parameters
    ----------
    rows : list of dict, (rows, meta) or path
        The tidy results of the ``calibration`` study (a store path works too).
    meta : dict or None
        Run metadata (study, seed, versions), merged over what ``rows`` brings.
    out_dir : str or os.PathLike
        Folder to write.
    method : str, optional
        The registry method of the rows.
    top : int, optional
        Variants shown in the figures' trade-off plot and whose Table 1 is written (the best one always).
    replay_top : int, optional
        Leading variants whose runs are replayed for the convergence figure (0: no replay).
    replay_surfaces : int, optional
        Surfaces replayed per variant and t (clean δ = 0.25 rows, n = 100).
    weights, floors : dict, optional
        See :func:`score_table1`.
    confidence : float, optional
    embed_images : bool, optional
        Embed the figures in ``index.html`` (default) or link them.
    bootstrap : int, optional
        Paired bootstrap resamples of the surfaces behind the score intervals and P(best) (0: none).

    Returns
    -------
    CalibrationReport

    Notes
    -----
    Rankings (all with the same score; see the module documentation):

    * ``ranking_full``: every variant that has the widest common row set beyond rows 1–6 (rows 1–12 for the
      ``calibration`` study), on those rows;
    * ``ranking_protocols``: the variants that share the method configuration run under the most protocols,
      sorted by the K0 term: K0 is computed before smoothing, so it identifies the initial curve and the
      noise rule independently of the method's reconstruction;
    * ``ranking_methods``: the variants on the protocol that ranks first there (or on the most common
      protocol), by score, with the bootstrap interval and P(best) within that set;
    * ``ranking_clean``: every variant on the clean rows 1–6.

    The **best** variant is the first of ``ranking_methods`` (else of the full, else of the clean ranking).
    Layout: ``index.html``, ``report.md``, ``tables/ranking_*.csv|md``, ``tables/table1_<k>.*`` for the
    leading variants and the current default, ``figures/convergence.png`` and ``figures/tradeoff.png``.
    """
    import base64

    from .writers import TABLE_CSS, to_csv, to_html, to_markdown

    rows, meta = load(rows, meta)
    out = Path(out_dir)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    prov = provenance(meta)
    notes = []
    defaults = _method_defaults(method)
    vt = variant_tables(rows, method=method, confidence=confidence, defaults=defaults)
    ranking_clean = rank_variants(
        rows,
        method=method,
        rows_scored=_CLEAN_ROWS,
        weights=weights,
        floors=floors,
        confidence=confidence,
        defaults=defaults,
        bootstrap=bootstrap,
    )
    # the widest row set that at least two variants (or the only one) share, beyond rows 1-6
    coverage = {}
    for label, v in vt.items():
        have = tuple(sorted(int(r["row"]) for r in v["table1"] if (r.get("n") or 0) > 0))
        coverage[label] = have
    wide = [c for c in coverage.values() if len(c) > len(_CLEAN_ROWS)]
    full_rows = (
        max(wide, key=lambda c: (sum(1 for x in coverage.values() if set(c) <= set(x)), len(c)))
        if wide
        else None
    )
    if full_rows is not None:
        ranking_full = rank_variants(
            rows,
            method=method,
            rows_scored=full_rows,
            weights=weights,
            floors=floors,
            confidence=confidence,
            defaults=defaults,
            bootstrap=bootstrap,
        )
    else:
        ranking_full = Table([], columns=ranking_clean.columns, title="No variant has rows beyond 1-6")
        notes.append("no variant has results beyond the clean rows 1-6: only the clean ranking is given")
    # protocols are told apart by K0 (the one column the method does not touch), among the variants that
    # share the method configuration run under the most protocols; methods are then ranked on that protocol
    ranking_protocols = ranking_methods = Table([], columns=ranking_clean.columns)
    scored_rows = full_rows if full_rows is not None else _CLEAN_ROWS
    by_cfg = {}
    for label, v in vt.items():
        if set(scored_rows) <= set(coverage[label]):
            by_cfg.setdefault(_canon(v["config"]), {})[_canon(v["protocol"])] = v
    main_protocol = None
    if by_cfg:
        cfg_key = max(by_cfg, key=lambda k: len(by_cfg[k]))
        if len(by_cfg[cfg_key]) > 1:
            cfg = next(iter(by_cfg[cfg_key].values()))["config"]
            ranking_protocols = rank_variants(
                rows,
                method=method,
                rows_scored=scored_rows,
                weights=weights,
                floors=floors,
                confidence=confidence,
                defaults=defaults,
                config=cfg,
                variants=vt,
                sort_by="term_kappa_before",
            )
            ranking_protocols.title = (
                f"Protocols (initial curve, noise rule) under one method configuration, "
                f"ranked by the K0 term (rows {_rows_text(scored_rows)})"
            )
            main_protocol = vt[ranking_protocols[0]["variant"]]["protocol"]
        else:
            counts = {}
            for v in vt.values():
                counts.setdefault(_canon(v["protocol"]), [v["protocol"], 0])[1] += 1
            main_protocol = max(counts.values(), key=lambda x: x[1])[0]
        ranking_methods = rank_variants(
            rows,
            method=method,
            rows_scored=scored_rows,
            weights=weights,
            floors=floors,
            confidence=confidence,
            defaults=defaults,
            protocol=main_protocol,
            variants=vt,
            bootstrap=bootstrap,
        )
        ranking_methods.title = (
            f"Method variants on the protocol {_canon(main_protocol)} (rows {_rows_text(scored_rows)})"
        )
    lead = next((t for t in (ranking_methods, ranking_full, ranking_clean) if len(t)), ranking_clean)
    best = lead[0]["variant"] if len(lead) else None

    tables, table_objs = {}, []

    def add_table(name, tab):
        tab.caption = f"{prov} · {tab.caption}" if tab.caption else prov
        paths = {"csv": out / "tables" / f"{name}.csv", "md": out / "tables" / f"{name}.md"}
        to_csv(tab, paths["csv"])
        to_markdown(tab, paths["md"])
        tables[name] = paths
        table_objs.append((name, tab))

    if len(ranking_methods):
        add_table("ranking_methods", ranking_methods)
    if len(ranking_protocols):
        add_table("ranking_protocols", ranking_protocols)
    if len(ranking_full):
        add_table("ranking_full", ranking_full)
    add_table("ranking_clean", ranking_clean)
    shown = [r["variant"] for r in lead][: max(1, top)]
    default_label = next((r["variant"] for r in ranking_clean if r["default"]), None)
    if default_label is not None and default_label not in shown:
        shown.append(default_label)
    for k, label in enumerate(shown, start=1):
        t1 = vt[label]["table1"]
        tag = " (best)" if label == best else ""
        tag += " (current defaults)" if label == default_label else ""
        t1.title = f"Table 1, variant {label}{tag}: ours vs. the paper"
        add_table(f"table1_{k}", t1)

    figures, fig_captions = {}, {}
    try:
        cap = f"{prov} · variants {', '.join(f'{i + 1}: {s}' for i, s in enumerate(shown[:top]))}"
        path = out / "figures" / "tradeoff.png"
        plot_calibration_tradeoff({s: vt[s]["table1"] for s in shown[:top]}, path, caption=cap)
        figures["tradeoff"], fig_captions["tradeoff"] = path, cap
    except ImportError as e:
        notes.append(f"figure tradeoff skipped: {e}")
    if replay_top > 0 and shown:
        hist = {}
        for label in [r["variant"] for r in lead][:replay_top]:
            try:
                h, rnotes = _replay_histories(vt[label]["rows"], surfaces=replay_surfaces)
            except (ImportError, ValueError, KeyError, TypeError) as e:
                notes.append(f"replay of {label} failed: {e}")
                continue
            notes.extend(rnotes)
            if any(h.values()):
                hist[label] = h
        if hist:
            n_runs = sum(len(v) for h in hist.values() for v in h.values())
            cap = (
                f"{prov} · {n_runs} runs replayed from the store (clean δ = 0.25, n = 100, "
                f"{replay_surfaces} surface(s) per variant and t); black stars: the paper at n = 20, 100"
            )
            path = out / "figures" / "convergence.png"
            try:
                plot_calibration_convergence(hist, path, caption=cap)
                figures["convergence"], fig_captions["convergence"] = path, cap
                notes.append(f"convergence: replayed {n_runs} run(s); stored K reproduced unless noted")
            except ImportError as e:
                notes.append(f"figure convergence skipped: {e}")
        else:
            notes.append("convergence figure skipped: no replayable clean n = 100 rows")

    with open(out / "meta.json", "w", encoding="utf-8") as fh:
        from meshlines._json import dumps  # strict JSON: NaN as null

        fh.write(
            dumps(
                {
                    k: (v if isinstance(v, (str, int, float, bool, list, dict, type(None))) else str(v))
                    for k, v in meta.items()
                },
                indent=2,
                sort_keys=True,
                default=str,
            )
        )

    title = f"Calibration of the reconstruction: {meta.get('study') or 'results'}"
    n_ok = sum(1 for r in rows if is_ok(r))
    intro = (
        f"{n_ok} ok trials of {len(rows)}; {len(vt)} variants. Score: weighted mean over the columns "
        "(K0, K', K'/K0, d·10², d % without t = 0, and the n = 20 → 100 change) of the mean squared error "
        "ln(max(ours, floor)/max(paper, floor)) (linear relative error for the changes); 0 is a perfect "
        "match, 0.01 about 10 % off on average. "
        f"Best variant: {best or '(none)'}."
    )
    e = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(title)}</title>",
        "<style>body{font:15px/1.45 system-ui,sans-serif;margin:2em auto;max-width:80em;padding:0 1em}"
        "h2{font-size:1.2em;border-bottom:1px solid #ddd}figure img{max-width:100%}.scroll{overflow-x:auto}"
        f"{TABLE_CSS}</style></head><body>",
        f"<h1>{e(title)}</h1>",
        f'<p class="provenance">{e(prov)}</p>',
        f"<p>{e(intro)}</p>",
    ]
    md = [f"# {title}", "", prov, "", intro, ""]
    for name, tab in table_objs:
        parts.append(f"<h2>{e(tab.title or name)}</h2>")
        parts.append('<div class="scroll">' + to_html(tab, table_id=f"table-{name}") + "</div>")
        md += [f"## {tab.title or name}", "", to_markdown(tab).rstrip("\n"), ""]
    for name, p in figures.items():
        if embed_images:
            src = "data:image/png;base64," + base64.b64encode(Path(p).read_bytes()).decode("ascii")
        else:
            src = Path(os.path.relpath(p, out)).as_posix()
        parts.append(
            f'<h2>Figure: {e(name)}</h2><figure><img src="{src}" alt="{e(name)}">'
            f"<figcaption>{e(fig_captions[name])}</figcaption></figure>"
        )
        rel = Path(os.path.relpath(p, out)).as_posix()
        md += [f"## Figure: {name}", "", f"![{name}]({rel})", "", f"*{fig_captions[name]}*", ""]
    if notes:
        parts.append("<h2>Notes</h2><ul>" + "".join(f"<li>{e(n)}</li>" for n in notes) + "</ul>")
        md += ["## Notes", ""] + [f"- {n}" for n in notes] + [""]
    parts.append("</body></html>")
    html_path, md_path = out / "index.html", out / "report.md"
    html_path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    md_path.write_text("\n".join(md), encoding="utf-8")
    return CalibrationReport(
        out,
        html_path,
        md_path,
        tables,
        figures,
        ranking_clean,
        ranking_full,
        ranking_methods,
        ranking_protocols,
        best,
        notes,
    )


# ------------------------------------------------------------------------------------------------------------
def main(argv=None):
    """``python -m meshlines.reports.calibration STORE [--out DIR] [--top K] [--no-replay]``."""
    import argparse
    import sys

    ap = argparse.ArgumentParser(
        prog="python -m meshlines.reports.calibration",
        description="Rank the variants of a calibration study against the paper's Table 1; write a report.",
    )
    ap.add_argument("store", help="results store (.sqlite) or CSV/JSON export of the calibration study")
    ap.add_argument("--out", default=None, help="report folder (default: <store>-report beside the store)")
    ap.add_argument("--top", type=int, default=5, help="leading variants shown (5)")
    ap.add_argument("--no-replay", action="store_true", help="no replayed runs for the convergence figure")
    ap.add_argument("--bootstrap", type=int, default=200, help="bootstrap resamples of the surfaces (200)")
    args = ap.parse_args(argv)
    store = Path(args.store)
    out = Path(args.out) if args.out else store.with_name(store.stem + "-report")
    rep = write_calibration_report(
        str(store), None, out, top=args.top, replay_top=0 if args.no_replay else 3, bootstrap=args.bootstrap
    )
    for name, tab in (
        ("methods", rep.ranking_methods),
        ("protocols (by K0)", rep.ranking_protocols),
        ("full", rep.ranking_full),
        ("clean rows 1-6", rep.ranking_clean),
    ):
        if not len(tab):
            continue
        sys.stdout.write(f"ranking ({name}):\n")
        for r in list(tab)[: args.top + 3]:
            flag = " [default]" if r["default"] else ""
            if tab is rep.ranking_protocols:
                sys.stdout.write(
                    f"  {r['rank']:2d}. K0 term {r['term_kappa_before']:.4f} (score "
                    f"{r['score']:.4f})  {r['variant']}{flag}\n"
                )
                continue
            ci = (
                f" [{r['score_lo']:.3f}, {r['score_hi']:.3f}] P(best) {r['p_best']:.2f}"
                if "p_best" in r
                else ""
            )
            sys.stdout.write(f"  {r['rank']:2d}. {r['score']:.4f}{ci}  {r['variant']}{flag}\n")
    sys.stdout.write(f"best: {rep.best}\nreport: {rep.html}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
