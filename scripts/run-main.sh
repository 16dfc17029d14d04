#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what delam needs, build it, and run
# `delam validate`: the smoke validation study (inputs/studies/smoke-validation.toml: the reduced
# two-particle scenario with the CG model natively and as its LAMMPS deck, AIREBO graphene on
# model A open and periodic and on model B open, their comparisons) and its HTML report. Prints
# the report's path; exits non-zero when a required comparison does not pass. Any arguments go to
# `delam validate` (e.g. inputs/studies/atomistic-bc-smoke.toml -o runs/bc --junit bc.xml).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
# LAMMPS runs on 2 MPI ranks; OpenMPI refuses root unless told (CI containers run as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
exec ./build/bin/delam validate "$@"
