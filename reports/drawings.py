"""Line drawings of feature lines for a camera: a standalone SVG and an off-screen PNG.

Both take the surface, one or more :class:`~meshlines.lines.LineSet` and a :class:`~meshlines.camera.Camera`,
remove (or dash) the hidden parts with :func:`meshlines.visibility.split_visibility`, chain the segments into
polylines and draw them with a colour per line label and a stroke width that grows with the line strength.

- :func:`drawing_svg` writes plain SVG 1.1: a ``viewBox`` of the camera's ``width × height`` pixels, points
  from :meth:`Camera.project <meshlines.camera.Camera.project>` rounded to ``precision`` decimals, one
  ``<polyline>`` (or ``<polygon>`` for closed chains) per run of equal width, grouped by visibility and label,
  a ``<title>`` and the camera and line counts in ``<metadata>``.
- :func:`drawing_png` renders the same lines with pyvista off-screen over a shaded or white surface (or none).
  The lines whose visibility was computed go to an overlay layer, so they are neither hidden nor z-fighting
  at silhouettes; ``hidden="depth"`` instead lifts all lines slightly toward the camera and lets OpenGL's
  depth test hide them (the spec's "draw with depth test ... using polygon offset").

Determinism: no anti-aliasing, one headlight, fixed colours; equal inputs give equal files on one machine.
pyvista is imported on first use (``render`` extra); only :func:`drawing_png` and
``method="depth_buffer"`` need it.

Examples
--------
>>> import numpy as np
>>> from meshlines.camera import Camera
>>> from meshlines.lines import zero_crossings
>>> from meshlines.testing import icosphere
>>> m = icosphere(3)
>>> rings = zero_crossings(m, m.V[:, 2] ** 2 - 0.25, label="ring")  # the circles z = ±1/2
>>> cam = Camera((0, 0, 5), (0, 0, 0), (0, 1, 0), parallel=True, parallel_scale=1.2, width=120, height=120)
>>> svg = drawing_svg(m, rings, cam, title="two rings")
>>> svg.count("<polygon"), 'viewBox="0 0 120 120"' in svg  # the ring at z = -1/2 is behind the sphere
(1, True)
"""

from __future__ import annotations

import html
import json
import math
import numbers
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from os import PathLike

    from meshlines.camera import Camera
    from meshlines.lines import LineSet
    from meshlines.mesh import Mesh

__all__ = ["drawing_svg", "drawing_png", "stroke_weights", "line_family", "LINE_COLORS", "HIDDEN", "WEIGHTS"]

#: Default colours of the line labels of :mod:`meshlines.methods`; other labels cycle through ``_PALETTE``.
LINE_COLORS = {
    "contour": "#000000",
    "ridge": "#d62728",
    "valley": "#1f77b4",
    "crease": "#444444",
    "demarcating": "#2ca02c",
    "suggestive_contour": "#555555",
    "suggestive_highlight": "#b8860b",
    "apparent_ridge": "#8c564b",
    "isophote": "#7f7f7f",
    "photic_extremum": "#9467bd",
    "pel": "#9467bd",
    "laplacian": "#e377c2",
    "principal_highlight": "#ff7f0e",
    "principal_highlight_ridge": "#ff7f0e",
    "principal_highlight_valley": "#17becf",
    "gaussian_zero": "#bcbd22",
    "mean_zero": "#17becf",
}
#: How strengths become stroke weights, see :func:`stroke_weights`.
WEIGHTS = ("quantile", "max")
#: The strength quantiles that map to the thinnest and the thickest stroke (``weights="quantile"``).
WEIGHT_QUANTILES = (0.15, 0.85)
_PALETTE = ("#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")
#: Ways to draw hidden lines: drop them, dash them, or draw them like visible ones (no visibility test);
#: :func:`drawing_png` also accepts ``"depth"`` (OpenGL depth test against the surface).
HIDDEN = ("remove", "dashed", "keep")
_PNG_HIDDEN = HIDDEN + ("depth",)
_SURFACES = ("shaded", "white", None)
_CONTOURS = (None, False, True, "smooth", "mesh")
MESH_COLOR = "#d9d9d9"
_NS = "urn:meshlines:drawing:1"


