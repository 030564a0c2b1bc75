"""Drawing memory: the hidden-line pass in tiles, so memory does not grow with the image size.

The depth map of the hidden-line pass used to be built for the whole supersampled image (about 65 bytes per
sample with its slope field): an 8192 × 8192 SVG of a 7k-face mesh reached 11.2 GB and died. Now
:func:`meshlines.visibility.split_visibility` tests the points tile by tile (1024 × 1024 samples plus a
3-sample margin, only tiles that hold line points), which gives the same answers as the full map bit for bit
(checked here against :meth:`DepthMap.build` on meshes, cameras and points chosen to cross tile borders), and
an 8192² SVG is drawn in a fresh process whose peak RSS is measured (< 1 GB).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from meshlines import Mesh
from meshlines.camera import Camera
from meshlines.io import write_mesh
from meshlines.lines import zero_crossings
from meshlines.testing import icosphere, torus
from meshlines.visibility import DepthMap, split_visibility


def _bumpy(level=3, seed=0):
    m = icosphere(level)
    rng = np.random.default_rng(seed)
    V = np.asarray(m.V) * (1.0 + 0.15 * np.sin(4 * m.V[:, [0]]) * np.cos(3 * m.V[:, [1]]))
    V = V + 0.01 * rng.standard_normal(V.shape)
    return Mesh(V, m.F)


CASES = [
    ("bumpy sphere, perspective", lambda: _bumpy(3), dict(pos=(0.4, -3.0, 2.2), parallel=False)),
    ("torus, parallel", lambda: torus(48, 20), dict(pos=(0.5, -6.0, 3.0), parallel=True)),
]


@pytest.mark.parametrize(
    "name, make, cam, supersample",
    [(*CASES[0], 2), (*CASES[1], 1)],
    ids=[f"{c[0]}, s={s}" for c, s in zip(CASES, (2, 1))],
)
def test_tiled_visibility_equals_the_full_depth_map(name, make, cam, supersample):
    mesh = make()
    camera = Camera(
        cam["pos"], (0, 0, 0), (0, 0, 1), parallel=cam["parallel"], parallel_scale=1.6 if cam["parallel"] else 1.0,
        width=1300 if supersample == 1 else 700, height=900 if supersample == 1 else 560,
    )  # fmt: skip
    rng = np.random.default_rng(1)
    # points on the surface (random barycentric points of random faces) and around it
    f = rng.integers(0, mesh.n_faces, 40_000)
    b = rng.dirichlet([1, 1, 1], f.size)
    P = np.einsum("kc,kcj->kj", b, np.asarray(mesh.V)[mesh.F[f]])
    N = np.asarray(mesh.face_normals)[f]
    P[::5] += 0.02 * rng.standard_normal((P[::5].shape[0], 3))
    full = DepthMap.build(mesh, camera, supersample=supersample)
    rows, cols = full.depth.shape
    assert rows > 1024 or cols > 1024  # several tiles
    a = full.visible(P, N)
    b_ = DepthMap.visible_tiled(mesh, camera, P, N, supersample=supersample)
    assert np.array_equal(a, b_)
    assert 0.2 < a.mean() < 0.8  # both answers occur
    # the samples next to tile borders: project, then test the points whose sample row/column is there
    X = camera.project(P)[0] * supersample - 0.5
    near_border = (np.abs((X[:, 0] + 0.5) % 1024 - 0.5) < 4) | (np.abs((X[:, 1] + 0.5) % 1024 - 0.5) < 4)
    assert near_border.sum() > 100


def test_split_visibility_tiled_equals_an_explicit_depth_map():
    mesh = _bumpy(3)
    camera = Camera((0.4, -3.0, 2.2), (0, 0, 0), (0, 0, 1), width=1100, height=700)  # 2200 x 1400 samples
    ls = zero_crossings(mesh, np.asarray(mesh.V)[:, 0] - 0.1)
    tiled = split_visibility(mesh, ls, camera)
    explicit = split_visibility(mesh, ls, camera, depth_map=DepthMap.build(mesh, camera))
    for a, b in zip(tiled, explicit, strict=True):
        assert np.array_equal(a.faces, b.faces) and np.array_equal(a.bary, b.bary)
    assert len(tiled.visible) and len(tiled.hidden)


RSS_PROBE = """
import sys
from meshlines.cli import main
code = main(sys.argv[1:])
hwm = int(next(l for l in open("/proc/self/status") if l.startswith("VmHWM")).split()[1])
print("maxrss_kib", hwm, "code", code)  # VmHWM: ru_maxrss would include the parent's RSS at the fork
"""


def test_an_8192_square_svg_stays_under_1_gb(tmp_path):
    """The issue's case: crease lines of a mesh drawn at 8192 × 8192 (16384² samples); memory per tile, the
    number of tiles (here the few the crease ring crosses) only adds time."""
    pytest.importorskip("matplotlib")
    m = icosphere(4)  # 5,120 faces
    V = np.asarray(m.V).copy()
    V[:, 2] = np.minimum(V[:, 2], 0.9)  # a flat cap: one crease ring (few tiles, so the test is quick)
    mesh_path = tmp_path / "torus.off"
    write_mesh(mesh_path, V, m.F)
    svg = tmp_path / "t.svg"
    proc = subprocess.run(
        [sys.executable, "-c", RSS_PROBE, "lines", str(mesh_path), "--method", "crease_lines", "--size",
         "8192,8192", "--svg", str(svg)],
        capture_output=True, text=True, timeout=600, cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    words = proc.stdout.split()
    rss = int(words[words.index("maxrss_kib") + 1]) * 1024
    assert words[words.index("code") + 1] in ("0", "None"), proc.stdout
    assert svg.stat().st_size > 1000
    assert rss < 1 << 30, f"peak RSS {rss / 2**30:.2f} GiB"
