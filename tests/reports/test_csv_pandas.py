"""Every CSV meshlines exports is plain CSV that ``pandas.read_csv`` reads as it is (metadata in sidecars)."""

import json
import math

import numpy as np
import pytest

from meshlines import cli
from meshlines.reports import Table, to_csv
from meshlines.reports.writers import csv_metadata_path

pd = pytest.importorskip("pandas", reason="pandas is not installed (the 'interop' extra)")


def _no_comment_lines(path):
    text = path.read_text(encoding="utf-8")
    assert not any(line.startswith("#") for line in text.splitlines()), path
    return text


def test_table_csv_reads_in_pandas_with_the_same_values(tmp_path):
    rows = [
        {"method": "a, b", "t": 0.1 + 0.2, "K": 1e-17, "n": 3, "ok": True, "note": 'say "q"', "x": None},
        {
            "method": "κ′ ± δ",
            "t": float("nan"),
            "K": -2.5,
            "n": -1,
            "ok": False,
            "note": "two\nlines",
            "x": 1.5,
        },
    ]
    tab = Table(rows, title="T", caption="study s, seed 3", notes=["n1"], labels={"K": "K′ (rad)"})
    path = tmp_path / "t.csv"
    to_csv(tab, path)
    _no_comment_lines(path)
    df = pd.read_csv(path)
    assert list(df.columns) == tab.columns and len(df) == 2
    assert df["t"][0] == 0.1 + 0.2 and math.isnan(df["t"][1])  # full precision, NaN as NaN
    assert df["K"].tolist() == [1e-17, -2.5] and df["n"].tolist() == [3, -1]
    assert df["ok"].tolist() == [True, False] and df["ok"].dtype == bool
    assert df["method"].tolist() == ["a, b", "κ′ ± δ"] and df["note"].tolist() == ['say "q"', "two\nlines"]
    assert math.isnan(df["x"][0]) and df["x"][1] == 1.5  # None is an empty cell
    meta = json.loads(csv_metadata_path(path).read_text(encoding="utf-8"))
    assert meta["dc:title"] == "T" and meta["dc:description"] == "study s, seed 3" and meta["notes"] == ["n1"]
    back = Table.from_csv(path)  # the sidecar brings the provenance back
    assert (back.title, back.caption, back.notes, back.label("K")) == (
        "T",
        "study s, seed 3",
        ["n1"],
        "K′ (rad)",
    )


def test_every_report_table_study_export_and_history_reads_in_pandas(tmp_path, capsys):
    from meshlines.reports import write_report
    from meshlines.studies import run_study, to_pandas

    store = tmp_path / "smoke.sqlite"
    run_study("smoke", store=store, executor="serial", progress=False)
    res = write_report(store, None, tmp_path / "report", kind="generic", mesh_for_render=None)
    csvs = sorted((tmp_path / "report" / "tables").glob("*.csv"))
    assert csvs and len(csvs) == len(res.tables)
    for path in csvs:
        _no_comment_lines(path)
        df = pd.read_csv(path)
        assert len(df) == len(Table.from_csv(path)) > 0 and list(df.columns) == Table.from_csv(path).columns
        assert json.loads(csv_metadata_path(path).read_text(encoding="utf-8"))["dc:description"]

    out = tmp_path / "export.csv"
    assert cli.main(["study", "export", "smoke", "--store", str(store), "--csv", str(out)]) == 0
    df = pd.read_csv(_no_comment_lines(out) and out)
    assert len(df) == 8 and (df["K"] < df["K0"]).all()
    frame = to_pandas(store)
    assert len(frame) == 8 and np.allclose(sorted(frame["K"]), sorted(df["K"]), rtol=0, atol=0)

    from meshlines.io import write_mesh
    from meshlines.testing import icosphere

    m = icosphere(2)
    write_mesh(tmp_path / "s.off", m.V, m.F)
    hist = tmp_path / "h.csv"
    assert cli.main(["smooth", str(tmp_path / "s.off"), "--vertices", "0,100", "--history", str(hist)]) == 0
    df = pd.read_csv(_no_comment_lines(hist) and hist)
    assert len(df) >= 2 and "K" in df.columns
    capsys.readouterr()