# ------------------------------------------------------------------------------------------------------------
# inputs


def _check_inputs(mesh, linesets, camera):
    from meshlines import Mesh
    from meshlines.camera import Camera
    from meshlines.lines import LineSet

    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    if not isinstance(camera, Camera):
        raise TypeError(f"camera: expected meshlines.camera.Camera, got {type(camera).__name__}")
    sets = [linesets] if isinstance(linesets, LineSet) else linesets
    try:
        sets = list(sets)
    except TypeError as e:
        raise TypeError(
            f"linesets: expected a LineSet or a sequence of them, got {type(linesets).__name__}"
        ) from e
    for i, s in enumerate(sets):
        if not isinstance(s, LineSet):
            raise TypeError(f"linesets[{i}]: expected a LineSet, got {type(s).__name__}")
        if (s.n_vertices, s.n_faces) != (mesh.n_vertices, mesh.n_faces):
            raise ValueError(
                f"linesets[{i}]: extracted on a mesh with {s.n_vertices} vertices and {s.n_faces} faces, "
                f"not on this one ({mesh.n_vertices}, {mesh.n_faces})"
            )
    return sets


def _widths(stroke_width, name):
    if isinstance(stroke_width, numbers.Real) and not isinstance(stroke_width, bool):
        lo = hi = float(stroke_width)
    else:
        try:
            lo, hi = (float(v) for v in stroke_width)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{name}: expected a width or a (min, max) pair, got {stroke_width!r}") from e
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
        raise ValueError(f"{name}: widths must be finite with 0 < min <= max, got {stroke_width!r}")
    return lo, hi


def line_family(label):
    """The family of a line label: the part before ``[`` (``'isophote[0.25]'`` → ``'isophote'``).

    Labels of one family share a colour and one strength scale for the stroke weights.

    Examples
    --------
    >>> line_family("isophote[0.25]"), line_family("ridge")
    ('isophote', 'ridge')
    """
    return str(label).split("[", 1)[0]


def stroke_weights(lines, *, weights="quantile", quantiles=WEIGHT_QUANTILES):
    """Per-family maps from ``|strength|`` to a stroke weight in ``[0, 1]``.

    Parameters
    ----------
    lines : LineSet
    weights : {'quantile', 'max'}, optional
        ``"quantile"`` (default): per line family (:func:`line_family`), the strengths at the quantiles
        ``quantiles`` (default the 15th and 85th percentiles of the end-point strengths) map to 0 and 1,
        linearly in between and clipped outside. Reason: the strengths of view-dependent lines have heavy
        tails (the apparent-ridge strength blows up at the contour, max/median above 8,000 on a scanned
        cow), so scaling by the largest value draws every other segment at the minimum width; quantiles
        ignore the few outliers, and the clipping gives the lowest and the highest tenth of the strengths the
        extreme weights, so the widths of a drawing span the whole ``(min, max)`` range (the 15th and 85th
        percentiles rather than the 10th and 90th because a chain breaks into a run wherever its quantised
        weight changes: mid-range weights make many short runs, the clipped ends few long ones). ``"max"``: the
        weight is ``|strength| / max|strength|`` (the former rule).
    quantiles : (float, float), optional
        Lower and upper quantile in ``[0, 1]`` for ``"quantile"``.

    Returns
    -------
    dict
        ``{label: fn}`` with ``fn(strength array) -> weights``; a family whose strength is constant gets
        weight 1 everywhere.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines.lines import zero_crossings
    >>> from meshlines.testing import icosphere
    >>> m = icosphere(2)
    >>> ls = zero_crossings(m, m.V[:, 2], strength=np.abs(m.V[:, 0]), label="eq")
    >>> w = stroke_weights(ls)["eq"](np.abs(ls.strength))
    >>> float(w.min()), float(w.max())
    (0.0, 1.0)
    """
    if weights not in WEIGHTS:
        raise ValueError(f"weights: unknown option {weights!r}; choose one of {list(WEIGHTS)}")
    try:
        qlo, qhi = (float(q) for q in quantiles)
    except (TypeError, ValueError) as e:
        raise ValueError(f"quantiles: expected a (low, high) pair in [0, 1], got {quantiles!r}") from e
    if not 0.0 <= qlo < qhi <= 1.0:
        raise ValueError(f"quantiles: expected 0 <= low < high <= 1, got {quantiles!r}")
    fam_of = {n: line_family(n) for n in lines.type_names}
    ranges = {}
    for fam in set(fam_of.values()):
        sel = np.isin(lines.types, [t for t, n in enumerate(lines.type_names) if fam_of[n] == fam])
        s = np.abs(lines.strength[sel]).ravel()
        s = s[np.isfinite(s)]
        if not s.size:
            ranges[fam] = (0.0, 0.0)
        elif weights == "max":
            ranges[fam] = (0.0, float(s.max()))
        else:
            ranges[fam] = tuple(float(x) for x in np.quantile(s, [qlo, qhi]))

    def make(lo, hi):
        if not hi > lo:
            return lambda x: np.ones(np.shape(x))
        return lambda x: np.clip((np.abs(np.asarray(x, dtype=np.float64)) - lo) / (hi - lo), 0.0, 1.0)

    return {n: make(*ranges[fam_of[n]]) for n in lines.type_names}


