"""Tests of the initial curves: Dijkstra through control vertices, snapped polylines and plane cuts."""

from __future__ import annotations

import numpy as np
import pytest

from meshlines import CurveError, Mesh, SurfaceCurve
from meshlines.initial_curves import dijkstra_curve, dijkstra_path, plane_cut_curve, snap_polyline

igl = pytest.importorskip("igl")


def _igl_distance(m, a, b):
    """Shortest edge-path length from libigl's Dijkstra (Euclidean edge weights), an independent reference."""
    VV = igl.adjacency_list(np.asarray(m.F))
    d, _ = igl.dijkstra(np.asarray(m.V), VV, int(a), {int(b)})
    return float(d[b])


def _vertex_ids(curve):
    assert all(p.kind == "vertex" for p in curve.points)
    return [p.verts[0] for p in curve.points]


def _assert_edge_path(m, ids, closed):
    pairs = list(zip(ids[:-1], ids[1:])) + ([(ids[-1], ids[0])] if closed else [])
    for a, b in pairs:
        assert m.edge_id(a, b) >= 0, (a, b)


@pytest.fixture
def bumpy(flat_grid):
    """A 12 x 12 grid with seeded height and in-plane noise: shortest paths are not trivial staircases."""
    V, F = flat_grid(12, 1.0 / 12, diagonal="alternate")
    rng = np.random.default_rng(21)
    V = V.copy()
    V[:, 2] = 0.05 * rng.standard_normal(len(V))
    V[:, :2] += 0.02 * rng.uniform(-1, 1, (len(V), 2))
    return Mesh(V, F)


# ------------------------------------------------------------------------------------------------------------
# Dijkstra curves


@pytest.mark.parametrize("closed", [False, True])
def test_dijkstra_curve_is_concatenated_shortest_paths(bumpy, closed):
    ctrl = [14, 100, 150, 60]
    c = dijkstra_curve(bumpy, ctrl, closed=closed, hairpins="keep")  # the raw joined path
    ids = _vertex_ids(c)
    _assert_edge_path(bumpy, ids, closed)
    assert c.closed is closed
    legs = list(zip(ctrl[:-1], ctrl[1:])) + ([(ctrl[-1], ctrl[0])] if closed else [])
    expected = sum(_igl_distance(bumpy, a, b) for a, b in legs)
    assert c.length == pytest.approx(expected, rel=1e-12)
    # the control vertices appear in order, and junctions are not repeated
    pos = [ids.index(v) for v in ctrl]
    assert pos == sorted(pos) and pos[0] == 0
    assert all(p != q for p, q in zip(ids, ids[1:]))
    if not closed:
        assert ids[-1] == ctrl[-1]
    else:
        assert ids[-1] != ids[0]


def test_dijkstra_path_is_shortest_on_a_sphere(icosphere):
    m = Mesh(*icosphere(3, 2.0))
    rng = np.random.default_rng(0)
    for a, b in rng.integers(0, m.n_vertices, size=(5, 2)):
        if a == b:
            continue
        path = dijkstra_path(m, a, b)
        assert path[0] == a and path[-1] == b
        _assert_edge_path(m, path, False)
        length = np.linalg.norm(np.diff(m.V[path], axis=0), axis=1).sum()
        assert length == pytest.approx(_igl_distance(m, a, b), rel=1e-12)
        # an edge path is never shorter than the great-circle distance
        angle = np.arccos(np.clip(m.V[a] @ m.V[b] / 4.0, -1, 1))
        assert length >= 2.0 * angle * (1 - 1e-12) - 1e-12


def test_dijkstra_straight_row_on_a_flat_grid(flat_grid, grid_vertex):
    n = 6
    m = Mesh(*flat_grid(n, 0.5))
    c = dijkstra_curve(m, [grid_vertex(n, 0, 2), grid_vertex(n, 6, 2)])
    assert _vertex_ids(c) == [grid_vertex(n, i, 2) for i in range(7)]
    assert c.length == pytest.approx(3.0)


def test_dijkstra_same_vertex_path():
    m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert dijkstra_path(m, 1, 1) == [1]


def test_control_vertices_on_different_components(flat_grid):
    V, F = flat_grid(2)
    m = Mesh(np.vstack([V, V + [10.0, 0, 0]]), np.vstack([F, F + len(V)]))
    with pytest.raises(ValueError, match="different connected components"):
        dijkstra_curve(m, [0, 4, len(V) + 4])
    with pytest.raises(ValueError, match="components"):
        dijkstra_path(m, 8, len(V))


