"""The smaller findings of the second adversarial pass: one-line errors naming the file instead of tracebacks,
empty reports or silently accepted input.

* ``meshlines report list.json`` with rows that are not objects: was a ``TypeError`` traceback;
* ``meshlines report`` on an empty CSV or an unrelated CSV: wrote an empty report and exited 0;
* an undecodable CSV, invalid JSON, deeply nested JSON: errors without the file name, or a ``RecursionError``;
* curve JSON with ``"v": 10.7`` or ``"v": "10"`` or an unknown format version: accepted;
* a symbolic link loop given as a mesh: reported as "no such file";
* a 2 MB OBJ with one face line of a million corners: about 50 bytes of Python objects per corner (a 10 MB
  file took 680 MB); now read through numpy, the reader's traced peak stays within a few times the triangles
  it produces.
"""

from __future__ import annotations

import json
import tracemalloc

import numpy as np
import pytest

from meshlines import CurveError, Mesh, SurfaceCurve
from meshlines.cli import main
from meshlines.io import read_mesh
from meshlines.testing import grid


def _one_line_error(capsys, argv, path):
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code != 0, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert str(path) in lines[0], err
    return lines[0]


@pytest.mark.parametrize(
    "rows", [[1, 2, 3], [["a", 1]], {"rows": [None]}, {"rows": "x"}, {"rows": [], "meta": 3}]
)
def test_report_of_json_rows_that_are_not_objects(tmp_path, capsys, rows):
    p = tmp_path / "list.json"
    p.write_text(json.dumps(rows))
    _one_line_error(capsys, ["report", p, "--out", tmp_path / "r"], p)
    assert not (tmp_path / "r" / "index.html").exists()


@pytest.mark.parametrize(
    "text, what",
    [
        ("", "no result rows"),
        ("status,method\n", "no result rows"),
        ("a,b\n1,2\n3,4\n", "not a meshlines results"),
    ],
)
def test_report_of_an_empty_or_unrelated_csv_is_refused(tmp_path, capsys, text, what):
    p = tmp_path / "results.csv"
    p.write_text(text)
    msg = _one_line_error(capsys, ["report", p, "--out", tmp_path / "r"], p)
    assert what in msg
    assert not (tmp_path / "r" / "index.html").exists()


@pytest.mark.parametrize(
    "name, data",
    [("bad.csv", b"status,method\n\xff\xfe,ok\n"), ("bad.json", b"{not json"), ("deep.json", b"[" * 100_000)],
)
def test_undecodable_or_invalid_results_files_are_named(tmp_path, capsys, name, data):
    p = tmp_path / name
    p.write_bytes(data)
    _one_line_error(capsys, ["report", p, "--out", tmp_path / "r"], p)


@pytest.fixture(scope="module")
def mesh():
    V, F = grid(6)
    return Mesh(V, F)


def _curve_doc(mesh, **over):
    from meshlines import SurfacePoint

    c = SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in (7, 8, 9)])
    doc = json.loads(c.to_json())
    doc.update(over)
    return doc


@pytest.mark.parametrize("v", [10.7, "10", True, 10.0])
def test_curve_json_vertex_ids_must_be_integers(tmp_path, mesh, v):
    doc = _curve_doc(mesh)
    doc["points"][1]["v"] = v
    p = tmp_path / "c.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(CurveError, match="'v' must be an integer id") as e:
        SurfaceCurve.from_json(mesh, p)
    assert str(p) in str(e.value)


def test_curve_json_edge_parameter_must_be_a_number(tmp_path, mesh):
    doc = _curve_doc(mesh)
    doc["points"][1] = {"kind": "edge", "a": 8, "b": 9, "s": "0.5"}
    with pytest.raises(CurveError, match="'s' must be a number"):
        SurfaceCurve.from_json(mesh, json.dumps(doc))


