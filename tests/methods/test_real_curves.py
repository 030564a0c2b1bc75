"""The smoothing method on user-drawn curves: t = 1 is the identity, no hairpins, pinned picks, t = 0 certified.

The four regression rows are the curves of the real-curves report (farthest-point picks on the shared meshes,
``../shared/tools/fps_picks.py``): before the fix, t = 1 deleted redundant points and lowered K
(cow 37.88 -> 37.10, bunny 39.48 -> 38.68, fandisk 30.16 -> 28.65, camelhead 47.00 -> 39.54). The sweep of
``scripts/real_curves.py --quick`` runs on the generated meshes (and the cow when present).
"""

from __future__ import annotations

import importlib.util
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.initial_curves import HairpinWarning, dijkstra_curve, find_hairpins
from meshlines.methods import CurveSmoother
from meshlines.metrics import count_self_intersections
from meshlines.testing import graph_grid, icosphere, torus

ROWS = [  # mesh, picks (seed), raw points, raw hairpins, K0 of the raw path
    ("cow", [1306, 2735, 2440, 2576], 120, 1, 37.87971413970199),
    ("bunny", [2964, 2213, 3278, 2144], 117, 0, 39.47538751467405),
    ("fandisk", [6054, 4488, 1961, 2837], 139, 0, 30.161176515895114),
    ("camelhead", [9680, 4093, 4363, 498], 208, 0, 46.995912304134286),
]


def _script():
    path = Path(__file__).resolve().parents[2] / "scripts" / "real_curves.py"
    spec = importlib.util.spec_from_file_location("_real_curves", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _assert_identity(curve, res):
    assert res.curve.points == curve.points
    assert res.K == res.K0
    assert res.history[-1]["moves"] == res.history[-1]["deletions"] == res.history[-1]["merges"] == 0


@pytest.mark.realmesh
@pytest.mark.parametrize("name, picks, n_raw, n_hairpins, K0", ROWS, ids=[r[0] for r in ROWS])
def test_issue_rows_t1_is_the_identity(shared_meshes, name, picks, n_raw, n_hairpins, K0):
    mesh = Mesh.from_file(shared_meshes / f"{name}.off")
    raw = dijkstra_curve(mesh, picks, hairpins="keep")
    assert len(raw) == n_raw and len(raw.hairpins["found"]) == n_hairpins
    solver = CurveSmoother(mesh)
    for engine in ("compiled", "reference"):
        solver._engine = engine
        res = solver.smooth(raw, t=1.0)  # the raw path, hairpin included: t = 1 changes nothing
        assert res.K0 == pytest.approx(K0, rel=1e-9)
        _assert_identity(raw, res)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HairpinWarning)
        curve = dijkstra_curve(mesh, picks)
    solver._engine = "compiled"
    res = solver.smooth(curve, t=1.0)
    _assert_identity(curve, res)
    assert all(curve.points[k] in res.curve.points for k in curve.picks)
    # and at t = 0.1 nothing self-overlaps
    res = solver.smooth(curve, t=0.1)
    assert find_hairpins(res.curve.points) == []
    assert count_self_intersections(res.curve) <= count_self_intersections(curve)


def test_t1_identity_open_closed_and_with_boundary():
    cases = [
        (graph_grid(21, height=lambda x, y: 0.3 * x * x - 0.2 * x * y), [22, 200, 330, 418], False),
        (graph_grid(21, height=lambda x, y: 0.3 * x * y), [0, 10, 430, 440], False),  # boundary corners
        (icosphere(3), [0, 100, 300], True),
        (torus(32, 12), [0, 100, 250], True),
    ]
    for mesh, picks, closed in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairpinWarning)
            curve = dijkstra_curve(mesh, picks, closed=closed)
        solver = CurveSmoother(mesh)
        for engine in ("compiled", "reference"):
            solver._engine = engine
            for tau in (0.0, 0.1):
                _assert_identity(curve, solver.smooth(curve, t=1.0, tau=tau, iterations=5))


def test_no_point_below_its_target_is_deleted():
    """The redundancy deletion (R3) fires only for a point that fails its τ test: on a row of the grid
    with one staircase corner, t = 0.5 may remove the corner but never a point already at its target."""
    mesh = graph_grid(9)
    # (0,4) (1,4) (2,4) (2,5) (2,6): the corner (2,4) shares the face (1,4) (2,4) (2,5) with both neighbours
    n = 9
    path = [4 * n, 4 * n + 1, 4 * n + 2, 5 * n + 2, 6 * n + 2]
    curve = SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in path])
    for engine in ("compiled", "reference"):
        solver = CurveSmoother(mesh)
        solver._engine = engine
        _assert_identity(curve, solver.smooth(curve, t=1.0, iterations=3))
        res = solver.smooth(curve, t=0.0, iterations=3)
        assert res.K < res.K0 and res.history[1]["deletions"] >= 1  # at t = 0 the corner is cut


