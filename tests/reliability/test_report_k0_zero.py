"""A report over a study with one legitimate trial whose initial curve is already geodesic (K0 = 0).

A straight vertex path across a flat grid has zero discrete geodesic curvature, so K0 = 0 and K/K0 is
undefined. The trial itself is fine (the method has nothing to do); ``meshlines report`` used to abort on it
("histories: the initial K ... got np.float64(0.0)") while replaying the convergence histories. Now the report
is written; the convergence figure leaves such runs out and says so in its caption (under the plot).
"""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from meshlines import Mesh, SurfaceCurve, SurfacePoint
from meshlines.cli import main
from meshlines.studies import load_results, run_study
from meshlines.studies.datasets import Problem, register_dataset


def flat_straight(rng, *, n=9):
    """A flat n × n grid over [0, 1]² with the straight middle row as the curve (K0 = 0 exactly)."""
    t = np.linspace(0.0, 1.0, n)
    y, x = np.meshgrid(t, t, indexing="ij")
    V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i, (j + 1) * n + i + 1
            F += [(a, b, d), (a, d, c)]
    mesh = Mesh(V, np.asarray(F), name=f"flat{n}")
    row = n // 2
    pts = [SurfacePoint.vertex(row * n + i) for i in range(1, n - 1)]
    return Problem(mesh, SurfaceCurve(mesh, pts), h=1 / (n - 1))


register_dataset("flat_straight_k0", flat_straight, replace=True)


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    d = tmp_path_factory.mktemp("k0")
    toml = d / "k0.toml"
    toml.write_text(
        textwrap.dedent(
            """
            name = "k0-zero"
            seed = 1
            metrics = ["K0", "K", "ratio", "hausdorff", "iterations", "reason"]
            methods = ["lawonn2014[t=0.5|0.1,iterations=5]"]
            [[datasets]]
            id = "flat"
            generator = "flat_straight_k0"
            params = { n = 9 }
            [[datasets]]
            id = "wavy"
            generator = "wavy_grid"
            params = { n = 9 }
            """
        ),
        encoding="utf-8",
    )
    path = d / "k0.sqlite"
    run_study(toml, store=path, executor="serial", progress=False)
    return path


def test_the_trial_is_legitimate(store):
    rows = load_results(store)
    flat = [r for r in rows if r["dataset_id"] == "flat"]
    assert flat and all(r["status"] == "ok" for r in flat), [r["error"] for r in flat]
    assert all(r["K0"] == 0.0 for r in flat)


def test_report_is_written_with_a_k0_zero_trial(store, tmp_path, capsys):
    out = tmp_path / "report"
    code = main(["report", str(store), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    assert (out / "index.html").exists() and (out / "report.md").exists()


def test_plot_convergence_leaves_out_k0_zero_runs(tmp_path):
    pytest.importorskip("matplotlib")
    from meshlines.reports import plot_convergence

    zero = [{"iteration": 0, "K": 0.0}, {"iteration": 1, "K": 0.0}]
    good = [{"iteration": 0, "K": 4.0}, {"iteration": 1, "K": 2.0}]
    p = plot_convergence({"a": [zero, good], "b": zero}, tmp_path / "c.png", size=(4, 3), dpi=40)
    assert p.stat().st_size > 0
    with pytest.raises(ValueError, match="finite and >= 0"):
        plot_convergence({"a": [{"iteration": 0, "K": -1.0}]}, tmp_path / "d.png", size=(4, 3), dpi=40)
