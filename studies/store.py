"""The results store of a study: one SQLite file, one row per finished trial, and the tidy table read from it.

Schema
------
``meta (key TEXT PRIMARY KEY, value TEXT)``
    ``schema_version``, ``study``, ``base_seed``, ``study_json`` (the validated definition, used to
    re-plan), ``study_toml`` (the TOML text, when the study came from a file), ``study_source``, ``metrics``
    (JSON list), ``created_at``, ``updated_at``, ``versions`` and ``machine`` (JSON) of the last run.
``runs``
    One row per ``run_study`` call: ``run_id``, ``started_at``, ``finished_at``, ``state`` ('running',
    'finished', 'interrupted'; a killed run stays 'running'), ``executor``, ``workers``, ``timeout``,
    ``host``, ``pid``, ``planned``, ``to_run``, ``versions``.
``trials``
    ``trial_key`` (primary key), ``plan_index``, ``study``, ``group_id``, ``dataset_id``,
    ``dataset_generator``, ``dataset_params`` (JSON), ``method`` (configuration id), ``method_name``,
    ``method_params`` (JSON, defaults filled in), ``repetition``, ``dataset_seed``, ``method_seed``,
    ``status`` ('ok' | 'failed' | 'timeout' | 'skipped'), ``metrics`` (JSON), ``error``, ``traceback``,
    ``wall_dataset``, ``wall_method``, ``wall_metrics``, ``wall_total`` (seconds), ``host``, ``pid``,
    ``versions`` (JSON), ``run_id``, ``attempts``, ``finished_at``; plus one flattened column ``m_<metric>``
    per metric seen (the JSON column is authoritative).

The file is in WAL mode; every trial is written in its own transaction by the one process that runs the study
(workers only return records), so a killed run loses at most the trials that were still running.
"""

from __future__ import annotations

import csv
import json
import math
import os
import platform
import socket
import sqlite3
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

__all__ = ["ResultsStore", "load_results", "to_pandas", "export_csv", "export_parquet", "default_store_path"]

