#!/usr/bin/python3
"""Compare two directories of one study (a local `delam study run` and the same study run by
Slurm array tasks): the manifests without their timings, then every output file of the cases and
comparisons byte for byte. JSON files that record when and where they were made are compared
without those keys (TIMING_KEYS, listed here, nothing else); logs are not compared (they hold
wall times and progress lines). Exits 1 naming every difference.

Usage: compare_studies.py LOCAL_DIR SLURM_DIR"""
import json
import sys
from pathlib import Path

# Keys that say when, where, how long or by which process something ran.
TIMING_KEYS = {"invocations", "wall_s", "started", "finished", "pid", "host", "adopted",
               "created", "elapsed_s", "wall_time_s", "date", "command_line", "hostname",
               "timestamp", "seconds", "run_time_s", "steps_per_s"}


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
    compared = bytewise = 0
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
    print(f"{compared} output files compared ({bytewise} byte for byte, the rest JSON without "
          f"{len(TIMING_KEYS)} timing keys); {len(diffs)} difference(s)")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
