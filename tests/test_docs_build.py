"""The documentation site builds with warnings as errors, and the section numbers the code cites exist.

The build runs Sphinx (numpydoc API pages, MyST pages, the sphinx-gallery of ``examples/``) in a child
process on a copy of ``docs/``, so nothing is written into the source tree.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = {"method": DOCS / "method.md", "feature-lines": DOCS / "feature-lines.md"}
# a citation such as ``docs/method.md`` §2.3(b)–(d) or docs/feature-lines.md §4.4 and §4.9
CITATION = re.compile(r"docs/(method|feature-lines)\.md`*((?:(?:\s*(?:§|,|and|–|-)\s*)+\d+(?:\.\d+)*)+)")


def _section_numbers(page):
    """The numbers of the page's headings: '## 2.3 Geometric kernels' -> '2.3'."""
    nums = set()
    for line in page.read_text(encoding="utf-8").splitlines():
        m = re.match(r"#{2,4}\s+(\d+(?:\.\d+)*)\.?\s", line)
        if m:
            nums.add(m.group(1))
    return nums


def _cited_sections():
    """(file, page, number) for every section the code, the TOML files and the docs cite."""
    out = []
    for path in ROOT.rglob("*"):
        if path.suffix not in {".py", ".toml", ".md"} or not path.is_file():
            continue
        rel = path.relative_to(ROOT)
        if rel.parts[0] in {".venv", "build", "out", "results"} or "auto_examples" in rel.parts:
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        for m in CITATION.finditer(text):
            for num in re.findall(r"\d+(?:\.\d+)*", m.group(2)):
                out.append((str(rel), m.group(1), num))
    return out


def test_cited_sections_exist():
    numbers = {name: _section_numbers(page) for name, page in PAGES.items()}
    assert {"1.1", "2.3", "2.10", "3.1", "5.2"} <= numbers["method"]
    assert {"1.3", "3.6", "4.1", "4.9"} <= numbers["feature-lines"]
    cited = _cited_sections()
    missing = [(f, page, num) for f, page, num in cited if num not in numbers[page]]
    assert not missing, f"citations of sections that do not exist: {missing[:20]}"


#: folders of the repository whose files are not the project's own text
_SKIP_DIRS = {".venv", "build", "out", "results", ".git", "__pycache__", ".mypy_cache", ".pytest_cache",
              ".hypothesis", "auto_examples", "_build", "meshlines.egg-info"}  # fmt: skip
#: a file outside the repository: the specifications by name, or a path into the shared folder other than
#: the real meshes (the documented real-mesh folder lookup reads ``../shared/meshes``)
_OUTSIDE = re.compile(r"curve_smoothing\.md|feature_lines\.md|shared/(?!meshes\b)[\w./-]*\w")
#: "spec §N" cites a section of a document that is not in the repository (cite docs/<page>.md §N)
_SPEC_SECTION = re.compile(r"\bspecs? *§")
#: files owned by work in progress that still cite the specifications outside the repository; each entry
#: must still hold such a reference (remove it once the file is fixed)
PENDING: set[str] = set()


def _own_text_files():
    """(relative path, text) of the repository's source, configuration and documentation files."""
    for path in sorted(ROOT.rglob("*")):
        rel = path.relative_to(ROOT)
        if _SKIP_DIRS & set(rel.parts[:-1]) or not path.is_file():
            continue
        if path.suffix in {".py", ".toml", ".md", ".json", ".rst", ".txt", ".cfg", ".ini"} or path.name in {
            "Makefile",
            "run",
        }:
            yield rel.as_posix(), path.read_text(encoding="utf-8", errors="replace")


def _outside_references(rel, text):
    """The references to files outside the repository in one file, as ``line: text`` strings."""
    found = []
    for i, line in enumerate(text.splitlines(), 1):
        hits = _SPEC_SECTION.findall(line)
        if not rel.startswith("tests/"):  # tests may read the shared references to compare package data
            hits += _OUTSIDE.findall(line)
        found += [f"{i}: {h}" for h in hits]
    return found


def test_no_reference_to_a_file_outside_the_repository():
    """Docstrings, comments, TOML and docs cite the project's own docs/ pages, never the specifications
    or other files of the shared folder (tests may still compare package data with the shared references,
    and the real-mesh lookup reads ``../shared/meshes``)."""
    me = Path(__file__).relative_to(ROOT).as_posix()
    offenders, seen = {}, set()
    for rel, text in _own_text_files():
        if rel == me:
            continue
        refs = _outside_references(rel, text)
        seen.add(rel)
        if refs and rel not in PENDING:
            offenders[rel] = refs[:5]
    assert not offenders, f"references to files outside the repository: {offenders}"
    fixed = sorted(
        rel for rel in PENDING if rel not in seen or not _outside_references(rel, (ROOT / rel).read_text())
    )
    assert not fixed, f"no reference left in {fixed}: remove them from PENDING"


