"""The grid of report panels: notes under the cells stay clear of the caption and of the next row."""

import numpy as np
import pytest


def test_notes_under_the_last_row_do_not_overlap_the_caption(tmp_path, monkeypatch):
    mpl = pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from meshlines.reports.panels import compose_grid

    img = tmp_path / "cell.png"
    mpl.image.imsave(img, np.full((64, 64, 3), 0.5))
    # the shape of the real-scan gallery: 15 methods × 10 columns of 256-pixel cells, a two-line caption
    rows, cols = [f"method\n{i}" for i in range(15)], [f"mesh {j}" for j in range(10)]
    cells = {(r, c): img for r in rows for c in cols}
    notes = {k: "1,234 seg." for k in cells}
    figs = []
    real_savefig = Figure.savefig

    def spy(self, *a, **k):
        figs.append(self)
        return real_savefig(self, *a, **k)

    monkeypatch.setattr(Figure, "savefig", spy)
    caption = "a caption long enough to wrap over two lines of the figure: " * 4
    compose_grid(cells, rows, cols, tmp_path / "grid.png", cell_size=(256, 256), caption=caption, notes=notes)
    fig = figs[0]
    r = fig.canvas.get_renderer()
    cap = next(t for t in fig.texts if t.get_text().startswith("a caption"))
    cap_top = cap.get_window_extent(r).y1
    labels = [ax.xaxis.label for ax in fig.axes if ax.xaxis.label.get_text()]
    assert len(labels) == len(cells)
    lowest = min(lab.get_window_extent(r).y0 for lab in labels)
    assert lowest > cap_top  # every note lies above the caption
    # and each row's notes lie above the images of the row below
    axes = [ax for ax in fig.axes if ax.xaxis.label.get_text()]
    tops = sorted({round(ax.get_window_extent(r).y1, 3) for ax in axes}, reverse=True)
    assert len(tops) == len(rows)
    for ax in axes:
        below = [t for t in tops if t < ax.get_window_extent(r).y0 - 1e-6]
        if below:
            assert ax.xaxis.label.get_window_extent(r).y0 > below[0]
