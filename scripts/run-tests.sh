#!/usr/bin/env bash
# The test suite on a fresh Debian 12 machine: install, build, run every ctest label (unit, xval
# against the real lmp, smoke end-to-end runs, slurm through a private Slurm, python) except the
# long validations (label `long`: scripts/run-long-tests.sh), within 25 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --test-dir build --output-on-failure -j2 -LE long "$@"