def test_outside_reference_patterns():
    assert _outside_references("metrics/x.py", "# see spec §3.3 and specs §2") == ["1: spec §", "1: specs §"]
    assert _outside_references("studies/configs/a.toml", "# shared/reference/table1_paper.csv") == [
        "1: shared/reference/table1_paper.csv"
    ]
    assert _outside_references("meshlines/x.py", "see ../shared/specs/curve_smoothing.md") == [
        "1: shared/specs/curve_smoothing.md"
    ]
    assert _outside_references("README.md", "as feature_lines.md says") == ["1: feature_lines.md"]
    assert _outside_references("scripts/x.py", "x = '../shared/tools/fps_picks.py'") == [
        "1: shared/tools/fps_picks.py"
    ]
    # allowed: the real-mesh folder, the project's own pages, a test comparing with the shared reference
    assert _outside_references("datasets_gen/c.py", "../shared/meshes/cow.off; docs/method.md §3.3") == []
    assert _outside_references("tests/a/test_x.py", 'REF = "shared/reference/table1_paper.csv"') == []
    assert _outside_references("tests/a/test_x.py", "# spec §2.10") == ["1: spec §"]


def test_api_pages_cover_public_modules():
    """Every public kernel module and every role subpackage has an API page entry."""
    documented = set()
    for page in (DOCS / "api").glob("*.rst"):
        documented |= set(re.findall(r"\.\. automodule:: ([\w.]+)", page.read_text(encoding="utf-8")))
    kernel = {
        f"meshlines.{p.stem}"
        for p in (ROOT / "meshlines").glob("*.py")
        if not p.stem.startswith("_") and p.stem not in {"cli"}  # cli: the command line, see --help
    }
    roles = {
        f"meshlines.{r}" for r in ("methods", "baselines", "metrics", "datasets_gen", "studies", "reports")
    }
    assert not (kernel | roles) - documented, (
        f"modules without an API page: {sorted((kernel | roles) - documented)}"
    )


def test_citation_pattern_reads_ranges_and_lists():
    text = (
        "see ``docs/method.md`` §2.3(b)–(d) and docs/feature-lines.md §4.4 and §4.9, docs/method.md §3.2–3.3"
    )
    found = [(m.group(1), re.findall(r"\d+(?:\.\d+)*", m.group(2))) for m in CITATION.finditer(text)]
    assert found == [("method", ["2.3"]), ("feature-lines", ["4.4", "4.9"]), ("method", ["3.2", "3.3"])]


@pytest.mark.slow
def test_sphinx_build_warnings_as_errors(tmp_path):
    pytest.importorskip("sphinx", reason="the documentation tools are in the dev extra")
    pytest.importorskip("numpydoc", reason="the documentation tools are in the dev extra")
    pytest.importorskip("sphinx_gallery", reason="the documentation tools are in the dev extra")
    pytest.importorskip("myst_parser", reason="the documentation tools are in the dev extra")
    src = tmp_path / "src"
    shutil.copytree(
        DOCS, src, ignore=shutil.ignore_patterns("_build", "auto_examples", "sg_execution_times.rst")
    )
    out = tmp_path / "html"
    figures = tmp_path / "figures"
    env = dict(
        os.environ,
        MESHLINES_DOCS_ROOT=str(ROOT),
        MESHLINES_GALLERY_OUT=str(figures),
        MESHLINES_DOCS_QUICK="1",  # no search index: the rest of the site is built as for users
        MPLBACKEND="Agg",
        VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow",
    )
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(src), str(out)]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"sphinx-build failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}"
    for page in ["index", "method", "feature-lines", "reconstruction", "api/methods", "api/kernel"]:
        assert (out / f"{page}.html").is_file(), page
    api = (out / "api" / "methods.html").read_text(encoding="utf-8")
    assert 'id="meshlines.methods.smooth_curve"' in api and 'id="meshlines.methods.CurveSmoother"' in api
    # plain-text absolute values in docstrings render as written, not as substitutions
    assert "|κ" in (out / "api" / "methods.html").read_text(encoding="utf-8")
    method = (out / "method.html").read_text(encoding="utf-8")
    assert 'id="23-geometric-kernels"' in method  # the GitHub-style anchors of the numbered sections
    example = out / "auto_examples" / "lines" / "plot_add_your_own_method.html"
    html = example.read_text(encoding="utf-8")
    assert "sphx_glr_plot_add_your_own_method_001.png" in html  # the figure was captured
    assert "max distance to the exact circles" in html  # the printed output of the run
    assert (out / "_images" / "sphx_glr_plot_add_your_own_method_001.png").stat().st_size > 10_000
    for name in ("plot_add_your_own_method", "plot_smooth_a_curve"):  # the scripts saved their figures
        assert (figures / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    smoothing = (out / "auto_examples" / "smoothing" / "plot_smooth_a_curve.html").read_text(encoding="utf-8")
    assert "K&#39;/K0 = " in smoothing or "K'/K0 = " in smoothing
