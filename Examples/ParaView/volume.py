"""Direct volume rendering of NASA Blunt Fin with the "TetViz Volume"
representation (tvProjectedTetrahedraMapper) in ParaView (thesis chapter 3).

  scripts/pvbatch.sh [-np N] Examples/ParaView/volume.py --output out.png [--reference ref.png]

The colour and opacity maps are ParaView's (LookupTable, ScalarOpacityFunction),
set here to fixed points so that the image can be compared with one rendered
by plain VTK (Examples/ParaView/volume_reference.py, the same mapper, camera and
maps). Under MPI the ranks' pieces (RedistributeDataSet) are composited by
ParaView in visibility order. With --reference the image must match within
--tolerance (RMSE on RGB in [0, 1], default 1/255); --isosurface V adds a DTF
isosurface at V (a discontinuous transfer function over the maps).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
import volume_setup as vs  # noqa: E402
from paraview import simple  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--output", required=True)
ap.add_argument("--reference")
ap.add_argument("--tolerance", type=float, default=1.0 / 255)
ap.add_argument("--isosurface", type=float, action="append", default=[])
ap.add_argument("--redistribute", action="store_true", help="also with 1 rank")
args = ap.parse_args()

tv.load_plugin()
reader = simple.TetVizReader(FileName=tv.data_file(vs.FILE), ScalarFunctionNumber=100)
tets = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=6)
if tv.ranks() > 1 or args.redistribute:
    tets = simple.RedistributeDataSet(Input=tets)

view = simple.CreateView("RenderView")
view.ViewSize = list(vs.SIZE)
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
view.EnableRenderOnInteraction = 0
display = simple.Show(tets, view)
display.SetRepresentationType("TetViz Volume")
simple.ColorBy(display, ("POINTS", vs.ARRAY))
lut = simple.GetColorTransferFunction(vs.ARRAY)
lut.ColorSpace = "RGB"
lut.Discretize = 0
lut.AutomaticRescaleRangeMode = "Never"
lut.RGBPoints = [c for p in vs.COLORS for c in p]
pwf = simple.GetOpacityTransferFunction(vs.ARRAY)
pwf.AllowDuplicateScalars = 1
pwf.Points = [c for p in vs.OPACITIES for c in (p[0], p[1], 0.5, 0.0)]
display.ScalarOpacityUnitDistance = vs.UNIT_DISTANCE
if args.isosurface:
    display.DTFIsosurfaces = [x for v in args.isosurface for x in (v, 1.0, 1.0, 1.0, 0.6)]
cam = view.GetActiveCamera()
cam.SetPosition(*vs.CAMERA["position"])
cam.SetFocalPoint(*vs.CAMERA["focal_point"])
cam.SetViewUp(*vs.CAMERA["view_up"])
cam.SetViewAngle(vs.CAMERA["view_angle"])
view.CameraParallelProjection = 0
simple.Render(view)
view.ResetCameraClippingRange() if hasattr(view, "ResetCameraClippingRange") else None
simple.SaveScreenshot(args.output, view, ImageResolution=list(vs.SIZE), TransparentBackground=0)
tv.say("ranks %d tets %d image %s" % (tv.ranks(), tets.GetDataInformation().GetNumberOfCells(), args.output))

if tv.rank() == 0:
    # The volume must show: Blunt Fin covers a fifth or more of this view.
    c = vs.coverage(args.output)
    print("covered pixels %.1f%%" % (100 * c), flush=True)
    if not (c > 0.05):
        print("FAIL: the image is (nearly) empty", flush=True)
        sys.exit(1)

if args.reference and tv.rank() == 0:
    e = vs.rmse(args.output, args.reference)
    print("RMSE %.6f (%.3f/255) against %s" % (e, e * 255, args.reference), flush=True)
    if not (e <= args.tolerance):
        print("FAIL: RMSE %.6f > %.6f" % (e, args.tolerance), flush=True)
        sys.exit(1)
