"""A declarative registry of methods and baselines with parameter grids (convention 9).

Each entry is a small adapter class: a ``name``, a ``role`` (``"smoother"`` or ``"lines"``), ``parameters``
(a dict of lists, expanded as a Cartesian product for studies), ``defaults``, optional ``requirements``
(importable module names) and a ``skip(**problem) -> (bool, reason)`` hook for inputs it cannot handle.
Smoothers implement ``run(mesh, curve, **params)`` and return an object with at least a ``curve``
(:class:`~meshlines.SurfaceCurve` on the input mesh) attribute.

Role subpackages register their entries explicitly in their ``__init__`` with :func:`register`.
Configurations get readable ids ``name[k=v,...]`` used in tables and on the command line, and
:func:`parse_config_id` reads them back.

Examples
--------
>>> from meshlines.registry import config_id, parse_config_id
>>> config_id("lawonn2014", {"t": 0.1, "iterations": 100})
'lawonn2014[iterations=100,t=0.1]'
>>> parse_config_id("lawonn2014[iterations=100,t=0.1]")
('lawonn2014', {'iterations': 100, 't': 0.1})
"""

from __future__ import annotations

import importlib
import itertools
import re
from typing import Any, Sequence, TypeVar

__all__ = [
    "Entry",
    "SolverEntry",
    "register",
    "get",
    "available",
    "expand_grid",
    "config_id",
    "parse_config_id",
    "select",
]

_REGISTRY: dict[str, type[Entry]] = {}
E = TypeVar("E", bound="Entry")


class Entry:
    """Base class for registered methods and baselines."""

    name: str | None = None
    role: str = "smoother"
    description: str = ""
    parameters: dict[str, list[Any]] = {}  # grid: {param: [values, ...]}
    defaults: dict[str, Any] = {}
    requirements: tuple[str, ...] = ()

    def skip(self, **problem: Any) -> tuple[bool, str]:
        """Return ``(True, reason)`` for a problem this entry cannot handle (default: never skip)."""
        return False, ""

    def missing_requirements(self) -> list[str]:
        out: list[str] = []
        for mod in self.requirements:
            try:
                importlib.import_module(mod)
            except ImportError:
                out.append(mod)
        return out

    def check_params(self, params: dict[str, Any]) -> dict[str, Any]:
        unknown = set(params) - set(self.defaults) - set(self.parameters)
        if unknown:
            raise ValueError(
                f"{self.name}: unknown parameter(s) {sorted(unknown)}; known: {sorted(set(self.defaults))}"
            )
        return {**self.defaults, **params}

    def run(self, mesh: Any, curve: Any = None, **params: Any) -> Any:  # pragma: no cover - interface
        raise NotImplementedError


class SolverEntry(Entry):
    """An entry backed by a stateful per-mesh solver (convention 8).

    Subclasses set ``solver_class`` (constructed as ``solver_class(mesh)``) and ``solve_method`` (the name of
    the solver method called as ``method(curve, **params)``). One solver is cached per mesh (weakly, so meshes
    are freed), and meshes built without the manifold checks are skipped with a reason.
    """

    solver_class: Any = None
    solve_method: str = "smooth"

    def __init__(self):
        import weakref

        self._solvers = weakref.WeakKeyDictionary()

    def skip(self, mesh=None, **problem):
        if mesh is not None and not mesh.manifold_checked:
            return True, f"{self.name} needs a manifold mesh"
        return False, ""

    def solver(self, mesh):
        s = self._solvers.get(mesh)
        if s is None:
            s = self.solver_class(mesh)
            self._solvers[mesh] = s
        return s

    def run(self, mesh, curve, **params):
        return getattr(self.solver(mesh), self.solve_method)(curve, **self.check_params(params))


