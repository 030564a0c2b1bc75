"""Type hints on the public API: every public function and method of the typed modules is annotated, and
mypy (pinned in the ``test`` extra) finds no error in them (configuration: ``[tool.mypy]`` in pyproject.toml)."""

import functools
import importlib
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: module -> the public names whose signatures must be fully annotated (None: the module's __all__)
TYPED = {
    "meshlines": None,
    "meshlines.mesh": None,
    "meshlines.surface_curve": None,
    "meshlines.geometry": None,
    "meshlines.initial_curves": ["dijkstra_path", "dijkstra_curve", "find_hairpins", "plane_cut_curve",
                                 "snap_polyline", "curve_on_mesh"],
    "meshlines.io": ["read_mesh", "write_mesh", "MeshIOError"],
    "meshlines.lines": ["LineSet", "zero_crossings", "mesh_edge_lines", "length_scale", "bounding_sphere",
                        "rtsc_feature_size", "near_boundary", "zero_crossings_unsigned", "hermite_crossings"],
    "meshlines.registry": ["Entry", "register", "available", "get", "expand_grid", "config_id",
                           "parse_config_id", "select"],
    "meshlines.interop": None,
    "meshlines.plugins": None,
    "meshlines.testing": [n for n in ("grid", "height_field", "icosphere", "torus", "graph_grid", "cubic_height",
                                      "zigzag_path", "vertex_curve")],
    "meshlines.conformance": None,
    "meshlines.cli": ["main", "build_parser", "register_subcommand", "echo", "note", "verbosity",
                      "trial_exit_status"],
    "meshlines.datasets_gen.catalogue": None,
    "meshlines.datasets_gen": None,
    "meshlines.metrics": None,
    "meshlines.baselines": None,
    "meshlines.camera": None,
    "meshlines.cut": None,
    "meshlines.sleeve": None,
    "meshlines.line_filters": None,
    "meshlines.visibility": ["DepthMap", "split_visibility", "visible_segments"],
    "meshlines.diffgeo": None,
    "meshlines.methods.lines_apparent": None,
    "meshlines.methods.lines_suggestive": None,
    "meshlines.methods.lines_pel": None,
    "meshlines.methods.lines_principal": None,
    "meshlines.methods.lines_contours": None,
    "meshlines.methods.lines_laplacian": None,
    "meshlines.methods.lines_isophotes": None,
    "meshlines.methods.lines_demarcating": None,
    "meshlines.methods.lines_ridges": None,
    "meshlines.methods.lines_creases": None,
    "meshlines.reports": None,
    "meshlines.methods": ["smooth_curve", "CurveSmoother", "SmoothingResult"],
    "meshlines.studies": ["run_study", "load_results", "to_pandas", "export_csv", "export_parquet",
                          "default_store_path"],
}  # fmt: skip


def _callables(obj):
    """``(qualified name, function)`` of a function, or of a class's own public methods and properties."""
    if inspect.isfunction(obj):
        yield obj.__qualname__, obj
        return
    if not inspect.isclass(obj):
        return
    for name, member in vars(obj).items():
        if name.startswith("_") and name != "__init__":
            continue
        if isinstance(member, (classmethod, staticmethod)):
            member = member.__func__
        elif isinstance(member, property):
            member = member.fget
        elif isinstance(member, functools.cached_property):
            member = member.func
        if inspect.isfunction(member) and member.__module__ == obj.__module__:
            if name == "__init__" and "__dataclass_fields__" in vars(obj):
                continue  # generated from the annotated fields
            yield f"{obj.__qualname__}.{name}", member


def _unannotated(fn):
    sig = inspect.signature(fn)
    missing = [
        p.name
        for i, p in enumerate(sig.parameters.values())
        if p.annotation is inspect.Parameter.empty and not (i == 0 and p.name in ("self", "cls"))
    ]
    if sig.return_annotation is inspect.Signature.empty:
        missing.append("return")
    return missing


@pytest.mark.parametrize("module", sorted(TYPED))
def test_public_api_is_annotated(module):
    mod = importlib.import_module(module)
    names = TYPED[module] if TYPED[module] is not None else [n for n in mod.__all__ if not n.startswith("__")]
    problems = {}
    checked = 0
    for name in names:
        for qual, fn in _callables(getattr(mod, name)):
            checked += 1
            missing = _unannotated(fn)
            if missing:
                problems[qual] = missing
    assert checked, module
    assert not problems, f"{module}: unannotated parameters or returns: {problems}"


def test_package_is_marked_typed():
    import meshlines

    assert (Path(meshlines.__file__).parent / "py.typed").is_file()


def test_mypy_finds_no_errors_in_the_typed_modules():
    pytest.importorskip("mypy", reason="mypy is not installed (the 'test' extra)")
    if not (ROOT / "pyproject.toml").is_file():
        pytest.skip("not running from a source checkout")
    # the cache (.mypy_cache, ignored by git) makes reruns take about a second; a cold run about 30 s of CPU
    cmd = [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml")]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert "Success" in proc.stdout, proc.stdout
