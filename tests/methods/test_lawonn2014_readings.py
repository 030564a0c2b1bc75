"""The Table 1 dynamics readings of ``lawonn2014`` (``docs/reconstruction.md``, "Dynamics").

The options that lost (``step="bounded_full"``, ``desired="shrink"``, ``fan_merge="bounded"``,
``full_below``) stay reachable by name and run in the reference engine; the stop rule ``target_band="none"``
and the cap 0.0175 are the defaults.
"""

from __future__ import annotations

import numpy as np
import pytest

from meshlines.methods import CurveSmoother, smooth_curve
from meshlines.methods.lawonn2014 import _lowpass_targets, _shrunk_targets
from meshlines.testing import cubic_height, graph_grid, vertex_curve, zigzag_path


@pytest.fixture(scope="module")
def table1_case():
    rng = np.random.default_rng(7)
    mesh = graph_grid(41, height=cubic_height(rng.uniform(-0.25, 0.25, 7)))
    return mesh, vertex_curve(mesh, zigzag_path())


def test_shrunk_targets_soft_threshold():
    """κ_d = max(|κ⁰| − c, 0) with Σ κ_d = total: checked against the closed form on a hand example."""
    k = [0.1, -0.8, 0.3, 0.0, 0.8]
    # total 1.0: c with (0.8 - c) * 2 + max(0.3 - c, 0) = 1.0 -> c = 0.3 (0.3 drops out exactly)
    out = _shrunk_targets(k, 1.0)
    assert out == pytest.approx([0.0, 0.5, 0.0, 0.0, 0.5], abs=1e-12)
    # total 1.3: c = (0.8 + 0.8 + 0.3 - 1.3) / 3 = 0.2
    assert _shrunk_targets(k, 1.3) == pytest.approx([0.0, 0.6, 0.1, 0.0, 0.6], abs=1e-12)
    assert sum(_shrunk_targets(k, 1.3)) == pytest.approx(1.3, rel=1e-12)
    assert _shrunk_targets(k, 5.0) == pytest.approx([abs(x) for x in k])  # above Σ|κ⁰|: unchanged
    assert _shrunk_targets(k, 0.0) == [0.0] * 5
    rng = np.random.default_rng(1)
    for _ in range(20):
        x = rng.normal(size=30)
        tot = rng.uniform(0, np.abs(x).sum())
        out = np.array(_shrunk_targets(x, tot))
        assert out.sum() == pytest.approx(tot, rel=1e-9, abs=1e-12)
        assert np.all(out >= 0) and np.all(out <= np.abs(x) + 1e-15)
        # one threshold for all points that keep a target
        kept = out > 0
        assert np.ptp(np.abs(x)[kept] - out[kept]) < 1e-12


def test_lowpass_targets_damp_alternating_turns_and_keep_the_total():
    """(1, 2, 1)/4 passes of the signed κ⁰: alternating turns (noise) cancel, a bend of one sign survives."""
    noise_then_bend = [0.0, 0.2, -0.2, 0.2, -0.2, 0.2, -0.2, 0.5, 0.5, 0.5, 0.5, 0.5, 0.0]
    fixed = [True] + [False] * 11 + [True]
    out = np.array(_lowpass_targets(noise_then_bend, fixed, 1.5, 1, closed=False))
    assert out.sum() == pytest.approx(1.5, rel=1e-12) and out[0] == out[-1] == 0.0
    # one pass by hand: interior alternating ±0.2 -> 0.5·0.2 − 0.25·0.2 − 0.25·0.2 = 0; the bend interior 0.5
    lp = np.array([0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.075, 0.325, 0.5, 0.5, 0.5, 0.375, 0.0])
    np.testing.assert_allclose(out, lp * 1.5 / lp.sum(), rtol=1e-12, atol=1e-15)
    # a closed loop of equal turns keeps equal targets; t·K0 = 0 gives zeros
    loop = _lowpass_targets([0.3] * 8, [False] * 8, 1.2, 3, closed=True)
    assert loop == pytest.approx([0.15] * 8, rel=1e-12)
    assert _lowpass_targets(noise_then_bend, fixed, 0.0, 2, closed=False) == [0.0] * 13


