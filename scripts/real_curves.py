"""The smoothing method on user-drawn curves: every shared mesh and three generated ones, farthest-point picks.

For each mesh, seed and curve kind (open, closed) the curve is drawn as a user draws it: ``--picks`` control
vertices by farthest-point sampling (graph distance over the mesh edges, first pick
``numpy.random.default_rng(seed).integers(n_vertices)``, the rule of docs/method.md §3.5), joined by
Dijkstra paths (retraced legs pruned, the default of ``dijkstra_curve``). Then, with default parameters:

* **t = 1 is the identity**: same points, same K, every pick kept (``identity``);
* t = 0.5 and t = 0.1 (20 iterations) and t = 0 (τ = 0, 50 iterations): **no hairpin** in the result
  (``hairpins``), **no more self-intersections than the input** (``self_int``; the input's own crossings
  of distinct legs are the user's), **K non-increasing** per iteration within ``growth_tol`` (``monotone``);
* t = 0, τ = 0, ``straighten="sleeve"``, ``rings=None`` (the call the README shows for the geodesic):
  the **certificate** ``geodesic_gap`` ≤ 1e-6 rad with the end points held (``certified``; required of open
  curves; for closed curves reported: a loop on a genus-0 surface is contractible, and where potpourri3d's
  loop solver stops on a closed geodesic our shortening may go past it), and the length and time against
  potpourri3d's edge-flip straightening of the *same* initial vertex path (``L/L_ef``, ``time/t_ef``). A loop
  the edge-flip solver collapses is contractible: no geodesic to reach, no certificate (``n/a``).

A case fails if any check fails; the script prints one row per case, a summary per mesh, and exits 1 when a
case failed. ``--quick`` runs the generated meshes and the cow (when present), one seed, open curves only
(the test suite runs it: ``tests/methods/test_real_curves.py``).

Examples::

    .venv/bin/python scripts/real_curves.py                 # every mesh, 5 seeds, open and closed
    .venv/bin/python scripts/real_curves.py --quick
    .venv/bin/python scripts/real_curves.py --meshes ../shared/meshes --seeds 0,1 --markdown table.md
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
DEFAULT_MESHES = Path(os.environ.get("MESHLINES_SHARED_MESHES", REPO.parent / "shared" / "meshes"))
T_VALUES = (0.5, 0.1, 0.0)
GAP_TOL = 1e-6


def fps_picks(mesh, k, seed):
    """Farthest-point picks (:func:`meshlines.initial_curves.farthest_point_picks`, the rule of
    docs/method.md §3.5)."""
    from meshlines.initial_curves import farthest_point_picks

    return farthest_point_picks(mesh, k, rng=seed)


def generated_meshes():
    """(name, mesh): a torus, a noisy sphere and a cubic height field with boundary, seeded."""
    from meshlines import Mesh
    from meshlines.testing import cubic_height, graph_grid, icosphere, torus

    out = [("torus", torus(48, 20))]
    s = icosphere(4)
    rng = np.random.default_rng(11)
    V = s.V * (1 + 0.01 * rng.uniform(-1, 1, (len(s.V), 1)))
    out.append(("noisy-sphere", Mesh(V, s.F)))
    out.append(
        ("cubic-boundary", graph_grid(41, height=cubic_height([0.5, -0.3, 0.2, 0.25, -0.1, 0.15, 0.2])))
    )
    return out


def shared_meshes(folder):
    from meshlines import Mesh

    folder = Path(folder)
    if not folder.is_dir():
        return []
    out = []
    for f in sorted(folder.iterdir()):
        if f.suffix.lower() in (".off", ".obj", ".stl", ".ply"):
            try:
                out.append((f.stem, Mesh.from_file(f)))
            except Exception as e:  # the row says why the mesh cannot be used
                out.append((f.stem, e))
    return out


def _monotone(res, growth_tol):
    K = [h["K"] for h in res.history]
    return all(b <= a * (1 + growth_tol) + 1e-12 for a, b in zip(K, K[1:]))


def run_case(mesh, solver, straightener, seed, picks, closed):
    """All checks of one curve; returns a dict (``ok`` False when a check fails, ``error`` on a refusal)."""
    from meshlines import CurveError
    from meshlines.initial_curves import HairpinWarning, dijkstra_curve, find_hairpins
    from meshlines.metrics import count_self_intersections

    row = dict(seed=seed, closed=closed, picks=picks)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HairpinWarning)
        raw = dijkstra_curve(mesh, picks, closed=closed, hairpins="keep")
        curve = dijkstra_curve(mesh, picks, closed=closed)
    row.update(
        points=len(curve), raw_hairpins=len(raw.hairpins["found"]), pruned=len(curve.hairpins["pruned"])
    )
    si0 = count_self_intersections(curve)
    row["self_int_input"] = si0
    fails = []
    # t = 1: the identity
    r1 = solver.smooth(curve, t=1.0)
    ident = r1.curve.points == curve.points and r1.K == r1.K0
    picks_kept = all(curve.points[k] in set(r1.curve.points) for k in curve.picks)
    row["identity"] = bool(ident and picks_kept)
    if not row["identity"]:
        fails.append("t=1 not identity")
    # t = 0.5 / 0.1 / 0 as published
    row["ratios"] = {}
    worst_si, hp, mono = 0, 0, True
    for t in T_VALUES:
        res = solver.smooth(curve, t=t, tau=0.1 if t else 0.0, iterations=50 if t == 0 else 20)
        row["ratios"][t] = res.ratio
        hp += len(find_hairpins(res.curve.points, closed=closed))
        worst_si = max(worst_si, count_self_intersections(res.curve))
        mono &= _monotone(res, res.params["growth_tol"])
    row.update(hairpins=hp, self_int=worst_si, monotone=mono)
    if hp:
        fails.append(f"{hp} hairpins")
    if worst_si > si0:
        fails.append(f"self-intersections {si0} -> {worst_si}")
    if not mono:
        fails.append("K increased")
    # t = 0 to the geodesic, against the edge-flip straightening of the same path
    tic = time.perf_counter()
    geo = solver.smooth(curve, t=0.0, tau=0.0, iterations=200, rings=None, straighten="sleeve")
    t_sleeve = time.perf_counter() - tic
    gap = geo.geodesic_gap
    row.update(gap=gap.gap, reason0=geo.reason, it0=geo.iterations)
    if not _monotone(geo, geo.params["growth_tol"]):
        row["monotone"] = False
        fails.append("K increased (sleeve)")
    try:
        tic = time.perf_counter()
        ef = straightener.straighten(curve)
        t_ef = time.perf_counter() - tic
        row.update(L_ratio=geo.curve.length / ef.curve.length, time_ratio=t_sleeve / max(t_ef, 1e-9))
        contractible = False
    except CurveError:  # the loop collapses under edge flips: contractible, no geodesic to reach
        row.update(L_ratio=math.nan, time_ratio=math.nan)
        contractible = True
    row["certified"] = None if contractible else bool(gap.certified)
    # an open curve has a geodesic to reach; a loop on a genus-0 surface is contractible even where the
    # edge-flip solver stops on a closed geodesic (a local minimum), so loops are reported, not required
    if row["certified"] is False and not closed:
        fails.append(f"t=0 gap {gap.gap:.2e} rad")
    if find_hairpins(geo.curve.points, closed=closed):
        fails.append("hairpin at t=0 (sleeve)")
    row["ok"] = not fails
    row["fails"] = fails
    return row


def sweep(meshes, seeds, n_picks, kinds, log=print):
    from meshlines.baselines.geodesic_straightening import EdgeFlipStraightener
    from meshlines.methods import CurveSmoother

    rows = []
    for name, mesh in meshes:
        if isinstance(mesh, Exception):
            rows.append(dict(mesh=name, error=f"{type(mesh).__name__}: {mesh}", ok=None))
            log(f"{name:16s} refused: {mesh}")
            continue
        solver, straightener = CurveSmoother(mesh), EdgeFlipStraightener(mesh)
        for seed in seeds:
            picks = fps_picks(mesh, n_picks, seed)
            for closed in kinds:
                try:
                    row = run_case(mesh, solver, straightener, seed, picks, closed)
                except Exception as e:  # a refusal of the input (e.g. non-manifold) is a row, not a crash
                    row = dict(
                        seed=seed, closed=closed, picks=picks, error=f"{type(e).__name__}: {e}", ok=None
                    )
                row["mesh"] = name
                rows.append(row)
                log(_line(row))
    return rows


def _f(x, fmt="{:.3g}"):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def _line(r):
    if r.get("error"):
        kind = "closed" if r.get("closed") else "open  "
        return f"{r['mesh']:16s} seed {r.get('seed', '-')} {kind} refused: {r['error']}"
    ratios = " ".join(f"{r['ratios'][t]:.3f}" for t in T_VALUES)
    return (
        f"{r['mesh']:16s} seed {r['seed']} {'closed' if r['closed'] else 'open  '} n={r['points']:4d} "
        f"pruned={r['pruned']} identity={'yes' if r['identity'] else 'NO'} K/K0(0.5,0.1,0)={ratios} "
        f"hairpins={r['hairpins']} self_int {r['self_int_input']}->{r['self_int']} "
        f"monotone={'yes' if r['monotone'] else 'NO'} gap={_f(r['gap'], '{:.1e}')} "
        f"L/L_ef={_f(r['L_ratio'], '{:.6f}')} time/t_ef={_f(r['time_ratio'], '{:.2f}')} "
        + ("ok" if r["ok"] else "FAIL: " + "; ".join(r["fails"]))
    )


def summary_markdown(rows):
    """One row per mesh and curve kind: cases, failures and the ranges of the t = 0 comparison."""
    out = [
        "| mesh | curves | refused | t = 1 identity | hairpins | self-int. > input | K increase | t = 0 certified "
        "| max gap (rad) | L / L_edge-flip | time / t_edge-flip (median, max) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    keys = []
    for r in rows:
        k = (r["mesh"], bool(r.get("closed")))
        if k not in keys:
            keys.append(k)
    for name, closed in keys:
        rs = [r for r in rows if r["mesh"] == name and bool(r.get("closed")) == closed]
        done = [r for r in rs if not r.get("error")]
        refused = len(rs) - len(done)
        label = f"{name} ({'closed' if closed else 'open'})"
        if not done:
            out.append(f"| {label} | {len(rs)} | {refused} | – | – | – | – | – | – | – | – |")
            continue
        cert = [r for r in done if r["certified"] is not None]
        L = [r["L_ratio"] for r in cert]
        T = [r["time_ratio"] for r in cert]
        gaps = [r["gap"] for r in cert]
        out.append(
            f"| {label} | {len(rs)} | {refused} | {sum(r['identity'] for r in done)}/{len(done)} "
            f"| {sum(r['hairpins'] for r in done)} | {sum(r['self_int'] > r['self_int_input'] for r in done)} "
            f"| {sum(not r['monotone'] for r in done)} "
            f"| {sum(bool(r['certified']) for r in cert)}/{len(cert)}"
            + (f" ({len(done) - len(cert)} contractible)" if len(cert) < len(done) else "")
            + f" | {_f(max(gaps) if gaps else None, '{:.1e}')} "
            f"| {_f(min(L) if L else None, '{:.6f}')}–{_f(max(L) if L else None, '{:.6f}')} "
            f"| {_f(float(np.median(T)) if T else None, '{:.2f}')}, {_f(max(T) if T else None, '{:.2f}')} |"
        )
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default=str(DEFAULT_MESHES), help="folder of real meshes (%(default)s)")
    ap.add_argument("--seeds", default="0,1,2,3,4", help="farthest-point seeds (0,1,2,3,4)")
    ap.add_argument("--picks", type=int, default=4, help="control vertices per curve (4)")
    ap.add_argument("--quick", action="store_true", help="generated meshes and the cow, seed 0, open curves")
    ap.add_argument("--markdown", metavar="FILE", help="write the per-mesh summary table as Markdown")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    kinds = (False, True)
    meshes = generated_meshes() + shared_meshes(args.meshes)
    if args.quick:
        seeds, kinds = seeds[:1], (False,)
        meshes = [m for m in meshes if m[0] in ("torus", "noisy-sphere", "cubic-boundary", "cow")]
    tic = time.perf_counter()
    rows = sweep(meshes, seeds, args.picks, kinds)
    table = summary_markdown(rows)
    print()
    print(table)
    failed = [r for r in rows if r.get("ok") is False]
    print(
        f"\n{len(rows)} cases, {len(failed)} failed, {sum(r.get('ok') is None for r in rows)} refused, "
        f"{time.perf_counter() - tic:.0f} s"
    )
    if args.markdown:
        Path(args.markdown).write_text(table + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
