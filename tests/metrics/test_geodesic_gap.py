"""The geodesic certificate on analytic cases: planes, a cone vertex, a saddle vertex, edge points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.metrics import geodesic_gap
from meshlines.testing import graph_grid, vertex_curve


def test_straight_row_is_certified_and_a_bend_is_not():
    m = graph_grid(5)  # flat, vertex (i, j) = j * 5 + i
    assert geodesic_gap(vertex_curve(m, [10, 11, 12, 13, 14])).gap == pytest.approx(0.0, abs=1e-12)
    # a right-angle bend at vertex 12: the inner side angle is π/2, so the gap is π/2
    g = geodesic_gap(vertex_curve(m, [10, 11, 12, 17, 22]))
    assert g.gap == pytest.approx(math.pi / 2, rel=1e-12) and g.worst == 2 and not g.certified
    # held, the bend is no violation
    assert geodesic_gap(vertex_curve(m, [10, 11, 12, 17, 22]), fixed=[2]).certified
    assert geodesic_gap(vertex_curve(m, [10, 11, 12, 17, 22]), fixed=np.eye(5, dtype=bool)[2]).certified


def test_edge_point_gap_is_its_turning_angle():
    # two triangles in the plane sharing the edge (1, 2); a path 0 -> edge point -> 3 bent by a known angle
    V = np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [2.0, 0.0, 0.0]])
    m = Mesh(V, [[0, 1, 2], [1, 3, 2]])
    for s in (0.5, 0.25):
        c = SurfaceCurve(m, [SurfacePoint.vertex(0), SurfacePoint.edge(1, 2, s), SurfacePoint.vertex(3)])
        y = -1 + 2 * s
        want = 2 * math.atan2(abs(y), 1.0)  # the turning between (1, y) and (1, -y)
        assert geodesic_gap(c).gap == pytest.approx(want, abs=1e-12)


def _pyramid(h):
    """A square pyramid-like fan round vertex 0 with apex height h (cone vertex: angle sum < 2π)."""
    ring = [(math.cos(a), math.sin(a), 0.0) for a in np.linspace(0, 2 * math.pi, 8, endpoint=False)]
    V = np.array([(0.0, 0.0, h)] + ring)
    F = [[0, 1 + k, 1 + (k + 1) % 8] for k in range(8)]
    return Mesh(V, F)


@pytest.mark.parametrize("h", [0.3, -0.3])
def test_through_a_cone_vertex_the_gap_is_pi_minus_the_smaller_side(h):
    m = _pyramid(h)
    theta = m.one_ring(0).theta
    assert theta < 2 * math.pi
    c = vertex_curve(m, [1, 0, 5])  # opposite ring vertices: both sides θ/2 < π
    assert geodesic_gap(c).gap == pytest.approx(math.pi - theta / 2, rel=1e-9)


def test_through_a_saddle_vertex_is_locally_shortest():
    # a monkey-saddle-like fan: alternating heights make the angle sum exceed 2π
    ring = [
        (math.cos(a), math.sin(a), 0.6 * (-1) ** k)
        for k, a in enumerate(np.linspace(0, 2 * math.pi, 8, endpoint=False))
    ]
    V = np.array([(0.0, 0.0, 0.0)] + ring)
    m = Mesh(V, [[0, 1 + k, 1 + (k + 1) % 8] for k in range(8)])
    theta = m.one_ring(0).theta
    assert theta > 2 * math.pi
    g = geodesic_gap(vertex_curve(m, [1, 0, 5]))  # both sides θ/2 > π
    assert g.certified and g.gap == 0.0


def test_rigid_motion_invariance_and_bad_arguments():
    m = graph_grid(6, height=lambda x, y: 0.3 * x * y)
    c = vertex_curve(m, [7, 8, 15, 16, 23])
    g = geodesic_gap(c)
    rng = np.random.default_rng(0)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = Mesh(m.V @ Q.T + [3.0, -2.0, 1.0], m.F)
    assert geodesic_gap(c.with_mesh(moved)).gap == pytest.approx(g.gap, rel=1e-9)
    with pytest.raises(ValueError, match="fixed: expected point indices"):
        geodesic_gap(c, fixed=[9])
    with pytest.raises(ValueError, match="fixed: a boolean mask"):
        geodesic_gap(c, fixed=[True, False])
    with pytest.raises(ValueError, match="tol:"):
        geodesic_gap(c, tol=-1)
