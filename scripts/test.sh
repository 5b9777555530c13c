#!/usr/bin/env bash
# The README's second command (and what CI runs): install dependencies, build, and run the whole
# test suite in Release (the examples' and seeds' whole runs two at a time, one thread each), then
# the fast tests again under AddressSanitizer + UBSan, then a bounded libFuzzer run of the
# case-file parser, then the LAMMPS plugin's tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/check_format.sh
scripts/build.sh release
ctest --preset release-threaded
ctest --preset release-whole-runs
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan
scripts/fuzz.sh 20
# pair_style tamp in Debian's LAMMPS (docs/lammps.md): the plugin against tamp's own curves.
scripts/lammps_sdk.sh
scripts/build.sh lammps
ctest --preset lammps
