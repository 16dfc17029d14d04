#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what delam needs, build it, run the built-in
# default (the coarse-grained two-particle scenario, 40 x 40 nm) to the damped protocol's state
# with the fast integrator, and measure it (height field, profiles, wrinkle metrics, stress,
# figures). Prints where it wrote its results. Any arguments replace the default run and go to
# `delam coarse run` (e.g. inputs/two-particles.toml --integrator damped -o out/d); no measure then.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
if [ $# -gt 0 ]; then
  exec ./build/bin/delam coarse run "$@"
fi
out="runs/two-particles-$(date +%Y%m%d-%H%M%S)"
./build/bin/delam coarse run --integrator fast -o "$out"
# The default state is a suspended tent that touches the substrate nowhere: heights are taken
# from the level where the coarse sheet rests on the substrate (the wall cutoff, 1 A).
./build/bin/delam measure "$out" -o "$out-measure" --z-conformed 1.0
echo "main job done: coarse run in $out/, its height field, metrics and figures in $out-measure/"
