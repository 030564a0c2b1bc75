"""Benchmark of the view-dependent feature lines for one view on a ~1M-face mesh; prints a table.

The mesh is a torus with 1000 x 500 vertices (1,000,000 faces; --quick: 80 x 40). The view-independent kernel
(DiffGeo normals, curvature tensor and derivative) and each method's per-mesh precomputation are built by a
first, untimed view ("cold" column: that view's time, precomputation included); the "per view" column is
the median over three further views from other directions (kernel cached), the figure the target
"all view-dependent lines for one view < 0.5 s" is about. The last rows time hidden-line removal of the
contours and suggestive contours and their SVG drawing.

With ``--real``: every view-dependent method of the registry (image-space lines aside) for one view on the
shared real meshes near 50k faces (the brain, 36,752 faces; fandisk after one Loop step, 57,816 faces), with
the defaults and the view-independent kernel computed beforehand (not counted; the first view, which also
builds each method's per-mesh precomputation, is not timed either). Per method: the median and the minimum
over ``--repeats`` rounds of three views (perspective cameras ``Camera.fit`` from the directions ``VIEWS``),
against the target "under 50 ms per view at 50k faces" (judged on the median).

With ``--real --rtsc EXE``: also apparent ridges against rtsc 1.6's own code on the same meshes and cameras.
``EXE`` is a headless timing harness built outside this repository (rtsc is GPL; nothing of it is part of
meshlines), called as ``EXE mesh.off eyes.txt repeats``: it reads the mesh and one eye position per line,
computes trimesh2's curvatures and their derivatives once, then per view times rtsc's per-vertex
view-dependent curvature and ``D_t1 q1`` (``compute_viewdep_curv``, ``compute_Dt1q1``) and the face pass
``draw_mesh_app_ridges`` with its GL calls counted instead of drawn, and prints one JSON line with a
``"views"`` list of ``{"min_s": ..., "median_s": ..., "segments": ...}``. Rounds alternate between the
harness and ours so both see the same load; the ratio is ours / rtsc of the medians of the per-view minima,
for our defaults and for ``preset="rtsc"`` (rtsc's thresholds and filtering, no line-integral filter).

Run:  python benchmarks/bench_view_lines.py [--quick | --real [--repeats N] [--rtsc EXE]]
"""

from __future__ import annotations

import argparse
import statistics
import time


def view_methods():
    """The registry's view-dependent line entries: a ``view`` or ``camera`` parameter, and not the
    image-space baseline (which takes camera objects and renders)."""
    import meshlines.methods  # noqa: F401  (registers the line entries)
    from meshlines import registry

    return [
        n
        for n in registry.available("lines")
        if {"view", "camera"} & set(registry.get(n).defaults)
        and not getattr(registry.get(n), "camera_objects", False)
    ]


VIEWS = ((0.0, 0.87, 0.5), (0.3, -0.5, 0.81), (-0.6, 0.2, 0.77), (0.5, 0.5, 0.71))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a small torus (smoke run)")
    ap.add_argument("--real", action="store_true", help="real meshes near 50k faces (../shared/meshes)")
    ap.add_argument("--repeats", type=int, default=5, help="with --real: rounds of three views per method")
    ap.add_argument(
        "--rtsc", metavar="EXE", help="with --real: a headless rtsc apparent-ridge timing harness"
    )
    args = ap.parse_args(argv)
    if args.real:
        return real_rows(repeats=args.repeats, rtsc=args.rtsc)
    import meshlines.datasets_gen as dg
    import meshlines.methods  # noqa: F401  (registers the line entries)
    from meshlines import Mesh
    from meshlines.camera import Camera, entry_keywords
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
    for name in view_methods():
        entry = get(name)
        t0 = time.perf_counter()
        entry.run(mesh, **entry.check_params(entry_keywords(entry, cams[0])))
        cold = time.perf_counter() - t0
        times = []
        for cam in cams[1:]:
            kw = entry.check_params(entry_keywords(entry, cam))
            t0 = time.perf_counter()
            ls = entry.run(mesh, **kw)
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


def real_meshes():
    """The real meshes near 50k faces (label -> Mesh): the brain as stored, fandisk after one Loop step."""
    import numpy as np

    from meshlines import Mesh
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
    return meshes


def _per_view(fn, cams, repeats):
    """Per-view wall times of ``fn(cam)`` over ``repeats`` rounds of the cameras ``cams``; the last result."""
    times, out = [], None
    for _ in range(repeats):
        for cam in cams:
            t0 = time.perf_counter()
            out = fn(cam)
            times.append(time.perf_counter() - t0)
    return times, out


