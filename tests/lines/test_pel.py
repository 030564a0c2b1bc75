"""Photic extremum lines: exact lines on a sphere (directional light and perspective headlight) and on an
elliptic cylinder, convergence under refinement, response to the light, rigid and scale covariance, slow
per-vertex oracles for the illumination gradient, the smoothing pass and the PEL chain, and input checks."""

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
from meshlines import Mesh, registry, testing
from meshlines.diffgeo import DiffGeo
from meshlines.methods.lines_pel import (
    PhoticExtremumLines,
    illumination,
    pel_fields,
    photic_extremum_lines,
)

# ------------------------------------------------------------------------------------------------------------
# exact solutions


def cylinder_critical_points(a, b, light):
    """Roots ``t`` of ``d/dt (df/ds) = 0`` (there ``f'' = 0``: Laplacian lines) and whether ``|df/ds|`` has a
    maximum there (PELs). The illumination does not depend on z, so both reduce to one dimension."""
    F1 = cylinder_slope(a, b, light)

    def dF1(t, e=1e-5):
        return (F1(t + e) - F1(t - e)) / (2 * e)

    t = np.linspace(0.0, 2 * np.pi, 4001)
    v = dF1(t)
    idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
    roots = np.array([brentq(dF1, t[i], t[i + 1], xtol=1e-13) for i in idx])
    curv = (dF1(roots + 1e-4) - dF1(roots - 1e-4)) / 2e-4
    return roots, np.sign(F1(roots)) * curv < 0


def headlight_sphere_circles(R, d):
    """Polar angles (from the eye's axis) of the PEL and of the Laplacian line of a sphere of radius R lit by
    a point light at its eye at distance d: ``f(θ) = (d cos θ − R)/|c − p|``, and on a field that depends on
    θ only ``D_ŵ|∇f| = f_θθ / R²`` and ``Δf = (sin θ f_θ)_θ / (R² sin θ)``."""

    def f(t):
        return (d * np.cos(t) - R) / np.sqrt(d * d - 2 * d * R * np.cos(t) + R * R)

    def D(fun, e=1e-4):
        return lambda t: (fun(t + e) - fun(t - e)) / (2 * e)

    f1 = D(f)
    f2 = D(f1)

    def lap(t):
        return f2(t) + f1(t) / np.tan(t)

    def roots(fun):
        t = np.linspace(0.05, np.pi - 0.05, 3000)
        v = fun(t)
        idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
        return [brentq(fun, t[i], t[i + 1], xtol=1e-12) for i in idx]

    f3 = D(f2)
    pel = [t for t in roots(f2) if np.sign(f1(t)) * f3(t) < 0]
    return pel, roots(lap)


# ------------------------------------------------------------------------------------------------------------
# analytic lines


@pytest.mark.parametrize("R", [1.0, 1.5])
def test_directional_light_pel_on_a_sphere_is_the_terminator_and_converges(R):
    # f = n·l: g = |∇f| = sin θ / R is largest on the great circle n·l = 0, along the meridians (ŵ)
    errs, hs = [], []
    for level in (3, 4, 5):
        m = sphere_mesh(level, R)
        ls = photic_extremum_lines(m, smoothing=0, light=LIGHT)
        (poly,) = ls.polylines()
        assert poly.closed
        errs.append(np.abs(ls.positions.reshape(-1, 3) @ LIGHT).max())
        hs.append(m.mean_edge_length)
        # Xie's line integral ∫ |∇f| ds = (1/R)(2πR) = 2π, independent of the radius
        assert abs(poly.integral - 2 * np.pi) < 0.1 * 2.0 ** (2 - level)
    errs, hs = np.array(errs), np.array(hs)
    assert np.all(errs < 0.15 * hs)
    assert np.all(errs[1:] < 0.6 * errs[:-1])


def test_perspective_headlight_pel_on_a_sphere_is_the_exact_circle():
    R, d = 1.0, 3.0
    axis = unit([0.2, 0.5, -0.7])
    (theta,), _ = headlight_sphere_circles(R, d)
    assert abs(theta - np.arccos(R / d)) > 0.3  # not the contour: the headlight PEL lies inside it
    errs = []
    for level in (3, 4, 5):
        ls = photic_extremum_lines(sphere_mesh(level, R), smoothing=0, camera=d * axis)
        assert ls.n_polylines == 1 and ls.polylines()[0].closed
        P = ls.positions.reshape(-1, 3)
        errs.append(np.abs(np.arccos(np.clip(P @ axis / R, -1, 1)) - theta).max() * R)
    assert errs[-1] < 3e-3
    assert errs[1] < 0.5 * errs[0] and errs[2] < 0.5 * errs[1]


