"""Multiresolution in ParaView (thesis chapter 6): one historical model, many
levels of detail.

  scripts/pvbatch.sh [-np N] Examples/ParaView/multires.py --file Data/c60.vti --level 4 --level 2 --level 1

Pipeline: TetVizReader -> TetVizMultiresBuild (Method Refine: the history of
a Delaunay refinement, or Decimate: of an edge-collapse decimation of the
tetrahedralized grid) -> TetVizMultiresExtract(Error=e) for every --level e
(percent). Changing Error re-extracts from the same model (the build runs
once). Under MPI the model is built where the data is (rank 0, as the
reader gives it with DistributeStructured=0), so any number of ranks gives the serial levels.

Checks (exit status 1 on a failure): every level's error, measured here
against the input with VTK's point location (simplify_check.py), is within e,
as is the level's own report (tvErrorPercent); a finer level has
more tetrahedra; with Method Refine the level at e is the refinement run to
e: the same tetrahedron count as TetVizTetraRefine(MaximumError=e); with
--expect-tets N (one per level) the counts must be those.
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
ap.add_argument("--array", default="density")
ap.add_argument("--method", choices=["Refine", "Decimate"], default="Refine")
ap.add_argument("--level", type=float, action="append", help="accuracy of a level, percent (repeat)")
ap.add_argument("--expect-tets", type=int, action="append", help="tets of each level, in order")
args = ap.parse_args()
levels = sorted(args.level or [4.0, 2.0, 1.0], reverse=True)  # coarse to fine

tv.load_plugin()
fname = os.path.abspath(args.file) if os.path.exists(args.file) else tv.data_file(args.file)
reader = simple.TetVizReader(FileName=fname, DistributeStructured=0)
scalars = ["POINTS", args.array]
source = reader
if args.method == "Decimate":
    source = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=6)
model = simple.TetVizMultiresBuild(Input=source, Scalars=scalars, Method=args.method,
                                   LimitError=(levels[0] if args.method == "Decimate" else levels[-1]))
model.UpdatePipeline()
tv.say("model ranks %d tets %d" % (tv.ranks(), model.GetDataInformation().GetNumberOfCells()))
extract = simple.TetVizMultiresExtract(Input=model, Error=levels[0])
original = sc.fetch_input(reader)
ok = True
previous = -1
for k, e in enumerate(levels):
    extract.Error = e
    extract.UpdatePipeline()
    ntets = extract.GetDataInformation().GetNumberOfCells()
    out = tv.fetch_all(extract)
    same = None
    if args.method == "Refine":
        refine = simple.TetVizTetraRefine(Input=reader, Scalars=scalars, MaximumError=e, MaximumWarping=e)
        refine.UpdatePipeline()
        same = refine.GetDataInformation().GetNumberOfCells()
        simple.Delete(refine)
    if tv.rank() != 0:
        continue
    m = sc.measure(original, out)
    print("level %.4g %% ranks %d tets %d points %d error %.4f %% (level: %.4f %%)%s"
          % (e, tv.ranks(), ntets, out.GetNumberOfPoints(), m["error"], m["reported"],
             "" if same is None else " refine to the same bound: %d tets" % same), flush=True)
    if ntets <= 0 or not (m["error"] <= e * (1 + 1e-6) + 1e-9):
        print("FAIL: level %g: %d tets, measured error %.6f %%" % (e, ntets, m["error"]), flush=True)
        ok = False
    if not (m["reported"] <= e * (1 + 1e-9)):
        print("FAIL: level %g reports %.6f %%" % (e, m["reported"]), flush=True)
        ok = False
    if ntets <= previous:
        print("FAIL: level %g has %d tets, not more than the coarser level's %d" % (e, ntets, previous), flush=True)
        ok = False
    previous = ntets
    if same is not None and same != ntets:
        print("FAIL: level %g: %d tets, the refinement to %g %% has %d" % (e, ntets, e, same), flush=True)
        ok = False
    if args.expect_tets and (k >= len(args.expect_tets) or args.expect_tets[k] != ntets):
        print("FAIL: level %g: %d tets, expected %s" % (e, ntets, args.expect_tets), flush=True)
        ok = False
if not ok:
    sys.exit(1)
