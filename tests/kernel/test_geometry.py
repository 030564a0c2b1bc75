"""Tests of the discrete geodesic curvature (``docs/method.md`` §2.3): analytic results and oracles.

Sign convention under test (see :mod:`meshlines.geometry`): κ > 0 for a left turn, i.e. counter-clockwise
seen from the side the face normals point to, so that a closed curve running counter-clockwise around a
region R has Σκ = 2π − Σ_{v ∈ R} (2π − θ(v)) (discrete Gauss–Bonnet).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.geometry import (
    edge_unfolding,
    geodesic_curvature,
    geodesic_curvatures,
    total_geodesic_curvature,
    vertex_side_angles,
)
from meshlines.initial_curves import dijkstra_curve, plane_cut_curve

VP, EP = SurfacePoint.vertex, SurfacePoint.edge
TWO_PI = 2 * np.pi


# ------------------------------------------------------------------------------------------------------------
# constructions and oracles


def _noisy_grid(flat_grid, n, *, z=0.15, xy=0.0, seed=0, diagonal="alternate"):
    """A grid with height noise ``z`` (geometric) and in-plane noise ``xy`` (parametric, interior only)."""
    V, F = flat_grid(n, 1.0 / n, diagonal=diagonal)
    rng = np.random.default_rng(seed)
    inner = (V[:, 0] > 1e-9) & (V[:, 0] < 1 - 1e-9) & (V[:, 1] > 1e-9) & (V[:, 1] < 1 - 1e-9)
    V = V.copy()
    V[:, 2] += z / n * rng.uniform(-1, 1, len(V))
    V[inner, :2] += xy / n * rng.uniform(-1, 1, (int(inner.sum()), 2))
    return Mesh(V, F)


def _circle_crossings(m, centre, r):
    """Closed surface curve of the edge points where the circle (centre, r) in the plane z = 0 crosses edges.

    The points sorted by polar angle are consecutive crossings of the circle, so each consecutive pair lies on
    the boundary of the triangle the arc between them passes through: the adjacency invariant holds by
    construction, without any plane slicing. Returns the curve (counter-clockwise seen from +z) and the polar
    angles of its points.
    """
    V = m.V
    c = np.asarray(centre, dtype=float)
    pts, ang = [], []
    for a, b in m.edges.tolist():
        d = V[b, :2] - V[a, :2]
        f = V[a, :2] - c
        A, B, C = d @ d, 2 * f @ d, f @ f - r * r
        disc = B * B - 4 * A * C
        if disc <= 0:
            continue
        for s in ((-B - math.sqrt(disc)) / (2 * A), (-B + math.sqrt(disc)) / (2 * A)):
            if 1e-6 < s < 1 - 1e-6:
                p = V[a, :2] + s * d - c
                pts.append(EP(a, b, s))
                ang.append(math.atan2(p[1], p[0]))
    order = np.argsort(ang)
    return SurfaceCurve(m, [pts[i] for i in order], closed=True), np.asarray(ang)[order]


def _rodrigues(x, axis, angle):
    """Rotate vector ``x`` about the unit ``axis`` by ``angle`` (Rodrigues' formula)."""
    k = axis / np.linalg.norm(axis)
    return x * math.cos(angle) + np.cross(k, x) * math.sin(angle) + k * (k @ x) * (1 - math.cos(angle))


def _oracle_edge_turning(m, prev, p, nxt, f_prev, f_next):
    """Turning angle at edge point ``p``: rotate ``f_next`` about the edge into the plane of ``f_prev``."""
    V = m.V
    a, b = p.verts
    xa, xb = V[a], V[b]
    n1, n2 = m.face_normals[f_prev], m.face_normals[f_next]
    axis = (xb - xa) / np.linalg.norm(xb - xa)
    # signed angle taking n2 to n1 about the edge: it flattens the hinge, keeping both faces oriented alike
    ang = math.atan2(axis @ np.cross(n2, n1), n2 @ n1)
    x = p.position(V)
    q = xa + _rodrigues(nxt.position(V) - xa, axis, ang)
    d1 = x - prev.position(V)
    d2 = q - x
    assert abs(n1 @ (q - xa)) < 1e-12  # the rotated point is in the plane of the first face
    return math.atan2(n1 @ np.cross(d1, d2), d1 @ d2)


def _random_point_in_face(m, f, rng, *, not_on_edge=None):
    """A random vertex, edge or face point of face ``f`` (avoiding the edge ``not_on_edge``)."""
    tri = m.F[f].tolist()
    choices = []
    for k in range(3):
        u, w = tri[k], tri[(k + 1) % 3]
        if not_on_edge is None or {u, w} != set(not_on_edge):
            choices.append(EP(u, w, rng.uniform(0.05, 0.95)))
        if not_on_edge is None or tri[k] not in not_on_edge:
            choices.append(VP(tri[k]))
    bary = rng.dirichlet([2.0, 2.0, 2.0])
    choices.append(SurfacePoint.face_point(f, tri, bary))
    return choices[rng.integers(len(choices))]


def _oracle_vertex_curvature(m, wp, v, wn):
    """κ at vertex ``v`` between spokes ``wp`` and ``wn``, by walking the faces in the stored order.

    Corner angles come from ``arccos`` of normalised dot products, independent of the kernel's atan2.
    """
    V, F = m.V, m.F

    def corner(tri):
        k = tri.index(v)
        u = V[tri[(k + 1) % 3]] - V[v]
        w = V[tri[(k + 2) % 3]] - V[v]
        return math.acos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1, 1))

    fan = {}
    for tri in F.tolist():
        if v in tri:
            k = tri.index(v)
            fan[tri[(k + 1) % 3]] = (tri[(k + 2) % 3], corner(tri))
    theta = sum(a for _, a in fan.values())
    left, w = 0.0, wn
    while w != wp:  # counter-clockwise sweep from the outgoing to the incoming direction = left side
        w, a = fan[w]
        left += a
    return (TWO_PI / theta) * (theta / 2 - left)


