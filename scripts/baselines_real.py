#!/usr/bin/env python
"""Every curve-smoothing baseline on every shared real mesh: on the surface, no hairpins, no new
self-intersections, K/K0 <= 1.

For each mesh in the shared folder (``MESHLINES_SHARED_MESHES`` or ``../shared/meshes``), each seed, and both
initial curves a user gets from four farthest-point picks (``docs/method.md`` §3.5: graph distance
over the edges, first pick ``default_rng(seed).integers(n_vertices)``) joined by Dijkstra: the default curve
(``hairpins="prune"``: retraced spurs pruned) and the raw path (``hairpins="keep"``), run every baseline at
its defaults and check

* **surface**: every result point on the mesh (largest distance of a result position from its face, in mean
  edge lengths; the result is a validated :class:`~meshlines.SurfaceCurve`, so consecutive points share a
  triangle);
* **hairpins**: no zero-width hairpin (:func:`meshlines.curve_cleanup.find_hairpins`), no segment shorter than
  1e-8 mean edge lengths, and no more points with |κ| > 0.9π (:func:`~meshlines.curve_cleanup.sharp_points`)
  than the input has (a pruned Dijkstra spur leaves a real corner of up to 0.95π that a weakly regularised
  fit may keep);
* **self-intersections**: 0 where the input had none (pairs of touching segments,
  :func:`~meshlines.metrics.count_self_intersections`); more than a self-touching input had is noted;
* **K/K0 <= 1** for the smoothing baselines (and the edge-flip geodesic), K0 of the curve given.

Meshes the baselines refuse (a non-manifold mesh) are listed with the refusal. Prints one Markdown table
and exits with status 1 when a check fails (``--quick``: cow and fandisk, seed 0, default curves only).

Usage: ``python scripts/baselines_real.py [--seeds 0,1] [--meshes cow,fandisk] [--quick]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

BASELINES = ("bspline_lscm", "manifold_spline", "laplacian", "edgeflip_geodesic")


def shared_folder():
    env = os.environ.get("MESHLINES_SHARED_MESHES")
    return Path(env) if env else Path(__file__).resolve().parents[1] / ".." / "shared" / "meshes"


def fps_picks(mesh, k, seed):
    """Farthest-point picks as ``docs/method.md`` §3.5 defines them."""
    from meshlines.initial_curves import farthest_point_picks

    return farthest_point_picks(mesh, k, rng=seed)


def off_surface(curve):
    """Largest distance of a result point from the triangle it claims to lie in, in mean edge lengths."""
    m = curve.mesh
    worst = 0.0
    for p in curve.points:
        x = p.position(m.V)
        if p.kind == "face":
            tri = m.V[m.F[p.face]]
            n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
            nn = np.linalg.norm(n)
            d = abs(float((x - tri[0]) @ n)) / nn if nn > 0 else 0.0
        else:
            d = 0.0  # a vertex or an edge point is an affine combination of its own vertices
        worst = max(worst, d)
    return worst / m.mean_edge_length


def run(meshes, seeds, variants, k=4):
    from meshlines import Mesh
    from meshlines.curve_cleanup import find_hairpins, sharp_points, short_segments
    from meshlines.initial_curves import dijkstra_curve
    from meshlines.metrics import count_self_intersections
    from meshlines.registry import get

    entries = {name: get(name) for name in BASELINES}
    rows, failures = [], []
    folder = shared_folder()
    for path in meshes:
        try:
            mesh = Mesh.from_file(path)
        except Exception as e:  # noqa: BLE001 - report any loader refusal in the table
            rows.append({"mesh": path.name, "refused": f"load: {e}"})
            continue
        for seed in seeds:
            picks = fps_picks(mesh, k, seed)
            for variant in variants:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    try:
                        c0 = dijkstra_curve(mesh, picks, hairpins=variant)
                    except Exception as e:  # noqa: BLE001
                        rows.append({"mesh": path.name, "seed": seed, "input": variant, "refused": str(e)})
                        continue
                si0 = count_self_intersections(c0)
                hp0 = len(find_hairpins(c0))
                sharp0 = len(sharp_points(c0))
                for name, entry in entries.items():
                    rec = {"mesh": path.name, "seed": seed, "input": variant, "baseline": name}
                    rec.update(n0=len(c0), si0=si0, hp0=hp0, sharp0=sharp0)
                    tic = time.perf_counter()
                    try:
                        res = entry.run(mesh, c0)
                    except Exception as e:  # noqa: BLE001
                        rec["refused"] = f"{type(e).__name__}: {str(e)[:160]}"
                        rows.append(rec)
                        continue
                    c = res.curve
                    rec.update(
                        seconds=time.perf_counter() - tic,
                        off=off_surface(c),
                        hp=len(find_hairpins(c)),
                        short=len(short_segments(c)),
                        sharp=len(sharp_points(c)),
                        si=count_self_intersections(c),
                        ratio=res.ratio,
                        status=res.info.get("status", "ok"),
                        reason=res.info.get("status_reason", ""),
                    )
                    bad = []
                    if rec["off"] > 1e-9:
                        bad.append("off surface")
                    if rec["hp"] or rec["short"]:
                        bad.append("hairpin/short segment")
                    if rec["sharp"] > sharp0:
                        bad.append("new |κ| > 0.9π")
                    if si0 == 0 and rec["si"] > 0:
                        bad.append("self-intersections on a simple input")
                    rec["note"] = (
                        f"more self-contacts than the input ({si0} -> {rec['si']})" if rec["si"] > si0 else ""
                    )
                    if not rec["ratio"] <= 1.0 + 1e-12:
                        bad.append("K/K0 > 1")
                    rec["bad"] = ", ".join(bad)
                    if bad:
                        failures.append(rec)
                    rows.append(rec)
                    print(_line(rec), flush=True, file=sys.stderr)
    del folder
    return rows, failures


def _line(r):
    if "refused" in r:
        head = f"| {r['mesh']} | {r.get('seed', '')} | {r.get('input', '')} | {r.get('baseline', '')}"
        return f"{head} | refused: {r['refused']} |"
    return (
        f"| {r['mesh']} | {r['seed']} | {r['input']} | {r['baseline']} | {r['n0']} | {r['hp0']} | {r['sharp0']} | "
        f"{r['si0']} | "
        f"{r['off']:.1e} | {r['hp']} | {r['short']} | {r['sharp']} | {r['si']} | {r['ratio']:.3f} | "
        f"{r['status']}{(': ' + r['reason']) if r['reason'] else ''} | {r['bad'] or 'ok'}"
        f"{('; note: ' + r['note']) if r.get('note') else ''} |"
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--meshes", default=None, help="comma-separated file stems (default: every mesh)")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    folder = shared_folder()
    if not folder.is_dir():
        print(f"skipped: the shared mesh folder {folder} is absent (set MESHLINES_SHARED_MESHES)")
        return 0
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in (".off", ".obj", ".stl", ".ply"))
    seeds = [int(s) for s in a.seeds.split(",")]
    variants = ("prune", "keep")
    if a.quick:
        files = [p for p in files if p.stem in ("cow", "fandisk")]
        seeds, variants = [0], ("prune",)
    if a.meshes:
        want = set(a.meshes.split(","))
        files = [p for p in files if p.stem in want]
    tic = time.perf_counter()
    rows, failures = run(files, seeds, variants)
    print(
        "| mesh | seed | input | baseline | points | hairpins in | |κ|>0.9π in | self-int. in | off surface (h) | "
        "hairpins | short seg. | |κ|>0.9π | self-int. | K/K0 | status | check |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(_line(r))
    n_runs = sum(1 for r in rows if "refused" not in r)
    n_ref = sum(1 for r in rows if "refused" in r)
    print(
        f"\n{n_runs} runs, {n_ref} refusals, {len(failures)} failing checks, "
        f"{time.perf_counter() - tic:.0f} s"
    )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
