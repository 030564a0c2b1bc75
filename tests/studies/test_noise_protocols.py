"""The Table 1 noise-protocol readings of the cubic_polynomial dataset (docs/reconstruction.md, "Noise protocol")."""

import numpy as np
import pytest

from meshlines.studies import build_dataset

dg = pytest.importorskip("meshlines.datasets_gen")

P01 = {"delta": 0.25, "parametric_noise": 0.01}


def _verts(problem):
    return [p.verts[0] for p in problem.curve.points]


def test_the_default_reading_is_the_one_spelled_out():
    a = build_dataset("cubic_polynomial", dict(P01, geometric_noise=0.01), rng=5)
    b = build_dataset(
        "cubic_polynomial",
        dict(
            P01,
            geometric_noise=0.01,
            noise_distribution="uniform",
            parametric_units="xy",
            curve_after_noise=0,
            retriangulate=False,
            folds="keep",
        ),
        rng=5,
    )
    assert np.array_equal(a.mesh.V, b.mesh.V) and np.array_equal(a.mesh.F, b.mesh.F)
    assert _verts(a) == _verts(b) == dg.table1_initial_path("hhdd9").tolist()


def test_noise_ranges_of_the_readings():
    clean = build_dataset("cubic_polynomial", {"delta": 0.25}, rng=7).mesh.V
    uni = build_dataset("cubic_polynomial", P01, rng=7).mesh.V - clean
    sq = build_dataset("cubic_polynomial", dict(P01, parametric_units="unit_square"), rng=7).mesh.V - clean
    gau = build_dataset("cubic_polynomial", dict(P01, noise_distribution="gaussian"), rng=7).mesh.V - clean
    assert np.abs(uni[:, :2]).max() <= 0.01 < np.abs(sq[:, :2]).max() <= 0.02
    # same draws, twice the range: the unit-square reading is the default jitter scaled by 2 in x, y
    np.testing.assert_allclose(sq[:, :2], 2 * uni[:, :2], rtol=0, atol=1e-15)
    # N(0, γ²): sd γ (1681 samples per coordinate: within 5 %), tails beyond γ
    assert np.std(gau[:, :2]) == pytest.approx(0.01, rel=0.05) and np.abs(gau[:, :2]).max() > 0.02
    g = build_dataset(
        "cubic_polynomial", {"delta": 0.25, "geometric_noise": 0.01, "noise_distribution": "gaussian"}, rng=7
    )
    dz = g.mesh.V - clean
    assert np.all(dz[:, :2] == 0) and np.std(dz[:, 2]) == pytest.approx(0.01, rel=0.05)


def test_a_curve_rebuilt_after_the_noise_is_an_edge_path_through_the_control_vertices():
    path = dg.table1_initial_path("hhdd9").tolist()
    same = build_dataset("cubic_polynomial", dict(P01, curve_after_noise=1), rng=2)
    assert _verts(same) == path  # legs between neighbours of an edge path are those edges
    for k in (2, 4):
        p = build_dataset("cubic_polynomial", dict(P01, curve_after_noise=k, retriangulate=True), rng=2)
        v = _verts(p)
        ctrl = path[::k] + ([path[-1]] if path[::k][-1] != path[-1] else [])
        it = iter(v)
        assert all(c in it for c in ctrl)  # the control vertices appear in order
        edges = {tuple(sorted(e)) for e in p.mesh.edges.tolist()}
        assert all(tuple(sorted(e)) in edges for e in zip(v[:-1], v[1:]))
        V, F = p.mesh.V, p.mesh.F
        a, b, c = V[F[:, 0], :2], V[F[:, 1], :2], V[F[:, 2], :2]
        area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        assert np.all(area2 > 0)  # Delaunay faces, all counter-clockwise: nothing folded
        # a Delaunay triangulation of n points with h hull vertices has 2n - 2 - h faces
        assert len(F) == 2 * len(V) - 2 - len(np.unique(_hull(V[:, :2])))
        assert p.info["folded_faces"] == 0


def _hull(P):
    from scipy.spatial import ConvexHull

    return ConvexHull(P).vertices


def test_resampling_folds_leaves_none_near_the_curve():
    heavy = {"delta": 0.75, "parametric_noise": 0.02, "geometric_noise": 0.03}
    kept = [build_dataset("cubic_polynomial", heavy, rng=s).info["folded_near_curve"] for s in range(8)]
    assert max(kept) > 0  # γ_p = 0.02 folds faces near the path on some surfaces
    for s in range(8):
        p = build_dataset("cubic_polynomial", dict(heavy, folds="resample"), rng=s)
        assert p.info["folded_near_curve"] == 0 and p.info["noise_draws"] >= 1
        assert (p.info["noise_draws"] > 1) == (kept[s] > 0)


@pytest.mark.parametrize(
    "params, match",
    [
        ({"noise_distribution": "cauchy"}, "noise_distribution"),
        ({"parametric_units": "cm"}, "parametric_units"),
        ({"folds": "fix"}, "folds"),
        ({"curve_after_noise": -1}, "curve_after_noise"),
        ({"retriangulate": True}, "retriangulate"),
        ({"fix_curve": True, "curve_after_noise": 2}, "fix_curve"),
    ],
)
def test_wrong_protocol_options_name_the_argument(params, match):
    with pytest.raises(ValueError, match=match):
        build_dataset("cubic_polynomial", dict(P01, **params), rng=0)
