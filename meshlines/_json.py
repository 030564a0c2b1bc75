"""Strict JSON for everything meshlines prints or writes: ``null`` for NaN and infinities, never bare ``NaN``.

Python's :func:`json.dumps` writes ``NaN``, ``Infinity`` and ``-Infinity`` by default, which are not JSON
(RFC 8259) and which ``jq``, JavaScript's ``JSON.parse`` and many other readers refuse. :func:`dumps`
converts non-finite floats to ``None`` (``null``) and NumPy scalars and arrays to plain Python values first,
then serialises with ``allow_nan=False`` so nothing non-standard can slip through.

Examples
--------
>>> import numpy as np
>>> dumps({"K": float("nan"), "v": np.array([1.0, np.inf]), "n": np.int64(3)})
'{"K": null, "v": [1.0, null], "n": 3}'
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

__all__ = ["jsonable", "dumps"]


def jsonable(value: Any, *, default: Any = None) -> Any:
    """``value`` as plain JSON types: non-finite floats become ``None``, NumPy values plain numbers/lists.

    Parameters
    ----------
    value : object
        Nested dicts, lists, tuples, sets, strings, numbers, booleans, ``None``, NumPy scalars and arrays,
        paths.
    default : callable, optional
        Applied to any other object (as :func:`json.dumps`'s ``default``); without it such an object
        raises ``TypeError``.

    Returns
    -------
    object
        The same structure with only ``dict`` (string keys), ``list``, ``str``, ``int``, finite ``float``,
        ``bool`` and ``None``.
    """
    if value is None or isinstance(value, (str, bool)):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {_key(k): jsonable(v, default=default) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v, default=default) for v in value]
    if isinstance(value, (set, frozenset)):
        return [jsonable(v, default=default) for v in sorted(value, key=repr)]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    np = _numpy()
    if np is not None:
        if isinstance(value, np.ndarray):
            return jsonable(value.tolist(), default=default)
        if isinstance(value, np.generic):
            return jsonable(value.item(), default=default)
    if default is not None:
        return jsonable(default(value))
    raise TypeError(f"object of type {type(value).__name__} is not JSON serialisable")


def _key(k):
    if isinstance(k, str):
        return k
    if k is None or isinstance(k, (bool, int, float)):
        return json.dumps(k)
    return str(k)


def _numpy():
    import sys

    return sys.modules.get("numpy")  # never imports numpy: a NumPy value means it is loaded already


def dumps(value: Any, *, default: Any = None, **kwargs: Any) -> str:
    """Serialise ``value`` as strict JSON (``null`` for NaN/inf); ``kwargs`` go to :func:`json.dumps`."""
    return json.dumps(jsonable(value, default=default), allow_nan=False, **kwargs)
