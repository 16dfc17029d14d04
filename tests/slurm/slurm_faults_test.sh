#!/bin/bash
# Faults: of a 4-case study submitted with --time 1 (a minute), the two fast cases complete, one
# slow case is ended by Slurm at its time limit and the other by scancel while it runs. The
# manifest says both failed (not `running`) with the signal in the reason; `delam study status`
# shows TIMEOUT and CANCELLED and `--array-indices` lists exactly those two; a resubmission
# (emit-slurm with a longer --time for the same study directory, then its submit.sh) runs only
# those two, which then complete, and the finished cases are not run again.
# Usage: slurm_faults_test.sh DELAM SOURCE_DIR WORK_DIR
source "$(dirname "$0")/lib.sh"

scenario_toml 8.0 >"$work/fast.toml"
# Slow: a sheet whose CG run takes minutes here (longer than the 60-90 s after which Slurm
# enforces a one-minute limit: slurmctld checks limits every 30 s).
scenario_toml "${SLOW_SHEET_NM:-40.0}" >"$work/slow.toml"
cat >"$work/faults.toml" <<EOF2
schema = 1
name = "slurm-faults"
description = "two CG cases of seconds, two of minutes"
models = ["coarse"]
[run]
coarse_integrator = "damped"
[[group]]
name = "fast"
scenario = "fast.toml"
[group.axes]
sheet.layers = [1, 2]
[[group]]
name = "slow"
scenario = "slow.toml"
[group.axes]
sheet.layers = [1, 2]
EOF2
"$delam" study check "$work/faults.toml"

private_slurm_start "$work/slurm"
"$delam" study emit-slurm "$work/faults.toml" -o "$work/jobs" --time 1 --collect-time 5
out="$work/jobs/study"
"$work/jobs/submit.sh" | tee "$work/submit.out"
array=$(cut -f1 "$out/slurm/jobs.tsv")
collect=$(sed -n 's/.*submitted collect as job \([0-9]*\).*/\1/p' "$work/submit.out")
names=($(/usr/bin/python3 -c 'import json,sys; print(" ".join(c["name"] for c in json.load(open(sys.argv[1]))["cases"]))' "$out/manifest.json"))
expect_eq "case order" "fast-l1 fast-l2 slow-l1 slow-l2" "${names[*]}"

# scancel task 3 once it runs (and has started its CG run); task 2 meets its time limit.
for _ in $(seq 600); do
  [ "$(slurm_state "${array}_3")" = RUNNING ] && [ -d "$out/cases/slow-l2/coarse.partial" ] && break
  sleep 0.5
done
expect_eq "task 3 running" RUNNING "$(slurm_state "${array}_3")"
scancel "${array}_3"
# Slurm's own word on each task, taken while it still knows them (MinJobAge after the end).
s2="" s3=""
for _ in $(seq 400); do
  st=$(slurm_state "${array}_2"); [ -n "$st" ] && s2=$st
  st=$(slurm_state "${array}_3"); [ -n "$st" ] && s3=$st
  case "$s2" in PENDING | RUNNING | COMPLETING | "") sleep 1; continue ;; esac
  break
done
expect_eq "task 2 ended by its time limit" TIMEOUT "$s2"
expect_eq "task 3 ended by scancel" CANCELLED "$s3"
private_slurm_wait_jobs "$collect" 300

status=$("$delam" study status "$out")
echo "$status"
# Completed tasks: COMPLETED while squeue knows them, ENDED (nothing to tell) afterwards.
grep -Eq "^case fast-l1: complete; slurm: (COMPLETED|ENDED) \(job ${array}_0\)$" <<<"$status" ||
  fail "status of fast-l1"
grep -q "^case slow-l1: failed; slurm: TIMEOUT (job ${array}_2)$" <<<"$status" ||
  fail "status does not say slow-l1 timed out"
grep -q "^case slow-l2: failed; slurm: CANCELLED (job ${array}_3)$" <<<"$status" ||
  fail "status does not say slow-l2 was cancelled"
expect_eq "unfinished indices" "2,3" "$("$delam" study status "$out" --array-indices)"
/usr/bin/python3 - "$out/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for c in m["cases"]:
    if not c["name"].startswith("slow"):
        continue
    run = next(s for s in c["steps"] if s["kind"] == "run")
    assert run["status"] == "failed", (c["name"], run)
    assert "ended with the study by SIGTERM" in run["reason"], run["reason"]
    others = [s["status"] for s in c["steps"] if s is not run]
    assert all(s == "skipped" for s in others), (c["name"], others)
    print(f"{c['name']}: run failed: {run['reason']}")
PY
# What the finished cases hold now, to see that the resubmission leaves them alone.
before=$(cd "$out/cases" && find fast-l1 fast-l2 -path '*/logs' -prune -o -type f -printf '%p %T@ %s\n' | sort)
fast_steps_before=$(/usr/bin/python3 -c 'import json,sys; print(json.dumps([c["steps"] for c in json.load(open(sys.argv[1]))["cases"][:2]]))' "$out/manifest.json")

"$delam" study emit-slurm "$work/faults.toml" -o "$work/jobs2" --time 20 --collect-time 5 \
  --study-dir "$out"
"$work/jobs2/submit.sh" | tee "$work/submit2.out"
expect_eq "resubmitted indices" 2,3 "$(sed -n 2p "$out/slurm/jobs.tsv" | cut -f2)"
private_slurm_wait_jobs "$(submitted_jobs "$out" "$work/submit2.out")" 900
expect_eq "unfinished indices after resubmission" "" "$("$delam" study status "$out" --array-indices)"
after=$(cd "$out/cases" && find fast-l1 fast-l2 -path '*/logs' -prune -o -type f -printf '%p %T@ %s\n' | sort)
expect_eq "files of the finished cases (path mtime size)" "$before" "$after"
fast_steps_after=$(/usr/bin/python3 -c 'import json,sys; print(json.dumps([c["steps"] for c in json.load(open(sys.argv[1]))["cases"][:2]]))' "$out/manifest.json")
expect_eq "manifest entries of the finished cases" "$fast_steps_before" "$fast_steps_after"
"$delam" study status "$out"
echo "PASS"
