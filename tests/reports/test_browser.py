"""A generated report page in a real browser: headless Chromium loads ``index.html`` from disk, its DOM has
every figure and table, and the painted page shows the figures (non-blank, in the plot and render colours).

Chromium is installed on CI by ``.ci/run`` (``apt-get install -y chromium``); where no Chromium can be found
the test is skipped with that reason.
"""

import base64
import os
import shutil
import subprocess
import tomllib
from html.parser import HTMLParser

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="reports draw figures with the 'plot' extra (matplotlib)")

from matplotlib import image as mpimg  # noqa: E402

from meshlines.reports import write_report  # noqa: E402
from meshlines.studies import run_study  # noqa: E402
from meshlines.studies.config import _configs_dir  # noqa: E402

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
GREEN = np.array([44, 160, 44])  # lawonn2014 / first series colour of the plots, smoothed curves
RED = np.array([214, 39, 40])  # initial curves
WINDOW = (1280, 12000)  # tall enough for the whole page: the bottom rows must come out white


def _chromium():
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    if os.access("/usr/bin/chromium", os.X_OK):
        return "/usr/bin/chromium"
    pytest.skip("no headless Chromium found (on Debian: apt-get update && apt-get install -y chromium)")


def _run(browser, profile, *args):
    cmd = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        "--hide-scrollbars",
        "--run-all-compositor-stages-before-draw",
        "--virtual-time-budget=10000",
        *args,
    ]
    # headless Chromium now and then hangs on start-up (the screenshot takes about 15 s; one fresh-clone CI
    # run hung past 120 s): a hung browser is killed and started once more with a new profile
    for attempt in range(2):
        try:
            proc = subprocess.run(cmd, capture_output=True, timeout=180, check=False)
            break
        except subprocess.TimeoutExpired:
            if attempt:
                raise
            cmd = [a if not a.startswith("--user-data-dir=") else f"{a}-retry" for a in cmd]
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")[-2000:]
    return proc


class _Dom(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.tables, self.rows = [], 0, 0

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.imgs.append(dict(attrs))
        elif tag == "table":
            self.tables += 1
        elif tag == "tr":
            self.rows += 1


def _near(img, color, tol=45):
    rgb = (img[..., :3] * 255.0).astype(int) if img.dtype.kind == "f" else img[..., :3].astype(int)
    return int((np.linalg.norm(rgb - color, axis=-1) < tol).sum())


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The report of a tiny robustness study (two noise settings, two surfaces each): tables, plots and, when
    pyvista can render here, a render grid."""
    d = tomllib.loads(_configs_dir().joinpath("robustness.toml").read_text(encoding="utf-8"))
    d["name"] = "robustness-browser"
    d["repetitions"] = 2
    d["groups"] = [g for g in d["groups"] if g["id"] in ("fig19-none", "fig20b")]
    for g in d["groups"]:
        g["methods"] = [
            m.replace("iterations=100", "iterations=5").replace("iterations=20", "iterations=3")
            for m in g["methods"]
        ]
    base = tmp_path_factory.mktemp("browser")
    store = base / "store.sqlite"
    run_study(d, store=store, executor="serial", progress=False)
    return write_report(store, None, base / "report", kind="auto", mesh_for_render="replay")


def test_report_page_loads_with_every_figure_and_table(report, tmp_path):
    browser = _chromium()
    url = report.html.resolve().as_uri()
    dom = _Dom()
    dom.feed(_run(browser, tmp_path / "profile-dom", "--dump-dom", url).stdout.decode("utf-8"))
    # the DOM the browser built: one <img> per figure, the run table plus one table per report table
    assert len(dom.imgs) == len(report.figures) >= 2
    assert dom.tables == len(report.tables) + 1 and dom.rows > dom.tables
    for img in dom.imgs:
        head, _, data = img["src"].partition(",")
        assert head == "data:image/png;base64"
        raw = base64.b64decode(data, validate=True)
        assert raw[:8] == b"\x89PNG\r\n\x1a\n"
        assert img.get("alt")

    shot = tmp_path / "page.png"
    _run(
        browser,
        tmp_path / "profile-shot",
        f"--window-size={WINDOW[0]},{WINDOW[1]}",
        f"--screenshot={shot}",
        url,
    )
    img = mpimg.imread(shot)
    assert img.shape[:2] == (WINDOW[1], WINDOW[0])
    rgb = img[..., :3]
    assert rgb.std() > 0.05, "blank page"
    assert np.all(rgb[-200:] > 0.99), "the page is taller than the screenshot window"
    # the painted figures: the plots' first series is green; renders draw initial curves red, smoothed green
    assert _near(img, GREEN) > 200, "no plot or render colours painted: the figures did not decode"
    if "fig19-20" in report.figures:
        assert _near(img, RED) > 20
