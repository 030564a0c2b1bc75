"""Reading tidy result rows: the one place that knows how a results store looks (convention 10).

Reports work on a plain ``list`` of ``dict`` rows (one row per trial: dataset id and params, method id and
params, repetition, seed, status, one key per metric) plus a ``dict`` of run metadata (study name, base seed,
versions ...). :func:`load` turns whatever the caller has (rows, a store file, a CSV or JSON export) into that
pair; :func:`get_field` reads one logical field of a row wherever the writer put it. Nothing else in
:mod:`meshlines.reports` touches the store.

Field specs
-----------
A *field spec* names where a value lives in a row:

``"K0"``
    A top-level key; if absent, the same key inside the parameter containers ``method_params``,
    ``dataset_params`` and ``params`` (dicts or JSON text), then inside the parameters encoded in a config id
    such as ``lawonn2014[iterations=100,t=0.1]``.
``"method_params.iterations"``
    Only the ``iterations`` parameter of the method (a flattened key ``"method_params.iterations"``, a nested
    dict/JSON, or the method's config id). Use this form for parameters whose name is also a metric.
``("a", "b")``
    The first spec of the tuple that is present.
callable
    ``spec(row)`` returns the value.
"""

from __future__ import annotations

import csv
import json
import math
import numbers
import os
from pathlib import Path

__all__ = []  # private helpers of meshlines.reports

MISSING = object()

#: Containers searched for an unqualified name, in this order.
_CONTAINERS = ("method_params", "dataset_params", "params")
#: Keys that may hold a config id ``name[k=v,...]`` whose parameters belong to each container.
_ID_KEYS = {
    "method_params": ("method_id", "method", "config_id"),
    "dataset_params": ("dataset_id", "dataset"),
    "params": (),
}
#: Keys naming the method of a row (a config id or a plain name), tried in order.
METHOD_KEYS = ("method_id", "config_id", "method", "method_name")
#: Keys naming the dataset of a row.
DATASET_KEYS = ("dataset_id", "dataset", "dataset_name")


def _as_mapping(value):
    """A dict from a dict or from JSON text of a dict; otherwise ``None``."""
    if isinstance(value, dict):
        return value
    if isinstance(value, str) and value.lstrip().startswith("{"):
        try:
            out = json.loads(value)
        except json.JSONDecodeError:
            return None
        return out if isinstance(out, dict) else None
    return None


def _id_params(value):
    """Parameters encoded in a config id ``name[k=v,...]`` (``{}`` when there are none)."""
    if not isinstance(value, str) or "[" not in value:
        return {}
    from meshlines.registry import parse_config_id

    try:
        return parse_config_id(value)[1]
    except ValueError:
        return {}


#: Prefixes of flattened parameter columns per container (the study store writes ``method.t``,
#: ``dataset.delta``).
_FLAT_PREFIXES = {
    "method_params": ("method_params.", "method."),
    "dataset_params": ("dataset_params.", "dataset."),
    "params": ("params.",),
}


def _lookup_in(row, container, name):
    for prefix in _FLAT_PREFIXES.get(container, ()):
        flat = row.get(prefix + name, MISSING)
        if flat is not MISSING:
            return flat
    mapping = _as_mapping(row.get(container))
    if mapping is not None and name in mapping:
        return mapping[name]
    # ``method`` / ``dataset`` may themselves be nested dicts with a ``params`` entry
    for key in _ID_KEYS.get(container, ()):
        m = _as_mapping(row.get(key))
        if m is not None:
            inner = _as_mapping(m.get("params"))
            if inner is not None and name in inner:
                return inner[name]
            continue
        params = _id_params(row.get(key))
        if name in params:
            return params[name]
    return MISSING


def get_field(row, spec, default=MISSING):
    """Value of the logical field ``spec`` in ``row`` (see the module docstring for spec forms).

    Returns ``default`` when the field is absent; with no default, raises ``KeyError`` naming the spec.

    Examples
    --------
    >>> row = {"method_id": "lawonn2014[iterations=100,t=0.1]", "iterations": 37, "K0": 13.4,
    ...        "dataset_params": '{"delta": 0.25}'}
    >>> get_field(row, "method_params.iterations"), get_field(row, "iterations"), get_field(row, "delta")
    (100, 37, 0.25)
    >>> get_field(row, ("kappa_before", "K0")), get_field(row, "missing", None)
    (13.4, None)
    """
    value = _get(row, spec)
    if value is MISSING:
        if default is MISSING:
            raise KeyError(f"field {spec!r} not found in row with keys {sorted(map(str, row))[:20]}")
        return default
    return value


def _get(row, spec):
    if callable(spec):
        return spec(row)
    if isinstance(spec, (tuple, list)):
        for s in spec:
            v = _get(row, s)
            if v is not MISSING:
                return v
        return MISSING
    if not isinstance(spec, str):
        raise TypeError(f"field spec: expected a str, a tuple of str or a callable, got {spec!r}")
    if spec in row:
        return row[spec]
    head, dot, tail = spec.partition(".")
    if dot and head in _ID_KEYS:
        return _lookup_in(row, head, tail)
    for container in _CONTAINERS:
        v = _lookup_in(row, container, spec)
        if v is not MISSING:
            return v
    return MISSING


