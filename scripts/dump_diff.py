#!/usr/bin/python3
"""Column-by-column difference of the last frames of two LAMMPS text dumps (atoms matched by id).

For "the same run before and after a change": prints, per column, the largest absolute difference,
the largest |value| of the second file, and how many atoms differ; exits 0 when every column is
bitwise identical, 1 otherwise, 2 on unreadable or incompatible files.

usage: scripts/dump_diff.py A.dump B.dump
"""
import sys

import numpy as np


def last_frame(path):
    lines = open(path).read().split("\n")
    heads = [k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")]
    counts = [k for k, line in enumerate(lines) if line.startswith("ITEM: NUMBER OF ATOMS")]
    if not heads or not counts:
        sys.exit(f"dump_diff: {path}: no ITEM: ATOMS frame")
    cols = lines[heads[-1]].split()[2:]
    n = int(lines[counts[-1] + 1])
    rows = np.array([line.split() for line in lines[heads[-1] + 1:heads[-1] + 1 + n]], dtype=float)
    if rows.shape != (n, len(cols)) or "id" not in cols:
        sys.exit(f"dump_diff: {path}: the last frame is truncated or has no id column")
    return cols, rows[np.argsort(rows[:, cols.index("id")])]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    cols_a, a = last_frame(sys.argv[1])
    cols_b, b = last_frame(sys.argv[2])
    if cols_a != cols_b or a.shape != b.shape or not np.array_equal(a[:, cols_a.index("id")], b[:, cols_b.index("id")]):
        print(f"dump_diff: the files have different columns or atoms: {cols_a} vs {cols_b}", file=sys.stderr)
        sys.exit(2)
    same = []
    for j, c in enumerate(cols_a):
        d = np.abs(a[:, j] - b[:, j])
        if d.max() == 0:
            same.append(c)
            continue
        scale = np.abs(b[:, j]).max()
        print(f"{c}: max |diff| {d.max():.3g} (max |value| {scale:.3g}), {np.count_nonzero(d)} of {len(d)} atoms differ")
    print("bitwise identical:", " ".join(same) if same else "none")
    sys.exit(0 if len(same) == len(cols_a) else 1)


if __name__ == "__main__":
    main()
