"""Point location in a planar triangulation (meshlines.baselines._planar) against brute force."""

from __future__ import annotations

import numpy as np
import pytest

from meshlines import Mesh, SurfacePoint
from meshlines.baselines._planar import PlanarLocator
from meshlines.baselines._project import (
    SurfaceProjector,
    barycentric,
    barycentric_rows,
    surface_point_from_barycentric,
    surface_points_from_barycentric,
)
from meshlines.baselines.bspline_lscm import lscm_uv
from meshlines.testing import grid, height_field

# ----------------------------------------------------------------------------------------------------
# brute-force oracles, written independently of the code under test: every triangle is examined


def brute_contains(uv, F, x, tol=0.0):
    """Faces whose closed triangle contains ``x``: the three edge functions of each non-degenerate triangle
    have the sign of its orientation (with slack ``tol`` times the doubled area)."""
    a, b, c = uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]]

    def orient(p, q, r):
        (px, py), (qx, qy), (rx, ry) = (np.moveaxis(np.asarray(z), -1, 0) for z in (p, q, r))
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)

    area = orient(a, b, c)
    s = np.stack([orient(b, c, x), orient(c, a, x), orient(a, b, x)], axis=1) * np.sign(area)[:, None]
    return np.flatnonzero((area != 0) & np.all(s >= -tol * np.abs(area)[:, None], axis=1))


def brute_distance(uv, F, x):
    """Distance from ``x`` to the union of the closed triangles: 0 inside one, else the smallest distance
    to a triangle side (point-segment distance by clamped projection)."""
    if brute_contains(uv, F, x).size:
        return 0.0
    E = np.r_[F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]
    p, q = uv[E[:, 0]], uv[E[:, 1]]
    d = q - p
    L2 = (d * d).sum(axis=1)
    t = np.clip(np.divide(((x - p) * d).sum(axis=1), L2, out=np.zeros(len(p)), where=L2 > 0), 0.0, 1.0)
    return float(np.sqrt((((p + t[:, None] * d) - x) ** 2).sum(axis=1)).min())


def triangle_distance(uv, F, f, x):
    """Distance from ``x`` to triangle ``f`` alone."""
    return brute_distance(uv, F[[f]], x)


# ----------------------------------------------------------------------------------------------------
# test domains


def delaunay_domain(seed=0):
    """A Delaunay triangulation of points whose density varies by two orders of magnitude (several grid
    levels), a few triangles turned clockwise and one degenerate (collinear) triangle appended."""
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(seed)
    P = np.r_[rng.uniform(0, 1, (300, 2)), 0.3 + 0.02 * rng.uniform(0, 1, (200, 2))]
    F = Delaunay(P).simplices.astype(np.int64)
    F[::7] = F[::7, ::-1]  # clockwise triangles
    P = np.r_[P, [[2.0, 2.0], [2.5, 2.5], [3.0, 3.0]]]  # a degenerate triangle far away
    F = np.r_[F, [[len(P) - 3, len(P) - 2, len(P) - 1]]]
    return P, F


def l_domain(n=12):
    """A non-convex (L-shaped) grid domain."""
    V, F = grid(n, 1.0 / n)
    c = V[F].mean(axis=1)
    return V[:, :2], F[~((c[:, 0] > 0.5) & (c[:, 1] > 0.5))]