def register(entry_cls: type[E]) -> type[E]:
    """Register an :class:`Entry` subclass (usable as a decorator); names must be unique."""
    if not entry_cls.name or not re.fullmatch(r"[A-Za-z0-9_\-]+", entry_cls.name):
        raise ValueError(f"entry name: must be a non-empty identifier, got {entry_cls.name!r}")
    existing = _REGISTRY.get(entry_cls.name)
    if existing is not None and existing is not entry_cls:
        raise ValueError(f"entry name: {entry_cls.name!r} is already registered by {existing.__module__}")
    _REGISTRY[entry_cls.name] = entry_cls
    return entry_cls


_PLUGINS_LOADED = False


def _load_roles():
    # role subpackages register their entries on import; third-party feature-line methods come from the
    # "meshlines.lines" entry-point group (loaded once; a broken plugin is skipped with a warning)
    global _PLUGINS_LOADED
    for mod in ("meshlines.methods", "meshlines.baselines"):
        importlib.import_module(mod)
    if not _PLUGINS_LOADED:
        _PLUGINS_LOADED = True
        from .plugins import load_entry_points

        load_entry_points("meshlines.lines")


def available(role: str | None = None) -> list[str]:
    """Sorted names of registered entries (optionally of one role)."""
    _load_roles()
    return sorted(n for n, c in _REGISTRY.items() if role is None or c.role == role)


def get(name: str) -> Entry:
    """A fresh instance of the registered entry ``name``."""
    _load_roles()
    try:
        return _REGISTRY[name]()
    except KeyError:
        raise ValueError(f"method: unknown method {name!r}; available: {available()}") from None


def expand_grid(grid: dict[str, Any]) -> list[dict[str, Any]]:
    """Cartesian product of a ``{param: [values]}`` dict as a list of dicts (sorted keys)."""
    if not grid:
        return [{}]
    keys = sorted(grid)
    vals = []
    for k in keys:
        v = grid[k]
        vals.append(list(v) if isinstance(v, (list, tuple)) else [v])
    return [dict(zip(keys, combo)) for combo in itertools.product(*vals)]


def _fmt(v):
    if isinstance(v, float):
        return repr(v)
    return str(v)


def config_id(name: str, params: dict[str, Any]) -> str:
    """Readable configuration id ``name[k=v,...]`` (keys sorted)."""
    if not params:
        return name
    return f"{name}[{','.join(f'{k}={_fmt(params[k])}' for k in sorted(params))}]"


def _parse_value(text):
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    if text in ("True", "False"):
        return text == "True"
    return text


def parse_config_id(text: str) -> tuple[str, dict[str, Any]]:
    """Inverse of :func:`config_id`; values are parsed as int, float, bool or str. Lists use ``|``:
    ``lawonn2014[t=0.5|0.1]`` gives ``{'t': [0.5, 0.1]}`` (a grid)."""
    m = re.fullmatch(r"\s*([A-Za-z0-9_\-]+)\s*(?:\[(.*)\])?\s*", text)
    if not m:
        raise ValueError(f"method: cannot parse {text!r}; expected name or name[k=v,...]")
    name, body = m.group(1), m.group(2)
    params = {}
    if body:
        for part in body.split(","):
            if "=" not in part:
                raise ValueError(f"method: parameter {part!r} in {text!r} is not of the form k=v")
            k, v = part.split("=", 1)
            vals = [_parse_value(x.strip()) for x in v.split("|")]
            params[k.strip()] = vals if len(vals) > 1 else vals[0]
    return name, params


def select(patterns: Sequence[str]) -> list[tuple[Entry, dict[str, Any], str]]:
    """Expand ``name[k=v|w,...]`` patterns into ``(entry, params, config_id)`` triples."""
    out = []
    for pat in patterns:
        name, params = parse_config_id(pat)
        entry = get(name)
        grid = {k: (v if isinstance(v, list) else [v]) for k, v in params.items()}
        for combo in expand_grid(grid):
            full = entry.check_params(combo)
            out.append((entry, full, config_id(name, combo)))
    return out
