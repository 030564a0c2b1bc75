"""pyvista, trimesh and meshio interop: exact round trips, file reading, helpful hints for foreign layouts."""

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve
from meshlines.initial_curves import dijkstra_curve
from meshlines.io import read_mesh
from meshlines.testing import icosphere, torus


def _mesh():
    # a torus with jittered float64 coordinates: every bit of V matters, faces in a non-trivial order
    m = torus(12, 7)
    V = m.V + np.random.default_rng(5).normal(scale=1e-3, size=m.V.shape)
    F = np.random.default_rng(6).permutation(m.F)
    return Mesh(V, F, name="jittered torus")


def _identical(a, b):
    assert a.V.dtype == b.V.dtype == np.float64 and a.F.dtype == b.F.dtype == np.int64
    assert np.array_equal(a.V, b.V) and np.array_equal(a.F, b.F)  # bit-identical, same order and orientation
    assert a.V.tobytes() == b.V.tobytes()


def test_pyvista_round_trip_is_bit_identical():
    pv = pytest.importorskip("pyvista", reason="pyvista is not installed (the 'render' extra)")
    m = _mesh()
    poly = m.to_pyvista()
    assert isinstance(poly, pv.PolyData) and poly.n_points == m.n_vertices and poly.n_cells == m.n_faces
    assert np.array_equal(poly.regular_faces, m.F)
    back = Mesh.from_pyvista(poly, name="back")
    _identical(m, back)
    assert back.name == "back"
    # a pyvista-made surface, through meshlines and back
    sphere = pv.Sphere(theta_resolution=12, phi_resolution=9)
    again = Mesh.from_pyvista(sphere).to_pyvista()
    assert np.array_equal(again.points, sphere.points) and np.array_equal(
        again.regular_faces, sphere.regular_faces
    )
    # a triangle UnstructuredGrid is a surface too
    _identical(m, Mesh.from_pyvista(poly.cast_to_unstructured_grid()))


def test_pyvista_refusals_name_the_problem():
    pv = pytest.importorskip("pyvista", reason="pyvista is not installed (the 'render' extra)")
    quads = pv.Plane(i_resolution=2, j_resolution=2)
    with pytest.raises(ValueError, match="triangulate"):
        Mesh.from_pyvista(quads)
    assert Mesh.from_pyvista(quads.triangulate()).n_faces == 8
    with pytest.raises(ValueError, match="TETRA"):
        Mesh.from_pyvista(pv.ImageData(dimensions=(3, 3, 3)).triangulate())
    with pytest.raises(TypeError, match="PolyData"):
        Mesh.from_pyvista(np.zeros((3, 3)))


def test_trimesh_round_trip_is_bit_identical():
    tm = pytest.importorskip("trimesh", reason="trimesh is not installed (the 'interop' extra)")
    m = _mesh()
    obj = m.to_trimesh()
    assert isinstance(obj, tm.Trimesh)
    _identical(m, Mesh.from_trimesh(obj))
    _identical(m, Mesh(obj))  # Mesh(trimesh_obj) works too
    # a trimesh-made surface, through meshlines and back
    ico = tm.creation.icosphere(subdivisions=2)
    back = Mesh.from_trimesh(ico).to_trimesh()
    assert np.array_equal(back.vertices, ico.vertices) and np.array_equal(back.faces, ico.faces)
    assert abs(Mesh.from_trimesh(ico).face_areas.sum() - ico.area) < 1e-12 * ico.area
    with pytest.raises(TypeError, match="Trimesh"):
        Mesh.from_trimesh("not a mesh")


def test_curve_and_line_set_to_pyvista():
    pytest.importorskip("pyvista", reason="pyvista is not installed (the 'render' extra)")
    from meshlines.lines import zero_crossings

    m = icosphere(2)
    c = dijkstra_curve(m, [0, 40, 100], closed=True)
    poly = c.to_pyvista()
    assert np.array_equal(poly.points, c.positions)
    assert poly.lines.tolist() == [len(c) + 1, *range(len(c)), 0]  # closed: back to the first point
    assert poly.point_data["kind"].tolist() == [0] * len(c)
    open_curve = SurfaceCurve(m, c.points[:5])
    assert open_curve.to_pyvista().lines.tolist() == [5, 0, 1, 2, 3, 4]

    ls = zero_crossings(m, m.V[:, 2] - 0.1, label="z=0.1")
    lp = ls.to_pyvista()
    assert lp.n_cells == len(ls) and lp.n_points == 2 * len(ls)
    assert np.array_equal(lp.points.reshape(-1, 2, 3), ls.positions)
    assert np.array_equal(lp.point_data["strength"].reshape(-1, 2), ls.strength)
    assert lp.cell_data["type"].tolist() == ls.types.tolist()
    # every segment end lies on the plane z = 0.1 (the level set it came from)
    assert np.allclose(lp.points[:, 2], 0.1, atol=1e-12)


