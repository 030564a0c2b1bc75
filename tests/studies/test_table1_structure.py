"""Structural checks of Table 1 on the quick study (``table1-quick``, 4 surfaces per row).

The paper's Table 1 has properties that do not depend on matching its numbers (``docs/reconstruction.md``,
"Dynamics"): rows 1 and 4 (t = 0.5 after 20 and after 100 iterations) are identical, because the run stops at
the first iteration with K ≤ t·K0, well before 20 iterations; and every t = 0.5 row ends below 0.5. Both follow
from the stop rule ``target_band="none"`` and are checked here per surface on the study's own trials (the
second on the δ = 0.25 rows only; it fails on rows 13–15).

Two further properties of the paper do *not* hold for our reconstruction (``docs/reconstruction.md``): rows 2
and 3 (n = 20, t = 0.1 and t = 0) within 3 % in K' (ours differ by about 4 %), and d(t = 0.5) under noise below
the clean d (ours is about twice the clean d under parametric noise). They are tested as strict expected
failures, so a change of the method that makes either hold shows up as an unexpected pass.
"""

from __future__ import annotations

import json

import pytest

from meshlines.studies import load_results, load_study, run_study


@pytest.fixture(scope="module")
def quick_rows(tmp_path_factory):
    store = tmp_path_factory.mktemp("table1-quick") / "quick.sqlite"
    run_study(load_study("table1-quick"), store=store, executor="serial", progress=False)
    rows = load_results(store)
    assert rows and all(r["status"] == "ok" for r in rows), [r["error"] for r in rows if r["status"] != "ok"]
    return rows


def _param(row, key):
    return json.loads(row["method_params"])[key]


def _select(rows, group, t):
    out = [r for r in rows if r["group"] == group and _param(r, "t") == t]
    return sorted(out, key=lambda r: r["repetition"])


def test_rows_1_and_4_are_identical(quick_rows):
    """t = 0.5 after 20 and after 100 iterations: the same surfaces, the same results (the run stops early)."""
    n20 = _select(quick_rows, "n20-d0.25-clean", 0.5)
    n100 = _select(quick_rows, "n100-d0.25-clean", 0.5)
    assert len(n20) == len(n100) == 4
    for a, b in zip(n20, n100, strict=True):
        assert a["K0"] == b["K0"]  # shared surfaces
        assert a["reason"] == b["reason"] == "target_reached"
        assert a["iterations"] < 20
        assert a["K"] == pytest.approx(b["K"], rel=1e-12)
        assert a["hausdorff"] == pytest.approx(b["hausdorff"], rel=1e-12)


def test_every_t_half_row_ends_below_one_half(quick_rows):
    """Every δ = 0.25 t = 0.5 run of the quick study (rows 1, 4 and 7) stops at K ≤ t·K0, so every such row
    mean is below 0.5, and not far below (the stop is the first iteration below the target).

    Not for rows 13–15 (δ = 0.75, γp = 0.02, γg = 0.03): about half of our t = 0.5 runs there stop with
    ``no_decrease`` above the target (``table1``: 23 of 50; row mean 0.53, the paper's 0.44).
    """
    groups = {r["group"] for r in quick_rows}
    assert "n100-d0.75-p0.02-g0.03" in groups
    groups = sorted(groups - {"n100-d0.75-p0.02-g0.03"})
    assert len(groups) == 3
    for group in groups:
        runs = _select(quick_rows, group, 0.5)
        assert runs, group
        for r in runs:
            assert r["reason"] == "target_reached", (group, r["repetition"], r["reason"])
            assert r["K"] <= 0.5 * r["K0"] * (1 + 1e-12), (group, r["repetition"])
        mean_ratio = sum(r["K"] for r in runs) / sum(r["K0"] for r in runs)
        assert 0.4 < mean_ratio < 0.5, (group, mean_ratio)


def _mean(rows, key):
    return sum(r[key] for r in rows) / len(rows)


@pytest.mark.xfail(strict=True, reason="ours differ by about 4 % (docs/reconstruction.md, H2)")
def test_rows_2_and_3_end_within_3_percent(quick_rows):
    k2 = _mean(_select(quick_rows, "n20-d0.25-clean", 0.1), "K")
    k3 = _mean(_select(quick_rows, "n20-d0.25-clean", 0.0), "K")
    assert abs(k2 - k3) <= 0.03 * (k2 + k3) / 2, (k2, k3)


@pytest.mark.xfail(
    strict=True, reason="noise makes our t = 0.5 runs move further (docs/reconstruction.md, H3)"
)
def test_noise_lowers_d_at_t_one_half(quick_rows):
    clean = _mean(_select(quick_rows, "n100-d0.25-clean", 0.5), "hausdorff")
    for group in ("n100-d0.25-p0.01", "n100-d0.25-g0.01"):
        assert _mean(_select(quick_rows, group, 0.5), "hausdorff") < clean, group
