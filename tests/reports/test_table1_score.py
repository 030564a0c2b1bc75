"""The Table 1 scorecard: per-row verdicts under the three tolerances on hand-made rows (just inside and just
outside each bound), the sentence and the fold summary, and the report page of the quick table1-demo study
(scorecard first, the paper's one ratio column not labelled as a per-surface mean, d and d % in view)."""

import csv
import html
import os
import re
import shutil
import subprocess

import pytest

from meshlines.reports.table1_score import (
    fold_sentence,
    fold_summary,
    scorecard_sentence,
    table1_verdicts,
)

PAPER = {"kappa_before_paper": 13.40, "ratio_paper": 0.48, "hausdorff_x100_paper": 0.82}


def _row(row=1, **ours):
    base = {"kappa_before": 13.40, "ratio": 0.48, "hausdorff_x100": 0.82}
    base.update(ours)
    return {"row": row, **PAPER, **base}


def _one(**ours):
    return table1_verdicts([_row(**ours)])[0]


def test_exact_paper_values_pass_everything():
    v = _one()
    assert (v["K0_pass"], v["ratio_pass"], v["d_pass"], v["pass_all"], v["fails"]) == (True,) * 4 + ([],)


@pytest.mark.parametrize(
    ("ratio", "ok"),
    [(0.5299, True), (0.5301, False), (0.4301, True), (0.4299, False), (0.53, True), (0.43, True)],
)
def test_ratio_within_plus_minus_0_05(ratio, ok):
    v = _one(ratio=ratio)
    assert v["ratio_pass"] is ok and v["K0_pass"] and v["d_pass"]
    assert v["pass_all"] is ok and v["fails"] == ([] if ok else ["K'/K0"])


@pytest.mark.parametrize(
    ("d", "ok"),
    # 0.82 · 1.5 = 1.23 and 0.82 / 1.5 = 0.54667
    [(1.2299, True), (1.2301, False), (0.5467, True), (0.5466, False), (1.23, True), (0.82 / 1.5, True)],
)
def test_d_within_a_factor_1_5(d, ok):
    v = _one(hausdorff_x100=d)
    assert v["d_pass"] is ok and v["K0_pass"] and v["ratio_pass"]
    assert v["fails"] == ([] if ok else ["d"])


@pytest.mark.parametrize(
    ("k0", "ok"),
    # 5 % of 13.40 = 0.67
    [(14.0699, True), (14.0701, False), (12.7301, True), (12.7299, False), (14.07, True), (12.73, True)],
)
def test_k0_within_5_percent(k0, ok):
    v = _one(kappa_before=k0)
    assert v["K0_pass"] is ok and v["ratio_pass"] and v["d_pass"]
    assert v["fails"] == ([] if ok else ["K0"])


def test_several_failures_are_listed_in_order_and_missing_estimates_are_undecided():
    v = _one(kappa_before=20.0, ratio=0.6, hausdorff_x100=3.0)
    assert v["fails"] == ["K0", "K'/K0", "d"] and v["pass_all"] is False
    w = _one(ratio=float("nan"))
    assert w["ratio_pass"] is None and w["pass_all"] is None and w["fails"] == []
    x = _one(ratio=float("nan"), hausdorff_x100=9.0)
    assert x["pass_all"] is False and x["fails"] == ["d"]


def test_other_tolerances_move_the_bounds():
    v = table1_verdicts([_row(ratio=0.58, hausdorff_x100=1.6, kappa_before=14.5)], ratio_tol=0.1,
                        d_factor=2.0, k0_rel=0.1)[0]  # fmt: skip
    assert v["pass_all"] is True
    with pytest.raises(ValueError, match="d_factor"):
        table1_verdicts([_row()], d_factor=1.0)
    with pytest.raises(ValueError, match="ratio_tol"):
        table1_verdicts([_row()], ratio_tol=-0.1)
    with pytest.raises(ValueError, match="k0_rel"):
        table1_verdicts([_row()], k0_rel=float("nan"))
    with pytest.raises(ValueError, match="ratio_paper"):
        table1_verdicts([{k: v for k, v in _row().items() if k != "ratio_paper"}])


