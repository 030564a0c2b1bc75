"""The spline comparison on real meshes: the farthest-point dataset, the mean-distance matched entry and the
claim findings of the report."""

import math
from pathlib import Path

import numpy as np
import pytest

from meshlines.studies.datasets import SkipTrial, build_dataset, fps_picks


def _shared():
    import os

    env = os.environ.get("MESHLINES_SHARED_MESHES")
    return Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared" / "meshes"


def test_fps_curve_reproduces_the_picks_quoted_in_the_issues():
    if not (_shared() / "cow.off").is_file():
        pytest.skip(f"{_shared()} has no cow.off: real-mesh tests need the shared test meshes")
    p = build_dataset("fps_curve", {"mesh": "cow", "fps_seed": 1}, rng=np.random.default_rng(5))
    assert p.info["picks"] == [1306, 2735, 2440, 2576]  # the cow row of the real-curves table
    c = p.curve
    assert c.points[0].verts == (1306,) and c.points[-1].verts == (2576,) and not c.closed


def test_fps_picks_are_farthest_points_on_a_path_graph():
    from meshlines import Mesh

    # a strip of triangles along x: graph distance is the x distance, so the picks are the two ends
    n = 12
    V = np.array([[i, j, 0.0] for i in range(n) for j in range(2)])
    F = [[2 * i, 2 * i + 2, 2 * i + 3] for i in range(n - 1)]
    F += [[2 * i, 2 * i + 3, 2 * i + 1] for i in range(n - 1)]
    m = Mesh(V, F)
    picks = fps_picks(m, 2, seed=0)
    first = int(np.random.default_rng(0).integers(len(V)))
    assert picks[0] == first
    x0 = m.V[first][0]
    assert m.V[picks[1]][0] == (0 if x0 > (n - 1) / 2 else n - 1)  # the far end of the strip


def test_fps_curve_skips_with_the_reason_without_the_meshes(tmp_path):
    with pytest.raises(SkipTrial, match="absent"):
        build_dataset(
            "fps_curve", {"mesh": "cow", "root": str(tmp_path / "none")}, rng=np.random.default_rng(0)
        )


def test_the_mean_distance_matched_entry_matches_the_reference_mean_distance():
    import meshlines.studies.matched  # noqa: F401 - registers the entries and metrics
    from meshlines.initial_curves import dijkstra_curve
    from meshlines.metrics import mean_distance
    from meshlines.registry import get
    from meshlines.testing import height_field

    mesh, k = height_field()
    c = dijkstra_curve(mesh, [3 * k + 2, 12 * k + 20, 21 * k + 5])
    res = get("bspline_matched_mean").run(mesh, c, t=0.1, iterations=20)
    d_ref = res.info["reference_mean_distance"]
    assert res.info["match_measure"] == "mean"
    if res.info["matched"]:
        assert abs(mean_distance(c, res.curve, tol=1e-4) / d_ref - 1) < 0.015
    else:
        assert res.info["match_status"].startswith("not matched")


def _row(method, ds, seed, t, n, ratio, H, md, matched=None, reason="max_iterations"):
    r = {
        "status": "ok",
        "method": f"{method}[t={t}]",
        "dataset": ds,
        "dataset_seed": seed,
        "method_params": {"t": t, "tau": 0.1, "iterations": n},
        "ratio": ratio,
        "hausdorff": H,
        "mean_distance": md,
        "reason": reason,
    }
    if matched is not None:
        r["match_matched"] = int(matched)
    return r


def test_claim_records_count_wins_ties_and_unmatched_pairs():
    from meshlines.reports.spline_findings import claim_paragraph, claim_records, claim_table

    rows = [
        _row("lawonn2014", "zigzag", 1, 0.1, 20, 0.30, 1.0, 0.2),
        _row("bspline_matched", "zigzag", 1, 0.1, 20, 0.50, 1.0, 0.4, matched=True),  # lawonn smoother
        _row("lawonn2014", "zigzag", 2, 0.1, 20, 0.40, 1.0, 0.2),
        _row("bspline_matched", "zigzag", 2, 0.1, 20, 0.41, 1.0, 0.3, matched=True),  # a tie
        _row("lawonn2014", "zigzag", 3, 0.1, 20, 0.40, 1.0, 0.2),
        _row("bspline_matched", "zigzag", 3, 0.1, 20, 0.10, 2.0, 0.9, matched=False),  # not matched: left out
        _row("lawonn2014", "cow", 7, 0.1, 300, 0.50, 1.0, 0.2),
        _row("bspline_matched_mean", "cow", 7, 0.1, 300, 0.20, 3.0, 0.2, matched=True),  # spline smoother
    ]
    recs = {(r["family"], r["n"], r["measure"]): r for r in claim_records(rows)}
    z = recs[("zigzag", 20, "Hausdorff")]
    assert (z["pairs"], z["matched"], z["lawonn_wins"], z["spline_wins"], z["ties"]) == (3, 2, 1, 0, 1)
    assert math.isclose(z["ratio_lawonn"], 0.35) and math.isclose(z["ratio_spline"], 0.455)
    assert recs[("height fields", 20, "Hausdorff")]["pairs"] == 3
    c = recs[("cow", 300, "mean")]
    assert (c["spline_wins"], c["lawonn_wins"]) == (1, 0)
    assert recs[("real meshes", 300, "mean")]["matched"] == 1
    text = claim_paragraph(claim_records(rows))
    assert text.startswith("Paper's claim") and "1 of 3 not matched" in text
    assert "It holds for: none" in text and "cow (n = 300, mean)" in text  # zigzag is a 1-1 split: mixed
    assert len(claim_table(claim_records(rows))) == 2 + len(recs)
