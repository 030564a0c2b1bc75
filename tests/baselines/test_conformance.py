"""Conformance of every registered baseline with the common smoother interface (convention 12)."""

from __future__ import annotations

import numpy as np
import pytest

from meshlines import CurveError, Mesh, SurfaceCurve, registry
from meshlines.baselines import BaselineResult
from meshlines.geometry import total_geodesic_curvature
from meshlines.initial_curves import dijkstra_curve
from meshlines.metrics import hausdorff_distance
from meshlines.testing import conformance, icosphere

BASELINES = ["bspline_lscm", "manifold_spline", "laplacian", "edgeflip_geodesic"]

# ----------------------------------------------------------------------------------------------------
# test meshes come from meshlines.testing


def problem(name):
    """The problems of the conformance checks plugin authors run (``meshlines.testing.conformance``)."""
    return conformance.smoother_test_problems()[name]


def _run(name, mesh, curve, **params):
    entry = registry.get(name)
    missing = entry.missing_requirements()
    if missing:
        pytest.skip(f"{name} needs {missing}")
    skip, reason = entry.skip(mesh=mesh, curve=curve)
    assert not skip, reason
    return entry.run(mesh, curve, **params)


# ----------------------------------------------------------------------------------------------------


def test_all_baselines_are_registered_as_smoothers():
    names = registry.available("smoother")
    for name in BASELINES:
        assert name in names
        entry = registry.get(name)
        assert entry.role == "smoother" and entry.name == name
        assert set(entry.parameters) <= set(entry.defaults)
        for combo in registry.expand_grid(entry.parameters):
            cid = registry.config_id(name, combo)
            assert registry.parse_config_id(cid) == (name, combo)


def _baseline_extras(res, mesh, curve, problem_name):
    """What the built-in baselines promise beyond the common contract: a BaselineResult with the input,
    the parameters and the Hausdorff distance to the input curve."""
    assert isinstance(res, BaselineResult)
    assert res.initial is curve
    assert res.K0 == total_geodesic_curvature(curve) and res.K == total_geodesic_curvature(res.curve)
    assert res.seconds >= 0 and isinstance(res.info, dict)
    h = mesh.mean_edge_length
    d = res.info["distance"]
    assert abs(d - hausdorff_distance(curve, res.curve, tol=h / 200)) <= h / 50


@pytest.mark.parametrize("problem_name", ["noisy_grid", "sphere", "sphere_loop"])
@pytest.mark.parametrize("name", BASELINES)
def test_output_contract(name, problem_name):
    """The conformance checks a plugin author runs (meshlines.testing.conformance), plus the baselines' own."""
    entry = registry.get(name)
    missing = entry.missing_requirements()
    if missing:
        pytest.skip(f"{name} needs {missing}")

    def expect_error(pname, mesh, curve):  # an edge-flip geodesic shrinks a contractible loop to a point
        return CurveError if name == "edgeflip_geodesic" and curve.closed else None

    def extras(res, mesh, curve, pname):
        _baseline_extras(res, mesh, curve, pname)
        assert set(entry.defaults) <= set(res.params)

    runs = conformance.check_smoother(
        name, {problem_name: problem(problem_name)}, expect_error=expect_error, extra_checks=extras
    )
    assert runs == (0 if expect_error(problem_name, *problem(problem_name)) else 1)


@pytest.mark.parametrize("name", BASELINES)
def test_parameter_grid_runs(name):
    mesh, curve = problem("noisy_grid")
    entry = registry.get(name)
    for combo in registry.expand_grid(entry.parameters):
        res = _run(name, mesh, curve, **combo)
        for k, v in combo.items():
            assert res.params[k] == v
        SurfaceCurve(mesh, res.curve.points)


BAD = {
    "bspline_lscm": [({"a": -1.0}, "a"), ({"b": -1.0}, "b"), ({"n_control": 3}, "n_control"),
                     ({"parameterization": "foo"}, "parameterization"), ({"match_knob": "foo"}, "match_knob"),
                     ({"match_distance": -1.0}, "match_distance")],
    "manifold_spline": [({"w_bend": -1.0}, "w_bend"), ({"w_len": -1.0}, "w_len"), ({"w_fit": -1.0}, "w_fit"),
                        ({"step": "foo"}, "step"), ({"spacing": -1.0}, "spacing")],
    "laplacian": [({"lam": 0.0}, "lam"), ({"lam": 1.01}, "lam"), ({"iterations": 0}, "iterations"),
                  ({"projection": "foo"}, "projection")],
    "edgeflip_geodesic": [({"max_iterations": 0}, "max_iterations")],
}  # fmt: skip


@pytest.mark.parametrize("name, kwargs, arg", [(n, kw, a) for n, cases in BAD.items() for kw, a in cases])
def test_bad_parameters_raise_naming_the_argument(name, kwargs, arg):
    mesh, curve = problem("noisy_grid")
    with pytest.raises(ValueError, match=f"^{arg}"):
        _run(name, mesh, curve, **kwargs)


@pytest.mark.parametrize("name", BASELINES)
def test_unknown_parameter_is_rejected(name):
    mesh, curve = problem("noisy_grid")
    with pytest.raises(ValueError, match="unknown parameter"):
        _run(name, mesh, curve, bogus=1)


@pytest.mark.parametrize("name", BASELINES)
def test_curve_on_another_mesh_is_rejected(name):
    mesh, curve = problem("noisy_grid")
    other = icosphere(1)
    with pytest.raises(ValueError, match="^curve"):
        _run(name, other, curve)


@pytest.mark.parametrize("name", BASELINES)
def test_non_manifold_meshes_are_skipped(name):
    mesh, _ = problem("noisy_grid")
    loose = Mesh(mesh.V, mesh.F, allow_nonmanifold=True)
    skip, reason = registry.get(name).skip(mesh=loose)
    assert skip and "manifold" in reason


@pytest.mark.parametrize("name", BASELINES)
def test_invariant_under_rigid_motion_and_vertex_renumbering(name):
    mesh, curve = problem("noisy_grid")
    rng = np.random.default_rng(11)
    Q, R = np.linalg.qr(rng.standard_normal((3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    t = np.array([0.3, -1.2, 2.0])
    perm = rng.permutation(mesh.n_vertices)  # new id of old vertex v is perm[v]
    V2 = np.empty_like(mesh.V)
    V2[perm] = mesh.V @ Q.T + t
    moved = Mesh(V2, perm[mesh.F])
    curve2 = dijkstra_curve(
        moved, [int(perm[p.verts[0]]) for p in (curve[0], curve[len(curve) // 2], curve[-1])]
    )
    base = dijkstra_curve(mesh, [curve[0].verts[0], curve[len(curve) // 2].verts[0], curve[-1].verts[0]])
    a = _run(name, mesh, base)
    b = _run(name, moved, curve2)
    h = mesh.mean_edge_length
    assert hausdorff_distance(a.curve.positions @ Q.T + t, b.curve.positions, tol=h / 100) < 1e-6 * h
    assert b.K == pytest.approx(a.K, rel=1e-6, abs=1e-9)
