"""Declarative study definitions (TOML files or dicts of the same shape) and their expansion into trials.

Schema
------
Top level:

``name`` (str, required)
    Letters, digits, ``_``, ``-`` and ``.``; names the default store ``results/<name>.sqlite``.
``description`` (str)
    One line shown by ``meshlines study list``.
``seed`` (int >= 0, required)
    The study seed; every trial's seeds are derived from it and the trial's identity.
``repetitions`` (int >= 1, default 1)
    Independent draws of every dataset (repetition r of a dataset is the same for all methods).
``metrics`` (list of str)
    Names from :data:`meshlines.studies.metrics_map.METRICS` (default: all).
``timeout`` (float > 0)
    Default per-trial timeout in seconds (the command line's ``--timeout`` overrides it).
``imports`` (list of str)
    Modules that register extra methods or dataset factories, imported in every worker.
``[[datasets]]``
    A catalogue of datasets: ``id`` (str), ``generator`` (a name from
    :func:`~meshlines.studies.available_datasets`), ``params`` (table) and optionally ``grid`` (a table of
    lists, expanded as a Cartesian product and merged into ``params``; all expansions share the ``id``).
``methods`` (list of str)
    Patterns such as ``"lawonn2014[t=0.5|0.1,iterations=100]"``, expanded by
    :func:`meshlines.registry.select`.
    When given, every catalogue dataset is run with every method (the plain Cartesian form).
``[[groups]]``
    Paired blocks for tables whose rows vary dataset and method parameters together: ``id`` (str, recorded in
    the ``group`` column), ``datasets`` (catalogue ids and/or inline dataset tables), ``dataset_params``
    (a table merged into the params of each of the group's datasets), ``methods`` (patterns) and optionally
    ``repetitions``. Each group is the product of its datasets, repetitions and methods.

A trial is identified by (dataset id, generator, params, method configuration id, repetition); the identity
fixes its seeds and its key in the results store. Two blocks that produce the same trial are an error. The
same dataset (id and params) in two groups gives the same surfaces; give rows different ids for independent
draws.

Example
-------
.. code-block:: toml

    name = "example"
    seed = 7
    repetitions = 2
    metrics = ["K0", "K", "ratio", "hausdorff"]

    [[datasets]]
    id = "cubic"
    generator = "cubic_polynomial"
    params = { delta = 0.25 }

    [[groups]]
    id = "n20-clean"
    datasets = ["cubic"]
    methods = ["lawonn2014[t=0.5|0.1|0.0,iterations=20]"]

    [[groups]]
    id = "n100-pnoise"
    datasets = ["cubic"]
    dataset_params = { parametric_noise = 0.01 }
    methods = ["lawonn2014[t=0.5|0.1|0.0,iterations=100]"]
"""

from __future__ import annotations

import copy
import importlib
import inspect
import os
import re
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import NamedTuple

from .seeds import canonical_json, derive_seed, identity_digest

__all__ = [
    "Study", "Trial", "StudyInfo", "load_study", "list_studies", "plan_size", "study_definition", "PlanSize",
    "PlanSizeWarning",
    "PLAN_WARN_TRIALS", "PLAN_MAX_TRIALS",
]  # fmt: skip

#: Above this many planned trials, loading a study warns (:class:`PlanSizeWarning`) before expanding it.
PLAN_WARN_TRIALS = 100_000
#: Above this many planned trials a study is refused before expansion: planning alone would take minutes
#: and gigabytes (2M trials: about 170 s and 5.5 GB), and the store one row per trial.
PLAN_MAX_TRIALS = 5_000_000

_NAME = re.compile(r"[A-Za-z0-9_.\-]+")
_TOP_KEYS = {
    "name", "description", "seed", "repetitions", "metrics", "timeout", "imports", "datasets", "methods",
    "groups", "report",
}  # fmt: skip
_DATASET_KEYS = {"id", "generator", "params", "grid", "description"}
_GROUP_KEYS = {"id", "datasets", "dataset_params", "methods", "repetitions", "description"}


