"""Figures for reports (matplotlib, Agg): convergence, the K'/K0-vs-distance trade-off, Table 1 vs. the paper.

The three plotting functions share one figure helper (size check, title, provenance line, PNG writer), so
they live together. Figures are built with :class:`matplotlib.figure.Figure` on an Agg canvas: no pyplot,
no global backend switch, nothing left open, and the same output with or without a display. Each figure is
at most 8 inches wide (``size`` is checked) and carries a ``caption``: pass the study, parameters and seed
that made it (see :func:`meshlines.reports.write_report`, which does).
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._rows import get_field, method_name, method_of, to_float

if TYPE_CHECKING:
    from os import PathLike

    from .table import Table

__all__ = ["plot_convergence", "plot_pareto", "plot_table1"]

#: The paper's colours: initial curve red, smoothed green, spline blue.
PAPER_COLORS = {"initial": "#d62728", "smoothed": "#2ca02c", "spline": "#1f77b4"}
_CYCLE = ("#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
MAX_WIDTH_IN = 8.0


def _mpl():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as e:
        raise ImportError(
            "meshlines.reports plots need matplotlib: install the 'plot' extra "
            "(pip install 'meshlines[plot]')"
        ) from e
    return Figure, FigureCanvasAgg


def _check_size(size, dpi):
    try:
        w, h = (float(v) for v in size)
    except (TypeError, ValueError) as e:
        raise ValueError(f"size: expected (width, height) in inches, got {size!r}") from e
    if not (0 < w <= MAX_WIDTH_IN) or not (0 < h <= 3 * MAX_WIDTH_IN):
        raise ValueError(
            f"size: width must lie in (0, {MAX_WIDTH_IN:g}] inches and height be positive, got {size!r}"
        )
    if isinstance(dpi, bool) or not isinstance(dpi, (int, float)) or not 20 <= dpi <= 600:
        raise ValueError(f"dpi: must lie in [20, 600], got {dpi!r}")
    return w, h


def _figure(size, dpi, title, caption):
    """A constrained-layout figure with a title and a wrapped provenance line at the bottom."""
    Figure, FigureCanvasAgg = _mpl()
    w, h = _check_size(size, dpi)
    fig = Figure(figsize=(w, h), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    if title:
        fig.suptitle(title, fontsize=11)
    bottom = 0.0
    if caption:
        wrapped = textwrap.fill(str(caption), width=max(40, int(w * 17)))
        n_lines = wrapped.count("\n") + 1
        fig.text(0.01, 0.005, wrapped, fontsize=7, color="#444444", ha="left", va="bottom")
        bottom = min(0.4, (n_lines * 0.13 + 0.08) / h)
    fig.get_layout_engine().set(rect=(0.0, bottom, 1.0, 1.0 - bottom))
    return fig


def _save(fig, path, dpi):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, format="png", facecolor="white")
    return path


#: Colours of the known methods: the paper's green (smoothed) and blue (spline); the other baselines get
#: colours that are neither.
METHOD_COLORS = {
    "lawonn2014": PAPER_COLORS["smoothed"],
    "bspline_matched": "#08306b",
    "bspline_matched_mean": "#6baed6",
    "bspline_lscm": PAPER_COLORS["spline"],
    "manifold_spline": "#9467bd",
    "laplacian": "#ff7f0e",
    "edgeflip_geodesic": "#7f7f7f",
}
_OTHER = ("#8c564b", "#e377c2", "#bcbd22", "#17becf", "#7f7f7f")


def _color_for(name, i):
    low = name.lower()
    if low in METHOD_COLORS:
        return METHOD_COLORS[low]
    if "spline" in low:
        return PAPER_COLORS["spline"]
    if low.startswith("lawonn"):
        return PAPER_COLORS["smoothed"]
    return _OTHER[i % len(_OTHER)]


def _place_labels(fig, ax, points, texts, *, fontsize=6):
    """Annotate ``points`` with ``texts`` so the labels neither overlap each other nor the points: each label
    takes the first of 16 offsets (growing rings around its point) whose box is free, else is left out and
    its text returned (for a key under the plot)."""
    renderer = fig.canvas.get_renderer()
    fig.canvas.draw()
    placed, left_out = [], []
    trans = ax.transData
    marks = [trans.transform(p) for p in points]
    offsets = [(dx * r, dy * r) for r in (5, 11, 18) for dx, dy in
               ((1, 1), (1, -1), (-1, 1), (-1, -1), (1.4, 0), (-1.4, 0))]  # fmt: skip
    for (x, y), text in zip(points, texts, strict=True):
        done = False
        for dx, dy in offsets:
            far = abs(dx) > 6 or abs(dy) > 6
            ann = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=fontsize,
                              color="#333333", ha="left" if dx >= 0 else "right",
                              va="bottom" if dy >= 0 else "top",
                              arrowprops={"arrowstyle": "-", "lw": 0.4, "color": "#999"} if far else None)  # fmt: skip
            bb = ann.get_window_extent(renderer).expanded(1.05, 1.1)
            clash = any(bb.overlaps(o) for o in placed) or any(bb.contains(mx, my) for mx, my in marks)
            if not clash and ax.bbox.contains(bb.x0, bb.y0) and ax.bbox.contains(bb.x1, bb.y1):
                placed.append(bb)
                done = True
                break
            ann.remove()
        if not done:
            left_out.append(text)
    return left_out


# ------------------------------------------------------------------------------------------------------------
def _history_of(run):
    hist = getattr(run, "history", run)
    if not isinstance(hist, (list, tuple)) or not hist:
        raise ValueError(
            f"histories: expected a non-empty list of per-iteration dicts, got {type(hist).__name__}"
        )
    if not all(isinstance(h, dict) and "K" in h for h in hist):
        raise ValueError("histories: each history entry must be a dict with at least 'K' (and 'iteration')")
    return hist


def _relative_curve(hist):
    hist = sorted(hist, key=lambda h: h.get("iteration", 0))
    it = np.array([float(h.get("iteration", i)) for i, h in enumerate(hist)])
    K = np.array([to_float(h["K"]) for h in hist])
    K0 = K[0]
    if not (math.isfinite(K0) and K0 >= 0):
        raise ValueError(
            f"histories: the initial K (iteration {it[0]:g}) must be finite and >= 0, got {K0!r}"
        )
    if K0 == 0:  # an initial curve that is already geodesic: K/K0 is undefined, the run is left out
        return None
    return it, K / K0


def _runs(value):
    """A label's runs: one history, a result object, or a list of either."""
    if hasattr(value, "history"):
        return [value.history]
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], dict):
        return [list(value)]
    return [getattr(v, "history", v) for v in value]


