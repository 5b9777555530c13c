#!/usr/bin/env bash
# The README's first command: install dependencies, build tamp in Release, run the default example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
./build/release/tamp run examples/die_compaction.toml --force
./build/release/tamp plot out/die_compaction