# ------------------------------------------------------------------------------------------------------------
# edge unfolding


def test_edge_unfolding_is_isometric_and_oriented(flat_grid):
    m = _noisy_grid(flat_grid, 5, z=0.8, xy=0.2, seed=1)
    V = m.V
    for e in np.flatnonzero(~m.is_boundary_edge)[:20]:
        a, b = m.edges[e].tolist()
        unf = edge_unfolding(m, a, b)
        assert unf["length"] == pytest.approx(np.linalg.norm(V[b] - V[a]))
        assert set(unf["faces"]) == set(m.edge_faces[e].tolist())
        for f, coords in unf["faces"].items():
            tri = m.F[f].tolist()
            for i in range(3):
                for j in range(i + 1, 3):
                    d2 = np.subtract(coords[tri[i]], coords[tri[j]])
                    d3 = np.linalg.norm(V[tri[i]] - V[tri[j]])
                    assert np.linalg.norm(d2) == pytest.approx(d3, abs=1e-12)
            c = next(x for x in tri if x not in (a, b))
            runs_ab = tri[(tri.index(a) + 1) % 3] == b
            assert (coords[c][1] > 0) == runs_ab  # the face running a -> b lies above the line


# ------------------------------------------------------------------------------------------------------------
# (1) flat disk: discrete Gauss–Bonnet, Σκ = 2π; convex, so Σ|κ| = 2π too


@pytest.mark.parametrize("diagonal", ["same", "alternate"])
@pytest.mark.parametrize("n", [12, 24, 48])
def test_flat_circle_total_curvature_is_two_pi(flat_grid, diagonal, n):
    m = Mesh(*flat_grid(n, 1.0 / n, diagonal=diagonal))
    curve, ang = _circle_crossings(m, (0.5031, 0.4987), 0.3719)
    assert curve.kind_counts()["edge"] == len(curve) > 4 * n
    k = geodesic_curvatures(curve)
    # inscribed polygon: the exterior angle at a point is half the sum of its two central angles
    gaps = np.diff(np.r_[ang, ang[0] + TWO_PI])
    np.testing.assert_allclose(k, 0.5 * (gaps + np.roll(gaps, 1)), atol=1e-10)
    assert np.all(k > 0)  # counter-clockwise: left turns everywhere
    assert total_geodesic_curvature(curve, signed=True) == pytest.approx(TWO_PI, abs=1e-10)
    assert total_geodesic_curvature(curve) == pytest.approx(TWO_PI, abs=1e-10)
    rev = SurfaceCurve(m, curve.points[::-1], closed=True)
    assert total_geodesic_curvature(rev, signed=True) == pytest.approx(-TWO_PI, abs=1e-10)


