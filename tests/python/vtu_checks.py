"""Helpers shared by the VTU reader checks (check_vtu.py, check_scalar_vtu.py)."""
import numpy as np

FAILURES = []


def check(condition, what):
    print(("ok: " if condition else "FAIL: ") + what)
    if not condition:
        FAILURES.append(what)


def read_dump(path):
    """{column: array} of the last frame of a LAMMPS text dump, sorted by id."""
    lines = open(path).read().splitlines()
    start = max(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    n = int(lines[start - 5])
    rows = np.array([[float(v) for v in l.split()] for l in lines[start + 1:start + 1 + n]])
    rows = rows[np.argsort(rows[:, columns.index("id")])]
    return {c: rows[:, k] for k, c in enumerate(columns)}
