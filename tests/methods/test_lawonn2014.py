"""Tests of the Lawonn et al. (2014) curve-smoothing method: invariants, limits and bad input."""

import math

import numpy as np
import pytest

from meshlines import CurveError, Mesh, SurfaceCurve, SurfacePoint, total_geodesic_curvature
from meshlines.initial_curves import dijkstra_curve
from meshlines.methods import CurveSmoother, smooth_curve
from meshlines.testing import cubic_height, icosphere, torus, vertex_curve, zigzag_path
from meshlines.testing import graph_grid as grid_mesh

# ------------------------------------------------------------------------------------------------------------
# meshes built here so that the tests do not depend on the generators under test elsewhere


def cubic_surface(coeffs, n=41):
    return grid_mesh(n, height=cubic_height(coeffs))


def hausdorff(A, B, samples=25):
    from scipy.spatial.distance import cdist

    def dense(P):
        s = np.linspace(0, 1, samples, endpoint=False)[:, None]
        out = [a + (b - a) * s for a, b in zip(P[:-1], P[1:])]
        return np.vstack(out + [P[-1:]])

    D = cdist(dense(A), dense(B))
    return max(D.min(axis=0).max(), D.min(axis=1).max())


def random_cases(count, seed):
    """Seeded random (mesh, curve) pairs: noisy grids, polynomial surfaces and spheres, open and closed."""
    rng = np.random.default_rng(seed)
    for k in range(count):
        kind = k % 3
        if kind == 0:
            mesh = grid_mesh(17, rng=rng, jitter=0.3, height=lambda x, y: 0.1 * np.sin(2 * x) * np.cos(y))
        elif kind == 1:
            mesh = cubic_surface(rng.uniform(-0.75, 0.75, 7), n=21)
        else:
            mesh = icosphere(2)
        interior = np.flatnonzero(~mesh.is_boundary_vertex)
        closed = bool(k % 2) and kind == 2
        ctrl = rng.choice(interior, size=3, replace=False)
        try:
            curve = dijkstra_curve(mesh, ctrl, closed=closed)
        except ValueError:
            continue
        if len(curve) < 4:
            continue
        yield mesh, curve, dict(t=float(rng.choice([0.0, 0.1, 0.5])), rings=int(rng.integers(1, 4)))


# ------------------------------------------------------------------------------------------------------------
# invariants


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_invariants_on_random_meshes(seed):
    """Every iteration: curve on the surface (adjacency), K never increases (within the stated safeguard
    tolerance), and the returned curve respects the allowable region."""
    for mesh, curve, params in random_cases(6, seed):
        Ks = []

        def check(it, c):
            assert c.mesh is mesh
            # SurfaceCurve validated the adjacency invariant on construction; check positions too
            P = c.positions
            assert np.all(np.isfinite(P))
            Ks.append(total_geodesic_curvature(c))

        res = smooth_curve(mesh, curve, iterations=15, tau=0.1, callback=check, **params)
        K0 = total_geodesic_curvature(curve)
        seq = [K0] + Ks
        tol = res.params["growth_tol"]  # whole-iteration bound on the growth of K
        for a, b in zip(seq[:-1], seq[1:]):
            assert b <= a * (1 + tol) + 1e-9, (a, b)
        assert res.K <= res.K0 * (1 + tol) + 1e-9
        assert res.max_local_increase <= res.params["safeguard_tol"]
        # allowable region: every final point within T of its original point
        disp = np.linalg.norm(res.curve.positions - res.origins, axis=1)
        assert np.all(disp <= res.radii * (1 + 1e-9))
        # end points of open curves never move
        if not curve.closed:
            assert res.curve.points[0] == curve.points[0]
            assert res.curve.points[-1] == curve.points[-1]
        assert res.K == pytest.approx(total_geodesic_curvature(res.curve), rel=1e-12)