def _colors(names, colors):
    if colors is not None and not isinstance(colors, dict):
        raise TypeError(f"colors: expected a dict {{label: colour}}, got {type(colors).__name__}")
    out, fam_colors, k = {}, {}, 0
    for n in names:
        fam = line_family(n)
        c = (colors or {}).get(n) or (colors or {}).get(fam) or LINE_COLORS.get(n) or LINE_COLORS.get(fam)
        c = c or fam_colors.get(fam)
        if c is None:
            c = _PALETTE[k % len(_PALETTE)]
            k += 1
        fam_colors[fam] = out[n] = str(c)
    return out


def _scene(
    mesh,
    linesets,
    camera,
    *,
    hidden,
    modes,
    contours,
    method,
    visibility,
    stroke_width,
    colors,
    name,
    weights="quantile",
    opacity=1.0,
):
    """Check the arguments and compute the line sets to draw.

    Returns ``(lines, visible, hidden_set, colours, style_of)``: all lines, the visible and hidden parts
    (None for ``keep``/``depth``) and a function from (label, strength array) to ``(widths, opacities)``.
    """
    from meshlines.lines import LineSet
    from meshlines.visibility import METHODS, split_visibility

    sets = _check_inputs(mesh, linesets, camera)
    if hidden not in modes:
        raise ValueError(f"hidden: unknown option {hidden!r}; choose one of {list(modes)}")
    if contours not in _CONTOURS:
        raise ValueError(f"contours: unknown option {contours!r}; choose None, True, 'smooth' or 'mesh'")
    if method not in METHODS:
        raise ValueError(f"method: unknown option {method!r}; choose one of {list(METHODS)}")
    if visibility is not None and not isinstance(visibility, dict):
        raise TypeError(
            f"visibility: expected a dict of split_visibility keywords, got {type(visibility).__name__}"
        )
    lo, hi = _widths(stroke_width, name)
    alo, ahi = _opacities(opacity)
    if contours:
        from meshlines.methods import contours as _contours

        kind = "mesh" if contours == "mesh" else "smooth"
        sets.append(_contours(mesh, kind=kind, **camera.lines_kwargs()))
    if not sets:
        raise ValueError("linesets: nothing to draw (no line sets and contours=None)")
    lines = LineSet.concatenate(sets) if len(sets) > 1 else sets[0]
    cols = _colors(lines.type_names, colors)
    vis = hid = None
    if hidden in ("remove", "dashed"):
        res = split_visibility(mesh, lines, camera, method=method, **(visibility or {}))
        vis, hid = res.visible, (res.hidden if hidden == "dashed" else None)
    # weights per family from the visible lines (all lines when visibility is not computed): the strokes
    # span the width range over what the drawing shows (on a multi-part scan most lines can be hidden)
    ref = vis if vis is not None and len(vis) else lines
    wmap = stroke_weights(ref, weights=weights)
    for n in lines.type_names:
        wmap.setdefault(n, lambda x: np.ones(np.shape(x)))

    def width_of(label, strength, levels=16):
        t = np.round(wmap[label](strength) * levels) / levels  # quantised: runs of one style stay long
        return lo + (hi - lo) * t, alo + (ahi - alo) * t

    return lines, vis, hid, cols, width_of


