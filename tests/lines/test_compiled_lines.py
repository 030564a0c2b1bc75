"""The compiled paths of the line extraction and of the LineSet bookkeeping (end point positions, degenerate
segments, constructor checks, node keys, chaining, the apparent-ridge maximum test) against the numpy
reference that ``DiffGeo._kernels = False`` selects: the same segments, bit for bit where the reference's
operation order is reproduced."""

from contextlib import contextmanager

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, LineSetError, _split_junctions, zero_crossings, zero_crossings_unsigned
from meshlines.methods.lines_apparent import apparent_ridges
from meshlines.methods.lines_contours import contours
from meshlines.methods.lines_suggestive import suggestive_contours


@contextmanager
def reference():
    saved = DiffGeo._kernels
    DiffGeo._kernels = False
    try:
        yield
    finally:
        DiffGeo._kernels = saved


def _fresh(mesh):
    """The same mesh without any cached differential geometry or per-method solver."""
    return Mesh(mesh.V, mesh.F)


@pytest.fixture(scope="module")
def bumpy_torus():
    s = dg.torus(2.0, 0.7, n_major=48, n_minor=24)
    V = s.V.copy()
    rng = np.random.default_rng(5)
    V += 0.01 * rng.standard_normal(V.shape)  # irregular: three-crossing faces, gates with inner points
    return Mesh(V, s.F)


def _field_sets(mesh):
    """Line sets that exercise vertex, edge and face-interior end points, junctions and several labels."""
    V = mesh.V
    f = np.sin(2.0 * V[:, 0]) + np.cos(3.0 * V[:, 1]) * V[:, 2]
    f[::17] = 0.0  # exact zeros: crossings on vertices, degenerate segments
    g = V[:, 2] - 0.1
    rng = np.random.default_rng(0)
    D = rng.standard_normal((mesh.n_vertices, 3))  # random unsigned directions: three-crossing faces
    e = np.cos(V[:, 0] * 2.0 + V[:, 1])
    a = zero_crossings(mesh, f, strength=np.abs(V[:, 0]) + 1.0, label="a")
    b = zero_crossings(mesh, f, gate=(g, V[:, 0] + 0.2), label="b")  # gate cuts: points inside faces
    c = zero_crossings_unsigned(mesh, e, D, strength=np.abs(e), label="c")
    return [a, b, c, LineSet.concatenate([a, b, c])]


def _same(x, y, *, strength_rtol=0.0):
    assert np.array_equal(x.faces, y.faces)
    assert np.array_equal(x.bary, y.bary)
    assert np.array_equal(x.positions, y.positions)
    assert np.array_equal(x.types, y.types)
    np.testing.assert_allclose(x.strength, y.strength, rtol=strength_rtol, atol=0.0)


@pytest.mark.parametrize(
    ("shape", "view"),
    [("cylinder", (1.0, 0.0, 0.0)), ("sphere", (0.0, 0.0, 1.0))],
)
def test_apparent_ridges_along_mesh_edges_match_the_numpy_reference(shape, view):
    """On symmetric meshes the apparent ridges run along mesh edges (both end points on vertices); the
    compiled extraction keeps one copy of each such segment, the first in face order, like the reference."""
    s = (
        dg.cylinder(0.5, 2.0, n_around=32, n_along=16)
        if shape == "cylinder"
        else dg.sphere(1.0, subdivisions=3)
    )
    for kw in ({}, {"maximum_test": False, "threshold": 0.0, "min_integral": 0.0}):
        fast = apparent_ridges(Mesh(s.V, s.F), view=view, **kw)
        with reference():
            ref = apparent_ridges(Mesh(s.V, s.F), view=view, **kw)
        along = ((fast.bary > 0).sum(axis=2) == 1).all(axis=1)
        assert along.sum() >= 10
        v = np.where(fast.bary[along] > 0, fast.verts[along][:, None, :], -1).max(axis=2)
        assert len({(min(a, b), max(a, b)) for a, b in v.tolist()}) == along.sum()  # no edge twice
        assert np.array_equal(fast.faces, ref.faces) and np.array_equal(fast.bary, ref.bary)
        assert np.abs(fast.positions - ref.positions).max() <= 1e-12
        np.testing.assert_allclose(fast.strength, ref.strength, rtol=1e-15, atol=0.0)


