"""The drawing tool: the controller driven headless, and the window on an off-screen plotter."""

import json

import numpy as np
import pytest

from meshlines import SurfaceCurve
from meshlines.initial_curves import dijkstra_curve
from meshlines.methods import smooth_curve
from meshlines.reports.draw import DrawController
from meshlines.testing import icosphere


@pytest.fixture(scope="module")
def sphere():
    return icosphere(3)


def _picks(m):
    z = m.V[:, 2]
    ring = np.flatnonzero(np.abs(z) < 0.2)
    ang = np.arctan2(m.V[ring, 1], m.V[ring, 0])
    return [int(ring[np.argmin(np.abs(ang - a))]) for a in (-2.6, -0.6, 1.4)]


def test_picks_build_the_dijkstra_path_and_the_smoothing_matches_a_direct_run(sphere):
    ctl = DrawController(sphere, t=0.2, iterations=15)
    a, b, c = _picks(sphere)
    ctl.pick(a)
    assert ctl.initial is None and ctl.result is None
    ctl.pick(b)
    assert [p.verts[0] for p in ctl.initial] == [p.verts[0] for p in dijkstra_curve(sphere, [a, b])]
    ctl.pick(c)
    ctl.close_loop()
    ref = dijkstra_curve(sphere, [a, b, c], closed=True)
    assert ctl.initial.points == ref.points and ctl.initial.closed
    direct = smooth_curve(sphere, ref, t=0.2, iterations=15)
    assert ctl.result.curve.points == direct.curve.points
    assert ctl.result.K == pytest.approx(direct.K)


def test_toggle_straighten_resmooths_with_the_option(sphere):
    """The ``g`` key's action: the same curve as a direct run with straighten="sleeve", and back."""
    ctl = DrawController(sphere, t=0.0, tau=0.0, iterations=20, rings=6)
    a, b, _ = _picks(sphere)
    ctl.pick(a)
    ctl.pick(b)
    plain = ctl.result.curve
    ctl.toggle_straighten()
    assert ctl.state()["smooth_options"] == {"straighten": "sleeve"}
    ref = smooth_curve(
        sphere, dijkstra_curve(sphere, [a, b]), t=0.0, tau=0.0, iterations=20, rings=6, straighten="sleeve"
    )
    assert ctl.result.curve.points == ref.curve.points
    assert ctl.result.curve.length < plain.length
    ctl.toggle_straighten()
    assert ctl.result.curve.points == plain.points


def test_undo_reopens_then_removes_and_clear_empties(sphere):
    ctl = DrawController(sphere)
    for v in _picks(sphere):
        ctl.pick(v)
    ctl.close_loop()
    ctl.undo()
    assert not ctl.closed and len(ctl.picks) == 3
    ctl.undo()
    assert len(ctl.picks) == 2 and not ctl.initial.closed
    ctl.pick(ctl.picks[-1])  # a repeated click is ignored
    assert len(ctl.picks) == 2
    ctl.clear()
    assert ctl.picks == [] and ctl.initial is None and ctl.result is None


def test_parameter_changes_resmooth_monotonically_in_t(sphere):
    ctl = DrawController(sphere, iterations=60)
    for v in _picks(sphere):
        ctl.pick(v)
    ctl.close_loop()
    Ks = []
    for t in (1.0, 0.5, 0.1):
        ctl.set_param("t", t)
        Ks.append(ctl.result.K)
    assert Ks[0] == pytest.approx(ctl.result.K0)  # t = 1 leaves the curve unchanged
    assert Ks[0] > Ks[1] > Ks[2]
    ctl.set_param("rings", 3)
    assert ctl.params["rings"] == 3 and ctl.result.params["rings"] == 3


def test_region_mask_is_the_union_of_the_allowable_balls(sphere):
    ctl = DrawController(sphere, rings=1)
    for v in _picks(sphere):
        ctl.pick(v)
    small = ctl.region_mask()
    ctl.set_param("rings", 3)
    big = ctl.region_mask()
    assert small.any() and (big >= small).all() and big.sum() > small.sum()
    # every vertex of the initial curve is in its own region; a far vertex is not
    on = [p.verts[0] for p in ctl.initial]
    assert small[on].all()
    far = int(np.argmax(sphere.V[:, 2]))  # the pole, far from the equatorial picks
    assert not small[far]
    # brute force: vertex within allowable_radius of some initial point
    V = sphere.V
    brute = np.zeros(len(V), dtype=bool)
    for sp in ctl.initial:
        r = ctl.solver.allowable_radius(sp, 3)
        brute |= np.linalg.norm(V - sp.position(V), axis=1) <= r * (1 + 1e-12)
    assert np.array_equal(brute, big)


