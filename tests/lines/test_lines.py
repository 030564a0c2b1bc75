"""Line extraction (zero crossings, gated and sign-ambiguous variants, mesh edges), chaining, filtering and
the LineSet type with its JSON / OBJ / VTK export."""

import json

import numpy as np
import pytest

import meshlines.datasets_gen as dg
from meshlines import Mesh, SurfacePoint
from meshlines.lines import (
    LineSet,
    LineSetError,
    length_scale,
    mesh_edge_lines,
    near_boundary,
    zero_crossings,
    zero_crossings_unsigned,
)


@pytest.fixture(scope="module")
def sphere_mesh():
    s = dg.sphere(1.0, subdivisions=3)
    return Mesh(s.V, s.F)


@pytest.fixture(scope="module")
def bumpy():
    s = dg.polynomial_graph([0.3, 0.1, -0.2, 0.25, -0.1, 0.15, 0.05], n=21)
    return Mesh(s.V, s.F)


def oracle_crossings(mesh, s):
    """Slow, obviously correct oracle: loop over faces and edges, zero is positive."""
    pts = set()
    for tri in mesh.F:
        for k in range(3):
            a, b = int(tri[k]), int(tri[(k + 1) % 3])
            if (s[a] < 0) != (s[b] < 0):
                t = s[a] / (s[a] - s[b])
                p = (1 - t) * mesh.V[a] + t * mesh.V[b]
                pts.add(tuple(np.round(p, 9)))
    return pts


# ---------------------------------------------------------------------------------------------- extraction


def test_zero_crossings_match_a_loop_oracle(bumpy):
    rng = np.random.default_rng(0)
    s = rng.standard_normal(bumpy.n_vertices)
    ls = zero_crossings(bumpy, s)
    got = {tuple(np.round(p, 9)) for p in ls.positions.reshape(-1, 3)}
    assert got == oracle_crossings(bumpy, s)
    # interpolated field is zero at every end point, and each face gives at most one segment
    vals = np.einsum("kpc,kc->kp", ls.bary, s[ls.verts])
    assert np.abs(vals).max() < 1e-12
    assert len(np.unique(ls.faces)) == len(ls)
    ls.validate(bumpy)


def test_level_set_of_a_linear_function_is_exact_and_chained(sphere_mesh):
    a = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    ls = zero_crossings(sphere_mesh, sphere_mesh.V @ a - 0.2)
    assert np.abs(ls.positions @ a - 0.2).max() < 1e-12
    (poly,) = ls.polylines()
    assert poly.closed and ls.n_polylines == 1
    assert len(poly.positions) == len(ls)  # one point per crossed edge, each shared by two segments


def test_zero_at_vertices_gives_a_single_closed_line(sphere_mesh):
    # z = 0 passes exactly through vertices of the icosphere: no duplicate or degenerate segments
    ls = zero_crossings(sphere_mesh, sphere_mesh.V[:, 2])
    assert ls.n_polylines == 1 and ls.polylines()[0].closed
    keys = ls.node_keys()
    assert np.all(np.bincount(np.unique(keys, return_inverse=True)[1].ravel()) == 2)
    assert np.all(ls.segment_lengths > 0)


def test_face_subset_and_strength_interpolation(bumpy):
    x = bumpy.V[:, 0]
    mask = bumpy.V[bumpy.F].mean(axis=1)[:, 1] > 0
    ls = zero_crossings(bumpy, x - 0.05, faces=mask, strength=bumpy.V[:, 1] + 2.0)
    assert np.all(mask[ls.faces])
    assert np.allclose(ls.strength, ls.positions[..., 1] + 2.0)
    ids = zero_crossings(bumpy, x - 0.05, faces=np.flatnonzero(mask))
    assert np.array_equal(ids.faces, ls.faces)


def test_gate_keeps_only_the_positive_part(bumpy):
    x, y = bumpy.V[:, 0], bumpy.V[:, 1]
    full = zero_crossings(bumpy, x - 0.05)
    gated = zero_crossings(bumpy, x - 0.05, gate=y - 0.13)
    assert np.all(gated.positions[..., 1] >= 0.13 - 1e-12)
    assert np.isclose(gated.total_length, full.total_length * (1 - 0.13) / 2, rtol=0.02)
    # a (num, den) gate: num/den > 0 where both are positive or both negative
    nd = zero_crossings(bumpy, x - 0.05, gate=(y - 0.13, -np.ones_like(y)))
    assert np.all(nd.positions[..., 1] <= 0.13 + 1e-12)
    assert np.isclose(nd.total_length + gated.total_length, full.total_length, rtol=1e-9)


