#!/usr/bin/env python3
"""Writes the seed corpora of the reader fuzz harnesses (issue 16) into
corpus/read_<format>/seed-*: small datasets of every flavour each reader
takes (legacy ASCII and binary, XML ASCII / inline binary / appended raw,
base64 and compressed, SLC with and without run-length encoding, PLOT3D with
and without Fortran record markers, raw volumes), written by VTK's own
writers where VTK has one. Deterministic; crash inputs found by fuzzing are
added next to them as crash-* files and must stay.

    /usr/bin/python3 Testing/Fuzz/make_seeds.py
"""
import os
import struct
import sys

from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkFloatArray, vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_TETRA, VTK_TRIANGLE, VTK_VERTEX, vtkCellArray,
                                           vtkImageData, vtkPolyData, vtkRectilinearGrid, vtkStructuredGrid,
                                           vtkUnstructuredGrid)
from vtkmodules.vtkIOLegacy import (vtkDataWriter, vtkPolyDataWriter, vtkRectilinearGridWriter,
                                    vtkStructuredGridWriter, vtkStructuredPointsWriter, vtkUnstructuredGridWriter)
from vtkmodules.vtkIOXML import (vtkXMLImageDataWriter, vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter)

HERE = os.path.dirname(os.path.abspath(__file__))


def out(harness, name):
    d = os.path.join(HERE, "corpus", harness)
    os.makedirs(d, exist_ok=True)
    return os.path.join(d, "seed-" + name)


def point_array(name, n, comps=1, cls=vtkDoubleArray):
    a = cls()
    a.SetName(name)
    a.SetNumberOfComponents(comps)
    a.SetNumberOfTuples(n)
    for i in range(n):
        for c in range(comps):
            a.SetComponent(i, c, 0.25 * i - 0.5 * c)
    return a


def ugrid():
    g = vtkUnstructuredGrid()
    p = vtkPoints()
    for xyz in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (2, 0, 0), (3, 0, 0), (3, 1, 0), (2, 1, 0),
                (2, 0, 1), (3, 0, 1), (3, 1, 1), (2, 1, 1)]:
        p.InsertNextPoint(*xyz)
    g.SetPoints(p)
    g.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
    g.InsertNextCell(VTK_TETRA, 4, [1, 2, 3, 4])
    g.InsertNextCell(VTK_HEXAHEDRON, 8, [5, 6, 7, 8, 9, 10, 11, 12])
    g.GetPointData().SetScalars(point_array("scalars", 13))
    g.GetPointData().AddArray(point_array("vectors", 13, 3, vtkFloatArray))
    g.GetCellData().AddArray(point_array("cellid", 3, 1, vtkIntArray))
    return g


def polydata():
    pd = vtkPolyData()
    p = vtkPoints()
    for xyz in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]:
        p.InsertNextPoint(*xyz)
    pd.SetPoints(p)
    v = vtkCellArray()
    for i in range(5):
        v.InsertNextCell(1, [i])
    t = vtkCellArray()
    t.InsertNextCell(3, [0, 1, 2])
    t.InsertNextCell(3, [1, 2, 3])
    pd.SetVerts(v)
    pd.SetPolys(t)
    pd.GetPointData().SetScalars(point_array("scalars", 5))
    return pd


def image(dims=(3, 3, 2)):
    im = vtkImageData()
    im.SetDimensions(*dims)
    im.SetSpacing(0.5, 1, 2)
    im.SetOrigin(-1, 0, 1)
    n = dims[0] * dims[1] * dims[2]
    im.GetPointData().SetScalars(point_array("scalars", n, 1, vtkFloatArray))
    return im


def sgrid():
    sg = vtkStructuredGrid()
    sg.SetDimensions(3, 2, 2)
    p = vtkPoints()
    for k in range(2):
        for j in range(2):
            for i in range(3):
                p.InsertNextPoint(i + 0.1 * j, j, k + 0.05 * i)
    sg.SetPoints(p)
    sg.GetPointData().SetScalars(point_array("scalars", 12))
    return sg


def rgrid():
    rg = vtkRectilinearGrid()
    rg.SetDimensions(3, 2, 2)
    for setter, vals in ((rg.SetXCoordinates, [0, 1, 3]), (rg.SetYCoordinates, [0, 2]), (rg.SetZCoordinates, [0, 1])):
        a = vtkDoubleArray()
        for v in vals:
            a.InsertNextValue(v)
        setter(a)
    rg.GetPointData().SetScalars(point_array("scalars", 12))
    return rg


def legacy():
    writers = [("ugrid", vtkUnstructuredGridWriter, ugrid), ("poly", vtkPolyDataWriter, polydata),
               ("points", vtkStructuredPointsWriter, image), ("sgrid", vtkStructuredGridWriter, sgrid),
               ("rgrid", vtkRectilinearGridWriter, rgrid)]
    for name, cls, make in writers:
        for binary in (False, True):
            for version in ("42", "51"):
                if version == "51" and name not in ("ugrid", "poly"):
                    continue  # the same layout as 4.2 for structured data
                w = cls()
                w.SetInputData(make())
                w.SetFileName(out("read_vtk", "%s-%s-v%s.vtk" % (name, "bin" if binary else "ascii", version)))
                if version == "42":
                    w.SetFileVersion(vtkDataWriter.VTK_LEGACY_READER_VERSION_4_2)
                w.SetFileTypeToBinary() if binary else w.SetFileTypeToASCII()
                w.Write()