@dataclass
class Trial:
    """One planned trial: a dataset draw and a method configuration.

    Attributes
    ----------
    key : str
        Unique, readable key ``<dataset id>:<params hash>/<method id>/r<repetition>``.
    index : int
        Position in the study's plan (for ordering tables).
    group : str or None
        The group id (``None`` for the Cartesian block).
    dataset_id, generator : str
    dataset_params : dict
    method : str
        Configuration id ``name[k=v,...]``.
    method_name : str
    method_params : dict
        The full parameters the method runs with (defaults filled in).
    repetition : int
    dataset_seed, method_seed : int
        Derived seeds; the dataset factory gets the first, a method that takes ``rng`` the second.
    """

    key: str
    index: int
    group: str | None
    dataset_id: str
    generator: str
    dataset_params: dict
    method: str
    method_name: str
    method_params: dict
    repetition: int
    dataset_seed: int
    method_seed: int

    def spec(self, metrics, imports=()):
        """The plain, picklable description a worker needs to execute the trial."""
        return {
            "key": self.key,
            "generator": self.generator,
            "dataset_params": copy.deepcopy(self.dataset_params),
            "dataset_seed": self.dataset_seed,
            "method_name": self.method_name,
            "method_params": copy.deepcopy(self.method_params),
            "method_seed": self.method_seed,
            "metrics": list(metrics),
            "imports": [list(x) for x in imports],
        }


class StudyInfo(NamedTuple):
    """A built-in study: its ``name``, one-line ``description`` and the ``path`` of its TOML file."""

    name: str
    description: str
    path: Path


def _err(where, msg):
    return ValueError(f"{where}: {msg}")


def _check_keys(d, allowed, where):
    if not isinstance(d, dict):
        raise _err(where, f"expected a table, got {type(d).__name__}")
    unknown = sorted(set(d) - allowed)
    if unknown:
        raise _err(where, f"unknown key(s) {unknown}; allowed: {sorted(allowed)}")


def _check_int(v, where, minimum):
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        raise _err(where, f"expected an integer >= {minimum}, got {v!r}")
    return v


def _check_str_list(v, where):
    if isinstance(v, str) or not isinstance(v, (list, tuple)) or not all(isinstance(x, str) for x in v):
        raise _err(where, f"expected a list of strings, got {v!r}")
    return list(v)


class PlanSizeWarning(UserWarning):
    """A study plans more than :data:`PLAN_WARN_TRIALS` trials."""


class PlanSize(NamedTuple):
    """The size of a study's plan, counted from its definition without expanding it.

    ``trials`` is exact for definitions :meth:`Study.from_dict` accepts; ``blocks`` lists, per block (the
    top-level datasets × methods, then each group), ``(group, dataset configurations, method configurations,
    repetitions)``.
    """

    trials: int
    blocks: list

    def describe(self):
        parts = [
            f"{'top level' if g is None else g}: {d:,} dataset configurations x {m:,} method configurations "
            f"x {r} repetitions"
            for g, d, m, r in self.blocks
        ]
        return f"{self.trials:,} trials ({'; '.join(parts)})"


def _n_grid(grid):
    n = 1
    for v in grid.values():
        n *= len(v) if isinstance(v, (list, tuple)) else 1
    return n


def _n_methods(pats):
    from meshlines.registry import parse_config_id

    n = 0
    for pat in pats if isinstance(pats, (list, tuple)) else []:
        try:
            _, params = parse_config_id(pat) if isinstance(pat, str) else ("", {})
        except ValueError:
            continue
        n += _n_grid(params)
    return n


