"""Compile and cache the numba kernels once: ``python -m meshlines._warmup`` (``make install`` runs it).

The compiled kernels (curvature kernel, line extraction, the smoothing engine and its strip straightening,
apparent ridges) are compiled
on first use and cached on disk. Doing that once after installing keeps the first real call, and worker
processes of a study that would otherwise all compile at the same time, from paying for it (about half a
minute in total on a 2-core machine).
"""

from __future__ import annotations

import time


def warm_up():
    """Run every compiled path once on small meshes; returns the seconds it took."""
    t0 = time.perf_counter()
    import meshlines.methods  # noqa: F401  (registers the line entries)
    from meshlines.diffgeo import DiffGeo
    from meshlines.initial_curves import dijkstra_curve
    from meshlines.methods import CurveSmoother
    from meshlines.registry import available, get
    from meshlines.testing import icosphere, torus

    m = icosphere(2)
    solver = CurveSmoother(m)
    for closed, picks in ((False, [0, 40, 100]), (True, [0, 40, 100])):
        # the raw path (hairpin kept): the hairpin removal (H2b) is compiled and run as well, quietly
        solver.smooth(dijkstra_curve(m, picks, closed=closed, hairpins="keep"), t=0.1, iterations=5)
    solver.smooth(dijkstra_curve(m, [0, 100]), t=0.0, iterations=2, straighten="sleeve")
    t = torus(24, 12)
    from meshlines import _kernels

    _kernels.face_geometry(t.V.astype(float), t.F.astype("int64"))  # what large meshes use
    geo = DiffGeo.of(t)
    geo.principal, geo.derivative_tensor, geo.dominant_derivative  # noqa: B018
    for name in available(role="lines"):
        entry = get(name)
        if entry.missing_requirements() or name == "image_space":
            continue
        entry.run(t)
        if "camera" in entry.defaults:
            entry.run(t, camera=(0.0, -6.0, 4.0))
    return time.perf_counter() - t0


def main():
    sec = warm_up()
    import sys

    sys.stdout.write(f"meshlines: compiled kernels ready ({sec:.1f} s)\n")


if __name__ == "__main__":
    main()
