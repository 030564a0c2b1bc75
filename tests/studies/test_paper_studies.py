"""The studies of the paper's figures: their TOML plans, their dataset factories, metrics and the matched
B-spline, and a tiny variant of each run end to end."""

import json
import math
import tomllib

import numpy as np
import pytest

from meshlines import SurfaceCurve
from meshlines.studies import SkipTrial, build_dataset, load_results, load_study, run_study
from meshlines.studies.config import _configs_dir

#: study name -> planned trials (the products spelled out in each TOML)
PLANS = {
    "convergence": 2 * 4 * 3 * 2,  # subdivide x t x tau x n
    "robustness": 10 * 5,  # 4 Fig. 19 + 6 Fig. 20 groups x 5 surfaces
    "benchmark-meshes": 4 * 4 * 2,  # (cow, fandisk) x (open, closed) x 4 t x n (text 20, caption 300)
    "anatomical": 6 * 2,  # 2 phantoms + 4 shared meshes x 2 t
    # height fields: 2 curve families x 10 surfaces x 22 configurations; real meshes: 4 meshes x 2 pick seeds x 16
    "spline-comparison": 2 * 10 * 22 + 4 * 2 * 16,
    "gallery": 4 * 2,  # t x n
    "geodesic": 4 * 4 * 3,  # (cubic, subdivided cubic, cow, fandisk) x 4 surfaces/curves x 3 methods
}


