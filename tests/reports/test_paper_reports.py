"""Report kinds of the paper studies: each tiny study's store gives a page with the expected tables and
figures, every caption names study and seed, renders show the curves in the paper's colours, and the kind is
detected from the study name."""

import argparse
import base64
import json
import math
import tomllib
from html.parser import HTMLParser

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="reports draw figures with the 'plot' extra (matplotlib)")

from matplotlib import image as mpimg  # noqa: E402

from meshlines.reports import PAPER_KINDS, Table, detect_kind, write_report  # noqa: E402
from meshlines.studies import run_study  # noqa: E402
from meshlines.studies.config import _configs_dir  # noqa: E402

RED = np.array([214, 39, 40])  # initial curve
GREEN = np.array([44, 160, 44])  # smoothed curve
BLUE = np.array([31, 119, 180])  # spline


def _render_available():
    """True when pyvista can render off-screen here (a one-triangle probe)."""
    import tempfile
    from pathlib import Path

    try:
        from meshlines.reports import render_curves

        with tempfile.TemporaryDirectory() as d:
            render_curves(
                ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
                [np.array([[0, 0, 0], [1, 0, 0.0]])],
                Path(d) / "probe.png",
                window_size=(32, 32),
            )
    except (ImportError, RuntimeError):
        return False
    return True


RENDERS = _render_available()


def _tiny(name, **extra):
    """A small variant of built-in study ``name`` with the same datasets and protocol."""
    d = tomllib.loads(_configs_dir().joinpath(f"{name}.toml").read_text(encoding="utf-8"))
    d["name"] = f"{name}-tiny"
    if name == "convergence":
        d["methods"] = ["lawonn2014[t=0.5|0.0,tau=0.1|0.05|0.0,iterations=3|6]"]
    elif name == "robustness":
        d["repetitions"] = 2
        d["groups"] = [g for g in d["groups"] if g["id"] in ("fig19-both", "fig20c")]
        for g in d["groups"]:
            g["methods"] = [
                m.replace("iterations=100", "iterations=6").replace("iterations=20", "iterations=4")
                for m in g["methods"]
            ]
    elif name == "spline-comparison":
        d["repetitions"] = 1
        d.pop("groups", None)
        d["datasets"] = [x for x in d["datasets"] if x["id"] == "zigzag"]
        d["methods"] = [
            "lawonn2014[t=0.1,tau=0.1,iterations=5]",
            "bspline_matched[t=0.1,tau=0.1,iterations=5]",
            "laplacian[iterations=5]",
            "edgeflip_geodesic",
        ]
    else:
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
            x["params"].update(extra)
        d["methods"] = {
            "benchmark-meshes": ["lawonn2014[t=0.5|0.0,tau=0.1,iterations=2]"],
            "anatomical": ["lawonn2014[t=0.1|0.5,tau=0.1,iterations=3]"],
            "gallery": ["lawonn2014[t=0.5|0.0,tau=0.1,iterations=2|4]"],
        }[name]
    return d


@pytest.fixture(scope="module")
def stores(tmp_path_factory):
    """Tiny stores of the paper studies, run once for this module (serially)."""
    base = tmp_path_factory.mktemp("paper-stores")
    out = {}
    names = ["convergence", "robustness", "anatomical", "gallery"]
    try:
        import CGAL  # noqa: F401
        import igl  # noqa: F401
        import nlopt  # noqa: F401

        names.append("spline-comparison")
    except ImportError:
        pass
    for name in names:
        path = base / f"{name}.sqlite"
        run_study(_tiny(name), store=path, executor="serial", progress=False)
        out[name] = path
    return out


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.figcaptions, self.captions, self.tables, self._cap = [], [], [], 0, None
        self.text = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.imgs.append(dict(attrs).get("src", ""))
        elif tag == "table":
            self.tables += 1
        elif tag in ("figcaption", "caption"):
            self._cap = tag
            (self.figcaptions if tag == "figcaption" else self.captions).append("")

    def handle_endtag(self, tag):
        if tag in ("figcaption", "caption"):
            self._cap = None

    def handle_data(self, data):
        self.text.append(data)
        if self._cap == "figcaption":
            self.figcaptions[-1] += data
        elif self._cap == "caption":
            self.captions[-1] += data


def _near(img, color, tol=45):
    rgb = (img[..., :3] * 255.0).astype(int) if img.dtype.kind == "f" else img[..., :3].astype(int)
    return int((np.linalg.norm(rgb - color, axis=-1) < tol).sum())


