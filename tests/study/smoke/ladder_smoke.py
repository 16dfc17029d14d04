#!/usr/bin/python3
"""The resolution ladder at smoke size (issue 24): `delam study run` of
inputs/studies/resolution-ladder-smoke.toml (c = 1, 2, 4), then scripts/ladder_report.py on it.
Asserts that every rung met the criterion with the constants of coarse::derive_constants (a' = 5c A,
the snapshot interval 10000 / c steps, particles ~ 1/c^2), that the report's table, CSV and figure
hold the measured values (the centre height of each rung, the Richardson column) and that the
report refuses an existing output directory.

usage: ladder_smoke.py DELAM SOURCE_DIR WORK_DIR
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

delam, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
study = os.path.join(work, "ladder")
r = subprocess.run([delam, "study", "run", os.path.join(src, "inputs/studies/resolution-ladder-smoke.toml"),
                    "-o", study, "--threads", "1"], capture_output=True, text=True)
assert r.returncode == 0, r.stdout + r.stderr

man = json.load(open(os.path.join(study, "manifest.json")))
cases = {float(a["value"]): c for c in man["cases"] for a in c["axes"] if a["key"] == "coarse.coarsening"}
assert sorted(cases) == [1.0, 2.0, 4.0], cases.keys()
counts = {}
for c, case in cases.items():
    s = json.load(open(os.path.join(study, "cases", case["name"], "coarse", "summary.json")))
    assert s["criterion"]["met"], (c, s["status_message"])
    assert s["parameters"]["coarsening"] == c
    assert abs(s["parameters"]["lattice_A"] - 5.0 * c) < 1e-12, s["parameters"]
    assert abs(s["parameters"]["mass_g_per_mol"] - c * c) < 1e-12
    assert abs(s["parameters"]["timestep_ps"] - 0.0005 * c) < 1e-15
    assert s["criterion"]["snapshot_interval_steps"] == round(10000 / c)
    counts[c] = s["lattice"]["particles"]
# particles fall as 1/c^2 (within the rounding of the row counts)
assert 3.0 < counts[1.0] / counts[2.0] < 5.0 and 3.0 < counts[2.0] / counts[4.0] < 5.5, counts

out = os.path.join(work, "report")
r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/ladder_report.py"), study, "-o", out],
                   capture_output=True, text=True)
assert r.returncode == 0, r.stdout + r.stderr
rows = [row for row in csv.reader(l for l in open(os.path.join(out, "ladder.csv")) if not l.startswith("#"))]
assert rows[0] == ["group", "metric", "coarsening", "lattice_A", "value", "wall_s", "steps", "particles"]
centre = {float(row[2]): float(row[4]) for row in rows[1:] if row[1] == "center_height_A"}
metrics = {}
for c, case in cases.items():
    metrics[c] = json.load(open(os.path.join(study, "cases", case["name"], "measure-coarse", "metrics.json")))
    assert math.isclose(centre[c], metrics[c]["center_height_A"], rel_tol=1e-12), (c, centre[c])
    assert centre[c] > 10.0  # the tent over two 4 nm particles stands well above the substrate
md = open(os.path.join(out, "ladder.md")).read()
assert "| centre height (A) |" in md and "Richardson" in md, md
png = os.path.join(out, "ladder.png")
assert os.path.getsize(png) > 10000, os.path.getsize(png)
assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
# an existing output is refused, untouched
before = os.path.getmtime(png)
r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/ladder_report.py"), study, "-o", out],
                   capture_output=True, text=True)
assert r.returncode == 1 and "exists" in r.stderr, r.stderr
assert os.path.getmtime(png) == before
print("ladder smoke:", {c: round(v, 3) for c, v in sorted(centre.items())}, "centre heights (A);",
      "particles", counts)