def plot_convergence(
    histories: dict[str, Any],
    path: str | PathLike[str],
    *,
    caption: str = "",
    title: str = "Convergence of K/K0",
    targets: dict[str, float] | None = None,
    size: tuple[float, float] = (8.0, 4.5),
    dpi: int = 100,
    log: bool = False,
) -> Path:
    """K/K0 per iteration, one line per configuration.

    Parameters
    ----------
    histories : dict
        ``{label: runs}`` where ``runs`` is one history (a list of dicts with ``iteration`` and ``K``, as in
        ``SmoothingResult.history``, entry 0 being the initial curve), a result object with ``.history``, or
        a list of either (several surfaces of one configuration). A list instead of a dict labels the runs
        ``run 1``, ``run 2`` ...
    path : str or os.PathLike
        PNG file to write.
    caption : str, optional
        Provenance printed under the plot (study, parameters, seed).
    title : str, optional
    targets : dict, optional
        ``{label: t}`` draws the target ratio t of a configuration as a dashed line.
    size : (float, float), optional
        Figure size in inches, width ≤ 8. The PNG has ``size × dpi`` pixels.
    dpi : int, optional
    log : bool, optional
        Logarithmic y axis.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    With several runs per label, each run is extended with its last value up to the longest run (a run that
    stopped early keeps its curve), the mean is drawn as a line and the range between the smallest and largest
    run as a band. §3.1 of ``docs/method.md``: convergence means reaching K'/K0 ≈ t.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> h = [{"iteration": 0, "K": 10.0}, {"iteration": 1, "K": 6.0}, {"iteration": 2, "K": 5.0}]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = plot_convergence({"t=0.5": h}, pathlib.Path(d) / "c.png", caption="study demo · seed 0",
    ...                          targets={"t=0.5": 0.5}, size=(4, 3), dpi=50)
    ...     p.stat().st_size > 0
    True
    """
    if not isinstance(histories, dict):
        histories = {f"run {i + 1}": h for i, h in enumerate(histories)}
    if not histories:
        raise ValueError("histories: nothing to plot (empty)")
    curves_of, n_zero = {}, 0
    for label, value in histories.items():
        curves = [_relative_curve(_history_of(h)) for h in _runs(value)]
        n_zero += sum(c is None for c in curves)
        curves_of[label] = [c for c in curves if c is not None]
    if n_zero:  # said under the plot: K/K0 is undefined for a curve that is already geodesic
        left = f"{n_zero} run(s) with K0 = 0 (initial curve already geodesic) left out"
        caption = f"{caption} · {left}" if caption else left
    fig = _figure(size, dpi, title, caption)
    ax = fig.add_subplot()
    for i, (label, curves) in enumerate(curves_of.items()):
        color = _CYCLE[i % len(_CYCLE)]
        if not curves:
            continue
        if len(curves) == 1:
            it, y = curves[0]
            ax.plot(it, y, "-o", color=color, ms=3, lw=1.6, label=str(label))
        else:
            n = max(len(y) for _, y in curves)
            it = max(curves, key=lambda c: len(c[1]))[0]
            Y = np.vstack([np.concatenate([y, np.full(n - len(y), y[-1])]) for _, y in curves])
            ax.fill_between(it, Y.min(axis=0), Y.max(axis=0), color=color, alpha=0.18, lw=0)
            ax.plot(it, Y.mean(axis=0), "-", color=color, lw=1.8, label=f"{label} (mean of {len(curves)})")
        if targets and label in targets:
            ax.axhline(float(targets[label]), color=color, ls="--", lw=1.0, alpha=0.8)
    ax.set_xlabel("iteration")
    ax.set_ylabel("K / K0")
    if log:
        ax.set_yscale("log")
    else:
        ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    if any(curves_of.values()):
        ax.legend(fontsize=8, loc="upper right")
    return _save(fig, path, dpi)


