"""The ``meshlines study`` subcommand: ``list``, ``run``, ``status`` and ``export``.

``add_arguments(parser)`` and ``run(args)`` follow the subcommand interface of :mod:`meshlines.cli`;
:func:`register` registers them there as ``study``. Output goes through :func:`meshlines.cli.echo`; the
progress of ``run`` goes to stderr.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

__all__ = [
    "add_arguments",
    "add_meshes_argument",
    "apply_meshes_argument",
    "exit_status",
    "run",
    "register",
    "HELP",
    "DESCRIPTION",
    "EPILOG",
]

HELP = "run declarative studies (datasets x methods x repetitions) into a results store"
DESCRIPTION = (
    "Run a study described by a TOML file (or a built-in one, see 'meshlines study list') into a SQLite\n"
    "results store, one row per trial. A run resumes where the last one stopped; seeds come from the study\n"
    "seed and each trial's identity, so results do not depend on the executor or on interruptions."
)
EPILOG = (
    "examples:\n"
    "  meshlines study list\n"
    "  meshlines study run smoke\n"
    "  meshlines study run table1-quick --workers 4 --timeout 600\n"
    "  meshlines study run my_study.toml --dask tcp://scheduler:8786 --store results/my.sqlite\n"
    "  meshlines study run smoke --dask-local 2\n"
    "  meshlines study run feature-lines --meshes ~/data/meshes\n"
    "  meshlines study status smoke\n"
    "  meshlines study export smoke --csv smoke.csv --parquet smoke.parquet"
)


def _echo(*lines, err=False):
    from meshlines.cli import echo

    echo(*lines, err=err)


def _error(msg):
    from meshlines.cli import CLIError

    return CLIError(msg)


def _positive_int(text):
    import argparse

    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return v


def _positive_float(text):
    import argparse
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return v


def add_meshes_argument(p):
    """Add ``--meshes DIR``: the real-mesh folder for this run (see :func:`apply_meshes_argument`)."""
    p.add_argument(
        "--meshes",
        metavar="DIR",
        help="folder of the real meshes (default: $MESHLINES_SHARED_MESHES, else ./meshes, "
        "./../shared/meshes or the source checkout's ../shared/meshes, the first that exists)",
    )


@contextlib.contextmanager
def apply_meshes_argument(args):
    """Context manager: the real-mesh catalogue reads ``--meshes DIR`` while it is active.

    Sets ``MESHLINES_SHARED_MESHES`` to the absolute folder, which the worker processes a run starts inherit,
    and restores the previous value on exit (so a command called in-process leaves no trace). A folder that
    does not exist is a usage error. Without ``--meshes`` nothing changes.
    """
    folder = getattr(args, "meshes", None)
    if folder is None:
        yield None
        return
    from meshlines.datasets_gen.catalogue import ENV_VAR

    path = Path(folder).expanduser().absolute()
    if not path.is_dir():
        raise _error(f"--meshes: {folder} is not a folder")
    old = os.environ.get(ENV_VAR)
    os.environ[ENV_VAR] = str(path)
    try:
        yield path
    finally:
        if old is None:
            os.environ.pop(ENV_VAR, None)
        else:
            os.environ[ENV_VAR] = old


def exit_status(summary):
    """The exit status of a finished run (see :data:`meshlines.cli.EXIT_STATUS`): 3 when planned trials
    failed, timed out or did not run, else 4 when some were skipped, else 0."""
    from meshlines.cli import trial_exit_status

    # every planned trial stored as skipped was run again in this call, so this call's count is the store's
    return trial_exit_status(summary.remaining, summary.counts.get("skipped", 0))


def _verbosity(args):
    return int(getattr(args, "verbose", 0) or 0) - int(getattr(args, "quiet", 0) or 0)


def add_arguments(parser):
    """Add the ``list``, ``run``, ``status`` and ``export`` actions to ``parser``."""
    import argparse

    sub = parser.add_subparsers(dest="study_command", metavar="ACTION")
    sub.required = True
    sub.add_parser("list", help="list the built-in studies with their descriptions")

    p = sub.add_parser("run", help="run (or resume) a study")
    p.add_argument("study", metavar="NAME_OR_TOML", help="a built-in study name or a study TOML file")
    how = p.add_mutually_exclusive_group()
    how.add_argument(
        "--workers",
        type=_positive_int,
        metavar="N",
        help="local worker processes (default: all cores); 1 runs the trials one by one, in this "
        "process, or in one killable worker process when a timeout applies",
    )
    how.add_argument("--dask", metavar="ADDR", help="run on the Dask scheduler at ADDR (tcp://host:8786)")
    how.add_argument(
        "--dask-local",
        type=_positive_int,
        metavar="N",
        help="start a local Dask cluster of N worker processes on 127.0.0.1",
    )
    p.add_argument("--store", metavar="PATH", help="results file (default: results/<study>.sqlite)")
    p.add_argument("--rerun-failed", action="store_true", help="run failed and timed-out trials again")
    # skipped trials always run again (they skip at once while their cause remains); kept for old scripts
    p.add_argument("--rerun-skipped", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--fresh", action="store_true", help="discard the stored results and start over")
    p.add_argument(
        "--dry-run",
        action="store_true",
        help="print the number of planned trials (counted without expanding the plan) and exit",
    )
    p.add_argument(
        "--timeout",
        type=_positive_float,
        metavar="S",
        help="per-trial timeout in seconds (default: the study's, else none)",
    )
    add_meshes_argument(p)
    if not getattr(p, "adds_global_options", False):  # python -m meshlines.studies: a plain ArgumentParser
        p.add_argument("-q", "--quiet", action="count", default=0, help="no progress output")
        p.add_argument("-v", "--verbose", action="count", default=0, help="one progress line per trial")

    p = sub.add_parser("status", help="show how far a study's results store is")
    p.add_argument("study", metavar="NAME", help="study name or TOML file")
    p.add_argument("--store", metavar="PATH", help="results file (default: results/<study>.sqlite)")
    p.add_argument(
        "--failures",
        type=int,
        default=5,
        metavar="K",
        help="show the errors of the first K failed trials (default 5)",
    )

    p = sub.add_parser("export", help="write a study's tidy results table to CSV and/or Parquet")
    p.add_argument("study", metavar="NAME", help="study name or TOML file")
    p.add_argument("--store", metavar="PATH", help="results file (default: results/<study>.sqlite)")
    p.add_argument("--csv", metavar="F", help="CSV output file")
    p.add_argument("--parquet", metavar="F", help="Parquet output file (needs the 'parquet' extra)")


def _study_name(text):
    """The study name for NAME: the ``name`` key of a TOML file, else NAME itself."""
    if text.endswith(".toml") or Path(text).is_file():
        from .config import load_study, study_definition

        name = study_definition(text).get("name")  # without expanding the plan
        return name if isinstance(name, str) else load_study(text).name
    return text


def _store_path(args):
    from .store import default_store_path

    return Path(args.store) if args.store else default_store_path(_study_name(args.study))


def _run_list(args):
    from .config import list_studies

    studies = list_studies()
    width = max((len(s.name) for s in studies), default=0)
    _echo(*(f"{s.name:<{width}}  {s.description}" for s in studies))
    return 0


def _fmt_counts(c):
    return ", ".join(f"{k} {c.get(k, 0)}" for k in ("ok", "failed", "timeout", "skipped"))


def _run_run(args):
    from .runner import run_study

    if getattr(args, "dry_run", False):
        from .config import PLAN_MAX_TRIALS, PLAN_WARN_TRIALS, plan_size, study_definition

        size = plan_size(study_definition(args.study))
        note = " (above the limit: refused)" if size.trials > PLAN_MAX_TRIALS else (
            " (large: loading it warns)" if size.trials > PLAN_WARN_TRIALS else "")  # fmt: skip
        _echo(f"{args.study}: plans {size.describe()}{note}")
        return 0

    if args.dask is not None:
        executor, workers, address = "dask", None, args.dask
    elif args.dask_local is not None:
        executor, workers, address = "dask", args.dask_local, None
    elif args.workers == 1:
        executor, workers, address = "serial", 1, None
    else:
        executor, workers, address = "processes", args.workers or os.cpu_count() or 1, None
    verbosity = _verbosity(args)
    with apply_meshes_argument(args):
        summary = run_study(
            args.study, store=args.store, executor=executor, workers=workers, dask_address=address,
            timeout=args.timeout, rerun_failed=args.rerun_failed, rerun_skipped=True,
            fresh=args.fresh, progress=verbosity >= 0, tty=False if verbosity > 0 else None,
        )  # fmt: skip
    stored = sum(summary.stored.values())
    _echo(
        f"{summary.study}: ran {summary.ran} trials ({_fmt_counts(summary.counts)}) "
        f"in {summary.seconds:.1f} s "
        f"with the {summary.executor} executor",
        f"store {summary.store}: {stored} trials ({_fmt_counts(summary.stored)}); "
        f"{summary.planned - summary.remaining} of {summary.planned} planned trials done"
        + (f", {summary.remaining} not ok" if summary.remaining else ""),
    )
    if summary.remaining and (summary.stored.get("failed") or summary.stored.get("timeout")):
        _echo(f"see 'meshlines study status {args.study}' for the errors; '--rerun-failed' runs them again")
    skipped = summary.counts.get("skipped", 0)
    if skipped:
        _echo(
            f"{skipped} trials skipped (see 'meshlines study status {args.study}' for why); they run again by "
            "themselves on the next 'study run' once the cause is gone"
        )
    return exit_status(summary)


def _plan_from_store(store, args):
    """The study's plan: from a TOML file or built-in name when given, else from the stored definition."""
    from .config import Study, list_studies, load_study

    text = args.study
    if text.endswith(".toml") or Path(text).is_file() or text in {s.name for s in list_studies()}:
        return load_study(text)
    definition = store.meta().get("study_json")
    if not definition:
        return None
    try:
        return Study.from_dict(definition, source="store")
    except (ImportError, TypeError, ValueError):  # e.g. a method that is not registered in this process
        return None


