"""Isosurfaces of a PLOT3D dataset with TetViz in ParaView (thesis chapter 2).

  scripts/pvbatch.sh [-np N] Examples/ParaView/isosurfaces.py [options]

Pipeline: TetVizReader (under MPI each rank reads its block of the grid) ->
TetVizTetrahedralize(TetsPerHex=6) -> TetVizIntervalTreeContour, each rank
tetrahedralizing and contouring its piece.
Prints the triangle count and area of the combined result over all ranks
(and the contouring time); with --expect-triangles / --expect-area it checks
them (exit status 1 on a mismatch), so the serial and the -np 2 runs of the
ctest tests must give the same surface.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
from paraview import simple  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--file", default="bluntfinxyz.bin", help="grid file (in $TETVIZ_DATA unless a path)")
ap.add_argument("--function", type=int, default=100, help="PLOT3D scalar function (100 density)")
ap.add_argument("--array", default="Density", help="the point array to contour")
ap.add_argument("--value", type=float, action="append", help="isovalue (repeat)")
ap.add_argument("--expect-triangles", type=int)
ap.add_argument("--expect-area", type=float)
ap.add_argument("--area-tolerance", type=float, default=1e-7, help="relative (the ranks sum in another order)")
ap.add_argument("--repeat", type=int, default=1, help="contour this many times (timing)")
ap.add_argument("--output", help="write the surface (.vtp) here")
args = ap.parse_args()
values = args.value or [0.5]

tv.load_plugin()
fname = args.file if os.path.isabs(args.file) else tv.data_file(args.file)
reader = simple.TetVizReader(FileName=fname, ScalarFunctionNumber=args.function)
# Under MPI the reader gives each rank a block of the structured grid (a
# sub-extent), each rank splits its hexahedra into tetrahedra (the grid
# index and the 5-tet parity of the whole grid: the union of the pieces is
# the serial mesh) and contours its own tetrahedra.
tets = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=6)
tets.UpdatePipeline()
ntets = tets.GetDataInformation().GetNumberOfCells()
if ntets == 0:
    tv.fail("no tetrahedra (see the error above)")

contour = simple.TetVizIntervalTreeContour(Input=tets, ContourBy=["POINTS", args.array], Isosurfaces=values)
seconds = []
for i in range(args.repeat):
    if i:
        contour.Isosurfaces = [v * (1 + 1e-7 * i) for v in values]  # new values: the tree is kept
    t0 = time.perf_counter()
    contour.UpdatePipeline()
    seconds.append(time.perf_counter() - t0)
if args.repeat > 1:
    contour.Isosurfaces = values
    contour.UpdatePipeline()
tri = contour.GetDataInformation().GetNumberOfCells()
area = tv.area_of(contour)
tv.say("ranks %d tets %d values %s triangles %d area %.10g first_seconds %.3f best_seconds %.3f"
       % (tv.ranks(), ntets, values, tri, area, seconds[0], min(seconds)))
if args.output:
    simple.SaveData(args.output, proxy=simple.MergeBlocks(Input=contour))
ok = True
if args.expect_triangles is not None and tri != args.expect_triangles:
    tv.say("FAIL: %d triangles, expected %d" % (tri, args.expect_triangles))
    ok = False
if args.expect_area is not None and abs(area - args.expect_area) > args.area_tolerance * abs(args.expect_area):
    tv.say("FAIL: area %.12g, expected %.12g" % (area, args.expect_area))
    ok = False
if not ok:
    sys.exit(1)  # (success: pvbatch ends the ranks itself; sys.exit(0) would leave rank 1 waiting)