def _definition(name):
    return tomllib.loads(_configs_dir().joinpath(f"{name}.toml").read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", sorted(PLANS))
def test_each_paper_study_loads_and_plans_its_trials(name):
    study = load_study(name)
    trials = study.trials()
    assert study.name == name and len(trials) == PLANS[name]
    assert len({t.key for t in trials}) == len(trials)
    for t in trials:
        if t.method_name == "lawonn2014":
            # tau and n are pinned in the configuration ids, so a change of the method's defaults
            # cannot silently change the experiment
            assert "tau=" in t.method and "iterations=" in t.method, t.method
            assert t.method_params["tau"] in (0.1, 0.05, 0.0)


def test_the_plans_vary_what_the_figures_vary():
    conv = load_study("convergence").trials()
    combos = {
        (
            t.dataset_params["subdivide"],
            t.method_params["t"],
            t.method_params["tau"],
            t.method_params["iterations"],
        )
        for t in conv
    }
    assert len(combos) == 48
    assert {c[1] for c in combos} == {0.5, 0.1, 0.01, 0.0} and {c[3] for c in combos} == {20, 75}
    # the two meshes carry the same surface: the coefficients come from surface_seed, not the dataset seed
    assert {t.dataset_params["surface_seed"] for t in conv} == {18}
    rob = load_study("robustness").trials()
    fig19 = [t for t in rob if t.group.startswith("fig19")]
    assert all(t.dataset_params["fix_curve"] and t.method_params["t"] == 0.1 for t in fig19)
    assert all(t.method_params["iterations"] == 20 for t in fig19)
    fig20 = {
        t.group: (
            t.method_params["t"],
            t.dataset_params["delta"],
            t.dataset_params["parametric_noise"],
            t.dataset_params["geometric_noise"],
        )
        for t in rob
        if t.group.startswith("fig20")
    }
    assert fig20["fig20a"] == (0.1, 0.25, 0.01, 0.0)
    assert fig20["fig20b"] == (0.0, 0.75, 0.02, 0.0)
    assert fig20["fig20c"] == (0.25, 0.75, 0.02, 0.03)
    spl = load_study("spline-comparison")
    assert "meshlines.studies.matched" in spl.imports
    names = {t.method_name for t in spl.trials()}
    assert names == {
        "lawonn2014",
        "bspline_matched",
        "bspline_matched_mean",
        "bspline_lscm",
        "manifold_spline",
        "laplacian",
        "edgeflip_geodesic",
    }


@pytest.mark.realmesh
def test_gallery_curve_is_ordered_by_t_within_each_row(shared_meshes):
    """On the built-in gallery's curve t orders the results: within each n (a gallery row) K/K0 does not
    increase as t decreases, and the smallest t is clearly smoother than the largest."""
    from meshlines.registry import get
    from meshlines.reports.paper_kinds import gallery_order_violations

    trials = load_study("gallery").trials()
    first = trials[0]
    assert {t.dataset_seed for t in trials} == {first.dataset_seed}
    problem = build_dataset(first.generator, dict(first.dataset_params, root=str(shared_meshes)),
                            rng=first.dataset_seed)  # fmt: skip
    ratios = {}
    for t in trials:  # as the study runs them: the registry entry with the trial's full parameters
        res = get(t.method_name).run(problem.mesh, problem.curve, **t.method_params)
        ratios[(t.method_params["t"], t.method_params["iterations"])] = res.ratio
    assert gallery_order_violations(ratios) == [], ratios
    for n in {k[1] for k in ratios}:
        assert ratios[(0.0, n)] < ratios[(0.5, n)] - 0.1, ratios


def test_gallery_order_check_finds_an_unordered_row():
    from meshlines.reports.paper_kinds import gallery_order_violations

    # the vessel phantom's neck loop as the old gallery had it: t = 0.5 smoother than t = 0.3
    bad = {(0.5, 20): 0.143, (0.3, 20): 0.200, (0.1, 20): 0.147, (0.0, 20): 0.131}
    assert gallery_order_violations(bad) == ["n = 20: t = 0.3 gives 0.2 > 0.143 at t = 0.5"]
    assert gallery_order_violations({(0.5, 20): 0.6, (0.0, 20): 0.6}) == []  # ties are ordered


# ------------------------------------------------------------------------------------------------------------
# dataset factories


def test_cubic_curve_maps_the_same_curve_onto_the_subdivided_mesh():
    from meshlines.metrics import total_curvature

    a = build_dataset("cubic_curve", {"surface_seed": 5, "subdivide": 0}, rng=1)
    b = build_dataset("cubic_curve", {"surface_seed": 5, "subdivide": 1}, rng=2)  # another dataset seed
    assert a.info["coeffs"] == b.info["coeffs"] and a.h == b.h == pytest.approx(0.05)
    assert b.mesh.n_faces == 4 * a.mesh.n_faces
    assert len(b.curve) == 2 * len(a.curve) - 1
    Pa, Pb = a.curve.positions, b.curve.positions
    # the original vertices in order, with the edge midpoints between them: the same polyline
    assert np.allclose(Pb[::2], Pa) and np.allclose(Pb[1::2], 0.5 * (Pa[:-1] + Pa[1:]))
    assert total_curvature(b.curve) == pytest.approx(total_curvature(a.curve), rel=1e-9)
    # the staircase (h d) x 8 on the flat grid turns 45° at each of its 15 interior vertices
    flat = build_dataset("cubic_curve", {"delta": 0.0, "surface_seed": 0}, rng=0)
    assert total_curvature(flat.curve) == pytest.approx(15 * math.pi / 4, rel=1e-9)


def test_cubic_curve_random_controls_follow_the_dataset_seed_and_give_a_simple_path():
    a = build_dataset("cubic_curve", {"control": "random", "n_control": 5}, rng=3)
    b = build_dataset("cubic_curve", {"control": "random", "n_control": 5}, rng=3)
    c = build_dataset("cubic_curve", {"control": "random", "n_control": 5}, rng=4)
    va = [p.verts[0] for p in a.curve.points]
    assert va == [p.verts[0] for p in b.curve.points] and va != [p.verts[0] for p in c.curve.points]
    assert len(set(va)) == len(va)  # legs avoid earlier legs: no vertex twice
    assert set(a.info["control_vertices"]) <= set(va)
    with pytest.raises(ValueError, match="control"):
        build_dataset("cubic_curve", {"control": "spiral"}, rng=0)


def test_benchmark_curve_skips_with_the_missing_folder(tmp_path):
    with pytest.raises(SkipTrial, match=r"absent.*root"):
        build_dataset("benchmark_curve", {"mesh": "cow", "root": str(tmp_path / "nowhere")}, rng=0)
    tmp_path.joinpath("other").mkdir()
    with pytest.raises(SkipTrial, match="cow.off is absent"):
        build_dataset("benchmark_curve", {"mesh": "cow", "root": str(tmp_path / "other")}, rng=0)


@pytest.mark.realmesh
def test_benchmark_curve_picks_far_apart_control_vertices(shared_meshes):
    from scipy.sparse import csgraph

    p = build_dataset("benchmark_curve", {"mesh": "cow", "n_control": 4, "root": str(shared_meshes)}, rng=5)
    again = build_dataset(
        "benchmark_curve", {"mesh": "cow", "n_control": 4, "root": str(shared_meshes)}, rng=5
    )
    ctrl = p.info["control_vertices"]
    assert ctrl == again.info["control_vertices"] and ctrl[0] == p.info["seed_vertex"]
    D = csgraph.dijkstra(p.mesh.vertex_adjacency, indices=ctrl)[:, ctrl]
    # farthest-point sampling: the vertex farthest from the seed is a control vertex
    far = int(np.argmax(csgraph.dijkstra(p.mesh.vertex_adjacency, indices=ctrl[0])))
    assert far in ctrl
    assert D[np.triu_indices(4, 1)].min() > 10 * p.mesh.mean_edge_length
    verts = [q.verts[0] for q in p.curve.points]
    assert len(set(verts)) == len(verts) and not p.curve.closed
    closed = build_dataset(
        "benchmark_curve", {"mesh": "cow", "n_control": 4, "closed": True, "root": str(shared_meshes)}, rng=5
    )
    cv = [q.verts[0] for q in closed.curve.points]
    assert closed.curve.closed and len(set(cv)) == len(cv) and len(cv) > len(verts)


def test_anatomical_loop_on_the_vessel_phantom_is_its_neck_loop():
    dg = pytest.importorskip("meshlines.datasets_gen")
    p = build_dataset(
        "anatomical_loop", {"surface": "vessel_phantom", "resolution": 32, "smooth_sigma": 1.0}, rng=0
    )
    ph = dg.vessel_aneurysm_phantom(resolution=32, smooth_sigma=1.0)
    assert isinstance(p.curve, SurfaceCurve) and p.curve.closed
    assert [q.verts[0] for q in p.curve.points] == ph.info["neck_loop"].tolist()
    assert p.info["curve"] == "neck_loop" and json.dumps(p.info)


def test_anatomical_plane_loop_runs_around_the_bone_neck():
    pytest.importorskip("CGAL", reason="plane-cut loops need CGAL")
    p = build_dataset("anatomical_loop", {"surface": "bone_phantom", "resolution": 40}, rng=0)
    o, n = np.array(p.info["plane_origin"]), np.array(p.info["plane_normal"])
    P = p.curve.positions
    assert p.curve.closed and len(set(q.verts[0] for q in p.curve.points)) == len(P)
    # a loop near the cutting plane (a few edge lengths), winding once around the neck axis
    assert np.abs((P - o) @ n).max() < 4 * p.mesh.mean_edge_length
    u = np.cross(n, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    w = np.cross(n, u)
    ang = np.unwrap(np.arctan2((P - o) @ w, (P - o) @ u))
    winding = (ang[-1] - ang[0] + np.angle(np.exp(1j * (ang[0] - ang[-1])))) / (2 * np.pi)
    assert abs(round(winding)) == 1


def test_anatomical_real_meshes_skip_without_the_folder(tmp_path):
    with pytest.raises(SkipTrial, match="absent"):
        build_dataset("anatomical_loop", {"surface": "aneurysm", "root": str(tmp_path)}, rng=0)
    with pytest.raises(ValueError, match="surface"):
        build_dataset("anatomical_loop", {"surface": "liver"}, rng=0)


# ------------------------------------------------------------------------------------------------------------
# metrics and the matched B-spline


def test_history_metrics_agree_with_the_final_metrics():
    from meshlines.registry import get
    from meshlines.studies import compute_metrics

    p = build_dataset("cubic_curve", {"surface_seed": 3, "n": 25, "repeats": 5}, rng=0)
    res = get("lawonn2014").run(p.mesh, p.curve, t=0.1, tau=0.1, iterations=8)
    m = compute_metrics(
        ["ratio", "hausdorff", "iterations", "ratio_history", "distance_history", "problem_info"], p, res
    )
    ratios, dists = json.loads(m["ratio_history"]), json.loads(m["distance_history"])
    assert len(ratios) == len(dists) == m["iterations"] + 1
    assert ratios[0] == 1.0 and ratios[-1] == pytest.approx(m["ratio"], abs=1e-9)
    assert dists[0] == 0.0 and dists[-1] == pytest.approx(m["hausdorff"], abs=1e-9)
    assert all(b <= a + 1e-3 for a, b in zip(ratios, ratios[1:], strict=False))  # K does not grow (safeguard)
    assert json.loads(m["problem_info"])["subdivide"] == 0


def test_matched_bspline_reproduces_the_reference_distance():
    pytest.importorskip("igl")
    pytest.importorskip("CGAL")
    pytest.importorskip("nlopt")
    import meshlines.studies.matched  # noqa: F401  (registers bspline_matched)
    from meshlines.metrics import hausdorff_distance
    from meshlines.registry import get

    p = build_dataset("cubic_curve", {"control": "random", "n_control": 4}, rng=11)
    ref = get("lawonn2014").run(p.mesh, p.curve, t=0.1, tau=0.1, iterations=20)
    res = get("bspline_matched").run(p.mesh, p.curve, t=0.1, tau=0.1, iterations=20)
    d_ref = hausdorff_distance(p.curve, ref.curve, tol=p.mesh.mean_edge_length / 50)
    assert res.info["reference_distance"] == pytest.approx(d_ref)
    assert res.info["reference_ratio"] == pytest.approx(ref.ratio)
    assert res.info["target"] == pytest.approx(d_ref)
    if res.info["converged"]:
        d = hausdorff_distance(p.curve, res.curve, tol=p.mesh.mean_edge_length / 50)
        assert d == pytest.approx(d_ref, rel=0.03)


# ------------------------------------------------------------------------------------------------------------
# tiny end-to-end runs


def tiny(name):
    """A small variant of built-in study ``name`` (same datasets and protocol, fewer and cheaper trials)."""
    d = _definition(name)
    d["name"] = f"{name}-tiny"
    if name == "convergence":
        d["methods"] = ["lawonn2014[t=0.5|0.0,tau=0.1|0.0,iterations=3|6]"]
    elif name == "robustness":
        d["repetitions"] = 2
        d["groups"] = [g for g in d["groups"] if g["id"] in ("fig19-both", "fig20c")]
        for g in d["groups"]:
            g["methods"] = [
                m.replace("iterations=100", "iterations=6").replace("iterations=20", "iterations=4")
                for m in g["methods"]
            ]
    elif name in ("benchmark-meshes", "anatomical", "gallery"):
        keep = {
            "benchmark-meshes": ("cow-open",),
            "anatomical": ("vessel-phantom", "bone-phantom"),
            "gallery": ("aneurysm",),
        }[name]
        d["datasets"] = [x for x in d["datasets"] if x["id"] in keep]
        if name == "gallery":  # the built-in gallery needs the shared aneurysm; the tiny one uses the phantom
            phantom = {"surface": "vessel_phantom", "smooth_sigma": 1.0, "resolution": 64}
            d["datasets"] = [{"id": "phantom", "generator": "anatomical_loop", "params": phantom}]
        for x in d["datasets"]:
            if "resolution" in x["params"]:
                x["params"]["resolution"] = 40
            if x["generator"] == "benchmark_curve":
                x["params"]["n_control"] = 3
        d["methods"] = {
            "benchmark-meshes": ["lawonn2014[t=0.5|0.0,tau=0.1,iterations=2]"],
            "anatomical": ["lawonn2014[t=0.1|0.5,tau=0.1,iterations=3]"],
            "gallery": ["lawonn2014[t=0.5|0.0,tau=0.1,iterations=2|4]"],
        }[name]
    elif name == "spline-comparison":
        d["repetitions"] = 1
        d["datasets"] = [x for x in d["datasets"] if x["id"] == "zigzag"]
        d["methods"] = [
            "lawonn2014[t=0.1,tau=0.1,iterations=5]",
            "bspline_matched[t=0.1,tau=0.1,iterations=5]",
            "laplacian[iterations=5]",
            "edgeflip_geodesic",
        ]
    return d


@pytest.mark.parametrize("name", ["convergence", "robustness", "anatomical", "gallery"])
def test_tiny_variants_run_end_to_end(name, tmp_path):
    summary = run_study(tiny(name), store=tmp_path / "s.sqlite", executor="serial", progress=False)
    rows = load_results(tmp_path / "s.sqlite")
    assert summary.complete and {r["status"] for r in rows} == {"ok"}, [r["error"] for r in rows]
    for r in rows:
        hist = json.loads(r["ratio_history"])
        assert hist[0] == 1.0 and hist[-1] == pytest.approx(r["ratio"], abs=1e-9)
        assert len(hist) == r["iterations"] + 1
        assert json.loads(r["problem_info"])  # the chosen curve is recorded with the trial
    if name == "convergence":
        assert all(len(json.loads(r["distance_history"])) == r["iterations"] + 1 for r in rows)


def test_tiny_benchmark_meshes_skip_with_a_reason_for_another_root(tmp_path):
    d = tiny("benchmark-meshes")
    for x in d["datasets"]:
        x["params"]["root"] = str(tmp_path / "elsewhere")
    summary = run_study(d, store=tmp_path / "s.sqlite", executor="serial", progress=False)
    rows = load_results(tmp_path / "s.sqlite")
    assert summary.complete and {r["status"] for r in rows} == {"skipped"}
    assert all("elsewhere" in r["error"] and "absent" in r["error"] for r in rows)


def test_geodesic_study_sleeve_reaches_the_edge_flip_length(tmp_path):
    """The ``geodesic`` study on its synthetic dataset (2 random cubic surfaces, 41 x 41): t = 0 with
    straighten="sleeve" ends at the edge-flip geodesic's length, the method as published above it."""
    d = _definition("geodesic")
    d["repetitions"] = 2
    d["datasets"] = [x for x in d["datasets"] if x["id"] == "cubic-random"]
    d["datasets"][0].pop("grid")
    run_study(d, store=tmp_path / "g.sqlite", executor="serial", progress=False)
    rows = load_results(tmp_path / "g.sqlite")
    assert {r["status"] for r in rows} == {"ok"} and len(rows) == 6
    by = {}
    for r in rows:
        by.setdefault(r["repetition"], {})[r["method.straighten"] or "edge-flip"] = r["length_ratio"]
    for lengths in by.values():
        assert lengths["sleeve"] == pytest.approx(lengths["edge-flip"], rel=1e-6)
        assert lengths["none"] > lengths["sleeve"] * (1 + 1e-3)
    # its report: the excess length over the edge-flip geodesic per dataset and method
    from meshlines.reports import write_report

    write_report(tmp_path / "g.sqlite", None, tmp_path / "report", kind="auto", embed_images=False)
    import csv

    with open(tmp_path / "report" / "tables" / "geodesic.csv", newline="") as fh:
        table = {r["method"]: r for r in csv.DictReader(line for line in fh if not line.startswith("#"))}
    sleeve = next(r for m, r in table.items() if "straighten=sleeve" in m)
    plain = next(r for m, r in table.items() if "straighten=none" in m)
    assert abs(float(sleeve["excess_mean"])) < 1e-4 and sleeve["within"] == "2/2"
    assert float(plain["excess_mean"]) > 0.1 and plain["within"] == "0/2"
