"""write_report folders: every image resolves, every table has rows, everything names study and seed;
the loading adapter and the ``meshlines report`` hook."""

import argparse
import base64
import binascii
import json
import os
from html.parser import HTMLParser

import pytest

pytest.importorskip("matplotlib", reason="reports draw figures with the 'plot' extra (matplotlib)")

from meshlines.reports import Table, write_report  # noqa: E402
from meshlines.reports._rows import load  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
META = {"study": "table1-synthetic", "base_seed": 4242, "versions": {"meshlines": "0.1.0"}}


def _table1_rows():
    rows = []
    for it in (20, 100):
        for t, d in ((0.5, 0.01), (0.1, 0.03), (0.0, 0.04)):
            for r in range(3):
                K0 = 13.2 + 0.1 * r
                rows.append(
                    {
                        "study": "table1-synthetic",
                        "group": f"n{it}",
                        "dataset_id": "cubic",
                        "method": f"lawonn2014[iterations={it},t={t}]",
                        "method_name": "lawonn2014",
                        "method_params": json.dumps({"iterations": it, "t": t, "tau": 0.1}),
                        "dataset_params": json.dumps(
                            {"delta": 0.25, "parametric_noise": 0.0, "geometric_noise": 0.0}
                        ),
                        "repetition": r,
                        "dataset_seed": 1000 + r,
                        "status": "ok",
                        "K0": K0,
                        "K": K0 * max(t, 0.03),
                        "ratio": max(t, 0.03),
                        "hausdorff": d * (1 + 0.05 * r),
                        "iterations": 12,
                        "seconds": 0.1,
                    }
                )
    rows.append(dict(rows[0], status="failed", K=None, ratio=None, hausdorff=None, repetition=9))
    return rows


class _Page(HTMLParser):
    """Collects <img> sources, figure captions and the number of body rows per table."""

    def __init__(self):
        super().__init__()
        self.imgs, self.figcaptions, self.table_rows, self.captions = [], [], [], []
        self._tbody = False
        self._cap = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag == "table":
            self.table_rows.append(0)
        elif tag == "tr" and self.table_rows:
            self.table_rows[-1] += 1
        elif tag in ("figcaption", "caption"):
            self._cap = tag
            (self.figcaptions if tag == "figcaption" else self.captions).append("")

    def handle_endtag(self, tag):
        if tag in ("figcaption", "caption"):
            self._cap = None

    def handle_data(self, data):
        if self._cap == "figcaption":
            self.figcaptions[-1] += data
        elif self._cap == "caption":
            self.captions[-1] += data


def _check_page(html_path):
    page = _Page()
    page.feed(html_path.read_text(encoding="utf-8"))
    assert page.imgs, "the report has figures"
    for src in page.imgs:
        if src.startswith("data:"):
            head, _, data = src.partition(",")
            assert head == "data:image/png;base64"
            try:
                raw = base64.b64decode(data, validate=True)
            except binascii.Error as e:  # pragma: no cover - the assertion message
                raise AssertionError(f"invalid base64 image: {e}") from e
            assert raw[:8] == PNG_SIGNATURE
        else:
            assert not os.path.isabs(src) and "://" not in src
            assert (html_path.parent / src).is_file(), src
    assert page.table_rows and all(n >= 2 for n in page.table_rows), page.table_rows  # header + >= 1 row
    return page


def test_table1_report_folder(tmp_path):
    res = write_report(_table1_rows(), META, tmp_path / "rep")
    out = res.out_dir
    assert res.html == out / "index.html" and res.markdown == out / "report.md"
    assert sorted(res.tables) == ["summary", "table1", "table1_score"]
    assert {"table1", "pareto"} <= set(res.figures)
    for paths in res.tables.values():
        for fmt, p in paths.items():
            text = p.read_text(encoding="utf-8")
            side = p.with_name(p.name + "-metadata.json")
            if side.is_file():  # a plain CSV keeps its provenance in the metadata sidecar
                text += side.read_text(encoding="utf-8")
            assert "table1-synthetic" in text and "seed 4242" in text, (fmt, p)
    for p in res.figures.values():
        assert p.read_bytes()[:8] == PNG_SIGNATURE
    page = _check_page(res.html)
    assert all(src.startswith("data:") for src in page.imgs)  # embedded: the page is one file
    assert len(page.figcaptions) == len(res.figures)
    for cap in page.figcaptions + [c for c in page.captions if c.strip()][:2]:
        assert "table1-synthetic" in cap and "seed 4242" in cap
    # the Table 1 table lists all 15 paper rows
    assert 16 in page.table_rows
    t1 = Table.from_csv(res.tables["table1"]["csv"])
    assert len(t1) == 15 and t1[0]["n"] == 3 and t1[0]["n_failed"] == 1
    assert t1[0]["hausdorff_percent"] == pytest.approx(25.0)
    md = res.markdown.read_text(encoding="utf-8")
    for p in res.figures.values():
        assert f"]({p.relative_to(out).as_posix()})" in md
    meta = json.loads((out / "meta.json").read_text())
    assert meta["base_seed"] == 4242