def test_rigid_motion_invariance():
    rng = np.random.default_rng(7)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    path = zigzag_path()
    res = smooth_curve(mesh, vertex_curve(mesh, path), t=0.1, iterations=30)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    moved = mesh.transformed(R=Q, t=[3.0, -1.0, 2.0], scale=2.5)
    res2 = smooth_curve(moved, vertex_curve(moved, path), t=0.1, iterations=30)
    assert res2.K == pytest.approx(res.K, rel=1e-6, abs=1e-9)
    assert res2.reason == res.reason
    assert [p.verts for p in res2.curve] == [p.verts for p in res.curve]


# ------------------------------------------------------------------------------------------------------------
# limits of the parameter t


def test_t_one_leaves_curve_unchanged():
    rng = np.random.default_rng(3)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    res = smooth_curve(mesh, curve, t=1.0, iterations=50)
    assert res.curve.points == curve.points
    assert res.K == pytest.approx(res.K0)
    assert res.reason == "target_reached"


def test_decreasing_t_gives_smaller_curvature_and_larger_distance():
    rng = np.random.default_rng(11)
    Ks = {t: [] for t in (0.5, 0.1, 0.0)}
    ds = {t: [] for t in (0.5, 0.1, 0.0)}
    for _ in range(3):
        mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
        curve = vertex_curve(mesh, zigzag_path())
        solver = CurveSmoother(mesh)
        for t in Ks:
            res = solver.smooth(curve, t=t, iterations=60)
            Ks[t].append(res.K)
            ds[t].append(hausdorff(curve.positions, res.curve.positions))
    mK = [np.mean(Ks[t]) for t in (0.5, 0.1, 0.0)]
    md = [np.mean(ds[t]) for t in (0.5, 0.1, 0.0)]
    assert mK[0] > mK[1] > mK[2]
    assert md[0] < md[1] < md[2]


def test_t_zero_on_plane_gives_straight_segment():
    n = 15
    mesh = grid_mesh(n)
    a, b = 1 * n + 1, 9 * n + 13
    curve = dijkstra_curve(mesh, [a, b])
    res = smooth_curve(mesh, curve, t=0.0, tau=0.0, iterations=400, rings=20, step="desired")
    chord = np.linalg.norm(mesh.V[b] - mesh.V[a])
    assert curve.length > chord * 1.02  # the staircase is clearly longer
    assert res.curve.length == pytest.approx(chord, rel=2e-3)
    # every point lies close to the segment
    P = res.curve.positions
    d = P - mesh.V[a]
    u = (mesh.V[b] - mesh.V[a]) / chord
    off = np.linalg.norm(d - np.outer(d @ u, u), axis=1)
    assert off.max() < 0.01 * chord


def test_t_zero_matches_edge_flip_geodesic():
    """t = 0 with a large region converges to a locally shortest geodesic: within 0.5 % of the length of
    potpourri3d's edge-flip geodesic started from the same Dijkstra path (saddle graph z = 0.3 (x² - y²),
    the spec's λ from the desired angle)."""
    pp3d = pytest.importorskip("potpourri3d")
    n = 31
    mesh = grid_mesh(n, height=lambda x, y: 0.3 * (x * x - y * y))
    curve = dijkstra_curve(mesh, [4 * n + 2, 15 * n + 27])
    path = [p.verts[0] for p in curve]
    ref = pp3d.EdgeFlipGeodesicSolver(mesh.V, mesh.F).find_geodesic_path_poly(path)
    L_ref = float(np.linalg.norm(np.diff(ref, axis=0), axis=1).sum())
    assert curve.length > L_ref * 1.05  # the Dijkstra path is clearly not geodesic
    res = smooth_curve(mesh, curve, t=0.0, tau=0.0, iterations=700, rings=40, step="desired")
    assert abs(res.curve.length - L_ref) / L_ref < 0.005
    assert hausdorff(res.curve.positions, ref) < mesh.mean_edge_length


def test_quick_table1_ratio_close_to_t():
    """A quick Table 1: 100 iterations, δ = 0.25, the (h h d d) x 9 zig-zag, 10 surfaces: K'/K0 within
    ±0.05 of t for t = 0.5 and t = 0.1."""
    rng = np.random.default_rng(2014)
    path = zigzag_path()
    ratios = {0.5: [], 0.1: []}
    for _ in range(10):
        mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
        solver = CurveSmoother(mesh)
        curve = vertex_curve(mesh, path)
        for t in ratios:
            res = solver.smooth(curve, t=t, tau=0.1, iterations=100)
            ratios[t].append((res.K0, res.K))
    for t, rows in ratios.items():
        K0, K = np.mean(rows, axis=0)
        assert abs(K / K0 - t) <= 0.05, (t, K / K0)


