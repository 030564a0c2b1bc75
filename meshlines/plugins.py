"""Third-party registry entries through Python entry points.

A package adds its own feature-line method by declaring an entry point in the group ``meshlines.lines``
(``pyproject.toml``)::

    [project.entry-points."meshlines.lines"]
    my_lines = "my_package.lines:MyLines"

The target is either an :class:`~meshlines.registry.Entry` subclass, which is registered, or a callable
without arguments, which is called and may register entries itself or return an iterable of ``Entry``
subclasses to register. :func:`load_entry_points` loads every entry point of a group; a plugin that fails to
import, raises, returns something else, or clashes with a registered name is skipped with a
:class:`PluginWarning` naming it, so one broken plugin never breaks the others.

Examples
--------
>>> from meshlines.plugins import load_entry_points
>>> load_entry_points("meshlines.no-such-group")
[]
"""

from __future__ import annotations

import importlib.metadata as _metadata
import warnings
from typing import Any

from . import registry as _registry

__all__ = ["load_entry_points", "PluginWarning", "study_imports", "import_study_modules"]


class PluginWarning(UserWarning):
    """A plugin entry point could not be loaded and was skipped."""


def _entry_points(group):
    return sorted(_metadata.entry_points(group=group), key=lambda ep: (ep.name, ep.value))


def _register_target(target, group):
    if isinstance(target, type):
        if not issubclass(target, _registry.Entry):
            raise TypeError(f"{target!r} is a class but not a meshlines.registry.Entry subclass")
        return [_register_class(target, group)]
    if callable(target):
        out = target()
        if out is None:
            return []
        classes = list(out)
        for cls in classes:
            if not (isinstance(cls, type) and issubclass(cls, _registry.Entry)):
                raise TypeError(f"returned {cls!r}, which is not a meshlines.registry.Entry subclass")
        return [_register_class(cls, group) for cls in classes]
    raise TypeError(f"{target!r} is neither an Entry subclass nor a callable")


def _register_class(cls, group):
    if group == "meshlines.lines" and getattr(cls, "role", None) != "lines":
        raise TypeError(f"entry {cls.__name__} has role {getattr(cls, 'role', None)!r}; expected 'lines'")
    existing = _registry._REGISTRY.get(cls.name)
    if existing is not None and existing is not cls and _same_definition(existing, cls):
        return existing  # loaded before (a factory builds a new class object each call): keep the first
    return _registry.register(cls)


def _same_definition(a, b):
    return (a.__module__, a.__qualname__) == (b.__module__, b.__qualname__)


def load_entry_points(group: str = "meshlines.lines") -> list[type[_registry.Entry]]:
    """Load and register the registry entries published in the entry-point ``group``.

    Parameters
    ----------
    group : str, optional
        Entry-point group (default ``"meshlines.lines"``, whose entries must have role ``"lines"``).

    Returns
    -------
    list of type
        The registered :class:`~meshlines.registry.Entry` subclasses, in entry-point name order. Loading a
        group again is harmless: an entry already registered from the same definition is kept.

    Warns
    -----
    PluginWarning
        For each entry point that fails; the message names the entry point, its target and the error.
    """
    loaded = []
    for ep in _entry_points(group):
        try:
            target = ep.load()
            loaded.extend(_register_target(target, group))
        except Exception as e:  # a broken plugin must not break the others
            warnings.warn(
                f"meshlines plugin {ep.name!r} ({ep.value}) in group {group!r} skipped: "
                f"{type(e).__name__}: {e}",
                PluginWarning,
                stacklevel=2,
            )
    return loaded


def study_imports(meta: dict[str, Any]) -> list[str]:
    """The modules a study imports (its ``imports`` key), from a results store's metadata.

    Parameters
    ----------
    meta : dict
        ``ResultsStore.meta()`` or a report's metadata: the study definition is read from ``study_json``
        (a dict, or its JSON text) or, failing that, from ``study_toml``.

    Returns
    -------
    list of str
        Module names in the study's order (empty when the study imports nothing or no definition is stored).

    Examples
    --------
    >>> study_imports({"study_json": {"name": "s", "imports": ["mypkg", "mypkg.lines"]}})
    ['mypkg', 'mypkg.lines']
    >>> study_imports({"study_toml": 'name = "s"\\nimports = ["other"]\\n'})
    ['other']
    >>> study_imports({})
    []
    """
    import json
    import tomllib

    definition = meta.get("study_json")
    if isinstance(definition, str):
        try:
            definition = json.loads(definition)
        except ValueError:
            definition = None
    if not isinstance(definition, dict) and isinstance(meta.get("study_toml"), str):
        try:
            definition = tomllib.loads(meta["study_toml"])
        except tomllib.TOMLDecodeError:
            definition = None
    if not isinstance(definition, dict):
        return []
    mods = definition.get("imports") or []
    return [m for m in mods if isinstance(m, str)]


def import_study_modules(meta: dict[str, Any]) -> list[str]:
    """Import the modules a study imports, so that its plugin methods and datasets are registered here.

    A report, a status or a replay of a study whose TOML says ``imports = ["mypkg"]`` needs ``mypkg``'s
    registry entries just as the run did.

    Parameters
    ----------
    meta : dict
        See :func:`study_imports`.

    Returns
    -------
    list of str
        The modules imported.

    Raises
    ------
    ImportError
        When one cannot be imported; the message names the module, the study and what to do.
    """
    import importlib

    mods = study_imports(meta)
    for mod in mods:
        try:
            importlib.import_module(mod)
        except ImportError as e:
            raise ImportError(
                f"study {meta.get('study')!r} imports {mod!r}, which cannot be imported here ({e}); install "
                "that package or put its folder on PYTHONPATH"
            ) from e
    return mods
