"""Known-answer tests for the cubic height fields (docs/method.md §3.2)."""

import numpy as np
import pytest

from meshlines.datasets_gen import (
    cubic_polynomial_surface,
    grid_index,
    random_cubic_coefficients,
    random_cubic_surface,
)


def _f(c, x, y):
    A, B, C, D, E, F, G = c
    return A * x**2 + B * x * y + C * y**2 + D * x**3 + E * x**2 * y + F * x * y**2 + G * y**3


def _face_normals(V, F):
    return np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])


def test_vertices_lie_on_the_graph():
    c = random_cubic_coefficients(0.75, rng=4)
    s = cubic_polynomial_surface(c)
    assert np.array_equal(s.V[:, 2], s.height(s.V[:, 0], s.V[:, 1]))
    np.testing.assert_allclose(s.V[:, 2], _f(c, s.V[:, 0], s.V[:, 1]), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(s.V[:, :2], s.xy)


def test_grid_layout_and_spacing():
    s = cubic_polynomial_surface(np.zeros(7))
    assert s.V.shape == (41 * 41, 3) and s.F.shape == (2 * 40 * 40, 3)
    assert s.V.dtype == np.float64 and s.F.dtype == np.int64
    i, j = np.meshgrid(np.arange(41), np.arange(41), indexing="xy")  # i varies along a row
    idx = grid_index(i.ravel(), j.ravel())
    np.testing.assert_array_equal(idx, np.arange(41 * 41))  # index j*n + i
    np.testing.assert_allclose(s.V[idx, 0], -1 + 0.05 * i.ravel(), atol=1e-15)
    np.testing.assert_allclose(s.V[idx, 1], -1 + 0.05 * j.ravel(), atol=1e-15)
    x = s.V[:41, 0]
    np.testing.assert_allclose(np.diff(x), 0.05, atol=1e-15)
    assert x[0] == -1.0 and x[-1] == 1.0 and x[20] == 0.0
    assert s.spacing == 0.05
    # other extents keep the layout
    t = cubic_polynomial_surface(np.zeros(7), n=11, extent=2.0)
    np.testing.assert_allclose(np.diff(t.V[:11, 0]), 0.4, atol=1e-15)


@pytest.mark.parametrize("diagonal", ["same", "alternating"])
def test_faces_are_ccw_from_above(diagonal):
    s = random_cubic_surface(0.75, rng=1, diagonal=diagonal)
    N = _face_normals(s.V, s.F)
    assert np.all(N[:, 2] > 0)
    # every face's xy projection has area h^2/2
    np.testing.assert_allclose(N[:, 2], 0.05**2, rtol=1e-12)


def test_same_diagonal_split():
    n = 41
    s = cubic_polynomial_surface(np.zeros(7), n=n)
    assert s.F[0].tolist() == [0, 1, n + 1] and s.F[1].tolist() == [0, n + 1, n]
    # every diagonal edge of the "same" triangulation joins (i, j) and (i+1, j+1)
    E = np.sort(np.concatenate([s.F[:, [0, 1]], s.F[:, [1, 2]], s.F[:, [2, 0]]]), axis=1)
    E = np.unique(E, axis=0)
    d = E[:, 1] - E[:, 0]
    assert set(np.unique(d).tolist()) == {1, n, n + 1}
    assert E.shape[0] == 2 * n * (n - 1) + (n - 1) ** 2  # rows + columns + diagonals


def test_alternating_diagonal_is_a_checkerboard():
    n = 5
    s = cubic_polynomial_surface(np.zeros(7), n=n, diagonal="alternating")
    E = np.unique(np.sort(np.concatenate([s.F[:, [0, 1]], s.F[:, [1, 2]], s.F[:, [2, 0]]]), axis=1), axis=0)
    keys = set(map(tuple, E.tolist()))
    for j in range(n - 1):
        for i in range(n - 1):
            main = (j * n + i, (j + 1) * n + i + 1)
            anti = (j * n + i + 1, (j + 1) * n + i)
            if (i + j) % 2 == 0:
                assert main in keys and anti not in keys
            else:
                assert anti in keys and main not in keys


def test_mesh_is_a_disk():
    s = cubic_polynomial_surface(np.zeros(7), n=9)
    E, counts = np.unique(
        np.sort(np.concatenate([s.F[:, [0, 1]], s.F[:, [1, 2]], s.F[:, [2, 0]]]), axis=1),
        axis=0,
        return_counts=True,
    )
    assert set(counts.tolist()) == {1, 2}
    assert np.sum(counts == 1) == 4 * 8
    assert s.V.shape[0] - E.shape[0] + s.F.shape[0] == 1


def test_exact_normals_match_finite_differences():
    c = random_cubic_coefficients(0.75, rng=7)
    s = cubic_polynomial_surface(c)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50)
    h = 1e-6
    fx = (_f(c, x + h, y) - _f(c, x - h, y)) / (2 * h)
    fy = (_f(c, x, y + h) - _f(c, x, y - h)) / (2 * h)
    N = np.stack([-fx, -fy, np.ones_like(x)], axis=1)
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    np.testing.assert_allclose(s.normal(x, y), N, atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(s.normal(x, y), axis=1), 1.0, atol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_quadratic_curvature_at_origin_is_minus_hessian_eigenvalues(seed):
    A, B, C = np.random.default_rng(seed).uniform(-1, 1, 3)
    s = cubic_polynomial_surface([A, B, C, 0.3, -0.2, 0.1, 0.4])  # cubic terms do not matter at 0
    pc = s.principal_curvatures(0.0, 0.0)
    H = np.array([[2 * A, B], [B, 2 * C]])
    w, U = np.linalg.eigh(-H)  # convention S = dn with the upward normal: k = eig(-Hess f)
    np.testing.assert_allclose([pc.k1, pc.k2], w[::-1], atol=1e-14)
    assert abs(abs(pc.d1[:2] @ U[:, 1]) - 1) < 1e-12 and abs(pc.d1[2]) < 1e-15


def _normal_curvature(c, x, y, a, b, n, h=1e-4):
    """-<X'', n>/|X'|² of the surface curve X(t) = (x + ta, y + tb, f) by central differences."""

    def X(t):
        return np.array([x + t * a, y + t * b, _f(c, x + t * a, y + t * b)])

    d1 = (X(h) - X(-h)) / (2 * h)
    d2 = (X(h) - 2 * X(0) + X(-h)) / h**2
    return -(d2 @ n) / (d1 @ d1)


def test_principal_curvatures_bound_normal_curvature():
    """Euler's theorem, against second derivatives of surface curves (an independent oracle)."""
    c = random_cubic_coefficients(0.75, rng=11)
    s = cubic_polynomial_surface(c)
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(-1, 1, (10, 2)):
        pc = s.principal_curvatures(x, y)
        n = s.normal(x, y)
        assert pc.k1 >= pc.k2
        np.testing.assert_allclose(pc.d1 @ pc.d1, 1, atol=1e-14)
        np.testing.assert_allclose([pc.d1 @ pc.d2, pc.d1 @ n, pc.d2 @ n], 0, atol=1e-14)
        for phi in np.linspace(0, np.pi, 7):
            k = _normal_curvature(c, x, y, np.cos(phi), np.sin(phi), n)
            assert pc.k2 - 1e-6 <= k <= pc.k1 + 1e-6
        np.testing.assert_allclose(_normal_curvature(c, x, y, *pc.d1[:2], n), pc.k1, atol=1e-6)
        np.testing.assert_allclose(_normal_curvature(c, x, y, *pc.d2[:2], n), pc.k2, atol=1e-6)


def test_random_coefficients_distribution_and_seeds():
    a = random_cubic_coefficients(0.25, rng=5)
    assert a.shape == (7,) and np.all(np.abs(a) <= 0.25)
    np.testing.assert_array_equal(a, random_cubic_coefficients(0.25, rng=5))
    assert not np.array_equal(a, random_cubic_coefficients(0.25, rng=6))
    g = np.random.default_rng(0)
    draws = np.array([random_cubic_coefficients(0.75, rng=g) for _ in range(500)])
    assert draws.min() >= -0.75 and draws.max() <= 0.75
    assert draws.min() < -0.74 and draws.max() > 0.74
    assert abs(draws.mean()) < 0.03 and abs(draws.var() - 0.75**2 / 3) < 0.02
    np.testing.assert_array_equal(random_cubic_coefficients(0.0, rng=1), np.zeros(7))


def test_random_surface_seeds():
    a = random_cubic_surface(0.25, rng=2)
    b = random_cubic_surface(0.25, rng=2)
    c = random_cubic_surface(0.25, rng=3)
    np.testing.assert_array_equal(a.V, b.V)
    assert not np.array_equal(a.V, c.V)


def test_errors_name_the_argument():
    with pytest.raises(ValueError, match="delta"):
        random_cubic_coefficients(-0.1)
    with pytest.raises(TypeError, match="rng"):
        random_cubic_coefficients(0.1, rng="seed")
    with pytest.raises(ValueError, match="coeffs"):
        cubic_polynomial_surface([1, 2, 3])
    with pytest.raises(ValueError, match="coeffs"):
        cubic_polynomial_surface([np.nan] * 7)
    with pytest.raises(ValueError, match="n"):
        cubic_polynomial_surface(np.zeros(7), n=1)
    with pytest.raises(ValueError, match="extent"):
        cubic_polynomial_surface(np.zeros(7), extent=0)
    with pytest.raises(ValueError, match="diagonal"):
        cubic_polynomial_surface(np.zeros(7), diagonal="random")
    with pytest.raises(TypeError, match="grid"):
        random_cubic_surface(0.1, spacing=0.05)
    with pytest.raises(ValueError, match="i"):
        grid_index(41, 0)
    with pytest.raises(TypeError, match="i, j"):
        grid_index(0.5, 0)
