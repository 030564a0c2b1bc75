"""Run a study: plan its trials, skip the finished ones, execute the rest and store each as it finishes."""

from __future__ import annotations

import contextlib
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .config import load_study
from .executors import DaskExecutor, ProcessExecutor, SerialExecutor, make_executor
from .progress import ProgressPrinter
from .store import ResultsStore, default_store_path
from .trial import environment_versions

__all__ = ["run_study", "RunSummary"]


@dataclass
class RunSummary:
    """What one :func:`run_study` call did.

    Attributes
    ----------
    study : str
    store : pathlib.Path
    run_id : int
    planned : int
        Trials in the study's plan.
    already_done : int
        Planned trials found in the store and not re-run.
    ran : int
        Trials executed in this call.
    counts : dict
        Statuses of the trials executed in this call.
    stored : dict
        Statuses of all trials in the store afterwards.
    remaining : int
        Planned trials not stored as ``ok`` or ``skipped`` afterwards (failed, timed out or not run).
    not_planned : int
        Stored trials that are not in the current plan (from an earlier version of the study).
    seconds : float
        Wall time of the call.
    executor : str
    """

    study: str
    store: Path
    run_id: int
    planned: int
    already_done: int
    ran: int
    counts: dict = field(default_factory=dict)
    stored: dict = field(default_factory=dict)
    remaining: int = 0
    not_planned: int = 0
    seconds: float = 0.0
    executor: str = "serial"

    @property
    def complete(self):
        """True when every planned trial is stored as ``ok`` or ``skipped``."""
        return self.remaining == 0


