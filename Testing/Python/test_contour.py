#!/usr/bin/env python3
"""Isosurfaces from Python: tvIntervalTreeContour and tvIntervalTree in VTK pipelines."""
import unittest

import numpy as np
import tetviz
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkContour3DLinearGrid
from vtkmodules.vtkIOXML import vtkXMLImageDataReader


def mesh():
    r = vtkXMLImageDataReader()
    r.SetFileName(tetviz.embedded_data("c60.vti"))
    t = tetviz.tvTetrahedralize()
    t.SetInputConnection(r.GetOutputPort())
    t.Update()
    return t.GetOutput()


class ContourTest(unittest.TestCase):
    def test_against_vtk(self):
        g = mesh()
        lo, hi = g.GetPointData().GetScalars().GetRange()
        c = tetviz.tvIntervalTreeContour()
        c.SetInputData(g)
        v = vtkContour3DLinearGrid()
        v.SetInputData(g)
        for f in (0.1, 0.3, 0.5, 0.7, 0.9):
            q = lo + f * (hi - lo) + 1e-7
            c.SetValue(0, q)
            c.Update()
            v.SetValue(0, q)
            v.Update()
            self.assertEqual(c.GetOutput().GetNumberOfPolys(), v.GetOutput().GetNumberOfPolys(), q)
            # the interpolated scalar on the surface is the isovalue
            s = vtk_to_numpy(c.GetOutput().GetPointData().GetScalars())
            np.testing.assert_allclose(s, q, rtol=0, atol=1e-6)
        self.assertEqual(c.GetNumberOfTreeBuilds(), 1)

    def test_normal_mode_triangle_average(self):
        """NormalMode TRIANGLE_AVERAGE through the wrapping: unit normals, the
        brute-force mean of the incident triangles' unit normals."""
        g = mesh()
        lo, hi = g.GetPointData().GetScalars().GetRange()
        c = tetviz.tvIntervalTreeContour()
        self.assertEqual(c.GetNormalMode(), tetviz.tvIntervalTreeContour.VERTEX_GRADIENTS)
        c.SetNormalModeToTriangleAverage()
        self.assertEqual(c.GetNormalModeAsString(), "TriangleAverage")
        c.SetInputData(g)
        c.SetValue(0, lo + 0.4 * (hi - lo) + 1e-7)
        c.Update()
        out = c.GetOutput()
        x = vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
        n = vtk_to_numpy(out.GetPointData().GetNormals()).astype(np.float64)
        conn = vtk_to_numpy(out.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        tn = np.cross(x[conn[:, 1]] - x[conn[:, 0]], x[conn[:, 2]] - x[conn[:, 0]])
        tn /= np.linalg.norm(tn, axis=1)[:, None]
        acc = np.zeros_like(x)
        for k in range(3):
            np.add.at(acc, conn[:, k], tn)
        acc /= np.linalg.norm(acc, axis=1)[:, None]
        np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-6)
        np.testing.assert_allclose(n, acc, atol=1e-5)  # float normals and points

    def test_tree_in_vtk_filter(self):
        g = mesh()
        tree = tetviz.tvIntervalTree()
        v = vtkContour3DLinearGrid()
        v.SetInputData(g)
        v.UseScalarTreeOn()
        v.SetScalarTree(tree)
        plain = vtkContour3DLinearGrid()
        plain.SetInputData(g)
        for q in (0.2, 0.5):
            v.SetValue(0, q)
            v.Update()
            plain.SetValue(0, q)
            plain.Update()
            self.assertEqual(v.GetOutput().GetNumberOfPolys(), plain.GetOutput().GetNumberOfPolys())
        self.assertGreater(tree.GetNumberOfNodes(), 0)
        self.assertEqual(tree.GetNumberOfIntervals(), g.GetNumberOfCells())

    def test_source_cells(self):
        g = mesh()
        c = tetviz.tvIntervalTreeContour()
        c.SetInputData(g)
        c.SetValue(0, 0.4)
        c.Update()
        src = vtk_to_numpy(c.GetOutput().GetCellData().GetArray("tvSourceCell"))
        from vtkmodules.vtkCommonCore import vtkIdList
        l = vtkIdList()
        tree = tetviz.tvIntervalTree()
        tree.SetDataSet(g)
        tree.GetActiveCells(0.4, l)
        active = {l.GetId(i) for i in range(l.GetNumberOfIds())}
        # every triangle comes from a cell the tree reports active
        self.assertTrue(set(src.tolist()) <= active)


if __name__ == "__main__":
    unittest.main()
