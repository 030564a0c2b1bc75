"""Every feature-line method draws something with its default parameters, and the drawings' stroke widths vary.

Real scans (bunny, cow, brain from ``../shared/meshes``; skipped when absent) and a generated scan-like mesh
(a lumpy sphere with normal noise; always runs). "Draws something" is a lower bound on the segments and the
polylines; "widths vary" is the 90th over the 10th percentile of the ``stroke-width`` attributes of the SVG
(hidden lines removed), which must be at least 3.
"""

import os
import re
from pathlib import Path

import numpy as np
import pytest

import meshlines.methods  # noqa: F401  (registers the line entries)
from meshlines import Mesh, registry
from meshlines.camera import Camera, entry_keywords
from meshlines.reports.drawings import drawing_svg
from meshlines.testing import icosphere

SHARED = Path(
    os.environ.get(
        "MESHLINES_SHARED_MESHES", Path(__file__).resolve().parents[2].parent / "shared" / "meshes"
    )
)
REAL = {"bunny": "bunny.off", "cow": "cow.off", "brain": "brain.obj"}
METHODS = registry.available("lines")


def _svg_widths(svg):
    return np.array([float(x) for x in re.findall(r'stroke-width="([0-9.]+)"', svg)])


def _run(entry, mesh, cam):
    skip, reason = entry.skip(mesh=mesh)
    if skip:
        pytest.skip(reason)
    return entry.run(mesh, **entry.check_params(entry_keywords(entry, cam)))


def lumpy_scan(seed=7):
    """A scan-like test mesh: a lumpy sphere (radius ``1 + 0.25 sin 4x cos(4y + 1) + 0.15 sin(4z + 0.5)``,
    with concave regions for suggestive contours) cut flat at ``y = 0.6`` (a crease), its vertices moved along
    their normals by U[−0.1, 0.1] mean edge lengths (scanner noise); 5,120 faces."""
    from meshlines.datasets_gen import normal_jitter

    s = icosphere(4)
    V = np.asarray(s.V, dtype=float)
    r = 1 + 0.25 * np.sin(4 * V[:, 0]) * np.cos(4 * V[:, 1] + 1) + 0.15 * np.sin(4 * V[:, 2] + 0.5)
    V = V * r[:, None]
    V[:, 1] = np.minimum(V[:, 1], 0.6)
    h = Mesh(V, s.F).mean_edge_length
    return Mesh(normal_jitter(V, s.F, 0.1 * h, rng=np.random.default_rng(seed)), s.F)


@pytest.fixture(scope="module")
def generated():
    m = lumpy_scan()
    return m, Camera.fit(m.V, direction=(0.3, 0.2, 1.0), width=400, height=400)


@pytest.mark.parametrize("name", METHODS)
def test_every_method_draws_with_defaults_on_a_generated_scan(name, generated):
    mesh, cam = generated
    ls = _run(registry.get(name), mesh, cam)
    assert len(ls) >= 30 and ls.n_polylines >= 2, (name, len(ls), ls.n_polylines)
    w = _svg_widths(drawing_svg(mesh, [ls], cam))
    assert w.size >= 5, (name, w.size)
    ratio = np.percentile(w, 90) / np.percentile(w, 10)
    assert ratio >= 3.0, (name, ratio)


@pytest.fixture(scope="module")
def real():
    out = {}
    for key, f in REAL.items():
        p = SHARED / f
        if p.is_file():
            m = Mesh.from_file(p, allow_nonmanifold=key == "brain")  # the brain has 4 pinched vertices
            out[key] = (m, Camera.fit(m.V[m.is_referenced], direction=(0.3, 0.2, 1.0), width=512, height=512))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("mesh_name", sorted(REAL))
def test_every_method_draws_with_defaults_on_real_scans(mesh_name, real, capsys):
    if mesh_name not in real:
        pytest.skip(f"{SHARED / REAL[mesh_name]} is absent (set MESHLINES_SHARED_MESHES)")
    mesh, cam = real[mesh_name]
    rows = []
    for name in METHODS:
        entry = registry.get(name)
        if entry.skip(mesh=mesh)[0]:
            continue
        ls = entry.run(mesh, **entry.check_params(entry_keywords(entry, cam)))
        w = _svg_widths(drawing_svg(mesh, [ls], cam))
        ratio = float(np.percentile(w, 90) / np.percentile(w, 10)) if w.size else float("nan")
        rows.append((name, len(ls), ls.n_polylines, w.size, ratio))
    with capsys.disabled():  # the counts the issue asks to state, in the test log
        print(f"\n{mesh_name}: method, segments, polylines, SVG strokes, width P90/P10")  # noqa: T201
        for r in rows:
            print(f"  {r[0]:24s} {r[1]:7d} {r[2]:6d} {r[3]:6d} {r[4]:5.2f}")  # noqa: T201
    for name, nseg, npl, nw, ratio in rows:
        assert nseg >= 150 and npl >= 5 and nw >= 10, (mesh_name, name, nseg, npl, nw)
        assert ratio >= 3.0, (mesh_name, name, ratio)
