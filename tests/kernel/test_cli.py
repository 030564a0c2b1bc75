"""Tests of the ``meshlines`` command line (``meshlines.cli``)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, cli
from meshlines.geometry import total_geodesic_curvature
from meshlines.initial_curves import dijkstra_curve


def _field(out, label):
    """The value text after ``label`` in the aligned ``meshlines info`` / ``curve`` output."""
    for line in out.splitlines():
        if line.startswith(label):
            return line[len(label) :].strip()
    raise AssertionError(f"no line {label!r} in:\n{out}")


def _assert_one_line_error(err, *needles):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("meshlines: error: "), err
    assert "Traceback" not in err
    for s in needles:
        assert s in lines[0], (s, lines[0])


@pytest.fixture
def grid_off(tmp_path, flat_grid, write_off):
    V, F = flat_grid(3, 0.5)
    return write_off(tmp_path / "grid.off", V, F), V, F


@pytest.fixture
def sphere_off(tmp_path, icosphere, write_off):
    V, F = icosphere(2)
    return write_off(tmp_path / "sphere.off", V, F), V, F


# ------------------------------------------------------------------------------------------------------------
# info


def test_info_prints_counts(grid_off, capsys):
    path, V, F = grid_off
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert _field(out, "vertices") == "16  (0 unreferenced)"
    assert _field(out, "faces") == "18"
    assert _field(out, "edges") == str(3 * 9 + 2 * 3)
    assert _field(out, "components") == "1"
    assert _field(out, "boundary loops") == "1"
    assert _field(out, "genus") == "0"
    assert _field(out, "Euler characteristic") == "1"
    assert _field(out, "manifold") == "yes"
    assert _field(out, "edge length") == f"min 0.5  mean {cli._fmt(np.mean(Mesh(V, F).edge_lengths))}  " \
        f"max {cli._fmt(0.5 * np.sqrt(2))}  std {cli._fmt(np.std(Mesh(V, F).edge_lengths))}"  # fmt: skip
    assert _field(out, "area") == "2.25"
    assert _field(out, "bounding box") == "[0, 0, 0] .. [1.5, 1.5, 0]"


def test_info_json_matches_summary(sphere_off, capsys):
    path, V, F = sphere_off
    assert cli.main(["info", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    ref = Mesh(V, F).summary()
    keys = ("vertices", "faces", "edges", "components", "boundary_loops", "genus", "euler_characteristic")
    for key in keys:
        assert doc[key] == ref[key]
    assert doc["edge_length_mean"] == pytest.approx(ref["edge_length_mean"])
    assert doc["area"] == pytest.approx(ref["area"])
    assert (doc["vertices"], doc["faces"], doc["edges"], doc["genus"]) == (162, 320, 480, [0])
    assert doc["manifold"] is True
    assert doc["nonmanifold_reason"] is None and doc["degenerate_reason"] is None


def test_info_reports_nonmanifold_and_still_summarises(tmp_path, write_off, capsys):
    ring = [(np.cos(t), np.sin(t)) for t in 2 * np.pi * np.arange(4) / 4]
    V = [[0.0, 0.0, 0.0]] + [[x, y, 1.0] for x, y in ring] + [[x, y, -1.0] for x, y in ring]
    F = [[0, 1 + j, 1 + (j + 1) % 4] for j in range(4)] + [[0, 5 + (j + 1) % 4, 5 + j] for j in range(4)]
    path = write_off(tmp_path / "cones.off", V, F)
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert _field(out, "manifold") == "no"
    line = next(ln for ln in out.splitlines() if ln.startswith("non-manifold: "))
    assert line.startswith("non-manifold: cones.off: ") and "non-manifold vertices" in line
    assert _field(out, "faces") == "8"
    assert cli.main(["info", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["manifold"] is False and "non-manifold vertices" in doc["nonmanifold_reason"]
    assert doc["degenerate_reason"] is None


def test_info_reports_degenerate_faces_of_a_manifold(tmp_path, flat_grid, write_off, capsys):
    V, F = flat_grid(2)
    V = V.copy()
    V[4] = [1.5, 0.5, 0.0]  # the centre vertex onto the segment from vertex 1 to 5: face (1, 5, 4) is flat
    path = write_off(tmp_path / "sliver.off", V, F)
    assert cli.main(["info", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["manifold"] is True and doc["nonmanifold_reason"] is None
    assert "degenerate (zero-area) faces" in doc["degenerate_reason"]
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert _field(out, "manifold") == "yes"
    assert "degenerate: sliver.off: 1 degenerate" in out and "non-manifold:" not in out


def test_info_unreferenced_vertices(tmp_path, flat_grid, write_off, capsys):
    V, F = flat_grid(2)
    path = write_off(tmp_path / "stray.off", np.vstack([V, [[9.0, 9.0, 9.0]]]), F)
    assert cli.main(["info", str(path)]) == 0
    assert _field(capsys.readouterr().out, "vertices") == "10  (1 unreferenced)"


def test_info_genus_of_many_components_is_compact(tmp_path, write_off, capsys):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
    Vs = np.vstack([V + [3.0 * i, 0, 0] for i in range(12)])
    Fs = np.arange(36).reshape(12, 3)
    path = write_off(tmp_path / "soup.off", Vs, Fs)
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert _field(out, "components") == "12"
    assert _field(out, "genus") == "0 x12  (value x components)"
    assert _field(out, "boundary loops") == "12"


@pytest.mark.realmesh
def test_help_examples_run(shared_meshes, tmp_path, capsys, monkeypatch):
    """Every example in the --help of the mesh and curve subcommands runs as written (with the shared
    meshes). Study, report and demo examples run whole studies and are exercised by their own tests."""
    monkeypatch.chdir(tmp_path)
    n_run = 0
    for cmd in [
        cli.SUBCOMMANDS[name] for name in ("info", "curve", "smooth", "lines") if name in cli.SUBCOMMANDS
    ]:
        for line in (cmd.epilog or "").splitlines():
            words = line.split()
            if words[:1] != ["meshlines"]:
                continue
            argv = []
            for w in words[1:]:
                if (shared_meshes / w).exists():
                    w = str(shared_meshes / w)
                elif w.endswith((".json", ".vtk")):
                    w = str(tmp_path / w)
                argv.append(w)
            assert cli.main(argv) == 0, (line, capsys.readouterr().err)
            n_run += 1
    assert n_run >= 4
    capsys.readouterr()


@pytest.mark.realmesh
def test_info_on_fandisk(shared_meshes, capsys):
    path = shared_meshes / "fandisk.off"
    if not path.exists():
        pytest.skip("fandisk.off not in the shared meshes")
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    m = Mesh.from_file(path)
    assert _field(out, "vertices") == f"{m.n_vertices}  (0 unreferenced)"
    assert _field(out, "faces") == str(m.n_faces)
    assert (m.n_vertices, m.n_faces) == (7229, 14454)
    assert _field(out, "boundary loops") == "0"
    assert _field(out, "genus") == "0"
    assert _field(out, "components") == "1"
    stats = _field(out, "edge length").split()
    assert stats[0::2] == ["min", "mean", "max", "std"]
    assert float(stats[1]) == pytest.approx(m.edge_lengths.min(), rel=1e-5)
    assert float(stats[3]) == pytest.approx(m.edge_lengths.mean(), rel=1e-5)
    assert float(stats[5]) == pytest.approx(m.edge_lengths.max(), rel=1e-5)
    assert float(stats[7]) == pytest.approx(m.edge_lengths.std(), rel=1e-5)


# ------------------------------------------------------------------------------------------------------------
# curve


@pytest.mark.parametrize("closed", [False, True])
def test_curve_vertices_writes_readable_json_and_vtk(sphere_off, tmp_path, capsys, closed):
    path, V, F = sphere_off
    out_json, out_vtk = tmp_path / "c.json", tmp_path / "c.vtk"
    argv = ["curve", str(path), "--vertices", "0,40,100", "--out", str(out_json), "--vtk", str(out_vtk)]
    assert cli.main(argv + (["--closed"] if closed else [])) == 0
    out = capsys.readouterr().out
    m = Mesh(V, F)
    c = SurfaceCurve.from_json(m, out_json)
    ref = dijkstra_curve(m, [0, 40, 100], closed=closed)
    assert c.points == ref.points and c.closed is closed
    assert _field(out, "points").startswith(f"{len(ref)}  ({len(ref)} vertex)")
    assert float(_field(out, "length")) == pytest.approx(ref.length, rel=1e-5)
    assert float(_field(out, "total curvature K").split()[0]) == pytest.approx(
        total_geodesic_curvature(ref), rel=1e-5
    )
    P, was_closed = SurfaceCurve.read_vtk_polyline(out_vtk)
    np.testing.assert_array_equal(P, ref.positions)
    assert was_closed is closed
    meta = json.loads(out_json.read_text())["meta"]
    assert meta["construction"] == "dijkstra" and meta["control_vertices"] == [0, 40, 100]


def test_curve_plane_cut(sphere_off, tmp_path, capsys):
    path, V, F = sphere_off
    out_json = tmp_path / "cut.json"
    argv = ["curve", str(path), "--plane", "0,0,0.3137,0,0,1", "--out", str(out_json), "--json"]
    assert cli.main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    c = SurfaceCurve.from_json(Mesh(V, F), out_json)
    assert c.closed and doc["closed"] is True
    assert doc["points"] == len(c) and doc["kinds"]["edge"] + doc["kinds"]["vertex"] == len(c)
    assert np.max(np.abs(c.positions[:, 2] - 0.3137)) < 1e-9
    assert doc["length"] == pytest.approx(c.length)
    assert doc["total_geodesic_curvature"] == pytest.approx(total_geodesic_curvature(c))


# ------------------------------------------------------------------------------------------------------------
# bad input: one line on stderr, exit status 2


def _bad_off(tmp_path):
    p = tmp_path / "bad.off"
    p.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    return p


def test_bad_inputs_exit_2_with_one_line(grid_off, tmp_path, capsys):
    path, V, F = grid_off
    cases = [
        (["info", str(tmp_path / "missing.off")], ["missing.off", "no such file"]),
        (["info", str(tmp_path)], ["is a directory"]),
        (["info", str(_bad_off(tmp_path))], ["bad.off"]),
        (["curve", str(tmp_path / "missing.off"), "--vertices", "0,1"], ["no such file"]),
        (["curve", str(path), "--vertices", "0,x"], ["--vertices", "integers"]),
        (["curve", str(path), "--vertices", "0,99"], ["out of range", "99"]),
        (["curve", str(path), "--vertices", "0,-3"], ["must be >= 0"]),
        (["curve", str(path), "--vertices", "5"], ["at least 2"]),
        (["curve", str(path), "--plane", "0,0,0"], ["--plane", "6"]),
        (["curve", str(path), "--plane", "0,0,0,0,0,nan"], ["finite"]),
        (["curve", str(path), "--plane", "0,0,5,0,0,1"], ["does not intersect"]),
        (["curve", str(path), "--plane", "0.7,0,0,1,0,0", "--closed"], ["--closed"]),
        (["curve", str(path), "--vertices", "0,5", "--seed", "0,0,0"], ["--seed"]),
        (["curve", str(path)], ["--vertices", "--plane", "required"]),
        (["curve", str(path), "--vertices", "0,5", "--plane", "0,0,0,0,0,1"], ["not allowed"]),
        (["frobnicate"], ["invalid choice", "frobnicate"]),
        ([], ["required"]),
        (["info"], ["MESH"]),
    ]
    for argv, needles in cases:
        assert cli.main(argv) == 2, argv
        cap = capsys.readouterr()
        _assert_one_line_error(cap.err, *needles)
        assert cap.out == ""


def test_curve_refuses_nonmanifold_and_disconnected(tmp_path, write_off, flat_grid, capsys):
    V = [[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]]
    F = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    p = write_off(tmp_path / "fin.off", V, F)
    assert cli.main(["curve", str(p), "--vertices", "2,3"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "non-manifold edges")
    V, F = flat_grid(2)
    p2 = write_off(tmp_path / "two.off", np.vstack([V, V + 5.0]), np.vstack([F, F + len(V)]))
    assert cli.main(["curve", str(p2), "--vertices", f"0,{len(V) + 8}"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "different connected components")


def test_weld_option_reaches_the_reader(tmp_path, capsys):
    tris = [[(0, 0, 0), (1, 0, 0), (1, 1, 0)], [(0, 0, 0), (1, 1, 0), (0, 1, 0)]]
    lines = ["solid square"]
    for tri in tris:
        lines += ["facet normal 0 0 1", "outer loop"] + [f"vertex {x} {y} {z}" for x, y, z in tri]
        lines += ["endloop", "endfacet"]
    path = tmp_path / "square.stl"
    path.write_text("\n".join(lines + ["endsolid square"]) + "\n")
    assert cli.main(["info", str(path), "--json"]) == 0  # auto: STL soups are welded
    doc = json.loads(capsys.readouterr().out)
    assert (doc["vertices"], doc["edges"], doc["components"], doc["boundary_loops"]) == (4, 5, 1, 1)
    assert cli.main(["info", str(path), "--json", "--weld", "no"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["vertices"], doc["edges"], doc["components"], doc["boundary_loops"]) == (6, 6, 2, 2)


def test_missing_optional_dependency_exits_1(sphere_off, monkeypatch, capsys):
    import meshlines.initial_curves as ic

    def no_cgal(*args, **kwargs):
        raise ImportError("plane_cut_curve needs CGAL: pip install meshlines[geometry]")

    monkeypatch.setattr(ic, "plane_cut_curve", no_cgal)
    assert cli.main(["curve", str(sphere_off[0]), "--plane", "0,0,0,0,0,1"]) == 1
    _assert_one_line_error(capsys.readouterr().err, "needs CGAL", "meshlines[geometry]")


def test_traceback_flag_reraises(tmp_path):
    from meshlines.io import MeshIOError

    with pytest.raises(MeshIOError, match="bad.off"):
        cli.main(["--traceback", "info", str(_bad_off(tmp_path))])


def test_help_and_version(capsys):
    assert cli.main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "info" in out and "curve" in out
    assert cli.main(["curve", "--help"]) == 0
    out = capsys.readouterr().out
    assert "--vertices" in out and "--plane" in out and "examples:" in out
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.strip().startswith("meshlines ")


# ------------------------------------------------------------------------------------------------------------
# registering subcommands


def test_register_subcommand(monkeypatch, capsys):
    monkeypatch.setattr(cli, "SUBCOMMANDS", dict(cli.SUBCOMMANDS))
    seen = {}

    def add(p):
        p.add_argument("--times", type=int, default=1)

    def run(args):
        seen["times"] = args.times
        cli.echo("ran")
        return 3

    cli.register_subcommand("demo-x", "a test subcommand", add, run)
    assert cli.main(["demo-x", "--times", "4"]) == 3
    assert seen == {"times": 4}
    assert capsys.readouterr().out == "ran\n"
    assert "demo-x" in (cli.main(["--help"]) == 0 and capsys.readouterr().out)
    with pytest.raises(ValueError, match="already registered"):
        cli.register_subcommand("demo-x", "again", add, run)
    cli.register_subcommand("demo-x", "again", add, lambda args: None, replace=True)
    assert cli.main(["demo-x"]) == 0
    with pytest.raises(ValueError, match="lower-case"):
        cli.register_subcommand("Bad Name", "x", add, run)
    with pytest.raises(TypeError, match="callables"):
        cli.register_subcommand("ok", "x", add, "not callable")


def test_subcommand_errors_become_one_line(monkeypatch, capsys):
    monkeypatch.setattr(cli, "SUBCOMMANDS", dict(cli.SUBCOMMANDS))

    def fail(args):
        raise cli.CLIError("that input is wrong\n  on two lines")

    cli.register_subcommand("fail", "always fails", lambda p: None, fail)
    assert cli.main(["fail"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "that input is wrong on two lines")


def test_extension_modules_are_imported(monkeypatch):
    monkeypatch.setattr(cli, "EXTENSION_MODULES", ["meshlines.no_such_module_for_tests"])
    with pytest.raises(ModuleNotFoundError):  # a broken extension is an error, not silently skipped
        cli.build_parser()


# ------------------------------------------------------------------------------------------------------------
# the installed entry points


def _script_command():
    script = Path(sys.executable).with_name("meshlines")
    if script.exists():
        return [str(script)]
    found = shutil.which("meshlines")
    return [found] if found else [sys.executable, "-m", "meshlines"]


@pytest.mark.parametrize("how", ["script", "module"])
def test_console_script_runs(how, grid_off):
    cmd = _script_command() if how == "script" else [sys.executable, "-m", "meshlines"]
    r = subprocess.run(cmd + ["--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "info" in r.stdout and "curve" in r.stdout
    path = grid_off[0]
    r = subprocess.run(cmd + ["info", str(path), "--json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["faces"] == 18
    r = subprocess.run(cmd + ["info", str(path) + ".missing"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    _assert_one_line_error(r.stderr, "no such file")


def test_smooth_straighten_option(sphere_off, capsys):
    """``meshlines smooth --straighten sleeve`` reaches the same curve as the Python API and is shorter at
    t = 0 than the plain method; an unknown value is named in the error."""
    from meshlines.methods import smooth_curve

    path, V, F = sphere_off
    base = ["smooth", str(path), "--vertices", "0,100", "-t", "0", "--tau", "0", "-k", "6", "--json"]
    assert cli.main(base + ["--straighten", "sleeve"]) == 0
    fast = json.loads(capsys.readouterr().out)
    assert cli.main(base) == 0
    plain = json.loads(capsys.readouterr().out)
    assert fast["params"]["straighten"] == "sleeve" and plain["params"]["straighten"] == "none"
    m = Mesh(V, F)
    ref = smooth_curve(m, dijkstra_curve(m, [0, 100]), t=0.0, tau=0.0, rings=6, straighten="sleeve")
    assert fast["length_after"] == pytest.approx(ref.curve.length, rel=1e-12)
    assert fast["length_after"] < plain["length_after"]
    assert cli.main(base + ["--straighten", "funnel"]) != 0
    assert "straighten" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------------------------
# conventions: lazy start-up, -o, -q/-v, strict JSON, help texts


def test_lazy_subcommands_match_their_registration():
    """The one-line help of every lazily imported built-in command is the registered one, and its module
    registers it (so ``meshlines --help`` without imports says the same as with them)."""
    cli.build_parser()  # imports every module
    for name, (module, help_text) in cli.LAZY_SUBCOMMANDS.items():
        assert module in sys.modules, module
        cmd = cli.SUBCOMMANDS[name]
        assert cmd.help == help_text, name
    # each module registers the commands listed for it (checked in a fresh interpreter, one module at a time)
    for module in sorted({m for m, _ in cli.LAZY_SUBCOMMANDS.values()}):
        names = sorted(n for n, (m, _) in cli.LAZY_SUBCOMMANDS.items() if m == module)
        code = f"import json, {module}; from meshlines.cli import SUBCOMMANDS; print(json.dumps(list(SUBCOMMANDS)))"
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
        assert set(names) <= set(json.loads(r.stdout)), (module, names, r.stdout + r.stderr)


def test_help_and_info_start_without_the_heavy_modules(grid_off):
    """``meshlines --help`` imports neither NumPy nor a subcommand module; ``meshlines info`` no SciPy or
    numba (their imports dominated the start-up; the times are in BENCHMARKS.md)."""
    code = (
        "import sys; from meshlines.cli import main, LAZY_SUBCOMMANDS; import io, contextlib\n"
        "with contextlib.redirect_stdout(io.StringIO()): rc = main(sys.argv[1:])\n"
        "mods = {m.split('.')[0] for m in sys.modules} | set(sys.modules)\n"
        "print(rc, sorted(m for m in mods if m in ('numpy', 'scipy', 'numba', 'matplotlib', 'pyvista')"
        " or m in {v[0] for v in LAZY_SUBCOMMANDS.values()}))"
    )
    r = subprocess.run([sys.executable, "-c", code, "--help"], capture_output=True, text=True, timeout=120)
    assert r.stdout.split(None, 1) == ["0", "[]\n"], r.stdout + r.stderr
    r = subprocess.run(
        [sys.executable, "-c", code, "info", str(grid_off[0])], capture_output=True, text=True, timeout=120
    )
    assert r.stdout.strip() == "0 ['numpy']", r.stdout + r.stderr


def test_every_out_option_has_the_short_form():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, type(parser._subparsers._group_actions[0])))
    seen = 0
    for name, p in sub.choices.items():
        for action in p._actions:
            if "--out" in action.option_strings:
                assert "-o" in action.option_strings, name
                seen += 1
    assert seen >= 7  # curve, smooth, lines, report, demo, draw, cut, gallery


def test_short_out_and_global_quiet_verbose(sphere_off, tmp_path, monkeypatch, capsys):
    path = sphere_off[0]
    out = tmp_path / "c.json"
    assert cli.main(["curve", str(path), "--vertices", "0,5", "-o", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["out"] == str(out) and out.is_file()

    monkeypatch.setattr(cli, "SUBCOMMANDS", dict(cli.SUBCOMMANDS))
    cli.register_subcommand(
        "level", "print the verbosity", lambda p: None, lambda a: cli.echo(cli.verbosity())
    )
    cli.register_subcommand("chatty", "a note", lambda p: None, lambda a: cli.note("working"))
    for argv, level in [([], 0), (["-q"], -1), (["-v"], 1), (["-vv"], 2), (["-q", "-v", "-v"], 1)]:
        assert cli.main([*argv, "level"]) == 0 and capsys.readouterr().out == f"{level}\n", argv
        assert cli.main(["level", *argv]) == 0 and capsys.readouterr().out == f"{level}\n", argv
    assert cli.verbosity() == 0  # reset after the command
    assert cli.main(["chatty"]) == 0 and capsys.readouterr().err == "working\n"
    assert cli.main(["chatty", "--quiet"]) == 0 and capsys.readouterr().err == ""


def test_json_output_is_strict(tmp_path, flat_grid, write_off, capsys):
    """A straight curve on a plane has K0 = 0, so K/K0 is NaN: printed and written as null, not NaN."""
    V, F = flat_grid(5)
    path = write_off(tmp_path / "flat.off", V, F)
    out = tmp_path / "s.json"
    assert cli.main(["smooth", str(path), "--vertices", "0,5", "--json", "-o", str(out)]) == 0
    text = capsys.readouterr().out

    def strict(s):
        return json.loads(s, parse_constant=lambda c: pytest.fail(f"non-standard JSON constant {c}"))

    assert strict(text)["ratio"] is None and strict(text)["K0"] == 0.0
    assert strict(out.read_text())["meta"]["ratio"] is None


def test_strict_dumps_converts_numpy_and_non_finite_values():
    from meshlines._json import dumps

    doc = {"a": np.float64("nan"), "b": [np.inf, -np.inf, 1.5], "c": np.arange(3), "d": (np.int32(2), None)}
    assert json.loads(dumps(doc)) == {"a": None, "b": [None, None, 1.5], "c": [0, 1, 2], "d": [2, None]}
    assert json.loads(dumps({1: Path("x")})) == {"1": "x"}
    with pytest.raises(TypeError, match="object"):
        dumps({"x": object()})
    assert json.loads(dumps({"x": object()}, default=lambda o: "obj")) == {"x": "obj"}


def test_draw_help_names_every_key(capsys):
    assert cli.main(["draw", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for key in ("u undo", "c close", "x clear", "r allowable region", "g straighten", "s save"):
        assert key in text, key
