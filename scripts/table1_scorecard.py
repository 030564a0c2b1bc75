"""Print the Table 1 scorecard (K'/K0 ± 0.05, d × 1.5, K0 ± 5 %) of a results store or an exported CSV.

    meshlines study run table1 && meshlines study export table1 --csv t.csv
    .venv/bin/python scripts/table1_scorecard.py t.csv          # or results/table1.sqlite

Prints one line per row (ours / the paper's, and what fails) and the scorecard sentence of the report.
"""

from __future__ import annotations

import csv
import sys

from meshlines.reports.table1_score import scorecard_sentence, table1_verdicts
from meshlines.reports.tables import table1_comparison


def _rows(path):
    if str(path).endswith(".csv"):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            for k, v in list(r.items()):
                if v == "":
                    r[k] = None
        return rows
    from meshlines.studies import load_results

    return load_results(path)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        raise SystemExit("usage: table1_scorecard.py STORE.sqlite|EXPORT.csv")
    comp = table1_comparison(_rows(argv[0]))
    recs = list(comp.rows)
    verdicts = table1_verdicts(recs)
    print("row  K0 ours/paper   K'/K0 ours/paper   d·10² ours/paper   fails")
    for v in verdicts:
        print(
            f"{v['row']:3d}  {v['K0']:6.2f}/{v['K0_paper']:5.2f}   {v['ratio']:.3f}/{v['ratio_paper']:.2f}"
            f"        {v['d']:5.2f}/{v['d_paper']:4.2f}        {', '.join(v['fails']) or '-'}"
        )
    print(scorecard_sentence(verdicts))


if __name__ == "__main__":
    main()
