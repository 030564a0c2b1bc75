"""Conformance of every registered feature-line method (including one registered from outside the package and
one loaded through an entry point), the plugin loader, and the "add your own method" example."""

import os
import runpy
import sys
import textwrap
from pathlib import Path

import pytest

from meshlines import Mesh, registry
from meshlines.lines import zero_crossings
from meshlines.methods._lines_registry import register_all
from meshlines.plugins import PluginWarning, load_entry_points
from meshlines.testing import conformance

register_all()  # idempotent; meshlines.methods calls it too once the lead wires it in
BUILTIN = [
    "contours",
    "crease_lines",
    "ridges_valleys",
    "demarcating_curves",
    "suggestive_contours",
    "suggestive_highlights",
    "isophotes",
    "photic_extremum_lines",
    "laplacian_lines",
    "apparent_ridges",
    "principal_highlights",
    "curvature_zero_lines",
    "image_space",
]
EXTERNAL = "external_height_lines"
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "lines" / "plot_add_your_own_method.py"


class ExternalHeightLines(registry.Entry):
    """A method defined outside meshlines: level lines of the height z = level."""

    name = EXTERNAL
    role = "lines"
    parameters = {"level": [0.0, 0.1]}
    defaults = {"level": 0.0}

    def run(self, mesh, **params):
        p = self.check_params(params)
        return zero_crossings(mesh, mesh.V[:, 2] - p["level"], label="height")


@pytest.fixture
def isolated_registry(monkeypatch):
    """A private copy of the registry, so entries registered by a test do not leak into others."""
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    return registry


@pytest.fixture(scope="module")
def tiny_meshes():
    return conformance.lines_test_meshes()  # the meshes of the checks plugin authors run


def check_contract(ls, mesh):
    conformance.check_line_set(ls, mesh)


def test_builtin_entries_are_registered_as_lines():
    names = registry.available(role="lines")
    assert set(BUILTIN) <= set(names)
    for name in BUILTIN:
        e = registry.get(name)
        assert e.role == "lines" and e.description
        assert set(e.parameters) <= set(e.defaults)


@pytest.mark.parametrize("name", sorted(set(registry.available(role="lines")) | {EXTERNAL}))
@pytest.mark.parametrize("mesh_name", ["ellipsoid", "graph"])
def test_every_lines_method_satisfies_the_contract(name, mesh_name, tiny_meshes, isolated_registry):
    if name == EXTERNAL:
        registry.register(ExternalHeightLines)  # registered from outside the package, as a user would
    # the same checks a plugin author runs (meshlines.testing.conformance)
    runs = conformance.check_lines_method(
        name, {mesh_name: tiny_meshes[mesh_name]}, on_skip=lambda mesh, reason: pytest.skip(reason)
    )
    assert runs == max(1, len(registry.expand_grid(registry.get(name).parameters)))


def write_plugin(root):
    (root / "meshlines_toy_plugin.py").write_text(
        textwrap.dedent("""
        import numpy as np
        from meshlines.registry import Entry
        from meshlines.lines import zero_crossings

        class ToyPluginLines(Entry):
            name = "toy_plugin_lines"
            role = "lines"
            defaults = {"axis": 0}

            def run(self, mesh, **params):
                p = self.check_params(params)
                return zero_crossings(mesh, mesh.V[:, p["axis"]], label="toy")

        class SmootherNotLines(Entry):
            name = "toy_wrong_role"
            role = "smoother"

        def make_entries():
            class Factory(ToyPluginLines):
                name = "toy_factory_lines"
            return [Factory]

        NOT_AN_ENTRY = 42
    """)
    )
    (root / "meshlines_broken_plugin.py").write_text(
        "raise ImportError('this plugin needs a missing library')\n"
    )
    dist = root / "meshlines_toy_plugin-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: meshlines-toy-plugin\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(
        textwrap.dedent("""
        [meshlines.lines]
        toy = meshlines_toy_plugin:ToyPluginLines
        factory = meshlines_toy_plugin:make_entries
        broken = meshlines_broken_plugin:Whatever
        notanentry = meshlines_toy_plugin:NOT_AN_ENTRY
        wrongrole = meshlines_toy_plugin:SmootherNotLines
    """)
    )


@pytest.fixture
def toy_plugin(tmp_path, monkeypatch):
    write_plugin(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    for mod in ("meshlines_toy_plugin", "meshlines_broken_plugin"):
        sys.modules.pop(mod, None)


def test_entry_point_plugins_load_and_broken_ones_are_skipped(toy_plugin, isolated_registry, tiny_meshes):
    with pytest.warns(PluginWarning) as record:
        loaded = load_entry_points()
    assert sorted(c.name for c in loaded) == ["toy_factory_lines", "toy_plugin_lines"]
    messages = " ".join(str(w.message) for w in record)
    for bad in ("'broken'", "'notanentry'", "'wrongrole'"):
        assert bad in messages
    assert "missing library" in messages and len(record) == 3
    assert {"toy_plugin_lines", "toy_factory_lines"} <= set(registry.available(role="lines"))
    mesh = Mesh(*tiny_meshes["ellipsoid"])
    ls = registry.get("toy_plugin_lines").run(mesh)
    check_contract(ls, mesh)
    assert ls.n_polylines == 1
    # loading twice is harmless (same classes); other groups are empty
    with pytest.warns(PluginWarning):
        again = load_entry_points()
    assert [c.name for c in again] == [c.name for c in loaded]
    assert load_entry_points("meshlines.nothing-here") == []


def test_add_your_own_method_example_runs(isolated_registry, monkeypatch, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.chdir(tmp_path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setattr(sys, "argv", [str(EXAMPLE), "figure.png"])  # the guide saves its figure there
    try:
        ns = runpy.run_path(str(EXAMPLE), run_name="__main__")
    finally:
        plt.close("all")
    assert "example_parabolic_lines" in registry.available(role="lines")
    assert "2 polylines" in capsys.readouterr().out
    assert ns["ParabolicLines"].role == "lines"
    assert os.listdir(tmp_path) == ["figure.png"]  # the figure, and nothing else
    assert (tmp_path / "figure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
