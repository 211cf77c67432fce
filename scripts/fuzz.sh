#!/usr/bin/env bash
# Runs every libFuzzer harness (Testing/Fuzz/fuzz_*.cpp: the kernel's mesh
# intake and one per reader format) for a bounded time over a copy of its
# committed corpus. The harnesses are built in the sanitizer tree of
# scripts/sanitize.sh (clang, -fsanitize=fuzzer,address,undefined,
# build-asan; configured here when it is not there yet). Crash inputs land in
# build-asan/crashes/<harness>/: add them to Testing/Fuzz/corpus/<harness>/
# (as crash-*) so that ctest fuzz.replay.<harness> keeps them as regression
# tests. Prints one summary line per harness (seconds, executions, new
# corpus entries, crash inputs) and fails when any harness found one, or
# when a harness fails without a crash input (it could not run).
# TETVIZ_FUZZ_FINDINGS_FATAL=0 (what scripts/test.sh, i.e. CI, sets): a new
# crash input found by this exploratory run is reported (the input, the
# stack in build-asan/fuzz_<harness>.log) but does not fail the run; the
# inputs already committed are replayed by ctest under the sanitizers, and
# those do fail it. VTK's own readers (legacy .vtk above all) still crash on
# inputs no check here rules out: a time-bounded random search finds a new
# one in some runs and not in others, and CI must not pass or fail by luck.
# Usage: scripts/fuzz.sh [seconds per harness, default 60] [harness ...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_ASAN_BUILD:-$ROOT/build-asan}"
SECONDS_PER="${1:-60}"
shift || true
JOBS="${TETVIZ_JOBS:-2}"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  TETVIZ_ASAN_BUILD="$BUILD" bash "$ROOT/scripts/sanitize.sh" 'fuzz\.replay'
fi
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  for src in "$ROOT"/Testing/Fuzz/fuzz_*.cpp; do h="$(basename "$src" .cpp)"; harnesses+=("${h#fuzz_}"); done
fi
targets=(); for h in "${harnesses[@]}"; do targets+=("tetviz_fuzz_$h"); done
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}"
status=0
summary=()
findings=()
for h in "${harnesses[@]}"; do
  work="$BUILD/corpus/$h"; crashes="$BUILD/crashes/$h"
  rm -rf "$work"; mkdir -p "$work" "$crashes"
  cp "$ROOT/Testing/Fuzz/corpus/$h/"* "$work/"
  before=$(ls "$work" | wc -l)
  echo "== fuzzing $h for ${SECONDS_PER}s"
  log="$BUILD/fuzz_$h.log"
  rc=0
  ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:fast_unwind_on_malloc=0" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    LSAN_OPTIONS="suppressions=$ROOT/scripts/sanitizers/lsan.supp" \
    "$BUILD/bin/tetviz_fuzz_$h" -max_total_time="$SECONDS_PER" -timeout=20 -rss_limit_mb=2048 \
    -artifact_prefix="$crashes/" -print_final_stats=1 "$work" >"$log" 2>&1 || rc=$?
  tail -n 12 "$log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  found=$(ls "$crashes" | wc -l)
  summary+=("$h: ${SECONDS_PER}s, ${execs:-?} executions, $(( $(ls "$work" | wc -l) - before )) new corpus inputs, $found crash inputs, exit $rc")
  if [ "$found" != 0 ]; then
    echo "crash inputs of $h: $(ls "$crashes")"
    if [ "${TETVIZ_FUZZ_FINDINGS_FATAL:-1}" != 0 ]; then
      status=1
    else
      echo "NEW FINDING of $h (reported, not fatal here): fix it and add the input to Testing/Fuzz/corpus/$h/," \
        "or keep it in Testing/Fuzz/open/"
      findings+=("$h")
    fi
  elif [ "$rc" != 0 ]; then
    echo "$h failed (exit $rc) without a crash input"; status=1
  fi
done
printf '%s\n' "== fuzz summary" "${summary[@]}"
if [ ${#findings[@]} -gt 0 ]; then
  echo "new findings (not fatal): ${findings[*]}"
fi
exit $status
