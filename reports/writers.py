"""Hand-written table writers: Markdown, CSV, LaTeX and HTML (no pandas).

The four writers share one cell formatter so that every format prints the same numbers; they live in one
file for that reason. Each takes a :class:`~meshlines.reports.Table`, returns the text and, given ``path``,
also writes it (UTF-8). Every format prints the table's title and caption (its provenance).

* CSV writes the raw columns at full precision (``repr`` of floats, ``true``/``false``, empty for None) as
  plain CSV that ``pandas.read_csv`` reads as it is, with the title, caption and notes in a JSON sidecar
  (``<file>.csv-metadata.json``); :meth:`Table.from_csv` reads both back.
* Markdown, LaTeX and HTML print the table's ``display`` layout when it has one: an estimate with an interval
  as ``mean ± half-width``, and a reference (paper) value in its own cell marked ``*`` when flagged.
"""

from __future__ import annotations

import csv
import html
import io
import math
import numbers
import re
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from os import PathLike

    from .table import Table

__all__ = ["to_markdown", "to_csv", "to_latex", "to_html", "csv_metadata_path"]

_MISSING_TEXT = "–"


def _fmt(value, digits=None):
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if not math.isfinite(v):
            return _MISSING_TEXT
        if digits is not None:
            return f"{v:.{digits}f}"
        if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
            return f"{v:.3e}"
        return f"{v:.4g}" if abs(v) < 1 else f"{v:.4f}".rstrip("0").rstrip(".")
    return str(value)


def _layout(table):
    """The printed columns: a list of (header, latex header, cell function)."""
    out = []
    if not table.display:
        for c in table.columns:
            label = table.label(c)
            out.append((label, None, (lambda row, c=c: (_fmt(row.get(c)), False))))
        return out
    for e in table.display:
        digits = e.get("digits", 2)
        label = e["label"]
        latex = e.get("latex")
        if "key" in e:
            key = e["key"]
            out.append((label, latex, (lambda row, key=key: (_fmt(row.get(key)), False))))
            continue

        def est(row, e=e, digits=digits):
            m = row.get(e["mean"])
            text = _fmt(m, digits)
            ci = e.get("ci")
            if ci and text not in ("", _MISSING_TEXT):
                lo, hi = row.get(ci[0]), row.get(ci[1])
                if (
                    isinstance(lo, numbers.Real)
                    and isinstance(hi, numbers.Real)
                    and math.isfinite(lo)
                    and math.isfinite(hi)
                ):
                    text += " ± " + _fmt((hi - lo) / 2.0, digits)
            return text, False

        out.append((label, latex, est))
        if "paper" in e:

            def ref(row, e=e, digits=digits):
                flag = bool(row.get(e.get("flag"))) if e.get("flag") else False
                return _fmt(row.get(e["paper"]), digits) + ("*" if flag else ""), flag

            out.append((f"{label} (paper)", (latex + " (paper)") if latex else None, ref))
    return out


def _write(text, path):
    if path is not None:
        Path(path).write_text(text, encoding="utf-8")
    return text


def _caption_lines(table):
    lines = []
    if table.caption:
        lines.append(table.caption)
    lines.extend(table.notes)
    return lines


# ------------------------------------------------------------------------------------------------------------
_MD_TAG_START = re.compile(r"<(?=[A-Za-z/!?])")
# an inline link or image "[text](target" or "[text] (target", and a reference definition "[label]:"
_MD_LINK = re.compile(r"(!?)\[((?:[^\[\]\\]|\\.)*)\](\s*)(\(\s*<?([^)\s>]*)|:)")
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")


def _md_safe_target(target):
    """Whether a Markdown link target is a relative path or an http(s) URL, judged as a renderer decodes it
    (HTML entities and backslash escapes resolved, control characters and whitespace dropped)."""
    t = html.unescape(target).replace("\\", "")
    t = "".join(ch for ch in t if ch.isprintable() and not ch.isspace()).lstrip("<")
    if _SCHEME.match(t):
        return t.lower().startswith(("http:", "https:"))
    return True  # no scheme: a relative path (or a protocol-relative URL, which is http(s))


def _md_neutral_links(text):
    """``text`` with the brackets of every link, image or reference definition whose target is not a
    relative path or http(s) written ``\\[``/``\\]``, so it renders as plain text."""

    def fix(m):
        bang, label, gap, rest, target = m.groups()
        if rest != ":" and _md_safe_target(target or ""):
            return m.group(0)
        return f"{bang}\\[{label}\\]{gap}{rest}"

    return _MD_LINK.sub(fix, text)


def _md_no_html(text):
    """``text`` made inert for Markdown: every ``<`` that could open raw HTML (``<`` before a letter, ``/``,
    ``!`` or ``?``, the CommonMark rule) is written as ``&lt;``, so user strings cannot inject markup (``a < b``
    stays), and links whose target is not a relative path or http(s) (``javascript:``, ``data:``, ``file:``
    ..., also entity-encoded) lose their link syntax (:func:`_md_neutral_links`)."""
    return _md_neutral_links(_MD_TAG_START.sub("&lt;", str(text)))