@contextlib.contextmanager
def _exclusive_run(path):
    """Hold an exclusive lock on the store file itself for the duration of a run.

    Two runs writing one store at once would race on schema changes and run trials twice, so a second run is
    refused with a clear error while the first holds the lock (POSIX ``flock``, released when the process
    ends, also when it is killed). The lock is taken on the database file (its inode), created empty when
    missing, so a symbolic link, a hard link or another spelling of the path is the same store. ``flock``
    locks are independent of the POSIX record locks SQLite takes on the same file, and the descriptor is
    closed only after the store's connection is.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: no locking
        yield
        return
    real = Path(path).resolve()
    if real.is_dir():
        raise ValueError(f"store {path}: is a directory, not a results store file")
    real.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(real, os.O_RDONLY | os.O_CREAT, 0o666)
    except OSError as e:
        raise ValueError(f"store {path}: cannot open it to lock it ({e.strerror})") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            same = "" if str(real) == str(path) else f" (the file {real})"
            raise ValueError(
                f"store {path}: another 'study run' is writing it{same}; wait for that run to finish, or use "
                "another --store"
            ) from None
        yield
    finally:
        os.close(fd)


def run_study(
    study: Any,
    *,
    store: str | os.PathLike[str] | None = None,
    executor: Any = "processes",
    workers: int | None = None,
    dask_address: str | None = None,
    timeout: float | None = None,
    rerun_failed: bool = False,
    rerun_skipped: bool = False,
    fresh: bool = False,
    progress: Any = True,
    tty: bool | None = None,
) -> RunSummary:
    """Run the trials of ``study`` that the store does not hold yet.

    Parameters
    ----------
    study : str, os.PathLike, dict or Study
        A built-in name, a TOML file, a definition dict or a :class:`Study` (see :func:`load_study`).
    store : str or os.PathLike, optional
        The SQLite results file (default ``results/<study name>.sqlite`` under the current directory).
    executor : {'serial', 'processes', 'dask'} or executor object, optional
        How to run the trials (default local worker processes, one per core). An object with
        ``run(items, on_done, *, timeout, tick)`` (e.g. :class:`ProcessExecutor`) is used as given.
    workers : int, optional
        Processes for ``'processes'`` (default all cores) or for a local Dask cluster.
    dask_address : str, optional
        Scheduler address for ``'dask'`` (``tcp://host:8786``); without it a local cluster is started.
    timeout : float, optional
        Per-trial timeout in seconds (default: the study's ``timeout``, else none). An overrunning trial is
        recorded with status ``timeout`` and the study goes on.
    rerun_failed : bool, optional
        Run again the trials stored as ``failed`` or ``timeout``.
    rerun_skipped : bool, optional
        Run again the trials stored as ``skipped`` (e.g. once the shared meshes are present).
    fresh : bool, optional
        Discard everything in the store first.
    progress : bool or file-like, optional
        Report progress to ``sys.stderr`` (True), not at all (False), or to the given stream.
    tty : bool, optional
        Force the progress display mode (default: whether the stream is a terminal).

    Returns
    -------
    RunSummary

    Notes
    -----
    Each finished trial is committed in its own transaction by this process, so a run that is killed keeps
    every trial that finished and a new call resumes with the rest. Seeds come from the trials' identities,
    so the results do not depend on the executor, the number of workers or on interruptions.

    Worker processes are started with ``forkserver`` (or ``spawn``), which imports the main module of the
    calling program again: a script that calls ``run_study`` with the process executor needs the usual
    ``if __name__ == "__main__":`` guard. Methods and dataset factories registered outside meshlines (for
    example in a test module) are imported by every worker from their module or file.

    Examples
    --------
    >>> import tempfile, os
    >>> from meshlines.studies import run_study, load_results
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = os.path.join(d, "smoke.sqlite")
    ...     summary = run_study("smoke", store=path, executor="serial", progress=False)
    ...     again = run_study("smoke", store=path, executor="serial", progress=False)
    ...     rows = load_results(path)
    >>> summary.ran, again.ran, again.already_done, len(rows), {r["status"] for r in rows}
    (8, 0, 8, 8, {'ok'})
    """
    tic = time.perf_counter()
    study = load_study(study)
    path = Path(store) if store is not None else default_store_path(study.name)
    if timeout is None:
        timeout = study.timeout
    if timeout is not None and not timeout > 0:
        raise ValueError(f"timeout: expected a positive number of seconds, got {timeout!r}")
    if isinstance(executor, str):
        ex = make_executor(executor, workers=workers, address=dask_address)
    elif isinstance(executor, (SerialExecutor, ProcessExecutor, DaskExecutor)) or hasattr(executor, "run"):
        ex = executor
    else:
        raise TypeError(f"executor: expected a name or an executor object, got {type(executor).__name__}")
    versions = environment_versions()
    redo = set()
    if rerun_failed:
        redo |= {"failed", "timeout"}
    if rerun_skipped:
        redo.add("skipped")
    with _exclusive_run(path), ResultsStore(path) as s:
        s.init_study(study, fresh=fresh, versions=versions)
        trials = study.trials()
        stored = s.statuses()
        todo = [t for t in trials if t.key not in stored or stored[t.key] in redo]
        planned_keys = {t.key for t in trials}
        imports = study.worker_imports()
        items = [(t, t.spec(study.metrics, imports)) for t in todo]
        run_id = s.begin_run(
            executor=getattr(ex, "name", type(ex).__name__), workers=getattr(ex, "workers", None),
            timeout=timeout, planned=len(trials), to_run=len(items), versions=versions,
        )  # fmt: skip
        counts = {"ok": 0, "failed": 0, "timeout": 0, "skipped": 0}
        printer = None
        if progress:
            printer = ProgressPrinter(
                len(items), label=study.name, stream=None if progress is True else progress, tty=tty
            )
            printer.begin(
                f"study {study.name}: {len(trials)} trials planned, {len(trials) - len(items)} already in "
                f"{path}, running {len(items)} ({getattr(ex, 'name', 'custom')} executor"
                + (f", timeout {timeout:g} s" if timeout else "")
                + ")"
            )

        def on_done(trial, record):
            s.write(trial, record, study=study.name, run_id=run_id)
            counts[record["status"]] = counts.get(record["status"], 0) + 1
            if printer is not None:
                printer.update(
                    trial.key, record["status"], record.get("wall_total"), error=record.get("error")
                )

        state = "interrupted"
        try:
            ex.run(items, on_done, timeout=timeout, tick=None if printer is None else printer.tick)
            state = "finished"
        finally:
            s.end_run(run_id, state)
            if printer is not None:
                printer.close()
        after = s.statuses()
        stored_counts = s.counts()
    return RunSummary(
        study=study.name,
        store=path,
        run_id=run_id,
        planned=len(trials),
        already_done=len(trials) - len(items),
        ran=len(items),
        counts=counts,
        stored=stored_counts,
        remaining=sum(1 for k in planned_keys if after.get(k) not in ("ok", "skipped")),
        not_planned=len(set(after) - planned_keys),
        seconds=time.perf_counter() - tic,
        executor=getattr(ex, "name", type(ex).__name__),
    )