def test_flat_circle_turns_get_finer(flat_grid):
    """As the grid is refined the per-point turning shrinks like 1/n while the total stays 2π.

    A chord inside one triangle is at most the longest side h√2, so every central angle is at most
    2 asin(h√2 / 2r), and the turning at a point (the mean of its two central angles) is bounded by it too.
    """
    r = 0.3719
    peaks = []
    for n in (10, 20, 40, 80):
        m = Mesh(*flat_grid(n, 1.0 / n, diagonal="alternate"))
        curve, _ = _circle_crossings(m, (0.5031, 0.4987), r)
        k = geodesic_curvatures(curve)
        assert abs(k.sum() - TWO_PI) < 1e-10 and abs(np.abs(k).sum() - TWO_PI) < 1e-10
        assert np.abs(k).max() <= 2 * math.asin(math.sqrt(2) / n / (2 * r)) + 1e-12
        peaks.append(np.abs(k).max())
    assert all(a > b for a, b in zip(peaks, peaks[1:]))
    assert peaks[-1] < peaks[0] / 4


def test_flat_circle_with_parametric_noise_is_still_exact(flat_grid):
    """In-plane vertex noise changes the polygon but not the flat-disk Gauss–Bonnet total."""
    m = _noisy_grid(flat_grid, 20, z=0.0, xy=0.3, seed=5)
    curve, _ = _circle_crossings(m, (0.5031, 0.4987), 0.3719)
    assert total_geodesic_curvature(curve, signed=True) == pytest.approx(TWO_PI, abs=1e-10)
    assert total_geodesic_curvature(curve) == pytest.approx(TWO_PI, abs=1e-10)


@pytest.mark.parametrize("diagonal", ["same", "alternate"])
def test_flat_closed_dijkstra_curve_turns_by_two_pi(flat_grid, grid_vertex, diagonal):
    n = 10
    m = Mesh(*flat_grid(n, 0.1, diagonal=diagonal))
    ctrl = [grid_vertex(n, i, j) for i, j in [(2, 2), (8, 3), (7, 8), (3, 7)]]  # counter-clockwise
    curve = dijkstra_curve(m, ctrl, closed=True)
    assert total_geodesic_curvature(curve, signed=True) == pytest.approx(TWO_PI, abs=1e-10)
    # a staircase is not convex: the absolute total exceeds 2π
    assert total_geodesic_curvature(curve) >= TWO_PI - 1e-10
    cw = dijkstra_curve(m, ctrl[::-1], closed=True)
    assert total_geodesic_curvature(cw, signed=True) == pytest.approx(-TWO_PI, abs=1e-10)


# ------------------------------------------------------------------------------------------------------------
# (2) sphere: latitude circles satisfy Gauss–Bonnet, Σκ = 2π − cap area / R² = 2π h / R


def _latitude(m, h):
    """Plane-cut latitude at height h, oriented counter-clockwise seen from +z (the cap z > h on its left)."""
    c = plane_cut_curve(m, [0.0, 0.0, h], [0.0, 0.0, 1.0])
    assert c.closed
    P = c.positions
    area = 0.5 * np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1])
    return c if area > 0 else SurfaceCurve(m, c.points[::-1], closed=True)


@pytest.mark.parametrize("h_over_r", [0.3137, -0.4519])
def test_sphere_latitude_gauss_bonnet(icosphere, h_over_r):
    R = 1.7
    h = h_over_r * R
    errors = []
    for level in (2, 3, 4, 5):
        m = Mesh(*icosphere(level, R))
        c = _latitude(m, h)
        total = total_geodesic_curvature(c, signed=True)
        # exact discrete Gauss–Bonnet: the turning equals 2π minus the angle defects of the enclosed cap
        cap = m.V[:, 2] > h
        assert total == pytest.approx(TWO_PI - np.sum(TWO_PI - m.angle_sums[cap]), abs=1e-9)
        # the opposite orientation has the other cap on its left: the sign flips
        rev = SurfaceCurve(m, c.points[::-1], closed=True)
        assert total_geodesic_curvature(rev, signed=True) == pytest.approx(-total, abs=1e-12)
        errors.append(abs(total - TWO_PI * h / R))
    assert errors[-1] < errors[0]
    assert errors[-1] < 0.02 * abs(TWO_PI * h / R)