def test_linked_images_and_generic_kind(tmp_path):
    rows = [dict(r, method=r["method"].replace("lawonn2014", "other")) for r in _table1_rows()]
    res = write_report(rows, {"study": "cmp", "seed": 3}, tmp_path / "g", kind="generic", embed_images=False)
    assert "table1" not in res.tables and "summary" in res.tables
    page = _check_page(res.html)
    assert page.imgs and not any(s.startswith("data:") for s in page.imgs)
    with pytest.raises(ValueError, match="kind"):
        write_report(rows, {}, tmp_path / "x", kind="fancy")
    empty = write_report(rows, {"study": "cmp"}, tmp_path / "e", kind="table1")
    assert any("comparison is empty" in n for n in empty.notes)


def test_missing_optional_dependencies_name_the_extra(tmp_path, monkeypatch):
    import sys

    from meshlines.reports import plot_convergence, render_curves

    monkeypatch.setitem(sys.modules, "pyvista", None)
    with pytest.raises(ImportError, match="'render' extra"):
        render_curves(([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]), [], tmp_path / "r.png")
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    with pytest.raises(ImportError, match="'plot' extra"):
        plot_convergence({"a": [{"iteration": 0, "K": 1.0}]}, tmp_path / "c.png")


def test_report_with_explicit_histories_and_no_metadata(tmp_path):
    hist = {"lawonn2014[t=0.1]": [{"iteration": i, "K": 10.0 / (1 + i)} for i in range(6)]}
    res = write_report(_table1_rows(), None, tmp_path / "h", histories=hist, kind="table1")
    assert "convergence" in res.figures
    csv = res.tables["table1"]["csv"]
    text = csv.read_text(encoding="utf-8")
    side = csv.with_name(csv.name + "-metadata.json")
    text += side.read_text(encoding="utf-8") if side.is_file() else ""
    assert "study (unnamed)" in text and "seed (not recorded)" in text  # says what is missing
    _check_page(res.html)


# ------------------------------------------------------------------------------------------------------------
# loading


def test_load_csv_with_sidecar_json_and_folders(tmp_path):
    rows = _table1_rows()[:4]
    cols = list(rows[0])
    import csv

    with open(tmp_path / "results.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if v is None else v for k, v in r.items()})
    (tmp_path / "results.meta.json").write_text(json.dumps(META))
    got, meta = load(tmp_path / "results.csv")
    assert meta["study"] == "table1-synthetic"
    assert [r["K0"] for r in got] == [r["K0"] for r in rows]
    assert got[0]["repetition"] == 0 and isinstance(got[0]["repetition"], int)
    got2, meta2 = load(tmp_path)  # a folder holding results.csv
    assert got2 == got and meta2 == meta
    (tmp_path / "r.json").write_text(json.dumps({"rows": rows, "meta": {"study": "j"}}))
    got3, meta3 = load(tmp_path / "r.json", meta={"seed": 1})
    assert len(got3) == 4 and meta3 == {"study": "j", "seed": 1}
    with pytest.raises(FileNotFoundError):
        load(tmp_path / "missing.sqlite")
    with pytest.raises(TypeError, match="rows"):
        load(42)


@pytest.fixture(scope="module")
def smoke_store(tmp_path_factory):
    studies = pytest.importorskip("meshlines.studies")
    store = tmp_path_factory.mktemp("study") / "smoke.sqlite"
    summary = studies.run_study("smoke", store=store, executor="serial", progress=False)
    assert summary.counts["ok"] == 8
    return store


def _render_available():
    try:
        import pyvista  # noqa: F401
    except ImportError:
        return False
    return True


def test_report_from_a_study_store_with_replay(tmp_path, smoke_store):
    res = write_report(smoke_store, None, tmp_path / "smoke", kind="auto", mesh_for_render="replay")
    assert "table1" not in res.tables  # the smoke study is not a Table 1 study
    assert "summary" in res.tables and "convergence" in res.figures
    assert any("matches the store" in n for n in res.notes), res.notes
    if _render_available() and not any("skipped" in n for n in res.notes):
        assert "gallery" in res.figures
        gal = res.figures["gallery"].with_suffix(".html")
        assert gal.is_file()
    page = _check_page(res.html)
    assert any("seed 20140101" in c for c in page.figcaptions)
    summary = Table.from_csv(res.tables["summary"]["csv"])
    assert {r["_method"] for r in summary} == {
        "lawonn2014[iterations=10,t=0.1]",
        "lawonn2014[iterations=10,t=0.5]",
    }


def test_cli_hook(tmp_path, smoke_store, monkeypatch, capsys):
    from meshlines.cli import CLIError
    from meshlines.reports import cli

    parser = argparse.ArgumentParser(prog="meshlines report")
    cli.add_arguments(parser)
    out = tmp_path / "cli-report"
    args = parser.parse_args([str(smoke_store), "--out", str(out), "--no-replay", "--link-images"])
    assert cli.run(args) == 0
    assert (out / "index.html").is_file() and (out / "tables" / "summary.csv").is_file()
    assert "index.html" in capsys.readouterr().out
    _check_page(out / "index.html")
    # a study name resolves to results/<name>.sqlite under the current folder
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results").mkdir()
    os.symlink(smoke_store, tmp_path / "results" / "smoke.sqlite")
    assert cli.run(parser.parse_args(["smoke", "--no-replay"])) == 0
    assert (tmp_path / "results" / "smoke-report" / "index.html").is_file()
    with pytest.raises(CLIError, match="no store"):
        cli.run(parser.parse_args(["no-such-study"]))
    with pytest.raises(CLIError, match="confidence"):
        cli.run(parser.parse_args(["smoke", "--confidence", "2"]))
