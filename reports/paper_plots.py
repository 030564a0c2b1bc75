"""Figures of the paper-experiment reports: per-iteration histories in panels, and means by category.

Both build on the figure helper of :mod:`meshlines.reports.plots` (Agg canvas, at most 8 inches wide, a
provenance caption under the plot), so they look like the other report figures.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._rows import to_float
from .plots import _CYCLE, _figure, _save

if TYPE_CHECKING:
    from os import PathLike

    from .table import Table

__all__ = ["plot_histories", "plot_category_means"]


def _as_runs(value):
    """A line's runs: one sequence of numbers or a list of such sequences."""
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], (list, tuple, np.ndarray)):
        return [np.asarray(v, dtype=float) for v in value if len(v)]
    return [np.asarray(value, dtype=float)] if len(value) else []


def plot_histories(
    series: dict[str, Any],
    path: str | PathLike[str],
    *,
    caption: str = "",
    title: str = "",
    ylabel: str = "K / K0",
    xlabel: str = "iteration",
    styles: dict[str, Any] | None = None,
    targets: dict[str, float] | None = None,
    ncols: int | None = None,
    size: tuple[float, float] | None = None,
    dpi: int = 100,
    ylim: tuple[float, float] | None = None,
    share_y: bool = True,
    end_labels: dict[str, Any] | None = None,
) -> Path:
    """Per-iteration values in a grid of panels, one line per configuration.

    Parameters
    ----------
    series : dict
        ``{panel title: {line label: values}}``; ``values`` is one sequence (entry i after iteration i) or a
        list of sequences (several runs of one configuration: the mean is drawn, with the min-max band; a
        run that stopped early keeps its last value).
    path : str or os.PathLike
        PNG to write.
    caption : str, optional
        Provenance (study, parameters, seed) printed under the plot.
    title, ylabel, xlabel : str, optional
    styles : dict, optional
        ``{line label: matplotlib keywords}`` (``color``, ``ls``, ``marker`` ...); default: a colour cycle.
    targets : dict, optional
        ``{line label: y}`` drawn as a dotted horizontal line in the line's colour (e.g. the target t).
    ncols : int, optional
        Panels per row (default: all in one row, at most 3).
    size : (float, float), optional
        Inches (width ≤ 8); default from the number of panels.
    dpi : int, optional
    ylim : (float, float), optional
    share_y : bool, optional
    end_labels : dict, optional
        ``{line label: text}`` written at the end of that line (moved apart vertically so they do not
        overlap); these lines are left out of the legend.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> s = {"original": {"t=0.5": [1.0, 0.7, 0.55], "t=0": [1.0, 0.5, 0.2, 0.1]}}
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = plot_histories(s, pathlib.Path(d) / "h.png", caption="study demo · seed 0",
    ...                        targets={"t=0.5": 0.5, "t=0": 0.0}, size=(4, 3), dpi=50)
    ...     p.stat().st_size > 0
    True
    """
    if not isinstance(series, dict) or not series:
        raise ValueError("series: expected a non-empty dict {panel: {line: values}}")
    n_panels = len(series)
    ncols = ncols or min(n_panels, 3)
    nrows = math.ceil(n_panels / ncols)
    if size is None:
        size = (8.0, min(24.0, 1.2 + 2.6 * nrows))
    fig = _figure(size, dpi, title, caption)
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharey=share_y, squeeze=False)).ravel()
    styles = styles or {}
    targets = targets or {}
    labels_seen = {}
    colours: dict[Any, Any] = {}
    end_labels = end_labels or {}
    for ax, (panel, lines) in zip(axes, series.items(), strict=False):
        ends = []
        for label, value in lines.items():
            runs = _as_runs(value)
            if not runs:
                continue
            st = dict(styles.get(label, {}))
            if "color" not in st:
                st["color"] = colours.setdefault(label, _CYCLE[len(colours) % len(_CYCLE)])
            st.setdefault("lw", 1.4)
            n = max(len(r) for r in runs)
            Y = np.vstack([np.concatenate([r, np.full(n - len(r), r[-1])]) for r in runs])
            x = np.arange(n)
            if len(runs) > 1:
                ax.fill_between(
                    x, np.nanmin(Y, axis=0), np.nanmax(Y, axis=0), color=st["color"], alpha=0.15, lw=0
                )
            mean = np.nanmean(Y, axis=0)
            in_legend = label not in labels_seen and label not in end_labels
            ax.plot(x, mean, label=str(label) if in_legend else None, **st)
            labels_seen[label] = True
            if label in end_labels:
                ends.append((float(mean[-1]), float(x[-1]), str(end_labels[label]), st["color"]))
            if label in targets and targets[label] is not None:
                ax.axhline(float(targets[label]), color=st["color"], ls=":", lw=0.9, alpha=0.8)
        if ends:
            _place_end_labels(ax, ends)
        ax.set_title(str(panel), fontsize=9)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if ylim is not None:
            ax.set_ylim(*ylim)
    for ax in axes[n_panels:]:
        ax.set_visible(False)
    for k in range(0, n_panels, ncols):
        axes[k].set_ylabel(ylabel, fontsize=8)
    handles, labels = [], []
    for ax in axes[:n_panels]:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if handles:
        axes[0].legend(handles, labels, fontsize=6.5, loc="best", ncol=2 if len(labels) > 6 else 1)
    return _save(fig, path, dpi)


