"""
Smooth a curve on a surface
===========================

The experiment behind Table 1 of Lawonn et al. (2014) in a few lines: a random cubic height field on a
41 × 41 grid (``docs/method.md`` §3.2), the zig-zag initial curve (§3.3), and the smoothing method for
t = 0.5, 0.1 and 0 with 100 iterations (§2). The ratio K'/K0 of the total absolute geodesic curvature after
and before smoothing approaches t, and the Hausdorff distance to the initial curve grows as t falls.

Run it as ``python examples/smoothing/plot_smooth_a_curve.py [FIGURE.png]``; it prints the numbers and saves
the figure (default ``smooth_a_curve.png`` in the current folder).
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.methods import CurveSmoother
from meshlines.metrics import hausdorff_distance
from meshlines.testing import vertex_curve

# %%
# The surface and the initial curve: vertex ids of a fixed edge path, the same on every surface.

surface = dg.random_cubic_surface(0.25, rng=7)
mesh = Mesh(surface.V, surface.F)
initial = vertex_curve(mesh, dg.table1_initial_path())

# %%
# Smooth it for three values of t. One solver per mesh caches the per-mesh data for all runs.

solver = CurveSmoother(mesh)
results = {t: solver.smooth(initial, t=t, tau=0.1, iterations=100) for t in (0.5, 0.1, 0.0)}
for t, res in results.items():
    d = hausdorff_distance(res.initial.positions, res.curve.positions, h=0.05)
    print(
        f"t = {t:3.1f}: K0 = {res.K0:5.2f}, K' = {res.K:5.2f}, K'/K0 = {res.ratio:.3f}, "
        f"d·10² = {100 * d:.2f}, {res.iterations} iterations ({res.reason})"
    )
    assert res.K < res.K0

# %%
# Plot a part of the curves seen from above, and K/K0 per iteration.

fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.6))
P = initial.positions
ax.plot(P[:, 0], P[:, 1], color="crimson", lw=2, label="initial")
for t, res in results.items():
    Q = res.curve.positions
    ax.plot(Q[:, 0], Q[:, 1], lw=1.4, label=f"t = {t}")
    bx.plot([h["K"] / res.K0 for h in res.history], label=f"t = {t}")
ax.set_xlim(-0.45, 0.15)
ax.set_ylim(-0.27, 0.07)
ax.set_aspect("equal")
ax.set_title("curves seen from above (detail)")
ax.legend(fontsize=8)
bx.set_xlabel("iteration")
bx.set_ylabel("K / K0")
bx.set_title("total curvature")
bx.legend(fontsize=8)
fig.tight_layout()

# %%
# Save the figure (the first command-line argument names the file).

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("smooth_a_curve.png")
fig.savefig(out, dpi=100)
print(f"figure saved to {out}")
