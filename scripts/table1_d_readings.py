"""Readings of Table 1's d: the symmetric Hausdorff distance against its one-sided parts, the vertex sets
and the (x, y) projection, on the smoothing results of the defaults.

    .venv/bin/python scripts/table1_d_readings.py --surfaces 6

Prints, per Table 1 setting, the means over ``--surfaces`` surfaces (seeds 777 + k + 100·setting) of K'/K0 and
of d·10² under each reading. The paper's t = 0.5 rows need d 2–7× below ours; a reading that explained them
would have to move d by that factor.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.spatial import cKDTree

from meshlines.methods.lawonn2014 import smooth_curve
from meshlines.metrics import directed_hausdorff_distance, hausdorff_distance
from meshlines.studies.datasets import build_dataset

SETTINGS = {
    "clean": (0.25, 0.0, 0.0),
    "p": (0.25, 0.01, 0.0),
    "g": (0.25, 0.0, 0.01),
    "heavy": (0.75, 0.02, 0.03),
}
ROWS = [(20, 0.5, "clean"), (20, 0.0, "clean"), (100, 0.5, "clean"), (100, 0.1, "clean"), (100, 0.0, "clean"),
        (100, 0.5, "p"), (100, 0.1, "p"), (100, 0.0, "p"), (100, 0.5, "g"), (100, 0.0, "g"),
        (100, 0.5, "heavy"), (100, 0.0, "heavy")]  # fmt: skip


def _flat(P):
    return np.c_[P[:, :2], np.zeros(len(P))]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--surfaces", type=int, default=6)
    a = ap.parse_args(argv)
    print("n    t    setting  K'/K0   d: symmetric  old->new  new->old  vertex sets  (x, y)   (·10²)")
    for n, t, s in ROWS:
        delta, gp, gg = SETTINGS[s]
        acc = []
        for k in range(a.surfaces):
            params = {"delta": delta, "parametric_noise": gp, "geometric_noise": gg}
            p = build_dataset("cubic_polynomial", params, rng=777 + k + 100 * list(SETTINGS).index(s))
            r = smooth_curve(p.mesh, p.curve, t=t, iterations=n)
            A, B = p.curve.polyline(), r.curve.polyline()
            verts = max(cKDTree(B).query(A)[0].max(), cKDTree(A).query(B)[0].max())
            acc.append((r.K / r.K0, hausdorff_distance(A, B, h=0.05), directed_hausdorff_distance(A, B, h=0.05),
                        directed_hausdorff_distance(B, A, h=0.05), verts,
                        hausdorff_distance(_flat(A), _flat(B), h=0.05)))  # fmt: skip
        m = np.mean(acc, axis=0)
        d = "  ".join(f"{100 * x:8.2f}" for x in m[1:])
        print(f"{n:<4d} {t:<4.1f} {s:<8s} {m[0]:6.3f}  {d}", flush=True)


if __name__ == "__main__":
    main()
