#!/usr/bin/env python3
"""Example: exact visibility order of the tetrahedra of a mesh (thesis chapter 3).

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/visibility_sort.py [INPUT] [OUTPUT.vtu]

Reads a dataset (default: the embedded analytic C60 field), splits it into
tetrahedra, lifts it once (tvPowerLifting: the power sphere of every cell is
stored as the cell array "PowerSphere"), and sorts the cells back to front
with tvPowerDiagramSort, the sort vtkProjectedTetrahedraMapper accepts through
SetVisibilitySort. Writes the lifted mesh when OUTPUT is given: a saved mesh
sorts without solving again.
"""
import sys

import tetviz
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
from vtkmodules.vtkCommonMath import vtkMatrix4x4
from vtkmodules.vtkRenderingCore import vtkCamera
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the OpenGL class behind vtkProjectedTetrahedraMapper)

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
lifting = tetviz.tvPowerLifting()
lifting.SetInputConnection(tets.GetOutputPort())
lifting.Update()
grid = lifting.GetOutput()
print(grid.GetNumberOfCells(), "tetrahedra:", lifting.GetMessage())

if len(sys.argv) > 2:
    w = vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(sys.argv[2])
    w.Write()

# One frame, driven the way the projected-tetrahedra mapper does it.
sort = tetviz.tvPowerDiagramSort()
camera = vtkCamera()
b = grid.GetBounds()
centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
camera.SetFocalPoint(centre)
camera.SetPosition(centre[0] + 3 * (b[1] - b[0]), centre[1] + 2 * (b[3] - b[2]), centre[2] + (b[5] - b[4]))
sort.SetInput(grid)
sort.SetCamera(camera)
sort.SetModelTransform(vtkMatrix4x4())
sort.SetDirectionToBackToFront()
sort.InitTraversal()
order = []
cells = sort.GetNextCells()
while cells is not None:
    order.extend(cells.GetValue(i) for i in range(cells.GetNumberOfValues()))
    cells = sort.GetNextCells()
print("sorted", len(order), "cells in %.1f ms" % (1e3 * sort.GetLastSortSeconds()),
      "with", "the power sort" if sort.GetLastMethod() == tetviz.tvPowerDiagramSort.POWER else "MPVO",
      "(stored spheres)" if sort.GetUsedStoredSpheres() else "")

# The same object plugs into VTK's projected-tetrahedra mapper.
mapper = vtkProjectedTetrahedraMapper()
mapper.SetVisibilitySort(sort)

ok = (lifting.GetProjectivity() == 1 and sorted(order) == list(range(grid.GetNumberOfCells()))
      and sort.GetUsedStoredSpheres())
sys.exit(0 if ok else 1)
