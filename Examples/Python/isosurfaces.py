#!/usr/bin/env python3
"""Example: several transparent isosurfaces of a tetrahedral complex, rendered to PNG.

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/isosurfaces.py [INPUT] [OUT.png]

tvIntervalTreeContour extracts three isosurfaces at once (interval-tree search,
marching tetrahedra with three-value classification, solid-angle-weighted
gradient normals: thesis chapter 2.2); they are drawn with VTK, the inner one
opaque and the outer ones translucent (depth peeling). Needs an X display
(Debian's VTK renders through X; run it under scripts/xvfb.sh).
"""
import sys

import tetviz
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkWindowToImageFilter)
from vtkmodules.vtkIOImage import vtkPNGWriter
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL backend)
import vtkmodules.vtkInteractionStyle  # noqa: F401

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "isosurfaces.png"

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.Update()
lo, hi = tets.GetOutput().GetPointData().GetScalars().GetRange()

fractions = (0.15, 0.35, 0.6)
contour = tetviz.tvIntervalTreeContour()
contour.SetInputConnection(tets.GetOutputPort())
for i, f in enumerate(fractions):
    contour.SetValue(i, lo + f * (hi - lo))
contour.Update()
surface = contour.GetOutput()
print(f"{surface.GetNumberOfPolys()} triangles for {len(fractions)} isovalues, "
      f"{contour.GetLastNumberOfActiveCells()} active cells, tree depth {contour.GetTreeDepth()}")

ren = vtkRenderer()
ren.SetBackground(1, 1, 1)
colours = ((0.23, 0.30, 0.75), (0.86, 0.86, 0.86), (0.71, 0.02, 0.15))
opacities = (0.25, 0.45, 1.0)
from vtkmodules.vtkFiltersCore import vtkThreshold  # noqa: E402
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter  # noqa: E402
counts = []
for i in range(len(fractions)):
    # one actor per isovalue: the triangles whose tvContourIndex is i
    th = vtkThreshold()
    th.SetInputData(surface)
    th.SetInputArrayToProcess(0, 0, 0, 1, "tvContourIndex")  # 1: cell data
    th.SetLowerThreshold(i)
    th.SetUpperThreshold(i)
    geo = vtkGeometryFilter()
    geo.SetInputConnection(th.GetOutputPort())
    geo.Update()
    counts.append(geo.GetOutput().GetNumberOfPolys())
    m = vtkPolyDataMapper()
    m.SetInputConnection(geo.GetOutputPort())
    m.ScalarVisibilityOff()
    a = vtkActor()
    a.SetMapper(m)
    a.GetProperty().SetColor(*colours[i])
    a.GetProperty().SetOpacity(opacities[i])
    a.GetProperty().SetSpecular(0.3)
    ren.AddActor(a)
ren.SetUseDepthPeeling(1)
ren.SetMaximumNumberOfPeels(8)
ren.ResetCamera()
ren.GetActiveCamera().Azimuth(30)
ren.GetActiveCamera().Elevation(20)
ren.GetActiveCamera().Zoom(1.3)

win = vtkRenderWindow()
win.SetOffScreenRendering(1)
win.SetSize(640, 480)
win.SetAlphaBitPlanes(1)
win.SetMultiSamples(0)
win.AddRenderer(ren)
win.Render()
grab = vtkWindowToImageFilter()
grab.SetInput(win)
grab.Update()
w = vtkPNGWriter()
w.SetFileName(out)
w.SetInputConnection(grab.GetOutputPort())
w.Write()
print("wrote", out)

# honest checks when run as a test: nested surfaces (the higher the value,
# the smaller the C60 shell), and the picture is not empty
img = grab.GetOutput()
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
px = vtk_to_numpy(img.GetPointData().GetScalars())
covered = (px[:, :3] < 250).any(axis=1).mean()
print(f"triangles per isovalue {counts}, {100 * covered:.1f}% of the pixels covered")
ok = counts[0] > counts[1] > counts[2] > 0 and sum(counts) == surface.GetNumberOfPolys() and covered > 0.05
sys.exit(0 if ok else 1)