def test_closed_curve_on_sphere_keeps_enclosed_curvature():
    """On a sphere a closed curve cannot lose its turning: Gauss-Bonnet keeps Σκ = 2π - enclosed area."""
    mesh = icosphere(3)
    from meshlines.initial_curves import plane_cut_curve

    pytest.importorskip("CGAL")
    curve = plane_cut_curve(mesh, [0, 0, 0.5], [0, 0, 1])
    # perturb: replace by its Dijkstra approximation through vertices near the cut
    ctrl = sorted({min(p.verts, key=lambda v: abs(mesh.V[v, 2] - 0.5)) for p in curve})
    ctrl = sorted(ctrl, key=lambda v: math.atan2(mesh.V[v, 1], mesh.V[v, 0]))[::3]
    init = dijkstra_curve(mesh, ctrl, closed=True)
    res = smooth_curve(mesh, init, t=0.0, iterations=50, rings=2)
    from meshlines import geodesic_curvatures

    signed0 = geodesic_curvatures(init).sum()
    signed1 = geodesic_curvatures(res.curve).sum()
    assert res.curve.closed
    assert abs(signed1) > 1.0  # a closed curve around a cap keeps a large total turning
    assert res.K <= res.K0 * (1 + 1e-3)
    assert np.sign(signed0) == np.sign(signed1)


def test_boundary_vertices_are_never_free_positions():
    n = 11
    mesh = grid_mesh(n, height=lambda x, y: 0.2 * x * y)
    # a curve hugging the boundary row j = 1 between two boundary-adjacent vertices
    path = [1 * n + i for i in range(1, 10)]
    path = [path[0], 0 * n + 2, 0 * n + 3, 0 * n + 4, 1 * n + 5, 1 * n + 6]
    curve = dijkstra_curve(mesh, path)
    res = smooth_curve(mesh, curve, t=0.0, iterations=40, rings=3)
    start_boundary = {p for p in curve.points if p.kind == "vertex" and mesh.is_boundary_vertex[p.verts[0]]}
    for p in res.curve.points[1:-1]:
        if p.kind == "vertex" and mesh.is_boundary_vertex[p.verts[0]]:
            assert p in start_boundary  # only original boundary points may remain where they were


def test_solver_reuse_gives_identical_results():
    rng = np.random.default_rng(5)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    solver = CurveSmoother(mesh)
    a = solver.smooth(curve, t=0.1, iterations=20)
    b = solver.smooth(curve, t=0.1, iterations=20)
    c = smooth_curve(mesh, curve, t=0.1, iterations=20)
    assert a.curve.points == b.curve.points == c.curve.points
    assert a.history == b.history


def test_history_and_result_fields():
    rng = np.random.default_rng(6)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    res = smooth_curve(mesh, vertex_curve(mesh, zigzag_path()), t=0.1, iterations=10)
    assert res.history[0]["iteration"] == 0 and res.history[0]["K"] == pytest.approx(res.K0)
    assert len(res.history) == res.iterations + 1
    assert res.reason in {"target_reached", "no_decrease", "allowable_region", "max_iterations"}
    assert sum(h["splits"] for h in res.history[-1:]) > 0
    assert res.desired_total == pytest.approx(0.1 * res.K0)


@pytest.mark.parametrize(
    "option",
    [
        dict(desired="length_weighted"),
        dict(desired="uniform"),
        dict(tau_mode="angle"),
        dict(step="full"),
        dict(step="desired"),
        dict(region="freeze"),
    ],
)
def test_alternative_readings_keep_invariants(option):
    rng = np.random.default_rng(8)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    res = smooth_curve(mesh, curve, t=0.1, iterations=20, **option)
    assert res.K < res.K0
    disp = np.linalg.norm(res.curve.positions - res.origins, axis=1)
    assert np.all(disp <= res.radii * (1 + 1e-9))


