"""meshlines.curve_cleanup: zero-width hairpins and sub-tolerance segments on hand-made curves, and the
invariants of the clean-up on random retracing walks."""

import math

import numpy as np
import pytest

from meshlines import CurveError, Mesh, SurfaceCurve, SurfacePoint, total_geodesic_curvature
from meshlines.curve_cleanup import (
    clean_curve,
    clean_points,
    find_hairpins,
    sharp_points,
    short_segments,
)
from meshlines.testing import grid, height_field

V_, E_ = SurfacePoint.vertex, SurfacePoint.edge


@pytest.fixture(scope="module")
def plane():
    V, F = grid(6)  # 7 x 7 vertices, vertex r * 7 + c at (c, r)
    return Mesh(V, F)


def vid(r, c):
    return r * 7 + c


def curve(mesh, pts, closed=False):
    return SurfaceCurve(mesh, [V_(p) if isinstance(p, int) else p for p in pts], closed=closed)


def test_a_retraced_spur_is_pruned_to_its_base(plane):
    row = [vid(0, c) for c in range(5)]
    spur = row[:3] + [vid(1, 2), vid(2, 2), vid(1, 2)] + row[2:]
    c = curve(plane, spur)
    assert math.isclose(total_geodesic_curvature(c), 2 * math.pi)  # π at the tip, two right angles
    assert find_hairpins(c).tolist() == [4]
    out, rep = clean_curve(c)
    assert [p.verts[0] for p in out] == row
    assert rep.n_hairpins == 2 and rep.hairpins == (4, 3)  # the tip, then the spur's inner point
    np.testing.assert_array_equal(rep.hairpin_positions, plane.V[[vid(2, 2), vid(1, 2)]])
    assert total_geodesic_curvature(out) == 0.0
    assert out.length == pytest.approx(4.0) and c.length == pytest.approx(8.0)
    assert rep.index == (0, 1, 2, 7, 8)


def test_back_and_forth_along_one_edge(plane):
    a, b = vid(0, 0), vid(0, 1)  # the boundary edge (0, 1) of face (0, 1, 8)
    pts = [V_(a), E_(a, b, 0.7), E_(a, b, 0.3), V_(vid(1, 1)), V_(vid(1, 2))]
    c = curve(plane, pts)
    assert find_hairpins(c).tolist() == [1]
    out, rep = clean_curve(c)
    assert list(out.points) == [pts[0], pts[2], pts[3], pts[4]]
    assert rep.hairpins == (1,) and rep.n_short == 0
    # a, tip, a: the tip and one copy of a go
    pts = [V_(vid(1, 1)), V_(a), E_(a, b, 0.5), V_(a), V_(vid(1, 0))]
    out, rep = clean_curve(curve(plane, pts))
    assert [p.verts[0] for p in out] == [vid(1, 1), a, vid(1, 0)]
    assert rep.hairpins == (2,) and len(rep.duplicates) == 1


def test_a_closed_loop_keeps_its_cell_and_a_pure_retrace_collapses(plane):
    cell = [vid(2, 2), vid(2, 3), vid(3, 3), vid(3, 2)]
    spur = cell[:2] + [vid(2, 4), vid(2, 5), vid(2, 4)] + cell[1:]
    out, rep = clean_curve(curve(plane, spur, closed=True))
    assert out.closed and [p.verts[0] for p in out] == cell and rep.n_hairpins == 2
    # a spur through the closing point of the loop is found as well (indices are cyclic)
    spur = [vid(2, 1)] + cell + [vid(2, 2)]
    out, rep = clean_curve(curve(plane, spur, closed=True))
    assert sorted(p.verts[0] for p in out) == sorted(cell) and rep.n_hairpins >= 1
    with pytest.raises(CurveError, match="collapsed"):
        clean_curve(curve(plane, [vid(1, 1), vid(1, 2), vid(1, 3), vid(1, 2)], closed=True))


def test_sub_tolerance_segments_are_merged(plane):
    d0, d1 = vid(0, 0), vid(1, 1)  # the diagonal of the first cell, faces (0, 1, 8) and (0, 8, 7)
    pts = [V_(vid(1, 0)), E_(d0, d1, 0.5), E_(d0, d1, 0.5 + 1e-13), V_(vid(0, 1))]
    c = curve(plane, pts)
    assert short_segments(c).tolist() == [1]
    out, rep = clean_curve(c)
    assert len(out) == 3 and rep.n_short == 1 and out.points[0] == pts[0] and out.points[-1] == pts[-1]
    # two points within 1e-13 of vertex (1, 1) on different edges: neither can go alone, both snap onto it
    v = vid(1, 1)
    p = E_(vid(0, 1), v, 1 - 1e-13)
    q = E_(v, vid(1, 2), 1e-13)
    out, rep = clean_curve(curve(plane, [V_(vid(0, 0)), p, q, V_(vid(2, 2))]))
    assert [x.verts[0] for x in out] == [vid(0, 0), v, vid(2, 2)]
    assert sorted(rep.snapped) == [1, 2]
    # an open curve's end points stay, even with a short first segment
    pts = [V_(d0), E_(d0, d1, 1e-12), E_(d0, d1, 0.5), V_(vid(1, 0))]
    out, rep = clean_curve(curve(plane, pts))
    assert out.points[0] == pts[0] and out.points[-1] == pts[-1] and len(out) == 3


