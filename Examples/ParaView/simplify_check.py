"""The error of a simplified mesh measured against its input, with VTK's own
point location (no TetViz code): shared by simplify.py and multires.py."""
import numpy as np
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import reference
from vtkmodules.vtkCommonDataModel import vtkGenericCell
from vtkmodules.vtkFiltersCore import vtkProbeFilter
from vtkmodules.vtkCommonDataModel import vtkCellLocator


def fetch_input(proxy):
    """Rank 0's output of the proxy (the TetViz reader puts the whole dataset there)."""
    proxy.UpdatePipeline()
    return sm.Fetch(proxy, 0)


def measure(original, simplified):
    """See datum_errors; the largest of them and the filter's report."""
    e, outside = datum_errors(original, simplified)
    err = float(np.max(e)) if len(e) else 0.0
    fd = simplified.GetFieldData()
    rep = fd.GetArray("tvMaxErrorPercent") or fd.GetArray("tvErrorPercent")
    return {"error": err, "reported": rep.GetValue(0) if rep is not None else float("nan"),
            "unlocated": outside, "tets": simplified.GetNumberOfCells()}


def datum_errors(original, simplified):
    """Largest |f_simplified(p) - f(p)| over the input points p, in percent of
    the input's scalar range; the simplified field at p is VTK's linear
    interpolation in the tetrahedron containing p (vtkProbeFilter), or, for
    a point outside the simplified domain (allowed within the warping bound),
    at the closest point of the simplified mesh. Returns the error, the
    filter's own report (field data tvMaxErrorPercent, or tvErrorPercent of a
    level of detail), the number of points outside and the tet count.
    datum_errors: every input point's error (percent; numpy array) and the
    number of points outside."""
    scalars = original.GetPointData().GetScalars()
    name = scalars.GetName()
    f = vtk_to_numpy(scalars).astype(np.float64)
    if f.ndim > 1:
        f = f[:, 0]
    span = float(f.max() - f.min())
    probe = vtkProbeFilter()
    probe.SetInputData(original)
    probe.SetSourceData(simplified)
    probe.Update()
    out = probe.GetOutput()
    g = vtk_to_numpy(out.GetPointData().GetArray(name)).astype(np.float64)
    if g.ndim > 1:
        g = g[:, 0]
    valid = vtk_to_numpy(out.GetPointData().GetArray(probe.GetValidPointMaskArrayName())).astype(bool)
    outside = np.nonzero(~valid)[0]
    if len(outside):
        loc = vtkCellLocator()
        loc.SetDataSet(simplified)
        loc.BuildLocator()
        values = simplified.GetPointData().GetArray(name)
        cell = vtkGenericCell()
        closest = [0.0, 0.0, 0.0]
        for i in outside:
            cid, sub, d2 = reference(0), reference(0), reference(0.0)
            loc.FindClosestPoint(original.GetPoint(int(i)), closest, cell, cid, sub, d2)
            pc, w, cp = [0.0, 0.0, 0.0], [0.0] * 4, [0.0, 0.0, 0.0]
            cell.EvaluatePosition(closest, cp, reference(0), pc, reference(0.0), w)
            g[i] = sum(w[k] * values.GetComponent(cell.GetPointId(k), 0) for k in range(cell.GetNumberOfPoints()))
    e = 100.0 * np.abs(g - f) / span if span > 0 else np.zeros_like(f)
    return e, len(outside)
