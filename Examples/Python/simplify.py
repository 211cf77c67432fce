#!/usr/bin/env python3
"""Example: simplify a volume dataset within a guaranteed field error (thesis chapter 5).

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/simplify.py [INPUT] [ERROR%] [OUT_PREFIX]

tvTetraRefine inserts the datum of largest error into a Delaunay mesh until every
datum is within ERROR % of the scalar range (thesis 5.3; grids are refined in
their (i,j,k) space, so a curvilinear grid keeps its shape within the warping
bound); tvTetraDecimate collapses edges of the full tetrahedral mesh while the
error stays within it (thesis 5.4). Both keep a subset of the input points, with
all their point data, and report the accuracy they reached in field data.
This example is also a test: it checks both results against the input.
"""
import sys

import numpy as np
import tetviz
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
error = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
prefix = sys.argv[3] if len(sys.argv) > 3 else "simplified"

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
reader.Update()
data = reader.GetOutputDataObject(0)
f = vtk_to_numpy(data.GetPointData().GetScalars()).astype(float)
span = f.max() - f.min()

refine = tetviz.tvTetraRefine()
refine.SetInputConnection(reader.GetOutputPort())
refine.SetMaximumError(error)
refine.SetMaximumWarping(error)

tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.SetTetsPerHex(6)
decimate = tetviz.tvTetraDecimate()
decimate.SetInputConnection(tets.GetOutputPort())
decimate.SetMaximumError(error)
decimate.SetMaximumWarping(error)

for name, alg in (("refine", refine), ("decimate", decimate)):
    alg.Update()
    out = alg.GetOutput()
    fd = out.GetFieldData()
    achieved = fd.GetArray("tvMaxError").GetValue(0)
    # Checks: within the bound, fewer points, every output point an input
    # point with its value, and no inverted or flat tetrahedron.
    assert 0 <= achieved <= error / 100 + 1e-12, f"{name}: error {achieved} above {error} %"
    assert 0 < out.GetNumberOfPoints() < data.GetNumberOfPoints()
    ids_name = "tvInputPointId" if out.GetPointData().GetArray("tvInputPointId") else "tvSourcePoint"
    ids = vtk_to_numpy(out.GetPointData().GetArray(ids_name))
    g = vtk_to_numpy(out.GetPointData().GetScalars()).astype(float)
    assert np.array_equal(g, f[ids]), f"{name}: the kept points lost their values"
    q = tetviz.tvMeshQuality()
    q.SetInputData(out)
    q.Update()
    assert q.GetClean(), f"{name}: the simplified mesh is not valid"
    print(f"{name:8s}: {data.GetNumberOfPoints()} -> {out.GetNumberOfPoints()} points "
          f"({100 * out.GetNumberOfPoints() / data.GetNumberOfPoints():.1f} %), {out.GetNumberOfCells()} tetrahedra, "
          f"max error {100 * achieved:.3f} % of the range ({achieved * span:.4g} in data units)")
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(f"{prefix}-{name}.vtu")
    w.SetInputData(out)
    w.Write()
print("checked: both within the bound, valid, every kept point with its input value")
