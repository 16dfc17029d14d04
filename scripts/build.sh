#!/usr/bin/env bash
# Configure and build delam (Release, warnings on) into ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDELAM_BUILD_TESTS=ON -DDELAM_BUILD_BENCH=ON
cmake --build build -j"$(nproc)"
