#!/usr/bin/env python3
"""Picture of a tetviz_bench_render run: each mapper's image of one dataset
(top row) and its difference from the reference, amplified 10x (bottom row),
every panel at half size.

    /usr/bin/python3 scripts/render_bench_panels.py BENCH_OUT DATASET OUT.png [VARIANT ...]

BENCH_OUT is the bench's --out folder (it holds DATASET-VARIANT.png); the
default variants are reference, tv-window, vtk-pt-power, raycast-preint,
raycast-linear and zsweep-linear (docs/images/bluntfin-mappers.png)."""
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

DEFAULT = ["reference", "tv-window", "vtk-pt-power", "raycast-preint", "raycast-linear", "zsweep-linear"]


def read_rgb(path):
    if not os.path.exists(path):
        sys.exit("render_bench_panels: %s not found (run tetviz_bench_render --out first)" % path)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


def half(a):
    a = a[: a.shape[0] // 2 * 2, : a.shape[1] // 2 * 2]
    return 0.25 * (a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2])


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    folder, dataset, out = argv[1], argv[2], argv[3]
    variants = argv[4:] or DEFAULT
    images = [read_rgb(os.path.join(folder, "%s-%s.png" % (dataset, v))) for v in variants]
    ref = read_rgb(os.path.join(folder, "%s-reference.png" % dataset))
    if any(a.shape != ref.shape for a in images):
        sys.exit("render_bench_panels: the images differ in size")
    top = np.concatenate([half(a) for a in images], axis=1)
    diff = np.concatenate([half(np.clip(10 * np.abs(a - ref), 0, 255)) for a in images], axis=1)
    rows = np.concatenate([diff, top], axis=0)  # VTK's row 0 is the bottom one
    h, w, _ = rows.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    img.GetPointData().SetScalars(numpy_to_vtk(np.ascontiguousarray(rows.reshape(-1, 3).round().astype(np.uint8)), deep=True))
    writer = vtkPNGWriter()
    writer.SetFileName(out)
    writer.SetInputData(img)
    writer.Write()
    print("wrote %s (%dx%d): %s" % (out, w, h, ", ".join(variants)))


if __name__ == "__main__":
    main(sys.argv)
