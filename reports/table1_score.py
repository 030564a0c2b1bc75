"""The Table 1 scorecard: does each row of our Table 1 reproduce the paper's, under stated tolerances?

Three tolerances, per row of Table 1 (``docs/method.md`` §4; the paper's values are
:func:`~meshlines.reports.paper_table1`):

* **K'/K0** (the paper's κ_g'/κ_g column; ours is mean K' / mean K0, as the paper defines it): within
  ± ``ratio_tol`` = 0.05 of the paper's value;
* **d** (mean Hausdorff distance to the initial curve): within a factor ``d_factor`` = 1.5 of the paper's,
  paper / 1.5 ≤ ours ≤ 1.5 · paper;
* **K0** (mean total curvature of the initial curve): within ``k0_rel`` = 5 % of the paper's.

A row *reproduces* the paper when it passes all three. Every bound is inclusive (a value exactly on it
passes; a relative slack of 1e-9 absorbs the rounding of the subtraction).

:func:`table1_verdicts` is pure: Table 1 comparison rows in (the records of
:func:`~meshlines.reports.table1_comparison`, or any dicts with the same keys), one verdict per row out.
:func:`scorecard_sentence` says the outcome in words, :func:`fold_summary` collects the fold counts of the
parametric-noise surfaces from the trial rows (metrics ``folded_faces`` and ``folded_near_curve`` of the
``cubic_polynomial`` dataset), :func:`fold_sentence` says them in words, and :func:`scorecard_table` builds
the report's per-row table.
"""

from __future__ import annotations

import math

from ._rows import get_field, group_key, is_ok, method_name, to_float
from .paper import TABLE1_KEYS
from .table import Table

__all__ = ["TOLERANCES", "table1_verdicts", "scorecard_sentence", "fold_summary", "fold_sentence",
           "scorecard_table", "structural_checks", "structural_sentence", "k0_spread",
           "k0_spread_sentence"]  # fmt: skip

#: The default tolerances: K'/K0 absolute, d as a factor, K0 relative.
TOLERANCES = {"ratio_tol": 0.05, "d_factor": 1.5, "k0_rel": 0.05}

#: (verdict name, printed name, our key, the paper's key) of the three scored quantities, in report order.
_SCORED = (
    ("K0", "K0", "kappa_before", "kappa_before_paper"),
    ("ratio", "K'/K0", "ratio", "ratio_paper"),
    ("d", "d", "hausdorff_x100", "hausdorff_x100_paper"),
)
_SLACK = 1e-9


def _check_tol(value, name, *, above):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    if not value > above:
        raise ValueError(f"{name}: must be > {above:g}, got {value!r}")
    return float(value)


