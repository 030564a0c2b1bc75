"""The ``feature-lines`` report kind: tables of the line metrics, timing, and a method × mesh drawing gallery.

Tables (mean ± t-interval over the trials of a row; distances in bounding-box diagonals):

- **by method**: agreement with the reference lines (the same method on a mesh with four times the faces,
  :mod:`meshlines.studies.lines_study`), robustness (noisy against clean mesh), frame coherence (a 2° camera
  rotation), fragments and time;
- **by method × surface** and **by method × resolution level**: how agreement depends on the shape and
  converges with the mesh;
- **by method × noise**: robustness against the noise level;
- **timing**: seconds per view by method and mesh size.

The gallery (methods in rows, meshes in columns) rebuilds one clean dataset per surface (lowest level,
first repetition) from its generator and seed, reruns every method with its stored parameters and camera,
removes hidden lines, and draws each cell as PNG (over the shaded surface) and SVG (vector strokes weighted
by strength): ``figures/lines-gallery.png`` and ``figures/lines-gallery_cells/``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ._rows import dataset_of, get_field, is_ok, method_name, method_of, to_float

__all__ = [
    "lines_gallery",
    "real_scan_gallery",
    "build_feature_lines",
    "REAL_GALLERY_MESHES",
    "REAL_GALLERY_VIEWS",
]

#: The shared real meshes of the real-scan gallery (catalogue names; absent ones are left out).
REAL_GALLERY_MESHES = ("bunny", "cow", "brain", "aneurysm", "jigsaw_femur")
#: Its two views: directions towards the camera (fitted to each mesh, perspective 30°).
REAL_GALLERY_VIEWS = ((0.3, 0.2, 1.0), (-0.8, 0.45, 0.6))

_LABELS = {
    "ref_f1": "F1 vs ref",
    "ref_chamfer": "Chamfer vs ref",
    "ref_hausdorff": "Hausdorff vs ref",
    "robustness_f1": "F1 noisy/clean",
    "coherence_f1": "F1 coherence 2°",
    "coherence_chamfer": "Chamfer coherence",
    "line_fragments": "fragments",
    "line_length": "length",
    "seconds": "seconds",
    "method": "method",
    "surface": "surface",
    "level": "level",
    "noise": "noise",
    "n_faces": "faces",
}


def _slug(text):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in str(text))


def lines_gallery(cells, path, *, caption="", title="Feature lines", cell_size=(320, 320), surface="shaded"):
    """Draw every cell and compose the grid.

    Parameters
    ----------
    cells : dict
        ``{(row label, column label): (mesh, lineset, camera)}``, or ``None`` for "no result".
    path : str or os.PathLike
        The grid PNG; cells go to ``<stem>_cells/<row>__<column>.png`` and ``.svg`` beside it.
    caption, title : str, optional
    cell_size : (int, int), optional
        Pixels per cell (the cameras are resized to it).
    surface : {'shaded', 'white'}, optional
        What the PNG cells draw the lines over.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    from .drawings import drawing_png, drawing_svg
    from .panels import compose_grid

    if not isinstance(cells, dict) or not cells:
        raise ValueError("cells: expected a non-empty dict {(row, column): (mesh, lineset, camera)}")
    path = Path(path)
    cell_dir = path.with_name(path.stem + "_cells")
    cell_dir.mkdir(parents=True, exist_ok=True)
    rows, cols, images = [], [], {}
    for (r, c), item in cells.items():
        if r not in rows:
            rows.append(r)
        if c not in cols:
            cols.append(c)
        if item is None:
            images[(r, c)] = None
            continue
        mesh, lines, camera = item
        cam = camera.with_size(*cell_size)
        stem = cell_dir / f"{_slug(r)}__{_slug(c)}"
        drawing_png(mesh, [lines], cam, stem.with_suffix(".png"), surface=surface)
        drawing_svg(mesh, [lines], cam, stem.with_suffix(".svg"), title=f"{c} on {r}")
        images[(r, c)] = stem.with_suffix(".png")

    # long method and mesh names break at "_" (and before "["): labels of small cells must not overlap
    def wrap(label):
        return str(label).replace("[", "\n[").replace("_", "\n")

    shown = {(wrap(r), wrap(c)): v for (r, c), v in images.items()}
    compose_grid(
        shown, [wrap(r) for r in rows], [wrap(c) for c in cols], path, cell_size=cell_size, caption=caption,
        title=title,
    )  # fmt: skip
    return path


