#!/usr/bin/env bash
# The sanitizer tree (issue 16): clang, -fsanitize=address,undefined with
# -fno-sanitize-recover=all, of everything the main tree builds but the
# benchmarks: the kernel, every VTK module (Filters/*, Rendering/Volume), the
# `tetviz` CLI, the Python package and the examples, into build-asan; the same
# tree holds the libFuzzer harnesses (-DTETVIZ_FUZZ=ON: scripts/fuzz.sh runs
# them). (-DTETVIZ_READERS_ONLY=ON, the readers-only tree of sessions 7-8, is
# still there for a quick tree of the readers alone.)
# Runs its ctest, under a private Xvfb (scripts/xvfb.sh; Mesa is not
# instrumented), in three passes:
#  1. every test but the Python ones and GL: kernel, VTK-layer (vtk.*), CLI
#     (cli.*, the Python drivers run the instrumented `tetviz`), C++
#     examples, fuzz corpus replays (fuzz.replay.*); full allocation stacks;
#  1b. GL, the CLI rendering tests, the VolumeRender example and the two
#     on-screen window tests, with the fast unwinder (see SLOWUNWIND below)
#     and Mesa's driver preloaded (see DRI);
#  2. (with TETVIZ_SANITIZE_PYTHON=1 or TETVIZ_SANITIZE_FULL=1 only: the
#     wrapping is then built instrumented too) the Python tests (python.*,
#     example.python.*): /usr/bin/python3 is not
#     instrumented, so clang's shared ASan runtime (which holds UBSan's too) is
#     LD_PRELOADed and LeakSanitizer is off for that pass (the interpreter's
#     own allocations at exit would be reported); ASan and UBSan stay on in the
#     instrumented TetViz modules.
# Every process writes its sanitizer reports to build-asan/sanitizer-logs/
# (log_path): a report fails the run even when it comes from a child process
# whose exit code a test driver interprets (the CLI tests), and the reports
# are printed at the end. halt_on_error, LeakSanitizer on (pass 1). VTK,
# Mesa and the system libraries are not instrumented: their own accesses are
# not checked, allocations and the libc interceptors are. Suppressions: only
# third-party frames, each with a comment, in scripts/sanitizers/*.supp.
# Which tests (the rule; TETVIZ_SANITIZE_FULL=1 runs them all):
#  - left out: generators that rewrite committed files (split_tables.regenerate,
#    data.regenerate: not a sanitizer matter);
#  - left out: the slowest kernel tests under ASan (the real-data
#    refinement/decimation tables, two random-mesh tests: 69-203 s each);
#  - left out: the VTK-layer and CLI tests on real data that repeat a
#    synthetic or embedded-data test of the same code path (the lists
#    below, REPEATS); they run in the normal tree;
#  - left out: VTK-layer tests that took over 5 minutes under ASan here
#    (SLOW, with their times; the same filters run in the other tests of
#    their file);
# everything else of the VTK layers, the CLI and Python runs.
# Usage: scripts/sanitize.sh [ctest -R regex]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_ASAN_BUILD:-$ROOT/build-asan}"
JOBS="${TETVIZ_JOBS:-2}"
# The Python pass (and the instrumented Python wrapping it needs, the longest
# part of the build) only with TETVIZ_SANITIZE_PYTHON=1 or TETVIZ_SANITIZE_FULL=1:
# CI's stage is the kernel, every VTK layer, the CLI and the fuzz corpus
# (session 9: the Python pass, 12 tests, 0 reports, run by hand).
PYPASS=0
if [ "${TETVIZ_SANITIZE_PYTHON:-0}" = 1 ] || [ "${TETVIZ_SANITIZE_FULL:-0}" = 1 ]; then PYPASS=1; fi
WRAP_PYTHON=OFF
[ "$PYPASS" = 1 ] && WRAP_PYTHON=ON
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
  -DTETVIZ_READERS_ONLY=OFF -DTETVIZ_WRAP_PYTHON="$WRAP_PYTHON" -DTETVIZ_FUZZ=ON -DTETVIZ_BUILD_BENCH=OFF -DBUILD_TESTING=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j "$JOBS"
