"""The ``meshlines report STUDY_OR_STORE [--out DIR]`` subcommand: :func:`add_arguments` and :func:`run`.

Wire it into the main command line with
``register_subcommand("report", HELP, add_arguments, run, description=DESCRIPTION, epilog=EPILOG)``.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["add_arguments", "run", "HELP", "DESCRIPTION", "EPILOG"]

HELP = "write a report (HTML, Markdown, CSV/LaTeX tables, figures) from a study's results"
DESCRIPTION = (
    "Read the tidy results of a study (its SQLite store, a CSV/JSON export, or a study name whose store is\n"
    "results/<name>.sqlite under the current folder) and write a report folder: index.html (one file),\n"
    "report.md, tables/*.csv|tex|md and figures/*.png. Every table and figure names the study, its seed and\n"
    "the parameters it was made from."
)
EPILOG = (
    "examples:\n"
    "  meshlines report table1-quick   # results/table1-quick.sqlite -> results/table1-quick-report/\n"
    "  meshlines report results/smoke.sqlite --out out/smoke --kind generic --no-replay"
)


def add_arguments(parser):
    """Add the ``report`` arguments to an ``argparse`` (sub)parser."""
    parser.add_argument(
        "source",
        metavar="STUDY_OR_STORE",
        help="a results store (.sqlite), a CSV/JSON export, or a study name",
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="report folder (default: <store folder>/<store name>-report)",
    )
    from .paper_kinds import PAPER_KINDS

    parser.add_argument(
        "--kind",
        choices=("auto", "table1", "generic", *PAPER_KINDS),
        default="auto",
        help="table1: compare with the paper's Table 1; generic: summary only; the others: the paper "
        "experiment of that name (default auto: from the study name in the store)",
    )
    parser.add_argument("--method", default="lawonn2014", help="method compared with the paper (lawonn2014)")
    parser.add_argument("--confidence", type=float, default=0.95, help="coverage of the intervals (0.95)")
    parser.add_argument(
        "--no-replay",
        dest="replay",
        action="store_false",
        help="do not rebuild a stored surface to render curves and convergence",
    )
    parser.add_argument(
        "--link-images",
        action="store_true",
        help="reference figures by relative path instead of embedding them in index.html",
    )
    fig = parser.add_argument_group(
        "figures", "options of the paper figures (override the study's [report.figures] table)"
    )
    fig.add_argument(
        "--camera",
        default=None,
        help="auto (fitted to the curves and their allowable region, the default), mesh, a named view "
        "(+x -x +y -y +z -z iso front back top bottom left right) or an explicit 'px,py,pz;fx,fy,fz;ux,uy,uz' "
        "(position; focal point; view up)",
    )
    fig.add_argument("--size", default=None, metavar="WxH", help="pixels of one panel rendering (640x480)")
    fig.add_argument("--dpi", type=int, default=None, help="resolution of the composed figures (150)")
    fig.add_argument(
        "--format",
        dest="formats",
        action="append",
        choices=("png", "svg", "pdf"),
        default=None,
        help="also write figures (and vector drawings of the curves, hidden parts removed) in this format; "
        "repeatable",
    )
    fig.add_argument("--transparent", action="store_true", default=None, help="transparent backgrounds")
    fig.add_argument(
        "--no-close-ups", dest="close_ups", action="store_false", default=None, help="leave out close-ups"
    )


def _resolve(source):
    from meshlines.cli import CLIError

    p = Path(source)
    if p.exists():
        return p
    if p.suffix or "/" in source:
        raise CLIError(f"{source}: no such results file or folder")
    from meshlines.studies import default_store_path

    store = default_store_path(source)
    if store.is_file():
        return store
    raise CLIError(
        f"{source}: not a file, and no store {store} for a study of that name "
        f"(run 'meshlines study run {source}' first, or pass the store's path)"
    )


def _figure_overrides(args):
    """The figure options given on the command line (None where not given)."""
    from meshlines.cli import CLIError

    out = {}
    cam = getattr(args, "camera", None)
    if cam is not None and ";" in cam:
        try:
            parts = [tuple(float(v) for v in p.split(",")) for p in cam.split(";")]
        except ValueError as e:
            raise CLIError(f"--camera: expected 'px,py,pz;fx,fy,fz;ux,uy,uz', got {cam!r}") from e
        cam = parts
    if cam is not None:
        out["camera"] = cam
    size = getattr(args, "size", None)
    if size is not None:
        try:
            w, h = (int(v) for v in size.lower().split("x"))
        except ValueError as e:
            raise CLIError(f"--size: expected WIDTHxHEIGHT in pixels, e.g. 800x600, got {size!r}") from e
        out["size"] = (w, h)
    for name in ("dpi", "formats", "transparent", "close_ups"):
        v = getattr(args, name, None)
        if v is not None:
            out[name] = tuple(v) if name == "formats" else v
    return out


def _progress():
    """Progress lines on stderr (``meshlines.cli.note``: silent under ``-q``)."""
    import meshlines.cli as cli

    note = getattr(cli, "note", None) or (lambda *lines: cli.echo(*lines, err=True))
    return lambda message: note(f"report: {message}")


def _source_meta(src):
    """The metadata of a results source (a store's ``meta()``, or what the report loader finds)."""
    if src.is_file() and src.suffix.lower() in (".sqlite", ".sqlite3", ".db"):
        from meshlines.studies import ResultsStore

        with ResultsStore(src, create=False) as store:
            return store.meta()
    from ._rows import load

    try:
        return load(src)[1]
    except (OSError, ValueError):  # the report itself says what is wrong with the source
        return {}


def _import_study_plugins(src):
    """Import the modules the study imports, so its plugin methods are registered for tables and replays."""
    from meshlines.plugins import import_study_modules

    return import_study_modules(_source_meta(src))


def run(args):
    """Write the report; prints where it went and, on stderr, what it is doing. Returns 0."""
    from meshlines.cli import CLIError, echo

    from .report import write_report

    if not 0 < args.confidence < 1:
        raise CLIError(f"--confidence: must lie in (0, 1), got {args.confidence}")
    overrides = _figure_overrides(args)
    from .figures import figure_options

    try:
        figure_options(None, **overrides)
    except ValueError as e:
        raise CLIError(f"figure options: {e}") from None
    src = _resolve(args.source)
    _import_study_plugins(src)  # the study's own methods and datasets (its 'imports'), as in its run
    if args.out is not None:
        out = Path(args.out)
    else:
        base = src if src.is_dir() else src.with_suffix("")
        out = base.parent / f"{base.name}-report"
    res = write_report(
        src,
        None,
        out,
        kind=args.kind,
        method=args.method,
        confidence=args.confidence,
        mesh_for_render="replay" if args.replay else None,
        embed_images=not args.link_images,
        figure_options=overrides,
        progress=_progress(),
    )
    echo(
        f"report        {res.html}",
        f"markdown      {res.markdown}",
        f"tables        {', '.join(sorted(res.tables)) or '(none)'}",
        f"figures       {', '.join(sorted(res.figures)) or '(none)'}",
    )
    for n in res.notes:
        echo(f"note          {n}")
    return 0
