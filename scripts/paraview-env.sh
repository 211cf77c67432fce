#!/usr/bin/env bash
# Makes Debian 12's ParaView 5.11 usable for the TetViz plugin next to
# Debian's VTK 9.1 (issue 14). Idempotent; run as root (or with sudo).
#
# Debian's python3-paraview conflicts with python3-vtk9 (apt would remove
# libvtk9-dev and python3-vtk9), so it is never installed. Instead:
#
#  1. The package is downloaded (apt-get download) and unpacked (dpkg -x) into
#     $PV_SDK (default <build-paraview>/python3-paraview). pvpython/pvbatch then
#     run with PYTHONPATH=$PV_SDK/usr/lib/python3/dist-packages
#     (scripts/pvbatch.sh does that).
#  2. ParaView's CMake package (/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11)
#     refuses to configure unless every file its imported targets name
#     exists. The files python3-paraview would have installed are made as
#     symbolic links into the unpacked copy. On Debian 12's 5.11.0+dfsg-1+b1
#     these are 163 links for the targets' files plus the wrapping hierarchy
#     files the module properties name (162): 325 links in all, and they
#     are the ONLY thing this script creates outside the repository:
#       /usr/lib/python3/dist-packages/vtkmodules/*.so        (122, ParaView's
#           VTK 9.2 modules without the cpython-311 suffix: python3-vtk9's
#           own vtkmodules/*.cpython-311-*.so are untouched and preferred by
#           /usr/bin/python3, which keeps importing VTK 9.1)
#       /usr/lib/python3/dist-packages/paraview/modules/*.so  (40)
#       /usr/bin/pvpython (and pvpython3.11, its target)
#       /usr/lib/x86_64-linux-gnu/vtk/hierarchy/ParaView/*-hierarchy.txt (the
#           client-server wrapping of the plugin's modules reads them)
#     The list of links made is written to $PV_SDK/links.txt. An existing
#     regular file is never replaced; an existing link is left alone when it
#     resolves, and re-pointed when it dangles (e.g. its build tree was
#     deleted). `scripts/paraview-env.sh --remove` deletes the links listed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PV_BUILD="${TETVIZ_PV_BUILD:-$ROOT/build-paraview}"
PV_SDK="${PV_SDK:-$PV_BUILD/python3-paraview}"
PV_CMAKE=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ "${1:-}" = "--remove" ]; then
  [ -f "$PV_SDK/links.txt" ] || { echo "paraview-env: no $PV_SDK/links.txt"; exit 0; }
  while read -r l; do [ -L "$l" ] && $SUDO rm -f "$l"; done < "$PV_SDK/links.txt"
  echo "paraview-env: removed the links listed in $PV_SDK/links.txt"
  exit 0
fi

if [ ! -d "$PV_CMAKE" ]; then
  echo "paraview-env: $PV_CMAKE missing: run scripts/install-deps.sh first" >&2
  exit 1
fi

# 1. the unpacked python3-paraview
if [ ! -f "$PV_SDK/usr/lib/python3/dist-packages/paraview/simple.py" ]; then
  mkdir -p "$PV_SDK/deb"
  ( cd "$PV_SDK/deb" && rm -f python3-paraview_*.deb && apt-get download python3-paraview 2>&1 | grep -v "unsandboxed" || true )
  deb="$(ls "$PV_SDK"/deb/python3-paraview_*.deb 2>/dev/null | head -1)"
  [ -n "$deb" ] || { echo "paraview-env: apt-get download python3-paraview failed" >&2; exit 1; }
  dpkg -x "$deb" "$PV_SDK"
  echo "paraview-env: unpacked $(basename "$deb") into $PV_SDK"
fi

# 2. the links ParaView's CMake package needs
# (a) files named by the imported targets, (b) the wrapping hierarchy files
# named by the module properties (read when the plugin's modules are wrapped)
refs="$( { grep -ho '"${_IMPORT_PREFIX}[^"]*"' $(find "$PV_CMAKE" -name '*-targets-*.cmake');
           grep -rho '"${_vtk_module_import_prefix}/[^"]*-hierarchy.txt"' "$PV_CMAKE"; } \
  | sed 's|${_IMPORT_PREFIX}|/usr|; s|${_vtk_module_import_prefix}|/usr|; s|"||g' | sort -u)"
made=0; kept=0; bad=0
: > "$PV_SDK/links.txt.new"
while read -r f; do
  [ -n "$f" ] || continue
  dest="$f"
  if [ -L "$f" ]; then
    t="$(readlink -m "$f")"
    case "$t" in */python3-paraview/usr/*) ;; *) dest="$t" ;; esac  # a package's link: provide its target
  fi
  [ -e "$dest" ] && [ ! -L "$dest" ] && continue      # a real installed file
  src="$PV_SDK$dest"
  if [ ! -e "$src" ]; then
    echo "paraview-env: no $src for $f" >&2; bad=$((bad+1)); continue
  fi
  echo "$dest" >> "$PV_SDK/links.txt.new"
  if [ -L "$dest" ] && [ -e "$dest" ]; then kept=$((kept+1)); continue; fi
  $SUDO mkdir -p "$(dirname "$dest")"
  $SUDO ln -sfn "$src" "$dest"
  made=$((made+1))
done <<< "$refs"
mv "$PV_SDK/links.txt.new" "$PV_SDK/links.txt"
echo "paraview-env: $made links made, $kept present ($(wc -l < "$PV_SDK/links.txt") listed in $PV_SDK/links.txt)"
[ "$bad" -eq 0 ] || { echo "paraview-env: $bad files could not be provided" >&2; exit 1; }
