"""Plugins: a study that imports its own package runs, reports (the report imports what the study imports)
and replays; a plugin author checks the package's entries with ``meshlines.testing.conformance``."""

import os
import subprocess
import sys
import textwrap
from types import SimpleNamespace

import pytest

from meshlines import registry
from meshlines.lines import zero_crossings
from meshlines.plugins import import_study_modules, study_imports
from meshlines.testing import conformance

PLUGIN = '''
"""A plugin package: a smoother that returns its input curve (the identity)."""
from types import SimpleNamespace

from meshlines.registry import Entry, register


@register
class MeanZero(Entry):
    name = "mean_zero"
    role = "smoother"
    description = "test plugin: returns the input curve"
    defaults = {"iterations": 1}

    def run(self, mesh, curve, **params):
        self.check_params(params)
        return SimpleNamespace(curve=curve)
'''

STUDY = """
name = "plugged"
seed = 1
imports = ["meshlines_test_plugin_pkg"]
metrics = ["K0", "K", "ratio"]
methods = ["mean_zero", "lawonn2014[iterations=2]"]
[[datasets]]
id = "w"
generator = "wavy_grid"
params = { n = 7 }
"""


def _cli(args, cwd, pythonpath):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(pythonpath)] if pythonpath else [])
    env["VTK_DEFAULT_OPENGL_WINDOW"] = env.get("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    return subprocess.run(
        [sys.executable, "-m", "meshlines", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_report_imports_the_studys_plugins(tmp_path):
    pkg = tmp_path / "site" / "meshlines_test_plugin_pkg"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(textwrap.dedent(PLUGIN), encoding="utf-8")
    (tmp_path / "plugged.toml").write_text(STUDY, encoding="utf-8")
    site = tmp_path / "site"
    r = _cli(["study", "run", "plugged.toml", "--workers", "1", "-q"], tmp_path, site)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "ran 2 trials (ok 2" in r.stdout
    # a fresh interpreter that has never imported the plugin: the report imports it from the study
    r = _cli(["report", "results/plugged.sqlite", "-o", "rep", "--kind", "generic"], tmp_path, site)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "unknown method" not in r.stdout + r.stderr and "replay failed" not in r.stdout
    assert "replayed 2 configuration" in r.stdout  # the plugin's method ran again for the figures
    summary = (tmp_path / "rep" / "tables" / "summary.csv").read_text(encoding="utf-8")
    assert "mean_zero" in summary and "lawonn2014" in summary
    # without the package on the path the report says which module of which study is missing (status 1)
    r = _cli(["report", "results/plugged.sqlite", "-o", "rep2"], tmp_path, None)
    assert r.returncode == 1
    assert "meshlines_test_plugin_pkg" in r.stderr and "'plugged'" in r.stderr and "PYTHONPATH" in r.stderr


def test_study_imports_from_store_metadata():
    assert study_imports({"study_json": '{"imports": ["a", "b"]}'}) == ["a", "b"]
    assert study_imports({"study_json": "not json", "study_toml": 'imports = ["c"]'}) == ["c"]
    assert import_study_modules({"study_json": {"imports": ["json"]}}) == ["json"]
    with pytest.raises(ImportError, match="no_such_module_xyz.*PYTHONPATH"):
        import_study_modules({"study": "s", "study_json": {"imports": ["no_such_module_xyz"]}})


# ------------------------------------------------------------------------------------------------------------
# a plugin author's conformance checks


class _Identity(registry.Entry):
    name = "conformance_identity"
    role = "smoother"
    defaults = {}

    def run(self, mesh, curve, **params):
        self.check_params(params)
        if curve.mesh is not mesh:
            raise ValueError("curve: lies on another mesh")
        return SimpleNamespace(curve=curve)


class _DropsEndPoint(_Identity):
    name = "conformance_drops_end"

    def run(self, mesh, curve, **params):
        from meshlines import SurfaceCurve

        res = super().run(mesh, curve, **params)
        pts = res.curve.points[:-1] if not curve.closed else res.curve.points
        return SimpleNamespace(curve=SurfaceCurve(mesh, pts, closed=curve.closed))


class _WrongK(_Identity):
    name = "conformance_wrong_k"

    def run(self, mesh, curve, **params):
        from meshlines import total_geodesic_curvature

        K0 = total_geodesic_curvature(curve)
        return SimpleNamespace(curve=super().run(mesh, curve, **params).curve, K=K0 + 0.5, K0=K0)


class _HeightLines(registry.Entry):
    name = "conformance_height_lines"
    role = "lines"
    parameters = {"level": [0.0, 0.1]}
    defaults = {"level": 0.0}

    def run(self, mesh, **params):
        p = self.check_params(params)
        return zero_crossings(mesh, mesh.V[:, 2] - p["level"], label="height")


class _DriftingLines(_HeightLines):
    """Breaks determinism: every call draws the level a little higher."""

    name = "conformance_drifting_lines"
    calls = 0

    def run(self, mesh, **params):
        type(self).calls += 1
        p = self.check_params(params)
        return zero_crossings(mesh, mesh.V[:, 2] - p["level"] - 0.01 * self.calls, label="height")


def test_plugin_entries_pass_or_fail_the_conformance_checks():
    assert conformance.check_smoother(_Identity) == 3  # three problems, none declined
    with pytest.raises(
        conformance.ConformanceError, match="conformance_drops_end on noisy_grid: .*end points"
    ):
        conformance.check_smoother(_DropsEndPoint)
    with pytest.raises(
        conformance.ConformanceError, match="K must be the total geodesic curvature of the result"
    ):
        conformance.check_smoother(_WrongK)
    assert conformance.check_lines_method(_HeightLines) == 4  # two meshes x two levels
    with pytest.raises(conformance.ConformanceError, match="a second run on the same mesh gives other lines"):
        conformance.check_lines_method(_DriftingLines)
    with pytest.raises(conformance.ConformanceError, match="role must be 'lines'"):
        conformance.check_lines_method(_Identity)
