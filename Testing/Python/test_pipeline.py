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

    def test_helpers(self):
        # tet_mesh: 5 or 6 tets per hexahedron of c60.vti; diagonal and
        # frame_camera against the bounds; rgba8_difference and write_panels
        # on images with known pixels.
        import math
        import tempfile

        from vtkmodules.vtkIOImage import vtkPNGReader
        from vtkmodules.vtkRenderingCore import vtkCamera

        dims = c60().GetOutput().GetDimensions()
        hexes = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
        self.assertEqual(tetviz.tet_mesh(tetviz.embedded_data("c60.vti")).GetNumberOfCells(), 6 * hexes)
        grid = tetviz.tet_mesh(tetviz.embedded_data("c60.vti"), split=5)
        self.assertEqual(grid.GetNumberOfCells(), 5 * hexes)
        b = grid.GetBounds()
        self.assertAlmostEqual(tetviz.diagonal(grid), math.dist((b[0], b[2], b[4]), (b[1], b[3], b[5])))
        cam = tetviz.frame_camera(vtkCamera(), grid, azimuth=30, elevation=20)
        c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
        for k in range(3):
            self.assertAlmostEqual(cam.GetFocalPoint()[k], c[k])
        self.assertAlmostEqual(cam.GetDistance(),
                               0.5 * tetviz.diagonal(grid) / math.sin(math.radians(cam.GetViewAngle() / 2)))

        def image(values):
            from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

            img = vtkImageData()
            img.SetDimensions(2, 1, 1)
            a = vtkUnsignedCharArray()
            a.SetName("RGBA8")
            a.SetNumberOfComponents(4)
            for v in values:
                a.InsertNextValue(v)
            img.GetPointData().AddArray(a)
            return img

        x = image([10, 20, 30, 255, 0, 0, 0, 0])
        y = image([10, 20, 34, 255, 0, 0, 0, 0])
        rmse, worst = tetviz.rgba8_difference(x, y)
        self.assertEqual(worst, 4)
        self.assertAlmostEqual(rmse, math.sqrt(16 / 8))
        with self.assertRaises(ValueError):
            tetviz.rgba8_difference(x, vtkImageData())
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "panels.png")
            tetviz.write_panels([x, y], path)
            r = vtkPNGReader()
            r.SetFileName(path)
            r.Update()
            self.assertEqual(r.GetOutput().GetDimensions()[:2], (4, 1))
            s = r.GetOutput().GetPointData().GetScalars()
            self.assertEqual([s.GetValue(k) for k in range(12)], [10, 20, 30, 0, 0, 0, 10, 20, 34, 0, 0, 0])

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
