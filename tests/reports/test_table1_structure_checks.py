"""The structural checks of Table 1 and the K0 spread test, on the paper's own numbers and on hand-made rows."""

import math

import pytest

from meshlines.reports import paper_table1
from meshlines.reports.table1_score import k0_spread, structural_checks, structural_sentence


def _paper_rows(ours_by_row=None):
    """Comparison-like rows: the paper's values as '_paper' and (by default) as ours too."""
    out = []
    for r in paper_table1():
        rec = {"row": int(r["row"]), "n": 50, "t": r["t"]}
        for k in ("kappa_before", "kappa_after", "ratio", "hausdorff_x100"):
            rec[k] = rec[f"{k}_paper"] = float(r[k])
        rec["kappa_before_sd"] = 1.0
        rec.update((ours_by_row or {}).get(rec["row"], {}))
        out.append(rec)
    return out


def test_the_paper_passes_its_own_structural_checks():
    checks = structural_checks(_paper_rows(), paper=True)
    assert [c["name"] for c in checks] == ["rows_2_3", "rows_1_4", "below_half", "noise_d"]
    assert all(c["pass"] is True for c in checks)
    assert "4 of 4 hold" in structural_sentence(checks)


@pytest.mark.parametrize(
    ("row", "change", "failing"),
    [
        (3, {"kappa_after": 4.98 * 1.035}, "rows_2_3"),  # 3.4 % apart
        (4, {"hausdorff_x100": 0.82 * 1.01}, "rows_1_4"),  # d 1 % apart
        (10, {"ratio": 0.5}, "below_half"),  # "below" is strict
        (7, {"hausdorff_x100": 0.82}, "noise_d"),  # equal to the clean d is not below it
    ],
)
def test_each_check_fails_just_outside_its_bound(row, change, failing):
    checks = {c["name"]: c["pass"] for c in structural_checks(_paper_rows({row: change}))}
    assert checks.pop(failing) is False
    assert all(checks.values())


def test_a_check_without_its_rows_is_undecided():
    rows = [r for r in _paper_rows() if r["row"] not in (2, 3)]
    checks = {c["name"]: c["pass"] for c in structural_checks(rows)}
    assert checks["rows_2_3"] is None and checks["rows_1_4"] is True


def test_k0_spread_is_a_chi_square_test_of_the_paper_row_means():
    spread = {s["setting"]: s for s in k0_spread(_paper_rows())}
    p = spread["γp = 0.01"]
    m = [21.75, 20.18, 22.05]
    mbar = sum(m) / 3
    chi2 = sum((x - mbar) ** 2 for x in m) / (1.0 / 50)  # our sd 1 per surface, 50 surfaces per row
    assert p["chi2"] == pytest.approx(chi2, rel=1e-12) and p["dof"] == 2
    assert p["p"] == pytest.approx(math.exp(-chi2 / 2), rel=1e-9)  # χ² survival with 2 dof
    assert p["implied_sd"] == pytest.approx(math.sqrt(sum((x - mbar) ** 2 for x in m) / 2) * math.sqrt(50))
    # with an sd as large as the implied one, the spread is unremarkable
    big = {r: {"kappa_before_sd": p["implied_sd"]} for r in (7, 8, 9)}
    again = {s["setting"]: s for s in k0_spread(_paper_rows(big))}["γp = 0.01"]
    assert again["p"] == pytest.approx(math.exp(-1.0), rel=1e-9)  # χ² = dof = 2
