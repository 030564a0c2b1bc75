"""
Add your own feature-line method
================================

A feature-line method in meshlines is two small pieces:

1. a function ``my_lines(mesh, *, ...) -> LineSet`` built from the shared kernel -- the per-mesh differential
   geometry :class:`meshlines.diffgeo.DiffGeo` (normals, curvature, its derivative, gradients) and the
   extractors of :mod:`meshlines.lines` (zero crossings, gated and sign-ambiguous variants, chaining,
   line-integral filtering);
2. a registry entry, a subclass of :class:`meshlines.registry.Entry` with ``role = "lines"``, a ``name``,
   a parameter grid, defaults and ``run(mesh, **params)``; :func:`meshlines.registry.register` adds it.

Registered entries run in studies and in the conformance test like the built-in ones. A separate package
publishes its entries through the entry-point group ``meshlines.lines`` and
:func:`meshlines.plugins.load_entry_points` registers them::

    # pyproject.toml of your package
    [project.entry-points."meshlines.lines"]
    parabolic = "my_package.parabolic:ParabolicLines"

Run it as ``python examples/lines/plot_add_your_own_method.py [FIGURE.png]``: it prints what it found and
saves the figure (default ``parabolic_lines.png`` in the current folder).

This example adds *parabolic lines*, the zero set of the Gaussian curvature ``K = κ1 κ2`` where the surface
changes from convex to saddle-shaped, and runs it on a torus: they are the top and bottom circles of the tube.
"""

import sys
from pathlib import Path

import numpy as np

import meshlines.datasets_gen as dg
from meshlines import Mesh, registry
from meshlines.diffgeo import DiffGeo
from meshlines.lines import zero_crossings

# %%
# The method: a per-vertex field, its zero set, a strength and a filter.


def parabolic_lines(mesh, *, threshold=0.5):
    """Zero set of the Gaussian curvature; keeps polylines with ``∫ |H| ds ≥ threshold`` (dimensionless)."""
    geo = DiffGeo.of(mesh)  # cached on the mesh: other methods reuse the same curvature
    lines = zero_crossings(
        mesh,
        geo.gaussian_curvature,
        strength=np.abs(geo.mean_curvature),
        label="parabolic",
        meta={"method": "parabolic_lines", "params": {"threshold": threshold}},
    )
    return lines.filter_integral(threshold)


# %%
# The registry entry.


class ParabolicLines(registry.Entry):
    """Registry entry for :func:`parabolic_lines`."""

    name = "example_parabolic_lines"
    role = "lines"
    description = "Parabolic lines: K = 0, filtered by the line integral of |H|"
    parameters = {"threshold": [0.0, 0.5, 2.0]}
    defaults = {"threshold": 0.5}

    def run(self, mesh, **params):
        return parabolic_lines(mesh, **self.check_params(params))


registry.register(ParabolicLines)

# %%
# Run it through the registry on a torus (R = 2, r = 0.7) and compare with the exact answer: K = 0 at the top
# and bottom of the tube, the circles of radius R at height ±r.

torus = dg.torus(2.0, 0.7, n_major=96, n_minor=48)
mesh = Mesh(torus.V, torus.F)
entry = registry.get("example_parabolic_lines")
lines = entry.run(mesh)
polys = lines.polylines()
P = lines.positions.reshape(-1, 3)
err = np.max(np.hypot(np.hypot(P[:, 0], P[:, 1]) - 2.0, np.abs(P[:, 2]) - 0.7))
print(
    f"{registry.config_id(entry.name, {'threshold': 0.5})}: {len(lines)} segments, {len(polys)} polylines, "
    f"closed: {[p.closed for p in polys]}, max distance to the exact circles {err:.2e}"
)
assert len(polys) == 2 and err < 1e-2

# %%
# Draw the lines on the surface.

import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

fig = plt.figure(figsize=(7, 4))
ax = fig.add_subplot(projection="3d", computed_zorder=False)  # the lines on top of the translucent surface
ax.plot_trisurf(*mesh.V.T, triangles=mesh.F, color="0.85", linewidth=0, alpha=0.5, zorder=1)
ax.add_collection3d(Line3DCollection(lines.positions, colors="crimson", linewidths=2, zorder=2))
ax.set_box_aspect((1, 1, 0.35))
ax.set_axis_off()
ax.set_title("Parabolic lines (K = 0) of a torus")

# %%
# Save the figure (the first command-line argument names the file).

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("parabolic_lines.png")
fig.savefig(out, dpi=100, bbox_inches="tight")
print(f"figure saved to {out}")