@pytest.mark.parametrize(("alpha", "n_critical", "n_max"), [(0.4, 6, 4), (2.8, 6, 4), (1.2, 2, 2)])
def test_pel_on_an_elliptic_cylinder_are_the_maxima_of_the_shading_slope(alpha, n_critical, n_max):
    # f depends on the angle t only, so with s the arc length: D_ŵ g = f''(s) and D_ŵ D_ŵ g = sign(f') f'''(s).
    # The PELs are the rulings where |f'| has a local maximum; for some lights two of the critical points of
    # f' are minima of |f'|, which must not be drawn
    a, b = 1.5, 0.8
    light = np.array([np.cos(alpha), np.sin(alpha), 0.3])
    roots, is_max = cylinder_critical_points(a, b, light)
    assert len(roots) == n_critical and is_max.sum() == n_max
    pel = roots[is_max]
    errs = []
    for n in (64, 128, 256):
        m = elliptic_cylinder(a, b, n)
        ls = photic_extremum_lines(m, smoothing=0, light=light)
        P = ls.positions.reshape(-1, 3)
        dist, which = arc_distance_to_roots(P, a, b, pel)
        errs.append(dist.max())
        # every maximum is drawn along the whole cylinder (outside the two skipped boundary rings)
        for j in range(len(pel)):
            z = P[which == j, 2]
            assert z.size and z.min() < -0.8 + 4 / n * 2 * np.pi and z.max() > 0.8 - 4 / n * 2 * np.pi
        if not is_max.all():  # and nothing is drawn on the minima of |f'|
            far, _ = arc_distance_to_roots(P, a, b, roots[~is_max])
            assert far.min() > 0.2
    assert errs[-1] < 5e-3
    assert errs[1] < 0.5 * errs[0] and errs[2] < 0.5 * errs[1]


def test_orthographic_headlight_pel_on_a_sphere_is_the_contour():
    view = unit([0.6, 0.1, -0.4])
    ls = photic_extremum_lines(sphere_mesh(5), view=view)
    assert ls.n_polylines == 1
    assert np.abs(ls.positions.reshape(-1, 3) @ view).max() < 3e-3


# ------------------------------------------------------------------------------------------------------------
# response to the light, invariance


def test_moving_the_light_moves_the_lines():
    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=4)
    m = Mesh(e.V, e.F)
    base = photic_extremum_lines(m, light=LIGHT)
    P = base.positions.reshape(-1, 3)
    for other in ([0.8, 0.1, 0.2], [-0.3, 0.5, 0.8]):
        moved = photic_extremum_lines(m, light=other)
        assert hausdorff(P, moved.positions.reshape(-1, 3)) > 0.2
    # on a sphere the lines follow the light exactly: the terminator of every light
    s = sphere_mesh(4)
    for light in ([1.0, 0, 0], [0, 1.0, 0], [0.5, 0.5, -0.7]):
        ls = photic_extremum_lines(s, light=light)
        assert ls.n_polylines == 1 and np.abs(ls.positions.reshape(-1, 3) @ unit(light)).max() < 0.01


def test_headlight_lines_follow_the_camera_and_an_explicit_light_ignores_it():
    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=4)
    m = Mesh(e.V, e.F)
    a = photic_extremum_lines(m, view=(0, 0, 1))
    b = photic_extremum_lines(m, view=(1, 0, 0))
    assert hausdorff(a.positions.reshape(-1, 3), b.positions.reshape(-1, 3)) > 0.2
    # a headlight along +z and a directional light from +z are the same illumination
    c = photic_extremum_lines(m, view=(1, 0, 0), light=(0, 0, 1))
    assert np.array_equal(a.bary, c.bary) and np.array_equal(a.faces, c.faces)
    d = photic_extremum_lines(m, camera=(0, 5, 0), light=(0, 0, 1))
    assert np.array_equal(c.bary, d.bary)


def rigid(rng, random_rotation):
    return random_rotation(rng), rng.normal(size=3)


