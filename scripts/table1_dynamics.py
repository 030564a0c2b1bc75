"""Table 1 dynamics of candidate readings: K/K0 and d per iteration on a few surfaces per setting.

For each candidate (a set of ``lawonn2014`` options) and each Table 1 noise setting, smooth the (h h d d) × 9
zig-zag on ``--surfaces`` random cubic surfaces at t = 0.5, 0.1, 0 for 100 iterations, recording K and the
Hausdorff distance d to the initial curve after every iteration. One 100-iteration run gives the n = 20 row
(its state after iteration 20; the abort tests do not depend on the budget) and the n = 100 row. Prints the
rows K0 / K'/K0 / d·10² beside the paper's, the scorecard verdicts (K'/K0 ± 0.05, d × 1.5, K0 ± 5 %), and
writes the trajectories as JSON (``--out``) for the K/K0-against-d plot (``--plot``).

    .venv/bin/python scripts/table1_dynamics.py --candidates base none --surfaces 8 --plot dyn.png

Candidates are names of ``CANDIDATES`` (relative to the earlier defaults ``BASE``), optionally with
``:key=value,...`` overrides, e.g. ``none:max_step=0.0175`` (the current defaults).

Surfaces: seeds 20190000 + 1000·setting + k (independent of the studies' seeds).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from meshlines.methods import CurveSmoother
from meshlines.metrics import hausdorff_distance
from meshlines.studies.datasets import build_dataset

PAPER = [  # row, n, t, setting, K0, K', ratio, d·10²
    (1, 20, 0.5, "clean", 13.41, 6.47, 0.48, 0.82),
    (2, 20, 0.1, "clean", 13.38, 4.98, 0.37, 1.39),
    (3, 20, 0.0, "clean", 13.40, 4.98, 0.37, 1.40),
    (4, 100, 0.5, "clean", 13.39, 6.48, 0.48, 0.82),
    (5, 100, 0.1, "clean", 13.41, 1.41, 0.11, 3.17),
    (6, 100, 0.0, "clean", 13.37, 0.36, 0.03, 3.86),
    (7, 100, 0.5, "p", 21.75, 10.37, 0.48, 0.41),
    (8, 100, 0.1, "p", 20.18, 1.98, 0.10, 3.03),
    (9, 100, 0.0, "p", 22.05, 0.45, 0.02, 3.92),
    (10, 100, 0.5, "g", 14.31, 6.68, 0.47, 0.74),
    (11, 100, 0.1, "g", 14.32, 1.44, 0.10, 3.19),
    (12, 100, 0.0, "g", 14.17, 0.32, 0.04, 3.83),
    (13, 100, 0.5, "heavy", 28.52, 12.38, 0.44, 0.57),
    (14, 100, 0.1, "heavy", 30.68, 2.98, 0.10, 1.53),
    (15, 100, 0.0, "heavy", 30.13, 0.87, 0.03, 3.47),
]
SETTINGS = {
    "clean": dict(delta=0.25),
    "p": dict(delta=0.25, parametric_noise=0.01),
    "g": dict(delta=0.25, geometric_noise=0.01),
    "heavy": dict(delta=0.75, parametric_noise=0.02, geometric_noise=0.03),
}
BASE = dict(tau=0.1, rings=2, step="bounded", max_step=0.015, safeguard_tol=0.05, target_band="tau")
CANDIDATES = {
    "base": {},
    "none": dict(target_band="none"),
    "bfull": dict(step="bounded_full"),
    "bfull-none": dict(step="bounded_full", target_band="none"),
    "shrink": dict(desired="shrink"),
    "shrink-none": dict(desired="shrink", target_band="none"),
    "shrink-bfull-none": dict(desired="shrink", step="bounded_full", target_band="none"),
    "fb": dict(target_band="none", max_step=0.0175, full_below=0.15),
    "fb-shrink": dict(target_band="none", max_step=0.0175, full_below=0.15, desired="shrink"),
    "fm": dict(fan_merge="bounded"),
    "fm-none": dict(fan_merge="bounded", target_band="none"),
    "fm-shrink": dict(fan_merge="bounded", desired="shrink"),
    "fm-shrink-none": dict(fan_merge="bounded", desired="shrink", target_band="none"),
    "fm-bfull": dict(fan_merge="bounded", step="bounded_full"),
    "lowpass": dict(desired="lowpass", target_band="none"),
}


def parse_candidate(name):
    """``name`` from CANDIDATES, optionally followed by ``:key=value,...`` overrides (e.g. ``none:max_step=0.02``)."""
    base, _, extra = name.partition(":")
    opts = dict(BASE, **CANDIDATES[base])
    for kv in filter(None, extra.split(",")):
        k, v = kv.split("=")
        try:
            v = float(v) if "." in v or "e" in v else int(v)
        except ValueError:
            pass
        opts[k] = v
    return opts


def run_one(problem, solver, opts, t, iters=100):
    curves = []

    def cb(it, curve):
        curves.append(curve)

    res = solver.smooth(problem.curve, t=t, iterations=iters, callback=cb, **opts)
    Ks = [h["K"] for h in res.history]
    # d after every 5th iteration, after iteration 20 and at the end (NaN elsewhere)
    keep = {len(curves), min(20, len(curves))} | set(range(5, len(curves) + 1, 5))
    d = [0.0] + [math.nan] * len(curves)
    for it in keep:
        if it >= 1:
            d[it] = float(hausdorff_distance(problem.curve, curves[it - 1], h=problem.h))
    return dict(K0=res.K0, K=Ks, d=d, reason=res.reason)


def at(run, n):
    """K and d after n iterations (the last state if the run stopped earlier)."""
    k = min(n, len(run["K"]) - 1)
    return run["K"][k], run["d"][k]


def evaluate(cand, surfaces, settings, engine, curve="hhdd9", pattern=None):
    CurveSmoother._engine = engine
    opts = parse_candidate(cand)
    runs = {}
    for si, (sname, sparams) in enumerate(SETTINGS.items()):
        if sname not in settings:
            continue
        for k in range(surfaces):
            prob = build_dataset("cubic_polynomial", dict(sparams, curve=curve), rng=20190000 + 1000 * si + k)
            if (
                pattern is not None
            ):  # a zig-zag "PAT*R" instead of the dataset's curve (noise on all vertices)
                from meshlines import SurfaceCurve, SurfacePoint
                from meshlines.datasets_gen import zigzag_path

                pat, _, rep = pattern.partition("*")
                path = zigzag_path(pat, int(rep or 1))
                prob.curve = SurfaceCurve(prob.mesh, [SurfacePoint.vertex(int(v)) for v in path])
            solver = CurveSmoother(prob.mesh)
            for t in (0.5, 0.1, 0.0):
                runs[(sname, t, k)] = run_one(prob, solver, opts, t)
    rows = []
    for row, n, t, sname, K0p, _Kp, rp, dp in PAPER:
        if sname not in settings:
            continue
        K0s, Ks, ds = [], [], []
        for k in range(surfaces):
            r = runs[(sname, t, k)]
            K, d = at(r, n)
            K0s.append(r["K0"])
            Ks.append(K)
            ds.append(100 * d)
        K0, K, d = float(np.mean(K0s)), float(np.mean(Ks)), float(np.mean(ds))
        ratio = K / K0
        ok = dict(
            K0=abs(K0 - K0p) <= 0.05 * K0p,
            ratio=abs(ratio - rp) <= 0.05,
            d=dp / 1.5 <= d <= 1.5 * dp,
        )
        rows.append(dict(row=row, K0=K0, ratio=ratio, d=d, K0p=K0p, rp=rp, dp=dp, ok=ok))
    return rows, runs


def _bound_curve():
    """(K/K0, d·10²) of the planar lower bound for the (h h d d) zig-zag (docs/reconstruction.md): a curve
    within d of it turns at least 4·atan(4(a − d)/P) per period, the zig-zag π/2 (a = 0.0224, P = 0.224)."""
    a, P = 0.0224, 0.2236
    d = np.linspace(0.0, a, 60)
    r = 4 * np.arctan(4 * (a - d) / P) / (4 * np.arctan(4 * a / P))
    return r, 100 * d


def plot(dump, path, setting="clean"):
    """K/K0 against d·10² per iteration: the t = 0 runs' mean trajectory of each candidate (every 5th
    iteration), the means where its t = 0.5 runs stop and its t = 0.1 runs after 20 and 100 iterations, the
    paper's points and the planar bound."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), dpi=100)
    for ci, (cand, runs) in enumerate(dump.items()):
        col = f"C{ci % 10}"
        zero = [v for k, v in runs.items() if k.startswith(f"{setting}|0.0|")]
        its = [
            i for i in range(0, 101, 5) if all(i < len(v["K"]) and not math.isnan(v["d"][i]) for v in zero)
        ]
        xs = [np.mean([v["K"][i] / v["K0"] for v in zero]) for i in its]
        ys = [np.mean([100 * v["d"][i] for v in zero]) for i in its]
        ax.plot(ys, xs, "-", color=col, lw=1, label=cand)
        for t, n, mk in ((0.5, 100, "o"), (0.1, 20, "s"), (0.1, 100, "^")):
            sel = [v for k, v in runs.items() if k.startswith(f"{setting}|{t}|")]
            pts = [at(v, n) for v in sel]
            k0 = np.mean([v["K0"] for v in sel])
            ax.plot(
                np.mean([100 * d for _, d in pts]), np.mean([K for K, _ in pts]) / k0, mk, color=col, ms=5
            )
    paper = {"clean": [(0.82, 0.48), (1.40, 0.37), (3.17, 0.11), (3.86, 0.03)]}.get(setting, [])
    for dd, rr in paper:
        ax.plot(dd, rr, "k*", ms=12)
    r, d = _bound_curve()
    ax.plot(d, r, "k--", lw=1, label="planar bound (any curve)")
    ax.set_xlabel("d·10² (Hausdorff distance to the initial curve)")
    ax.set_ylabel("K/K0")
    ax.set_title(
        f"{setting}: t = 0 trajectories (lines), t = 0.5 stop (o), t = 0.1 at n = 20 (s) / 100 (^); paper *"
    )
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--candidates", nargs="+", default=["base"])
    ap.add_argument("--surfaces", type=int, default=8)
    ap.add_argument("--settings", nargs="+", default=["clean", "p", "g"])
    ap.add_argument("--engine", default="reference", choices=["reference", "compiled"])
    ap.add_argument("--out", default=None, help="JSON file for the trajectories")
    ap.add_argument("--curve", default="hhdd9", help="initial path of the cubic_polynomial dataset")
    ap.add_argument("--pattern", default=None, help='zig-zag "PAT*R" (e.g. "hhd*9") instead of --curve')
    ap.add_argument("--plot", default=None, help="PNG of K/K0 against d per iteration (clean setting)")
    a = ap.parse_args(argv)
    dump = {}
    for cand in a.candidates:
        tic = time.time()
        rows, runs = evaluate(cand, a.surfaces, a.settings, a.engine, a.curve, a.pattern)
        npass = sum(all(r["ok"].values()) for r in rows)
        print(f"== {cand}  ({time.time() - tic:.0f} s)  pass {npass}/{len(rows)}")
        for r in rows:
            flag = "".join("." if r["ok"][q] else q[0] for q in ("K0", "ratio", "d"))
            print(
                f"  {r['row']:2d}  K0 {r['K0']:6.2f}/{r['K0p']:5.2f}  ratio {r['ratio']:.3f}/{r['rp']:.2f}"
                f"  d {r['d']:5.2f}/{r['dp']:4.2f}  {flag}"
            )
        dump[cand] = {f"{s}|{t}|{k}": v for (s, t, k), v in runs.items()}
        sys.stdout.flush()
    if a.out:
        with open(a.out, "w") as f:
            json.dump(dump, f)
    if a.plot:
        plot(dump, a.plot)


if __name__ == "__main__":
    main()
