#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what delam needs, build it, and run the
# built-in default (the coarse-grained two-particle scenario). Prints where it wrote its results.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
# Default: the built-in two-particle scenario with the fast integrator (the damped protocol's
# state, sooner); any arguments replace that (e.g. inputs/two-particles.toml --integrator damped).
if [ $# -eq 0 ]; then set -- --integrator fast; fi
./build/bin/delam coarse run "$@"