def _opacities(opacity):
    if isinstance(opacity, numbers.Real) and not isinstance(opacity, bool):
        lo = hi = float(opacity)
    else:
        try:
            lo, hi = (float(v) for v in opacity)
        except (TypeError, ValueError) as e:
            raise ValueError(f"opacity: expected an opacity or a (min, max) pair, got {opacity!r}") from e
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi <= 1):
        raise ValueError(f"opacity: opacities must satisfy 0 < min <= max <= 1, got {opacity!r}")
    return lo, hi


def _in_front(ls, camera):
    """The segments of ``ls`` with both ends in front of the camera (projectable)."""
    if not len(ls):
        return ls
    _, z = camera.project(ls.positions.reshape(-1, 3))
    return ls.subset((z.reshape(-1, 2) > 0).all(axis=1))


def _runs(ls, camera, width_of, *, levels=16):
    """Chained polylines of ``ls`` cut into runs of one style.

    Returns a list of ``(label, (width, opacity), xy (p, 2), P (p, 3), closed)``; the weights are quantised
    to ``levels`` steps so that runs stay long.
    """
    out = []
    if not len(ls):
        return out
    for pl in ls.polylines():
        P, s = pl.positions, pl.strength
        if pl.closed:
            P, s = np.vstack([P, P[:1]]), np.concatenate([s, s[:1]])
        if len(P) < 2:
            continue
        w, a = width_of(pl.label, 0.5 * (s[1:] + s[:-1]), levels)
        xy, _ = camera.project(P)
        brk = np.flatnonzero((np.diff(w) != 0) | (np.diff(a) != 0)) + 1
        starts = np.concatenate([[0], brk])
        stops = np.concatenate([brk, [len(w)]])
        single = len(starts) == 1
        alpha = a
        for a, b in zip(starts.tolist(), stops.tolist(), strict=True):
            closed = pl.closed and single
            sl = slice(a, b + 1)
            Q, X = P[sl], xy[sl]
            if closed:
                Q, X = Q[:-1], X[:-1]
            out.append((pl.label, (float(w[a]), float(alpha[a])), X, Q, closed))
    return out


# ------------------------------------------------------------------------------------------------------------
# SVG


def _num(v, precision):
    s = f"{v:.{precision}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _points(xy, precision):
    """The ``points`` attribute: rounded, without repeated points; None if fewer than two remain."""
    r = np.round(np.asarray(xy, dtype=np.float64), precision)
    keep = np.ones(len(r), dtype=bool)
    keep[1:] = np.any(r[1:] != r[:-1], axis=1)
    r = r[keep]
    if len(r) < 2:
        return None
    return " ".join(f"{_num(x, precision)},{_num(y, precision)}" for x, y in r)


def _css_class(label):
    return re.sub(r"[^A-Za-z0-9_-]+", "_", label) or "line"


def _svg_group(runs, colors, precision, group_id, attrs, width_scale=1.0):
    e = html.escape
    by_label = {}
    for label, w, xy, _, closed in runs:
        by_label.setdefault(label, []).append((w, xy, closed))
    lines = [f'  <g id="{group_id}" fill="none"{attrs}>']
    n = 0
    for label, items in by_label.items():
        lines.append(
            f'    <g class="{e(_css_class(label))}" data-label="{e(label)}" stroke="{e(colors[label])}">'
        )
        for (w, alpha), xy, closed in items:
            pts = _points(xy, precision)
            if pts is None:
                continue
            tag = "polygon" if closed else "polyline"
            op = f' stroke-opacity="{_num(alpha, 3)}"' if alpha < 1 else ""
            lines.append(f'      <{tag} points="{pts}" stroke-width="{_num(w * width_scale, 3)}"{op}/>')
            n += 1
        lines.append("    </g>")
    lines.append("  </g>")
    return lines, n