SCHEMA_VERSION = 1
STATUSES = ("ok", "failed", "timeout", "skipped")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS runs (
    run_id INTEGER PRIMARY KEY AUTOINCREMENT,
    started_at TEXT NOT NULL,
    finished_at TEXT,
    state TEXT NOT NULL,
    executor TEXT,
    workers INTEGER,
    timeout REAL,
    host TEXT,
    pid INTEGER,
    planned INTEGER,
    to_run INTEGER,
    versions TEXT
);
CREATE TABLE IF NOT EXISTS trials (
    trial_key TEXT PRIMARY KEY,
    plan_index INTEGER,
    study TEXT NOT NULL,
    group_id TEXT,
    dataset_id TEXT NOT NULL,
    dataset_generator TEXT NOT NULL,
    dataset_params TEXT NOT NULL,
    method TEXT NOT NULL,
    method_name TEXT NOT NULL,
    method_params TEXT NOT NULL,
    repetition INTEGER NOT NULL,
    dataset_seed INTEGER NOT NULL,
    method_seed INTEGER NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('ok', 'failed', 'timeout', 'skipped')),
    metrics TEXT NOT NULL,
    error TEXT,
    traceback TEXT,
    wall_dataset REAL,
    wall_method REAL,
    wall_metrics REAL,
    wall_total REAL,
    host TEXT,
    pid INTEGER,
    versions TEXT,
    run_id INTEGER,
    attempts INTEGER NOT NULL DEFAULT 1,
    finished_at TEXT NOT NULL
);
"""


def _now():
    return datetime.now(timezone.utc).isoformat(timespec="milliseconds")


def _json(value):
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _finite(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def default_store_path(study_name: str, *, root: str | os.PathLike[str] | None = None) -> Path:
    """``<root or cwd>/results/<study_name>.sqlite``."""
    return Path(root if root is not None else os.getcwd()) / "results" / f"{study_name}.sqlite"


def machine_info():
    """Host name, platform, processor and CPU count of this machine."""
    return {
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor(),
        "cpu_count": os.cpu_count(),
    }


class _StoreConnection(sqlite3.Connection):
    """An SQLite connection whose errors name the store file (``ValueError``, one line)."""

    store_path = None

    def execute(self, *args, **kwargs):
        try:
            return super().execute(*args, **kwargs)
        except sqlite3.DatabaseError as e:
            if self.store_path is None:
                raise
            raise ValueError(f"store {self.store_path}: {e} (is the file damaged or in use?)") from e

    def executescript(self, *args, **kwargs):
        try:
            return super().executescript(*args, **kwargs)
        except sqlite3.DatabaseError as e:
            if self.store_path is None:
                raise
            raise ValueError(f"store {self.store_path}: {e} (is the file damaged or in use?)") from e


def _check_writable(path):
    """Refuse, in one line, a store that a run cannot write (file or folder read-only: SQLite's write-ahead log
    lives next to the file)."""
    folder = path.parent if str(path.parent) else Path(".")
    if not os.access(path, os.W_OK):
        raise ValueError(
            f"store {path}: the file is read-only; 'study run' must write it (read-only commands such as "
            "'study status', 'study export' and 'meshlines report' can read it)"
        )
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(
            f"store {path}: its folder {folder} is read-only; 'study run' must create the write-ahead log "
            "next to the store (read-only commands can read it)"
        )


def _connect_readonly(path):
    """A read-only connection that works in read-only folders and on read-only files.

    ``mode=ro`` first; when SQLite cannot create the shared-memory file of a write-ahead-log store (a read-only
    folder), the file is opened ``immutable`` instead, which is exact only when no write-ahead log holds data
    that is not in the main file yet: such a store is refused rather than read incompletely.
    """
    from urllib.parse import quote

    uri = "file:" + quote(str(path.resolve()))

    def _open(query):
        con = sqlite3.connect(
            uri + query, uri=True, timeout=60.0, isolation_level=None, factory=_StoreConnection
        )
        try:
            con.execute("SELECT name FROM sqlite_master LIMIT 1").fetchall()
        except Exception:
            con.close()
            raise
        return con

    try:
        return _open("?mode=ro")
    except (sqlite3.OperationalError, ValueError):
        wal = Path(str(path) + "-wal")
        if wal.exists() and wal.stat().st_size > 0:
            raise ValueError(
                f"store {path}: its write-ahead log {wal.name} holds results that are not in the main file yet "
                "and the folder is read-only; copy the store and its -wal file to a writable folder and read "
                "the copy"
            ) from None
        return _open("?mode=ro&immutable=1")


class ResultsStore:
    """A study's SQLite results file (see the module documentation for the schema).

    Parameters
    ----------
    path : str or os.PathLike
        The file; its folder is created when ``create`` is true.
    create : bool, optional
        Open for writing and create the file if missing (default; a read-only file or folder is refused in one
        line). With ``False`` the store is opened read-only (``mode=ro``, or ``immutable`` in a read-only
        folder), as every read-only command does; a missing file raises ``FileNotFoundError``.

    Raises
    ------
    ValueError
        One line naming the file: not a results store, damaged (``PRAGMA quick_check``), a directory, empty
        (read-only), read-only (for writing), another schema version.

    Examples
    --------
    >>> import tempfile, os
    >>> from meshlines.studies import ResultsStore
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with ResultsStore(os.path.join(d, "s.sqlite")) as store:
    ...         store.counts()
    {'ok': 0, 'failed': 0, 'timeout': 0, 'skipped': 0}
    """

    def __init__(self, path, *, create=True):
        self.path = Path(path)
        self.readonly = not create
        if self.path.is_dir():
            raise ValueError(f"store {self.path}: is a directory, not a results store file")
        if not self.path.exists():
            if not create:
                if self.path.is_symlink():
                    raise ValueError(f"store {self.path}: a dangling or looping symbolic link")
                raise FileNotFoundError(2, "no results store", str(self.path))
            self.path.parent.mkdir(parents=True, exist_ok=True)
        elif create:
            _check_writable(self.path)
        self._conn = None
        try:
            if self.readonly:
                self._conn = _connect_readonly(self.path)
            else:
                self._conn = sqlite3.connect(
                    str(self.path), timeout=60.0, isolation_level=None, factory=_StoreConnection
                )
            self._conn.row_factory = sqlite3.Row
            # look before writing anything: a file that is not one of our stores is refused, never adopted
            self._check_is_store()
            if not self.readonly:
                self._conn.execute("PRAGMA journal_mode=WAL")
                self._conn.execute("PRAGMA synchronous=FULL")
                self._conn.executescript(_SCHEMA)
        except sqlite3.DatabaseError as e:
            self.close()
            raise ValueError(f"store {self.path}: not a readable SQLite results store ({e})") from e
        except ValueError:
            self.close()
            raise
        self._conn.store_path = self.path  # from here on, SQLite errors name the file (one line)
        self._metric_columns = None

    def _check_is_store(self):
        """Raise ``ValueError`` unless the file is empty (a new store) or has this module's schema."""
        tables = {r[0] for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not tables:
            if self.readonly:
                raise ValueError(f"store {self.path}: is empty (no results stored yet)")
            return
        ours = {"meta", "runs", "trials"}
        if not ours <= tables:
            listing = ", ".join(sorted(tables)[:8])
            raise ValueError(
                f"store {self.path}: is an SQLite database but not a meshlines results store (tables: "
                f"{listing}); refusing to modify it"
            )
        cols = {r[1] for r in self._conn.execute("PRAGMA table_info(trials)")}
        if not {"trial_key", "status", "metrics"} <= cols:
            raise ValueError(f"store {self.path}: its 'trials' table is not a meshlines results table")
        row = self._conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        if row is not None and row[0] != json.dumps(SCHEMA_VERSION):
            raise ValueError(
                f"store {self.path}: schema version {row[0]}, this meshlines reads version {SCHEMA_VERSION}"
            )
        # structural damage (a zeroed or overwritten page): SQLite has no checksums, but its b-tree checks
        # catch what would otherwise surface later as "database disk image is malformed"
        bad = [r[0] for r in self._conn.execute("PRAGMA quick_check(3)")]
        if bad != ["ok"]:
            what = " ".join("; ".join(bad).replace("*** in database main ***", "").split())
            raise ValueError(
                f"store {self.path}: the SQLite file is damaged ({what}); restore it from a copy or start over "
                "with --fresh"
            )

    # -----------------------------------------------------------------------------------------------------
    def close(self):
        """Close the connection."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _tx(self):
        store = self

        class _Tx:
            def __enter__(self):
                store._conn.execute("BEGIN IMMEDIATE")
                return store._conn

            def __exit__(self, exc_type, exc, tb):
                store._conn.execute("ROLLBACK" if exc_type else "COMMIT")

        return _Tx()

    # -----------------------------------------------------------------------------------------------------
    # meta and runs
    def meta(self):
        """The ``meta`` table as ``{key: value}`` (JSON values decoded where they are JSON)."""
        out = {}
        for row in self._conn.execute("SELECT key, value FROM meta ORDER BY key"):
            v = row["value"]
            if row["key"] in ("study_json", "metrics", "versions", "machine", "base_seed", "schema_version"):
                v = json.loads(v) if v is not None else None
            out[row["key"]] = v
        return out

    def init_study(self, study, *, fresh=False, versions=None):
        """Tie the store to ``study``: refuse a store of another study (unless ``fresh``), reset it when
        ``fresh``, and record the study definition, seed, versions and machine in ``meta``."""
        old = self.meta().get("study")
        if old is not None and old != study.name and not fresh:
            raise ValueError(
                f"store {self.path}: holds results of study {old!r}, not {study.name!r}; use another store "
                "or start over with fresh"
            )
        with self._tx() as c:
            if fresh:
                c.execute("DELETE FROM trials")
                c.execute("DELETE FROM runs")
                c.execute("DELETE FROM sqlite_sequence WHERE name = 'runs'")
                c.execute("DELETE FROM meta")
            now = _now()
            values = {
                "schema_version": _json(SCHEMA_VERSION),
                "study": study.name,
                "base_seed": _json(study.seed),
                "study_json": _json(study.definition),
                "study_source": study.source,
                "metrics": _json(list(study.metrics)),
                "updated_at": now,
                "versions": _json(versions or {}),
                "machine": _json(machine_info()),
            }
            if study.source_text is not None:
                values["study_toml"] = study.source_text
            else:
                c.execute("DELETE FROM meta WHERE key = 'study_toml'")
            c.execute("INSERT OR IGNORE INTO meta (key, value) VALUES ('created_at', ?)", (now,))
            for k, v in values.items():
                c.execute("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)", (k, v))

    def begin_run(self, *, executor, workers, timeout, planned, to_run, versions):
        """Record the start of a run; returns its ``run_id``."""
        with self._tx() as c:
            cur = c.execute(
                "INSERT INTO runs (started_at, state, executor, workers, timeout, host, pid, planned, "
                "to_run, versions) VALUES (?, 'running', ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    _now(),
                    executor,
                    workers,
                    timeout,
                    socket.gethostname(),
                    os.getpid(),
                    planned,
                    to_run,
                    _json(versions),
                ),
            )
            return cur.lastrowid

    def end_run(self, run_id, state="finished"):
        """Mark run ``run_id`` as 'finished' or 'interrupted'."""
        with self._tx() as c:
            c.execute("UPDATE runs SET finished_at = ?, state = ? WHERE run_id = ?", (_now(), state, run_id))

    def runs(self):
        """The ``runs`` table as a list of dicts, oldest first."""
        return [dict(r) for r in self._conn.execute("SELECT * FROM runs ORDER BY run_id")]

    # -----------------------------------------------------------------------------------------------------
    # trials
    def statuses(self):
        """``{trial_key: status}`` of every stored trial."""
        return {r[0]: r[1] for r in self._conn.execute("SELECT trial_key, status FROM trials")}

    def counts(self):
        """Number of stored trials per status."""
        out = dict.fromkeys(STATUSES, 0)
        for status, n in self._conn.execute("SELECT status, COUNT(*) FROM trials GROUP BY status"):
            out[status] = n
        return out

    def _ensure_metric_columns(self, names):
        if self._metric_columns is None:
            self._metric_columns = {
                r["name"]
                for r in self._conn.execute("PRAGMA table_info(trials)")
                if r["name"].startswith("m_")
            }
        for name in names:
            col = f"m_{name}"
            if col not in self._metric_columns and name.isidentifier():
                self._conn.execute(f'ALTER TABLE trials ADD COLUMN "{col}"')
                self._metric_columns.add(col)

    def write(self, trial, record, *, study, run_id=None):
        """Insert (or, for a re-run, replace) the row of ``trial`` with the outcome ``record``, atomically."""
        status = record["status"]
        if status not in STATUSES:
            raise ValueError(f"record: status must be one of {STATUSES}, got {status!r}")
        metrics = {k: _finite(v) for k, v in (record.get("metrics") or {}).items()}
        self._ensure_metric_columns(metrics)
        row = {
            "trial_key": trial.key,
            "plan_index": trial.index,
            "study": study,
            "group_id": trial.group,
            "dataset_id": trial.dataset_id,
            "dataset_generator": trial.generator,
            "dataset_params": _json(trial.dataset_params),
            "method": trial.method,
            "method_name": trial.method_name,
            "method_params": _json(trial.method_params),
            "repetition": trial.repetition,
            "dataset_seed": trial.dataset_seed,
            "method_seed": trial.method_seed,
            "status": status,
            "metrics": _json(metrics),
            "error": record.get("error"),
            "traceback": record.get("traceback"),
            "wall_dataset": record.get("wall_dataset"),
            "wall_method": record.get("wall_method"),
            "wall_metrics": record.get("wall_metrics"),
            "wall_total": record.get("wall_total"),
            "host": record.get("host"),
            "pid": record.get("pid"),
            "versions": _json(record.get("versions") or {}),
            "run_id": run_id,
            "finished_at": _now(),
        }
        for name, v in metrics.items():
            if f"m_{name}" in self._metric_columns:
                row[f"m_{name}"] = v
        cols = list(row)
        quoted = ", ".join(f'"{c}"' for c in cols)
        marks = ", ".join("?" for _ in cols)
        # a re-run resets the flattened metric columns the new record does not have
        stale = sorted(self._metric_columns - set(cols))
        updates = [f'"{c}" = excluded."{c}"' for c in cols if c != "trial_key"]
        updates += [f'"{c}" = NULL' for c in stale]
        updates.append("attempts = trials.attempts + 1")
        sql = (
            f"INSERT INTO trials ({quoted}) VALUES ({marks}) "
            f"ON CONFLICT(trial_key) DO UPDATE SET {', '.join(updates)}"
        )
        with self._tx() as c:
            c.execute(sql, [row[k] for k in cols])

    def trial_rows(self):
        """Raw ``trials`` rows (dicts), in plan order."""
        return [dict(r) for r in self._conn.execute("SELECT * FROM trials ORDER BY plan_index, trial_key")]

    def failures(self):
        """``(trial_key, status, error, traceback)`` of the failed and timed-out trials."""
        sql = "SELECT trial_key, status, error, traceback FROM trials WHERE status IN ('failed', 'timeout') "
        return [tuple(r) for r in self._conn.execute(sql + "ORDER BY plan_index, trial_key")]

    # -----------------------------------------------------------------------------------------------------
    def table(self):
        """The tidy table: one dict per trial, one column per metric (see :func:`load_results`)."""
        meta = self.meta()
        metric_order = list(meta.get("metrics") or [])
        rows = self.trial_rows()
        for r in rows:
            for k in json.loads(r["metrics"]):
                if k not in metric_order:
                    metric_order.append(k)
        dkeys, mkeys = [], []
        for r in rows:
            for k in json.loads(r["dataset_params"]):
                if k not in dkeys:
                    dkeys.append(k)
            for k in json.loads(r["method_params"]):
                if k not in mkeys:
                    mkeys.append(k)
        out = []
        for r in rows:
            dp, mp, mv = (
                json.loads(r["dataset_params"]),
                json.loads(r["method_params"]),
                json.loads(r["metrics"]),
            )
            row = {
                "study": r["study"],
                "trial_key": r["trial_key"],
                "plan_index": r["plan_index"],
                "group": r["group_id"],
                "dataset_id": r["dataset_id"],
                "dataset_generator": r["dataset_generator"],
                "dataset_params": r["dataset_params"],
                "method": r["method"],
                "method_name": r["method_name"],
                "method_params": r["method_params"],
                "repetition": r["repetition"],
                "dataset_seed": r["dataset_seed"],
                "method_seed": r["method_seed"],
            }
            for k in dkeys:
                v = dp.get(k)
                row[f"dataset.{k}"] = _json(v) if isinstance(v, (list, dict)) else v
            for k in mkeys:
                v = mp.get(k)
                row[f"method.{k}"] = _json(v) if isinstance(v, (list, dict)) else v
            row["status"] = r["status"]
            row["error"] = r["error"]
            for k in metric_order:
                row[k] = mv.get(k)
            for k in (
                "wall_dataset",
                "wall_method",
                "wall_metrics",
                "wall_total",
                "host",
                "attempts",
                "finished_at",
            ):
                row[k] = r[k]
            out.append(row)
        return out


# ------------------------------------------------------------------------------------------------------------
# the table API


def _open(store):
    if isinstance(store, ResultsStore):
        return store, False
    return ResultsStore(store, create=False), True


def load_results(store: Any) -> list[dict[str, Any]]:
    """The tidy results table of a store: one dict per trial, in plan order.

    Parameters
    ----------
    store : str, os.PathLike or ResultsStore

    Returns
    -------
    list of dict
        Keys: ``study``, ``trial_key``, ``plan_index``, ``group``, ``dataset_id``, ``dataset_generator``,
        ``dataset_params`` and ``method_params`` (JSON text), ``method`` (configuration id), ``method_name``,
        ``repetition``, ``dataset_seed``, ``method_seed``, one ``dataset.<param>`` and ``method.<param>``
        column per parameter, ``status``, ``error``, one column per metric (``None`` when missing), then
        ``wall_dataset``, ``wall_method``, ``wall_metrics``, ``wall_total``, ``host``, ``attempts``,
        ``finished_at``. Every row has every key.

    Raises
    ------
    FileNotFoundError
        The store does not exist.
    """
    s, close = _open(store)
    try:
        return s.table()
    finally:
        if close:
            s.close()


def to_pandas(store: Any) -> Any:
    """The tidy table of :func:`load_results` as a ``pandas.DataFrame`` (needs pandas)."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("to_pandas needs pandas; install it with 'pip install pandas'") from e
    return pd.DataFrame(load_results(store))


def _columns(rows):
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    return cols


def export_csv(store: Any, path: str | os.PathLike[str]) -> int:
    """Write the tidy table to a CSV file (stdlib ``csv``, ``None`` as an empty field); returns the row
    count."""
    rows = load_results(store)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    cols = _columns(rows)
    with open(p, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})
    return len(rows)


def export_parquet(store: Any, path: str | os.PathLike[str]) -> int:
    """Write the tidy table to a Parquet file with the store's ``meta`` as file metadata (needs pyarrow,
    the ``parquet`` extra). Returns the row count."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as e:
        raise ImportError(
            "export_parquet needs pyarrow: install the 'parquet' extra (pip install 'meshlines[parquet]')"
        ) from e
    s, close = _open(store)
    try:
        rows = s.table()
        meta = s.meta()
    finally:
        if close:
            s.close()
    cols = _columns(rows)
    data = {c: [r.get(c) for r in rows] for c in cols}
    arrays = {}
    for c, values in data.items():
        try:
            arrays[c] = pa.array(values)
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed types: keep them readable as text
            arrays[c] = pa.array([None if v is None else str(v) for v in values], type=pa.string())
    table = pa.table(arrays) if arrays else pa.table({})
    md = {b"meshlines": json.dumps({k: v for k, v in meta.items()}, default=str).encode("utf-8")}
    table = table.replace_schema_metadata(md)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(table, str(p))
    return len(rows)
