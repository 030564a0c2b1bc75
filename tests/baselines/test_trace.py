"""The private tracing and projection kernels shared by the baselines (``_trace``, ``_project``)."""

from __future__ import annotations

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.baselines._common import resample_polyline
from meshlines.baselines._project import SurfaceProjector, closest_points_on_triangles
from meshlines.baselines._trace import _cross, _row_dots, clean_points, trace_points
from meshlines.geometry import total_geodesic_curvature
from meshlines.surface_curve import point_faces
from meshlines.testing import grid


def sine_curve(mesh, x0=-0.8, x1=0.8, amp=0.3, samples=2001):
    """Edge crossings of the plane curve y = amp sin(pi x), x in [x0, x1], traced on a planar mesh."""
    proj = SurfaceProjector(mesh.V, mesh.F)
    xs = np.linspace(x0, x1, samples)
    P = np.c_[xs, amp * np.sin(np.pi * xs), np.zeros_like(xs)]
    pts, pos = proj.locate(P)
    chain, stats = trace_points(mesh, pts, pos, normal=(0, 0, 1), locate=proj.locate)
    return SurfaceCurve(mesh, clean_points(mesh, chain)), xs, P, stats


def test_closest_point_oracle_matches_aabb_tree():
    rng = np.random.default_rng(3)
    V = rng.normal(size=(40, 3))
    F = np.array([t for t in rng.integers(0, 40, (80, 3)) if len(set(t)) == 3])
    proj = SurfaceProjector(V, F)
    X = 2.0 * rng.normal(size=(100, 3))
    P, faces = proj.closest(X)
    for x, p, f in zip(X, P, faces):
        Q, bary = closest_points_on_triangles(x, V[F[:, 0]], V[F[:, 1]], V[F[:, 2]])
        d = np.linalg.norm(Q - x, axis=1)
        assert abs(d.min() - np.linalg.norm(p - x)) < 1e-12
        assert abs(d[f] - d.min()) < 1e-12  # the returned primitive id is the face index
        np.testing.assert_allclose(bary.sum(axis=1), 1.0)
        assert bary.min() >= -1e-12


def test_locate_snaps_to_vertices_and_edges():
    V, F = grid(2)
    proj = SurfaceProjector(V, F)
    pts, pos = proj.locate([[1.0, 1.0, 0.3], [1.5, 0.0, -0.2], [1.25, 0.5, 0.0]])
    assert pts[0] == SurfacePoint.vertex(4)
    assert pts[1].kind == "edge" and set(pts[1].verts) == {1, 2} and abs(pts[1].s - 0.5) < 1e-12
    assert pts[2].kind == "face"
    np.testing.assert_allclose(pos, [[1, 1, 0], [1.5, 0, 0], [1.25, 0.5, 0]], atol=1e-12)


def test_plane_walk_is_the_exact_straight_segment():
    V, F = grid(8, alternate=True)
    m = Mesh(V, F)
    end = 8 * 9 + 5  # vertex (5, 8)
    a, b = SurfacePoint.vertex(0), SurfacePoint.vertex(end)
    chain, stats = trace_points(m, [a, b], [V[0], V[end]], normal=(0, 0, 1))
    c = SurfaceCurve(m, clean_points(m, chain))
    P = c.positions
    d = (V[end] - V[0]) / np.linalg.norm(V[end] - V[0])

    def side(X):  # signed distance of points X from the line through the origin along d (2D cross product)
        return d[0] * X[..., 1] - d[1] * X[..., 0]

    assert np.abs(side(P)).max() < 1e-12  # every crossing lies on the segment
    assert abs(c.length - np.linalg.norm(V[end] - V[0])) < 1e-12
    assert total_geodesic_curvature(c) < 1e-9
    assert stats["fallback"] == 0
    # brute force: the crossings are the edges cut by the open segment plus the vertices on it
    E = m.edges
    s0, s1 = side(V[E[:, 0]]), side(V[E[:, 1]])
    cut = int(np.sum(s0 * s1 < 0))
    on = int(np.sum(np.abs(side(V)) < 1e-12))  # the line meets the square only between (0, 0) and (5, 8)
    assert len(c) == cut + on