def drawing_svg(
    mesh: Mesh,
    linesets: LineSet | Sequence[LineSet],
    camera: Camera,
    path: str | PathLike[str] | None = None,
    *,
    hidden: str = "remove",
    contours: bool | str | None = None,
    method: str = "raycast",
    stroke_width: float | tuple[float, float] = (0.4, 2.4),
    opacity: float | tuple[float, float] = 1.0,
    weights: str = "quantile",
    colors: dict[str, Any] | None = None,
    background: str | None = "white",
    title: str | None = None,
    precision: int = 2,
    dash: tuple[float, float] = (4.0, 3.0),
    visibility: dict[str, Any] | None = None,
) -> str:
    """A standalone SVG line drawing of feature lines seen by ``camera``.

    Parameters
    ----------
    mesh : Mesh
        The surface; it hides the lines behind it (all faces, front and back facing).
    linesets : LineSet or sequence of LineSet
        Lines extracted on ``mesh``; labels are merged by name.
    camera : Camera
        Projection and image size; the drawing's ``viewBox`` is ``0 0 width height`` (pixels, y down).
    path : str or os.PathLike, optional
        Write the SVG there (parent folders are created).
    hidden : {'remove', 'dashed', 'keep'}, optional
        Hidden parts are dropped (default), drawn dashed (thinner, translucent, below the visible lines), or
        drawn like visible ones (no visibility test). Parts behind the eye are never drawn.
    contours : {None, True, 'smooth', 'mesh'}, optional
        Add the camera's contours (:func:`meshlines.methods.contours`, label ``"contour"``).
    method : {'raycast', 'depth_buffer'}, optional
        Visibility method, see :func:`meshlines.visibility.split_visibility`.
    stroke_width : float or (float, float), optional
        A fixed width, or ``(min, max)`` widths in pixels: the stroke weight of :func:`stroke_weights` maps
        linearly onto ``[min, max]`` (default ``(0.4, 2.4)``, a 6× range so that thin and thick strokes are
        told apart at a glance).
    opacity : float or (float, float), optional
        A fixed stroke opacity (default 1), or ``(min, max)``: the same weight also fades the strokes, as
        rtsc's alpha fading does (e.g. ``(0.2, 1.0)``). Width weighting and fading can be combined.
    weights : {'quantile', 'max'}, optional
        How strengths become weights, see :func:`stroke_weights` (default ``"quantile"``).
    colors : dict, optional
        Colour per label (any SVG colour), overriding :data:`LINE_COLORS`.
    background : str or None, optional
        Background colour (default white); None leaves it transparent.
    title : str, optional
        The ``<title>`` (default ``"meshlines drawing"``).
    precision : int, optional
        Decimals of the coordinates (default 2, in ``[0, 6]``).
    dash : (float, float), optional
        Dash and gap lengths in pixels for ``hidden="dashed"``.
    visibility : dict, optional
        Further keywords for :func:`~meshlines.visibility.split_visibility` (``supersample``, ``tolerance``
        ...).

    Returns
    -------
    str
        The SVG document.

    Notes
    -----
    Polylines come from :meth:`LineSet.polylines <meshlines.lines.LineSet.polylines>` of the visible (or
    hidden) parts; a chain is cut where its quantised width changes, and runs join with round caps, so the
    cuts do not show. Runs shorter than the rounding vanish.

    Examples
    --------
    >>> import xml.etree.ElementTree as ET
    >>> from meshlines.camera import Camera
    >>> from meshlines.lines import zero_crossings
    >>> from meshlines.testing import icosphere
    >>> m = icosphere(2)
    >>> cam = Camera((0, 0, 4), (0, 0, 0), (0, 1, 0), width=80, height=60)
    >>> svg = drawing_svg(m, zero_crossings(m, m.V[:, 1], label="meridian"), cam, hidden="dashed")
    >>> root = ET.fromstring(svg)
    >>> root.get("viewBox"), [g.get("id") for g in root if g.get("id")]
    ('0 0 80 60', ['background', 'hidden', 'visible'])
    """
    from meshlines import __version__

    if isinstance(precision, bool) or not isinstance(precision, numbers.Integral) or not 0 <= precision <= 6:
        raise ValueError(f"precision: expected an integer number of decimals in [0, 6], got {precision!r}")
    try:
        d_on, d_off = (float(v) for v in dash)
    except (TypeError, ValueError) as e:
        raise ValueError(f"dash: expected (dash, gap) lengths, got {dash!r}") from e
    if not (d_on > 0 and d_off > 0 and math.isfinite(d_on + d_off)):
        raise ValueError(f"dash: lengths must be positive and finite, got {dash!r}")
    if background is not None and not isinstance(background, str):
        raise TypeError(f"background: expected a colour string or None, got {type(background).__name__}")
    lines, vis, hid, cols, width_of = _scene(
        mesh,
        linesets,
        camera,
        hidden=hidden,
        modes=HIDDEN,
        contours=contours,
        method=method,
        visibility=visibility,
        stroke_width=stroke_width,
        colors=colors,
        name="stroke_width",
        weights=weights,
        opacity=opacity,
    )
    shown = _in_front(lines if vis is None else vis, camera)
    W, H = camera.width, camera.height
    e = html.escape
    title = "meshlines drawing" if title is None else str(title)
    counts = {n: int(np.sum(shown.types == i)) for i, n in enumerate(shown.type_names)}
    meta = {
        "generator": f"meshlines {__version__}",
        "camera": camera.to_dict(),
        "hidden": hidden,
        "method": method if hidden in ("remove", "dashed") else None,
        "segments": counts,
    }
    out = [
        '<?xml version="1.0" encoding="UTF-8" standalone="no"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{W}" height="{H}" '
        f'viewBox="0 0 {W} {H}">',
        f"  <title>{e(title)}</title>",
        f"  <desc>Feature lines seen by a {'parallel' if camera.parallel else 'perspective'} camera; "
        f"hidden lines: {e(hidden)}.</desc>",
        f'  <metadata><drawing xmlns="{_NS}">{e(json.dumps(meta, sort_keys=True))}</drawing></metadata>',
    ]
    if background is not None:
        out.append(f'  <rect id="background" x="0" y="0" width="{W}" height="{H}" fill="{e(background)}"/>')
    if hid is not None:
        g, _ = _svg_group(
            _runs(_in_front(hid, camera), camera, width_of),
            cols,
            precision,
            "hidden",
            f' stroke-linecap="butt" stroke-dasharray="{_num(d_on, 2)} {_num(d_off, 2)}" stroke-opacity="0.5"',
            width_scale=0.6,
        )
        out += g
    g, _ = _svg_group(
        _runs(shown, camera, width_of),
        cols,
        precision,
        "visible",
        ' stroke-linecap="round" stroke-linejoin="round"',
    )
    out += g
    out.append("</svg>")
    text = "\n".join(out) + "\n"
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return text


