"""Figure options for paper figures, cameras fitted to curves, curve exports and vector drawings of curves.

What a paper author needs beyond the report's own PNGs:

- :class:`FigureOptions` (from a study's ``[report.figures]`` table or ``meshlines report`` flags): the camera
  (``"auto"``: fitted to the curves and their allowable region; a named view such as ``"+z"`` or ``"iso"``,
  also fitted to the curves; or an explicit ``{position, focal_point, view_up}``), the pixel size of a
  panel, the DPI of the composed figures, the formats (PNG, SVG, PDF) and a transparent background.
- :func:`fit_view`: a camera that frames the curves and their allowable region tightly, looking from the
  direction (out of the mean surface normal and 26 axis-aligned and diagonal directions) that sees the most
  of the curves (a depth-map visibility test, :class:`meshlines.visibility.DepthMap`), preferring views from
  above the mesh's up axis.
- :func:`curves_lineset` turns surface curves into a :class:`~meshlines.lines.LineSet` (one label per
  curve), so :func:`meshlines.reports.drawing_svg` draws them with the hidden parts removed;
  :func:`vector_drawing` writes that SVG (and a PDF of the same strokes).
- :func:`export_curves` writes every curve of a figure as JSON surface points and VTK polylines beside it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

__all__ = [
    "FigureOptions",
    "figure_options",
    "fit_view",
    "region_points",
    "curves_lineset",
    "vector_drawing",
    "export_curves",
    "NAMED_VIEWS",
]

#: Named view directions (towards the viewer); the camera is still fitted to the curves.
NAMED_VIEWS = {
    "+x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0),
    "-z": (0.0, 0.0, -1.0),
    "iso": (1.0, 1.0, 1.0),
    "front": (0.0, 0.0, 1.0),
    "back": (0.0, 0.0, -1.0),
    "top": (0.0, 1.0, 0.0),
    "bottom": (0.0, -1.0, 0.0),
    "left": (-1.0, 0.0, 0.0),
    "right": (1.0, 0.0, 0.0),
}
_CAMERA_WORDS = ("auto", "mesh", *NAMED_VIEWS)
FORMATS = ("png", "svg", "pdf")


@dataclass(frozen=True)
class FigureOptions:
    """How the report renders its paper figures.

    Parameters
    ----------
    camera : str, dict or list, optional
        ``"auto"`` (default): fitted to each panel's curves and allowable region from the view that sees most
        of them; ``"mesh"``: the whole mesh from that view; a name of :data:`NAMED_VIEWS` (``"+z"``, ``"iso"``,
        ``"top"`` ...): that direction, fitted to the curves; or an explicit camera
        ``{"position": [...], "focal_point": [...], "view_up": [...]}`` / ``[position, focal_point, view_up]``.
    size : (int, int), optional
        Pixels of one panel rendering (default 640 × 480).
    dpi : int, optional
        Resolution of the composed figures (default 150).
    formats : tuple of str, optional
        ``"png"`` (always written), ``"svg"``, ``"pdf"``: the composed figure in each, and per panel a vector
        drawing of its curves (hidden parts removed).
    transparent : bool, optional
        Transparent background of the panels and figures (default False).
    close_ups : bool, optional
        Add the close-up panels where the paper has them (default True).
    export_curves : bool, optional
        Write the curves of every figure as JSON and VTK beside it (default True).
    """

    camera: object = "auto"
    size: tuple = (640, 480)
    dpi: int = 150
    formats: tuple = ("png",)
    transparent: bool = False
    close_ups: bool = True
    export_curves: bool = True
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        cam = self.camera
        if isinstance(cam, str):
            if cam not in _CAMERA_WORDS:
                raise ValueError(f"camera: unknown view {cam!r}; choose one of {list(_CAMERA_WORDS)} or give "
                                 "{position, focal_point, view_up}")  # fmt: skip
        else:
            from .render import _normalise_camera

            object.__setattr__(self, "camera", _normalise_camera(cam))
        try:
            w, h = (int(v) for v in self.size)
        except (TypeError, ValueError) as e:
            raise ValueError(f"size: expected (width, height) in pixels, got {self.size!r}") from e
        if not (64 <= w <= 4096 and 64 <= h <= 4096):
            raise ValueError(f"size: width and height must lie in [64, 4096] pixels, got {self.size!r}")
        object.__setattr__(self, "size", (w, h))
        if isinstance(self.dpi, bool) or not isinstance(self.dpi, (int, float)) or not 50 <= self.dpi <= 600:
            raise ValueError(f"dpi: must lie in [50, 600], got {self.dpi!r}")
        object.__setattr__(self, "dpi", int(self.dpi))
        fmts = (self.formats,) if isinstance(self.formats, str) else tuple(self.formats)
        bad = [f for f in fmts if f not in FORMATS]
        if bad or not fmts:
            raise ValueError(f"formats: expected some of {list(FORMATS)}, got {list(fmts)}")
        object.__setattr__(self, "formats", tuple(dict.fromkeys(("png", *fmts))))
        for name in ("transparent", "close_ups", "export_curves"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name}: expected true or false, got {getattr(self, name)!r}")

    def with_(self, **kw):
        """A copy with some fields replaced (validated)."""
        return replace(self, **kw)


def figure_options(config=None, **overrides):
    """:class:`FigureOptions` from a study's ``report.figures`` table (a dict) and CLI overrides.

    Parameters
    ----------
    config : dict, optional
        Keys as the fields of :class:`FigureOptions` (``size`` also as ``width``/``height``); unknown keys are
        an error naming them.
    **overrides
        Non-None values win over ``config``.

    Examples
    --------
    >>> figure_options({"camera": "+z", "width": 800, "height": 600, "formats": ["svg"]}, dpi=300)
    FigureOptions(camera='+z', size=(800, 600), dpi=300, formats=('png', 'svg'), transparent=False, \
close_ups=True, export_curves=True, extra={})
    """
    d = dict(config or {})
    if not isinstance(config, (dict, type(None))):
        raise ValueError(f"report.figures: expected a table, got {type(config).__name__}")
    if "width" in d or "height" in d:
        w, h = d.pop("width", 640), d.pop("height", 480)
        d["size"] = (w, h)
    allowed = {"camera", "size", "dpi", "formats", "transparent", "close_ups", "export_curves"}
    unknown = sorted(set(d) - allowed)
    if unknown:
        raise ValueError(
            f"report.figures: unknown key(s) {unknown}; allowed: {sorted(allowed | {'width', 'height'})}"
        )
    for k, v in overrides.items():
        if v is not None:
            d[k] = v
    return FigureOptions(**d)


# ------------------------------------------------------------------------------------------------------------
# cameras


def region_points(mesh, curves, rings=2):
    """Vertices within ``rings`` edge rings of the vertices supporting ``curves`` (the allowable region)."""
    from meshlines import SurfaceCurve

    V = np.asarray(mesh.V, float)
    seeds = set()
    for c in curves:
        if isinstance(c, SurfaceCurve):
            for p in c.points:
                seeds.update(int(v) for v in p.verts)
    if not seeds:
        return np.zeros((0, 3))
    F = np.asarray(mesh.F, np.int64)
    E = np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    import scipy.sparse as sp

    n = len(V)
    A = sp.coo_matrix((np.ones(len(E)), (E[:, 0], E[:, 1])), shape=(n, n)).tocsr()
    A = ((A + A.T) > 0).astype(np.int8)
    mask = np.zeros(n, bool)
    mask[list(seeds)] = True
    for _ in range(max(int(rings), 0)):
        mask |= (A @ mask.astype(np.int8)) > 0
    return V[mask]


def _basis(direction, up_hint=None):
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    cands = [np.asarray(up_hint, float)] if up_hint is not None else []
    cands += [np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])]
    up = next(a for a in cands if np.linalg.norm(a) > 0 and abs(a @ d) / np.linalg.norm(a) < 0.9)
    up = up - (up @ d) * d
    up /= np.linalg.norm(up)
    right = np.cross(up, d)
    return d, up, right


def _tight(points, direction, aspect, view_angle=30.0, margin=1.08, up_hint=None):
    """[position, focal, up] looking along -direction, fitting the projected extent of ``points``."""
    d, up, right = _basis(direction, up_hint)
    P = np.asarray(points, float)
    x, y, z = P @ right, P @ up, P @ d
    cx, cy = (x.min() + x.max()) / 2, (y.min() + y.max()) / 2
    hx = max((x.max() - x.min()) / 2, 1e-9) * margin
    hy = max((y.max() - y.min()) / 2, 1e-9) * margin
    half_v = math.radians(view_angle) / 2
    half_h = math.atan(math.tan(half_v) * aspect)
    front = z.max()
    dist = max(hy / math.tan(half_v), hx / math.tan(half_h))
    centre_depth = (z.min() + z.max()) / 2
    focal = cx * right + cy * up + centre_depth * d
    # the nearest points are (front - centre_depth) closer: add that so they fit too
    position = focal + (dist + (front - centre_depth)) * d
    return [tuple(position), tuple(focal), tuple(up)]


def _landscape_up(points, direction):
    """A screen-up direction that lays the points' longest extent (seen along ``direction``) horizontally,
    turned to the world's +y (then +z) side, so wide curves fill a landscape image."""
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    P = np.asarray(points, float)
    Q = P - P.mean(axis=0)
    Q = Q - np.outer(Q @ d, d)
    if len(Q) < 2 or not np.any(Q):
        return None
    _, sv, Wt = np.linalg.svd(Q, full_matrices=False)
    if sv[0] < 1.3 * (sv[1] if len(sv) > 1 else 0.0):  # no clear long axis: keep the world's up
        return None
    up = np.cross(d, Wt[0])
    for ref in (np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])):
        if abs(up @ ref) > 1e-6:
            return up if up @ ref > 0 else -up
    return up


