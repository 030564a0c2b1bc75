"""The single-threaded C++ Rusinkiewicz reference of the benchmarks (benchmarks/reference/rusinkiewicz.cpp)
against :class:`meshlines.diffgeo.DiffGeo`.

The two implement the same definitions independently (different loop structure, arithmetic order and some
closed forms), so every output must agree to rounding, far below 1e-10 relative; this checks both at once.
Frame conventions: the tangent frame ``u = unit(n × a)`` picks the coordinate axis ``a`` least aligned with
``n``; where two axes tie up to rounding the two programs may pick different axes, so the tensors ``II`` and
``C`` are compared as frame-independent 3-D tensors (``Σ II_ij e_i ⊗ e_j`` with ``e = (u, v)``), and in raw
``(u, v)`` components only where the two frames coincide. Principal directions are compared up to sign (away
from umbilics). Skipped without g++ on PATH; compiles the program once per module (about 1 s).
"""

import importlib.util
import shutil
import statistics
from pathlib import Path

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.diffgeo import DiffGeo

HELPER = Path(__file__).resolve().parents[2] / "benchmarks" / "reference" / "cpp_rusinkiewicz.py"
CUBIC = [0.3, 0.1, -0.2, 0.25, -0.1, 0.15, 0.05]  # a generic cubic height field
TOL = 1e-10  # relative agreement required between the two implementations


@pytest.fixture(scope="module")
def cpp():
    if not HELPER.exists():
        pytest.skip("benchmarks/reference/ not present (not a source checkout)")
    if shutil.which("g++") is None:
        pytest.skip("g++ not found on PATH: cannot compile the C++ reference")
    spec = importlib.util.spec_from_file_location("_cpp_rusinkiewicz", HELPER)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def exe(cpp, tmp_path_factory):
    # the benchmark's flags, plus warnings as errors so that the reference stays warning-free
    flags = (*cpp.DEFAULT_FLAGS, "-Wall", "-Wextra", "-Werror")
    return cpp.build(flags, compiler=shutil.which("g++"), cache_dir=tmp_path_factory.mktemp("cpp"))


# ------------------------------------------------------------------------------------------------- meshes


def delaunay_graph(seed=7, n_points=500):
    """Random points in a square, Delaunay-triangulated, lifted onto a non-polynomial height field: irregular
    valences, many obtuse triangles, a boundary."""
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(seed)
    P = rng.uniform(-1.0, 1.0, (n_points, 2))
    F = Delaunay(P).simplices.astype(np.int64)
    x, y = P.T
    V = np.stack([x, y, 0.3 * x * x - 0.5 * x * y + 0.2 * y**3 + 0.1 * np.sin(3 * x)], axis=1)
    up = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])[:, 2] > 0
    F[~up] = F[~up][:, ::-1]  # counter-clockwise seen from +z
    return V, F


def jittered_sphere(seed=3):
    """An icosphere with every vertex moved randomly (about a fifth of an edge) and re-projected: a closed
    irregular mesh with obtuse triangles."""
    s = dg.sphere(1.3, subdivisions=3)
    rng = np.random.default_rng(seed)
    V = s.V + 0.05 * rng.standard_normal(s.V.shape)
    return 1.3 * V / np.linalg.norm(V, axis=1, keepdims=True), s.F


MESHES = {
    "sphere": lambda: (lambda s: (s.V, s.F))(dg.sphere(1.7, subdivisions=3)),
    "torus": lambda: (lambda s: (s.V, s.F))(dg.torus(2.0, 0.6, n_major=48, n_minor=24)),
    "graph": lambda: (lambda s: (s.V, s.F))(dg.polynomial_graph(CUBIC, n=21)),
    "delaunay": delaunay_graph,
    "jittered sphere": jittered_sphere,
}


# ------------------------------------------------------------------------------------------------ helpers


def quadratic_3d(II, u, v):
    """(n, 3, 3) embedding of the tangent tensors ``II = (A, B, C)`` given in the frames ``(u, v)``."""
    A, B, C = (II[:, j, None, None] for j in range(3))
    uu = u[:, :, None] * u[:, None, :]
    uv = u[:, :, None] * v[:, None, :]
    vv = v[:, :, None] * v[:, None, :]
    return A * uu + B * (uv + uv.transpose(0, 2, 1)) + C * vv


def cubic_3d(Cabcd, u, v):
    """(n, 3, 3, 3) embedding of the symmetric tensors ``(a, b, c, d)`` given in the frames ``(u, v)``."""
    e = (u, v)
    T = np.zeros((u.shape[0], 3, 3, 3))
    for i in range(2):
        for j in range(2):
            for k in range(2):
                coef = Cabcd[:, i + j + k, None, None, None]
                T += coef * e[i][:, :, None, None] * e[j][:, None, :, None] * e[k][:, None, None, :]
    return T