def test_save_writes_curves_and_parameters_that_load_back(sphere, tmp_path):
    ctl = DrawController(sphere, t=0.3, iterations=10)
    for v in _picks(sphere):
        ctl.pick(v)
    ctl.close_loop()
    paths = ctl.save(tmp_path)
    init = SurfaceCurve.from_json(sphere, paths["initial_json"])
    smooth = SurfaceCurve.from_json(sphere, paths["smoothed_json"])
    assert init.points == ctl.initial.points and smooth.points == ctl.result.curve.points
    state = json.loads(paths["params"].read_text())
    assert state["picks"] == ctl.picks and state["closed"] is True and state["params"]["t"] == 0.3
    assert state["result"]["K"] == pytest.approx(ctl.result.K)
    assert paths["smoothed_vtk"].read_text().startswith("# vtk")
    # a saved initial curve can be loaded into a new controller and gives the same result
    ctl2 = DrawController(sphere, t=0.3, iterations=10)
    ctl2.load(init)
    assert ctl2.result.curve.points == ctl.result.curve.points


def test_pick_point_selects_the_nearest_vertex(sphere):
    ctl = DrawController(sphere)
    v = 17
    assert ctl.pick_point(sphere.V[v] * 1.01) == v


def test_bad_input(sphere):
    with pytest.raises(TypeError, match="mesh"):
        DrawController((sphere.V, sphere.F))
    with pytest.raises(ValueError, match="t:"):
        DrawController(sphere, t=1.5)
    ctl = DrawController(sphere)
    with pytest.raises(ValueError, match="vertex"):
        ctl.pick(sphere.n_vertices)
    with pytest.raises(ValueError, match="closed"):
        ctl.close_loop()
    for name, value in (("tau", -0.1), ("t", -1), ("iterations", 0), ("rings", 0), ("zoom", 1)):
        with pytest.raises((ValueError, TypeError), match=name if name != "zoom" else "unknown parameter"):
            ctl.set_param(name, value)
    with pytest.raises(ValueError, match="nothing to save"):
        ctl.save("unused")
    with pytest.raises(ValueError, match="point"):
        ctl.pick_point([np.nan, 0, 0])


# ------------------------------------------------------------------------------------------------------------
# the window, off-screen


def _colour_pixels(img, hex_colour, tol=60):
    rgb = np.array([int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)])
    return int((np.abs(img[..., :3].astype(int) - rgb).sum(axis=2) < tol).sum())


def test_window_headless_picks_sliders_and_screenshot_shows_both_curves(sphere, tmp_path):
    pytest.importorskip("pyvista")
    from meshlines.reports.draw import DrawWindow

    ctl = DrawController(sphere, t=0.5, iterations=20)
    win = DrawWindow(ctl, off_screen=True, window_size=(480, 360), out=tmp_path)
    try:
        blank = np.asarray(win.plotter.screenshot(return_img=True))
        for v in _picks(sphere):
            win.on_pick(sphere.V[v])  # what a click on the surface at vertex v sends
        win.plotter.camera_position = [
            (0, 0, 4.5),
            (0, 0, 0),
            (0, 1, 0),
        ]  # looking down on the equatorial loop
        win.plotter.reset_camera_clipping_range()
        ctl.close_loop()
        assert ctl.picks == _picks(sphere)
        win.sliders["t"](0.1)  # a slider change as the widget reports it
        win.sliders["iterations"](40.4)
        assert ctl.params["t"] == 0.1 and ctl.params["iterations"] == 40
        assert ctl.result.params["t"] == 0.1 and ctl.result.params["iterations"] == 40
        assert ctl.result.K < ctl.result.K0
        paths = win.save()
        img = np.asarray(win.plotter.screenshot(return_img=True))
        from meshlines.reports.render import CURVE_COLORS

        assert _colour_pixels(img, CURVE_COLORS["initial"]) > 50
        assert _colour_pixels(img, CURVE_COLORS["smoothed"]) > 50
        assert _colour_pixels(blank, CURVE_COLORS["initial"]) == 0
        assert paths["screenshot"].exists() and paths["smoothed_json"].exists()
        win.toggle_region()
        img_r = np.asarray(win.plotter.screenshot(return_img=True))

        def orange(im):  # the region colour under shading: red and green well above blue
            c = im[..., :3].astype(int)
            return int(((c[..., 0] - c[..., 2] > 40) & (c[..., 1] - c[..., 2] > 15)).sum())

        # the region is painted, and only when shown (without it only the blended rim between the wide red
        # and the green line on top of it passes the colour test)
        assert orange(img_r) > 500 and orange(img) < 0.02 * orange(img_r)
        win.on_pick(None)  # a click beside the surface does nothing
        assert len(ctl.picks) == 3
    finally:
        win.plotter.close()


def test_drawn_curve_records_its_picks_and_has_no_hairpin():
    """The drawing tool joins its clicks as dijkstra_curve does: a click that makes the next leg run back
    along the previous one prunes the spur, and the saved curve records the picks still on it."""
    from meshlines.initial_curves import dijkstra_curve, find_hairpins
    from meshlines.reports.draw import DrawController
    from meshlines.testing import graph_grid

    n = 15
    mesh = graph_grid(n, height=lambda x, y: 0.2 * x * x)
    clicks = [7 * n + 2, 7 * n + 9, 7 * n + 5, 2 * n + 5]  # out along row 7 and back: a 4-edge spur
    ctl = DrawController(mesh)
    for v in clicks:
        ctl.pick(v)
    assert find_hairpins(ctl.initial.points) == []
    ref = dijkstra_curve(mesh, clicks)
    assert ctl.initial.points == ref.points and ctl.initial.picks == ref.picks
