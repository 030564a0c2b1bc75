"""preset="rtsc": rtsc 1.6's feature size (its sampling, its bounding sphere) and thresholds, pinned on analytic
surfaces; the Hermite zero crossings of the suggestive lines; the principal highlights and K = 0 / H = 0 lines."""

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.lines import bounding_sphere, hermite_crossings, rtsc_feature_size, zero_crossings
from meshlines.methods.lines_apparent import apparent_ridges
from meshlines.methods.lines_contours import contours
from meshlines.methods.lines_isophotes import isophotes
from meshlines.methods.lines_presets import RTSC, preset_params, rtsc_preset
from meshlines.methods.lines_principal import curvature_zero_lines, principal_highlights
from meshlines.methods.lines_ridges import ridges_valleys
from meshlines.methods.lines_suggestive import suggestive_contours, suggestive_highlights


def rtsc_samples(n):
    """rtsc's sample vertices, written out independently: r <- 1664525 r + 1013904223 mod 2^32 from r = 0."""
    out, r = [], 0
    for _ in range(min(n, 500)):
        r = (1664525 * r + 1013904223) % 2**32
        out.append(r % n)
    return np.array(out)


def rtsc_rank10(values):
    """rtsc's 10th percentile: the element of rank floor(0.1 len) (nth_element), no interpolation."""
    v = np.sort(values)
    return v[int(0.1 * v.size)]


def test_the_sample_sequence_starts_as_the_generator_says():
    assert rtsc_samples(2**40)[:3].tolist() == [1013904223, 1196435762, 3519870697]


def test_bounding_sphere_of_known_configurations():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(2000, 3))
    P = P / np.linalg.norm(P, axis=1, keepdims=True) * rng.uniform(0, 1, (2000, 1)) ** (1 / 3)
    P = np.vstack([P, [[0, 0, 1.0], [0, 0, -1.0]]])  # two antipodal points on the unit sphere
    c, r = bounding_sphere(P)
    assert r == pytest.approx(1.0, abs=1e-12) and np.allclose(c, 0, atol=1e-12)
    T = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float) + 5.0  # regular tetrahedron
    c, r = bounding_sphere(np.vstack([T, T.mean(axis=0) + 0.1 * rng.normal(size=(50, 3))]))
    assert r == pytest.approx(np.sqrt(3), rel=1e-12) and np.allclose(c, 5.0)
    tri = np.array([[0, 0, 0], [4, 0, 0], [2, 1, 0]], float)  # obtuse: the longest edge is a diameter
    c, r = bounding_sphere(tri)
    assert r == pytest.approx(2.0) and np.allclose(c, [2, 0, 0])


def test_rtsc_feature_size_on_a_sphere_is_one_percent_of_the_radius():
    for R in (0.5, 3.0):
        s = dg.sphere(R, subdivisions=4)
        fs = rtsc_feature_size(Mesh(s.V, s.F))
        assert fs == pytest.approx(0.01 * R, rel=0.01)  # |κ| = 1/R everywhere: min(0.01 R, 0.05 R)


def test_rtsc_feature_size_of_a_cylinder_is_capped_by_the_bounding_sphere():
    c = dg.cylinder(1.0, 6.0, n_around=48, n_along=13)  # κ2 = 0: the percentile is ~0, the cap decides
    fs = rtsc_feature_size(Mesh(c.V, c.F))
    assert fs == pytest.approx(0.05 * np.hypot(1.0, 3.0), rel=1e-9)


def test_rtsc_feature_size_follows_the_sampling_rule_on_a_torus():
    R, r = 2.0, 0.7
    t = dg.torus(R, r, n_major=96, n_minor=48)
    m = Mesh(t.V, t.F)
    idx = rtsc_samples(m.n_vertices)
    # analytic principal curvatures of the torus at the sampled vertices: 1/r and cos v / (R + r cos v)
    rho = np.hypot(t.V[idx, 0], t.V[idx, 1])
    cosv = (rho - R) / r
    k = np.abs(np.concatenate([np.full(idx.size, 1 / r), cosv / (R + r * cosv)]))
    expected = min(0.01 / rtsc_rank10(k), 0.05 * (R + r))
    assert rtsc_feature_size(m) == pytest.approx(expected, rel=0.03)
    # and it differs from the all-vertex percentile the default thresholds use
    from meshlines.lines import length_scale

    assert length_scale(m, "rtsc") == rtsc_feature_size(m) != length_scale(m, "feature_size")


