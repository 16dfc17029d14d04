#!/usr/bin/env bash
# The medium rung of the two-particle boundary-condition scenario (issue 11 section 3;
# docs/validation/medium-rung.md), outside ctest: three models, open and periodic, compared.
#
#   model A   AIREBO graphene on the LJ wall                       } inputs/studies/
#   coarse    the CG with the paper's parameters (constant force)   } atomistic-bc-medium.toml
#   cg-A      the CG calibrated to model A (`delam calibrate --to A`: k_stretch, k_bend, lj
#             adhesion), run from the exported LAMMPS deck with the approach stage of
#             inputs/studies/cg-lj-approach.lmp (without it the lj sheet floats at 22 A), with two
#             approach drives: the paper's CG force (cgA-*) and model A's press_force per area
#             (cgApress-*)
#
# usage: scripts/medium-rung.sh [OUT] [PHASE ...]
#   OUT     default runs/medium-rung (the study directory; the calibrated CG goes to OUT/cg-A)
#   PHASE   study | cg-A | compare | report | summary; default: all, in this order.
#           `study` resumes (--resume) a study directory that already has a manifest.
# Environment: DELAM (default build/bin/delam; copy it elsewhere if you rebuild while this runs:
# a study whose binary is relinked under it fails its next step), NP (default 1: the two model-A
# runs run at the same time on 1 rank each, measured faster on this loaded 2-core machine than
# one after the other on 2 ranks), JOBS (default 2), BOUNDARIES (default "open periodic": the
# boundaries the cg-A and compare phases run; the study phase always runs both).
# Every step runs under nice; OUT.load.txt logs each stage with the time and load average.
# Measured wall time (docs/validation/medium-rung.md): 43 and 47 min for the two concurrent model-A runs on
# this 2-core machine under load 7-11 (3.4-3.6e4 atom-steps/s per rank; ~5 min each on an idle
# core), 1-6 min per CG run.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/runs/medium-rung}"
shift || true
phases=("$@")
[ ${#phases[@]} -gt 0 ] || phases=(study cg-A compare report summary)
delam="${DELAM:-$here/build/bin/delam}"
np="${NP:-1}"
jobs="${JOBS:-2}"
boundaries="${BOUNDARIES:-open periodic}"   # the cg-A and compare phases run these
study="$here/inputs/studies/atomistic-bc-medium.toml"
approach="$here/inputs/studies/cg-lj-approach.lmp"
[ -x "$delam" ] || { echo "medium-rung: $delam not built" >&2; exit 1; }
if [ "$(id -u)" -eq 0 ]; then  # Open MPI refuses to run as root without these
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
cga="$out/cg-A"
note() { echo "[$(date -u +%H:%M:%S) UTC, load $(cut -d' ' -f1-3 /proc/loadavg)] $*" | tee -a "$out.load.txt"; }

for phase in "${phases[@]}"; do
  case "$phase" in
  study)
    # Model A and the paper's CG, open and periodic, with their measures and comparisons.
    resume=()
    [ -f "$out/manifest.json" ] && resume=(--resume)
    note "study: start"
    nice "$delam" study run "$study" -o "$out" --jobs "$jobs" --cores 2 --np "$np" --threads 1 "${resume[@]}"
    note "study: done"
    ;;
  cg-A)
    # The CG calibrated to model A, per boundary: calibrate the study's own case scenario (so
    # the geometry is the study's, byte for byte), export the deck, add the approach stage, run.
    [ -f "$out/cases/open/scenario.toml" ] || { echo "medium-rung: run the study phase first" >&2; exit 1; }
    mkdir -p "$cga"
    if [ ! -f "$cga/properties/properties.json" ]; then
      note "cg-A: properties (coarse, A)"
      nice "$delam" properties "$out/cases/open/scenario.toml" -o "$cga/properties" --models coarse,A
    fi
    for bc in $boundaries; do
      [ -f "$cga/$bc.toml" ] ||
        nice "$delam" calibrate "$out/cases/$bc/scenario.toml" --to A \
          --properties "$cga/properties/properties.json" -o "$cga/$bc.toml"
      # calibrate now writes the deck's own approach stage (approach_force, docs/model.md); this
      # rung's two drives come from approach.lmp below, as measured: keep the file without it.
      sed -i '/^approach_force = /d' "$cga/$bc.toml"
      # Two approach drives (inputs/studies/cg-lj-approach.lmp), both reported:
      #   cgA-*      0.001 eV/A per CG particle, the paper's CG adhesion force;
      #   cgApress-* 0.008543 eV/A per CG particle = model A's press_force (0.001 eV/A per C atom)
      #              per area: N_C = 8.543 C atoms per CG particle (docs/model.md "lj adhesion").
      for variant in "cgA 0.001" "cgApress 0.008543"; do
        set -- $variant
        run="$cga/$1-$bc"   # the run's name is its label in compare's outputs
        if [ ! -f "$run/final.dump" ]; then
          [ -d "$run" ] && mv "$run" "$run.incomplete.$(date +%s)"  # never delete: keep it aside
          "$delam" coarse export-lammps "$cga/$bc.toml" -o "$run" > /dev/null
          cp "$approach" "$run/approach.lmp"
          sed -i 's/^include         model.lmp$/include         model.lmp\ninclude         approach.lmp/' \
            "$run/in.coarse.lmp"
          grep -q '^include         approach.lmp$' "$run/in.coarse.lmp" ||
            { echo "medium-rung: could not add the approach stage to $run/in.coarse.lmp" >&2; exit 1; }
          note "$1 $bc: LAMMPS start (approach_force $2 eV/A)"
          start=$(date +%s)
          (cd "$run" && nice lmp -in in.coarse.lmp -var approach_force "$2" -log log.lammps -nocite > lammps.out)
          note "$1 $bc: LAMMPS done, $(( $(date +%s) - start )) s wall; $(grep -E '^delam-(approach done|criterion (met|NOT))' "$run/lammps.out" | tr '\n' ';')"
        fi
        [ -d "$cga/measure-$1-$bc" ] || nice "$delam" measure "$run" -o "$cga/measure-$1-$bc" -q
      done
    done
    ;;
  compare)
    # The three models in one comparison per boundary (model A the reference), and the
    # open-minus-periodic difference of the calibrated CG (the study has it for A and coarse).
    # A run of another scenario file is measured on the reference's scenario (--scenario): the
    # calibrated files differ from the study's only in [coarse].
    mkdir -p "$cga/compare"
    for bc in $boundaries; do
      dir="$cga/compare/A-vs-coarse-vs-cgA-$bc"
      [ -d "$dir" ] || nice "$delam" compare "$out/cases/$bc/A" "$out/cases/$bc/coarse" "$cga/cgA-$bc" "$cga/cgApress-$bc" \
        --scenario "$out/cases/$bc/scenario.toml" -o "$dir" -q || true   # exit 2 = FAIL: a finding
    done
    for v in cgA cgApress; do
      dir="$cga/compare/open-vs-periodic-$v"
      [ -d "$cga/$v-open" ] && [ -d "$cga/$v-periodic" ] || continue  # BOUNDARIES left one out
      [ -d "$dir" ] || nice "$delam" compare "$cga/$v-open" "$cga/$v-periodic" \
        --scenario "$cga/open.toml" -o "$dir" -q || true
    done
    ;;
  report)
    nice "$delam" report "$out"
    ;;
  summary)
    /usr/bin/python3 "$here/scripts/medium_rung_summary.py" "$out"
    ;;
  *)
    echo "medium-rung: unknown phase $phase (study | cg-A | compare | report | summary)" >&2
    exit 2
    ;;
  esac
done