def _check(res, study, seed, tables, figures, renders=()):
    """Common checks; returns the parsed page."""
    assert set(tables) <= set(res.tables), sorted(res.tables)
    expected = set(figures) | (set(renders) if RENDERS else set())
    assert expected <= set(res.figures), (sorted(res.figures), res.notes)
    page = _Page()
    page.feed(res.html.read_text(encoding="utf-8"))
    assert f"report kind {detect_kind(study)}" in "".join(page.text)
    assert len(page.imgs) == len(res.figures) and page.tables >= len(res.tables) + 1  # + the run table
    for src in page.imgs:
        head, _, data = src.partition(",")
        assert head == "data:image/png;base64" and base64.b64decode(data)[:4] == b"\x89PNG"
    # every figure and every table says which study and seed made it, and with which parameters
    for cap in page.figcaptions + [c for c in page.captions if c.strip()]:
        assert f"study {study}" in cap and f"seed {seed}" in cap, cap
    for name, paths in res.tables.items():
        text = paths["csv"].read_text(encoding="utf-8")
        side = paths["csv"].with_name(paths["csv"].name + "-metadata.json")
        if side.is_file():  # the provenance of a plain CSV lives in its metadata sidecar
            text += side.read_text(encoding="utf-8")
        assert f"study {study}" in text and f"seed {seed}" in text, name
    for name, p in res.figures.items():
        img = mpimg.imread(p)
        assert img[..., :3].std() > 0.02, f"figure {name} is blank"
    if RENDERS:
        _check_cells(res)
    for name in renders if RENDERS else ():
        # the panels at full resolution (the grid shows them smaller): the initial curve is red where the
        # smoothed one (green, drawn on top) has moved away from it
        cells = sorted(res.figures[name].with_name(res.figures[name].stem + "_cells").glob("*.png"))
        assert cells, f"render {name}: no panels"
        imgs = [mpimg.imread(c) for c in cells]
        assert all(i[..., :3].std() > 0.02 for i in imgs), f"render {name}: a blank panel"
        assert sum(_near(i, RED) for i in imgs) > 20, f"render {name}: no red (initial) curve"
        if name == "fig23":  # columns: initial only, smoothed only, spline only, all three
            index = json.loads((cells[0].parent / "index.json").read_text(encoding="utf-8"))
            main = [mpimg.imread(cells[0].parent / e["file"]) for e in index if "enlarged" not in e["row"]]
            assert len(main) == 4
            assert (
                sum(_near(i, GREEN) > 30 for i in main) == 2 and sum(_near(i, BLUE) > 30 for i in main) == 2
            )
        else:
            assert all(_near(i, GREEN) > 30 for i in imgs), f"render {name}: a panel without the green curve"
    return page


#: What every panel title of a figure states (the gallery's cell labels: t, n, τ and K/K0).
_TITLE_MUST = ("t = ", "n = ", "τ = ", "seed ")


def _check_cells(res):
    """Every cell file of every figure is distinct (no two panels are the same picture), and each panel's
    title (``<figure>_cells/index.json``) carries its parameters."""
    import hashlib

    cells = []
    for name, p in res.figures.items():
        d = p.with_name(p.stem + "_cells")
        if not d.is_dir():
            continue
        files = sorted(d.glob("*.png"))
        cells += files
        index = json.loads((d / "index.json").read_text(encoding="utf-8"))
        assert sorted(e["file"] for e in index) == sorted(f.name for f in files), name
        must = ("t = ", "n = ", "τ = ", "K/K0 = ") if name == "gallery" else _TITLE_MUST
        for e in index:
            title = " ".join(e["title"].split())  # line breaks and no-break spaces as plain spaces
            assert all(m in title for m in must), (name, e)
            if name.startswith("fig19") or name.startswith("fig20"):
                assert all(m in title for m in ("δ = ", "γp = ", "γg = ")), (name, e)
        # the curves of every panel are exported beside the figure
        exported = p.with_name(p.stem + "_curves")
        assert exported.is_dir() and any(exported.glob("*.json")) and any(exported.glob("*.vtk")), name
    digests = {}
    for c in cells:
        digests.setdefault(hashlib.sha256(c.read_bytes()).hexdigest(), []).append(c.name)
    same = [v for v in digests.values() if len(v) > 1]
    assert not same, f"byte-identical cell files: {same}"


