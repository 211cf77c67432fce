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
import sys

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "volume_render.png"
size = 160

grid = tetviz.tet_mesh(src)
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
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(tetviz.diagonal(grid) / 30)

camera = tetviz.frame_camera(vtkCamera(), grid, azimuth=30, elevation=20)

mapper = tetviz.tvProjectedTetrahedraMapper()
mapper.SetInputData(grid)
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
image = vtkImageData()
if not mapper.RenderToImage(camera, volume, size, size, image):
    sys.exit(1)

reference = tetviz.render_reference(grid, camera, prop, size)

rmse, worst = tetviz.rgba8_difference(image, reference.GetOutput())
print(f"{grid.GetNumberOfCells()} tetrahedra, {size}x{size}: projected tetrahedra "
      f"{mapper.GetLastRenderTime():.3f} s ({mapper.GetLastNumberOfFragments()} fragments), "
      f"reference {reference.GetLastRenderTime():.3f} s; RMSE {rmse:.3f}/255, max {worst}/255")

tetviz.write_panels([image], out)
print("wrote", out)
sys.exit(0 if rmse <= 1.0 and worst <= 4 else 1)