def test_sentence_counts_and_names_the_failing_rows():
    rows = [_row(1), _row(2, ratio=0.6), _row(3, hausdorff_x100=2.0, kappa_before=10.0), _row(4),
            _row(5, ratio=float("nan"))]  # fmt: skip
    text = scorecard_sentence(table1_verdicts(rows))
    assert text.startswith("Scorecard: 2 of 5 Table 1 rows reproduce the paper under all three tolerances")
    assert ": rows 1, 4;" in text
    assert "K'/K0 passes in 3, d in 4, K0 in 4." in text
    assert "row 2 on K'/K0 (0.60 vs 0.48)" in text
    assert "row 3 on K0 (10.0 vs 13.4), d (2.00 vs 0.82)" in text
    assert "Without trials (not scored): row 5." in text


def _trial(row_key, seed, folded, near, status="ok"):
    it, t, delta, gp, gg = row_key
    return {
        "method": f"lawonn2014[iterations={it},t={t}]",
        "dataset_generator": "cubic_polynomial",
        "dataset_params": {"delta": delta, "parametric_noise": gp, "geometric_noise": gg},
        "dataset_seed": seed,
        "status": status,
        "folded_faces": folded,
        "folded_near_curve": near,
    }


def test_fold_summary_counts_shared_surfaces_once():
    from meshlines.reports import paper_table1

    paper = list(paper_table1())
    trials = []
    for t in (0.5, 0.1, 0.0):  # rows 13-15 share their two surfaces
        trials += [_trial((100, t, 0.75, 0.02, 0.03), 1, 10, 0), _trial((100, t, 0.75, 0.02, 0.03), 2, 20, 3)]
        trials.append(_trial((100, t, 0.25, 0.0, 0.01), 7, 0, 0))  # rows 10-12: one clean surface
    trials.append(_trial((100, 0.5, 0.25, 0.0, 0.01), 8, 99, 99, status="failed"))  # left out
    s = fold_summary(trials, paper)
    assert s["by_row"][13]["folded_mean"] == 15.0 and s["by_row"][14]["near_surfaces"] == 1
    assert s["by_row"][10]["surfaces"] == 1 and s["by_row"][1]["surfaces"] == 0
    g = {tuple(x["rows"]): x for x in s["groups"]}
    assert set(g) == {(10, 11, 12), (13, 14, 15)}
    assert g[(13, 14, 15)]["recorded"] == 2 and g[(13, 14, 15)]["folded_max"] == 20
    text = fold_sentence(s)
    assert "on 2 of 2 surfaces of rows 13–15 (15.0 per surface, 10–20), on 1 of them" in text
    assert "none on the 1 surfaces of rows 10–12" in text and "kept as generated" in text
    old = [{k: v for k, v in r.items() if not k.startswith("folded")} for r in trials]
    assert "not recorded" in fold_sentence(fold_summary(old, paper))


# ------------------------------------------------------------------------------------------------------------
# the report of the quick table1-demo study


@pytest.fixture(scope="module")
def demo_report(tmp_path_factory):
    pytest.importorskip("matplotlib", reason="reports draw figures with the 'plot' extra (matplotlib)")
    from meshlines.reports import write_report
    from meshlines.studies import run_study

    base = tmp_path_factory.mktemp("t1demo")
    store = base / "table1-demo.sqlite"
    run_study("table1-demo", store=store, executor="serial", progress=False)
    return write_report(store, None, base / "report")


