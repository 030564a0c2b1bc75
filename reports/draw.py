"""Interactive curve drawing and smoothing: a controller without a window, and a pyvista window around it.

The paper's users draw an initial curve by clicking vertices (joined by Dijkstra edge paths), adjust the
allowable region and the parameters, watch the smoothed curve, and save the result. :class:`DrawController`
holds that state and all of its logic (picks, undo, closing the loop, parameters with validation, the
smoothing re-run on every change, the allowable region, saving) and knows nothing of windows, so tests and
scripts drive it directly. :class:`DrawWindow` binds it to a pyvista plotter: point picking, sliders for t,
τ, iterations and the allowable-region rings, keys for the commands, and actors that are refreshed after every
change. With ``off_screen=True`` the window runs headless (EGL), which is how the tests drive it and how
``meshlines draw --no-window`` takes a screenshot.

Keys in the window: ``u`` undo the last pick, ``c`` close/open the loop, ``x`` clear, ``r`` show/hide the
allowable region, ``g`` switch ``straighten="sleeve"`` on or off, ``s`` save to the output folder.

Speed: the per-mesh precomputation of the smoothing method (:class:`~meshlines.methods.CurveSmoother`) is
built once per controller, Dijkstra legs between consecutive picks are cached, and a parameter change
re-runs only the smoothing.

Examples
--------
>>> from meshlines.testing import icosphere
>>> ctl = DrawController(icosphere(3), t=0.2, iterations=10)
>>> for v in (0, 40, 200):
...     _ = ctl.pick(v)
>>> ctl.initial.closed, ctl.result.K < ctl.result.K0
(False, True)
>>> ctl.close_loop()
>>> ctl.initial.closed
True
>>> ctl.undo()  # re-opens the loop first
>>> ctl.closed, len(ctl.picks)
(False, 3)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from meshlines._validation import check_int
from meshlines.mesh import Mesh, require_manifold

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

    from meshlines.methods.lawonn2014 import SmoothingResult
    from meshlines.surface_curve import SurfaceCurve

__all__ = ["DrawController", "DrawWindow", "PARAMETER_RANGES"]

#: Slider ranges of the window; the controller accepts any valid value.
PARAMETER_RANGES = {"t": (0.0, 1.0), "tau": (0.0, 0.5), "iterations": (1, 200), "rings": (1, 8)}


def _check_param(name, value):
    if name == "t":
        v = float(value)
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"t: expected a fraction in [0, 1], got {value!r}")
        return v
    if name == "tau":
        v = float(value)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"tau: expected a tolerance >= 0, got {value!r}")
        return v
    if name in ("iterations", "rings"):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        return check_int(value, name=name, minimum=1)
    raise ValueError(f"name: unknown parameter {name!r}; expected one of {sorted(PARAMETER_RANGES)}")


class DrawController:
    """State and logic of the drawing tool (no window).

    Parameters
    ----------
    mesh : Mesh
        A manifold triangle mesh.
    t, tau, iterations, rings : optional
        Initial smoothing parameters (see :func:`meshlines.methods.smooth_curve`). Defaults 0.1, 0.1, 20, 2.
    smooth_options : dict, optional
        Further keywords for the smoother (reconstruction options).
    auto_smooth : bool, optional
        Re-run the smoothing after every change (default True); otherwise call :meth:`smooth`.

    Attributes
    ----------
    picks : list of int
        The clicked control vertices, in order.
    closed : bool
        Whether the loop is closed.
    params : dict
        ``t``, ``tau``, ``iterations``, ``rings``.
    initial : SurfaceCurve or None
        The Dijkstra path through the picks (None with fewer than two picks).
    result : SmoothingResult or None
        The last smoothing result (None while the initial curve has fewer than three points).
    error : str or None
        Why the last smoothing failed, if it did (e.g. picks on different components).
    """

    def __init__(
        self,
        mesh: Mesh,
        *,
        t: float = 0.1,
        tau: float = 0.1,
        iterations: int = 20,
        rings: int = 2,
        smooth_options: dict[str, Any] | None = None,
        auto_smooth: bool = True,
    ) -> None:
        from meshlines.methods import CurveSmoother

        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        self.mesh = require_manifold(mesh, what="curve drawing")
        self.params = {
            k: _check_param(k, v) for k, v in dict(t=t, tau=tau, iterations=iterations, rings=rings).items()
        }
        self.smooth_options = dict(smooth_options or {})
        self.auto_smooth = bool(auto_smooth)
        self.solver = CurveSmoother(self.mesh)
        self.picks: list[int] = []
        self.closed = False
        self.initial: SurfaceCurve | None = None
        self.result: SmoothingResult | None = None
        self.error: str | None = None
        self._legs: dict[tuple[int, int], Any] = {}
        self._tree: Any = None
        self._listeners: list[Callable[[DrawController], object]] = []

    # --------------------------------------------------------------------------------------------------------
    # observers
    def add_listener(self, fn: Callable[[DrawController], object]) -> None:
        """Call ``fn(controller)`` after every change (the window refreshes its actors this way)."""
        self._listeners.append(fn)

    def _changed(self, rebuild=True):
        if rebuild:
            self._rebuild_initial()
        if self.auto_smooth:
            self.smooth()
        for fn in self._listeners:
            fn(self)

    # --------------------------------------------------------------------------------------------------------
    # picking
    def nearest_vertex(self, point: ArrayLike) -> int:
        """The referenced mesh vertex nearest to a 3-D ``point`` (what a click on the surface selects)."""
        from scipy.spatial import cKDTree

        p = np.asarray(point, dtype=np.float64)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"point: expected a finite 3-vector, got {np.asarray(point).tolist()!r}")
        if self._tree is None:
            self._ref = np.flatnonzero(self.mesh.is_referenced)
            self._tree = cKDTree(self.mesh.V[self._ref])
        return int(self._ref[self._tree.query(p)[1]])

    def pick(self, vertex: int) -> int:
        """Append control vertex ``vertex``; a repeat of the last pick is ignored. Returns the vertex id."""
        v = check_int(vertex, name="vertex", minimum=0)
        if v >= self.mesh.n_vertices or not self.mesh.is_referenced[v]:
            raise ValueError(
                f"vertex: {v} is not a vertex of a face of this mesh (n = {self.mesh.n_vertices})"
            )
        if self.picks and self.picks[-1] == v:
            return v
        if self.picks and self.mesh.components[self.picks[-1]] != self.mesh.components[v]:
            raise ValueError(f"vertex: {v} lies on another connected component than the previous pick")
        self.picks.append(v)
        self._changed()
        return v

    def pick_point(self, point: ArrayLike) -> int:
        """Pick the vertex nearest to ``point``; returns its id."""
        return self.pick(self.nearest_vertex(point))

    def undo(self) -> None:
        """Re-open a closed loop, otherwise remove the last pick."""
        if self.closed:
            self.closed = False
        elif self.picks:
            self.picks.pop()
        else:
            return
        self._changed()

    def close_loop(self, closed: bool = True) -> None:
        """Close (or re-open with ``closed=False``) the loop; closing needs three picks."""
        closed = bool(closed)
        if closed and len(self.picks) < 3:
            raise ValueError(f"closed: closing the loop needs at least 3 picks, got {len(self.picks)}")
        if closed != self.closed:
            self.closed = closed
            self._changed()

    def toggle_closed(self) -> None:
        """Close an open loop (with three picks or more) or re-open a closed one."""
        if self.closed or len(self.picks) >= 3:
            self.close_loop(not self.closed)

    def clear(self) -> None:
        """Remove every pick."""
        self.picks, self.closed = [], False
        self._changed()

    def load(self, curve: SurfaceCurve) -> None:
        """Start from an existing initial curve (its vertex points become the picks when it has only those)."""
        from meshlines import SurfaceCurve

        if not isinstance(curve, SurfaceCurve):
            raise TypeError(f"curve: expected a SurfaceCurve, got {type(curve).__name__}")
        if any(p.kind != "vertex" for p in curve):
            raise ValueError("curve: only curves of vertex points can be edited by picks")
        self.picks = [p.verts[0] for p in curve]
        self.closed = curve.closed
        self._changed()

    def _leg(self, a, b):
        from meshlines.initial_curves import dijkstra_path

        key = (a, b)
        if key not in self._legs:
            self._legs[key] = dijkstra_path(self.mesh, a, b)
        return self._legs[key]

    def _rebuild_initial(self):
        from meshlines import SurfaceCurve, SurfacePoint

        self.initial = None
        if len(self.picks) < 2:
            return
        from meshlines.initial_curves import _prune_spurs

        cv = self.picks
        legs = list(zip(cv[:-1], cv[1:])) + ([(cv[-1], cv[0])] if self.closed else [])
        path = [cv[0]]
        picks = [(0, 0)]
        for i, (a, b) in enumerate(legs):
            path.extend(self._leg(a, b)[1:])
            if i + 1 < len(cv):
                picks.append((i + 1, len(path) - 1))
        if self.closed:
            path = path[:-1]
        # as dijkstra_curve does: a leg that runs back along the previous one is pruned (no hairpin)
        path, picks, _ = _prune_spurs(path, picks, self.closed)
        if len(path) < (3 if self.closed else 2):
            return
        self.initial = SurfaceCurve(
            self.mesh,
            [SurfacePoint.vertex(v) for v in path],
            closed=self.closed,
            picks=sorted(k for _, k in picks),
        )

    # --------------------------------------------------------------------------------------------------------
    # parameters and smoothing
    def set_param(self, name: str, value: float) -> None:
        """Set ``t``, ``tau``, ``iterations`` or ``rings`` (validated) and re-smooth."""
        v = _check_param(name, value)
        if self.params[name] != v:
            self.params[name] = v
            self._changed(rebuild=False)

    def toggle_straighten(self) -> None:
        """Switch ``straighten`` between ``"none"`` and ``"sleeve"`` (t = 0 then jumps to the shortest path,
        see :mod:`meshlines.methods.lawonn2014`) and re-smooth."""
        on = self.smooth_options.get("straighten", "none") == "sleeve"
        self.smooth_options = dict(self.smooth_options, straighten="none" if on else "sleeve")
        self._changed(rebuild=False)

    def smooth(self) -> SmoothingResult | None:
        """Run the smoothing on the current initial curve; returns the result (or None)."""
        self.result, self.error = None, None
        if self.initial is None or len(self.initial) < 3:
            return None
        try:
            self.result = self.solver.smooth(self.initial, **self.params, **self.smooth_options)
        except ValueError as e:  # e.g. a degenerate pick sequence; the window shows the message
            self.error = str(e)
        return self.result

    def region_mask(self) -> NDArray[np.bool_]:
        """(n,) bool: vertices inside the allowable region of the current initial curve (union of balls)."""
        from scipy.spatial import cKDTree

        mask = np.zeros(self.mesh.n_vertices, dtype=bool)
        if self.initial is None:
            return mask
        rings = self.params["rings"]
        V = self.mesh.V
        tree = cKDTree(V)
        for sp in self.initial:
            r = self.solver.allowable_radius(sp, rings)
            mask[tree.query_ball_point(sp.position(V), r * (1 + 1e-12))] = True
        return mask

    # --------------------------------------------------------------------------------------------------------
    # saving
    def state(self) -> dict[str, Any]:
        """A JSON-ready summary: picks, closed, parameters, and the result's figures."""
        d = {"picks": list(self.picks), "closed": self.closed, "params": dict(self.params)}
        if self.smooth_options:
            d["smooth_options"] = dict(self.smooth_options)
        if self.result is not None:
            r = self.result
            d["result"] = {
                "K0": r.K0,
                "K": r.K,
                "ratio": r.ratio,
                "reason": r.reason,
                "iterations": r.iterations,
                "points": len(r.curve),
            }
        if self.error:
            d["error"] = self.error
        return d

    def save(self, directory: str | PathLike[str], *, stem: str = "curve") -> dict[str, Path]:
        """Write ``<stem>_initial.json/.vtk``, ``<stem>_smoothed.json/.vtk`` and ``<stem>_params.json``.

        Returns
        -------
        dict
            ``{name: Path}`` of the files written.
        """
        if self.initial is None:
            raise ValueError("nothing to save: pick at least two vertices first")
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        paths = {}
        curves = {"initial": self.initial}
        if self.result is not None:
            curves["smoothed"] = self.result.curve
        for name, c in curves.items():
            paths[f"{name}_json"] = out / f"{stem}_{name}.json"
            c.to_json(paths[f"{name}_json"])
            paths[f"{name}_vtk"] = out / f"{stem}_{name}.vtk"
            c.to_vtk(paths[f"{name}_vtk"])
        paths["params"] = out / f"{stem}_params.json"
        from meshlines._json import dumps

        paths["params"].write_text(dumps(self.state(), indent=2) + "\n")
        return paths


