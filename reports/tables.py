"""Grouped summaries of a results table, and the Table 1 comparison with the paper.

Two closely related public functions share the statistics helpers of this file (a deliberate exception to
one-function-per-file, so that both use literally the same interval code):

* :func:`aggregate`: mean, standard deviation, count and t-interval per group and metric;
* :func:`table1_comparison`: our version of the published Table 1, side by side with the paper's numbers.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ._rows import get_field, group_key, is_ok, method_name, sort_key, to_float
from .paper import TABLE1_KEYS, paper_table1
from .table import Table

__all__ = ["aggregate", "table1_comparison", "TABLE1_FIELDS"]

#: Where :func:`table1_comparison` finds each logical field in a result row, as field specs (see
#: ``meshlines.reports._rows``): the first spec of each tuple that is present wins. Pass ``fields=`` to
#: override any of them.
TABLE1_FIELDS = {
    # the smoothing method's parameters
    "iterations": ("method_params.iterations", "method_params.max_iter", "max_iterations", "iterations"),
    "t": ("method_params.t", "t"),
    # the dataset's parameters (noise absent = 0)
    "delta": ("dataset_params.delta", "delta"),
    "parametric_noise": (
        "dataset_params.parametric_noise",
        "dataset_params.gamma_p",
        "parametric_noise",
        "gamma_p",
    ),
    "geometric_noise": (
        "dataset_params.geometric_noise",
        "dataset_params.gamma_g",
        "geometric_noise",
        "gamma_g",
    ),
    # metrics
    "K0": ("K0", "kappa_before"),
    "K": ("K", "kappa_after"),
    "hausdorff": ("hausdorff", "hausdorff_distance", "d"),
    # rows with equal pairing keys in two t-groups are the same surface (used for the d % interval)
    "pair": ("dataset_seed", "repetition"),
}

_DEFAULT_ZERO = ("parametric_noise", "geometric_noise")

#: Our Table 1 columns: (name, printed label, LaTeX label, paper column). The paper prints one ratio per row
#: (κ_g'/κ_g); our mean of per-surface ratios has no published counterpart (see _NO_PAPER).
_T1_METRICS = (
    ("kappa_before", "κ_g", r"$\kappa_g$", "kappa_before"),
    ("kappa_after", "κ_g'", r"$\kappa_g'$", "kappa_after"),
    ("ratio", "κ_g'/κ_g", r"$\kappa_g'/\kappa_g$", "ratio"),
    ("ratio_per_surface", "mean of per-surface K'/K0", r"$\overline{K'/K_0}$", "ratio"),
    ("hausdorff_x100", "d·10²", r"$d\cdot 10^2$", "hausdorff_x100"),
    ("hausdorff_percent", "d %", r"$d\,\%$", "hausdorff_percent"),
)
#: Our columns without a published counterpart: not flagged, and left off the printed table (the CSV has
#: them; ``<name>_paper`` there repeats the paper's one ratio for the figure's comparison).
_NO_PAPER = ("ratio_per_surface",)
_T1_KEY_LABELS = {
    "row": ("#", r"\#"),
    "iterations": ("n", r"$n$"),
    "t": ("t", r"$t$"),
    "delta": ("δ", r"$\delta$"),
    "parametric_noise": ("γp", r"$\gamma_p$"),
    "geometric_noise": ("γg", r"$\gamma_g$"),
    "n": ("N", r"$N$"),
}


# ------------------------------------------------------------------------------------------------------------
# statistics


def _tq(confidence, df):
    from scipy import stats

    return float(stats.t.ppf(0.5 + confidence / 2.0, df))


def _finite_sample(x):
    """The finite values of ``x`` as an array, and the (mean, sd, n, low, high) result when there are fewer
    than two (no interval), else None."""
    x = np.asarray([v for v in x if math.isfinite(v)], dtype=float)
    if x.size == 0:
        return x, (math.nan, math.nan, 0, math.nan, math.nan)
    if x.size == 1:
        return x, (float(x[0]), math.nan, 1, math.nan, math.nan)
    return x, None


def _mean_ci(x, confidence):
    """(mean, sd, n, low, high) of the finite values of ``x``; t-interval with n - 1 degrees of freedom."""
    x, short = _finite_sample(x)
    if short is not None:
        return short
    n, mean, sd = int(x.size), float(x.mean()), float(x.std(ddof=1))
    half = _tq(confidence, n - 1) * sd / math.sqrt(n)
    return mean, sd, n, mean - half, mean + half


#: Metrics that live in [0, 1] (line-set precision, recall, F1 and their kin): their intervals are percentile
#: bootstrap intervals, which stay inside the range, instead of t-intervals.
BOUNDED_METRICS = ("f1", "precision", "recall", "coverage", "fraction")


def _is_bounded(name):
    low = str(name).lower()
    return any(low == b or low.endswith("_" + b) or low.startswith(b + "_") or low.endswith("." + b)
               for b in BOUNDED_METRICS)  # fmt: skip


def _bootstrap_ci(x, confidence, *, lo=0.0, hi=1.0, resamples=4000, seed=0):
    """(mean, sd, n, low, high): the percentile bootstrap interval of the mean of ``x`` (seeded, so equal
    inputs give equal intervals), inside ``[lo, hi]``.

    Examples
    --------
    >>> m, sd, n, a, b = _bootstrap_ci([0.0, 1.0], 0.95)
    >>> (m, n, a, b)
    (0.5, 2, 0.0, 1.0)
    """
    x, short = _finite_sample(x)
    if short is not None:
        return short
    n, mean, sd = int(x.size), float(x.mean()), float(x.std(ddof=1))
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, n, size=(resamples, n))].mean(axis=1)
    a = (1.0 - confidence) / 2.0
    low, high = np.quantile(means, [a, 1.0 - a])
    return mean, sd, n, float(max(lo, low)), float(min(hi, high))


def _ratio_paired(num, den, confidence, scale=1.0):
    """scale·mean(num)/mean(den) over pairs, with a delta-method t-interval.

    The linearised values z_i = (num_i − r·den_i)/mean(den) have mean 0 and var(r̂) ≈ var(z)/n, so
    the returned "sd" is sd(z)·scale and the interval r ± t_{n−1}·sd/√n.
    """
    a = np.asarray(num, dtype=float)
    b = np.asarray(den, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    n = int(a.size)
    if n == 0 or b.mean() == 0:
        return math.nan, math.nan, n, math.nan, math.nan
    r = a.mean() / b.mean()
    if n == 1:
        return float(scale * r), math.nan, 1, math.nan, math.nan
    z = (a - r * b) / b.mean()
    sd = float(z.std(ddof=1)) * scale
    half = _tq(confidence, n - 1) * sd / math.sqrt(n)
    r *= scale
    return float(r), sd, n, float(r - half), float(r + half)


def _ratio_independent(num, den, confidence, scale=1.0):
    """scale·mean(num)/mean(den) of two independent samples; delta method, Welch-Satterthwaite df."""
    a = np.asarray([v for v in num if math.isfinite(v)], dtype=float)
    b = np.asarray([v for v in den if math.isfinite(v)], dtype=float)
    if a.size == 0 or b.size == 0 or b.mean() == 0:
        return math.nan, math.nan, int(a.size), math.nan, math.nan
    r = a.mean() / b.mean()
    if a.size < 2 or b.size < 2:
        return float(scale * r), math.nan, int(a.size), math.nan, math.nan
    va = a.var(ddof=1) / a.size / b.mean() ** 2
    vb = r**2 * b.var(ddof=1) / b.size / b.mean() ** 2
    se = math.sqrt(va + vb)
    if se == 0:
        df = float(min(a.size, b.size) - 1)
    else:
        df = (va + vb) ** 2 / (va**2 / (a.size - 1) + vb**2 / (b.size - 1))
    half = _tq(confidence, df) * se * scale
    sd = se * math.sqrt(a.size) * scale
    r *= scale
    return float(r), float(sd), int(a.size), float(r - half), float(r + half)


def _check_confidence(confidence):
    if isinstance(confidence, bool) or not isinstance(confidence, (int, float)) or not 0 < confidence < 1:
        raise ValueError(f"confidence: must lie in (0, 1), got {confidence!r}")
    return float(confidence)


def _fmt_conf(confidence):
    return f"{100 * confidence:g} %"


# ------------------------------------------------------------------------------------------------------------
# aggregate


def integer_digits(recs, metric, default, values=None):
    """Digits to print ``metric``'s means with: 0 when every mean of ``recs`` is a whole number (counts such
    as points, iterations, self-intersections), 1 when ``values`` (the raw trial values) are all whole
    numbers (means of counts), else ``default``."""
    vals = [to_float(r.get(f"{metric}_mean")) for r in recs]
    vals = [v for v in vals if math.isfinite(v)]
    if not vals:
        return default
    if all(float(v).is_integer() for v in vals):
        return 0
    raw = [v for v in (values or ()) if math.isfinite(v)]
    if raw and all(float(v).is_integer() for v in raw):
        return 1
    return default


def aggregate(
    rows: Iterable[dict[str, Any]],
    by: Sequence[str],
    metrics: Sequence[str],
    *,
    confidence: float = 0.95,
    fields: dict[str, Any] | None = None,
    status: str | None = "ok",
) -> Table:
    """Group result rows and summarise each metric by mean, sd, n and a t confidence interval.

    Parameters
    ----------
    rows : iterable of dict
        Tidy result rows (one per trial).
    by : sequence of str
        Logical fields that define a group, e.g. ``["method_id", "t"]``. Each is a field spec (a key, or a
        parameter name found in ``method_params`` / ``dataset_params`` / a config id); ``fields`` may map a
        name to another spec.
    metrics : sequence of str
        Metric fields to summarise, e.g. ``["K0", "K", "ratio", "hausdorff"]``. Missing, ``None`` and
        non-finite values are left out of that metric's statistics (its ``n`` says how many remained).
    confidence : float, optional
        Coverage of the interval, in (0, 1); default 0.95.
    fields : dict, optional
        ``{name: spec}`` overrides for the names in ``by`` and ``metrics``.
    status : str or None, optional
        Keep rows whose ``status`` is ``"ok"`` (or missing) only, the default; ``None`` keeps every row.

    Returns
    -------
    Table
        One row per group, sorted by the group values, with the ``by`` columns and for each metric ``m``:
        ``m_mean``, ``m_sd`` (ddof = 1), ``m_n``, ``m_ci_low``, ``m_ci_high``.

    Notes
    -----
    The interval is mean ± t_{(1+c)/2, n−1} · sd / √n (scipy.stats.t). With n = 1 the sd and interval are
    NaN; with n = 0 the mean is NaN too.

    Examples
    --------
    >>> rows = [{"t": 0.1, "K": 1.0}, {"t": 0.1, "K": 3.0}, {"t": 0.5, "K": 4.0}]
    >>> tab = aggregate(rows, ["t"], ["K"])
    >>> [(r["t"], r["K_mean"], r["K_n"]) for r in tab]
    [(0.1, 2.0, 2), (0.5, 4.0, 1)]
    >>> round(tab[0]["K_ci_high"], 4)  # 2 + t(0.975, 1) * sqrt(2) / sqrt(2)
    14.7062
    """
    confidence = _check_confidence(confidence)
    if isinstance(by, str):
        by = [by]
    if isinstance(metrics, str):
        metrics = [metrics]
    by, metrics = list(by), list(metrics)
    if not metrics:
        raise ValueError("metrics: give at least one metric name")
    fields = dict(fields or {})
    groups: dict[Any, list[dict[str, Any]]] = {}
    firsts: dict[Any, list[Any]] = {}
    for row in rows:
        if status is not None and not is_ok(row, ok=(status,) if isinstance(status, str) else tuple(status)):
            continue
        vals = [get_field(row, fields.get(b, b), None) for b in by]
        key = group_key(vals)
        groups.setdefault(key, []).append(row)
        firsts.setdefault(key, vals)
    out = []
    for key in sorted(groups, key=sort_key):
        grp = groups[key]
        rec = dict(zip(by, firsts[key], strict=True))
        for m in metrics:
            x = [to_float(get_field(r, fields.get(m, m), None)) for r in grp]
            fx = [v for v in x if math.isfinite(v)]
            if _is_bounded(m) and fx and 0.0 <= min(fx) and max(fx) <= 1.0:
                mean, sd, n, lo, hi = _bootstrap_ci(x, confidence)
            else:
                mean, sd, n, lo, hi = _mean_ci(x, confidence)
            rec.update({f"{m}_mean": mean, f"{m}_sd": sd, f"{m}_n": n, f"{m}_ci_low": lo, f"{m}_ci_high": hi})
        out.append(rec)
    columns = by + [f"{m}_{s}" for m in metrics for s in ("mean", "sd", "n", "ci_low", "ci_high")]
    display: list[dict[str, Any]] = [{"label": b, "key": b} for b in by]
    for m in metrics:
        display.append(
            {
                "label": f"{m} (mean ± {_fmt_conf(confidence)} CI)",
                "mean": f"{m}_mean",
                "ci": (f"{m}_ci_low", f"{m}_ci_high"),
                "digits": integer_digits(
                    out,
                    m,
                    4,
                    [to_float(get_field(r, fields.get(m, m), None)) for g in groups.values() for r in g],
                ),
            }
        )
        display.append({"label": f"n({m})", "key": f"{m}_n"})
    bounded = [m for m in metrics if _is_bounded(m)]
    return Table(
        out,
        columns=columns,
        title="Summary by " + ", ".join(by) if by else "Summary",
        caption=f"Mean ± half-width of the {_fmt_conf(confidence)} t-interval; sd with ddof = 1."
        + (
            f" {', '.join(bounded)}: percentile bootstrap interval (4000 resamples, seed 0) inside [0, 1]."
            if bounded
            else ""
        ),  # fmt: skip
        display=display,
    )


# ------------------------------------------------------------------------------------------------------------
# Table 1


def table1_comparison(
    rows: Iterable[dict[str, Any]],
    *,
    method: str | None = "lawonn2014",
    fields: dict[str, Any] | None = None,
    confidence: float = 0.95,
    rounding: float = 0.005,
    paper: Table | None = None,
) -> Table:
    """Our Table 1 from result rows, next to the published numbers, with a flag where they disagree.

    Parameters
    ----------
    rows : iterable of dict
        Tidy result rows of the Table 1 study, one per (surface, configuration). Each row needs, directly or
        in its parameters (see :data:`TABLE1_FIELDS` for the names looked up):

        * ``iterations`` (method parameter; the maximum number of iterations n), ``t`` (method parameter),
          ``delta`` (dataset parameter), ``parametric_noise`` and ``geometric_noise`` (dataset parameters;
          0 when absent);
        * the metrics ``K0`` (κ_g of the initial curve), ``K`` (κ_g' after smoothing) and ``hausdorff`` (d);
        * optionally ``status`` (rows not ``"ok"``: failed, timed out or skipped, are left out and counted in
          ``n_failed``) and ``dataset_seed`` or ``repetition`` (pairs the same surface across t for the d %
          interval).

        Rows of :func:`meshlines.studies.load_results` have all of these (``method.iterations``,
        ``method.t``, ``dataset.delta``, ... and the JSON ``method_params``/``dataset_params``).
    method : str or None, optional
        Keep rows of this registry method only (matched on the config id before ``[``); ``None`` keeps all.
    fields : dict, optional
        ``{logical name: field spec}`` overrides of :data:`TABLE1_FIELDS`, e.g. ``{"delta": "coeff_range"}``.
    confidence : float, optional
        Coverage of the intervals (default 0.95).
    rounding : float, optional
        Half a unit of the paper's last printed digit (0.005 for two decimals). A paper value is flagged when
        it lies outside our interval widened by this amount, i.e. when no value that prints as the paper's
        lies in the interval. Use 0 for the strict test.
    paper : Table, optional
        The published table (default :func:`~meshlines.reports.paper_table1`).

    Returns
    -------
    Table
        The paper's 15 rows in the paper's order, keyed by ``row``, ``iterations``, ``t``, ``delta``,
        ``parametric_noise``, ``geometric_noise``, with ``n`` (rows used) and ``n_failed``, and for each value
        column ``m`` in ``kappa_before``, ``kappa_after``, ``ratio``, ``ratio_per_surface``,
        ``hausdorff_x100``, ``hausdorff_percent``: ``m`` (our estimate), ``m_sd``, ``m_ci_low``,
        ``m_ci_high``, ``m_paper`` and ``m_outside`` (True/False, or None without an interval). A row that
        has no matching results keeps NaN estimates.

    Notes
    -----
    ``docs/method.md`` §3.1 and §4, per (n, t, δ, γp, γg) group of N surfaces:

    * κ_g = mean K0 and κ_g' = mean K, with t-intervals;
    * κ_g'/κ_g = mean K / mean K0, as the paper's column; its interval is the delta-method t-interval of a
      ratio of paired means. ``ratio_per_surface`` is the mean of the per-surface ratios K/K0 with a plain
      t-interval; the paper prints one ratio per row, not a per-surface mean, so this column is not flagged
      (``ratio_per_surface_outside`` is None), is left off the printed table, and its ``_paper`` column
      repeats the paper's κ_g'/κ_g (see the note on row 12 in §3.1);
    * d·10² = 100 · mean d;
    * d % = 100 · mean d(t) / mean d(t = 0), the reference being the t = 0 group with the same (n, δ, γp, γg).
      When both groups hold the same surfaces (equal, unique pairing keys) the interval is the paired delta
      method; otherwise the two means are treated as independent (Welch-Satterthwaite degrees of freedom).
      The t = 0 row is 100 with a zero-width interval.

    Examples
    --------
    >>> rows = [{"method_id": f"lawonn2014[iterations=20,t={t}]", "dataset_params": {"delta": 0.25},
    ...          "repetition": r, "K0": 20.0 + r / 10, "K": (20.0 + r / 10) * (t + 0.1),
    ...          "hausdorff": 0.01 * (2 - t)}
    ...         for t in (0.5, 0.0) for r in range(3)]
    >>> tab = table1_comparison(rows)
    >>> r1 = tab[0]
    >>> r1["n"], round(r1["kappa_before"], 6), round(r1["ratio"], 6), round(r1["hausdorff_percent"], 4)
    (3, 20.1, 0.6, 75.0)
    >>> r1["kappa_before_paper"], r1["kappa_before_outside"]
    (13.41, True)
    """
    confidence = _check_confidence(confidence)
    if not isinstance(rounding, (int, float)) or isinstance(rounding, bool) or rounding < 0:
        raise ValueError(f"rounding: must be a number >= 0, got {rounding!r}")
    spec = dict(TABLE1_FIELDS)
    if fields:
        unknown = set(fields) - set(spec)
        if unknown:
            raise ValueError(f"fields: unknown name(s) {sorted(unknown)}; known: {sorted(spec)}")
        spec.update(fields)
    paper = paper_table1() if paper is None else paper

    groups: dict[Any, Any] = {}
    failed: dict[Any, Any] = {}
    skipped = other = 0
    for row in rows:
        if method is not None and method_name(row) not in ("", method):
            other += 1
            continue
        key = []
        for k in TABLE1_KEYS:
            v = get_field(row, spec[k], None)
            if v is None and k in _DEFAULT_ZERO:
                v = 0.0
            key.append(to_float(v))
        if not all(math.isfinite(v) for v in key):
            skipped += 1
            continue
        key = group_key(key)
        if not is_ok(row):
            failed[key] = failed.get(key, 0) + 1
            continue
        groups.setdefault(key, []).append(row)

    def series(key, name):
        return [to_float(get_field(r, spec[name], None)) for r in groups.get(key, [])]

    def pairs(key):
        return [group_key([get_field(r, spec["pair"], None)]) for r in groups.get(key, [])]

    out = []
    used = set()
    for prow in paper:
        key = group_key([float(prow[k]) for k in TABLE1_KEYS])
        ref_key = key[:1] + (0.0,) + key[2:]
        used.add(key)
        K0, K, d = series(key, "K0"), series(key, "K"), series(key, "hausdorff")
        rec = {"row": prow["row"], **{k: prow[k] for k in TABLE1_KEYS}}
        rec["n"] = len(groups.get(key, []))
        rec["n_failed"] = failed.get(key, 0)
        est = {}
        est["kappa_before"] = _mean_ci(K0, confidence)
        est["kappa_after"] = _mean_ci(K, confidence)
        est["ratio"] = _ratio_paired(K, K0, confidence)
        per = [k / k0 if k0 > 0 else math.nan for k, k0 in zip(K, K0, strict=True)]
        est["ratio_per_surface"] = _mean_ci(per, confidence)
        m, sd, n, lo, hi = _mean_ci(d, confidence)
        est["hausdorff_x100"] = (100 * m, 100 * sd, n, 100 * lo, 100 * hi)
        if key == ref_key:
            dd = [v for v in d if math.isfinite(v)]
            ok = dd and np.mean(dd) > 0
            est["hausdorff_percent"] = (100.0, 0.0, len(dd), 100.0, 100.0) if ok else (math.nan,) * 5
        else:
            d0 = series(ref_key, "hausdorff")
            pk, pk0 = pairs(key), pairs(ref_key)
            if pk and len(set(pk)) == len(pk) and set(pk) == set(pk0) and len(set(pk0)) == len(pk0):
                ref = dict(zip(pk0, d0, strict=True))
                est["hausdorff_percent"] = _ratio_paired(d, [ref[p] for p in pk], confidence, scale=100.0)
            else:
                est["hausdorff_percent"] = _ratio_independent(d, d0, confidence, scale=100.0)
        for name, _, _, pcol in _T1_METRICS:
            m, sd, _, lo, hi = est[name]
            pv = float(prow[pcol])
            rec[name] = m
            rec[f"{name}_sd"] = sd
            rec[f"{name}_ci_low"] = lo
            rec[f"{name}_ci_high"] = hi
            rec[f"{name}_paper"] = pv
            if name in _NO_PAPER:
                rec[f"{name}_outside"] = None
            elif math.isfinite(lo) and math.isfinite(hi):
                rec[f"{name}_outside"] = bool(pv < lo - rounding or pv > hi + rounding)
            else:
                rec[f"{name}_outside"] = None
        out.append(rec)

    columns = ["row", *TABLE1_KEYS, "n", "n_failed"]
    for name, *_ in _T1_METRICS:
        columns += [
            name,
            f"{name}_sd",
            f"{name}_ci_low",
            f"{name}_ci_high",
            f"{name}_paper",
            f"{name}_outside",
        ]
    display: list[dict[str, Any]] = [
        {"label": _T1_KEY_LABELS[k][0], "latex": _T1_KEY_LABELS[k][1], "key": k}
        for k in ("row", *TABLE1_KEYS, "n")
    ]
    for name, label, latex, _ in _T1_METRICS:
        if name in _NO_PAPER:
            continue
        display.append(
            {
                "label": label,
                "latex": latex,
                "mean": name,
                "ci": (f"{name}_ci_low", f"{name}_ci_high"),
                "paper": f"{name}_paper",
                "flag": f"{name}_outside",
                "digits": 2,
            }
        )
    notes = []
    extra = sorted(set(groups) - used, key=sort_key)
    if extra:
        notes.append(
            f"{len(extra)} group(s) of results match no row of the paper's table: "
            + "; ".join(str(dict(zip(TABLE1_KEYS, k, strict=True))) for k in extra[:5])
        )
    if skipped:
        notes.append(f"{skipped} row(s) lacked n, t or δ and were left out.")
    if other:
        notes.append(f"{other} row(s) of other methods were left out.")
    n_fail = sum(failed.values())
    if n_fail:
        notes.append(f"{n_fail} failed trial(s) left out (column n_failed).")
    n_flag = sum(1 for r in out for name, *_ in _T1_METRICS if r[f"{name}_outside"])
    caption = (
        f"Ours: mean ± half-width of the {_fmt_conf(confidence)} t-interval over N surfaces; paper values "
        f"beside them, marked * where the paper's value (± {rounding:g} for its rounding) lies outside our "
        f"interval ({n_flag} cell(s)). κ_g'/κ_g = mean K'/mean K0 as in the paper, which prints this one ratio "
        f"per row; our mean of the per-surface ratios K'/K0 (no published counterpart) is in the CSV, column "
        f"ratio_per_surface. d % = 100·mean d(t)/mean d(t=0) within (n, δ, γp, γg)."
    )
    return Table(
        out,
        columns=columns,
        title="Table 1: ours vs. Lawonn et al. (2014)",
        caption=caption,
        display=display,
        notes=notes,
    )