def plan_size(d):
    """Count the trials a study definition plans, without expanding its grids (cheap for any size).

    Parameters
    ----------
    d : dict or Study
        The TOML structure of a study (or a loaded :class:`Study`, whose plan exists already).

    Returns
    -------
    PlanSize

    Examples
    --------
    >>> plan_size({"name": "s", "seed": 1, "repetitions": 2, "methods": ["lawonn2014[t=0.5|0.1]"],
    ...            "datasets": [{"id": "g", "generator": "wavy_grid", "grid": {"n": [9, 11, 13]}}]}).trials
    12
    """
    if isinstance(d, Study):
        counts = [(b["group"], len(b["datasets"]), len(b["methods"]), b["repetitions"]) for b in d.blocks]
        return PlanSize(len(d.trials()), counts)
    if not isinstance(d, dict):
        raise TypeError(f"study: expected a dict, got {type(d).__name__}")

    def count(entry):
        return _n_grid(entry.get("grid", {})) if isinstance(entry, dict) and isinstance(
            entry.get("grid", {}), dict) else 1  # fmt: skip

    raw = d.get("datasets", [])
    raw = raw if isinstance(raw, list) else []
    by_id = {e.get("id"): count(e) for e in raw if isinstance(e, dict)}
    reps = d.get("repetitions", 1)
    reps = reps if isinstance(reps, int) and not isinstance(reps, bool) and reps > 0 else 1
    blocks = []
    if "methods" in d:
        blocks.append((None, sum(count(e) for e in raw), _n_methods(d["methods"]), reps))
    groups = d.get("groups", [])
    for gi, g in enumerate(groups if isinstance(groups, list) else []):
        if not isinstance(g, dict):
            continue
        refs = g.get("datasets", [])
        nd = sum(
            by_id.get(r, 0) if isinstance(r, str) else count(r)
            for r in (refs if isinstance(refs, list) else [])
        )
        greps = g.get("repetitions", reps)
        greps = greps if isinstance(greps, int) and not isinstance(greps, bool) and greps > 0 else reps
        blocks.append((g.get("id", f"group{gi}"), nd, _n_methods(g.get("methods", [])), greps))
    return PlanSize(sum(nd * nm * r for _, nd, nm, r in blocks), blocks)


def check_plan_size(d, where):
    """Warn (:class:`PlanSizeWarning`) above :data:`PLAN_WARN_TRIALS` and refuse above
    :data:`PLAN_MAX_TRIALS` planned trials, before anything is expanded."""
    import warnings

    size = plan_size(d)
    if size.trials > PLAN_MAX_TRIALS:
        raise _err(
            where,
            f"plans {size.describe()}, more than the limit of {PLAN_MAX_TRIALS:,}; split the study or shrink "
            "its grids ('meshlines study run --dry-run' prints the plan size)",
        )
    if size.trials > PLAN_WARN_TRIALS:
        warnings.warn(
            f"{where}: plans {size.describe()}; expanding it takes about {size.trials / 12_000:.0f} s and "
            f"{size.trials * 2.8e-6:.1f} GB before the first trial",
            PlanSizeWarning,
            stacklevel=3,
        )
    return size


def _expand(grid):
    from meshlines.registry import expand_grid

    return expand_grid(grid)