def test_apparent_ridges_without_the_per_mesh_tables_are_the_same(bumpy_torus, monkeypatch):
    """Large meshes compute the gradient factors of φ in each view instead of keeping them: the same lines."""
    import meshlines.methods.lines_apparent as la

    cam = (6.0, 2.0, 5.0)
    with_tables = apparent_ridges(_fresh(bumpy_torus), camera=cam, preset="rtsc")
    monkeypatch.setattr(la, "_TABLE_MAX_FACES", 0)
    m = _fresh(bumpy_torus)
    inline = apparent_ridges(m, camera=cam, preset="rtsc")
    assert la.ApparentRidgeSolver.of(m)._tables is None
    assert len(inline) > 100
    _same(with_tables, inline)


def test_apparent_ridge_extraction_keeps_one_copy_of_a_segment_along_an_edge():
    """A field that vanishes on a line of vertices puts a segment along each mesh edge of the line in both
    faces of the edge; the compiled extraction keeps one of the two, as the reference steps do
    (zero_crossings_unsigned, the strength filter, the maximum test)."""
    from meshlines.lines import zero_crossings_unsigned
    from meshlines.methods.lines_apparent import ApparentRidgeSolver, ViewDependentCurvature, _maximum_test

    g = dg.polynomial_graph([0, 0, 0, 0, 0, 0, 0], n=9)  # the plane z = 0, vertices on x = 0
    m = Mesh(g.V, g.F)
    x = m.V[:, 0]
    n = m.n_vertices
    e = np.full(n, -1.0)
    e[x == 0] = 1e-150  # an exact zero, as lines() stores it
    # t = e T points towards the line from both sides; T on the line is perpendicular to its neighbours'
    T = np.zeros((n, 3))
    T[:, 0] = np.sign(x)
    T[x == 0, 1] = 1.0
    q1 = np.ones(n)
    vc = ViewDependentCurvature(q1, None, None, T, np.ones(n), None, None)  # type: ignore[arg-type]
    ls = ApparentRidgeSolver(m)._extract(e, vc, 0.5, -1, False, True, {})
    ref = zero_crossings_unsigned(m, e, T, strength=q1, label="apparent_ridge")
    ref = ref.subset(
        (ref.strength.max(axis=1) > 0.5) & _maximum_test(m.V, m.face_normals, ref, e[:, None] * T)
    )
    assert len(ls) == len(ref) == 8  # the 8 edges of the line x = 0, once each (not once per face)
    assert ((ls.bary > 0).sum(axis=2) == 1).all()
    _same(ls, ref)


def test_extraction_and_chaining_match_the_numpy_reference(bumpy_torus):
    fast = _field_sets(bumpy_torus)
    with reference():
        ref = _field_sets(bumpy_torus)
    inner = 0
    for x, y in zip(fast, ref):
        _same(x, y, strength_rtol=1e-15)  # the strength einsum may pair its three products differently
        assert np.array_equal(x.node_keys(), y.node_keys())
        assert x.n_polylines == y.n_polylines
        assert np.array_equal(x.polyline_ids, y.polyline_ids)
        assert np.array_equal(x._chain()[2], y._chain()[2])
        for p, q in zip(x.polylines(), y.polylines()):
            assert np.array_equal(p.segments, q.segments) and np.array_equal(p.positions, q.positions)
        np.testing.assert_array_equal(x.filter_integral(0.05).faces, y.filter_integral(0.05).faces)
        inner += int(((x.bary > 0).sum(axis=2) == 3).sum())
    assert inner > 0  # face-interior end points were exercised


