"""Laplacian lines: exact lines on a sphere and on an elliptic cylinder (including the minima of the shading
slope that photic extremum lines reject), the gradient-magnitude gate, response to the light, rigid
covariance, a slow per-vertex cotangent Laplacian, and input checks."""

import numpy as np
import pytest
from scipy.optimize import brentq
from shading_refs import (
    LIGHT,
    arc_distance_to_roots,
    cylinder_slope,
    elliptic_cylinder,
    hausdorff,
    jittered_sphere,
    sphere_mesh,
    unit,
)

import meshlines.datasets_gen as dg
from meshlines import Mesh, registry
from meshlines.diffgeo import DiffGeo
from meshlines.lines import near_boundary
from meshlines.methods.lines_laplacian import LaplacianLines, laplacian_lines
from meshlines.methods.lines_pel import illumination, photic_extremum_lines


def cylinder_laplacian_zeros(a, b, light):
    """The rulings where ``Δf = f''(s) = 0`` (f does not depend on z) and ``|f'(s)|`` there."""
    F1 = cylinder_slope(a, b, light)

    def dF1(t, e=1e-5):
        return (F1(t + e) - F1(t - e)) / (2 * e)

    t = np.linspace(0.0, 2 * np.pi, 4001)
    v = dF1(t)
    idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
    roots = np.array([brentq(dF1, t[i], t[i + 1], xtol=1e-13) for i in idx])
    return roots, np.abs(F1(roots)), np.abs(F1(t)).max()


# ------------------------------------------------------------------------------------------------------------
# analytic lines


def test_directional_light_laplacian_line_on_a_sphere_is_the_terminator():
    # n·l restricted to a sphere is a first spherical harmonic: Δf = −2f/R², so Δf = 0 on n·l = 0
    errs = []
    for level in (3, 4, 5):
        ls = laplacian_lines(sphere_mesh(level, 1.5), light=LIGHT)
        assert ls.n_polylines == 1 and ls.polylines()[0].closed
        errs.append(np.abs(ls.positions.reshape(-1, 3) @ LIGHT).max())
    assert errs[-1] < 5e-3
    assert errs[1] < 0.6 * errs[0] and errs[2] < 0.6 * errs[1]


def test_perspective_headlight_laplacian_line_on_a_sphere():
    # f(θ) = (d cos θ − R)/|c − p| with θ the angle from the eye's axis; Δf = (sin θ f_θ)_θ / (R² sin θ)
    R, d = 1.0, 3.0
    axis = unit([0.2, 0.5, -0.7])

    def f(t):
        return (d * np.cos(t) - R) / np.sqrt(d * d - 2 * d * R * np.cos(t) + R * R)

    def D(fun, e=1e-4):
        return lambda t: (fun(t + e) - fun(t - e)) / (2 * e)

    f1 = D(f)
    f2 = D(f1)

    def lap(t):
        return f2(t) + f1(t) / np.tan(t)

    theta = brentq(lap, 0.3, 1.5, xtol=1e-12)
    pel_theta = brentq(f2, 0.3, 1.2, xtol=1e-12)  # the PEL: f_θθ = 0
    assert abs(theta - pel_theta) > 0.3
    errs = []
    for level in (3, 4, 5):
        m = sphere_mesh(level, R)
        ls = laplacian_lines(m, camera=d * axis)
        assert ls.n_polylines == 1
        P = ls.positions.reshape(-1, 3)
        errs.append(np.abs(np.arccos(np.clip(P @ axis / R, -1, 1)) - theta).max() * R)
    assert errs[-1] < 0.015
    assert errs[1] < 0.8 * errs[0] and errs[2] < 0.8 * errs[1]
    # Laplacian lines and PELs are different curves here
    pel = photic_extremum_lines(m, camera=d * axis).positions.reshape(-1, 3)
    assert np.abs(np.arccos(np.clip(pel @ axis, -1, 1)) - pel_theta).max() < 0.01


def test_laplacian_lines_on_an_elliptic_cylinder_include_the_minima_of_the_slope():
    # on a cylinder Δf = f''(s): all six critical points of f' are Laplacian lines, the maxima of |f'| and
    # the minima; a gradient threshold between the two removes exactly the weak ones
    a, b = 1.5, 0.8
    light = np.array([np.cos(0.4), np.sin(0.4), 0.3])
    roots, slope, slope_max = cylinder_laplacian_zeros(a, b, light)
    assert len(roots) == 6
    weak = slope < 0.25 * slope_max
    assert weak.sum() == 2 and slope[~weak].min() > 0.3 * slope_max
    errs = []
    for n in (64, 128, 256):
        m = elliptic_cylinder(a, b, n)
        ls = laplacian_lines(m, smoothing=0, scale="max", light=light, threshold=0.1)
        P = ls.positions.reshape(-1, 3)
        dist, which = arc_distance_to_roots(P, a, b, roots)
        errs.append(dist.max())
        for j in range(6):  # each ruling is drawn over the whole height (minus the skipped rings)
            z = P[which == j, 2]
            assert z.size and z.min() < -0.8 + 8 * np.pi / n and z.max() > 0.8 - 8 * np.pi / n
        gated = laplacian_lines(m, smoothing=0, scale="max", light=light, threshold=0.25)
        dist, which = arc_distance_to_roots(gated.positions.reshape(-1, 3), a, b, roots)
        assert set(np.unique(which).tolist()) == set(np.flatnonzero(~weak).tolist())
    assert errs[-1] < 3e-3
    assert errs[1] < 0.5 * errs[0] and errs[2] < 0.6 * errs[1]


