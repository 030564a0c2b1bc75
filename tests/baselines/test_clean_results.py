"""Every curve-smoothing baseline returns clean curves: no zero-width hairpins, no sub-tolerance segments,
no new self-contacts, on a retraced spur of a height field and on the shared real meshes."""

import os
import sys
from pathlib import Path

import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.curve_cleanup import find_hairpins, sharp_points, short_segments
from meshlines.initial_curves import dijkstra_curve, dijkstra_path
from meshlines.metrics import count_self_intersections
from meshlines.registry import get
from meshlines.testing import height_field

BASELINES = ["bspline_lscm", "manifold_spline", "laplacian", "edgeflip_geodesic"]


def _check(res, c0, si_in):
    c = res.curve
    SurfaceCurve(c.mesh, c.points, closed=c.closed)  # the adjacency invariant
    assert find_hairpins(c).size == 0, res.info.get("cleanup")
    assert short_segments(c).size == 0
    assert count_self_intersections(c) <= si_in
    assert res.ratio <= 1.0 + 1e-12


@pytest.mark.parametrize("name", BASELINES)
def test_a_retraced_spur_is_removed_before_smoothing(name):
    pytest.importorskip("igl") if name == "bspline_lscm" else None
    mesh, k = height_field(20, seed=3)
    a, b, c = 3 * k + 3, 10 * k + 12, 16 * k + 4
    leg1 = dijkstra_path(mesh, a, b)
    back = leg1[::-1][1:6]  # run back along the first leg for 5 edges ...
    leg2 = dijkstra_path(mesh, back[-1], c)  # ... then on to the last pick
    path = leg1 + back + leg2[1:]
    c0 = SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in path])
    assert find_hairpins(c0).size == 1
    res = get(name).run(mesh, c0)
    assert res.info["input_cleanup"]["n_hairpins"] >= 5  # the tip and the retraced points
    _check(res, c0, count_self_intersections(c0))
    assert res.curve.points[0] == c0.points[0] and res.curve.points[-1] == c0.points[-1]


def _shared(name):
    env = os.environ.get("MESHLINES_SHARED_MESHES")
    root = Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared" / "meshes"
    if not (root / name).is_file():
        pytest.skip(f"{root / name} not found: real-mesh tests need the shared test meshes")
    return root / name


@pytest.mark.parametrize("mesh_name, seed, hairpins", [("cow.off", 1, "keep")])  # the issues' cow curve, raw
def test_every_baseline_is_clean_on_the_cow(mesh_name, seed, hairpins):
    pytest.importorskip("igl")
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
    from baselines_real import fps_picks

    mesh = Mesh.from_file(_shared(mesh_name))
    c0 = dijkstra_curve(mesh, fps_picks(mesh, 4, seed), hairpins=hairpins)
    assert find_hairpins(c0).size > 0  # the raw path retraces itself
    si_in = count_self_intersections(c0)
    sharp_in = len(sharp_points(c0))
    for name in BASELINES:
        res = get(name).run(mesh, c0)
        _check(res, c0, si_in)
        assert len(sharp_points(res.curve)) <= sharp_in, name