cd "$BUILD"
SUPP="$ROOT/scripts/sanitizers"
LOGS="$BUILD/sanitizer-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
ASAN_COMMON="halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:log_path=$LOGS/asan"
# fast_unwind_on_malloc=0: VTK is built without frame pointers; the leak
# suppressions need the full allocation stack. Not for the CLI rendering
# tests and the Python pass (GL, PY below): there Mesa's llvmpipe JIT
# registers its code's unwind tables, libgcc allocates while holding its FDE
# lock and ASan's slow unwinder inside that malloc takes the same lock: a
# deadlock (session 9: vtk.VolumeRendering.InWindow* hung in
# _Unwind_Find_FDE); they use the fast (frame-pointer) unwinder. The vtk.*
# rendering tests ran clean with full stacks and stay in pass 1.
SLOWUNWIND="fast_unwind_on_malloc=0"
FASTUNWIND="fast_unwind_on_malloc=1"
GL='^cli\.(render|multires)\.|^example\.cxx\.VolumeRender$|^vtk\.VolumeRendering\.InWindow(RespectsOpaqueGeometry|CameraInsideIsNotBlack)$'
# GL also preloads Mesa's DRI driver (swrast_dri.so: llvmpipe): Mesa's loader
# dlcloses it before exit, and the driver's own allocations that only its
# static data still point to then look leaked, in frames LeakSanitizer can no
# longer name ("<unknown module>": session 9 left the two on-screen window
# tests out for 112 bytes of that). Preloaded, the driver stays mapped to the
# end, its data stay reachable, and a leak in TetViz or VTK is still reported
# (session 10: both window tests pass with 0 reports this way, and with
# GALLIUM_DRIVER=softpipe and full stacks too).
DRI="$(ls /usr/lib/"$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)"/dri/swrast_dri.so 2>/dev/null || true)"

export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$SUPP/ubsan.supp:log_path=$LOGS/ubsan"
# print_suppressions=0: the "Suppressions used" table (TetGen's leak, see
# lsan.supp) is not a report and would otherwise land in the logs
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
# Read by Testing/CLI/test_limits.py: RLIMIT_AS cannot be set under ASan (its
# shadow memory reserves terabytes of address space); that test then bounds
# the child with ASan's hard_rss_limit_mb instead.
export TETVIZ_SANITIZER=1

EXCLUDE='^split_tables\.regenerate$|^data\.regenerate$'
if [ "${TETVIZ_SANITIZE_FULL:-0}" != 1 ]; then
  EXCLUDE="$EXCLUDE|kernel.Refinement.*Table|kernel.Decimation.*Table|kernel.DecimationOverlap.BoundaryNeverFoldsOverItselfAcrossNarrowSlots|kernel.TetSplit.VolumeAndIntervalsOnRandomTets"
  # REPEATS: real-data tests whose code path a synthetic/embedded one covers:
  # the visibility sort of Bucky/Blunt Fin/Post (vtk.VisibilitySort.* sorts
  # Kuhn grids and Delaunay meshes through the same filter and mapper), the
  # volume rendering of Blunt Fin/Bucky/Post against the reference renderer
  # (the analytic dataset and the embedded C60 go through the same mapper
  # and comparison), the isosurface+volume pictures of Bucky/Blunt Fin
  # (EmbeddedC60 runs the same path)
  REPEATS='^vtk\.VisibilitySortRealData\.|^vtk\.VolumeRendering\.(BluntFin|BuckyBall|Post)MatchesReference$|^vtk\.IsosurfaceVolume\.(BuckyBall|BluntFin)$'
  EXCLUDE="$EXCLUDE|$REPEATS"
  # SLOW (session 9, 2 jobs at load 8-10): IsosurfaceVolume.EmbeddedC60
  # 643 s (the C60 isosurface+volume pictures; OnTheFlySplitEquals... and
  # DiscontinuousTransferFunctionObject keep the path), .VertexColorsWithC1Splitting
  # 339 s (the C1 splitting: kernel.DiscontinuousTransferFunction.* run sanitized)
  SLOW='^vtk\.IsosurfaceVolume\.(EmbeddedC60|VertexColorsWithC1Splitting)$'
  EXCLUDE="$EXCLUDE|$SLOW"
  # LIMITS: the resource-limit CLI tests (cli.limits.*: a 4 GiB memory bound
  # and budgets; 4 min 37 s under ASan, cli.limits.budget alone 264 s) test
  # what the limits do, not memory safety; they run in the normal tree (and
  # ran clean sanitized by hand in session 9: 6 passed, 0 reports)
  EXCLUDE="$EXCLUDE|^cli\.limits\."