@pytest.mark.parametrize("fmt", ["meshlines.surface_curve/2", "other", 1])
def test_curve_json_unknown_format_version_is_refused(tmp_path, mesh, fmt):
    p = tmp_path / "c.json"
    p.write_text(json.dumps(_curve_doc(mesh, format=fmt)))
    with pytest.raises(CurveError, match="this meshlines reads 'meshlines.surface_curve/1'"):
        SurfaceCurve.from_json(mesh, p)


def test_curve_json_round_trip_still_reads(mesh):
    doc = _curve_doc(mesh)
    c = SurfaceCurve.from_json(mesh, json.dumps(doc))
    assert [p.verts[0] for p in c.points] == [7, 8, 9]


@pytest.mark.parametrize("data", [b"{" + b'"a":[' * 50_000, b"[" * 100_000 + b"]" * 100_000])
def test_deeply_nested_curve_json_is_a_curve_error(tmp_path, mesh, data):
    p = tmp_path / "deep.json"
    p.write_bytes(data)
    with pytest.raises(CurveError) as e:
        SurfaceCurve.from_json(mesh, p)
    assert str(p) in str(e.value)


def test_bad_curve_json_names_the_file(tmp_path, mesh):
    p = tmp_path / "bad.json"
    p.write_bytes(b"\xff\xfe{")
    with pytest.raises(CurveError, match="UTF-8") as e:
        SurfaceCurve.from_json(mesh, p)
    assert str(p) in str(e.value)


def test_symlink_loop_is_not_reported_as_missing(tmp_path, capsys):
    a, b = tmp_path / "a.off", tmp_path / "b.off"
    a.symlink_to(b)
    b.symlink_to(a)
    msg = _one_line_error(capsys, ["info", a], a)
    assert "no such file" not in msg and "symbolic link" in msg


def test_obj_with_one_huge_face_line_reads_in_bounded_memory(tmp_path):
    n = 1_000_000
    p = tmp_path / "long.obj"
    corners = np.arange(n) % 3 + 1
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + " ".join(map(str, corners.tolist())) + "\n")
    tracemalloc.start()
    V, F = read_mesh(p)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert F.shape == (n - 2, 3)
    assert F[0].tolist() == [0, 1, 2] and F[-1].tolist() == [0, corners[-2] - 1, corners[-1] - 1]
    out = F.nbytes + p.stat().st_size * 2  # the triangles and the text (bytes and decoded)
    assert peak < 2.5 * out, f"traced peak {peak / 2**20:.0f} MiB for {F.nbytes / 2**20:.0f} MiB of triangles"


def test_obj_huge_face_line_with_bad_corners_gets_the_usual_messages(tmp_path):
    p = tmp_path / "bad.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + " ".join(["1", "2", "3"] * 30_000) + " 0\n")
    with pytest.raises(ValueError, match="face index 0 is invalid"):
        read_mesh(p)
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + " ".join(["1", "2", "3"] * 30_000) + " 9\n")
    with pytest.raises(ValueError, match="out of range"):
        read_mesh(p)


def test_obj_huge_polygon_matches_the_general_reader(tmp_path):
    """The numpy path gives the same triangles as the per-token path (a 1,500-corner polygon, with
    texture/normal indices, above and below the long-line threshold)."""
    k = 1500
    ang = np.linspace(0, 2 * np.pi, k, endpoint=False)
    V = np.c_[np.cos(ang), np.sin(ang), np.zeros(k)]
    head = "".join(f"v {x:.17g} {y:.17g} 0\n" for x, y, _ in V)
    toks = [f"{i + 1}/{i + 1}/1" for i in range(k)]
    long_line = "f " + " ".join(toks) + " " * 70_000 + "\n"  # padded past the threshold
    short = head + "f " + " ".join(toks) + "\n"
    (tmp_path / "long.obj").write_text(head + long_line)
    (tmp_path / "short.obj").write_text(short)
    V1, F1 = read_mesh(tmp_path / "long.obj")
    V2, F2 = read_mesh(tmp_path / "short.obj")
    assert np.array_equal(F1, F2) and np.array_equal(V1, V2)
    assert Mesh(V1, F1).n_faces == k - 2
