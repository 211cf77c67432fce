"""Simplification with a guaranteed error in ParaView (thesis chapter 5).

  scripts/pvbatch.sh [-np N] Examples/ParaView/simplify.py --file Data/c60.vti --error 1.0

Pipeline: TetVizReader -> TetVizTetraRefine (Delaunay refinement, thesis 5.3)
and TetVizReader -> TetVizTetrahedralize -> TetVizTetraDecimate (edge
collapses, thesis 5.4), both with MaximumError = MaximumWarping = --error
percent. Under MPI the reader gives the whole dataset to rank 0
(DistributeStructured=0) and the simplification runs there (its error bound is global; the other ranks' empty
pieces give empty outputs), so any number of ranks gives the serial result.

Checks (exit status 1 on a failure): each result has fewer points than the
input and at least one tetrahedron; the error is measured here, not taken
from the filter: the simplified field is probed (VTK's vtkProbeFilter) at
every input point (points outside the result, which the warping bound
allows, at the closest point of the result) and compared with the input value, and the largest
difference must be within the bound (percent of the scalar range); the
filter's own report (field data tvMaxErrorPercent) must agree with it; with
--expect-refine-tets / --expect-decimate-tets the tetrahedron counts must be
those.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
import simplify_check as sc  # noqa: E402
from paraview import simple  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--file", default="c60.vti", help="dataset (a path, or a name in $TETVIZ_DATA)")
ap.add_argument("--function", type=int, default=100, help="PLOT3D scalar function")
ap.add_argument("--array", default="density", help="the point array whose error is bounded")
ap.add_argument("--error", type=float, default=1.0, help="MaximumError and MaximumWarping, percent")
ap.add_argument("--expect-refine-tets", type=int)
ap.add_argument("--expect-decimate-tets", type=int)
args = ap.parse_args()

tv.load_plugin()
fname = os.path.abspath(args.file) if os.path.exists(args.file) else tv.data_file(args.file)
reader = simple.TetVizReader(FileName=fname, ScalarFunctionNumber=args.function, DistributeStructured=0)
scalars = ["POINTS", args.array]
refine = simple.TetVizTetraRefine(Input=reader, Scalars=scalars, MaximumError=args.error,
                                  MaximumWarping=args.error)
tets = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=6)
decimate = simple.TetVizTetraDecimate(Input=tets, Scalars=scalars, MaximumError=args.error,
                                      MaximumWarping=args.error)

original = sc.fetch_input(reader)  # the whole dataset (rank 0)
ok = True
for name, alg, expect in (("refine", refine, args.expect_refine_tets),
                          ("decimate", decimate, args.expect_decimate_tets)):
    alg.UpdatePipeline()
    info = alg.GetDataInformation()
    ntets, npts = info.GetNumberOfCells(), info.GetNumberOfPoints()
    out = tv.fetch_all(alg)  # all ranks' pieces, on rank 0
    if tv.rank() != 0:
        continue
    m = sc.measure(original, out)
    print("%-8s ranks %d points %d -> %d tets %d error %.4f %% (filter: %.4f %%) bound %.4f %% unlocated %d"
          % (name, tv.ranks(), original.GetNumberOfPoints(), npts, ntets, m["error"], m["reported"],
             args.error, m["unlocated"]), flush=True)
    if not (0 < npts < original.GetNumberOfPoints()) or ntets <= 0:
        print("FAIL: %s: %d points, %d tets" % (name, npts, ntets), flush=True)
        ok = False
    if not (m["error"] <= args.error * (1 + 1e-6) + 1e-9):
        print("FAIL: %s: measured error %.6f %% above %.6f %% (%d input points outside the result)"
              % (name, m["error"], args.error, m["unlocated"]), flush=True)
        ok = False
    if not (abs(m["error"] - m["reported"]) <= 1e-3 * max(args.error, 1e-9)):
        print("FAIL: %s: the filter reports %.6f %%, measured %.6f %%" % (name, m["reported"], m["error"]),
              flush=True)
        ok = False
    if expect is not None and ntets != expect:
        print("FAIL: %s: %d tets, expected %d" % (name, ntets, expect), flush=True)
        ok = False
if not ok:
    sys.exit(1)
