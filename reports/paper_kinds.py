"""Report kinds of the paper's experiments: what ``write_report(..., kind=...)`` adds for each built-in study.

=====================  ==================================================================================
kind                   tables, figures and renders (renders need ``mesh_for_render="replay"``, the CLI's
                       default, and the ``render`` extra)
=====================  ==================================================================================
``convergence``        Fig. 18: final K'/K0 and distance per (mesh, τ, t, n); K/K0 and the distance to the
                       initial curve per iteration in panels (mesh × τ); a t × column render grid as in
                       the figure (original n = 20, subdivided n = 75 at τ = 10 % and 5 %; t = 0 at τ = 0)
``robustness``         Figs. 19/20: per noise setting (group) K0, K', K'/K0, d with intervals; means by
                       group; K/K0 per iteration; one render per group (its first surface)
``benchmark-meshes``   Fig. 21: per dataset and t; K'/K0 and d (in mean edge lengths) against t; a dataset
                       × t render grid
``anatomical``         Fig. 22: as ``benchmark-meshes``, for the anatomical surfaces
``spline-comparison``  Fig. 23: K'/K0 vs. Hausdorff distance of every configuration per curve family
                       (Pareto plots); lawonn2014 against the B-spline matched to its distance, paired per
                       surface; a render of initial (red), lawonn2014 (green) and matched spline (blue)
``gallery``            the t × n grid of renders on one surface (``gallery.png`` + ``gallery.html``) and
                       its table
``feature-lines``      line metrics by method, surface, resolution and noise; timing; a method × mesh
                       drawing gallery, hidden lines removed, PNG and SVG
                       (:mod:`meshlines.reports.lines_report`)
=====================  ==================================================================================

Every kind also lists the trials that did not run (skipped with the reason, e.g. a missing shared mesh, or
failed). Renders rebuild the stored datasets from their generator, parameters and seed, rerun the stored
method configurations (the full parameters recorded with each trial) and check that K matches the store.

:func:`detect_kind` maps a study name to its kind (``meshlines report`` uses it when ``--kind auto``).
"""

from __future__ import annotations

import importlib
import json
import math
from dataclasses import dataclass, field

from ._rows import dataset_of, get_field, is_ok, method_name, method_of, to_float

__all__ = ["PAPER_KINDS", "detect_kind", "ReportContext", "build_sections"]

#: The report kinds of the built-in paper studies, named like the studies.
PAPER_KINDS = (
    "convergence",
    "robustness",
    "benchmark-meshes",
    "anatomical",
    "spline-comparison",
    "gallery",
    "feature-lines",
    "geodesic",
)


def _norm(text):
    return "".join(ch for ch in str(text).lower() if ch.isalnum())


def detect_kind(study):
    """The paper report kind whose name the study name contains (ignoring case, ``-``, ``_`` and ``.``),
    or ``None``.

    Examples
    --------
    >>> detect_kind("spline-comparison"), detect_kind("convergence_tiny"), detect_kind("table1")
    ('spline-comparison', 'convergence', None)
    """
    key = _norm(study or "")
    for kind in sorted(PAPER_KINDS, key=len, reverse=True):
        if _norm(kind) in key:
            return kind
    return None


@dataclass
class ReportContext:
    """What a section builder needs from :func:`~meshlines.reports.write_report`.

    ``add_table(name, table, what)`` and ``add_figure(name, fn, *args, what=..., **kw)`` write and register a
    table or figure with the provenance line (study, seed, versions) followed by ``what`` as its caption;
    ``param_summary(rows)`` describes the varied and fixed parameters of rows; ``renders`` says whether to
    rebuild surfaces and render.
    """

    add_table: object
    add_figure: object
    param_summary: object
    notes: list
    meta: dict
    confidence: float = 0.95
    renders: bool = False
    replay_limit: int = 24
    cache: dict = field(default_factory=dict)


# ------------------------------------------------------------------------------------------------------------
# small helpers


def _p(row, name, default=None):
    """A method parameter of ``row`` (``method_params.<name>``)."""
    return get_field(row, (f"method_params.{name}",), default)


def _d(row, name, default=None):
    """A dataset parameter of ``row``."""
    return get_field(row, (f"dataset_params.{name}",), default)


def _json_list(value):
    if isinstance(value, list):
        return value
    if isinstance(value, str) and value.startswith("["):
        try:
            out = json.loads(value)
        except json.JSONDecodeError:
            return None
        return out if isinstance(out, list) else None
    return None


def _info(row):
    v = row.get("problem_info")
    if isinstance(v, dict):
        return v
    if isinstance(v, str) and v.startswith("{"):
        try:
            return json.loads(v)
        except json.JSONDecodeError:
            return {}
    return {}


