#!/usr/bin/env bash
# The main job: install what is needed, build, then run the TetViz pipeline on
# the embedded default dataset (Data/c60.vti) and write every output into one
# folder ($1, default <repo>/out). Each stage adds its outputs here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/out}"
BUILD="${TETVIZ_BUILD:-$ROOT/build}"
bash "$ROOT/scripts/install-deps.sh"
bash "$ROOT/scripts/build.sh"
mkdir -p "$OUT"
TETVIZ="$BUILD/bin/tetviz"
DATA="$ROOT/Data/c60.vti"
POINTS="$ROOT/Data/scattered.vtp"

echo "== stage 1: mesh statistics and the tetrahedral mesh"
"$TETVIZ" --quiet info "$DATA" | tee "$OUT/c60-info.txt"
"$TETVIZ" --json info "$DATA" > "$OUT/c60-info.json"
"$TETVIZ" --quiet convert "$DATA" "$OUT/c60-tets.vtu" --tets-per-hex 6
"$TETVIZ" --json info "$POINTS" > "$OUT/scattered-info.json"
"$TETVIZ" --quiet convert "$POINTS" "$OUT/scattered-delaunay.vtu"

echo "== stage 2: isosurfaces (interval tree + marching tetrahedra)"
"$TETVIZ" --quiet contour "$DATA" --value 0.15 --value 0.35 --value 0.6 -o "$OUT/c60-isosurfaces.vtp" \
  | tee "$OUT/c60-contour.txt"
"$TETVIZ" --json contour "$DATA" --value 0.15 --value 0.35 --value 0.6 > "$OUT/c60-contour.json"
PYTHONPATH="$BUILD/python" bash "$ROOT/scripts/xvfb.sh" /usr/bin/python3 "$ROOT/Examples/Python/isosurfaces.py" \
  "$DATA" "$OUT/c60-isosurfaces.png"

echo "== stage 3: direct volume rendering (exact projected tetrahedra, checked against the reference ray tracer)"
"$TETVIZ" --quiet render "$DATA" --tf "$ROOT/Examples/TransferFunctions/relative-peaks.json" --size 512x512 \
  --azimuth 30 --elevation 20 --zoom 1.6 -o "$OUT/c60-volume.png" | tee "$OUT/c60-volume.txt"
"$TETVIZ" --json render "$DATA" --tf "$ROOT/Examples/TransferFunctions/relative-peaks.json" --size 256x256 \
  --azimuth 30 --elevation 20 --zoom 1.6 --compare -o "$OUT/c60-volume-256.png" > "$OUT/c60-volume-compare.json"

echo "== stage 4: visibility sorting (power diagram from the lifting, MPVO, VTK's centroid sort; violations counted)"
"$TETVIZ" --quiet sort "$DATA" --eye 40,30,50 --method all --check --rays 2000 --save "$OUT/c60-lifted.vtu" \
  | tee "$OUT/c60-sort.txt"
"$TETVIZ" --json sort "$POINTS" --eye 2,1.5,3 --method all --check > "$OUT/scattered-sort.json"

echo "== stage 5: isosurfaces inside the volume and discontinuous transfer functions (table-driven splitting)"
"$TETVIZ" --quiet split "$DATA" --iso 0.15 --iso 0.35 -o "$OUT/c60-split.vtu" --facets "$OUT/c60-split-facets.vtp" \
  | tee "$OUT/c60-split.txt"
"$TETVIZ" --quiet render "$DATA" --dtf "$ROOT/Examples/TransferFunctions/c60-two-jumps.json" --size 512x512 \
  --azimuth 30 --elevation 20 --zoom 1.6 -o "$OUT/c60-dtf.png" | tee "$OUT/c60-dtf.txt"
PYTHONPATH="$BUILD/python" bash "$ROOT/scripts/xvfb.sh" /usr/bin/python3 "$ROOT/Examples/Python/isosurface_volume.py" \
  "$DATA" "$OUT/c60-isosurface-volume-split-trivial-reference.png" | tee "$OUT/c60-isosurface-volume.txt"
PYTHONPATH="$BUILD/python" bash "$ROOT/scripts/xvfb.sh" /usr/bin/python3 "$ROOT/Examples/Python/c1_breakpoints.py" \
  "$DATA" "$OUT/c60-vertex-colors-c1-reference.png" | tee "$OUT/c60-c1-breakpoints.txt"

echo "== stage 6: simplification within a guaranteed error (Delaunay refinement and edge-collapse decimation)"
"$TETVIZ" --quiet simplify "$DATA" --method refine --error 1 --warping 1 -o "$OUT/c60-refined-1pc.vtu" \
  | tee "$OUT/c60-simplify.txt"
"$TETVIZ" --json simplify "$DATA" --method refine --error 4 --warping 4 -o "$OUT/c60-refined-4pc.vtu" \
  > "$OUT/c60-refine-4pc.json"
"$TETVIZ" --quiet simplify "$DATA" --method decimate --error 1 --warping 1 -o "$OUT/c60-decimated-1pc.vtu" \
  | tee -a "$OUT/c60-simplify.txt"
"$TETVIZ" --json simplify "$POINTS" --method refine --error 2 --warping 2 > "$OUT/scattered-refine-2pc.json"

echo "== stage 7: multiresolution (historical model, uniform and focus levels, a frame-time budget while the camera moves)"
"$TETVIZ" --json multires build "$DATA" --method decimate -o "$OUT/c60-model.vtu" > "$OUT/c60-model.json"
"$TETVIZ" --json multires extract "$OUT/c60-model.vtu" --error 2 --data "$DATA" --measure \
  -o "$OUT/c60-level-2pc.vtu" > "$OUT/c60-level-2pc.json"
"$TETVIZ" --json multires extract "$OUT/c60-model.vtu" --error 4 --focus 16,16,16,8 --focus-error 0.5 \
  -o "$OUT/c60-level-focus.vtu" > "$OUT/c60-level-focus.json"
"$TETVIZ" --json render "$OUT/c60-model.vtu" --tf "$ROOT/Examples/TransferFunctions/relative-peaks.json" \
  --size 256x256 --azimuth 30 --elevation 20 --zoom 1.6 --lod-budget 0.2 --lod-frames 6 \
  -o "$OUT/c60-lod-still.png" > "$OUT/c60-lod.json"
PYTHONPATH="$BUILD/python" bash "$ROOT/scripts/xvfb.sh" /usr/bin/python3 "$ROOT/Examples/Python/multires_levels.py" \
  "$DATA" "$OUT/c60-multires-levels.png" | tee "$OUT/c60-multires-levels.txt"

echo "main job done: outputs in $OUT"
ls -l "$OUT"
