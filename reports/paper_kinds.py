"""Report kinds of the paper's experiments: what ``write_report(..., kind=...)`` adds for each built-in study.

=====================  ======================================================================================
kind                   tables, figures and renders (renders need ``mesh_for_render="replay"``, the CLI's
                       default, and the ``render`` extra)
=====================  ======================================================================================
``convergence``        Fig. 18: final K'/K0 and distance per (mesh, τ, t, n); K/K0 and the distance to the
                       initial curve per iteration in panels (mesh × τ, labels at the line ends); ``fig18``:
                       the paper's 12 panels (a)-(l) with mesh edges drawn, (l) also at the text's τ = 5 %
``robustness``         Figs. 19/20: per noise setting K0, K', K'/K0, d with intervals; means by group;
                       K/K0 per iteration; ``fig19`` (2 × 2 as the paper) and ``fig20`` ((a)-(c), noise on
                       all vertices and with the curve fixed)
``benchmark-meshes``   Fig. 21: per curve, n and t; K'/K0 and d against t; ``fig21`` (the caption's "until
                       the desired curvature", n ≤ 300, with the cut panels), ``fig21-n20`` (the text's
                       n = 20) and ``fig21-closeups`` (the same part of each curve at every t)
``anatomical``         Fig. 22: as ``benchmark-meshes`` for the anatomical surfaces; ``fig22`` with a
                       close-up at t = 0.1 and the paper panels it reproduces, substitutes and misses
``spline-comparison``  Fig. 23: K'/K0 vs. Hausdorff distance of every configuration per curve family
                       (Pareto plots); lawonn2014 against the B-spline matched to its distance, paired per
                       surface ("matched" only where |d/d* − 1| ≤ the fit's tolerance); ``fig23``: Init,
                       Sm., Sp., All and three enlarged views
``gallery``            the n × t grid of renders on one surface (``gallery.png`` + ``gallery.html``, each
                       cell labelled with t, n, τ, K/K0) and its table; a finding says whether t orders it
``feature-lines``      line metrics by method, surface, resolution and noise; timing; a method × mesh
                       drawing gallery, hidden lines removed, PNG and SVG
                       (:mod:`meshlines.reports.lines_report`)
=====================  ======================================================================================

Every kind also lists the trials that did not run (skipped with the reason, e.g. a missing shared mesh, or
failed), adds its findings to the report's first screen, and opens each figure with the paper panels it
reproduces, substitutes (with what) and misses (:func:`paper_map`). Panel titles carry t, n, τ, δ, γ and the
dataset seed (:func:`panel_title`); the renders follow the report's figure options
(:class:`~meshlines.reports.figures.FigureOptions`) and write each figure's curves beside it. Renders
rebuild the stored datasets from their generator, parameters and seed, rerun the stored method configurations
(the full parameters recorded with each trial) and check that K matches the store.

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


def detect_kind(study: str | None) -> str | None:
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
    figures: object = None
    findings: list = field(default_factory=list)
    say: object = None

    def __post_init__(self):
        if self.figures is None:
            from .figures import FigureOptions

            self.figures = FigureOptions()
        if self.say is None:
            self.say = lambda _msg: None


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
    from .tables import integer_digits

    for m in metrics:
        display.append(
            {
                "label": labels.get(m, m),
                "mean": f"{m}_mean",
                "ci": (f"{m}_ci_low", f"{m}_ci_high"),
                "digits": integer_digits(
                    tab.rows,
                    m,
                    digits.get(m, 3),
                    [to_float(get_field(r, (fields or {}).get(m, m), None)) for r in rows],
                ),
            }
        )
    single = bool(tab.rows) and all(rec.get(f"{metrics[0]}_n") == 1 for rec in tab.rows) if metrics else False
    if metrics and not single:
        display.append({"label": "n", "key": f"{metrics[0]}_n"})
    tab.display = display
    tab.title = title
    tab.caption = (
        "One trial per row (no interval)."
        if single
        else f"Mean ± half-width of the {100 * confidence:g} % t-interval over the trials of each row "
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
    return "datasets " + ", ".join(seeds)


#: Parameters a panel title shows, in order: (label, where in the row, formatter).
_TITLE_FIELDS = (
    ("t", "method_params.t", lambda v: f"{float(v):g}"),
    ("n", "method_params.iterations", lambda v: f"{int(float(v))}"),
    ("τ", "method_params.tau", lambda v: f"{100 * float(v):g} %"),
    ("δ", "dataset_params.delta", lambda v: f"{float(v):g}"),
    ("γp", "dataset_params.parametric_noise", lambda v: f"{float(v):g}"),
    ("γg", "dataset_params.geometric_noise", lambda v: f"{float(v):g}"),
)


def panel_title(row, *, letter=None, head=None, extra=None, width=44):
    """A panel's title: ``(letter) head`` then every parameter the row has (t, n, τ, δ, γp, γg), the dataset
    seed and ``extra`` (e.g. K'/K0), wrapped to lines of at most ``width`` characters.

    Examples
    --------
    >>> row = {"method_params": {"t": 0.1, "iterations": 20, "tau": 0.1}, "dataset_seed": 7,
    ...        "dataset_params": {"delta": 0.25, "parametric_noise": 0.0}}
    >>> print(panel_title(row, letter="a", head="no noise").replace("\u00a0", " "))
    (a) no noise
    t = 0.1, n = 20, τ = 10 %, δ = 0.25, γp = 0,
    seed 7
    """
    import textwrap

    parts = []
    for label, spec, fmt in _TITLE_FIELDS:
        v = get_field(row, (spec,), None)
        if v is None or v == "":
            continue
        try:  # no-break spaces keep "t = 0.5" on one line when the title wraps
            parts.append(f"{label}\u00a0=\u00a0{fmt(v)}".replace(" ", "\u00a0"))
        except (TypeError, ValueError):
            continue
    if row.get("dataset_seed") is not None:
        parts.append(f"seed\u00a0{row.get('dataset_seed')}")
    first = " ".join(x for x in (f"({letter})" if letter else "", head or "") if x)
    body = textwrap.wrap(", ".join(parts), width=width)
    lines = ([first] if first else []) + body
    if extra:
        lines += textwrap.wrap(str(extra), width=width)
    return "\n".join(lines)


def _render(ctx, name, panels, rows, what, *, paper=None, **kwargs):
    """Add a render-grid figure with the report's figure options, noting instead of failing when rendering is
    not possible here."""
    from .panels import render_panels

    opts = ctx.figures
    if not isinstance(opts.camera, str):
        for p in panels.values():
            if p is not None:
                p.setdefault("camera", opts.camera)
    same = same_curve_panels(panels)
    if same:
        ctx.notes.append(
            f"{name}: these panels show the same curves (their settings give identical results): "
            + "; ".join(
                f"{g[0][0]}: " + " = ".join(str(k[1]) if k[0] == g[0][0] else f"{k[0]} {k[1]}" for k in g)
                for g in same
            )
        )
    kwargs.setdefault("cell_size", opts.size)
    ctx.say(f"render  {name} ({sum(p is not None for p in panels.values())} panels)")
    try:
        ctx.add_figure(
            name,
            render_panels,
            panels,
            what=what,
            params=f"{_seeds_text(rows)} | {ctx.param_summary(rows)}",
            paper=paper,
            view=opts.camera if isinstance(opts.camera, str) else "auto",
            transparent=opts.transparent,
            formats=opts.formats,
            dpi=opts.dpi,
            export=opts.export_curves,
            **kwargs,
        )
    except RuntimeError as e:
        ctx.notes.append(f"render {name} skipped: off-screen rendering failed ({e})")


def same_curve_panels(panels):
    """Groups (lists of keys) of panels whose curves are identical point for point (and not close-ups or
    cuts of each other): settings that give the same result, which the report says rather than hides."""
    import hashlib

    import numpy as np

    groups = {}
    for key, p in panels.items():
        if p is None or p.get("focus_points") is not None or p.get("parts") is not None:
            continue
        h = hashlib.sha256()
        for label in sorted(p["curves"]):
            c = p["curves"][label]
            P = np.asarray(getattr(c, "positions", c), float)
            h.update(label.encode() + np.round(P, 12).tobytes())
        h.update(str(id(p["mesh"])).encode())
        groups.setdefault(h.hexdigest(), []).append(key)
    return [g for g in groups.values() if len(g) > 1]


def paper_map(figure, reproduced=(), substituted=(), missing=(), note=""):
    """The sentence a figure section opens with: which paper panels it reproduces, substitutes (with what)
    and misses.

    Examples
    --------
    >>> paper_map("Fig. 22", ["(b) aneurysm"], [("(a) bone", "jigsaw_femur.stl")], ["(c) liver"])
    'Fig. 22 — reproduced: (b) aneurysm. Substituted: (a) bone by jigsaw_femur.stl. Missing: (c) liver.'
    """
    parts = [f"{figure} — reproduced: " + ("; ".join(reproduced) if reproduced else "none") + "."]
    if substituted:
        parts.append("Substituted: " + "; ".join(f"{a} by {b}" for a, b in substituted) + ".")
    parts.append("Missing: " + ("; ".join(missing) if missing else "none") + ".")
    if note:
        parts.append(note)
    return " ".join(parts)


def _curves_of(result, smoothed_label="smoothed"):
    initial = getattr(result, "initial", None)
    return (
        {"initial": initial, smoothed_label: result.curve}
        if initial is not None
        else {smoothed_label: result.curve}
    )


def _ratio_note(row, *, edges=False):
    """``K'/K0 = …, d = … (mesh units[, … mean edge lengths])`` of a row, units named."""
    r, d = to_float(row.get("ratio")), to_float(row.get("hausdorff"))
    parts = []
    if math.isfinite(r):
        parts.append(f"K'/K0 = {r:.3f}")
    if math.isfinite(d):
        text = f"d = {d:.3g} mesh units"
        de = to_float(row.get("hausdorff_edges"))
        if edges and math.isfinite(de):
            text += f" = {de:.2g} mean edges"
        parts.append(text)
    it = row.get("iterations")
    if it is not None and math.isfinite(to_float(it)):
        parts.append(f"{int(to_float(it))} it.")
    return ", ".join(parts)


def _curve_turning(curve):
    """|turning angle| at each point of a curve's polyline (0 at open ends), a proxy for where it is jagged."""
    import numpy as np

    P = np.asarray(curve.positions, float)
    if len(P) < 3:
        return np.zeros(len(P))
    nxt = np.roll(P, -1, axis=0) - P
    prv = P - np.roll(P, 1, axis=0)
    a = np.linalg.norm(nxt, axis=1) * np.linalg.norm(prv, axis=1)
    c = np.einsum("ij,ij->i", nxt, prv) / np.where(a > 0, a, 1.0)
    ang = np.arccos(np.clip(c, -1.0, 1.0))
    if not curve.closed:
        ang[0] = ang[-1] = 0.0
    return ang


def _window(curve, centre, frac=0.12):
    """Positions of ``curve`` within ``frac`` of its point count around index ``centre`` (cyclic if closed)."""
    import numpy as np

    P = np.asarray(curve.positions, float)
    k = max(3, int(frac * len(P)))
    idx = np.arange(centre - k, centre + k + 1)
    idx = idx % len(P) if curve.closed else idx[(idx >= 0) & (idx < len(P))]
    return P[idx]


def _close_up_centres(curve, score, count=1):
    """Indices of the ``count`` highest ``score`` points, at least a quarter of the curve apart."""
    import numpy as np

    order = np.argsort(-np.asarray(score))
    n, picked = len(score), []
    for i in order:
        gap = [min(abs(i - j), n - abs(i - j)) if curve.closed else abs(i - j) for j in picked]
        if all(g >= n // 4 for g in gap):
            picked.append(int(i))
        if len(picked) == count:
            break
    return picked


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
        digits={"hausdorff": 4, "iterations": 1},
    )
    mesh_order = {m: i for i, m in enumerate(_ordered(_mesh_label(r) for r in ok))}
    tab.rows.sort(
        key=lambda rec: (mesh_order.get(rec["mesh"], 0), -to_float(rec["tau"]), -to_float(rec["t"]), rec["n"])
    )
    ctx.add_table("convergence", tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    for rec_mesh in _ordered(rec["mesh"] for rec in tab.rows):
        for n in sorted({rec["n"] for rec in tab.rows}):
            sel = [rec for rec in tab.rows if rec["mesh"] == rec_mesh and rec["n"] == n
                   and (math.isclose(to_float(rec["tau"]), 0.1) or to_float(rec["t"]) == 0)
                   and (to_float(rec["t"]) != 0 or to_float(rec["tau"]) == 0)]  # fmt: skip
            if sel:
                ctx.findings.append(
                    f"{rec_mesh}, n = {n} (τ = 10 %, t = 0 at τ = 0): K'/K0 "
                    + ", ".join(f"{to_float(r['ratio_mean']):.3f} at t = {to_float(r['t']):g}" for r in sel)
                    + "."
                )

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
        series, styles, targets, ends = {}, {}, {}, {}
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
                    if n == n_max:
                        styles[label] = {"color": colours[t], "ls": "-", "lw": 1.5}
                        ends[label] = f"t = {t:g}"
                    else:  # the smaller budget: a thin dashed line under the larger one, ending in a dot
                        styles[label] = {"color": colours[t], "ls": "--", "lw": 0.8, "marker": None}
                    if metric == "ratio_history":
                        targets[label] = t if n == n_max else None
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
            end_labels=ends,
            title=f"{ylabel} per iteration (Fig. 18): solid n = {n_max}, thin dashed the smaller n; dotted: "
            "target t"
            if metric == "ratio_history"
            else f"{ylabel} per iteration (Fig. 18)",
            what=f"{len(ok)} trials; panels mesh × τ, colour t, labels at the line ends",
            params=ctx.param_summary(ok),
        )

    if not ctx.renders:
        return
    _fig18(ok, ctx, ts)


#: Fig. 18's panels: per t row, the three columns (mesh, n, τ) as its caption states them; the t = 0 row
#: has τ = 0 in all three, so the caption's (l) repeats (k). The text says the third column compares with
#: τ = 5 %, so (l) is also shown at τ = 5 % ("text").
_FIG18_COLS = (("original", 0, 0.1, "original mesh"), ("subdivided 1-to-4", 1, 0.1, "subdivided 1-to-4"),
               ("subdivided 1-to-4", 1, 0.05, "subdivided 1-to-4"))  # fmt: skip


def _fig18(ok, ctx, ts):
    ns = sorted({int(to_float(_p(r, "iterations"))) for r in ok})
    letters = iter("abcdefghijklmnop")
    picked, where, missing = [], [], []

    def find(mesh, n, tau, t):
        for r in ok:
            if (
                _mesh_label(r) == mesh
                and int(to_float(_p(r, "iterations"))) == n
                and math.isclose(to_float(_p(r, "tau")), tau)
                and to_float(_p(r, "t")) == t
            ):
                return r
        return None

    for t in ts:
        for col, (mesh, n_idx, tau, mesh_text) in enumerate(_FIG18_COLS):
            letter = next(letters)
            n = ns[0] if n_idx == 0 else ns[-1]
            variants = [(0.0 if t == 0 else tau, "")]
            if t == 0 and col == 2:  # caption (l) = (k); the text's third column is τ = 5 %
                variants = [(0.05, "the text's τ = 5 %")]
            for tau_t, why in variants:
                r = find(mesh, n, tau_t, t)
                if r is None:
                    missing.append(f"({letter}) t = {t:g}, n = {n}, τ = {_pct(tau_t)}")
                    continue
                if all(_key(q) != _key(r) for q in picked):
                    picked.append(r)
                head = mesh_text + (f"; {why}" if why else "")
                where.append((r, (f"t = {t:g}", f"column {col + 1}"), letter, head))
    if not picked:
        return
    res = replay(picked, ctx)
    panels = {}
    for r, key, letter, head in where:
        if _key(r) in res:
            problem, result = res[_key(r)]
            panels[key] = {
                "mesh": problem.mesh,
                "curves": _curves_of(result),
                "edges": True,
                "title": panel_title(r, letter=letter, head=head, extra=_ratio_note(r)),
            }
    if panels:
        _render(
            ctx,
            "fig18",
            panels,
            picked,
            "Fig. 18: rows t, columns (original mesh, n = 20, τ = 10 %), (1-to-4 subdivided, n = 75, "
            "τ = 10 %), (subdivided, n = 75, τ = 5 %); mesh edges drawn; initial red, smoothed green",
            camera="grid",
            thickness=0.7,
            labels=False,
            cell_size=(ctx.figures.size[0], max(64, ctx.figures.size[0] // 2)),  # a short, wide curve
            paper=paper_map(
                "Fig. 18",
                [f"({ch}) as captioned" for ch in "abcdefghijk"] + ["(l) caption t = 0, n = 75, τ = 0 %"],
                [
                    (
                        "(l) in the third column's sense",
                        "t = 0, n = 75, τ = 5 % (the text: the third column "
                        "compares with τ = 5 %; the caption's (l) is identical to (k))",
                    )
                ],  # fmt: skip
                missing,
                note="The paper's short curve on its surface is not given; ours is a 45° staircase of 17 "
                "vertices on a cubic patch (δ = 0.25, surface seed 18) and the same polyline on the 1-to-4 "
                "subdivision of that patch.",
            ),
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
    ctx.findings.append(
        "K'/K0 (target t) per setting: "
        + "; ".join(
            f"{rec['group']} {to_float(rec['ratio_mean']):.3f} ({to_float(rec.get('t')):g})"
            for rec in tab.rows
        )
        + "."
    )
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
        what=f"{len(ok)} trials; means with {100 * ctx.confidence:g} % intervals",
        params=ctx.param_summary(ok),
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
            what=f"{len(ok)} trials",
            params=ctx.param_summary(ok),
        )
    if not ctx.renders:
        return
    _fig19_20(ok, ctx, groups)


#: The paper's panels of Figs. 19 and 20 and the robustness study's groups that reproduce them.
_FIG19 = (("a", "fig19-none", "no distortion"), ("b", "fig19-geometric", "geometric noise"),
          ("c", "fig19-parametric", "parametric noise"), ("d", "fig19-both", "both"))  # fmt: skip
_FIG20 = (("a", "fig20a"), ("b", "fig20b"), ("c", "fig20c"))


def _fig19_20(ok, ctx, groups):
    def first_of(g):
        cand = [r for r in ok if (r.get("group") or dataset_of(r)) == g]
        return min(cand, key=lambda r: r.get("repetition", 0)) if cand else None

    known = {g for _, g, _ in _FIG19} | {g for _, g in _FIG20} | {f"{g}-fixed" for _, g in _FIG20}
    # Fig. 19: 2 × 2 as in the paper
    picked19, panels19, missing19 = [], {}, []
    for k, (letter, g, head) in enumerate(_FIG19):
        r = first_of(g)
        if r is None:
            missing19.append(f"({letter}) {head}")
            continue
        picked19.append(r)
        panels19[(k // 2, k % 2)] = (r, letter, head)
    # Fig. 20: columns (a)-(c); rows: noise on all vertices (Table 1 protocol), curve vertices fixed
    picked20, panels20, missing20 = [], {}, []
    for col, (letter, g) in enumerate(_FIG20):
        for row, (suffix, head) in enumerate(
            (("", "noise on all vertices"), ("-fixed", "curve vertices fixed"))
        ):
            r = first_of(g + suffix)
            if r is None:
                missing20.append(f"({letter}) {head}")
                continue
            picked20.append(r)
            panels20[(row, col)] = (r, letter, head)
    others = [g for g in groups if g not in known]
    res = replay(picked19 + picked20, ctx)
    for name, layout, picked, _missing, paper in (
        ("fig19", panels19, picked19, missing19, paper_map(
            "Fig. 19", [f"({x}) {h}" for x, g, h in _FIG19 if first_of(g) is not None], [], missing19,
            note="The paper gives no noise magnitudes for Fig. 19; we use γ = 0.01 (a fifth of the grid "
            "spacing) and keep the initial curve's vertices fixed, as its text says. One of five surfaces "
            "per setting is drawn (the table averages all five).")),
        ("fig20", panels20, picked20, missing20, paper_map(
            "Fig. 20", [f"({x}) with the caption's n, t, γ, δ" for x, _ in _FIG20], [], missing20,
            note="The source does not say whether the curve's vertices were kept fixed for Fig. 20: row 1 "
            "adds noise to all vertices (Table 1 protocol), row 2 keeps the curve fixed (Fig. 19 protocol).")),
    ):  # fmt: skip
        panels = {}
        for key, (r, letter, head) in layout.items():
            if _key(r) not in res:
                continue
            problem, result = res[_key(r)]
            panels[key] = {
                "mesh": problem.mesh,
                "curves": _curves_of(result),
                "title": panel_title(r, letter=letter, head=head, extra=_ratio_note(r)),
            }
        if panels:
            _render(
                ctx, name, panels, picked,
                f"{name.replace('fig', 'Fig. ')}: first surface of each setting; initial red, smoothed green",
                labels=False, paper=paper,
            )  # fmt: skip
    if others:
        ctx.notes.append(f"robustness: groups {others} are not panels of Figs. 19/20 and are not rendered")


# ------------------------------------------------------------------------------------------------------------
# benchmark meshes (Fig. 21) and anatomical surfaces (Fig. 22)


def _by_t(rows, ctx, *, what, fig_name):
    """The table and the K'/K0-and-distance-against-t plot of Figs. 21/22; returns the ok rows."""
    ok = [r for r in rows if is_ok(r)]
    if not ok:
        ctx.notes.append(f"no trial of this study ran ({len(rows)} planned): nothing to tabulate or render")
        return []
    datasets = _ordered(dataset_of(r) for r in ok)
    several_n = len({_p(r, "iterations") for r in ok}) > 1
    fields = {"dataset": dataset_of, "t": "method_params.t", "n": "method_params.iterations"}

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
        "n": "n",
        "K0": "K0",
        "ratio": "K'/K0",
        "hausdorff": "d (mesh units)",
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
    by = ["dataset", "n", "t"] if several_n else ["dataset", "t"]
    tab = _summary(
        ok, by, metrics, fields=fields, labels=labels, confidence=ctx.confidence,
        title=f"{what}: per surface" + (", n" if several_n else "") + " and t", extra=facts,
        digits={"hausdorff": 4, "n_points": 1, "self_intersections": 1, "iterations": 1},
    )  # fmt: skip
    order = {d: i for i, d in enumerate(datasets)}
    tab.rows.sort(
        key=lambda rec: (order.get(rec["dataset"], 0), to_float(rec.get("n", 0)), -to_float(rec["t"]))
    )
    ctx.add_table(fig_name, tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    from .paper_plots import plot_category_means

    ts = sorted({to_float(r.get("t")) for r in tab.rows})
    dist = "hausdorff_edges" if "hausdorff_edges" in metrics else "hausdorff"
    plot_rows = [dict(rec, series=f"{rec['dataset']}, n = {rec['n']}" if several_n else rec["dataset"])
                 for rec in tab.rows]  # fmt: skip
    ctx.add_figure(
        f"{fig_name}-by-t",
        plot_category_means,
        plot_rows,
        category="t",
        hue="series",
        metrics=["ratio", dist],
        labels={
            "ratio": "K'/K0",
            dist: "d / mean edge length" if dist == "hausdorff_edges" else "d (mesh units)",
        },
        references={"ratio": {t: t for t in ts}},
        title=f"{what}: K'/K0 and distance against t (crosses: the target t)",
        what=f"{len(ok)} trials; markers at the run t values only",
        params=ctx.param_summary(ok),
    )
    for n in sorted({int(to_float(_p(r, "iterations"))) for r in ok}):
        sub = [rec for rec in tab.rows if int(to_float(rec.get("n", n))) == n]
        gaps = [to_float(rec["ratio_mean"]) - to_float(rec["t"]) for rec in sub]
        si = [to_float(r.get("self_intersections")) for r in ok if int(to_float(_p(r, "iterations"))) == n]
        si = [v for v in si if math.isfinite(v)]
        if gaps:
            ctx.findings.append(
                f"n = {n}: K'/K0 − t ranges over [{min(gaps):+.3f}, {max(gaps):+.3f}] across "
                f"{len(sub)} (surface, t) cells"
                + (f"; {int(sum(si))} self-intersections in {len(si)} results." if si else ".")
            )
    return ok


def _pick(ok, dataset, t, n=None):
    for r in ok:
        if (
            dataset_of(r) == dataset
            and to_float(_p(r, "t")) == t
            and (n is None or int(to_float(_p(r, "iterations"))) == n)
        ):
            return r
    return None


def _close_up_panel(problem, result, row, letter, head, *, score=None, centre=None):
    """A panel framing the part of the curves around the initial curve's most jagged point (or ``centre``)."""
    curve = getattr(result, "initial", None) or result.curve
    if centre is None:
        sc = _curve_turning(curve) if score is None else score
        centre = _close_up_centres(curve, sc, 1)[0]
    return {
        "mesh": problem.mesh,
        "curves": _curves_of(result),
        "focus_points": _window(curve, centre, 0.18),
        "tube": 0.35,
        "title": panel_title(row, letter=letter, head=head, extra=_ratio_note(row, edges=True)),
    }


def _cut_panel(problem, result, row, letter):
    """The two sides of the mesh cut along the smoothed curve (meshlines.cut.cut_mesh), pulled apart."""
    import numpy as np

    from meshlines.cut import cut_mesh

    err = None
    for tol in (1e-9, 1e-7, 1e-5):  # a curve point within tol of a vertex could leave a sliver face
        try:
            cut = cut_mesh(problem.mesh, result.curve, tol=tol)
            break
        except ValueError as e:
            err = e
    else:
        raise err
    a, b = np.asarray(cut.left.V), np.asarray(cut.right.V)
    sep = b.mean(axis=0) - a.mean(axis=0)
    P = np.asarray(result.curve.positions)
    span = float(np.linalg.norm(np.ptp(P, axis=0)))
    off = 0.25 * span * sep / max(np.linalg.norm(sep), 1e-12)
    loop = np.vstack([P, P[:1]]) if result.curve.closed else P
    return {
        "mesh": problem.mesh,
        "parts": [(a, np.asarray(cut.left.F), "#c9d4e3"), (b + off, np.asarray(cut.right.F), "#e8d3bd")],
        "curves": {"smoothed": result.curve, "smoothed (other side)": loop + off},
        "colors": {"smoothed": "#2ca02c", "smoothed (other side)": "#2ca02c"},
        "title": panel_title(row, letter=letter, head="cut along the smoothed curve",
                             extra=f"parts: {cut.left.n_faces} + {cut.right.n_faces} faces"),
    }  # fmt: skip


#: The paper's Fig. 21 panels: per mesh, t = 0.5, 0.3, 0.1 (+ cut), 0.
_FIG21 = {"cow": ("a", "b", "c", "d"), "fandisk": ("e", "f", "g", "h")}


def _benchmark(rows, ctx):
    ok = _by_t(rows, ctx, what="Benchmark meshes (Fig. 21)", fig_name="fig21")
    if not ok or not ctx.renders:
        return
    ns = sorted({int(to_float(_p(r, "iterations"))) for r in ok})
    ts = sorted({to_float(_p(r, "t")) for r in ok}, reverse=True)
    datasets = _ordered(dataset_of(r) for r in ok)
    n_cap = ns[-1]
    # the caption's runs (iterate until the target): the closed curves, which can be cut, as the paper's rows
    for n, name, label in ((n_cap, "fig21", "caption"), (ns[0], "fig21-n20", "text")):
        if name == "fig21-n20" and n == n_cap:
            continue
        picked, panels, reproduced, missing = [], {}, [], []
        for ds in datasets:
            mesh_name = ds.split("-")[0]
            letters = _FIG21.get(mesh_name, ("", "", "", ""))
            closed = "closed" in ds
            for k, t in enumerate(ts):
                r = _pick(ok, ds, t, n)
                letter = letters[k] if closed and k < 4 and t in (0.5, 0.3, 0.1, 0.0) else ""
                if r is None:
                    continue
                picked.append(r)
                panels[(ds, f"t = {t:g}")] = (r, letter)
                if t == 0.1 and closed and name == "fig21":
                    panels[(ds, "t = 0.1, cut")] = (r, (letter + " cut") if letter else "cut")
        res = replay(picked, ctx)
        grid = {}
        for key, (r, letter) in panels.items():
            if _key(r) not in res:
                continue
            problem, result = res[_key(r)]
            if key[1].endswith("cut"):
                try:
                    grid[key] = _cut_panel(problem, result, r, letter)
                    reproduced.append(f"({letter}) {key[0]}: cut along the curve")
                except (ValueError, TypeError) as e:
                    ctx.notes.append(f"{name}: the cut along {key[0]} failed ({e})")
                    missing.append(f"({letter}) {key[0]}: cut along the curve (the cut failed: {e})")
                continue
            grid[key] = {"mesh": problem.mesh, "curves": _curves_of(result),
                         "title": panel_title(r, letter=letter, extra=_ratio_note(r, edges=True))}  # fmt: skip
            if letter:
                reproduced.append(f"({letter}) {key[0]} {key[1]}")
        for mesh_name, letters in _FIG21.items():
            if not any(ds.startswith(mesh_name) and "closed" in ds for ds in datasets):
                missing += [f"({x}) {mesh_name}" for x in letters]
        if not grid:
            continue
        n_text = (f"n ≤ {n} (the caption: iterated until the desired K'/K0; a run stops when K'/K0 reaches t, "
                  "at the allowable region or when K no longer decreases)") if label == "caption" else (
                  f"n = {n} (the text's fixed budget)")  # fmt: skip
        _render(
            ctx, name, grid, picked,
            f"Fig. 21 ({label}): rows curves, columns t, {n_text}; τ = 10 %; initial red, smoothed green"
            + ("; the cut panels show the two sides of the mesh split along the smoothed curve (meshlines.cut)"
               if label == "caption" else ""),
            camera="row", labels=True,
            paper=paper_map(
                f"Fig. 21 ({label}'s n)", reproduced,
                [("the paper's curves (not given)", "farthest-point control vertices joined by Dijkstra paths, "
                  "closed (rows …-closed, the paper's layout) and open (extra rows)")],
                missing,
                note="Columns are the paper's (a)-(d) / (e)-(h)"
                + (
                    "; the extra cut column is the paper's '(c)/(g) cut along the curve' for the closed curves."
                    if label == "caption"
                    else "; the cut panels are in the caption's figure (fig21)."
                ),
            ),
        )  # fmt: skip
    # close-ups: per curve, the same part (around the initial curve's most jagged point) at every t, so the
    # t columns can be compared where the curves differ
    if not ctx.figures.close_ups:
        return
    picked, grid = [], {}
    for ds in datasets:
        for t in ts:
            r = _pick(ok, ds, t, n_cap)
            if r is not None:
                picked.append(r)
    res = replay(picked, ctx)
    centres = {}
    for r in picked:
        if _key(r) not in res:
            continue
        problem, result = res[_key(r)]
        ds = dataset_of(r)
        if ds not in centres:
            curve = getattr(result, "initial", None) or result.curve
            centres[ds] = _close_up_centres(curve, _curve_turning(curve), 1)[0]
        grid[(ds, f"t = {to_float(_p(r, 't')):g}")] = _close_up_panel(
            problem, result, r, "", "close-up", centre=centres[ds]
        )
    if grid:
        _render(
            ctx, "fig21-closeups", grid, picked,
            f"Fig. 21 close-ups: per curve the same part (around its most jagged initial point) at every t, "
            f"n ≤ {n_cap}; initial red, smoothed green",
            labels=True,
            paper=paper_map("Fig. 21 close-ups", ["the paper's 'additional close-ups' (which parts it enlarged "
                            "is not given: ours show the most jagged part, the same part in every t column)"]),
        )  # fmt: skip


#: The paper's Fig. 22 panels and our substitutes: (a) bone t = 0.1, (b) aneurysm t = 0.1, (c) liver t = 0.5,
#: (d) liver t = 0.1.
_FIG22 = (("a", "bone", 0.1, ("femur", "bone-phantom")), ("b", "aneurysm", 0.1, ("aneurysm", "vessel-phantom")),
          ("c", "liver", 0.5, ()), ("d", "liver", 0.1, ()))  # fmt: skip


def _anatomical(rows, ctx):
    ok = _by_t(rows, ctx, what="Anatomical surfaces (Fig. 22)", fig_name="fig22")
    if not ok or not ctx.renders:
        return
    datasets = _ordered(dataset_of(r) for r in ok)
    ts = sorted({to_float(_p(r, "t")) for r in ok})
    picked, keys = [], {}
    reproduced, substituted, missing = [], [], []
    letter_of = {}
    for letter, what, t, ours in _FIG22:
        avail = [d for d in ours if d in datasets]
        if not ours:
            missing.append(f"({letter}) {what} t = {t:g} (no liver surface is available)")
        elif avail and avail[0] == ours[0] and what != "bone":
            reproduced.append(f"({letter}) {what} t = {t:g} by {avail[0]}")
        elif avail:
            substituted.append((f"({letter}) {what} t = {t:g}", avail[0]))
        else:
            missing.append(f"({letter}) {what} t = {t:g} (none of {list(ours)} ran)")
        if avail:  # the first available surface stands for the paper's panel
            letter_of.setdefault((avail[0], t), letter)
    for ds in datasets:
        for t in ts:
            r = _pick(ok, ds, t)
            if r is not None:
                picked.append(r)
                keys[(ds, f"t = {t:g}")] = r
    res = replay(picked, ctx)
    grid = {}
    for key, r in keys.items():
        if _key(r) not in res:
            continue
        problem, result = res[_key(r)]
        letter = letter_of.get((key[0], to_float(_p(r, "t"))), "")
        grid[key] = {"mesh": problem.mesh, "curves": _curves_of(result),
                     "title": panel_title(r, letter=letter, extra=_ratio_note(r, edges=True))}  # fmt: skip
        if to_float(_p(r, "t")) == 0.1 and ctx.figures.close_ups:
            grid[(key[0], "t = 0.1 close-up")] = _close_up_panel(problem, result, r, "", "close-up")
    others = [d for d in datasets if not any(d in ours for *_, ours in _FIG22)]
    if others:
        substituted.append(("(c)/(d) liver (no liver surface)", "the extra rows " + ", ".join(others)))
    if grid:
        _render(
            ctx, "fig22", grid, picked,
            "Fig. 22: rows surfaces, columns t and a close-up at t = 0.1; n = 20, τ = 10 %; initial red, "
            "smoothed green; d in mesh units and in mean edge lengths",
            camera="row",
            paper=paper_map("Fig. 22", reproduced, substituted, missing,
                            note="The paper's femur is a patient's bone; ours are jigsaw_femur.stl (shared) "
                            "and a bone phantom. The paper's aneurysm neck curve is a user's; ours is a plane "
                            "loop across the sac (anatomical_loop)."),
        )  # fmt: skip


# ------------------------------------------------------------------------------------------------------------
# spline comparison (Fig. 23)


def _spline(rows, ctx):
    from .plots import plot_pareto
    from .table import Table
    from .tables import _mean_ci

    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    from .spline_findings import add_spline_findings

    add_spline_findings(rows, ctx)  # the first finding: does Fig. 23's claim hold, in numbers
    datasets = _ordered(dataset_of(r) for r in ok)
    for ds in datasets:
        sub = [r for r in ok if dataset_of(r) == ds]
        try:
            ctx.add_figure(
                f"pareto-{ds}",
                plot_pareto,
                sub,
                front=True,
                title=f"K'/K0 vs. distance, curve family {ds} (Fig. 23)",
                what=f"dataset {ds}: {len(sub)} trials; configuration means with {100 * ctx.confidence:g} % "
                "intervals, dashed: Pareto front",
                params=ctx.param_summary(sub),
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
            key = (dataset_of(r), to_float(_p(r, "t")), int(to_float(_p(r, "iterations"))))
            pairs.setdefault(key, []).append((ref, r))
    if not pairs:
        ctx.notes.append(
            "no bspline_matched trial has a lawonn2014 trial with the same t, τ and n on the same "
            "surface: the matched comparison is empty"
        )
        return
    recs = []
    for (ds, t, n), pr in sorted(
        pairs.items(), key=lambda kv: (datasets.index(kv[0][0]), kv[0][2], -kv[0][1])
    ):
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
        rec = {"dataset": ds, "t": t, "n": n, "pairs": len(pr)}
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
        rec["matched"] = f"{sum(is_matched(y) for _, y in pr)}/{len(pr)}"
        rel = [to_float(y.get("match_rel_error")) for _, y in pr]
        rel = [v for v in rel if math.isfinite(v)]
        rec["rel_error_range"] = f"{min(rel):.3g}–{max(rel):.3g}" if rel else ""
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
        {"label": "n", "key": "n"},
        {"label": "pairs", "key": "pairs"},
        est("smooth_ratio", "K'/K0 lawonn2014"),
        est("spline_ratio", "K'/K0 spline"),
        est("diff", "spline − lawonn2014"),
        est("smooth_d", "d lawonn2014", 4),
        est("spline_d", "d spline", 4),
        {"label": "|d/d* − 1| (range)", "key": "rel_error_range"},
        {"label": "matched (|d/d* − 1| ≤ tol)", "key": "matched"},
        {"label": "fit converged", "key": "converged"},
        {"label": "reference = trial", "key": "reference_consistent"},
    ]
    tab = Table(
        recs,
        title="At matched distance: lawonn2014 vs. the B-spline fitted to the same distance",
        display=display,
        caption="Pairs on the same surface: the bspline_matched trial reruns lawonn2014 with the same t, "
        "τ, n inside the trial and fits bspline_lscm in matched mode to its distance d*; 'matched' "
        "counts fits with |d/d* − 1| ≤ match_rtol (the fit's own tolerance), 'fit converged' what the fitter "
        "reported, 'reference = trial' checks that the rerun reproduced the stored lawonn2014 trial.",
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
                    "series": f"{rec['dataset']}, n = {rec['n']} · {who}",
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
        what=f"{len(used)} trials in {sum(len(p) for p in pairs.values())} pairs",
        params=ctx.param_summary(used),
    )
    _spline_findings(recs, ctx)
    if not ctx.renders:
        return
    _fig23(datasets, pairs, ctx)


def _spline_findings(recs, ctx):
    """The findings of the spline comparison (kept apart so the baselines' summary can extend it)."""
    for rec in recs:
        ctx.findings.append(
            f"{rec['dataset']}, t = {rec['t']:g}, n = {rec['n']}: K'/K0 lawonn2014 "
            f"{rec['smooth_ratio_mean']:.3f} vs. B-spline "
            f"{rec['spline_ratio_mean']:.3f} at d {rec['smooth_d_mean']:.3g} vs. {rec['spline_d_mean']:.3g}; "
            f"distance matched in {rec['matched']} pairs (|d/d* − 1| {rec['rel_error_range']})."
        )


def retraced_points(curve, *, rtol=1e-9):
    """How many points of ``curve`` have coinciding neighbours (the curve runs back along itself there)."""
    import numpy as np

    P = np.asarray(curve.positions, float)
    if len(P) < 3:
        return 0
    prev, nxt = (np.roll(P, 1, axis=0), np.roll(P, -1, axis=0)) if curve.closed else (P[:-2], P[2:])
    scale = float(np.linalg.norm(np.ptp(P, axis=0))) or 1.0
    return int((np.linalg.norm(prev - nxt, axis=1) <= rtol * scale).sum())


def match_tolerance(row):
    """The match tolerance of a bspline_matched row: its ``match_rtol`` (the fitter's default otherwise)."""
    v = to_float(_p(row, "match_rtol"))
    if math.isfinite(v):
        return v
    from meshlines.registry import get

    try:
        return float(get("bspline_lscm").defaults["match_rtol"])
    except (KeyError, ValueError, AttributeError):
        return 0.01


def is_matched(row):
    """Whether a bspline_matched row met its distance: ``|d/d* − 1| ≤`` :func:`match_tolerance`."""
    rel = to_float(row.get("match_rel_error"))
    return bool(math.isfinite(rel) and abs(rel) <= match_tolerance(row) * (1 + 1e-9))


def spline_label(row):
    """The label of the spline in Fig. 23: "matched" only when :func:`is_matched`, else what it is."""
    rel, tol = to_float(row.get("match_rel_error")), match_tolerance(row)
    if is_matched(row):
        return f"B-spline, matched (|d/d* − 1| = {abs(rel):.3g} ≤ {tol:g})"
    if math.isfinite(rel):
        return f"B-spline, NOT matched (|d/d* − 1| = {abs(rel):.3g} > {tol:g})"
    return "B-spline, NOT matched (no distance match recorded)"


def _fig23(datasets, pairs, ctx):
    import numpy as np
    from scipy.spatial import cKDTree

    picked, where = [], {}
    for ds in datasets:
        cands = [(k, v) for k, v in pairs.items() if k[0] == ds]
        if not cands:
            continue
        # the paper's setting: t closest to 0.1 at the paper's n = 20 (else the smallest n)
        (_, t, _n), pr = min(cands, key=lambda kv: (abs(kv[0][1] - 0.1), abs(kv[0][2] - 20)))
        # prefer a pair whose distance was matched; say so when none was
        good = [p for p in pr if is_matched(p[1])] or pr
        x, y = min(good, key=lambda p: p[0].get("repetition", 0))
        picked += [x, y]
        where[_key(x)] = (ds, "lawonn2014")
        where[_key(y)] = (ds, "spline")
    res = replay(picked, ctx)
    panels, reproduced, notes = {}, [], []
    for ds in datasets:
        keys = [k for k, w in where.items() if w[0] == ds and k in res]
        if len(keys) != 2:
            continue
        smooth_res = next(res[k][1] for k in keys if where[k][1] == "lawonn2014")
        spline_res = next(res[k][1] for k in keys if where[k][1] == "spline")
        problem = res[keys[0]][0]
        row = next(r for r in picked if _key(r) == keys[0])
        srow = next(r for r in picked if _key(r) == next(k for k in keys if where[k][1] == "spline"))
        slabel = spline_label(srow)
        if not is_matched(srow):
            notes.append(f"{ds}: no pair met the distance tolerance; the spline drawn is {slabel}")
        lab = f"{ds}, t = {to_float(_p(row, 't')):g}"
        init = problem.curve
        back = retraced_points(init)
        if back:
            notes.append(
                f"{ds}: the initial curve retraces itself at {back} point(s) (a Dijkstra leg that runs back "
                "along the previous one), drawn as the data has it"
            )
        all3 = {"initial": init, "smoothed (lawonn2014)": smooth_res.curve, "spline": spline_res.curve}
        cols = {
            "Init": ({"initial": init}, "initial curve"),
            "Sm.": (
                {"initial": init, "smoothed (lawonn2014)": smooth_res.curve},
                "lawonn2014 over the initial",
            ),
            "Sp.": ({"initial": init, "spline": spline_res.curve}, slabel + " over the initial"),
            "All": (all3, "all three"),
        }
        for j, (col, (cs, head)) in enumerate(cols.items()):
            panels[(lab, j)] = {"mesh": problem.mesh, "curves": cs, "title": panel_title(
                row if col != "Sp." else srow, head=f"{col}: {head}",
                extra=_ratio_note(row if col != "Sp." else srow))}  # fmt: skip
        # three enlarged views where lawonn2014 and the spline differ most
        if ctx.figures.close_ups:
            P = np.asarray(init.positions)
            d = cKDTree(np.asarray(spline_res.curve.positions)).query(np.asarray(smooth_res.curve.positions))[
                0
            ]
            near = cKDTree(P).query(np.asarray(smooth_res.curve.positions))[1]
            score = np.zeros(len(P))
            np.maximum.at(score, near, d)
            for k, c in enumerate(_close_up_centres(init, score, 3)):
                panels[(f"{ds}: enlarged", k)] = {
                    "mesh": problem.mesh, "curves": all3, "focus_points": _window(init, c, 0.15), "tube": 0.45,
                    "title": panel_title(row, head=f"enlarged view {k + 1} of 'All'"),
                }  # fmt: skip
        reproduced.append(
            f"{ds}: Init, Sm., Sp., All" + (" and three enlarged views" if ctx.figures.close_ups else "")
        )
    if panels:
        _render(
            ctx, "fig23", panels, picked,
            "Fig. 23: per curve family, the surface of the first matched pair at the t closest to 0.1; "
            "columns Init, Sm., Sp., All; below them three enlarged views where lawonn2014 and the spline "
            "differ most",
            camera="row", labels=True, thickness=2.2,
            paper=paper_map("Fig. 23", reproduced,
                            [("the paper's synthetic surface and curve (not given)",
                              "random cubic surfaces with the Table 1 zig-zag and a 5-point Dijkstra curve")],
                            note=" ".join(notes)),
        )  # fmt: skip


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
    tab.rows.sort(key=lambda rec: (to_float(rec["n"]), -to_float(rec["t"])))
    ctx.add_table("gallery", tab, f"{len(ok)} trials | {ctx.param_summary(ok)}")
    first = ok[0]
    same = [
        r
        for r in ok
        if r.get("dataset_seed") == first.get("dataset_seed")
        and r.get("dataset_params") == first.get("dataset_params")
    ]
    ratios = {
        (to_float(_p(r, "t")), int(to_float(_p(r, "iterations")))): to_float(r.get("ratio")) for r in same
    }
    bad = gallery_order_violations(ratios)
    if bad:
        ctx.findings.append(
            "gallery: t does NOT order the results: " + "; ".join(bad) + " (a user cannot choose t from it)"
        )
    else:
        ctx.findings.append(
            f"gallery: within each n, K'/K0 decreases as t decreases over all {len(ratios)} cells ("
            + "; ".join(
                f"n = {n}: " + ", ".join(f"{ratios[(t, n)]:.3f}" for t in sorted({k[0] for k in ratios}, reverse=True)
                                         if (t, n) in ratios)
                for n in sorted({k[1] for k in ratios})
            )
            + "), so t orders the smoothing as a user expects"
        )  # fmt: skip
    if not ctx.renders:
        return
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
    from .render import gallery

    opts = ctx.figures
    what = (
        f"dataset {dataset_of(first)}, dataset seed {first.get('dataset_seed')}; rows n, columns t; "
        "initial red, smoothed green (all cells: gallery.html)"
    )
    ctx.say("render  gallery")
    try:
        ctx.add_figure(
            "gallery",
            gallery,
            mesh,
            grid,
            camera=opts.camera,
            cell_size=opts.size,
            dpi=opts.dpi,
            transparent=opts.transparent,
            formats=opts.formats,
            export=opts.export_curves,
            title="Gallery over t × n (the parameter overview the domain expert asked for)",
            what=what,
            params=ctx.param_summary(same),
            paper=paper_map(
                "The gallery (§3.2.9.4: the expert 'suggested providing an overview gallery')",
                ["t × n grid with K'/K0 per cell"],
                note="The paper shows no gallery figure; this is the one its expert asked for.",
            ),
        )
    except RuntimeError as e:
        ctx.notes.append(f"gallery skipped: off-screen rendering failed ({e})")


def gallery_order_violations(ratios, *, slack=1e-9):
    """Where t does not order a gallery: ``{(t, n): K'/K0}`` → messages for each n at which K'/K0 does not
    decrease (weakly) as t decreases.

    Examples
    --------
    >>> gallery_order_violations({(0.5, 20): 0.6, (0.1, 20): 0.4, (0.0, 20): 0.41})
    ['n = 20: t = 0 gives 0.41 > 0.4 at t = 0.1']
    >>> gallery_order_violations({(0.5, 20): 0.6, (0.1, 20): 0.4})
    []
    """
    out = []
    for n in sorted({k[1] for k in ratios}):
        row = sorted(((t, v) for (t, m), v in ratios.items() if m == n and math.isfinite(v)), reverse=True)
        for (t_hi, v_hi), (t_lo, v_lo) in zip(row, row[1:], strict=False):
            if v_lo > v_hi + slack:
                out.append(f"n = {n}: t = {t_lo:g} gives {v_lo:.3g} > {v_hi:.3g} at t = {t_hi:g}")
    return out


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
