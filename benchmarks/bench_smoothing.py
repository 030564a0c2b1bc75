"""Benchmark of the Lawonn et al. (2014) smoothing method; prints a table of figures.

Workloads (issue targets in brackets). "loop" is ``SmoothingResult.seconds`` (the main loop, after the
per-mesh and per-curve precomputation); "call" is the whole ``smooth()`` call on a new solver, including the
per-mesh tables, the allowable radii and the initial curvatures. Every workload is also timed with the
original Python sweep (``engine = "reference"``, the implementation before the compiled engine) in the same
run, unless ``--no-reference``.

  table1    one Table 1 run: 41x41 cubic surface (delta = 0.25), the (h h d d) x 9 zig-zag, 100 iterations
            [well under 50 ms for every t]
  long1000  20 iterations of a ~1000-point curve on a ~1M-face mesh, cold (first run on a new solver: lazy
            per-mesh caches filled) and warm (second run on the same solver) [< 0.5 s after precomputation]
  geodesic  t = 0 on a long Dijkstra path (~100k faces), large allowable region (rings = 60), next to
            potpourri3d's EdgeFlipGeodesicSolver on the same path in the same run [<= 3x its time, length
            within 0.5 %]; also with straighten="sleeve" (strip shortest paths with vertex releases)
  compile   the numba engine: first call in a fresh process with an empty cache (compilation), with the
            cache filled (loading), and a warm call (full runs only)

Run:  python benchmarks/bench_smoothing.py [--quick] [--no-reference] [--no-compile]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.initial_curves import dijkstra_curve
from meshlines.methods import CurveSmoother
from meshlines.testing import cubic_height, zigzag_path


def grid(n, height, extent=1.0):
    xs = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(xs, xs)
    x, y = X.ravel(), Y.ravel()
    j, i = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (j * n + i).ravel()
    F = np.r_[np.c_[a, a + 1, a + n + 1], np.c_[a, a + n + 1, a + n]]
    return Mesh(np.c_[x, y, height(x, y)], F)


def median_time(fn, repeats):
    ts = []
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def solver_for(mesh, engine):
    solver = CurveSmoother(mesh)
    solver._engine = engine
    return solver


def timed_smooth(mesh, curve, engine, **params):
    """(loop seconds, whole-call seconds, result) of one smooth() call on a new solver."""
    t0 = time.perf_counter()
    solver = solver_for(mesh, engine)
    res = solver.smooth(curve, **params)
    return res.seconds, time.perf_counter() - t0, res


def bench_table1(repeats, engines):
    rows = []
    warm = grid(11, lambda x, y: 0 * x)  # load the compiled engine before timing
    CurveSmoother(warm).smooth([12, 100], iterations=2)
    for t in (0.5, 0.1, 0.0):
        for engine in engines:
            rng = np.random.default_rng(0)  # the same surfaces for both engines
            loops, calls = [], []
            for _ in range(repeats):
                mesh = grid(41, cubic_height(rng.uniform(-0.25, 0.25, 7)))
                curve = SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in zigzag_path()])
                loop, call, res = timed_smooth(mesh, curve, engine, t=t, iterations=100)
                loops.append(loop)
                calls.append(call)
            rows.append(
                (
                    f"table1 t={t} {engine}",
                    statistics.median(loops),
                    f"call {1e3 * statistics.median(calls):.1f} ms; {res.iterations} it, {res.reason}, "
                    f"K/K0 {res.ratio:.3f}",
                )
            )
    return rows


def bench_long(n_grid, engines):
    mesh = grid(n_grid, lambda x, y: 0.15 * np.sin(3 * x) * np.cos(2 * y))
    n = n_grid
    ctrl = [int(n * 0.1) * n + int(n * 0.1), int(n * 0.5) * n + int(n * 0.8), int(n * 0.9) * n + int(n * 0.3)]
    curve = dijkstra_curve(mesh, ctrl)
    rows = []
    for engine in engines:
        solver = solver_for(mesh, engine)
        t0 = time.perf_counter()
        cold = solver.smooth(curve, t=0.1, iterations=20)
        cold_call = time.perf_counter() - t0
        warms = []
        for _ in range(3 if engine == "compiled" else 1):
            t0 = time.perf_counter()
            warm = solver.smooth(curve, t=0.1, iterations=20)
            warms.append((warm.seconds, time.perf_counter() - t0))
        loop, call = statistics.median(w[0] for w in warms), statistics.median(w[1] for w in warms)
        # peak Python memory of one more run, measured separately (tracemalloc slows the interpreter)
        tracemalloc.start()
        solver.smooth(curve, t=0.1, iterations=20)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rows += [
            (
                f"long{len(curve)} cold {engine} ({mesh.n_faces} faces)",
                cold.seconds,
                f"call {cold_call:.3f} s (incl. per-mesh tables); traced peak {peak / 2**20:.1f} MiB",
            ),
            (
                f"long{len(curve)} warm {engine}",
                loop,
                f"call {call:.3f} s; {warm.iterations} it, {warm.reason}",
            ),
        ]
    return rows


def bench_geodesic(n_grid, iterations, engines):
    rows = []
    mesh = grid(n_grid, lambda x, y: 0.3 * (x * x - y * y))
    n = n_grid
    curve = dijkstra_curve(mesh, [int(n * 0.1) * n + int(n * 0.05), int(n * 0.5) * n + int(n * 0.9)])
    params = dict(t=0.0, tau=0.0, iterations=iterations, rings=60, step="desired")
    try:
        import potpourri3d as pp3d
    except ImportError:
        pp3d = None
    L = t_ref = None
    if pp3d is not None:
        path = [p.verts[0] for p in curve]
        t_ref, P = median_time(
            lambda: pp3d.EdgeFlipGeodesicSolver(mesh.V, mesh.F).find_geodesic_path_poly(path), 3
        )
        L = float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())
    for engine in engines:
        loop, call, res = timed_smooth(mesh, curve, engine, **params)
        note = f"call {call:.3f} s; {res.iterations} it, {res.reason}, L={res.curve.length:.5f}"
        if L is not None:
            note += (
                f"; vs edge-flip: loop {loop / t_ref:.2f}x, call {call / t_ref:.2f}x its time, "
                f"length {100 * (res.curve.length - L) / L:+.3f} %"
            )
        rows.append((f"geodesic {engine} ({len(curve)} pts, {mesh.n_faces} faces)", loop, note))
    # the same workload with the strip shortest-path acceleration (its sweeps run in the Python reference)
    _, first, _ = timed_smooth(mesh, curve, "compiled", straighten="sleeve", **params)
    loop, call, res = timed_smooth(mesh, curve, "compiled", straighten="sleeve", **params)
    note = f"call {call:.3f} s (first in the process {first:.3f} s: loads its compiled kernel)"
    note += f"; {res.iterations} it, {res.reason}, L={res.curve.length:.5f}"
    if L is not None:
        note += (
            f"; vs edge-flip: loop {loop / t_ref:.2f}x, call {call / t_ref:.2f}x its time, "
            f"length {100 * (res.curve.length - L) / L:+.4f} %"
        )
    rows.append((f'geodesic straighten="sleeve" ({len(curve)} pts)', loop, note))
    if pp3d is None:
        rows.append(("geodesic potpourri3d", float("nan"), "potpourri3d not installed"))
    else:
        rows.append(("geodesic potpourri3d edge-flip (incl. setup)", t_ref, f"L={L:.5f}"))
    return rows


_FIRST_CALL = """
import time
import numpy as np
from meshlines.methods import smooth_curve
from meshlines.testing import grid
from meshlines import Mesh
V, F = grid(10)
mesh = Mesh(V, F)
t0 = time.perf_counter()
smooth_curve(mesh, [12, 98], iterations=2)
t1 = time.perf_counter()
smooth_curve(mesh, [12, 98], iterations=2)
print(t1 - t0, time.perf_counter() - t1)
"""


def bench_compile():
    """First smooth() call in a fresh process: compiling (empty numba cache), loading the cache; warm call."""
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("compile (empty cache)", "cache load"):
            out = subprocess.run(
                [sys.executable, "-c", _FIRST_CALL], env=env, capture_output=True, text=True, check=True
            )
            first, second = (float(x) for x in out.stdout.split())
            rows.append(
                (f"numba engine, first call: {label}", first, f"then a warm call: {1e3 * second:.2f} ms")
            )
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    ap.add_argument("--no-reference", action="store_true", help="skip the original Python sweep")
    ap.add_argument("--no-compile", action="store_true", help="skip the numba compile/cache-load timing")
    args = ap.parse_args(argv)
    engines = ("compiled",) if args.no_reference else ("compiled", "reference")
    rows = bench_table1(1 if args.quick else 5, engines)
    rows += bench_long(40 if args.quick else 708, engines)
    rows += bench_geodesic(30, 100, engines) if args.quick else bench_geodesic(224, 2000, engines)
    if not (args.quick or args.no_compile):
        rows += bench_compile()
    w = max(len(r[0]) for r in rows)
    print(f"{'workload':<{w}}  {'median s':>9}  notes")
    for name, sec, note in rows:
        print(f"{name:<{w}}  {sec:9.4f}  {note}")


if __name__ == "__main__":
    main()
