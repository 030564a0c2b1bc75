"""The published Table 1 as package data."""

from __future__ import annotations

import csv
import io
from importlib import resources

from .table import Table

__all__ = ["paper_table1"]

#: Key columns of Table 1, in the paper's order.
TABLE1_KEYS = ("iterations", "t", "delta", "parametric_noise", "geometric_noise")
#: Value columns of Table 1 (κ_g, κ_g', κ_g'/κ_g, d·10², d %).
TABLE1_VALUES = ("kappa_before", "kappa_after", "ratio", "hausdorff_x100", "hausdorff_percent")


def paper_table1() -> Table:
    """Table 1 of Lawonn et al. (2014), re-typed, read from ``meshlines/data/table1_paper.csv``.

    Returns
    -------
    Table
        15 rows with ``row`` (1-15), the keys ``iterations`` (int), ``t``, ``delta``, ``parametric_noise``,
        ``geometric_noise`` and the values ``kappa_before`` (κ_g, rad), ``kappa_after`` (κ_g'), ``ratio``
        (κ_g'/κ_g), ``hausdorff_x100`` (d·10²) and ``hausdorff_percent`` (d %), all floats as printed.

    Notes
    -----
    ``docs/method.md`` §4. Each published row averages 50 random cubic surfaces; the values are
    rounded to two decimals. Row 12 prints a ratio of 0.04 although 0.32/14.17 = 0.023 (§3.1).

    References
    ----------
    K. Lawonn, R. Gasteiger, C. Rössl, B. Preim, "Adaptive and robust curve smoothing on surface meshes",
    Computers & Graphics 40 (2014) 22-35, doi:10.1016/j.cag.2014.01.004.

    Examples
    --------
    >>> tab = paper_table1()
    >>> len(tab), [tab[0][k] for k in TABLE1_VALUES]
    (15, [13.41, 6.47, 0.48, 0.82, 58.57])
    """
    text = resources.files("meshlines").joinpath("data/table1_paper.csv").read_text(encoding="utf-8")
    rows = []
    for i, rec in enumerate(csv.DictReader(io.StringIO(text)), start=1):
        row: dict[str, float] = {"row": i, "iterations": int(rec["iterations"])}
        for k in TABLE1_KEYS[1:] + TABLE1_VALUES:
            row[k] = float(rec[k])
        rows.append(row)
    return Table(
        rows,
        columns=["row", *TABLE1_KEYS, *TABLE1_VALUES],
        title="Table 1 (Lawonn et al. 2014), as published",
        caption="Re-typed from the source excerpt; each row averages 50 random cubic surfaces.",
    )
