"""A report folder from a results table: HTML and Markdown pages, tables as CSV/LaTeX/Markdown, figures."""

from __future__ import annotations

import base64
import html
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from ._rows import dataset_of, get_field, is_ok, load, method_name, method_of, provenance, to_float
from .paper_kinds import PAPER_KINDS, detect_kind

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from meshlines.mesh import Mesh

    from .figures import FigureOptions

__all__ = ["write_report", "ReportResult"]

_KINDS = ("table1", "generic", "auto", *PAPER_KINDS)
#: Row keys that identify a trial or describe the run, never summarised as metrics.
_ID_KEYS = {
    "study",
    "trial_key",
    "plan_index",
    "group",
    "dataset_id",
    "dataset_generator",
    "dataset_params",
    "method",
    "method_id",
    "method_name",
    "method_params",
    "repetition",
    "dataset_seed",
    "method_seed",
    "status",
    "error",
    "host",
    "attempts",
    "finished_at",
    "traceback",
    "pid",
    "run_id",
}


class ReportResult(NamedTuple):
    """What :func:`write_report` wrote.

    Attributes
    ----------
    out_dir : pathlib.Path
    html : pathlib.Path
        ``index.html``, self-contained (images embedded as data URIs unless ``embed_images=False``).
    markdown : pathlib.Path
        ``report.md`` (images by relative path).
    tables : dict
        ``{name: {"csv": path, "tex": path, "md": path}}``.
    figures : dict
        ``{name: path}`` of the PNGs under ``figures/``.
    notes : list of str
        What was left out and why (e.g. no renderer available).
    """

    out_dir: Path
    html: Path
    markdown: Path
    tables: dict
    figures: dict
    notes: list


# ------------------------------------------------------------------------------------------------------------
# provenance helpers


def _params_of(row, container):
    v = row.get(container)
    if isinstance(v, str):
        try:
            v = json.loads(v)
        except json.JSONDecodeError:
            v = None
    if isinstance(v, dict):
        return v
    prefix = "method." if container == "method_params" else "dataset."
    return {k[len(prefix) :]: val for k, val in row.items() if k.startswith(prefix)}


def _param_summary(rows):
    """'fixed a=1, b=2; varied t ∈ {0, 0.1}' over the method and dataset parameters of ``rows``."""
    values = {}
    for r in rows:
        for container, tag in (("dataset_params", "dataset"), ("method_params", "method")):
            for k, v in _params_of(r, container).items():
                text = json.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else str(v)
                values.setdefault(f"{tag}.{k}", set()).add(text)
    fixed = [f"{k}={next(iter(v))}" for k, v in sorted(values.items()) if len(v) == 1]
    varied = [
        f"{k} ∈ {{{', '.join(sorted(v, key=_num_key))}}}" for k, v in sorted(values.items()) if len(v) > 1
    ]
    parts = []
    if varied:
        parts.append("varied " + "; ".join(varied))
    if fixed:
        parts.append("fixed " + ", ".join(fixed))
    return " | ".join(parts)


def _num_key(text):
    try:
        return (0, float(text), "")
    except ValueError:
        return (1, 0.0, text)


def _json_safe(value):
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, (str, int, float, bool)):
        return value
    return str(value)


# ------------------------------------------------------------------------------------------------------------
# metrics and summaries


def _metric_names(rows, meta):
    names = [m for m in (meta.get("metrics") or []) if isinstance(m, str)]
    if not names:
        for r in rows:
            for k, v in r.items():
                if k in _ID_KEYS or k.startswith(("dataset.", "method.", "wall_")) or k in names:
                    continue
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    names.append(k)
    numeric = []
    for m in names:
        if any(isinstance(r.get(m), (int, float)) and not isinstance(r.get(m), bool) for r in rows):
            numeric.append(m)
    return numeric


