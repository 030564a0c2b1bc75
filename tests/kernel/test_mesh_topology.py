"""The fast Mesh topology (one in-place sort of the edge keys, linear-time manifold checks) against the reference
implementations it replaced: ``np.unique`` on the edge keys for the edge tables, and
:meth:`Mesh._check_manifold_reference` / :meth:`Mesh._nonmanifold_vertices_reference` (sorting face rows,
connected components of corners) for the checks."""

from __future__ import annotations

import numpy as np
import pytest

from meshlines import Mesh, MeshError
from meshlines.mesh import _has_duplicate_faces


def _reference_edge_data(F, n):
    """The edge tables as built before the fast path: ``np.unique`` on the keys ``min·n + max``."""
    he = np.stack([F, np.roll(F, -1, axis=1)], axis=-1).reshape(-1, 2)
    und = np.sort(he, axis=1)
    ukey, inv = np.unique(und[:, 0] * n + und[:, 1], return_inverse=True)
    edges = np.stack([ukey // n, ukey % n], axis=1)
    edge_faces = -np.ones((ukey.size, 2), dtype=np.int64)
    fid = np.repeat(np.arange(F.shape[0]), 3)
    forward = he[:, 0] < he[:, 1]
    edge_faces[inv[forward], 0] = fid[forward]
    edge_faces[inv[~forward], 1] = fid[~forward]
    return edges, inv.reshape(-1, 3), edge_faces, ukey


def _shuffled(V, F, seed):
    rng = np.random.default_rng(seed)
    pv = rng.permutation(len(V))
    inv = np.argsort(pv)
    F = inv[np.asarray(F)][rng.permutation(len(F))]
    return np.asarray(V)[pv], np.roll(F, rng.integers(3), axis=1)  # ids, face order and corners


def _grid(n):
    k = n + 1
    V = np.array([(i, j, 0.1 * np.sin(i + 2 * j)) for j in range(k) for i in range(k)], dtype=float)
    F = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = j * k + i, j * k + i + 1, (j + 1) * k + i + 1, (j + 1) * k + i
            F += [(a, b, c), (a, c, d)]
    return V, np.array(F)


def _fan(m, closed=True):
    """A cone apex 0 with ``m`` faces (closed: with the base, a closed surface; open: a disk)."""
    t = 2 * np.pi * np.arange(m) / m
    V = np.vstack([[0.0, 0.0, 1.0], np.c_[np.cos(t), np.sin(t), np.zeros(m)]])
    F = [[0, 1 + j, 1 + (j + 1) % m] for j in range(m if closed else m - 1)]
    if closed:
        V = np.vstack([V, [0.0, 0.0, -1.0]])
        F += [[m + 1, 1 + (j + 1) % m, 1 + j] for j in range(m)]
    return V, np.array(F)


def _valid_meshes(icosphere, torus):
    out = {
        "grid": _grid(7),
        "icosphere": icosphere(3),
        "torus": torus(),
        "fan": _fan(200),
        "disk": _fan(50, False),
    }
    out.update({f"{k}-shuffled": _shuffled(*v, seed=i) for i, (k, v) in enumerate(list(out.items()))})
    return out


def test_edge_tables_match_the_unique_based_reference(icosphere, torus):
    for name, (V, F) in _valid_meshes(icosphere, torus).items():
        m = Mesh(V, F)
        ref = _reference_edge_data(m.F, m.n_vertices)
        for got, want in zip((*m._edge_data, m._edge_keys()), ref, strict=True):
            assert np.array_equal(got, want), name
        assert all(a.dtype == np.int32 for a in m._edge_data), name  # index tables in int32
        twin = m._halfedge_twin
        has = twin >= 0
        assert np.array_equal(twin[twin[has]], np.flatnonzero(has))  # an involution
        assert np.array_equal(m.face_edges.ravel()[twin[has]], m.face_edges.ravel()[has])  # same edge
        assert np.array_equal(~has, m.is_boundary_edge[m.face_edges.ravel()])


def test_valid_meshes_pass_the_fast_checks(icosphere, torus):
    for name, (V, F) in _valid_meshes(icosphere, torus).items():
        m = Mesh(V, F, allow_nonmanifold=True)
        assert not m._manifold_problems(), name
        m._check_manifold_reference()  # does not raise
        assert m._nonmanifold_vertices().size == 0


def _glued(*parts):
    """Disjoint union of meshes; then vertex 0 of every part is merged into vertex 0 of the first."""
    Vs, Fs, off = [], [], 0
    for V, F in parts:
        Vs.append(V)
        Fs.append(np.asarray(F) + off)
        off += len(V)
    V, F = np.vstack(Vs), np.vstack(Fs)
    starts = np.cumsum([0] + [len(V) for V, _ in parts[:-1]])
    F = np.where(np.isin(F, starts), 0, F)
    keep = np.setdiff1d(np.arange(len(V)), starts[1:])
    remap = -np.ones(len(V), dtype=np.int64)
    remap[keep] = np.arange(keep.size)
    return V[keep], remap[F]


@pytest.mark.parametrize(
    "parts",
    [
        ("closed", "closed"),  # two closed fans at a vertex (the cones of test_mesh)
        ("open", "open"),  # a bowtie: two open fans
        ("closed", "open"),
        ("closed", "closed", "open", "open"),
        ("fan200", "closed"),  # a large fan next to a small one
    ],
)
def test_nonmanifold_vertices_match_the_reference(parts):
    shapes = {"closed": _fan(5), "open": _fan(6, False), "fan200": _fan(200)}
    V, F = _glued(*(shapes[p] for p in parts))
    for seed in range(3):
        Vs, Fs = _shuffled(V, F, seed) if seed else (V, F)
        m = Mesh(Vs, Fs, allow_nonmanifold=True)
        bad = m._nonmanifold_vertices()
        assert bad.size == 1
        assert np.array_equal(bad, m._nonmanifold_vertices_reference())
        assert m._manifold_problems()
        with pytest.raises(MeshError, match="non-manifold vertices") as info:
            Mesh(Vs, Fs)
        assert info.value.elements == bad.tolist()


@pytest.mark.parametrize("seed", range(12))
def test_grid_with_random_holes_agrees_with_the_reference(seed):
    """Removing random faces of a grid leaves bowtie vertices (two open fans) at random places."""
    rng = np.random.default_rng(seed)
    V, F = _grid(12)
    F = F[rng.random(len(F)) >= 0.03 * seed]  # seed 0: no holes
    V, F = _shuffled(V, F, seed)
    m = Mesh(V, F, allow_nonmanifold=True)
    ref = m._nonmanifold_vertices_reference()
    assert np.array_equal(m._nonmanifold_vertices(), ref)
    assert m._manifold_problems() == bool(ref.size)
    if ref.size:
        with pytest.raises(MeshError, match="non-manifold vertices"):
            Mesh(V, F)
    else:
        Mesh(V, F)


@pytest.mark.parametrize("problem", ["duplicate", "duplicate-reversed", "flipped", "three-faces"])
def test_fast_checks_detect_what_the_reference_reports(problem, icosphere):
    V, F = icosphere(2)
    F = F.copy()
    if problem == "duplicate":
        F = np.vstack([F, F[7]])
    elif problem == "duplicate-reversed":
        F = np.vstack([F, F[7][::-1]])
    elif problem == "flipped":
        F[7] = F[7][::-1]
    else:  # a third face on the edge (F[0, 0], F[0, 1])
        V = np.vstack([V, [0.0, 0.0, 0.0]])
        F = np.vstack([F, [F[0, 0], F[0, 1], len(V) - 1]])
    m = Mesh(V, F, allow_nonmanifold=True)
    assert m._manifold_problems()
    with pytest.raises(MeshError) as ref:
        m._check_manifold_reference()
    with pytest.raises(MeshError) as fast:
        Mesh(V, F)
    assert str(fast.value) == str(ref.value) and fast.value.elements == ref.value.elements


@pytest.mark.parametrize("n", [10, 3_000_000])  # one exact int64 key per face / a 64-bit hash per face
def test_duplicate_faces_both_branches(n):
    F = np.array([[0, 1, 2], [2, 3, 0], [1, 2, 3]])
    assert not _has_duplicate_faces(F, n)
    assert _has_duplicate_faces(np.vstack([F, [3, 0, 2]]), n)  # face 1 again, rotated and reversed


def test_duplicate_faces_hash_collisions_are_checked_exactly():
    # with n = 2**32 the key (a·n + b)·n + c is b·2**32 + c modulo 2**64 (a drops out): faces 0 and 1
    # collide but are different faces
    n = 2**32
    F = np.array([[0, 3, 7], [1, 3, 7], [2, 4, 8]], dtype=np.int64)
    assert not _has_duplicate_faces(F, n)  # faces 0 and 1 collide but differ in their first vertex
    assert _has_duplicate_faces(np.vstack([F, [7, 1, 3]]), n)  # face 1 again, rotated


def test_corner_angles_match_the_cross_product_formula(icosphere, torus):
    for name, (V, F) in _valid_meshes(icosphere, torus).items():
        m = Mesh(V, F)
        want = np.empty(m.F.shape)
        for k in range(3):
            p = m.V[m.F[:, k]]
            u, w = m.V[m.F[:, (k + 1) % 3]] - p, m.V[m.F[:, (k + 2) % 3]] - p
            want[:, k] = np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum("ij,ij->i", u, w))
        assert np.allclose(m.corner_angles, want, rtol=0, atol=1e-14), name
