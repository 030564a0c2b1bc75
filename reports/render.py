"""Off-screen renderings of curves on meshes (pyvista), and a t × n gallery of them.

``render_curves`` and ``gallery`` share the scene setup (theme, lights, lifted tubes, camera fit), so they
live together. pyvista is imported on first use; without it a call raises ``ImportError`` naming the
``render`` extra. Rendering is off-screen (``pv.Plotter(off_screen=True)``); on a machine without a display,
set ``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow`` (done here when the variable is unset) so VTK renders
through EGL.

Determinism: a fixed theme (white background, no anti-aliasing unless asked, one headlight), the same colours
and a camera computed from the data only, so equal inputs give equal images on one machine.
"""

from __future__ import annotations

import html
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from meshlines.mesh import Mesh

__all__ = ["render_curves", "gallery", "GalleryResult"]

#: The paper's colours: initial curve red, smoothed green, spline blue.
CURVE_COLORS = {"initial": "#d62728", "smoothed": "#2ca02c", "spline": "#1f77b4"}
_ORDER = ("#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")
MESH_COLOR = "#d9d9d9"
BACKGROUND = "white"


def _pyvista():
    from meshlines._optional import import_pyvista

    return import_pyvista("meshlines.reports rendering")


# ------------------------------------------------------------------------------------------------------------
# inputs


def _mesh_parts(mesh):
    """(V, F, vertex normals, mean edge length) of a Mesh or a (V, F) pair."""
    from meshlines import Mesh

    if not isinstance(mesh, Mesh):
        try:
            V, F = mesh
        except (TypeError, ValueError) as e:
            raise TypeError(
                f"mesh: expected a meshlines.Mesh or a (V, F) pair, got {type(mesh).__name__}"
            ) from e
        mesh = Mesh(V, F, allow_degenerate=True, allow_nonmanifold=True)
    return (
        np.asarray(mesh.V, float),
        np.asarray(mesh.F, np.int64),
        np.asarray(mesh.vertex_normals),
        float(mesh.mean_edge_length),
    )


def _curve_points(curve, V, N):
    """(k, 3) polyline and (k, 3) unit normals along it (interpolated from the vertex normals)."""
    from meshlines import SurfaceCurve

    if isinstance(curve, SurfaceCurve):
        P = curve.positions
        nrm = np.zeros_like(P)
        for i, p in enumerate(curve.points):
            nrm[i] = np.asarray(p.weights) @ N[list(p.verts)]
        if curve.closed:
            P, nrm = np.vstack([P, P[:1]]), np.vstack([nrm, nrm[:1]])
    else:
        P = np.asarray(curve, dtype=float)
        if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
            raise ValueError(f"curves: a polyline must be a (k, 3) array with k >= 2, got shape {P.shape}")
        from scipy.spatial import cKDTree

        _, idx = cKDTree(V).query(P)
        nrm = N[idx].copy()
    length = np.linalg.norm(nrm, axis=1, keepdims=True)
    nrm = np.divide(nrm, length, out=np.zeros_like(nrm), where=length > 0)
    return P, nrm


def _named_curves(curves, colors):
    """[(label, curve, colour)] from a dict or a sequence, with the paper's colours by default."""
    if curves is None:
        return []
    if isinstance(curves, dict):
        items = list(curves.items())
    else:
        from meshlines import SurfaceCurve

        if isinstance(curves, SurfaceCurve) or (isinstance(curves, np.ndarray) and curves.ndim == 2):
            curves = [curves]
        items = [(f"curve {i + 1}", c) for i, c in enumerate(curves)]
    out = []
    for i, (label, c) in enumerate(items):
        if isinstance(colors, dict):
            col = colors.get(label)
        elif colors is not None:
            col = list(colors)[i % len(colors)]
        else:
            col = None
        if col is None:
            key = str(label).lower()
            col = next((v for k, v in CURVE_COLORS.items() if k in key), None)
            if col is None and "bspline" in key:
                col = CURVE_COLORS["spline"]
            if col is None:
                col = _ORDER[i % len(_ORDER)]
        out.append((str(label), c, col))
    return out