def test_method_removes_a_hairpin_it_is_given():
    """A raw path with a retraced leg (|κ| = π at the tip): any t < 1 removes the hairpin; the result
    does not self-overlap, in both engines."""
    mesh = graph_grid(15, height=lambda x, y: 0.2 * x * x)
    n = 15
    picks = [7 * n + 2, 7 * n + 9, 7 * n + 5, 2 * n + 5]  # out along row 7 and back: a 4-edge spur
    raw = dijkstra_curve(mesh, picks, hairpins="keep")
    assert find_hairpins(raw.points)
    results = {}
    for engine in ("compiled", "reference"):
        solver = CurveSmoother(mesh)
        solver._engine = engine
        for t in (0.5, 0.1, 0.0):
            res = solver.smooth(raw, t=t, iterations=20)
            assert find_hairpins(res.curve.points) == [], (engine, t)
            assert count_self_intersections(res.curve) == 0, (engine, t)
            assert res.K < res.K0
            results[engine, t] = res
    for t in (0.5, 0.1, 0.0):
        assert results["compiled", t].curve.points == results["reference", t].curve.points
        assert results["compiled", t].history == results["reference", t].history


def test_pinned_picks_stay_on_the_curve():
    mesh = graph_grid(21, height=lambda x, y: 0.3 * np.sin(2 * x) * y)
    curve = dijkstra_curve(mesh, [22, 215, 418])
    for engine in ("compiled", "reference"):
        solver = CurveSmoother(mesh)
        solver._engine = engine
        free = solver.smooth(curve, t=0.0, iterations=40)
        pinned = solver.smooth(curve, t=0.0, iterations=40, pinned="picks")
        assert curve.points[curve.picks[1]] not in free.curve.points  # the paper's setting moves it
        assert curve.points[curve.picks[1]] in pinned.curve.points
        k = pinned.curve.points.index(curve.points[curve.picks[1]])
        assert pinned.fixed[k] and pinned.fixed[0] and pinned.fixed[-1]
        by_index = solver.smooth(curve, t=0.0, iterations=40, pinned=[curve.picks[1]])
        assert by_index.curve.points == pinned.curve.points
    with pytest.raises(ValueError, match=r"pinned: point indices \[99\] out of range"):
        CurveSmoother(mesh).smooth(curve, pinned=[99])
    with pytest.raises(ValueError, match="pinned: unknown option"):
        CurveSmoother(mesh).smooth(curve, pinned="ends")
    no_picks = SurfaceCurve(mesh, curve.points)
    with pytest.raises(ValueError, match="pinned='picks': this curve has no picks"):
        CurveSmoother(mesh).smooth(no_picks, pinned="picks")


def test_t0_without_region_is_a_certified_geodesic_of_the_edge_flip_length():
    """t = 0, τ = 0, straighten="sleeve", rings=None (the README's call) ends on a locally shortest path:
    the certificate holds and the length equals potpourri3d's edge-flip straightening of the same path."""
    pytest.importorskip("potpourri3d")
    from meshlines.baselines.geodesic_straightening import EdgeFlipStraightener

    meshes = [
        graph_grid(31, height=lambda x, y: 0.3 * (x * x - y * y)),
        graph_grid(31, height=lambda x, y: 0.4 * x * y + 0.2 * x**3),  # picks on the boundary corners
    ]
    for mesh, picks in zip(meshes, ([40, 480, 900], [0, 30, 960, 930])):
        curve = dijkstra_curve(mesh, picks)
        res = CurveSmoother(mesh).smooth(
            curve, t=0.0, tau=0.0, iterations=50, rings=None, straighten="sleeve"
        )
        gap = res.geodesic_gap
        assert gap.certified, gap.gap
        ef = EdgeFlipStraightener(mesh).straighten(curve)
        assert res.curve.length == pytest.approx(ef.curve.length, rel=1e-6)
    # with the default region the result is what the region lets through, and the certificate says so
    res = CurveSmoother(meshes[1]).smooth(curve, t=0.0, tau=0.0, iterations=50, straighten="sleeve")
    assert res.reason in ("allowable_region", "no_decrease", "max_iterations", "geodesic")
    assert (res.reason == "geodesic") == res.geodesic_gap.certified