def _place_end_labels(ax, ends, *, gap=0.07):
    """Write ``[(y, x, text, colour)]`` right of the line ends, at least ``gap`` of the y range apart."""
    lo, hi = ax.get_ylim()
    lo = min(lo, min(e[0] for e in ends))
    hi = max(hi, max(e[0] for e in ends))
    step = gap * (hi - lo or 1.0)
    placed = []
    for y, x, text, col in sorted(ends):
        yy = y if not placed or y >= placed[-1] + step else placed[-1] + step
        placed.append(yy)
        ax.annotate(text, (x, y), xytext=(x + 0.02 * (ax.get_xlim()[1] - ax.get_xlim()[0]), yy),
                    textcoords="data", fontsize=6, color=col, va="center",
                    arrowprops={"arrowstyle": "-", "color": col, "lw": 0.5})  # fmt: skip
    xl = ax.get_xlim()
    ax.set_xlim(xl[0], xl[1] + 0.18 * (xl[1] - xl[0]))


def plot_category_means(
    table: Table | list[dict[str, Any]],
    path: str | PathLike[str],
    *,
    category: str,
    metrics: list[str],
    hue: str | None = None,
    labels: dict[str, str] | None = None,
    references: dict[str, Any] | None = None,
    caption: str = "",
    title: str = "",
    size: tuple[float, float] | None = None,
    dpi: int = 100,
    order: list[Any] | None = None,
) -> Path:
    """Means with interval bars of several metrics by category (and hue), one panel per metric.

    Parameters
    ----------
    table : Table or list of dict
        Rows of :func:`~meshlines.reports.aggregate` (``<m>_mean``, ``<m>_ci_low``, ``<m>_ci_high``).
    path : str or os.PathLike
        PNG to write.
    category : str
        Column giving the x position: numeric values are plotted at their value (joined by lines), others
        as evenly spaced categories.
    metrics : list of str
        Metric names (their ``_mean`` columns must exist).
    hue : str, optional
        Column splitting the rows into series (colours), e.g. the dataset or the method.
    labels : dict, optional
        ``{metric: axis label}``.
    references : dict, optional
        ``{metric: {category value: y}}`` reference values drawn as black crosses (e.g. the target t).
    caption, title : str, optional
    size : (float, float), optional
        Inches (width ≤ 8).
    dpi : int, optional
    order : list, optional
        Category order (default: sorted numerically or by first appearance).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> rows = [{"t": t, "ratio_mean": t + 0.1, "ratio_ci_low": t, "ratio_ci_high": t + 0.2}
    ...         for t in (0.0, 0.1, 0.5)]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     plot_category_means(rows, pathlib.Path(d) / "c.png", category="t", metrics=["ratio"],
    ...                         references={"ratio": {0.0: 0.0, 0.1: 0.1, 0.5: 0.5}}, size=(4, 3),
    ...                         dpi=50).name
    'c.png'
    """
    rows = list(getattr(table, "rows", table))
    if not rows:
        raise ValueError("table: no rows to plot")
    metrics = [m for m in metrics if any(f"{m}_mean" in r for r in rows)]
    if not metrics:
        raise ValueError("metrics: none of the metrics has a _mean column in the table")
    labels = labels or {}
    references = references or {}
    cats = order or []
    if not cats:
        for r in rows:
            if r.get(category) not in cats:
                cats.append(r.get(category))
    numeric = all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in cats)
    if numeric and order is None:
        cats = sorted(cats)
    xpos = {c: (float(c) if numeric else float(i)) for i, c in enumerate(cats)}
    hues = []
    for r in rows:
        h = r.get(hue) if hue else ""
        if h not in hues:
            hues.append(h)
    if size is None:
        size = (8.0, min(24.0, 1.4 + 2.4 * len(metrics)))
    fig = _figure(size, dpi, title, caption)
    axes = np.atleast_1d(fig.subplots(len(metrics), 1, sharex=True, squeeze=False)).ravel()
    # numeric categories are drawn at their exact values (no sideways offsets that would suggest other t
    # values); series are told apart by colour, marker and line style. Text categories get small offsets.
    markers = ("o", "s", "^", "D", "v", "P", "X", "*")
    styles = ("-", "--", "-.", ":")
    width = 0.0 if numeric else 0.6
    for ax, m in zip(axes, metrics, strict=True):
        for k, h in enumerate(hues):
            sel = [r for r in rows if (r.get(hue) if hue else "") == h and r.get(category) in xpos]
            sel.sort(key=lambda r: xpos[r.get(category)])
            off = (k - (len(hues) - 1) / 2) * width / max(len(hues), 1)
            x = np.array([xpos[r.get(category)] + off for r in sel])
            y = np.array([to_float(r.get(f"{m}_mean")) for r in sel])
            lo = np.array([to_float(r.get(f"{m}_ci_low")) for r in sel])
            hi = np.array([to_float(r.get(f"{m}_ci_high")) for r in sel])
            err = np.vstack([np.where(np.isfinite(lo), y - lo, 0.0), np.where(np.isfinite(hi), hi - y, 0.0)])
            color = _CYCLE[k % len(_CYCLE)]
            ax.errorbar(
                x,
                y,
                yerr=err,
                fmt=markers[k % len(markers)] + (styles[(k // len(_CYCLE)) % len(styles)] if numeric else ""),
                color=color,
                ms=4,
                mfc="none" if k % 2 else color,
                capsize=2,
                lw=1,
                alpha=0.9,
                label=str(h) if hue else None,
            )
        ref = references.get(m) or {}
        if ref:
            rx = [xpos[c] for c in cats if c in ref]
            ry = [float(ref[c]) for c in cats if c in ref]
            ax.plot(rx, ry, "x", color="black", ms=6, label="target" if m == metrics[0] else None)
        ax.set_ylabel(labels.get(m, m), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel(category, fontsize=8)
    if numeric:
        axes[-1].set_xticks([xpos[c] for c in cats])
        axes[-1].set_xticklabels([f"{c:g}" for c in cats], fontsize=7)
    else:
        axes[-1].set_xticks([xpos[c] for c in cats])
        axes[-1].set_xticklabels(
            [str(c) for c in cats],
            rotation=30 if len(cats) > 4 else 0,
            fontsize=7,
            ha="right" if len(cats) > 4 else "center",
        )
    if hue or references:
        axes[0].legend(fontsize=6.5, loc="best", ncol=2 if len(hues) > 4 else 1)
    return _save(fig, path, dpi)
