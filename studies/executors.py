"""Executors run trial specifications and hand each outcome record back to the submitting process.

Every executor calls :func:`~meshlines.studies.trial.execute_trial` on the same plain specification, so the
numbers do not depend on the executor; only the submitting process writes to the store.

``SerialExecutor``
    Runs the trials one after the other in this process; with a timeout, in one worker process that is killed
    (and replaced) when a trial overruns.
``ProcessExecutor``
    A pool of local worker processes (``forkserver`` on POSIX, else ``spawn``; default: one per core). Each
    worker runs one trial at a time, so an overrunning trial is ended by killing its worker, and a worker that
    dies (a crash, the out-of-memory killer) only fails the trial it was running.
``DaskExecutor``
    Submits the trials to a ``distributed`` scheduler (``tcp://host:8786``) or to a ``LocalCluster`` of worker
    processes on the loopback interface that it starts and stops. With a timeout, the trials run in a
    persistent child interpreter of each Dask worker, which is killed (and replaced) when a trial overruns.
"""

from __future__ import annotations

import multiprocessing as mp
import multiprocessing.connection as mpc
import os
import pickle
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from collections import deque

from ._subprocess_trial import HEADER
from .trial import _record, execute_trial

__all__ = ["SerialExecutor", "ProcessExecutor", "DaskExecutor", "make_executor"]


def _timeout_record(timeout, elapsed):
    return _record(
        "timeout",
        error=f"timeout: the trial ran longer than {timeout:g} s and its worker was killed",
        times={"total": elapsed},
    )


def _died_record(exitcode, elapsed):
    if exitcode is not None and exitcode < 0:
        try:
            how = f"was killed by signal {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"was killed by signal {-exitcode}"
    else:
        how = f"exited with status {exitcode}"
    return _record(
        "failed", error=f"worker: the worker process {how} while running the trial", times={"total": elapsed}
    )


class SerialExecutor:
    """Run trials one after the other in this process (in one killable worker process when a timeout is set).

    Examples
    --------
    >>> from meshlines.studies import load_study
    >>> trials = load_study("smoke").trials()[:2]
    >>> out = []
    >>> SerialExecutor().run([(t, t.spec(["K0"])) for t in trials], lambda t, rec: out.append(rec["status"]))
    >>> out
    ['ok', 'ok']
    """

    name = "serial"
    workers = 1

    def run(self, items, on_done, *, timeout=None, tick=None):
        """Call ``on_done(trial, record)`` for each ``(trial, spec)`` of ``items`` as it finishes."""
        if timeout is not None:
            ProcessExecutor(1).run(items, on_done, timeout=timeout, tick=tick)
            return
        for trial, spec in items:
            on_done(trial, execute_trial(spec))