# ------------------------------------------------------------------------------------------------------------
# bad input


def test_bad_parameters_raise_clear_errors():
    mesh = grid_mesh(9)
    curve = dijkstra_curve(mesh, [10, 60])
    with pytest.raises(ValueError, match="^t:"):
        smooth_curve(mesh, curve, t=1.5)
    with pytest.raises(ValueError, match="^t:"):
        smooth_curve(mesh, curve, t=-0.1)
    with pytest.raises(ValueError, match="^tau:"):
        smooth_curve(mesh, curve, tau=-0.01)
    with pytest.raises(ValueError, match="^rings:"):
        smooth_curve(mesh, curve, rings=0)
    with pytest.raises(ValueError, match="^iterations:"):
        smooth_curve(mesh, curve, iterations=0)
    with pytest.raises(ValueError, match="^desired: unknown option 'bogus'"):
        smooth_curve(mesh, curve, desired="bogus")
    with pytest.raises(TypeError, match="^t:"):
        smooth_curve(mesh, curve, t="0.1")
    with pytest.raises(TypeError, match="^mesh:"):
        smooth_curve("mesh.off", curve)


def test_short_curve_and_foreign_curve_refused():
    mesh = grid_mesh(9)
    two = SurfaceCurve(mesh, [SurfacePoint.vertex(10), SurfacePoint.vertex(11)])
    with pytest.raises(CurveError, match="at least 3 points"):
        smooth_curve(mesh, two)
    other = grid_mesh(7)
    foreign = dijkstra_curve(other, [8, 40])
    with pytest.raises(CurveError, match="different mesh"):
        smooth_curve(mesh, foreign)


def test_control_vertices_on_different_components():
    a = grid_mesh(5)
    V = np.vstack([a.V, a.V + [5.0, 0, 0]])
    F = np.vstack([a.F, a.F + a.n_vertices])
    mesh = Mesh(V, F)
    with pytest.raises(ValueError, match="different connected components"):
        smooth_curve(mesh, [6, a.n_vertices + 6])
    with pytest.raises(ValueError, match="out of range"):
        smooth_curve(mesh, [6, 10**6])


def test_nonmanifold_mesh_refused():
    mesh = Mesh(
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, -1, 0]],
        [[0, 1, 2], [0, 1, 3], [0, 1, 4]],
        allow_nonmanifold=True,
    )
    with pytest.raises(ValueError, match="manifold"):
        CurveSmoother(mesh)


# ------------------------------------------------------------------------------------------------------------
# calibration options: update order, bounded and fixed steps, the target band


def _check_invariants(mesh, curve, **params):
    """Run with a callback and assert on-surface curves, K non-increasing within the safeguard tolerance,
    the allowable region and fixed end points; returns the result."""
    Ks = []

    def check(it, c):
        assert c.mesh is mesh
        assert np.all(np.isfinite(c.positions))  # SurfaceCurve itself validated the adjacency invariant
        Ks.append(total_geodesic_curvature(c))

    res = smooth_curve(mesh, curve, callback=check, **params)
    tol = res.params["growth_tol"]
    seq = [total_geodesic_curvature(curve)] + Ks
    for a, b in zip(seq[:-1], seq[1:], strict=True):
        assert b <= a * (1 + tol) + 1e-9, (a, b)
    assert res.max_local_increase <= res.params["safeguard_tol"]
    disp = np.linalg.norm(res.curve.positions - res.origins, axis=1)
    assert np.all(disp <= res.radii * (1 + 1e-9))
    if not curve.closed:
        assert res.curve.points[0] == curve.points[0]
        assert res.curve.points[-1] == curve.points[-1]
    assert res.K == pytest.approx(total_geodesic_curvature(res.curve), rel=1e-12)
    return res