def test_traced_sine_has_the_curvature_of_the_sine():
    V, F = grid(40, 0.05, origin=(-1.0, -1.0), alternate=True)
    m = Mesh(V, F)
    c, xs, P, stats = sine_curve(m)
    assert stats["fallback"] == 0
    assert c.kind_counts()["face"] == 0
    turning = np.arctan2(np.diff(P[:, 1]), np.diff(P[:, 0]))
    K_exact = float(np.abs(np.diff(turning)).sum())
    assert abs(total_geodesic_curvature(c) - K_exact) < 0.02 * K_exact
    # every crossing lies on the sine (up to the chord error of the dense sampling)
    Q = c.positions
    assert np.max(np.abs(Q[:, 1] - 0.3 * np.sin(np.pi * Q[:, 0]))) < 1e-5


def test_trace_falls_back_to_the_strip_shortest_path_when_the_walk_cannot_succeed():
    # an L-shaped domain: the straight segment between the two arms leaves the mesh; the fallback is the
    # shortest path inside the domain, (1, 4) -> the reflex corner (2, 2) -> (4, 1), of length 2 sqrt(5)
    V, F = grid(4)
    keep = [f for f in range(len(F)) if not (V[F[f]][:, 0].min() >= 2 and V[F[f]][:, 1].min() >= 2)]
    m = Mesh(V, F[keep])
    a, b = SurfacePoint.vertex(4 * 5 + 1), SurfacePoint.vertex(1 * 5 + 4)  # (1, 4) and (4, 1)
    chain, stats = trace_points(m, [a, b], [V[21], V[9]], normal=(0, 0, 1))
    c = SurfaceCurve(m, clean_points(m, chain))  # valid despite the hole in the way
    assert stats["strip"] == 1 and stats["fallback"] == 0
    assert c.points[0] == a and c.points[-1] == b
    assert SurfacePoint.vertex(2 * 5 + 2) in c.points
    assert c.length == pytest.approx(2 * np.sqrt(5.0), rel=1e-12)


def test_clean_points_removes_redundant_face_points_and_spikes():
    V, F = grid(2)
    m = Mesh(V, F)
    f = 0
    tri = [int(x) for x in F[f]]
    fp = SurfacePoint.face_point(f, tri, (0.2, 0.3, 0.5))
    v0, v1 = SurfacePoint.vertex(tri[0]), SurfacePoint.vertex(tri[1])
    e = SurfacePoint.edge(tri[1], tri[2], 0.5)
    pts = clean_points(m, [v0, fp, e, v1, e, v1, v1])
    assert pts[0] == v0 and pts[-1] == v1
    assert all(p.kind != "face" for p in pts)
    for p, q in zip(pts[:-1], pts[1:]):
        assert p != q and point_faces(m, p) & point_faces(m, q)


@pytest.mark.parametrize("closed", [False, True])
def test_resample_polyline_spacing_and_ends(closed):
    P = np.array([[0, 0, 0], [3, 0, 0], [3, 4, 0]], float)
    X, s = resample_polyline(P, 0.5, closed=closed)
    np.testing.assert_array_equal(X[0], P[0])
    step = np.linalg.norm(np.diff(np.vstack([X, X[:1]]) if closed else X, axis=0), axis=1)
    assert step.max() <= 0.5 + 1e-12
    if not closed:
        np.testing.assert_array_equal(X[-1], P[-1])
        assert len(X) == 15  # length 7 in steps of 0.5


def test_walk_helpers_equal_numpy_to_the_last_bit():
    rng = np.random.default_rng(11)
    for _ in range(2000):
        a = rng.normal(size=3) * 10.0 ** rng.integers(-6, 6)
        b = rng.normal(size=3)
        X = rng.normal(size=(3, 3)) * 10.0 ** rng.integers(-6, 6)
        np.testing.assert_array_equal(_cross(a, b), np.cross(a, b))
        assert _row_dots(X, a) == [float(X[k] @ a) for k in range(3)]
