#!/usr/bin/env bash
# The long validations left out of scripts/run-tests.sh (ctest label `long`: the smoke validation
# study end to end, the periodic model-A and open model-B AIREBO runs; about 8 minutes on 2
# cores): install, build, run them.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --test-dir build --output-on-failure -j2 -L long "$@"