def lscm_domain():
    mesh, _ = height_field(16, seed=2, noise=0.3)
    loop = mesh.boundary_loops[0]
    uv = lscm_uv(
        mesh.V, mesh.F, np.array([loop[0], loop[len(loop) // 2]]), np.array([[0.0, 0.0], [2.0, 0.0]])
    )
    return uv, np.asarray(mesh.F)


DOMAINS = {"delaunay": delaunay_domain, "l_shape": l_domain, "lscm": lscm_domain}


def queries(uv, F, rng, k=300):
    """Random points in and around the domain, the vertices, points on edges and the edge midpoints."""
    lo, hi = uv[np.unique(F)].min(axis=0), uv[np.unique(F)].max(axis=0)
    pad = 0.3 * (hi - lo)
    E = np.r_[F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]
    e = E[rng.integers(0, len(E), k // 3)]
    t = rng.uniform(0, 1, (len(e), 1))
    return np.r_[
        rng.uniform(lo - pad, hi + pad, (k, 2)),
        uv[np.unique(F)][rng.integers(0, len(np.unique(F)), k // 3)],
        (1 - t) * uv[e[:, 0]] + t * uv[e[:, 1]],
        0.5 * (uv[e[:, 0]] + uv[e[:, 1]]),
        [hi + 10 * pad, lo - 10 * pad],  # far outside
    ]


# ----------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(DOMAINS))
def test_closest_points_match_brute_force(name):
    uv, F = DOMAINS[name]()
    rng = np.random.default_rng(1)
    loc = PlanarLocator(uv, F)
    X = queries(uv, F, rng)
    P, faces = loc.closest(np.c_[X, np.full(len(X), 0.7)])  # z is ignored
    scale = float(np.ptp(uv, axis=0).max())
    assert np.all(P[:, 2] == 0)
    n_in = n_out = 0
    for x, p, f in zip(X, P, faces):
        d_true = brute_distance(uv, F, x)
        d = float(np.linalg.norm(p[:2] - x))
        assert abs(d - d_true) <= 1e-12 * scale, (x, d, d_true)
        # the returned face holds the returned point, and is one of the closest faces
        assert triangle_distance(uv, F, f, p[:2]) <= 1e-12 * scale
        assert abs(triangle_distance(uv, F, f, x) - d_true) <= 1e-12 * scale
        if brute_contains(uv, F, x).size:
            n_in += 1
            assert np.array_equal(p[:2], x)  # a point in the domain is its own closest point
            assert f in brute_contains(uv, F, x)
        else:
            n_out += 1
    assert n_in > 100 and n_out > 50  # both branches are exercised


@pytest.mark.parametrize("name", sorted(DOMAINS))
def test_containing_faces_match_brute_force(name):
    uv, F = DOMAINS[name]()
    rng = np.random.default_rng(2)
    loc = PlanarLocator(uv, F)
    X = queries(uv, F, rng)
    got = loc.containing_faces(X)
    for x, f in zip(X, got):
        strict = brute_contains(uv, F, x, tol=-1e-9)  # well inside a triangle
        loose = brute_contains(uv, F, x, tol=1e-9)
        if strict.size:
            assert f in strict
        elif not loose.size:
            assert f == -1
        elif f >= 0:  # within rounding of an edge or vertex: any containing triangle within the slack
            assert f in loose


def test_degenerate_and_clockwise_triangles():
    uv, F = delaunay_domain()
    loc = PlanarLocator(uv, F)
    # on the degenerate triangle: not contained (it has no interior); its closest point is itself, through a
    # segment of the degenerate triangle, the only triangle there
    P, faces = loc.closest([[2.25, 2.25]])
    assert faces[0] == len(F) - 1 and np.allclose(P[0, :2], [2.25, 2.25], atol=1e-15)
    assert loc.containing_faces([[2.25, 2.25]])[0] == -1
    # the centroids of clockwise triangles are found in them
    cw = np.arange(0, len(F) - 1, 7)
    C = uv[F[cw]].mean(axis=1)
    np.testing.assert_array_equal(loc.containing_faces(C), cw)


def test_overlapping_triangles_prefer_the_deeper_one():
    # two triangles that overlap (as in a folded uv map); x has barycentric coordinates (0.65, 0.2, 0.15) in
    # the first and (0.6, 0.2, 0.2) in the second: the face with the larger smallest coordinate is returned,
    # whatever the face order
    uv = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.1, 0.05], [0.6, 0.05], [0.1, 0.55]])
    x = np.array([0.2, 0.15])
    for F, second in ((np.array([[0, 1, 2], [3, 4, 5]]), 1), (np.array([[3, 4, 5], [0, 1, 2]]), 0)):
        assert set(brute_contains(uv, F, x).tolist()) == {0, 1}
        assert PlanarLocator(uv, F).containing_faces([x])[0] == second


def test_boundary_vertices_only_bound_the_search():
    uv, F = l_domain()
    mesh = Mesh(np.c_[uv, np.zeros(len(uv))], F)
    rng = np.random.default_rng(5)
    X = queries(uv, F, rng)
    a = PlanarLocator(uv, F).closest(X)
    b = PlanarLocator(uv, F, boundary_vertices=np.flatnonzero(mesh.is_boundary_vertex)).closest(X)
    c = PlanarLocator(uv, F, boundary_vertices=[int(F[0, 0])]).closest(X)  # a poor bound: same answers
    unused = np.setdiff1d(np.arange(len(uv)), F)
    assert unused.size  # the L domain drops the vertices of its missing quarter
    d = PlanarLocator(uv, F, boundary_vertices=unused).closest(X)  # ignored: like the default
    for other in (b, c, d):
        np.testing.assert_array_equal(a[0], other[0])
        np.testing.assert_array_equal(a[1], other[1])


def test_locate_agrees_with_the_aabb_tree():
    uv, F = lscm_domain()
    X3 = np.c_[uv, np.zeros(len(uv))]
    proj, loc = SurfaceProjector(X3, F), PlanarLocator(uv, F)
    rng = np.random.default_rng(7)
    X = np.c_[queries(uv, F, rng), np.zeros(len(queries(uv, F, rng)))]
    pa, qa = proj.locate(X)
    pb, qb = loc.locate(X)
    h = float(np.linalg.norm(uv[F[:, 0]] - uv[F[:, 1]], axis=1).mean())
    inside = loc.containing_faces(X) >= 0
    for i, (a, b) in enumerate(zip(pa, pb)):
        if inside[i] and a.kind == "face":  # strictly inside a face: the very same point
            assert a == b
        else:  # on the boundary, an edge or a vertex: the same point up to rounding
            assert np.linalg.norm(qa[i] - qb[i]) <= 1e-12 * h
    np.testing.assert_allclose(qa, qb, rtol=0, atol=1e-12 * h)


# ----------------------------------------------------------------------------------------------------
# the vectorised helpers give the scalar functions' values to the last bit


def test_barycentric_rows_equal_the_scalar_function():
    rng = np.random.default_rng(0)
    n = 2000
    A = rng.normal(size=(n, 3))
    B = A + rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-6, 2, (n, 1))
    C = A + rng.normal(size=(n, 3))
    C[:50] = A[:50] + 2.0 * (B[:50] - A[:50])  # degenerate (collinear) triangles
    P = A + rng.normal(size=(n, 3))
    got = barycentric_rows(P, A, B, C)
    want = np.array([barycentric(P[i], A[i], B[i], C[i]) for i in range(n)])
    np.testing.assert_array_equal(got, want)


def test_surface_points_equal_the_scalar_function():
    rng = np.random.default_rng(0)
    F = np.array([rng.permutation(50)[:3] for _ in range(20)])
    n = 3000
    W = rng.uniform(-0.2, 1.0, (n, 3))
    W[rng.uniform(size=(n, 3)) < 0.3] = 0.0  # exact zeros: edge and vertex points
    W[rng.uniform(size=(n, 3)) < 0.05] = 1e-12  # below the snap tolerance
    W[rng.uniform(size=(n, 3)) < 0.05] = -1e-14
    W[rng.uniform(size=(n, 3)) < 0.05] = 1e-9  # exactly the snap tolerance (kept)
    W[:20] = 0.0  # all zero
    W[20:400, 2] = 1e-17  # a third weight that rounds 1 - w0 - w1 below zero for some rows (snap=0 below)
    faces = rng.integers(0, len(F), n)
    for snap in (1e-9, 0.1, 0.0):
        got = surface_points_from_barycentric(F, faces, W, snap=snap)
        want = [surface_point_from_barycentric(F, f, w, snap=snap) for f, w in zip(faces, W)]
        assert got == want
        assert {p.kind for p in got} == {"vertex", "edge", "face"}
        assert all(isinstance(p, SurfacePoint) for p in got)
    # the recursion branch of the scalar version was taken
    w = W[20:400] / W[20:400].sum(axis=1)[:, None]
    assert np.any(1.0 - w[:, 0] - w[:, 1] < 0)


def test_surface_points_reject_what_the_scalar_function_rejects():
    F = np.array([[0, 1, 2]])
    with pytest.raises(ValueError) as scalar:
        surface_point_from_barycentric(F, 0, [np.nan, 0.5, 0.5])
    with pytest.raises(ValueError) as vector:
        surface_points_from_barycentric(F, [0], [[np.nan, 0.5, 0.5]])
    assert str(scalar.value) == str(vector.value)


def test_batches_give_the_same_answers(monkeypatch):
    import meshlines.baselines._planar as planar

    uv, F = lscm_domain()
    X = queries(uv, F, np.random.default_rng(9))
    loc = PlanarLocator(uv, F)
    whole = loc.containing_faces(X)
    monkeypatch.setattr(planar, "_CHUNK", 7)
    np.testing.assert_array_equal(loc.containing_faces(X), whole)
    assert (whole >= 0).any() and (whole < 0).any()