def table1_verdicts(rows, *, ratio_tol=0.05, d_factor=1.5, k0_rel=0.05):
    """One verdict per Table 1 row: does it reproduce the paper's K0, K'/K0 and d within the tolerances?

    Parameters
    ----------
    rows : iterable of dict
        Table 1 comparison rows (:func:`~meshlines.reports.table1_comparison`), each with ``row`` (the
        paper's row number) and, ours beside the paper's, ``kappa_before`` / ``kappa_before_paper`` (K0),
        ``ratio`` / ``ratio_paper`` (K'/K0 = mean K' / mean K0) and ``hausdorff_x100`` /
        ``hausdorff_x100_paper`` (d·10²; any common unit works, d is scored by a factor). A NaN or missing
        value of ours (a row without trials) gives the verdict ``None`` for that quantity.
    ratio_tol : float, optional
        K'/K0 passes when ``|ours − paper| ≤ ratio_tol`` (default 0.05).
    d_factor : float, optional
        d passes when ``paper / d_factor ≤ ours ≤ paper · d_factor`` (default 1.5; must be > 1).
    k0_rel : float, optional
        K0 passes when ``|ours − paper| ≤ k0_rel · paper`` (default 0.05).

    Returns
    -------
    list of dict
        In input order, each with ``row``; for each quantity ``q`` in ``K0``, ``ratio``, ``d``: ``q`` (ours),
        ``q_paper`` and ``q_pass`` (True, False, or None without an estimate of ours); ``pass_all`` (True
        when all three pass, False when any fails, None when none fails but one is undecided); ``fails``
        (the printed names ``"K0"``, ``"K'/K0"``, ``"d"`` of the failed quantities, in that order).

    Raises
    ------
    ValueError
        A tolerance that is not a finite positive number (``d_factor`` must exceed 1), or a row without
        ``row`` or without one of the paper's values (naming the row and the key).

    Examples
    --------
    >>> v = table1_verdicts([{"row": 1, "kappa_before": 13.1, "kappa_before_paper": 13.41, "ratio": 0.54,
    ...                       "ratio_paper": 0.48, "hausdorff_x100": 1.23, "hausdorff_x100_paper": 0.82}])
    >>> v[0]["K0_pass"], v[0]["ratio_pass"], v[0]["d_pass"], v[0]["pass_all"], v[0]["fails"]
    (True, False, True, False, ["K'/K0"])
    """
    ratio_tol = _check_tol(ratio_tol, "ratio_tol", above=0.0)
    d_factor = _check_tol(d_factor, "d_factor", above=1.0)
    k0_rel = _check_tol(k0_rel, "k0_rel", above=0.0)
    out = []
    for i, r in enumerate(rows):
        if "row" not in r:
            raise ValueError(f"rows: row {i} has no 'row' (the paper's row number)")
        v = {"row": r["row"]}
        for name, _label, ours_key, paper_key in _SCORED:
            paper = to_float(r.get(paper_key))
            if not math.isfinite(paper):
                raise ValueError(f"rows: row {r['row']} has no paper value {paper_key!r}")
            ours = to_float(r.get(ours_key))
            v[name], v[f"{name}_paper"] = ours, paper
            if not math.isfinite(ours):
                ok = None
            elif name == "ratio":
                ok = abs(ours - paper) <= ratio_tol * (1 + _SLACK)
            elif name == "d":
                ok = paper / d_factor * (1 - _SLACK) <= ours <= paper * d_factor * (1 + _SLACK)
            else:
                ok = abs(ours - paper) <= k0_rel * abs(paper) * (1 + _SLACK)
            v[f"{name}_pass"] = ok
        flags = [v[f"{name}_pass"] for name, *_ in _SCORED]
        v["fails"] = [label for (_, label, *_), ok in zip(_SCORED, flags, strict=True) if ok is False]
        v["pass_all"] = False if v["fails"] else (None if None in flags else True)
        out.append(v)
    return out


def _row_list(nums):
    """'5, 6, 11–12' style text of row numbers (runs of three or more joined by an en dash)."""
    nums = sorted(int(n) for n in nums)
    parts, i = [], 0
    while i < len(nums):
        j = i
        while j + 1 < len(nums) and nums[j + 1] == nums[j] + 1:
            j += 1
        if j - i >= 2:
            parts.append(f"{nums[i]}–{nums[j]}")
        else:
            parts.extend(str(n) for n in nums[i : j + 1])
        i = j + 1
    return ", ".join(parts)


def _fmt(x, digits=2):
    return f"{x:.{digits}f}" if math.isfinite(x) else "–"


