"""Durable studies under faults: damaged or foreign store files, and two concurrent runs of one store.

A results store that is not ours (garbage bytes, a truncated file, an SQLite database of another program, the
store of another study) must be refused with a ``ValueError`` naming the file, and left byte for byte as it
was. Two processes that run the same study on the same store at the same time must either be refused (one of
them exits with a one-line error) or be serialised (every trial is executed and stored once); a traceback, a
trial run twice or a damaged store is a failure.
"""

from __future__ import annotations

import hashlib
import os
import sqlite3
import subprocess
import sys
import textwrap
import time

import pytest

from meshlines.studies import ResultsStore, load_results, run_study

SMOKE_TRIALS = 8


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _sidecars(path):
    return sorted(p.name for p in path.parent.iterdir() if p.name.startswith(path.name + "-"))


@pytest.fixture(scope="module")
def smoke_store(tmp_path_factory):
    """A finished ``smoke`` store, checkpointed so that the main file holds everything."""
    path = tmp_path_factory.mktemp("smoke") / "smoke.sqlite"
    run_study("smoke", store=path, executor="serial", progress=False)
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    return path


def _refused_untouched(path, *, match):
    before = _digest(path)
    with pytest.raises(ValueError, match=match) as info:
        run_study("smoke", store=path, executor="serial", progress=False)
    assert str(path) in str(info.value)
    with pytest.raises(ValueError, match=match):
        load_results(path)
    assert _digest(path) == before, "the refused file was modified"
    return str(info.value)


@pytest.mark.parametrize("size", [100, 4096, 50_000])
def test_garbage_bytes_are_refused_and_kept(tmp_path, size):
    path = tmp_path / "garbage.sqlite"
    path.write_bytes(os.urandom(size))
    _refused_untouched(path, match="not a readable SQLite results store")


