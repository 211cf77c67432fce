#!/usr/bin/env bash
# Runs a ParaView Python script with the TetViz plugin:
#   scripts/pvbatch.sh [-np N] SCRIPT [ARGS...]
# Sets PYTHONPATH to the unpacked python3-paraview (scripts/paraview-env.sh),
# PV_PLUGIN_PATH to the plugin of the ParaView build tree ($TETVIZ_PV_BUILD,
# default <repo>/build-paraview; scripts call LoadDistributedPlugin("TetViz")
# or paraview.simple.LoadPlugin on the path in $TETVIZ_PV_PLUGIN), and a
# private X display when none is set (scripts/xvfb.sh); runs pvbatch, under
# mpirun with N ranks when N > 1. TETVIZ_PVBATCH=pvpython runs pvpython instead.
# TETVIZ_THREADS (threads per rank; default cores / ranks under MPI) and
# TETVIZ_PV_TIMING (1: per-rank mapper times on stderr) reach every rank.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PV_BUILD="${TETVIZ_PV_BUILD:-$ROOT/build-paraview}"
NP=1
if [ "${1:-}" = "-np" ]; then NP="$2"; shift 2; fi
[ $# -ge 1 ] || { echo "usage: scripts/pvbatch.sh [-np N] SCRIPT [ARGS...]" >&2; exit 2; }
SITE="$PV_BUILD/python3-paraview/usr/lib/python3/dist-packages"
PLUGIN_DIR="$PV_BUILD/lib/paraview-5.11/plugins/TetViz"
[ -d "$SITE/paraview" ] || { echo "pvbatch.sh: no $SITE: run scripts/build-paraview.sh" >&2; exit 1; }
[ -f "$PLUGIN_DIR/TetViz.so" ] || { echo "pvbatch.sh: no $PLUGIN_DIR/TetViz.so: run scripts/build-paraview.sh" >&2; exit 1; }
export PYTHONPATH="$SITE${PYTHONPATH:+:$PYTHONPATH}"
export PV_PLUGIN_PATH="$PLUGIN_DIR"
export TETVIZ_PV_PLUGIN="$PLUGIN_DIR/TetViz.so"
export TETVIZ_DATA="${TETVIZ_DATA:-$ROOT/../shared/data}"
PROG="${TETVIZ_PVBATCH:-pvbatch}"
CMD=("$PROG" "$@")
if [ "$PROG" = pvbatch ]; then CMD=(pvbatch --force-offscreen-rendering "$@"); fi
if [ "$NP" -gt 1 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  export OMPI_MCA_rmaps_base_oversubscribe=1
  FWD=(-x PYTHONPATH -x PV_PLUGIN_PATH -x TETVIZ_PV_PLUGIN -x TETVIZ_DATA -x DISPLAY)
  for v in TETVIZ_THREADS TETVIZ_PV_TIMING; do
    if [ -n "${!v+x}" ]; then FWD+=(-x "$v"); fi
  done
  CMD=(mpirun -np "$NP" "${FWD[@]}" "${CMD[@]}")
fi
if [ -z "${DISPLAY:-}" ]; then
  exec bash "$ROOT/scripts/xvfb.sh" "${CMD[@]}"
fi
exec "${CMD[@]}"