def _summary_table(rows, meta, confidence):
    from .tables import aggregate

    metrics = _metric_names(rows, meta)
    if not metrics:
        return None
    keyed = [
        dict(
            r,
            _dataset=dataset_of(r) or "(dataset)",
            _method=method_of(r) or "(method)",
            _group=r.get("group") or "",
        )
        for r in rows
    ]
    by = ["_group", "_dataset", "_method"] if any(r["_group"] for r in keyed) else ["_dataset", "_method"]
    tab = aggregate(keyed, by, metrics, confidence=confidence)
    labels = {"_group": "group", "_dataset": "dataset", "_method": "method"}
    for e in tab.display:
        if e.get("key") in labels:
            e["label"] = labels[e["key"]]
    # the page shows the main metrics and one trial count, so the table fits a 1280 px window; the CSV keeps
    # every column
    shown = [m for m in _MAIN_METRICS if m in metrics] or metrics[:6]
    keep = [e for e in tab.display if e.get("key") in labels]
    keep += [e for e in tab.display if e.get("mean") in {f"{m}_mean" for m in shown}]
    for e in keep:
        if e.get("mean"):
            e["label"] = e["mean"][: -len("_mean")]
    keep.append({"label": "trials", "key": f"{metrics[0]}_n"})
    tab.display = keep
    tab.title = "Summary by " + ", ".join(labels[b] for b in by)
    hidden = [m for m in metrics if m not in shown]
    if hidden:
        tab.caption = (tab.caption or "") + " Further columns in the CSV: " + ", ".join(hidden) + "."
    return tab


#: Metrics the summary table shows on the page (the CSV has all).
_MAIN_METRICS = ("K0", "K", "ratio", "hausdorff", "f1", "precision", "recall", "iterations", "seconds")


# ------------------------------------------------------------------------------------------------------------
# replay: rebuild one surface from the store and rerun its configurations (for renders and convergence)


def _replay(rows, *, kind, limit):
    """Rebuild the surface of the first ok trial and rerun every configuration stored for it.

    Returns ``(mesh, {config id: result}, {config id: row}, notes)``; ``mesh`` is None when the rows do not
    say how to rebuild their datasets.
    """
    notes = []
    first = next(
        (r for r in rows if is_ok(r) and r.get("dataset_generator") and r.get("dataset_seed") is not None),
        None,
    )
    if first is None:
        return None, {}, {}, ["renders skipped: the rows do not record dataset_generator and dataset_seed"]
    from meshlines.registry import get
    from meshlines.studies import build_dataset

    params = _params_of(first, "dataset_params")
    problem = build_dataset(first["dataset_generator"], params, rng=first["dataset_seed"])
    same = [
        r
        for r in rows
        if is_ok(r)
        and r.get("dataset_seed") == first["dataset_seed"]
        and r.get("dataset_generator") == first["dataset_generator"]
    ]
    if kind == "table1":
        same = [r for r in same if method_name(r) == method_name(first)]
    results, used = {}, {}
    for r in same:
        cfg = method_of(r)
        if cfg in results or len(results) >= limit:
            continue
        entry = get(method_name(r))
        mparams = _params_of(r, "method_params")
        if "rng" in getattr(entry, "defaults", {}) and r.get("method_seed") is not None:
            mparams["rng"] = r["method_seed"]
        results[cfg] = entry.run(problem.mesh, problem.curve, **mparams)
        used[cfg] = r
    mismatch = []
    for cfg, res in results.items():
        stored = to_float(used[cfg].get("K"))
        got = to_float(getattr(res, "K", float("nan")))
        if math.isfinite(stored) and math.isfinite(got) and abs(stored - got) > 1e-6 * max(1.0, abs(stored)):
            mismatch.append(f"{cfg}: stored K {stored:.6g}, replayed {got:.6g}")
    if mismatch:
        notes.append("replay differs from the stored results: " + "; ".join(mismatch))
    else:
        notes.append(f"replayed {len(results)} configuration(s) on one stored surface; K matches the store")
    return problem.mesh, results, used, notes


# ------------------------------------------------------------------------------------------------------------
# page assembly


def _img_src(path, base, embed):
    if embed:
        data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
        return "data:image/png;base64," + data
    return Path(os.path.relpath(path, base)).as_posix()


