#!/usr/bin/env bash
# The test suite on a fresh Debian 12 machine: install, build, run every ctest label
# (unit, xval against the real lmp, smoke end-to-end runs).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