def test_node_keys_are_dense_lexicographic_ranks(bumpy_torus):
    """Independent check of the compiled keys: equal keys iff the same surface point and label."""
    ls = _field_sets(bumpy_torus)[-1]
    keys = ls.node_keys()
    assert keys.min() == 0 and set(np.unique(keys)) == set(range(int(keys.max()) + 1))
    ident = {}
    for s in range(len(ls)):
        for end in range(2):
            w = ls.bary[s, end]
            nz = w > 0
            if nz.sum() == 3:
                pid = ("face", int(ls.faces[s]), float(w[0]), float(w[1]))
            else:
                pid = ("mesh", tuple(sorted(int(v) for v in ls.verts[s][nz])))
            ident.setdefault((pid, int(ls.types[s])), set()).add(int(keys[s, end]))
    assert all(len(v) == 1 for v in ident.values())
    assert len({next(iter(v)) for v in ident.values()}) == len(ident)


def test_view_dependent_methods_match_the_numpy_reference(bumpy_torus):
    cam = (6.0, 2.0, 5.0)
    fns = (
        lambda m: apparent_ridges(m, camera=cam),
        lambda m: apparent_ridges(m, view=(0.2, 0.1, 1.0), preset="rtsc"),
        lambda m: contours(m, camera=cam),
        lambda m: suggestive_contours(m, camera=cam),
    )
    for fn in fns:
        fast = fn(_fresh(bumpy_torus))
        with reference():
            ref = fn(_fresh(bumpy_torus))
        assert len(fast) > 0
        assert np.array_equal(fast.faces, ref.faces)
        assert np.abs(fast.positions - ref.positions).max() <= 1e-12
        assert np.array_equal(fast.polyline_ids, ref.polyline_ids)


def test_constructor_checks_hold_on_the_compiled_path(bumpy_torus):
    ls = _field_sets(bumpy_torus)[0]
    kw = dict(
        faces=ls.faces,
        verts=ls.verts,
        strength=ls.strength,
        types=ls.types,
        type_names=ls.type_names,
        n_vertices=ls.n_vertices,
        n_faces=ls.n_faces,
    )
    P = ls.positions.copy()
    P[3, 1, 2] = np.nan
    with pytest.raises(LineSetError, match="positions: contains NaN"):
        LineSet(bary=ls.bary, positions=P, **kw)
    B = ls.bary.copy()
    B[2, 0] = [0.7, 0.7, -0.4]
    with pytest.raises(LineSetError, match="non-negative and sum to 1"):
        LineSet(bary=B, positions=ls.positions, **kw)
    B = ls.bary.copy()
    B[2, 0] = [0.5, 0.5, 0.1]
    with pytest.raises(LineSetError, match="non-negative and sum to 1"):
        LineSet(bary=B, positions=ls.positions, **kw)
    with pytest.raises(ValueError, match="keep: a boolean mask must have shape"):
        ls.subset(np.ones(len(ls) + 1, dtype=bool))
    with pytest.raises(IndexError, match="keep: segment ids"):
        ls.subset([len(ls)])
    sub = ls.subset(np.arange(len(ls)) % 3 == 0)
    assert not sub.positions.flags.writeable and len(sub) == (len(ls) + 2) // 3


def test_isophotes_match_the_numpy_reference(bumpy_torus):
    from meshlines.methods.lines_isophotes import isophotes

    m = bumpy_torus
    cases = [
        dict(camera=(6.0, 2.0, 5.0), levels=20),
        dict(light=(0.3, -0.2, 1.0), levels=7),
        dict(view=(0.0, 0.3, 1.0), levels=10, cull_back=True),
    ]
    for kw in cases:
        fast = isophotes(_fresh(m), **kw)
        with reference():
            ref = isophotes(_fresh(m), **kw)
        assert len(fast) > 100
        _same(fast, ref)
        assert fast.type_names == ref.type_names