@pytest.mark.parametrize(
    ("ctrl", "closed", "pattern"),
    [
        ([3], False, r"control_vertices: need at least 2 vertices, got 1"),
        ([], False, r"need at least 2 vertices, got 0"),
        ([0, 8], True, r"need at least 3 vertices, got 2"),
        ([0, 9], False, r"control_vertices\[1\]: vertex 9 out of range \[0, 9\)"),
        ([-1, 4], False, r"control_vertices\[0\]: must be >= 0"),
        ([0, 4, 4, 8], False, r"same vertex 4"),
        ([0, 1], False, r"joined path has only 2 points"),
    ],
)
def test_dijkstra_curve_bad_input(flat_grid, ctrl, closed, pattern):
    m = Mesh(*flat_grid(2))
    with pytest.raises(ValueError, match=pattern):
        dijkstra_curve(m, ctrl, closed=closed)


def test_dijkstra_curve_refuses_unreferenced_and_non_integer(flat_grid):
    V, F = flat_grid(2)
    m = Mesh(np.vstack([V, [[5.0, 5.0, 5.0]]]), F)
    with pytest.raises(ValueError, match="belongs to no face"):
        dijkstra_curve(m, [0, 9])
    with pytest.raises(TypeError, match="source: expected an integer"):
        dijkstra_path(m, 0.5, 4)
    # non-integral ids are refused, not truncated (1.5 must not become vertex 1); integral floats are fine
    with pytest.raises(TypeError, match=r"control_vertices\[1\]: expected an integer, got float 1.5"):
        dijkstra_curve(m, [0, 1.5, 8])
    with pytest.raises(TypeError, match=r"control_vertices\[0\]: expected an integer"):
        dijkstra_curve(m, ["0", "8"])
    assert dijkstra_curve(m, np.array([0.0, 8.0])).points == dijkstra_curve(m, [0, 8]).points


# ------------------------------------------------------------------------------------------------------------
# snapped polylines


def test_snap_polyline_hits_nearest_vertices(bumpy):
    targets = [14, 100, 150]
    P = bumpy.V[targets] + 1e-3  # slightly off the vertices
    c = snap_polyline(bumpy, P)
    assert c.points == dijkstra_curve(bumpy, targets).points
    # repeated samples near one vertex collapse into one control vertex
    dense = np.repeat(P, 3, axis=0) + 1e-4 * np.arange(9)[:, None]
    assert snap_polyline(bumpy, dense).points == c.points


def test_snap_polyline_closed_drops_repeated_end(bumpy):
    targets = [14, 100, 150]
    P = bumpy.V[targets + [14]]
    c = snap_polyline(bumpy, P, closed=True)
    assert c.closed
    assert c.points == dijkstra_curve(bumpy, targets, closed=True).points


def test_snap_polyline_ignores_unreferenced_vertices(flat_grid):
    V, F = flat_grid(3)
    V = np.vstack([V, [[1.5, 0.0, 0.0]]])  # a stray vertex right next to the first sample
    m = Mesh(V, F)
    c = snap_polyline(m, [[1.45, 0.0, 0.0], [1.0, 3.0, 0.0]])
    assert m.n_vertices - 1 not in _vertex_ids(c)


@pytest.mark.parametrize(
    "P", [np.zeros((1, 3)), np.zeros((4, 2)), np.array([[0, 0, 0], [np.nan, 0, 0]])], ids=["one", "2d", "nan"]
)
def test_snap_polyline_bad_input(flat_grid, P):
    m = Mesh(*flat_grid(2))
    with pytest.raises(ValueError, match="polyline"):
        snap_polyline(m, P)


# ------------------------------------------------------------------------------------------------------------
# plane cuts


def _check_plane_cut(m, c, o, n):
    n = np.asarray(n, float) / np.linalg.norm(n)
    P = c.positions
    assert np.max(np.abs((P - o) @ n)) < 1e-9  # on the plane
    for p in c.points:  # on mesh edges (or vertices), exactly
        assert p.kind in ("edge", "vertex")
        if p.kind == "edge":
            assert m.edge_id(*p.verts) >= 0
            da, db = (m.V[list(p.verts)] - o) @ n
            assert da * db < 0  # the edge really crosses the plane
    SurfaceCurve(m, c.points, closed=c.closed)  # the adjacency invariant holds


