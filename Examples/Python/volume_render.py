#!/usr/bin/env python3
"""Example: direct volume rendering of a tetrahedral complex, no window needed.

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/volume_render.py [INPUT] [OUT.png]

tvProjectedTetrahedraMapper renders the tetrahedra in visibility order on the
CPU, exactly per pixel centre (the emission-absorption integral of the linear
scalar through the piecewise-linear transfer functions in closed form), into
a vtkImageData with RenderToImage; tvReferenceVolumeRenderer (a ray tracer
with adaptive quadrature) renders the same view, and the two images are
compared (thesis chapter 2.3).
"""
import math
import sys

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "volume_render.png"
size = 160

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.Update()
grid = tets.GetOutput()
lo, hi = grid.GetPointData().GetScalars().GetRange()
w = hi - lo

color = vtkColorTransferFunction()
color.AddRGBPoint(lo, 0.1, 0.2, 0.9)
color.AddRGBPoint(lo + 0.5 * w, 0.2, 0.9, 0.5)
color.AddRGBPoint(hi, 1.0, 0.3, 0.1)
opacity = vtkPiecewiseFunction()  # independent nodes: a peak between two colour nodes
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(lo + 0.3 * w, 0.5)
opacity.AddPoint(lo + 0.45 * w, 0.02)
opacity.AddPoint(hi, 1.0)
b = grid.GetBounds()
diag = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(diag / 30)

camera = vtkCamera()
c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
camera.SetFocalPoint(c)
camera.SetPosition(c[0], c[1], c[2] + 0.5 * diag / math.sin(math.radians(camera.GetViewAngle() / 2)))
camera.Azimuth(30)
camera.Elevation(20)
camera.OrthogonalizeViewUp()

mapper = tetviz.tvProjectedTetrahedraMapper()
mapper.SetInputData(grid)
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
image = vtkImageData()
if not mapper.RenderToImage(camera, volume, size, size, image):
    sys.exit(1)

reference = tetviz.tvReferenceVolumeRenderer()
reference.SetInputData(grid)
reference.SetCamera(camera)
reference.SetVolumeProperty(prop)
reference.SetSize(size, size)
reference.Update()

a = image.GetPointData().GetArray("RGBA8")
r = reference.GetOutput().GetPointData().GetArray("RGBA8")
diffs = [abs(a.GetValue(k) - r.GetValue(k)) for k in range(a.GetNumberOfValues())]
rmse = math.sqrt(sum(d * d for d in diffs) / len(diffs))
print(f"{grid.GetNumberOfCells()} tetrahedra, {size}x{size}: projected tetrahedra "
      f"{mapper.GetLastRenderTime():.3f} s ({mapper.GetLastNumberOfFragments()} fragments), "
      f"reference {reference.GetLastRenderTime():.3f} s; RMSE {rmse:.3f}/255, max {max(diffs)}/255")

rgb = vtkImageData()
rgb.SetDimensions(size, size, 1)
rgb.AllocateScalars(3, 3)  # VTK_UNSIGNED_CHAR, 3 components
s = rgb.GetPointData().GetScalars()
for p in range(size * size):
    for k in range(3):
        s.SetValue(3 * p + k, a.GetValue(4 * p + k))
writer = vtkPNGWriter()
writer.SetFileName(out)
writer.SetInputData(rgb)
writer.Write()
print("wrote", out)
sys.exit(0 if rmse <= 1.0 and max(diffs) <= 4 else 1)
