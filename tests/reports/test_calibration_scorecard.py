"""The calibration ranking reports each variant's Table 1 scorecard (rows passing K'/K0 ± 0.05, d × 1.5, K0
± 5 %) beside its score; hand-built rows that reproduce the paper, and the same rows with d doubled."""

import json

from meshlines.registry import config_id
from meshlines.reports import paper_table1
from meshlines.reports.calibration import rank_variants

DEFAULTS = {"step": "bounded", "max_step": 0.0175, "target_band": "none", "rings": 2, "tau": 0.1}


def _rows(params, *, d_scale=1.0, k0_scale=1.0, rows=range(1, 13), reps=3):
    out = []
    for prow in paper_table1():
        if prow["row"] not in rows:
            continue
        for r in range(reps):
            wobble = 1 + 0.01 * (r - 1)
            mp = {**params, "t": prow["t"], "iterations": prow["iterations"]}
            dp = {
                "delta": prow["delta"],
                "parametric_noise": prow["parametric_noise"],
                "geometric_noise": prow["geometric_noise"],
                "curve": "hhdd9",
            }
            out.append(
                {
                    "method": config_id("lawonn2014", mp),
                    "method_name": "lawonn2014",
                    "method_params": json.dumps(mp),
                    "dataset_params": json.dumps(dp),
                    "dataset_id": "cubic",
                    "repetition": r,
                    "dataset_seed": prow["row"] * 10 + r,
                    "status": "ok",
                    "K0": prow["kappa_before"] * k0_scale * wobble,
                    "K": prow["kappa_after"] * k0_scale * wobble,
                    "hausdorff": prow["hausdorff_x100"] / 100 * d_scale * wobble,
                }
            )
    return out


def test_scorecard_column_counts_the_rows_that_pass():
    exact = _rows({"step": "bounded", "max_step": 0.0175})
    far_d = _rows({"step": "bounded", "max_step": 0.015}, d_scale=2.0)  # every d off by a factor 2
    low_k0 = _rows({"step": "bounded", "max_step": 0.02}, k0_scale=0.9)  # K0 10 % low, ratios exact
    tab = rank_variants(exact + far_d + low_k0, rows_scored=range(1, 13), defaults=DEFAULTS)
    scores = {r["variant"].split(" · ")[0]: (r["n_pass"], r["scorecard"]) for r in tab}
    assert scores["bounded(max_step=0.0175)"] == (12, "12/12")
    assert scores["bounded(max_step=0.015)"] == (0, "0/12")
    assert scores["bounded(max_step=0.02)"] == (0, "0/12")
    assert "scorecard" in tab.columns and "n_pass" in tab.columns
    # rows 1-6 only: the scorecard counts the scored rows
    clean = rank_variants(exact, rows_scored=range(1, 7), defaults=DEFAULTS)
    assert clean[0]["scorecard"] == "6/6"
