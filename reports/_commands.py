"""Register the ``report``, ``study`` and ``demo`` subcommands with the main command line.

``demo`` is the README's main job: run the built-in ``table1-demo`` study (all 15 rows of Table 1 with three
random cubic surfaces per row) into a results store and write its report next to it.
"""

from __future__ import annotations

import time
from pathlib import Path

from meshlines.cli import CLIError, echo, register_subcommand

from . import cli as _report_cli


def _add_demo_arguments(p):
    p.add_argument("--out", metavar="DIR", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--study", default="table1-demo", help="built-in study to run (default table1-demo)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--fresh", action="store_true", help="discard earlier results in the output folder")
    from meshlines.studies.cli import add_meshes_argument

    add_meshes_argument(p)


def _run_demo(args):
    from meshlines.cli import verbosity
    from meshlines.studies import run_study
    from meshlines.studies.cli import apply_meshes_argument, exit_status

    from .report import write_report

    if args.workers is not None and args.workers < 1:
        raise CLIError(f"--workers: must be >= 1, got {args.workers}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    store = out / f"{args.study}.sqlite"
    tic = time.perf_counter()
    executor = "serial" if args.workers == 1 else "processes"
    with apply_meshes_argument(args):  # the real-mesh folder for the trials and the report's replays
        summary = run_study(
            args.study, store=store, executor=executor, workers=args.workers, fresh=args.fresh,
            rerun_skipped=True, progress=verbosity() >= 0, tty=False if verbosity() > 0 else None,
        )  # fmt: skip
        t_study = time.perf_counter() - tic
        res = write_report(store, None, out / "report", kind="table1", mesh_for_render="replay")
    t_all = time.perf_counter() - tic
    c = summary.stored
    echo(
        f"study         {args.study}: {c.get('ok', 0)} trials ok, {c.get('failed', 0) + c.get('timeout', 0)} failed, "
        f"{c.get('skipped', 0)} skipped ({summary.ran} run now, {summary.already_done} already stored)",
        f"store         {store}",
        f"report        {res.html}",
        f"markdown      {res.markdown}",
        f"time          study {t_study:.1f} s, total {t_all:.1f} s",
    )
    for n in res.notes:
        echo(f"note          {n}")
    return exit_status(summary)


def register():
    register_subcommand(
        "report",
        _report_cli.HELP,
        _report_cli.add_arguments,
        _report_cli.run,
        description=_report_cli.DESCRIPTION,
        epilog=_report_cli.EPILOG,
        replace=True,
    )
    register_subcommand(
        "demo",
        "run a small Table 1 study on built-in data and write its report",
        _add_demo_arguments,
        _run_demo,
        description=(
            "Run the built-in study table1-demo (the 15 rows of Table 1 of Lawonn et al. 2014 with three\n"
            "random cubic surfaces per row) with local worker processes, then write an HTML/Markdown report\n"
            "comparing the results with the paper's numbers."
        ),
        epilog="example (about a minute on two cores):  make demo, or: meshlines demo --out out/demo",
        replace=True,
    )
    from meshlines.studies import cli as _study_cli

    _study_cli.register(replace=True)


register()