@pytest.mark.parametrize(
    "option",
    [
        dict(order="simultaneous"),
        dict(order="simultaneous", step="desired"),
        dict(order="simultaneous", step="bounded", max_step=0.05),
        dict(order="simultaneous", region="freeze"),
        dict(step="bounded", max_step=0.02),
        dict(step="bounded", max_step=0.3, region="freeze"),
        dict(step="fixed", damping=0.1),
        dict(target_band="none"),
    ],
)
def test_calibration_options_keep_invariants_on_random_meshes(option):
    for mesh, curve, params in random_cases(6, 21):
        _check_invariants(mesh, curve, iterations=12, tau=0.1, **params, **option)


@pytest.mark.parametrize(
    "option",
    [dict(order="simultaneous"), dict(step="bounded", max_step=0.02), dict(step="fixed", damping=0.07)],
)
def test_calibration_options_on_the_table1_zigzag(option):
    rng = np.random.default_rng(31)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    res = _check_invariants(mesh, curve, t=0.1, iterations=40, **option)
    assert res.K < 0.6 * res.K0
    assert res.params["order"] == option.get("order", "sequential")


def test_simultaneous_order_is_deterministic_and_differs_from_sequential():
    rng = np.random.default_rng(12)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    solver = CurveSmoother(mesh)
    a = solver.smooth(curve, t=0.0, iterations=10, order="simultaneous")
    b = solver.smooth(curve, t=0.0, iterations=10, order="simultaneous")
    c = solver.smooth(curve, t=0.0, iterations=10, order="sequential")
    assert a.curve.points == b.curve.points and a.history == b.history
    assert a.curve.points != c.curve.points
    assert a.K < a.K0


def test_simultaneous_order_straightens_on_a_plane():
    n = 15
    mesh = grid_mesh(n)
    a, b = 1 * n + 1, 9 * n + 13
    curve = dijkstra_curve(mesh, [a, b])
    res = smooth_curve(
        mesh, curve, t=0.0, tau=0.0, iterations=300, rings=20, step="desired", order="simultaneous"
    )
    chord = np.linalg.norm(mesh.V[b] - mesh.V[a])
    assert res.curve.length == pytest.approx(chord, rel=5e-3)


def test_bounded_step_caps_the_first_iteration_displacement():
    """step="bounded": a relocation moves a point at most max_step edge lengths (an edge move that lands on
    a vertex and splits it at once is two relocations), so the first iteration moves no point farther than
    2·max_step times the longest edge (the merges of handleCriticalVertices are not capped, but on this
    zig-zag they only join points that already coincide); the desired step moves much farther."""
    rng = np.random.default_rng(4)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    E = mesh.V[mesh.F[:, [1, 2, 0]]] - mesh.V[mesh.F]
    longest = float(np.linalg.norm(E, axis=2).max())
    for max_step in (0.01, 0.05, 0.2):
        res = smooth_curve(mesh, curve, t=0.0, iterations=1, step="bounded", max_step=max_step)
        assert 0 < res.history[1]["max_displacement"] <= 2 * max_step * longest * (1 + 1e-9)
    free = smooth_curve(mesh, curve, t=0.0, iterations=1, step="desired")
    assert free.history[1]["max_displacement"] > 2 * 0.05 * longest


def test_smaller_bounded_steps_converge_more_slowly():
    rng = np.random.default_rng(9)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    solver = CurveSmoother(mesh)
    Ks = [solver.smooth(curve, t=0.0, iterations=10, step="bounded", max_step=m).K for m in (0.01, 0.03, 0.3)]
    assert Ks[0] > Ks[1] > Ks[2]


def test_fixed_step_limits():
    """step="fixed": λ = min(damping, λ_desired). With damping 1 it is the desired step; a smaller damping
    slows the decrease, and (unlike "damped") its first moves do not shrink with t when κ_d is small."""
    rng = np.random.default_rng(14)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    solver = CurveSmoother(mesh)
    one = solver.smooth(curve, t=0.1, iterations=5, step="fixed", damping=1.0)
    desired = solver.smooth(curve, t=0.1, iterations=5, step="desired")
    assert one.curve.points == desired.curve.points and one.history == desired.history
    slow = solver.smooth(curve, t=0.1, iterations=5, step="fixed", damping=0.05)
    assert desired.K < slow.K < slow.K0
    # t = 0.5: the damped step is damping times a desired step that stops halfway, the fixed step is not
    fixed_half = solver.smooth(curve, t=0.5, iterations=3, step="fixed", damping=0.05)
    damped_half = solver.smooth(curve, t=0.5, iterations=3, step="damped", damping=0.05)
    assert fixed_half.K < damped_half.K


