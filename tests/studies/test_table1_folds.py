"""The fold detector of the Table 1 dataset: faces turned over in the (x, y) parameter plane by the parametric
noise, counted on hand-made grids (one flipped triangle, none) and recorded by the cubic_polynomial dataset
and a study, without changing the surfaces."""

import numpy as np
import pytest

from meshlines.studies import build_dataset, load_results, run_study
from meshlines.studies.datasets import parameter_plane_folds


def _grid(n):
    """An n × n unit-spacing grid, vertex (i, j) at index j*n + i, quads split along (i, j)-(i+1, j+1), CCW."""
    V = np.array([[i, j, 0.0] for j in range(n) for i in range(n)], dtype=float)
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            F += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return V, np.array(F)


def _face(F, verts):
    hits = [k for k, f in enumerate(F) if set(f.tolist()) == set(verts)]
    assert len(hits) == 1
    return hits[0]


def test_one_flipped_triangle_is_found_and_located():
    n = 6
    V0, F = _grid(n)
    V = V0.copy()
    v = 1 * n + 1  # vertex (1, 1), moved across the edge (2, 1)-(2, 2) of its link
    V[v, :2] = [2.2, 1.5]
    # by hand: of the six triangles around (1, 1) only (1,1),(2,1),(2,2) changes orientation
    flipped = _face(F, [v, 1 * n + 2, 2 * n + 2])
    curve = [j * n + 5 for j in range(n)]  # the column i = 5: 3 edge hops from (2, *), 4 from (1, 1)
    folds = parameter_plane_folds(V0, V, F, curve_vertices=curve, rings=2)
    assert folds.faces.tolist() == [flipped]
    assert folds.near_curve.tolist() == []
    assert parameter_plane_folds(V0, V, F, curve_vertices=curve, rings=3).near_curve.tolist() == [flipped]
    assert parameter_plane_folds(V0, V, F, curve_vertices=[v], rings=0).near_curve.tolist() == [flipped]
    assert parameter_plane_folds(V0, V, F).near_curve.size == 0  # no curve given


def test_unflipped_grids_have_no_folds():
    n = 6
    V0, F = _grid(n)
    assert parameter_plane_folds(V0, V0, F, curve_vertices=[0], rings=2).faces.size == 0
    # every vertex moved by less than half the smallest altitude (1/√2): no vertex crosses an opposite edge
    rng = np.random.default_rng(7)
    V = V0.copy()
    V[:, :2] += rng.uniform(-0.17, 0.17, size=(V.shape[0], 2))
    V[:, 2] = rng.normal(size=V.shape[0])  # heights never matter
    assert parameter_plane_folds(V0, V, F).faces.size == 0


def test_orientation_is_relative_to_the_reference():
    V0, F = _grid(5)
    mirrored = V0 * np.array([-1.0, 1.0, 1.0])  # every face clockwise
    assert parameter_plane_folds(mirrored, mirrored, F).faces.size == 0
    assert parameter_plane_folds(V0, mirrored, F).faces.tolist() == list(range(len(F)))
    collapsed = V0.copy()
    collapsed[6, :2] = collapsed[7, :2]  # vertex (1, 1) onto (2, 1): the faces sharing both collapse
    got = parameter_plane_folds(V0, collapsed, F).faces.tolist()
    assert got == sorted(k for k, f in enumerate(F) if {6, 7} <= set(f.tolist()))


def test_bad_input_names_the_argument():
    V0, F = _grid(4)
    with pytest.raises(ValueError, match="V:"):
        parameter_plane_folds(V0, V0[:-1], F)
    with pytest.raises(ValueError, match="F:"):
        parameter_plane_folds(V0, V0, F + 100)
    with pytest.raises(ValueError, match="rings"):
        parameter_plane_folds(V0, V0, F, rings=-1)
    with pytest.raises(ValueError, match="curve_vertices"):
        parameter_plane_folds(V0, V0, F, curve_vertices=[99])
    flat = V0.copy()
    flat[:, 1] = 0.0
    with pytest.raises(ValueError, match="V_ref"):
        parameter_plane_folds(flat, V0, F)


ROW13 = {"delta": 0.75, "parametric_noise": 0.02, "geometric_noise": 0.03, "curve": "hhdd9", "n": 41}


def test_dataset_records_the_folds_and_keeps_the_surface():
    import meshlines.datasets_gen as dg

    p = build_dataset("cubic_polynomial", ROW13, rng=123)
    # the surface is the unchanged generator output (same draws, same order)
    rng = np.random.default_rng(123)
    s = dg.random_cubic_surface(0.75, rng=rng, n=41)
    V = dg.geometric_noise(dg.parametric_noise(s, 0.02, rng=rng), 0.03, rng=rng)
    np.testing.assert_array_equal(p.mesh.V, V)
    # an independent count: on a height field a face turned over in (x, y) has a downward normal
    X = np.asarray(p.mesh.V)
    F = np.asarray(p.mesh.F)
    nz = np.cross(X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]])[:, 2]
    down = np.flatnonzero(nz <= 0)
    assert p.info["folded_faces"] == down.size > 0
    path = set(dg.table1_initial_path("hhdd9", n=41).tolist())
    ring = set()
    for v in path:
        ring.update(p.mesh.k_ring(v, 2))
    near = [k for k in down if set(F[k].tolist()) & ring]
    assert p.info["folded_near_curve"] == len(near)
    # γp = 0.01 on the 0.05 grid cannot fold (2·γp·√2 < 0.05/√2); no noise neither
    for params in ({"parametric_noise": 0.01}, {}):
        q = build_dataset("cubic_polynomial", {"delta": 0.25, **params}, rng=5)
        assert q.info["folded_faces"] == 0 and q.info["folded_near_curve"] == 0


def test_a_study_records_the_fold_counts(tmp_path):
    study = {
        "name": "folds-tiny",
        "seed": 3,
        "repetitions": 2,
        "metrics": ["K0", "folded_faces", "folded_near_curve"],
        "datasets": [{"id": "cubic", "generator": "cubic_polynomial", "params": ROW13}],
        "groups": [{"id": "g", "datasets": ["cubic"], "methods": ["lawonn2014[t=0.5,iterations=1]"]}],
    }
    store = tmp_path / "s.sqlite"
    run_study(study, store=store, executor="serial", progress=False)
    rows = load_results(store)
    assert len(rows) == 2
    for r in rows:
        again = build_dataset("cubic_polynomial", ROW13, rng=r["dataset_seed"])
        assert r["folded_faces"] == again.info["folded_faces"] > 0
        assert r["folded_near_curve"] == again.info["folded_near_curve"]