def scorecard_sentence(verdicts, *, ratio_tol=0.05, d_factor=1.5, k0_rel=0.05):
    """The scorecard in words: how many rows reproduce the paper, which fail, and on what.

    Parameters
    ----------
    verdicts : list of dict
        The output of :func:`table1_verdicts`.
    ratio_tol, d_factor, k0_rel : float, optional
        The tolerances the verdicts were made with (printed in the sentence).

    Returns
    -------
    str

    Examples
    --------
    >>> v = table1_verdicts([{"row": 1, "kappa_before": 13.1, "kappa_before_paper": 13.41, "ratio": 0.54,
    ...                       "ratio_paper": 0.48, "hausdorff_x100": 1.23, "hausdorff_x100_paper": 0.82}])
    >>> print(scorecard_sentence(v))  # doctest: +NORMALIZE_WHITESPACE
    Scorecard: 0 of 1 Table 1 rows reproduce the paper under all three tolerances (K'/K0 within ±0.05 of
    the paper's, d within a factor 1.5, K0 within 5 %); K'/K0 passes in 0, d in 1, K0 in 1. Failing: row
    1 on K'/K0 (0.54 vs 0.48).
    """
    n = len(verdicts)
    n_all = sum(1 for v in verdicts if v["pass_all"] is True)
    count = {name: sum(1 for v in verdicts if v[f"{name}_pass"] is True) for name, *_ in _SCORED}
    text = (
        f"Scorecard: {n_all} of {n} Table 1 rows reproduce the paper under all three tolerances (K'/K0 "
        f"within ±{ratio_tol:g} of the paper's, d within a factor {d_factor:g}, K0 within "
        f"{100 * k0_rel:g} %)"
    )
    passing = [v["row"] for v in verdicts if v["pass_all"] is True]
    if passing and n_all < n:
        text += f": row{'s' if len(passing) > 1 else ''} {_row_list(passing)}"
    text += f"; K'/K0 passes in {count['ratio']}, d in {count['d']}, K0 in {count['K0']}."
    failing = []
    for v in verdicts:
        if not v["fails"]:
            continue
        what = []
        for name, label, *_ in _SCORED:
            if v[f"{name}_pass"] is False:
                digits = 1 if name == "K0" else 2
                what.append(f"{label} ({_fmt(v[name], digits)} vs {_fmt(v[f'{name}_paper'], digits)})")
        failing.append(f"row {v['row']} on {', '.join(what)}")
    if failing:
        text += " Failing: " + "; ".join(failing) + "."
    undecided = [v["row"] for v in verdicts if v["pass_all"] is None]
    if undecided:
        text += (
            f" Without trials (not scored): row{'s' if len(undecided) > 1 else ''} {_row_list(undecided)}."
        )
    return text


# ------------------------------------------------------------------------------------------------------------
# folded meshes


def _table1_key(row, spec):
    key = []
    for k in TABLE1_KEYS:
        v = get_field(row, spec[k], None)
        if v is None and k in ("parametric_noise", "geometric_noise"):
            v = 0.0
        key.append(to_float(v))
    return group_key(key) if all(math.isfinite(v) for v in key) else None


def _surface_id(row, key):
    params = get_field(row, ("dataset_params",), None)
    seed = row.get("dataset_seed")
    if seed is not None:
        return (str(row.get("dataset_generator", "")), str(params), seed)
    return (key[1:], row.get("repetition"))  # no seed: the same repetition of one setting is one surface