def to_float(value):
    """``value`` as a float; ``None``, ``""`` and unparsable text give NaN."""
    if value is None or isinstance(value, bool):
        return float("nan") if value is None else float(value)
    if isinstance(value, numbers.Real):
        return float(value)
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")


def method_of(row):
    """The method config id (or name) of a row, or ``""``."""
    for k in METHOD_KEYS:
        v = row.get(k)
        if isinstance(v, str) and v:
            return v
        m = _as_mapping(v)
        if m is not None and isinstance(m.get("id", m.get("name")), str):
            return m.get("id", m.get("name"))
    return ""


def method_name(row):
    """The registry name of a row's method: its config id up to ``[``."""
    return method_of(row).split("[", 1)[0]


def dataset_of(row):
    """The dataset id (or name) of a row, or ``""``."""
    for k in DATASET_KEYS:
        v = row.get(k)
        if isinstance(v, str) and v:
            return v
    return ""


def is_ok(row, status_key="status", ok=("ok", "success", "done", "completed")):
    """True for rows without a status and rows whose status is one of ``ok``."""
    st = row.get(status_key)
    return st is None or st == "" or str(st).lower() in ok


def group_key(values):
    """A hashable, order-stable key for a group of field values (floats rounded to 9 digits)."""
    out = []
    for v in values:
        if isinstance(v, float) and math.isfinite(v):
            v = round(v, 9)
            if v == int(v):
                v = float(int(v))
        elif isinstance(v, numbers.Integral) and not isinstance(v, bool):
            v = float(v)
        elif isinstance(v, (dict, list)):
            v = json.dumps(v, sort_keys=True)
        out.append(v)
    return tuple(out)


def sort_key(key):
    """Sort key for group keys mixing numbers, strings and None."""
    parts = []
    for v in key:
        if v is None:
            parts.append((0, 0.0, ""))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            parts.append((1, float(v), ""))
        else:
            parts.append((2, 0.0, str(v)))
    return tuple(parts)


# ------------------------------------------------------------------------------------------------------------
# loading


def _parse_cell(text):
    if text is None:
        return None
    t = text.strip()
    if t == "":
        return None
    low = t.lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("nan", "inf", "-inf", "+inf"):
        return float(low)
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def parse_csv_lines(lines):
    """``(rows, columns, comments)`` of CSV lines with a header; leading ``#`` lines are the comments."""
    comments, body = [], []
    for line in lines:
        if not body and line.startswith("#"):
            comments.append(line[1:].strip())
        else:
            body.append(line)
    reader = csv.DictReader(body)
    rows = [{k: _parse_cell(v) for k, v in r.items()} for r in reader]
    return rows, list(reader.fieldnames or []), comments


def read_csv_rows(path):
    """:func:`parse_csv_lines` of a CSV file."""
    with open(path, newline="", encoding="utf-8") as fh:
        return parse_csv_lines(fh.read().splitlines(keepends=True))


# a results table has at least one of these columns (exports of a store have them all)
_RESULT_COLUMNS = ("status", "method", "method_name", "trial_key")


def _read_json(path):
    """The JSON value of a file, or ``ValueError`` naming it (undecodable, invalid, nested too deeply)."""
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not a UTF-8 JSON file ({e.reason} at byte {e.start})") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON ({e})") from None
    except RecursionError:
        raise ValueError(f"{path}: JSON nested too deeply") from None


def _result_rows(rows, path):
    """``rows`` as a list of dicts from a results file, or ``ValueError`` naming the file: every row an
    object, at least one row, and the columns of a results table (not any CSV)."""
    if not isinstance(rows, list):
        raise ValueError(f"{path}: 'rows' must be a JSON list of objects, got {type(rows).__name__}")
    bad = [i for i, r in enumerate(rows) if not isinstance(r, dict)]
    if bad:
        raise ValueError(
            f"{path}: row {bad[0]} is a {type(rows[bad[0]]).__name__}, not an object of column values"
        )
    if not rows:
        raise ValueError(f"{path}: no result rows; nothing to report")
    cols = set().union(*(r.keys() for r in rows))
    if not cols & set(_RESULT_COLUMNS):
        raise ValueError(
            f"{path}: not a meshlines results table (none of the columns {', '.join(_RESULT_COLUMNS)}; "
            f"found {', '.join(sorted(map(str, cols))[:6])})"
        )
    return [dict(r) for r in rows]


def _sidecar_meta(path):
    path = Path(path)
    for cand in (
        path.with_suffix(".meta.json"),
        path.with_name(path.stem + "_meta.json"),
        path.parent / "meta.json",
        path.parent / "metadata.json",
    ):
        if cand.is_file():
            meta = _read_json(cand)
            if not isinstance(meta, dict):
                raise ValueError(f"{cand}: metadata must be a JSON object, got {type(meta).__name__}")
            return meta
    return {}


