#!/usr/bin/env bash
# ctest "StudyValidateSmoke": `delam validate` (the built-in smoke validation study) end to end,
# with its JUnit file, and the report opened in headless Chromium.
# usage: validate_smoke.sh DELAM SOURCE_DIR WORK_DIR
set -euo pipefail
delam=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
# LAMMPS runs on 2 MPI ranks; OpenMPI refuses root unless told (CI containers run as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
start=$(date +%s)
status=0
"$delam" validate -o "$work/study" --junit "$work/junit.xml" || status=$?
echo "delam validate: exit $status after $(( $(date +%s) - start )) s"
# Exit 0: every required comparison passed; 2: one did not (a finding, reported as a failure here).
[ "$status" -eq 0 ] || { echo "FAIL: delam validate exited $status"; exit 1; }
test -f "$work/study/report/index.html"
tests=$(grep -o 'tests="[0-9]*"' "$work/junit.xml" | head -1 | tr -dc 0-9)
comparisons=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['comparisons']))" "$work/study/manifest.json")
echo "JUnit: $tests test cases, manifest: $comparisons comparisons"
[ "$tests" -eq "$comparisons" ] && [ "$tests" -ge 5 ]
/usr/bin/python3 -c "import xml.dom.minidom,sys; xml.dom.minidom.parse(sys.argv[1])" "$work/junit.xml"
/usr/bin/python3 "$src/tests/study/smoke/check_report.py" "$work/study/report" "$work/report.png"
# The CG material properties (issue 12 section 5): one `delam properties --models coarse` step for
# the study's one material, complete, and its table in the report (the default CG parameters give
# E2D = 4 k_s / sqrt3 = 46.188 eV/A^2, nu = 1/3).
/usr/bin/python3 - "$work/study/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
steps = [s for c in m["cases"] for s in c["steps"] if s["kind"] == "properties"]
assert len(steps) == 1, f"expected one properties step, got {len(steps)}"
assert steps[0]["status"] == "complete", steps[0]
shared = {c["properties"]["output"] for c in m["cases"] if c.get("properties")}
assert shared == {steps[0]["output"]}, shared
print(f"properties: {steps[0]['id']} complete in {steps[0]['wall_s']:.1f} s, shared by {len(m['cases'])} cases")
PY
grep -q '<h2 id="properties">Material properties</h2>' "$work/study/report/index.html"
grep -q '<td>E2D (eV/&Aring;<sup>2</sup>)</td><td>46.188</td>' "$work/study/report/index.html"
grep -q '<td>Poisson ratio &nu;<sub>xy</sub></td><td>0.33333</td>' "$work/study/report/index.html"
echo "report: material-property table present"
# The CG calibrated to model A on the 4x finer lattice (docs/validation/cg-vs-atomistic-fine.md):
# the comparison ran (a verdict, not required), the CG run is the c = 0.25 lattice with the
# calibrated lj adhesion, its approach stage met its criterion, and the run met the paper's.
/usr/bin/python3 - "$work/study" <<'PY'
import json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "manifest.json")))
c = [x for x in m["comparisons"] if x["id"] == "atomistic-vs-cg-calibrated-fine.Afine"]
assert len(c) == 1, [x["id"] for x in m["comparisons"]]
c = c[0]
assert c["required"] is False and c["step"]["status"] == "complete", c["step"]
assert c["verdict"] in ("PASS", "FAIL"), c["verdict"]
s = json.load(open(os.path.join(d, "cases/Afine/coarse/summary.json")))
p = s["parameters"]
assert p["coarsening"] == 0.25 and p["adhesion"] == "lj", p
assert s["lattice"]["particles"] == 7360, s["lattice"]
assert s["approach"]["criterion_met"] and 0 < s["approach"]["ended_at_step"] < s["steps"], s["approach"]
assert s["criterion"]["met"], s["criterion"]
print(f"calibrated fine CG vs model A: {c['verdict']} (not required); CG {s['lattice']['particles']} "
      f"particles, approach to step {s['approach']['ended_at_step']} of {s['steps']}, "
      f"{s['wall_seconds']:.0f} s")
PY
