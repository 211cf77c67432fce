#!/usr/bin/env bash
# ASan + UBSan build of the kernel (no VTK) and its tests, plus the fuzz
# corpus replay, into build-asan. Any sanitizer report fails the run
# (halt_on_error / -fno-sanitize-recover).
# Usage: scripts/sanitize.sh [ctest -R regex]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_ASAN_BUILD:-$ROOT/build-asan}"
JOBS="${TETVIZ_JOBS:-2}"
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETVIZ_KERNEL_ONLY=ON \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" "${LAUNCHER[@]}"
cmake --build "$BUILD" -j "$JOBS" --target tetviz_kernel_tests tetviz_fuzz_replay_mesh_intake
cd "$BUILD"
ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest -j "$JOBS" --output-on-failure ${1:+-R "$1"} -E 'split_tables.regenerate'
