"""Peak memory (RSS) per million faces of the command line on a large mesh made by Loop subdivision.

The mesh is a bumpy torus (160 × 70 grid, 22,400 faces) Loop-subdivided 4 times: 5,734,400 faces, written as
binary PLY (--quick: 40 × 20, subdivided once, 6,400 faces). Each command runs in a fresh interpreter that
prints its own peak RSS (``VmHWM``); the table gives it in GB, per million faces, and the size of the raw
arrays V and F (24 bytes per vertex and per face) as the reference in the same run, plus the RSS of an
interpreter that only imported the command line (the fixed cost every row includes):

* ``info``: read the file, build and check the mesh, print the summary;
* ``lines`` view-independent: ``--method ridges_valleys`` (curvature tensor and derivative);
* ``lines`` view-dependent: ``--method contours --view 0.3,0.2,1`` (curvature-free, vertex normals);
* ``smooth``: a closed Dijkstra loop through farthest-point picks around the tube, ``-t 0.1 -n 20``;
* ``lines --method crease_lines --param angle=5`` (face normals and dihedral angles only);
* the drawing: ``lines bunny.off --method crease_lines --size 8192,8192 --svg`` (the real bunny from the shared
  meshes folder, skipped when it is absent), whose target is a peak under 1 GB whatever the image size.

Targets (issue "Reliability II"): ``info`` ≤ 0.15 GB and ``lines`` ≤ 0.35 GB per million faces; the 8192²
SVG under 1 GB.

Run:  python benchmarks/bench_memory.py [--quick] [--keep DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# VmHWM, the peak RSS of this process image (getrusage's ru_maxrss would include the RSS of the parent at the
# fork: Linux carries the larger of the two over the exec)
_HWM = "int(next(l for l in open('/proc/self/status') if l.startswith('VmHWM')).split()[1])"
PROBE = f"""
import sys
from meshlines.cli import main
code = main(sys.argv[1:])
sys.stdout.flush()
print("\\nMAXRSS_KIB", {_HWM}, "CODE", code)
"""

BASE = f"""
import meshlines.cli  # noqa: F401
print("MAXRSS_KIB", {_HWM}, "CODE", 0)
"""


def _bumpy_torus(nu, nv):
    import numpy as np

    import meshlines.datasets_gen as dg

    s = dg.torus(2.0, 0.7, n_major=nu, n_minor=nv)
    V = np.asarray(s.V, dtype=float)
    ang = np.arctan2(V[:, 1], V[:, 0])
    V = V * (1.0 + 0.04 * np.sin(7 * ang) * np.cos(3 * V[:, 2]))[:, None]
    return V.reshape(-1, 3), np.asarray(s.F)


def write_binary_ply(path, V, F):
    """A little-endian binary PLY (float64 vertices, uchar/int32 face lists), as scanners write them."""
    import numpy as np

    V = np.ascontiguousarray(V, dtype="<f8")
    faces = np.empty(F.shape[0], dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"], faces["i"] = 3, F
    head = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {V.shape[0]}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {F.shape[0]}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    with open(path, "wb") as fh:
        fh.write(head.encode("ascii"))
        fh.write(V.tobytes())
        fh.write(faces.tobytes())


def make_mesh(path, *, quick):
    import igl
    import numpy as np

    nu, nv, steps = (40, 20, 1) if quick else (160, 70, 4)
    V, F = _bumpy_torus(nu, nv)
    V, F = igl.loop(np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64), steps)
    write_binary_ply(path, V, F)
    return int(V.shape[0]), int(F.shape[0])


def _run(args, cwd, code=PROBE):
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True, cwd=cwd
    )
    dt = time.perf_counter() - t0
    if proc.returncode != 0 or "MAXRSS_KIB" not in proc.stdout:
        raise RuntimeError(f"{' '.join(map(str, args))} failed: {proc.stderr[-1500:]}")
    w = proc.stdout.split()
    rss = int(w[w.index("MAXRSS_KIB") + 1]) * 1024
    if w[w.index("CODE") + 1] not in ("0", "None"):
        raise RuntimeError(
            f"{' '.join(map(str, args))}: exit status {w[w.index('CODE') + 1]}: {proc.stderr[-800:]}"
        )
    return rss, dt


def _picks(path, n=4):
    """Farthest-point picks around the torus tube for a closed loop (vertex ids)."""
    import numpy as np

    from meshlines.io import read_mesh

    V, _ = read_mesh(path)
    ang = np.arctan2(V[:, 1], V[:, 0])
    rad = np.hypot(V[:, 0], V[:, 1])
    out = []
    for k in range(n):  # on the outer equator at n angles
        a = 2 * np.pi * k / n
        score = np.abs(np.angle(np.exp(1j * (ang - a)))) + np.abs(V[:, 2]) + np.abs(rad - rad.max())
        out.append(int(np.argmin(score)))
    return out


def _bunny():
    """Path of the real bunny (``bunny.off`` in the shared meshes folder), or None when it is absent."""
    from meshlines.datasets_gen.catalogue import real_mesh_catalogue

    entry = {m.name: m for m in real_mesh_catalogue()}.get("bunny")
    return entry.path if entry is not None and entry.exists else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a 6,400-face mesh (smoke run)")
    ap.add_argument(
        "--keep", metavar="DIR", help="write the mesh and outputs to DIR (default: a temporary folder)"
    )
    args = ap.parse_args(argv)
    tmp = None
    if args.keep:
        work = Path(args.keep)
        work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory()
        work = Path(tmp.name)
    try:
        mesh = work / "torus.ply"
        t0 = time.perf_counter()
        nv, nf = make_mesh(mesh, quick=args.quick)
        t_make = time.perf_counter() - t0
        mf = nf / 1e6
        raw = 24 * (nv + nf)
        base, _ = _run([], work, code=BASE)
        picks = _picks(mesh)
        curve = work / "loop.json"
        _run(["curve", mesh, "--vertices", ",".join(map(str, picks)), "--closed", "--out", curve], work)
        rows = [
            ("info", ["info", mesh]),
            ("lines ridges_valleys (view-independent)", ["lines", mesh, "--method", "ridges_valleys", "--out",
                                                         work / "rv.json"]),
            ("lines contours (view-dependent)", ["lines", mesh, "--method", "contours", "--view", "0.3,0.2,1",
                                                 "--out", work / "c.json"]),
            ("smooth (closed loop, t 0.1, n 20)", ["smooth", mesh, "--curve", curve, "-t", "0.1", "-n", "20",
                                                   "--out", work / "s.json"]),
            ("lines crease_lines (angle 5)", ["lines", mesh, "--method", "crease_lines", "--param", "angle=5",
                                              "--out", work / "cr.json"]),
        ]  # fmt: skip
        print(f"mesh: bumpy torus, Loop-subdivided, {nv:,} vertices, {nf:,} faces ({os.path.getsize(mesh) / 1e6:.0f}"
              f" MB binary PLY, made in {t_make:.1f} s); raw V and F {raw / 1e6:.0f} MB; "
              f"interpreter with meshlines.cli imported {base / 1e9:.3f} GB")  # fmt: skip
        print(
            f"{'command':<42} {'peak RSS GB':>11} {'GB/Mface':>9} {'x raw V,F':>10} {'above import':>13} {'s':>7}"
        )
        results = {}
        for name, cmd in rows:
            rss, dt = _run(cmd, work)
            results[name] = {"rss": rss, "seconds": dt}
            print(f"{name:<42} {rss / 1e9:>11.3f} {rss / 1e9 / mf:>9.3f} {rss / raw:>10.1f} "
                  f"{(rss - base) / 1e9 / mf:>10.3f} GB/M {dt:>7.1f}")  # fmt: skip
        bunny = None if args.quick else _bunny()
        if args.quick:
            print("8192x8192 SVG of bunny.off: not in --quick runs")
        elif bunny is None:
            print(
                "8192x8192 SVG of bunny.off: skipped (../shared/meshes not found; set MESHLINES_SHARED_MESHES)"
            )
        else:
            cmd = ["lines", bunny, "--method", "crease_lines", "--size", "8192,8192", "--svg", work / "b.svg"]
            rss, dt = _run(cmd, work)
            results["svg 8192x8192 crease_lines bunny.off"] = {"rss": rss, "seconds": dt}
            print(
                f"8192x8192 SVG of bunny.off (crease_lines): peak RSS {rss / 1e9:.3f} GB (target < 1 GB), {dt:.1f} s"
            )
        print(json.dumps({"faces": nf, "vertices": nv, "import_rss": base, "rows": results}))
    finally:
        if tmp is not None:
            tmp.cleanup()


if __name__ == "__main__":
    main()