# ------------------------------------------------------------------------------------------------------------
# response to the light, invariance


def test_moving_the_light_moves_the_lines():
    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=4)
    m = Mesh(e.V, e.F)
    base = laplacian_lines(m, light=LIGHT).positions.reshape(-1, 3)
    for other in ([0.8, 0.1, 0.2], [-0.3, 0.5, 0.8]):
        assert hausdorff(base, laplacian_lines(m, light=other).positions.reshape(-1, 3)) > 0.2
    s = sphere_mesh(4)
    for light in ([1.0, 0, 0], [0, 1.0, 0], [0.5, 0.5, -0.7]):
        ls = laplacian_lines(s, light=light)
        assert ls.n_polylines == 1 and np.abs(ls.positions.reshape(-1, 3) @ unit(light)).max() < 0.01
    # a headlight follows the camera
    a = laplacian_lines(m, view=(0, 0, 1)).positions.reshape(-1, 3)
    b = laplacian_lines(m, view=(1, 0, 0)).positions.reshape(-1, 3)
    assert hausdorff(a, b) > 0.2


@pytest.mark.parametrize("kind", ["light", "view", "camera"])
def test_lines_rotate_with_the_mesh_and_the_light(kind, random_rotation):
    rng = np.random.default_rng(5)
    Rm, t = random_rotation(rng), rng.normal(size=3)
    t_ = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    m = Mesh(t_.V, t_.F)
    moved = Mesh(m.V @ Rm.T + t, m.F)
    x = np.array([-0.5, 1.1, 2.5])
    kw_a = {kind: x if kind == "camera" else unit(x)}
    kw_b = {kind: Rm @ x + t if kind == "camera" else Rm @ unit(x)}
    a = laplacian_lines(m, smoothing=1, **kw_a)
    b = laplacian_lines(moved, smoothing=1, **kw_b)
    assert len(a) > 50 and np.array_equal(a.faces, b.faces)
    assert np.allclose(a.positions @ Rm.T + t, b.positions, atol=1e-8)
    assert np.allclose(a.strength, b.strength, rtol=1e-7, atol=1e-9)


# ------------------------------------------------------------------------------------------------------------
# slow per-vertex Laplacian


def laplacian_slow(mesh, s):
    """Spec §3.5 per vertex: (1/(2A_i)) Σ_j (cot α_ij + cot β_ij)(s_j − s_i), A_i the mixed Voronoi area."""
    V, F = mesh.V, mesh.F
    out = np.zeros(len(V))
    for i in range(len(V)):
        total, area = 0.0, 0.0
        for f in np.flatnonzero((F == i).any(axis=1)):
            k = int(np.flatnonzero(F[f] == i)[0])
            j, l = int(F[f, (k + 1) % 3]), int(F[f, (k + 2) % 3])
            p, q, r = V[i], V[j], V[l]

            def angle(at, x, y):
                u, w = x - at, y - at
                return np.arccos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1.0, 1.0))

            ai, aj, al = angle(p, q, r), angle(q, r, p), angle(r, p, q)
            # edge i-j is opposite the angle at l, edge i-l opposite the angle at j
            total += (s[j] - s[i]) / np.tan(al) + (s[l] - s[i]) / np.tan(aj)
            A = 0.5 * np.linalg.norm(np.cross(q - p, r - p))
            if max(ai, aj, al) > np.pi / 2:
                area += A / 2 if ai > np.pi / 2 else A / 4
            else:
                area += (np.sum((q - p) ** 2) / np.tan(al) + np.sum((r - p) ** 2) / np.tan(aj)) / 8
        out[i] = total / (2 * area)
    return out


@pytest.mark.parametrize("light", ["directional", "perspective", "clamped"])
def test_laplacian_of_the_illumination_matches_a_per_vertex_loop(light):
    m = jittered_sphere(2, 0.25, seed=2)
    N = DiffGeo.of(m).normals
    c = np.array([2.0, -1.0, 2.5])
    if light == "perspective":
        kw = {"camera": c}
        f = np.einsum("ij,ij->i", N, c - m.V) / np.linalg.norm(c - m.V, axis=1)
    else:
        kw = {"light": LIGHT, "clamp": light == "clamped"}
        f = N @ LIGHT if light == "directional" else np.maximum(N @ LIGHT, 0.0)
    il = illumination(m, **kw)
    assert np.allclose(il.value, f, atol=1e-13)
    assert np.allclose(il.laplacian, laplacian_slow(m, f), atol=1e-10)