def test_isophotes_along_mesh_edges_are_kept_once():
    """A flat grid lit so that n·l is exactly a level on whole rows of vertices: the level runs along mesh
    edges, which both faces of each edge report; compiled and numpy routes keep the same single copies."""
    from meshlines.methods.lines_isophotes import isophotes

    n = 12
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    z = np.where(y <= 0.5, 0.0, (y - 0.5) ** 2)  # flat lower half: n·l equal to the level l_z there
    V = np.c_[x.ravel(), y.ravel(), z.ravel()]
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    F = np.r_[np.c_[a, b, d], np.c_[a, d, c]]
    mesh = Mesh(V, F)
    along = 0
    for levels in ([1.0, 0.999], [0.5, 1.0]):
        fast = isophotes(_fresh(mesh), light=(0.0, 0.0, 1.0), levels=levels)
        with reference():
            ref = isophotes(_fresh(mesh), light=(0.0, 0.0, 1.0), levels=levels)
        _same(fast, ref)
        both = ((fast.bary > 0).sum(axis=2) == 1).all(axis=1)
        along += int(both.sum())
        rows = np.sort(np.take_along_axis(fast.verts, np.argmax(fast.bary, axis=2), axis=1), axis=1)[both]
        assert len(np.unique(np.c_[rows, fast.types[both]], axis=0)) == both.sum()  # one copy each
    assert along > 0


def test_gate_pieces_match_the_numpy_reference():
    """Random segments, several per face and out of face order, gates with roots inside, at and outside the
    segments, with and without a denominator."""
    from meshlines import lines as L

    rng = np.random.default_rng(11)
    m, k = 40, 600
    faces = rng.integers(0, m, k)
    bary = rng.random((k, 2, 3))
    bary[rng.random((k, 2, 3)) < 0.3] = 0.0
    bary[:, :, 0] += 1e-3
    bary /= bary.sum(axis=2, keepdims=True)
    num = rng.standard_normal((m, 3))
    den = rng.standard_normal((m, 3))
    num[:5] = 0.0  # gates vanishing on whole faces
    den[5:8] = 1.0
    for d in (None, den):
        fast = L._apply_gate(faces, bary, num, d)
        with reference():
            ref = L._apply_gate(faces, bary, num, d)
        assert np.array_equal(fast[0], ref[0])
        assert np.abs(fast[1] - ref[1]).max() <= 1e-15
        assert fast[0].size > k // 4


def test_kernel_angles_computed_inline_equal_the_mesh_angles(bumpy_torus):
    """The compiled normal correction gives the same numbers whether it reads the mesh's corner angles or
    computes them face by face."""
    from meshlines import _kernels as K
    from meshlines.diffgeo import _arg

    m = _fresh(bumpy_torus)
    geo = DiffGeo(m, normals="max")
    V, F, Nf = _arg(m.V), _arg(m.F), _arg(m.face_normals)
    none = _arg(np.empty((0, 3)))
    ang = _arg(m.corner_angles)
    N1 = _arg(geo.normals)
    u, v = (_arg(x) for x in geo.frames)
    II = _arg(geo.curvature_tensor)
    assert np.array_equal(
        K.corrected_normals(V, F, Nf, ang, N1, u, v, II), K.corrected_normals(V, F, Nf, none, N1, u, v, II)
    )


def test_compiled_corner_angles_equal_the_mesh_angles(bumpy_torus):
    from meshlines import _kernels as K

    m = _fresh(bumpy_torus)
    assert np.array_equal(K.corner_angles(m.V, m.F), m.corner_angles)


def test_contour_strength_at_the_crossed_faces_equals_the_full_field(bumpy_torus):
    """The contour strength is computed at the corners of the crossed faces only; the same numbers as the
    radius field of all vertices."""
    from meshlines.methods.lines_contours import _radius_strength, view_vectors

    m = _fresh(bumpy_torus)
    cam = np.array([6.0, 2.0, 5.0])
    ls = contours(m, camera=cam)
    geo = DiffGeo.of(m)
    N = geo.normals
    Vv = view_vectors(m.V, camera=cam)
    s = np.einsum("ij,ij->i", N, Vv)
    full = _radius_strength(m, geo, N, Vv, s, cam)
    ref = np.einsum("kpc,kc->kp", ls.bary, full[ls.verts])
    np.testing.assert_allclose(ls.strength, ref, rtol=1e-15, atol=0.0)
    assert len(ls) > 50


