"""Noise generators: bounds, fixed vertices, determinism (docs/method.md §3.2)."""

import numpy as np
import pytest

from meshlines.datasets_gen import (
    cubic_polynomial_surface,
    geometric_noise,
    normal_jitter,
    parametric_noise,
    random_cubic_surface,
    sphere,
    tangential_jitter,
)


@pytest.fixture(scope="module")
def surf():
    return random_cubic_surface(0.75, rng=0)


def _area_weighted_normals_loop(V, F):
    """Slow oracle: per vertex, sum of incident face cross products, normalised."""
    N = np.zeros_like(V)
    for f in F:
        nf = np.cross(V[f[1]] - V[f[0]], V[f[2]] - V[f[0]])
        for v in f:
            N[v] += nf
    return N / np.linalg.norm(N, axis=1, keepdims=True)


def _mean_edge(V, F):
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean()


def test_parametric_noise_bounds_and_stays_on_graph(surf):
    gamma = 0.01
    V = parametric_noise(surf, gamma, rng=1)
    d = V[:, :2] - surf.V[:, :2]
    assert np.all(np.abs(d) <= gamma)
    assert np.abs(d).max() > 0.99 * gamma  # uniform on the whole interval, not a smaller one
    assert abs(d.mean()) < 1e-3
    assert np.array_equal(V[:, 2], surf.height(V[:, 0], V[:, 1]))
    assert not np.shares_memory(V, surf.V)


def test_parametric_noise_keep_height(surf):
    V = parametric_noise(surf, 0.02, rng=1, recompute_height=False)
    assert np.array_equal(V[:, 2], surf.V[:, 2])
    np.testing.assert_array_equal(V[:, :2], parametric_noise(surf, 0.02, rng=1)[:, :2])


def test_parametric_noise_fixed_and_seeds(surf):
    fixed = np.arange(0, surf.V.shape[0], 7)
    V1 = parametric_noise(surf, 0.01, fixed=fixed, rng=5)
    assert np.array_equal(V1[fixed], surf.V[fixed])  # bit-identical
    free = np.setdiff1d(np.arange(surf.V.shape[0]), fixed)
    assert np.all(np.any(V1[free] != surf.V[free], axis=1))
    np.testing.assert_array_equal(V1, parametric_noise(surf, 0.01, fixed=fixed, rng=5))
    assert not np.array_equal(V1, parametric_noise(surf, 0.01, fixed=fixed, rng=6))
    # a vertex's displacement does not depend on which others are fixed
    V0 = parametric_noise(surf, 0.01, rng=5)
    np.testing.assert_array_equal(V1[free], V0[free])
    # boolean masks work too
    mask = np.zeros(surf.V.shape[0], bool)
    mask[fixed] = True
    np.testing.assert_array_equal(V1, parametric_noise(surf, 0.01, fixed=mask, rng=5))


def test_zero_noise_is_identity(surf):
    assert np.array_equal(parametric_noise(surf, 0.0, rng=0), surf.V)
    assert np.array_equal(geometric_noise(surf, 0.0, rng=0), surf.V)


def test_geometric_noise(surf):
    gamma = 0.03
    fixed = [0, 5, 40]
    V = geometric_noise(surf, gamma, fixed=fixed, rng=2)
    assert np.array_equal(V[:, :2], surf.V[:, :2])
    dz = V[:, 2] - surf.V[:, 2]
    assert np.all(np.abs(dz) <= gamma) and np.abs(dz).max() > 0.99 * gamma
    assert np.array_equal(V[fixed], surf.V[fixed])
    np.testing.assert_array_equal(V, geometric_noise(surf.V, gamma, fixed=fixed, rng=2))  # surface or V
    assert not np.array_equal(V, geometric_noise(surf, gamma, fixed=fixed, rng=3))


def test_tangential_jitter_is_tangent_and_bounded():
    s = sphere(1.0, subdivisions=2)
    scale = 0.1
    fixed = [0, 1, 2]
    W = tangential_jitter(s.V, s.F, scale, fixed=fixed, rng=0)
    D = W - s.V
    N = _area_weighted_normals_loop(s.V, s.F)
    np.testing.assert_allclose(np.einsum("ij,ij->i", D, N), 0.0, atol=1e-15)
    bound = np.sqrt(2) * scale * _mean_edge(s.V, s.F)
    lengths = np.linalg.norm(D, axis=1)
    assert np.all(lengths <= bound * (1 + 1e-12)) and lengths.max() > 0.7 * bound
    assert np.array_equal(W[fixed], s.V[fixed])
    np.testing.assert_array_equal(W, tangential_jitter(s.V, s.F, scale, fixed=fixed, rng=0))
    assert not np.array_equal(W, tangential_jitter(s.V, s.F, scale, fixed=fixed, rng=1))


def test_normal_jitter_is_normal_and_bounded():
    s = sphere(2.0, subdivisions=2)
    scale = 0.2
    W = normal_jitter(s.V, s.F, scale, fixed=[3], rng=0)
    D = W - s.V
    N = _area_weighted_normals_loop(s.V, s.F)
    np.testing.assert_allclose(np.cross(D, N), 0.0, atol=1e-15)
    s_abs = scale * _mean_edge(s.V, s.F)
    t = np.einsum("ij,ij->i", D, N)
    assert np.all(np.abs(t) <= s_abs * (1 + 1e-12)) and np.abs(t).max() > 0.95 * s_abs
    assert np.array_equal(W[3], s.V[3])
    np.testing.assert_array_equal(W, normal_jitter(s.V, s.F, scale, fixed=[3], rng=0))
    assert not np.array_equal(W, normal_jitter(s.V, s.F, scale, fixed=[3], rng=9))


def test_isolated_vertex_does_not_move():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]])
    F = np.array([[0, 1, 2]])
    assert np.array_equal(normal_jitter(V, F, 0.5, rng=0)[3], V[3])
    assert np.array_equal(tangential_jitter(V, F, 0.5, rng=0)[3], V[3])


def test_noise_errors_name_the_argument(surf):
    with pytest.raises(ValueError, match="gamma"):
        parametric_noise(surf, -0.1)
    with pytest.raises(TypeError, match="surface"):
        parametric_noise(np.zeros((3, 3)), 0.1)
    with pytest.raises(ValueError, match="fixed"):
        parametric_noise(surf, 0.1, fixed=[surf.V.shape[0]])
    with pytest.raises(TypeError, match="fixed"):
        geometric_noise(surf, 0.1, fixed=[0.5])
    with pytest.raises(ValueError, match="fixed"):
        geometric_noise(surf, 0.1, fixed=np.zeros(3, bool))
    with pytest.raises(ValueError, match="surface_or_V"):
        geometric_noise(np.zeros((3, 2)), 0.1)
    with pytest.raises(TypeError, match="rng"):
        geometric_noise(surf, 0.1, rng=1.5)
    s = cubic_polynomial_surface(np.zeros(7), n=3)
    with pytest.raises(ValueError, match="scale"):
        normal_jitter(s.V, s.F, -1.0)
    with pytest.raises(ValueError, match="F"):
        tangential_jitter(s.V, s.F + 100, 0.1)