# ------------------------------------------------------------------------------------------------------------
# the window


class DrawWindow:
    """A pyvista window around a :class:`DrawController`.

    Parameters
    ----------
    controller : DrawController
    off_screen : bool, optional
        Headless (EGL) rendering; the tests and ``meshlines draw --no-window`` use it. Default False.
    window_size : (int, int), optional
    out : str or os.PathLike, optional
        Folder the ``s`` key saves to (default ``draw_out``).

    Attributes
    ----------
    plotter : pyvista.Plotter
    sliders : dict
        ``{name: callback}``: the slider callbacks, callable with a value as the widgets do.
    show_region : bool
        Whether the allowable region is painted on the surface.
    """

    def __init__(
        self,
        controller: DrawController,
        *,
        off_screen: bool = False,
        window_size: tuple[int, int] = (1024, 768),
        out: str | PathLike[str] = "draw_out",
    ) -> None:
        from .render import CURVE_COLORS, _pyvista

        if not isinstance(controller, DrawController):
            raise TypeError(f"controller: expected a DrawController, got {type(controller).__name__}")
        pv = _pyvista()
        self._pv = pv
        self.controller = controller
        self.out = Path(out)
        self._off_screen = bool(off_screen)
        self.show_region = False
        self.colors = dict(CURVE_COLORS)
        m = controller.mesh
        self._lift = 0.15 * float(np.mean(m.edge_lengths))
        self._normals = m.vertex_normals
        self.plotter = pv.Plotter(off_screen=off_screen, window_size=list(window_size))
        self.plotter.background_color = "white"
        faces = np.hstack([np.full((m.n_faces, 1), 3), m.F]).ravel()
        self.surface = pv.PolyData(np.asarray(m.V, dtype=np.float64), faces)
        self.surface.point_data["region"] = np.zeros(m.n_vertices)
        self._surface_key = None  # what the surface actor shows; it is rebuilt only when that changes
        self._draw_surface()
        self.status = self.plotter.add_text(
            "", position="upper_left", font_size=10, color="black", name="status"
        )
        self.sliders: dict[str, Callable[..., Any]] = {}
        self._add_sliders()
        for key, fn in (
            ("u", controller.undo),
            ("c", controller.toggle_closed),
            ("x", controller.clear),
            ("r", self.toggle_region),
            ("g", controller.toggle_straighten),
            ("s", self.save),
        ):
            self.plotter.add_key_event(key, fn)
        if not off_screen:
            self.plotter.enable_point_picking(
                callback=self.on_pick,
                show_message="click: add vertex   u: undo   c: close   x: clear   r: region   g: straighten   s: save",
                show_point=False,
                use_picker=True,
                pickable_window=False,
            )
        controller.add_listener(lambda _c: self.refresh())
        self.plotter.camera_position = "iso"
        self.plotter.reset_camera()
        self.refresh()

    def _add_sliders(self):
        ctl = self.controller
        y = 0.92
        for name, (lo, hi) in PARAMETER_RANGES.items():
            integer = name in ("iterations", "rings")

            def cb(value, _name=name, _int=integer):
                v = round(value) if _int else round(float(value), 4)
                try:
                    ctl.set_param(_name, v)
                except ValueError as e:
                    self._message(str(e))

            self.sliders[name] = cb
            self.plotter.add_slider_widget(
                cb,
                [lo, hi],
                value=ctl.params[name],
                title=name,
                pointa=(0.72, y),
                pointb=(0.98, y),
                style="modern",
                fmt="%.0f" if integer else "%.2f",
                interaction_event="end",
                color="black",
            )
            y -= 0.11

    def on_pick(self, point: ArrayLike | None, *args: Any) -> None:
        """The picking callback: add the vertex nearest ``point``."""
        if point is None:
            return
        try:
            self.controller.pick_point(point)
        except ValueError as e:
            self._message(str(e))

    def toggle_region(self) -> None:
        self.show_region = not self.show_region
        self.refresh()

    def save(self, directory: str | PathLike[str] | None = None) -> dict[str, Path]:
        """Save the curves, parameters and a screenshot; returns the paths."""
        out = Path(directory) if directory is not None else self.out
        paths = self.controller.save(out)
        paths["screenshot"] = out / "curve_screenshot.png"
        self.screenshot(paths["screenshot"])
        self._message(f"saved to {out}")
        return paths

    def fit_camera(self) -> Any:
        """Point the camera at the current curves and their allowable region (the view that sees most of the
        curves, :func:`meshlines.reports.figures.fit_view`); without curves, the whole mesh from "iso"."""
        from .figures import fit_view, region_points

        ctl = self.controller
        curves = [
            c for c in (ctl.initial, ctl.result.curve if ctl.result is not None else None) if c is not None
        ]
        if not curves:
            self.plotter.camera_position = "iso"
            self.plotter.reset_camera()
            return None
        pts = np.vstack([c.positions for c in curves])
        nrm = np.vstack([_point_normals(ctl.mesh, c, self._normals) for c in curves])
        region = region_points(ctl.mesh, curves, int(ctl.params.get("rings", 2)))
        cam = fit_view(ctl.mesh, pts, nrm, region=region, size=tuple(self.plotter.window_size))
        self.plotter.camera_position = cam
        self.plotter.camera.view_angle = 30.0
        self.plotter.reset_camera_clipping_range()
        return cam

    def screenshot(self, path: str | PathLike[str], *, fit: bool | None = None) -> Path:
        """Write the window's image; ``fit`` (default: for off-screen windows) first fits the camera to the
        curves and their allowable region."""
        if fit if fit is not None else self._off_screen:
            self.fit_camera()
        self.plotter.render()
        self.plotter.screenshot(str(path))
        return Path(path)

    def _message(self, text):
        self._status_text = text
        self.refresh()

    def _curve_polydata(self, curve, lift=1.0):
        pv = self._pv
        m = self.controller.mesh
        P = curve.positions + lift * self._lift * _point_normals(m, curve, self._normals)
        n = len(P)
        ids = list(range(n)) + ([0] if curve.closed else [])
        return pv.PolyData(P, lines=np.array([len(ids), *ids]))

    def refresh(self) -> None:
        """Redraw picks, curves, region and status from the controller."""
        ctl = self.controller
        p = self.plotter
        for name in ("initial", "smoothed", "picks"):
            p.remove_actor(name, reset_camera=False, render=False)
        width = max(2.0, 3.0 * p.window_size[1] / 768)
        if ctl.initial is not None:
            # the initial curve is drawn wider and lower, the smoothed one over it: where they coincide the
            # red shows on both sides of the green
            p.add_mesh(
                self._curve_polydata(ctl.initial),
                color=self.colors["initial"],
                line_width=width * (1.9 if ctl.result is not None else 1.0),
                name="initial",
                pickable=False,
                render_lines_as_tubes=True,
                reset_camera=False,
            )
        if ctl.result is not None:
            p.add_mesh(
                self._curve_polydata(ctl.result.curve, lift=2.0),
                color=self.colors["smoothed"],
                line_width=width,
                name="smoothed",
                pickable=False,
                render_lines_as_tubes=True,
                reset_camera=False,
            )
        if ctl.picks:
            pts = ctl.mesh.V[ctl.picks] + self._lift * self._normals[ctl.picks]
            p.add_points(
                pts,
                color="black",
                point_size=3 * width,
                render_points_as_spheres=True,
                name="picks",
                pickable=False,
                reset_camera=False,
            )
        self._draw_surface()
        prm = ctl.params
        line = f"t={prm['t']:.2f}  tau={prm['tau']:.2f}  n={prm['iterations']}  k={prm['rings']}"
        if ctl.smooth_options.get("straighten", "none") != "none":
            line += f"  straighten={ctl.smooth_options['straighten']}"
        if ctl.result is not None:
            r = ctl.result
            line += f"   K/K0={r.ratio:.3f} ({r.reason}, {len(r.curve)} points)"
        if ctl.error:
            line += f"   error: {ctl.error}"
        extra = getattr(self, "_status_text", "")
        self.status.SetText(2, line + (f"\n{extra}" if extra else ""))
        p.render()

    def _draw_surface(self):
        """(Re)build the surface actor when the allowable region it shows has changed (not on every refresh:
        re-adding a 100k-face mesh dominates a refresh)."""
        from .render import MESH_COLOR

        region = self.controller.region_mask() if self.show_region else None
        key = None if region is None else region.tobytes()
        if self._surface_key is not None and key == self._surface_key[0]:
            return
        self._surface_key = (key,)
        p = self.plotter
        p.remove_actor("surface", reset_camera=False, render=False)
        if region is None:
            p.add_mesh(
                self.surface, color=MESH_COLOR, smooth_shading=True, name="surface", reset_camera=False
            )
            return
        self.surface.point_data["region"] = region.astype(float)
        p.add_mesh(
            self.surface,
            scalars="region",
            cmap=[MESH_COLOR, "#fdd49e"],
            clim=[0, 1],
            show_scalar_bar=False,
            smooth_shading=True,
            name="surface",
            reset_camera=False,
        )

    def show(self) -> None:
        """Open the interactive window (blocks until it is closed)."""
        self.plotter.show()


def _point_normals(mesh, curve, vertex_normals):
    N = np.array([np.asarray(p.weights) @ vertex_normals[list(p.verts)] for p in curve])
    n = np.linalg.norm(N, axis=1, keepdims=True)
    return np.divide(N, n, out=np.zeros_like(N), where=n > 0)
