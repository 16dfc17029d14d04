#!/usr/bin/python3
"""Compare two directories of one study (a local `delam study run` and the same study run by
Slurm array tasks): the manifests without their timings, then every output file of the cases and
comparisons byte for byte, except what records when, where or how long something ran: JSON
without the keys TIMING_KEYS (listed here, nothing else), text tables without their "wall time"
lines, HDF5 files dataset by dataset and attribute by attribute with identical bits (HDF5 stores
object times in its headers, so two runs never give identical bytes) except attributes in
TIMING_KEYS. Logs are not compared (wall times and progress lines). Exits 1 naming every
difference.

Usage: compare_studies.py LOCAL_DIR SLURM_DIR"""
import json
import sys
from pathlib import Path

import h5py
import numpy as np

# Keys that say when, where, how long or by which process something ran.
TIMING_KEYS = {"invocations", "wall_s", "started", "finished", "pid", "host", "adopted",
               "created", "elapsed_s", "wall_time_s", "date", "command_line", "hostname",
               "timestamp", "seconds", "run_time_s", "steps_per_s", "wall_seconds",
               "solve_seconds"}


def h5_same(f, g, where):
    """Every group, dataset (dtype, shape, bits) and attribute of two HDF5 files equal."""
    out = []
    with h5py.File(f, "r") as a, h5py.File(g, "r") as b:
        def walk(x, y, path):
            for k in sorted(set(x.attrs) | set(y.attrs)):
                if k in TIMING_KEYS:
                    continue
                if k not in x.attrs or k not in y.attrs:
                    out.append(f"{where}:{path}@{k} only in one")
                elif not np.array_equal(np.asarray(x.attrs[k]), np.asarray(y.attrs[k])):
                    out.append(f"{where}:{path}@{k} differs")
            if isinstance(x, h5py.Dataset):
                if x.dtype != y.dtype or x.shape != y.shape:
                    out.append(f"{where}:{path} dtype/shape differs")
                elif x.dtype.kind in "fiub" and x[()].tobytes() != y[()].tobytes():
                    out.append(f"{where}:{path} values differ")
                elif x.dtype.kind not in "fiub" and not np.array_equal(x[()], y[()]):
                    out.append(f"{where}:{path} values differ")
                return
            for k in sorted(set(x) | set(y)):
                if k not in x or k not in y:
                    out.append(f"{where}:{path}/{k} only in one")
                else:
                    walk(x[k], y[k], f"{path}/{k}")
        walk(a, b, "")
    return out


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in TIMING_KEYS}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def main():
    a, b = Path(sys.argv[1]), Path(sys.argv[2])
    diffs = []
    ma = strip(json.loads((a / "manifest.json").read_text()))
    mb = strip(json.loads((b / "manifest.json").read_text()))
    if ma != mb:
        for k in sorted(set(ma) | set(mb)):
            if ma.get(k) != mb.get(k):
                diffs.append(f"manifest.json: key {k} differs")
    compared = bytewise = hdf5 = 0
    for top in ("cases", "comparisons"):
        for f in sorted((a / top).rglob("*")):
            rel = f.relative_to(a)
            if not f.is_file() or "logs" in rel.parts:
                continue
            g = b / rel
            compared += 1
            if not g.is_file():
                diffs.append(f"{rel}: missing in {b}")
                continue
            if f.suffix == ".json":
                try:
                    same = strip(json.loads(f.read_text())) == strip(json.loads(g.read_text()))
                except ValueError:
                    same = f.read_bytes() == g.read_bytes()
            elif f.suffix == ".h5":
                h5 = h5_same(f, g, str(rel))
                diffs.extend(h5)
                same = True
                hdf5 += 1
            elif f.suffix == ".txt":
                def lines(p):
                    return [x for x in p.read_text().splitlines() if not x.startswith("wall time")]
                same = lines(f) == lines(g)
            else:
                same = f.read_bytes() == g.read_bytes()
                bytewise += same
            if not same:
                diffs.append(f"{rel}: differs")
    for top in ("cases", "comparisons"):
        for g in sorted((b / top).rglob("*")):
            rel = g.relative_to(b)
            if g.is_file() and "logs" not in rel.parts and not (a / rel).is_file():
                diffs.append(f"{rel}: only in {b}")
    if compared < 10:
        diffs.append(f"only {compared} output files compared: not a study's outputs")
    for d in diffs:
        print("DIFF", d)
    print(f"{compared} output files compared: {bytewise} byte for byte, {hdf5} HDF5 value for "
          f"value, the rest JSON or text without timings; {len(diffs)} difference(s)")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
