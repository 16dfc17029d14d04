#!/bin/bash
# Concurrency: 8 array tasks of one study start together (the private node declares 8 CPUs on
# this 2-core machine, so that Slurm runs them all at once) and finish within moments of each
# other, every one merging its case into the one manifest.json many times (at its start, at each
# step's start, pid and end, at its finish). No update may be lost: afterwards every case is
# complete in the manifest, and every task's invocation is recorded and finished.
# Usage: slurm_race_test.sh DELAM SOURCE_DIR WORK_DIR
source "$(dirname "$0")/lib.sh"

cat >"$work/race.toml" <<EOF2
schema = 1
name = "slurm-race"
description = "8 identical-cost CG cases that finish together"
models = ["coarse"]
[run]
coarse_integrator = "fast"
$(tiny_scenario)
[axes]
"particles[1].diameter_nm" = { values = [1.50, 1.52, 1.54, 1.56, 1.58, 1.60, 1.62, 1.64], labels = ["d0", "d1", "d2", "d3", "d4", "d5", "d6", "d7"] }
EOF2

PRIVATE_SLURM_CPUS=8 private_slurm_start "$work/slurm"
"$delam" study emit-slurm "$work/race.toml" -o "$work/jobs" --time 10 --collect-time 5
"$work/jobs/submit.sh" | tee "$work/submit.out"
out="$work/jobs/study"
array=$(cut -f1 "$out/slurm/jobs.tsv")
collect=$(sed -n 's/.*submitted collect as job \([0-9]*\).*/\1/p' "$work/submit.out")
# All 8 at once: seen running together at least once.
most=0
while [ -n "$(squeue -h -j "$array" -o %i 2>/dev/null)" ]; do
  r=$(squeue -h -r -j "$array" -t running -o %i 2>/dev/null | wc -l)
  [ "$r" -gt "$most" ] && most=$r
  sleep 0.2
done
echo "at most $most array tasks ran at once"
[ "$most" -ge 4 ] || fail "only $most tasks ran at once: no race"
private_slurm_wait_jobs "$collect" 300

/usr/bin/python3 - "$out/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
bad = [f"{c['name']}: {c['status']} ({', '.join(s['id'] + ' ' + s['status'] for s in c['steps'])})"
       for c in m["cases"] if c["status"] != "complete"]
inv = m["invocations"]
tasks = [i for i in inv if "--case" in i["command_line"]]
unfinished = [i for i in tasks if "finished" not in i]
cases = sorted(i["command_line"][i["command_line"].index("--case") + 1] for i in tasks)
print(f"{len(m['cases'])} cases, {len(inv)} invocations ({len(tasks)} array tasks)")
errors = bad + [f"{len(tasks)} array-task invocations recorded, expected 8"] * (len(tasks) != 8)
errors += [f"invocation of pid {i['pid']} never recorded as finished" for i in unfinished]
errors += [f"cases of the recorded tasks {cases}, expected each of d0..d7 once"] * (
    cases != [f"d{k}" for k in range(8)])
for e in errors:
    print("LOST UPDATE:", e)
sys.exit(1 if errors else 0)
PY
expect_eq "unfinished indices" "" "$("$delam" study status "$out" --array-indices)"
echo "PASS"