def test_gate_cut_points_in_one_face_are_not_chained():
    # one segment whose gate num/den is positive at both ends and negative in the middle: two pieces in the
    # same face that must stay two polylines
    m = Mesh([[0, 0, 0], [4, 0, 0], [0, 4, 0]], [[0, 1, 2]])
    x = m.V[:, 0]
    # the cut runs from (2, 0) to (0, 2); keep x < 0.5 or x > 1.5 along it
    ls = zero_crossings(m, [-1.0, 1.0, 1.0], gate=(x - 0.5, x - 1.5))
    assert len(ls) == 2 and ls.n_polylines == 2
    assert all(seg.kind == "face" for seg in (ls.segment(0).q, ls.segment(1).p))
    # the centroid where three segments meet is one point
    ang = np.radians([0, 120, 240])
    star = zero_crossings_unsigned(m, np.ones(3), np.c_[np.cos(ang), np.sin(ang), np.zeros(3)])
    assert len(np.unique(star.node_keys())) == 4


def test_per_corner_values_chain_across_edges(bumpy):
    x = bumpy.V[:, 0]
    rng = np.random.default_rng(1)
    corner = x[bumpy.F] - 0.05 + 1e-4 * rng.standard_normal(bumpy.F.shape)  # per-face, slightly inconsistent
    ls = zero_crossings(bumpy, corner)
    assert ls.n_polylines == 1 and not ls.polylines()[0].closed


def test_unsigned_crossings_do_not_depend_on_direction_signs(bumpy):
    rng = np.random.default_rng(4)
    n = bumpy.n_vertices
    D = np.tile([1.0, 0.2, 0.0], (n, 1))
    e = bumpy.V[:, 0] - 0.07  # a field along the fixed direction
    ref = zero_crossings(bumpy, e)
    flip = rng.choice([-1.0, 1.0], size=n)
    ls = zero_crossings_unsigned(bumpy, e * flip, D * flip[:, None], strength=np.abs(bumpy.V[:, 1]))
    assert np.array_equal(ls.faces, ref.faces)
    assert np.allclose(
        np.sort(ls.positions.reshape(-1, 3), axis=0), np.sort(ref.positions.reshape(-1, 3), axis=0)
    )
    flip2 = rng.choice([-1.0, 1.0], size=n)
    ls2 = zero_crossings_unsigned(bumpy, e * flip2, D * flip2[:, None], strength=np.abs(bumpy.V[:, 1]))
    assert np.array_equal(ls.bary, ls2.bary) and np.array_equal(ls.strength, ls2.strength)


def test_unsigned_three_crossings_meet_at_the_centroid():
    m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    # directions 120° apart: aligning per edge is not transitive, every edge crosses
    ang = np.radians([0, 120, 240])
    D = np.c_[np.cos(ang), np.sin(ang), np.zeros(3)]
    ls = zero_crossings_unsigned(m, np.array([1.0, 1.0, 1.0]), D)
    assert len(ls) == 3
    assert np.allclose(ls.positions[:, 1], [1 / 3, 1 / 3, 0])
    assert ls.segment(0).q.kind == "face"
    assert len(zero_crossings_unsigned(m, np.ones(3), D, max_angle=45.0)) == 0


def test_mesh_edge_lines_and_chaining_at_junctions():
    V, F = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0]], float), None
    F = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    m = Mesh(V, F)
    spokes = [m.edge_id(4, k) for k in range(4)]
    ls = mesh_edge_lines(m, spokes, strength=[1.0, 2.0, 3.0, 4.0], label="spoke")
    assert len(ls) == 4 and ls.n_polylines == 4  # vertex 4 is a junction of degree 4
    boundary = mesh_edge_lines(m, m.is_boundary_edge)
    (loop,) = boundary.polylines()
    assert loop.closed and len(loop.positions) == 4
    with pytest.raises(ValueError, match="faces"):
        mesh_edge_lines(m, [m.edge_id(0, 1)], faces=[2])


def test_line_integral_filter_keeps_whole_lines():
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], float)
    F = [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]]
    m = Mesh(V, F)
    long = mesh_edge_lines(m, [m.edge_id(0, 1), m.edge_id(1, 2)], strength=[1.0, 1.0], label="a")
    short = mesh_edge_lines(m, [m.edge_id(3, 4)], strength=[0.5], label="b")
    ls = LineSet.concatenate([long, short])
    assert ls.type_names == ("a", "b")
    assert np.allclose(sorted(ls.line_integrals()), [0.5, 2.0])
    assert len(ls.filter_integral(1.0)) == 2 and len(ls.filter_integral(0.4)) == 3
    assert len(ls.filter_integral(3.0)) == 0
    assert len(ls.filter_strength(0.75)) == 2
    assert len(ls.select("b")) == 1
    with pytest.raises(ValueError, match="label"):
        ls.select("c")
    # different types never chain, even through a shared vertex
    touching = mesh_edge_lines(m, [m.edge_id(1, 4)], label="b")
    assert LineSet.concatenate([long, touching]).n_polylines == 2