def test_target_band_sets_the_curvature_abort():
    rng = np.random.default_rng(17)
    mesh = cubic_surface(rng.uniform(-0.25, 0.25, 7))
    curve = vertex_curve(mesh, zigzag_path())
    solver = CurveSmoother(mesh)
    band = solver.smooth(curve, t=0.5, iterations=100, target_band="tau")
    exact = solver.smooth(curve, t=0.5, iterations=100, target_band="none")
    assert band.reason == exact.reason == "target_reached"
    assert 0.5 < band.ratio <= 0.55 + 1e-12
    assert exact.ratio <= 0.5 + 1e-12
    assert exact.iterations > band.iterations


def test_calibration_options_are_validated():
    mesh = grid_mesh(9)
    curve = dijkstra_curve(mesh, [10, 60])
    with pytest.raises(ValueError, match="^order: unknown option 'jacobi'"):
        smooth_curve(mesh, curve, order="jacobi")
    with pytest.raises(ValueError, match="^step: unknown option"):
        smooth_curve(mesh, curve, step="capped")
    with pytest.raises(ValueError, match="^max_step:"):
        smooth_curve(mesh, curve, step="bounded", max_step=0.0)
    with pytest.raises(ValueError, match="^max_step:"):
        smooth_curve(mesh, curve, step="bounded", max_step=1.5)
    with pytest.raises(ValueError, match="^target_band: unknown option"):
        smooth_curve(mesh, curve, target_band="half")
    from meshlines.registry import get

    entry = get("lawonn2014")
    assert {"order", "max_step", "target_band"} <= set(entry.defaults)
    full = entry.check_params({"order": "simultaneous", "step": "bounded", "max_step": 0.1})
    assert full["order"] == "simultaneous" and full["max_step"] == 0.1


@pytest.mark.parametrize("seed", [3, 4])
def test_lemma2_shortcut_changes_nothing(seed):
    """Lemma 2: an edge move among edge points cannot raise Σ|κ|, so skipping the safeguard there must give
    exactly the same run as evaluating it for every move."""
    rng = np.random.default_rng(seed)
    mesh = grid_mesh(25, rng=rng, jitter=0.3, height=lambda x, y: 0.2 * np.sin(2 * x) * np.cos(y))
    interior = np.flatnonzero(~mesh.is_boundary_vertex)
    curve = dijkstra_curve(mesh, rng.choice(interior, size=3, replace=False))
    solver = CurveSmoother(mesh)
    for t in (0.5, 0.0):
        a = solver.smooth(curve, t=t, iterations=40, lemma2_shortcut=True)
        b = solver.smooth(curve, t=t, iterations=40, lemma2_shortcut=False)
        assert a.curve.points == b.curve.points
        assert a.history == b.history


def test_closed_form_desired_crossing_matches_bisection():
    """The circle construction of the desired point on the edge (docs/method.md §2.10) agrees with bisection."""
    from meshlines.geometry import turning_angle_2d
    from meshlines.methods.lawonn2014 import _desired_crossing

    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(3000):
        P = (rng.uniform(-0.5, 1.5), -rng.uniform(0.05, 1))
        Q = (rng.uniform(-0.5, 1.5), rng.uniform(0.05, 1))
        s = rng.uniform(0.01, 0.99)
        s_q = (P[0] * Q[1] - Q[0] * P[1]) / (Q[1] - P[1])
        s_end = min(max(s_q, 0.0), 1.0)

        def kap(u):
            return abs(turning_angle_2d(P, (u, 0.0), Q))

        if kap(s_end) >= kap(s):
            continue
        kd = rng.uniform(kap(s_end), kap(s))
        lo, hi = s, s_end
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if kap(mid) > kd else (lo, mid)
        u = _desired_crossing(P, Q, 1.0, s, s_end, kd)
        assert u is not None and abs(u - hi) < 1e-9
        checked += 1
    assert checked > 1000


