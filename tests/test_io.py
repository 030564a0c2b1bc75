"""Tests for meshlines.io: round trips, format details, welding, hostile files and the shared test meshes."""

from __future__ import annotations

import os
import re
import struct
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from meshlines.io import MeshIOError, read_mesh, write_mesh

# ------------------------------------------------------------------------------------------------------------
# small generated meshes
# ------------------------------------------------------------------------------------------------------------


def octahedron():
    V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    F = np.array(
        [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]],
        dtype=np.int64,
    )
    return V, F


def grid(n=3, seed=0):
    """An n x n vertex grid in the plane with awkward float coordinates (to exercise repr precision)."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float), indexing="ij")
    V = np.column_stack([x.ravel() / 3.0, y.ravel() / 7.0, rng.normal(size=n * n) * 1e-3])
    V[0, 2] = -0.0
    V[1, 2] = 1e-310  # subnormal
    V[2, 2] = 12345678.901234567
    F = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1
            F += [[a, b, c], [a, c, d]]
    return V, np.array(F, dtype=np.int64)


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def write_binary_stl(path, corners, header=b"meshlines test"):
    corners = np.asarray(corners, dtype="<f4").reshape(-1, 3, 3)
    with open(path, "wb") as fh:
        fh.write(header.ljust(80, b" "))
        fh.write(struct.pack("<I", len(corners)))
        for tri in corners:
            fh.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            fh.write(tri.tobytes())
            fh.write(b"\x00\x00")


TET_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])  # outward orientation, volume +1/6


# ------------------------------------------------------------------------------------------------------------
# round trips
# ------------------------------------------------------------------------------------------------------------

TEXT_AND_VTK = [".off", ".obj", ".ply", ".OFF", ".Obj", ".vtk", ".vtp"]


@pytest.mark.parametrize("ext", TEXT_AND_VTK)
@pytest.mark.parametrize("mesh", [octahedron, grid], ids=["octahedron", "grid"])
def test_round_trip_exact(tmp_path, ext, mesh):
    if ext in (".vtk", ".vtp"):
        pytest.importorskip("vtkmodules")
    V, F = mesh()
    p = tmp_path / f"m{ext}"
    write_mesh(p, V, F)
    V2, F2 = read_mesh(p)
    assert V2.dtype == np.float64 and F2.dtype == np.int64
    assert V2.flags.c_contiguous and F2.flags.c_contiguous
    # bit-exact coordinates, including -0.0 and a subnormal
    assert np.array_equal(V2.view(np.uint64), V.view(np.uint64))
    assert np.array_equal(F2, F)


def test_round_trip_accepts_str_and_lists(tmp_path):
    V, F = octahedron()
    p = str(tmp_path / "m.off")
    write_mesh(p, V.tolist(), F.tolist())
    V2, F2 = read_mesh(p)
    assert np.array_equal(V2, V) and np.array_equal(F2, F)


def test_round_trip_stl_welds_back(tmp_path):
    V, F = grid(4)
    p = tmp_path / "g.stl"
    write_mesh(p, V, F)
    assert p.stat().st_size == 84 + 50 * len(F)
    V2, F2 = read_mesh(p)
    assert V2.shape == V.shape and F2.shape == F.shape
    # every corner lands on the float32-rounded original position, in the same face order and orientation
    V32 = V.astype(np.float32).astype(np.float64)
    assert np.array_equal(V2[F2], V32[F])
    # first-use order: vertices appear in the order the faces first reference them
    first_use = list(dict.fromkeys(F.ravel().tolist()))
    assert np.array_equal(V2, V32[first_use])
    soup_V, soup_F = read_mesh(p, weld=False)
    assert soup_V.shape == (3 * len(F), 3) and np.array_equal(soup_F, np.arange(3 * len(F)).reshape(-1, 3))


def test_written_stl_normals_are_unit_outward(tmp_path):
    p = tmp_path / "tet.stl"
    write_mesh(p, TET_V, TET_F)
    rec = np.frombuffer(p.read_bytes(), dtype=np.dtype([("n", "<f4", 3), ("c", "<f4", (3, 3)), ("a", "<u2")]),
                        count=4, offset=84)  # fmt: skip
    assert np.allclose(np.linalg.norm(rec["n"], axis=1), 1.0)
    centre = TET_V.mean(axis=0)
    assert np.all(np.einsum("ij,ij->i", rec["n"], rec["c"].mean(axis=1) - centre) > 0)


def test_written_files_are_what_they_claim(tmp_path):
    V, F = octahedron()
    write_mesh(tmp_path / "a.off", V, F)
    write_mesh(tmp_path / "a.ply", V, F)
    write_mesh(tmp_path / "a.obj", V, F)
    off = (tmp_path / "a.off").read_text().splitlines()
    assert off[0] == "OFF" and off[1] == "6 8 0" and off[8] == "3 0 2 4"
    ply = (tmp_path / "a.ply").read_text()
    assert ply.startswith("ply\nformat ascii 1.0\n") and "element face 8\n" in ply
    obj = (tmp_path / "a.obj").read_text().splitlines()
    assert "f 1 3 5" in obj  # 1-based


# ------------------------------------------------------------------------------------------------------------
# STL details and welding
# ------------------------------------------------------------------------------------------------------------


def test_stl_tetrahedron_soup_welds_to_four(tmp_path):
    p = tmp_path / "tet.stl"
    write_binary_stl(p, TET_V[TET_F])
    V, F = read_mesh(p)
    assert V.shape == (4, 3) and F.shape == (4, 3)
    assert np.array_equal(V[F], TET_V[TET_F])  # faces still index the right corners
    assert signed_volume(V, F) == pytest.approx(1 / 6)  # orientation kept
    assert np.array_equal(np.sort(np.unique(F)), np.arange(4))
    V12, F12 = read_mesh(p, weld=False)
    assert V12.shape == (12, 3) and np.array_equal(F12, np.arange(12).reshape(4, 3))


def test_binary_stl_with_solid_header_is_binary(tmp_path):
    p = tmp_path / "tet.stl"
    write_binary_stl(p, TET_V[TET_F], header=b"solid pretending to be ascii")
    V, F = read_mesh(p)
    assert V.shape == (4, 3) and np.array_equal(V[F], TET_V[TET_F])


def test_ascii_stl(tmp_path):
    lines = ["solid tet"]
    for tri in TET_V[TET_F]:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {x:.17g} {y:.17g} {z:.17g}" for x, y, z in tri]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid tet")
    p = tmp_path / "tet.STL"
    p.write_text("\n".join(lines) + "\n")
    V, F = read_mesh(p)
    assert V.shape == (4, 3) and np.array_equal(V[F], TET_V[TET_F])
    assert signed_volume(V, F) == pytest.approx(1 / 6)


def test_ascii_stl_quad_facet_is_fan_triangulated(tmp_path):
    p = tmp_path / "quad.stl"
    p.write_text(
        "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid q\n"
    )
    V, F = read_mesh(p)
    assert np.array_equal(F, [[0, 1, 2], [0, 2, 3]])


def test_weld_tolerance(tmp_path):
    corners = TET_V[TET_F].copy()
    corners[1, 0] += 1e-9  # one corner slightly off: exact welding leaves it separate
    corners[2, 1] += 2e-9
    p = tmp_path / "noisy.obj"
    with open(p, "w") as fh:
        for c in corners.reshape(-1, 3):
            fh.write("v %.17g %.17g %.17g\n" % tuple(c))
        for t in range(4):
            fh.write(f"f {3 * t + 1} {3 * t + 2} {3 * t + 3}\n")
    V, F = read_mesh(p)
    assert V.shape == (12, 3)  # OBJ is never welded by default
    Ve, Fe = read_mesh(p, weld=True)
    assert Ve.shape == (6, 3)  # exact: the two moved corners stay apart
    Vt, Ft = read_mesh(p, weld_tol=1e-6)  # a tolerance implies welding
    assert Vt.shape == (4, 3)
    assert np.allclose(Vt[Ft], TET_V[TET_F], atol=1e-8)
    assert signed_volume(Vt, Ft) == pytest.approx(1 / 6)


def test_weld_merges_signed_zero(tmp_path):
    p = tmp_path / "z.obj"
    p.write_text("v 0 0 0\nv -0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 4\nf 2 4 3\n")
    V, F = read_mesh(p, weld=True)
    assert V.shape == (3, 3) and np.array_equal(F, [[0, 1, 2], [0, 2, 1]])


def test_weld_arguments_are_validated(tmp_path):
    p = tmp_path / "m.off"
    write_mesh(p, *octahedron())
    with pytest.raises(TypeError, match="weld"):
        read_mesh(p, weld="yes")
    with pytest.raises(ValueError, match="weld_tol"):
        read_mesh(p, weld_tol=-1.0)
    with pytest.raises(ValueError, match="weld_tol"):
        read_mesh(p, weld_tol=float("nan"))
    with pytest.raises(ValueError, match="weld=False"):
        read_mesh(p, weld=False, weld_tol=1e-3)


# ------------------------------------------------------------------------------------------------------------
# OFF details
# ------------------------------------------------------------------------------------------------------------


CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
CUBE_Q = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])


def test_off_quads_are_fan_triangulated(tmp_path):
    lines = ["OFF", "# a cube with quads", f"{len(CUBE_V)} {len(CUBE_Q)} 12", ""]
    lines += [" ".join(map(str, v)) + "   # vertex" for v in CUBE_V]
    lines += ["4 " + " ".join(map(str, q)) for q in CUBE_Q]
    p = tmp_path / "cube.off"
    p.write_text("\n".join(lines) + "\n")
    V, F = read_mesh(p)
    assert np.array_equal(V, CUBE_V)
    assert F.shape == (12, 3)
    expected = np.concatenate([[[q[0], q[1], q[2]], [q[0], q[2], q[3]]] for q in CUBE_Q])
    assert np.array_equal(F, expected)
    assert signed_volume(V, F) == pytest.approx(1.0)


def test_off_mixed_polygons_keep_order(tmp_path):
    p = tmp_path / "mixed.off"
    p.write_text("OFF 6 3 0\n0 0 0\n1 0 0\n2 0 1\n1 1 0\n0 1 0\n2 2 2\n3 0 1 4\n5 1 2 5 3 4\n3 0 4 5\n")
    V, F = read_mesh(p)
    assert np.array_equal(F, [[0, 1, 4], [1, 2, 5], [1, 5, 3], [1, 3, 4], [0, 4, 5]])


@pytest.mark.parametrize(
    "header, vertex_extra, face_extra",
    [("COFF", " 255 0 0 255", ""), ("NOFF", " 0 0 1", ""), ("CNOFF", " 0 0 1 0.5 0.5 0.5", " 1 0 0")],
)
def test_off_variants_ignore_extra_values(tmp_path, header, vertex_extra, face_extra):
    lines = [header, f"{len(TET_V)} {len(TET_F)} 6"]
    lines += [" ".join(repr(float(x)) for x in v) + vertex_extra for v in TET_V]
    lines += ["3 " + " ".join(map(str, f)) + face_extra for f in TET_F]
    p = tmp_path / "tet.off"
    p.write_text("\r\n".join(lines) + "\r\n")  # CRLF line endings too
    V, F = read_mesh(p)
    assert np.array_equal(V, TET_V) and np.array_equal(F, TET_F)


def test_unreferenced_vertices_are_kept(tmp_path):
    p = tmp_path / "u.off"
    p.write_text("OFF\n5 1 0\n9 9 9\n0 0 0\n1 0 0\n0 1 0\n8 8 8\n3 1 2 3\n")
    V, F = read_mesh(p)
    assert V.shape == (5, 3) and np.array_equal(F, [[1, 2, 3]])
    assert np.array_equal(V[0], [9, 9, 9])


def test_off_duplicate_positions_not_welded(tmp_path):
    p = tmp_path / "dup.off"
    p.write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n3 0 1 2\n3 0 2 3\n")
    V, F = read_mesh(p)
    assert V.shape == (4, 3) and np.array_equal(F, [[0, 1, 2], [0, 2, 3]])
    Vw, Fw = read_mesh(p, weld=True)
    assert Vw.shape == (3, 3) and np.array_equal(Fw, [[0, 1, 2], [0, 2, 1]])


# ------------------------------------------------------------------------------------------------------------
# OBJ details
# ------------------------------------------------------------------------------------------------------------


def test_obj_slash_forms_and_ignored_statements(tmp_path):
    p = tmp_path / "m.obj"
    p.write_text(
        "# comment\nmtllib m.mtl\no thing\ng group\ns 1\nusemtl red\n"
        "v 0 0 0\nv 1 0 0 1.0\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 1 0 0\nvn 0 1 0\nvp 0.5\n"
        "f 1/1/1 3/3/3 2/2/2\n"
        "f 1//1 2//2 4//3\n"
        "f 2/2 3/3 \\\n 4/1\n"
        "l 1 2\n"
        "f 1 4 3 # trailing comment\n"
    )
    V, F = read_mesh(p)
    assert np.array_equal(V, TET_V)
    assert np.array_equal(F, TET_F)


def test_obj_negative_indices(tmp_path):
    p = tmp_path / "neg.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -1 -2\nv 0 0 1\nf -4 -3 -1\nf 2 3 -1\nf -4 -1 -2\n")
    V, F = read_mesh(p)
    assert np.array_equal(V, TET_V)
    assert np.array_equal(F, TET_F)
    assert signed_volume(V, F) == pytest.approx(1 / 6)


def test_obj_polygon_fan(tmp_path):
    p = tmp_path / "pent.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 2 0\nv -0.5 1 0\nf 1 2 3 4 5\n")
    _, F = read_mesh(p)
    assert np.array_equal(F, [[0, 1, 2], [0, 2, 3], [0, 3, 4]])


# ------------------------------------------------------------------------------------------------------------
# PLY details
# ------------------------------------------------------------------------------------------------------------


def _ply_header(fmt, n_v, n_f, vertex_props, face_props, extra_elements=()):
    lines = ["ply", f"format {fmt} 1.0", "comment test file", "obj_info nothing", f"element vertex {n_v}"]
    lines += [f"property {p}" for p in vertex_props]
    for el, count, props in extra_elements:
        lines.append(f"element {el} {count}")
        lines += [f"property {p}" for p in props]
    lines.append(f"element face {n_f}")
    lines += [f"property {p}" for p in face_props]
    lines.append("end_header")
    return ("\n".join(lines) + "\n").encode("ascii")


@pytest.mark.parametrize("endian", ["<", ">"])
def test_binary_ply_with_extra_properties(tmp_path, endian):
    fmt = "binary_little_endian" if endian == "<" else "binary_big_endian"
    V, F = octahedron()
    header = _ply_header(
        fmt,
        len(V),
        len(F),
        ["double x", "float confidence", "double y", "double z", "uchar red", "list uchar int tags"],
        ["uchar flags", "list uchar int vertex_indices", "float quality", "list int short extra"],
        extra_elements=[("material", 2, ["float shininess", "list ushort uint ids"])],
    )
    body = bytearray()
    for i, (x, y, z) in enumerate(V):
        body += struct.pack(endian + "dfddB", x, 0.5 * i, y, z, 200)
        body += struct.pack(endian + "B2i", 2, -i, i)  # a per-vertex list that must be skipped
    for s in range(2):
        body += struct.pack(endian + "fH", 1.5, s) + struct.pack(endian + f"{s}I", *range(s))
    for j, f in enumerate(F):
        body += struct.pack(endian + "BB3if", j, 3, *f, 0.25)
        body += struct.pack(endian + "i" + "h" * (j % 3), j % 3, *range(j % 3))  # varying length
    p = tmp_path / "m.ply"
    p.write_bytes(header + bytes(body))
    V2, F2 = read_mesh(p)
    assert np.array_equal(V2, V) and np.array_equal(F2, F)


@pytest.mark.parametrize(
    "count_t, index_t, code",
    [("uchar", "int", "Bi"), ("int", "uint", "iI"), ("ushort", "short", "Hh"), ("char", "uchar", "bB")],
)
def test_binary_ply_list_types(tmp_path, count_t, index_t, code):
    V, F = octahedron()
    header = _ply_header(
        "binary_little_endian", len(V), len(F), ["float x", "float y", "float z"],
        [f"list {count_t} {index_t} vertex_index"],
    )  # fmt: skip
    body = b"".join(struct.pack("<3f", *v) for v in V)
    body += b"".join(struct.pack("<" + code[0] + 3 * code[1], 3, *f) for f in F)
    p = tmp_path / "m.ply"
    p.write_bytes(header + body)
    V2, F2 = read_mesh(p)
    assert np.array_equal(V2, V) and np.array_equal(F2, F)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_ply_mixed_polygons(tmp_path, fmt):
    header = _ply_header(fmt, len(CUBE_V), 7, ["float x", "float y", "float z"],
                         ["list uchar int vertex_indices"])  # fmt: skip
    polys = [list(q) for q in CUBE_Q[:5]] + [[1, 5, 7], [1, 7, 3]]
    if fmt == "ascii":
        body = "".join(" ".join(map(str, v)) + "\n" for v in CUBE_V)
        body += "".join(f"{len(q)} " + " ".join(map(str, q)) + "\n" for q in polys)
        data = header + body.encode()
    else:
        data = header + b"".join(struct.pack("<3f", *v) for v in CUBE_V)
        data += b"".join(struct.pack(f"<B{len(q)}i", len(q), *q) for q in polys)
    p = tmp_path / "cube.ply"
    p.write_bytes(data)
    V, F = read_mesh(p)
    assert np.array_equal(V, CUBE_V)
    assert F.shape == (12, 3)
    assert signed_volume(V, F) == pytest.approx(1.0)
    assert np.array_equal(F[:2], [[0, 1, 3], [0, 3, 2]])


def test_ascii_ply_int_coordinates_and_extra_props(tmp_path):
    header = _ply_header("ascii", 4, 4, ["int x", "uchar nx", "short y", "double z"],
                         ["list uchar uint vertex_indices", "uchar red"])  # fmt: skip
    body = "".join(f"{int(v[0])} 7 {int(v[1])} {float(v[2])!r}\n" for v in TET_V)
    body += "".join("3 " + " ".join(map(str, f)) + " 255\n" for f in TET_F)
    p = tmp_path / "tet.ply"
    p.write_bytes(header + body.encode())
    V, F = read_mesh(p)
    assert np.array_equal(V, TET_V) and np.array_equal(F, TET_F)


# ------------------------------------------------------------------------------------------------------------
# VTK details
# ------------------------------------------------------------------------------------------------------------


def _vtk_polydata(V, polys, lines=()):
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    pts = vtkPoints()
    for v in V:
        pts.InsertNextPoint(*map(float, v))
    cells = vtkCellArray()
    for q in polys:
        cells.InsertNextCell(len(q), [int(i) for i in q])
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    if lines:
        ln = vtkCellArray()
        for q in lines:
            ln.InsertNextCell(len(q), [int(i) for i in q])
        pd.SetLines(ln)
    return pd


@pytest.mark.parametrize("ext", [".vtk", ".vtp"])
def test_vtk_quads_are_fan_triangulated(tmp_path, ext):
    pytest.importorskip("vtkmodules")
    from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    w = vtkPolyDataWriter() if ext == ".vtk" else vtkXMLPolyDataWriter()
    p = tmp_path / f"cube{ext}"
    w.SetFileName(str(p))
    w.SetInputData(_vtk_polydata(CUBE_V, CUBE_Q))
    assert w.Write() == 1
    V, F = read_mesh(p)
    assert np.array_equal(V, CUBE_V) and F.shape == (12, 3)
    assert signed_volume(V, F) == pytest.approx(1.0)


def test_vtk_rejects_non_surface_cells(tmp_path):
    pytest.importorskip("vtkmodules")
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkUnstructuredGrid
    from vtkmodules.vtkIOLegacy import vtkPolyDataWriter, vtkUnstructuredGridWriter

    p = tmp_path / "lines.vtk"
    w = vtkPolyDataWriter()
    w.SetFileName(str(p))
    w.SetInputData(_vtk_polydata(TET_V, TET_F, lines=[[0, 1]]))
    assert w.Write() == 1
    with pytest.raises(MeshIOError, match="1 line cells"):
        read_mesh(p)

    grid_ = vtkUnstructuredGrid()
    pts = vtkPoints()
    for v in TET_V:
        pts.InsertNextPoint(*v)
    grid_.SetPoints(pts)
    grid_.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
    p = tmp_path / "tet.vtk"
    w = vtkUnstructuredGridWriter()
    w.SetFileName(str(p))
    w.SetInputData(grid_)
    assert w.Write() == 1
    with pytest.raises(MeshIOError, match="not triangles or polygons"):
        read_mesh(p)


@pytest.mark.parametrize(
    "ext, content",
    [
        (".vtk", b"# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 1\n"),
        (".vtk", b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 999999999999 float\n"),
        (".vtk", b"# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"),
        (".vtk", b"\x89PNG\r\n\x1a\n\x00\x00"),
        (".vtp", b"<?xml version='1.0'?><VTKFile type='PolyData'>garbage"),
        (".vtp", b"hello"),
    ],
)
def test_vtk_bad_files(tmp_path, ext, content):
    pytest.importorskip("vtkmodules")
    p = tmp_path / f"bad{ext}"
    p.write_bytes(content)
    _raises(p, ".")


def _vtk_variants(tmp_path):
    """The octahedron written by VTK itself in several legacy and XML encodings: {key: path}."""
    from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    pd = _vtk_polydata(*octahedron())
    files = {}
    legacy = [("legacy51b", True, None), ("legacy42b", True, 42), ("legacy42a", False, 42)]
    for key, binary, version in legacy:
        w = vtkPolyDataWriter()
        if binary:
            w.SetFileTypeToBinary()
        if version:
            w.SetFileVersion(version)
        files[key] = tmp_path / f"{key}.vtk"
        w.SetFileName(str(files[key]))
        w.SetInputData(pd)
        assert w.Write() == 1
    xml = [
        ("vtp_b64z", "Appended", True, True),
        ("vtp_rawz", "Appended", False, True),
        ("vtp_rawu", "Appended", False, False),
        ("vtp_inline", "Binary", True, True),
        ("vtp_ascii", "Ascii", False, False),
    ]
    for key, mode, encode, compress in xml:
        w = vtkXMLPolyDataWriter()
        getattr(w, f"SetDataModeTo{mode}")()
        w.SetEncodeAppendedData(encode)
        if not compress:
            w.SetCompressorTypeToNone()
        files[key] = tmp_path / f"{key}.vtp"
        w.SetFileName(str(files[key]))
        w.SetInputData(pd)
        assert w.Write() == 1
    return files


def test_vtk_encodings_read_back(tmp_path):
    pytest.importorskip("vtkmodules")
    V0, F0 = octahedron()
    for key, path in _vtk_variants(tmp_path).items():
        V, F = read_mesh(path)
        tol = 1e-9 if key == "legacy42a" else 0  # ASCII legacy keeps 11 digits
        assert np.allclose(V, V0, atol=tol, rtol=0) and np.array_equal(F, F0), key


def _appended_start(data):
    m = re.search(rb"<AppendedData[^>]*>\s*_", data)
    return m.end()


def _corruptions(files):
    """Damaged copies of VTK files.

    Some (a zero compression block size, a version line that disagrees with the cell layout) crash VTK's own
    readers unless meshlines catches them first; the rest must fail cleanly too.
    """
    out = {}

    def put(key, data):
        out[key] = data

    b = files["legacy51b"].read_bytes()
    put("version_says_old_layout.vtk", b.replace(b"Version 5.1", b"Version 4.2", 1))
    i = b.index(b"\n", b.index(b"OFFSETS")) + 1
    put("first_offset_not_zero.vtk", b[:i] + struct.pack(">i", 7) + b[i + 4 :])
    b = files["legacy42b"].read_bytes()
    i = b.index(b"\n", b.index(b"POLYGONS")) + 1
    put("record_count_huge.vtk", b[:i] + struct.pack(">i", 1000) + b[i + 4 :])
    put("record_index_out_of_range.vtk", b[: i + 4] + struct.pack(">i", 99) + b[i + 8 :])
    put("record_count_zero.vtk", b[:i] + struct.pack(">i", 0) + b[i + 4 :])
    b = files["legacy42a"].read_bytes()
    put("keyword_glued_to_count.vtk", b.replace(b"POLYGONS ", b"POLYGONS\xe6", 1))
    b = files["vtp_rawz"].read_bytes()
    s = _appended_start(b)  # first array (Points): [n_blocks, block_size, last_size, compressed sizes...]
    put("block_size_zero.vtp", b[: s + 4] + struct.pack("<I", 0) + b[s + 8 :])
    put("last_block_huge.vtp", b[: s + 8] + struct.pack("<I", 2**31) + b[s + 12 :])
    put("bytes_deleted_inside.vtp", b[: s + 200] + b[s + 218 :])
    b = files["vtp_rawu"].read_bytes()
    s = _appended_start(b)
    last = int(re.findall(rb'offset="(\d+)"', b)[-1])  # the Polys offsets array
    put("cell_offset_garbage.vtp", b[: s + last + 4] + struct.pack("<q", 10**6) + b[s + last + 12 :])
    b = files["vtp_b64z"].read_bytes()
    s = _appended_start(b)
    put("invalid_base64_byte.vtp", b[: s + 40] + b"\x0e" + b[s + 40 :])
    put("junk_before_underscore.vtp", re.sub(rb"(<AppendedData[^>]*>)(\s*)_", rb"\g<1>0\g<2>_", b))
    put("truncated.vtp", b[:-80])
    return out


def test_corrupt_vtk_files_raise_instead_of_crashing(tmp_path):
    """Each damaged file must give MeshIOError; run in a child process so a crash cannot kill the suite."""
    pytest.importorskip("vtkmodules")
    paths = []
    for key, data in _corruptions(_vtk_variants(tmp_path)).items():
        p = tmp_path / key
        p.write_bytes(data)
        paths.append(str(p))
    code = (
        "import sys\nfrom meshlines.io import read_mesh, MeshIOError\n"
        "for p in sys.argv[1:]:\n"
        "    print('reading', p, flush=True)\n"
        "    try:\n        read_mesh(p)\n        print('accepted', p, flush=True)\n"
        "    except MeshIOError as e:\n        print('MeshIOError', e, flush=True)\n"
        "    except Exception as e:\n        print('wrong', type(e).__name__, p, flush=True)\n"
    )
    res = subprocess.run([sys.executable, "-c", code, *paths], capture_output=True, timeout=120, cwd=tmp_path)
    out = res.stdout.decode(errors="replace").splitlines()
    assert res.returncode == 0, f"reader crashed (exit {res.returncode}) after: {out[-1:]}"
    results = [ln for ln in out if not ln.startswith("reading ")]
    assert len(results) == len(paths)
    assert all(ln.startswith("MeshIOError") for ln in results), results
    for p, ln in zip(paths, results, strict=True):
        assert p in ln


def test_vtk_missing_raises_import_error_naming_extra(tmp_path, monkeypatch):
    for key in list(sys.modules):
        if key == "vtkmodules" or key.startswith("vtkmodules.") or key == "vtk":
            monkeypatch.setitem(sys.modules, key, None)
    monkeypatch.setitem(sys.modules, "vtkmodules", None)
    V, F = octahedron()
    for ext in (".vtk", ".vtp"):
        with pytest.raises(ImportError, match=r"pip install meshlines\[render\]"):
            write_mesh(tmp_path / f"m{ext}", V, F)
        with pytest.raises(ImportError, match=r"install the 'render' extra"):
            read_mesh(tmp_path / f"m{ext}")


# ------------------------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------------------------


def _raises(path, match):
    """read_mesh must raise MeshIOError naming the path and matching ``match``."""
    with pytest.raises(MeshIOError) as info:
        read_mesh(path)
    msg = str(info.value)
    assert msg.startswith(str(path) + ": "), msg
    assert info.value.path == str(path)
    assert re.search(match, msg), msg
    return info.value


def test_missing_file(tmp_path):
    p = tmp_path / "nope.off"
    with pytest.raises(FileNotFoundError, match="nope.off"):
        read_mesh(p)


def test_unknown_extension(tmp_path):
    p = tmp_path / "m.xyz"
    p.write_text("0 0 0\n")
    err = _raises(p, r"unsupported file extension '\.xyz'")
    for ext in (".off", ".obj", ".ply", ".stl", ".vtk", ".vtp"):
        assert ext in str(err)
    with pytest.raises(MeshIOError, match="supported"):
        write_mesh(tmp_path / "m.gltf", *octahedron())
    assert issubclass(MeshIOError, ValueError)


def test_off_short_vertex_line(tmp_path):
    p = tmp_path / "bunny.off"
    p.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n")
    err = _raises(p, r"line 5: expected 3 coordinates, got 2$")
    assert err.line == 5


def test_truncated_binary_stl(tmp_path):
    p = tmp_path / "x.stl"
    write_binary_stl(p, np.zeros((3, 3, 3)))
    data = bytearray(p.read_bytes())
    data[80:84] = struct.pack("<I", 1000)
    p.write_bytes(bytes(data))
    _raises(p, r"truncated binary STL: header says 1000 triangles, file holds 3$")


def test_binary_stl_size_mismatch_and_tiny(tmp_path):
    p = tmp_path / "x.stl"
    write_binary_stl(p, TET_V[TET_F])
    p.write_bytes(p.read_bytes() + b"\x01\x02")
    _raises(p, r"header says 4 triangles \(284 bytes\) but the file has 286 bytes")
    p.write_bytes(b"\x01" * 20)
    _raises(p, "too small")
    write_binary_stl(p, np.zeros((0, 3, 3)))
    _raises(p, "no faces")


def test_unsupported_ply_format(tmp_path):
    p = tmp_path / "x.ply"
    p.write_bytes(b"ply\nformat binary_foo 1.0\nelement vertex 0\nend_header\n")
    _raises(p, r"unsupported PLY format 'binary_foo'")


def test_obj_face_index_out_of_range(tmp_path):
    p = tmp_path / "x.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 9\n")
    err = _raises(p, r"line 6: face index 9 out of range \(file has 4 vertices\)$")
    assert err.line == 6
    p.write_text("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n")
    _raises(p, r"line 3: face index -3 out of range")
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    _raises(p, "OBJ indices start at 1")


def test_off_face_index_out_of_range(tmp_path):
    p = tmp_path / "x.off"
    p.write_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n")
    _raises(p, r"line 7: face index 3 out of range \(file has 3 vertices\)")
    p.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n")
    _raises(p, r"line 6: face index -1 out of range")


def test_ply_face_index_out_of_range(tmp_path):
    header = _ply_header("ascii", 3, 2, ["float x", "float y", "float z"], ["list uchar int vertex_indices"])
    p = tmp_path / "x.ply"
    p.write_bytes(header + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n")
    _raises(p, r"face 1: face index 7 out of range \(file has 3 vertices\)")
    p.write_bytes(header + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 1e300\n")
    _raises(p, r"face index 1e\+300|face index 1000000")
    p.write_bytes(header + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 1.5\n")
    _raises(p, "non-integer PLY face index 1.5")


@pytest.mark.parametrize(
    "name, content, match",
    [
        ("e.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"),
        ("e.off", "OFF\n0 0 0\n", "no vertices"),
        ("e.off", "", "empty file"),
        ("e.off", "# only a comment\n", "empty file"),
        ("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
        ("e.obj", "# nothing\n", "no vertices"),
        ("e.obj", "Lorem ipsum dolor sit amet\n", "no vertices"),
        ("e.stl", "solid empty\nendsolid empty\n", "no faces"),
        (
            "e.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nelement face 0\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n",
            "no faces",
        ),  # fmt: skip
        (
            "e.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0 0 0\n",
            "no faces",
        ),  # fmt: skip
    ],
)
def test_empty_meshes(tmp_path, name, content, match):
    p = tmp_path / name
    p.write_text(content)
    _raises(p, match)


@pytest.mark.parametrize("ext", [".off", ".obj", ".ply", ".stl"])
@pytest.mark.parametrize("bad", ["nan", "inf", "-inf"])
def test_non_finite_coordinate(tmp_path, ext, bad):
    V, F = octahedron()
    p = tmp_path / f"m{ext}"
    write_mesh(p, V, F)
    if ext == ".stl":
        data = bytearray(p.read_bytes())
        # triangle 1, corner 2, y coordinate: offset 84 + 50 + 12 (normal) + 2 * 12 + 4
        data[84 + 50 + 12 + 24 + 4 : 84 + 50 + 12 + 24 + 8] = struct.pack("<f", float(bad))
        p.write_bytes(bytes(data))
        _raises(p, r"triangle 1 corner 2 has a non-finite coordinate")
        return
    lines = p.read_text().splitlines()
    first_vertex_line = {".off": 2, ".obj": 1, ".ply": 10}[ext]  # 0-based line of vertex 0
    i = first_vertex_line + 3  # vertex 3
    x, y, z = lines[i].split()[-3:]
    lines[i] = lines[i][: len(lines[i]) - len(f"{x} {y} {z}")] + f"{x} {bad} {z}"
    p.write_text("\n".join(lines) + "\n")
    match = r"vertex 3 has a non-finite coordinate"
    if ext != ".ply":
        match = rf"line {i + 1}: " + match
    _raises(p, match)


def test_signalling_nan_in_binary_formats(tmp_path):
    # a float32 signalling NaN warns when cast to float64; it must still end as a MeshIOError
    snan = struct.pack("<I", 0x7FA00000)
    p = tmp_path / "s.stl"
    write_mesh(p, *octahedron())
    data = bytearray(p.read_bytes())
    data[84 + 12 : 84 + 16] = snan
    p.write_bytes(bytes(data))
    _raises(p, r"triangle 0 corner 0 has a non-finite coordinate \(nan")
    header = _ply_header("binary_little_endian", 3, 1, ["float x", "float y", "float z"],
                         ["list uchar int vertex_indices"])  # fmt: skip
    p = tmp_path / "s.ply"
    p.write_bytes(header + struct.pack("<6f", 0, 0, 0, 1, 0, 0) + snan + struct.pack("<2f", 1, 0)
                  + struct.pack("<B3i", 3, 0, 1, 2))  # fmt: skip
    _raises(p, r"vertex 2 has a non-finite coordinate")


def test_huge_off_header_fails_fast_without_allocating(tmp_path):
    p = tmp_path / "huge.off"
    p.write_text("OFF\n999999999 999999999 0\n")
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        _raises(p, "truncated: header says 999999999 vertices and 999999999 faces")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - t0 < 1.0
    assert peak < 1 << 20


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
@pytest.mark.parametrize("which", ["vertex", "face"])
def test_huge_ply_counts_fail_fast(tmp_path, fmt, which):
    nv, nf = (4_000_000_000, 1) if which == "vertex" else (3, 4_000_000_000)
    header = _ply_header(fmt, nv, nf, ["float x", "float y", "float z"], ["list uchar int vertex_indices"])
    p = tmp_path / "huge.ply"
    p.write_bytes(header + b"\x00\x00\x80\x3f" * 9 if fmt != "ascii" else header + b"0 0 0\n1 0 0\n0 1 0\n")
    tracemalloc.start()
    try:
        _raises(p, f"truncated.*element '{which}' declares 4000000000 records")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 1 << 20


def test_huge_stl_count_fails_fast(tmp_path):
    p = tmp_path / "huge.stl"
    p.write_bytes(b"\x00" * 80 + struct.pack("<I", 2**32 - 1) + b"\x00" * 100)
    tracemalloc.start()
    try:
        _raises(p, r"truncated binary STL: header says 4294967295 triangles, file holds 2$")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 1 << 20


@pytest.mark.parametrize("ext", [".off", ".obj", ".ply", ".stl"])
@pytest.mark.parametrize("seed", range(4))
def test_random_bytes_give_mesh_io_error(tmp_path, ext, seed):
    rng = np.random.default_rng(seed)
    p = tmp_path / f"junk{ext}"
    p.write_bytes(rng.integers(0, 256, size=int(rng.integers(1, 5000)), dtype=np.uint8).tobytes())
    _raises(p, ".")


@pytest.mark.parametrize("ext", [".obj", ".off", ".ply", ".stl"])
def test_png_like_header(tmp_path, ext):
    p = tmp_path / f"image{ext}"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x01\x00" + bytes(range(256)) * 4)
    _raises(p, ".")


def test_png_like_header_without_nul_in_obj(tmp_path):
    p = tmp_path / "image.obj"
    p.write_bytes(b"\x89PNG\r\n\x1a\nv 0 0 0\n")
    _raises(p, r"line 1: unrecognised statement")


@pytest.mark.parametrize(
    "name, content, match",
    [
        ("x.ply", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "not a PLY file"),
        ("x.off", b"ply\nformat ascii 1.0\nend_header\n", "not an OFF file"),
        ("x.off", b"4OFF\n1 0 0\n0 0 0 0\n", "unsupported OFF variant '4OFF'"),
        ("x.off", b"OFF BINARY\n", "binary OFF is not supported"),
        ("x.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "line 7: unexpected data after"),
        ("x.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "face declares 4 corners, got 3"),
        ("x.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "face has 2 corners"),
        ("x.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 zz\n3 0 1 2\n", "line 5: invalid vertex coordinates"),
        ("x.obj", b"OFF\n3 1 0\n0 0 0\n", "line 2: unrecognised statement '3'"),
        ("x.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4: face has 2 corners"),
        ("x.obj", b"v 0 0 0\nv 1 0\n", "line 2: expected 3 coordinates, got 2"),
        ("x.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/3\n", "invalid face corner 'x/3'"),
        (
            "x.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
            "ends inside a facet",
        ),  # fmt: skip
        (
            "x.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
            "facet has 2 vertices",
        ),  # fmt: skip
        ("x.stl", b"solid x\nhello world\n", "unrecognised ASCII STL keyword"),
        ("x.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no 'end_header'"),
        (
            "x.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float32x x\nend_header\n",
            "unknown PLY property type",
        ),  # fmt: skip
        (
            "x.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n",
            "no 'z' property",
        ),  # fmt: skip
        ("x.ply", b"ply\nelement vertex 1\nend_header\n", "no 'format' line"),
        ("x.ply", b"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "negative element count"),
    ],
)
def test_malformed_content(tmp_path, name, content, match):
    p = tmp_path / name
    p.write_bytes(content)
    _raises(p, match)


def test_ply_body_header_disagreements(tmp_path):
    V, F = octahedron()
    header = _ply_header("binary_little_endian", len(V), len(F), ["float x", "float y", "float z"],
                         ["list uchar int vertex_indices"])  # fmt: skip
    body = b"".join(struct.pack("<3f", *v) for v in V) + b"".join(struct.pack("<B3i", 3, *f) for f in F)
    p = tmp_path / "x.ply"
    p.write_bytes(header + body + b"\x00\x00")
    _raises(p, "2 bytes left over after the last PLY element")
    p.write_bytes(header + body[:-1])
    _raises(p, r"truncated binary PLY: element 'face' record 7 is incomplete")
    ascii_header = header.replace(b"binary_little_endian", b"ascii")
    p.write_bytes(ascii_header + b"0 0 0\n" * 6 + b"3 0 1 2\n" * 8 + b"5\n")
    _raises(p, "1 values left over")
    p.write_bytes(ascii_header + b"0 0 0\n" * 6 + b"3 0 1 2\n" * 7 + b"-3 0 1 2\n")
    _raises(p, "invalid list length")
    p.write_bytes(ascii_header + b"0 0 0\n" * 6 + b"3 0 1 2\n" * 7 + b"3 0 1 two\n")
    _raises(p, "invalid number 'two'")
    p.write_bytes(ascii_header + b"0 0 0\n" * 6 + b"3 0 1 2\n" * 7 + b"2 0 1 \n")
    _raises(p, "face 7: face has 2 corners")


@pytest.mark.parametrize("ext", [".off", ".obj", ".ply", ".stl"])
def test_every_truncation_gives_mesh_io_error(tmp_path, ext):
    V, F = octahedron()
    src = tmp_path / f"full{ext}"
    write_mesh(src, V, F)
    if ext == ".ply":  # also exercise binary PLY
        header = _ply_header("binary_big_endian", len(V), len(F), ["double x", "double y", "double z"],
                             ["list uchar int vertex_indices"])  # fmt: skip
        src.write_bytes(header + b"".join(struct.pack(">3d", *v) for v in V)
                        + b"".join(struct.pack(">B3i", 3, *f) for f in F))  # fmt: skip
    data = src.read_bytes()
    p = tmp_path / f"cut{ext}"
    outcomes = set()
    for k in range(len(data)):
        p.write_bytes(data[:k])
        try:
            V2, F2 = read_mesh(p)
        except MeshIOError:
            outcomes.add("error")
        else:
            # text formats may survive losing only the final newline or digits of the last index;
            # whatever is returned must still be a well-formed result
            assert V2.shape[1] == 3 and F2.shape[1] == 3 and F2.max() < len(V2)
            outcomes.add("ok")
    assert "error" in outcomes


@pytest.mark.parametrize("ext", [".off", ".ply", ".stl"])
def test_byte_flips_never_crash(tmp_path, ext):
    V, F = grid(3)
    src = tmp_path / f"full{ext}"
    write_mesh(src, V, F)
    data = bytearray(src.read_bytes())
    rng = np.random.default_rng(1)
    p = tmp_path / f"flip{ext}"
    for _ in range(150):
        d = bytearray(data)
        for pos in rng.integers(0, len(d), size=3):
            d[pos] = int(rng.integers(0, 256))
        p.write_bytes(bytes(d))
        try:
            V2, F2 = read_mesh(p)
        except MeshIOError:
            continue
        assert np.isfinite(V2).all() and F2.min() >= 0 and F2.max() < len(V2)


def test_write_mesh_validates_arrays(tmp_path):
    V, F = octahedron()
    with pytest.raises(ValueError, match=r"^V: expected shape \(n, 3\)"):
        write_mesh(tmp_path / "a.off", V[:, :2], F)
    with pytest.raises(ValueError, match=r"^F: indices must lie in \[0, 6\)"):
        write_mesh(tmp_path / "a.off", V, F + 1)
    bad = V.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="^V: .*NaN"):
        write_mesh(tmp_path / "a.obj", bad, F)
    with pytest.raises(TypeError, match="^F: "):
        write_mesh(tmp_path / "a.ply", V, F + 0.5)
    assert list(tmp_path.iterdir()) == []  # nothing written on failure
    with pytest.raises(FileNotFoundError):
        write_mesh(tmp_path / "missing_dir" / "a.off", V, F)


# ------------------------------------------------------------------------------------------------------------
# the shared real meshes
# ------------------------------------------------------------------------------------------------------------


def shared_meshes_dir():
    env = os.environ.get("MESHLINES_SHARED_MESHES")
    folder = Path(env) if env else Path(__file__).resolve().parents[1].parent / "shared" / "meshes"
    if not folder.is_dir():
        pytest.skip("../shared/meshes not found: real-mesh tests need the shared test meshes")
    return folder


# (file, vertices, faces, closed) -- vertex counts of the STL files are after welding
REAL_MESHES = [
    ("fandisk.off", 7229, 14454, True),
    ("cow.off", 2762, 5520, True),
    ("bunny.off", 3485, 6966, True),
    ("camelhead.off", 11381, 22704, False),
    ("aneurysm.obj", 1297, 2523, False),
    ("brain.obj", 18844, 36752, False),
    ("jigsaw_femur.stl", 3954, 7904, True),
    ("jigsaw_hip.stl", 8107, 16218, True),
    ("jigsaw_veins.stl", 11972, 23940, True),
]


def _edge_face_counts(F):
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(E, axis=0, return_counts=True)
    return counts


@pytest.mark.realmesh
@pytest.mark.parametrize("fname, nv, nf, closed", REAL_MESHES, ids=[m[0] for m in REAL_MESHES])
def test_real_mesh_loads(fname, nv, nf, closed):
    path = shared_meshes_dir() / fname
    V, F = read_mesh(path)
    assert V.shape == (nv, 3) and F.shape == (nf, 3)
    assert V.dtype == np.float64 and F.dtype == np.int64
    assert np.isfinite(V).all()
    assert np.array_equal(np.unique(F), np.arange(nv))  # every vertex used, none invented
    assert np.all((F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2]))
    counts = _edge_face_counts(F)
    assert counts.max() <= 2  # welding (for STL) produced a manifold edge structure
    assert bool(np.all(counts == 2)) == closed


@pytest.mark.realmesh
def test_real_stl_soup_without_welding():
    V, F = read_mesh(shared_meshes_dir() / "jigsaw_femur.stl", weld=False)
    assert V.shape == (3 * 7904, 3) and np.array_equal(F.ravel(), np.arange(3 * 7904))
    Vw, Fw = read_mesh(shared_meshes_dir() / "jigsaw_femur.stl")
    assert np.array_equal(Vw[Fw], V[F])


@pytest.mark.realmesh
def test_real_cow_keeps_duplicate_position():
    V, F = read_mesh(shared_meshes_dir() / "cow.off")
    assert np.array_equal(V[621], V[2761])
    assert len(np.unique(V, axis=0)) == len(V) - 1
    Vw, Fw = read_mesh(shared_meshes_dir() / "cow.off", weld=True)
    assert Vw.shape == (2761, 3) and Fw.shape == F.shape
    assert np.array_equal(Vw[Fw], V[F])


@pytest.mark.realmesh
@pytest.mark.parametrize("ext", [".ply", ".obj", ".off"])
def test_real_mesh_round_trip(tmp_path, ext):
    V, F = read_mesh(shared_meshes_dir() / "bunny.off")
    write_mesh(tmp_path / f"b{ext}", V, F)
    V2, F2 = read_mesh(tmp_path / f"b{ext}")
    assert np.array_equal(V2, V) and np.array_equal(F2, F)


def test_shared_meshes_dir_can_be_overridden(tmp_path, monkeypatch):
    monkeypatch.setenv("MESHLINES_SHARED_MESHES", str(tmp_path / "nowhere"))
    with pytest.raises(pytest.skip.Exception, match="shared/meshes not found"):
        shared_meshes_dir()


def test_ascii_ply_fast_parser_reads_what_the_token_path_reads(tmp_path, monkeypatch):
    """The ASCII PLY body is parsed by NumPy without a Python string per token; it gives the token path's
    arrays exactly (signs, exponents, tabs, CRLF), and hands anything else (``nan``, ``1_0``, garbage) to
    the token path, which reads or refuses it as before."""
    import meshlines.io as io_mod

    head = (
        "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\n"
        "property float z\r\nelement face 2\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
    )
    body = "0 0 0\r\n1e0 -0 +0.0\r\n0\t1.0E+00 0\r\n.5 .25 -1.5e-1\r\n3 0 1 2\r\n3 0 2 3\r\n"
    path = tmp_path / "m.ply"
    path.write_bytes((head + body).encode())
    V, F = read_mesh(path)
    monkeypatch.setattr(io_mod, "_ascii_numbers", lambda data, offset: None)
    V2, F2 = read_mesh(path)
    assert np.array_equal(V, V2) and np.array_equal(F, F2)
    assert V[3].tolist() == [0.5, 0.25, -0.15]
    monkeypatch.undo()
    for bad, match in (("1.2.3", "1.2.3"), ("--1", "--1"), ("abc", "abc")):
        path.write_bytes((head + body.replace(".5", bad, 1)).encode())
        with pytest.raises(MeshIOError, match=re.escape(match)):
            read_mesh(path)
    assert io_mod._ascii_numbers(b"   \n", 0).size == 0


def test_ascii_ply_reading_memory_is_a_few_times_the_arrays(tmp_path):
    """Reading a 80k-face ASCII PLY holds the file, one float array of its numbers and the result, not a
    Python string per token (about 60 bytes each, ~17x the arrays before)."""
    n = 200
    u, v = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    V = np.column_stack([u.ravel(), v.ravel(), (u * v).ravel()])
    i = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    F = np.concatenate([np.column_stack([i, i + 1, i + n + 2]), np.column_stack([i, i + n + 2, i + n + 1])])
    path = tmp_path / "grid.ply"
    write_mesh(path, V, F)
    raw = V.nbytes + F.nbytes
    size = path.stat().st_size
    tracemalloc.start()
    V2, F2 = read_mesh(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert np.array_equal(F2, F) and np.allclose(V2, V, rtol=0, atol=1e-15)
    assert peak < 3 * size + 4 * raw, (peak / raw, size / raw)
