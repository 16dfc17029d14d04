#!/bin/bash
# An atomistic case through Slurm: `emit-slurm --np 2` asks for 2 tasks; inside the allocation
# the array task runs LAMMPS (AIREBO graphene on an LJ wall, 240 atoms, a few hundred steps) with
# as many MPI ranks as the allocation has ($SLURM_NTASKS, through Open MPI's mpirun, which reads
# the allocation). LAMMPS' log says 2 procs, and the final state is byte for byte that of a local
# `delam study run --np 2` of the same study; the same script submitted with --ntasks=1 runs
# LAMMPS on 1 rank.
# Usage: slurm_atomistic_test.sh DELAM SOURCE_DIR WORK_DIR
source "$(dirname "$0")/lib.sh"
command -v lmp >/dev/null || fail "lmp not found: install with scripts/install-deps.sh"
if [ "$(id -u)" = 0 ]; then
  # Open MPI refuses root without both (sbatch passes the environment to the tasks).
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
cat >"$work/atomistic.toml" <<EOF2
schema = 1
name = "slurm-atomistic"
description = "model A, 240 atoms: LAMMPS on the ranks of the Slurm allocation"
models = ["A"]
scenario = "$src/inputs/atomistic-A-tiny.toml"
EOF2

private_slurm_start "$work/slurm"
"$delam" study run "$work/atomistic.toml" -o "$work/local" --np 2 -q
"$delam" study emit-slurm "$work/atomistic.toml" -o "$work/jobs" --np 2 --time 10 --collect-time 5
grep -q '^#SBATCH --ntasks=2$' "$work/jobs/run-cases.sbatch" || fail "no --ntasks=2 in the array"
"$work/jobs/submit.sh" | tee "$work/submit.out"
out="$work/jobs/study"
array=$(cut -f1 "$out/slurm/jobs.tsv")
private_slurm_wait_jobs "$(submitted_jobs "$out" "$work/submit.out")" 600
"$delam" study status "$out"
expect_eq "unfinished indices" "" "$("$delam" study status "$out" --array-indices)"

log=$(find "$out/cases" -name log.lammps | head -n 1)
[ -n "$log" ] || fail "no LAMMPS log in the study"
grep -q '^Loop time of .* on 2 procs' "$log" || fail "LAMMPS did not run on 2 ranks: $(grep -m1 '^Loop time' "$log")"
# The rank count comes from the allocation, not from the emitted number: the same script
# submitted with sbatch --ntasks=1 (overriding its #SBATCH --ntasks=2) runs LAMMPS on 1 rank.
"$delam" study emit-slurm "$work/atomistic.toml" -o "$work/jobs1" --np 2 --time 10
"$delam" study run "$work/atomistic.toml" -o "$work/jobs1/study" --plan-only -q
one=$(sbatch --parsable --array=0 --ntasks=1 --output="$work/jobs1/task-%A_%a.out" \
  "$work/jobs1/run-cases.sbatch")
private_slurm_wait_jobs "${one%%;*}" 600
log1=$(find "$work/jobs1/study/cases" -name log.lammps | head -n 1)
[ -n "$log1" ] || fail "the --ntasks=1 task ran no LAMMPS: $(cat "$work"/jobs1/task-*.out)"
grep -q '^Loop time of .* on 1 procs' "$log1" || fail "--ntasks=1: $(grep -m1 '^Loop time' "$log1")"
grep -q ' on 2 procs' "$log1" && fail "--ntasks=1 still ran LAMMPS on 2 ranks"
echo "sbatch --ntasks=1: LAMMPS on 1 proc"
procs=$(grep -c '^Loop time of .* on 2 procs' "$log")
echo "LAMMPS: $procs run(s) on 2 procs in $log"
# The same final state as the local 2-rank run.
rel=${log#"$out/"}
dir=$(dirname "$rel")
for f in $(cd "$work/local/$dir" && ls *.data *.dump 2>/dev/null); do
  cmp "$work/local/$dir/$f" "$out/$dir/$f" || fail "$dir/$f differs from the local run"
  echo "identical: $dir/$f"
done
[ -n "$(cd "$work/local/$dir" && ls *.data *.dump 2>/dev/null)" ] || fail "no LAMMPS outputs in $dir"
echo "PASS"