def _run_status(args):
    from .store import ResultsStore

    path = _store_path(args)
    if not path.exists():
        raise _error(f"{path}: no results store yet; run 'meshlines study run {args.study}' first")
    with ResultsStore(path, create=False) as store:
        meta = store.meta()
        study = _plan_from_store(store, args)
        statuses = store.statuses()
        counts = store.counts()
        runs = store.runs()
        failures = store.failures()
        skips = {}
        for r in store.trial_rows():
            if r["status"] == "skipped":
                skips[r["error"]] = skips.get(r["error"], 0) + 1
    lines = [f"study        {meta.get('study')}", f"store        {path}"]
    if study is not None:
        planned = {t.key for t in study.trials()}
        done = sum(1 for k in planned if statuses.get(k) == "ok")  # skipped trials run again next time
        lines.append(f"planned      {len(planned)} trials, {done} done, {len(planned) - done} to run")
        extra = len(set(statuses) - planned)
        if extra:
            lines.append(f"not planned  {extra} stored trials are not in the current definition")
    lines.append(f"stored       {sum(counts.values())} trials ({_fmt_counts(counts)})")
    lines.append(f"seed         {meta.get('base_seed')}")
    if runs:
        last = runs[-1]
        state = last["state"]
        if state == "running":
            state = "running or killed"
        lines.append(
            f"runs         {len(runs)}; last started {last['started_at']} on {last['host']} "
            f"({last['executor']}, {state})"
        )
    if failures and args.failures > 0:
        lines.append(f"failures     {len(failures)}:")
        for key, status, error, _tb in failures[: args.failures]:
            lines.append(f"  [{status}] {key}: {error}")
        if len(failures) > args.failures:
            lines.append(f"  ... and {len(failures) - args.failures} more")
    if skips:
        lines.append(f"skipped      {sum(skips.values())} (they run again on the next 'study run'):")
        for reason, n in sorted(skips.items(), key=lambda kv: -kv[1])[: max(args.failures, 1)]:
            lines.append(f"  {n} x {reason}")
    _echo(*lines)
    return 0


def _run_export(args):
    from .store import ResultsStore, export_csv, export_parquet

    if not args.csv and not args.parquet:
        raise _error("export: give --csv F and/or --parquet F")
    path = _store_path(args)
    if not path.exists():
        raise _error(f"{path}: no results store yet; run 'meshlines study run {args.study}' first")
    with ResultsStore(path, create=False) as store:
        if args.csv:
            n = export_csv(store, args.csv)
            _echo(f"wrote {args.csv} ({n} rows)")
        if args.parquet:
            n = export_parquet(store, args.parquet)
            _echo(f"wrote {args.parquet} ({n} rows)")
    return 0


def run(args):
    """Execute ``meshlines study ACTION`` for the parsed ``args``; returns the exit status."""
    actions = {"list": _run_list, "run": _run_run, "status": _run_status, "export": _run_export}
    return actions[args.study_command](args)


def register(replace=False):
    """Register ``study`` with :func:`meshlines.cli.register_subcommand`."""
    from meshlines.cli import register_subcommand

    return register_subcommand(
        "study", HELP, add_arguments, run, description=DESCRIPTION, epilog=EPILOG, replace=replace
    )
