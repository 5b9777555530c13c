#!/usr/bin/env bash
# The README's second command (and what CI runs): install dependencies, build, and run the whole
# test suite in Release (two at a time, one thread each unless a test sets more), then the fast
# tests again under AddressSanitizer + UBSan (the same way), then a bounded libFuzzer run of the
# case-file parser, then the LAMMPS plugin's tests.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each phase's wall time, printed as it ends and summed up at the end (CI must stay under 20 min).
timings=()
phase() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  timings+=("$(printf '%5d s  %s' $((SECONDS - start)) "$name")")
  echo "== $name: $((SECONDS - start)) s"
}
phase "setup" scripts/setup.sh
phase "format" scripts/check_format.sh
phase "release build" scripts/build.sh release
phase "vectorised" scripts/check_vectorised.sh
# One ctest for all of them (two at a time, one thread unless a test sets more): the longest
# runs start first (COST), and no phase ends with one test running alone.
phase "release tests" ctest --preset release-ci
phase "asan build" scripts/build.sh asan
phase "asan tests" env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --preset asan
phase "fuzz" scripts/fuzz.sh 20
# pair_style tamp in Debian's LAMMPS (docs/lammps.md): the plugin against tamp's own curves.
phase "lammps sdk" scripts/lammps_sdk.sh
phase "lammps build" scripts/build.sh lammps
phase "lammps tests" ctest --preset lammps
echo "== phases:"
printf '%s\n' "${timings[@]}"
echo "== total: $SECONDS s"
