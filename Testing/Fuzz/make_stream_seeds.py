#!/usr/bin/env python3
"""Writes the seed corpus of the model_stream fuzz harness (issue 13) into
corpus/model_stream/seed-*: small multiresolution models of VTK's analytic
"wavelet" (a refinement of 8^3 to 2 %, a decimation of 6^3 to 10 %) as .tvstream in the
compact layout (version 3) and the plain one (version 2), and damaged compact
streams: cut inside a chunk, a chunk's record count and compressed bytes
changed with the checksum made to match, the header's fragment count off by
one. Deterministic.

    PYTHONPATH=build/python /usr/bin/python3 Testing/Fuzz/make_stream_seeds.py
"""
import os
import struct

import tetviz
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "model_stream")


def fnv1a(b):
    h = 2166136261
    for c in b:
        h = ((h ^ c) * 16777619) & 0xFFFFFFFF
    return h


def records(data):
    out, at = [], 8
    while at + 4 <= len(data):
        n = struct.unpack_from("<I", data, at)[0]
        if n == 0xFFFFFFFF:
            break
        out.append(at)
        at += 8 + n
    return out


def reseal(b, at):
    n = struct.unpack_from("<I", b, at)[0]
    struct.pack_into("<I", b, at + 4 + n, fnv1a(bytes(b[at + 4:at + 4 + n])))


def stream(model, compact):
    path = os.path.join(OUT, "tmp.tvstream")
    w = tetviz.tvMultiresModelWriter()
    w.SetInputData(model)
    w.SetFileName(path)
    w.SetCompact(compact)
    w.SetChunkBytes(4096)
    assert w.Write() == 1
    data = open(path, "rb").read()
    os.remove(path)
    return data


def save(name, data):
    with open(os.path.join(OUT, "seed-" + name), "wb") as f:
        f.write(bytes(data))


def main():
    os.makedirs(OUT, exist_ok=True)
    grid = vtkRTAnalyticSource()
    grid.SetWholeExtent(0, 7, 0, 7, 0, 7)
    refine = tetviz.tvMultiresBuild()
    refine.SetInputConnection(grid.GetOutputPort())
    refine.SetMethodToRefine()
    refine.SetLimitError(2.0)
    refine.Update()
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(0, 5, 0, 5, 0, 5)
    tets = tetviz.tvTetrahedralize()
    tets.SetInputConnection(src.GetOutputPort())
    decimate = tetviz.tvMultiresBuild()
    decimate.SetInputConnection(tets.GetOutputPort())
    decimate.SetMethodToDecimate()
    decimate.SetLimitError(10.0)
    decimate.Update()
    for name, m in (("refine", refine.GetOutput()), ("decimate", decimate.GetOutput())):
        save(name + "-plain.tvstream", stream(m, False))
        c = stream(m, True)
        save(name + "-compact.tvstream", c)
        rec = records(c)
        k = rec[len(rec) // 2]
        n = struct.unpack_from("<I", c, k)[0]
        save(name + "-compact-cut-in-chunk.tvstream", c[: k + 4 + n // 2])
        for what, at in (("count", k + 8), ("compressed", k + 4 + 12 + n // 3)):
            b = bytearray(c)
            b[at] ^= 0x08
            reseal(b, k)
            save(f"{name}-compact-damaged-{what}.tvstream", b)
        b = bytearray(c)
        h = rec[0]
        off = h + 4 + 4 + 4 + 8 + 8 + 8
        struct.pack_into("<q", b, off, struct.unpack_from("<q", b, off)[0] - 1)
        reseal(b, h)
        save(name + "-compact-wrong-fragment-count.tvstream", b)


if __name__ == "__main__":
    main()