def fold_summary(trial_rows, paper_rows, *, method="lawonn2014", fields=None):
    """Fold counts per Table 1 row and per set of shared surfaces, from the trials' metrics.

    Parameters
    ----------
    trial_rows : iterable of dict
        The study's result rows (one per trial), with the metrics ``folded_faces`` (faces of the surface
        turned over in the (x, y) parameter plane by the parametric noise) and ``folded_near_curve`` (those
        within two rings of the initial curve), as the ``cubic_polynomial`` dataset records them.
    paper_rows : iterable of dict
        The paper's rows (``row`` and the keys ``iterations``, ``t``, ``delta``, ``parametric_noise``,
        ``geometric_noise``), e.g. :func:`~meshlines.reports.paper_table1` or the Table 1 comparison.
    method : str or None, optional
        Keep the trials of this method only, as :func:`~meshlines.reports.table1_comparison` does.
    fields : dict, optional
        Field overrides, as for :func:`~meshlines.reports.table1_comparison`.

    Returns
    -------
    dict
        ``{"by_row": {row: {"surfaces", "recorded", "folded_mean", "folded_max", "near_surfaces",
        "near_mean"}}, "groups": [{"rows", "surfaces", "recorded", "folded_surfaces", "folded_mean",
        "folded_min", "folded_max", "near_surfaces", "near_mean"}]}``; ``recorded`` counts the surfaces that
        have the metrics (older stores lack them; the means are then NaN). A surface shared by several rows
        (every t of one setting, and n = 20 and 100 on the clean surfaces) is counted once in ``groups``.
    """
    from .tables import TABLE1_FIELDS

    spec = dict(TABLE1_FIELDS)
    spec.update(fields or {})
    by_key = {group_key([float(p[k]) for k in TABLE1_KEYS]): int(p["row"]) for p in paper_rows}
    per_row = {r: [] for r in by_key.values()}
    surfaces = {}
    for t in trial_rows:
        if not is_ok(t) or (method is not None and method_name(t) not in ("", method)):
            continue
        key = _table1_key(t, spec)
        row = by_key.get(key)
        if row is None:
            continue
        f, c = to_float(t.get("folded_faces")), to_float(t.get("folded_near_curve"))
        per_row[row].append((f, c))
        s = surfaces.setdefault(_surface_id(t, key), {"rows": set(), "counts": (f, c)})
        s["rows"].add(row)

    def stats(counts):
        rec = [(f, c) for f, c in counts if math.isfinite(f) and math.isfinite(c)]
        f = [a for a, _ in rec]
        c = [b for _, b in rec]
        return {
            "surfaces": len(counts),
            "recorded": len(rec),
            "folded_surfaces": sum(1 for a in f if a > 0),
            "folded_mean": sum(f) / len(f) if f else math.nan,
            "folded_min": min(f) if f else math.nan,
            "folded_max": max(f) if f else math.nan,
            "near_surfaces": sum(1 for b in c if b > 0),
            "near_mean": sum(c) / len(c) if c else math.nan,
        }

    by_row = {r: stats(v) for r, v in per_row.items()}
    grouped = {}
    for s in surfaces.values():
        grouped.setdefault(tuple(sorted(s["rows"])), []).append(s["counts"])
    groups = [{"rows": list(rows), **stats(v)} for rows, v in sorted(grouped.items())]
    return {"by_row": by_row, "groups": groups}


def fold_sentence(summary, *, rings=2):
    """The fold counts in words (see :func:`fold_summary`); says that the surfaces are kept as generated.

    Examples
    --------
    >>> s = {"by_row": {}, "groups": [
    ...     {"rows": [1, 2], "surfaces": 3, "recorded": 3, "folded_surfaces": 0, "folded_mean": 0.0,
    ...      "folded_min": 0, "folded_max": 0, "near_surfaces": 0, "near_mean": 0.0},
    ...     {"rows": [13, 14, 15], "surfaces": 3, "recorded": 3, "folded_surfaces": 3, "folded_mean": 14.0,
    ...      "folded_min": 9, "folded_max": 20, "near_surfaces": 2, "near_mean": 1.7}]}
    >>> print(fold_sentence(s))  # doctest: +NORMALIZE_WHITESPACE
    Folded meshes: the parametric noise turns triangles over in the (x, y) parameter plane on 3 of 3
    surfaces of rows 13–15 (14.0 per surface, 9–20), on 2 of them at least one within 2 rings of the
    initial curve (1.7 per surface); none on the 3 surfaces of rows 1, 2. The surfaces are kept as
    generated, folds included, as the paper's protocol may have had them (columns 'folded' and 'near
    curve' of the scorecard; metrics folded_faces and folded_near_curve of each trial).
    """
    groups = summary["groups"]
    if not groups:
        return "Folded meshes: no trial matches a Table 1 row."
    if not any(g["recorded"] for g in groups):
        return (
            "Folded meshes: not recorded in these results (the metrics folded_faces and folded_near_curve "
            "of the cubic_polynomial dataset; rerun the study with a current definition to record them)."
        )
    folded, clean, parts = [], [], []
    for g in groups:
        (folded if g["folded_surfaces"] else clean).append(g)
    for g in folded:
        parts.append(
            f"on {g['folded_surfaces']} of {g['recorded']} surfaces of rows {_row_list(g['rows'])} "
            f"({g['folded_mean']:.1f} per surface, {g['folded_min']:g}–{g['folded_max']:g}), on "
            f"{g['near_surfaces']} of them at least one within {rings} rings of the initial curve "
            f"({g['near_mean']:.1f} per surface)"
        )
    if folded:
        text = "Folded meshes: the parametric noise turns triangles over in the (x, y) parameter plane " + (
            "; ".join(parts)
        )
    else:
        text = "Folded meshes: no triangle is turned over in the (x, y) parameter plane"
    if clean:
        n_clean = sum(g["recorded"] for g in clean)
        rows = sorted(r for g in clean for r in g["rows"])
        text += f"{';' if folded else ''} none on the {n_clean} surfaces of rows {_row_list(rows)}"
    missing = sum(g["surfaces"] - g["recorded"] for g in groups)
    if missing:
        text += f" ({missing} surface(s) without the counts)"
    text += "."
    if folded:
        text += (
            " The surfaces are kept as generated, folds included, as the paper's protocol may have had them "
            "(columns 'folded' and 'near curve' of the scorecard; metrics folded_faces and folded_near_curve "
            "of each trial)."
        )
    return text


