"""Direct volume rendering of NASA Blunt Fin with the "TetViz Volume"
representation (tvProjectedTetrahedraMapper) in ParaView (thesis chapter 3).

  scripts/pvbatch.sh [-np N] Examples/ParaView/volume.py --output out.png [--reference ref.png ...]
  scripts/pvbatch.sh [-np N] Examples/ParaView/volume.py --output out.png --split 2.0 --isosurface 2.0
  scripts/pvbatch.sh [-np N] Examples/ParaView/volume.py --output post.png --dataset post --repeat 10

The colour and opacity maps are ParaView's (LookupTable, ScalarOpacityFunction),
set here to fixed points so that the image can be compared with one rendered
by plain VTK (Examples/ParaView/volume_reference.py, the same mapper, camera and
maps). Under MPI the ranks' pieces (RedistributeDataSet) are composited by
ParaView in visibility order. With --reference (repeatable) the image must
match each within --tolerance (RMSE on RGB in [0, 1], default 1/255);
--isosurface V adds a DTF isosurface at V (a discontinuous transfer function
over the maps); --split V renders the mesh split along the isosurface V
(TetVizTetraSplit, thesis chapter 4) instead of the tetrahedralized grid.

Two ParaView defaults would make the image differ from the plain-VTK one of
the same scene: paraview.simple's first Render() resets the camera to the
data's bounds (the scene's camera is lost; the volume then covered 23% of
the pixels instead of 64%), and the render view's FXAA anti-aliasing pass
smooths the image after the volume is drawn (RMSE 3.1/255). Both are off
here; with them off the two images are equal pixel for pixel.

--dataset post renders Oxygen Post (pressure, ParaView's camera reset, maps
over the data range) instead of Blunt Fin; --repeat N renders N more frames,
the camera turned by one degree each, and prints the seconds per frame (the
rendering speed-up of -np 2 over 1).
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
import volume_setup as vs  # noqa: E402
from paraview import simple  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--output", required=True)
ap.add_argument("--reference", action="append", default=[])
ap.add_argument("--tolerance", type=float, default=1.0 / 255)
ap.add_argument("--isosurface", type=float, action="append", default=[])
ap.add_argument("--redistribute", action="store_true", help="also with 1 rank")
ap.add_argument("--split", type=float, action="append", default=[], help="render the mesh split at this isovalue")
ap.add_argument("--dataset", choices=["bluntfin", "post"], default="bluntfin")
ap.add_argument("--expect-tets", type=int, help="the rendered mesh's tetrahedron count over all ranks")
ap.add_argument("--repeat", type=int, default=0, help="render this many more frames, timed")
ap.add_argument("--representation", default="TetViz Volume",
                help="e.g. Outline: the frame time of ParaView's own work (for --repeat; the image checks fail)")
args = ap.parse_args()

post = args.dataset == "post"
array = "Pressure" if post else vs.ARRAY
tv.load_plugin()
reader = simple.TetVizReader(FileName=tv.data_file("postxyz.bin" if post else vs.FILE),
                             ScalarFunctionNumber=110 if post else 100)
tets = simple.TetVizTetrahedralize(Input=reader, TetsPerHex=6)
if tv.ranks() > 1 or args.redistribute:
    tets = simple.RedistributeDataSet(Input=tets)
if args.split:
    # Split after the redistribution: each rank splits its own tetrahedra
    # (the split of a tet does not depend on the others).
    tets = simple.TetVizTetraSplit(Input=tets, SplitBy=["POINTS", array], Isosurfaces=args.split)

view = simple.CreateView("RenderView")
view.ViewSize = list(vs.SIZE)
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
view.EnableRenderOnInteraction = 0
view.UseFXAA = 0  # (see above)
display = simple.Show(tets, view)
display.SetRepresentationType(args.representation)
simple.ColorBy(display, ("POINTS", array))
lut = simple.GetColorTransferFunction(array)
lut.ColorSpace = "RGB"
lut.Discretize = 0
lut.AutomaticRescaleRangeMode = "Never"
pwf = simple.GetOpacityTransferFunction(array)
pwf.AllowDuplicateScalars = 1
if post:
    lo, hi = tets.GetDataInformation().GetPointDataInformation().GetArrayInformation(array).GetComponentRange(0)
    colors = [(lo + t * (hi - lo), r, g, b) for t, r, g, b in vs.unit_colors()]
    opacities = [(lo + t * (hi - lo), a) for t, a in vs.unit_opacities()]
else:
    colors, opacities = vs.COLORS, vs.OPACITIES
lut.RGBPoints = [c for p in colors for c in p]
pwf.Points = [c for p in opacities for c in (p[0], p[1], 0.5, 0.0)]
display.ScalarOpacityUnitDistance = vs.UNIT_DISTANCE
if args.isosurface:
    display.DTFIsosurfaces = [x for v in args.isosurface for x in (v,) + vs.DTF_RGBA]
    display.IsosurfaceShading = vs.DTF_SHADING
view.CameraParallelProjection = 0
if post:
    simple.ResetCamera(view)
else:
    cam = view.GetActiveCamera()
    cam.SetPosition(*vs.CAMERA["position"])
    cam.SetFocalPoint(*vs.CAMERA["focal_point"])
    cam.SetViewUp(*vs.CAMERA["view_up"])
    cam.SetViewAngle(vs.CAMERA["view_angle"])
# paraview.simple resets the camera on the first Render() of a session (to
# the data's bounds): that would replace the scene's camera.
simple._DisableFirstRenderCameraReset()
simple.Render(view)
simple.SaveScreenshot(args.output, view, ImageResolution=list(vs.SIZE), TransparentBackground=0)
tv.say("ranks %d tets %d image %s" % (tv.ranks(), tets.GetDataInformation().GetNumberOfCells(), args.output))
if args.repeat > 0:
    seconds = []
    cam = view.GetActiveCamera()
    for _ in range(args.repeat):
        cam.Azimuth(1.0)
        t0 = time.perf_counter()
        simple.Render(view)
        seconds.append(time.perf_counter() - t0)
    seconds.sort()
    tv.say("ranks %d frames %d median_seconds %.3f best_seconds %.3f"
           % (tv.ranks(), len(seconds), seconds[len(seconds) // 2], seconds[0]))

failed = False
if tv.rank() == 0:
    # The volume must show: Blunt Fin covers a fifth or more of this view.
    # (No exit before the collective steps below: the other ranks would wait.)
    c = vs.coverage(args.output)
    print("covered pixels %.1f%%" % (100 * c), flush=True)
    if not (c > 0.05):
        print("FAIL: the image is (nearly) empty", flush=True)
        failed = True
ntets = tets.GetDataInformation().GetNumberOfCells()
if args.expect_tets is not None and ntets != args.expect_tets:
    tv.say("FAIL: %d tetrahedra, expected %d" % (ntets, args.expect_tets))
    failed = True
if args.split:
    # The split mesh: no tetrahedron is crossed by an isovalue (each lies on
    # one side: its vertex values are all >= v or all <= v), and the split
    # keeps the volume.
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    whole = tv.fetch_all(tets)
    vol_in = tv.volume_of(tets.Input)
    vol_out = tv.volume_of(tets)
    if tv.rank() == 0:
        f = vtk_to_numpy(whole.GetPointData().GetArray(array)).astype(np.float64)
        conn = vtk_to_numpy(whole.GetCells().GetConnectivityArray()).reshape(-1, 4)
        fv = f[conn]
        lo, hi = fv.min(axis=1), fv.max(axis=1)
        tol = 1e-6 * (f.max() - f.min())
        crossed = sum(int(np.count_nonzero((lo < v - tol) & (hi > v + tol))) for v in args.split)
        print("split: %d tets, %d crossed by an isovalue; volume %.10g -> %.10g"
              % (whole.GetNumberOfCells(), crossed, vol_in, vol_out), flush=True)
        if whole.GetNumberOfCells() != ntets or crossed or not abs(vol_out - vol_in) <= 1e-9 * abs(vol_in):
            print("FAIL: the split mesh is not split along the isovalues or lost volume", flush=True)
            failed = True
for ref in args.reference if tv.rank() == 0 else []:
    e = vs.rmse(args.output, ref)
    print("RMSE %.6f (%.3f/255) against %s" % (e, e * 255, ref), flush=True)
    if not (e <= args.tolerance):
        print("FAIL: RMSE %.6f > %.6f" % (e, args.tolerance), flush=True)
        failed = True
if failed:
    sys.exit(1)
