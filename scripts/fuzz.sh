#!/usr/bin/env bash
# Fuzzes the case-file parser with libFuzzer for a bounded time (default 60 s), starting from the
# corpus kept in fuzz/corpus. New interesting inputs go to build/fuzz/corpus-new, not the repo;
# a crash leaves its input in build/fuzz/ and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz -j "$(nproc)"
mkdir -p build/fuzz/corpus-new
ASAN_OPTIONS=detect_leaks=1 build/fuzz/fuzz/case_file_fuzzer build/fuzz/corpus-new fuzz/corpus \
  -dict=fuzz/toml.dict -max_total_time="$seconds" -max_len=4096 -timeout=10 \
  -artifact_prefix=build/fuzz/ -print_final_stats=1 2>&1 | tail -15
