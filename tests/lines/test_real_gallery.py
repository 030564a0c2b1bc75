"""The real-scan gallery of the feature-lines report: cells per method and mesh × view, "no lines" on empty
cells, a colour legend; run on a stand-in mesh in a temporary mesh folder."""

import numpy as np
import pytest

from meshlines.io import write_mesh
from meshlines.testing import icosphere


def test_real_scan_gallery_marks_empty_cells_and_counts_segments(tmp_path, monkeypatch):
    pytest.importorskip("pyvista")
    monkeypatch.setenv("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    from meshlines.reports.lines_report import real_scan_gallery

    m = icosphere(3)
    write_mesh(tmp_path / "cow.off", m.V, m.F)  # a sphere where the cow would be: no creases
    out = tmp_path / "fig" / "gallery.png"
    counts = real_scan_gallery(
        out, meshes=("cow", "bunny"), methods=("contours", "crease_lines"), root=tmp_path, cell_size=(96, 96)
    )
    assert set(counts) == {
        (m_, f"cow {k}") for m_ in ("contours", "crease_lines") for k in (1, 2)
    }  # no bunny
    assert all(counts[("crease_lines", f"cow {k}")] == 0 for k in (1, 2))
    assert all(counts[("contours", f"cow {k}")] > 20 for k in (1, 2))
    assert out.is_file() and len(list((tmp_path / "fig" / "gallery_cells").glob("*.png"))) == 4
    import matplotlib.image as mpimg

    empty = mpimg.imread(tmp_path / "fig" / "gallery_cells" / "crease_lines__cow_1.png")
    red = (empty[..., 0] > 0.6) & (empty[..., 1] < 0.35) & (empty[..., 2] < 0.35)
    assert red.sum() > 20  # the red "no lines" stamp
    assert real_scan_gallery(tmp_path / "none.png", meshes=("brain",), root=tmp_path) is None
    assert np.isfinite(mpimg.imread(out)).all()
