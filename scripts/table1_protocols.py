"""Readings of the Table 1 noise protocol (H4/H5): K0 per noise setting, its spread, and the full scorecard.

For each reading (a set of ``cubic_polynomial`` dataset options) print K0 (mean ± sd over ``--surfaces``
surfaces) for the four noise settings of Table 1 beside the paper's row means, how many of the 15 rows' K0
lie within 5 %, and whether the spread of the paper's three row means per noise setting is plausible for
50 independent surfaces with our per-surface sd (χ² with 2 degrees of freedom, p-value). ``--table1`` also
runs the whole Table 1 study (750 runs) with the reading and prints its scorecard.

    .venv/bin/python scripts/table1_protocols.py --surfaces 50
    .venv/bin/python scripts/table1_protocols.py --readings unit_square --table1 --workers 2

Surfaces: seeds 20200000 + 1000·setting + k (independent of the studies' seeds).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from meshlines.metrics import total_curvature
from meshlines.studies.datasets import build_dataset

SETTINGS = {  # name: (delta, gamma_p, gamma_g, the paper's K0 row means, Table 1 rows)
    "clean": (0.25, 0.0, 0.0, (13.41, 13.38, 13.40, 13.39, 13.41, 13.37), (1, 2, 3, 4, 5, 6)),
    "p0.01": (0.25, 0.01, 0.0, (21.75, 20.18, 22.05), (7, 8, 9)),
    "g0.01": (0.25, 0.0, 0.01, (14.31, 14.32, 14.17), (10, 11, 12)),
    "heavy": (0.75, 0.02, 0.03, (28.52, 30.68, 30.13), (13, 14, 15)),
}

READINGS = {
    "fixed": {},  # the default: the fixed (h h d d) x 9 path, U[-g, g], noise on every vertex
    "gaussian": {"noise_distribution": "gaussian"},
    "unit_square": {"parametric_units": "unit_square"},
    "dijkstra4": {"curve_after_noise": 4},
    "dijkstra8": {"curve_after_noise": 8},
    "delaunay1": {"curve_after_noise": 1, "retriangulate": True},
    "delaunay2": {"curve_after_noise": 2, "retriangulate": True},
    "delaunay4": {"curve_after_noise": 4, "retriangulate": True},
    "resample_folds": {"folds": "resample"},
}


def k0_table(opts, surfaces):
    out = {}
    for si, (name, (delta, gp, gg, paper, rows)) in enumerate(SETTINGS.items()):
        ks = []
        for k in range(surfaces):
            params = dict(delta=delta, parametric_noise=gp, geometric_noise=gg, **opts)
            p = build_dataset("cubic_polynomial", params, rng=20200000 + 1000 * si + k)
            ks.append(total_curvature(p.curve))
        ks = np.asarray(ks)
        m, sd = float(ks.mean()), float(ks.std(ddof=1))
        within = [abs(m / q - 1) <= 0.05 for q in paper]
        pm = np.asarray(paper)
        # spread of the paper's row means if each were a mean of 50 surfaces with our sd
        chi2 = float(((pm - pm.mean()) ** 2).sum() / (sd**2 / 50)) if sd > 0 else math.inf
        dof = len(pm) - 1
        pval = _chi2_sf(chi2, dof)
        out[name] = dict(mean=m, sd=sd, paper=paper, rows=rows, within=within, chi2=chi2, p=pval)
    return out


def _chi2_sf(x, k):
    from scipy.stats import chi2

    return float(chi2.sf(x, k))


def run_table1(opts, workers):
    """Run the table1 study with the reading's dataset options; return its scorecard lines."""
    src = Path(__file__).resolve().parents[1] / "studies" / "configs" / "table1.toml"
    text = src.read_text(encoding="utf-8")
    extra = "".join(
        f", {k} = {json.dumps(v) if not isinstance(v, bool) else str(v).lower()}" for k, v in opts.items()
    )
    text = text.replace('curve = "hhdd9", n = 41 }', f'curve = "hhdd9", n = 41{extra} }}', 1)
    text = text.replace('name = "table1"', 'name = "table1-protocol"', 1)
    with tempfile.TemporaryDirectory() as d:
        toml = Path(d) / "table1-protocol.toml"
        toml.write_text(text, encoding="utf-8")
        store, csv = Path(d) / "t.sqlite", Path(d) / "t.csv"
        exe = [sys.executable, "-m", "meshlines"]
        subprocess.run(
            [*exe, "study", "run", str(toml), "--store", str(store), "--workers", str(workers), "-q"],
            check=True,
        )
        subprocess.run(
            [*exe, "study", "export", str(toml), "--store", str(store), "--csv", str(csv)],
            check=True,
            capture_output=True,
        )
        score = Path(__file__).with_name("table1_scorecard.py")
        res = subprocess.run(
            [sys.executable, str(score), str(csv)], check=True, capture_output=True, text=True
        )
        return res.stdout


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--readings", nargs="+", default=list(READINGS), choices=list(READINGS))
    ap.add_argument("--surfaces", type=int, default=50)
    ap.add_argument("--table1", action="store_true", help="also run the full Table 1 study with each reading")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    print("reading          " + "  ".join(f"{s:>22s}" for s in SETTINGS) + "   K0 rows within 5 %")
    print("paper            " + "  ".join(f"{np.mean(v[3]):14.2f} (rows)  " for v in SETTINGS.values()))
    for name in a.readings:
        tab = k0_table(READINGS[name], a.surfaces)
        cells = "  ".join(f"{t['mean']:7.2f} ± {t['sd']:4.2f} p={t['p']:.0e}" for t in tab.values())
        n_ok = sum(sum(t["within"]) for t in tab.values())
        print(f"{name:16s} {cells}   {n_ok}/15", flush=True)
        if a.table1:
            print(run_table1(READINGS[name], a.workers), flush=True)


if __name__ == "__main__":
    main()
