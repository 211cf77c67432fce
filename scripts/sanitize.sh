#!/usr/bin/env bash
# The sanitizer tree (issue 16): clang, -fsanitize=address,undefined with
# -fno-sanitize-recover=all, of the kernel, TetViz::FiltersMesh, TetViz::IO,
# TetViz::FiltersContour and TetViz::FiltersSplit only
# (-DTETVIZ_READERS_ONLY=ON), into build-asan; the same tree holds the
# libFuzzer harnesses (-DTETVIZ_FUZZ=ON: scripts/fuzz.sh runs them).
# Runs its ctest: every kernel test, the VTK-layer tests of the readers, of
# tetrahedralization, of the interval-tree contour and of the split
# (vtk.Harness.*, vtk.DatasetReader*.*, vtk.Tetrahedralize*.*,
# vtk.IntervalTreeContour*.*, vtk.TetraSplit.*) and the fuzz corpus replays
# (fuzz.replay.*). Any sanitizer report fails the
# run (halt_on_error, LeakSanitizer on). VTK and the system libraries are not
# instrumented: their own accesses are not checked, allocations and the
# libc interceptors are. Suppressions (none needed so far) would go to
# scripts/sanitizers/*.supp.
# Usage: scripts/sanitize.sh [ctest -R regex]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_ASAN_BUILD:-$ROOT/build-asan}"
JOBS="${TETVIZ_JOBS:-2}"
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -fsanitize=fuzzer-no-link: coverage for the fuzz harnesses built in the same
# tree (the other binaries get the sanitizer runtime's no-op hooks).
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$SAN -fsanitize=fuzzer-no-link -fno-omit-frame-pointer" \
  -DCMAKE_C_FLAGS="$SAN -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" \
  -DTETVIZ_READERS_ONLY=ON -DTETVIZ_FUZZ=ON -DTETVIZ_BUILD_BENCH=OFF -DBUILD_TESTING=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j "$JOBS"
cd "$BUILD"
SUPP="$ROOT/scripts/sanitizers"
# fast_unwind_on_malloc=0: VTK is built without frame pointers; the leak
# suppressions need the full allocation stack
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:fast_unwind_on_malloc=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${SUPP:+:suppressions=$SUPP/ubsan.supp}"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp"
# split_tables.regenerate rewrites a generated source: not a sanitizer matter.
# The real-data tables of refinement/decimation and the two random-mesh
# tests that take over a minute each under ASan here (69-185 s) are left to
# the normal build unless TETVIZ_SANITIZE_FULL=1.
EXCLUDE='split_tables.regenerate'
if [ "${TETVIZ_SANITIZE_FULL:-0}" != 1 ]; then
  EXCLUDE="$EXCLUDE|kernel.Refinement.*Table|kernel.Decimation.*Table|kernel.DecimationOverlap.BoundaryNeverFoldsOverItselfAcrossNarrowSlots|kernel.TetSplit.VolumeAndIntervalsOnRandomTets"
fi
ctest -j "$JOBS" --output-on-failure --timeout 900 ${1:+-R "$1"} -E "$EXCLUDE"