def test_length_scale_options(bumpy):
    bb = bumpy.bounding_box
    assert np.isclose(length_scale(bumpy), np.linalg.norm(bb[1] - bb[0]))
    assert np.isclose(length_scale(bumpy, "edge"), bumpy.mean_edge_length)
    fs = length_scale(bumpy, "feature_size")
    assert 0 < fs <= 0.025 * length_scale(bumpy)
    assert np.isclose(length_scale(bumpy.transformed(scale=3.0), "feature_size"), 3 * fs)
    with pytest.raises(ValueError, match="scale"):
        length_scale(bumpy, "huge")
    with pytest.raises(ValueError, match="scale"):
        length_scale(bumpy, -1.0)


def test_near_boundary_rings(bumpy):
    assert not near_boundary(bumpy, -1).any()
    assert np.array_equal(near_boundary(bumpy, 0), bumpy.is_boundary_vertex)
    assert near_boundary(bumpy, 1).sum() == 21 * 21 - 17 * 17


def test_extraction_input_validation(bumpy):
    n = bumpy.n_vertices
    with pytest.raises(ValueError, match="values"):
        zero_crossings(bumpy, np.zeros(n + 1))
    with pytest.raises(ValueError, match="values"):
        zero_crossings(bumpy, np.full(n, np.inf))
    with pytest.raises(ValueError, match="faces"):
        zero_crossings(bumpy, np.zeros(n), faces=[bumpy.n_faces])
    with pytest.raises(ValueError, match="gate"):
        zero_crossings(bumpy, np.zeros(n), gate=(np.zeros(n),) * 3)
    with pytest.raises(ValueError, match="directions"):
        zero_crossings_unsigned(bumpy, np.zeros(n), np.zeros((n, 2)))
    with pytest.raises(ValueError, match="max_angle"):
        zero_crossings_unsigned(bumpy, np.zeros(n), np.ones((n, 3)), max_angle=200)
    with pytest.raises(TypeError, match="mesh"):
        zero_crossings((bumpy.V, bumpy.F), np.zeros(n))


# ---------------------------------------------------------------------------------------------- LineSet


@pytest.fixture(scope="module")
def mixed(sphere_mesh):
    m = sphere_mesh
    a = zero_crossings(m, m.V[:, 0] - 0.3, strength=m.V[:, 1] ** 2, label="open")
    a = a.subset(a.positions[:, :, 2].min(axis=1) > -0.2)  # cut the loop open
    b = zero_crossings(m, m.V[:, 2] - 0.1, label="loop")
    flip = np.where(np.arange(m.n_vertices) % 2 == 0, 1.0, -1.0)
    c = zero_crossings_unsigned(
        m, (m.V[:, 1] - 0.5) * flip, np.tile([0, 1.0, 0], (m.n_vertices, 1)) * flip[:, None], label="loop"
    )
    return LineSet.concatenate(
        [a, b, c], meta={"method": "test", "params": {"t": (1, 2), "x": np.float64(0.5)}}
    )


def test_surface_points_are_valid_on_the_mesh(sphere_mesh, mixed):
    for i in range(len(mixed)):
        seg = mixed.segment(i)
        for p, P in ((seg.p, mixed.positions[i, 0]), (seg.q, mixed.positions[i, 1])):
            assert isinstance(p, SurfacePoint)
            assert set(p.verts) <= set(sphere_mesh.F[seg.face].tolist())
            assert np.allclose(p.position(sphere_mesh.V), P, atol=1e-12)
    assert len(mixed.surface_points()) == len(mixed)
    with pytest.raises(IndexError):
        mixed.segment(len(mixed))


def test_json_round_trip_is_exact(tmp_path, sphere_mesh, mixed):
    path = tmp_path / "lines.json"
    assert mixed.to_json(path) is None  # streamed to the file
    text = path.read_text()
    assert text == mixed.to_json()
    back = LineSet.from_json(path, mesh=sphere_mesh)
    for name in ("faces", "verts", "bary", "positions", "strength", "types"):
        assert np.array_equal(getattr(back, name), getattr(mixed, name)), name
    assert back.type_names == mixed.type_names
    assert back.meta == {"method": "test", "params": {"t": [1, 2], "x": 0.5}}
    assert LineSet.from_json(text).to_json() == text
    assert [p.closed for p in back.polylines()] == [p.closed for p in mixed.polylines()]