def to_markdown(table: Table, path: str | PathLike[str] | None = None) -> str:
    """The table as a GitHub-flavoured Markdown pipe table, with title, caption and notes.

    Parameters
    ----------
    table : Table
    path : str or os.PathLike, optional
        Also write the text there.

    Returns
    -------
    str

    Examples
    --------
    >>> from meshlines.reports import Table
    >>> print(to_markdown(Table([{"t": 0.1, "K": 1.5}], title="demo", caption="study s · seed 1")))
    **demo**
    <BLANKLINE>
    | t | K |
    |---:|---:|
    | 0.1 | 1.5 |
    <BLANKLINE>
    *study s · seed 1*
    <BLANKLINE>
    """
    cols = _layout(table)

    def esc(s):
        return _md_no_html(s.replace("|", "\\|").replace("\n", " "))

    def esc_text(s):
        return esc(s).replace("*", "\\*").replace("_", "\\_")

    lines = []
    if table.title:
        lines += [f"**{esc(table.title)}**", ""]
    lines.append("| " + " | ".join(esc(h) for h, _, _ in cols) + " |")
    lines.append("|" + "|".join("---:" for _ in cols) + "|")
    for row in table.rows:
        lines.append("| " + " | ".join(esc(f(row)[0]) for _, _, f in cols) + " |")
    extra = _caption_lines(table)
    if extra:
        lines.append("")
        lines.append(f"*{esc_text(extra[0])}*" if table.caption else f"- {esc_text(extra[0])}")
        lines += [f"- {esc_text(n)}" for n in extra[1:]]
    return _write("\n".join(lines) + "\n", path)


# ------------------------------------------------------------------------------------------------------------
def _csv_cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    return str(v)


def csv_metadata_path(path):
    """The metadata sidecar of CSV file ``path``: ``<path>-metadata.json`` (the CSV on the Web convention)."""
    path = Path(path)
    return path.with_name(path.name + "-metadata.json")


def to_csv(
    table: Table, path: str | PathLike[str] | None = None, *, comments: bool = False, sidecar: bool = True
) -> str:
    """The raw columns as plain CSV at full precision; the title, caption and notes go to a JSON sidecar.

    The file has one header line and one line per row, so ``pandas.read_csv(path)``, spreadsheets and
    ``csv.DictReader`` read it as it is. Given ``path``, the provenance is written beside it as
    ``<path>-metadata.json`` (:func:`csv_metadata_path`; W3C CSV on the Web names, ``dc:title`` and
    ``dc:description``, plus ``notes`` and the printed column labels), which :meth:`Table.from_csv` reads back.

    Parameters
    ----------
    table : Table
    path : str or os.PathLike, optional
        Also write the text there (and the sidecar).
    comments : bool, optional
        Put the title, caption and notes in leading ``# title: ...`` lines instead (off by default: most CSV
        readers need a comment option for them; ``Table.from_csv`` still reads such files).
    sidecar : bool, optional
        Write the metadata sidecar when ``path`` is given (default).

    Returns
    -------
    str
        The CSV text.

    Examples
    --------
    >>> from meshlines.reports import Table
    >>> text = to_csv(Table([{"t": 0.1, "ok": True, "x": None}], caption="seed 3"))
    >>> print(text, end="")
    t,ok,x
    0.1,true,
    >>> Table.from_csv(text).rows
    [{'t': 0.1, 'ok': True, 'x': None}]
    """
    buf = io.StringIO()
    if comments:
        tagged = [("title", table.title), ("caption", table.caption)] + [("note", n) for n in table.notes]
        for tag, text in tagged:
            if text:
                buf.write(f"# {tag}: " + text.replace("\n", " ") + "\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.columns)
    for row in table.rows:
        w.writerow([_csv_cell(row.get(c)) for c in table.columns])
    text = _write(buf.getvalue(), path)
    if path is not None and sidecar:
        from meshlines._json import dumps

        meta = {
            "@context": "http://www.w3.org/ns/csvw",
            "url": Path(path).name,
            "dc:title": table.title,
            "dc:description": table.caption,
            "notes": list(table.notes),
            "tableSchema": {"columns": [{"name": c, "titles": table.label(c)} for c in table.columns]},
        }
        csv_metadata_path(path).write_text(dumps(meta, indent=1, ensure_ascii=False) + "\n", "utf-8")
    return text


# ------------------------------------------------------------------------------------------------------------
_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "|": r"\textbar{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
}
_LATEX_UNICODE = {
    "κ": r"$\kappa$",
    "δ": r"$\delta$",
    "γ": r"$\gamma$",
    "τ": r"$\tau$",
    "·": r"$\cdot$",
    "±": r"$\pm$",
    "²": r"$^2$",
    "≥": r"$\geq$",
    "≤": r"$\leq$",
    "–": "--",
    "—": "---",
    "×": r"$\times$",
    "′": "'",
    "√": r"$\surd$",
    "…": r"\ldots{}",
    "∈": r"$\in$",
    "→": r"$\rightarrow$",
    "≈": r"$\approx$",
    "°": r"$^\circ$",
    "’": "'",
}


