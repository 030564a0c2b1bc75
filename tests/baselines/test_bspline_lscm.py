"""B-spline least squares over LSCM (meshlines.baselines.bspline_lscm)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve
from meshlines.baselines import BSplineLSCMFitter, fit_bspline_lscm
from meshlines.baselines._project import SurfaceProjector
from meshlines.baselines._trace import clean_points, trace_points
from meshlines.baselines.bspline_lscm import (
    _SplineSpace,
    bspline_design,
    extract_disk_patch,
    is_disk,
    lscm_uv,
)
from meshlines.geometry import geodesic_curvatures, total_geodesic_curvature
from meshlines.initial_curves import dijkstra_curve
from meshlines.metrics import hausdorff_distance, mean_distance
from meshlines.testing import grid, height_field, icosphere, torus

# ----------------------------------------------------------------------------------------------------
# test meshes come from meshlines.testing


def sine_on_plane():
    V, F = grid(40, 0.05, origin=(-1.0, -1.0), alternate=True)
    m = Mesh(V, F)
    proj = SurfaceProjector(m.V, m.F)
    xs = np.linspace(-0.8, 0.8, 2001)
    pts, pos = proj.locate(np.c_[xs, 0.3 * np.sin(np.pi * xs), np.zeros_like(xs)])
    chain, _ = trace_points(m, pts, pos, normal=(0, 0, 1), locate=proj.locate)
    return m, SurfaceCurve(m, clean_points(m, chain))


def shared_mesh(name):
    env = os.environ.get("MESHLINES_SHARED_MESHES")
    root = Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared" / "meshes"
    path = root / name
    if not path.is_file():
        pytest.skip(f"{path} not found: real-mesh tests need the shared test meshes")
    return path


# ----------------------------------------------------------------------------------------------------
# spline space


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("m", [4, 7, 12])
def test_gram_matrices_are_exact(m, closed):
    S = _SplineSpace(m, closed)
    x, w = np.polynomial.legendre.leggauss(12)  # oracle: 12-point rule per span
    for nu in (1, 2):
        G = S.gram(nu)
        ref = np.zeros_like(G)
        for a, b in zip(S.breaks[:-1], S.breaks[1:]):
            u = 0.5 * (a + b) + 0.5 * (b - a) * x
            D = S.basis(u, nu)
            ref += D.T @ ((0.5 * (b - a) * w)[:, None] * D)
        np.testing.assert_allclose(G, ref, atol=1e-9 * np.abs(ref).max())
        np.testing.assert_allclose(G @ np.ones(m), 0.0, atol=1e-9 * np.abs(G).max())  # constants cost nothing
    # partition of unity, and the periodic space wraps around
    u = np.linspace(0, 1, 50, endpoint=not closed)
    np.testing.assert_allclose(S.basis(u).sum(axis=1), 1.0)


@pytest.mark.parametrize("nu", [0, 1, 2])
@pytest.mark.parametrize(
    "knots",
    [
        np.r_[[0.0] * 3, np.linspace(0.0, 1.0, 6), [1.0] * 3],  # clamped uniform
        np.arange(-3, 11) / 7.0,  # periodic-style uniform
        np.r_[[0.0] * 4, 0.2, 0.2, 0.55, 0.9, [1.0] * 4],  # clamped, non-uniform, a double knot
    ],
)
def test_bspline_design_matches_scipy(knots, nu):
    from scipy.interpolate import BSpline

    n = len(knots) - 4
    u = np.r_[np.linspace(knots[0] - 0.1, knots[-1] + 0.1, 301), knots]
    ref = np.nan_to_num(BSpline(knots, np.eye(n), 3, extrapolate=False).derivative(nu)(u), nan=0.0)
    np.testing.assert_allclose(bspline_design(knots, u, 3, nu), ref, atol=1e-9 * max(1.0, np.abs(ref).max()))


def test_lscm_of_a_planar_grid_is_a_similarity():
    V, F = grid(6, 0.3, alternate=True)
    uv = lscm_uv(V, F, np.array([0, 48]), np.array([[0.0, 0.0], [1.0, 0.0]]))
    D3 = np.linalg.norm(V[:, None, :2] - V[None, :, :2], axis=2)
    D2 = np.linalg.norm(uv[:, None] - uv[None], axis=2)
    ratio = D2[D3 > 0] / D3[D3 > 0]
    assert ratio.max() - ratio.min() < 1e-8


# ----------------------------------------------------------------------------------------------------
# fitting on a flat disk


def test_weak_regularisation_reproduces_a_smooth_curve():
    m, c = sine_on_plane()
    M = len(c)
    h = m.mean_edge_length
    res = fit_bspline_lscm(m, c, a=0.0, b=0.0, n_control=M // 2)
    assert res.info["whole_mesh"] and res.info["n_clamped"] == 0
    d = hausdorff_distance(c, res.curve, tol=1e-3 * h)
    assert d < 0.01 * h, d  # measured 2.2e-4 h
    assert abs(res.K - res.K0) < 0.01 * res.K0
    res_tiny = fit_bspline_lscm(m, c, a=0.0, b=1e-12, n_control=M // 2)
    assert hausdorff_distance(res.curve, res_tiny.curve, tol=1e-3 * h) < 2e-3 * h


def test_strong_curvature_weight_gives_the_chord():
    m, c = sine_on_plane()
    res = fit_bspline_lscm(m, c, a=0.0, b=1e4)
    P = res.curve.positions
    A, B = c.positions[0], c.positions[-1]
    d = (B - A) / np.linalg.norm(B - A)
    off = np.linalg.norm(np.cross(P - A, d), axis=1).max()
    L = np.linalg.norm(B - A)
    assert off < 1e-5 * L, off
    assert res.K < 1e-3
    assert res.curve.points[0] is c.points[0] and res.curve.points[-1] is c.points[-1]
    # the length term alone also pulls towards the chord
    res_a = fit_bspline_lscm(m, c, a=1e4, b=0.0)
    assert np.linalg.norm(np.cross(res_a.curve.positions - A, d), axis=1).max() < 1e-3 * L


def test_more_regularisation_means_less_curvature_and_more_distance():
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    fitter = BSplineLSCMFitter(mesh)
    rs = [fitter.fit(c, a=0.0, b=b) for b in (1e-9, 1e-6, 1e-3)]
    K = [r.K for r in rs]
    d = [r.info["distance"] for r in rs]
    assert K[0] > K[1] > K[2]
    assert d[0] < d[1] < d[2]
    assert rs[0].info["setup_seconds"] >= 0 and rs[1].info["setup_seconds"] == 0.0  # LSCM cached


def test_closed_curve_uses_a_periodic_spline():
    V, F = grid(20, 0.1, origin=(-1.0, -1.0))
    m = Mesh(V, F)
    k = 21
    c = dijkstra_curve(m, [5 * k + 5, 5 * k + 15, 15 * k + 15, 15 * k + 5], closed=True)
    res = fit_bspline_lscm(m, c, b=1e-4)
    assert res.curve.closed and len(res.curve) >= 3
    # a convex loop on a plane turns by 2 pi in total (Gauss–Bonnet), before and after; the spline spreads
    # the four right-angle corners of the square over many small turns
    assert res.K0 == pytest.approx(2 * np.pi) and res.K == pytest.approx(2 * np.pi)
    assert abs(total_geodesic_curvature(res.curve, signed=True)) == pytest.approx(2 * np.pi)
    assert np.abs(geodesic_curvatures(res.curve)).max() < 0.3 < np.abs(geodesic_curvatures(c)).max()


# ----------------------------------------------------------------------------------------------------
# matched mode


@pytest.mark.parametrize("knob", ["scale", "beta"])
@pytest.mark.parametrize("target", [0.12, 0.25])
def test_matched_mode_hits_the_target_distance(knob, target):
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = BSplineLSCMFitter(mesh).fit(c, match_distance=target, match_knob=knob)
    d = hausdorff_distance(c, res.curve, tol=2e-4)  # independent, finer evaluation (h = 0.083)
    assert abs(d / target - 1) < 0.02, (d, res.info)
    assert res.info["converged"] and res.info["iterations"] <= 60
    assert res.info["target"] == target
    assert res.params["match_distance"] == target


def test_matched_mode_reports_an_unreachable_target():
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = BSplineLSCMFitter(mesh).fit(c, match_distance=1e-4)  # below what m = M/4 can follow
    assert not res.info["converged"] and res.info["rel_error"] > 0.02
    SurfaceCurve(mesh, res.curve.points)  # still a valid result


# ----------------------------------------------------------------------------------------------------
# the Hausdorff distance is computed on first access


@pytest.fixture
def hausdorff_calls(monkeypatch):
    import meshlines.metrics as metrics

    calls = []
    real = metrics.hausdorff_distance

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(metrics, "hausdorff_distance", counting)
    return calls


def test_distance_is_computed_on_first_access(hausdorff_calls):
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = BSplineLSCMFitter(mesh).fit(c)
    assert hausdorff_calls == [] and "distance" in res.info
    d = res.info["distance"]
    assert len(hausdorff_calls) == 1
    assert d == float(hausdorff_distance(c, res.curve, tol=mesh.mean_edge_length / 50.0))  # (not counted)
    assert res.info["distance"] == d and dict(res.info)["distance"] == d and len(hausdorff_calls) == 1


def test_matched_mode_reports_the_distance_it_matched(hausdorff_calls):
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = BSplineLSCMFitter(mesh).fit(c, match_distance=0.12)
    n = len(hausdorff_calls)
    # the search compares KD-tree sampled distances; only the fit returned is measured by the metric
    assert n == 1 and res.info["iterations"] > 1
    h = mesh.mean_edge_length
    tol = max(min(h / 50.0, 0.12 / 100.0), h / 200.0)
    assert res.info["distance"] == float(hausdorff_distance(c, res.curve, tol=tol))  # (not counted)
    assert len(hausdorff_calls) == n
    assert res.info["rel_error"] == abs(res.info["distance"] / 0.12 - 1.0)


# ----------------------------------------------------------------------------------------------------
# the grid point location gives the results of the CGAL AABB tree it replaced


def l_shaped_mesh(n=30):
    V, F = grid(n, 1.0 / n)
    c = V[F].mean(axis=1)
    keep = ~((c[:, 0] > 0.5) & (c[:, 1] > 0.5))
    used = np.unique(F[keep])
    inv = -np.ones(len(V), dtype=np.int64)
    inv[used] = np.arange(len(used))
    mesh = Mesh(V[used], inv[F[keep]])
    near = [
        int(np.argmin(np.linalg.norm(mesh.V[:, :2] - p, axis=1)))
        for p in ([0.9, 0.3], [0.45, 0.45], [0.3, 0.9])
    ]
    return mesh, dijkstra_curve(mesh, near)


@pytest.mark.parametrize(
    "problem, params",
    [("height_field", {}), ("height_field", {"b": 1e-4}), ("l_shape", {"b": 1e-3}), ("l_shape", {"b": 1e2})],
)
def test_fit_equals_the_aabb_tree_version(problem, params):
    if problem == "l_shape":  # the chord across the missing quarter leaves the domain: clamped samples
        mesh, c = l_shaped_mesh()
    else:
        mesh, k = height_field()
        c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = BSplineLSCMFitter(mesh).fit(c, **params)
    old = BSplineLSCMFitter(mesh)
    patch, _ = old.patch_for(c)
    patch.uv_locator = SurfaceProjector(patch.uv_mesh.V, patch.uv_mesh.F)
    ref = old.fit(c, **params)
    assert (res.info["n_clamped"] > 0) == (problem == "l_shape")
    assert res.info["n_clamped"] == ref.info["n_clamped"]
    P, Q = res.curve.points, ref.curve.points
    assert [(p.kind, p.verts, p.face) for p in P] == [(q.kind, q.verts, q.face) for q in Q]
    if problem == "l_shape":  # clamped samples: the closest boundary points agree to rounding
        np.testing.assert_allclose(res.curve.positions, ref.curve.positions, rtol=0, atol=1e-13)
    else:  # samples inside the domain: the very same points
        assert P == Q


# ----------------------------------------------------------------------------------------------------
# the uv mesh shares the patch's topology


@pytest.mark.parametrize("surface", ["height_field", "sphere"])
def test_uv_mesh_has_the_topology_of_a_fresh_mesh(surface):
    if surface == "sphere":
        mesh = icosphere(3)
        c = dijkstra_curve(mesh, [0, 5, 9])
    else:
        mesh, k = height_field()
        c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    fitter = BSplineLSCMFitter(mesh)
    fitter.fit(c)
    patch, _ = fitter.patch_for(c)
    uvm = patch.uv_mesh
    fresh = Mesh(np.c_[patch.uv, np.zeros(len(patch.uv))], patch.mesh.F, allow_degenerate=True)
    np.testing.assert_array_equal(uvm.V, fresh.V)
    np.testing.assert_array_equal(uvm.F, fresh.F)
    for name in ("edges", "face_edges", "edge_faces", "is_boundary_edge", "is_referenced", "_halfedge_twin"):
        np.testing.assert_array_equal(getattr(uvm, name), getattr(fresh, name))
    for v in range(uvm.n_vertices):
        assert sorted(uvm.vertex_faces(v).tolist()) == sorted(fresh.vertex_faces(v).tolist())
    assert uvm.mean_edge_length == fresh.mean_edge_length
    assert uvm.boundary_loops == fresh.boundary_loops


# ----------------------------------------------------------------------------------------------------
# closed meshes: patch extraction


def _check_disk_patch(mesh, curve, res):
    patch = extract_disk_patch(mesh, sorted({v for p in curve.points for v in p.verts}), rings=2)
    pm = patch.mesh
    assert not patch.whole and is_disk(pm)
    assert pm.euler_characteristic == 1 and len(pm.boundary_loops) == 1 and pm.n_components == 1
    np.testing.assert_array_equal(pm.V, mesh.V[patch.verts])  # index map back to the input mesh
    np.testing.assert_array_equal(patch.verts[pm.F], mesh.F[patch.faces])
    # the result is a valid surface curve on the original mesh
    assert res.curve.mesh is mesh
    SurfaceCurve(mesh, res.curve.points, closed=res.curve.closed)
    if not curve.closed:
        assert res.curve.points[0] == curve.points[0] and res.curve.points[-1] == curve.points[-1]
    assert np.isfinite(res.K) and res.info["n_clamped"] == 0


def test_sphere_open_and_closed_curves_get_disk_patches():
    mesh = icosphere(3)
    assert not is_disk(mesh)
    c = dijkstra_curve(mesh, [0, 5, 9])
    res = fit_bspline_lscm(mesh, c)
    _check_disk_patch(mesh, c, res)
    assert res.info["patch_faces"] < mesh.n_faces
    # a loop around the equator: the ring band is an annulus, one cap is filled in
    z = mesh.V[:, 2]
    band = np.flatnonzero(np.abs(z) < 0.05)
    band = band[np.argsort(np.arctan2(mesh.V[band, 1], mesh.V[band, 0]))]
    loop = dijkstra_curve(mesh, band[:: max(1, len(band) // 6)], closed=True)
    res = fit_bspline_lscm(mesh, loop)
    _check_disk_patch(mesh, loop, res)
    assert res.info["patch_filled"] > 0


@pytest.mark.realmesh
def test_cow_patch_is_a_disk():
    from meshlines.io import read_mesh

    V, F = read_mesh(shared_mesh("cow.off"))
    mesh = Mesh(V, F)
    c = dijkstra_curve(mesh, [0, 500, 1000])
    res = fit_bspline_lscm(mesh, c)
    _check_disk_patch(mesh, c, res)


def test_a_loop_around_a_handle_has_no_disk_patch():
    mesh = torus()
    loop = dijkstra_curve(mesh, [0, 3, 6], closed=True)  # around the tube
    with pytest.raises(ValueError, match="disk"):
        fit_bspline_lscm(mesh, loop)


# ----------------------------------------------------------------------------------------------------
# errors


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"a": -1.0}, "a"),
        ({"b": -1e-3}, "b"),
        ({"b": float("nan")}, "b"),
        ({"n_control": 3}, "n_control"),
        ({"parameterization": "arc"}, "parameterization"),
        ({"match_knob": "alpha"}, "match_knob"),
        ({"match_distance": 0.0}, "match_distance"),
        ({"match_distance": 0.1, "a": 0.0, "b": 0.0}, "a, b"),
        ({"match_distance": 0.1, "match_knob": "beta", "b": 0.0}, "b"),
        ({"rings": -1}, "rings"),
        ({"uv_map": "conformal"}, "uv_map"),
    ],
)
def test_bad_parameters_name_the_argument(kwargs, name):
    mesh, k = height_field(12)
    c = dijkstra_curve(mesh, [2 * k + 2, 10 * k + 9])
    with pytest.raises(ValueError, match=f"^{name}"):
        fit_bspline_lscm(mesh, c, **kwargs)


def test_missing_libigl_names_the_extra(monkeypatch):
    mesh, k = height_field(8)
    c = dijkstra_curve(mesh, [k + 1, 7 * k + 6])
    monkeypatch.setitem(sys.modules, "igl", None)
    with pytest.raises(ImportError, match=r"meshlines\[geometry\]"):
        fit_bspline_lscm(mesh, c)


def test_unreferenced_vertices_do_not_change_the_fit():
    mesh, k = height_field(12)
    c = dijkstra_curve(mesh, [2 * k + 2, 6 * k + 10, 10 * k + 3])
    extra = Mesh(np.vstack([[[9.0, 9.0, 9.0]], mesh.V]), mesh.F + 1)  # vertex 0 belongs to no face
    c2 = dijkstra_curve(extra, [2 * k + 3, 6 * k + 11, 10 * k + 4])
    a, b = fit_bspline_lscm(mesh, c), fit_bspline_lscm(extra, c2)
    assert b.info["whole_mesh"]
    np.testing.assert_allclose(a.curve.positions, b.curve.positions, atol=1e-9)


# ----------------------------------------------------------------------------------------------------
# real-mesh robustness: singular systems, the number of control points, flips, clamping, refusals


def test_a_singular_system_is_regularised_not_refused():
    mesh, k = height_field(12)
    c = dijkstra_curve(mesh, [2 * k + 2, 10 * k + 9])
    M = len(c)
    res = fit_bspline_lscm(mesh, c, a=0.0, b=0.0, n_control=200)  # far more control points than data
    assert res.info["regularised"] is not None and res.info["regularised"]["condition"] <= 1e12
    # the minimal ridge keeps an interpolating fit: the result stays close to the data
    assert hausdorff_distance(c, res.curve, tol=1e-3) < 0.25 * mesh.mean_edge_length
    assert M < 200 and res.info["status"] in ("ok", "degraded")


def test_matched_mode_chooses_the_number_of_control_points():
    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    M = len(c)
    m0 = max(4, round(M / 4))
    target = 0.045  # about half an edge: closer than m = M/4 control points can follow (>= 0.061)
    fixed = BSplineLSCMFitter(mesh).fit(c, match_distance=target, n_control=m0)
    assert not fixed.info["matched"] and fixed.info["match_status"].startswith("not matched")
    assert fixed.info["status"] == "degraded" and "not matched" in fixed.info["status_reason"]
    assert fixed.info["n_control_tried"] == [m0]
    auto = BSplineLSCMFitter(mesh).fit(c, match_distance=target)
    assert auto.info["matched"] and auto.info["match_status"] == "matched", auto.info["match_status"]
    assert auto.info["m"] > m0 and auto.info["n_control_tried"][0] == m0
    d = hausdorff_distance(c, auto.curve, tol=2e-4)  # independent, finer evaluation
    assert abs(d / target - 1) < 0.03, d


def test_the_failing_matched_call_of_the_cow_returns_a_fit():
    from meshlines.io import read_mesh

    V, F = read_mesh(shared_mesh("cow.off"))
    cow = Mesh(V, F)
    c = dijkstra_curve(cow, [1306, 2735, 2440, 2576])  # raised "singular (condition 1.55e+13)" before
    res = fit_bspline_lscm(cow, c, match_distance=0.02, match_maxeval=8)
    SurfaceCurve(cow, res.curve.points)
    assert res.info["matched"] == (res.info["rel_error"] <= 0.01)
    assert res.info["matched"] or res.info["match_status"].startswith("not matched")
    h = cow.mean_edge_length
    tol = max(min(h / 50, 0.02 / 100), h / 200)
    assert res.info["distance"] == float(hausdorff_distance(c, res.curve, tol=tol))


def test_slim_map_of_a_curved_disk_is_flip_free_and_less_distorted_than_tutte():
    from meshlines.baselines.bspline_lscm import _n_flipped, _signed_areas, slim_uv

    mesh, _ = height_field(16, noise=0.3)
    uv = slim_uv(mesh)
    assert uv is not None and _n_flipped(uv, mesh.F) == 0

    def dirichlet(uv):  # symmetric Dirichlet energy, area weighted (what SLIM minimises)
        V, F = mesh.V, mesh.F
        e = 0.0
        for f in range(len(F)):
            a, b, c = V[F[f]]
            x = b - a
            x /= np.linalg.norm(x)
            y = np.cross(np.cross(x, c - a), x)
            y /= np.linalg.norm(y)
            P = np.array([[(b - a) @ x, (c - a) @ x], [0.0, (c - a) @ y]])
            Q = np.array([uv[F[f][1]] - uv[F[f][0]], uv[F[f][2]] - uv[F[f][0]]]).T
            J = Q @ np.linalg.inv(P)
            area = 0.5 * abs(np.linalg.det(P))
            e += area * (np.sum(J * J) + np.sum(np.linalg.inv(J) ** 2))
        return e

    lscm_like = mesh.V[:, :2] * np.sqrt(
        mesh.face_areas.sum() / abs(_signed_areas(mesh.V[:, :2], mesh.F).sum())
    )
    assert dirichlet(uv) <= dirichlet(lscm_like) * 1.0001  # the xy projection is a fair flip-free start too
    res = fit_bspline_lscm(mesh, dijkstra_curve(mesh, [20, 150, 270]), uv_map="slim")
    assert res.info["uv_map"] == "slim" and res.info["uv_flipped"] == 0


def test_lscm_flips_switch_to_the_flip_free_map_on_a_real_mesh():
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
    from baselines_real import fps_picks

    mesh = Mesh.from_file(shared_mesh("jigsaw_veins.stl"))  # an STL soup: welded by position
    c = dijkstra_curve(mesh, fps_picks(mesh, 4, 0))
    lscm = fit_bspline_lscm(mesh, c, uv_map="lscm")
    auto = fit_bspline_lscm(mesh, c)
    assert lscm.info["uv_flipped"] > 0 and lscm.info["status"] == "degraded"
    assert "flipped" in lscm.info["status_reason"]
    assert auto.info["uv_map"] == "slim" and auto.info["uv_flipped"] == 0
    assert auto.info["uv_flipped_lscm"] == lscm.info["uv_flipped"]
    assert auto.ratio < 1.0


def test_clamped_samples_make_a_degraded_result():
    mesh, c = l_shaped_mesh()
    res = fit_bspline_lscm(mesh, c, b=1e2)
    assert res.info["n_clamped"] > 0 and res.info["status"] == "degraded"
    assert "clamped" in res.info["status_reason"]
    ok = fit_bspline_lscm(*height_field_curve())
    assert ok.info["n_clamped"] == 0 and ok.info["status"] == "ok" and ok.info["status_reason"] == ""


def height_field_curve():
    mesh, k = height_field()
    return mesh, dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])


def test_refusals_name_the_cause():
    from meshlines import SurfacePoint
    from meshlines.baselines.bspline_lscm import _refusal_reason

    # a loop around the tube of a torus does not separate it: the handle message
    mesh = torus()
    loop = dijkstra_curve(mesh, [0, 3, 6], closed=True)
    with pytest.raises(ValueError, match="does not separate the surface.*handle"):
        fit_bspline_lscm(mesh, loop)
    # a separating loop on a sphere that runs back along itself: the overlap, not a handle
    sphere = icosphere(2)
    base = dijkstra_curve(sphere, [0, 20, 40], closed=True)
    vs = [p.verts[0] for p in base.points]
    nb = [int(v) for v in np.flatnonzero(sphere.vertex_adjacency[vs[1]].toarray().ravel()) if v not in vs]
    spur = vs[:2] + [nb[0]] + vs[1:]  # ... v1, w, v1 ... : a retraced spur
    c = SurfaceCurve(sphere, [SurfacePoint.vertex(v) for v in spur], closed=True)
    msg = _refusal_reason(sphere, c, "mesh: no disk-topology patch (test)")
    assert "separates the surface but overlaps itself" in msg and "handle" not in msg


def test_matched_mode_on_the_mean_distance():
    mesh, c = height_field_curve()
    res = BSplineLSCMFitter(mesh).fit(c, match_distance=0.03, match_measure="mean")
    assert res.info["matched"] and res.info["match_measure"] == "mean"
    d = mean_distance(c, res.curve, tol=1e-4)  # independent, finer quadrature
    assert abs(d / 0.03 - 1) < 0.015 and res.info["mean_distance"] == pytest.approx(d, rel=1e-3)
    assert res.info["distance"] > d  # the Hausdorff distance is larger: one point sets it


def test_surface_map_back_leaves_less_of_the_distortion_in_the_curve():
    from meshlines.initial_curves import plane_cut_curve

    pytest.importorskip("CGAL")
    cow = Mesh.from_file(shared_mesh("cow.off"))
    c = plane_cut_curve(cow, cow.V.mean(axis=0), [1.0, 0.0, 0.0])  # a smooth loop, K0 = 0.90
    uv = fit_bspline_lscm(cow, c)
    surface = fit_bspline_lscm(cow, c, map_back="surface")
    assert uv.info["uv_flipped"] > 0 and uv.info["uv_flipped_near"] == 0 and uv.info["uv_map"] == "lscm"
    assert surface.K < 0.5 * uv.K  # measured 1.75 against 8.39
    h = cow.mean_edge_length
    assert hausdorff_distance(c, surface.curve, tol=h / 50) < 0.2 * h
