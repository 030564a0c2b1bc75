"""A labelled grid of off-screen renders: one panel per (row, column), each its own mesh and curves.

:func:`~meshlines.reports.gallery` renders results on one mesh over t × n; the paper's figures also put
different surfaces side by side (noisy surfaces in Fig. 19/20, two benchmark meshes in Fig. 21, several
anatomical surfaces in Fig. 22). :func:`render_panels` does that with the scene code of
:mod:`meshlines.reports.render` (same theme, colours, lifted tubes), and chooses a camera that suits closed
loops around tubes as well as open curves.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from os import PathLike

__all__ = ["render_panels", "PanelsResult", "auto_camera"]

#: Camera margin of the panels: a little tighter than a single rendering's, since panels are small.
_MARGIN = 1.1


class PanelsResult(NamedTuple):
    """Files written by :func:`render_panels`: the grid ``image`` and one PNG per panel (``cells``)."""

    image: Path
    cells: dict


def _slug(text):
    return re.sub(r"[^A-Za-z0-9.\-]+", "_", str(text)).strip("_") or "panel"


def auto_camera(V, points, normals, view_angle=30.0, margin=1.25):
    """A camera ``[position, focal_point, view_up]`` for curves ``points`` with surface ``normals`` on ``V``.

    Open curves on a patch are looked at along their mean surface normal (as
    :func:`~meshlines.reports.render_curves` does). When the normals nearly cancel (a closed loop around a
    tube or a neck), the mean normal says nothing; the camera then looks at the loop obliquely from outside:
    along the in-plane direction from the mesh centroid towards the loop (or the loop's longest axis), tilted
    by 30° towards the loop's plane normal on the side away from the mesh centroid, so the loop shows as an
    ellipse rather than edge-on.

    Parameters
    ----------
    V : (n, 3) array_like
        Mesh vertices.
    points, normals : (k, 3) array_like
        Curve points (already lifted) and unit normals there.
    view_angle : float, optional
        Degrees.
    margin : float, optional
        The curves' bounding sphere is fitted with this margin.

    Returns
    -------
    list of tuple
    """
    from .render import _fit_camera

    P = np.asarray(points, dtype=float)
    N = np.asarray(normals, dtype=float)
    V = np.asarray(V, dtype=float)
    if len(P) == 0 or np.linalg.norm(N.sum(axis=0)) > 0.5 * len(N):
        return _fit_camera(P, N, V, view_angle=view_angle, margin=margin)
    c = P.mean(axis=0)
    _, _, Wt = np.linalg.svd(P - c, full_matrices=False)
    plane_n = Wt[2]
    away = c - V.mean(axis=0)
    if away @ plane_n < 0:
        plane_n = -plane_n
    side = away - (away @ plane_n) * plane_n
    if np.linalg.norm(side) < 1e-9 * (1.0 + np.linalg.norm(away)):
        side = Wt[1]
    side = side / np.linalg.norm(side)
    tilt = math.radians(30.0)
    direction = math.cos(tilt) * side + math.sin(tilt) * plane_n
    direction /= np.linalg.norm(direction)
    lo, hi = P.min(axis=0), P.max(axis=0)
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-9)
    dist = margin * radius / math.sin(math.radians(view_angle) / 2.0)
    up = plane_n - (plane_n @ direction) * direction
    if np.linalg.norm(up) < 1e-9:
        up = Wt[0]
    up = up / np.linalg.norm(up)
    focal = (lo + hi) / 2.0
    return [tuple(focal + dist * direction), tuple(focal), tuple(up)]


def _as_mesh(mesh):
    from meshlines import Mesh

    return mesh if isinstance(mesh, Mesh) else Mesh(*mesh, allow_degenerate=True, allow_nonmanifold=True)


def _panel_camera(mesh, pts, nrm, regions, *, camera, size):
    """A fitted camera for curve points on ``mesh`` keeping ``regions`` (points) in the frame."""
    from .figures import fit_view

    region = np.vstack(regions) if regions else None
    return fit_view(_as_mesh(mesh), pts, nrm, region=region, camera=camera, size=size)


def render_panels(
    panels: dict[Any, Any],
    path: str | PathLike[str],
    *,
    caption: str = "",
    title: str = "",
    cell_size: tuple[int, int] = (400, 300),
    camera: str = "cell",
    lift: float = 0.2,
    thickness: float = 1.5,
    notes: dict[Any, str] | None = None,
    labels: bool = True,
    view: str = "auto",
    rings: int = 2,
    transparent: bool = False,
    formats: Sequence[str] = ("png",),
    dpi: int | None = None,
    export: bool = True,
    legend: list[tuple[str, str]] | None = None,
    stamp: bool = True,
) -> PanelsResult:
    """Render a grid of panels and compose them into one PNG.

    Parameters
    ----------
    panels : dict
        ``{(row label, column label): panel}``, rows and columns in order of first appearance. A panel is a
        dict with ``mesh`` (a Mesh or ``(V, F)``), ``curves`` (``{label: curve}``; labels containing
        ``initial``, ``smoothed`` or ``spline`` get the paper's red, green and blue) and optionally
        ``colors`` (``{label: colour}``), ``camera`` (as in :func:`~meshlines.reports.render_curves`, or a
        view name of :data:`~meshlines.reports.figures.NAMED_VIEWS`), ``title`` (printed above the panel),
        ``edges`` (draw the mesh edges), ``focus`` (curves the camera frames instead of all, for close-ups),
        ``margin`` and ``parts`` (``[(V, F, colour)]`` drawn instead of the mesh, e.g. the two sides of a
        cut). ``None`` leaves a cell empty.
    path : str or os.PathLike
        The grid PNG; the panels go to ``<stem>_cells/<row>__<column>.png`` beside it (with
        ``index.json``: file, row, column and title of every panel), their curves (JSON and
        VTK) to ``<stem>_curves/`` and, with ``formats`` svg/pdf, vector drawings of the curves (hidden parts
        removed) to ``<stem>_vector/``.
    caption : str, optional
        Provenance (study, parameters, seed) printed under the grid.
    title : str, optional
    cell_size : (int, int), optional
        Pixels per panel.
    camera : {"cell", "row", "grid"}, optional
        ``"cell"``: each panel fits its own camera; ``"row"``: panels of a row share one camera fitted to all
        their curves (for the same mesh at several parameters); ``"grid"``: one camera for all panels. A
        panel's own ``camera`` wins.
    lift : float, optional
        Curves float ``lift`` mean edge lengths above the surface.
    thickness : float, optional
        Tube radius factor over the single-render default (panels are shown small).
    notes : dict, optional
        ``{(row, column): text}`` printed under a panel (e.g. K'/K0).
    labels : bool, optional
        Print the row labels left of the grid and the column labels above its first row (default). A
        panel's own ``title`` is printed above it in any case.
    view : str, optional
        How fitted cameras choose their direction: ``"auto"`` (the view that sees most of the curves),
        ``"mesh"`` (frame the whole mesh) or a name of :data:`~meshlines.reports.figures.NAMED_VIEWS`.
    rings : int, optional
        Allowable-region rings around the curves kept in the frame (default 2, the method's default).
    transparent : bool, optional
    formats : sequence of {"png", "svg", "pdf"}, optional
        The grid also as SVG/PDF, and per panel a vector drawing of its curves.
    dpi : int, optional
        Resolution of the grid image.
    export : bool, optional
        Write the curves of every panel (JSON surface points and VTK) beside the figure.
    legend : list of (str, str), optional
        A colour key ``[(label, colour)]`` under the title (default: from the curve labels present).
    stamp : bool, optional
        Print each panel's title (its first two lines) small in the corner of its cell image, so a cell file
        says what it shows on its own (default).

    Returns
    -------
    PanelsResult

    Raises
    ------
    ImportError
        pyvista/vtk (``render`` extra) or matplotlib (``plot`` extra) missing.
    RuntimeError
        No off-screen OpenGL context.
    """
    from .plots import _mpl
    from .render import _check_window, _named_curves, _normalise_camera, _plot, _prepare, _pyvista, _shot

    if camera not in ("cell", "row", "grid"):
        raise ValueError(f"camera: unknown option {camera!r}; choose 'cell', 'row' or 'grid'")
    if not isinstance(panels, dict) or not panels:
        raise ValueError("panels: expected a non-empty dict {(row, column): panel}")
    cell_size = _check_window(cell_size)
    pv = _pyvista()
    _mpl()  # fail before rendering when matplotlib is missing
    rows, cols = [], []
    for key in panels:
        try:
            r, c = key
        except (TypeError, ValueError) as e:
            raise ValueError(f"panels: keys must be (row, column) pairs, got {key!r}") from e
        if r not in rows:
            rows.append(r)
        if c not in cols:
            cols.append(c)
    prepared = {}
    for key, panel in panels.items():
        if panel is None:
            continue
        if not isinstance(panel, dict) or "mesh" not in panel or "curves" not in panel:
            raise ValueError(f"panels[{key!r}]: expected a dict with 'mesh' and 'curves'")
        tube = thickness * float(panel.get("tube", 1.0))  # close-ups draw thinner tubes, lifted less
        prepared[key] = (
            panel,
            _prepare(panel["mesh"], panel["curves"], panel.get("colors"), lift, None, thickness=tube),
        )
    if not prepared:
        raise ValueError("panels: every panel is None; nothing to render")

    def focus_of(key):
        """(points, normals, [allowable-region points]) the camera of a panel frames."""
        from .figures import region_points

        panel, prep = prepared[key]
        fp = panel.get("focus_points")
        if fp is not None:  # a close-up: frame these points only (no allowable region)
            sub = _prepare(panel["mesh"], {"focus": np.asarray(fp, float)}, None, lift, None)
            return sub[3], sub[4], []
        foc = panel.get("focus")
        curves = [panel["curves"][k] for k in foc] if foc else list(panel["curves"].values())
        region = [region_points(_as_mesh(panel["mesh"]), curves, rings)] if rings else []
        if not foc:
            return prep[3], prep[4], region
        sub = _prepare(panel["mesh"], {k: panel["curves"][k] for k in foc}, None, lift, None)
        return sub[3], sub[4], region

    cams, radii = {}, {}
    if camera in ("row", "grid"):
        for r in rows if camera == "row" else [None]:
            keys = [
                k
                for k in prepared
                if (camera == "grid" or k[0] == r)
                and prepared[k][0].get("camera") is None
                and prepared[k][0].get("focus_points") is None
            ]
            if not keys:
                continue
            got = [focus_of(k) for k in keys]
            pts = np.vstack([g[0] for g in got])
            nrm = np.vstack([g[1] for g in got])
            regions = [x for g in got for x in g[2]]
            cam = _panel_camera(prepared[keys[0]][0]["mesh"], pts, nrm, regions, camera=view, size=cell_size)
            rad = max(prepared[k][1][5] for k in keys)
            for k in keys:
                cams[k] = cam
                radii[k] = rad  # panels sharing a camera also share the tube radius
    path = Path(path)
    cell_dir = path.with_name(path.stem + "_cells")
    cell_dir.mkdir(parents=True, exist_ok=True)
    cells, used_names = {}, set()
    vec = [f for f in formats if f in ("svg", "pdf")]
    for key, (panel, (V, F, scene, _pts, _nrm, radius)) in prepared.items():
        own = panel.get("camera")
        cam = None if own is None or isinstance(own, str) else _normalise_camera(own)
        if cam is None:
            cam = cams.get(key)
        if cam is None:
            fp, fn, fc = focus_of(key)
            cam = _panel_camera(panel["mesh"], fp, fn, fc, camera=own or view, size=cell_size)
        name = f"{_slug(key[0])}__{_slug(key[1])}"
        while name in used_names:  # two labels that slug alike must not overwrite each other's file
            name += "_"
        used_names.add(name)
        out = cell_dir / f"{name}.png"
        rad = radii.get(key, radius)
        label = ""
        if stamp and panel.get("title"):
            label = " | ".join(str(panel["title"]).replace("\u00a0", " ").split("\n")[:3])
        p = _plot(pv, V, F, scene, rad, cam, cell_size, label, bool(panel.get("edges")), None,
                  parts=panel.get("parts"))  # fmt: skip
        cells[key] = _shot(p, out, transparent)
        curves = {k: c for k, c in panel["curves"].items() if hasattr(c, "points")}
        if export and curves:
            from .figures import export_curves

            export_curves(curves, path.with_name(path.stem + "_curves"), prefix=f"{name}__")
        if vec and curves and panel.get("parts") is None:
            from meshlines import Mesh

            from .figures import vector_drawing

            m = panel["mesh"]
            m = m if isinstance(m, Mesh) else Mesh(*m, allow_degenerate=True, allow_nonmanifold=True)
            vector_drawing(m, curves, cam, path.with_name(path.stem + "_vector") / name, formats=vec,
                           transparent=transparent, title=f"{key[0]} · {key[1]}", size=cell_size)  # fmt: skip

    titles = {k: panel.get("title") for k, (panel, _) in prepared.items() if panel.get("title")}
    index = [
        {"file": cells[k].name, "row": str(k[0]), "column": str(k[1]), "title": titles.get(k, ""),
         "note": (notes or {}).get(k, "")}
        for k in cells
    ]  # fmt: skip
    from meshlines._json import dumps  # strict JSON: NaN as null

    (cell_dir / "index.json").write_text(dumps(index, indent=1, ensure_ascii=False), encoding="utf-8")
    if legend is None:
        seen: dict[Any, Any] = {}
        for panel, _prep in prepared.values():
            for label, _, col in _named_curves(panel["curves"], panel.get("colors")):
                if col not in seen.values():  # one key entry per colour
                    seen.setdefault(label, col)
        legend = list(seen.items())
    compose_grid(
        cells, rows, cols, path, present=set(panels), cell_size=cell_size, caption=caption, title=title,
        notes=notes, titles=titles, labels=labels, legend=legend, transparent=transparent, formats=formats,
        dpi=dpi,
    )  # fmt: skip
    return PanelsResult(path, cells)


def compose_grid(
    cells, rows, cols, path, *, present=None, cell_size=(400, 300), caption="", title="", notes=None,
    titles=None, labels=True, legend=None, transparent=False, formats=("png",), dpi=None,
):  # fmt: skip
    """Compose cell images into one labelled grid PNG (matplotlib, at most 8 inches wide).

    Parameters
    ----------
    cells : dict
        ``{(row, column): Path or None}``; None shows "no result".
    rows, cols : sequence
        Row and column labels in order.
    path : str or os.PathLike
        The grid PNG.
    present : set, optional
        Keys that are part of the layout (default: those of ``cells``); other positions stay blank.
    cell_size : (int, int), optional
        Pixel size of the cell images (sets the aspect ratio and the resolution).
    caption, title : str, optional
    notes, titles : dict, optional
        ``{(row, column): text}`` under / above a cell.
    labels : bool, optional
        Print the row and column labels.
    legend : list of (str, str), optional
        A colour key ``[(label, colour)]`` under the title.
    transparent : bool, optional
    formats : sequence of {"png", "svg", "pdf"}, optional
        Also write the grid in these formats (same stem).
    dpi : int, optional
        Resolution (default: near the cells' own).
    """
    from .plots import _mpl
    from .render import _image_cell

    Figure, FigureCanvasAgg = _mpl()
    path = Path(path)
    present = set(cells) if present is None else present
    titles = titles or {}
    notes = notes or {}
    aspect = cell_size[1] / cell_size[0]
    label_w = (0.25 + 0.065 * max(len(str(r)) for r in rows)) if labels else 0.1
    width = min(12.0, 2.6 * len(cols) + label_w)
    cell_w = (width - label_w - 0.1) / len(cols)
    has_notes = bool(notes)
    n_title_lines = max((str(t).count("\n") + 1 for t in titles.values()), default=1)
    title_h = 0.13 * n_title_lines + 0.05 if titles else 0.0
    n_note_lines = max((str(t).count("\n") + 1 for t in notes.values()), default=1)
    note_h = 0.11 * n_note_lines + 0.07 if has_notes else 0.0
    cell_h = cell_w * aspect + note_h + title_h
    cap_h = 0.0
    if caption:
        import textwrap

        caption = textwrap.fill(str(caption), width=max(40, int(width * 17)))
        cap_h = 0.13 * (caption.count("\n") + 1) + 0.1
    top_h = (0.3 if labels else 0.1) + (0.3 if title else 0.0) + (0.25 if legend else 0.0) + title_h
    height = cell_h * len(rows) + top_h + cap_h + 0.1
    dpi = dpi or int(min(200, max(72, cell_size[0] / cell_w)))
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    if title:
        fig.suptitle(title, fontsize=10, y=1.0 - 0.12 / height, va="top")
    if legend:
        from .render import _legend

        _legend(fig, legend, 1.0 - (0.12 + (0.3 if title else 0.0) + 0.05) / height)
    gs = fig.add_gridspec(
        len(rows),
        len(cols),
        left=label_w / width,
        right=1.0 - 0.1 / width,
        top=1.0 - top_h / height,
        # the notes under the last row sit below the grid: keep them clear of the caption
        bottom=(cap_h + note_h + 0.05) / height,
        wspace=0.03,
        hspace=(note_h + title_h + 0.03) / (cell_w * aspect),
    )
    for i, r in enumerate(rows):
        for j, c in enumerate(cols):
            ax = fig.add_subplot(gs[i, j])
            if (r, c) not in present:  # a hole of the layout, not a missing result
                ax.axis("off")
                continue
            _image_cell(ax, cells.get((r, c)))
            if (r, c) in notes:
                ax.set_xlabel(str(notes[(r, c)]), fontsize=6, color="#333333", labelpad=1)
            if (r, c) in titles:
                ax.set_title(str(titles[(r, c)]), fontsize=6.5, pad=2)
            elif labels and i == 0:
                ax.set_title(str(c), fontsize=8)
            if labels and j == 0:
                ax.set_ylabel(str(r), fontsize=8)
    if caption:
        fig.text(0.01, 0.01, caption, fontsize=6.5, color="#444444", ha="left", va="bottom")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, facecolor="none" if transparent else "white", transparent=transparent)
    for fmt in formats:
        if fmt in ("svg", "pdf"):
            fig.savefig(path.with_suffix("." + fmt), dpi=dpi, format=fmt, transparent=transparent)
    return path
