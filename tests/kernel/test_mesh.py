"""Tests of :class:`meshlines.Mesh`: topology, one-rings, angles, validation, immutability, real meshes."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from meshlines import Mesh, MeshError

# ------------------------------------------------------------------------------------------------------------
# small local helpers


def _shared_dir():
    env = os.environ.get("MESHLINES_SHARED_MESHES")
    p = Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared" / "meshes"
    return p if p.is_dir() else None


SHARED = _shared_dir()
SKIP_SHARED = "../shared/meshes not found: real-mesh tests need the shared test meshes"


def _rotate_to(tri, v):
    """Face ``tri`` rotated cyclically so that it starts at ``v``."""
    tri = [int(x) for x in tri]
    k = tri.index(v)
    return tri[k:] + tri[:k]


def _directed_edges(F):
    return {(int(a), int(b)) for tri in F for a, b in zip(tri, np.roll(tri, -1))}


def _gauss_bonnet_residual(m):
    """Σ_interior (2π − θ) + Σ_boundary (π − θ) − 2πχ, which vanishes on every manifold triangle mesh."""
    ref = m.is_referenced
    th = m.angle_sums
    bdy = m.is_boundary_vertex
    total = np.sum(2 * np.pi - th[ref & ~bdy]) + np.sum(np.pi - th[ref & bdy])
    return total - 2 * np.pi * m.euler_characteristic


def _annulus(n=6):
    """A flat grid with its 2x2 centre cells removed: one outer and one inner boundary loop."""
    k = n + 1
    V = np.array([(i, j, 0.0) for j in range(k) for i in range(k)], dtype=float)
    F = []
    for j in range(n):
        for i in range(n):
            if n // 2 - 1 <= i <= n // 2 and n // 2 - 1 <= j <= n // 2:
                continue
            v00, v10, v01, v11 = j * k + i, j * k + i + 1, (j + 1) * k + i, (j + 1) * k + i + 1
            F += [(v00, v10, v11), (v00, v11, v01)]
    return V, np.asarray(F)


def _signed_area_xy(P):
    x, y = P[:, 0], P[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


# ------------------------------------------------------------------------------------------------------------
# counts, edges, edge-face slots


@pytest.mark.parametrize("n", [1, 3, 7])
@pytest.mark.parametrize("diagonal", ["same", "alternate"])
def test_grid_counts(flat_grid, n, diagonal):
    m = Mesh(*flat_grid(n, 0.5, diagonal=diagonal))
    assert m.n_vertices == (n + 1) ** 2
    assert m.n_faces == 2 * n * n
    assert m.n_edges == 3 * n * n + 2 * n
    assert m.euler_characteristic == 1
    assert m.n_components == 1
    assert m.genus == [0]
    assert len(m.boundary_loops) == 1 and len(m.boundary_loops[0]) == 4 * n
    assert int(m.is_boundary_edge.sum()) == 4 * n


@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_icosphere_counts(icosphere, level):
    m = Mesh(*icosphere(level))
    assert m.n_faces == 20 * 4**level
    assert m.n_edges == 30 * 4**level
    assert m.n_vertices == 10 * 4**level + 2
    assert m.euler_characteristic == 2
    assert m.genus == [0]
    assert m.boundary_loops == []
    assert not m.is_boundary_edge.any()


def test_edges_unique_sorted_and_complete(icosphere):
    V, F = icosphere(2)
    m = Mesh(V, F)
    E = m.edges
    assert np.all(E[:, 0] < E[:, 1])
    keys = E[:, 0] * m.n_vertices + E[:, 1]
    assert np.all(np.diff(keys) > 0)  # sorted and unique
    expected = {tuple(sorted(e)) for e in _directed_edges(F)}
    assert {tuple(e) for e in E.tolist()} == expected


def test_edge_faces_slots_follow_orientation(flat_grid):
    V, F = flat_grid(4, diagonal="alternate")
    m = Mesh(V, F)
    for e, (a, b) in enumerate(m.edges.tolist()):
        f0, f1 = m.edge_faces[e]
        assert f0 >= 0 or f1 >= 0
        if f0 >= 0:  # slot 0 runs a -> b
            assert (a, b) in _directed_edges([F[f0]])
        if f1 >= 0:  # slot 1 runs b -> a
            assert (b, a) in _directed_edges([F[f1]])
        assert (f0 < 0 or f1 < 0) == bool(m.is_boundary_edge[e])


def test_face_edges_and_edge_id(flat_grid):
    V, F = flat_grid(3)
    m = Mesh(V, F)
    for f, tri in enumerate(F):
        for k in range(3):
            a, b = int(tri[k]), int(tri[(k + 1) % 3])
            e = m.face_edges[f, k]
            assert sorted(m.edges[e].tolist()) == sorted([a, b])
            assert m.edge_id(a, b) == e == m.edge_id(b, a)
    # the anti-diagonal of a "same" cell is not an edge; neither are out-of-range or repeated ids
    assert m.edge_id(1, 4) == -1
    assert m.edge_id(0, 0) == -1
    assert m.edge_id(0, 999) == -1
    a = np.array([0, 1, 1, 5])
    b = np.array([1, 0, 4, 6])
    np.testing.assert_array_equal(m.edge_ids(a, b), [m.edge_id(x, y) for x, y in zip(a, b)])


def test_vertex_faces_are_incident(icosphere):
    V, F = icosphere(1)
    m = Mesh(V, F)
    for v in range(m.n_vertices):
        expected = sorted(np.flatnonzero((F == v).any(axis=1)).tolist())
        assert sorted(m.vertex_faces(v).tolist()) == expected


# ------------------------------------------------------------------------------------------------------------
# boundary loops


def test_boundary_loop_follows_face_orientation(flat_grid):
    V, F = flat_grid(5)
    m = Mesh(V, F)
    (loop,) = m.boundary_loops
    de = _directed_edges(F)
    for a, b in zip(loop, loop[1:] + loop[:1]):
        assert (a, b) in de  # the loop runs its edges the way its single face does
    assert _signed_area_xy(V[loop]) == pytest.approx(25.0)  # counter-clockwise seen from +z
    assert set(loop) == set(np.flatnonzero(m.is_boundary_vertex).tolist())


def test_boundary_loops_of_annulus_have_opposite_turning():
    V, F = _annulus(6)
    m = Mesh(V, F)
    loops = m.boundary_loops
    assert len(loops) == 2
    areas = sorted(_signed_area_xy(V[lp]) for lp in loops)
    assert areas == pytest.approx([-4.0, 36.0])  # hole clockwise, outer counter-clockwise
    assert m.genus == [0]
    assert m.euler_characteristic == 0
    de = _directed_edges(F)
    for lp in loops:
        assert all((a, b) in de for a, b in zip(lp, lp[1:] + lp[:1]))


# ------------------------------------------------------------------------------------------------------------
# one-rings and angles


def test_one_ring_order_matches_face_orientation(icosphere):
    V, F = icosphere(2)
    m = Mesh(V, F)
    for v in range(0, m.n_vertices, 7):
        ring = m.one_ring(v)
        assert not ring.boundary
        assert len(ring.spokes) == len(ring.faces) == len(m.vertex_faces(v))
        k = len(ring.spokes)
        for j, f in enumerate(ring.faces):
            # face j is (v, w_j, w_{j+1}) in the stored orientation
            assert _rotate_to(F[f], v) == [v, ring.spokes[j], ring.spokes[(j + 1) % k]]
            # and the corner angle is the one of that corner
            assert ring.angles[j] == pytest.approx(m.corner_angles[f, list(F[f]).index(v)])
        # counter-clockwise seen from outside: consecutive spokes turn positively about the outward normal
        x = V[v]
        for j in range(k):
            u, w = V[ring.spokes[j]] - x, V[ring.spokes[(j + 1) % k]] - x
            assert np.cross(u, w) @ x > 0


def test_one_ring_flat_interior_is_counter_clockwise(flat_grid, grid_vertex):
    for diagonal in ("same", "alternate"):
        n = 4
        V, F = flat_grid(n, diagonal=diagonal)
        m = Mesh(V, F)
        v = grid_vertex(n, 2, 2)
        ring = m.one_ring(v)
        ang = np.array([np.arctan2(*(V[w] - V[v])[[1, 0]]) for w in ring.spokes])
        rel = np.mod(ang - ang[0], 2 * np.pi)
        # the cumulative angles are the polar angles of the spokes measured counter-clockwise
        np.testing.assert_allclose(ring.phi, rel, atol=1e-12)
        assert ring.theta == pytest.approx(2 * np.pi, abs=1e-12)
        assert np.all(np.diff(rel) > 0)


def test_one_ring_boundary_fan_is_open(flat_grid, grid_vertex):
    n = 4
    V, F = flat_grid(n)
    m = Mesh(V, F)
    corner = m.one_ring(grid_vertex(n, 0, 0))
    assert corner.boundary
    assert len(corner.spokes) == len(corner.faces) + 1
    assert corner.theta == pytest.approx(np.pi / 2)
    side = m.one_ring(grid_vertex(n, 2, 0))
    assert side.boundary and side.theta == pytest.approx(np.pi)
    # the open fan starts and ends at boundary spokes
    assert m.is_boundary_vertex[side.spokes[0]] and m.is_boundary_vertex[side.spokes[-1]]
    assert side.phi[-1] == pytest.approx(np.pi)


def test_one_ring_errors(flat_grid):
    V, F = flat_grid(2)
    V = np.vstack([V, [[9.0, 9.0, 9.0]]])  # an unreferenced vertex
    m = Mesh(V, F)
    with pytest.raises(IndexError, match="out of range"):
        m.one_ring(m.n_vertices)
    with pytest.raises(ValueError, match="not referenced"):
        m.one_ring(m.n_vertices - 1)
    with pytest.raises(ValueError, match="not a neighbour|not in tuple"):
        m.one_ring(0).spoke_position(8)


def test_angle_sums_flat_and_icosahedron(flat_grid, grid_vertex, icosahedron):
    n = 5
    m = Mesh(*flat_grid(n, 0.3, diagonal="alternate"))
    interior = [grid_vertex(n, i, j) for i in range(1, n) for j in range(1, n)]
    np.testing.assert_allclose(m.angle_sums[interior], 2 * np.pi, atol=1e-12)
    ico = Mesh(*icosahedron(3.0))
    np.testing.assert_allclose(ico.angle_sums, 5 * np.pi / 3, atol=1e-12)


def test_corner_angles_sum_to_pi(icosphere):
    m = Mesh(*icosphere(2))
    np.testing.assert_allclose(m.corner_angles.sum(axis=1), np.pi, atol=1e-12)


@pytest.mark.parametrize("which", ["icosphere", "uv_sphere", "torus", "grid", "annulus"])
def test_discrete_gauss_bonnet(which, icosphere, uv_sphere, torus, flat_grid):
    """Σ angle defects = 2πχ: 4π on spheres, 0 on a torus, with boundary turning for disks and annuli."""
    V, F = {
        "icosphere": lambda: icosphere(3, 2.5),
        "uv_sphere": lambda: uv_sphere(9, 13),
        "torus": lambda: torus(),
        "grid": lambda: flat_grid(4, diagonal="alternate"),
        "annulus": lambda: _annulus(6),
    }[which]()
    rng = np.random.default_rng(3)
    V = V + 0.01 * rng.standard_normal(V.shape)  # the identity is topological: noise must not matter
    m = Mesh(V, F)
    assert abs(_gauss_bonnet_residual(m)) < 1e-9
    if which in ("icosphere", "uv_sphere"):
        assert np.sum(2 * np.pi - m.angle_sums) == pytest.approx(4 * np.pi, abs=1e-9)


def test_genus_and_components(torus, icosphere, flat_grid):
    assert Mesh(*torus()).genus == [1]
    assert Mesh(*icosphere(1)).genus == [0]
    # a sphere, a torus and a disk in one mesh: three components, genus per component
    parts = [icosphere(1), torus(12, 8), flat_grid(2)]
    Vs, Fs, off = [], [], 0
    for i, (V, F) in enumerate(parts):
        Vs.append(V + [10.0 * i, 0, 0])
        Fs.append(F + off)
        off += len(V)
    m = Mesh(np.vstack(Vs), np.vstack(Fs))
    assert m.n_components == 3
    assert m.genus == [0, 1, 0]
    assert m.euler_characteristic == 2 + 0 + 1
    assert len(m.boundary_loops) == 1


def test_two_disjoint_triangles_have_two_components():
    V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]]
    m = Mesh(V, [[0, 1, 2], [3, 4, 5]])
    assert m.n_components == 2
    np.testing.assert_array_equal(m.components, [0, 0, 0, 1, 1, 1])
    assert m.genus == [0, 0]
    assert len(m.boundary_loops) == 2


def test_unreferenced_vertices_are_allowed_and_ignored(flat_grid):
    V, F = flat_grid(2)
    V = np.vstack([V, [[100.0, 100.0, 100.0]]])
    m = Mesh(V, F)
    assert m.components[-1] == -1
    assert m.n_components == 1
    assert m.euler_characteristic == 1
    s = m.summary()
    assert s["unreferenced_vertices"] == 1
    assert s["bbox_max"] == [2.0, 2.0, 0.0]  # the stray vertex does not count


def test_k_ring_matches_hop_distance(flat_grid, grid_vertex):
    n = 6
    V, F = flat_grid(n, diagonal="alternate")
    m = Mesh(V, F)
    # independent hop distances: breadth-first search over the face list
    nbr = {v: set() for v in range(m.n_vertices)}
    for a, b in _directed_edges(F):
        nbr[a].add(b)
        nbr[b].add(a)
    v0 = grid_vertex(n, 3, 3)
    dist = {v0: 0}
    frontier = [v0]
    while frontier:
        nxt = []
        for u in frontier:
            for w in nbr[u]:
                if w not in dist:
                    dist[w] = dist[u] + 1
                    nxt.append(w)
        frontier = nxt
    for k in range(0, 5):
        assert m.k_ring(v0, k) == sorted(v for v, d in dist.items() if d <= k)
    assert m.k_ring(v0, 1) == sorted(set(m.one_ring(v0).spokes) | {v0})


def test_vertex_normals_on_sphere_are_radial(icosphere):
    V, F = icosphere(3, 1.7)
    m = Mesh(V, F)
    radial = V / np.linalg.norm(V, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(m.vertex_normals, axis=1), 1.0, atol=1e-12)
    assert np.min(np.einsum("ij,ij->i", m.vertex_normals, radial)) > 0.9999
    # face normals point outward too
    centroids = V[F].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", m.face_normals, centroids) > 0)


def test_face_areas_and_summary(flat_grid):
    n, h = 4, 0.25
    m = Mesh(*flat_grid(n, h))
    np.testing.assert_allclose(m.face_areas, h * h / 2)
    s = m.summary()
    assert s["area"] == pytest.approx((n * h) ** 2)
    assert s["edge_length_min"] == pytest.approx(h)
    assert s["edge_length_max"] == pytest.approx(h * np.sqrt(2))
    n_diag = n * n
    n_axis = m.n_edges - n_diag
    mean = (n_axis * h + n_diag * h * np.sqrt(2)) / m.n_edges
    assert s["edge_length_mean"] == pytest.approx(mean)
    assert s["edge_length_std"] == pytest.approx(np.std(m.edge_lengths))
    assert s["bbox_min"] == [0.0, 0.0, 0.0] and s["bbox_max"] == [1.0, 1.0, 0.0]
    assert (s["vertices"], s["faces"], s["edges"]) == (m.n_vertices, m.n_faces, m.n_edges)
    assert s["genus"] == [0] and s["boundary_loops"] == 1 and s["components"] == 1


def test_transformed_is_a_rigid_copy(icosphere, random_rotation):
    V, F = icosphere(2)
    m = Mesh(V, F)
    R = random_rotation(np.random.default_rng(0))
    m2 = m.transformed(R, t=[1.0, -2.0, 3.0], scale=2.0)
    np.testing.assert_allclose(m2.V, 2.0 * V @ R.T + [1.0, -2.0, 3.0])
    np.testing.assert_array_equal(m2.F, m.F)
    np.testing.assert_allclose(m2.angle_sums, m.angle_sums, atol=1e-12)
    np.testing.assert_allclose(m2.edge_lengths, 2 * m.edge_lengths)
    np.testing.assert_allclose(m.V, V)  # original untouched


# ------------------------------------------------------------------------------------------------------------
# immutability and dtype policy


def test_arrays_are_read_only_copies(flat_grid):
    V, F = flat_grid(2)
    m = Mesh(V, F)
    with pytest.raises(ValueError, match="read-only"):
        m.V[0, 0] = 5.0
    with pytest.raises(ValueError, match="read-only"):
        m.F[0, 0] = 1
    with pytest.raises(ValueError, match="read-only"):
        m.edges[0, 0] = 1
    with pytest.raises(AttributeError):
        m.V = V
    before = m.V.copy()
    V[0] = [7.0, 7.0, 7.0]
    F[0] = [0, 0, 0]
    np.testing.assert_array_equal(m.V, before)
    assert m.F[0].tolist() != [0, 0, 0]
    assert m.V.dtype == np.float64 and m.F.dtype == np.int64


def test_dtype_coercion():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
    m = Mesh(V, np.array([[0, 1, 2]], dtype=np.uint8))
    assert m.V.dtype == np.float64 and m.F.dtype == np.int64
    m2 = Mesh(V, np.array([[0.0, 1.0, 2.0]]))  # integral floats are accepted
    assert m2.F.tolist() == [[0, 1, 2]]


# ------------------------------------------------------------------------------------------------------------
# validation: every check fires with a message naming the problem

SQUARE_V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
SQUARE_F = [[0, 1, 3], [0, 3, 2]]


@pytest.mark.parametrize(
    ("V", "F", "exc", "pattern"),
    [
        (np.zeros((4, 2)), SQUARE_F, ValueError, r"mesh\.V: expected shape \(n, 3\), got \(4, 2\)"),
        (np.zeros(12), SQUARE_F, ValueError, r"mesh\.V: expected shape \(n, 3\)"),
        (np.zeros((0, 3)), SQUARE_F, ValueError, r"mesh\.V: mesh has no vertices"),
        ([["a", "b", "c"]], SQUARE_F, TypeError, r"mesh\.V: cannot convert"),
        (SQUARE_V, [[0, 1, 2, 3]], ValueError, r"mesh\.F: expected shape \(m, 3\).*\(1, 4\)"),
        (SQUARE_V, np.zeros((0, 3), dtype=int), ValueError, r"mesh\.F: mesh has no faces"),
        (SQUARE_V, [[0, 1, 2.5]], TypeError, r"mesh\.F: face indices must be integers"),
        (SQUARE_V, [[0, 1, np.nan]], TypeError, r"mesh\.F: face indices must be integers"),
        (SQUARE_V, [["0", "1", "2"]], TypeError, r"mesh\.F: face indices must be integers, got dtype"),
        (SQUARE_V, [[0, 1, 3], [0, 3, 4]], ValueError, r"mesh\.F: indices must lie in \[0, 4\).*faces \[1\]"),
        (SQUARE_V, [[0, 1, -1]], ValueError, r"mesh\.F: indices must lie in \[0, 4\), got range \[-1"),
        (SQUARE_V, [[0, 1, 3], [0, 3, 3]], ValueError, r"mesh\.F: 1 faces repeat a vertex index.*\[1\]"),
    ],
    ids=[
        "V-n2", "V-flat", "V-empty", "V-strings", "F-m4", "F-empty", "F-nonintegral", "F-nan", "F-strings",
        "index-out-of-range", "index-negative", "index-repeated",
    ],
)  # fmt: skip
def test_array_validation_errors(V, F, exc, pattern):
    with pytest.raises(exc, match=pattern):
        Mesh(V, F)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nonfinite_coordinates_are_refused(bad):
    V = np.array(SQUARE_V, dtype=float)
    V[2, 1] = bad
    with pytest.raises(ValueError, match=r"mesh\.V: 1 vertices with NaN/inf coordinates, first ids \[2\]"):
        Mesh(V, SQUARE_F)


def test_name_appears_in_messages():
    with pytest.raises(ValueError, match=r"^bunny\.F"):
        Mesh(SQUARE_V, [[0, 1, 9]], name="bunny")


def test_degenerate_face_is_refused_and_can_be_allowed():
    V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]]
    F = [[0, 1, 2], [0, 3, 1]]  # face 1 is a sliver of zero area (collinear)
    with pytest.raises(MeshError, match="degenerate \\(zero-area\\) faces") as info:
        Mesh(V, F, allow_nonmanifold=True)
    assert info.value.elements == [1]
    m = Mesh(V, F, allow_degenerate=True, allow_nonmanifold=True)
    assert m.face_areas[1] == 0.0


def test_nonmanifold_edge_is_refused():
    # three triangles on edge (0, 1)
    V = [[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]]
    F = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    with pytest.raises(MeshError, match="non-manifold edges") as info:
        Mesh(V, F)
    assert info.value.elements == [(0, 1)]
    assert Mesh(V, F, allow_nonmanifold=True).n_faces == 3


def _two_cones():
    ring = [(np.cos(t), np.sin(t)) for t in 2 * np.pi * np.arange(4) / 4]
    V = [[0.0, 0.0, 0.0]] + [[x, y, 1.0] for x, y in ring] + [[x, y, -1.0] for x, y in ring]
    top = [[0, 1 + j, 1 + (j + 1) % 4] for j in range(4)]
    bottom = [[0, 5 + (j + 1) % 4, 5 + j] for j in range(4)]
    return np.array(V), np.array(top + bottom)


def test_nonmanifold_vertex_is_refused():
    V, F = _two_cones()  # two cones touching at their common apex 0
    with pytest.raises(MeshError, match="non-manifold vertices") as info:
        Mesh(V, F)
    assert info.value.elements == [0]
    m = Mesh(V, F, allow_nonmanifold=True)
    assert m.n_components == 1


def test_bowtie_vertex_is_refused():
    V = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]]
    with pytest.raises(MeshError, match="non-manifold vertices") as info:
        Mesh(V, [[0, 1, 2], [0, 3, 4]])
    assert info.value.elements == [0]


def test_inconsistent_orientation_is_refused(flat_grid):
    V, F = flat_grid(3)
    F = F.copy()
    F[7] = F[7][::-1]  # flip one interior face
    with pytest.raises(MeshError, match="inconsistent face orientation") as info:
        Mesh(V, F)
    flipped = _directed_edges([F[7]])
    assert info.value.elements
    assert set(info.value.elements) <= flipped  # the offenders are edges of the flipped face


@pytest.mark.parametrize("reverse", [False, True])
def test_duplicated_face_is_refused(reverse):
    dup = [0, 3, 1] if reverse else [0, 1, 3]
    with pytest.raises(MeshError, match="duplicated faces") as info:
        Mesh(SQUARE_V, SQUARE_F + [dup])
    assert info.value.elements == [2]


def test_mesh_error_is_a_value_error():
    assert issubclass(MeshError, ValueError)
    assert MeshError("x").elements == []


# ------------------------------------------------------------------------------------------------------------
# real meshes from ../shared/meshes

REAL_FILES = sorted(p.name for p in SHARED.iterdir() if p.suffix != ".md") if SHARED else []

# expectations from shared/meshes/LICENSES.md, "Notes for loaders"
EXPECT = {
    "cow.off": {"boundary_loops": 0, "components": 1, "genus": [0]},
    "camelhead.off": {"boundary_loops": 1, "components": 1, "genus": [0]},
    "aneurysm.obj": {"boundary_loops": 2, "components": 1, "genus": [0]},
    "jigsaw_femur.stl": {"boundary_loops": 0, "components": 1},
    "jigsaw_hip.stl": {"boundary_loops": 0, "components": 1},
    "jigsaw_veins.stl": {"boundary_loops": 0, "components": 1},
}


@pytest.mark.realmesh
def test_shared_meshes_present():
    if SHARED is None:
        pytest.skip(SKIP_SHARED)
    assert {"cow.off", "camelhead.off", "aneurysm.obj", "brain.obj", "fandisk.off"} <= set(REAL_FILES)


@pytest.mark.realmesh
@pytest.mark.parametrize("fname", REAL_FILES or ["<none>"])
def test_real_mesh_loads(fname):
    if SHARED is None:
        pytest.skip(SKIP_SHARED)
    path = SHARED / fname
    if fname == "brain.obj":
        with pytest.raises(MeshError, match="non-manifold") as info:
            Mesh.from_file(path)
        assert info.value.elements
        assert str(path.name) in str(info.value)
        m = Mesh.from_file(path, allow_nonmanifold=True)
        assert m.n_components >= 4  # cerebrum, a closed piece, a genus-2 piece and a tiny piece
        return
    m = Mesh.from_file(path)
    assert m.name == fname
    assert m.n_faces > 100 and m.manifold_checked
    s = m.summary()
    for key, value in EXPECT.get(fname, {}).items():
        assert s[key] == value, (fname, key, s[key])
    # Euler characteristic per component agrees with the genus and boundary loops
    assert m.euler_characteristic == sum(2 - 2 * g for g in m.genus) - len(m.boundary_loops)
    assert abs(_gauss_bonnet_residual(m)) < 1e-6 * m.n_vertices


@pytest.mark.realmesh
def test_cow_is_not_welded(shared_meshes):
    m = Mesh.from_file(shared_meshes / "cow.off")
    # vertices 621 and 2761 share coordinates but are distinct vertices of a clean closed manifold
    np.testing.assert_array_equal(m.V[621], m.V[2761])
    assert m.is_referenced[621] and m.is_referenced[2761]
    assert m.n_vertices == 2762


@pytest.mark.realmesh
@pytest.mark.parametrize("fname", ["jigsaw_femur.stl", "jigsaw_hip.stl", "jigsaw_veins.stl"])
def test_stl_soups_weld_into_closed_manifolds(shared_meshes, fname):
    m = Mesh.from_file(shared_meshes / fname)
    assert m.boundary_loops == []
    assert m.n_vertices < 3 * m.n_faces  # welded: a soup would have 3 vertices per face
    assert m.n_vertices == len(np.unique(m.V, axis=0))
    # a closed oriented surface: outward or inward, the enclosed signed volume is far from zero
    V, F = m.V, m.F
    vol = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    ext = np.ptp(V, axis=0)
    assert abs(vol) > 1e-3 * np.prod(ext)


def test_compiled_face_geometry_equals_numpy(monkeypatch):
    """Large meshes take their face cross products, areas, normals and corner angles from one compiled pass:
    bit for bit the numpy code's numbers (also for a zero-area face, whose normal is zero)."""
    import meshlines.mesh as mesh_module
    from meshlines.testing import torus

    rng = np.random.default_rng(4)
    t = torus(40, 20)
    V = t.V + rng.normal(scale=1e-2, size=t.V.shape)
    F = t.F.copy()
    V[F[0, 2]] = V[F[0, 1]]  # two corners at one point: an exactly zero cross product
    monkeypatch.setattr(mesh_module, "_COMPILED_FACE_GEOMETRY", 10**12)
    a = Mesh(V, F, allow_degenerate=True)
    ref = (a._face_cross, a.face_areas, a.face_normals, a.corner_angles)
    assert a._face_geometry is None
    monkeypatch.setattr(mesh_module, "_COMPILED_FACE_GEOMETRY", 1)
    b = Mesh(V, F, allow_degenerate=True)
    new = (b._face_cross, b.face_areas, b.face_normals, b.corner_angles)
    assert b._face_geometry is not None
    for x, y in zip(ref, new, strict=True):
        np.testing.assert_array_equal(x, y)
    assert ref[1][0] == 0.0 and np.all(new[2][0] == 0.0)
