#!/bin/bash
# `delam study emit-slurm` refuses every value that cannot go into a batch script (issue 23
# section 4) as a usage error: exit status 2, one line `delam: error: KEY = VALUE: why`, no
# output directory; an output directory with spaces and quotes gives scripts bash parses, with no
# unquoted path in an #SBATCH line.
# Usage: emit_slurm_cli_test.sh DELAM STUDY WORK_DIR
set -uo pipefail
delam=$1 study=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
refused() {  # EXPECTED_PREFIX ARGS...
  local want=$1
  shift
  local out="$work/out"
  "$delam" study emit-slurm "$study" -o "$out" "$@" 2>"$work/err" >/dev/null
  local rc=$? lines
  lines=$(wc -l <"$work/err")
  if [ "$rc" != 2 ] || [ "$lines" != 1 ] || ! grep -qF -- "delam: error: $want" "$work/err" ||
    [ -e "$out" ]; then
    echo "FAIL: emit-slurm $*: exit $rc, $lines line(s): $(cat "$work/err"); output exists: $([ -e "$out" ] && echo yes || echo no)"
    failures=$((failures + 1))
  fi
  rm -rf "$out"
}
refused "--time = banana: not a Slurm time limit" --time banana
refused '--time = "": not a Slurm time limit' --time ""
refused "--collect-time = 1:2:3:4: not a Slurm time limit" --collect-time 1:2:3:4
refused "--threads = 100000: must be 1 to 1024" --threads 100000
refused "--np = 0: must be 1 to 65536" --np 0
refused '--partition = a\n#SBATCH --uid=0: use only letters' --partition $'a\n#SBATCH --uid=0'
refused '--partition = "": empty' --partition ""
refused "--account = grp 1: use only letters" --account "grp 1"
refused "--qos = \$(id): use only letters" --qos '$(id)'
refused "--module = x; cmd: a module name has only letters" --module 'x; cmd'
refused "--mem = 4GB: not a Slurm memory size" --mem 4GB
refused "--time-for = A=10: study tiny-cg runs no model A" --time-for A=10
refused "--time-for = coarse: expected MODEL=TIME" --time-for coarse
refused '--lmp = lmp\nreboot: a path with a newline' --lmp $'lmp\nreboot'
refused "--env-file = $work/none.sh: not a readable file" --env-file "$work/none.sh"

# A directory with a space and a quote: accepted, every script parses, no path in #SBATCH lines.
odd="$work/my jobs 'x'"
if ! "$delam" study emit-slurm "$study" -o "$odd" --partition short --time 1-00:00 \
  --module lammps/2023 --env-file "$study" >/dev/null; then
  echo "FAIL: emit-slurm -o \"$odd\" refused"
  failures=$((failures + 1))
else
  for f in run-cases.sbatch collect.sbatch submit.sh; do
    bash -n "$odd/$f" || { echo "FAIL: $f does not parse"; failures=$((failures + 1)); }
    if grep '^#SBATCH' "$odd/$f" | grep -q "my jobs"; then
      echo "FAIL: $f has the path in an #SBATCH line"
      failures=$((failures + 1))
    fi
  done
  grep -qF -- "--output=\"\$out/slurm/case-%A_%a.out\"" "$odd/submit.sh" ||
    { echo "FAIL: submit.sh does not set the task output quoted"; failures=$((failures + 1)); }
  grep -qF "out='$work/my jobs '\\''x'\\''/study'" "$odd/submit.sh" ||
    { echo "FAIL: the study directory is not one quoted bash word"; failures=$((failures + 1)); }
  grep -qx "module load 'lammps/2023' || .*" "$odd/run-cases.sbatch" ||
    { echo "FAIL: no quoted module load"; failures=$((failures + 1)); }
fi
[ "$failures" = 0 ] && echo "PASS" || { echo "$failures failure(s)"; exit 1; }
