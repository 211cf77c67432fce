#!/usr/bin/env bash
# Configures and builds the TetViz ParaView plugin (ParaView/) into
# $TETVIZ_PV_BUILD (default: <repo>/build-paraview), against Debian's
# ParaView 5.11 (scripts/install-deps.sh installs it). First makes sure the
# unpacked python3-paraview and the links ParaView's CMake package needs are
# there (scripts/paraview-env.sh).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PV_BUILD="${TETVIZ_PV_BUILD:-$ROOT/build-paraview}"
JOBS="${TETVIZ_JOBS:-$(nproc)}"
TETVIZ_PV_BUILD="$PV_BUILD" bash "$ROOT/scripts/paraview-env.sh"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
  LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$ROOT/ParaView" -B "$PV_BUILD" -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "$@"
cmake --build "$PV_BUILD" -j "$JOBS"
