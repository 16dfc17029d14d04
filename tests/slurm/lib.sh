# Shared by the `slurm` tests: arguments DELAM SOURCE_DIR WORK_DIR, a fresh WORK_DIR, a private
# Slurm (tests/support/private_slurm.sh) stopped on exit, and assertions that say what differed.
set -euo pipefail
delam=$1
src=$2
work=$3
case "$work" in
  */slurm-tests/*) ;;
  *) echo "refusing WORK_DIR $work (expected a .../slurm-tests/NAME build directory)" >&2; exit 1 ;;
esac
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=../support/private_slurm.sh
source "$src/tests/support/private_slurm.sh"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# On any failure: what Slurm and the tasks said, then the daemons are stopped (private_slurm's
# EXIT trap, chained here).
on_exit() {
  local rc=$?
  if [ "$rc" != 0 ]; then
    echo "---- test failed (exit $rc); squeue:" >&2
    squeue -t all 2>&1 | head -n 20 >&2 || true
    for f in "$work"/*/study/slurm/*.out "$work"/study/slurm/*.out; do
      [ -f "$f" ] && { echo "==== $f" >&2; tail -n 15 "$f" >&2; }
    done
    private_slurm_logs
  fi
  private_slurm_stop
  exit "$rc"
}
trap on_exit EXIT

expect_eq() {  # WHAT EXPECTED ACTUAL
  [ "$2" = "$3" ] || fail "$1: expected '$2', got '$3'"
}

# The jobs recorded by submit.sh (array jobs) plus the collect job it printed.
submitted_jobs() {  # STUDY_DIR SUBMIT_OUTPUT
  { cut -f1 "$1/slurm/jobs.tsv" 2>/dev/null; sed -n 's/.*submitted collect as job \([0-9]*\).*/\1/p' "$2"; } |
    paste -sd, -
}

# The state Slurm reports for a job (or array task JOB_INDEX), "" once it is forgotten.
slurm_state() {
  squeue -h -t all -r -j "${1%%_*}" -o '%i %T' 2>/dev/null | awk -v id="$1" '$1 == id {print $2}'
}

# A CG scenario of an L x L nm open sheet (default 8: seconds per run) with two 1.6 nm particles
# and the scalar model's section, as a scenario file.
scenario_toml() {
  local size=${1:-8.0}
  cat <<TOML
schema = 1
name = "tiny"
[sheet]
size_nm = [$size, $size]
boundary = "open"
[[particles]]
center_nm = [-1.5, 0.0]
diameter_nm = 1.6
[[particles]]
center_nm = [1.5, 0.0]
diameter_nm = 1.6
[coarse]
edge_band_nm = 1.5
[scalar]
z_star_nm = 0.5
tension = 125.0
bending = 0.00390625
TOML
}

# The same as a study's inline [scenario] table.
tiny_scenario() {
  scenario_toml "$@" | sed 's/^\[\[/[[scenario./; t; s/^\[/[scenario./; t; 1s/^/[scenario]\n/'
}