def test_matched_label_only_within_the_match_tolerance():
    from meshlines.reports.paper_kinds import is_matched, match_tolerance, spline_label

    def row(rel, tol=0.01):
        return {"match_rel_error": rel, "method_params": {"match_rtol": tol}}

    assert is_matched(row(0.004)) and is_matched(row(-0.004)) and is_matched(row(0.01))  # |d/d* - 1| <= tol
    assert not is_matched(row(0.0101)) and not is_matched(row(0.87)) and not is_matched(row(float("nan")))
    assert is_matched(row(0.04, tol=0.05)) and not is_matched(row(0.04, tol=0.02))
    assert spline_label(row(0.004)).startswith("B-spline, matched")
    assert "NOT matched" in spline_label(row(0.87)) and "0.87 > 0.01" in spline_label(row(0.87))
    assert "NOT matched" in spline_label({"match_rel_error": None})
    # without a recorded tolerance, the fitter's own default
    from meshlines.registry import get

    assert match_tolerance({}) == get("bspline_lscm").defaults["match_rtol"]


def test_kind_is_detected_from_the_study_name():
    for kind in PAPER_KINDS:
        assert detect_kind(kind) == kind and detect_kind(f"{kind}-tiny") == kind
    assert detect_kind("spline_comparison.v2") == "spline-comparison"
    assert detect_kind("table1-quick") is None and detect_kind("smoke") is None
    with pytest.raises(ValueError, match="kind"):
        write_report([], {"study": "x"}, "unused", kind="fig99")