# ------------------------------------------------------------------------------------------------------------
# the report's table


#: Tolerances of the structural checks: rows 2 and 3 "nearly identical" (K' within 3 %), rows 1 and 4
#: "identical" (K' and d within 0.5 %, the paper's printed 6.47 / 6.48 differ by 0.15 %).
STRUCTURE_TOLERANCES = {"rows_2_3": 0.03, "rows_1_4": 0.005}


def _by_row(comparison):
    return {int(r["row"]): r for r in getattr(comparison, "rows", comparison) if (r.get("n") or 0) > 0}


def structural_checks(comparison, *, paper=False):
    """The four structural properties of the paper's Table 1, checked on ours (or on the paper's own values).

    Parameters
    ----------
    comparison : Table or list of dict
        Table 1 comparison rows (:func:`~meshlines.reports.table1_comparison`): ``row``, ``n``, ``t``,
        ``kappa_after``, ``ratio``, ``hausdorff_x100`` and their ``_paper`` values.
    paper : bool, optional
        Check the paper's printed values instead of ours (they pass all four; a test guards that).

    Returns
    -------
    list of dict
        One per check, each with ``name``, ``text`` (what is checked), ``value`` (the measured figure, in
        words) and ``pass`` (True, False, or None when a row it needs has no trials):

        * ``rows_2_3``: rows 2 and 3 (n = 20, t = 0.1 and t = 0) end with K' within 3 % of each other;
        * ``rows_1_4``: rows 1 and 4 (t = 0.5, n = 20 and 100) end with the same K' and d (within 0.5 %);
        * ``below_half``: every t = 0.5 row ends with K'/K0 below 0.5;
        * ``noise_d``: d at t = 0.5 with parametric (row 7) and with geometric noise (row 10) is below the
          clean d (row 4).
    """
    rows = _by_row(comparison)
    sfx = "_paper" if paper else ""

    def val(r, key):
        return to_float(rows[r].get(key + sfx)) if r in rows else math.nan

    out = []
    k2, k3 = val(2, "kappa_after"), val(3, "kappa_after")
    rel = abs(k2 - k3) / max(abs(k2 + k3) / 2, 1e-300)
    out.append(dict(name="rows_2_3", text="rows 2 and 3 end with K' within 3 % of each other",
                    value=f"K' {k2:.2f} / {k3:.2f} ({100 * rel:.1f} %)",
                    ok=rel <= STRUCTURE_TOLERANCES["rows_2_3"] if math.isfinite(rel) else None))  # fmt: skip
    k1, k4, d1, d4 = (
        val(1, "kappa_after"),
        val(4, "kappa_after"),
        val(1, "hausdorff_x100"),
        val(4, "hausdorff_x100"),
    )
    rk = abs(k1 - k4) / max(abs(k1 + k4) / 2, 1e-300)
    rd = abs(d1 - d4) / max(abs(d1 + d4) / 2, 1e-300)
    worst = max(rk, rd)
    out.append(dict(name="rows_1_4", text="rows 1 and 4 end with the same K' and d",
                    value=f"K' {k1:.2f} / {k4:.2f}, d·10² {d1:.2f} / {d4:.2f}",
                    ok=worst <= STRUCTURE_TOLERANCES["rows_1_4"] if math.isfinite(worst) else None))  # fmt: skip
    half = [r for r in sorted(rows) if abs(to_float(rows[r].get("t")) - 0.5) < 1e-12]
    ratios = [val(r, "ratio") for r in half]
    fin = [x for x in ratios if math.isfinite(x)]
    out.append(dict(name="below_half", text="every t = 0.5 row ends below K'/K0 = 0.5",
                    value="K'/K0 " + ", ".join(f"{x:.3f}" for x in ratios),
                    ok=(all(x < 0.5 for x in fin) if fin else None)))  # fmt: skip
    d7, d10 = val(7, "hausdorff_x100"), val(10, "hausdorff_x100")
    known = [x for x in (d7, d10) if math.isfinite(x)]
    ok = all(x < d4 for x in known) if known and math.isfinite(d4) else None
    out.append(dict(name="noise_d", text="d at t = 0.5 with either noise (rows 7, 10) is below the clean d (row 4)",
                    value=f"d·10² {d7:.2f} (γp), {d10:.2f} (γg) against {d4:.2f} clean", ok=ok))  # fmt: skip
    for c in out:
        c["pass"] = c.pop("ok")
    return out