# ------------------------------------------------------------------------------------------------------------
# straighten="sleeve": t = 0 accelerated by the strip shortest path


def _edge_flip_length(pp3d, mesh, curve):
    path = [p.verts[0] for p in curve]
    solver = pp3d.EdgeFlipGeodesicSolver(mesh.V, mesh.F)
    if curve.closed:
        P = solver.find_geodesic_loop(path)
        P = np.vstack([P, P[:1]])
    else:
        P = solver.find_geodesic_path_poly(path)
    return float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum()), P


@pytest.mark.parametrize("case", ["saddle", "cubic", "sphere"])
def test_sleeve_straightening_reaches_the_edge_flip_geodesic(case):
    """t = 0 with straighten="sleeve" ends on the locally shortest path of potpourri3d's edge-flip solver
    started from the same Dijkstra path: equal length to 1e-6 and within a tenth of an edge in Hausdorff
    distance, after few iterations (the plain method needs hundreds; see the test above)."""
    pp3d = pytest.importorskip("potpourri3d")
    if case == "saddle":
        n = 41
        mesh = grid_mesh(n, height=lambda x, y: 0.3 * (x * x - y * y))
        ctrl = [4 * n + 2, 20 * n + 37]
    elif case == "cubic":
        mesh = cubic_surface(np.random.default_rng(5).uniform(-0.75, 0.75, 7))
        ctrl = [2 * 41 + 3, 30 * 41 + 10, 35 * 41 + 37]
    else:
        mesh = icosphere(3)
        ctrl = [0, 300]
    curve = dijkstra_curve(mesh, ctrl)
    L_ref, P_ref = _edge_flip_length(pp3d, mesh, curve)
    assert curve.length > L_ref * 1.01
    res = _check_invariants(
        mesh, curve, t=0.0, tau=0.0, iterations=30, rings=40, step="desired", straighten="sleeve"
    )
    assert res.iterations < 15
    assert abs(res.curve.length - L_ref) / L_ref < 1e-6
    assert hausdorff(res.curve.positions, P_ref) < 0.1 * mesh.mean_edge_length
    # the plain method on the same input is still far from it after the same number of iterations
    plain = smooth_curve(mesh, curve, t=0.0, tau=0.0, iterations=30, rings=40, step="desired")
    assert plain.curve.length > res.curve.length * (1 + 1e-4)


def test_sleeve_straightening_closed_loop_on_a_torus():
    """A zig-zag loop around the tube of a torus shortens to a meridian: the length of potpourri3d's
    geodesic loop from the same vertex loop, with every point free."""
    pp3d = pytest.importorskip("potpourri3d")
    mesh = torus(n_major=40, n_minor=16)
    nv = 16
    ctrl = [0 * nv + 0, 2 * nv + 5, 0 * nv + 10]  # vertex (i, j) = i * n_minor + j: around the tube
    curve = dijkstra_curve(mesh, ctrl, closed=True)
    L_ref, _ = _edge_flip_length(pp3d, mesh, curve)
    assert curve.length > L_ref * 1.01
    res = _check_invariants(
        mesh, curve, t=0.0, tau=0.0, iterations=30, rings=20, step="desired", straighten="sleeve"
    )
    assert res.curve.closed
    assert abs(res.curve.length - L_ref) / L_ref < 1e-3


@pytest.mark.parametrize("seed", [0, 1])
def test_sleeve_straightening_keeps_invariants_on_random_meshes(seed):
    """On-surface curves, K non-increasing within growth_tol, allowable region (small rings: the region
    binds), fixed end points, for t = 0 and for t > 0 (where only the points with κ⁰ = 0 take part)."""
    for mesh, curve, params in random_cases(6, seed):
        _check_invariants(mesh, curve, iterations=10, straighten="sleeve", **params)