_PAGE_CSS = (
    "body{font:15px/1.45 system-ui,sans-serif;margin:1.5em auto;max-width:min(96vw,110em);padding:0 1em;"
    "color:#222}"
    ".findings{background:#f6f8fa;border:1px solid #ddd;padding:.2em 1em;margin:1em 0}"
    ".findings h2{margin-top:.5em;border:0}.paper-map{background:#fffbe6;border-left:3px solid #e0c050;"
    "padding:.3em .8em;font-size:.95em}"
    ".meshlines-table{font-size:.86em}.meshlines-table th{white-space:normal}"
    "h1{font-size:1.6em}h2{font-size:1.25em;margin-top:1.8em;border-bottom:1px solid #ddd}"
    "figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}"
    "figcaption{font-size:.9em;color:#444}.provenance{color:#555;font-size:.92em}"
    ".files a{margin-right:1em}.scroll{overflow-x:auto}"
    # the Table 1 tables fit a 1280 px window, so d and d % show without scrolling sideways
    "#table-table1,#table-table1_score{font-size:.8em}"
    "#table-table1 th,#table-table1 td,#table-table1_score th,#table-table1_score td{padding:.2em .35em}"
)

#: Tables printed right after the findings, before the run details (the Table 1 scorecard).
_TOP_TABLES = ("table1_score",)


