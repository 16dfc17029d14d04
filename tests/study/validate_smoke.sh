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
/usr/bin/python3 "$src/tests/study/check_report.py" "$work/study/report" "$work/report.png"