def _latex_text(s):
    out = []
    for ch in str(s):
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif ch in _LATEX_UNICODE:
            out.append(_LATEX_UNICODE[ch])
        else:
            out.append(ch)
    return "".join(out)


def to_latex(table: Table, path: str | PathLike[str] | None = None, *, label: str | None = None) -> str:
    """The table as a LaTeX ``table`` float with a ``tabular`` (plain ``\\hline`` rules, no packages).

    Parameters
    ----------
    table : Table
    path : str or os.PathLike, optional
        Also write the text there.
    label : str, optional
        A ``\\label{...}`` for cross references.

    Returns
    -------
    str
        Special characters are escaped and Greek letters, ``·``, ``±`` and ``²`` become math, so the text
        compiles with plain pdflatex.

    Examples
    --------
    >>> from meshlines.reports import Table
    >>> tex = to_latex(Table([{"t": 0.1, "d_%": 58.57}], title="demo"))
    >>> "0.1 & 58.57" in tex and r"d\\_\\%" in tex
    True
    """
    cols = _layout(table)
    cap = " ".join(x for x in [table.title + ("." if table.title else "")] + _caption_lines(table) if x)
    lines = [r"\begin{table}[htbp]", r"\centering", r"\small"]
    if cap:
        lines.append(r"\caption{" + _latex_text(cap) + "}")
    if label:
        lines.append(r"\label{" + label + "}")
    lines.append(r"\begin{tabular}{" + "r" * len(cols) + "}")
    lines.append(r"\hline")
    lines.append(" & ".join(tex if tex else _latex_text(h) for h, tex, _ in cols) + r" \\")
    lines.append(r"\hline")
    for row in table.rows:
        cells = []
        for _, _, f in cols:
            text, flag = f(row)
            text = _latex_text(text)
            if flag:
                text = text[:-1] + r"$^{*}$" if text.endswith("*") else text
            cells.append(text)
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\hline", r"\end{tabular}", r"\end{table}"]
    return _write("\n".join(lines) + "\n", path)


# ------------------------------------------------------------------------------------------------------------
def to_html(
    table: Table,
    path: str | PathLike[str] | None = None,
    *,
    full_page: bool = False,
    table_id: str | None = None,
) -> str:
    """The table as an HTML ``<table>`` with a ``<caption>`` (title and provenance) and notes.

    Parameters
    ----------
    table : Table
    path : str or os.PathLike, optional
        Also write the text there.
    full_page : bool, optional
        Wrap the table in a minimal standalone HTML page (default: a fragment).
    table_id : str, optional
        ``id`` attribute of the ``<table>``.

    Returns
    -------
    str
        Flagged reference cells carry ``class="outside"``.

    Examples
    --------
    >>> from meshlines.reports import Table
    >>> frag = to_html(Table([{"t": 0.1, "K": 1.5}], caption="a < b"))
    >>> "<td>1.5</td>" in frag, "a &lt; b" in frag
    (True, True)
    """
    cols = _layout(table)
    e = html.escape
    idattr = f' id="{e(table_id)}"' if table_id else ""
    parts = [f'<table class="meshlines-table"{idattr}>']
    if table.title or table.caption:
        cap = f"<strong>{e(table.title)}</strong>" if table.title else ""
        if table.caption:
            cap += ("<br>" if cap else "") + f'<span class="provenance">{e(table.caption)}</span>'
        parts.append(f"<caption>{cap}</caption>")
    parts.append("<thead><tr>" + "".join(f"<th>{e(h)}</th>" for h, _, _ in cols) + "</tr></thead>")
    parts.append("<tbody>")
    for row in table.rows:
        cells = []
        for _, _, f in cols:
            text, flag = f(row)
            cls = ' class="outside"' if flag else ""
            cells.append(f"<td{cls}>{e(text)}</td>")
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</tbody></table>")
    if table.notes:
        parts.append('<ul class="notes">' + "".join(f"<li>{e(n)}</li>" for n in table.notes) + "</ul>")
    frag = "\n".join(parts) + "\n"
    if full_page:
        title = e(table.title or "table")
        frag = (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{title}</title><style>{TABLE_CSS}</style></head><body>\n{frag}</body></html>\n"
        )
    return _write(frag, path)


#: The stylesheet used for tables in standalone pages and reports.
TABLE_CSS = (
    "table.meshlines-table{border-collapse:collapse;font:13px/1.35 system-ui,sans-serif;margin:1em 0}"
    "table.meshlines-table caption{caption-side:top;text-align:left;padding:.3em 0;max-width:70em}"
    "table.meshlines-table th,table.meshlines-table td{border-bottom:1px solid #ccc;padding:.2em .6em;"
    "text-align:right;white-space:nowrap}"
    "table.meshlines-table thead th{border-bottom:2px solid #555}"
    "td.outside{background:#fde0dc;font-weight:600}"
    ".provenance{color:#555;font-size:.92em}"
)