def write_report(
    rows: list[dict[str, Any]] | tuple[list[dict[str, Any]], dict[str, Any]] | str | os.PathLike[str],
    meta: dict[str, Any] | None,
    out_dir: str | os.PathLike[str],
    *,
    kind: str = "table1",
    mesh_for_render: Mesh | tuple[ArrayLike, ArrayLike] | str | None = None,
    curves_for_render: dict[str, Any] | None = None,
    histories: dict[str, Any] | None = None,
    title: str | None = None,
    method: str = "lawonn2014",
    fields: dict[str, Any] | None = None,
    confidence: float = 0.95,
    embed_images: bool = True,
    replay_limit: int = 12,
    figure_options: FigureOptions | dict[str, Any] | None = None,
    progress: Callable[[str], object] | None = None,
) -> ReportResult:
    """Write a report folder for a study's results.

    Parameters
    ----------
    rows : list of dict, (rows, meta), or path
        The tidy results (see :func:`meshlines.reports._rows.load`; a results store path works too).
    meta : dict or None
        Run metadata: ``study``, ``base_seed`` (or ``seed``), ``versions`` ... (merged over what ``rows``
        brings when it is a path).
    out_dir : str or os.PathLike
        Folder to write (created; existing files of the same names are replaced).
    kind : {"table1", "generic", "auto", "convergence", "robustness", "benchmark-meshes", "anatomical", \
"spline-comparison", "gallery"}, optional
        ``"table1"`` (default): the Table 1 comparison with the paper (table, figure) plus the generic
        summary;
        ``"generic"``: the summary by (group,) dataset and method, and the K'/K0-vs-distance figure;
        the paper kinds: the generic summary plus the tables, figures and renders of that experiment
        (:mod:`meshlines.reports.paper_kinds`; their renders need ``mesh_for_render="replay"``).
        ``"auto"`` picks the paper kind whose name the study name contains
        (:func:`~meshlines.reports.paper_kinds.detect_kind`), else ``"table1"`` when the study name contains
        ``table1`` or any row matches a Table 1 setting, else ``"generic"``.
    mesh_for_render : Mesh, (V, F), "replay" or None, optional
        ``None``: no renders. A mesh: render ``curves_for_render`` on it. ``"replay"``: rebuild the surface of
        the first stored trial from its dataset generator, parameters and seed, rerun every configuration
        stored for that surface (checking that K matches the store), and render a gallery over t × n plus
        a convergence figure from the replayed histories. Renders need the ``render`` extra; without it the
        report is written without them and says so.
    curves_for_render : dict, optional
        ``{label: curve}`` for an explicit ``mesh_for_render``.
    histories : dict, optional
        ``{label: history or histories}`` for a convergence figure (see
        :func:`~meshlines.reports.plot_convergence`).
    title : str, optional
        Page title (default from the study name).
    method : str, optional
        The method compared with the paper in ``"table1"`` reports.
    fields : dict, optional
        Field overrides for :func:`~meshlines.reports.table1_comparison`.
    confidence : float, optional
        Coverage of every interval (default 0.95).
    embed_images : bool, optional
        Embed the figures in ``index.html`` as base64 data URIs (default), so the page is one file; with
        ``False`` it references ``figures/*.png`` by relative path.
    replay_limit : int, optional
        At most this many configurations are rerun by ``"replay"`` (at least 24 for the paper kinds, whose
        renders pick their trials: at most one per panel).
    figure_options : FigureOptions or dict, optional
        Camera, panel size, DPI, formats (PNG/SVG/PDF), transparent background of the paper figures
        (:class:`~meshlines.reports.figures.FigureOptions`); a dict is merged over the study's own
        ``[report.figures]`` table, which is the default.
    progress : callable, optional
        ``progress(message)`` is called as each table and figure is written (the CLI prints to stderr).

    Returns
    -------
    ReportResult

    Notes
    -----
    Folder layout::

        out_dir/
            index.html          self-contained page: provenance, tables, figures (data URIs)
            report.md           the same content in Markdown, figures by relative path
            meta.json           the run metadata the report was made from
            tables/<name>.csv   raw columns at full precision, plain CSV (pandas.read_csv reads it)
            tables/<name>.csv-metadata.json   its title, caption, notes and column labels
            tables/<name>.tex   LaTeX table float
            tables/<name>.md    Markdown table
            figures/<name>.png  table1.png, pareto.png, convergence.png, render.png, gallery.png; the
                                paper kinds add their own (e.g. fig18.png, fig21-renders.png)
            figures/gallery.html and figures/gallery_cells/*.png (with a gallery)

    Every table caption and figure caption starts with the provenance line (study, seed, versions) and the
    parameters (varied and fixed) of the rows it was made from.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> rows = [{"method": f"lawonn2014[t={t}]", "dataset_id": "grid", "repetition": r, "K0": 10.0,
    ...          "K": 10.0 * t + r, "ratio": t + r / 10, "hausdorff": 0.01 / (t + 0.1)}
    ...         for t in (0.5, 0.1) for r in range(2)]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = write_report(rows, {"study": "demo", "seed": 1}, d, kind="generic")
    ...     sorted(res.tables), sorted(res.figures), res.html.name
    (['summary'], ['pareto'], 'index.html')
    """
    from .plots import plot_convergence, plot_pareto, plot_table1
    from .tables import table1_comparison
    from .writers import TABLE_CSS, to_csv, to_html, to_latex, to_markdown

    if kind not in _KINDS:
        raise ValueError(f"kind: unknown option {kind!r}; choose one of {list(_KINDS)}")
    rows, meta = load(rows, meta)
    out = Path(out_dir)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    study = meta.get("study") or meta.get("study_name") or "results"
    notes = []
    n_ok = sum(1 for r in rows if is_ok(r))
    prov = provenance(meta)
    params = _param_summary(rows)

    if kind == "auto":
        kind = detect_kind(study) or "generic"
        if kind == "generic" and (
            "table1" in str(study).lower().replace("_", "").replace("-", "")
            or _matches_table1(rows, method, fields)
        ):
            kind = "table1"

    tables, figures, fig_captions, table_objs = {}, {}, {}, []
    findings, paper_maps = [], {}
    say = progress if callable(progress) else (lambda _msg: None)
    from .figures import FigureOptions, study_figure_options

    if isinstance(figure_options, FigureOptions):
        fig_opts = figure_options
    else:
        fig_opts = study_figure_options(meta, **(figure_options or {}))

    def add_table(name, tab, what):
        say(f"table   {name}")
        tab.caption = f"{prov} · {what} | {tab.caption}" if tab.caption else f"{prov} · {what}"
        paths = {
            "csv": out / "tables" / f"{name}.csv",
            "tex": out / "tables" / f"{name}.tex",
            "md": out / "tables" / f"{name}.md",
        }
        to_csv(tab, paths["csv"])
        to_latex(tab, paths["tex"], label=f"tab:{name}")
        to_markdown(tab, paths["md"])
        tables[name] = paths
        table_objs.append((name, tab))

    def add_figure(name, fn, *args, what, params=None, paper=None, **kwargs):
        # the image carries the provenance and what it shows; the parameter list goes to the page only
        caption = f"{prov} · {what}"
        path = out / "figures" / f"{name}.png"
        say(f"figure  {name}")
        try:
            fn(*args, path, caption=caption, **kwargs)
        except ImportError as e:
            notes.append(f"figure {name} skipped: {e}")
            return
        figures[name] = path
        fig_captions[name] = caption + (f" | parameters: {params}" if params else "")
        if paper:
            paper_maps[name] = paper

    ok_rows = [r for r in rows if is_ok(r)]
    if kind == "table1":
        t1_rows = [r for r in ok_rows if method is None or method_name(r) in ("", method)]
        t1 = table1_comparison(rows, method=method, fields=fields, confidence=confidence)
        what = f"{len(t1_rows)} trials of {method} | {_param_summary(t1_rows) or params}"
        if not any(r["n"] for r in t1):
            notes.append("no result row matches a Table 1 setting (n, t, δ, γp, γg): the comparison is empty")
        from .table1_score import scorecard_table

        score = scorecard_table(t1, t1_rows, method=method, fields=fields)
        add_table("table1_score", score, what)  # the scorecard heads the page (_TOP_TABLES)
        add_table("table1", t1, what)
        add_figure("table1", plot_table1, t1, what=f"{len(t1_rows)} trials of {method}",
                   params=_param_summary(t1_rows) or params)  # fmt: skip
        findings.extend([score.sentence, score.structure_text, score.spread_text, score.fold_text])
        findings.extend(_table1_findings(t1))
    summary = _summary_table(rows, meta, confidence)
    if summary is not None:
        add_table("summary", summary, f"{n_ok} ok trials of {len(rows)} | {params}")
    paper = kind in PAPER_KINDS
    if paper:
        from .paper_kinds import ReportContext, build_sections

        ctx = ReportContext(
            add_table=add_table, add_figure=add_figure, param_summary=_param_summary, notes=notes, meta=meta,
            confidence=confidence, renders=mesh_for_render == "replay",
            replay_limit=max(int(replay_limit), 24), figures=fig_opts, findings=findings, say=say,
        )  # fmt: skip
        build_sections(kind, rows, ctx)
    if not paper and any(math.isfinite(to_float(get_field(r, "hausdorff", None))) for r in ok_rows):
        pareto_kw = {}
        group_names = {r.get("group") or dataset_of(r) for r in ok_rows}
        if len(group_names) > 1:
            # points of different datasets are not comparable: one point per (group, configuration), coloured
            # by group (by method when there are several methods), and no common Pareto front
            several_methods = len({method_name(r) for r in ok_rows}) > 1
            pareto_kw = dict(
                by=lambda r: f"{r.get('group') or dataset_of(r)}: {method_of(r)}",
                front=False,
                color_by=None if several_methods else (lambda r: r.get("group") or dataset_of(r)),
            )
        try:
            add_figure(
                "pareto",
                plot_pareto,
                rows,
                confidence=confidence,
                **pareto_kw,
                what=f"{n_ok} ok trials; points are configuration means with {100 * confidence:g} % "
                "intervals",
                params=params,
            )
        except ValueError as e:
            notes.append(f"figure pareto skipped: {e}")

    # renders and convergence
    replay_hist = None
    if isinstance(mesh_for_render, str) and paper:
        if mesh_for_render != "replay":
            raise ValueError(
                f"mesh_for_render: unknown option {mesh_for_render!r}; use a mesh, 'replay' or None"
            )
    elif isinstance(mesh_for_render, str):
        if mesh_for_render != "replay":
            raise ValueError(
                f"mesh_for_render: unknown option {mesh_for_render!r}; use a mesh, 'replay' or None"
            )
        try:
            mesh, results, used, rnotes = _replay(rows, kind=kind, limit=replay_limit)
        except (ImportError, ValueError, KeyError, TypeError) as e:
            mesh, results, used, rnotes = None, {}, {}, [f"replay failed: {e}"]
        notes.extend(rnotes)
        if results:
            first = next(iter(used.values()))
            what = (
                f"dataset {dataset_of(first)} {first.get('dataset_params', '')}, repetition "
                f"{first.get('repetition')}, dataset seed {first.get('dataset_seed')}"
            )
            replay_hist = {cfg: res for cfg, res in results.items() if getattr(res, "history", None)}
            grid = _tn_grid(results, used)
            if grid is not None and len(grid) > 1:
                _add_gallery(out, mesh, grid, f"{prov} · {what}", figures, fig_captions, notes)
            else:
                from .render import _ORDER, CURVE_COLORS

                res0 = next(iter(results.values()))
                initial = getattr(res0, "initial", None)
                curves = {"initial": initial if initial is not None else problem_curve(res0)}
                colors = {"initial": CURVE_COLORS["initial"]}
                n_smooth = 0
                for i, (c, r) in enumerate(results.items()):
                    curves[c] = r.curve
                    if "spline" in c.lower():
                        colors[c] = CURVE_COLORS["spline"]
                    else:
                        colors[c] = CURVE_COLORS["smoothed"] if n_smooth == 0 else _ORDER[3 + i % 5]
                        n_smooth += 1
                _add_render(
                    out, mesh, curves, f"{prov} · {what}", figures, fig_captions, notes, colors=colors
                )
    elif mesh_for_render is not None:
        if not curves_for_render:
            raise ValueError("curves_for_render: give {label: curve} to render on mesh_for_render")
        _add_render(
            out,
            mesh_for_render,
            curves_for_render,
            f"{prov} · explicit curves {sorted(curves_for_render)}",
            figures,
            fig_captions,
            notes,
        )
    hist = histories if histories is not None else replay_hist
    if hist:
        targets = {}
        for label in hist:
            try:
                targets[label] = float(_config_param(label, "t"))
            except (TypeError, ValueError):
                pass
        add_figure(
            "convergence",
            plot_convergence,
            hist,
            targets=targets or None,
            what=("histories replayed from the store" if histories is None else "histories given"),
            params=params,
        )

    if not findings:
        findings.append(_generic_findings(rows, n_ok))
    say("pages   index.html, report.md")
    with open(out / "meta.json", "w", encoding="utf-8") as fh:
        json.dump(_json_safe(meta), fh, indent=2, sort_keys=True)

    page_title = title or f"meshlines report: {study}"
    html_path = out / "index.html"
    md_path = out / "report.md"
    _write_html(
        html_path,
        page_title,
        prov,
        meta,
        rows,
        n_ok,
        kind,
        table_objs,
        tables,
        figures,
        fig_captions,
        notes,
        embed_images,
        TABLE_CSS,
        to_html,
        findings,
        paper_maps,
    )
    _write_markdown(
        md_path,
        page_title,
        prov,
        rows,
        n_ok,
        kind,
        table_objs,
        tables,
        figures,
        fig_captions,
        notes,
        to_markdown,
        findings,
        paper_maps,
    )
    return ReportResult(out, html_path, md_path, tables, figures, notes)


