"""meshlines draw --no-window, meshlines cut and meshlines gallery on generated data."""

import json

import pytest

from meshlines import Mesh, SurfaceCurve
from meshlines.cli import main
from meshlines.geometry import total_geodesic_curvature
from meshlines.initial_curves import dijkstra_curve, plane_cut_curve
from meshlines.io import read_mesh, write_mesh
from meshlines.testing import icosphere, torus


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("drawcli")
    m = icosphere(3)
    write_mesh(d / "s.off", m.V, m.F)
    plane_cut_curve(m, (0, 0, 0.3), (0, 0, 1)).to_json(d / "lat.json")
    dijkstra_curve(m, [0, 40, 200]).to_json(d / "open.json")
    return d, m


def test_cut_writes_two_parts_whose_areas_sum_to_the_mesh(files, capsys):
    d, m = files
    a, b = d / "a.ply", d / "b.ply"
    assert main(["cut", str(d / "s.off"), str(d / "lat.json"), "--out", str(a), str(b), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    parts = [Mesh(*read_mesh(p)) for p in (a, b)]
    total = sum(p.face_areas.sum() for p in parts)
    assert total == pytest.approx(m.face_areas.sum(), rel=1e-9)
    assert [p["faces"] for p in summary["parts"]] == [p.n_faces for p in parts]
    assert all(len(p.boundary_loops) == 1 for p in parts)


def test_cut_reports_a_curve_that_does_not_separate(tmp_path, capsys):
    t = torus(16, 8)
    write_mesh(tmp_path / "t.off", t.V, t.F)
    dijkstra_curve(t, [0, 32, 64, 96], closed=True).to_json(tmp_path / "c.json")
    rc = main(["cut", str(tmp_path / "t.off"), str(tmp_path / "c.json"), "--out", "x.ply", "y.ply"])
    assert rc == 2 and "separate" in capsys.readouterr().err


def test_draw_without_window_saves_curves_parameters_and_screenshot(files, tmp_path):
    pytest.importorskip("pyvista")
    d, m = files
    out = tmp_path / "drawn"
    rc = main(
        ["draw", str(d / "s.off"), "--vertices", "0,40,200", "-t", "0.3", "--no-window", "--out", str(out)]
    )
    assert rc == 0
    state = json.loads((out / "curve_params.json").read_text())
    assert state["picks"] == [0, 40, 200] and state["params"]["t"] == 0.3
    init = SurfaceCurve.from_json(m, out / "curve_initial.json")
    assert init.points == dijkstra_curve(m, [0, 40, 200]).points
    smoothed = SurfaceCurve.from_json(m, out / "curve_smoothed.json")
    assert total_geodesic_curvature(smoothed) < total_geodesic_curvature(init)
    mpl_image = pytest.importorskip("matplotlib.image")
    img = mpl_image.imread(out / "curve_screenshot.png")
    assert img.shape[:2] == (768, 1024)


def test_draw_straighten_option_is_passed_to_the_smoothing(files, tmp_path):
    """``meshlines draw --straighten sleeve``: the saved smoothed curve is the one smooth_curve gives with
    that option, and the option is recorded with the parameters."""
    pytest.importorskip("pyvista")
    from meshlines.methods import smooth_curve

    d, m = files
    out = tmp_path / "drawn"
    argv = ["draw", str(d / "s.off"), "--vertices", "0,200", "-t", "0", "--tau", "0", "-k", "6"]
    assert main([*argv, "--straighten", "sleeve", "--no-window", "--out", str(out)]) == 0
    state = json.loads((out / "curve_params.json").read_text())
    assert state["smooth_options"] == {"straighten": "sleeve"}
    smoothed = SurfaceCurve.from_json(m, out / "curve_smoothed.json")
    ref = smooth_curve(m, dijkstra_curve(m, [0, 200]), t=0.0, tau=0.0, rings=6, straighten="sleeve")
    assert smoothed.points == ref.curve.points


def test_draw_no_window_needs_a_curve(files, capsys):
    d, _ = files
    assert main(["draw", str(d / "s.off"), "--no-window"]) == 2
    assert "--vertices" in capsys.readouterr().err


def test_gallery_renders_the_grid_and_records_the_runs(files, tmp_path):
    pytest.importorskip("pyvista")
    pytest.importorskip("matplotlib")
    d, m = files
    out = tmp_path / "g"
    rc = main(
        [
            "gallery",
            str(d / "s.off"),
            str(d / "open.json"),
            "--t",
            "0.5,0",
            "--n",
            "5,20",
            "--out",
            str(out),
            "--cell",
            "160,120",
        ]
    )
    assert rc == 0
    rows = json.loads((out / "gallery.json").read_text())
    assert [(r["t"], r["n"]) for r in rows] == [(0.5, 5), (0.5, 20), (0.0, 5), (0.0, 20)]
    # more iterations or a smaller t never give a larger K on the same initial curve
    K = {(r["t"], r["n"]): r["K"] for r in rows}
    assert K[(0.0, 20)] <= K[(0.5, 20)] + 1e-12 and K[(0.0, 20)] <= K[(0.0, 5)] + 1e-12
    assert (out / "gallery.png").exists() and (out / "gallery.html").exists()
    assert len(list((out / "gallery_cells").glob("*.png"))) == 4


def test_draw_without_a_display_says_so_instead_of_returning_silently(files, capsys, monkeypatch):
    import sys

    if not sys.platform.startswith("linux"):
        pytest.skip("the display check applies on Linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    d, _ = files
    assert main(["draw", str(d / "s.off"), "--vertices", "0,40,200"]) == 2
    assert "--no-window" in capsys.readouterr().err
