"""Does the paper's spline claim hold? The first finding of the ``spline-comparison`` report, in numbers.

Fig. 23 of the dissertation says "the spline curve is slightly closer to the initial curve, the novel
approach achieves more global smoothness". A fair test fixes the distance and compares smoothness: every
``lawonn2014`` trial is paired with the ``bspline_matched`` trial (the B-spline fitted to the same
Hausdorff distance) and the ``bspline_matched_mean`` trial (fitted to the same mean distance) of the same
problem, t, τ and n. :func:`claim_records` counts, per curve family, n and distance, the pairs where each
method is smoother (K'/K0 lower by more than :data:`TIE`), the ties, and the pairs the spline could not
match (those are reported, never averaged in); :func:`claim_paragraph` turns that into the report's first
finding; :func:`add_spline_findings` puts both into a report.
"""

from __future__ import annotations

import math

from ._rows import dataset_of, get_field, is_ok, method_name, to_float

__all__ = ["TIE", "claim_records", "claim_paragraph", "claim_table", "add_spline_findings"]

#: two K'/K0 values closer than this count as a tie
TIE = 0.02

_MEASURES = {"bspline_matched": "Hausdorff", "bspline_matched_mean": "mean"}
_HEIGHT_FIELDS = ("zigzag", "random5")


def _param(row, name):
    return to_float(get_field(row, (f"method_params.{name}",), None))


def _key(row):
    return (
        dataset_of(row),
        row.get("dataset_seed"),
        round(_param(row, "t"), 9),
        round(_param(row, "tau"), 9),
        int(_param(row, "iterations")) if math.isfinite(_param(row, "iterations")) else -1,
    )


def _matched(row):
    for name in ("match_matched", "match_converged"):
        v = to_float(row.get(name))
        if math.isfinite(v):
            return bool(v)
    return False


def _mean(vals):
    vals = [v for v in vals if math.isfinite(v)]
    return sum(vals) / len(vals) if vals else float("nan")


def claim_records(rows):
    """One record per (curve family, n, matched distance): counts and means over the paired trials.

    ``family`` is the dataset id; records for the aggregate families ``"height fields"`` (zigzag, random5)
    and ``"real meshes"`` (every other dataset) are added. Each record has ``pairs``, ``matched``,
    ``lawonn_wins``, ``spline_wins``, ``ties`` (matched pairs only), mean K'/K0 of both
    (``ratio_lawonn``, ``ratio_spline``) and their mean Hausdorff and mean distances (``H_*``, ``mean_*``)
    over the matched pairs, and ``lawonn_reasons`` (why the lawonn2014 runs stopped).
    """
    ok = [r for r in rows if is_ok(r)]
    smooth = {_key(r): r for r in ok if method_name(r) == "lawonn2014"}
    groups = {}
    for r in ok:
        measure = _MEASURES.get(method_name(r))
        if measure is None:
            continue
        ref = smooth.get(_key(r))
        if ref is None:
            continue
        ds, _, t, _, n = _key(r)
        fams = [ds, "height fields" if ds in _HEIGHT_FIELDS else "real meshes"]
        for fam in fams:
            groups.setdefault((fam, n, measure), []).append((ref, r))
    recs = []
    for (fam, n, measure), pairs in groups.items():
        m = [(a, b) for a, b in pairs if _matched(b)]
        ra = [to_float(a.get("ratio")) for a, _ in m]
        rb = [to_float(b.get("ratio")) for _, b in m]
        lw = sum(1 for x, y in zip(ra, rb, strict=True) if x < y - TIE)
        sw = sum(1 for x, y in zip(ra, rb, strict=True) if y < x - TIE)
        reasons = {}
        for a, _ in pairs:
            reasons[str(a.get("reason"))] = reasons.get(str(a.get("reason")), 0) + 1
        recs.append(
            {
                "family": fam,
                "n": n,
                "measure": measure,
                "pairs": len(pairs),
                "matched": len(m),
                "lawonn_wins": lw,
                "spline_wins": sw,
                "ties": len(m) - lw - sw,
                "ratio_lawonn": _mean(ra),
                "ratio_spline": _mean(rb),
                "H_lawonn": _mean([to_float(a.get("hausdorff")) for a, _ in m]),
                "H_spline": _mean([to_float(b.get("hausdorff")) for _, b in m]),
                "mean_lawonn": _mean([to_float(a.get("mean_distance")) for a, _ in m]),
                "mean_spline": _mean([to_float(b.get("mean_distance")) for _, b in m]),
                "lawonn_reasons": reasons,
            }
        )
    order = {"height fields": 0, "zigzag": 1, "random5": 2, "real meshes": 3}
    recs.sort(key=lambda r: (order.get(r["family"], 4), r["family"], r["n"], r["measure"] != "Hausdorff"))
    return recs


