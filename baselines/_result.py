"""The result record shared by every baseline."""

from __future__ import annotations

from dataclasses import dataclass, field

from meshlines.geometry import total_geodesic_curvature
from meshlines.surface_curve import SurfaceCurve

__all__ = ["BaselineResult", "LazyInfo"]


class LazyInfo(dict):
    """A ``dict`` some of whose values are computed on first access.

    ``lazy`` maps keys to functions of no arguments. Such a key counts as present (``in``, ``len``), and
    reading it (``info[key]``, ``get``, ``pop``, ``setdefault``) calls its function once and stores the
    value; storing or deleting the key drops the function. Everything that enumerates the dict (iteration,
    ``keys``/``values``/``items``, ``repr``, ``==``, ``copy``, ``dict(info)``, ``{**info}``, JSON, pickling)
    computes all pending values first, so it always sees a complete plain dict (one exception: the C JSON
    encoder takes a dict without computed keys for empty; the results always have some).

    Examples
    --------
    >>> calls = []
    >>> info = LazyInfo({"n": 3}, lazy={"d": lambda: calls.append(1) or 0.5})
    >>> "d" in info, len(info), calls
    (True, 2, [])
    >>> info["d"], info.get("d"), calls
    (0.5, 0.5, [1])
    >>> LazyInfo(lazy={"d": lambda: 2.0}) == {"d": 2.0}
    True
    """

    def __init__(self, *args, lazy=None, **kwargs):
        super().__init__(*args, **kwargs)
        self._lazy = {k: f for k, f in (lazy or {}).items() if not dict.__contains__(self, k)}
        # the key order a plain dict would have: the lazy keys right after the initial ones
        self._order = list(dict.keys(self)) + list(self._lazy) if self._lazy else None

    def _pending(self):
        return [k for k in self._lazy if not dict.__contains__(self, k)]

    def _resolve(self):
        for k in list(self._lazy):
            if not dict.__contains__(self, k):
                dict.__setitem__(self, k, self._lazy[k]())
            self._lazy.pop(k, None)
        if self._order is not None:  # values computed on access went to the end: restore the order
            rest = dict(dict.items(self))
            dict.clear(self)
            for k in self._order:
                if k in rest:
                    dict.__setitem__(self, k, rest.pop(k))
            dict.update(self, rest)
            self._order = None

    def __missing__(self, key):
        f = self._lazy.get(key)
        if f is None:
            raise KeyError(key)
        value = f()
        dict.__setitem__(self, key, value)
        self._lazy.pop(key, None)
        return value

    def __contains__(self, key):
        return dict.__contains__(self, key) or key in self._lazy

    def __len__(self):
        return dict.__len__(self) + len(self._pending())

    def __setitem__(self, key, value):
        self._lazy.pop(key, None)
        dict.__setitem__(self, key, value)

    def __delitem__(self, key):
        if self._lazy.pop(key, None) is not None and not dict.__contains__(self, key):
            return
        dict.__delitem__(self, key)

    def get(self, key, default=None):
        return self[key] if key in self else default

    def setdefault(self, key, default=None):
        if key not in self:
            self[key] = default
        return self[key]

    _MISSING = object()

    def pop(self, key, default=_MISSING):
        if key in self:
            value = self[key]
            dict.__delitem__(self, key)
            return value
        if default is LazyInfo._MISSING:
            raise KeyError(key)
        return default

    def update(self, *args, **kwargs):
        other = dict(*args, **kwargs)
        for k in other:
            self._lazy.pop(k, None)
        dict.update(self, other)

    def clear(self):
        self._lazy.clear()
        self._order = None
        dict.clear(self)

    def copy(self):
        new = LazyInfo(dict(dict.items(self)))
        new._lazy = {k: self._lazy[k] for k in self._pending()}
        new._order = list(self._order) if new._lazy and self._order is not None else None
        return new

    def __iter__(self):
        self._resolve()
        return dict.__iter__(self)

    def __reversed__(self):
        self._resolve()
        return dict.__reversed__(self)

    def keys(self):
        self._resolve()
        return dict.keys(self)

    def values(self):
        self._resolve()
        return dict.values(self)

    def items(self):
        self._resolve()
        return dict.items(self)

    def popitem(self):
        self._resolve()
        return dict.popitem(self)

    def __repr__(self):
        self._resolve()
        return dict.__repr__(self)

    def __eq__(self, other):
        self._resolve()
        if isinstance(other, LazyInfo):
            other._resolve()
        return dict.__eq__(self, other)

    def __ne__(self, other):
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    __hash__ = None

    def __or__(self, other):
        self._resolve()
        return dict(dict.items(self)) | other

    def __ror__(self, other):
        self._resolve()
        return other | dict(dict.items(self))

    def __ior__(self, other):
        self.update(other)
        return self

    def __reduce_ex__(self, protocol):
        self._resolve()
        return (LazyInfo, (dict(dict.items(self)),))


@dataclass
class BaselineResult:
    """Outcome of one baseline run.

    Attributes
    ----------
    curve : SurfaceCurve
        The result, a valid surface curve on the *input* mesh. Open curves keep their two end points (the
        same :class:`~meshlines.SurfacePoint` objects as the initial curve).
    initial : SurfaceCurve
        The initial curve.
    params : dict
        The parameters used (defaults filled in).
    seconds : float
        Wall time of the call, including any per-mesh precomputation it had to do
        (``info["setup_seconds"]`` says how much of it that was).
    info : dict
        Method-specific numbers: sizes, weights, the Hausdorff distance to the initial curve
        (``"distance"``), iteration counts and so on; each baseline documents its keys. A
        :class:`LazyInfo` when some values (the Hausdorff distance) are computed on first access.
    K0, K : float
        Total absolute geodesic curvature (:func:`meshlines.geometry.total_geodesic_curvature`) of the
        initial and of the resulting curve, computed on first access (callers that do not read them, such
        as a fit inside a parameter search, do not pay for them).
    """

    curve: SurfaceCurve
    initial: SurfaceCurve
    params: dict = field(default_factory=dict)
    seconds: float = 0.0
    info: dict = field(default_factory=dict)
    _K0: float | None = field(default=None, repr=False)
    _K: float | None = field(default=None, repr=False)

    @property
    def K0(self) -> float:
        if self._K0 is None:
            self._K0 = total_geodesic_curvature(self.initial)
        return self._K0

    @property
    def K(self) -> float:
        if self._K is None:
            self._K = total_geodesic_curvature(self.curve)
        return self._K

    @property
    def ratio(self) -> float:
        """K / K0 (NaN when K0 = 0)."""
        return self.K / self.K0 if self.K0 > 0 else float("nan")