def structural_sentence(checks):
    """The structural checks in one sentence (which hold, which fail, with the figures)."""
    held = [c for c in checks if c["pass"] is True]
    failed = [c for c in checks if c["pass"] is False]
    parts = [f"Structural checks of the paper's Table 1: {len(held)} of {len(checks)} hold on ours."]
    if held:
        parts.append("Holding: " + "; ".join(f"{c['text']} ({c['value']})" for c in held) + ".")
    if failed:
        parts.append("Failing: " + "; ".join(f"{c['text']} ({c['value']})" for c in failed) + ".")
    return " ".join(parts)


#: Noise settings of Table 1 whose rows share a protocol (their K0 are means of independent surfaces).
_K0_GROUPS = {"clean, δ = 0.25": (1, 2, 3, 4, 5, 6), "γp = 0.01": (7, 8, 9), "γg = 0.01": (10, 11, 12),
              "δ = 0.75, γp = 0.02, γg = 0.03": (13, 14, 15)}  # fmt: skip


def k0_spread(comparison, *, n_paper=50):
    """Is the spread of the paper's K0 row means within a noise setting plausible under our per-surface sd?

    The rows of one setting use independent draws of ``n_paper`` surfaces, so their K0 means scatter with the
    standard error sd/√n. With our per-surface sd (pooled over the setting's rows) the paper's row means give
    χ² = Σ (m_i − m̄)² / (sd²/n) with (rows − 1) degrees of freedom; a tiny p-value says the paper's K0 varies
    from surface to surface far more than ours, i.e. the protocol differs (``docs/reconstruction.md``, H4).

    Returns
    -------
    list of dict
        One per setting with rows of ours: ``setting``, ``rows``, ``sd`` (ours, pooled), ``paper_means``,
        ``chi2``, ``dof``, ``p`` and ``implied_sd`` (the per-surface sd that would make the paper's spread
        typical: the sample sd of its row means times √n).
    """
    from scipy.stats import chi2 as _chi2

    rows = _by_row(comparison)
    out = []
    for name, rr in _K0_GROUPS.items():
        have = [r for r in rr if r in rows and math.isfinite(to_float(rows[r].get("kappa_before_sd")))]
        if len(have) < 2:
            continue
        ns = [int(rows[r]["n"]) for r in have]
        var = sum((n - 1) * to_float(rows[r]["kappa_before_sd"]) ** 2 for r, n in zip(have, ns)) / max(
            sum(ns) - len(ns), 1
        )
        sd = math.sqrt(var)
        pm = [to_float(rows[r]["kappa_before_paper"]) for r in rr]
        mbar = sum(pm) / len(pm)
        ss = sum((m - mbar) ** 2 for m in pm)
        chi2 = ss / (var / n_paper) if var > 0 else math.inf
        dof = len(pm) - 1
        out.append(dict(setting=name, rows=rr, sd=sd, paper_means=pm, chi2=chi2, dof=dof,
                        p=float(_chi2.sf(chi2, dof)), implied_sd=math.sqrt(ss / dof) * math.sqrt(n_paper)))  # fmt: skip
    return out


