"""Memory of loading a mesh, of its caches and of the ridge extraction, and the chunked passes behind it.

On a large mesh (``meshlines info`` of a 7.13M-face binary PLY) loading and checking used 24× the size of V
and F (0.43 GB per million faces), ``lines --method ridges_valleys`` 0.68 GB per million faces. The reader
makes one copy of each array, the mesh takes the arrays it is handed by :meth:`Mesh.from_file` without
another, the edge tables are int32 from one in-place sort of the edge keys (the keys are not kept), the
checks keep neither the edge lengths nor the half-edge twins, the kernel keeps neither the corner areas nor
the corner angles nor the principal frame it derives the dominant one from, and the per-face passes of the
ridges run over chunks of faces. ``benchmarks/bench_memory.py`` gives the RSS per million faces; here the
traced peaks (numpy allocations, 320k faces) are checked, and that the chunked passes give exactly the
numbers of one pass over all faces.
"""

from __future__ import annotations

import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import meshlines.diffgeo as diffgeo_module
import meshlines.mesh as mesh_module
import meshlines.methods.lines_creases as creases_module
import meshlines.methods.lines_ridges as ridges_module
from meshlines import Mesh
from meshlines.datasets_gen import polynomial_graph, torus
from meshlines.diffgeo import DiffGeo
from meshlines.methods.lines_creases import dihedral_angles
from meshlines.methods.lines_ridges import ridge_fields, ridges_valleys

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))


@pytest.fixture(scope="module")
def large_ply(tmp_path_factory):
    from bench_memory import write_binary_ply

    s = torus(2.0, 0.7, n_major=400, n_minor=400)  # 320,000 faces: the compiled face pass applies
    V, F = np.asarray(s.V), np.asarray(s.F)
    p = tmp_path_factory.mktemp("mem") / "t.ply"
    write_binary_ply(p, V, F)
    return p, 24 * (V.shape[0] + F.shape[0]), F.shape[0]


def test_info_of_a_large_binary_ply_within_6x_the_raw_arrays(large_ply):
    p, raw, _ = large_ply
    tracemalloc.start()
    m = Mesh.from_file(p)
    summary = m.summary()
    held, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert summary["faces"] == 320_000 and summary["genus"] == [1] and summary["boundary_loops"] == 0
    assert summary["edges"] == 480_000 and summary["euler_characteristic"] == 0
    # measured 5.5x at the peak and 2.7x held (7.3x and 4.1x with int64 tables, kept keys and twins)
    assert peak <= 6.5 * raw, f"traced peak {peak / raw:.1f}x the raw arrays"
    assert held <= 3.2 * raw, f"held after info {held / raw:.1f}x the raw arrays"
    assert all(a.dtype == np.int32 for a in (m.edges, m.face_edges, m.edge_faces))
    assert "mesh.edge_keys" not in m._cache and "_halfedge_twin" not in m.__dict__


def test_ridge_extraction_memory_is_bounded_by_the_chunks(large_ply, monkeypatch):
    """With the kernel's quantities held, the ridge extraction itself allocates little beyond its per-vertex
    fields when it runs over chunks of faces (all faces at once: about 160 bytes a face here)."""
    p, _, nf = large_ply
    m = Mesh.from_file(p)
    geo = DiffGeo.of(m)
    _ = geo.derivative_tensor, geo.dominant, geo.dominant_derivative
    assert "diffgeo.corner_areas" not in m._cache and "corner_angles" not in m.__dict__
    assert "principal" not in geo.__dict__ and "derivative_principal" not in geo.__dict__
    monkeypatch.setattr(ridges_module, "_CHUNK", 1 << 14)
    tracemalloc.start()
    held0 = tracemalloc.get_traced_memory()[0]
    ls = ridges_valleys(m, threshold=0.0)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert len(ls) > 0
    per_face = (peak - held0) / nf
    assert per_face <= 100, f"ridge extraction: {per_face:.0f} bytes a face above the caches"  # measured 65


def _meshes():
    t = torus(2.0, 0.7, n_major=60, n_minor=28)
    V = np.asarray(t.V) * (1 + 0.05 * np.sin(5 * np.arctan2(t.V[:, 1], t.V[:, 0])))[:, None]
    g = polynomial_graph([0, 0, 0.3, 0.1, -0.2, 0.05, 0.1], n=40)  # with a boundary
    return {"bumpy torus": (V, t.F), "graph": (g.V, g.F)}