@dataclass
class Study:
    """A declarative study; build it with :func:`load_study` (or :meth:`from_dict`).

    Attributes
    ----------
    name, description : str
    seed, repetitions : int
    metrics : list of str
    timeout : float or None
    imports : list of str
    datasets : list of dict
        The catalogue (grids already expanded), each ``{"id", "generator", "params"}``.
    blocks : list of dict
        ``{"group", "datasets", "methods", "repetitions"}``: the Cartesian block (when top-level ``methods``
        is given) followed by the groups.
    definition : dict
        The validated definition as plain data (stored with the results).
    source_text : str or None
        The TOML text the study was read from.
    source : str
        Where it came from (a path, ``builtin:<name>`` or ``dict``).
    """

    name: str
    description: str
    seed: int
    repetitions: int
    metrics: list
    timeout: float | None
    imports: list
    datasets: list
    blocks: list
    definition: dict
    source_text: str | None = None
    source: str = "dict"
    _trials: list | None = field(default=None, repr=False, compare=False)

    # -----------------------------------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, d, *, source_text=None, source="dict"):
        """Validate a study definition (the TOML structure as a dict); errors name the offending key."""
        from .datasets import available_datasets, check_dataset_params
        from .metrics_map import available_metrics, check_metric_names

        if not isinstance(d, dict):
            raise TypeError(f"study: expected a dict, got {type(d).__name__}")
        d = copy.deepcopy(d)
        name = d.get("name")
        where = f"study {name!r}" if isinstance(name, str) else "study"
        _check_keys(d, _TOP_KEYS, where)
        if not isinstance(name, str) or not _NAME.fullmatch(name):
            raise _err(where, f"name: letters, digits, '_', '-' and '.' only, got {name!r}")
        if "seed" not in d:
            raise _err(where, "seed: required (a non-negative integer)")
        seed = _check_int(d["seed"], f"{where}: seed", 0)
        reps = _check_int(d.get("repetitions", 1), f"{where}: repetitions", 1)
        desc = d.get("description", "")
        if not isinstance(desc, str):
            raise _err(where, f"description: expected a string, got {desc!r}")
        imports = _check_str_list(d.get("imports", []), f"{where}: imports")
        for mod in imports:
            importlib.import_module(mod)  # registers the module's methods, datasets and metrics here as well
        metrics = check_metric_names(d.get("metrics", available_metrics()))
        timeout = d.get("timeout")
        if timeout is not None and (
            isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not timeout > 0
        ):
            raise _err(where, f"timeout: expected a positive number of seconds, got {timeout!r}")
        check_plan_size(d, where)  # counted before any grid is expanded

        def dataset(entry, w):
            _check_keys(entry, _DATASET_KEYS, w)
            did = entry.get("id")
            if not isinstance(did, str) or not _NAME.fullmatch(did):
                raise _err(w, f"id: letters, digits, '_', '-' and '.' only, got {did!r}")
            gen = entry.get("generator")
            if gen not in available_datasets():
                raise _err(
                    w, f"generator: unknown dataset generator {gen!r}; available: {available_datasets()}"
                )
            params = entry.get("params", {})
            grid = entry.get("grid", {})
            if not isinstance(params, dict):
                raise _err(w, f"params: expected a table, got {params!r}")
            if not isinstance(grid, dict) or not all(isinstance(v, list) and v for v in grid.values()):
                raise _err(w, f"grid: expected a table of non-empty lists, got {grid!r}")
            both = sorted(set(params) & set(grid))
            if both:
                raise _err(w, f"grid: key(s) {both} are also in params")
            out = []
            for combo in _expand(grid):
                p = {**params, **combo}
                try:
                    check_dataset_params(gen, p)
                    canonical_json(p, name="params")
                except (TypeError, ValueError) as e:
                    raise _err(w, str(e)) from None
                out.append({"id": did, "generator": gen, "params": p})
            return out

        raw_datasets = d.get("datasets", [])
        if not isinstance(raw_datasets, list):
            raise _err(where, "datasets: expected a list of tables ([[datasets]])")
        catalogue = []
        by_id = {}
        for i, entry in enumerate(raw_datasets):
            w = f"{where}: datasets[{i}]"
            expanded = dataset(entry, w)
            did = expanded[0]["id"]
            if did in by_id:
                raise _err(w, f"id: duplicate dataset id {did!r}")
            by_id[did] = expanded
            catalogue.extend(expanded)

        def methods(pats, w):
            from meshlines.registry import select

            pats = _check_str_list(pats, w)
            if not pats:
                raise _err(w, "expected at least one method pattern")
            try:
                return [(entry, full, cid) for entry, full, cid in select(pats)]
            except (TypeError, ValueError) as e:
                raise _err(w, str(e)) from None

        blocks = []
        if "methods" in d:
            if not catalogue:
                raise _err(where, "methods: given, but there are no [[datasets]] to run them on")
            blocks.append(
                {
                    "group": None,
                    "datasets": catalogue,
                    "methods": methods(d["methods"], f"{where}: methods"),
                    "repetitions": reps,
                }
            )
        raw_groups = d.get("groups", [])
        if not isinstance(raw_groups, list):
            raise _err(where, "groups: expected a list of tables ([[groups]])")
        group_ids = set()
        for gi, g in enumerate(raw_groups):
            w = f"{where}: groups[{gi}]"
            _check_keys(g, _GROUP_KEYS, w)
            gid = g.get("id", f"group{gi}")
            if not isinstance(gid, str) or not _NAME.fullmatch(gid):
                raise _err(w, f"id: letters, digits, '_', '-' and '.' only, got {gid!r}")
            if gid in group_ids:
                raise _err(w, f"id: duplicate group id {gid!r}")
            group_ids.add(gid)
            override = g.get("dataset_params", {})
            if not isinstance(override, dict):
                raise _err(w, f"dataset_params: expected a table, got {override!r}")
            refs = g.get("datasets")
            if not isinstance(refs, list) or not refs:
                raise _err(w, "datasets: expected a non-empty list of dataset ids or tables")
            ds = []
            for k, ref in enumerate(refs):
                if isinstance(ref, str):
                    if ref not in by_id:
                        raise _err(
                            f"{w}.datasets[{k}]", f"unknown dataset id {ref!r}; known: {sorted(by_id)}"
                        )
                    base = by_id[ref]
                elif isinstance(ref, dict):
                    base = dataset(ref, f"{w}.datasets[{k}]")
                    if base[0]["id"] in by_id:
                        raise _err(f"{w}.datasets[{k}]", f"id {base[0]['id']!r} is already a [[datasets]] id")
                else:
                    raise _err(f"{w}.datasets[{k}]", f"expected a dataset id or a table, got {ref!r}")
                for item in base:
                    p = {**item["params"], **override}
                    try:
                        check_dataset_params(item["generator"], p)
                        canonical_json(p, name="params")
                    except (TypeError, ValueError) as e:
                        raise _err(f"{w}.dataset_params", str(e)) from None
                    ds.append({**item, "params": p})
            if "methods" not in g:
                raise _err(w, "methods: required")
            greps = _check_int(g.get("repetitions", reps), f"{w}: repetitions", 1)
            blocks.append(
                {
                    "group": gid,
                    "datasets": ds,
                    "methods": methods(g["methods"], f"{w}: methods"),
                    "repetitions": greps,
                }
            )
        if not blocks:
            raise _err(where, "no trials: give top-level methods (with [[datasets]]) or [[groups]]")
        if "report" in d:  # options of `meshlines report` (figures), checked by meshlines.reports.figures
            from meshlines.reports.figures import check_report_table

            try:
                check_report_table(d["report"])
            except ValueError as e:
                raise _err(f"{where}: report", str(e)) from None
        definition = {k: d[k] for k in sorted(d)}
        definition.setdefault("repetitions", reps)
        definition["metrics"] = metrics
        study = cls(
            name=name, description=desc, seed=seed, repetitions=reps, metrics=metrics,
            timeout=None if timeout is None else float(timeout), imports=imports, datasets=catalogue,
            blocks=blocks, definition=definition, source_text=source_text, source=source,
        )  # fmt: skip
        study.trials()  # plan once, so duplicate trials are reported at load time
        return study

    @classmethod
    def from_toml(cls, path):
        """Read a study from a TOML file."""
        p = Path(path)
        text = p.read_text(encoding="utf-8")
        try:
            d = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{p}: not valid TOML ({e})") from None
        return cls.from_dict(d, source_text=text, source=str(p))

    # -----------------------------------------------------------------------------------------------------
    def trials(self):
        """The planned trials, in a stable order (block, dataset, repetition, method)."""
        if self._trials is not None:
            return list(self._trials)
        out = []
        seen = {}
        for block in self.blocks:
            for ds in block["datasets"]:
                dpart = {"id": ds["id"], "generator": ds["generator"], "params": ds["params"]}
                dhash = identity_digest({"generator": ds["generator"], "params": ds["params"]})[:8]
                for rep in range(block["repetitions"]):
                    dseed = derive_seed(self.seed, {"part": "dataset", "dataset": dpart, "repetition": rep})
                    for entry, full, cid in block["methods"]:
                        key = f"{ds['id']}:{dhash}/{cid}/r{rep}"
                        if key in seen:
                            raise ValueError(
                                f"study {self.name!r}: trial {key} is planned twice (groups "
                                f"{seen[key]!r} and {block['group']!r}); give the rows different dataset "
                                "ids or methods"
                            )
                        seen[key] = block["group"]
                        mseed = derive_seed(
                            self.seed, {"part": "method", "dataset": dpart, "method": cid, "repetition": rep}
                        )
                        out.append(Trial(
                            key=key, index=len(out), group=block["group"], dataset_id=ds["id"],
                            generator=ds["generator"], dataset_params=copy.deepcopy(ds["params"]), method=cid,
                            method_name=entry.name, method_params=dict(full), repetition=rep,
                            dataset_seed=dseed, method_seed=mseed,
                        ))  # fmt: skip
        self._trials = out
        return list(out)

    def worker_imports(self):
        """``(module, file)`` pairs workers import so that entries and factories defined outside meshlines
        (e.g. in a test module) are registered there too."""
        from meshlines.registry import get

        from .datasets import get_dataset

        out = [(m, None) for m in self.imports]
        objs = [type(get(name)) for name in sorted({e.name for b in self.blocks for e, _, _ in b["methods"]})]
        objs += [
            get_dataset(g) for g in sorted({ds["generator"] for b in self.blocks for ds in b["datasets"]})
        ]
        for obj in objs:
            mod = obj.__module__
            if mod == "meshlines" or mod.startswith("meshlines."):
                continue
            try:
                file = inspect.getfile(obj)
            except TypeError:
                file = None
            if (mod, file) not in out:
                out.append((mod, file))
        return out