def test_great_circle_is_nearly_geodesic(icosphere):
    """A plane at distance d from the centre encloses a cap with Σκ = 2π d / R, nearly 0 for d ≈ 0."""
    m = Mesh(*icosphere(4))
    n = np.array([0.1, 0.05, 1.0])
    c = plane_cut_curve(m, [0, 0, 0.0137], n)
    d = 0.0137 * n[2] / np.linalg.norm(n)  # signed distance of the plane from the centre, along n
    assert abs(abs(total_geodesic_curvature(c, signed=True)) - TWO_PI * d) < 0.02


# ------------------------------------------------------------------------------------------------------------
# (3) straight paths on a flat grid have zero curvature


@pytest.mark.parametrize("diagonal", ["same", "alternate"])
def test_straight_row_has_zero_curvature(flat_grid, grid_vertex, diagonal):
    n = 8
    m = Mesh(*flat_grid(n, 0.37, diagonal=diagonal))
    for j in (0, 3):  # a boundary row and an interior row
        c = SurfaceCurve(m, [VP(grid_vertex(n, i, j)) for i in range(n + 1)])
        assert total_geodesic_curvature(c) < 1e-12
        np.testing.assert_allclose(geodesic_curvatures(c), 0.0, atol=1e-12)


def test_straight_diagonal_has_zero_curvature(flat_grid, grid_vertex):
    n = 8
    m = Mesh(*flat_grid(n, 0.37, diagonal="same"))
    c = SurfaceCurve(m, [VP(grid_vertex(n, i, i)) for i in range(n + 1)])
    assert total_geodesic_curvature(c) < 1e-12
    # the Dijkstra path between the diagonal's end points is the diagonal itself
    d = dijkstra_curve(m, [grid_vertex(n, 0, 0), grid_vertex(n, n, n)])
    assert d.points == c.points


def test_straight_line_of_edge_points_has_zero_curvature(flat_grid):
    """A line y = 0.37 x + 0.21 crossing vertical, horizontal and diagonal edges: every turn is 0."""
    n = 10
    m = Mesh(*flat_grid(n, 0.1, diagonal="alternate"))
    V = m.V
    pts, t = [], []
    for a, b in m.edges.tolist():
        g = lambda x: x[1] - (0.37 * x[0] + 0.21)  # noqa: E731
        ga, gb = g(V[a]), g(V[b])
        if ga * gb < 0:
            s = ga / (ga - gb)
            pts.append(EP(a, b, s))
            t.append(((1 - s) * V[a] + s * V[b])[0])
    c = SurfaceCurve(m, [pts[i] for i in np.argsort(t)])
    assert len(c) > 10
    assert total_geodesic_curvature(c) < 1e-12


# ------------------------------------------------------------------------------------------------------------
# (4) invariance


def _test_curves(flat_grid, grid_vertex):
    n = 12
    m = _noisy_grid(flat_grid, n, z=0.6, xy=0.2, seed=7)
    open_c = dijkstra_curve(m, [grid_vertex(n, 1, 2), grid_vertex(n, 10, 5), grid_vertex(n, 6, 11)])
    closed_c, _ = _circle_crossings(m, (0.5031, 0.4987), 0.3719)
    return m, [open_c, closed_c]


def test_curvature_is_invariant_under_similarities(flat_grid, grid_vertex, random_rotation):
    m, curves = _test_curves(flat_grid, grid_vertex)
    rng = np.random.default_rng(2024)
    for _ in range(3):
        R = random_rotation(rng)
        t = rng.normal(size=3) * 10
        scale = rng.uniform(0.1, 10)
        m2 = m.transformed(R, t=t, scale=scale)
        for c in curves:
            k1 = geodesic_curvatures(c)
            k2 = geodesic_curvatures(c.with_mesh(m2))
            assert np.abs(k1).max() > 0.05  # non-trivial curves
            np.testing.assert_allclose(k2, k1, atol=1e-10)


