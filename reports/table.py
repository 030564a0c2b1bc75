"""The table object that report functions return and the writers read."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from os import PathLike

__all__ = ["Table"]


@dataclass
class Table:
    """Rows of plain values plus what is needed to print them honestly.

    A table is a sequence of row dicts (``len``, iteration and indexing work on the rows). The raw
    ``columns`` are what :func:`~meshlines.reports.to_csv` writes, so numbers survive a round trip at full
    precision; ``display`` optionally describes a more compact printed layout for Markdown, LaTeX and HTML.

    Parameters
    ----------
    rows : list of dict
        One dict per row; keys are column names.
    columns : list of str, optional
        Column order (default: the keys of the rows in order of first appearance).
    title : str, optional
        A short title.
    caption : str, optional
        Provenance and reading notes: which study, parameters and seed made the table. Every writer prints it.
    labels : dict, optional
        Printed header per raw column (default: the column name).
    display : list of dict, optional
        Printed layout. Each entry has ``label`` (header), optional ``latex`` (LaTeX header) and either
        ``key`` (one raw column) or ``mean`` with optional ``ci`` (a ``(low, high)`` pair of columns),
        ``paper`` (a reference column printed in its own cell) and ``flag`` (a boolean column; a true value
        marks the reference cell with ``*``). ``digits`` sets the decimals (default 2).
    notes : list of str, optional
        Extra lines printed below the table.

    Examples
    --------
    >>> tab = Table([{"a": 1, "b": 0.5}, {"a": 2, "b": 0.25}], title="demo")
    >>> len(tab), tab.columns, tab[1]["b"]
    (2, ['a', 'b'], 0.25)
    >>> tab.column("a")
    [1, 2]
    """

    rows: list
    columns: list = None  # type: ignore[assignment]  # None: the rows' keys, set by __post_init__
    title: str = ""
    caption: str = ""
    labels: dict = field(default_factory=dict)
    display: list | None = None
    notes: list = field(default_factory=list)

    def __post_init__(self):
        self.rows = [dict(r) for r in self.rows]
        if self.columns is None:
            cols = {}
            for r in self.rows:
                for k in r:
                    cols.setdefault(k, None)
            self.columns = list(cols)
        else:
            self.columns = list(self.columns)
        self.notes = list(self.notes)

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, i):
        return self.rows[i]

    @classmethod
    def from_csv(cls, source: str | PathLike[str]) -> Table:
        """Read a table written by :func:`~meshlines.reports.to_csv` (a path, or the CSV text itself).

        Cells are parsed back to int, float (``nan`` included), bool (``true``/``false``), ``None`` (empty)
        or str. The title, caption and notes come from the file's metadata sidecar
        (``<file>-metadata.json``, see :func:`~meshlines.reports.to_csv`), or from leading ``#`` lines.
        """
        from ._rows import parse_csv_lines, read_csv_rows

        if isinstance(source, str) and "\n" in source:
            rows, columns, comments = parse_csv_lines(source.splitlines(keepends=True))
        else:
            rows, columns, comments = read_csv_rows(source)
            from .writers import csv_metadata_path

            side = csv_metadata_path(source)
            if side.is_file():
                import json

                doc = json.loads(side.read_text(encoding="utf-8"))
                labels = {c["name"]: c["titles"] for c in doc.get("tableSchema", {}).get("columns", [])}
                labels = {k: v for k, v in labels.items() if v != k}
                return cls(
                    rows, columns=columns, title=doc.get("dc:title") or "",
                    caption=doc.get("dc:description") or "", notes=list(doc.get("notes") or []),
                    labels=labels,
                )  # fmt: skip
        meta = {"title": "", "caption": ""}
        notes = []
        for line in comments:
            tag, sep, text = line.partition(":")
            if sep and tag.strip() in meta:
                meta[tag.strip()] = text.strip()
            else:
                notes.append(text.strip() if sep and tag.strip() == "note" else line)
        return cls(rows, columns=columns, title=meta["title"], caption=meta["caption"], notes=notes)

    def column(self, name: str) -> list[Any]:
        """The values of column ``name`` (``None`` where a row lacks it)."""
        if name not in self.columns:
            raise KeyError(f"column: {name!r} is not a column; columns are {self.columns}")
        return [r.get(name) for r in self.rows]

    def label(self, name: str) -> str:
        """Printed header of raw column ``name``."""
        return self.labels.get(name, name)

    def is_empty(self) -> bool:
        """True when there are no rows or no finite number anywhere."""
        for r in self.rows:
            for v in r.values():
                if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
                    return False
                if isinstance(v, str) and v:
                    return False
        return True