def _matches_table1(rows, method, fields):
    from .tables import table1_comparison

    try:
        tab = table1_comparison(rows[:2000], method=method, fields=fields)
    except (ValueError, TypeError, KeyError):
        return False
    return any(r["n"] > 0 for r in tab)


def _config_param(cfg, name):
    from meshlines.registry import parse_config_id

    try:
        return parse_config_id(cfg)[1].get(name)
    except ValueError:
        return None


def _tn_grid(results, used):
    """``{(t, n): result}`` when the replayed configurations differ by t and iterations only."""
    grid = {}
    for cfg, res in results.items():
        t = get_field(used[cfg], ("method_params.t",), None)
        n = get_field(used[cfg], ("method_params.iterations",), None)
        if t is None or n is None:
            return None
        grid[(float(t), int(n))] = res
    return grid


def problem_curve(result):
    """The curve a result started from (``initial``), or its own curve when it does not say."""
    initial = getattr(result, "initial", None)
    return initial if initial is not None else result.curve


def _add_render(out, mesh, curves, caption, figures, fig_captions, notes, colors=None):
    from .render import render_curves

    path = out / "figures" / "render.png"
    try:
        render_curves(mesh, curves, path, caption=caption, colors=colors)
    except ImportError as e:
        notes.append(f"render skipped: {e}")
        return
    except RuntimeError as e:  # an off-screen context that cannot be created
        notes.append(f"render skipped: off-screen rendering failed ({e})")
        return
    figures["render"] = path
    fig_captions["render"] = caption + " · initial curve red, smoothed green, spline blue"


