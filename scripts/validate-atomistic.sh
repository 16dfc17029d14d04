#!/usr/bin/env bash
# Long atomistic validation (outside the ctest suite): the reduced scenarios with the paper's
# default protocol, run to their stop criteria, and the contacted fraction away from the
# particles measured from each final.dump independently of the deck's own number.
#
# usage: scripts/validate-atomistic.sh [BUILD_DIR] [OUT_DIR] [NP]
#   defaults: build, out/validate-atomistic, 2 ranks. Every LAMMPS job runs under nice.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-$here/out/validate-atomistic}"
np="${3:-2}"
delam="$build/bin/delam"
[ -x "$delam" ] || { echo "validate-atomistic: $delam not built" >&2; exit 1; }
if [ "$(id -u)" -eq 0 ]; then  # Open MPI refuses to run as root without these
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mkdir -p "$out"
for name in A-open A-periodic B-open; do
  run="$out/$name"
  rm -rf "$run"
  "$delam" atomistic generate "$here/inputs/atomistic-$name-default.toml" -o "$run" > /dev/null
  start=$(date +%s)
  nice "$delam" atomistic run "$run" --np "$np" -q
  echo "$name: $(( $(date +%s) - start )) s wall on $np ranks"
  /usr/bin/python3 - "$run" <<'PY'
import json, sys
import numpy as np
run = sys.argv[1]
setup = json.load(open(f"{run}/setup.json"))
lines = open(f"{run}/final.dump").read().split("\n")
n = int(lines[3])
rows = np.array([[float(v) for v in l.split()[:5]] for l in lines[9:9 + n]])
x, y, z = rows[:, 2], rows[:, 3], rows[:, 4]
crit = setup["contact_criterion"]
away = np.ones(n, bool)
for s in setup["spheres"]:
    cx, cy = s["center_A"][:2]
    away &= np.hypot(x - cx, y - cy) > crit["particle_clearance_radii"] * s["radius_A"]
za = z[away]
print(f"  measured from final.dump: {np.mean(za < crit['contact_distance_A']):.4f} of {away.sum()} atoms away from "
      f"the particles below z = {crit['contact_distance_A']} A; heights 5/50/95 %: "
      f"{np.percentile(za, 5):.3f} / {np.percentile(za, 50):.3f} / {np.percentile(za, 95):.3f} A; highest atom {z.max():.2f} A")
summary = json.load(open(f"{run}/summary.json"))
print(f"  contact reached: {summary['contact']['reached']} at step {summary['contact']['step']}; relaxation met: "
      f"{summary['relax']['met']} at step {summary['relax']['step']}")
PY
done