def _worker_main(conn):
    """Loop of a local worker process: receive a spec, send back its record; stop on ``None`` or EOF."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is handled by the submitting process
    while True:
        try:
            spec = conn.recv()
        except (EOFError, OSError):
            return
        if spec is None:
            return
        record = execute_trial(spec)
        try:
            conn.send(record)
        except (BrokenPipeError, OSError):
            return


class _Worker:
    def __init__(self, ctx):
        parent, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(
            target=_worker_main, args=(child,), daemon=True, name="meshlines-study-worker"
        )
        self.proc.start()
        child.close()
        self.conn = parent
        self.job = None  # (trial, started)

    def submit(self, trial, spec):
        self.conn.send(spec)
        self.job = (trial, time.monotonic())

    def kill(self):
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(5)
        self.conn.close()

    def stop(self):
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.proc.join(2)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(5)
        self.conn.close()


def _default_start_method():
    methods = mp.get_all_start_methods()
    return "forkserver" if "forkserver" in methods else "spawn"


class ProcessExecutor:
    """A pool of local worker processes with per-trial timeouts.

    Parameters
    ----------
    workers : int, optional
        Number of worker processes (default ``os.cpu_count()``).
    start_method : {'forkserver', 'spawn'}, optional
        Default ``forkserver`` where available. ``fork`` is refused: forking a process that holds threads and
        an open SQLite connection is unsafe.
    """

    name = "processes"

    def __init__(self, workers=None, *, start_method=None):
        if workers is None:
            workers = os.cpu_count() or 1
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers: expected a positive integer, got {workers!r}")
        self.workers = workers
        method = start_method or _default_start_method()
        if method not in ("forkserver", "spawn"):
            raise ValueError(f"start_method: choose 'forkserver' or 'spawn', got {method!r}")
        self.start_method = method

    def _context(self):
        ctx = mp.get_context(self.start_method)
        if self.start_method == "forkserver":
            ctx.set_forkserver_preload(["meshlines.studies.trial", "meshlines.methods", "meshlines.metrics"])
        return ctx

    def run(self, items, on_done, *, timeout=None, tick=None):
        """Call ``on_done(trial, record)`` in this process for each ``(trial, spec)`` as it finishes."""
        pending = deque(items)
        if not pending:
            return
        ctx = self._context()
        pool = [_Worker(ctx) for _ in range(min(self.workers, len(pending)))]
        ok = False
        try:
            while True:
                for i, w in enumerate(pool):
                    if w.job is None and pending:
                        trial, spec = pending.popleft()
                        try:
                            w.submit(trial, spec)
                        except (BrokenPipeError, OSError):  # the idle worker died: replace it, try again
                            w.kill()
                            pool[i] = w = _Worker(ctx)
                            w.submit(trial, spec)
                busy = [w for w in pool if w.job is not None]
                if not busy:
                    break
                now = time.monotonic()
                wait = 0.25
                if timeout is not None:
                    wait = min(wait, max(0.0, min(w.job[1] + timeout - now for w in busy)))
                mpc.wait([w.conn for w in busy] + [w.proc.sentinel for w in busy], timeout=wait)
                for i, w in enumerate(pool):
                    if w.job is None:
                        continue
                    trial, started = w.job
                    record = None
                    try:
                        if w.conn.poll():
                            record = w.conn.recv()
                    except (EOFError, OSError):
                        record = None
                    if record is not None:
                        w.job = None
                        on_done(trial, record)
                        continue
                    elapsed = time.monotonic() - started
                    if not w.proc.is_alive():
                        exitcode = w.proc.exitcode
                        w.kill()
                        pool[i] = _Worker(ctx)
                        on_done(trial, _died_record(exitcode, elapsed))
                    elif timeout is not None and elapsed > timeout:
                        w.kill()
                        pool[i] = _Worker(ctx)
                        on_done(trial, _timeout_record(timeout, elapsed))
                if tick is not None:
                    tick()
            ok = True
        finally:
            for w in pool:
                if ok:
                    w.stop()
                else:
                    w.kill()


class _TrialChild:
    """A persistent child interpreter (``meshlines.studies._subprocess_trial --loop``) that runs trials sent
    over a pipe; killed and forgotten when a trial overruns its timeout or the child dies.

    Dask workers are daemonic and cannot start multiprocessing children, and starting a new interpreter per
    trial costs about 0.4 s of imports (the whole 750-trial Table 1 study took 298 s on a 2-worker local
    cluster that way, against 6.5 s with the process pool). One child per worker thread serves trial after
    trial instead.
    """

    def __init__(self):
        self.err = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "meshlines.studies._subprocess_trial", "--loop"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.err,  # a file, not a pipe: a chatty trial cannot block on a full pipe
        )

    def alive(self):
        return self.proc.poll() is None

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        for f in (self.proc.stdin, self.proc.stdout):
            try:
                f.close()
            except OSError:
                pass
        self.err.close()

    def _stderr_tail(self):
        try:
            self.err.seek(0)
            lines = self.err.read().decode("utf-8", "replace").strip().splitlines()
        except (OSError, ValueError):
            return ""
        return lines[-1] if lines else ""

    def run(self, spec, timeout):
        """The record of one trial; raises ``TimeoutError`` or ``ChildProcessError`` (the child is then dead)."""
        header = HEADER
        started = time.monotonic()
        payload = pickle.dumps(spec)
        try:
            self.proc.stdin.write(header.pack(len(payload)) + payload)
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError) as e:
            raise ChildProcessError(self._died(started)) from e
        fd = self.proc.stdout
        data = b""
        need = header.size
        length = None
        while True:
            left = timeout - (time.monotonic() - started)
            if left <= 0:
                self.kill()
                raise TimeoutError(time.monotonic() - started)
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                continue
            chunk = os.read(fd.fileno(), max(need - len(data), 1))
            if not chunk:
                raise ChildProcessError(self._died(started))
            data += chunk
            if length is None and len(data) >= header.size:
                length = header.unpack(data[: header.size])[0]
                data = data[header.size :]
                need = length
            if length is not None and len(data) >= length:
                return pickle.loads(data[:length])

    def _died(self, started):
        try:
            self.proc.wait(5)
        except subprocess.TimeoutExpired:
            pass
        rec = _died_record(self.proc.returncode, time.monotonic() - started)
        tail = self._stderr_tail()
        rec["error"] = f"{rec['error']}: {tail}"
        self.kill()
        return rec


_children = threading.local()  # one child per worker thread


def _execute_in_subprocess(spec, timeout):
    """Run one trial in this worker thread's persistent child interpreter, killed (and replaced at the next
    trial) after ``timeout`` seconds (for Dask workers, which are daemonic and cannot start multiprocessing
    children)."""
    child = getattr(_children, "child", None)
    if child is None or not child.alive():
        child = _children.child = _TrialChild()
    try:
        return child.run(spec, timeout)
    except TimeoutError as e:
        _children.child = None
        return _timeout_record(timeout, e.args[0])
    except ChildProcessError as e:
        _children.child = None
        return e.args[0]


def _import_distributed():
    try:
        import distributed
    except ImportError as e:
        raise ImportError(
            "the Dask executor needs dask.distributed: install the 'distributed' extra "
            "(pip install 'meshlines[distributed]')"
        ) from e
    return distributed


class DaskExecutor:
    """Run trials on a Dask ``distributed`` cluster; records come back to this process.

    Parameters
    ----------
    address : str, optional
        Scheduler address such as ``tcp://host:8786``. Without it a ``LocalCluster`` is started.
    n_workers : int, optional
        Worker processes of the local cluster (default ``os.cpu_count()``), one thread each, on 127.0.0.1.
    """

    name = "dask"

    def __init__(self, address=None, *, n_workers=None):
        if address is not None and not isinstance(address, str):
            raise TypeError(f"address: expected a scheduler address string, got {type(address).__name__}")
        if n_workers is not None and (
            isinstance(n_workers, bool) or not isinstance(n_workers, int) or n_workers < 1
        ):
            raise ValueError(f"n_workers: expected a positive integer, got {n_workers!r}")
        self.address = address
        self.n_workers = n_workers
        self.workers = n_workers

    def run(self, items, on_done, *, timeout=None, tick=None):
        """Submit every ``(trial, spec)``; call ``on_done(trial, record)`` as results arrive."""
        if not items:
            return
        distributed = _import_distributed()
        cluster = None
        if self.address is None:
            cluster = distributed.LocalCluster(
                n_workers=self.n_workers or os.cpu_count() or 1,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address="127.0.0.1:0",  # the HTTP endpoint on a free loopback port
            )
        client = distributed.Client(cluster if cluster is not None else self.address, set_as_default=False)
        try:
            self.workers = len(client.scheduler_info().get("workers", {})) or self.workers
            futures = {}
            tag = uuid.uuid4().hex[:8]
            for trial, spec in items:
                key = f"meshlines-trial-{tag}-{trial.index}"
                if timeout is None:
                    fut = client.submit(execute_trial, spec, key=key, pure=False)
                else:
                    fut = client.submit(_execute_in_subprocess, spec, timeout, key=key, pure=False)
                futures[fut] = trial
            for fut in distributed.as_completed(list(futures), loop=client.loop):
                trial = futures.pop(fut)
                try:
                    record = fut.result()
                except Exception as e:  # a worker lost while running the trial, or a scheduler error
                    record = _record("failed", error=f"dask: {type(e).__name__}: {e}")
                on_done(trial, record)
                if tick is not None:
                    tick()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


def make_executor(kind="processes", *, workers=None, address=None):
    """An executor by name: ``'serial'``, ``'processes'`` (``workers``) or ``'dask'`` (``address`` or a local
    cluster of ``workers`` processes)."""
    if kind == "serial":
        return SerialExecutor()
    if kind == "processes":
        return ProcessExecutor(workers)
    if kind == "dask":
        return DaskExecutor(address, n_workers=workers)
    raise ValueError(f"executor: unknown executor {kind!r}; choose 'serial', 'processes' or 'dask'")