def test_suggestive_presets_use_rtsc_thresholds_over_its_feature_size():
    t = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    m = Mesh(t.V, t.F)
    fs = rtsc_feature_size(m)
    for fn, thr in ((suggestive_contours, 0.01), (suggestive_highlights, 0.02)):
        ls = fn(m, view=(0, 0.87, 0.5), preset="rtsc")
        assert ls.meta["length_scale"] == fs and ls.meta["params"]["threshold"] == thr
        same = fn(m, view=(0, 0.87, 0.5), threshold=thr, fade=0.03, scale=fs, boundary_rings=-1)
        assert (
            len(ls) > 0 and np.array_equal(ls.bary, same.bary) and np.array_equal(ls.strength, same.strength)
        )


def test_ridge_preset_keeps_exactly_the_ridge_above_rtsc_threshold_on_an_ellipsoid():
    a, b, c = 2.5, 1.5, 1.0
    e = dg.ellipsoid(a, b, c, resolution=5)
    m = Mesh(e.V, e.F)
    tau = 0.1 / rtsc_feature_size(m)  # rv_thresh / feature_size

    def kz(P):  # analytic normal curvature across the ridge z = 0, along z: (1/c²) / |(x/a², y/b²)|
        return (1 / c**2) / np.hypot(P[..., 0] / a**2, P[..., 1] / b**2)

    full = ridges_valleys(m, threshold=0.0).select("ridge")
    assert 1.7 < tau < 2.3  # inside the range of κ along the ridge, [b/c², a/c²] = [1.5, 2.5]
    ls = ridges_valleys(m, preset="rtsc").select("ridge")
    assert ls.meta["min_strength_abs"] == pytest.approx(tau)
    assert 0 < len(ls) < len(full)
    assert np.all(kz(ls.positions).max(axis=1) > 0.97 * tau)  # each kept segment reaches the threshold
    strong = full.positions[(kz(full.positions) > 1.03 * tau).all(axis=1)]
    kept = {tuple(np.round(p, 9)) for p in ls.positions.reshape(-1, 3)}
    assert all(tuple(np.round(p, 9)) in kept for p in strong.reshape(-1, 3))  # and nothing strong is lost


def test_apparent_ridge_preset_is_the_square_root_of_rtsc_threshold():
    s = dg.sphere(1.0, subdivisions=4)
    m = Mesh(s.V, s.F)
    ls = apparent_ridges(m, view=(0, 0, 1), preset="rtsc")
    ref = apparent_ridges(
        m,
        view=(0, 0, 1),
        threshold=np.sqrt(0.1),
        scale=rtsc_feature_size(m),
        min_integral=0.0,
        boundary_rings=-1,
    )
    assert ls.meta["length_scale"] == pytest.approx(0.01, rel=0.01)
    assert np.array_equal(ls.bary, ref.bary)
    # on the unit sphere q1 = 1/|cos θ| > √0.1 / 0.01 only within |cos θ| < 0.032 of the contour: the equator
    assert ls.n_polylines == 1 and np.abs(ls.positions[..., 2]).max() < m.mean_edge_length


def test_principal_highlight_preset_threshold_on_a_cylinder():
    R, h = 1.0, 20.0
    cyl = dg.cylinder(R, h, n_around=64, n_along=41)
    m = Mesh(cyl.V, cyl.F)
    fs = rtsc_feature_size(m)
    assert fs == pytest.approx(0.05 * np.hypot(R, h / 2))  # κ2 = 0: the bounding-sphere cap
    tau = 0.04 / fs**2  # ph_thresh / fs² = 0.158 / R²
    # the highlight is the generator y = 0 facing a viewer in the xz-plane (v·e1 = 0 with e1 along the
    # circles); its strength (κ1² − κ2²) cos θ = cos(tilt) / R² for a view tilted by `tilt` towards the axis
    for cos_tilt, drawn in ((1.0, True), (2.0 * tau, True), (0.5 * tau, False)):
        tilt = np.arccos(cos_tilt)
        ls = principal_highlights(m, view=(np.cos(tilt), 0.0, np.sin(tilt)), preset="rtsc")
        if drawn:
            P = ls.positions.reshape(-1, 3)
            assert len(ls) > 0 and np.abs(P[:, 1]).max() < 1e-9 and P[:, 0].min() > 0
        else:
            assert len(ls) == 0