def test_json_errors(tmp_path, sphere_mesh, mixed):
    with pytest.raises(LineSetError, match="format"):
        LineSet.from_json('{"format": "something else"}')
    with pytest.raises(LineSetError, match="JSON"):
        LineSet.from_json("{not json")
    with pytest.raises(LineSetError, match="cannot read"):
        LineSet.from_json(tmp_path / "missing.json")
    other = Mesh(*(lambda s: (s.V, s.F))(dg.sphere(1.0, subdivisions=2)))
    with pytest.raises(LineSetError, match="mesh"):
        LineSet.from_json(mixed.to_json(), mesh=other)
    doc = json.loads(mixed.to_json())
    doc["positions"][0][0][0] += 1.0
    with pytest.raises(LineSetError, match="positions"):
        LineSet.from_json(json.dumps(doc), mesh=sphere_mesh)
    doc = json.loads(mixed.to_json())
    doc["bary"][0][0] = [0.5, 0.6, 0.0]
    with pytest.raises(LineSetError, match="bary"):
        LineSet.from_json(json.dumps(doc))


def read_obj_lines(path):
    V, L, groups = [], [], []
    group = None
    for line in path.read_text().splitlines():
        tok = line.split()
        if not tok or tok[0] == "#":
            continue
        if tok[0] == "v":
            V.append([float(t) for t in tok[1:4]])
        elif tok[0] == "g":
            group = tok[1]
        elif tok[0] == "l":
            L.append([int(t) - 1 for t in tok[1:]])
            groups.append(group)
    return np.array(V), L, groups


def read_vtk_lines(path):
    toks = path.read_text().split()
    i = toks.index("POINTS")
    n = int(toks[i + 1])
    P = np.array(toks[i + 3 : i + 3 + 3 * n], dtype=float).reshape(n, 3)
    j = toks.index("LINES")
    nl = int(toks[j + 1])
    pos, lines = j + 3, []
    for _ in range(nl):
        c = int(toks[pos])
        lines.append([int(t) for t in toks[pos + 1 : pos + 1 + c]])
        pos += c + 1
    k = toks.index("strength")
    S = np.array(toks[k + 5 : k + 5 + n], dtype=float)  # strength double 1 LOOKUP_TABLE default <values>
    return P, lines, S


def test_obj_and_vtk_positions_round_trip(tmp_path, mixed):
    polys = mixed.polylines()
    V, L, groups = read_obj_lines(mixed.to_obj(tmp_path / "l.obj") or tmp_path / "l.obj")
    P, lines, S = read_vtk_lines(mixed.to_vtk(tmp_path / "l.vtk") or tmp_path / "l.vtk")
    assert len(L) == len(lines) == len(polys)
    by_obj = {tuple(map(tuple, V[idx])) for idx in L}
    by_vtk = {tuple(map(tuple, P[idx])) for idx in lines}
    expect = {
        tuple(map(tuple, np.vstack([p.positions, p.positions[:1]]) if p.closed else p.positions))
        for p in polys
    }
    assert by_obj == expect == by_vtk  # exact: floats are written with repr
    assert sorted(groups) == sorted(p.label for p in polys)
    assert np.array_equal(S, np.concatenate([p.strength for p in polys]))


def test_vtk_file_reads_with_vtk(tmp_path, mixed):
    vtk = pytest.importorskip("vtk")
    path = tmp_path / "l.vtk"
    mixed.to_vtk(path)
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    poly = reader.GetOutput()
    assert poly.GetNumberOfLines() == mixed.n_polylines
    assert poly.GetNumberOfPoints() == sum(len(p.positions) for p in mixed.polylines())


def test_empty_line_set_exports(tmp_path, sphere_mesh):
    ls = LineSet.empty(sphere_mesh, ("ridge", "valley"))
    assert len(ls) == 0 and ls.n_polylines == 0 and ls.polylines() == []
    assert ls.filter_integral(1.0) is ls
    ls.to_obj(tmp_path / "e.obj")
    ls.to_vtk(tmp_path / "e.vtk")
    back = LineSet.from_json(ls.to_json(), mesh=sphere_mesh)
    assert len(back) == 0 and back.type_names == ("ridge", "valley")


def test_streamed_json_is_the_text_of_the_whole_set_across_chunks(tmp_path, sphere_mesh, mixed, monkeypatch):
    """The file written in chunks of segments is byte for byte ``to_json()``'s text, for chunk sizes that
    split the set anywhere, and for an empty set."""
    import meshlines.lines as lines_mod

    ls = mixed
    whole = ls.to_json()
    for chunk in (1, 2, 3, len(ls) - 1, len(ls), len(ls) + 5):
        monkeypatch.setattr(lines_mod, "_JSON_CHUNK", max(chunk, 1))
        path = tmp_path / f"c{chunk}.json"
        ls.to_json(path)
        assert path.read_text() == whole, chunk
    empty = mixed.subset(np.zeros(0, dtype=np.int64))
    empty.to_json(tmp_path / "empty.json")
    assert (tmp_path / "empty.json").read_text() == empty.to_json()
    assert len(LineSet.from_json(tmp_path / "empty.json")) == 0
