"""Benchmark of the feature-line kernel and the view-independent lines on a ~1M-face mesh; prints a table.

Workload: a bumpy torus (tube radius modulated by ``1 + 0.15 cos 3u sin 2v``), built from a 64 x 32 grid by
four 1-to-4 midpoint subdivisions written here, every new vertex projected back onto the surface
(64·32·2·4⁴ = 1,048,576 faces). The bumps give the surface genuine ridges, valleys and demarcating curves.

Rows (median over ``--repeats`` runs, wall clock; "ref." rows time the numpy reference implementation of
the same step in the same run, ``DiffGeo._kernels = False``):
  mesh            Mesh(V, F): validation, manifold checks (linear-time checks, one packed sort of the edges)
    checks, ref.  Mesh._check_manifold_reference() on the same mesh: the sort/connected-components checks
                  the fast ones replaced (edge tables already built)
  kernel          a fresh DiffGeo on the mesh (its topology cached, no differential geometry cached):
                  corrected normals, Voronoi areas, curvature tensor and principal frame, derivative tensor
                  (compiled numba loops, meshlines._kernels; compilation cached on disk)
    curvature     the part of it that libigl also computes (normals + tensor + principal curvatures)
    kernel + face geom.  the same with the Mesh's face normals, areas and corner angles recomputed (the
                  kernel reads them from the Mesh, which caches them, so "kernel" does not time them)
  libigl          igl.principal_curvature(V, F, radius=2) on the same mesh, same run (quadric fitting)
  C++ Rusinkiewicz (single-threaded)
                  benchmarks/reference/rusinkiewicz.cpp: the same quantities as "kernel" with the same
                  definitions (corrected normals, Voronoi areas, curvature tensor and principal frame,
                  derivative tensor), single-threaded C++17, compiled here with g++ -O2 (cached in the temp
                  directory) and timed inside the program (steady_clock, I/O excluded), whole computation
                  from V and F; ratios are ours/C++. "without face geom." drops its face normal/area/angle
                  pass, for the like-for-like ratio with "kernel"; the run also checks that its k1, k2
                  agree with ours. Full size only: also -O3 -march=native, with and without
                  -ffp-contract=off (numba compiles for the host CPU and does not contract a*b+c into FMAs).
                  Without a C++ compiler the row says so.
  creases / ridges_valleys / demarcating / contours (smooth, mesh)
                  each method with the kernel already cached on the mesh
  all view-indep. kernel + creases + ridges_valleys + demarcating from a fresh DiffGeo
  mesh + all      Mesh(V, F) and all view-independent lines from the arrays (nothing cached)
  fresh process   "mesh + all" in a new Python process: includes importing numba and loading the cached
                  compiled kernels; with --compile also in a process with an empty numba cache (the one-off
                  compilation after an edit of the kernels)

Peak memory: a new process runs "mesh + all" once and reports its maximum resident set size (numba's arrays
are not seen by tracemalloc, so the traced peak undercounts the compiled path), plus the tracemalloc peak of
one cold run of "all view-indep." in this process and this process's maximum RSS at the end.

Run:  python benchmarks/bench_lines.py [--quick] [--repeats N] [--no-reference] [--compile] [--no-cpp]
      python benchmarks/bench_lines.py --real   (kernel vs libigl vs C++ on Loop-subdivided fandisk, bunny)
      python benchmarks/bench_lines.py --real --near-50k   (kernel vs the C++ builds, wall and CPU time, on
                                                            brain, fandisk x1 Loop, bunny x2 Loop)
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from meshlines import Mesh
from meshlines.diffgeo import DiffGeo
from meshlines.methods.lines_contours import contours
from meshlines.methods.lines_creases import crease_lines
from meshlines.methods.lines_demarcating import demarcating_curves
from meshlines.methods.lines_ridges import ridges_valleys

R_MAJOR, R_MINOR = 2.0, 0.7
CPP_LABEL = "C++ Rusinkiewicz (single-threaded)"
# compiler flags of the C++ reference rows (after -std=c++17); --quick runs the first only
CPP_VARIANTS = (("-O2",), ("-O3", "-march=native"), ("-O3", "-march=native", "-ffp-contract=off"))
# per-face geometry that Mesh caches (cached_property) and the kernel reads
FACE_GEOMETRY = ("_face_geometry", "_face_cross", "face_areas", "face_normals", "corner_angles")


def tube_radius(u, v):
    return R_MINOR * (1.0 + 0.15 * np.cos(3 * u) * np.sin(2 * v))


def project(P):
    """Closest-in-angle point of the bumpy torus: keep the angles (u, v) of P, put it at the tube radius."""
    u = np.arctan2(P[:, 1], P[:, 0])
    c = np.stack([R_MAJOR * np.cos(u), R_MAJOR * np.sin(u), np.zeros_like(u)], axis=1)
    d = P - c
    rho = np.einsum("ij,ij->i", d, np.stack([np.cos(u), np.sin(u), np.zeros_like(u)], axis=1))
    v = np.arctan2(d[:, 2], rho)
    dirs = d / np.linalg.norm(d, axis=1, keepdims=True)
    return c + tube_radius(u, v)[:, None] * dirs


def torus_grid(nu, nv):
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    u, v = 2 * np.pi * i.ravel() / nu, 2 * np.pi * j.ravel() / nv
    V = np.stack([(R_MAJOR + np.cos(v)) * np.cos(u), (R_MAJOR + np.cos(v)) * np.sin(u), np.sin(v)], axis=1)
    a = (i * nv + j).ravel()
    b = (((i + 1) % nu) * nv + j).ravel()
    c = (((i + 1) % nu) * nv + (j + 1) % nv).ravel()
    d = (i * nv + (j + 1) % nv).ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return project(V), F


def midpoint_subdivide(V, F):
    """1-to-4 split: one new vertex per edge at its midpoint (then projected by the caller)."""
    n = V.shape[0]
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    key = E[:, 0] * n + E[:, 1]
    uniq, inv = np.unique(key, return_inverse=True)
    mid = n + inv.reshape(3, -1).T  # (m, 3): midpoints of edges (0,1), (1,2), (2,0)
    ea, eb = uniq // n, uniq % n
    V2 = np.concatenate([V, 0.5 * (V[ea] + V[eb])])
    a, b, c = F.T
    ab, bc, ca = mid.T
    F2 = np.concatenate([np.stack(t, 1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return V2, F2


def bumpy_torus(levels):
    V, F = torus_grid(64, 32)
    for _ in range(levels):
        V, F = midpoint_subdivide(V, F)
        V = project(V)
    return V, F


def median_time(fn, repeats):
    ts, out = [], None
    for _ in range(repeats):
        gc.collect()
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def cold(mesh):
    """Forget every differential-geometry result cached on the mesh (its topology caches stay warm)."""
    for key in [
        k
        for k in mesh._cache
        if (isinstance(k, str) and k.startswith("diffgeo")) or (isinstance(k, tuple) and k[0] == "diffgeo")
    ]:
        del mesh._cache[key]


@contextmanager
def reference(on=True):
    """Run the numpy reference implementation of the kernels inside the block (``DiffGeo._kernels``)."""
    saved = DiffGeo._kernels
    DiffGeo._kernels = not on
    try:
        yield
    finally:
        DiffGeo._kernels = saved


def kernel(mesh):
    cold(mesh)
    geo = DiffGeo(mesh)
    # the normal correction computes the corner angles (its weights) face by face, the Mesh no longer keeps
    # them; the Voronoi areas take their cotangents from the edge vectors
    _ = geo.principal, geo.vertex_areas, geo.derivative_tensor
    return geo


def kernel_with_face_geometry(mesh):
    """:func:`kernel` plus the face normals, areas and corner angles it reads from the mesh (recomputed)."""
    for name in FACE_GEOMETRY:
        mesh.__dict__.pop(name, None)
    return kernel(mesh)


def curvature_only(mesh):
    cold(mesh)
    geo = DiffGeo(mesh)
    return geo.principal


def view_independent(mesh):
    cold(mesh)  # the kernel is part of the work
    return (crease_lines(mesh), ridges_valleys(mesh), demarcating_curves(mesh))


def from_arrays(V, F):
    """Mesh construction and all view-independent lines, nothing cached."""
    mesh = Mesh(V, F)
    return (crease_lines(mesh), ridges_valleys(mesh), demarcating_curves(mesh))


def peak_rss_mib():
    """Peak resident set size of this process in MiB: VmHWM (Linux; reset by exec, unlike ``ru_maxrss``,
    which a child inherits from a larger parent), else ``ru_maxrss``."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def fresh_process(levels, cache_dir=None, reference=False):
    """Time ``from_arrays`` in a new interpreter (imports, numba, cached kernels); returns seconds, peak RSS MiB.

    ``reference``: with the numpy reference kernels (``DiffGeo._kernels = False``)."""
    code = f"""
import json, sys, time
t0 = time.perf_counter()
sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})
import bench_lines as b
b.DiffGeo._kernels = {not reference}
V, F = b.bumpy_torus({levels})
t1 = time.perf_counter()
b.from_arrays(V, F)
t2 = time.perf_counter()
print(json.dumps([t2 - t1, t1 - t0, b.peak_rss_mib()]))
"""
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    t_work, t_setup, rss = json.loads(out.stdout.strip().splitlines()[-1])
    return t_work, rss


