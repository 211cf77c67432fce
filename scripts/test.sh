#!/usr/bin/env bash
# The whole test suite: install what is needed, configure, build, and run
# ctest under a private Xvfb display. Real-data tests read ../shared/data or
# $TETVIZ_DATA (skipped with a message when absent; required when CI=true).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_BUILD:-$ROOT/build}"
bash "$ROOT/scripts/install-deps.sh"
bash "$ROOT/scripts/build.sh"
cd "$BUILD"
bash "$ROOT/scripts/xvfb.sh" ctest --output-on-failure -j "${TETVIZ_TEST_JOBS:-2}" --timeout 900
