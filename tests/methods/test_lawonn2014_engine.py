"""The compiled smoothing engine gives the results of the original Python implementation.

Two checks over a few dozen seeded runs (Table 1 zig-zags, noisy grids, polynomial surfaces, spheres and a
torus; open and closed curves; t in {0.5, 0.1, 0}; every reconstruction option of the sequential sweep):

* **recorded fingerprints** (``lawonn2014_fingerprints.json``): stop reason, iterations, point count, K0, K
  and the final length, compared with tolerances that survive another CPU and libm (a different last bit
  in one curvature can flip a later discrete decision, so exact hashes belong only to the live comparison);
* **live comparison**: the default (compiled) engine and the original Python sweep, kept as the
  ``"reference"`` engine, give identical curves, histories and statistics, bit for bit, on this machine.

Regenerate the fingerprints (only after an intended change of results) with
``python tests/methods/test_lawonn2014_engine.py --write``.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.initial_curves import dijkstra_curve
from meshlines.methods import CurveSmoother
from meshlines.testing import cubic_height, graph_grid, icosphere, torus, vertex_curve, zigzag_path

DATA = Path(__file__).with_name("lawonn2014_fingerprints.json")


# ------------------------------------------------------------------------------------------------------------
# cases


def _random_curve(mesh, rng, k=3, closed=False):
    interior = np.flatnonzero(~mesh.is_boundary_vertex)
    for _ in range(20):
        ctrl = rng.choice(interior, size=k, replace=False)
        try:
            curve = dijkstra_curve(mesh, ctrl, closed=closed)
        except ValueError:
            continue
        if len(curve) >= 5:
            return curve
    raise RuntimeError("no usable random curve")


def cases():
    """(name, mesh, curve, params) of every fingerprinted run, deterministic."""
    out = []
    # Table 1 runs: 41 x 41 cubic surfaces, the (h h d d) x 9 zig-zag, 100 iterations
    rng = np.random.default_rng(2014)
    for s in range(3):
        mesh = graph_grid(41, height=cubic_height(rng.uniform(-0.25, 0.25, 7)))
        for t in (0.5, 0.1, 0.0):
            out.append(
                (f"table1-s{s}-t{t}", mesh, vertex_curve(mesh, zigzag_path()), dict(t=t, iterations=100))
            )
    # Table 1 with noise on all vertices (delta = 0.75, parametric 0.02, geometric 0.03)
    rng = np.random.default_rng(15)
    c = rng.uniform(-0.75, 0.75, 7)
    base = graph_grid(41, height=cubic_height(c))
    V = base.V.copy()
    V[:, :2] += rng.uniform(-0.02, 0.02, (len(V), 2))
    V[:, 2] = cubic_height(c)(V[:, 0], V[:, 1]) + rng.uniform(-0.03, 0.03, len(V))
    noisy = Mesh(V, base.F)
    for t in (0.5, 0.1, 0.0):
        out.append(
            (f"table1-noisy-t{t}", noisy, vertex_curve(noisy, zigzag_path()), dict(t=t, iterations=100))
        )
    # random meshes and curves (as the invariant tests): noisy grids, cubic surfaces, spheres, open and closed
    rng = np.random.default_rng(77)
    for k in range(12):
        kind = k % 3
        if kind == 0:
            mesh = graph_grid(17, rng=rng, jitter=0.3, height=lambda x, y: 0.1 * np.sin(2 * x) * np.cos(y))
        elif kind == 1:
            mesh = graph_grid(21, height=cubic_height(rng.uniform(-0.75, 0.75, 7)))
        else:
            mesh = icosphere(2)
        closed = kind == 2 and k % 2 == 1
        curve = _random_curve(mesh, rng, closed=closed)
        params = dict(t=float(rng.choice([0.0, 0.1, 0.5])), rings=int(rng.integers(1, 4)), iterations=30)
        out.append((f"random-{k}", mesh, curve, params))
    # closed loops on a finer sphere and on a torus
    sphere = icosphere(3)
    rng = np.random.default_rng(5)
    loop = _random_curve(sphere, rng, k=4, closed=True)
    for t in (0.5, 0.1, 0.0):
        out.append((f"sphere-loop-t{t}", sphere, loop, dict(t=t, iterations=40, rings=3)))
    tor = torus(32, 12)
    out.append(("torus-loop", tor, _random_curve(tor, rng, k=4, closed=True), dict(t=0.1, iterations=40)))
    # every option of the sequential sweep, on one noisy grid curve
    rng = np.random.default_rng(3)
    opt_mesh = graph_grid(25, rng=rng, jitter=0.3, height=lambda x, y: 0.2 * np.sin(2 * x) * np.cos(y))
    opt_curve = dijkstra_curve(opt_mesh, [3 * 25 + 3, 12 * 25 + 20, 21 * 25 + 5, 20 * 25 + 14])
    options = [
        dict(step="desired"),
        dict(step="full"),
        dict(step="damped", damping=0.3),
        dict(step="fixed", damping=0.1),
        dict(step="bounded", max_step=0.2),
        dict(region="freeze", step="desired"),
        dict(region="freeze", rings=1),
        dict(tau_mode="angle"),
        dict(desired="length_weighted"),
        dict(desired="uniform"),
        dict(target_band="none"),
        dict(lemma2_shortcut=False, step="desired"),
        dict(tau=0.0, step="desired"),
        dict(patience=1),
        dict(safeguard_tol=0.0, growth_tol=0.0),
        dict(growth_tol=0.0),
    ]
    for k, opt in enumerate(options):
        params = dict(t=0.0 if k % 2 else 0.1, iterations=40)
        params.update(opt)
        name = "option-" + ",".join(f"{a}={b}" for a, b in opt.items())
        out.append((name, opt_mesh, opt_curve, params))
    # t = 0 towards the geodesic with a large region (saddle), and a curve hugging the mesh boundary
    n = 31
    saddle = graph_grid(n, height=lambda x, y: 0.3 * (x * x - y * y))
    curve = dijkstra_curve(saddle, [4 * n + 2, 15 * n + 27])
    out.append(
        ("saddle-geodesic", saddle, curve, dict(t=0.0, tau=0.0, iterations=150, rings=40, step="desired"))
    )
    n = 11
    plate = graph_grid(n, height=lambda x, y: 0.2 * x * y)
    path = [1 * n + 1, 0 * n + 2, 0 * n + 3, 0 * n + 4, 1 * n + 5, 1 * n + 6]
    out.append(("boundary-hug", plate, dijkstra_curve(plate, path), dict(t=0.0, iterations=30, rings=3)))
    # smoothing a curve that already has edge points (the result of a first run)
    first = CurveSmoother(opt_mesh).smooth(opt_curve, t=0.5, iterations=5)
    out.append(("resmooth", opt_mesh, first.curve, dict(t=0.1, iterations=30)))
    # a long curve on a larger bumpy grid (the shape of the 1M-face benchmark, smaller)
    n = 90
    bumpy = graph_grid(n, height=lambda x, y: 0.15 * np.sin(3 * x) * np.cos(2 * y))
    long = dijkstra_curve(bumpy, [9 * n + 9, 45 * n + 72, 81 * n + 27])
    out.append(("long-bumpy", bumpy, long, dict(t=0.1, iterations=20)))
    return out


# ------------------------------------------------------------------------------------------------------------
# fingerprints


def fingerprint(res):
    return dict(
        reason=res.reason,
        iterations=res.iterations,
        n_points=len(res.curve),
        K0=res.K0,
        K=res.K,
        length=float(res.curve.length),
    )


def _smooth(mesh, curve, params, engine=None):
    solver = CurveSmoother(mesh)
    if engine is not None:
        solver._engine = engine
    return solver.smooth(curve, **params)


_CASES = None


def _cases():
    global _CASES
    if _CASES is None:
        _CASES = cases()
    return _CASES


def test_fingerprints_of_the_original_implementation():
    """The default engine reproduces the fingerprints recorded with the original implementation."""
    expected = json.loads(DATA.read_text())
    cs = _cases()
    assert [c[0] for c in cs] == list(expected)
    for name, mesh, curve, params in cs:
        got = fingerprint(_smooth(mesh, curve, params))
        want = expected[name]
        # K0 is computed before any decision of the method: tight; the rest within portable tolerances
        assert got["K0"] == pytest.approx(want["K0"], rel=1e-9, abs=1e-12), name
        assert got["K"] == pytest.approx(want["K"], rel=2e-3, abs=1e-6 * (1 + want["K0"])), name
        assert got["length"] == pytest.approx(want["length"], rel=1e-3), name
        assert abs(got["n_points"] - want["n_points"]) <= max(2, 0.03 * want["n_points"]), name
        assert abs(got["iterations"] - want["iterations"]) <= max(1, 0.05 * want["iterations"]), name
        assert got["reason"] == want["reason"], name


@pytest.mark.parametrize("index", range(0, 48, 4))
def test_compiled_engine_equals_reference(index):
    """Bit-identical to the original Python sweep: points, history, statistics, origins and radii."""
    for name, mesh, curve, params in _cases()[index : index + 4]:
        a = _smooth(mesh, curve, params, engine="compiled")
        b = _smooth(mesh, curve, params, engine="reference")
        assert a.curve.points == b.curve.points, name
        assert a.curve.closed == b.curve.closed
        assert a.history == b.history, name
        assert (a.reason, a.iterations, a.K0, a.K) == (b.reason, b.iterations, b.K0, b.K), name
        assert a.max_local_increase == b.max_local_increase, name
        assert np.array_equal(a.origins, b.origins) and np.array_equal(a.radii, b.radii), name
        assert a.params == b.params, name


def test_number_of_cases_and_engine_used():
    assert 40 <= len(_cases()) <= 48
    for name, mesh, curve, params in _cases()[::6]:
        solver = CurveSmoother(mesh)
        solver.smooth(curve, **params)
        assert solver._last_engine == "compiled", name


# ------------------------------------------------------------------------------------------------------------
# the engine's pieces of CPython arithmetic and the paths the cases above rarely take


def test_cpython_vector_norm_is_reproduced():
    """math.dist and math.hypot are CPython's own vector_norm, not sqrt(x² + y²): the engine's copy agrees
    to the last bit."""
    numba = pytest.importorskip("numba")
    from meshlines.methods import _lawonn2014_sweep as sw

    @numba.njit
    def norms(P, Q, out):
        for k in range(P.shape[0]):
            out[k, 0] = sw._dist3(P[k, 0], P[k, 1], P[k, 2], Q[k, 0], Q[k, 1], Q[k, 2])
            out[k, 1] = sw._hypot2(P[k, 0] - Q[k, 0], P[k, 1] - Q[k, 1])

    rng = np.random.default_rng(1)
    N = 20000
    scale = rng.choice([1e-9, 1e-3, 1.0, 1e4], size=(N, 1))
    P = rng.normal(size=(N, 3)) * scale
    Q = P + rng.normal(size=(N, 3)) * scale * rng.choice([1e-7, 1e-2, 1.0], size=(N, 1))
    Q[:100, 1:] = P[:100, 1:]  # zero differences
    out = np.empty((N, 2))
    norms(P, Q, out)
    ref = [(math.dist(p, q), math.hypot(p[0] - q[0], p[1] - q[1])) for p, q in zip(P.tolist(), Q.tolist())]
    assert np.array_equal(out, np.array(ref))


def test_cpython_set_order_is_reproduced():
    """_Run._range_abs sums over a Python set of indices; the engine sums in the same order."""
    numba = pytest.importorskip("numba")
    from meshlines.methods import _lawonn2014_sweep as sw

    @numba.njit
    def order(keys):
        out = np.empty(keys.size + 8, np.int64)
        size = 8
        while size <= 4 * (keys.size + 8):
            size <<= 1
        m = sw._set_order(keys, keys.size, out, np.empty(size, np.int64), np.empty(size, np.int64))
        return out[:m]

    rng = np.random.default_rng(2)
    for _ in range(400):
        n = int(rng.integers(4, 3000))
        lo = int(rng.integers(-5, n))
        width = int(rng.integers(1, min(n, 70)))
        keys = [k % n for k in range(lo, lo + width)]
        assert order(np.array(keys, np.int64)).tolist() == list({k for k in keys})
    shuffled = rng.permutation(500)[:37]
    assert order(shuffled.astype(np.int64)).tolist() == list({int(k) for k in shuffled})


def test_allowable_radii_equal_the_python_ones():
    """The compiled breadth-first radii (computeAllowableRegion) equal CurveSmoother.allowable_radius."""
    for name, mesh, curve, params in _cases()[::5]:
        res = CurveSmoother(mesh).smooth(curve, **params)
        pts = list(curve.points) + list(res.curve.points)
        for rings in (1, 2, 5):
            fast = CurveSmoother(mesh)
            fast._fill_radius_cache(pts, rings)
            slow = CurveSmoother(mesh)
            for sp in pts:
                assert fast._radius_cache[(sp, rings)] == slow.allowable_radius(sp, rings), name


def _same_runs(a, b):
    assert a.curve.points == b.curve.points
    assert a.history == b.history
    assert (a.reason, a.iterations, a.K0, a.K) == (b.reason, b.iterations, b.K0, b.K)
    assert a.max_local_increase == b.max_local_increase
    assert np.array_equal(a.origins, b.origins) and np.array_equal(a.radii, b.radii)


def test_callback_sees_the_same_curves():
    for name, mesh, curve, params in (_cases()[2], _cases()[26], _cases()[20]):
        seen = {"compiled": [], "reference": []}
        results = {}
        for engine, log in seen.items():
            record = dict(params, callback=lambda it, c, log=log: log.append((it, c.points)))
            results[engine] = _smooth(mesh, curve, record, engine)
        assert seen["compiled"] == seen["reference"], name
        assert [it for it, _ in seen["compiled"]] == list(range(1, results["compiled"].iterations + 1))
        _same_runs(results["compiled"], results["reference"])


def test_capacity_growth_changes_nothing(monkeypatch):
    """Curves that outgrow their arrays are redone from the start of the iteration on bigger ones."""
    from meshlines.methods import lawonn2014

    monkeypatch.setattr(lawonn2014._CompiledRun, "_capacity", staticmethod(lambda n: n))
    for _name, mesh, curve, params in (_cases()[2], _cases()[24], _cases()[44]):
        _same_runs(_smooth(mesh, curve, params, "compiled"), _smooth(mesh, curve, params, "reference"))


def test_fallback_to_the_reference(monkeypatch):
    """When the engine hands a run back (status FALLBACK), the reference runs it from the start: the same
    result, and the callback does not see an iteration twice."""
    from meshlines.methods import _lawonn2014_sweep as sw

    name, mesh, curve, params = _cases()[2]
    want = _smooth(mesh, curve, params, "reference")
    real_run = sw.run
    calls = []

    def flaky(M, prm, Pi, Pf, St, Sf, it0, it1, H):
        calls.append(it0)
        out = real_run(M, prm, Pi, Pf, St, Sf, it0, it1, H)
        return (out[0], out[1], sw.STATUS_FALLBACK) if it0 == 3 else out

    monkeypatch.setattr(sw, "run", flaky)
    seen = []
    solver = CurveSmoother(mesh)
    got = solver.smooth(curve, **params, callback=lambda it, c: seen.append(it))
    assert solver._last_engine == "fallback" and calls[:3] == [1, 2, 3]
    assert seen == list(range(1, want.iterations + 1))
    _same_runs(got, want)


def test_inputs_the_engine_leaves_to_the_reference():
    mesh = graph_grid(9, height=lambda x, y: 0.2 * x * x)
    a, b, c = 10, 20, 30  # (1, 1), (2, 2) and (3, 3) on the 9 x 9 grid: a diagonal edge path
    f = int(np.flatnonzero((mesh.F == a).any(1) & (mesh.F == b).any(1) & (mesh.F == 11).any(1))[0])
    bary = np.where(mesh.F[f] == 11, 0.6, 0.2)
    face_point = SurfacePoint.face_point(f, mesh.F[f], bary)
    curve = SurfaceCurve(
        mesh,
        [SurfacePoint.vertex(v) for v in (1, a)]
        + [face_point]
        + [SurfacePoint.vertex(v) for v in (b, c, 40)],
    )
    solver = CurveSmoother(mesh)
    res = solver.smooth(curve, t=0.0, iterations=5)
    assert solver._last_engine == "fallback"
    ref = _smooth(mesh, curve, dict(t=0.0, iterations=5), "reference")
    _same_runs(res, ref)
    solver = CurveSmoother(mesh)
    solver.smooth(dijkstra_curve(mesh, [a, 70, 16]), order="simultaneous", iterations=3)
    assert solver._last_engine == "fallback"
    solver._engine = "fortran"
    with pytest.raises(ValueError, match="^_engine: unknown option"):
        solver.smooth(dijkstra_curve(mesh, [a, 70, 16]), iterations=3)


if __name__ == "__main__":  # pragma: no cover - regenerates the frozen fingerprints
    if "--write" not in sys.argv:
        raise SystemExit("usage: python tests/methods/test_lawonn2014_engine.py --write")
    engine = "reference"
    out = {}
    for name, mesh, curve, params in cases():
        solver = CurveSmoother(mesh)
        if hasattr(solver, "_engine"):
            solver._engine = engine
        res = solver.smooth(curve, **params)
        out[name] = fingerprint(res)
        print(f"{name:45s} {res.reason:18s} it={res.iterations:3d} n={len(res.curve):4d} K={res.K:.6f}")  # noqa: T201
    DATA.write_text(json.dumps(out, indent=1) + "\n")
    assert math.isfinite(len(out))