# ------------------------------------------------------------------------------------------------------------
# PNG


def _dashes(X, Q, on, off):
    """Cut a screen polyline (X (p, 2) pixels, Q (p, 3) world points) into dashes of ``on`` pixels."""
    seg = np.linalg.norm(np.diff(X, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(s[-1])
    out = []
    period = on + off
    a = 0.0
    while a < total:
        b = min(a + on, total)
        t = np.concatenate([[a], s[(s > a) & (s < b)], [b]])
        out.append(np.stack([np.interp(t, s, Q[:, j]) for j in range(3)], axis=1))
        a += period
    return out


def _rgb(color):
    from matplotlib.colors import to_rgb  # pyvista depends on matplotlib

    return np.asarray(to_rgb(color))


def _polydata(pv, pieces):
    pts = np.vstack(pieces)
    cells, off = [], 0
    for p in pieces:
        cells.append(np.concatenate([[len(p)], np.arange(off, off + len(p))]))
        off += len(p)
    return pv.PolyData(pts, lines=np.concatenate(cells).astype(np.int64))


def drawing_png(
    mesh: Mesh,
    linesets: LineSet | Sequence[LineSet],
    camera: Camera,
    path: str | PathLike[str],
    *,
    surface: str | None = "shaded",
    hidden: str = "remove",
    contours: bool | str | None = None,
    method: str = "raycast",
    line_width: float | tuple[float, float] = (1.0, 3.0),
    opacity: float | tuple[float, float] = 1.0,
    weights: str = "quantile",
    colors: dict[str, Any] | None = None,
    background: str = "white",
    lift: float = 2.0,
    dash: tuple[float, float] = (6.0, 4.0),
    visibility: dict[str, Any] | None = None,
) -> Path:
    """Render feature lines over the surface with pyvista off-screen, exactly as ``camera`` sees them.

    Parameters
    ----------
    mesh : Mesh
    linesets : LineSet or sequence of LineSet
        Lines extracted on ``mesh``.
    camera : Camera
        Camera and image size (the PNG is ``width × height`` pixels).
    path : str or os.PathLike
        The PNG to write (parent folders are created).
    surface : {'shaded', 'white', None}, optional
        The surface lit by a headlight in light grey (default), unlit white, or not drawn.
    hidden : {'remove', 'dashed', 'keep', 'depth'}, optional
        ``"remove"`` (default) and ``"dashed"``: visibility from
        :func:`~meshlines.visibility.split_visibility`; the lines are drawn on an overlay layer, the hidden
        parts (``"dashed"``) as thinner dashes in a lighter colour. ``"keep"``: all lines on the overlay.
        ``"depth"``: all lines in the scene, lifted ``lift`` pixel footprints toward the camera, hidden by
        OpenGL's depth test against the surface (needs a surface).
    contours : {None, True, 'smooth', 'mesh'}, optional
        Add the camera's contours (label ``"contour"``).
    method : {'raycast', 'depth_buffer'}, optional
        Visibility method for ``"remove"`` and ``"dashed"``.
    line_width : float or (float, float), optional
        Line width in pixels, fixed or ``(min, max)`` by strength as in :func:`drawing_svg`.
    opacity : float or (float, float), optional
        Line opacity, fixed or ``(min, max)`` by strength as in :func:`drawing_svg`.
    weights : {'quantile', 'max'}, optional
        See :func:`stroke_weights`.
    colors : dict, optional
        Colour per label, overriding :data:`LINE_COLORS`.
    background : str, optional
        Background colour (default white).
    lift : float, optional
        Shift of the lines toward the eye, along the viewing rays (so the projection does not change), in
        pixel footprints at each point (default 2).
    dash : (float, float), optional
        Dash and gap in pixels for ``hidden="dashed"``.
    visibility : dict, optional
        Further keywords for :func:`~meshlines.visibility.split_visibility`.

    Returns
    -------
    pathlib.Path
        The PNG.

    Raises
    ------
    ImportError
        pyvista/vtk missing (the ``render`` extra).
    """
    from meshlines.visibility import _pyvista

    if surface not in _SURFACES:
        raise ValueError(f"surface: unknown option {surface!r}; choose 'shaded', 'white' or None")
    if hidden == "depth" and surface is None:
        raise ValueError("hidden: 'depth' needs a surface to test against; pass surface='shaded' or 'white'")
    if not (
        isinstance(lift, numbers.Real) and not isinstance(lift, bool) and math.isfinite(lift) and lift >= 0
    ):
        raise ValueError(f"lift: expected a finite number >= 0 of pixel footprints, got {lift!r}")
    try:
        d_on, d_off = (float(v) for v in dash)
    except (TypeError, ValueError) as e:
        raise ValueError(f"dash: expected (dash, gap) lengths, got {dash!r}") from e
    if not (d_on > 0 and d_off > 0 and math.isfinite(d_on + d_off)):
        raise ValueError(f"dash: lengths must be positive and finite, got {dash!r}")
    if not isinstance(background, str):
        raise TypeError(f"background: expected a colour string, got {type(background).__name__}")
    lines, vis, hid, cols, width_of = _scene(
        mesh,
        linesets,
        camera,
        hidden=hidden,
        modes=_PNG_HIDDEN,
        contours=contours,
        method=method,
        visibility=visibility,
        stroke_width=line_width,
        colors=colors,
        name="line_width",
        weights=weights,
        opacity=opacity,
    )
    pv = _pyvista()
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

    bg = _rgb(background)
    fl = camera.focal_length

    def lifted(Q):
        _, z = camera.project(Q)
        fp = np.full_like(z, 1.0 / fl) if camera.parallel else np.abs(z) / fl
        return Q + (lift * fp)[:, None] * camera.to_viewer(Q)

    # (pieces, colour, width) per actor: hidden dashes first, then the visible lines
    groups = {}
    if hid is not None:
        for label, (w, a), X, Q, closed in _runs(_in_front(hid, camera), camera, width_of):
            if closed:
                X, Q = np.vstack([X, X[:1]]), np.vstack([Q, Q[:1]])
            col = 0.45 * _rgb(cols[label]) + 0.55 * bg
            key = (0, label, round(max(0.6 * w, 1.0), 2), round(a, 3))
            groups.setdefault(key, (col, []))[1].extend(_dashes(X, Q, d_on, d_off))
    shown = _in_front(lines if vis is None else vis, camera)
    for label, (w, a), _, Q, closed in _runs(shown, camera, width_of):
        if closed:
            Q = np.vstack([Q, Q[:1]])
        key = (1, label, round(w, 2), round(a, 3))
        groups.setdefault(key, (_rgb(cols[label]), []))[1].append(Q)

    theme = pv.themes.DocumentTheme()
    theme.background = background
    p = pv.Plotter(off_screen=True, window_size=[camera.width, camera.height], lighting="none", theme=theme)
    path = Path(path)
    try:
        p.ren_win.SetMultiSamples(0)
        p.set_background(background)
        if surface is not None:
            faces = np.hstack([np.full((mesh.n_faces, 1), 3, dtype=np.int64), mesh.F]).ravel()
            surf = pv.PolyData(np.asarray(mesh.V, dtype=np.float64), faces)
            if surface == "shaded":
                p.add_light(pv.Light(light_type="headlight", intensity=1.0))
                p.add_mesh(
                    surf, color=MESH_COLOR, smooth_shading=True, ambient=0.3, diffuse=0.7, specular=0.0
                )
            else:
                p.add_mesh(surf, color="white", lighting=False)
        overlay = None
        if hidden != "depth":
            overlay = vtkRenderer()
            overlay.SetLayer(1)
            overlay.InteractiveOff()
            p.ren_win.SetNumberOfLayers(2)
            p.ren_win.AddRenderer(overlay)
        for (_, _, w, alpha), (col, pieces) in sorted(groups.items(), key=lambda kv: kv[0]):
            pieces = [q for q in pieces if len(q) >= 2]
            if not pieces:
                continue
            if hidden == "depth":
                pieces = [lifted(q) for q in pieces]
            poly = _polydata(pv, pieces)
            if overlay is None:
                p.add_mesh(poly, color=col, line_width=w, opacity=alpha, lighting=False)
            else:
                mapper = vtkPolyDataMapper()
                mapper.SetInputData(poly)
                actor = vtkActor()
                actor.SetMapper(mapper)
                prop = actor.GetProperty()
                prop.SetColor(*col)
                prop.SetLineWidth(w)
                prop.SetOpacity(alpha)
                prop.LightingOff()
                overlay.AddActor(actor)
        camera.apply(p)
        # the clipping range must hold the surface and every line, also without a surface
        allp = [np.asarray(mesh.V)] + [q for _, pieces in groups.values() for q in pieces]
        allp = np.vstack(allp)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        p.renderer.ResetCameraClippingRange(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])
        if overlay is not None:
            overlay.SetActiveCamera(p.renderer.GetActiveCamera())
        path.parent.mkdir(parents=True, exist_ok=True)
        p.screenshot(str(path))
    finally:
        p.close()
    return path
