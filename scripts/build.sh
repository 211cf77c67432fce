#!/usr/bin/env bash
# Configures and builds TetViz into $TETVIZ_BUILD (default: <repo>/build).
# Uses ccache when it is installed (several work trees of one clone then
# share their compiled objects).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_BUILD:-$ROOT/build}"
JOBS="${TETVIZ_JOBS:-$(nproc)}"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
  LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 "${LAUNCHER[@]}" "$@"
cmake --build "$BUILD" -j "$JOBS"