def test_orientation_reversal_flips_the_sign(flat_grid, grid_vertex):
    """Reversing every face swaps left and right; a mirror image with the same faces changes nothing, since
    the mirror reverses both the curve's sense of turning and the face normals."""
    m, curves = _test_curves(flat_grid, grid_vertex)
    flipped = Mesh(m.V, m.F[:, ::-1])
    mirrored = m.transformed(np.diag([1.0, -1.0, 1.0]))
    for c in curves:
        k = geodesic_curvatures(c)
        np.testing.assert_allclose(geodesic_curvatures(c.with_mesh(flipped)), -k, atol=1e-10)
        np.testing.assert_allclose(geodesic_curvatures(c.with_mesh(mirrored)), k, atol=1e-10)
        mirrored_flipped = Mesh(mirrored.V, m.F[:, ::-1])
        np.testing.assert_allclose(geodesic_curvatures(c.with_mesh(mirrored_flipped)), -k, atol=1e-10)


def test_curvature_is_invariant_under_reindexing(flat_grid, grid_vertex):
    m, curves = _test_curves(flat_grid, grid_vertex)
    rng = np.random.default_rng(99)
    perm = rng.permutation(m.n_vertices)  # old id -> new id
    V2 = np.empty_like(m.V)
    V2[perm] = m.V
    F2 = perm[m.F][rng.permutation(m.n_faces)]
    F2 = np.roll(F2, 1, axis=1)  # rotate the corners too: same orientation
    m2 = Mesh(V2, F2)

    def remap(p):
        if p.kind == "vertex":
            return VP(perm[p.verts[0]])
        if p.kind == "edge":
            return EP(perm[p.verts[0]], perm[p.verts[1]], p.s)
        raise AssertionError(p.kind)

    for c in curves:
        c2 = SurfaceCurve(m2, [remap(p) for p in c.points], closed=c.closed)
        np.testing.assert_allclose(c2.positions, c.positions, atol=1e-14)
        np.testing.assert_allclose(geodesic_curvatures(c2), geodesic_curvatures(c), atol=1e-10)


# ------------------------------------------------------------------------------------------------------------
# (5) vertex points: side angles, and agreement with the planar formula on a flat vertex


def _ring_points(m, v, rng, count):
    """Random points of the one-ring of v: spokes, points on spokes, on opposite edges and inside faces."""
    ring = m.one_ring(v)
    out = []
    for _ in range(count):
        j = rng.integers(len(ring.faces))
        f = ring.faces[j]
        tri = m.F[f].tolist()
        w1, w2 = ring.spokes[j], ring.spokes[(j + 1) % len(ring.spokes)]
        kind = rng.integers(4)
        if kind == 0:
            out.append(VP(w1))
        elif kind == 1:
            out.append(EP(v, w1, rng.uniform(0.1, 0.9)))
        elif kind == 2:
            out.append(EP(w1, w2, rng.uniform(0.05, 0.95)))
        else:
            bary = rng.dirichlet([2.0, 2.0, 2.0])
            out.append(SurfacePoint.face_point(f, tri, bary))
    return out


def test_vertex_side_angles_sum_to_theta(flat_grid):
    m = _noisy_grid(flat_grid, 8, z=1.2, xy=0.25, seed=3)
    rng = np.random.default_rng(4)
    interior = np.flatnonzero(~m.is_boundary_vertex)
    for v in interior[:15]:
        pts = _ring_points(m, v, rng, 12)
        for prev, nxt in zip(pts[:-1], pts[1:]):
            left, right, theta = vertex_side_angles(m, prev, int(v), nxt)
            assert theta == pytest.approx(m.angle_sums[v], abs=1e-12)
            assert left + right == pytest.approx(theta, abs=1e-12)
            assert -1e-12 <= left <= theta + 1e-12 and -1e-12 <= right <= theta + 1e-12
            # swapping the direction of travel swaps the sides
            l2, r2, _ = vertex_side_angles(m, nxt, int(v), prev)
            if 1e-9 < left < theta - 1e-9:
                assert l2 == pytest.approx(right, abs=1e-12) and r2 == pytest.approx(left, abs=1e-12)