@pytest.mark.parametrize("cut", ["header", "half", "zero_tail"])
def test_damaged_store_is_refused_and_kept(tmp_path, smoke_store, cut):
    data = smoke_store.read_bytes()
    damaged = {"header": data[:50], "half": data[: len(data) // 2], "zero_tail": data[:8192]}[cut]
    if cut == "zero_tail":
        damaged += b"\0" * (len(data) - 8192)
    path = tmp_path / "damaged.sqlite"
    path.write_bytes(damaged)
    _refused_untouched(path, match="not a readable SQLite results store")


@pytest.mark.parametrize("table", ["people", "trials"])
def test_foreign_sqlite_database_is_refused_and_kept(tmp_path, table):
    path = tmp_path / "foreign.sqlite"
    con = sqlite3.connect(path)
    con.execute(f"CREATE TABLE {table} (name TEXT)")
    con.execute(f"INSERT INTO {table} VALUES ('not a trial')")
    con.commit()
    con.close()
    _refused_untouched(path, match="not a meshlines results store")
    con = sqlite3.connect(path)
    tables = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")]
    con.close()
    assert tables == [table]


def test_store_of_another_study_is_refused_and_kept(tmp_path, smoke_store):
    path = tmp_path / "smoke.sqlite"
    path.write_bytes(smoke_store.read_bytes())
    toml = tmp_path / "other.toml"
    toml.write_text(
        textwrap.dedent(
            """
            name = "other"
            seed = 1
            metrics = ["K0", "K"]
            methods = ["lawonn2014[iterations=2]"]
            [[datasets]]
            id = "g"
            generator = "wavy_grid"
            params = { n = 9 }
            """
        ),
        encoding="utf-8",
    )
    before = _digest(path)
    with pytest.raises(ValueError, match="holds results of study 'smoke', not 'other'") as info:
        run_study(toml, store=path, executor="serial", progress=False)
    assert str(path) in str(info.value)
    assert _digest(path) == before
    assert len(load_results(path)) == SMOKE_TRIALS  # still readable, still the smoke results


def test_empty_file_is_a_new_store(tmp_path):
    path = tmp_path / "empty.sqlite"
    path.write_bytes(b"")
    with ResultsStore(path) as s:
        assert s.counts() == {"ok": 0, "failed": 0, "timeout": 0, "skipped": 0}


# ------------------------------------------------------------------------------------------------------------
# two processes, one store

DRIVER = """
import sys, time
from pathlib import Path
from meshlines.studies import run_study

if __name__ == "__main__":
    store, go = sys.argv[1], Path(sys.argv[2])
    Path(sys.argv[3]).write_text("ready")
    while not go.exists():  # both processes have imported everything: start together
        time.sleep(0.005)
    try:
        s = run_study("smoke", store=store, executor="serial", progress=False)
    except ValueError as e:  # a clear refusal
        print("refused:", " ".join(str(e).split()), file=sys.stderr)
        sys.exit(2)
    print(f"ran {s.ran} already {s.already_done}")
"""


def _alias(store, how):
    """Another name of ``store``: the same path, a symbolic link, a hard link or a path through '..'."""
    if how == "same path":
        return store
    if how == "symlink":
        link = store.parent / "link.sqlite"
        link.symlink_to(store)
        return link
    if how == "hard link":
        store.touch()
        link = store.parent / "hard.sqlite"
        os.link(store, link)
        return link
    sub = store.parent / "sub"
    sub.mkdir()
    return sub / ".." / store.name


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX process handling")
@pytest.mark.parametrize("how", ["same path", "symlink"])  # hard links: the deterministic test below
def test_two_concurrent_runs_of_one_store_are_refused_or_serialised(tmp_path, how):
    driver = tmp_path / "driver.py"
    driver.write_text(DRIVER, encoding="utf-8")
    store, go = tmp_path / "shared.sqlite", tmp_path / "go"
    names = [store, _alias(store, how)]
    procs = []
    for k in range(2):
        out, err = open(tmp_path / f"out{k}", "wb"), open(tmp_path / f"err{k}", "wb")
        procs.append(
            (
                subprocess.Popen(
                    [sys.executable, str(driver), str(names[k]), str(go), str(tmp_path / f"ready{k}")],
                    cwd=tmp_path,
                    stdout=out,
                    stderr=err,
                ),
                out,
                err,
            )
        )
    try:
        deadline = time.monotonic() + 60
        while not all((tmp_path / f"ready{k}").exists() for k in range(2)):
            assert time.monotonic() < deadline, "the drivers did not start within 60 s"
            assert all(p.poll() is None for p, _, _ in procs), (tmp_path / "err0").read_text()
            time.sleep(0.01)
        go.write_text("go")
        codes = [p.wait(180) for p, _, _ in procs]
    finally:
        for p, out, err in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
            out.close()
            err.close()
    errs = [(tmp_path / f"err{k}").read_text() for k in range(2)]
    outs = [(tmp_path / f"out{k}").read_text() for k in range(2)]
    report = f"exit codes {codes}\nstdout {outs}\nstderr:\n" + "\n---\n".join(errs)
    assert all(c in (0, 2) for c in codes) and 0 in codes, report
    assert not any("Traceback" in e for e in errs), report
    con = sqlite3.connect(store)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()
    with ResultsStore(store, create=False) as s:
        rows = s.trial_rows()
        runs = s.runs()
    assert len(rows) == SMOKE_TRIALS and all(r["status"] == "ok" for r in rows), report
    # serialised means each trial ran once; a refused run must not have touched the trials either
    assert [r["attempts"] for r in rows] == [1] * SMOKE_TRIALS, report
    assert all(r["state"] == "finished" for r in runs), (report, runs)


@pytest.mark.parametrize("how", ["symlink", "hard link", "dotdot"])
def test_a_run_through_another_name_of_a_store_in_use_is_refused(tmp_path, how):
    """The lock is on the database file itself: every name of it is the same store (deterministic version of
    the concurrent test: this process holds the lock of a run)."""
    from meshlines.studies.runner import _exclusive_run

    store = tmp_path / "cs.sqlite"
    other = _alias(store, how)
    with _exclusive_run(store):
        with pytest.raises(ValueError, match="another 'study run' is writing it") as info:
            run_study("smoke", store=other, executor="serial", progress=False)
    assert str(other) in str(info.value)
    assert run_study("smoke", store=other, executor="serial", progress=False).ran == SMOKE_TRIALS