def _configs_dir():
    return resources.files("meshlines.studies").joinpath("configs")


def list_studies():
    """The built-in studies (TOML files shipped in ``meshlines/studies/configs``), sorted by name.

    Returns
    -------
    list of StudyInfo

    Examples
    --------
    >>> names = [s.name for s in list_studies()]
    >>> "smoke" in names and "table1-quick" in names
    True
    """
    out = []
    for entry in sorted(_configs_dir().iterdir(), key=lambda e: e.name):
        if not entry.name.endswith(".toml"):
            continue
        text = entry.read_text(encoding="utf-8")
        try:
            desc = tomllib.loads(text).get("description", "")
        except tomllib.TOMLDecodeError as e:
            desc = f"(invalid TOML: {e})"
        out.append(StudyInfo(entry.name[: -len(".toml")], desc, Path(str(entry))))
    return out


def study_definition(source):
    """The raw definition (the TOML structure as a dict, not validated or expanded) of a built-in name, a
    TOML file, a dict or a :class:`Study`; what :func:`plan_size` counts for ``study run --dry-run``."""
    if isinstance(source, Study):
        return source.definition
    if isinstance(source, dict):
        return source
    p = Path(source)
    if not (p.is_file() or str(source).endswith(".toml")):
        builtin = {s.name: s.path for s in list_studies()}
        if str(source) not in builtin:
            return load_study(source).definition  # the usual error listing the built-in names
        p = Path(builtin[str(source)])
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{p}: not valid TOML ({e})") from None


