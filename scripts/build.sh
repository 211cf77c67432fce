#!/usr/bin/env bash
# Configures and builds TetViz into $TETVIZ_BUILD (default: <repo>/build).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_BUILD:-$ROOT/build}"
JOBS="${TETVIZ_JOBS:-$(nproc)}"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
cmake --build "$BUILD" -j "$JOBS"
