"""Variable resolution in ParaView (thesis 6.3, 6.5): a focus sphere and a
transfer function on one multiresolution model.

  scripts/pvbatch.sh [-np N] Examples/ParaView/multires_focus.py --file Data/c60.vti

Pipeline: TetVizReader -> TetVizMultiresBuild (Refine) -> TetVizMultiresExtract
with UseFocus (FocusCenter, FocusRadius, FocusError), then with
UseTransferFunction (an opacity band of the data's scalar opacity function),
and with the reader as its Data input (MeasureAccuracy).

Checks (exit status 1 on a failure), the error measured here against the
input with VTK's point location (simplify_check.py): with the focus, every
datum inside the sphere is within FocusError and every other within Error,
with more tetrahedra than the uniform level at Error and fewer than at
FocusError; with the transfer function, every datum of non-zero opacity is
within TransferFunctionError, every other within Error; the filter's own
measurement (tvMeasuredError) is within Error; a Data input that is not the
model's data is an error (no output).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
import simplify_check as sc  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--file", default="c60.vti", help="dataset (a path, or a name in $TETVIZ_DATA)")
ap.add_argument("--array", default="density")
ap.add_argument("--error", type=float, default=4.0, help="accuracy outside, percent")
ap.add_argument("--fine", type=float, default=0.5, help="accuracy inside the focus / where visible, percent")
ap.add_argument("--other", default="sphere_field.vti", help="a dataset the model was not built from")
args = ap.parse_args()

tv.load_plugin()
fname = os.path.abspath(args.file) if os.path.exists(args.file) else tv.data_file(args.file)
reader = simple.TetVizReader(FileName=fname, DistributeStructured=0)
scalars = ["POINTS", args.array]
model = simple.TetVizMultiresBuild(Input=reader, Scalars=scalars, Method="Refine", LimitError=args.fine)
model.UpdatePipeline()
original = sc.fetch_input(reader)
pts = np.array([original.GetPoint(i) for i in range(original.GetNumberOfPoints())], dtype=np.float64)
f = vtk_to_numpy(original.GetPointData().GetArray(args.array)).astype(np.float64)
lo, hi = float(f.min()), float(f.max())
b = original.GetBounds()
center = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
radius = 0.3 * max(b[1] - b[0], b[3] - b[2], b[5] - b[4])

extract = simple.TetVizMultiresExtract(Input=model, Error=args.fine)
extract.UpdatePipeline()
fine_tets = extract.GetDataInformation().GetNumberOfCells()
extract.Error = args.error
extract.UpdatePipeline()
coarse_tets = extract.GetDataInformation().GetNumberOfCells()
ok = True


def check(cond, msg):
    global ok
    if not cond:
        print("FAIL: " + msg, flush=True)
        ok = False


def errors_of(proxy):
    proxy.UpdatePipeline()
    out = tv.fetch_all(proxy)
    e, _ = sc.datum_errors(original, out)
    return e, out


# focus: fine inside the sphere, coarse outside
extract.FocusCenter = center
extract.FocusRadius = radius
extract.FocusError = args.fine
extract.UseFocus = 1
e, out = errors_of(extract)
ntets = extract.GetDataInformation().GetNumberOfCells()
if tv.rank() == 0:
    inside = np.sum((pts - np.array(center)) ** 2, axis=1) <= radius * radius
    tol = 1e-6
    print("focus: ranks %d tets %d (uniform %g %%: %d, %g %%: %d) worst inside %.4f %% outside %.4f %% (%d data inside)"
          % (tv.ranks(), ntets, args.error, coarse_tets, args.fine, fine_tets, e[inside].max(), e[~inside].max(),
             int(inside.sum())), flush=True)
    check(inside.sum() > 10, "no data inside the sphere")
    check(e[inside].max() <= args.fine * (1 + tol) + 1e-9, "inside the sphere %.6f %% > %g %%" % (e[inside].max(), args.fine))
    check(e.max() <= args.error * (1 + tol) + 1e-9, "outside %.6f %% > %g %%" % (e.max(), args.error))
    check(coarse_tets < ntets < fine_tets, "focus %d tets, uniform %d .. %d" % (ntets, coarse_tets, fine_tets))
extract.UseFocus = 0

# transfer function: fine where the opacity band shows the field
otf = simple.GetOpacityTransferFunction(args.array)
otf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.4 * (hi - lo), 0.0, 0.5, 0.0, lo + 0.5 * (hi - lo), 0.8, 0.5, 0.0,
              lo + 0.6 * (hi - lo), 0.0, 0.5, 0.0, hi, 0.0, 0.5, 0.0]
extract.TransferFunction = otf
extract.TransferFunctionError = args.fine
extract.UseTransferFunction = 1
e, out = errors_of(extract)
ntets = extract.GetDataInformation().GetNumberOfCells()
if tv.rank() == 0:
    visible = (f > lo + 0.4 * (hi - lo)) & (f < lo + 0.6 * (hi - lo))
    tol = 1e-6
    print("transfer function: tets %d worst visible %.4f %% other %.4f %% (%d data visible)"
          % (ntets, e[visible].max(), e[~visible].max(), int(visible.sum())), flush=True)
    check(visible.sum() > 10, "no visible data")
    check(e[visible].max() <= args.fine * (1 + tol) + 1e-9, "visible data %.6f %% > %g %%" % (e[visible].max(), args.fine))
    check(e.max() <= args.error * (1 + tol) + 1e-9, "other data %.6f %% > %g %%" % (e.max(), args.error))
    check(coarse_tets < ntets < fine_tets, "transfer function %d tets, uniform %d .. %d" % (ntets, coarse_tets, fine_tets))
extract.UseTransferFunction = 0

# the model's own data: measured within Error; other data: refused
extract.Data = reader
extract.MeasureAccuracy = 1
extract.UpdatePipeline()
out = tv.fetch_all(extract)
if tv.rank() == 0:
    m = out.GetFieldData().GetArray("tvMeasuredError")
    check(m is not None and 0 <= m.GetValue(0) <= args.error / 100 * (1 + 1e-9), "measured %s" % (m and m.GetValue(0)))
    print("measured by the filter: %.4f %%" % (100 * m.GetValue(0) if m else float("nan")), flush=True)
other = simple.TetVizReader(FileName=os.path.abspath(args.other) if os.path.exists(args.other) else tv.data_file(args.other), DistributeStructured=0)
extract.Data = other
extract.UpdatePipeline()
n = extract.GetDataInformation().GetNumberOfCells()
if tv.rank() == 0:
    check(n == 0, "other data: %d tets (expected the error and no output)" % n)
    print("other data: %d tets (refused)" % n, flush=True)
if not ok:
    sys.exit(1)
print("PASS", flush=True)