def load_study(source):
    """A :class:`Study` from a built-in name, a TOML file path, a dict, or a :class:`Study`.

    Parameters
    ----------
    source : str, os.PathLike, dict or Study
        A path to an existing file (or any name ending in ``.toml``) is read as TOML; another string is the
        name of a built-in study (:func:`list_studies`); a dict is validated as the TOML structure.

    Returns
    -------
    Study

    Raises
    ------
    ValueError
        An unknown built-in name (the message lists them) or an invalid definition.
    FileNotFoundError
        A ``.toml`` path that does not exist.

    Examples
    --------
    >>> s = load_study("smoke")
    >>> s.name, len(s.trials())
    ('smoke', 8)
    """
    if isinstance(source, Study):
        return source
    if isinstance(source, dict):
        return Study.from_dict(source)
    if not isinstance(source, (str, os.PathLike)):
        raise TypeError(f"study: expected a name, a path, a dict or a Study, got {type(source).__name__}")
    p = Path(source)
    if p.is_file() or str(source).endswith(".toml"):
        if not p.is_file():
            raise FileNotFoundError(2, "no such study file", str(p))
        return Study.from_toml(p)
    builtin = {s.name: s.path for s in list_studies()}
    if str(source) not in builtin:
        raise ValueError(
            f"study: {str(source)!r} is neither a TOML file nor a built-in study; built-in: {sorted(builtin)}"
        )
    s = Study.from_toml(builtin[str(source)])
    s.source = f"builtin:{source}"
    return s
