#!/usr/bin/env bash
# No compiler warning says that an `#pragma omp simd` loop was left scalar: a short circuit (&&)
# or a select of combined comparisons in its body is control flow, and GCC 12 then compiles the
# whole loop one contact at a time, silently (So et al.'s second batched pass ran so for days,
# docs/performance.md). This compiles the batch kernels as the release build does and counts the
# loops GCC vectorised for AVX-512 (the `avx512f` clones, the only code with 64-byte vectors)
# against the count they have now. Fewer fail, with the loops GCC did not vectorise; more pass
# (then raise the count here). Needs the release build's compile_commands.json; other compilers
# than Debian 12's GCC 12 vectorise differently and are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A expected=(
  [src/engine/normal_batch.cpp]=16
  [src/engine/pair_batch.cpp]=10
)
commands=build/release/compile_commands.json
[ -f "$commands" ] || { echo "check_vectorised: no $commands (build the release preset first)" >&2; exit 1; }
command_of() { # the release build's command for source $1, writing no object
  python3 - "$commands" "$PWD/$1" <<'PY'
import json, shlex, sys
for entry in json.load(open(sys.argv[1])):
    if entry["file"] == sys.argv[2]:
        words = shlex.split(entry["command"])
        at = words.index("-o")
        words[at + 1] = "/dev/null"
        print(shlex.join(words))
        break
PY
}
failed=0
for source in "${!expected[@]}"; do
  command=$(command_of "$source")
  [ -n "$command" ] || { echo "check_vectorised: $source is not in $commands" >&2; exit 1; }
  compiler=$(cut -d' ' -f1 <<< "$command")
  if ! "$compiler" --version | head -1 | grep -Eq '^(c\+\+|g\+\+) \(Debian 12\.'; then
    echo "check_vectorised: $($compiler --version | head -1): not Debian's GCC 12, skipped"
    exit 0
  fi
  report=$(cd build/release && eval "$command -fopt-info-vec-all" 2>&1)
  count=$(grep -c "loop vectorized using 64 byte vectors" <<< "$report" || true)
  if [ "$count" -lt "${expected[$source]}" ]; then
    echo "check_vectorised: $source: $count loops vectorised for AVX-512, ${expected[$source]} expected;" \
      "the loops GCC did not vectorise (in some clone):" >&2
    grep "couldn't vectorize loop" <<< "$report" | sort -u >&2
    failed=1
  else
    echo "check_vectorised: $source: $count loops vectorised for AVX-512 (${expected[$source]} expected)"
  fi
done
exit "$failed"