def _components_by_nodes(codes):
    """Slow reference of LineSet._chain's ids: split ends at nodes of degree != 2 and self-loops, then label
    the connected components of the node graph in the order of their first segment."""
    k = len(codes)
    loop = codes[:, 0] == codes[:, 1]
    deg = {}
    for s in range(k):
        if not loop[s]:
            for c in codes[s]:
                deg[int(c)] = deg.get(int(c), 0) + 1
    parent = {}

    def find(x):
        while parent.setdefault(x, x) != x:
            x = parent[x]
        return x

    nodes = []
    for s in range(k):
        ends = []
        for e in range(2):
            c = int(codes[s, e])
            ends.append(("split", s, e) if loop[s] or deg.get(c, 0) != 2 else ("node", c))
        nodes.append(ends)
        a, b = find(ends[0]), find(ends[1])
        if a != b:
            parent[b] = a
    label, ids = {}, []
    for s in range(k):
        r = find(nodes[s][0])
        ids.append(label.setdefault(r, len(label)))
    return np.array(ids), len(label)


def test_hash_chaining_equals_the_ranked_chaining():
    from meshlines import _kernels_lines as K

    rng = np.random.default_rng(3)
    for trial in range(200):
        k = int(rng.integers(1, 60))
        n_codes = int(rng.integers(1, 2 * k + 2))
        codes = rng.integers(0, n_codes, size=(k, 2)) * 7919 + int(rng.integers(0, 2**40))  # sparse, large
        if trial % 3 == 0:  # chains: consecutive segments share an end, with a few self-loops
            c = np.cumsum(rng.integers(0, 3, size=k + 1)) * 104729
            codes = np.c_[c[:-1], c[1:]]
        keys = np.zeros((k, 2, 4), dtype=np.int64)
        keys[..., 0] = codes
        if trial % 4 == 1:  # identities that differ only in a later column (points inside faces)
            keys[..., 0] = codes % 3
            keys[..., 2] = codes
        ids, count = K.chain_ids_from_keys(keys)
        ref_ids, ref_count = _components_by_nodes(codes)
        assert count == ref_count and np.array_equal(ids, ref_ids), trial
        _, inv = np.unique(codes.ravel(), return_inverse=True)  # the ranked route of LineSet._chain
        r_ids, r_count = K.chain_ids(*_split_junctions(inv.reshape(k, 2), None))
        assert r_count == count and np.array_equal(r_ids, ids), trial


def test_line_sets_chain_the_same_by_either_route(bumpy_torus):
    cam = (6.0, 2.0, 3.0)
    sets = [*_field_sets(bumpy_torus), apparent_ridges(bumpy_torus, camera=cam, min_integral=0.0),
            contours(bumpy_torus, camera=cam), suggestive_contours(bumpy_torus, camera=cam)]  # fmt: skip
    hashed = []
    for ls in sets:
        fresh = ls.subset(np.ones(len(ls), dtype=bool))
        ids, n = fresh._ids()
        hashed.append(fresh._ids_only is not None)
        ranked, n_ranked, _ = ls.subset(np.ones(len(ls), dtype=bool))._chain()
        assert n == n_ranked and np.array_equal(ids, ranked)
    assert all(hashed)  # including gate cuts and three-crossing faces (points inside faces)


def test_compiled_integral_filter_equals_the_line_integrals(bumpy_torus):
    """The one-pass mask of filter_integral against line_integrals (numpy norm and bincount), bit for bit."""
    from meshlines import _kernels_lines as K

    for ls in _field_sets(bumpy_torus):
        ids, n = ls._ids()
        S = ls.line_integrals()
        for t in (0.0, float(np.median(S)), float(S.max()), float(S.max()) + 1.0):
            keep = K.integral_keep(
                ids, n, np.ascontiguousarray(ls.positions), np.ascontiguousarray(ls.strength), t
            )
            assert np.array_equal(keep, S[ids] >= t)
        assert np.array_equal(
            ls.filter_integral(float(np.median(S))).faces, ls.subset(S[ids] >= np.median(S)).faces
        )