# ------------------------------------------------------------------------------------------------------------
def _ratio_value(row, y):
    v = to_float(get_field(row, y, None))
    if not math.isfinite(v) and y == "ratio":
        K, K0 = to_float(get_field(row, "K", None)), to_float(get_field(row, "K0", None))
        v = K / K0 if math.isfinite(K0) and K0 > 0 else math.nan
    return v


def _pareto_front(points):
    """Indices of points not dominated by another (smaller or equal in both, smaller in one)."""
    idx = []
    for i, (xi, yi) in enumerate(points):
        dominated = any(
            (xj <= xi and yj <= yi) and (xj < xi or yj < yi) for j, (xj, yj) in enumerate(points) if j != i
        )
        if not dominated:
            idx.append(i)
    return sorted(idx, key=lambda i: points[i][0])


def plot_pareto(
    rows: Iterable[dict[str, Any]],
    path: str | PathLike[str],
    *,
    x: str = "hausdorff",
    y: str = "ratio",
    caption: str = "",
    title: str = "Smoothness vs. closeness",
    confidence: float = 0.95,
    size: tuple[float, float] = (8.0, 5.0),
    dpi: int = 100,
    show_trials: bool = True,
    by: Callable[[dict[str, Any]], str] | None = None,
    color_by: Callable[[dict[str, Any]], str] | None = None,
    front: bool = True,
) -> Path:
    """K'/K0 against the Hausdorff distance to the initial curve, one point per method configuration.

    Parameters
    ----------
    rows : iterable of dict
        Tidy result rows; rows whose ``status`` is not ``"ok"`` are left out.
    path : str or os.PathLike
        PNG file to write.
    x, y : str, optional
        Field specs of the two axes (default ``hausdorff`` and ``ratio``; a missing ratio is K/K0).
    caption : str, optional
        Provenance printed under the plot.
    title : str, optional
    confidence : float, optional
        Coverage of the error bars (t-intervals of the means).
    size : (float, float), optional
        Inches, width ≤ 8.
    dpi : int, optional
    show_trials : bool, optional
        Draw every trial as a faint dot behind the means.
    by : callable, optional
        ``by(row) -> str`` names the point a row belongs to (default: the method config id).
    color_by : callable, optional
        ``color_by(row) -> str`` names the legend entry and colour of a row (default: the method name).
    front : bool, optional
        Join the Pareto front of the configuration means (meaningful when all points share one dataset).

    Returns
    -------
    pathlib.Path

    Notes
    -----
    This is the comparison of the smoothing method with the spline baseline (``docs/method.md`` §5.2
    step 8): lower is smoother, further left is closer to the initial curve. Configurations that no other
    configuration beats on both axes (the Pareto front of the means) are joined by a dashed line. Colours:
    ``lawonn2014`` green, spline baselines blue, others from a fixed cycle.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> rows = [{"method_id": f"lawonn2014[t={t}]", "ratio": t + 0.05 * r, "hausdorff": 0.03 - 0.05 * t}
    ...         for t in (0.5, 0.1) for r in range(3)]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     plot_pareto(rows, pathlib.Path(d) / "p.png", size=(4, 3), dpi=50).name
    'p.png'
    """
    from .tables import _mean_ci

    confidence = float(confidence)
    groups: dict[Any, Any] = {}
    for row in rows:
        st = row.get("status")
        if st not in (None, "", "ok"):
            continue
        cfg = by(row) if by is not None else (method_of(row) or "(unnamed)")
        xv, yv = to_float(get_field(row, x, None)), _ratio_value(row, y)
        if math.isfinite(xv) and math.isfinite(yv):
            legend = color_by(row) if color_by is not None else (method_name(row) or cfg)
            groups.setdefault(cfg, []).append((xv, yv, str(legend), method_name(row)))
    if not groups:
        raise ValueError(f"rows: no row has finite {x!r} and {y!r} values to plot")
    fig = _figure(size, dpi, title, caption)
    ax = fig.add_subplot()
    names = sorted({g[0][2] for g in groups.values()})
    if color_by is None or all(n.lower() in METHOD_COLORS for n in names):
        colors = {n: _color_for(n, i) for i, n in enumerate(names)}
    else:
        colors = {n: _CYCLE[i % len(_CYCLE)] for i, n in enumerate(names)}
    means, labelled, texts = [], set(), []
    for cfg in sorted(groups):
        pts = np.array([(a, b) for a, b, _, _ in groups[cfg]])
        name, mname = groups[cfg][0][2], groups[cfg][0][3]
        c = colors[name]
        if show_trials:
            ax.scatter(pts[:, 0], pts[:, 1], s=8, color=c, alpha=0.25, lw=0)
        mx, _, _, xlo, xhi = _mean_ci(pts[:, 0], confidence)
        my, _, _, ylo, yhi = _mean_ci(pts[:, 1], confidence)
        xerr = [[mx - xlo], [xhi - mx]] if math.isfinite(xlo) else None
        yerr = [[my - ylo], [yhi - my]] if math.isfinite(ylo) else None
        ax.errorbar(
            [mx],
            [my],
            xerr=xerr,
            yerr=yerr,
            fmt="o",
            color=c,
            ms=5,
            capsize=2,
            lw=1,
            label=name if name not in labelled else None,
        )
        labelled.add(name)
        short = cfg.replace(name, "").replace(mname, "").replace("[", "").replace("]", "").strip(" :") or cfg
        texts.append(short)
        means.append((mx, my))
    idx = _pareto_front(means) if front else []
    if len(idx) > 1:
        fx, fy = zip(*(means[i] for i in idx), strict=True)
        ax.plot(fx, fy, "--", color="#555555", lw=0.9, label="Pareto front")
    ax.set_xlabel("Hausdorff distance to the initial curve" if x == "hausdorff" else x)
    ax.set_ylabel("K' / K0" if y == "ratio" else y)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    # drop the parameters all configurations of a method share (they are in the caption), keep what varies
    by_method: dict[Any, Any] = {}
    for cfg, text in zip(sorted(groups), texts, strict=True):
        by_method.setdefault(groups[cfg][0][2], []).append(text)
    common = {m: set.intersection(*(set(t.split(",")) for t in ts)) if len(ts) > 1 else set()
              for m, ts in by_method.items()}  # fmt: skip
    texts = [",".join(tok for tok in text.split(",") if tok not in common[groups[cfg][0][2]]) or text
             for cfg, text in zip(sorted(groups), texts, strict=True)]  # fmt: skip
    left_out = _place_labels(fig, ax, means, texts)
    if left_out:
        ax.text(0.99, 0.01, "unlabelled (crowded): " + ", ".join(left_out), transform=ax.transAxes,
                fontsize=5.5, ha="right", va="bottom", color="#555555", wrap=True)  # fmt: skip
    return _save(fig, path, dpi)


