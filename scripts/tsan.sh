#!/usr/bin/env bash
# ThreadSanitizer over the kernel's parallel (TBB) code (issue 16): the
# kernel and its tests only (-DTETVIZ_KERNEL_ONLY=ON), clang
# -fsanitize=thread, into build-tsan; runs the kernel tests (default: all;
# a ctest -R regex narrows them) with all cores.
# Debian's libtbb is not instrumented: its scheduler's synchronization is
# invisible to TSan, which then reports false races in every parallel
# kernel (85 such reports in a first run). So this script first builds the
# same oneTBB (Debian's source package of the installed libtbb-dev version,
# fetched with apt-get source into build-tsan/tbb) with TBB_SANITIZE=thread
# and runs the tests against it (LD_LIBRARY_PATH). TETVIZ_TSAN_TBB=DIR uses
# an instrumented libtbb.so.12 already built there.
# --parallel runs only the tests of the parallel (TBB) kernels: input
# checks, validation, adjacency/topology, gradients, the grid split, Delaunay,
# marching tetrahedra (direct scan and output), the interval tree, the
# visibility sort and power lifting, projected tetrahedra and the reference
# renderer, the multiresolution adjacency, the accuracy measure, and the
# mesh_intake fuzz corpus; that is the CI stage of scripts/test.sh
# (TETVIZ_NO_TSAN=1 skips it): from a cold cache, oneTBB included, 416 CPU
# seconds measured (docs/RELIABILITY.md).
# Usage: scripts/tsan.sh [--parallel | ctest -R regex]
set -euo pipefail
PARALLEL='^kernel\.(InputCheck|Validation|Topology|Gradient|GridSplit|Delaunay|MarchingTetrahedra|MarchingTetrahedraDirect|IntervalTree|VisibilitySort|VisibilityCheck|Lifting|LiftingBasis|ProjectedTetrahedra|ReferenceRenderer|ModelAdjacency|Accuracy)\.|^fuzz\.replay\.mesh_intake$'
if [ "${1:-}" = --parallel ]; then
  set -- "$PARALLEL"
fi
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TETVIZ_TSAN_BUILD:-$ROOT/build-tsan}"
JOBS="${TETVIZ_JOBS:-2}"
LAUNCHER=()
command -v ccache >/dev/null 2>&1 && LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_C_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  -DTETVIZ_KERNEL_ONLY=ON -DBUILD_TESTING=ON "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target tetviz_kernel_tests tetviz_fuzz_replay_mesh_intake

# The instrumented oneTBB.
TBB_LIB="${TETVIZ_TSAN_TBB:-}"
if [ -z "$TBB_LIB" ]; then
  TBB_DIR="$BUILD/tbb"
  TBB_LIB="$(ls -d "$TBB_DIR"/build/*_relwithdebinfo 2>/dev/null | head -1 || true)"
  if [ -z "$TBB_LIB" ] || [ ! -e "$TBB_LIB/libtbb.so.12" ]; then
    VERSION="$(dpkg-query -W -f='${Version}' libtbb-dev)"
    mkdir -p "$TBB_DIR/apt/lists/partial" "$TBB_DIR/apt/sources"
    # The system's Debian sources, as deb-src, in a private apt state.
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources > "$TBB_DIR/apt/sources/src.sources"
    APT=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$TBB_DIR/apt/sources"
      -o Dir::State::Lists="$TBB_DIR/apt/lists")
    apt-get "${APT[@]}" update >/dev/null
    (cd "$TBB_DIR" && apt-get "${APT[@]}" source --download-only "onetbb=$VERSION" >/dev/null 2>&1)
    rm -rf "$TBB_DIR/src"
    (cd "$TBB_DIR" && dpkg-source -x onetbb_*.dsc src >/dev/null)
    cmake -S "$TBB_DIR/src" -B "$TBB_DIR/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_COMPILER=clang++ -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF \
      -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF >/dev/null
    cmake --build "$TBB_DIR/build" -j "$JOBS" --target tbb >/dev/null
    TBB_LIB="$(ls -d "$TBB_DIR"/build/*_relwithdebinfo | head -1)"
  fi
fi
export LD_LIBRARY_PATH="$TBB_LIB${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
echo "tsan: oneTBB instrumented with TSan from $TBB_LIB"
cd "$BUILD"
# ldd's output is taken whole before it is searched: under pipefail,
# "ldd | grep -q" fails whenever grep exits at the first match while ldd is
# still writing (SIGPIPE; 57 of 500 such checks failed on a loaded machine,
# and one failed a CI run).
DEPS="$(ldd bin/tetviz_kernel_tests)"
grep -qF "$TBB_LIB/libtbb.so.12" <<< "$DEPS" || {
  echo "tsan: the tests do not load $TBB_LIB/libtbb.so.12; ldd says: $(grep libtbb <<< "$DEPS" || echo 'no libtbb')" >&2; exit 1; }
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/scripts/sanitizers/tsan.supp"
# The real-data tables of refinement/decimation (minutes each even without a
# sanitizer) are left out unless TETVIZ_TSAN_FULL=1.
EXCLUDE='split_tables.regenerate'
if [ "${TETVIZ_TSAN_FULL:-0}" != 1 ]; then
  EXCLUDE="$EXCLUDE|kernel.Refinement.*Table|kernel.Decimation.*Table|kernel.DecimationOverlap.BoundaryNeverFoldsOverItselfAcrossNarrowSlots"
fi
ctest -j "$JOBS" --output-on-failure --timeout 1800 ${1:+-R "$1"} -E "$EXCLUDE"
