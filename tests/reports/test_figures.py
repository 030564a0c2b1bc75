"""Figure options, fitted cameras, curves as line sets, vector drawings of curves and curve exports
(:mod:`meshlines.reports.figures`)."""

import numpy as np
import pytest

from meshlines import SurfaceCurve, SurfacePoint
from meshlines.camera import Camera
from meshlines.reports.figures import (
    FigureOptions,
    curves_lineset,
    export_curves,
    figure_options,
    fit_view,
    region_points,
    vector_drawing,
)
from meshlines.testing import icosphere


def _equator(mesh, z=0.0):
    """A closed curve of edge points where the sphere crosses the plane z (all on crossing edges, in order)."""
    from meshlines.lines import zero_crossings

    ls = zero_crossings(mesh, mesh.V[:, 2] - z, label="ring")
    (chain,) = ls.polylines()
    return SurfaceCurve(mesh, list(chain.points), closed=True)


def test_figure_options_validate_and_merge():
    o = figure_options({"camera": "iso", "width": 800, "height": 500, "formats": ["svg", "pdf"]}, dpi=300)
    assert o.size == (800, 500) and o.dpi == 300 and o.formats == ("png", "svg", "pdf") and o.camera == "iso"
    assert figure_options(None, transparent=True).transparent is True
    explicit = FigureOptions(camera={"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]})
    assert explicit.camera == [(0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    for bad, match in (
        ({"camera": "sideways"}, "camera"),
        ({"formats": ["gif"]}, "formats"),
        ({"dpi": 5}, "dpi"),
        ({"width": 10, "height": 10}, "size"),
        ({"colour": "red"}, "unknown key"),
    ):
        with pytest.raises(ValueError, match=match):
            figure_options(bad)


def test_study_report_table_is_checked_when_the_study_loads():
    from meshlines.studies import load_study

    base = {
        "name": "fig-options",
        "seed": 1,
        "datasets": [{"id": "g", "generator": "cubic_polynomial", "params": {"delta": 0.25, "n": 11}}],
        "methods": ["lawonn2014[t=0.5,tau=0.1,iterations=2]"],
    }
    study = load_study(dict(base, report={"figures": {"camera": "+z", "formats": ["svg"]}}))
    assert study.definition["report"]["figures"]["camera"] == "+z"
    with pytest.raises(ValueError, match="report"):
        load_study(dict(base, report={"figures": {"camera": "nowhere"}}))
    with pytest.raises(ValueError, match="report"):
        load_study(dict(base, report={"tables": {}}))


def test_curves_lineset_puts_each_segment_in_a_face_holding_both_points():
    m = icosphere(3)
    ring = _equator(m, 0.3)
    ls = curves_lineset(m, {"initial": ring})
    assert len(ls) == len(ring.points)  # a closed curve of k points has k segments
    assert ls.type_names == ("initial",)
    P = ring.positions
    got = ls.positions.reshape(-1, 3)
    # every segment end is a curve point, and consecutive points are joined
    d = np.linalg.norm(got[:, None, :] - P[None, :, :], axis=2).min(axis=1)
    assert d.max() < 1e-12
    F = np.asarray(m.F)
    for f, seg in zip(ls.faces, range(len(ls)), strict=True):
        s = ls.segment(seg)
        assert set(s.p.verts) | set(s.q.verts) <= set(F[f].tolist())


def test_vector_drawing_removes_the_hidden_curve(tmp_path):
    pytest.importorskip("matplotlib")
    m = icosphere(3)
    front, back = _equator(m, 0.5), _equator(m, -0.5)
    cam = [(0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]  # looking down z: the z = -1/2 ring is hidden
    out = vector_drawing(m, {"initial": front, "smoothed": back}, cam, tmp_path / "v", formats=("svg", "pdf"))
    svg = out["svg"].read_text(encoding="utf-8")
    assert out["pdf"].read_bytes()[:4] == b"%PDF"
    assert "#d62728" in svg and "#2ca02c" not in svg  # red front ring drawn, green back ring removed
    # with the camera on the other side the roles swap
    cam2 = [(0.0, 0.0, -5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    svg2 = vector_drawing(m, {"initial": front, "smoothed": back}, cam2, tmp_path / "w")["svg"].read_text()
    assert "#2ca02c" in svg2 and "#d62728" not in svg2


def test_export_curves_round_trip(tmp_path):
    m = icosphere(2)
    ring = _equator(m, 0.2)
    paths = export_curves({"smoothed curve": ring, "not a curve": np.zeros((2, 3))}, tmp_path, prefix="a__")
    assert sorted(p.name for p in paths) == ["a__smoothed_curve.json", "a__smoothed_curve.vtk"]
    back = SurfaceCurve.from_json(m, tmp_path / "a__smoothed_curve.json")
    assert back.closed and np.allclose(back.positions, ring.positions)


def test_fit_view_frames_the_curve_and_its_region():
    m = icosphere(3)
    ring = _equator(m, 0.6)  # a small cap ring near the top
    P = ring.positions
    N = P / np.linalg.norm(P, axis=1, keepdims=True)
    region = region_points(m, [ring], 2)
    assert len(region) > len(P)
    cam = fit_view(m, P, N, region=region, size=(400, 300))
    c = Camera(cam[0], cam[1], cam[2], width=400, height=300)
    xy, _ = c.project(np.vstack([P, region]))
    assert (xy[:, 0] > 0).all() and (xy[:, 0] < 400).all() and (xy[:, 1] > 0).all() and (xy[:, 1] < 300).all()
    # tight: the frame is not much larger than the framed points
    span = np.ptp(xy, axis=0)
    assert span[0] > 0.6 * 400 or span[1] > 0.6 * 300
    # the cap ring is seen from above (from +z), not edge-on or through the sphere
    direction = np.subtract(cam[0], cam[1])
    assert direction[2] / np.linalg.norm(direction) > 0.7
    # a named view keeps its direction
    cam_x = fit_view(m, P, N, camera="+x", size=(400, 300))
    dx = np.subtract(cam_x[0], cam_x[1])
    assert dx[0] / np.linalg.norm(dx) == pytest.approx(1.0)


def test_surface_point_helper_is_what_the_curves_use():
    # curves_lineset accepts vertex points too (a Dijkstra path)
    m = icosphere(2)
    from meshlines.initial_curves import dijkstra_curve

    c = dijkstra_curve(m, [0, 5])
    ls = curves_lineset(m, {"initial": c})
    assert len(ls) == len(c.points) - 1
    assert all(isinstance(p, SurfacePoint) for p in c.points)


def test_by_t_plot_puts_points_at_the_run_t_values_only(monkeypatch, tmp_path):
    pytest.importorskip("matplotlib")
    from meshlines.reports import paper_plots

    captured = {}

    def keep(fig, path, dpi):
        captured["fig"] = fig
        return path

    monkeypatch.setattr(paper_plots, "_save", keep)
    rows = [
        {"t": t, "series": s, "ratio_mean": t + 0.1, "ratio_ci_low": t, "ratio_ci_high": t + 0.2}
        for t in (0.0, 0.1, 0.3, 0.5)
        for s in ("cow-open", "cow-closed", "fandisk-open", "fandisk-closed")
    ]
    paper_plots.plot_category_means(rows, tmp_path / "x.png", category="t", hue="series", metrics=["ratio"])
    xs = set()
    for ax in captured["fig"].axes:
        for line in ax.get_lines():
            xs.update(float(x) for x in np.round(np.asarray(line.get_xdata(), float), 12))
        ticks = {float(x) for x in ax.get_xticks()}
    assert xs == {0.0, 0.1, 0.3, 0.5}  # no sideways offsets that would read as other t values
    assert ticks == {0.0, 0.1, 0.3, 0.5}


def test_counts_print_without_decimals_and_bounded_metrics_stay_in_range():
    from meshlines.reports.tables import aggregate

    rows = [
        {"g": "a", "n_points": 227, "f1": 0.05, "ratio": 0.5},
        {"g": "a", "n_points": 229, "f1": 0.95, "ratio": 0.6},
        {"g": "b", "n_points": 228, "f1": 0.5, "ratio": 0.7},
    ]
    tab = aggregate(rows, ["g"], ["n_points", "f1", "ratio"])
    digits = {e["mean"][: -len("_mean")]: e["digits"] for e in tab.display if e.get("mean")}
    assert digits["n_points"] == 0 and digits["ratio"] == 4  # whole means print as whole numbers
    a = tab[0]
    assert 0.0 <= a["f1_ci_low"] <= a["f1_mean"] <= a["f1_ci_high"] <= 1.0  # a t-interval would leave [0, 1]
    assert a["ratio_ci_high"] > 1.0  # other metrics keep the t-interval (2 trials: wide)
