#!/usr/bin/env bash
# shellcheck disable=SC2034  # the *_ANCHORS arrays are read through anchor_files' nameref
# The files a new energy term, study model or comparison metric touches, found in the code, and
# a check that docs/adding-a-term.md, docs/adding-a-model.md and docs/adding-a-metric.md name
# exactly those files in their "## Checklist" sections (issue 25).
#
#   scripts/extension-files.sh [term|model|metric]...   list the files (all three by default)
#   scripts/extension-files.sh --check                  exit 1 when a guide and the code disagree
#
# Each file is found by an anchor: a regular expression (git grep -E) for the definition a new
# term, model or metric is added beside (the kTerms row, build_model, the kModels row, score_pair,
# ...), searched in a pathspec wider than the file, so that an anchor that moved to another file
# or no longer exists is noticed. An anchor found in several files is an error (make it more
# precise), except for an anchor with a placeholder name (coarse/include/delam/coarse/terms/
# <term>.hpp: one file per term), which must be found at least once. Kinds: "edit" (changed or
# added) and "read" (a file the guide names to call or copy from, not to change).
#
# On top of the anchors, the registries are grepped for the files that name one of their rows
# individually (a Metric::<id>, an evaluator header of terms/): each must be an anchor's file,
# or the guide would miss a place a new row needs. The registries' other users loop over the
# tables and need no change.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
# git grep: the tracked files only (not a build directory inside the source tree).
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || {
  echo "extension-files: $ROOT is not a git work tree (the anchors are searched with git grep)" >&2
  exit 2
}

# kind~what the guide says is done there~regex~pathspec[~name in the guide, for a placeholder]
TERM_ANCHORS=(
  'edit~the evaluator (new): Params and evaluate()~\bevaluate(_lammps)?\b.*\(~coarse/include/delam/coarse/terms/*.hpp~coarse/include/delam/coarse/terms/<term>.hpp'
  'edit~the kTerms row and the Energies field~inline constexpr std::array<TermInfo~coarse'
  'edit~the parameters in CoarseParams~^struct CoarseParams\b~scenario'
  'edit~reading them in read_coarse~^[A-Za-z][^;]*\bread_coarse\(~scenario'
  'edit~one line per key of the [coarse] block~^\[coarse\] +#~docs'
  'edit~the parameter field in Model~^struct Model\b~coarse'
  'edit~the model kind in the term struct (e.g. Adhesion)~^struct Adhesion\b~coarse'
  'edit~filling it in build_model, the call in evaluate_reference~^[A-Za-z][^;]*\bbuild_model\(~coarse/src'
  'edit~the compute_<term> loop of the reference driver~^[A-Za-z][^;]*\bcompute_adhesion\(~coarse/src'
  'edit~the call in LatticeForces::compute_with~LatticeForces::compute_with~coarse/src'
  'edit~the fix or style in format_model_lmp~^[A-Za-z][^;]*\bformat_model_lmp\(~coarse/src'
  'edit~the parameters in parameters_json (summary.json)~^[A-Za-z][^;]*\bparameters_json\(~coarse/src'
  'edit~the stiffness in max_angular_frequency~^[A-Za-z][^;]*\bmax_angular_frequency\(~coarse/src'
  'edit~the calibrated CG curve in closed form (adhesion-like terms)~^[A-Za-z][^;]*\bcalibrated_cg_adhesion\(~properties/src'
  'edit~the wall in closed form beside the model (adhesion-like terms)~^[A-Za-z][^;]*\blj126_wall\(~properties/src'
  'edit~the row of the model table~^\| term \| energy \| LAMMPS equivalent \|~docs'
  'edit~the evaluator tests (TermsOnBothFields)~TermsOnBothFields~tests'
  'edit~the LAMMPS parity tests~^TEST_P\(CoarseParity,~tests'
  'edit~the scenario keys'"'"' refusals (BadCase rows)~^struct BadCase\b~tests/scenario'
)
# A model's own library and commands are found through an existing model that has both: scalar.
MODEL_ANCHORS=(
  'edit~its library (<model>/, its CMakeLists and sources)~^add_library\(delam_scalar\b~scalar~<model>/'
  'read~run.json, whose model is the run_id~^void write_run_manifest\(~common/include'
  'edit~its delam <model> run command~^void add_scalar_commands\(~cli/*.cpp~cli/<model>_commands.cpp'
  'edit~the declaration of its commands~^void add_scalar_commands\(~cli/*.hpp'
  'edit~the registration of its commands~^ +delam::cli::add_scalar_commands\(~cli'
  'edit~its source in the CLI build~^ +scalar_commands\.cpp~cli/CMakeLists.txt'
  'edit~its library in the build~^add_subdirectory\(scalar\)~CMakeLists.txt'
  'edit~the kModels row~^inline constexpr ModelInfo kModels\[\]~scenario'
  'edit~its steps function and the kStudyModels row~^constexpr StudyModel kStudyModels\[\]~study'
  'edit~its experiments row, for a model with in_properties~^constexpr PropertiesModelRow kPropertiesModels\[\]~properties'
  'edit~its row in the expected registry table~EveryStudyNameAndRunIdRoundTrips~tests'
)
METRIC_ANCHORS=(
  'edit~the enum value and the kMetrics row~kMetrics = \{\{~compare'
  'edit~computing the score (a check function called from score_pair)~^[A-Za-z][^;]*\bscore_pair\(~compare/src'
  'edit~a new per-run quantity in WrinkleMetrics~^struct WrinkleMetrics\b~compare/include'
  'edit~its measurement in measure_wrinkles~^WrinkleMetrics measure_wrinkles\(~compare/src'
  'edit~writing its json_key in metrics_object~^[A-Za-z][^;]*\bmetrics_object\(~compare/src'
  'edit~the rendered metric table~^<!-- metric table: begin -->~docs'
  'edit~its test: analytic fields, value, PASS/FAIL~^const scenario::Scenario& pair_scenario\(~tests/compare'
  'read~the analytic height fields of the test~^using HeightFn\b~tests/compare'
)

