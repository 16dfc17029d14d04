#!/bin/bash
# `delam study emit-slurm` of a small CG study run through sbatch on a private Slurm: the array of
# 6 cases (coarse, scalar and properties steps), the collect job held until the array ended
# (afterany) and then building the report; every case complete with the same results as a local
# `delam study run` of the same study, byte for byte for every deterministic output.
# Usage: slurm_study_test.sh DELAM SOURCE_DIR WORK_DIR
source "$(dirname "$0")/lib.sh"

cat >"$work/cg.toml" <<EOF2
schema = 1
name = "slurm-cg"
description = "CG, scalar and CG properties on 8 x 8 nm sheets: 3 spacings x 2 particle sizes"
models = ["coarse", "scalar", "properties"]
combine = "cross"
[run]
coarse_integrator = "fast"
[properties]
models = ["coarse"]
$(tiny_scenario)
# 3 spacings x 2 sizes of the second particle: one material (the sheet and the first particle),
# so one properties run that every case shares.
[axes]
"particles[1].center_nm" = { values = [[1.5, 0.0], [2.0, 0.0], [2.5, 0.0]], labels = ["s3", "s35", "s4"] }
"particles[1].diameter_nm" = { values = [1.4, 1.6], labels = ["d14", "d16"] }
# One comparison per case (6): the CG model against the scalar model on the same sheet. (A
# comparison across the particle axes is refused by study check: compare measures both cases on
# the reference case's particles.)
[[comparison]]
name = "cg-vs-scalar"
models = ["coarse", "scalar"]
required = false
reason = "a finding (the scalar model has no in-plane modes), not an agreement test"
EOF2

private_slurm_start "$work/slurm"

# The reference: the same study run here, without Slurm.
"$delam" study run "$work/cg.toml" -o "$work/local" --jobs 2 -q

"$delam" study emit-slurm "$work/cg.toml" -o "$work/jobs" --time 10 --collect-time 5 --mem 1G \
  --threads 1 --partition debug
"$work/jobs/submit.sh" | tee "$work/submit.out"
out="$work/jobs/study"
array=$(cut -f1 "$out/slurm/jobs.tsv")
collect=$(sed -n 's/.*submitted collect as job \([0-9]*\).*/\1/p' "$work/submit.out")
[ -n "$array" ] && [ -n "$collect" ] || fail "submit.sh printed no job ids"
expect_eq "submitted indices" "$(printf '%s\t0,1,2,3,4,5' "$array")" "$(cat "$out/slurm/jobs.tsv")"

# While any array task is unfinished, the collect job waits on its dependency.
saw_dependency=no
while [ -n "$(squeue -h -j "$array" -o '%i' 2>/dev/null)" ]; do
  reason=$(squeue -h -j "$collect" -o '%T %r' 2>/dev/null || true)
  case "$reason" in
    "PENDING Dependency") saw_dependency=yes ;;
    RUNNING* | COMPLETED*) [ -n "$(squeue -h -j "$array" -t pending,running -o %i 2>/dev/null)" ] &&
      fail "collect job $collect is $reason while array $array is unfinished" ;;
  esac
  sleep 1
done
expect_eq "collect job held by its afterany dependency" yes "$saw_dependency"
private_slurm_wait_jobs "$collect" 300

# Every task ran in Slurm (its output names the job) and every case is complete.
for i in 0 1 2 3 4 5; do
  [ -s "$out/slurm/case-${array}_$i.out" ] || fail "no Slurm output for task ${array}_$i"
done
status=$("$delam" study status "$out")
echo "$status"
expect_eq "complete cases" 6 "$(grep -c '^case .*: complete; slurm: ' <<<"$status")"
expect_eq "unfinished indices" "" "$("$delam" study status "$out" --array-indices)"
[ -s "$out/report/index.html" ] || fail "collect built no report"
grep -q '<testcase' "$out-junit.xml" || fail "collect wrote no JUnit test cases"

# The same results as the local run.
/usr/bin/python3 "$src/tests/slurm/compare_studies.py" "$work/local" "$out"
echo "PASS"
