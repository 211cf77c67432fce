#!/usr/bin/env python3
"""Example: split a tetrahedral mesh along isosurfaces (thesis chapter 4) and write it.

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/split.py [INPUT] [OUT.vtu]

tvTetraSplit cuts every tetrahedron crossed by the isovalues into the blocks
between consecutive values and each block into tetrahedra, from the generated
splitting tables (tetviz/TetSplit.h); the new points lie on the mesh edges and
are shared by the tetrahedra around each edge, so the output is a conforming
mesh. Each output tetrahedron carries its source cell (tvSourceCell) and its
block (tvBlock: the interval between consecutive values it lies in); the
isosurface facets are the second output.
"""
import sys

import numpy as np
import tetviz
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "split.vtu"

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.Update()
lo, hi = tets.GetOutput().GetPointData().GetScalars().GetRange()

split = tetviz.tvTetraSplit()
split.SetInputConnection(tets.GetOutputPort())
values = [lo + f * (hi - lo) for f in (0.15, 0.27, 0.30)]  # the thesis's Table 4.1 thresholds
for i, v in enumerate(values):
    split.SetValue(i, v)
split.Update()

blocks = vtk_to_numpy(split.GetOutput().GetCellData().GetArray("tvBlock"))
print(f"{tets.GetOutput().GetNumberOfCells()} tetrahedra, {split.GetNumberOfSplitTets()} crossed: "
      f"{split.GetNumberOfPieces()} after splitting "
      f"(overhead factor {split.GetNumberOfPieces() / tets.GetOutput().GetNumberOfCells():.2f}), "
      f"{split.GetNumberOfNewPoints()} new points, {split.GetNumberOfFacets()} isosurface facets")
for b in range(len(values) + 1):
    print(f"  block {b}: {(blocks == b).sum()} tetrahedra")


# Check the result (this example is also a test): the split is conforming, so
# it keeps the volume; every tetrahedron of block b has its scalars between
# the values bounding b; every facet vertex lies on one of the isosurfaces.
def volume(grid):
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
    ids = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    a, b, c, d = (pts[ids[:, k]] for k in range(4))
    return np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6.0, ids


v_in, _ = volume(tets.GetOutput())
v_out, ids = volume(split.GetOutput())
assert abs(v_out - v_in) <= 1e-9 * v_in, f"volume changed by the split: {v_in} -> {v_out}"
s = vtk_to_numpy(split.GetOutput().GetPointData().GetScalars()).astype(float)
eps = 1e-9 * (hi - lo)
bounds = [lo - eps] + values + [hi + eps]
for b in range(len(values) + 1):
    sb = s[ids[blocks == b]]
    if sb.size:
        assert sb.min() >= bounds[b] - eps and sb.max() <= bounds[b + 1] + eps, \
            f"block {b}: scalars {sb.min()}..{sb.max()} outside [{bounds[b]}, {bounds[b + 1]}]"
facets = split.GetOutput(1)
fs = vtk_to_numpy(facets.GetPointData().GetScalars()).astype(float)
assert facets.GetNumberOfCells() == split.GetNumberOfFacets() > 0
assert np.min(np.abs(fs[:, None] - np.array(values)[None, :]), axis=1).max() <= eps, "a facet off the isosurfaces"
print(f"checked: volume {v_out:.6g} kept, every block within its values, every facet on an isosurface")

w = vtkXMLUnstructuredGridWriter()
w.SetFileName(out)
w.SetInputConnection(split.GetOutputPort(0))
w.Write()
fw = vtkXMLPolyDataWriter()
fw.SetFileName(out.rsplit(".", 1)[0] + "-facets.vtp")
fw.SetInputConnection(split.GetOutputPort(1))
fw.Write()
print("wrote", out, "and", fw.GetFileName())