def _planar_turn(P, X, Q, normal):
    d1, d2 = X - P, Q - X
    return math.atan2(normal @ np.cross(d1, d2), d1 @ d2)


def test_flat_vertex_formula_equals_planar_turning(flat_grid, grid_vertex, random_rotation):
    n = 6
    V, F = flat_grid(n, 0.5, diagonal="alternate")
    rng = np.random.default_rng(8)
    V = V.copy()
    inner = (V[:, 0] > 0) & (V[:, 0] < 3) & (V[:, 1] > 0) & (V[:, 1] < 3)
    V[inner, :2] += rng.uniform(-0.1, 0.1, (int(inner.sum()), 2))  # stays planar
    R = random_rotation(rng)
    m = Mesh(V @ R.T, F)  # a tilted plane: the normal is R e_z
    normal = R @ [0.0, 0.0, 1.0]
    for v in [grid_vertex(n, i, j) for i in (2, 3) for j in (2, 4)]:
        pts = _ring_points(m, v, rng, 16)
        for prev, nxt in zip(pts[:-1], pts[1:]):
            if prev == nxt:
                continue
            X = m.V[v]
            P, Q = prev.position(m.V), nxt.position(m.V)
            expected = _planar_turn(P, X, Q, normal)
            got = geodesic_curvature(m, prev, VP(v), nxt)
            if abs(abs(expected) - np.pi) < 1e-9:  # going straight back: ±π is the same turn
                assert abs(got) == pytest.approx(np.pi, abs=1e-9)
            else:
                assert got == pytest.approx(expected, abs=1e-10)


def test_vertex_curvature_matches_face_walk_oracle(flat_grid, icosphere):
    rng = np.random.default_rng(12)
    meshes = [_noisy_grid(flat_grid, 6, z=1.5, seed=9), Mesh(*icosphere(1))]
    for m in meshes:
        for v in np.flatnonzero(~m.is_boundary_vertex)[:10]:
            spokes = m.one_ring(v).spokes
            for _ in range(5):
                wp, wn = rng.choice(spokes, size=2, replace=False)
                got = geodesic_curvature(m, VP(wp), VP(v), VP(wn))
                assert got == pytest.approx(_oracle_vertex_curvature(m, int(wp), int(v), int(wn)), abs=1e-10)


def test_icosahedron_vertex_curvature(icosahedron):
    """θ = 5π/3 at every vertex. Through spokes two faces apart on the left, κ = (6/5)(5π/6 − 2π/3) = π/5."""
    m = Mesh(*icosahedron())
    ring = m.one_ring(0)
    w = ring.spokes
    # left side = counter-clockwise sweep from the outgoing spoke w[0] to the incoming spoke w[2]: two faces
    assert geodesic_curvature(m, VP(w[2]), VP(0), VP(w[0])) == pytest.approx(np.pi / 5, abs=1e-12)
    assert geodesic_curvature(m, VP(w[0]), VP(0), VP(w[2])) == pytest.approx(-np.pi / 5, abs=1e-12)


# ------------------------------------------------------------------------------------------------------------
# (6) edge points: the kernel's unfolding agrees with an explicit Rodrigues rotation


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_edge_curvature_matches_rodrigues_oracle(flat_grid, seed):
    m = _noisy_grid(flat_grid, 7, z=2.0, xy=0.3, seed=seed)
    rng = np.random.default_rng(100 + seed)
    interior_edges = np.flatnonzero(~m.is_boundary_edge)
    n_checked = 0
    for e in rng.choice(interior_edges, size=40, replace=False):
        a, b = m.edges[e].tolist()
        f0, f1 = m.edge_faces[e].tolist()
        p = EP(a, b, rng.uniform(0.05, 0.95))
        for fp, fq in ((f0, f1), (f1, f0)):
            prev = _random_point_in_face(m, fp, rng, not_on_edge=(a, b))
            nxt = _random_point_in_face(m, fq, rng, not_on_edge=(a, b))
            got = geodesic_curvature(m, prev, p, nxt)
            assert got == pytest.approx(_oracle_edge_turning(m, prev, p, nxt, fp, fq), abs=1e-10)
            n_checked += 1
    assert n_checked == 80
    # the meshes are genuinely bent: dihedral angles are far from flat somewhere
    dots = np.einsum("ij,ij->i", m.face_normals[m.edge_faces[interior_edges, 0]],
                     m.face_normals[m.edge_faces[interior_edges, 1]])  # fmt: skip
    assert dots.min() < 0.9


