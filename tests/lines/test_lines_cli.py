"""meshlines lines: camera keywords from --view, and SVG/PNG drawings."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from meshlines.camera import Camera
from meshlines.cli import main
from meshlines.io import write_mesh
from meshlines.testing import icosphere


def _points(svg_path):
    root = ET.parse(svg_path).getroot()
    pts = []
    for el in root.iter():
        if el.tag.endswith("polyline") or el.tag.endswith("polygon"):
            pts += [tuple(map(float, p.split(","))) for p in el.get("points").split()]
    return root, np.array(pts)


def test_contours_drawn_from_the_view_direction(tmp_path):
    m = icosphere(4)
    write_mesh(tmp_path / "s.off", m.V, m.F)
    svg = tmp_path / "c.svg"
    assert main(["lines", str(tmp_path / "s.off"), "--method", "contours", "--view", "0,0,1", "--size", "200,200",
                 "--svg", str(svg), "--out", str(tmp_path / "c.json")]) == 0  # fmt: skip
    root, P = _points(svg)
    assert root.get("viewBox") == "0 0 200 200" and len(P) > 20
    # the fitted camera looks down -z from distance D: the contour is the circle of radius sqrt(1 - 1/D^2),
    # which projects to a circle about the image centre
    cam = Camera.fit(m.V, direction=(0, 0, 1), width=200, height=200)
    D = np.linalg.norm(cam.position)
    r = np.hypot(P[:, 0] - 100, P[:, 1] - 100)
    rho = np.sqrt(1 - 1 / D**2)
    expected = cam.focal_length * rho / (D - 1 / D)  # the contour circle lies at z = 1/D
    assert np.allclose(r, expected, rtol=0.02)


def test_an_explicit_view_parameter_wins_and_view_independent_methods_draw_too(tmp_path, capsys):
    import json

    pytest.importorskip("pyvista")
    m = icosphere(3)
    write_mesh(tmp_path / "s.off", m.V, m.F)
    png = tmp_path / "r.png"
    rc = main(["lines", str(tmp_path / "s.off"), "--method", "contours", "--param", "view=1,0,0", "--json",
               "--svg", str(tmp_path / "a.svg")])  # fmt: skip
    assert rc == 0
    params = json.loads(capsys.readouterr().out)["params"]
    assert list(params["view"]) == [1, 0, 0] and params["camera"] is None  # not replaced by --view's camera
    rc = main(["lines", str(tmp_path / "s.off"), "--method", "crease_lines", "--param", "angle=10",
               "--png", str(png), "--with-contours", "--hidden", "dashed"])  # fmt: skip
    assert rc == 0 and png.exists()


def test_list_prints_every_registered_line_method_without_a_mesh(capsys):
    from meshlines import registry

    assert main(["lines", "--list"]) == 0
    out = capsys.readouterr().out
    names = registry.available("lines")
    assert names and all(f"  {n} " in out for n in names)
    assert main(["lines", "--help"]) == 0
    assert "--list" in capsys.readouterr().out


def test_negative_view_components_are_a_value_and_the_summary_records_the_camera(tmp_path, capsys):
    import json

    m = icosphere(3)
    write_mesh(tmp_path / "s.off", m.V, m.F)
    rc = main(["lines", str(tmp_path / "s.off"), "--method", "contours", "--view", "-0.4,0.3,-1", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    d = np.array([-0.4, 0.3, -1.0]) / np.linalg.norm([-0.4, 0.3, -1.0])
    assert np.allclose(out["view"], d)
    eye = np.array(out["camera"]["position"])
    assert np.allclose(out["params"]["camera"], eye) and out["params"]["view"] is None
    # the camera was fitted along the given direction, about the sphere's centre
    assert np.allclose(eye / np.linalg.norm(eye), d, atol=1e-9)
    rc = main(["lines", str(tmp_path / "s.off"), "--method", "contours", "--view=-1e-1,0,-2", "--json"])
    assert rc == 0 and np.allclose(
        json.loads(capsys.readouterr().out)["view"], [-0.1 / np.hypot(0.1, 2), 0, -2 / np.hypot(0.1, 2)]
    )