def _verdict(rec):
    if rec["matched"] == 0:
        return "untested (no matched pair)"
    if rec["lawonn_wins"] > rec["spline_wins"] + rec["ties"]:
        return "holds"
    if rec["spline_wins"] > rec["lawonn_wins"] + rec["ties"]:
        return "reversed"
    return "mixed"


def claim_table(recs):
    """Markdown lines of the records (the table behind the paragraph)."""
    head = (
        "| curves | n | matched on | pairs | matched | lawonn smoother | spline smoother | ties | K'/K0 lawonn | "
        "K'/K0 spline | H lawonn | H spline | mean d lawonn | mean d spline | claim |"
    )
    lines = [head, "|" + "---|" * 15]
    for r in recs:
        lines.append(
            f"| {r['family']} | {r['n']} | {r['measure']} | {r['pairs']} | {r['matched']} | {r['lawonn_wins']} | "
            f"{r['spline_wins']} | {r['ties']} | {r['ratio_lawonn']:.3f} | {r['ratio_spline']:.3f} | "
            f"{r['H_lawonn']:.4g} | {r['H_spline']:.4g} | {r['mean_lawonn']:.4g} | {r['mean_spline']:.4g} | "
            f"{_verdict(r)} |"
        )
    return lines


def claim_paragraph(recs):
    """The report's first finding: whether Fig. 23's claim holds, where, and where not, in numbers."""
    if not recs:
        return (
            "Paper's claim (Fig. 23: the spline slightly closer, lawonn2014 smoother): untested, no lawonn2014 "
            "trial has a matched B-spline trial of the same problem."
        )
    parts = []
    for fam in ("height fields", "real meshes"):
        for r in (x for x in recs if x["family"] == fam):
            parts.append(
                f"{fam}, n = {r['n']}, at matched {r['measure']} distance: lawonn2014 smoother in "
                f"{r['lawonn_wins']}, the spline in {r['spline_wins']}, {r['ties']} ties (|ΔK'/K0| ≤ {TIE}) of "
                f"{r['matched']} matched pairs ({r['pairs'] - r['matched']} of {r['pairs']} not matched, left "
                f"out); mean K'/K0 {r['ratio_lawonn']:.3f} vs {r['ratio_spline']:.3f}; mean distance "
                f"{r['mean_lawonn']:.3g} vs {r['mean_spline']:.3g}: {_verdict(r)}"
            )
    single = [x for x in recs if x["family"] not in ("height fields", "real meshes")]
    holds = sorted(
        {f"{x['family']} (n = {x['n']}, {x['measure']})" for x in single if _verdict(x) == "holds"}
    )
    fails = sorted(
        {
            f"{x['family']} (n = {x['n']}, {x['measure']})"
            for x in single
            if _verdict(x) in ("reversed", "mixed")
        }
    )
    text = (
        "Paper's claim (Fig. 23: the spline slightly closer to the initial curve, lawonn2014 smoother): "
        + ("; ".join(parts) + ".")
    )
    text += f" It holds for: {', '.join(holds) or 'none'}. It does not (spline smoother or mixed) for: "
    text += f"{', '.join(fails) or 'none'}."
    return text


def add_spline_findings(rows, ctx):
    """Put :func:`claim_paragraph` first among the report's findings and the records as table ``claim``."""
    recs = claim_records(rows)
    ctx.findings.insert(0, claim_paragraph(recs))
    if not recs:
        return
    from .table import Table

    display = [
        {"label": "curves", "key": "family"},
        {"label": "n", "key": "n"},
        {"label": "matched on", "key": "measure"},
        {"label": "pairs", "key": "pairs"},
        {"label": "matched", "key": "matched"},
        {"label": "lawonn2014 smoother", "key": "lawonn_wins"},
        {"label": "spline smoother", "key": "spline_wins"},
        {"label": "ties", "key": "ties"},
        {"label": "K'/K0 lawonn2014", "key": "ratio_lawonn", "digits": 3},
        {"label": "K'/K0 spline", "key": "ratio_spline", "digits": 3},
        {"label": "H lawonn2014", "key": "H_lawonn", "digits": 4},
        {"label": "H spline", "key": "H_spline", "digits": 4},
        {"label": "mean d lawonn2014", "key": "mean_lawonn", "digits": 4},
        {"label": "mean d spline", "key": "mean_spline", "digits": 4},
    ]
    plain = [{k: v for k, v in r.items() if k != "lawonn_reasons"} for r in recs]
    tab = Table(
        plain,
        title="The paper's claim at matched Hausdorff and mean distance (lawonn2014 at n = 20 and run to its "
        "stopping criteria)",
        display=display,
        caption=f"Pairs of the same problem, t, τ, n; only pairs the spline matched are counted and averaged; "
        f"ties: |ΔK'/K0| ≤ {TIE}.",
    )
    ctx.add_table("claim", tab, f"{sum(r['pairs'] for r in recs)} pairs")