def _cell_curves(item):
    """Curves of one gallery cell: a result (``.initial`` red, ``.curve`` green), a dict or a sequence."""
    if item is None:
        return {}
    if hasattr(item, "curve") and hasattr(item, "initial"):
        return {"initial": item.initial, "smoothed": item.curve}
    if isinstance(item, dict):
        return item
    return {f"curve {i + 1}": c for i, c in enumerate(item)}


# ------------------------------------------------------------------------------------------------------------
# camera


def _fit_camera(points, normals, V, view_angle=30.0, margin=1.25):
    """A camera looking at the bounding box of ``points`` along their mean normal."""
    if len(points) == 0:
        points, normals = V, np.zeros_like(V)
    lo, hi = points.min(axis=0), points.max(axis=0)
    focal = (lo + hi) / 2.0
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-9)
    direction = normals.sum(axis=0) if len(normals) else np.zeros(3)
    if np.linalg.norm(direction) < 1e-6 * max(len(normals), 1):
        direction = np.array([0.0, 0.0, 1.0])
    direction = direction / np.linalg.norm(direction)
    up = next(
        a
        for a in (np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
        if abs(a @ direction) < 0.9
    )
    up = up - (up @ direction) * direction
    up /= np.linalg.norm(up)
    dist = margin * radius / math.sin(math.radians(view_angle) / 2.0)
    return [tuple(focal + dist * direction), tuple(focal), tuple(up)]


def _normalise_camera(camera):
    if camera is None or isinstance(camera, str):
        return camera
    if isinstance(camera, dict):
        try:
            return [
                tuple(camera["position"]),
                tuple(camera["focal_point"]),
                tuple(camera.get("view_up", (0, 0, 1))),
            ]
        except KeyError as e:
            raise ValueError(f"camera: a dict needs 'position' and 'focal_point', missing {e}") from e
    try:
        cam = [tuple(float(v) for v in part) for part in camera]
    except (TypeError, ValueError) as e:
        raise ValueError(
            f"camera: expected [position, focal_point, view_up] or a dict, got {camera!r}"
        ) from e
    if len(cam) != 3 or any(len(p) != 3 for p in cam):
        raise ValueError(f"camera: expected three 3-vectors [position, focal_point, view_up], got {camera!r}")
    return cam


def _check_window(window_size):
    try:
        w, h = (int(v) for v in window_size)
    except (TypeError, ValueError) as e:
        raise ValueError(f"window_size: expected (width, height) in pixels, got {window_size!r}") from e
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise ValueError(f"window_size: width and height must lie in [16, 8192], got {window_size!r}")
    return w, h


# ------------------------------------------------------------------------------------------------------------
# the scene


#: Tube radius factor of initial curves: drawn thicker and lower, so where a smoothed curve runs on top of
#: its initial curve a red rim stays visible on both sides of the green tube.
INITIAL_WIDTH = 1.9


def _prepare(mesh, curves, colors, lift, radius, thickness=1.0):
    V, F, N, h = _mesh_parts(mesh)
    named = _named_curves(curves, colors)
    raw = [(label, *_curve_points(c, V, N), col) for label, c, col in named]
    if radius is None:
        P_all = np.vstack([r[1] for r in raw]) if raw else np.zeros((0, 3))
        extent = float(np.linalg.norm(np.ptp(P_all if len(P_all) else V, axis=0)))
        radius = thickness * max(0.15 * h, 0.004 * extent)
    layered = len(named) > 1 and any("initial" in str(label).lower() for label, _, _ in named)
    scene, all_pts, all_nrm = [], [], []
    for i, (label, P, nrm, col) in enumerate(raw):
        # the initial curve is drawn thicker and lower, the others on top of it: where a smoothed curve runs
        # over its initial curve, the red shows as a rim on both sides of the green
        initial = "initial" in str(label).lower()
        factor = INITIAL_WIDTH if initial and layered else 1.0
        above = (INITIAL_WIDTH if initial else 2.0 * INITIAL_WIDTH) * radius if layered else radius
        lifted = P + (lift * h + above + 0.02 * i * h) * nrm
        scene.append((label, lifted, col, factor))
        all_pts.append(lifted)
        all_nrm.append(nrm)
    pts = np.vstack(all_pts) if all_pts else np.zeros((0, 3))
    nrms = np.vstack(all_nrm) if all_nrm else np.zeros((0, 3))
    return V, F, scene, pts, nrms, float(radius)


def _plot(
    pv, V, F, scene, radius, camera, window_size, caption, show_edges, anti_aliasing, *, transparent=False,
    parts=None, mesh_color=MESH_COLOR,
):  # fmt: skip
    """A pyvista plotter with the surface (or ``parts``: ``[(V, F, colour)]``), the curve tubes and a camera."""
    theme = pv.themes.DocumentTheme()
    theme.background = BACKGROUND
    theme.font.color = "#333333"
    p = pv.Plotter(off_screen=True, window_size=list(window_size), lighting="none", theme=theme)
    p.add_light(pv.Light(light_type="headlight", intensity=1.0))
    meshes = [(V, F, mesh_color)] if parts is None else list(parts)
    for Vp, Fp, colp in meshes:
        faces = np.hstack([np.full((len(Fp), 1), 3, dtype=np.int64), Fp]).ravel()
        surf = pv.PolyData(np.asarray(Vp, float), faces)
        p.add_mesh(
            surf,
            color=colp,
            smooth_shading=not show_edges,
            ambient=0.3,
            diffuse=0.7,
            specular=0.05,
            show_edges=bool(show_edges),
            edge_color="#6f6f6f",
            line_width=0.6,
        )
    for item in scene:
        _, pts, col = item[:3]
        factor = item[3] if len(item) > 3 else 1.0
        line = pv.lines_from_points(pts)
        tube = line.tube(radius=radius * factor, n_sides=16, capping=True)
        p.add_mesh(tube, color=col, smooth_shading=True, ambient=0.4, diffuse=0.6, specular=0.0)
    if isinstance(camera, str):
        p.camera_position = camera
        p.reset_camera()
    else:
        p.camera_position = camera
        p.camera.view_angle = 30.0
        p.reset_camera_clipping_range()
    if caption:
        p.add_text(
            str(caption), position="lower_left", font_size=max(7, int(window_size[1] / 48)), color="#444444"
        )
    if anti_aliasing:
        p.enable_anti_aliasing(anti_aliasing)
    return p


def _shot(p, out, transparent=False):
    """Write the plotter's image to ``out`` (PNG), with a transparent background when asked."""
    try:
        p.screenshot(str(out), transparent_background=bool(transparent))
    finally:
        p.close()
    return out


def render_curves(
    mesh: Mesh | tuple[ArrayLike, ArrayLike],
    curves: dict[str, Any] | Sequence[Any],
    path: str | os.PathLike[str],
    *,
    colors: dict[str, Any] | Sequence[Any] | None = None,
    camera: list[Any] | dict[str, Any] | str | None = None,
    window_size: tuple[int, int] = (800, 600),
    lift: float = 0.2,
    radius: float | None = None,
    caption: str = "",
    show_edges: bool = False,
    anti_aliasing: str | None = None,
    transparent: bool = False,
) -> Path:
    """Render curves on a mesh off-screen and write a PNG.

    Parameters
    ----------
    mesh : Mesh or (V, F)
        The surface, drawn light grey with smooth shading.
    curves : dict or sequence
        ``{label: curve}`` or a list of curves; a curve is a :class:`~meshlines.SurfaceCurve` or a ``(k, 3)``
        polyline. Labels containing ``initial``, ``smoothed`` or ``spline`` get the paper's colours (red
        ``#d62728``, green ``#2ca02c``, blue ``#1f77b4``); a list is coloured red, green, blue, ... in order.
    path : str or os.PathLike
        PNG file to write.
    colors : dict or sequence, optional
        Colours per label (dict) or in order (sequence), overriding the defaults.
    camera : list, dict or str, optional
        ``[position, focal_point, view_up]``, a dict with those keys, or a pyvista view name such as ``"xy"``.
        Default: look along the mean normal of the curves at the centre of their bounding box, from a
        distance that fits the box with a 25 % margin (30° view angle).
    window_size : (int, int), optional
        Image size in pixels.
    lift : float, optional
        Curves are drawn ``lift`` × mean edge length above the surface, along the vertex normals interpolated
        at each curve point (nearest-vertex normals for plain polylines), so the surface does not hide them.
    radius : float, optional
        Tube radius (default: the larger of 0.15 × mean edge length and 0.4 % of the curves' extent).
    caption : str, optional
        Provenance written in the lower-left corner (study, parameters, seed).
    show_edges : bool, optional
        Draw the mesh edges.
    anti_aliasing : {None, "fxaa", "ssaa", "msaa"}, optional
        Off by default (exact colours, deterministic pixels).
    transparent : bool, optional
        Transparent background.

    Returns
    -------
    pathlib.Path
        The PNG.

    Raises
    ------
    ImportError
        pyvista/vtk missing (the ``render`` extra).
    """
    if anti_aliasing not in (None, "fxaa", "ssaa", "msaa"):
        raise ValueError(
            f"anti_aliasing: unknown option {anti_aliasing!r}; choose None, 'fxaa', 'ssaa' or 'msaa'"
        )
    if not (isinstance(lift, (int, float)) and math.isfinite(lift)):
        raise ValueError(f"lift: expected a finite number, got {lift!r}")
    window_size = _check_window(window_size)
    pv = _pyvista()
    V, F, scene, pts, nrms, radius = _prepare(mesh, curves, colors, lift, radius)
    cam = _normalise_camera(camera)
    if cam is None:
        cam = _fit_camera(pts, nrms, V)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    p = _plot(pv, V, F, scene, radius, cam, window_size, caption, show_edges, anti_aliasing)
    return _shot(p, path, transparent)


# ------------------------------------------------------------------------------------------------------------
class GalleryResult(NamedTuple):
    """Files written by :func:`gallery`: the grid ``image``, the ``html`` page and one PNG per cell."""

    image: Path
    html: Path
    cells: dict


def _slug(v):
    return re.sub(r"[^A-Za-z0-9.\-]+", "_", f"{v:g}" if isinstance(v, float) else str(v))


def _ratio_text(item):
    r = getattr(item, "ratio", None)
    K0, K = getattr(item, "K0", None), getattr(item, "K", None)
    if isinstance(r, float) and math.isfinite(r):
        return f"K/K0 = {r:.3f}" + (
            f" (K0 = {K0:.2f}, K = {K:.2f})" if K0 is not None and K is not None else ""
        )
    return ""


def _image_cell(ax, path):
    """Show the PNG at ``path`` in a grid cell without ticks, or a grey "no result" when there is none."""
    import matplotlib.image as mpimg

    ax.set_xticks([])
    ax.set_yticks([])
    if path is not None:
        ax.imshow(mpimg.imread(path))
    else:
        ax.text(
            0.5,
            0.5,
            "no result",
            ha="center",
            va="center",
            fontsize=8,
            color="#777777",
            transform=ax.transAxes,
        )


def _param_of(item, name):
    params = getattr(item, "params", None)
    if isinstance(params, dict) and params.get(name) is not None:
        return params[name]
    return None


def cell_label(t, n, item, tau=None):
    """The label of a gallery cell: ``t, n, τ`` on one line, ``K/K0`` (and the iterations run) on the next."""
    tau = tau if tau is not None else _param_of(item, "tau")
    head = f"t = {t:g}, n = {n}" + (f", τ = {100 * float(tau):g} %" if tau is not None else "")
    r = getattr(item, "ratio", None)
    tail = ""
    if isinstance(r, float) and math.isfinite(r):
        tail = f"K/K0 = {r:.3f}"
        it = getattr(item, "iterations", None)
        if it is not None:
            tail += f" ({it} it., {getattr(item, 'reason', '')})".replace(", )", ")")
    return head + ("\n" + tail if tail else "")


def _legend(fig, entries, y, fontsize=7):
    """A colour key ``[(label, colour)]`` as a row of line handles at height ``y`` (figure fraction)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([0], [0], color=c, lw=3) for _, c in entries]
    fig.legend(handles, [lab for lab, _ in entries], loc="center", bbox_to_anchor=(0.5, y),
               ncol=len(entries), fontsize=fontsize, frameon=False)  # fmt: skip


def gallery(
    mesh: Mesh | tuple[ArrayLike, ArrayLike],
    results_grid: dict[Any, Any],
    path: str | os.PathLike[str],
    *,
    caption: str = "",
    cell_size: tuple[int, int] = (400, 300),
    camera: Any = None,
    lift: float = 0.2,
    radius: float | None = None,
    title: str = "Gallery over t × n",
    tau: float | None = None,
    dpi: int | None = None,
    transparent: bool = False,
    formats: Sequence[str] = ("png",),
    rings: int = 2,
    export: bool = True,
) -> GalleryResult:
    """Render a grid of results over n (rows) × t (columns): one PNG per cell, a grid image and an HTML page.

    Parameters
    ----------
    mesh : Mesh or (V, F)
        The surface all results live on.
    results_grid : dict
        ``{(t, n): item}``; an item is a smoothing result (``.initial`` drawn red, ``.curve`` green), a dict
        ``{label: curve}`` or a sequence of curves; ``None`` leaves the cell empty.
    path : str or os.PathLike
        The grid PNG. The cells go to ``<stem>_cells/t<t>_n<n>.png`` beside it and the page to
        ``<stem>.html``.
    caption : str, optional
        Provenance (study, parameters, seed) printed under the grid and on the page.
    cell_size : (int, int), optional
        Pixels per cell rendering.
    camera : optional
        As in :func:`render_curves`, or a name of :data:`meshlines.reports.figures.NAMED_VIEWS` / ``"auto"``;
        default (``None`` or ``"auto"``): one camera for all cells, fitted to all curves and the allowable
        region (``rings``) from the direction that sees most of them, so the cells are comparable.
    lift, radius : optional
        As in :func:`render_curves`.
    title : str, optional
    tau : float, optional
        τ printed in the cell labels (default: each result's ``params["tau"]``).
    dpi : int, optional
        Resolution of the grid image (default: near the cells' own).
    transparent : bool, optional
        Transparent backgrounds.
    formats : sequence of {"png", "svg", "pdf"}, optional
        Also write the grid as SVG/PDF beside the PNG.
    rings : int, optional
        Allowable-region rings kept in the camera's frame.
    export : bool, optional
        Write every cell's curves (JSON surface points and VTK) to ``<stem>_curves/``; with ``formats``
        svg/pdf also a vector drawing of each cell's curves (hidden parts removed) to ``<stem>_vector/``.

    Returns
    -------
    GalleryResult
        ``image``, ``html`` and ``cells`` (``{(t, n): Path}``).

    Notes
    -----
    Rows are ordered by increasing n, columns by decreasing t (0.5 ... 0 as in the paper's figures), so
    along a row the curves grow smoother. Each cell is labelled with t, n, τ and K/K0; a colour key (initial
    red, smoothed green) sits under the title. The grid image is composed with matplotlib (``plot`` extra),
    at most 8 inches wide.
    """
    if not isinstance(results_grid, dict) or not results_grid:
        raise ValueError("results_grid: expected a non-empty dict {(t, n): result}")
    try:
        keys = [(float(t), int(n)) for t, n in results_grid]
    except (TypeError, ValueError) as e:
        raise ValueError(f"results_grid: keys must be (t, n) pairs, got {list(results_grid)[:3]}") from e
    cell_size = _check_window(cell_size)
    pv = _pyvista()
    from .plots import _mpl

    Figure, FigureCanvasAgg = _mpl()
    items = {(float(t), int(n)): v for (t, n), v in results_grid.items()}
    ts = sorted({k[0] for k in keys}, reverse=True)
    ns = sorted({k[1] for k in keys})
    path = Path(path)
    cell_dir = path.with_name(path.stem + "_cells")
    cell_dir.mkdir(parents=True, exist_ok=True)

    # cells are shown smaller than a single rendering, so the default tubes are twice as thick
    prepared = {
        k: _prepare(mesh, _cell_curves(v), None, lift, radius, thickness=2.0)
        for k, v in items.items()
        if v is not None
    }
    if not prepared:
        raise ValueError("results_grid: every cell is None; nothing to render")
    from .figures import _CAMERA_WORDS

    cam = None if camera is None or camera in _CAMERA_WORDS else _normalise_camera(camera)
    if cam is None:
        from meshlines import Mesh

        from .figures import fit_view, region_points

        m = mesh if isinstance(mesh, Mesh) else Mesh(*mesh, allow_degenerate=True, allow_nonmanifold=True)
        pts = np.vstack([p[3] for p in prepared.values() if len(p[3])])
        nrm = np.vstack([p[4] for p in prepared.values() if len(p[4])])
        curves = [c for v in items.values() if v is not None for c in _cell_curves(v).values()]
        cam = fit_view(m, pts, nrm, region=region_points(m, curves, rings), camera=camera or "auto",
                       size=cell_size)  # fmt: skip
    rad = radius if radius is not None else max(p[5] for p in prepared.values())

    cells = {}
    from .figures import export_curves, vector_drawing

    vec = [f for f in formats if f in ("svg", "pdf")]
    for k, (V, F, scene, _, _, _) in prepared.items():
        stem = f"t{_slug(k[0])}_n{_slug(k[1])}"
        out = cell_dir / f"{stem}.png"
        stamp = cell_label(k[0], k[1], items[k], tau).replace("\n", " | ")  # the cell file says what it shows
        p = _plot(pv, V, F, scene, rad, cam, cell_size, stamp, False, None)
        cells[k] = _shot(p, out, transparent)
        curves = {lab: c for lab, c in _cell_curves(items[k]).items() if hasattr(c, "points")}
        if export and curves:  # the curves of every cell beside the figure, as JSON and VTK
            export_curves(curves, path.with_name(path.stem + "_curves"), prefix=f"{stem}__")
        if vec and curves:
            from meshlines import Mesh

            m = mesh if isinstance(mesh, Mesh) else Mesh(*mesh, allow_degenerate=True, allow_nonmanifold=True)
            vector_drawing(m, curves, cam, path.with_name(path.stem + "_vector") / stem, formats=vec,
                           transparent=transparent, title=f"t = {k[0]:g}, n = {k[1]}", size=cell_size)  # fmt: skip

    index = [{"file": cells[k].name, "t": k[0], "n": k[1], "title": cell_label(k[0], k[1], items[k], tau)}
             for k in cells]  # fmt: skip
    from meshlines._json import dumps  # strict JSON: NaN as null

    (cell_dir / "index.json").write_text(dumps(index, indent=1, ensure_ascii=False), encoding="utf-8")

    # grid image: rows n, columns t

    aspect = cell_size[1] / cell_size[0]
    width = min(8.0, 2.3 * len(ts) + 0.6)
    cell_w = (width - 0.6) / len(ts)
    # the caption is wrapped to the figure width and gets the height of its lines
    import textwrap

    cap_text = textwrap.fill(str(caption), width=max(40, int(width * 16))) if caption else ""
    cap_h = 0.12 * (cap_text.count("\n") + 1) + 0.15 if caption else 0.0
    label_h = 0.36
    height = (cell_w * aspect + label_h) * len(ns) + 1.0 + cap_h
    # show the cells near their rendered resolution
    dpi = dpi or int(min(200, max(72, cell_size[0] / cell_w)))
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    fig.suptitle(title, fontsize=10, y=1.0 - 0.08 / height, va="top")
    _legend(fig, [("initial curve", CURVE_COLORS["initial"]), ("smoothed curve", CURVE_COLORS["smoothed"])],
            1.0 - 0.48 / height)  # fmt: skip
    top = 1.0 - 0.95 / height
    bottom = (cap_h if caption else 0.05) / height
    gs = fig.add_gridspec(
        len(ns), len(ts), left=0.6 / width, right=0.99, top=top, bottom=bottom, wspace=0.03,
        hspace=label_h / (cell_w * aspect),
    )  # fmt: skip
    for i, n in enumerate(ns):
        for j, t in enumerate(ts):
            ax = fig.add_subplot(gs[i, j])
            ax.set_xticks([])
            ax.set_yticks([])
            _image_cell(ax, cells.get((t, n)))
            if (t, n) in items:
                ax.set_title(cell_label(t, n, items[(t, n)], tau), fontsize=6.5, pad=2)
            if j == 0:
                ax.set_ylabel(f"n = {n}", fontsize=9)
    if caption:
        fig.text(0.01, 0.05 / height, cap_text, fontsize=7, color="#444444", ha="left", va="bottom")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, facecolor="none" if transparent else "white", transparent=transparent)
    for fmt in formats:
        if fmt in ("svg", "pdf"):
            fig.savefig(path.with_suffix("." + fmt), dpi=dpi, format=fmt, transparent=transparent)

    # HTML page
    e = html.escape
    rel = os.path.relpath(path, path.parent)
    rows_html = []
    for n in ns:
        tds = [f"<th>n = {n}</th>"]
        for t in ts:
            if (t, n) in cells:
                src = Path(os.path.relpath(cells[(t, n)], path.parent)).as_posix()
                note = cell_label(t, n, items[(t, n)], tau).replace("\n", " · ")
                tds.append(
                    f'<td><figure><img src="{e(src)}" alt="t = {t:g}, n = {n}" width="{cell_size[0]}">'
                    f"<figcaption>{e(note)}</figcaption></figure></td>"
                )
            else:
                tds.append("<td>no result</td>")
        rows_html.append("<tr>" + "".join(tds) + "</tr>")
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{e(title)}</title><style>body{{font:14px system-ui,sans-serif;margin:1.5em}}"
        "td,th{padding:4px;vertical-align:top}figure{margin:0}figcaption{font-size:12px;color:#444}"
        ".provenance{color:#555}</style></head><body>\n"
        f'<h1>{e(title)}</h1>\n<p class="provenance">{e(caption)}</p>\n'
        f'<p>Initial curves <span style="color:{CURVE_COLORS["initial"]}">red</span>, smoothed '
        f'<span style="color:{CURVE_COLORS["smoothed"]}">green</span>. Rows: n (iterations); columns: t.</p>\n'
        f'<p><img src="{e(Path(rel).as_posix())}" alt="gallery grid" style="max-width:100%"></p>\n'
        "<table><thead><tr><th></th>"
        + "".join(f"<th>t = {t:g}</th>" for t in ts)
        + "</tr></thead><tbody>\n"
        + "\n".join(rows_html)
        + "\n</tbody></table>\n</body></html>\n"
    )
    html_path = path.with_suffix(".html")
    html_path.write_text(page, encoding="utf-8")
    return GalleryResult(path, html_path, cells)