# Errors are collected in a file: anchor_files runs in a command substitution (a subshell).
ERRORS=$(mktemp)
trap 'rm -f "$ERRORS"' EXIT
error() { echo "extension-files: $*" | tee -a "$ERRORS" >&2; }

# Prints "KIND FILE WHAT" for every anchor of the array named $1.
anchor_files() {
  local -n anchors=$1
  local entry kind what regex spec shown files n
  for entry in "${anchors[@]}"; do
    IFS='~' read -r kind what regex spec shown <<<"$entry"
    files=$(git grep -lE "$regex" -- "$spec" || true)
    n=$(printf '%s' "$files" | grep -c . || true)
    if [[ -n $shown ]]; then
      if ((n == 0)); then error "$1: no file in $spec has \"$regex\" ($what)"; continue; fi
      files=$shown
    elif ((n != 1)); then
      error "$1: \"$regex\" ($what) is in $n files under $spec, expected one: ${files//$'\n'/ }"
      continue
    fi
    echo "$kind $files $what"
  done
}

# The repository paths a guide's "## Checklist" section names in backticks (a path split over
# two lines is joined); paths relative to something else (terms/external.hpp) are left out.
guide_files() {
  # shellcheck disable=SC2016  # the backticks are markdown's, not a command substitution
  awk '/^## Checklist/ {p = 1; next} /^## / {p = 0} p' "$1" | tr '\n' ' ' | sed -E 's#/ +#/#g' |
    grep -oE '`[^` ]+`' | tr -d '`' | while read -r p; do
      top=${p%%/*}
      if [[ $p == CMakeLists.txt || ($p == */* && (-d $top || $top == \<*\>)) ]]; then echo "$p"; fi
    done | sort -u
}

# Files outside the registry, its docs and tests that name one of its rows individually.
row_users() {
  case $1 in
    metric) git grep -lE '\bMetric::[a-z][a-z_]*\b' -- ':!*.md' ':!tests' ':!scripts/extension-files.sh' |
      grep -v metric_table.hpp || true ;;
    term) git grep -lE '#include "delam/coarse/terms/' -- ':!*.md' ':!tests' ':!scripts/extension-files.sh' \
      ':!coarse/include/delam/coarse/terms' || true ;;
    model) ;;  # its rows are named by strings ("coarse", "A") that other code uses too: no grep
  esac
}

check_kind() {
  local kind=$1 guide=$2 anchors=$3
  local listed named
  listed=$(anchor_files "$anchors")
  if [[ $mode == list ]]; then
    echo "== a new $kind ($guide)"
    while read -r k f w; do printf '  %-4s %-52s %s\n' "$k" "$f" "$w"; done <<<"$listed"
    return
  fi
  named=$(guide_files "$guide")
  local files
  files=$(printf '%s\n' "$listed" | cut -d' ' -f2 | sort -u)
  # (if, not &&: a loop ending in a false test would return false and end the script, set -e)
  while read -r f; do
    if [[ -n $f ]] && ! grep -qxF "$f" <<<"$files"; then
      error "$guide names $f, which is no file a new $kind touches (a stale path, or an anchor missing in this script)"
    fi
  done <<<"$named"
  while read -r f; do
    if [[ -n $f ]] && ! grep -qxF "$f" <<<"$named"; then
      error "$guide does not name $f ($(grep " $f " <<<"$listed" | cut -d' ' -f3-))"
    fi
  done <<<"$files"
  while read -r f; do
    if [[ -n $f ]] && ! grep -qxF "$f" <<<"$files"; then
      error "$f names a $kind of the registry individually but is not among the files a new $kind touches"
    fi
  done <<<"$(row_users "$kind")"
}

mode=list
kinds=()
for a in "$@"; do
  case $a in
    --check) mode=check ;;
    term | model | metric) kinds+=("$a") ;;
    *) echo "usage: $0 [--check] [term|model|metric]..." >&2; exit 2 ;;
  esac
done
((${#kinds[@]})) || kinds=(term model metric)
for k in "${kinds[@]}"; do
  case $k in
    term) check_kind term docs/adding-a-term.md TERM_ANCHORS ;;
    model) check_kind model docs/adding-a-model.md MODEL_ANCHORS ;;
    metric) check_kind metric docs/adding-a-metric.md METRIC_ANCHORS ;;
  esac
done
[[ -s $ERRORS ]] && exit 1
[[ $mode == check ]] && echo "extension-files: the guides name exactly the files a new row touches (${kinds[*]})"
exit 0