@pytest.mark.parametrize("kind", ["light", "view", "camera"])
@pytest.mark.parametrize("gradient", ["fit", "voronoi"])
def test_lines_rotate_with_the_mesh_and_the_light(kind, gradient, random_rotation):
    rng = np.random.default_rng(11)
    Rm, t = rigid(rng, random_rotation)
    t_ = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    m = Mesh(t_.V, t_.F)
    moved = Mesh(m.V @ Rm.T + t, m.F)
    x = np.array([0.4, -1.2, 3.0])
    kw_a = {kind: x if kind == "camera" else unit(x)}
    kw_b = {kind: Rm @ x + t if kind == "camera" else Rm @ unit(x)}
    a = photic_extremum_lines(m, gradient=gradient, smoothing=1, **kw_a)
    b = photic_extremum_lines(moved, gradient=gradient, smoothing=1, **kw_b)
    assert len(a) > 50 and len(a) == len(b)
    assert np.array_equal(a.faces, b.faces)
    assert np.allclose(a.positions @ Rm.T + t, b.positions, atol=1e-8)
    assert np.allclose(a.strength, b.strength, rtol=1e-7, atol=1e-9)


def test_lines_scale_with_the_mesh():
    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=4)
    m = Mesh(e.V, e.F)
    a = photic_extremum_lines(m, light=LIGHT, threshold=0.3)
    b = photic_extremum_lines(Mesh(3.0 * m.V, m.F), light=LIGHT, threshold=0.3)
    # f is scale-free, |∇f| scales as 1/length, ∫ |∇f| ds not at all: the same lines, scaled
    assert len(a) and np.array_equal(a.faces, b.faces)
    assert np.allclose(3.0 * a.positions, b.positions, atol=1e-9)
    assert np.allclose(a.strength, 3.0 * b.strength)


# ------------------------------------------------------------------------------------------------------------
# slow, independent per-vertex implementations


def mixed_area_slow(V, F, i, f):
    """Mixed Voronoi area of face f at vertex i (Meyer et al.)."""
    a, b, c = (int(k) for k in F[f])
    k = [a, b, c].index(i)
    p = V[F[f]]
    ang = []
    for r in range(3):
        u, w = p[(r + 1) % 3] - p[r], p[(r + 2) % 3] - p[r]
        ang.append(np.arccos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1, 1)))
    area = 0.5 * np.linalg.norm(np.cross(p[1] - p[0], p[2] - p[0]))
    if max(ang) > np.pi / 2:
        return area / 2 if ang[k] > np.pi / 2 else area / 4
    j, l = (k + 1) % 3, (k + 2) % 3
    # edge k-j is opposite corner l, edge k-l opposite corner j
    return (np.sum((p[k] - p[j]) ** 2) / np.tan(ang[l]) + np.sum((p[k] - p[l]) ** 2) / np.tan(ang[j])) / 8


def rotation_matrix(a, b):
    """The rotation taking unit vector a to unit vector b about a × b (explicit matrix form)."""
    v = np.cross(a, b)
    c = a @ b
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


def voronoi_gradient_slow(mesh, normals, s):
    """Spec §3.4 per vertex: Gram-matrix face gradients, rotated into the vertex plane, area-weighted."""
    V, F = mesh.V, mesh.F
    out = np.zeros((len(V), 3))
    for i in range(len(V)):
        faces = np.flatnonzero((F == i).any(axis=1))
        areas = [mixed_area_slow(V, F, i, f) for f in faces]
        for f, A in zip(faces, areas, strict=True):
            p, q, r = (int(k) for k in F[f])
            U, W = V[q] - V[p], V[r] - V[p]
            alpha, beta = np.linalg.solve([[U @ U, U @ W], [U @ W, W @ W]], [s[q] - s[p], s[r] - s[p]])
            gf = alpha * U + beta * W
            Nf = np.cross(U, W) / np.linalg.norm(np.cross(U, W))
            out[i] += A / sum(areas) * rotation_matrix(Nf, normals[i]) @ gf
    return out


def fit_gradient_slow(mesh, normals, s):
    """Least-squares quadratic over the 1-ring in a tangent frame of its own choice (np.linalg.lstsq)."""
    V, F = mesh.V, mesh.F
    out = np.zeros((len(V), 3))
    for i in range(len(V)):
        nb = sorted(set(F[(F == i).any(axis=1)].ravel().tolist()) - {i})
        n = normals[i]
        e1 = np.linalg.svd(np.eye(3) - np.outer(n, n))[0][:, 0]  # some unit tangent
        e2 = np.cross(n, e1)
        D = V[nb] - V[i]
        x, y = D @ e1, D @ e2
        A = (
            np.stack([x, y, x * x / 2, x * y, y * y / 2], axis=1)
            if len(nb) >= 5
            else np.stack([x, y], axis=1)
        )
        coef = np.linalg.lstsq(A, s[nb] - s[i], rcond=None)[0]
        out[i] = coef[0] * e1 + coef[1] * e2
    return out