def test_lowpass_run_keeps_the_invariants(table1_case):
    mesh, curve = table1_case
    res = smooth_curve(mesh, curve, t=0.5, iterations=100, desired="lowpass", lowpass_passes=2)
    Ks = [h["K"] for h in res.history]
    assert all(b <= a * (1 + 1e-3) for a, b in zip(Ks, Ks[1:]))  # the whole-iteration guard's bound
    assert res.reason == "target_reached" and res.K <= 0.5 * res.K0
    with pytest.raises(ValueError, match="^lowpass_passes:"):
        smooth_curve(mesh, curve, desired="lowpass", lowpass_passes=0)


def test_shrink_equals_per_point_on_equal_turns():
    """Equal turns get equal targets: on a planar zig-zag (all turns ±π/4) shrink is per_point."""
    mesh = graph_grid(41)
    curve = vertex_curve(mesh, zigzag_path())
    a = smooth_curve(mesh, curve, t=0.5, iterations=30, desired="per_point")
    b = smooth_curve(mesh, curve, t=0.5, iterations=30, desired="shrink")
    assert b.K == pytest.approx(a.K, rel=1e-9)
    assert b.iterations == a.iterations


def test_default_stop_rule_stops_at_the_first_iteration_below_the_target(table1_case):
    """target_band="none": K_final <= t·K0 and the iteration before was above it; the τ band stops earlier."""
    mesh, curve = table1_case
    res = smooth_curve(mesh, curve, t=0.5, iterations=100)
    assert res.reason == "target_reached"
    Ks = [h["K"] for h in res.history]
    assert Ks[-1] <= 0.5 * res.K0 and Ks[-2] > 0.5 * res.K0
    band = smooth_curve(mesh, curve, t=0.5, iterations=100, target_band="tau")
    assert 0.5 * res.K0 < band.K <= 0.55 * res.K0
    assert band.iterations < res.iterations


def test_full_below_one_is_the_desired_step(table1_case):
    """full_below = 1 lifts the cap from every move (no desired move exceeds one edge length), so the bounded
    step becomes the desired step, point for point."""
    mesh, curve = table1_case
    solver = CurveSmoother(mesh)
    solver._engine = "reference"
    a = solver.smooth(curve, t=0.1, iterations=6, step="bounded", full_below=1.0)
    b = solver.smooth(curve, t=0.1, iterations=6, step="desired")
    assert a.curve.points == b.curve.points
    assert [h["K"] for h in a.history] == [h["K"] for h in b.history]


def test_new_readings_run_in_the_reference_engine(table1_case):
    """The engine hands the readings it does not implement to the reference, with identical results."""
    mesh, curve = table1_case
    for opt in (
        dict(step="bounded_full"),
        dict(desired="shrink"),
        dict(fan_merge="bounded"),
        dict(full_below=0.1),
        dict(desired="lowpass"),
    ):
        solver = CurveSmoother(mesh)
        res = solver.smooth(curve, t=0.5, iterations=20, **opt)
        assert solver._last_engine == "fallback", opt
        ref = CurveSmoother(mesh)
        ref._engine = "reference"
        assert ref.smooth(curve, t=0.5, iterations=20, **opt).curve.points == res.curve.points, opt


def test_bounded_fan_merges_keep_the_step_bound(table1_case):
    """fan_merge="bounded": over a whole run no iteration moves a point more than 3 capped steps (move, merge
    and the split that follows it)."""
    mesh, curve = table1_case
    E = np.asarray(mesh.edges)
    longest = float(np.linalg.norm(mesh.V[E[:, 0]] - mesh.V[E[:, 1]], axis=1).max())
    res = smooth_curve(mesh, curve, t=0.0, iterations=40, fan_merge="bounded")
    for h in res.history[1:]:
        assert h["max_displacement"] <= 3 * 0.0175 * longest * (1 + 1e-9)


def test_invalid_reading_names_the_argument(table1_case):
    mesh, curve = table1_case
    with pytest.raises(ValueError, match="^fan_merge: unknown option"):
        smooth_curve(mesh, curve, fan_merge="never")
    with pytest.raises(ValueError, match="^full_below:"):
        smooth_curve(mesh, curve, full_below=-0.1)
    with pytest.raises(ValueError, match="^step: unknown option"):
        smooth_curve(mesh, curve, step="bounded_ful")