def load_cpp_reference():
    """The helper module ``reference/cpp_rusinkiewicz.py`` (by path: benchmarks/ is not a package)."""
    path = Path(__file__).resolve().parent / "reference" / "cpp_rusinkiewicz.py"
    spec = importlib.util.spec_from_file_location("_cpp_rusinkiewicz", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def cpp_rows(V, F, geo, t_kernel, t_kernel_fg, repeats, variants):
    """Rows of the C++ reference (see the module docstring); never raises for a missing or failing compiler.

    ``geo``: our DiffGeo of the same mesh (for the agreement check); ``t_kernel``, ``t_kernel_fg``: the
    "kernel" and "kernel + face geom." medians the ratios refer to.
    """
    nan = float("nan")
    try:
        cpp = load_cpp_reference()
    except OSError as e:
        return [(CPP_LABEL, nan, f"reference/cpp_rusinkiewicz.py not found ({e}); skipped")]
    compiler = cpp.find_compiler()
    if compiler is None:
        return [(CPP_LABEL, nan, "no C++ compiler found ($CXX, g++, c++, clang++ not on PATH); skipped")]
    k1, k2 = geo.principal.k1, geo.principal.k2
    rows = []
    for i, flags in enumerate(variants):
        cmd = f"{Path(compiler).name} {' '.join((*cpp.BASE_FLAGS, *flags))}"
        name = CPP_LABEL if i == 0 else f"  C++ {' '.join(flags)}"
        try:
            exe = cpp.build(flags, compiler=compiler)
            info, res = cpp.run(exe, V, F, repeats=repeats, results=i == 0)
        except Exception as e:  # a failing reference (compiler, program) must not fail the benchmark
            msg = str(e).strip().splitlines()
            rows.append((name, nan, f"{cmd}: failed ({type(e).__name__}: {msg[0] if msg else ''})"))
            continue
        t_cpp = info["median"]
        t_inner = statistics.median(t - f for t, f in zip(info["times"], info["phases"]["face_geometry"]))
        note = f"{cmd}; (kernel + face geom.)/C++ = {t_kernel_fg / t_cpp:.2f}"
        if res is not None:
            scale = max(float(np.abs(k1).max()), float(np.abs(k2).max()))
            dk = max(float(np.abs(res["k1"] - k1).max()), float(np.abs(res["k2"] - k2).max()))
            note += f"; |k1, k2 - ours| <= {dk / scale:.1e} max|k|"
        rows.append((name, t_cpp, note))
        rows.append(
            (
                "    without face geom." if i == 0 else "      without face geom.",
                t_inner,
                f"kernel/C++ = {t_kernel / t_inner:.2f} (same quantities as the kernel row)",
            )
        )
    return rows


def real_mesh_rows(repeats, names=("fandisk", "bunny"), target_faces=700_000, variants=CPP_VARIANTS[:2]):
    """Kernel vs libigl vs the C++ reference on Loop-subdivided real meshes (``igl.loop`` until at least
    ``target_faces`` faces); one row per mesh and tool. Meshes absent from the shared folder
    (:func:`meshlines.datasets_gen.real_mesh_catalogue`) are reported."""
    from meshlines.datasets_gen.catalogue import real_mesh_catalogue
    from meshlines.io import read_mesh

    catalogue = {m.name: m for m in real_mesh_catalogue()}
    if not any(catalogue[n].exists for n in names):
        return [("real meshes", float("nan"), "../shared/meshes not found (set MESHLINES_SHARED_MESHES)")]
    import igl

    rows = []
    for entry in (catalogue[n] for n in names):
        name, path = entry.file, entry.path
        if not entry.exists:
            rows.append((name, float("nan"), "not in the shared folder"))
            continue
        V, F = read_mesh(path)
        V, F = np.asarray(V, np.float64), np.asarray(F, np.int64)
        k = 0
        while F.shape[0] < target_faces:
            V, F = igl.loop(V, F, 1)
            k += 1
        mesh = Mesh(V, F)
        kernel(mesh)  # compiled kernels loaded outside the timing
        t_kernel, geo = median_time(lambda mesh=mesh: kernel(mesh), repeats)
        t_fg, _ = median_time(lambda mesh=mesh: kernel_with_face_geometry(mesh), repeats)
        t_curv, _ = median_time(lambda mesh=mesh: curvature_only(mesh), repeats)
        t_igl, _ = median_time(lambda V=V, F=F: igl.principal_curvature(V, F, radius=2), repeats)
        label = f"{name} x{k} Loop ({mesh.n_faces:,} faces)"
        rows.append((label, t_kernel, "kernel (normals, areas, curvature, derivative tensor)"))
        rows.append(
            ("  libigl", t_igl, f"principal_curvature(radius=2); curvature/libigl = {t_curv / t_igl:.2f}")
        )
        rows += cpp_rows(V, F, geo, t_kernel, t_fg, repeats, variants)
    return rows


def _cpu_medians(fn, repeats):
    """Wall-clock and CPU-time (this thread) medians of ``fn()`` over ``repeats`` runs."""
    wall, cpu = [], []
    for _ in range(repeats):
        gc.collect()
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        cpu.append(time.thread_time() - c0)
        wall.append(time.perf_counter() - t0)
    return wall, cpu


def near_50k_meshes():
    """The real meshes near 50k faces of the per-view rows (label, Mesh): the brain as stored (36,752
    faces), fandisk after one Loop step (57,816) and bunny after two (111,456)."""
    from meshlines.datasets_gen.catalogue import real_mesh_catalogue
    from meshlines.io import read_mesh

    cat = {m.name: m for m in real_mesh_catalogue()}
    out = []
    if cat["brain"].exists:
        out.append(("brain", Mesh.from_file(cat["brain"].path, allow_nonmanifold=True)))
    import igl

    for name, levels in (("fandisk", 1), ("bunny", 2)):
        if cat[name].exists:
            V, F = read_mesh(cat[name].path)
            V, F = igl.loop(np.asarray(V, np.float64), np.asarray(F, np.int64), levels)
            out.append((f"{name} x{levels} Loop", Mesh(V, F)))
    return out


def near_50k_rows(repeats=7, rounds=3, variants=CPP_VARIANTS):
    """Kernel (default corrected normals) vs the C++ reference on :func:`near_50k_meshes`, in ``rounds``
    alternating rounds of ``repeats`` runs each (ours, then every C++ build), so that both sides see the same
    load; medians of wall-clock and of CPU time (``time.thread_time`` here, ``std::clock`` in the C++).
    Ratios are ours / C++ for the kernel without the per-face normals, areas and angles on both sides (ours
    computes the corner angles inside the kernel since the Mesh stopped caching them), and on the
    "from V, F" rows for everything from the vertex and face arrays, the face pass included on both sides.
    The last column is the ratio of the fastest runs' CPU times (the least disturbed by other load)."""
    meshes = near_50k_meshes()
    if not meshes:
        return ["../shared/meshes not found (set MESHLINES_SHARED_MESHES)"]
    cpp = load_cpp_reference()
    compiler = cpp.find_compiler()
    exes = {}
    if compiler is not None:
        for flags in variants:
            try:
                exes[flags] = cpp.build(flags, compiler=compiler)
            except Exception as e:  # a failing build must not fail the benchmark
                print(f"C++ {' '.join(flags)}: build failed ({type(e).__name__})")  # noqa: T201
    lines = [
        f"kernel (corrected normals, areas, curvature, derivative) vs {CPP_LABEL}; {rounds} rounds x "
        f"{repeats} runs, medians; ratios ours/C++ without the face pass",
        f"{'mesh':<30}{'build':<30}{'ours wall':>10}{'C++ wall':>10}{'ratio':>7}{'ours CPU':>10}{'C++ CPU':>10}"
        f"{'ratio':>7}{'CPU min ratio':>15}",
    ]
    for label, mesh in meshes:
        kernel(mesh)  # compiled kernels loaded outside the timings
        ours_w, ours_c, fg_w, fg_c = [], [], [], []
        cw = {f: [] for f in exes}
        cc = {f: [] for f in exes}
        tw = {f: [] for f in exes}
        tc = {f: [] for f in exes}
        for _ in range(rounds):
            w, c = _cpu_medians(lambda mesh=mesh: kernel(mesh), repeats)
            ours_w += w
            ours_c += c
            w, c = _cpu_medians(lambda mesh=mesh: kernel_with_face_geometry(mesh), repeats)
            fg_w += w
            fg_c += c
            for flags, exe in exes.items():
                info, _ = cpp.run(exe, mesh.V, mesh.F, repeats=repeats)
                cw[flags] += [t - f for t, f in zip(info["times"], info["phases"]["face_geometry"])]
                cc[flags] += [t - f for t, f in zip(info["cpu_times"], info["cpu_face_geometry"])]
                tw[flags] += info["times"]
                tc[flags] += info["cpu_times"]
        med = statistics.median
        mw, mc, fw, fc = med(ours_w), med(ours_c), med(fg_w), med(fg_c)
        name = f"{label} ({mesh.n_faces:,} f.)"
        if not exes:
            lines.append(f"{name:<30}{'no C++ compiler':<30}{1e3 * mw:>10.1f}")
        for flags in exes:
            w, c = med(cw[flags]), med(cc[flags])
            lines.append(
                f"{name:<30}{' '.join(flags):<30}{1e3 * mw:>10.1f}{1e3 * w:>10.1f}{mw / w:>7.2f}"
                f"{1e3 * mc:>10.1f}{1e3 * c:>10.1f}{mc / c:>7.2f}{min(ours_c) / min(cc[flags]):>15.2f}"
            )
            w, c = med(tw[flags]), med(tc[flags])
            lines.append(
                f"{'':<30}{'  from V, F (+ face pass)':<30}{1e3 * fw:>10.1f}{1e3 * w:>10.1f}{fw / w:>7.2f}"
                f"{1e3 * fc:>10.1f}{1e3 * c:>10.1f}{fc / c:>7.2f}{min(fg_c) / min(tc[flags]):>15.2f}"
            )
            name = ""
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a ~65k-face mesh (two subdivisions), one repeat")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-reference", action="store_true", help="skip the numpy-reference rows")
    ap.add_argument("--compile", action="store_true", help="also time a process with an empty numba cache")
    ap.add_argument("--no-cpp", action="store_true", help="skip the C++ reference rows")
    ap.add_argument(
        "--real",
        action="store_true",
        help="only the kernel vs libigl vs C++ rows on Loop-subdivided fandisk and bunny (../shared/meshes)",
    )
    ap.add_argument(
        "--near-50k",
        action="store_true",
        help="with --real: the kernel vs the C++ builds on the real meshes near 50k faces (wall and CPU time)",
    )
    args = ap.parse_args()
    if args.real and args.near_50k:
        if args.quick:
            print("\n".join(near_50k_rows(repeats=1, rounds=1, variants=CPP_VARIANTS[:1])))  # noqa: T201
        else:
            print("\n".join(near_50k_rows(repeats=args.repeats if args.repeats != 3 else 7)))  # noqa: T201
        return
    if args.real:
        if args.quick:  # a smoke run: one mesh, one subdivision level, the -O2 build only
            rows = real_mesh_rows(1, names=("fandisk",), target_faces=40_000, variants=CPP_VARIANTS[:1])
        else:
            rows = real_mesh_rows(args.repeats)
        width = max(18, *(len(name) for name, _, _ in rows))
        print("\n".join(f"{name:<{width}} {t:>9.3f}  {note}" for name, t, note in rows))  # noqa: T201
        return
    levels = 2 if args.quick else 4
    repeats = 1 if args.quick else args.repeats

    t0 = time.perf_counter()
    V, F = bumpy_torus(levels)
    t_build = time.perf_counter() - t0
    ref = not args.no_reference
    kernel(Mesh(V, F))  # load (or, after an edit, compile) the kernels outside the timings
    t_mesh, mesh = median_time(lambda: Mesh(V, F), repeats)
    rows = [("mesh", t_mesh, "validation, edge tables, manifold checks")]
    if ref:
        t_chk, _ = median_time(mesh._check_manifold_reference, repeats)
        rows.append(("  checks, ref.", t_chk, "the manifold checks by sorting rows / connected components"))

    t_kernel, geo = median_time(lambda: kernel(mesh), repeats)
    t_kernel_fg, _ = median_time(lambda: kernel_with_face_geometry(mesh), repeats)
    t_curv, _ = median_time(lambda: curvature_only(mesh), repeats)
    if ref:
        with reference():
            t_kernel_ref, _ = median_time(lambda: kernel(mesh), repeats)
            t_curv_ref, _ = median_time(lambda: curvature_only(mesh), repeats)
    rows.append(("kernel", t_kernel, "normals, areas, curvature, derivative tensor (compiled)"))
    rows.append(
        ("  kernel + face geom.", t_kernel_fg, "the same with face normals, areas, angles recomputed")
    )
    if ref:
        rows.append(
            ("kernel, ref.", t_kernel_ref, f"numpy reference; compiled/ref. = {t_kernel / t_kernel_ref:.2f}")
        )
    rows.append(("  curvature", t_curv, "normals + tensor + principal (what libigl computes)"))
    if ref:
        rows.append(("  curvature, ref.", t_curv_ref, "numpy reference"))
    try:
        import igl

        t_igl, _ = median_time(lambda: igl.principal_curvature(V, F, radius=2), repeats)
        note = f"principal_curvature(radius=2); curvature/libigl = {t_curv / t_igl:.2f}"
        if ref:
            note += f" (ref.: {t_curv_ref / t_igl:.2f})"
        rows.append(("libigl", t_igl, note))
    except ImportError:
        t_igl = None
        rows.append(("libigl", float("nan"), "not installed"))
    if not args.no_cpp:
        variants = CPP_VARIANTS[:1] if args.quick else CPP_VARIANTS
        rows += cpp_rows(V, F, geo, t_kernel, t_kernel_fg, repeats, variants)

    cold(mesh)
    geo = DiffGeo.of(mesh)
    _ = geo.principal, geo.derivative_tensor  # the per-method rows below run on the cached kernel
    results = {}
    for name, fn in (
        ("creases", lambda: crease_lines(mesh)),
        ("ridges_valleys", lambda: ridges_valleys(mesh)),
        ("demarcating", lambda: demarcating_curves(mesh)),
        ("contours smooth", lambda: contours(mesh, view=(0.3, 0.2, 1.0))),
        ("contours mesh", lambda: contours(mesh, view=(0.3, 0.2, 1.0), kind="mesh")),
    ):
        t, ls = median_time(fn, repeats)
        results[name] = ls
        rows.append((name, t, f"{len(ls)} segments, {ls.n_polylines} polylines"))
    t_all, _ = median_time(lambda: view_independent(mesh), repeats)
    rows.append(("all view-indep.", t_all, "kernel + creases + ridges_valleys + demarcating, cold"))
    if ref:
        with reference():
            t_all_ref, _ = median_time(lambda: view_independent(mesh), repeats)
        rows.append(
            ("all, ref.", t_all_ref, f"numpy reference kernels; compiled/ref. = {t_all / t_all_ref:.2f}")
        )
    t_arr, _ = median_time(lambda: from_arrays(V, F), repeats)
    rows.append(("mesh + all", t_arr, "Mesh(V, F) + all view-independent lines, nothing cached"))
    fresh = [fresh_process(levels) for _ in range(repeats)]
    t_fresh = statistics.median(t for t, _ in fresh)
    rss_fresh = max(r for _, r in fresh)
    rows.append(
        ("fresh process", t_fresh, "mesh + all in a new process: numba import, cached kernels loaded")
    )
    if ref:
        t_fresh_ref, rss_fresh_ref = fresh_process(levels, reference=True)
        rows.append(("  ref.", t_fresh_ref, "the same with the numpy reference kernels (one run)"))
    if args.compile:
        with tempfile.TemporaryDirectory() as tmp:
            t_comp, _ = fresh_process(levels, cache_dir=tmp)
        rows.append(
            ("  empty cache", t_comp, "the same with an empty numba cache: includes compiling the kernels")
        )

    tracemalloc.start()
    view_independent(mesh)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    maxrss = peak_rss_mib()

    rv = results["ridges_valleys"]
    width = max(18, *(len(name) for name, _, _ in rows))
    lines = [
        f"bumpy torus: {mesh.n_vertices:,} vertices, {mesh.n_faces:,} faces (built in {t_build:.2f} s); "
        f"median of {repeats} run(s)",
        f"{'step':<{width}} {'seconds':>9}  notes",
        "-" * (width + 78),
        *(f"{name:<{width}} {t:>9.3f}  {note}" for name, t, note in rows),
        "-" * (width + 78),
        f"peak RSS of a process running mesh + all: {rss_fresh:,.0f} MiB"
        + (f" (numpy reference kernels: {rss_fresh_ref:,.0f} MiB)" if ref else "")
        + f"; peak traced memory (all view-indep., cold; numpy buffers only): {peak / 2**20:,.0f} MiB; "
        f"peak RSS of this process: {maxrss:,.0f} MiB",
        f"ridges {int((rv.labels == 'ridge').sum())} / valleys {int((rv.labels == 'valley').sum())} "
        f"segments; kernel per face: {1e6 * t_kernel / mesh.n_faces:.2f} µs",
    ]
    print("\n".join(lines))  # noqa: T201 - a benchmark script reports on stdout


if __name__ == "__main__":
    main()
