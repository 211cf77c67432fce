#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang into build-fuzz (kernel only, no
# VTK: -DTETVIZ_KERNEL_ONLY=ON -DTETVIZ_FUZZ=ON) and runs each for a bounded
# time over a copy of its committed corpus. Crash inputs land in
# build-fuzz/crashes/<harness>/: add them to Testing/Fuzz/corpus/<harness>/
# so that ctest fuzz.replay.<harness> keeps them as regression tests.
# Usage: scripts/fuzz.sh [seconds per harness, default 60]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_FUZZ_BUILD:-$ROOT/build-fuzz}"
SECONDS_PER="${1:-60}"
JOBS="${TETVIZ_JOBS:-2}"
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETVIZ_KERNEL_ONLY=ON -DTETVIZ_FUZZ=ON \
  -DBUILD_TESTING=OFF -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" "${LAUNCHER[@]}"
status=0
for src in "$ROOT"/Testing/Fuzz/fuzz_*.cpp; do
  h="$(basename "$src" .cpp)"; h="${h#fuzz_}"
  cmake --build "$BUILD" --target "tetviz_fuzz_$h" -j "$JOBS"
  work="$BUILD/corpus/$h"; crashes="$BUILD/crashes/$h"
  mkdir -p "$work" "$crashes"
  cp -n "$ROOT/Testing/Fuzz/corpus/$h/"* "$work/" 2>/dev/null || true
  echo "== fuzzing $h for ${SECONDS_PER}s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$BUILD/bin/tetviz_fuzz_$h" -max_total_time="$SECONDS_PER" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 "$work" 2>&1 | tee "$BUILD/fuzz_$h.log" | tail -25; then
    status=1
  fi
  if ls "$crashes"/* >/dev/null 2>&1; then echo "crash inputs of $h: $(ls "$crashes")"; status=1; fi
done
exit $status