def test_protected_points_are_kept_and_reported(plane):
    spur = [vid(0, 0), vid(0, 1), vid(1, 1), vid(0, 1), vid(0, 2)]
    out, rep = clean_curve(curve(plane, spur), protected=[2])
    assert len(out) == 5 and rep.kept == (2,) and rep.n_hairpins == 0
    with pytest.raises(ValueError, match="^protected"):
        clean_curve(curve(plane, spur), protected=[9])
    with pytest.raises(ValueError, match="^angle_tol"):
        clean_curve(curve(plane, spur), angle_tol=2.0)
    with pytest.raises(TypeError, match="^curve"):
        clean_curve(spur)


def test_a_clean_curve_is_returned_unchanged(plane):
    c = curve(plane, [vid(0, 0), vid(1, 1), vid(2, 2), vid(2, 3)])
    out, rep = clean_curve(c)
    assert out is c and not rep.changed and rep.as_dict()["n_removed"] == 0
    assert sharp_points(c).size == 0


def test_a_spur_across_a_fold_is_found_in_3d():
    # the plane folded by 90 degrees along x = 3: the spur crosses the fold and comes back
    V, F = grid(6)
    V[:, 2] = np.maximum(V[:, 0] - 3.0, 0.0)
    V[:, 0] = np.minimum(V[:, 0], 3.0)
    m = Mesh(V, F)
    path = [vid(3, 1), vid(3, 2), vid(3, 3), vid(3, 4), vid(3, 5), vid(3, 4), vid(3, 3), vid(4, 3)]
    c = curve(m, path)
    assert sharp_points(c).tolist() == [4]  # |κ| = π at the tip, the fold does not hide it
    out, rep = clean_curve(c)
    assert [p.verts[0] for p in out] == [vid(3, 1), vid(3, 2), vid(3, 3), vid(4, 3)] and rep.n_hairpins == 2


def _random_retracing_walk(mesh, rng, n_steps):
    """A random edge walk that now and then runs back along its last few steps (retraced spurs)."""
    nbrs = [np.flatnonzero(mesh.vertex_adjacency[v].toarray().ravel()) for v in range(mesh.n_vertices)]
    path = [int(rng.integers(mesh.n_vertices))]
    while len(path) < n_steps:
        if len(path) > 4 and rng.random() < 0.15:
            k = int(rng.integers(1, 4))
            path += path[-k - 1 : -1][::-1]
        else:
            path.append(int(rng.choice(nbrs[path[-1]])))
        while len(path) > 1 and path[-1] == path[-2]:
            path.pop()
    return path


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("surface", ["plane", "height_field"])
def test_invariants_on_random_retracing_walks(seed, surface):
    if surface == "plane":
        V, F = grid(8, alternate=True)
        mesh = Mesh(V, F)
    else:
        mesh, _ = height_field(n=10, seed=seed)
    rng = np.random.default_rng(seed)
    path = _random_retracing_walk(mesh, rng, 40)
    c = SurfaceCurve(mesh, [V_(v) for v in path])
    out, rep = clean_curve(c)  # a valid SurfaceCurve: the constructor checked the adjacency invariant
    assert rep.n_hairpins > 0  # the walk does retrace itself
    assert out.points[0] == c.points[0] and out.points[-1] == c.points[-1]
    assert find_hairpins(out).size == 0 and short_segments(out).size == 0
    # the result is a subsequence of the input (nothing was snapped: vertex points only)
    assert list(rep.index) == sorted(rep.index) and not rep.snapped
    assert all(out.points[k] == c.points[i] for k, i in enumerate(rep.index))
    assert out.length <= c.length + 1e-12
    if surface == "plane":  # in the plane removing a spur a, b, c, b, e cannot add turning (see the module)
        assert total_geodesic_curvature(out) <= total_geodesic_curvature(c) + 1e-9
    again, rep2 = clean_curve(out)
    assert again is out and not rep2.changed  # idempotent
    # the low-level chain interface gives the same points
    pts, rep3 = clean_points(mesh, c.points, closed=False)
    assert pts == list(out.points) and rep3.hairpins == rep.hairpins
