#!/bin/bash
# Faults: of a 4-case study submitted with --time 1 (a minute), the two CG cases complete, one
# atomistic case is ended by Slurm at its time limit and the other by scancel while it runs. The
# manifest says both failed (not `running`) with the signal in the reason; `delam study status`
# shows TIMEOUT and CANCELLED and `--array-indices` lists exactly those two; a resubmission
# (emit-slurm with a longer --time for the same study directory, then its submit.sh) runs only
# those two, which then complete, and the finished cases are not run again.
# A case that outlives its limit for certain on any machine: in the first submission LAMMPS is
# started through slow-lmp, which waits 10 minutes before it runs the real lmp (`lmp -h`, the
# version query, passes straight through). Slurm enforces a one-minute limit 60-90 s after the
# start (slurmctld checks limits every 30 s). The resubmission runs the real lmp (240 atoms,
# seconds).
# Usage: slurm_faults_test.sh DELAM SOURCE_DIR WORK_DIR
source "$(dirname "$0")/lib.sh"
command -v lmp >/dev/null || fail "lmp not found: install with scripts/install-deps.sh"

scenario_toml 8.0 >"$work/fast.toml"
cat >"$work/slow-lmp" <<'EOF2'
#!/bin/bash
[ "${1:-}" = -h ] && exec lmp -h
sleep 600
exec lmp "$@"
EOF2
chmod +x "$work/slow-lmp"
cat >"$work/faults.toml" <<EOF2
schema = 1
name = "slurm-faults"
description = "two CG cases and two atomistic cases (model A, 240 atoms)"
[run]
coarse_integrator = "fast"
[[group]]
name = "cg"
scenario = "fast.toml"
models = ["coarse"]
[group.axes]
sheet.layers = [1, 2]
[[group]]
name = "md"
scenario = "$src/inputs/atomistic-A-tiny.toml"
models = ["A"]
[group.axes]
"particles[0].diameter_nm" = { values = [0.40, 0.42], labels = ["p40", "p42"] }
EOF2
"$delam" study check "$work/faults.toml"

private_slurm_start "$work/slurm"
"$delam" study emit-slurm "$work/faults.toml" -o "$work/jobs" --time 1 --collect-time 5 \
  --lmp "$work/slow-lmp"
out="$work/jobs/study"
"$work/jobs/submit.sh" | tee "$work/submit.out"
array=$(cut -f1 "$out/slurm/jobs.tsv")
collect=$(sed -n 's/.*submitted collect as job \([0-9]*\).*/\1/p' "$work/submit.out")
names=($(/usr/bin/python3 -c 'import json,sys; print(" ".join(c["name"] for c in json.load(open(sys.argv[1]))["cases"]))' "$out/manifest.json"))
expect_eq "case order" "cg-layers1 cg-layers2 md-p40 md-p42" "${names[*]}"

step_status() {  # CASE KIND: the manifest's status of that case's step
  /usr/bin/python3 -c 'import json,sys
m = json.load(open(sys.argv[1]))
print(next((s["status"] for c in m["cases"] if c["name"] == sys.argv[2] for s in c["steps"] if s["kind"] == sys.argv[3]), ""))' "$out/manifest.json" "$1" "$2"
}
# scancel task 3 once its LAMMPS run has started; task 2 meets its time limit.
for _ in $(seq 600); do
  [ "$(slurm_state "${array}_3")" = RUNNING ] && [ "$(step_status md-p42 run)" = running ] && break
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
grep -Eq "^case cg-layers1: complete; slurm: (COMPLETED|ENDED) \(job ${array}_0\)$" <<<"$status" ||
  fail "status of cg-layers1"
grep -q "^case md-p40: failed; slurm: TIMEOUT (job ${array}_2)$" <<<"$status" ||
  fail "status does not say md-p40 timed out"
grep -q "^case md-p42: failed; slurm: CANCELLED (job ${array}_3)$" <<<"$status" ||
  fail "status does not say md-p42 was cancelled"
expect_eq "unfinished indices" "2,3" "$("$delam" study status "$out" --array-indices)"
/usr/bin/python3 - "$out/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for c in m["cases"]:
    if not c["name"].startswith("md"):
        continue
    run = next(s for s in c["steps"] if s["kind"] == "run")
    assert run["status"] == "failed", (c["name"], run)
    assert "ended with the study by SIGTERM" in run["reason"], run["reason"]
    states = [s["status"] for s in c["steps"]]
    # Steps before the run completed, those after it were not started (pending: a resume or
    # resubmission runs them): nothing left running.
    k = states.index("failed")
    assert all(s == "complete" for s in states[:k]), (c["name"], states)
    assert states[k + 1:] and all(s == "pending" for s in states[k + 1:]), (c["name"], states)
    assert c["status"] == "failed", c
    print(f"{c['name']}: run failed: {run['reason']}")
PY
# What the finished cases hold now, to see that the resubmission leaves them alone.
before=$(cd "$out/cases" && find cg-layers1 cg-layers2 -path '*/logs' -prune -o -type f -printf '%p %T@ %s\n' | sort)
fast_steps_before=$(/usr/bin/python3 -c 'import json,sys; print(json.dumps([c["steps"] for c in json.load(open(sys.argv[1]))["cases"][:2]]))' "$out/manifest.json")

"$delam" study emit-slurm "$work/faults.toml" -o "$work/jobs2" --time 20 --collect-time 5 \
  --study-dir "$out" --lmp lmp
"$work/jobs2/submit.sh" | tee "$work/submit2.out"
expect_eq "resubmitted indices" 2,3 "$(sed -n 2p "$out/slurm/jobs.tsv" | cut -f2)"
private_slurm_wait_jobs "$(submitted_jobs "$out" "$work/submit2.out")" 900
expect_eq "unfinished indices after resubmission" "" "$("$delam" study status "$out" --array-indices)"
after=$(cd "$out/cases" && find cg-layers1 cg-layers2 -path '*/logs' -prune -o -type f -printf '%p %T@ %s\n' | sort)
expect_eq "files of the finished cases (path mtime size)" "$before" "$after"
fast_steps_after=$(/usr/bin/python3 -c 'import json,sys; print(json.dumps([c["steps"] for c in json.load(open(sys.argv[1]))["cases"][:2]]))' "$out/manifest.json")
expect_eq "manifest entries of the finished cases" "$fast_steps_before" "$fast_steps_after"
"$delam" study status "$out"
echo "PASS"