def _add_gallery(out, mesh, grid, caption, figures, fig_captions, notes):
    from .render import gallery

    path = out / "figures" / "gallery.png"
    try:
        gallery(mesh, grid, path, caption=caption)
    except ImportError as e:
        notes.append(f"gallery skipped: {e}")
        return
    except RuntimeError as e:
        notes.append(f"gallery skipped: off-screen rendering failed ({e})")
        return
    figures["gallery"] = path
    fig_captions["gallery"] = (
        caption + " · rows t, columns n; initial red, smoothed green (cells: gallery.html)"
    )


def _meta_lines(meta):
    study = meta.get("study") or meta.get("study_name") or "(unnamed)"
    seed = meta.get("base_seed", meta.get("seed"))
    lines = [("study", study), ("seed", "(not recorded)" if seed is None else seed)]
    keys = ("study_source", "created_at", "updated_at", "store")
    lines += [(k, meta[k]) for k in keys if meta.get(k) not in (None, "")]
    for k in ("versions", "machine"):
        v = meta.get(k)
        if isinstance(v, dict) and v:
            lines.append((k, ", ".join(f"{a} {b}" for a, b in sorted(v.items()))))
    return lines


def _write_html(
    path,
    title,
    prov,
    meta,
    rows,
    n_ok,
    kind,
    table_objs,
    tables,
    figures,
    captions,
    notes,
    embed,
    table_css,
    to_html,
    findings=(),
    paper_maps=None,
):
    e = html.escape
    paper_maps = paper_maps or {}
    base = path.parent
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(title)}</title>",
        f"<style>{_PAGE_CSS}{table_css}</style></head><body>",
        f"<h1>{e(title)}</h1>",
        f'<p class="provenance">{e(prov)} · {n_ok} ok trials of {len(rows)} · report kind {e(kind)}</p>',
        '<section class="findings"><h2>Findings</h2><ul>'
        + "".join(f"<li>{e(f)}</li>" for f in findings)
        + "</ul></section>",
    ]

    def put_table(name, tab):
        parts.append(f"<h2>{e(tab.title or name)}</h2>")
        links = " ".join(
            f'<a href="{e(Path(os.path.relpath(p, base)).as_posix())}">{fmt}</a>'
            for fmt, p in tables[name].items()
        )
        parts.append(f'<p class="files">files: {links}</p>')
        parts.append('<div class="scroll">' + to_html(tab, table_id=f"table-{name}") + "</div>")

    for name, tab in table_objs:
        if name in _TOP_TABLES:
            put_table(name, tab)
    parts += [
        '<h2>Run</h2><table class="meshlines-table">',
        "<thead><tr><th>item</th><th>value</th></tr></thead><tbody>",
    ]
    for k, v in _meta_lines(meta):
        parts.append(
            f'<tr><th>{e(k)}</th><td style="text-align:left;white-space:normal">{e(str(v))}</td></tr>'
        )
    parts.append(f'<tr><th>trials</th><td style="text-align:left">{n_ok} ok of {len(rows)}</td></tr>')
    parts.append("</tbody></table>")
    for name, tab in table_objs:
        if name not in _TOP_TABLES:
            put_table(name, tab)
    for name, p in figures.items():
        parts.append(f"<h2>Figure: {e(name)}</h2>")
        if name in paper_maps:
            parts.append(f'<p class="paper-map">{e(paper_maps[name])}</p>')
        parts.append(
            f'<figure><img src="{_img_src(p, base, embed)}" alt="{e(name)}">'
            f"<figcaption>{e(captions.get(name, prov))}</figcaption></figure>"
        )
        if name == "gallery":
            gal = p.with_suffix(".html")
            if gal.is_file():
                parts.append(
                    f'<p><a href="{e(Path(os.path.relpath(gal, base)).as_posix())}">all gallery cells</a></p>'
                )
    if notes:
        parts.append("<h2>Notes</h2><ul>" + "".join(f"<li>{e(n)}</li>" for n in notes) + "</ul>")
    parts.append("</body></html>")
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")