def test_face_point_curvature_is_planar_turning(flat_grid):
    m = _noisy_grid(flat_grid, 5, z=1.0, seed=4)
    rng = np.random.default_rng(5)
    for f in range(0, m.n_faces, 3):
        tri = m.F[f].tolist()
        p = SurfacePoint.face_point(f, tri, rng.dirichlet([3.0, 3.0, 3.0]))
        prev = EP(tri[0], tri[1], rng.uniform(0.1, 0.9))
        nxt = EP(tri[1], tri[2], rng.uniform(0.1, 0.9))
        expected = _planar_turn(prev.position(m.V), p.position(m.V), nxt.position(m.V), m.face_normals[f])
        assert geodesic_curvature(m, prev, p, nxt) == pytest.approx(expected, abs=1e-12)


# ------------------------------------------------------------------------------------------------------------
# (7) right-angle turns and the sign


@pytest.mark.parametrize("diagonal", ["same", "alternate"])
def test_right_angle_turn_at_flat_vertex(flat_grid, grid_vertex, diagonal):
    n = 4
    m = Mesh(*flat_grid(n, 1.0, diagonal=diagonal))
    g = lambda i, j: VP(grid_vertex(n, i, j))  # noqa: E731
    left = SurfaceCurve(m, [g(1, 2), g(2, 2), g(2, 3)])  # east, then north: counter-clockwise from +z
    right = SurfaceCurve(m, [g(1, 2), g(2, 2), g(2, 1)])  # east, then south
    assert geodesic_curvatures(left)[1] == pytest.approx(np.pi / 2, abs=1e-12)
    assert geodesic_curvatures(right)[1] == pytest.approx(-np.pi / 2, abs=1e-12)
    assert total_geodesic_curvature(left) == pytest.approx(np.pi / 2, abs=1e-12)
    # end points of open curves carry no curvature
    k = geodesic_curvatures(left)
    assert k[0] == 0.0 and k[-1] == 0.0


def test_left_turn_at_an_edge_point(flat_grid):
    """The spec's example: P = (−1, 0), X = 0, Q = (1, 1) is a left turn of 45°."""
    m = Mesh(*flat_grid(2, 1.0, diagonal="same"))
    # edge (1, 4) is the segment x = 1, 0 <= y <= 1 between faces (0, 1, 4) and (1, 5, 4)
    X = EP(1, 4, 0.5)  # (1, 0.5)
    prev = EP(0, 4, 0.5)  # (0.5, 0.5) on the diagonal of face (0, 1, 4): heading east
    nxt = EP(4, 5, 0.5)  # (1.5, 1.0) in face (1, 5, 4): heading north-east
    assert geodesic_curvature(m, prev, X, nxt) == pytest.approx(np.pi / 4, abs=1e-12)
    assert geodesic_curvature(m, nxt, X, prev) == pytest.approx(-np.pi / 4, abs=1e-12)


def test_boundary_corner_and_boundary_row(flat_grid, grid_vertex):
    n = 3
    m = Mesh(*flat_grid(n, 1.0))
    g = lambda i, j: VP(grid_vertex(n, i, j))  # noqa: E731
    c = SurfaceCurve(m, [g(0, 0), g(1, 0), g(2, 0), g(3, 0), g(3, 1), g(3, 2)])
    k = geodesic_curvatures(c)
    np.testing.assert_allclose(k[[1, 2, 4]], 0.0, atol=1e-12)  # straight along the boundary (θ := 2π there)
    assert k[3] == pytest.approx(np.pi / 2, abs=1e-12)  # counter-clockwise round the corner
