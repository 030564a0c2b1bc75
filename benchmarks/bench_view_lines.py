"""Benchmark of the view-dependent feature lines for one view on a ~1M-face mesh; prints a table.

The mesh is a torus with 1000 x 500 vertices (1,000,000 faces; --quick: 80 x 40). The view-independent kernel
(DiffGeo normals, curvature tensor and derivative) and each method's per-mesh precomputation are built by a
first, untimed view ("cold" column: that view's time, precomputation included); the "per view" column is
the median over three further views from other directions (kernel cached), the figure the target
"all view-dependent lines for one view < 0.5 s" is about. The last rows time hidden-line removal of the
contours and suggestive contours and their SVG drawing.

With ``--real``: every view-dependent method of the registry (image-space lines aside) for one view on the
shared real meshes near 50k faces (the brain, 36,752 faces; fandisk after one Loop step, 57,816 faces), median
of three views after a first one, against the target "under 50 ms per view at 50k faces".

Run:  python benchmarks/bench_view_lines.py [--quick | --real]
"""

from __future__ import annotations

import argparse
import statistics
import time

METHODS = (
    "contours",
    "suggestive_contours",
    "suggestive_highlights",
    "apparent_ridges",
    "photic_extremum_lines",
    "laplacian_lines",
    "isophotes",
)
VIEWS = ((0.0, 0.87, 0.5), (0.3, -0.5, 0.81), (-0.6, 0.2, 0.77), (0.5, 0.5, 0.71))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a small torus (smoke run)")
    ap.add_argument("--real", action="store_true", help="real meshes near 50k faces (../shared/meshes)")
    args = ap.parse_args(argv)
    if args.real:
        return real_rows()
    import meshlines.datasets_gen as dg
    import meshlines.methods  # noqa: F401  (registers the line entries)
    from meshlines import Mesh
    from meshlines.camera import Camera
    from meshlines.diffgeo import DiffGeo
    from meshlines.registry import get

    nu, nv = (80, 40) if args.quick else (1000, 500)
    t0 = time.perf_counter()
    s = dg.torus(2.0, 0.7, n_major=nu, n_minor=nv)
    mesh = Mesh(s.V, s.F)
    t_mesh = time.perf_counter() - t0
    t0 = time.perf_counter()
    geo = DiffGeo.of(mesh)
    geo.principal, geo.derivative_tensor  # noqa: B018  (build the kernel)
    t_kernel = time.perf_counter() - t0
    cams = [Camera.fit(mesh.V, direction=v, width=800, height=600) for v in VIEWS]
    rows = []
    total = 0.0
    lines = {}
    for name in METHODS:
        entry = get(name)
        t0 = time.perf_counter()
        entry.run(mesh, **cams[0].lines_kwargs())
        cold = time.perf_counter() - t0
        times = []
        for cam in cams[1:]:
            t0 = time.perf_counter()
            ls = entry.run(mesh, **cam.lines_kwargs())
            times.append(time.perf_counter() - t0)
        lines[name] = ls
        med = statistics.median(times)
        total += med
        rows.append((name, cold, med, len(ls)))
    from meshlines.visibility import split_visibility

    cam = cams[-1]
    sel = [lines["contours"], lines["suggestive_contours"]]
    t0 = time.perf_counter()
    vis = [split_visibility(mesh, ls, cam).visible for ls in sel]
    t_vis = time.perf_counter() - t0
    from meshlines.reports.drawings import drawing_svg

    t0 = time.perf_counter()
    drawing_svg(mesh, vis, cam, hidden="keep")
    t_svg = time.perf_counter() - t0

    print(f"view-dependent lines on a torus with {mesh.n_faces} faces ({mesh.n_vertices} vertices)")
    print(
        f"mesh construction {t_mesh:.2f} s, view-independent kernel {t_kernel:.2f} s (not in the rows below)"
    )
    print(f"{'method':<24}{'cold s':>9}{'per view s':>12}{'segments':>10}")
    for name, cold, med, nseg in rows:
        print(f"{name:<24}{cold:>9.3f}{med:>12.3f}{nseg:>10d}")
    ok = "met" if total < 0.5 else "not met"
    print(f"{'all of them, one view':<24}{'':>9}{total:>12.3f}{'':>10}  target < 0.5 s: {ok}")
    print(f"{'visibility (2 sets)':<24}{'':>9}{t_vis:>12.3f}")
    print(f"{'SVG drawing':<24}{'':>9}{t_svg:>12.3f}")


def real_rows(target=0.050):
    """Per-view times of every view-dependent line method on real meshes near 50k faces (see the docstring)."""
    import numpy as np

    import meshlines.methods  # noqa: F401
    from meshlines import Mesh, registry
    from meshlines.camera import Camera, entry_keywords
    from meshlines.datasets_gen.catalogue import real_mesh_catalogue
    from meshlines.io import read_mesh

    cat = {m.name: m for m in real_mesh_catalogue()}
    meshes = {}
    if cat["brain"].exists:
        meshes["brain"] = Mesh.from_file(cat["brain"].path, allow_nonmanifold=True)
    if cat["fandisk"].exists:
        import igl

        V, F = read_mesh(cat["fandisk"].path)
        V, F = igl.loop(np.asarray(V, np.float64), np.asarray(F, np.int64), 1)
        meshes["fandisk x1 Loop"] = Mesh(V, F)
    if not meshes:
        print("../shared/meshes not found (set MESHLINES_SHARED_MESHES)")
        return
    names = [
        n
        for n in registry.available("lines")
        if {"view", "camera"} & set(registry.get(n).defaults)
        and not getattr(registry.get(n), "camera_objects", False)
    ]
    print(f"{'mesh':<28}{'method':<24}{'per view ms':>12}{'segments':>10}  target < {1000 * target:.0f} ms")
    for label, mesh in meshes.items():
        cams = [Camera.fit(mesh.V[mesh.is_referenced], direction=v) for v in VIEWS]
        for n in names:
            e = registry.get(n)
            e.run(mesh, **e.check_params(entry_keywords(e, cams[0])))  # per-mesh precomputation
            times, ls = [], None
            for cam in cams[1:]:
                kw = e.check_params(entry_keywords(e, cam))
                t0 = time.perf_counter()
                ls = e.run(mesh, **kw)
                times.append(time.perf_counter() - t0)
            med = statistics.median(times)
            ok = "met" if med < target else "not met"
            print(f"{label + f' ({mesh.n_faces:,} f.)':<28}{n:<24}{1000 * med:>12.1f}{len(ls):>10d}  {ok}")


if __name__ == "__main__":
    main()
