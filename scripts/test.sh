#!/usr/bin/env bash
# The whole test suite: install what is needed, configure, build, and run
# ctest under a private Xvfb display. Real-data tests read ../shared/data or
# $TETVIZ_DATA (skipped with a message when absent; required when CI=true).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_BUILD:-$ROOT/build}"
bash "$ROOT/scripts/install-deps.sh"
bash "$ROOT/scripts/build.sh"
# The ParaView plugin's tree (build-paraview/, scripts/build-paraview.sh):
# built after the main tree, its pvbatch tests run after the main tests.
# TETVIZ_NO_PARAVIEW=1 skips it.
PV_BUILD="${TETVIZ_PV_BUILD:-$ROOT/build-paraview}"
if [ "${TETVIZ_NO_PARAVIEW:-0}" != 1 ]; then
  TETVIZ_PV_BUILD="$PV_BUILD" bash "$ROOT/scripts/build-paraview.sh" -DTETVIZ_MAIN_BUILD="$BUILD"
fi
cd "$BUILD"
rc=0
bash "$ROOT/scripts/xvfb.sh" ctest --output-on-failure -j "${TETVIZ_TEST_JOBS:-2}" --timeout 900 || rc=$?
if [ "${TETVIZ_NO_PARAVIEW:-0}" != 1 ]; then
  cd "$PV_BUILD"
  # one test at a time: the -np 2 tests use both cores
  bash "$ROOT/scripts/xvfb.sh" ctest --output-on-failure -j 1 --timeout 900 || rc=$?
fi
# The sanitizer and fuzz stages (issue 16), after the main tests: the
# ASan+UBSan tree of the kernel, every VTK module and the CLI
# (scripts/sanitize.sh: kernel, VTK-layer, CLI and C++ example tests by the
# rule written there, fuzz corpus replays; the Python pass only with
# TETVIZ_SANITIZE_PYTHON=1), then
# every libFuzzer harness for TETVIZ_FUZZ_SECONDS (default 20) each
# (scripts/fuzz.sh). Any sanitizer report, or a committed crash input that
# crashes again, fails the run; a new crash input found by the time-bounded
# fuzzing is reported and kept in build-asan/crashes/ (see scripts/fuzz.sh).
# TETVIZ_NO_SANITIZE=1 skips both (CI runs them).
if [ "${TETVIZ_NO_SANITIZE:-0}" != 1 ]; then
  t0=$(date +%s)
  bash "$ROOT/scripts/sanitize.sh" || rc=$?
  t1=$(date +%s)
  TETVIZ_FUZZ_FINDINGS_FATAL=0 bash "$ROOT/scripts/fuzz.sh" "${TETVIZ_FUZZ_SECONDS:-20}" || rc=$?
  t2=$(date +%s)
  echo "sanitizer stage: $((t1 - t0)) s (build + ctest), fuzz stage: $((t2 - t1)) s"
fi
# ThreadSanitizer over the parallel (TBB) kernels (issue 16): oneTBB built
# with TBB_SANITIZE=thread, the kernel and its tests with -fsanitize=thread
# (build-tsan), the tests of the parallel kernels only (scripts/tsan.sh
# --parallel). Any report fails the run. From a cold cache it took 416 CPU
# seconds here (docs/RELIABILITY.md). TETVIZ_NO_TSAN=1 skips it, and so does
# TETVIZ_NO_SANITIZE=1 (which keeps the CI time of before the sanitizers).
if [ "${TETVIZ_NO_TSAN:-0}" != 1 ] && [ "${TETVIZ_NO_SANITIZE:-0}" != 1 ]; then
  t3=$(date +%s)
  bash "$ROOT/scripts/tsan.sh" --parallel || rc=$?
  echo "tsan stage: $(($(date +%s) - t3)) s (oneTBB, build + ctest)"
fi
exit $rc