def _directions():
    out = []
    for a in (-1, 0, 1):
        for b in (-1, 0, 1):
            for c in (-1, 0, 1):
                if (a, b, c) != (0, 0, 0):
                    v = np.array([a, b, c], float)
                    out.append(v / np.linalg.norm(v))
    return out


def fit_view(mesh, points, normals, *, region=None, camera="auto", size=(640, 480), margin=1.08, up=None):
    """A camera ``[position, focal_point, view_up]`` that frames ``points`` (and ``region``) on ``mesh``.

    Parameters
    ----------
    mesh : Mesh
    points, normals : (k, 3) array_like
        Curve points (as drawn) and unit surface normals there.
    region : (r, 3) array_like, optional
        Further points to keep in the frame (the allowable region's vertices).
    camera : str, optional
        ``"auto"``: the direction that sees most of the curve points (ties: closest to the mean normal, then
        from above); ``"mesh"``: like auto but framing the whole mesh; a name of :data:`NAMED_VIEWS`.
    size : (int, int), optional
        Image size (its aspect ratio is used).
    margin : float, optional
    up : (3,) array_like, optional
        Preferred screen-up direction (default: the mesh's y axis, then z).

    Returns
    -------
    list of tuple
    """
    from meshlines.camera import Camera
    from meshlines.visibility import DepthMap

    P = np.asarray(points, float).reshape(-1, 3)
    N = np.asarray(normals, float).reshape(-1, 3)
    V = np.asarray(mesh.V, float)
    frame = P if region is None or len(region) == 0 else np.vstack([P, np.asarray(region, float)])
    if camera == "mesh":
        frame = V
    aspect = size[0] / size[1]
    if camera in NAMED_VIEWS:
        return _tight(frame, NAMED_VIEWS[camera], aspect, margin=margin, up_hint=up)
    if camera == "mesh":
        up = up if up is not None else (0.0, 1.0, 0.0)
    mean_n = N.sum(axis=0)
    cands = _directions()
    if np.linalg.norm(mean_n) > 0.2 * max(len(N), 1):
        cands = [mean_n / np.linalg.norm(mean_n), *cands]
    sample = P[:: max(1, len(P) // 200)]
    upv = np.asarray(up if up is not None else (0.0, 1.0, 0.0), float)
    best, best_score = None, -np.inf
    for d in cands:
        cam = _tight(
            frame, d, aspect, margin=margin, up_hint=up if up is not None else _landscape_up(frame, d)
        )
        try:
            c = Camera(cam[0], cam[1], cam[2], width=96, height=72)
            vis = DepthMap.build(mesh, c, supersample=1).visible(sample, tolerance=2.0)
            frac = float(np.mean(vis))
        except (ValueError, RuntimeError):
            frac = 0.0
        # spread on screen: an edge-on view of a loop shows little of it
        _, u, r = _basis(d, up)
        spread = min(np.ptp(sample @ u), np.ptp(sample @ r)) / max(
            np.ptp(sample @ u), np.ptp(sample @ r), 1e-12
        )
        # a curve on a patch is best seen from above the patch, along its mean normal; a loop around a tube
        # (normals cancel) from above the mesh's up axis rather than from below
        strength = float(np.linalg.norm(mean_n)) / max(len(N), 1)
        score = frac + (1.0 - strength) * (0.5 * spread + 0.2 * float(d @ upv))
        if np.linalg.norm(mean_n) > 0:
            score += 0.6 * strength * float(d @ mean_n / np.linalg.norm(mean_n))
        if score > best_score + 1e-9:
            best, best_score = cam, score
    return best


# ------------------------------------------------------------------------------------------------------------
# curves as line sets, vector drawings, exports


def _face_index(mesh):
    from collections import defaultdict

    faces = defaultdict(list)
    for f, tri in enumerate(np.asarray(mesh.F)):
        for v in tri:
            faces[int(v)].append(f)
    return faces


def curves_lineset(mesh, curves):
    """One :class:`~meshlines.lines.LineSet` of the segments of ``curves`` (``{label: SurfaceCurve}``), a
    line type per label: each segment between consecutive points lies in a face holding both points."""
    from meshlines.lines import LineSet

    F = np.asarray(mesh.F)
    by_vertex = _face_index(mesh)
    names = list(curves)
    faces, bary, types = [], [], []
    for k, name in enumerate(names):
        c = curves[name]
        pts = list(c.points)
        pairs = list(zip(pts[:-1], pts[1:], strict=True))
        if c.closed and len(pts) > 2:
            pairs.append((pts[-1], pts[0]))
        for p, q in pairs:
            support = set(p.verts) | set(q.verts)
            cand = set(by_vertex[int(next(iter(p.verts)))])
            f = next((f for f in sorted(cand) if support <= set(F[f].tolist())), None)
            if f is None:
                continue
            tri = F[f].tolist()
            b = np.zeros((2, 3))
            for row, sp in enumerate((p, q)):
                for v, w in zip(sp.verts, sp.weights, strict=True):
                    b[row, tri.index(int(v))] += float(w)
            b = np.clip(b, 0.0, None)
            b /= b.sum(axis=1, keepdims=True)
            faces.append(f)
            bary.append(b)
            types.append(k)
    return LineSet.from_mesh(
        mesh,
        np.asarray(faces, np.int64),
        np.asarray(bary).reshape(-1, 2, 3),
        types=np.asarray(types, np.int64),
        type_names=tuple(names),
    )


_POLY = re.compile(r'<(polyline|polygon)\b([^>]*)points="([^"]+)"([^>]*)/?>')
_ATTR = re.compile(r'([a-z\-]+)="([^"]*)"')


def _svg_strokes(svg):
    """[(points (k, 2), closed, stroke, width, opacity)] of the polylines in an SVG of drawing_svg."""
    out = []
    groups = re.split(r"(<g\b[^>]*>)", svg)
    attrs = {}
    for part in groups:
        if part.startswith("<g"):
            attrs = dict(_ATTR.findall(part))
            continue
        for m in _POLY.finditer(part):
            a = dict(attrs)
            a.update(_ATTR.findall(m.group(2) + m.group(4)))
            xy = np.array([[float(v) for v in p.split(",")] for p in m.group(3).split()])
            out.append((xy, m.group(1) == "polygon", a.get("stroke", "#000"), float(a.get("stroke-width", 1)),
                        float(a.get("stroke-opacity", a.get("opacity", 1)))))  # fmt: skip
    return out


def vector_drawing(mesh, curves, camera, stem, *, formats=("svg",), transparent=False, title=None, size=None):
    """Vector drawings of ``curves`` on ``mesh`` seen by ``camera``, hidden parts removed.

    The curves become a line set (:func:`curves_lineset`) drawn by :func:`meshlines.reports.drawing_svg`
    together with the mesh's contours (its outline as seen by the camera), coloured as in the renders.
    ``"pdf"`` draws the same strokes with matplotlib.

    Parameters
    ----------
    mesh : Mesh
    curves : dict
        ``{label: SurfaceCurve}``; colours from the labels (initial red, smoothed green, spline blue).
    camera : list
        ``[position, focal_point, view_up]`` (30° view angle).
    stem : str or os.PathLike
        Files ``<stem>.svg`` / ``<stem>.pdf``.
    formats : sequence of {"svg", "pdf"}
    transparent : bool
    title : str, optional
    size : (int, int), optional
        Pixels of the drawing's view box (default 640 × 480).

    Returns
    -------
    dict
        ``{format: path}``.
    """
    from meshlines.camera import Camera

    from .drawings import drawing_svg
    from .render import _named_curves

    w, h = size or (640, 480)
    cam = Camera(camera[0], camera[1], camera[2], view_angle=30.0, width=int(w), height=int(h))
    named = _named_curves(curves, None)
    colors = {label: col for label, _, col in named}
    colors["contour"] = "#555555"
    ls = curves_lineset(mesh, {label: c for label, c, _ in named})
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    svg = drawing_svg(
        mesh, ls, cam, None, contours=True, colors=colors, stroke_width=(1.6, 1.6), title=title,
        background=None if transparent else "white",
    )  # fmt: skip
    out = {}
    if "svg" in formats:
        p = stem.parent / (stem.name + ".svg")  # not with_suffix: stems such as "t0.1_n20" contain dots
        p.write_text(svg, encoding="utf-8")
        out["svg"] = p
    if "pdf" in formats:
        from .plots import _mpl

        Figure, FigureCanvasAgg = _mpl()
        fig = Figure(figsize=(w / 100, h / 100), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_axes((0, 0, 1, 1))
        ax.set_xlim(0, w)
        ax.set_ylim(h, 0)
        ax.axis("off")
        for xy, closed, col, width, alpha in _svg_strokes(svg):
            if closed:
                xy = np.vstack([xy, xy[:1]])
            ax.plot(xy[:, 0], xy[:, 1], color=col, lw=width * 0.75, alpha=alpha, solid_capstyle="round")
        p = stem.parent / (stem.name + ".pdf")
        fig.savefig(p, format="pdf", transparent=transparent)
        out["pdf"] = p
    return out


def export_curves(curves, folder, *, prefix=""):
    """Write ``{label: SurfaceCurve}`` as ``<folder>/<prefix><label>.json`` and ``.vtk``; returns the paths."""
    from meshlines import SurfaceCurve

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for label, c in curves.items():
        if not isinstance(c, SurfaceCurve):
            continue
        slug = re.sub(r"[^A-Za-z0-9._\-]+", "_", f"{prefix}{label}").strip("_")
        c.to_json(folder / f"{slug}.json")
        c.to_vtk(folder / f"{slug}.vtk")
        out += [folder / f"{slug}.json", folder / f"{slug}.vtk"]
    return out


def check_report_table(table):
    """Validate a study's ``[report]`` table: only ``figures`` (the :class:`FigureOptions` keys) for now."""
    if not isinstance(table, dict):
        raise ValueError(f"expected a table, got {table!r}")
    unknown = sorted(set(table) - {"figures"})
    if unknown:
        raise ValueError(f"unknown key(s) {unknown}; allowed: ['figures']")
    figure_options(table.get("figures"))


def study_figure_options(meta, **overrides):
    """:class:`FigureOptions` of a results store's study (its ``[report.figures]``) with CLI overrides."""
    import json

    study = meta.get("study_json") if isinstance(meta, dict) else None
    if isinstance(study, str):
        try:
            study = json.loads(study)
        except json.JSONDecodeError:
            study = None
    table = ((study or {}).get("report") or {}).get("figures") if isinstance(study, dict) else None
    return figure_options(table, **overrides)