def test_sleeve_straightening_is_rigid_motion_invariant():
    rng = np.random.default_rng(11)
    mesh = cubic_surface(rng.uniform(-0.5, 0.5, 7))
    ctrl = [2 * 41 + 3, 30 * 41 + 30]
    params = dict(t=0.0, tau=0.0, iterations=10, rings=20, step="desired", straighten="sleeve")
    res = smooth_curve(mesh, dijkstra_curve(mesh, ctrl), **params)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    moved = mesh.transformed(R=Q, t=[1.0, -2.0, 0.5], scale=1.5)
    res2 = smooth_curve(moved, dijkstra_curve(moved, ctrl), **params)
    assert [p.verts for p in res2.curve] == [p.verts for p in res.curve]
    assert res2.curve.length == pytest.approx(1.5 * res.curve.length, rel=1e-9)


def test_straighten_is_validated():
    mesh = grid_mesh(9)
    with pytest.raises(ValueError, match="straighten"):
        smooth_curve(mesh, [10, 70], straighten="funnel")


@pytest.mark.parametrize("case", ["saddle", "sphere", "torus"])
def test_sleeve_compiled_releases_agree_with_the_python_passes(case, monkeypatch):
    """The compiled shortest path with vertex releases and the pure-Python single-strip passes reach the same
    curve (the same limit; on the torus a meridian of nearly the same length)."""
    from meshlines.methods import lawonn2014

    if case == "saddle":
        n = 41
        mesh = grid_mesh(n, height=lambda x, y: 0.3 * (x * x - y * y))
        curve = dijkstra_curve(mesh, [4 * n + 2, 20 * n + 37])
    elif case == "sphere":
        mesh = icosphere(3)
        curve = dijkstra_curve(mesh, [0, 300])
    else:
        mesh = torus(n_major=40, n_minor=16)
        curve = dijkstra_curve(mesh, [0, 2 * 16 + 5, 10], closed=True)
    params = dict(t=0.0, tau=0.0, iterations=30, rings=40, step="desired", straighten="sleeve")
    fast = smooth_curve(mesh, curve, **params)
    monkeypatch.setattr(lawonn2014._Run, "_sleeve_engine", "python")
    slow = smooth_curve(mesh, curve, **params)
    if case == "torus":
        # the tube's discrete meridians are a family of locally shortest loops of nearly equal length (4.363
        # to 4.370 here): the two may end on different members
        assert fast.curve.length == pytest.approx(slow.curve.length, rel=5e-3)
        assert fast.curve.length < curve.length and slow.curve.length < curve.length
    else:
        assert fast.curve.length == pytest.approx(slow.curve.length, rel=1e-9)
        assert hausdorff(fast.curve.positions, slow.curve.positions) < 1e-6 * mesh.mean_edge_length


def test_sleeve_straightening_keeps_a_contractible_loop_a_loop():
    """A closed loop on a sphere has no geodesic to go to: shortening would contract it to a point. With a
    region that does not bind, straighten="sleeve" still returns a valid closed curve (at least three
    points) and never a longer one."""
    for mesh, ctrl in ((icosphere(3), [63, 510, 438]), (torus(19, 13), [35, 42, 2, 18])):
        curve = dijkstra_curve(mesh, ctrl, closed=True)
        res = smooth_curve(
            mesh, curve, t=0.0, tau=0.0, iterations=20, rings=22, step="desired", straighten="sleeve"
        )
        assert res.curve.closed and len(res.curve) >= 3
        assert res.curve.length <= curve.length


def test_sleeve_straightening_stops_at_a_binding_region_with_its_progress():
    """When the geodesic lies outside the allowable region, straighten="sleeve" moves the curve as far as the
    regions allow and stops there (reason "allowable_region"), every point within its region; the
    iteration whose sweep left a region keeps its straightening instead of being undone."""
    n = 41
    mesh = grid_mesh(n, height=lambda x, y: 0.3 * (x * x - y * y))
    curve = dijkstra_curve(mesh, [4 * n + 2, 20 * n + 37, 36 * n + 4])
    res = _check_invariants(
        mesh, curve, t=0.0, tau=0.0, iterations=30, rings=2, step="desired", straighten="sleeve"
    )
    plain = smooth_curve(mesh, curve, t=0.0, tau=0.0, iterations=30, rings=2, step="desired")
    assert res.reason == "allowable_region" and res.iterations >= 1
    assert res.curve.length < plain.curve.length < curve.length