def _csv_rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_demo_report_opens_with_the_scorecard(demo_report):
    page = html.unescape(demo_report.html.read_text(encoding="utf-8"))
    md = demo_report.markdown.read_text(encoding="utf-8").replace("\\_", "_")
    # the sentence's counts, recomputed here from the Table 1 comparison CSV with the stated tolerances
    n_all, fails = 0, {}
    for r in _csv_rows(demo_report.tables["table1"]["csv"]):
        k0, k0p = float(r["kappa_before"]), float(r["kappa_before_paper"])
        q, qp = float(r["ratio"]), float(r["ratio_paper"])
        d, dp = float(r["hausdorff_x100"]), float(r["hausdorff_x100_paper"])
        bad = [name for name, ok in (("K0", abs(k0 - k0p) <= 0.05 * k0p + 1e-12),
                                     ("K'/K0", abs(q - qp) <= 0.05 + 1e-12),
                                     ("d", dp / 1.5 - 1e-12 <= d <= 1.5 * dp + 1e-12)) if not ok]  # fmt: skip
        n_all += not bad
        fails[int(r["row"])] = bad
    head = f"Scorecard: {n_all} of 15 Table 1 rows reproduce the paper under all three tolerances"
    for text in (page, md):
        assert head in text
        assert "K'/K0 within ±0.05 of the paper's, d within a factor 1.5, K0 within 5 %" in text
        for row, bad in fails.items():
            if bad:
                assert re.search(rf"row {row} on {re.escape(bad[0])} \(", text), (row, bad)
    # the scorecard and its table come first: findings, then the scorecard table, then the run and Table 1
    at = [page.index(s) for s in (head, "<h2>Table 1 scorecard</h2>", "<h2>Run</h2>", "<h2>Table 1: ours")]
    assert at == sorted(at)
    assert "Folded meshes:" in page and "rows 13–15" in page and "kept as generated" in page
    # the structural checks and the K0 spread test are stated beside the scorecard
    for text in (page, md):
        assert re.search(r"Structural checks of the paper's Table 1: \d of 4 hold on ours", text)
        assert "Spread of K0 between rows of one noise setting" in text
    # the per-row table: one row per Table 1 row with its verdicts and the fold columns
    score = _csv_rows(demo_report.tables["table1_score"]["csv"])
    assert [int(r["row"]) for r in score] == list(range(1, 16))
    for r in score:
        assert r["fails"].split() == fails[int(r["row"])]
        folded = float(r["folded_mean"])
        assert (folded > 0) == (int(r["row"]) >= 13), r
    # the paper's single ratio column is not printed as a per-surface mean
    tex = demo_report.tables["table1"]["tex"].read_text(encoding="utf-8")
    for text in (page, md, tex):
        assert "mean K'/K0 (paper)" not in text and "per-surface K'/K0 (paper)" not in text


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        if shutil.which(name):
            return shutil.which(name)
    if os.access("/usr/bin/chromium", os.X_OK):
        return "/usr/bin/chromium"
    pytest.skip("no headless Chromium found (on Debian: apt-get update && apt-get install -y chromium)")


def test_demo_report_tables_fit_a_1280_px_window(demo_report, tmp_path):
    """d and d % show without scrolling sideways: the Table 1 tables are no wider than their box."""
    browser = _chromium()
    script = (
        "<script>addEventListener('load',()=>{const out=[];"
        "for(const id of ['table-table1','table-table1_score']){const t=document.getElementById(id);"
        "const box=t.parentElement;const last=t.querySelector('thead tr').lastElementChild;"
        "out.push(id+':'+t.scrollWidth+':'+box.clientWidth+':'+Math.round(last.getBoundingClientRect().right)"
        "+':'+document.documentElement.clientWidth);}"
        "document.body.setAttribute('data-widths',out.join(';'));});</script>"
    )
    page = tmp_path / "measure.html"
    text = demo_report.html.read_text(encoding="utf-8").replace("</body>", script + "</body>")
    page.write_text(text, encoding="utf-8")
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1280,900", "--virtual-time-budget=5000",
           "--dump-dom", page.as_uri()]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")[-2000:]
    m = re.search(r'data-widths="([^"]*)"', proc.stdout.decode("utf-8"))
    assert m, "the measuring script did not run"
    for item in m.group(1).split(";"):
        name, width, box, right, window = item.split(":")
        assert int(width) <= int(box), f"{name}: {width} px wide in a {box} px box"
        assert int(right) <= int(window), f"{name}: last column ends at {right} px of {window}"
