"""Smoothing before extraction (rtsc's filter buttons): Gaussian neighbourhood averages of positions and normals."""

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.diffgeo import DiffGeo
from meshlines.line_filters import diffuse, diffuse_normals, filtered, median_edge_length, smooth_mesh
from meshlines.testing import grid as _grid


def grid(n, h=1.0):
    return Mesh(*_grid(n, h))


def test_diffusion_keeps_constants_and_linear_fields_on_a_regular_grid():
    m = grid(20, 0.1)
    x = m.V[:, 0]
    out = diffuse(m, np.c_[np.ones_like(x), 2 * x - m.V[:, 1]], 1.0)
    assert np.allclose(out[:, 0], 1.0)
    inner = (np.abs(m.V[:, 0] - 1.0) < 0.6) & (np.abs(m.V[:, 1] - 1.0) < 0.6)  # 3σ away from the border
    assert np.allclose(out[inner, 1], (2 * x - m.V[:, 1])[inner], atol=1e-12)
    assert np.array_equal(diffuse(m, x, 0.0), x)
    assert median_edge_length(m) == pytest.approx(0.1)


def test_opposite_normals_do_not_mix():
    a = grid(10, 0.1)
    V = np.vstack([np.c_[a.V[:, :2], np.zeros(len(a.V))], np.c_[a.V[:, :2], np.full(len(a.V), 0.05)]])
    F = np.vstack([a.F, a.F[:, ::-1] + len(a.V)])  # a plate facing +z and one facing −z just above it
    m = Mesh(V, F)
    N = diffuse_normals(m, 2.0)
    assert np.allclose(N[: len(a.V)], [0, 0, 1]) and np.allclose(N[len(a.V) :], [0, 0, -1])


def test_filters_reduce_the_noise_of_a_scanned_sphere():
    s = dg.sphere(1.0, subdivisions=4)
    noisy = Mesh(dg.normal_jitter(s.V, s.F, 0.01, rng=np.random.default_rng(4)), s.F)
    radial = noisy.V / np.linalg.norm(noisy.V, axis=1, keepdims=True)

    def normal_error(m):
        return float(
            np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", DiffGeo.of(m).normals, radial), -1, 1))).mean()
        )

    def radius_spread(m):
        return float(np.std(np.linalg.norm(m.V, axis=1)))

    sm = smooth_mesh(noisy, 1.0)
    assert radius_spread(sm) < 0.5 * radius_spread(noisy)
    assert np.linalg.norm(sm.V, axis=1).mean() > 0.99  # shrinkage ~ σ²κ/2, σ about 0.06
    fn = filtered(noisy, normals=1.0)
    assert normal_error(fn) < 0.6 * normal_error(noisy)
    assert fn is not noisy and np.array_equal(fn.V, noisy.V) and DiffGeo.of(fn).normal_weights == "explicit"
    both = filtered(noisy, smooth=1.0, normals=1.0)
    H = DiffGeo.of(both).mean_curvature
    assert np.abs(H - 1).mean() < 0.5 * np.abs(DiffGeo.of(noisy).mean_curvature - 1).mean()


def test_filter_arguments_are_checked():
    m = grid(5)
    with pytest.raises(ValueError, match="sigma"):
        diffuse(m, m.V, -1.0)
    with pytest.raises(ValueError, match="values"):
        diffuse(m, np.zeros(3), 1.0)
    with pytest.raises(ValueError, match="normals"):
        filtered(m, normals=-0.5)
    with pytest.raises(TypeError, match="mesh"):
        smooth_mesh((m.V, m.F))


def test_curvature_and_derivative_diffusion_on_a_noisy_sphere():
    s = dg.sphere(1.0, subdivisions=4)
    noisy = Mesh(dg.normal_jitter(s.V, s.F, 0.01, rng=np.random.default_rng(5)), s.F)
    raw = DiffGeo.of(noisy)
    f = filtered(noisy, curvature=1.5, derivative=1.5)
    geo = DiffGeo.of(f)
    k1, k2, _, _ = geo.principal
    r1, r2, _, _ = raw.principal
    # the unit sphere: κ1 = κ2 = 1 and C = 0 (its curvature does not change)
    assert np.abs(np.r_[k1, k2] - 1).mean() < 0.5 * np.abs(np.r_[r1, r2] - 1).mean()
    assert np.abs(geo.derivative_tensor).mean() < 0.5 * np.abs(raw.derivative_tensor).mean()
    # curvature diffusion alone: the derivative is recomputed from the smoothed curvature, and smaller too
    g2 = DiffGeo.of(filtered(noisy, curvature=1.5))
    assert np.abs(g2.derivative_tensor).mean() < np.abs(raw.derivative_tensor).mean()
    assert not np.shares_memory(geo.curvature_tensor, raw.curvature_tensor)


def test_tensor_diffusion_keeps_a_constant_tensor_field_and_the_frame_projection():
    c = dg.cylinder(1.0, 4.0, n_around=64, n_along=33)  # II = diag(1, 0) along (circle, axis) everywhere
    m = Mesh(c.V, c.F)
    geo = DiffGeo.of(m)
    from meshlines.line_filters import diffuse_curvature

    II = diffuse_curvature(geo, 0.7)
    inner = np.abs(m.V[:, 2]) < 1.0  # away from the rims
    A, B, C = II[inner].T
    H = 0.5 * (A + C)
    H0 = geo.mean_curvature[inner]
    # averaging u ⊗ u over a patch of σ = 0.7 median edges of the circle and projecting back shrinks κ
    # by the mean of cos² of the frame rotation, about 1 − σ²/R²
    s2 = (0.7 * median_edge_length(m)) ** 2  # R = 1
    assert np.allclose(H / H0, 1 - s2, atol=2e-3) and np.allclose(A * C - B**2, 0.0, atol=5e-3)
