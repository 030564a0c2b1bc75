"""Small validation helpers used once at public entry points.

Every check raises ``ValueError`` or ``TypeError`` whose message starts with the argument name, so a caller
sees *which* input is wrong and *why*.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = [
    "MeshError",
    "check_vertices",
    "check_faces",
    "check_mesh_arrays",
    "check_rng",
    "check_in_range",
    "check_int",
    "check_choice",
]


class MeshError(ValueError):
    """A mesh that is structurally invalid (non-manifold, degenerate, inconsistently oriented ...).

    Subclasses ``ValueError`` so callers may catch either. ``elements`` lists the offending element ids.
    """

    def __init__(self, message: str, elements: list[int] | None = None) -> None:
        super().__init__(message)
        self.elements = [] if elements is None else list(elements)


def check_vertices(V, *, name="V", copy=True):
    """Return ``V`` as a new C-contiguous ``(n, 3)`` float64 array, or raise naming ``name``; with
    ``copy=False`` a C-contiguous float64 array is used as it is (the caller hands it over)."""
    try:
        arr = np.array(V, dtype=np.float64, copy=True if copy else None, order="C")
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot convert to a float array ({e})") from e
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name}: expected shape (n, 3), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name}: mesh has no vertices")
    bad = np.flatnonzero(~np.isfinite(arr).all(axis=1))
    if bad.size:
        raise ValueError(
            f"{name}: {bad.size} vertices with NaN/inf coordinates, first ids {bad[:10].tolist()}"
        )
    return np.ascontiguousarray(arr)


def check_faces(F, n_vertices, *, name="F", copy=True):
    """Return ``F`` as a new ``(m, 3)`` int64 array with indices in ``[0, n_vertices)``, or raise; with
    ``copy=False`` a C-contiguous int64 array is used as it is."""
    arr = np.asarray(F)
    if arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            raise TypeError(f"{name}: face indices must be integers, got non-integral floats")
    elif arr.dtype.kind not in "iu":
        raise TypeError(f"{name}: face indices must be integers, got dtype {arr.dtype}")
    arr = np.array(arr, dtype=np.int64, copy=True if copy else None, order="C")
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name}: expected shape (m, 3) of triangle indices, got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name}: mesh has no faces")
    lo, hi = int(arr.min()), int(arr.max())
    if lo < 0 or hi >= n_vertices:
        bad = np.flatnonzero(((arr < 0) | (arr >= n_vertices)).any(axis=1))
        raise ValueError(
            f"{name}: indices must lie in [0, {n_vertices}), got range [{lo}, {hi}]; "
            f"offending faces {bad[:10].tolist()}"
        )
    a, b, c = arr[:, 0], arr[:, 1], arr[:, 2]
    rep = np.flatnonzero((a == b) | (b == c) | (a == c))
    if rep.size:
        raise ValueError(f"{name}: {rep.size} faces repeat a vertex index, first ids {rep[:10].tolist()}")
    return np.ascontiguousarray(arr)


def check_mesh_arrays(V, F, *, name="mesh", copy=True):
    """Validate and coerce a ``(V, F)`` pair; messages use ``name.V`` / ``name.F``."""
    V = check_vertices(V, name=f"{name}.V" if name else "V", copy=copy)
    F = check_faces(F, V.shape[0], name=f"{name}.F" if name else "F", copy=copy)
    return V, F


def check_rng(rng, *, name="rng"):
    """Normalise ``rng`` (None, int seed or Generator) to a ``numpy.random.Generator``."""
    if rng is None or isinstance(rng, (numbers.Integral, np.random.Generator, np.random.SeedSequence)):
        if isinstance(rng, numbers.Integral) and not isinstance(rng, bool) and rng < 0:
            raise ValueError(f"{name}: seed must be non-negative, got {rng}")
        return np.random.default_rng(rng)
    raise TypeError(f"{name}: expected None, an int seed or numpy.random.Generator, got {type(rng).__name__}")


def check_in_range(value, lo, hi, *, name, lo_open=False, hi_open=False):
    """Return ``value`` as float after checking it is finite and in the interval ``[lo, hi]``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a real number, got {type(value).__name__}")
    v = float(value)
    ok = np.isfinite(v)
    if lo is not None:
        ok = ok and (v > lo if lo_open else v >= lo)
    if hi is not None:
        ok = ok and (v < hi if hi_open else v <= hi)
    if not ok:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else lo
        hi_s = "inf" if hi is None else hi
        raise ValueError(f"{name}: must lie in {left}{lo_s}, {hi_s}{right}, got {value!r}")
    return v


def check_int(value, *, name, minimum=None, maximum=None):
    """Return ``value`` as int after checking type and bounds."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name}: must be >= {minimum}, got {v}")
    if maximum is not None and v > maximum:
        raise ValueError(f"{name}: must be <= {maximum}, got {v}")
    return v


def check_choice(value, choices, *, name):
    """Return ``value`` if it is one of ``choices``; else raise ``ValueError`` listing them."""
    if value not in choices:
        raise ValueError(f"{name}: unknown option {value!r}; choose one of {sorted(choices)}")
    return value


def check_vec3(x, *, name):
    """``x`` as a finite float64 3-vector (``TypeError`` for non-numbers, ``ValueError`` otherwise)."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a 3-vector of numbers, got {x!r}") from e
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected a finite 3-vector, got {np.asarray(x).tolist()!r}")
    return a