@pytest.mark.realmesh
def test_t0_sleeve_does_not_stall_at_a_sharp_turn_on_the_hip(shared_meshes):
    """The hip curve of seed 4 (151 points): the whole-run replacement raises Σ|κ| beyond the safeguard while
    a part of the run still shortens. Before the runs were split on such a refusal the sleeve stalled at
    length 362 with a 1.9 rad turn at an edge point (gap 1.9 rad); now it is certified. The Python
    single-strip passes (no releases) stop 4e-5 longer, where the last shortening would wrap round a saddle
    vertex with a larger Σ|κ| than the curve has (the safeguard's limit, gap 4e-3 rad)."""
    pytest.importorskip("potpourri3d")
    from meshlines.baselines.geodesic_straightening import EdgeFlipStraightener
    from meshlines.methods import lawonn2014

    mesh = Mesh.from_file(shared_meshes / "jigsaw_hip.stl")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HairpinWarning)
        curve = dijkstra_curve(mesh, [5889, 2065, 1708, 3236])
    assert len(curve) == 151
    lengths = []
    for sleeve_engine in ("compiled", "python"):
        old = lawonn2014._Run._sleeve_engine
        lawonn2014._Run._sleeve_engine = sleeve_engine
        try:
            res = CurveSmoother(mesh).smooth(
                curve, t=0.0, tau=0.0, iterations=200, rings=None, straighten="sleeve"
            )
        finally:
            lawonn2014._Run._sleeve_engine = old
        if sleeve_engine == "compiled":
            assert res.geodesic_gap.certified, res.geodesic_gap.gap
        else:
            assert res.geodesic_gap.gap < 1e-2
        assert res.curve.length < curve.length
        lengths.append(res.curve.length)
    assert lengths[0] <= lengths[1] * (1 + 1e-12)
    assert lengths[1] == pytest.approx(lengths[0], rel=1e-3)
    # a geodesic of the same end points, not necessarily the edge-flip solver's local minimum: within 2x
    ef = EdgeFlipStraightener(mesh).straighten(curve)
    assert 0.5 < lengths[0] / ef.curve.length < 2.0


def test_t0_sleeve_straightens_a_curve_along_the_boundary_as_one_run():
    """A Dijkstra path between corner picks of a height field runs along the boundary for long stretches.
    Its boundary vertex points belong to the runs (they offer the spokes between their neighbours), so the
    sleeve reaches the geodesic within a few iterations instead of peeling one boundary vertex per pass
    (6 iterations and 29 passes before on this curve; the anchor touched again inside a run is dropped
    as a detour)."""
    mod = _script()
    mesh = dict(mod.generated_meshes())["cubic-boundary"]
    boundary_points = 0
    for seed in (0, 2):
        curve = dijkstra_curve(mesh, mod.fps_picks(mesh, 4, seed))
        boundary_points += sum(
            p.kind == "vertex" and bool(mesh.is_boundary_vertex[p.verts[0]]) for p in curve.points
        )
        res = CurveSmoother(mesh).smooth(
            curve, t=0.0, tau=0.0, iterations=200, rings=None, straighten="sleeve"
        )
        assert res.geodesic_gap.certified, (seed, res.geodesic_gap.gap)
        assert res.iterations <= 3, (seed, res.iterations)
        _check_sleeve_invariants(mesh, curve, res)
    assert boundary_points > 50  # the curves do run along the boundary


@pytest.mark.realmesh
def test_every_open_farthest_point_curve_on_the_shared_meshes_passes(shared_meshes):
    """The README's sentence: every open farthest-point curve (seeds 0-4, 4 picks) on every shared mesh passes
    all the checks of ``scripts/real_curves.py`` (t = 1 identity, no hairpin, no new self-intersection, K
    non-increasing) and ends certified at t = 0 (``straighten="sleeve"``, ``rings=None``). Meshes that are
    refused (brain.obj: non-manifold) are rows with an error, not failures."""
    pytest.importorskip("potpourri3d")
    mod = _script()
    rows = mod.sweep(mod.shared_meshes(shared_meshes), range(5), 4, (False,), log=lambda *a: None)
    bad = [mod._line(r) for r in rows if r.get("ok") is False]
    assert not bad, "\n".join(bad)
    certified = [r for r in rows if r.get("ok")]
    assert len(certified) >= 40 and all(r["certified"] for r in certified)


def _check_sleeve_invariants(mesh, curve, res):
    K = [h["K"] for h in res.history]
    tol = res.params["growth_tol"]
    assert all(b <= a * (1 + tol) + 1e-12 for a, b in zip(K, K[1:]))
    assert find_hairpins(res.curve.points) == []
    assert res.curve.points[0] == curve.points[0] and res.curve.points[-1] == curve.points[-1]
    SurfaceCurve(mesh, res.curve.points)  # consecutive points share a face (validated)


def test_quick_real_curves_sweep_passes():
    mod = _script()
    meshes = [m for m in mod.generated_meshes()]
    rows = mod.sweep(meshes, [0], 4, (False, True), log=lambda *a: None)
    bad = [mod._line(r) for r in rows if r.get("ok") is False]
    assert not bad, "\n".join(bad)
    assert len(rows) == 6
    # the closed loops on the sphere are contractible (no certificate asked); the torus loop is not
    by = {(r["mesh"], r["closed"]): r for r in rows}
    assert by["noisy-sphere", True]["certified"] is None
    assert all(r["identity"] for r in rows)
    assert all(math.isnan(r["L_ratio"]) or abs(r["L_ratio"] - 1) < 1e-6 for r in rows)