def _everything(V, F):
    m = Mesh(V, F)
    geo = DiffGeo.of(m)
    out = {
        "edges": m.edges,
        "face_edges": m.face_edges,
        "edge_faces": m.edge_faces,
        "twin": m._halfedge_twin,
        "components": m.components,
        "mean_edge_length": np.array([m.mean_edge_length]),
        "dominant_derivative": geo.dominant_derivative,
        "dominant": np.concatenate([np.ravel(x) for x in geo.dominant]),
        "face_normals": m.face_normals,
        "corner_angles": m.corner_angles,
    }
    angle, convex = dihedral_angles(Mesh(V, F))
    out["dihedral_angles"], out["convex"] = angle, convex
    for i, a in enumerate(ridge_fields(Mesh(V, F), derivative="gradient")):
        out[f"ridge_fields_gradient_{i}"] = a
    for kw in ({}, {"threshold": 0.0, "boundary_rings": 0}):
        ls = ridges_valleys(Mesh(V, F), **kw)
        out[f"ridges_{kw}"] = np.concatenate([ls.faces, ls.bary.ravel(), ls.strength.ravel(), ls.types])
    return out


@pytest.mark.parametrize("name", list(_meshes()))
def test_chunked_passes_give_the_numbers_of_one_pass(name, monkeypatch):
    V, F = _meshes()[name]
    monkeypatch.setattr(mesh_module, "_COMPILED_FACE_GEOMETRY", 1)  # the compiled face pass, in chunks
    whole = _everything(V, F)
    for module, size in (
        (mesh_module, 1000),
        (ridges_module, 333),
        (diffgeo_module, 500),
        (creases_module, 700),
    ):
        monkeypatch.setattr(module, "_CHUNK", size)
    chunked = _everything(V, F)
    for key, value in whole.items():
        np.testing.assert_array_equal(chunked[key], value, err_msg=key)
    # the dominant derivative without the principal-frame tensor is entry a or d of that tensor
    geo = DiffGeo.of(Mesh(V, F))
    Cp = geo.derivative_principal
    swap = np.abs(geo.principal.k2) > np.abs(geo.principal.k1)
    np.testing.assert_array_equal(whole["dominant_derivative"], np.where(swap, Cp[:, 3], Cp[:, 0]))


def test_near_boundary_matches_the_sparse_adjacency_definition():
    """``near_boundary`` hops along edges without building ``vertex_adjacency``: the same marks as
    ``mask | (A @ mask > 0)`` with ``A`` the sparse matrix of edge lengths (zero-length edges do not join)."""
    from meshlines.lines import near_boundary

    def reference(mesh, rings):
        mask = np.array(mesh.is_boundary_vertex, dtype=bool)
        if rings < 0:
            return np.zeros_like(mask)
        A = mesh.vertex_adjacency
        for _ in range(rings):
            mask = mask | (A @ mask.astype(np.float64) > 0)
        return mask

    g = polynomial_graph([0, 0, 0.3, 0.1, -0.2, 0.05, 0.1], n=20)
    V = np.array(g.V)
    m0 = Mesh(V, g.F)
    E, bd = m0.edges, m0.is_boundary_vertex
    # an interior vertex next to the boundary whose boundary neighbours are moved onto it: its edges to the
    # boundary have zero length, so one ring does not reach it (allowed with degenerate faces)
    x = int(np.flatnonzero(~bd & np.isin(np.arange(len(V)), E[bd[E[:, 0]], 1]))[0])
    nbrs = np.r_[E[E[:, 0] == x, 1], E[E[:, 1] == x, 0]]
    V2 = V.copy()
    V2[nbrs[bd[nbrs]]] = V[x]
    assert not near_boundary(Mesh(V2, g.F, allow_degenerate=True), 1)[x]
    for m in (Mesh(V, g.F), Mesh(V2, g.F, allow_degenerate=True)):
        for rings in (-1, 0, 1, 2, 5):
            np.testing.assert_array_equal(near_boundary(m, rings), reference(m, rings), err_msg=str(rings))