@pytest.mark.parametrize(
    ("o", "n"),
    [([0, 0, 0.3137], [0, 0, 1]), ([0.1, -0.2, 0.05], [0.3, 0.2, 1.0]), ([0, 0, 0], [1, 0, 0])],
)
def test_plane_cut_on_sphere_is_closed_and_on_plane(icosphere, o, n):
    m = Mesh(*icosphere(3))
    c = plane_cut_curve(m, o, n)
    assert c.closed
    _check_plane_cut(m, c, np.asarray(o, float), n)
    # the cut of the unit sphere is a circle of radius sqrt(1 - d²), d the distance of the plane from 0
    d = abs(np.asarray(o, float) @ (np.asarray(n, float) / np.linalg.norm(n)))
    circ = 2 * np.pi * np.sqrt(1 - d * d)
    assert c.length == pytest.approx(circ, rel=0.01)
    assert c.length < circ  # an inscribed polygon of a slightly smaller (polyhedral) circle


def test_plane_cut_normal_need_not_be_unit(icosphere):
    m = Mesh(*icosphere(2))
    a = plane_cut_curve(m, [0, 0, 0.2], [0, 0, 1])
    b = plane_cut_curve(m, [0, 0, 0.2], [0, 0, 7.5])
    assert set(a.points) == set(b.points)


def test_plane_cut_on_grid_is_open(flat_grid):
    n = 6
    m = Mesh(*flat_grid(n))
    o = np.array([2.3, 0, 0])
    c = plane_cut_curve(m, o, [1, 0, 0])
    assert not c.closed
    _check_plane_cut(m, c, o, [1, 0, 0])
    # x = 2.3 crosses n + 1 horizontal edges and n diagonals of the column of cells
    assert len(c) == 2 * n + 1
    assert c.length == pytest.approx(n)


def test_plane_cut_through_vertices_gives_vertex_points(flat_grid, grid_vertex):
    n = 6
    m = Mesh(*flat_grid(n, diagonal="same"))
    c = plane_cut_curve(m, [0, 0, 0], [1, -1, 0])  # the main diagonal, an edge path
    assert sorted(_vertex_ids(c)) == sorted(grid_vertex(n, i, i) for i in range(n + 1))


def test_plane_cut_seed_selects_the_loop(torus):
    m = Mesh(*torus(32, 12, 2.0, 0.7))
    o, n = [0, 0, 0.01], [0, 0, 1]
    inner = plane_cut_curve(m, o, n, seed=[1.0, 0.0, 0.0])
    outer = plane_cut_curve(m, o, n, seed=[3.0, 0.0, 0.0])
    default = plane_cut_curve(m, o, n)
    for c in (inner, outer):
        assert c.closed
        _check_plane_cut(m, c, np.asarray(o, float), n)
    r_in = np.linalg.norm(inner.positions[:, :2], axis=1)
    r_out = np.linalg.norm(outer.positions[:, :2], axis=1)
    assert r_in.max() < 1.4 < 2.6 < r_out.min()
    assert set(default.points) == set(outer.points)  # default: the longest polyline


def test_plane_cut_component_selects_the_part(icosphere):
    V, F = icosphere(2)
    big, small = V * 2.0, V * 0.5 + [5.0, 0.0, 0.0]
    m = Mesh(np.vstack([big, small]), np.vstack([F, F + len(V)]))
    o, n = [0, 0, 0.1], [0, 0, 1]
    first = plane_cut_curve(m, o, n, component=0)
    second = plane_cut_curve(m, o, n, component=1)
    assert set(plane_cut_curve(m, o, n).points) == set(first.points)  # the longest loop, on the big sphere
    assert np.all(m.components[[p.verts[0] for p in second.points]] == 1)
    assert np.all(np.linalg.norm(second.positions - [5.0, 0, 0], axis=1) < 0.51)
    _check_plane_cut(m, second, np.asarray(o, float), n)
    with pytest.raises(ValueError, match="component: must be <= 1"):
        plane_cut_curve(m, o, n, component=2)
    with pytest.raises(ValueError, match="does not intersect component 1"):
        plane_cut_curve(m, [0, 0, 1.0], n, component=1)