def test_convergence_report(stores, tmp_path):
    res = write_report(stores["convergence"], None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    _check(res, "convergence-tiny", 2018, ["convergence", "summary"], ["convergence", "distance"], ["fig18"])
    tab = Table.from_csv(res.tables["convergence"]["csv"])
    assert len(tab) == 2 * 2 * 3 * 2  # mesh x t x tau x n
    for r in tab:
        assert r["gap"] == pytest.approx(r["ratio_mean"] - r["t"], abs=1e-3)
        assert r["K0_mean"] == pytest.approx(15 * math.pi / 4, rel=0.5)  # the 45° staircase
    # both meshes carry the same curve: equal K0 on the original and the subdivided mesh
    k0 = {r["mesh"]: r["K0_mean"] for r in tab}
    assert k0["original"] == pytest.approx(k0["subdivided 1-to-4"], rel=1e-9)
    if RENDERS:
        # Fig. 18's columns 2 and 3 differ in τ only; where τ = 10 % and 5 % give the same curve, the report
        # says so (the cell files still differ: each carries its own label)
        from meshlines.registry import get
        from meshlines.studies import build_dataset, load_results

        curves = {}
        for r in load_results(stores["convergence"]):
            dp = (
                json.loads(r["dataset_params"])
                if isinstance(r["dataset_params"], str)
                else r["dataset_params"]
            )
            mp = json.loads(r["method_params"]) if isinstance(r["method_params"], str) else r["method_params"]
            if (
                dp.get("subdivide") == 1
                and mp["t"] == 0.5
                and mp["iterations"] == 6
                and mp["tau"] in (0.1, 0.05)
            ):
                problem = build_dataset(r["dataset_generator"], dp, rng=r["dataset_seed"])
                curves[mp["tau"]] = get("lawonn2014").run(problem.mesh, problem.curve, **mp).curve.positions
        identical = np.array_equal(curves[0.1], curves[0.05])
        noted = [n for n in res.notes if n.startswith("fig18: these panels show the same curves")]
        assert identical == any("t = 0.5" in n for n in noted), (identical, noted)


def test_robustness_report(stores, tmp_path):
    res = write_report(stores["robustness"], None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    _check(res, "robustness-tiny", 2019, ["robustness"], ["robustness", "convergence"], ["fig19", "fig20"])
    tab = {r["group"]: r for r in Table.from_csv(res.tables["robustness"]["csv"])}
    assert set(tab) == {"fig19-both", "fig20c"}
    assert tab["fig19-both"]["fixed"] is True and tab["fig20c"]["fixed"] is False
    assert (tab["fig20c"]["t"], tab["fig20c"]["gp"], tab["fig20c"]["gg"]) == (0.25, 0.02, 0.03)
    assert all(r["ratio_n"] == 2 for r in tab.values())


def test_anatomical_report(stores, tmp_path):
    res = write_report(stores["anatomical"], None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    _check(res, "anatomical-tiny", 2022, ["fig22"], ["fig22-by-t"], ["fig22"])
    tab = Table.from_csv(res.tables["fig22"]["csv"])
    assert {r["dataset"] for r in tab} == {"vessel-phantom", "bone-phantom"} and len(tab) == 4
    assert all("closed" in r["curve"] for r in tab)


def test_gallery_report(stores, tmp_path):
    res = write_report(stores["gallery"], None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    _check(res, "gallery-tiny", 2024, ["gallery"], [], ["gallery"])
    if RENDERS:
        page = (res.out_dir / "figures" / "gallery.html").read_text(encoding="utf-8")
        assert page.count("<img") == 4 + 1  # 2 t x 2 n cells and the grid
        assert len(list((res.out_dir / "figures" / "gallery_cells").glob("*.png"))) == 4


def test_spline_comparison_report(stores, tmp_path):
    if "spline-comparison" not in stores:
        pytest.skip("the B-spline baseline needs libigl, CGAL and nlopt")
    res = write_report(
        stores["spline-comparison"], None, tmp_path / "r", kind="auto", mesh_for_render="replay"
    )
    _check(
        res, "spline-comparison-tiny", 2023, ["matched", "summary"], ["pareto-zigzag", "matched"], ["fig23"]
    )
    tab = Table.from_csv(res.tables["matched"]["csv"])
    assert len(tab) == 1 and tab[0]["pairs"] == 1
    assert tab[0]["reference_consistent"] == "1/1"  # the in-trial reference reproduces the lawonn2014 trial
    assert tab[0]["diff_mean"] == pytest.approx(tab[0]["spline_ratio_mean"] - tab[0]["smooth_ratio_mean"])
    from meshlines.reports.paper_kinds import is_matched
    from meshlines.studies import load_results

    spline_rows = [r for r in load_results(stores["spline-comparison"]) if "bspline_matched" in r["method"]]
    n_matched = sum(is_matched(r) for r in spline_rows)
    assert tab[0]["matched"] == f"{n_matched}/{len(spline_rows)}"
    if RENDERS:
        cells = list(res.figures["fig23"].with_name("fig23_cells").glob("*.png"))
        assert len(cells) == 4 + 3  # Fig. 23's columns for the one curve family, and its three enlarged views
        index = json.loads(
            res.figures["fig23"].with_name("fig23_cells").joinpath("index.json").read_text("utf-8")
        )
        spline_title = next(e["title"] for e in index if e["title"].startswith("Sp."))
        assert ("B-spline, matched" in spline_title) == (n_matched == 1), spline_title


def test_benchmark_report_lists_skipped_trials_with_their_reason(tmp_path):
    store = tmp_path / "b.sqlite"
    run_study(
        _tiny("benchmark-meshes", root=str(tmp_path / "no-meshes")),
        store=store,
        executor="serial",
        progress=False,
    )
    res = write_report(store, None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    assert "not-run" in res.tables and not res.figures
    tab = Table.from_csv(res.tables["not-run"]["csv"])
    assert len(tab) == 2 and all(r["status"] == "skipped" and "no-meshes" in r["reason"] for r in tab)
    assert any("skipped" in n and "absent" in n for n in res.notes)
    assert "report kind benchmark-meshes" in res.html.read_text(encoding="utf-8")


@pytest.mark.realmesh
def test_benchmark_report_with_the_shared_meshes(shared_meshes, tmp_path):
    store = tmp_path / "b.sqlite"
    run_study(
        _tiny("benchmark-meshes", root=str(shared_meshes)), store=store, executor="serial", progress=False
    )
    res = write_report(store, None, tmp_path / "r", kind="auto", mesh_for_render="replay")
    _check(res, "benchmark-meshes-tiny", 2021, ["fig21"], ["fig21-by-t"], ["fig21"])
    tab = Table.from_csv(res.tables["fig21"]["csv"])
    assert [r["t"] for r in tab] == [0.5, 0.0] and all(r["surface"] == "cow.off" for r in tab)


def test_cli_writes_the_detected_kind(stores, tmp_path, capsys):
    from meshlines.reports import cli

    parser = argparse.ArgumentParser(prog="meshlines report")
    cli.add_arguments(parser)
    out = tmp_path / "cli"
    assert cli.run(parser.parse_args([str(stores["gallery"]), "--out", str(out), "--no-replay"])) == 0
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "report kind gallery" in html and "Gallery: results over t" in html
    meta = json.loads((out / "meta.json").read_text(encoding="utf-8"))
    assert meta["study"] == "gallery-tiny" and meta["base_seed"] == 2024
    args = parser.parse_args(
        [str(stores["gallery"]), "--out", str(tmp_path / "k"), "--kind", "convergence", "--no-replay"]
    )
    assert cli.run(args) == 0
    capsys.readouterr()