def k0_spread_sentence(spread):
    """The K0 spread test in one sentence."""
    if not spread:
        return ""
    cells = [f"{s['setting']}: paper's row means {', '.join(f'{m:.2f}' for m in s['paper_means'])}, our sd "
             f"{s['sd']:.2f} per surface, p = {s['p']:.1g} (the paper's spread implies an sd of "
             f"{s['implied_sd']:.1f})" for s in spread]  # fmt: skip
    return (
        "Spread of K0 between rows of one noise setting (each row a mean of 50 independent surfaces; χ² test "
        "of the paper's row means under our per-surface sd): " + "; ".join(cells) + "."
    )


def scorecard_table(comparison, trial_rows=(), *, method="lawonn2014", fields=None, tolerances=None):
    """The per-row scorecard as a :class:`~meshlines.reports.Table`: ours vs. the paper, pass/fail each.

    Parameters
    ----------
    comparison : Table or list of dict
        The Table 1 comparison (:func:`~meshlines.reports.table1_comparison`).
    trial_rows : iterable of dict, optional
        The trials, for the fold columns (see :func:`fold_summary`).
    method, fields : optional
        As for :func:`fold_summary`.
    tolerances : dict, optional
        Overrides of :data:`TOLERANCES`.

    Returns
    -------
    Table
        Columns ``row``, the keys, ``n``; ``K0``, ``K0_paper``, ``K0_pass``, ``ratio``, ``ratio_paper``,
        ``ratio_pass``, ``d_x100``, ``d_x100_paper``, ``d_pass``, ``d_percent``, ``d_percent_paper``,
        ``folded_mean``, ``near_surfaces``, ``pass_all``, ``fails``. Its ``sentence`` attribute holds
        :func:`scorecard_sentence` and ``fold_text`` :func:`fold_sentence`.
    """
    tol = dict(TOLERANCES)
    if tolerances:
        unknown = set(tolerances) - set(tol)
        if unknown:
            raise ValueError(f"tolerances: unknown name(s) {sorted(unknown)}; known: {sorted(tol)}")
        tol.update(tolerances)
    recs = list(getattr(comparison, "rows", comparison))
    verdicts = table1_verdicts(recs, **tol)
    folds = fold_summary(trial_rows, recs, method=method, fields=fields)

    def word(ok):
        return "" if ok is None else ("pass" if ok else "FAIL")

    rows = []
    for r, v in zip(recs, verdicts, strict=True):
        f = folds["by_row"].get(int(r["row"]), {})
        rec = {"row": r["row"], **{k: r.get(k) for k in TABLE1_KEYS}, "n": r.get("n")}
        rec.update(
            K0=v["K0"], K0_paper=v["K0_paper"], K0_pass=v["K0_pass"],
            ratio=v["ratio"], ratio_paper=v["ratio_paper"], ratio_pass=v["ratio_pass"],
            d_x100=v["d"], d_x100_paper=v["d_paper"], d_pass=v["d_pass"],
            d_percent=to_float(r.get("hausdorff_percent")),
            d_percent_paper=to_float(r.get("hausdorff_percent_paper")),
            folded_mean=f.get("folded_mean", math.nan),
            near_surfaces=f.get("near_surfaces") if f.get("recorded") else None,
            pass_all=v["pass_all"], fails=" ".join(v["fails"]),
        )  # fmt: skip
        for name in ("K0", "ratio", "d"):
            rec[f"_{name}_word"] = word(v[f"{name}_pass"])
        rec["_all_word"] = word(v["pass_all"])
        rec["_near_text"] = f"{f['near_surfaces']}/{f['recorded']}" if f.get("recorded") else ""
        rows.append(rec)
    columns = ["row", *TABLE1_KEYS, "n", "K0", "K0_paper", "K0_pass", "ratio", "ratio_paper", "ratio_pass",
               "d_x100", "d_x100_paper", "d_pass", "d_percent", "d_percent_paper", "folded_mean",
               "near_surfaces", "pass_all", "fails"]  # fmt: skip
    ratio_tol, d_factor, k0_rel = tol["ratio_tol"], tol["d_factor"], tol["k0_rel"]
    display = [
        {"label": "#", "key": "row"},
        {"label": "n", "key": "iterations"},
        {"label": "t", "key": "t"},
        {"label": "δ", "latex": r"$\delta$", "key": "delta"},
        {"label": "γp", "latex": r"$\gamma_p$", "key": "parametric_noise"},
        {"label": "γg", "latex": r"$\gamma_g$", "key": "geometric_noise"},
        {"label": "N", "key": "n"},
        {"label": "K0", "latex": r"$K_0$", "mean": "K0", "digits": 2},
        {"label": "K0 paper", "latex": r"$K_0$ paper", "mean": "K0_paper", "digits": 2},
        {"label": f"K0 ±{100 * k0_rel:g} %", "latex": rf"$K_0$ $\pm{100 * k0_rel:g}\,\%$",
         "key": "_K0_word"},
        {"label": "K'/K0", "latex": r"$K'/K_0$", "mean": "ratio", "digits": 2},
        {"label": "K'/K0 paper", "latex": r"$K'/K_0$ paper", "mean": "ratio_paper", "digits": 2},
        {"label": f"K'/K0 ±{ratio_tol:g}", "latex": rf"$K'/K_0$ $\pm{ratio_tol:g}$", "key": "_ratio_word"},
        {"label": "d·10²", "latex": r"$d\cdot 10^2$", "mean": "d_x100", "digits": 2},
        {"label": "d·10² paper", "latex": r"$d\cdot 10^2$ paper", "mean": "d_x100_paper", "digits": 2},
        {"label": f"d ×÷{d_factor:g}", "latex": rf"$d$ $\times\div{d_factor:g}$", "key": "_d_word"},
        {"label": "d %", "latex": r"$d\,\%$", "mean": "d_percent", "digits": 1},
        {"label": "d % paper", "latex": r"$d\,\%$ paper", "mean": "d_percent_paper", "digits": 1},
        {"label": "folded", "mean": "folded_mean", "digits": 1},
        {"label": "near curve", "key": "_near_text"},
        {"label": "all three", "key": "_all_word"},
    ]  # fmt: skip
    sentence = scorecard_sentence(verdicts, **tol)
    fold_text = fold_sentence(folds)
    caption = (
        f"Ours beside the paper's value per Table 1 row, and whether each lies within its tolerance: K0 within "
        f"{100 * k0_rel:g} % of the paper's, K'/K0 (= mean K'/mean K0, the paper's κ_g'/κ_g) within "
        f"±{ratio_tol:g}, d within a factor {d_factor:g} (bounds inclusive); 'all three' = the row "
        f"reproduces the paper. d % (not scored) = 100·mean d(t)/mean d(t=0). 'folded' = mean number of "
        f"faces per surface turned over in the (x, y) parameter plane by the parametric noise; 'near curve' "
        f"= surfaces with at least one of them within two rings of the initial curve, of N."
    )
    tab = Table(rows, columns=columns, title="Table 1 scorecard", caption=caption, display=display)
    tab.sentence = sentence
    tab.fold_text = fold_text
    tab.structure = structural_checks(recs)
    tab.structure_text = structural_sentence(tab.structure)
    tab.spread = k0_spread(recs)
    tab.spread_text = k0_spread_sentence(tab.spread)
    tab.verdicts = verdicts
    tab.folds = folds
    return tab
