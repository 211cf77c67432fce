#!/usr/bin/env python3
"""The progressive model stream from Python (thesis 6.2, docs/MULTIRES_STREAM.md):
tvMultiresModelWriter in its compact layout (the default) and its plain one read
back by tvMultiresModelReader to the same model; a compact file cut inside a
chunk loads the model up to the last whole chunk; a damaged file is refused."""
import os
import tempfile
import unittest

import numpy as np
import tetviz
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import vtkXMLImageDataReader


def model():
    r = vtkXMLImageDataReader()
    r.SetFileName(tetviz.embedded_data("c60.vti"))
    b = tetviz.tvMultiresBuild()
    b.SetInputConnection(r.GetOutputPort())
    b.SetMethodToRefine()
    b.SetLimitError(1.0)
    b.Update()
    return b.GetOutput()


def write(m, path, compact):
    w = tetviz.tvMultiresModelWriter()
    w.SetInputData(m)
    w.SetFileName(path)
    w.SetCompact(compact)
    assert w.Write() == 1
    return w


def read(path):
    r = tetviz.tvMultiresModelReader()
    errors = []
    r.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    r.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    r.SetFileName(path)
    r.Update()
    return r, errors


def arrays(g):
    cells = vtk_to_numpy(g.GetCells().GetConnectivityArray())
    pts = vtk_to_numpy(g.GetPoints().GetData())
    cd = g.GetCellData()
    return cells, pts, [vtk_to_numpy(cd.GetArray(n)) for n in ("tvCreatedBy", "tvDestroyedBy", "tvBorn", "tvDies")]


class StreamTest(unittest.TestCase):
    def test_compact_plain_prefix_damage(self):
        m = model()
        with tempfile.TemporaryDirectory() as tmp:
            c, p = os.path.join(tmp, "compact.tvstream"), os.path.join(tmp, "plain.tvstream")
            wc, wp = write(m, c, True), write(m, p, False)
            self.assertLess(3 * wc.GetBytesWritten(), wp.GetBytesWritten())
            self.assertGreater(wc.GetNumberOfChunks(), 3)
            rc, ec = read(c)
            rp, ep = read(p)
            self.assertEqual((ec, ep), ([], []))
            self.assertEqual((rc.GetVersion(), rp.GetVersion()), (3, 2))
            self.assertTrue(rc.GetComplete())
            a, b = arrays(rc.GetOutput()), arrays(rp.GetOutput())
            self.assertTrue(np.array_equal(a[0], b[0]))
            self.assertTrue(np.array_equal(a[1], b[1]))
            for x, y in zip(a[2], b[2]):
                self.assertTrue(np.array_equal(x, y))
            self.assertEqual(rc.GetOutput().GetNumberOfCells(), m.GetNumberOfCells())
            # cut inside the last chunk: the model up to the chunk before it
            data = open(c, "rb").read()
            cut = os.path.join(tmp, "cut.tvstream")
            open(cut, "wb").write(data[: len(data) - 20])
            r, e = read(cut)
            self.assertEqual(e, [])
            self.assertFalse(r.GetComplete())
            self.assertLess(r.GetNumberOfFragmentsRead(), rc.GetNumberOfFragmentsRead())
            self.assertGreater(r.GetOutput().GetNumberOfCells(), 0)
            ex = tetviz.tvMultiresExtract()
            ex.SetInputConnection(r.GetOutputPort())
            ex.SetError(0.0)
            ex.Update()
            self.assertGreater(ex.GetOutput().GetNumberOfCells(), 0)
            # a flipped byte inside a chunk: an error, an empty output
            bad = bytearray(data)
            bad[len(data) // 2] ^= 0x21
            open(cut, "wb").write(bytes(bad))
            r, e = read(cut)
            self.assertGreater(len(e), 0)
            self.assertEqual(r.GetOutput().GetNumberOfCells(), 0)


if __name__ == "__main__":
    unittest.main()
