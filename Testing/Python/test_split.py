#!/usr/bin/env python3
"""Tetrahedron splitting from Python (thesis chapter 4): tvTetraSplit in a VTK pipeline."""
import unittest

import numpy as np
import tetviz
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLImageDataReader


def mesh():
    r = vtkXMLImageDataReader()
    r.SetFileName(tetviz.embedded_data("c60.vti"))
    t = tetviz.tvTetrahedralize()
    t.SetInputConnection(r.GetOutputPort())
    t.Update()
    return t.GetOutput()


def volumes(g):
    pts = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    cells = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(-1, 4)
    p = pts[cells]
    return np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0


class SplitTest(unittest.TestCase):
    def test_split_c60(self):
        g = mesh()
        lo, hi = g.GetPointData().GetScalars().GetRange()
        values = [lo + f * (hi - lo) for f in (0.25, 0.5, 0.75)]
        s = tetviz.tvTetraSplit()
        s.SetInputData(g)
        for i, v in enumerate(values):
            s.SetValue(i, v)
        s.Update()
        out = s.GetOutput()
        self.assertEqual(out.GetNumberOfCells(), s.GetNumberOfPieces())
        self.assertGreater(s.GetNumberOfSplitTets(), 0)
        # volume conserved, every piece positive
        vin, vout = volumes(g), volumes(out)
        self.assertTrue(np.all(vout > 0))
        self.assertAlmostEqual(vout.sum() / vin.sum(), 1.0, places=10)
        # pieces per source cell sum to the source cell
        src = vtk_to_numpy(out.GetCellData().GetArray("tvSourceCell"))
        np.testing.assert_allclose(np.bincount(src, weights=vout, minlength=len(vin)), vin, rtol=1e-9, atol=0)
        # each piece within its interval
        block = vtk_to_numpy(out.GetCellData().GetArray("tvBlock"))
        f = vtk_to_numpy(out.GetPointData().GetScalars()).astype(float)
        cells = vtk_to_numpy(out.GetCells().GetConnectivityArray()).reshape(-1, 4)
        fmin, fmax = f[cells].min(axis=1), f[cells].max(axis=1)
        bounds = np.array([-np.inf] + values + [np.inf])
        tol = 1e-6 * (hi - lo)  # float scalars
        self.assertTrue(np.all(fmin >= bounds[block] - tol))
        self.assertTrue(np.all(fmax <= bounds[block + 1] + tol))
        # facets on their values
        facets = s.GetFacetsOutput()
        self.assertEqual(facets.GetNumberOfCells(), s.GetNumberOfFacets())
        idx = vtk_to_numpy(facets.GetCellData().GetArray("tvContourIndex"))
        self.assertEqual(sorted(set(idx.tolist())), [0, 1, 2])

    def test_pipeline_and_errors(self):
        s = tetviz.tvTetraSplit()
        r = vtkXMLImageDataReader()
        r.SetFileName(tetviz.embedded_data("c60.vti"))
        t = tetviz.tvTetrahedralize()
        t.SetInputConnection(r.GetOutputPort())
        s.SetInputConnection(t.GetOutputPort())
        s.SetValue(0, 0.5)
        s.GenerateFacetsOff()
        s.Update()
        self.assertGreater(s.GetOutput().GetNumberOfCells(), t.GetOutput().GetNumberOfCells())
        self.assertEqual(s.GetFacetsOutput().GetNumberOfCells(), 0)


if __name__ == "__main__":
    unittest.main()
