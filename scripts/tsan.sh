#!/usr/bin/env bash
# ThreadSanitizer over the kernel's parallel (TBB) code (issue 16): the
# kernel and its tests only (-DTETVIZ_KERNEL_ONLY=ON), clang
# -fsanitize=thread, into build-tsan; runs the kernel tests (default: all;
# a ctest -R regex narrows them) with TBB_NUM_THREADS unset (all cores).
# Debian's libtbb is not instrumented: its task scheduler's synchronization
# is invisible to TSan, and scripts/sanitizers/tsan.supp holds the
# suppressions this needs (see docs/RELIABILITY.md for what was found).
# Not part of scripts/test.sh (it does not fit CI's time next to ASan).
# Usage: scripts/tsan.sh [ctest -R regex]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_TSAN_BUILD:-$ROOT/build-tsan}"
JOBS="${TETVIZ_JOBS:-2}"
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_C_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  -DTETVIZ_KERNEL_ONLY=ON -DBUILD_TESTING=ON "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target tetviz_kernel_tests tetviz_fuzz_replay_mesh_intake
cd "$BUILD"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/scripts/sanitizers/tsan.supp"
# The real-data tables of refinement/decimation (minutes each even without a
# sanitizer) are left out unless TETVIZ_TSAN_FULL=1.
EXCLUDE='split_tables.regenerate'
if [ "${TETVIZ_TSAN_FULL:-0}" != 1 ]; then
  EXCLUDE="$EXCLUDE|kernel.Refinement.*Table|kernel.Decimation.*Table|kernel.DecimationOverlap.BoundaryNeverFoldsOverItselfAcrossNarrowSlots"
fi
ctest -j "$JOBS" --output-on-failure --timeout 1800 ${1:+-R "$1"} -E "$EXCLUDE"