def real_rows(target=0.050, repeats=5, rtsc=None):
    """Per-view times of every view-dependent line method on real meshes near 50k faces (see the docstring)."""
    import meshlines.methods  # noqa: F401
    from meshlines import registry
    from meshlines.camera import Camera, entry_keywords
    from meshlines.diffgeo import DiffGeo

    meshes = real_meshes()
    if not meshes:
        print("../shared/meshes not found (set MESHLINES_SHARED_MESHES)")
        return
    names = view_methods()
    print(
        f"{'mesh':<28}{'method':<24}{'median ms':>10}{'min ms':>8}{'segments':>10}  target < {1000 * target:.0f} ms"
        f" (median of {repeats} x {len(VIEWS) - 1} views)"
    )
    for label, mesh in meshes.items():
        geo = DiffGeo.of(mesh)
        geo.principal, geo.derivative_tensor  # noqa: B018  (the view-independent kernel, not counted)
        cams = [Camera.fit(mesh.V[mesh.is_referenced], direction=v) for v in VIEWS]
        for n in names:
            e = registry.get(n)
            e.run(mesh, **e.check_params(entry_keywords(e, cams[0])))  # per-mesh precomputation
            kws = {id(c): e.check_params(entry_keywords(e, c)) for c in cams[1:]}
            times, ls = _per_view(lambda c, e=e, m=mesh, kws=kws: e.run(m, **kws[id(c)]), cams[1:], repeats)
            med = statistics.median(times)
            ok = "met" if med < target else "not met"
            print(
                f"{label + f' ({mesh.n_faces:,} f.)':<28}{n:<24}{1000 * med:>10.1f}{1000 * min(times):>8.1f}"
                f"{len(ls):>10d}  {ok}"
            )
    if rtsc:
        rtsc_rows(meshes, rtsc, repeats)


def rtsc_rows(meshes, exe, repeats, rounds=3):
    """Apparent ridges, ours (defaults and ``preset="rtsc"``) against a headless rtsc harness (docstring)."""
    import json
    import subprocess
    import tempfile
    from pathlib import Path

    import numpy as np

    from meshlines.camera import Camera
    from meshlines.methods.lines_apparent import apparent_ridges

    print(f"apparent ridges vs rtsc 1.6 ({exe}); per view: median over views of each view's minimum")
    print(
        f"{'mesh':<28}{'rtsc ms':>9}{'segs':>7}{'ours ms':>9}{'segs':>7}{'ratio':>7}{'rtsc preset':>13}"
        f"{'segs':>7}{'ratio':>7}"
    )
    for label, mesh in meshes.items():
        cams = [Camera.fit(mesh.V[mesh.is_referenced], direction=v) for v in VIEWS]
        with tempfile.TemporaryDirectory() as tmp:
            off, eyes = Path(tmp) / "mesh.off", Path(tmp) / "eyes.txt"
            with open(off, "w") as fh:
                fh.write(f"OFF\n{mesh.n_vertices} {mesh.n_faces} 0\n")
                np.savetxt(fh, mesh.V, fmt="%.17g")
                np.savetxt(fh, np.c_[np.full(mesh.n_faces, 3), mesh.F], fmt="%d")
            np.savetxt(eyes, np.array([c.position for c in cams[1:]]), fmt="%.17g")
            for preset in (None, "rtsc"):
                apparent_ridges(mesh, camera=cams[0].position, preset=preset)
            r_min = [[] for _ in cams[1:]]
            o_min = {None: [[] for _ in cams[1:]], "rtsc": [[] for _ in cams[1:]]}
            r_seg, o_seg = 0, {}
            for _ in range(rounds):
                out = subprocess.run([exe, str(off), str(eyes), str(repeats)], capture_output=True, text=True)
                views = json.loads(out.stdout.strip().splitlines()[-1])["views"]
                for j, v in enumerate(views):
                    r_min[j].append(v["min_s"])
                r_seg = int(np.median([v["segments"] for v in views]))
                for preset in (None, "rtsc"):
                    for j, cam in enumerate(cams[1:]):
                        ts = []
                        for _ in range(repeats):
                            t0 = time.perf_counter()
                            ls = apparent_ridges(mesh, camera=cam.position, preset=preset)
                            ts.append(time.perf_counter() - t0)
                        o_min[preset][j].append(min(ts))
                        o_seg.setdefault(preset, []).append(len(ls))
        r = statistics.median(min(x) for x in r_min)
        d = statistics.median(min(x) for x in o_min[None])
        p = statistics.median(min(x) for x in o_min["rtsc"])
        print(
            f"{label + f' ({mesh.n_faces:,} f.)':<28}{1e3 * r:>9.2f}{r_seg:>7d}{1e3 * d:>9.2f}"
            f"{int(np.median(o_seg[None])):>7d}{d / r:>7.2f}{1e3 * p:>13.2f}{int(np.median(o_seg['rtsc'])):>7d}"
            f"{p / r:>7.2f}"
        )


if __name__ == "__main__":
    main()