fi
PY='^(python|example\.python)\.'
rc=0
# the tests that match the regex $1 and the pattern $2 (not excluded), as one
# exact-name regex; empty if none
pick_tests() {
  local names
  mapfile -t names < <(ctest -N ${1:+-R "$1"} -E "$EXCLUDE" | sed -n 's/^ *Test *#[0-9]*: *//p' | grep -E "$2" || true)
  [ "${#names[@]}" -gt 0 ] && { local IFS='|'; echo "^(${names[*]})\$"; }
  return 0
}
# pass 1: no Python, no rendering; full allocation stacks, leaks on
ASAN_OPTIONS="$ASAN_COMMON:$SLOWUNWIND:detect_leaks=1" bash "$ROOT/scripts/xvfb.sh" \
  ctest -j "$JOBS" --output-on-failure --timeout 900 ${1:+-R "$1"} -E "$EXCLUDE|$PY|$GL" || rc=$?
# pass 1b: the tests that render (fast unwinder), leaks on
sel="$(pick_tests "${1:-}" "$GL")"
if [ -n "$sel" ]; then
  ASAN_OPTIONS="$ASAN_COMMON:$FASTUNWIND:detect_leaks=1" bash "$ROOT/scripts/xvfb.sh" \
    env ${DRI:+LD_PRELOAD="$DRI"} ctest -j "$JOBS" --output-on-failure --timeout 900 -R "$sel" -E "$PY" || rc=$?
fi
# pass 2: the Python tests, the runtime preloaded, leaks off
sel=""
[ "$PYPASS" = 1 ] && sel="$(pick_tests "${1:-}" "$PY")"
if [ -n "$sel" ]; then
  RT="$(clang -print-file-name=libclang_rt.asan-x86_64.so)"
  ASAN_OPTIONS="$ASAN_COMMON:$FASTUNWIND:detect_leaks=0" bash "$ROOT/scripts/xvfb.sh" \
    env LD_PRELOAD="$RT" ctest -j "$JOBS" --output-on-failure --timeout 900 -R "$sel" || rc=$?
fi
# a report: "ERROR: AddressSanitizer/LeakSanitizer ...", "runtime error:"
# (UBSan), or a SUMMARY line; anything else in the logs is printed as a note
mapfile -t reports < <(grep -lE 'ERROR: |runtime error:|^SUMMARY: ' "$LOGS"/* 2>/dev/null || true)
for f in "$LOGS"/*; do
  [ -e "$f" ] || continue
  # a here-string, not a pipe: under pipefail an early grep -q exit can fail printf (SIGPIPE)
  if ! grep -qxF "$f" <<< "$(printf '%s\n' "${reports[@]}")"; then echo "sanitize.sh: note, $f (not a report):"; cat "$f"; fi
done
if [ "${#reports[@]}" -gt 0 ]; then
  echo "sanitize.sh: ${#reports[@]} sanitizer report(s) in $LOGS:" >&2
  for f in "${reports[@]}"; do echo "== $f" >&2; head -80 "$f" >&2; done
  rc=1
else
  echo "sanitize.sh: no sanitizer report"
fi
exit $rc
