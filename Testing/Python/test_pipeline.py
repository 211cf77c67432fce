#!/usr/bin/env python3
"""The tetviz Python package in a VTK pipeline (run with /usr/bin/python3).

Checks real properties: tetrahedra per hexahedron, conformity (every
internal face shared by two tets), volume preserved, point data unchanged,
and agreement with VTK's own vtkDataSetTriangleFilter on the count.
"""
import os
import sys
import unittest

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy

import numpy as np


def c60():
    r = vtkXMLImageDataReader()
    r.SetFileName(tetviz.embedded_data("c60.vti"))
    r.Update()
    return r


class PipelineTest(unittest.TestCase):
    def test_classes_present(self):
        for name in ("tvTetrahedralize", "tvMeshQuality", "tvTetGenMesh", "tvDatasetReader"):
            self.assertTrue(hasattr(tetviz, name), name)

    def test_tetrahedralize_and_validate(self):
        r = c60()
        img = r.GetOutput()
        dims = img.GetDimensions()
        hexes = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
        for per in (5, 6):
            tet = tetviz.tvTetrahedralize()
            tet.SetInputConnection(r.GetOutputPort())
            tet.SetTetsPerHex(per)
            q = tetviz.tvMeshQuality()
            q.SetInputConnection(tet.GetOutputPort())
            q.Update()
            self.assertEqual(q.GetNumberOfTets(), per * hexes)
            self.assertTrue(q.GetClean(), q.GetSummary())
            self.assertEqual(q.GetNumberOfNonManifoldFaces(), 0)
            # conforming: 4 faces per tet = 2 * internal + boundary
            self.assertEqual(4 * q.GetNumberOfTets(), 2 * q.GetNumberOfInternalFaces() + q.GetNumberOfBoundaryFaces())
            sp = img.GetSpacing()
            box = (dims[0] - 1) * sp[0] * (dims[1] - 1) * sp[1] * (dims[2] - 1) * sp[2]
            self.assertAlmostEqual(q.GetTotalVolume() / box, 1.0, places=9)
            out = q.GetOutput()
            a = vtk_to_numpy(img.GetPointData().GetScalars())
            b = vtk_to_numpy(out.GetPointData().GetArray(img.GetPointData().GetScalars().GetName()))
            np.testing.assert_array_equal(a, b)
            flags = vtk_to_numpy(out.GetCellData().GetArray("tvCellFlags"))
            self.assertEqual(int(flags.max()), 0)

    def test_same_count_as_vtk(self):
        r = c60()
        vtk_tri = vtkDataSetTriangleFilter()
        vtk_tri.SetInputConnection(r.GetOutputPort())
        vtk_tri.TetrahedraOnlyOn()
        vtk_tri.Update()
        tet = tetviz.tvTetrahedralize()
        tet.SetInputConnection(r.GetOutputPort())
        tet.SetTetsPerHex(5)
        tet.Update()
        self.assertEqual(tet.GetOutput().GetNumberOfCells(), vtk_tri.GetOutput().GetNumberOfCells())

    def test_bad_input_reports_error(self):
        q = tetviz.tvMeshQuality()
        q.RepairOn()
        from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
        from vtkmodules.vtkCommonCore import vtkPoints
        g = vtkUnstructuredGrid()
        p = vtkPoints()
        for x in ((0, 0, 0), (1, 0, 0), (0, 1, 0)):
            p.InsertNextPoint(x)
        g.SetPoints(p)
        g.InsertNextCell(5, 3, [0, 1, 2])  # a triangle: not a tetrahedron
        q.SetInputData(g)
        errors = []
        q.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
        q.Update()
        self.assertEqual(q.GetNumberOfNonTetCells(), 1)
        self.assertTrue(errors, "repair of a non-tetrahedral mesh must report an error")


if __name__ == "__main__":
    unittest.main()
