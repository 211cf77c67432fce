"""Distributed tetrahedralization and contouring in ParaView: under MPI every
rank reads its block of a structured grid and splits it; the union of the
ranks' tetrahedra is the serial mesh.

  scripts/pvbatch.sh [-np N] Examples/ParaView/tetrahedralize.py --file bluntfinxyz.bin --tets-per-hex 5

Two pipelines in one run:
- distributed: TetVizReader (each rank its sub-extent) -> TetVizTetrahedralize
  -> TetVizIntervalTreeContour, each rank on its own piece;
- whole: TetVizReader(DistributeStructured=0) (rank 0 holds the whole grid)
  -> the same filters, all on rank 0: the single-process result.
Checks (exit status 1 on a failure): the gathered tetrahedra of the two are
the same set (each tet as its 4 corners' physical coordinates, sorted; the
sorted list of all tets compared byte for byte, and no tet twice), their
count is hexahedra x TetsPerHex (none of these grids is blanked) and their
volume the same; under MPI rank 0's piece holds fewer tets than the whole (the
work is really split); the contours (isovalue the middle of the point array's
range unless --value) have the same triangle count and area.
"""
import argparse
import hashlib
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
from paraview import simple  # noqa: E402
import numpy as np  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--file", default="bluntfinxyz.bin", help="in $TETVIZ_DATA unless a path")
ap.add_argument("--function", type=int, default=100, help="PLOT3D scalar function")
ap.add_argument("--tets-per-hex", type=int, default=6, choices=(5, 6))
ap.add_argument("--value", type=float, help="isovalue (default: the middle of the range)")
ap.add_argument("--area-tolerance", type=float, default=1e-9, help="relative")
args = ap.parse_args()

tv.load_plugin()
fname = args.file if os.path.isabs(args.file) else tv.data_file(args.file)


def pipeline(distribute):
    reader = simple.TetVizReader(FileName=fname, ScalarFunctionNumber=args.function,
                                 DistributeStructured=distribute)
    tets = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=args.tets_per_hex)
    tets.UpdatePipeline()
    return reader, tets


def canonical(grid):
    """The tets of a gathered grid as sorted rows of their sorted corners'
    coordinates (n x 12 doubles), and their total volume."""
    n = grid.GetNumberOfCells() if grid is not None else 0
    if n == 0:
        return np.zeros((0, 12)), 0.0
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    corners = pts[conn]  # n x 4 x 3
    a, b, c, d = (corners[:, i, :] for i in range(4))
    volume = float(np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6.0)
    flat = corners.reshape(-1, 3)
    tet = np.repeat(np.arange(n), 4)
    order = np.lexsort((flat[:, 2], flat[:, 1], flat[:, 0], tet))  # corners sorted within each tet
    rows = flat[order].reshape(n, 12)
    rows = rows[np.lexsort(rows.T[::-1])]
    return rows, volume


dist_reader, dist_tets = pipeline(1)
whole_reader, whole_tets = pipeline(0)
info = whole_reader.GetDataInformation()
ext = info.GetExtent()
hexes = max(0, ext[1] - ext[0]) * max(0, ext[3] - ext[2]) * max(0, ext[5] - ext[4])
n_dist = dist_tets.GetDataInformation().GetNumberOfCells()
n_whole = whole_tets.GetDataInformation().GetNumberOfCells()
local = dist_tets.GetClientSideObject().GetOutputDataObject(0).GetNumberOfCells()  # rank 0's piece

# The contour of each, on the point array the reader made active.
arrays = info.GetPointDataInformation()
name = None
for i in range(arrays.GetNumberOfArrays()):
    a = arrays.GetArrayInformation(i)
    if a.GetNumberOfComponents() == 1 and not a.GetName().startswith("vtk") and not a.GetName().startswith("tv"):
        name = a.GetName()
        break
if name is None:
    tv.fail("no scalar point array in %s" % fname)
lo, hi = arrays.GetArrayInformation(name).GetComponentRange(0)
value = args.value if args.value is not None else 0.5 * (lo + hi)
surf = {}
for key, tets in (("dist", dist_tets), ("whole", whole_tets)):
    c = simple.TetVizIntervalTreeContour(Input=tets, ContourBy=["POINTS", name], Isosurfaces=[value])
    c.UpdatePipeline()
    surf[key] = (c.GetDataInformation().GetNumberOfCells(), tv.area_of(c))

# Gather both tet meshes on rank 0 (collective: every rank takes part).
g_dist = tv.fetch_all(dist_tets)
g_whole = tv.fetch_all(whole_tets)

rows_d, vol_d = canonical(g_dist)
rows_w, vol_w = canonical(g_whole)
digest_d = hashlib.sha256(rows_d.tobytes()).hexdigest()[:16]
digest_w = hashlib.sha256(rows_w.tobytes()).hexdigest()[:16]
unique_d = len(np.unique(rows_d, axis=0))
print("file %s ranks %d tets_per_hex %d hexes %d tets %d (rank 0 piece %d) whole %d volume %.10g / %.10g "
      "digest %s / %s unique %d" % (os.path.basename(fname), tv.ranks(), args.tets_per_hex, hexes, n_dist, local,
                                    n_whole, vol_d, vol_w, digest_d, digest_w, unique_d), flush=True)
print("contour %s = %.6g: triangles %d area %.10g (whole: %d, %.10g)"
      % (name, value, surf["dist"][0], surf["dist"][1], surf["whole"][0], surf["whole"][1]), flush=True)
ok = True


def check(cond, msg):
    global ok
    if not cond:
        print("FAIL: " + msg, file=sys.stderr, flush=True)
        ok = False


check(n_whole == hexes * args.tets_per_hex, "whole mesh: %d tets for %d hexahedra" % (n_whole, hexes))
check(n_dist == n_whole and len(rows_d) == n_dist, "distributed: %d tets, whole %d" % (n_dist, n_whole))
check(unique_d == n_dist, "distributed: %d tets but %d distinct" % (n_dist, unique_d))
check(rows_d.shape == rows_w.shape and np.array_equal(rows_d, rows_w), "the tet sets differ")
check(abs(vol_d - vol_w) <= 1e-9 * abs(vol_w), "volume %.12g vs %.12g" % (vol_d, vol_w))
if tv.ranks() > 1:
    check(0 < local < n_dist, "rank 0's piece has %d of %d tets: not distributed" % (local, n_dist))
check(surf["dist"][0] == surf["whole"][0] and surf["dist"][0] > 0,
      "contour: %d triangles, whole %d" % (surf["dist"][0], surf["whole"][0]))
check(abs(surf["dist"][1] - surf["whole"][1]) <= args.area_tolerance * abs(surf["whole"][1]),
      "contour area %.12g vs %.12g" % (surf["dist"][1], surf["whole"][1]))
if not ok:
    sys.exit(1)