# ------------------------------------------------------------------------------------------------------------
_T1_PANELS = (
    ("kappa_before", "κ_g (rad)"),
    ("kappa_after", "κ_g' (rad)"),
    ("ratio", "κ_g'/κ_g"),
    ("ratio_per_surface", "mean of per-surface K'/K0\n(×: the paper's one κ_g'/κ_g)"),
    ("hausdorff_x100", "d·10²"),
    ("hausdorff_percent", "d %"),
)


def plot_table1(
    table: Table,
    path: str | PathLike[str],
    *,
    caption: str = "",
    title: str = "Table 1: ours (95 % CI) vs. the paper",
    size: tuple[float, float] = (8.0, 8.0),
    dpi: int = 100,
) -> Path:
    """Our Table 1 estimates with interval error bars beside the paper's values, one panel per column.

    Parameters
    ----------
    table : Table
        The output of :func:`~meshlines.reports.table1_comparison`.
    path : str or os.PathLike
        PNG file to write.
    caption : str, optional
        Provenance printed under the plot.
    title : str, optional
    size : (float, float), optional
        Inches, width ≤ 8.
    dpi : int, optional

    Returns
    -------
    pathlib.Path

    Notes
    -----
    The x axis is the paper's row number (1-15; dotted lines separate the (n, δ, noise) groups). Green
    circles with bars are ours, black crosses the paper's values; a red ring marks a paper value outside
    our interval (the table's ``*_outside`` flags).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from meshlines.reports import table1_comparison
    >>> rows = [{"method_id": f"lawonn2014[iterations=20,t={t}]", "delta": 0.25, "repetition": r,
    ...          "K0": 13.4 + 0.1 * r, "K": 6.5 * (t + 0.1), "hausdorff": 0.01 + 0.001 * r}
    ...         for t in (0.5, 0.1, 0.0) for r in range(3)]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     plot_table1(table1_comparison(rows), pathlib.Path(d) / "t1.png", size=(6, 6), dpi=40).suffix
    '.png'
    """
    needed = [f"{m}{s}" for m, _ in _T1_PANELS for s in ("", "_ci_low", "_ci_high", "_paper", "_outside")]
    missing = [c for c in needed if c not in table.columns]
    if missing:
        raise ValueError(f"table: not a Table 1 comparison, columns {missing[:4]} ... are missing")
    fig = _figure(size, dpi, title, caption)
    axes = fig.subplots(3, 2, sharex=True)
    rows = table.rows
    xs = np.array([float(r["row"]) for r in rows])
    boundaries = [i + 0.5 for i in range(1, len(rows)) if _group_of(rows[i]) != _group_of(rows[i - 1])]
    for ax, (m, label) in zip(axes.ravel(), _T1_PANELS, strict=True):
        y = np.array([to_float(r[m]) for r in rows])
        lo = np.array([to_float(r[f"{m}_ci_low"]) for r in rows])
        hi = np.array([to_float(r[f"{m}_ci_high"]) for r in rows])
        pv = np.array([to_float(r[f"{m}_paper"]) for r in rows])
        flag = np.array([bool(r[f"{m}_outside"]) for r in rows])
        err = np.vstack([np.where(np.isfinite(lo), y - lo, 0.0), np.where(np.isfinite(hi), hi - y, 0.0)])
        ok = np.isfinite(y)
        ax.errorbar(
            xs[ok] - 0.12,
            y[ok],
            yerr=err[:, ok],
            fmt="o",
            ms=3.5,
            color=PAPER_COLORS["smoothed"],
            capsize=2,
            lw=1,
            label="ours",
        )
        ax.plot(xs + 0.12, pv, "x", color="black", ms=4.5, label="paper")
        if flag.any():
            ax.plot(
                xs[flag] + 0.12,
                pv[flag],
                "o",
                mfc="none",
                mec=PAPER_COLORS["initial"],
                ms=8,
                mew=1.2,
                label="paper outside CI",
            )
        for b in boundaries:
            ax.axvline(b, color="#999999", lw=0.6, ls=":")
        ax.set_ylabel(label, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, axis="y", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xticks(xs)
        ax.set_xlabel("Table 1 row", fontsize=8)
    handles, labels = [], []
    for ax in axes.ravel():
        for hnd, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(hnd)
                labels.append(lab)
    axes[0, 0].legend(handles, labels, fontsize=7, loc="best")
    return _save(fig, path, dpi)


def _group_of(row):
    return (row.get("iterations"), row.get("delta"), row.get("parametric_noise"), row.get("geometric_noise"))