def _stamp_no_lines(png):
    """Write "no lines" across a cell image (an empty line set over its shaded surface)."""
    import matplotlib.image as mpimg

    from .plots import _mpl

    img = mpimg.imread(png)
    Figure, FigureCanvasAgg = _mpl()
    h, w = img.shape[:2]
    fig = Figure(figsize=(w / 100, h / 100), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.imshow(img)
    ax.set_axis_off()
    ax.text(0.5, 0.5, "no lines", ha="center", va="center", fontsize=max(8, w // 16), color="#c0392b",
            weight="bold", transform=ax.transAxes)  # fmt: skip
    fig.savefig(png, dpi=100)


def real_scan_gallery(
    path,
    *,
    caption="",
    title="Feature lines on real scans: default parameters, hidden lines removed",
    meshes=REAL_GALLERY_MESHES,
    views=REAL_GALLERY_VIEWS,
    methods=None,
    cell_size=(256, 256),
    root=None,
):
    """Every line method with its defaults on the shared real meshes from two views (rows methods, columns
    mesh × view), hidden lines removed, with a colour legend and "no lines" on empty cells.

    Parameters
    ----------
    path : str or os.PathLike
        The grid PNG; the cells go to ``<stem>_cells/``.
    caption, title : str, optional
    meshes : sequence of str, optional
        Catalogue names (:func:`meshlines.datasets_gen.real_mesh_catalogue`); absent files are skipped.
    views : sequence of (3,) sequence of float, optional
        Directions towards the camera.
    methods : sequence of str, optional
        Registered line entries (default: all of ``registry.available("lines")``).
    cell_size : (int, int), optional
    root : str or os.PathLike, optional
        Folder of the meshes (default ``MESHLINES_SHARED_MESHES`` or ``../shared/meshes``).

    Returns
    -------
    dict or None
        ``{(method, column): segments}`` (None for a failed cell), or None when no mesh is available.

    Notes
    -----
    Each cell is a PNG over the shaded surface (:func:`~meshlines.reports.drawings.drawing_png`, hidden lines
    removed by ray casting, strokes weighted by the strength quantiles); the note under it gives the number
    of segments extracted. The legend lists the colour of every line family drawn.
    """
    import meshlines.methods  # noqa: F401  (registers the line entries)
    from meshlines import registry
    from meshlines.camera import entry_keywords
    from meshlines.studies import SkipTrial, build_dataset

    from .drawings import LINE_COLORS, _colors, drawing_png, line_family
    from .panels import compose_grid

    names = list(methods) if methods is not None else registry.available("lines")
    path = Path(path)
    cell_dir = path.with_name(path.stem + "_cells")
    cell_dir.mkdir(parents=True, exist_ok=True)
    problems = {}
    for name in meshes:
        try:
            problems[name] = [
                build_dataset("line_real_mesh", {"mesh": name, "view": list(v), "root": root}, rng=0)
                for v in views
            ]
        except SkipTrial:
            continue
    if not problems:
        return None
    cols, images, notes, counts, families = [], {}, {}, {}, {}
    short = {"jigsaw_femur": "femur"}
    for name, probs in problems.items():
        for k, prob in enumerate(probs):
            col = f"{short.get(name, name)} {k + 1}"
            cols.append(col)
            from meshlines.camera import Camera

            cam = Camera.from_dict(prob.info["camera"]).with_size(*cell_size)
            for m in names:
                entry = registry.get(m)
                key = (m, col)
                try:
                    if entry.skip(mesh=prob.mesh)[0]:
                        raise RuntimeError(entry.skip(mesh=prob.mesh)[1])
                    lines = entry.run(prob.mesh, **entry.check_params(entry_keywords(entry, cam)))
                    to_ls = getattr(lines, "to_lineset", None)
                    lines = to_ls() if callable(to_ls) else lines
                    png = cell_dir / f"{_slug(m)}__{_slug(col)}.png"
                    drawing_png(prob.mesh, [lines], cam, png)
                    if not len(lines):
                        _stamp_no_lines(png)
                    images[key] = png
                    counts[key] = len(lines)
                    notes[key] = f"{len(lines):,} seg." if len(lines) else "no lines"
                    for t, n in enumerate(lines.type_names):
                        if (lines.types == t).any():
                            families.setdefault(line_family(n), n)
                except Exception as e:  # one failing cell must not cost the gallery
                    images[key], counts[key], notes[key] = None, None, f"failed: {type(e).__name__}"
    cols_of = _colors(list(families.values()), None)
    legend = [(fam, cols_of[n]) for fam, n in families.items()]
    legend = legend or [(k, v) for k, v in LINE_COLORS.items()]

    def wrap(label):
        return str(label).replace("_", "\n")

    compose_grid(
        {(wrap(r), c): v for (r, c), v in images.items()}, [wrap(r) for r in names], cols, path,
        cell_size=cell_size, caption=caption, title=title,
        notes={(wrap(r), c): t for (r, c), t in notes.items()},
    )  # fmt: skip
    _add_legend(path, legend)
    return counts


def _add_legend(png, entries, per_row=6):
    """Put a colour key of several rows above the grid image ``png`` (in place)."""
    import matplotlib.image as mpimg
    from matplotlib.lines import Line2D

    from .plots import _mpl

    img = mpimg.imread(png)
    h, w = img.shape[:2]
    dpi = 200
    rows = -(-len(entries) // per_row)
    extra = int(dpi * (0.16 * rows + 0.1))
    Figure, FigureCanvasAgg = _mpl()
    fig = Figure(figsize=(w / dpi, (h + extra) / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0, 0, 1, h / (h + extra)])
    ax.imshow(img)
    ax.set_axis_off()
    handles = [Line2D([0], [0], color=c, lw=3) for _, c in entries]
    fig.legend(handles, [lab for lab, _ in entries], loc="upper center", bbox_to_anchor=(0.5, 1.0),
               ncol=per_row, fontsize=6, frameon=False, title="line colours", title_fontsize=6)  # fmt: skip
    fig.savefig(png, dpi=dpi)


# ------------------------------------------------------------------------------------------------------------
# the report kind


def _fields():
    return {
        "method": method_of,
        "surface": lambda r: get_field(r, ("dataset_params.surface",), None) or dataset_of(r),
        "level": "dataset_params.level",
        "noise": lambda r: to_float(get_field(r, ("dataset_params.noise",), 0.0)),
    }


def _dataset_params(r):
    p = r.get("dataset_params")
    return json.loads(p) if isinstance(p, str) else dict(p or {})


def _gallery_cells(ok, ctx):
    from meshlines.registry import get
    from meshlines.studies import build_dataset
    from meshlines.studies.lines_study import as_lineset, run_lines_trial

    chosen = {}  # dataset label -> row of its clean, coarsest, first-repetition version
    for r in ok:
        p = _dataset_params(r)
        if to_float(p.get("noise", 0.0)) > 0:
            continue
        label = p.get("surface") or p.get("phantom") or p.get("mesh") or dataset_of(r)
        key = (int(p.get("level", 0) or 0), int(r.get("repetition") or 0))
        if label not in chosen or key < chosen[label][0]:
            chosen[label] = (
                key,
                r["dataset_generator"],
                json.dumps(p, sort_keys=True),
                r.get("dataset_seed"),
            )
    # each method configuration once, with its entry and stored parameters (first row, in table order)
    methods = {}
    for r in ok:
        m = method_of(r)
        if m not in methods:
            mp = r.get("method_params")
            methods[m] = (get(method_name(r)), json.loads(mp) if isinstance(mp, str) else dict(mp or {}))
    cells = {(m, label): None for m in methods for label in chosen}  # rows methods, columns meshes
    for label, (_, gen, pjson, seed) in chosen.items():
        cache_key = (gen, pjson, seed)
        problem = ctx.cache.get(cache_key)
        if problem is None:
            problem = build_dataset(gen, json.loads(pjson), rng=seed)
            ctx.cache[cache_key] = problem
        for m, (entry, mp) in methods.items():
            try:
                res = run_lines_trial(entry, problem, mp)
                cells[(m, label)] = (problem.mesh, as_lineset(res.lines), res.camera)
            except Exception as e:  # one failing cell must not cost the whole gallery
                ctx.notes.append(f"lines gallery: {m} on {label} failed ({type(e).__name__}: {e})")
                cells[(m, label)] = None
    return cells


def build_feature_lines(rows, ctx):
    """Tables and the drawing gallery of a ``feature-lines`` study (the report kind's section builder)."""
    from .paper_kinds import _summary

    ok = [r for r in rows if is_ok(r)]
    if not ok:
        return
    fields = _fields()
    metrics_all = ["ref_f1", "ref_chamfer", "robustness_f1", "coherence_f1", "line_fragments", "seconds"]
    present = [m for m in metrics_all if any(_finite(get_field(r, (m,), None)) for r in ok)]
    digits = {"ref_chamfer": 4, "seconds": 3, "line_fragments": 1}
    summary = dict(fields=fields, labels=_LABELS, confidence=ctx.confidence, digits=digits)
    what = f"{len(ok)} trials | {ctx.param_summary(ok)}"
    ctx.add_table(
        "lines-by-method", _summary(ok, ["method"], present, title="Feature lines by method", **summary), what
    )
    analytic = [r for r in ok if get_field(r, ("dataset_params.surface",), None)]
    if analytic:
        agree = [
            m for m in ("ref_f1", "ref_chamfer", "ref_hausdorff") if m in present or m == "ref_hausdorff"
        ]
        ctx.add_table(
            "lines-by-surface",
            _summary(analytic, ["method", "surface"], agree, title="Agreement with the reference by surface",
                     **summary),
            f"analytic surfaces; reference: the same method on 4x the faces | {what}",
        )  # fmt: skip
        ctx.add_table(
            "lines-by-level",
            _summary(analytic, ["method", "level"], agree, title="Agreement with the reference by resolution",
                     **summary),
            f"level l has 4^l times the faces of level 0 | {what}",
        )  # fmt: skip
        noisy = [r for r in analytic if to_float(get_field(r, ("dataset_params.noise",), 0.0)) > 0]
        if noisy:
            ctx.add_table(
                "lines-by-noise",
                _summary(noisy, ["method", "noise"], ["robustness_f1", "robustness_chamfer", "ref_f1"],
                         title="Robustness: lines on the noisy mesh against the clean mesh", **summary),
                f"normal jitter U[-s, s], s = noise x mean edge length | {what}",
            )  # fmt: skip
    timing_fields = dict(fields, n_faces=lambda r: get_field(r, ("problem_info.n_faces",), None) or "")
    ctx.add_table(
        "lines-timing",
        _summary(ok, ["method"], ["seconds", "line_segments"], fields=timing_fields, labels=_LABELS,
                 confidence=ctx.confidence, title="Time per view", digits=digits),
        f"wall time of one extraction (kernel built per trial) | {what}",
    )  # fmt: skip
    if not ctx.renders:
        return
    cells = _gallery_cells(ok, ctx)
    if not any(v is not None for v in cells.values()):
        return
    try:
        ctx.add_figure(
            "lines-gallery",
            lines_gallery,
            cells,
            title="Feature lines: methods (rows) × meshes (columns), hidden lines removed",
            what="clean, coarsest version of each mesh; SVG drawings beside the PNG cells",
        )
    except RuntimeError as e:
        ctx.notes.append(f"lines gallery skipped: off-screen rendering failed ({e})")
    if any(
        _dataset_params(r).get("mesh") for r in ok
    ):  # the study ran on the real meshes: the real-scan gallery
        try:
            ctx.add_figure(
                "lines-real-gallery",
                real_scan_gallery,
                what="every line method with its default parameters; bunny, cow, brain, aneurysm, femur from two "
                "views; hidden lines removed; segment counts under the cells",
            )
        except RuntimeError as e:
            ctx.notes.append(f"real-scan gallery skipped: off-screen rendering failed ({e})")


def _finite(v):
    return math.isfinite(to_float(v))
