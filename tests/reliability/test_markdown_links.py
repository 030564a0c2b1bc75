"""Markdown link injection: user strings in a report cannot become links other than relative paths or http(s).

``[x](javascript:alert(1))`` in a title, description, parameter, error message or file name used to reach
``report.md`` and ``tables/*.md`` as a live link (HTML and LaTeX were escaped). Every user string written to
Markdown goes through ``reports.writers._md_no_html``, which now also removes the link syntax (escapes the
brackets) of every inline link, image and reference definition whose target is not a relative path or an
http(s) URL, judged after the decoding a renderer does (entities, backslash escapes, spaces, ``<...>``).

The report files are checked by rendering them with markdown-it (CommonMark) with its own link validation
switched off, as a permissive renderer would: every ``href``/``src`` must be relative or http(s).
"""

from __future__ import annotations

import html
import json
import re

import pytest

from meshlines.reports import Table, to_markdown, write_report
from meshlines.reports.writers import _md_no_html

HOSTILE = [
    "[x](javascript:alert(1))",
    "![i](data:text/html;base64,PHNjcmlwdD4=)",
    "[e](java&#115;cript:alert(1))",
    "[s]( JAVASCRIPT:alert(1))",
    "[t](\\javascript:alert(1))",
    "[u](<javascript:alert(1)>)",
    "[f](file:///etc/passwd)",
    "[v](vbscript:msgbox(1))",
]
SAFE = ["[doc](https://doi.org/10.1016/j.cag.2013.10.011)", "[csv](tables/t1.csv)", "[w](http://x.org)"]


def _render(text):
    mdit = pytest.importorskip("markdown_it")
    md = mdit.MarkdownIt("commonmark")
    md.validateLink = lambda url: True  # a permissive renderer: our escaping must do the work
    return md.render(text)


def _targets(rendered):
    return [html.unescape(t) for t in re.findall(r'(?:href|src)="([^"]*)"', rendered)]


def _bad(url):
    u = re.sub(r"[\s\x00-\x1f]", "", url).lower()
    return bool(re.match(r"^[a-z][a-z0-9+.\-]*:", u)) and not u.startswith(("http:", "https:"))


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_link_targets_render_as_text(text):
    out = _render(_md_no_html(f"before {text} after"))
    assert not any(_bad(u) for u in _targets(out)), out
    assert "<a " not in out and "<img " not in out, out


@pytest.mark.parametrize("text", SAFE)
def test_relative_and_http_links_stay_links(text):
    out = _render(_md_no_html(text))
    assert "<a " in out, out


def test_reference_definition_is_neutralised():
    out = _render(_md_no_html("[r]: javascript:alert(1)") + "\n\nsee [r]\n")
    assert not any(_bad(u) for u in _targets(out)), out


def test_table_cells_title_and_caption():
    t = Table(
        [{"method": HOSTILE[0], "K": 1.0}, {"method": HOSTILE[2], "K": 2.0}],
        title=f"title {HOSTILE[1]}",
        caption=f"caption {HOSTILE[6]}",
    )
    out = _render(to_markdown(t))
    assert not any(_bad(u) for u in _targets(out)), out


def _rows():
    rows = []
    for k, t in enumerate((0.5, 0.1)):
        rows.append(
            {
                "study": "s",
                "trial_key": f"k{k}",
                "plan_index": k,
                "group": f"group {HOSTILE[0]}",
                "dataset_id": f"mesh {HOSTILE[2]}",
                "dataset_generator": "file",
                "dataset_params": json.dumps({"path": f"meshes/{HOSTILE[6]}.off"}),
                "method": f"lawonn2014[t={t},note={HOSTILE[0]}]",
                "method_name": "lawonn2014",
                "method_params": json.dumps({"t": t, "note": HOSTILE[3]}),
                "method.t": t,
                "method.note": HOSTILE[3],
                "dataset.path": f"meshes/{HOSTILE[6]}.off",
                "repetition": 0,
                "dataset_seed": 1,
                "method_seed": 2,
                "status": "ok" if k else "failed",
                "error": None if k else f"ValueError: {HOSTILE[4]}",
                "K0": 10.0,
                "K": 10.0 * t,
                "ratio": t,
            }
        )
    return rows


@pytest.mark.parametrize("kind", ["generic", "auto"])
def test_report_markdown_files_have_no_hostile_links(tmp_path, kind):
    pytest.importorskip("matplotlib")
    meta = {
        "study": "s",
        "base_seed": 1,
        "description": HOSTILE[0],
        "study_source": f"/tmp/{HOSTILE[5]}.toml",
    }
    res = write_report(_rows(), meta, tmp_path / "r", kind=kind, title=f"Title {HOSTILE[0]} {HOSTILE[1]}")
    pages = sorted((tmp_path / "r").rglob("*.md"))
    assert pages and res.html.exists()
    for page in pages:
        text = page.read_text(encoding="utf-8")
        out = _render(text)
        bad = [u for u in _targets(out) if _bad(u)]
        assert not bad, f"{page.name}: {bad}"
    assert "javascript" in (tmp_path / "r" / "report.md").read_text(encoding="utf-8")  # kept as text