_STORE_SUFFIXES = (".sqlite", ".sqlite3", ".db")


def _load_store(path):
    """Rows and metadata of a study results store, through :mod:`meshlines.studies` only."""
    from meshlines import studies

    rows = studies.load_results(path)
    with studies.ResultsStore(path, create=False) as store:
        meta = store.meta()
    meta = dict(meta or {})
    meta.setdefault("store", str(path))
    return [dict(r) for r in rows], meta


def load(source, meta=None):
    """Normalise a results source to ``(rows, meta)``.

    Parameters
    ----------
    source : list of dict, (rows, meta) tuple, or path
        Rows already in memory; or a path to a results store (``.sqlite``/``.db``, rows from
        ``meshlines.studies.load_results`` and metadata from ``ResultsStore.meta()``: ``study``,
        ``base_seed``, ``versions``, ``machine``, ``created_at`` ...), a CSV export (metadata from a sidecar
        ``<stem>.meta.json`` or
        ``meta.json`` beside it), a JSON file ``{"rows": [...], "meta": {...}}``, or a folder holding one of
        these (``results.sqlite``, ``results.db``, ``results.csv``, ``results.json``).
    meta : dict, optional
        Metadata that overrides what the source provides.

    Returns
    -------
    rows : list of dict
    meta : dict

    Examples
    --------
    >>> rows, meta = load([{"K0": 1.0}], meta={"study": "demo"})
    >>> rows, meta
    ([{'K0': 1.0}], {'study': 'demo'})
    """
    got_meta = {}
    if isinstance(source, tuple) and len(source) == 2 and isinstance(source[1], dict):
        rows, got_meta = list(source[0]), dict(source[1])
    elif isinstance(source, (str, os.PathLike)):
        rows, got_meta = _load_path(Path(source))
    else:
        try:
            rows = [dict(r) for r in source]
        except (TypeError, ValueError) as e:
            raise TypeError(
                "rows: expected a list of dict rows, a (rows, meta) pair or a path, "
                f"got {type(source).__name__}"
            ) from e
    merged = {**got_meta, **(meta or {})}
    return rows, merged


def _load_path(path):
    if path.is_dir():
        for name in ("results.sqlite", "results.sqlite3", "results.db", "results.csv", "results.json"):
            if (path / name).is_file():
                return _load_path(path / name)
        stores = sorted(p for p in path.iterdir() if p.suffix in _STORE_SUFFIXES)
        if stores:
            return _load_path(stores[0])
        raise FileNotFoundError(
            f"{path}: no results store (results.sqlite / .db / .csv / .json) in this folder"
        )
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such results file")
    suffix = path.suffix.lower()
    if suffix in _STORE_SUFFIXES:
        return _load_store(path)
    if suffix == ".csv":
        try:
            rows, _, _ = read_csv_rows(path)
        except UnicodeDecodeError as e:
            raise ValueError(f"{path}: not a UTF-8 CSV file ({e.reason} at byte {e.start})") from None
        except csv.Error as e:
            raise ValueError(f"{path}: not a readable CSV file ({e})") from None
        return _result_rows(rows, path), _sidecar_meta(path)
    if suffix == ".json":
        data = _read_json(path)
        if isinstance(data, list):
            return _result_rows(data, path), _sidecar_meta(path)
        if isinstance(data, dict) and "rows" in data:
            meta = data.get("meta", data.get("metadata", {}))
            if not isinstance(meta, dict):
                raise ValueError(f"{path}: 'meta' must be a JSON object, got {type(meta).__name__}")
            return _result_rows(data["rows"], path), dict(meta)
        raise ValueError(f"{path}: expected a JSON list of rows or an object with 'rows' and 'meta'")
    # an SQLite file with another suffix is still recognised by its header
    with open(path, "rb") as fh:
        if fh.read(16) == b"SQLite format 3\x00":
            return _load_store(path)
    raise ValueError(f"{path}: unknown results format {suffix!r}; expected .sqlite, .db, .csv or .json")


def provenance(meta, **extra):
    """One line naming the study, its base seed, versions and any ``extra`` facts (e.g. parameters).

    Examples
    --------
    >>> provenance({"study": "table1", "seed": 7, "versions": {"meshlines": "0.1.0"}}, method="lawonn2014")
    'study table1 · seed 7 · meshlines 0.1.0 · method lawonn2014'
    """
    meta = meta or {}
    parts = []
    name = meta.get("study") or meta.get("study_name") or meta.get("name")
    parts.append(f"study {name}" if name else "study (unnamed)")
    seed = meta.get("seed", meta.get("base_seed"))
    parts.append(f"seed {seed}" if seed is not None else "seed (not recorded)")
    versions = meta.get("versions")
    if isinstance(versions, dict):
        for k in ("meshlines", "numpy", "scipy"):
            if k in versions:
                parts.append(f"{k} {versions[k]}")
    elif versions:
        parts.append(str(versions))
    for k, v in extra.items():
        if v is None or v == "":
            continue
        parts.append(f"{k.replace('_', ' ')} {v}")
    return " · ".join(parts)