def test_vtu_and_gmsh_files_read_through_meshio(tmp_path):
    meshio = pytest.importorskip("meshio", reason="meshio is not installed (the 'interop' extra)")
    m = _mesh()
    p = tmp_path / "t.vtu"
    meshio.Mesh(np.asarray(m.V), [("triangle", np.asarray(m.F))]).write(p)
    V, F = read_mesh(p)
    assert np.array_equal(V, m.V) and np.array_equal(F, m.F)
    _identical(m, Mesh.from_file(p))
    # quads are split in two triangles, 2D points get z = 0, vertex/line cells are ignored
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [2, 0], [2, 1]], dtype=float)
    cells = [
        ("quad", np.array([[0, 1, 2, 3]])),
        ("triangle", np.array([[1, 4, 5]])),
        ("line", np.array([[0, 1]])),
    ]
    q = tmp_path / "q.vtu"
    meshio.Mesh(pts, cells).write(q)
    V, F = read_mesh(q)
    assert V.shape == (6, 3) and not V[:, 2].any()
    assert sorted(map(tuple, F.tolist())) == [(0, 1, 2), (0, 2, 3), (1, 4, 5)]
    # a volume mesh has no surface cells: the message says what the file holds
    tet = tmp_path / "tet.vtu"
    meshio.Mesh(np.eye(4, 3), [("tetra", np.array([[0, 1, 2, 3]]))]).write(tet)
    with pytest.raises(ValueError, match=r"tet\.vtu: no triangle or quad cells.*tetra"):
        read_mesh(tet)
    # the strict readers still own their formats, and a missing file is FileNotFoundError
    with pytest.raises(FileNotFoundError):
        read_mesh(tmp_path / "missing.vtu")
    with pytest.raises(ValueError, match="unsupported file extension '.xyz'.*with meshio: .*vtu"):
        (tmp_path / "a.xyz").write_text("1 2 3\n")
        read_mesh(tmp_path / "a.xyz")


def test_glb_reads_through_trimesh(tmp_path):
    tm = pytest.importorskip("trimesh", reason="trimesh is not installed (the 'interop' extra)")
    ico = tm.creation.icosphere(subdivisions=1)
    p = tmp_path / "ico.glb"
    ico.export(p)
    m = Mesh.from_file(p)
    assert (m.n_vertices, m.n_faces) == (len(ico.vertices), len(ico.faces))
    assert np.allclose(m.V, ico.vertices, rtol=0, atol=1e-6)  # glTF stores float32 positions


def test_foreign_layouts_get_a_hint():
    m = icosphere(1)
    flat = np.column_stack([np.full(m.n_faces, 3), m.F]).ravel()  # pyvista's / VTK's face array
    with pytest.raises(ValueError, match=r"reshape\(-1, 4\)\[:, 1:\].*from_pyvista"):
        Mesh(m.V, flat)
    with pytest.raises(ValueError, match=r"reshape\(-1, 3\)"):
        Mesh(m.V, m.F.ravel())
    pv = pytest.importorskip("pyvista", reason="pyvista is not installed (the 'render' extra)")
    # one surface object instead of (V, F) is taken apart; anything else without F says what is missing
    _identical(m, Mesh(m.to_pyvista()))
    with pytest.raises(TypeError, match="F: the faces are required"):
        Mesh(m.V)
    with pytest.raises((TypeError, ValueError), match="Mesh.from_pyvista"):
        Mesh(m.to_pyvista(), m.F)
    # the hint does not change valid input
    assert Mesh(m.V, flat.reshape(-1, 4)[:, 1:]).n_faces == m.n_faces
    assert pv is not None