def xml():
    for harness, cls, make in (("read_vtu", vtkXMLUnstructuredGridWriter, ugrid),
                               ("read_vtp", vtkXMLPolyDataWriter, polydata),
                               ("read_vti", vtkXMLImageDataWriter, image)):
        ext = harness[-3:]
        for mode, setup in (("ascii", lambda w: (w.SetDataModeToAscii(), w.SetCompressorTypeToNone())),
                            ("binary", lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToNone())),
                            ("binary-zlib", lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToZLib())),
                            ("appended-raw", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(),
                                                        w.SetCompressorTypeToNone())),
                            ("appended-zlib", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(),
                                                         w.SetCompressorTypeToZLib())),
                            ("appended-base64-lz4", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOn(),
                                                               w.SetCompressorTypeToLZ4())),
                            ("appended-uint64-raw", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(),
                                                               w.SetCompressorTypeToNone(), w.SetHeaderTypeToUInt64()))):
            w = cls()
            w.SetInputData(make())
            setup(w)
            w.SetFileName(out(harness, "%s.%s" % (mode, ext)))
            w.Write()


def damaged_compressed():
    """Compressed .vtu files whose cell offsets VTK's own writer wrote damaged
    (the last offset 10^11, one decreasing): VTK would size the connectivity
    from that last offset (an 800 GB allocation); tvReadXMLCells refuses them.
    Written as damaged-*, the damage kept by every mutation that spares it."""
    for mode, setup in (("appended-zlib", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(),
                                                     w.SetCompressorTypeToZLib())),
                        ("appended-base64-lz4", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOn(),
                                                           w.SetCompressorTypeToLZ4())),
                        ("binary-lzma", lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToLZMA()))):
        for damage, index, value in (("last-offset", 3, 10 ** 11), ("decreasing-offset", 2, 3)):
            g = ugrid()
            g.GetCells().GetOffsetsArray().SetTuple1(index, value)
            w = vtkXMLUnstructuredGridWriter()
            w.SetInputData(g)
            setup(w)
            w.SetFileName(os.path.join(HERE, "corpus", "read_vtu", "damaged-%s-%s.vtu" % (mode, damage)))
            w.Write()


def slc():
    def write(name, dims, compressed, icon=(1, 1)):
        nx, ny, nz = dims
        head = "11111 %d %d %d 8\n1.0 1.0 1.0\n0 0 0 %d\n%d %d X" % (nx, ny, nz, 1 if compressed else 0, icon[0],
                                                                      icon[1])
        b = bytearray(head.encode())
        b += bytes((i * 7) % 256 for i in range(3 * icon[0] * icon[1]))
        for z in range(nz):
            plane = bytes(((x + 2 * y + 3 * z) * 10) % 256 for y in range(ny) for x in range(nx))
            if not compressed:
                b += plane
                continue
            runs = bytearray()
            i = 0
            while i < len(plane):  # one run of equal values, then one literal run, alternating
                j = i
                while j < len(plane) and plane[j] == plane[i] and j - i < 127:
                    j += 1
                if j - i > 1:
                    runs += bytes([j - i, plane[i]])
                else:
                    k = min(len(plane), i + 5)
                    runs += bytes([0x80 | (k - i)]) + plane[i:k]
                    j = k
                i = j
            runs += bytes([0])
            b += ("%d X" % len(runs)).encode() + runs
        open(out("read_slc", name + ".slc"), "wb").write(bytes(b))

    write("rle", (4, 3, 3), True)
    write("rle-icon", (3, 3, 2), True, (2, 2))
    write("plain", (4, 3, 2), False)


def plot3d():
    nx, ny, nz = 3, 2, 2
    n = nx * ny * nz
    xyz = [float(i % nx) for i in range(n)] + [float((i // nx) % ny) for i in range(n)] + \
          [float(i // (nx * ny)) for i in range(n)]
    q = [1.0 + 0.1 * i for i in range(n)] + [0.5] * n + [0.1] * n + [0.0] * n + [2.5 + 0.01 * i for i in range(n)]

    def rec(payload, fortran):
        return (struct.pack("<i", len(payload)) + payload + struct.pack("<i", len(payload))) if fortran else payload

    for fortran in (False, True):
        for multi in (False, True):
            g = b""
            s = b""
            if multi:
                g += rec(struct.pack("<i", 1), fortran)
                s += rec(struct.pack("<i", 1), fortran)
            g += rec(struct.pack("<3i", nx, ny, nz), fortran) + rec(struct.pack("<%df" % (3 * n), *xyz), fortran)
            s += rec(struct.pack("<3i", nx, ny, nz), fortran) + rec(struct.pack("<4f", 0.5, 0.0, 100.0, 0.0), fortran)
            s += rec(struct.pack("<%df" % (5 * n), *q), fortran)
            name = "%s%s" % ("fortran" if fortran else "c", "-multi" if multi else "")
            for function in (0, 2):
                open(out("read_plot3d", "%s-f%d" % (name, function)), "wb").write(
                    struct.pack("<IB", len(g), function) + g + s)
    g = struct.pack("<3i", nx, ny, nz) + struct.pack("<%df" % (3 * n), *xyz)
    open(out("read_plot3d", "grid-only"), "wb").write(struct.pack("<IB", len(g), 3) + g)


def raw():
    open(out("read_raw", "uint8-inferred"), "wb").write(bytes([0, 0]) + bytes(range(27)))
    open(out("read_raw", "float32-dims"), "wb").write(bytes([6, 1]) + struct.pack("<3H", 2, 3, 2) +
                                                      struct.pack("<12f", *[0.5 * i for i in range(12)]))
    open(out("read_raw", "uint16-inferred"), "wb").write(bytes([2, 0]) + struct.pack("<8H", *range(8)))


if __name__ == "__main__":
    legacy()
    xml()
    damaged_compressed()
    slc()
    plot3d()
    raw()
    sys.exit(0)