def test_laplacian_of_n_dot_l_on_a_sphere_converges():
    errs = []
    for level in (2, 3, 4):
        s = dg.sphere(2.0, subdivisions=level)
        il = illumination(Mesh(s.V, s.F), light=LIGHT)
        errs.append(np.abs(il.laplacian + 2 * (s.V @ LIGHT) / 2.0**3).max())  # Δ(n·l) = −2 n·l / R²
    assert errs[1] < 0.5 * errs[0] and errs[2] < 0.5 * errs[1]


# ------------------------------------------------------------------------------------------------------------
# gate, options


@pytest.mark.parametrize("scale", ["max", "bbox", 2.0])
def test_gradient_gate_keeps_exactly_the_parts_above_tau(scale):
    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=4)
    m = Mesh(e.V, e.F)
    light = unit([0.2, 0.9, 0.1])
    full = laplacian_lines(m, smoothing=0, scale="max", light=light, threshold=0.0)
    g = np.linalg.norm(illumination(m, light=light).gradient, axis=1)
    tau = full.strength[np.argmax(np.abs(np.diff(full.strength, axis=1)))].mean()  # some segment straddles it
    if scale == "max":
        thr = tau / g.max()
    else:  # threshold / L, L the bounding-box diagonal or the given length
        thr = tau * (np.linalg.norm(np.ptp(m.V, axis=0)) if scale == "bbox" else scale)
    cut = laplacian_lines(m, smoothing=0, light=light, threshold=thr, scale=scale)
    s0, s1 = full.strength.T
    assert 0 < len(cut) < len(full) and ((s0 < tau) != (s1 < tau)).any()
    assert cut.strength.min() >= tau * (1 - 1e-9)
    # |∇f| is linear along a segment: the part above tau has length L (max − tau)/|s1 − s0|
    frac = np.where(
        (s0 >= tau) & (s1 >= tau),
        1.0,
        np.clip((np.maximum(s0, s1) - tau) / np.maximum(np.abs(s1 - s0), 1e-300), 0.0, 1.0),
    )
    assert np.isclose(cut.total_length, (full.segment_lengths * frac).sum(), rtol=1e-9)
    assert np.allclose(np.einsum("kpc,kc->kp", cut.bary, g[m.F[cut.faces]]), cut.strength, atol=1e-12)


def test_clamped_light_draws_nothing_in_the_shadow():
    t_ = dg.torus(2.0, 0.7, n_major=96, n_minor=48)
    m = Mesh(t_.V, t_.F)
    light = unit([1.0, 0.2, 0.3])
    unlit = (DiffGeo.of(m).normals @ light < 0)[m.F].all(axis=1)
    free = laplacian_lines(m, light=light)
    clamped = laplacian_lines(m, light=light, clamp=True)
    assert unlit[free.faces].sum() > 20
    assert len(clamped) and not unlit[clamped.faces].any()


def test_boundary_rings_skip_faces_near_the_boundary():
    m = elliptic_cylinder(1.5, 0.8, 64)
    light = np.array([np.cos(0.4), np.sin(0.4), 0.3])
    kept = laplacian_lines(m, light=light, boundary_rings=3)
    assert len(kept) and not near_boundary(m, 3)[m.F[kept.faces]].any()
    assert len(laplacian_lines(m, light=light, boundary_rings=-1)) > len(kept)


def test_entry_runs_the_function():
    entry = registry.get("laplacian_lines") if "laplacian_lines" in registry.available() else LaplacianLines()
    assert entry.name == "laplacian_lines" and entry.role == "lines" and entry.description
    assert set(entry.parameters) <= set(entry.defaults)
    m = sphere_mesh(3)
    a = entry.run(m, light=tuple(LIGHT))
    b = laplacian_lines(m, light=LIGHT)
    assert np.array_equal(a.bary, b.bary) and a.meta["method"] == "laplacian_lines"
    with pytest.raises(ValueError, match="unknown parameter"):
        entry.run(m, kappa=1)


@pytest.mark.parametrize(
    ("kwargs", "err", "match"),
    [
        ({"view": (0, 0, 0)}, ValueError, "view"),
        ({"camera": (1, 2)}, ValueError, "camera"),
        ({"light": (np.inf, 0, 0)}, ValueError, "light"),
        ({"smoothing": -3}, ValueError, "smoothing"),
        ({"clamp": 1}, TypeError, "clamp"),
        ({"gradient": "exact"}, ValueError, "gradient"),
        ({"threshold": -1.0}, ValueError, "threshold"),
        ({"threshold": "0.1"}, TypeError, "threshold"),
        ({"scale": "diagonal"}, ValueError, "scale"),
        ({"scale": 0.0}, ValueError, "scale"),
        ({"boundary_rings": 1.0}, TypeError, "boundary_rings"),
    ],
)
def test_bad_input_is_rejected_naming_the_argument(kwargs, err, match):
    m = sphere_mesh(1)
    with pytest.raises(err, match=match):
        laplacian_lines(m, **kwargs)
    with pytest.raises(TypeError, match="mesh"):
        laplacian_lines((m.V, m.F))
