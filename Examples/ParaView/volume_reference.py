"""The reference image of volume.py rendered by plain VTK 9.1 with the TetViz
VTK build (tvProjectedTetrahedraMapper; PYTHONPATH=<build>/python):

  /usr/bin/python3 Examples/ParaView/volume_reference.py OUT.png [--isosurface V] [--split V]

Same data, maps, camera and size as volume.py (volume_setup.py): the ParaView
representation must render what the mapper renders.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volume_setup as vs  # noqa: E402
import tetviz  # noqa: E402,F401
from tetviz.tvIO import tvDatasetReader  # noqa: E402
from tetviz.tvFiltersMesh import tvTetrahedralize  # noqa: E402
from tetviz.tvFiltersSplit import tvTetraSplit  # noqa: E402
from tetviz.tvRenderingVolume import tvProjectedTetrahedraMapper, tvDiscontinuousTransferFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401

ap = argparse.ArgumentParser()
ap.add_argument("output")
ap.add_argument("--isosurface", type=float, action="append", default=[])
ap.add_argument("--split", type=float, action="append", default=[])
args = ap.parse_args()

data = os.environ.get("TETVIZ_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data"))
reader = tvDatasetReader()
reader.SetFileName(os.path.join(data, vs.FILE))
reader.SetScalarFunctionNumber(100)
tets = tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.SetTetsPerHex(6)
if args.split:
    split = tvTetraSplit()
    split.SetInputConnection(tets.GetOutputPort())
    split.SetInputArrayToProcess(0, 0, 0, 0, vs.ARRAY)
    for i, v in enumerate(args.split):
        split.SetValue(i, v)
    tets = split
mapper = tvProjectedTetrahedraMapper()
mapper.SetInputConnection(tets.GetOutputPort())
mapper.SetScalarModeToUsePointFieldData()
mapper.SelectScalarArray(vs.ARRAY)
ctf = vtkColorTransferFunction()
for v, r, g, b in vs.COLORS:
    ctf.AddRGBPoint(v, r, g, b)
otf = vtkPiecewiseFunction()
for v, a in vs.OPACITIES:
    otf.AddPoint(v, a)
prop = vtkVolumeProperty()
prop.SetColor(ctf)
prop.SetScalarOpacity(otf)
prop.SetScalarOpacityUnitDistance(vs.UNIT_DISTANCE)
prop.SetInterpolationTypeToLinear()
if args.isosurface:
    dtf = tvDiscontinuousTransferFunction()
    dtf.SetShading(vs.DTF_SHADING)
    for v in args.isosurface:
        dtf.AddIsosurface(v, *vs.DTF_RGBA)
    mapper.SetDiscontinuousTransferFunction(dtf)
vol = vtkVolume()
vol.SetMapper(mapper)
vol.SetProperty(prop)
ren = vtkRenderer()
ren.SetBackground(0, 0, 0)
ren.AddVolume(vol)
win = vtkRenderWindow()
win.SetOffScreenRendering(1)
win.SetSize(*vs.SIZE)
win.AddRenderer(ren)
cam = ren.GetActiveCamera()
cam.SetPosition(*vs.CAMERA["position"])
cam.SetFocalPoint(*vs.CAMERA["focal_point"])
cam.SetViewUp(*vs.CAMERA["view_up"])
cam.SetViewAngle(vs.CAMERA["view_angle"])
ren.ResetCameraClippingRange()
win.Render()
w2i = vtkWindowToImageFilter()
w2i.SetInput(win)
w2i.ReadFrontBufferOff()
w2i.Update()
png = vtkPNGWriter()
png.SetFileName(args.output)
png.SetInputConnection(w2i.GetOutputPort())
png.Write()
print("reference", args.output, "tets", tets.GetOutputDataObject(0).GetNumberOfCells())