def test_other_presets_follow_rtsc_and_unknown_ones_are_rejected():
    s = dg.sphere(1.0, subdivisions=3)
    m = Mesh(s.V, s.F)
    iso = isophotes(m, view=(0, 0, 1), preset="rtsc")
    assert len(iso.type_names) == 39 and iso.meta["params"]["cull_back"] is True
    c = contours(m, view=(0, 0, 1), preset="rtsc")
    assert c.meta["params"]["trim_inside"] is True and np.all(c.strength == 1)
    assert (
        rtsc_preset("ridges_valleys") == RTSC["ridges_valleys"]
        and rtsc_preset("ridges_valleys") is not RTSC["ridges_valleys"]
    )
    with pytest.raises(ValueError, match="preset: rtsc 1.6 has no counterpart"):
        rtsc_preset("photic_extremum_lines")
    with pytest.raises(ValueError, match="preset: unknown preset"):
        preset_params("ridges_valleys", "trimesh", {})
    with pytest.raises(ValueError, match="preset"):
        suggestive_contours(m, preset="RTSC")


def test_hermite_crossings_are_exact_for_cubic_fields_on_straight_edges():
    g = dg.polynomial_graph([0, 0, 0, 0, 0, 0, 0], n=9)  # a plane, irregular diagonals
    m = Mesh(g.V, g.F)
    x, y = m.V[:, 0], m.V[:, 1]

    def f(x, y):
        return x**3 - 0.4 * x * y**2 + 0.3 * y**3 + 0.2 * x - 0.05

    G = np.c_[3 * x**2 - 0.4 * y**2 + 0.2, -0.8 * x * y + 0.9 * y**2, 0 * x]
    ls = zero_crossings(m, f(x, y))
    B = hermite_crossings(m, ls.faces, ls.bary, f(x, y), G)
    P = np.einsum("kpj,kjc->kpc", B, m.V[m.F[ls.faces]])
    Pl = ls.positions
    assert np.abs(f(P[..., 0], P[..., 1])).max() < 1e-10 < np.abs(f(Pl[..., 0], Pl[..., 1])).max()


def test_hermite_suggestive_contours_are_closer_to_the_fine_mesh_lines():
    from meshlines.metrics import line_robustness

    view = (0, 0.87, 0.5)
    fine_t = dg.torus(2.0, 0.7, n_major=192, n_minor=96)
    ref = suggestive_contours(Mesh(fine_t.V, fine_t.F), view=view, threshold=0.0, fade=0.0)
    t = dg.torus(2.0, 0.7, n_major=32, n_minor=16)
    m = Mesh(t.V, t.F)
    lin = suggestive_contours(m, view=view, threshold=0.0, fade=0.0)
    her = suggestive_contours(m, view=view, threshold=0.0, fade=0.0, interpolation="hermite")
    assert her.n_polylines == lin.n_polylines == 2
    d_lin = line_robustness(ref, lin, tol=0.02, scale=1.0).chamfer
    d_her = line_robustness(ref, her, tol=0.02, scale=1.0).chamfer
    assert d_her < d_lin, (d_her, d_lin)  # a few per cent: the vertex gradients are estimates


def test_curvature_zero_lines_on_a_torus_and_a_saddle():
    R, r = 2.0, 0.7
    t = dg.torus(R, r, n_major=96, n_minor=48)
    m = Mesh(t.V, t.F)
    both = curvature_zero_lines(m)
    K = both.select("gaussian_zero").positions.reshape(-1, 3)
    assert np.abs(np.hypot(K[:, 0], K[:, 1]) - R).max() < 0.02  # the top and bottom circles
    # H = 0 where 1/r + cos v/(R + r cos v) = 0, i.e. cos v = -R / (2 r): no solution for R > 2r
    assert len(both.select("mean_zero")) == 0
    t2 = dg.torus(1.0, 0.8, n_major=96, n_minor=64)  # R < 2r: H = 0 at cos v = -R/(2r) = -0.625
    Hm = curvature_zero_lines(Mesh(t2.V, t2.F), kind="mean").positions.reshape(-1, 3)
    cosv = (np.hypot(Hm[:, 0], Hm[:, 1]) - 1.0) / 0.8
    assert len(Hm) and np.abs(cosv + 0.625).max() < 0.03