def _md_text(s):
    from .writers import _md_no_html

    text = str(s).replace("\\", "\\\\").replace("*", "\\*").replace("_", "\\_").replace("\n", " ")
    return _md_no_html(text)


def _write_markdown(
    path, title, prov, rows, n_ok, kind, table_objs, tables, figures, captions, notes, to_markdown,
    findings=(), paper_maps=None,
):  # fmt: skip
    base = path.parent
    paper_maps = paper_maps or {}
    from .writers import _md_no_html

    summary = _md_text(f"{prov} · {n_ok} ok trials of {len(rows)} · report kind {kind}")
    lines = [f"# {_md_no_html(title)}", "", summary, "", "## Findings", ""]
    lines += [f"- {_md_text(f)}" for f in findings] + [""]
    top = [(n, t) for n, t in table_objs if n in _TOP_TABLES]
    for name, tab in top + [(n, t) for n, t in table_objs if n not in _TOP_TABLES]:
        lines += [f"## {_md_no_html(tab.title or name)}", ""]
        links = " · ".join(
            f"[{fmt}]({Path(os.path.relpath(p, base)).as_posix()})" for fmt, p in tables[name].items()
        )
        lines += [f"Files: {links}", "", to_markdown(tab).rstrip("\n"), ""]
    for name, p in figures.items():
        rel = Path(os.path.relpath(p, base)).as_posix()
        lines += [
            f"## Figure: {name}",
            "",
            *([_md_text(paper_maps[name]), ""] if name in paper_maps else []),
            f"![{name}]({rel})",
            "",
            f"*{_md_text(captions.get(name, prov))}*",
            "",
        ]
    if notes:
        lines += ["## Notes", ""] + [f"- {_md_text(n)}" for n in notes] + [""]
    path.write_text("\n".join(lines), encoding="utf-8")


