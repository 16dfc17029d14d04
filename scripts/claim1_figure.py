#!/usr/bin/python3
"""The claim-1 figure of docs/validation/paper-claims.md from its recorded measurements.

    claim1_figure.py docs/validation/claim1-centre-heights.csv OUT.png

The cases of claim 1 (the paper's Fig. 5) ran in different sessions and study directories
(four-particles-here, four-particles-bisect-here), so no one `delam report` holds them all; the
CSV records each case's centre height (`delam measure`'s center_height_A, metrics.json) with the
command that gave it. Only rows whose run met the criterion are plotted, with the same plotting
function as the study report (study/python/study_plots.py: plot_center_heights).
"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "study", "python"))
import study_plots  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    table, out = sys.argv[1:]
    by_n = {}
    with open(table, newline="") as f:
        for row in csv.DictReader(f):
            if row["criterion_met"] != "true":
                continue
            by_n.setdefault(int(row["n"]), []).append((float(row["s_nm"]), float(row["centre_height_A"])))
    if not by_n:
        sys.exit(f"{table}: no row with criterion_met = true")
    fig = study_plots.plot_center_heights(by_n, "claim 1, coarsening 4")
    fig.savefig(out, dpi=100)
    print(f"wrote {out}: " + "; ".join(f"n = {n}: {len(p)} spacings" for n, p in sorted(by_n.items())))


if __name__ == "__main__":
    main()