def deviations(res, geo):
    """Largest deviation of each C++ output from ``geo``, relative to the scale of the quantity."""
    m = geo.mesh
    k1, k2, d1, d2 = geo.principal
    u, v = geo.frames
    kscale = max(np.abs(k1).max(), np.abs(k2).max())
    C3 = cubic_3d(geo.derivative_tensor, u, v)
    cscale = max(np.abs(C3).max(), kscale / m.mean_edge_length)  # C is ~ k/h where it is rounding noise
    out = {
        "normals": np.abs(res["normals"] - geo.normals).max(),
        "areas": np.abs(res["areas"] - geo.vertex_areas).max() / geo.vertex_areas.max(),
        "k1": np.abs(res["k1"] - k1).max() / kscale,
        "k2": np.abs(res["k2"] - k2).max() / kscale,
        "II": np.abs(
            quadratic_3d(res["II"], res["u"], res["v"]) - quadratic_3d(geo.curvature_tensor, u, v)
        ).max()
        / kscale,
        "C": np.abs(cubic_3d(res["C"], res["u"], res["v"]) - C3).max() / cscale,
    }
    same = np.abs(res["u"] - u).max(axis=1) < 1e-12  # vertices where both chose the same frame
    out["frames"] = np.abs(np.cross(res["normals"], res["u"]) - res["v"]).max()  # v = n × u
    out["II raw"] = np.abs(res["II"][same] - geo.curvature_tensor[same]).max(initial=0.0) / kscale
    out["C raw"] = np.abs(res["C"][same] - geo.derivative_tensor[same]).max(initial=0.0) / cscale
    gap = (k1 - k2) > 1e-3 * kscale  # principal directions are defined up to sign away from umbilics
    if gap.any():
        sign = np.sign(np.einsum("ij,ij->i", res["d1"][gap], d1[gap]))[:, None]
        out["d1"] = np.abs(sign * res["d1"][gap] - d1[gap]).max()
        out["d2"] = np.abs(sign * res["d2"][gap] - d2[gap]).max()
    return {k: float(x) for k, x in out.items()}, float(same.mean())


# ------------------------------------------------------------------------------------------------- tests


@pytest.mark.parametrize("normals", ["corrected", "max"])
@pytest.mark.parametrize("name", list(MESHES))
def test_cpp_reference_agrees_with_diffgeo(cpp, exe, name, normals):
    V, F = MESHES[name]()
    geo = DiffGeo(Mesh(V, F), normals=normals)
    info, res = cpp.run(exe, V, F, normals=normals, results=True)
    assert (info["n_vertices"], info["n_faces"], info["normals"]) == (V.shape[0], F.shape[0], normals)
    dev, same_frames = deviations(res, geo)
    bad = {k: x for k, x in dev.items() if not x <= TOL}
    assert not bad, f"{name}/{normals}: deviations above {TOL:g}: {bad} (all: {dev})"
    assert same_frames > 0.95, f"the frames differ at {1 - same_frames:.1%} of the vertices (axis ties only)"
    if name != "sphere":
        assert "d1" in dev  # the direction check ran


def test_cpp_reference_against_analytic_curvature(cpp, exe):
    s = dg.sphere(1.7, subdivisions=3)
    _, res = cpp.run(exe, s.V, s.F, results=True)
    assert np.abs(res["k1"] - 1 / 1.7).max() < 1e-3 and np.abs(res["k2"] - 1 / 1.7).max() < 1e-3
    assert np.abs(res["C"]).max() < 1e-2  # C = 0 on a sphere
    assert np.abs(res["normals"] - s.normals).max() < 1e-3
    assert np.isclose(res["areas"].sum(), 4 * np.pi * 1.7**2, rtol=1e-2)
    assert np.isclose(res["areas"].sum(), Mesh(s.V, s.F).face_areas.sum(), rtol=1e-12)

    t = dg.torus(2.0, 0.6, n_major=48, n_minor=24)
    _, res = cpp.run(exe, t.V, t.F, results=True)
    assert np.abs(res["k1"] - t.k1).max() < 0.03 and np.abs(res["k2"] - t.k2).max() < 0.03
    assert np.abs(res["normals"] - t.normals).max() < 0.02
    assert np.all(np.abs(np.einsum("ij,ij->i", res["d1"], t.d1)) > 0.99)  # along the meridians


def test_comparison_detects_a_different_definition(cpp, exe):
    # Max-weighted normals instead of the corrected ones: a real, if small, definitional difference must
    # show up far above the tolerance (the comparison is not vacuous)
    V, F = MESHES["delaunay"]()
    geo = DiffGeo(Mesh(V, F), normals="corrected")
    _, res = cpp.run(exe, V, F, normals="max", results=True)
    dev, _ = deviations(res, geo)
    assert min(dev["normals"], dev["k1"], dev["k2"], dev["C"]) > 1e3 * TOL


def test_cpp_reference_timing_report_and_errors(cpp, exe, tmp_path):
    V, F = MESHES["graph"]()
    info, res = cpp.run(exe, V, F, repeats=3)
    assert res is None
    assert len(info["times"]) == 3 and info["median"] == pytest.approx(statistics.median(info["times"]))
    phases = info["phases"]
    assert set(phases) == {"face_geometry", "point_areas", "normals", "curvature", "derivatives"}
    for rep in range(3):
        assert sum(p[rep] for p in phases.values()) <= info["times"][rep] * (1 + 1e-9)
    with pytest.raises(RuntimeError, match="out of range"):
        cpp.run(exe, V, np.where(F == 0, V.shape[0], F))
