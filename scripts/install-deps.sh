#!/usr/bin/env bash
# Installs the Debian 12 packages TetViz needs. Idempotent: packages already
# installed are skipped, and `apt-get update` runs at most once (only when
# something is missing).
#
# ParaView 5.11 (the plugin, ParaView/README.md) installs next to Debian's VTK
# 9.1: paraview and paraview-dev with --no-install-recommends, so that apt
# never pulls python3-paraview (it conflicts with python3-vtk9, and apt would
# then remove libvtk9-dev and python3-vtk9). The plan is simulated first and
# the install refused if it would remove anything. ParaView's Python package
# is unpacked into the ParaView build tree by scripts/paraview-env.sh
# (scripts/build-paraview.sh runs it). TETVIZ_NO_PARAVIEW=1 skips ParaView.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libvtk9-dev vtk9 python3-vtk9 python3-numpy
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev
  libtet1.5-dev coinor-libclp-dev libtbb-dev liblzma-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri mesa-utils ccache
)
# The sanitizer and fuzz stages of scripts/test.sh (clang 14, libFuzzer and
# the ASan/UBSan/TSan runtimes); TETVIZ_NO_SANITIZE=1 skips them.
if [ "${TETVIZ_NO_SANITIZE:-0}" != 1 ]; then
  PACKAGES+=(clang clang-14 libclang-rt-14-dev)
fi
if [ "${TETVIZ_NO_PARAVIEW:-0}" != 1 ]; then
  PACKAGES+=(paraview paraview-dev openmpi-bin)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
# Never let apt remove a package (python3-paraview would remove python3-vtk9).
plan="$(DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -s -q --no-install-recommends "${missing[@]}")"
if grep -q '^Remv' <<< "$plan" || grep -q '^Inst python3-paraview ' <<< "$plan"; then
  echo "install-deps: refusing: the apt plan would remove packages or install python3-paraview:" >&2
  grep -E '^(Remv|Inst python3-paraview )' <<< "$plan" >&2
  exit 1
fi
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
