#!/usr/bin/env bash
# Installs the Debian 12 packages TetViz needs. Idempotent: packages already
# installed are skipped, and `apt-get update` runs at most once (only when
# something is missing).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libvtk9-dev vtk9 python3-vtk9 python3-numpy
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev
  libtet1.5-dev coinor-libclp-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri mesa-utils ccache
)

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
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