def smoothing_pass_slow(mesh, normals, areas, s, gradient_slow):
    """One smoothing pass: Gaussian/normal/area weighted 1-ring average minus the mean offset times ∇s."""
    V, F = mesh.V, mesh.F
    E = {tuple(sorted((int(a), int(b)))) for f in F for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    sigma = 0.5 * np.median([np.linalg.norm(V[a] - V[b]) for a, b in E])
    grad = gradient_slow(mesh, normals, s)
    out = np.empty(len(V))
    for i in range(len(V)):
        nb = sorted(set(F[(F == i).any(axis=1)].ravel().tolist()) - {i})
        w = [areas[i]] + [
            areas[j] * np.exp(-np.sum((V[j] - V[i]) ** 2) / (2 * sigma**2)) * max(normals[i] @ normals[j], 0)
            for j in nb
        ]
        w = np.array(w) / np.sum(w)
        pts = [i] + nb
        offset = w @ (V[pts] - V[i])
        out[i] = w @ s[pts] - offset @ grad[i]
    return out


@pytest.fixture(scope="module")
def irregular():
    return jittered_sphere(2, 0.2, seed=4)  # 162 vertices, valences 5 and 6, irregular triangles


def open_height_field():
    """A jittered cubic height field: boundary vertices have 2 to 4 neighbours (linear fit)."""
    return testing.height_field(n=8, seed=2, noise=0.2)[0]


@pytest.mark.parametrize(
    ("gradient", "slow"), [("voronoi", voronoi_gradient_slow), ("fit", fit_gradient_slow)]
)
@pytest.mark.parametrize("light", ["directional", "perspective", "open mesh"])
def test_illumination_gradient_matches_a_per_vertex_loop(irregular, gradient, slow, light):
    m = open_height_field() if light == "open mesh" else irregular
    N = DiffGeo.of(m).normals
    if light == "directional":
        kw = {"light": LIGHT}
        f = N @ LIGHT
    else:
        c = np.array([2.0, -1.0, 2.5])
        kw = {"camera": c}
        f = np.einsum("ij,ij->i", N, c - m.V) / np.linalg.norm(c - m.V, axis=1)
    il = illumination(m, gradient=gradient, **kw)
    assert np.allclose(il.value, f, atol=1e-13)
    assert np.allclose(il.gradient, slow(m, N, f), atol=1e-10)


@pytest.mark.parametrize("gradient", ["voronoi", "fit"])
def test_pel_chain_matches_the_per_vertex_loop(irregular, gradient):
    m = irregular
    N = DiffGeo.of(m).normals
    slow = voronoi_gradient_slow if gradient == "voronoi" else fit_gradient_slow
    c = np.array([0.5, 2.0, -2.0])
    f = np.einsum("ij,ij->i", N, c - m.V) / np.linalg.norm(c - m.V, axis=1)
    grad = slow(m, N, f)
    g = np.linalg.norm(grad, axis=1)
    w = grad / g[:, None]
    h = np.einsum("ij,ij->i", slow(m, N, g), w)
    k = np.einsum("ij,ij->i", slow(m, N, h), w)
    fld = pel_fields(m, camera=c, gradient=gradient)
    assert np.allclose(fld.magnitude, g, atol=1e-10)
    assert np.allclose(fld.direction, w, atol=1e-9)
    assert np.allclose(fld.derivative, h, atol=1e-8)
    assert np.allclose(fld.second_derivative, k, atol=1e-6 * np.abs(k).max())


@pytest.mark.parametrize("light", ["directional", "perspective"])
def test_smoothing_pass_matches_the_per_vertex_loop(irregular, light):
    m = irregular
    geo = DiffGeo.of(m)
    N = geo.normals
    if light == "directional":
        kw, f = {"light": LIGHT}, N @ LIGHT
    else:
        c = np.array([2.0, -1.0, 2.5])
        kw = {"camera": c}
        f = np.einsum("ij,ij->i", N, c - m.V) / np.linalg.norm(c - m.V, axis=1)
    once = smoothing_pass_slow(m, N, geo.vertex_areas, f, fit_gradient_slow)
    twice = smoothing_pass_slow(m, N, geo.vertex_areas, once, fit_gradient_slow)
    assert np.allclose(illumination(m, smoothing=1, **kw).value, once, atol=1e-12)
    assert np.allclose(illumination(m, smoothing=2, **kw).value, twice, atol=1e-12)


def test_fit_gradient_converges_where_the_voronoi_average_does_not():
    # ∇(n·l) on the unit sphere is l − (n·l) n. On an irregular triangulation the averaged face gradients
    # are first-order accurate, and their error jumps between vertices, so D_ŵ|∇f| (= −n·l here) does not
    # converge; the quadratic fit is second-order accurate and the chain converges.
    fit, vor = [], []
    for level in (3, 4, 5):
        m = jittered_sphere(level, 0.25, seed=level)
        N = m.V
        exact = LIGHT - (N @ LIGHT)[:, None] * N
        inner = np.abs(N @ LIGHT) < 0.9  # ŵ is undefined at the poles of the light
        for kind, out in (("fit", fit), ("voronoi", vor)):
            grad = illumination(m, light=LIGHT, gradient=kind).gradient
            h = pel_fields(m, light=LIGHT, gradient=kind).derivative
            out.append((np.abs(grad - exact).max(), np.abs(h + N @ LIGHT)[inner].max()))
    fit, vor = np.array(fit), np.array(vor)
    assert np.all(fit[1:, 0] < 0.5 * fit[:-1, 0])  # ∇f: better than first order
    assert np.all(vor[1:, 0] > 0.4 * vor[:-1, 0])  # ∇f: first order at best
    assert np.all(fit[:, 0] < 0.2 * vor[:, 0])
    assert fit[-1, 1] < 0.05 < 0.2 < vor[:, 1].min()  # D_ŵ g


# ------------------------------------------------------------------------------------------------------------
# filters and options


@pytest.fixture(scope="module")
def torus_view():
    t_ = dg.torus(2.0, 0.7, n_major=64, n_minor=32)
    return Mesh(t_.V, t_.F), unit([0.3, 0.4, 1.0])


def test_min_strength_keeps_exactly_the_strong_parts(torus_view):
    m, view = torus_view
    full = photic_extremum_lines(m, smoothing=0, view=view, threshold=0.0)
    g = pel_fields(m, view=view).magnitude
    tau = full.strength[np.argmax(np.abs(np.diff(full.strength, axis=1)))].mean()  # some segment straddles it
    cut = photic_extremum_lines(m, smoothing=0, view=view, threshold=0.0, min_strength=tau / g.max())
    s0, s1 = full.strength.T
    assert 0 < len(cut) < len(full) and ((s0 < tau) != (s1 < tau)).any()
    assert cut.strength.min() >= tau * (1 - 1e-12)
    # the strength is linear along a segment: the part above tau has length L (max − tau)/|s1 − s0|
    frac = np.where(
        (s0 >= tau) & (s1 >= tau),
        1.0,
        np.clip((np.maximum(s0, s1) - tau) / np.maximum(np.abs(s1 - s0), 1e-300), 0.0, 1.0),
    )
    assert np.isclose(cut.total_length, (full.segment_lengths * frac).sum(), rtol=1e-9)

    # segments strong at both ends are kept as they were; strengths are the interpolated |∇f|
    def keys(ls, rows):
        return {(int(ls.faces[i]), ls.bary[i].round(12).tobytes()) for i in rows}

    assert keys(full, np.flatnonzero((s0 >= tau) & (s1 >= tau))) <= keys(cut, range(len(cut)))
    assert np.allclose(np.einsum("kpc,kc->kp", cut.bary, g[m.F[cut.faces]]), cut.strength, atol=1e-12)


def test_line_integral_filter_drops_exactly_the_weak_lines(torus_view):
    m, view = torus_view
    integrals = np.array([p.integral for p in photic_extremum_lines(m, view=view, threshold=0.0).polylines()])
    T = 1.0
    assert (integrals < T).sum() >= 2 and (integrals >= T).sum() >= 2
    kept = photic_extremum_lines(m, view=view, threshold=T)
    assert sorted(p.integral for p in kept.polylines()) == pytest.approx(sorted(integrals[integrals >= T]))


def test_clamped_light_draws_nothing_in_the_shadow():
    t_ = dg.torus(2.0, 0.7, n_major=96, n_minor=48)
    m = Mesh(t_.V, t_.F)
    light = unit([1.0, 0.2, 0.3])
    N = DiffGeo.of(m).normals
    unlit = (N @ light < 0)[m.F].all(axis=1)
    free = photic_extremum_lines(m, light=light, threshold=0.0)
    clamped = photic_extremum_lines(m, light=light, threshold=0.0, clamp=True)
    assert unlit[free.faces].sum() > 20  # unclamped, the dark side has its own PELs
    assert len(clamped) and not unlit[clamped.faces].any()
    il = illumination(m, light=light, clamp=True)
    assert np.all(il.value >= 0) and np.allclose(il.value[N @ light < 0], 0.0)


def test_smoothing_removes_noise_lines():
    rng = np.random.default_rng(3)
    s = dg.sphere(1.0, subdivisions=4)
    h = Mesh(s.V, s.F).mean_edge_length
    m = Mesh(s.V * (1 + rng.uniform(-0.05 * h, 0.05 * h, (len(s.V), 1))), s.F)
    spurious = []
    for k in (0, 4, 16):
        ls = photic_extremum_lines(m, light=LIGHT, smoothing=k)
        far = (np.abs(ls.positions @ LIGHT) > 0.1).any(axis=1)  # away from the terminator
        spurious.append(ls.segment_lengths[far].sum())
    assert spurious[0] > 1.5 * spurious[1] > 1.5 * 1.5 * spurious[2]


def test_boundary_rings_skip_faces_near_the_boundary():
    m = elliptic_cylinder(1.5, 0.8, 64)
    light = np.array([np.cos(0.4), np.sin(0.4), 0.3])
    kept = photic_extremum_lines(m, light=light, boundary_rings=3)
    from meshlines.lines import near_boundary

    assert len(kept) and not near_boundary(m, 3)[m.F[kept.faces]].any()
    everything = photic_extremum_lines(m, light=light, boundary_rings=-1)
    assert len(everything) > len(kept)


# ------------------------------------------------------------------------------------------------------------
# registry entry and input checks


def test_entry_runs_the_function():
    e = registry.get("photic_extremum_lines") if "photic_extremum_lines" in registry.available() else None
    entry = e or PhoticExtremumLines()
    assert entry.name == "photic_extremum_lines" and entry.role == "lines" and entry.description
    assert set(entry.parameters) <= set(entry.defaults)
    m = sphere_mesh(3)
    a = entry.run(m, light=tuple(LIGHT))
    b = photic_extremum_lines(m, light=LIGHT)
    assert np.array_equal(a.bary, b.bary) and a.meta["method"] == "photic_extremum_lines"
    with pytest.raises(ValueError, match="unknown parameter"):
        entry.run(m, kappa=1)


@pytest.mark.parametrize(
    ("kwargs", "err", "match"),
    [
        ({"view": (0, 0, 0)}, ValueError, "view"),
        ({"view": (0, 1)}, ValueError, "view"),
        ({"camera": (0, np.nan, 1)}, ValueError, "camera"),
        ({"light": (0, 0, 0)}, ValueError, "light"),
        ({"light": [[1, 0, 0]]}, ValueError, "light"),
        ({"smoothing": -1}, ValueError, "smoothing"),
        ({"smoothing": 1.5}, TypeError, "smoothing"),
        ({"clamp": "yes"}, TypeError, "clamp"),
        ({"gradient": "sobel"}, ValueError, "gradient"),
        ({"threshold": -0.1}, ValueError, "threshold"),
        ({"min_strength": -1.0}, ValueError, "min_strength"),
        ({"min_strength": 0.1, "scale": "diagonal"}, ValueError, "scale"),
        ({"min_strength": 0.1, "scale": -2.0}, ValueError, "scale"),
        ({"boundary_rings": -2}, ValueError, "boundary_rings"),
    ],
)
def test_bad_input_is_rejected_naming_the_argument(kwargs, err, match):
    m = sphere_mesh(1)
    with pytest.raises(err, match=match):
        photic_extremum_lines(m, **kwargs)


def test_mesh_must_be_a_mesh():
    m = sphere_mesh(1)
    for fn in (photic_extremum_lines, pel_fields, illumination):
        with pytest.raises(TypeError, match="mesh"):
            fn((m.V, m.F))