def test_plane_cut_errors(icosphere):
    m = Mesh(*icosphere(1))
    with pytest.raises(ValueError, match="does not intersect"):
        plane_cut_curve(m, [0, 0, 5.0], [0, 0, 1])
    with pytest.raises(ValueError, match="normal: must be non-zero"):
        plane_cut_curve(m, [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="finite 3-vectors"):
        plane_cut_curve(m, [0, 0], [0, 0, 1])
    with pytest.raises(ValueError, match="finite 3-vectors"):
        plane_cut_curve(m, [0, 0, np.nan], [0, 0, 1])
    with pytest.raises(ValueError, match="seed: expected a finite 3-vector"):
        plane_cut_curve(m, [0, 0, 0], [0, 0, 1], seed=[0, 0])
    assert issubclass(CurveError, ValueError)


# ------------------------------------------------------------------------------------------------------------
# hairpins: legs that retrace the previous one


def test_find_hairpins_depth_and_wrap():
    from meshlines.initial_curves import find_hairpins

    assert find_hairpins([0, 1, 2, 3, 2, 1, 5]) == [(3, 2)]
    assert find_hairpins([0, 1, 2, 3]) == []
    # a closed loop: the tip at index 0 wraps round
    assert find_hairpins([7, 1, 2, 3, 1], closed=True) == [(0, 1)]
    # ends of an open path are never tips
    assert find_hairpins([1, 2, 1]) == [(1, 1)]


def test_retraced_leg_is_pruned_back_to_where_the_legs_part(flat_grid):
    """On a 7 x 7 vertex grid the legs 0 -> 3 and 3 -> 1 run along row 0 and back: the spur
    1 -> 2 -> 3 -> 2 -> 1 is cut back to vertex 1, where the legs part (the pick 3 is off the curve)."""
    from meshlines.initial_curves import HairpinWarning, find_hairpins

    V, F = flat_grid(6, 1.0, diagonal="alternate")
    m = Mesh(V, F)
    raw = dijkstra_curve(m, [0, 3, 1, 43], hairpins="keep")
    ids = _vertex_ids(raw)
    assert ids[:6] == [0, 1, 2, 3, 2, 1] and raw.hairpins["found"] == [(3, 2)]
    with pytest.warns(
        HairpinWarning, match=r"pick 3 \(retraced 2 edge\(s\); the curve now turns at vertex 1"
    ):
        c = dijkstra_curve(m, [0, 3, 1, 43])
    assert find_hairpins(c.points) == []
    assert _vertex_ids(c) == [0] + ids[5:]
    assert c.length == pytest.approx(raw.length - 4.0, rel=1e-12)  # two unit edges out and back
    # the surviving picks are recorded by curve index; the pruned one is reported
    assert [_vertex_ids(c)[k] for k in c.picks] == [0, 1, 43]
    assert c.hairpins["pruned"][0]["pick"] == 3 and c.hairpins["pruned"][0]["depth"] == 2
    with pytest.raises(ValueError, match="hairpins: unknown option"):
        dijkstra_curve(m, [0, 3, 1], hairpins="drop")


def test_picks_survive_json(tmp_path, flat_grid):
    V, F = flat_grid(6, 1.0, diagonal="alternate")
    m = Mesh(V, F)
    c = dijkstra_curve(m, [0, 15, 35])
    assert [_vertex_ids(c)[k] for k in c.picks] == [0, 15, 35]
    back = SurfaceCurve.from_json(m, c.to_json())
    assert back.picks == c.picks


def test_farthest_point_picks_follow_the_rule_and_are_seeded():
    from meshlines.initial_curves import farthest_point_picks

    n = 9
    m = Mesh(*_plane(n))
    # seed -> first pick as numpy draws it; then the far corners of the square grid
    first = int(np.random.default_rng(3).integers(m.n_vertices))
    picks = farthest_point_picks(m, 3, rng=3)
    assert picks[0] == first and len(set(picks)) == 3
    d = [np.linalg.norm(m.V[p] - m.V[picks[0]]) for p in range(m.n_vertices)]
    assert d[picks[1]] == pytest.approx(max(d), rel=0.2)  # graph distance ~ Euclidean on a flat grid
    assert farthest_point_picks(m, 3, rng=3) == picks
    with pytest.raises(ValueError, match="k:"):
        farthest_point_picks(m, 0, rng=3)


def _plane(n):
    xs = np.linspace(0.0, 1.0, n)
    X, Y = np.meshgrid(xs, xs)
    V = np.c_[X.ravel(), Y.ravel(), np.zeros(n * n)]
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            F += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return V, np.array(F)
