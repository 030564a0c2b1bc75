"""Read-only and damaged results stores, through the command line.

* A store in a read-only folder, or a read-only store file, is readable by every read-only command
  (``study status``, ``study export``, ``meshlines report``); ``study run`` refuses it in one line naming the
  file. When the tests run as root (where permissions do not restrict), the commands run as ``nobody``.
* A store with one zeroed 4 KiB page (every page in turn), and a store path that is a directory, are refused
  in one line naming the file, or (a page SQLite does not need) read normally; never a traceback.
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from meshlines.studies import ResultsStore, load_results, run_study

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX permissions")

PAGE = 4096


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    path = tmp_path_factory.mktemp("smoke") / "smoke.sqlite"
    run_study("smoke", store=path, executor="serial", progress=False)
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    return path


def _as_reader():
    """``preexec_fn`` that makes root subject to file permissions (None when not root: they already apply).

    Root keeps its uid but the child's capability bounding set is emptied (``prctl(PR_CAPBSET_DROP)``), so
    after ``exec`` it has no ``CAP_DAC_OVERRIDE``: a 0444 file or a 0555 folder is read-only for it too.
    """
    if os.geteuid() != 0:
        return None
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)

    def drop():
        for cap in range(64):
            libc.prctl(24, cap, 0, 0, 0)  # PR_CAPBSET_DROP; fails harmlessly past the last capability

    return drop


def _cli(*args, cwd):
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1", "MPLCONFIGDIR": str(Path(cwd) / "mpl")}
    return subprocess.run(
        [sys.executable, "-m", "meshlines", *map(str, args)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        preexec_fn=_as_reader(),
    )


@pytest.fixture
def shared_dir():
    """A folder everybody may enter and write (the outputs go there), removed afterwards."""
    d = Path(tempfile.mkdtemp(prefix="ml-ro-", dir="/tmp"))
    os.chmod(d, 0o777)
    yield d
    for p in [d, *d.rglob("*")]:
        if not p.is_symlink():
            os.chmod(p, 0o777 if p.is_dir() else 0o666)
    shutil.rmtree(d)


def _one_line_error(proc, path):
    assert proc.returncode != 0, proc.stdout
    assert "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0], proc.stderr
    return lines[0]


@pytest.mark.parametrize("what", ["folder", "file"])
def test_read_only_store_is_readable_by_every_read_only_command(smoke, shared_dir, what):
    ro = shared_dir / "ro"
    ro.mkdir()
    store = ro / "smoke.sqlite"
    shutil.copy(smoke, store)
    out = shared_dir / "out"
    out.mkdir()
    os.chmod(out, 0o777)
    os.chmod(store, 0o444)
    os.chmod(ro, 0o555 if what == "folder" else 0o755)
    before = store.read_bytes()
    status = _cli("study", "status", "smoke", "--store", store, cwd=out)
    assert status.returncode == 0 and "8 trials" in status.stdout, status.stderr
    export = _cli("study", "export", "smoke", "--store", store, "--csv", out / "smoke.csv", cwd=out)
    assert export.returncode == 0, export.stderr
    assert len((out / "smoke.csv").read_text().splitlines()) == 9
    if what == "folder":  # the slowest command (about 5 s of imports and plots): once is enough
        report = _cli("report", store, "--out", out / "report", cwd=out)
        assert report.returncode == 0, report.stderr
        assert (out / "report" / "report.md").exists()
    run = _cli("study", "run", "smoke", "--store", store, "--workers", "1", "-q", cwd=out)
    msg = _one_line_error(run, store)
    assert "read-only" in msg
    assert store.read_bytes() == before
    if what == "folder":
        assert sorted(p.name for p in ro.iterdir()) == ["smoke.sqlite"]  # nothing could be created there


def test_unmerged_wal_in_a_read_only_folder_is_refused_not_read_incompletely(smoke, shared_dir):
    ro = shared_dir / "ro"
    ro.mkdir()
    store = ro / "smoke.sqlite"
    shutil.copy(smoke, store)
    # a writer that died: its write-ahead log still holds a change the main file does not have
    con = sqlite3.connect(store)
    con.execute("PRAGMA wal_autocheckpoint=0")
    con.execute("UPDATE trials SET error = 'changed'")
    con.commit()
    shutil.copy(store, shared_dir / "main")
    shutil.copy(Path(str(store) + "-wal"), shared_dir / "wal")
    con.close()
    shutil.copy(shared_dir / "main", store)
    shutil.copy(shared_dir / "wal", Path(str(store) + "-wal"))
    for p in ro.iterdir():
        os.chmod(p, 0o444)
    os.chmod(ro, 0o555)
    proc = _cli("study", "status", "smoke", "--store", store, cwd=shared_dir)
    if proc.returncode == 0:  # SQLite read the log itself: then it must show the change
        rows = _cli(
            "study", "export", "smoke", "--store", store, "--csv", shared_dir / "x.csv", cwd=shared_dir
        )
        assert rows.returncode == 0, rows.stderr
        assert "changed" in (shared_dir / "x.csv").read_text()
    else:
        assert "write-ahead log" in _one_line_error(proc, store)


def _pages(path):
    return path.stat().st_size // PAGE


def test_every_zeroed_page_is_refused_in_one_line_or_read(smoke, tmp_path):
    outcomes = {}
    for k in range(_pages(smoke)):
        p = tmp_path / f"zero{k}.sqlite"
        data = bytearray(smoke.read_bytes())
        data[k * PAGE : (k + 1) * PAGE] = bytes(PAGE)
        p.write_bytes(bytes(data))
        for what, call in (
            ("load", lambda p=p: load_results(p)),
            ("run", lambda p=p: run_study("smoke", store=p, executor="serial", progress=False)),
        ):
            try:
                call()
                outcomes[(k, what)] = "ok"
            except ValueError as e:
                msg = str(e)
                assert str(p) in msg and "\n" not in msg, msg
                outcomes[(k, what)] = "refused"
    assert outcomes[(0, "load")] == "refused"  # the header page
    assert sum(v == "refused" for v in outcomes.values()) >= _pages(smoke), outcomes


def test_a_zeroed_page_through_the_cli(smoke, tmp_path):
    p = tmp_path / "zero.sqlite"
    data = bytearray(smoke.read_bytes())
    data[PAGE : 2 * PAGE] = bytes(PAGE)
    p.write_bytes(bytes(data))
    for args in (("study", "status", "smoke", "--store", p), ("report", p, "--out", tmp_path / "r")):
        proc = subprocess.run(
            [sys.executable, "-m", "meshlines", *map(str, args)], capture_output=True, text=True, cwd=tmp_path
        )
        _one_line_error(proc, p)


def test_a_directory_as_store_is_refused_in_one_line(tmp_path):
    d = tmp_path / "store.sqlite"
    d.mkdir()
    for call in (
        lambda: ResultsStore(d),
        lambda: ResultsStore(d, create=False),
        lambda: load_results(d),
        lambda: run_study("smoke", store=d, executor="serial", progress=False),
    ):
        with pytest.raises(ValueError, match="is a directory") as info:
            call()
        assert str(d) in str(info.value)
    for args in (
        ("study", "status", "smoke", "--store", d),
        ("study", "run", "smoke", "--store", d, "--workers", "1"),
    ):
        proc = subprocess.run(
            [sys.executable, "-m", "meshlines", *map(str, args)], capture_output=True, text=True, cwd=tmp_path
        )
        _one_line_error(proc, d)