def _table1_findings(t1):
    """One sentence on how many published Table 1 values lie outside our intervals."""
    recs = list(getattr(t1, "rows", t1))
    outside = total = 0
    for r in recs:
        for k, v in r.items():
            if k.endswith("_outside") and v is not None:
                total += 1
                outside += bool(v)
    with_trials = sum(1 for r in recs if r.get("n"))
    if total:
        return [
            f"{total - outside} of {total} published Table 1 values lie inside our intervals (widened by "
            f"the paper's rounding) and {outside} outside, over the "
            f"{with_trials} of {len(recs)} rows that have trials (the Table 1 comparison lists which)."
        ]
    return [f"{with_trials} of {len(recs)} Table 1 rows have trials; no interval to compare with."]


def _generic_findings(rows, n_ok):
    """The fallback finding: how many trials ran, and the range of K'/K0 over them."""
    ratios = [to_float(r.get("ratio")) for r in rows if is_ok(r)]
    ratios = [v for v in ratios if math.isfinite(v)]
    text = f"{n_ok} of {len(rows)} trials ran."
    if ratios:
        med = sorted(ratios)[len(ratios) // 2]
        text += f" K'/K0 ranges over [{min(ratios):.3f}, {max(ratios):.3f}] (median {med:.3f})."
    return text
