#!/usr/bin/python3
"""docs/python.md's worked example, run as written (its ```python block) in a fresh directory
that sees the repository's inputs/ and tests/; then its outputs are checked: the profile figure
is a PNG, the run met its criterion, the study table has a row per case.

    PYTHONPATH=build/python /usr/bin/python3 tests/python/test_docs_example.py SOURCE_DIR WORK
"""
import contextlib
import io
import os
import re
import shutil
import sys

source, work = sys.argv[1], sys.argv[2]
text = open(os.path.join(source, "docs", "python.md"), encoding="utf-8").read()
blocks = re.findall(r"```python\n(.*?)```", text, re.S)
assert len(blocks) == 1, f"docs/python.md: expected one python block, found {len(blocks)}"

shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
for d in ("inputs", "tests"):
    os.symlink(os.path.join(source, d), os.path.join(work, d))
os.chdir(work)
out = io.StringIO()
scope = {"__name__": "__docs_example__"}
with contextlib.redirect_stdout(out):
    exec(compile(blocks[0], "docs/python.md", "exec"), scope)
print(out.getvalue())

assert open("example/profile.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"
run, m, cases = scope["run"], scope["m"], scope["cases"]
assert run.status == "complete" and run.summary["criterion"]["met"], run.summary["status_message"]
steps = scope["steps"]
assert steps, "the progress callback was never called"
# the last chunk the callback saw is the one that met the criterion
assert steps[-1][0] == run.summary["steps"], (steps[-1], run.summary["steps"])
assert steps[-1][1] == run.summary["criterion"]["last_max_displacement_A"], steps[-1]
assert m.metrics["max_height_A"] > 1.0, m.metrics["max_height_A"]
# what the page says of this run
assert m.metrics["sheet_attached"] is False and m.metrics["ridges"] is None
profile = scope["profile"]
import numpy as np
lo, hi = np.nanmin(profile["h_A"]), np.nanmax(profile["h_A"])  # NaN: samples off the sheet
assert 18.0 < lo and hi < 19.5, (lo, hi)

# The study tables against the study directory's own files.
import json
import numpy as np
import delam
comparisons = scope["comparisons"]
manifest = json.load(open("example/study/manifest.json"))
assert len(cases) == 2 and list(cases["status"]) == ["complete", "complete"], cases
assert list(cases["sheet.layers"]) == [1, 2], list(cases["sheet.layers"])
assert list(cases["case"]) == [c["name"] for c in manifest["cases"]]
for (_, row), c in zip(cases.iterrows(), manifest["cases"]):
    assert abs(row["wall_s"] - sum(s["wall_s"] for s in c["steps"])) < 1e-9
    metrics = json.load(open(f"example/study/cases/{c['name']}/measure-coarse/metrics.json"))
    for k in ("max_height_A", "delaminated_fraction", "threshold_A"):
        assert row[k] == metrics[k], (k, row[k], metrics[k])
    assert row["z_conformed.method"] == metrics["z_conformed"]["method"]
    r = delam.read_run(f"example/study/cases/{c['name']}/coarse")
    assert r.measurement is not None and r.measurement.metrics == metrics
    assert r.scenario.layers == row["sheet.layers"]
assert cases["max_height_A"].min() > 1.0
assert len(comparisons) == 1 and comparisons["verdict"][0] == manifest["comparisons"][0]["verdict"]
assert comparisons["verdict"][0] in ("PASS", "FAIL")
assert "smoke-two-particles" in out.getvalue()
print("docs/python.md example: OK")