def _fmt(v, digits=3):
    if v is None:
        return ""
    if isinstance(v, float):
        if not math.isfinite(v):
            return ""
        return f"{v:.{digits}g}" if abs(v) < 1e-3 and v != 0 else f"{v:.{digits}f}".rstrip("0").rstrip(".")
    return str(v)


def _pct(v):
    return f"{100 * float(v):g} %"


def _ordered(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def _summary(rows, by, metrics, *, fields, labels, confidence, title, extra=None, digits=None):
    """An aggregate table with a compact display: the ``by`` columns, then each metric as mean ± CI."""
    from .tables import aggregate

    tab = aggregate(rows, by, metrics, confidence=confidence, fields=fields)
    digits = digits or {}
    display = [{"label": labels.get(b, b), "key": b} for b in by]
    if extra:
        for rec in tab.rows:
            rec.update(extra(rec))
        for k in extra(tab.rows[0]) if tab.rows else {}:
            tab.columns.append(k)
            display.append({"label": labels.get(k, k), "key": k})
    for m in metrics:
        display.append(
            {
                "label": labels.get(m, m),
                "mean": f"{m}_mean",
                "ci": (f"{m}_ci_low", f"{m}_ci_high"),
                "digits": digits.get(m, 3),
            }
        )
    if metrics:
        display.append({"label": "n", "key": f"{metrics[0]}_n"})
    tab.display = display
    tab.title = title
    tab.caption = (
        f"Mean ± half-width of the {100 * confidence:g} % t-interval over the trials of each row "
        "(no interval with one trial)."
    )
    return tab


def _not_run(rows, ctx):
    from .table import Table

    bad = [r for r in rows if not is_ok(r)]
    if not bad:
        return
    recs = [
        {
            "dataset": dataset_of(r),
            "method": method_of(r),
            "repetition": r.get("repetition"),
            "status": r.get("status"),
            "reason": " ".join(str(r.get("error") or "").split())[:300],
        }
        for r in bad
    ]
    tab = Table(recs, title="Trials not run (skipped or failed)")
    ctx.add_table("not-run", tab, f"{len(bad)} of {len(rows)} trials")
    reasons = _ordered(rec["reason"] for rec in recs if rec["status"] == "skipped")
    if reasons:
        ctx.notes.append(
            f"{sum(r['status'] == 'skipped' for r in recs)} trial(s) skipped: " + "; ".join(reasons[:5])
        )


# ------------------------------------------------------------------------------------------------------------
# replay: rebuild stored datasets and rerun stored configurations


def _import_study_modules(meta):
    study = meta.get("study_json")
    if isinstance(study, str):
        try:
            study = json.loads(study)
        except json.JSONDecodeError:
            study = {}
    for mod in (study or {}).get("imports", []) or []:
        importlib.import_module(mod)


def replay(rows, ctx):
    """``{trial_key: (problem, result)}`` for ``rows`` (ok rows with a dataset generator and seed), rebuilding
    each distinct dataset once; appends a note when a rerun's K differs from the stored K."""
    from meshlines.registry import get
    from meshlines.studies import build_dataset

    _import_study_modules(ctx.meta)
    out, mismatch = {}, []
    for r in rows[: ctx.replay_limit]:
        if not is_ok(r) or not r.get("dataset_generator") or r.get("dataset_seed") is None:
            continue
        dkey = (r["dataset_generator"], str(r.get("dataset_params")), r["dataset_seed"])
        problem = ctx.cache.get(dkey)
        if problem is None:
            params = r.get("dataset_params")
            params = json.loads(params) if isinstance(params, str) else dict(params or {})
            problem = build_dataset(r["dataset_generator"], params, rng=r["dataset_seed"])
            ctx.cache[dkey] = problem
        entry = get(method_name(r))
        mp = r.get("method_params")
        mp = json.loads(mp) if isinstance(mp, str) else dict(mp or {})
        if "rng" in getattr(entry, "defaults", {}) and r.get("method_seed") is not None:
            mp["rng"] = r["method_seed"]
        res = entry.run(problem.mesh, problem.curve, **mp)
        stored, got = to_float(r.get("K")), to_float(getattr(res, "K", math.nan))
        if math.isfinite(stored) and math.isfinite(got) and abs(stored - got) > 1e-6 * max(1.0, abs(stored)):
            mismatch.append(f"{r.get('trial_key') or method_of(r)}: stored K {stored:.6g}, rerun {got:.6g}")
        out[r.get("trial_key") or f"row{id(r)}"] = (problem, res)
    if mismatch:
        ctx.notes.append("replayed renders differ from the stored results: " + "; ".join(mismatch[:5]))
    elif out:
        ctx.notes.append(f"renders: {len(out)} trial(s) rebuilt from the store; K matches the stored values")
    return out


def _key(r):
    return r.get("trial_key") or f"row{id(r)}"


def _seeds_text(rows):
    seeds = _ordered(f"{dataset_of(r)} r{r.get('repetition')} seed {r.get('dataset_seed')}" for r in rows)
    return "datasets " + ", ".join(seeds[:8]) + (" …" if len(seeds) > 8 else "")


def _render(ctx, name, panels, rows, what, **kwargs):
    """Add a render-grid figure, noting instead of failing when rendering is not possible here."""
    from .panels import render_panels

    try:
        ctx.add_figure(
            name,
            render_panels,
            panels,
            what=f"{what} | {_seeds_text(rows)} | {ctx.param_summary(rows)}",
            **kwargs,
        )
    except RuntimeError as e:
        ctx.notes.append(f"render {name} skipped: off-screen rendering failed ({e})")


def _curves_of(result, smoothed_label="smoothed"):
    initial = getattr(result, "initial", None)
    return (
        {"initial": initial, smoothed_label: result.curve}
        if initial is not None
        else {smoothed_label: result.curve}
    )


def _ratio_note(row):
    r, d = to_float(row.get("ratio")), to_float(row.get("hausdorff"))
    parts = []
    if math.isfinite(r):
        parts.append(f"K'/K0 {r:.2f}")
    if math.isfinite(d):
        parts.append(f"d {d:.3g}")
    return ", ".join(parts)


# ------------------------------------------------------------------------------------------------------------
# convergence (Fig. 18)


def _mesh_label(row):
    return "subdivided 1-to-4" if int(to_float(_d(row, "subdivide", 0)) or 0) else "original"


def _convergence(rows, ctx):
    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    fields = {
        "mesh": _mesh_label,
        "tau": "method_params.tau",
        "t": "method_params.t",
        "n": "method_params.iterations",
    }
    labels = {
        "mesh": "mesh",
        "tau": "τ",
        "t": "t",
        "n": "n",
        "K0": "K0",
        "ratio": "K'/K0",
        "hausdorff": "d",
        "iterations": "iterations run",
        "gap": "K'/K0 − t",
    }
    tab = _summary(
        ok,
        ["mesh", "tau", "t", "n"],
        ["K0", "ratio", "hausdorff", "iterations"],
        fields=fields,
        labels=labels,
        confidence=ctx.confidence,
        title="Convergence: K'/K0 and distance after n iterations (Fig. 18)",
        extra=lambda rec: {"gap": round(to_float(rec.get("ratio_mean")) - to_float(rec.get("t")), 4)},
        digits={"hausdorff": 4, "iterations": 0},
    )
    mesh_order = {m: i for i, m in enumerate(_ordered(_mesh_label(r) for r in ok))}
    tab.rows.sort(
        key=lambda rec: (mesh_order.get(rec["mesh"], 0), -to_float(rec["tau"]), -to_float(rec["t"]), rec["n"])
    )
    ctx.add_table("convergence", tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")

    meshes = _ordered(_mesh_label(r) for r in ok)
    taus = sorted({to_float(_p(r, "tau")) for r in ok}, reverse=True)
    ts = sorted({to_float(_p(r, "t")) for r in ok}, reverse=True)
    from .plots import _CYCLE

    colours = {t: _CYCLE[i % len(_CYCLE)] for i, t in enumerate(ts)}
    n_max = max(int(to_float(_p(r, "iterations"))) for r in ok)
    for metric, name, ylabel in (
        ("ratio_history", "convergence", "K / K0"),
        ("distance_history", "distance", "Hausdorff distance to the initial curve"),
    ):
        series, styles, targets = {}, {}, {}
        for mesh in meshes:
            for tau in taus:
                panel = f"{mesh} · τ = {_pct(tau)}"
                lines = {}
                for r in ok:
                    if _mesh_label(r) != mesh or to_float(_p(r, "tau")) != tau:
                        continue
                    hist = _json_list(r.get(metric))
                    if not hist:
                        continue
                    t, n = to_float(_p(r, "t")), int(to_float(_p(r, "iterations")))
                    label = f"t = {t:g}, n = {n}"
                    lines.setdefault(label, []).append(hist)
                    styles[label] = {"color": colours[t], "ls": "-" if n == n_max else "--"}
                    if metric == "ratio_history":
                        targets[label] = t
                if lines:
                    series[panel] = dict(sorted(lines.items(), key=lambda kv: kv[0]))
        if not series:
            ctx.notes.append(
                f"figure {name} skipped: the rows have no {metric} (add it to the study's metrics)"
            )
            continue
        from .paper_plots import plot_histories

        ctx.add_figure(
            name,
            plot_histories,
            series,
            styles=styles,
            targets=targets,
            ylabel=ylabel,
            ncols=len(taus),
            title=f"{ylabel} per iteration (Fig. 18); dashed: the smaller n, dotted: target t",
            what=f"{len(ok)} trials; panels mesh × τ, colour t | {ctx.param_summary(ok)}",
        )

    if not ctx.renders:
        return
    # the figure's layout: rows t; columns (original, n small, τ 10 %), (subdivided, n large, τ 10 %),
    # (subdivided, n large, τ 5 %); the t = 0 row uses τ = 0
    ns = sorted({int(to_float(_p(r, "iterations"))) for r in ok})
    cols = [("original", ns[0], 0.1), ("subdivided 1-to-4", ns[-1], 0.1), ("subdivided 1-to-4", ns[-1], 0.05)]
    picked, where = [], []
    for t in ts:
        for mesh, n, tau in cols:
            tau_t = 0.0 if t == 0 else tau
            for r in ok:
                if (
                    _mesh_label(r) == mesh
                    and int(to_float(_p(r, "iterations"))) == n
                    and math.isclose(to_float(_p(r, "tau")), tau_t)
                    and to_float(_p(r, "t")) == t
                ):
                    if all(_key(q) != _key(r) for q in picked):
                        picked.append(r)
                    where.append((r, (f"t = {t:g}", f"{mesh}, n = {n}, τ = {_pct(tau)}")))
                    break
    if not picked:
        return
    res = replay(picked, ctx)
    panels, notes = {}, {}
    for r, panel in where:
        if _key(r) in res:
            problem, result = res[_key(r)]
            panels[panel] = {"mesh": problem.mesh, "curves": _curves_of(result)}
            notes[panel] = _ratio_note(r) + (" (τ = 0 %)" if to_float(_p(r, "t")) == 0 else "")
    if panels:
        _render(
            ctx,
            "fig18",
            panels,
            picked,
            "renders as in Fig. 18 (the t = 0 row at τ = 0 %); initial red, smoothed green",
            camera="row",
            notes=notes,
            title="Fig. 18: t (rows) × mesh, n, τ (columns)",
        )


# ------------------------------------------------------------------------------------------------------------
# robustness (Figs. 19/20)


def _robustness(rows, ctx):
    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    groups = _ordered(r.get("group") or dataset_of(r) for r in ok)
    fields = {"group": lambda r: r.get("group") or dataset_of(r)}
    first = {}
    for r in ok:
        first.setdefault(r.get("group") or dataset_of(r), r)

    def setting(rec):
        r = first[rec["group"]]
        return {
            "t": _p(r, "t"),
            "n": _p(r, "iterations"),
            "delta": _d(r, "delta"),
            "gp": _d(r, "parametric_noise"),
            "gg": _d(r, "geometric_noise"),
            "fixed": bool(_d(r, "fix_curve", False)),
        }

    labels = {
        "group": "setting",
        "delta": "δ",
        "gp": "γp",
        "gg": "γg",
        "fixed": "curve fixed",
        "K0": "K0",
        "K": "K'",
        "ratio": "K'/K0",
        "hausdorff": "d",
        "max_rel_displacement": "max |x−o|/T",
    }
    tab = _summary(
        ok,
        ["group"],
        ["K0", "K", "ratio", "hausdorff", "max_rel_displacement"],
        fields=fields,
        labels=labels,
        confidence=ctx.confidence,
        title="Robustness to noise (Figs. 19 and 20)",
        extra=setting,
        digits={"hausdorff": 4},
    )
    order = {g: i for i, g in enumerate(groups)}
    tab.rows.sort(key=lambda rec: order.get(rec["group"], 0))
    ctx.add_table("robustness", tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    from .paper_plots import plot_category_means, plot_histories

    refs = {"ratio": {rec["group"]: rec["t"] for rec in tab.rows if rec.get("t") is not None}}
    ctx.add_figure(
        "robustness",
        plot_category_means,
        tab,
        category="group",
        metrics=["ratio", "hausdorff"],
        labels={"ratio": "K'/K0", "hausdorff": "Hausdorff distance d"},
        references=refs,
        order=groups,
        title="K'/K0 and d per noise setting (crosses: target t)",
        what=f"{len(ok)} trials; means with {100 * ctx.confidence:g} % intervals | {ctx.param_summary(ok)}",
    )
    series, targets = {}, {}
    for r in ok:
        hist = _json_list(r.get("ratio_history"))
        if not hist:
            continue
        g = r.get("group") or dataset_of(r)
        series.setdefault(f"n = {_p(r, 'iterations')}", {}).setdefault(g, []).append(hist)
        targets[g] = to_float(_p(r, "t"))
    if series:
        ctx.add_figure(
            "convergence",
            plot_histories,
            series,
            targets=targets,
            ncols=len(series),
            title="K/K0 per iteration per noise setting (mean and range over the surfaces)",
            what=f"{len(ok)} trials | {ctx.param_summary(ok)}",
        )
    if not ctx.renders:
        return
    picked = []
    for g in groups:
        r = min(
            (r for r in ok if (r.get("group") or dataset_of(r)) == g), key=lambda r: r.get("repetition", 0)
        )
        picked.append(r)
    res = replay(picked, ctx)
    ncols = 4 if len(picked) > 4 else len(picked)
    panels = {}
    for i, r in enumerate(picked):
        if _key(r) in res:
            problem, result = res[_key(r)]
            g = r.get("group") or dataset_of(r)
            panels[(i // ncols, i % ncols)] = {
                "mesh": problem.mesh,
                "curves": _curves_of(result),
                "title": f"{g}: {_ratio_note(r)}",
            }
    if panels:
        _render(
            ctx,
            "fig19-20",
            panels,
            picked,
            "first surface of each setting; initial red, smoothed green",
            labels=False,
            title="Figs. 19/20: one surface per noise setting",
        )


# ------------------------------------------------------------------------------------------------------------
# benchmark meshes (Fig. 21) and anatomical surfaces (Fig. 22)


def _by_t(rows, ctx, *, what, fig_name, fig_title):
    ok = [r for r in rows if is_ok(r)]
    if not ok:
        ctx.notes.append(f"no trial of this study ran ({len(rows)} planned): nothing to tabulate or render")
        return
    datasets = _ordered(dataset_of(r) for r in ok)
    fields = {"dataset": dataset_of, "t": "method_params.t"}

    def facts(rec):
        r = next(r for r in ok if dataset_of(r) == rec["dataset"])
        info = _info(r)
        return {
            "surface": info.get("file") or info.get("surface") or _d(r, "mesh") or "",
            "curve": ("closed" if info.get("closed", _d(r, "closed", True)) else "open")
            + (f" ({info['curve']})" if info.get("curve") else ""),
        }

    labels = {
        "dataset": "dataset",
        "t": "t",
        "K0": "K0",
        "ratio": "K'/K0",
        "hausdorff": "d",
        "hausdorff_edges": "d / mean edge",
        "n_points": "points",
        "self_intersections": "self-int.",
        "iterations": "iterations run",
    }
    metrics = [
        m
        for m in (
            "K0",
            "ratio",
            "hausdorff",
            "hausdorff_edges",
            "n_points",
            "self_intersections",
            "iterations",
        )
        if any(r.get(m) is not None for r in ok)
    ]
    tab = _summary(
        ok,
        ["dataset", "t"],
        metrics,
        fields=fields,
        labels=labels,
        confidence=ctx.confidence,
        title=f"{what}: per surface and t",
        extra=facts,
        digits={"hausdorff": 4},
    )
    order = {d: i for i, d in enumerate(datasets)}
    tab.rows.sort(key=lambda rec: (order.get(rec["dataset"], 0), -to_float(rec["t"])))
    ctx.add_table(fig_name, tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    from .paper_plots import plot_category_means

    ts = sorted({to_float(r.get("t")) for r in tab.rows})
    dist = "hausdorff_edges" if "hausdorff_edges" in metrics else "hausdorff"
    ctx.add_figure(
        f"{fig_name}-by-t",
        plot_category_means,
        tab,
        category="t",
        hue="dataset",
        metrics=["ratio", dist],
        labels={"ratio": "K'/K0", dist: "d / mean edge length" if dist == "hausdorff_edges" else "d"},
        references={"ratio": {t: t for t in ts}},
        title=f"{what}: K'/K0 and distance against t (crosses: t)",
        what=f"{len(ok)} trials | {ctx.param_summary(ok)}",
    )
    if not ctx.renders:
        return
    picked = sorted(ok, key=lambda r: (order[dataset_of(r)], -to_float(_p(r, "t"))))
    res = replay(picked, ctx)
    panels, notes = {}, {}
    for r in picked:
        if _key(r) in res:
            problem, result = res[_key(r)]
            key = (dataset_of(r), f"t = {to_float(_p(r, 't')):g}")
            panels[key] = {"mesh": problem.mesh, "curves": _curves_of(result)}
            notes[key] = _ratio_note(r)
    if panels:
        _render(
            ctx,
            f"{fig_name}-renders",
            panels,
            picked,
            "initial red, smoothed green",
            camera="row",
            notes=notes,
            title=fig_title,
        )


def _benchmark(rows, ctx):
    _by_t(
        rows,
        ctx,
        what="Benchmark meshes (Fig. 21)",
        fig_name="fig21",
        fig_title="Fig. 21: benchmark meshes (rows) × t (columns)",
    )


def _anatomical(rows, ctx):
    _by_t(
        rows,
        ctx,
        what="Anatomical surfaces (Fig. 22)",
        fig_name="fig22",
        fig_title="Fig. 22: anatomical surfaces (rows) × t (columns)",
    )


# ------------------------------------------------------------------------------------------------------------
# spline comparison (Fig. 23)


def _spline(rows, ctx):
    from .plots import plot_pareto
    from .table import Table
    from .tables import _mean_ci

    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    datasets = _ordered(dataset_of(r) for r in ok)
    for ds in datasets:
        sub = [r for r in ok if dataset_of(r) == ds]
        try:
            ctx.add_figure(
                f"pareto-{ds}",
                plot_pareto,
                sub,
                color_by=method_name,
                front=True,
                title=f"K'/K0 vs. distance, curve family {ds} (Fig. 23)",
                what=f"dataset {ds}: {len(sub)} trials; configuration means with {100 * ctx.confidence:g} % "
                f"intervals, dashed: Pareto front | {ctx.param_summary(sub)}",
            )
        except ValueError as e:
            ctx.notes.append(f"figure pareto-{ds} skipped: {e}")

    # matched-distance pairs: lawonn2014[t] and bspline_matched[t] on the same surface
    smooth = {}
    for r in ok:
        if method_name(r) == "lawonn2014":
            smooth[(dataset_of(r), r.get("dataset_seed"), _cfg_ref(r))] = r
    pairs = {}
    for r in ok:
        if method_name(r) != "bspline_matched":
            continue
        ref = smooth.get((dataset_of(r), r.get("dataset_seed"), _cfg_ref(r)))
        if ref is not None:
            pairs.setdefault((dataset_of(r), to_float(_p(r, "t"))), []).append((ref, r))
    if not pairs:
        ctx.notes.append(
            "no bspline_matched trial has a lawonn2014 trial with the same t, τ and n on the same "
            "surface: the matched comparison is empty"
        )
        return
    recs = []
    for (ds, t), pr in sorted(pairs.items(), key=lambda kv: (datasets.index(kv[0][0]), -kv[0][1])):
        a = [to_float(x.get("ratio")) for x, _ in pr]
        b = [to_float(y.get("ratio")) for _, y in pr]
        da = [to_float(x.get("hausdorff")) for x, _ in pr]
        db = [to_float(y.get("hausdorff")) for _, y in pr]
        diff = [y - x for x, y in zip(a, b, strict=True)]
        consistent = sum(
            1
            for x, y in pr
            if math.isclose(
                to_float(y.get("reference_ratio")), to_float(x.get("ratio")), rel_tol=1e-6, abs_tol=1e-9
            )
        )
        rec = {"dataset": ds, "t": t, "pairs": len(pr)}
        for name, vals in (
            ("smooth_ratio", a),
            ("spline_ratio", b),
            ("smooth_d", da),
            ("spline_d", db),
            ("diff", diff),
        ):
            m, _, _, lo, hi = _mean_ci(vals, ctx.confidence)
            rec.update({f"{name}_mean": m, f"{name}_ci_low": lo, f"{name}_ci_high": hi})
        rec["rel_error_mean"] = _mean_ci([to_float(y.get("match_rel_error")) for _, y in pr], ctx.confidence)[
            0
        ]
        conv = [to_float(y.get("match_converged")) for _, y in pr]
        rec["converged"] = f"{int(sum(v for v in conv if math.isfinite(v)))}/{len(pr)}"
        rec["reference_consistent"] = f"{consistent}/{len(pr)}"
        recs.append(rec)

    def est(name, label, digits=3):
        return {
            "label": label,
            "mean": f"{name}_mean",
            "ci": (f"{name}_ci_low", f"{name}_ci_high"),
            "digits": digits,
        }

    display = [
        {"label": "curves", "key": "dataset"},
        {"label": "t", "key": "t"},
        {"label": "pairs", "key": "pairs"},
        est("smooth_ratio", "K'/K0 lawonn2014"),
        est("spline_ratio", "K'/K0 spline"),
        est("diff", "spline − lawonn2014"),
        est("smooth_d", "d lawonn2014", 4),
        est("spline_d", "d spline", 4),
        {"label": "|d/d* − 1|", "key": "rel_error_mean", "digits": 3},
        {"label": "matched", "key": "converged"},
        {"label": "reference = trial", "key": "reference_consistent"},
    ]
    tab = Table(
        recs,
        title="At matched distance: lawonn2014 vs. the B-spline fitted to the same distance",
        display=display,
        caption="Pairs on the same surface: the bspline_matched trial reruns lawonn2014 with the same t, "
        "τ, n inside the trial and fits bspline_lscm in matched mode to its distance d*; 'matched' "
        "counts fits that met d* within match_rtol, 'reference = trial' checks that the rerun "
        "reproduced the stored lawonn2014 trial.",
    )
    used = [x for pr in pairs.values() for p in pr for x in p]
    ctx.add_table("matched", tab, f"{len(used)} trials | {ctx.param_summary(used)}")
    from .paper_plots import plot_category_means

    long_rows = []
    for rec in recs:
        for who, name in (("lawonn2014", "smooth"), ("bspline_matched", "spline")):
            long_rows.append(
                {
                    "t": rec["t"],
                    "series": f"{rec['dataset']} · {who}",
                    **{
                        f"{m}_{s}": rec[f"{name}_{m2}_{s}"]
                        for m, m2 in (("ratio", "ratio"), ("hausdorff", "d"))
                        for s in ("mean", "ci_low", "ci_high")
                    },
                }
            )
    ctx.add_figure(
        "matched",
        plot_category_means,
        long_rows,
        category="t",
        hue="series",
        metrics=["ratio", "hausdorff"],
        labels={"ratio": "K'/K0", "hausdorff": "Hausdorff distance d"},
        title="lawonn2014 and the B-spline at the same distance, against t",
        what=f"{len(used)} trials in {sum(len(p) for p in pairs.values())} pairs | {ctx.param_summary(used)}",
    )
    if not ctx.renders:
        return
    picked, where = [], {}
    for ds in datasets:
        cands = [(k, v) for k, v in pairs.items() if k[0] == ds]
        if not cands:
            continue
        (_, t), pr = min(cands, key=lambda kv: abs(kv[0][1] - 0.1))
        x, y = min(pr, key=lambda p: p[0].get("repetition", 0))
        picked += [x, y]
        where[_key(x)] = (ds, "lawonn2014")
        where[_key(y)] = (ds, "spline")
    res = replay(picked, ctx)
    panels = {}
    for ds in datasets:
        keys = [k for k, w in where.items() if w[0] == ds and k in res]
        if len(keys) != 2:
            continue
        smooth_res = next(res[k][1] for k in keys if where[k][1] == "lawonn2014")
        spline_res = next(res[k][1] for k in keys if where[k][1] == "spline")
        problem = res[keys[0]][0]
        row = next(r for r in picked if _key(r) == keys[0])
        label = f"{ds}, t = {to_float(_p(row, 't')):g}"
        # the figure's columns: Init, Sm., Sp., All
        curves = {
            "initial": {"initial": problem.curve},
            "lawonn2014": {"smoothed (lawonn2014)": smooth_res.curve},
            "B-spline (matched)": {"spline (matched)": spline_res.curve},
            "all": {
                "initial": problem.curve,
                "smoothed (lawonn2014)": smooth_res.curve,
                "spline (matched)": spline_res.curve,
            },
        }
        for col, cs in curves.items():
            panels[(label, col)] = {"mesh": problem.mesh, "curves": cs}
    if panels:
        _render(
            ctx,
            "fig23",
            panels,
            picked,
            "first surface per curve family at the t closest to 0.1; columns as in Fig. 23: initial, "
            "smoothed, spline, all",
            camera="row",
            title="Fig. 23: initial (red), lawonn2014 (green), matched B-spline (blue)",
        )


def _cfg_ref(row):
    """The reference smoothing configuration of a row: (t, τ, n) of a lawonn2014 or bspline_matched row."""
    return tuple(round(to_float(_p(row, k)), 9) for k in ("t", "tau", "iterations"))


# ------------------------------------------------------------------------------------------------------------
# gallery


def _gallery(rows, ctx):
    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    fields = {"dataset": dataset_of, "t": "method_params.t", "n": "method_params.iterations"}
    labels = {"K0": "K0", "ratio": "K'/K0", "hausdorff": "d", "iterations": "iterations run"}
    tab = _summary(
        ok,
        ["dataset", "t", "n"],
        ["K0", "ratio", "hausdorff", "iterations"],
        fields=fields,
        labels=labels,
        confidence=ctx.confidence,
        title="Gallery: results over t × n",
        digits={"hausdorff": 4},
    )
    tab.rows.sort(key=lambda rec: (-to_float(rec["t"]), to_float(rec["n"])))
    ctx.add_table("gallery", tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    if not ctx.renders:
        return
    first = ok[0]
    same = [
        r
        for r in ok
        if r.get("dataset_seed") == first.get("dataset_seed")
        and r.get("dataset_params") == first.get("dataset_params")
    ]
    if len(same) < len(ok):
        ctx.notes.append(f"gallery: {len(ok) - len(same)} trial(s) on other datasets are not rendered")
    res = replay(same, ctx)
    grid = {}
    mesh = None
    for r in same:
        if _key(r) in res:
            problem, result = res[_key(r)]
            mesh = problem.mesh
            grid[(to_float(_p(r, "t")), int(to_float(_p(r, "iterations"))))] = result
    if not grid:
        return
    from .panels import _MARGIN, auto_camera
    from .render import _prepare, gallery

    # one camera for all cells, chosen for the initial curve (closed loops are looked at obliquely)
    initial = next(iter(grid.values())).initial
    V, _, _, pts, nrm, _ = _prepare(mesh, {"initial": initial}, None, 0.2, None)
    camera = auto_camera(V, pts, nrm, margin=_MARGIN)
    what = (
        f"dataset {dataset_of(first)} {first.get('dataset_params', '')}, "
        f"dataset seed {first.get('dataset_seed')}"
    )
    try:
        ctx.add_figure(
            "gallery",
            gallery,
            mesh,
            grid,
            camera=camera,
            title="Gallery over t × n",
            what=f"{what} · rows t, columns n; initial red, smoothed green (cells: gallery.html)",
        )
    except RuntimeError as e:
        ctx.notes.append(f"gallery skipped: off-screen rendering failed ({e})")


# ------------------------------------------------------------------------------------------------------------
# t = 0 against the geodesic (the `geodesic` study)


def _geodesic(rows, ctx):
    """Per dataset and method: the excess length over the edge-flip geodesic from the same initial curve,
    iterations, reasons and seconds; plus the share of trials within 0.5 % of the geodesic."""
    from .table import Table
    from .tables import _mean_ci

    ok = [r for r in rows if is_ok(r)]
    ref = {}
    for r in ok:
        if method_name(r) == "edgeflip_geodesic":
            ref[
                (dataset_of(r), r.get("dataset_seed"), json.dumps(r.get("dataset_params"), sort_keys=True))
            ] = r
    if not ref:
        ctx.notes.append("geodesic: no edgeflip_geodesic trials, so no reference length: section left out")
        return
    groups = {}
    for r in ok:
        if method_name(r) == "edgeflip_geodesic":
            continue
        g = ref.get(
            (dataset_of(r), r.get("dataset_seed"), json.dumps(r.get("dataset_params"), sort_keys=True))
        )
        if g is None:
            continue
        lr, lg = to_float(r.get("length_ratio")), to_float(g.get("length_ratio"))
        if not (math.isfinite(lr) and math.isfinite(lg) and lg > 0):
            continue
        sub = _d(r, "subdivide")
        ds = dataset_of(r) if sub in (None, 0, "0", "") else f"{dataset_of(r)} (subdivided)"
        groups.setdefault((ds, method_of(r)), []).append((100.0 * (lr / lg - 1.0), r))
    recs = []
    for (ds, method), items in groups.items():
        exc = [e for e, _ in items]
        m, _, _, lo, hi = _mean_ci(exc, ctx.confidence)
        reasons = {}
        for _, r in items:
            reasons[r.get("reason")] = reasons.get(r.get("reason"), 0) + 1
        rec = {
            "dataset": ds,
            "method": method,
            "trials": len(items),
            "excess_mean": m,
            "excess_ci_low": lo,
            "excess_ci_high": hi,
            "excess_max": max(exc),
            "within": f"{sum(1 for e in exc if e <= 0.5)}/{len(exc)}",
            "iterations_mean": _mean_ci([to_float(r.get("iterations")) for _, r in items], ctx.confidence)[0],
            "seconds_mean": _mean_ci([to_float(r.get("seconds")) for _, r in items], ctx.confidence)[0],
            "reasons": ", ".join(f"{k} {v}" for k, v in sorted(reasons.items(), key=str)),
        }
        recs.append(rec)
    recs.sort(key=lambda rec: (rec["dataset"], rec["method"]))
    display = [
        {"label": "dataset", "key": "dataset"},
        {"label": "method", "key": "method"},
        {"label": "trials", "key": "trials"},
        {
            "label": "excess length %",
            "mean": "excess_mean",
            "ci": ("excess_ci_low", "excess_ci_high"),
            "digits": 3,
        },
        {"label": "max %", "key": "excess_max", "digits": 3},
        {"label": "within 0.5 %", "key": "within"},
        {"label": "iterations", "key": "iterations_mean", "digits": 1},
        {"label": "seconds", "key": "seconds_mean", "digits": 3},
        {"label": "stopped by", "key": "reasons"},
    ]
    tab = Table(
        recs,
        title="t = 0 against the edge-flip geodesic from the same initial curve",
        display=display,
        caption="Excess length = 100·(L / L_edge-flip − 1) per trial (L from length_ratio), mean ± half-width "
        f"of the {100 * ctx.confidence:g} % t-interval; negative where the method found a shorter locally "
        "shortest path than the edge-flip solver, large where the allowable region binds.",
    )
    used = [r for items in groups.values() for _, r in items]
    ctx.add_table("geodesic", tab, f"{len(used)} trials | {ctx.param_summary(used)}")


def _feature_lines(rows, ctx):
    from .lines_report import build_feature_lines

    build_feature_lines(rows, ctx)


_BUILDERS = {
    "feature-lines": _feature_lines,
    "geodesic": _geodesic,
    "convergence": _convergence,
    "robustness": _robustness,
    "benchmark-meshes": _benchmark,
    "anatomical": _anatomical,
    "spline-comparison": _spline,
    "gallery": _gallery,
}


def build_sections(kind, rows, ctx):
    """Add the tables and figures of report kind ``kind`` (one of :data:`PAPER_KINDS`) through ``ctx``."""
    if kind not in _BUILDERS:
        raise ValueError(f"kind: unknown paper report kind {kind!r}; choose one of {list(PAPER_KINDS)}")
    _BUILDERS[kind](rows, ctx)
    _not_run(rows, ctx)
