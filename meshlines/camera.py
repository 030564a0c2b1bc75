"""A pinhole or parallel camera shared by view-dependent lines, visibility, drawings and renderings.

The conventions are VTK's, so a :class:`Camera` applied to a pyvista plotter (:meth:`Camera.apply`) renders
exactly what :meth:`Camera.project` computes:

- ``position`` is the eye, ``focal_point`` the point looked at, ``view_up`` the screen's up direction
  (orthogonalised against the viewing direction).
- Perspective cameras have a *vertical* field of view ``view_angle`` in degrees; parallel cameras show
  ``2 · parallel_scale`` world units vertically.
- Pixel coordinates: ``x`` to the right, ``y`` *down*, origin at the top-left corner of the image, pixel
  ``(row, col)`` covering ``[col, col + 1) × [row, row + 1)``. ``depth`` is the distance along the viewing
  direction from the eye (positive in front of the camera).

View-dependent line methods take ``view=`` (an orthographic direction *towards* the viewer) or ``camera=`` (a
perspective eye position), as :func:`meshlines.methods.contours` does; :meth:`Camera.lines_kwargs` gives the
matching keywords, and :meth:`Camera.to_viewer` the unit vectors towards the viewer that those methods use.

Examples
--------
>>> import numpy as np
>>> cam = Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0), width=200, height=100)
>>> xy, depth = cam.project([[0, 0, 0]])
>>> xy.tolist(), depth.tolist()
([[100.0, 50.0]], [5.0])
>>> bool(np.allclose(cam.unproject(xy, depth), [[0, 0, 0]]))
True
>>> cam.lines_kwargs()
{'camera': (0.0, 0.0, 5.0)}
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ._validation import check_vec3

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["Camera", "entry_keywords"]


def _vec3(x, name):
    return tuple(float(v) for v in check_vec3(x, name=name))


def _check_size(width, height):
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= 16384:
            raise ValueError(f"{name}: expected an integer pixel count in [1, 16384], got {v!r}")


def _unit(a):
    n = np.linalg.norm(a)
    return a / n if n > 0 else a


@dataclass(frozen=True)
class Camera:
    """A camera in VTK's conventions (see the module docs).

    Parameters
    ----------
    position, focal_point : (3,) tuple of float
        Eye and the point looked at; they must differ.
    view_up : (3,) tuple of float, optional
        Up direction on screen; must not be parallel to the viewing direction. Default ``(0, 1, 0)``, or
        ``(0, 0, 1)`` when that is parallel.
    view_angle : float, optional
        Vertical field of view in degrees, ``0 < view_angle < 180`` (perspective only). Default 30.
    parallel : bool, optional
        Parallel (orthographic) projection. Default False.
    parallel_scale : float, optional
        Half the visible height in world units (parallel only). Default 1.
    width, height : int, optional
        Image size in pixels. Default 800 × 600.
    """

    position: tuple
    focal_point: tuple = (0.0, 0.0, 0.0)
    view_up: tuple | None = None
    view_angle: float = 30.0
    parallel: bool = False
    parallel_scale: float = 1.0
    width: int = 800
    height: int = 600

    def __post_init__(self):
        pos = _vec3(self.position, "position")
        foc = _vec3(self.focal_point, "focal_point")
        d = np.subtract(foc, pos)
        if not np.linalg.norm(d) > 0:
            raise ValueError("focal_point: must differ from position")
        fwd = _unit(d)
        up = self.view_up
        if up is None:
            up = (0.0, 1.0, 0.0) if abs(fwd[1]) < 0.99 else (0.0, 0.0, 1.0)
        up = _vec3(up, "view_up")
        if np.linalg.norm(np.cross(fwd, up)) < 1e-9 * max(np.linalg.norm(up), 1e-300):
            raise ValueError(f"view_up: {up!r} is parallel to the viewing direction")
        va = float(self.view_angle)
        if not 0.0 < va < 180.0:
            raise ValueError(f"view_angle: expected degrees in (0, 180), got {self.view_angle!r}")
        ps = float(self.parallel_scale)
        if not (math.isfinite(ps) and ps > 0):
            raise ValueError(f"parallel_scale: expected a positive number, got {self.parallel_scale!r}")
        _check_size(self.width, self.height)
        object.__setattr__(self, "position", pos)
        object.__setattr__(self, "focal_point", foc)
        object.__setattr__(self, "view_up", up)
        object.__setattr__(self, "view_angle", va)
        object.__setattr__(self, "parallel", bool(self.parallel))
        object.__setattr__(self, "parallel_scale", ps)
        object.__setattr__(self, "width", int(self.width))
        object.__setattr__(self, "height", int(self.height))

    # --------------------------------------------------------------------------------------------------------
    # construction

    @classmethod
    def fit(
        cls,
        V: ArrayLike,
        *,
        direction: ArrayLike = (0.0, 0.0, 1.0),
        view_up: tuple[float, float, float] | None = None,
        parallel: bool = False,
        view_angle: float = 30.0,
        margin: float = 1.1,
        width: int = 800,
        height: int = 600,
    ) -> Camera:
        """A camera that sees all of the points ``V`` from ``direction`` (towards the viewer).

        The focal point is the bounding-box centre; the bounding sphere (radius ``r``, times ``margin``) fits
        the smaller image side.

        Examples
        --------
        >>> cam = Camera.fit([[-1, -1, 0], [1, 1, 0]], direction=(0, 0, 1), parallel=True, width=100, height=100)
        >>> xy, _ = cam.project([[-1, -1, 0], [1, 1, 0]])
        >>> bool((xy > 0).all() and (xy < 100).all())
        True
        """
        _check_size(width, height)
        P = np.asarray(V, dtype=np.float64).reshape(-1, 3)
        if not len(P) or not np.all(np.isfinite(P)):
            raise ValueError("V: expected a non-empty array of finite points")
        d = np.asarray(_vec3(direction, "direction"))
        if not np.linalg.norm(d) > 0:
            raise ValueError("direction: must be non-zero")
        d = _unit(d)
        lo, hi = P.min(axis=0), P.max(axis=0)
        c = (lo + hi) / 2
        r = max(float(np.linalg.norm(hi - lo)) / 2, 1e-12) * float(margin)
        aspect = width / height
        if parallel:
            scale = r if aspect >= 1 else r / aspect
            return cls(tuple(c + d * 4 * r), tuple(c), view_up, view_angle, True, scale, width, height)
        half = math.radians(view_angle) / 2
        half_min = half if aspect >= 1 else math.atan(math.tan(half) * aspect)
        dist = r / math.sin(half_min)
        return cls(tuple(c + d * dist), tuple(c), view_up, view_angle, False, 1.0, width, height)

    def with_size(self, width: int, height: int) -> Camera:
        """The same camera rendering ``width × height`` pixels."""
        return replace(self, width=width, height=height)

    def orbit(self, angle: float, axis: ArrayLike | None = None) -> Camera:
        """The camera rotated by ``angle`` degrees about ``axis`` (default ``view_up``) through the focal point.

        Used for frame-coherence measurements (small camera rotations).
        """
        k = _unit(np.asarray(_vec3(self.view_up if axis is None else axis, "axis")))
        a = math.radians(float(angle))
        foc = np.asarray(self.focal_point)

        def rot(v):  # Rodrigues
            return v * math.cos(a) + np.cross(k, v) * math.sin(a) + k * np.dot(k, v) * (1 - math.cos(a))

        pos = foc + rot(np.asarray(self.position) - foc)
        return replace(self, position=tuple(pos), view_up=tuple(rot(np.asarray(self.view_up))))

    # --------------------------------------------------------------------------------------------------------
    # geometry

    @property
    def forward(self) -> NDArray[np.float64]:
        """(3,) unit viewing direction (from the eye towards the focal point)."""
        return _unit(np.subtract(self.focal_point, self.position))

    def basis(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(right, up, forward): the orthonormal camera frame, ``right = forward × up``."""
        f = self.forward
        r = _unit(np.cross(f, np.asarray(self.view_up)))
        u = np.cross(r, f)
        return r, u, f

    @property
    def focal_length(self) -> float:
        """Pixels per unit of ``x/depth`` (perspective) or per world unit (parallel)."""
        if self.parallel:
            return self.height / (2 * self.parallel_scale)
        return self.height / (2 * math.tan(math.radians(self.view_angle) / 2))

    def to_viewer(self, points: ArrayLike) -> NDArray[np.float64]:
        """(k, 3) unit vectors from ``points`` towards the viewer (``−forward`` for parallel cameras)."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if self.parallel:
            return np.broadcast_to(-self.forward, P.shape).copy()
        d = np.asarray(self.position) - P
        n = np.linalg.norm(d, axis=1, keepdims=True)
        return np.divide(d, n, out=np.zeros_like(d), where=n > 0)

    def lines_kwargs(self) -> dict[str, tuple[float, ...]]:
        """``{'view': direction}`` (parallel) or ``{'camera': position}`` for the view-dependent line methods."""
        if self.parallel:
            return {"view": tuple(float(v) for v in -self.forward)}
        return {"camera": self.position}

    def project(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Pixel coordinates and depths of ``points``.

        Returns
        -------
        xy : (k, 2) ndarray of float
            ``x`` right, ``y`` down, in pixels (see the module docs).
        depth : (k,) ndarray of float
            Distance along the viewing direction from the eye; points behind the eye have ``depth ≤ 0`` and
            meaningless ``xy`` for perspective cameras.
        """
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        r, u, f = self.basis()
        Q = P - np.asarray(self.position)
        x, y, z = Q @ r, Q @ u, Q @ f
        fl = self.focal_length
        if self.parallel:
            sx, sy = x * fl, y * fl
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                sx, sy = fl * x / z, fl * y / z
        xy = np.stack([self.width / 2 + sx, self.height / 2 - sy], axis=1)
        return xy, z

    def unproject(self, xy: ArrayLike, depth: ArrayLike) -> NDArray[np.float64]:
        """World points at pixel coordinates ``xy`` (k, 2) and depths ``depth`` (k,): :meth:`project`'s inverse."""
        XY = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        z = np.asarray(depth, dtype=np.float64).reshape(-1)
        r, u, f = self.basis()
        sx = XY[:, 0] - self.width / 2
        sy = self.height / 2 - XY[:, 1]
        fl = self.focal_length
        if self.parallel:
            x, y = sx / fl, sy / fl
        else:
            x, y = sx * z / fl, sy * z / fl
        return np.asarray(self.position) + x[:, None] * r + y[:, None] * u + z[:, None] * f

    # --------------------------------------------------------------------------------------------------------
    # pyvista and serialisation

    def apply(self, plotter: Any) -> Any:
        """Set a pyvista plotter's camera to this one (window size included)."""
        plotter.window_size = [self.width, self.height]
        cam = plotter.camera
        cam.position = self.position
        cam.focal_point = self.focal_point
        cam.up = self.view_up
        cam.view_angle = self.view_angle
        cam.parallel_projection = self.parallel
        cam.parallel_scale = self.parallel_scale
        plotter.reset_camera_clipping_range()
        return plotter

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict; :meth:`from_dict` inverts it."""
        d = asdict(self)
        for k in ("position", "focal_point", "view_up"):
            d[k] = list(d[k])
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Camera:
        """A camera from :meth:`to_dict` output; unknown keys raise ``ValueError``."""
        if not isinstance(d, dict):
            raise TypeError(f"camera: expected a dict, got {type(d).__name__}")
        known = set(cls.__dataclass_fields__)
        extra = set(d) - known
        if extra:
            raise ValueError(f"camera: unknown keys {sorted(extra)}; expected some of {sorted(known)}")
        if "position" not in d:
            raise ValueError("camera: 'position' is required")
        return cls(**d)


def entry_keywords(entry: Any, camera: Camera, *, light: Iterable[float] | None = None) -> dict[str, Any]:
    """The camera (and light) keywords a registered line entry accepts, for ``camera``.

    An entry with ``camera_objects = True`` (image-based methods) gets the whole :class:`Camera`; one that
    declares ``camera`` gets the eye position (perspective cameras, or when it has no ``view``), one that
    declares ``view`` the direction towards the viewer; view-independent entries get nothing. ``light`` is
    passed to entries that declare it.

    Examples
    --------
    >>> import meshlines.methods
    >>> from meshlines.registry import get
    >>> cam = Camera((0, 0, 5.0), (0, 0, 0), (0, 1, 0))
    >>> entry_keywords(get("contours"), cam), entry_keywords(get("crease_lines"), cam)
    ({'camera': (0.0, 0.0, 5.0)}, {})
    """
    defaults = getattr(entry, "defaults", {}) or {}
    out: dict[str, Any] = {}
    if getattr(entry, "camera_objects", False):
        out["camera"] = camera
    elif "camera" in defaults and (not camera.parallel or "view" not in defaults):
        out["camera"] = tuple(float(v) for v in camera.position)
    elif "view" in defaults:
        out["view"] = tuple(float(v) for v in -camera.forward)
    if "light" in defaults and light is not None:
        out["light"] = tuple(float(v) for v in light)
    return out
