#!/usr/bin/env python3
"""Example: three levels of detail of a multiresolution model side by side (thesis Figure 7.6).

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/multires_levels.py [INPUT [Q]] [OUT.png] [SIZE]

tvMultiresBuild records the refinement of the dataset down to the full
resolution (thesis 6.2: every tetrahedron that ever existed, with its life
interval of accuracy); tvMultiresExtract gives the level of detail at any
accuracy with one interval-tree query (here (0%, 0%), (1%, 1%) and (4%, 4%),
the rows of the thesis's Table 5.4); each level is volume-rendered by
tvProjectedTetrahedraMapper and the three images are written side by side,
finest on the left. Default input: the embedded C60 (Blunt Fin: pass
bluntfinxyz.bin and bluntfinq.bin; density, isovalue 1.244 as in the thesis).
Then tetviz.render_lod_turntable renders a short turntable within a frame
budget: coarse levels while the camera turns, the full resolution when it stops.

This example is also a test: the levels get smaller with the accuracy, each is
within its accuracy (the error the model reports), each image covers the
volume, the 1% image is closer to the full-resolution one than the 4% image,
and the turntable's still frame equals the 0% image.
"""
import sys
import time

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

args = sys.argv[1:]
src = args.pop(0) if args and not args[0].endswith(".png") else tetviz.embedded_data("c60.vti")
qfile = args.pop(0) if args and not args[0].endswith(".png") else None
out = args.pop(0) if args else "multires_levels.png"
size = int(args.pop(0)) if args else 160

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)
if qfile:
    reader.SetQFileName(qfile)
    reader.SetScalarFunctionNumber(100)  # density
reader.Update()
data = reader.GetOutputDataObject(0)
lo, hi = data.GetPointData().GetScalars().GetRange()
iso = 1.244 if qfile else 0.5 * (lo + hi)

t0 = time.perf_counter()
build = tetviz.tvMultiresBuild()
build.SetInputData(data)
build.SetMethodToRefine()
build.Update()
model = build.GetOutput()
print(f"model: {model.GetNumberOfCells()} tetrahedra ever, {build.GetNumberOfSteps()} steps, "
      f"{time.perf_counter() - t0:.2f} s")

w = hi - lo
color = vtkColorTransferFunction()
opacity = vtkPiecewiseFunction()
for x, r, g, b, a in ((0.0, 0.05, 0.2, 0.9, 0.0), (0.2, 0.2, 0.9, 0.6, 0.3), (0.3, 0.3, 0.9, 0.5, 0.05),
                      (0.55, 1.0, 0.95, 0.8, 0.6), (1.0, 0.9, 0.15, 0.05, 0.9)):
    color.AddRGBPoint(lo + x * w, r, g, b)
    opacity.AddPoint(lo + x * w, a)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(tetviz.diagonal(model) / 40)
camera = tetviz.frame_camera(vtkCamera(), model, azimuth=30, elevation=20, zoom=1.2)

extract = tetviz.tvMultiresExtract()
extract.SetInputData(model)
images, tets, errors = [], [], []
for accuracy in (0.0, 1.0, 4.0):
    extract.SetError(accuracy)
    extract.Update()
    level = extract.GetOutput()
    contour = tetviz.tvIntervalTreeContour()
    contour.SetInputData(level)
    contour.SetValue(0, iso)
    contour.Update()
    mapper = tetviz.tvProjectedTetrahedraMapper()
    grid = level.NewInstance()
    grid.DeepCopy(level)
    mapper.SetInputData(grid)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    image = vtkImageData()
    if not mapper.RenderToImage(camera, volume, size, size, image):
        sys.exit(1)
    images.append(image)
    tets.append(level.GetNumberOfCells())
    errors.append(100 * extract.GetLevelError())
    print(f"({accuracy:g}%, {accuracy:g}%): {level.GetNumberOfPoints()} vertices, {level.GetNumberOfCells()} tetrahedra, "
          f"{contour.GetOutput().GetNumberOfCells()} triangles at {iso:g}, level error {errors[-1]:.3f} %, "
          f"extracted in {extract.GetExtractSeconds():.4f} s, rendered in {mapper.GetLastRenderTime():.3f} s")

tetviz.write_panels(images, out)
print("wrote", out)

ok = True


def check(cond, what):
    global ok
    if not cond:
        print("FAILED:", what)
        ok = False


check(tets[0] > tets[1] > tets[2] > 0, f"the levels do not get smaller: {tets}")
check(all(e <= a + 1e-9 for e, a in zip(errors, (0.0, 1.0, 4.0))), f"a level above its accuracy: {errors}")
for k, img in enumerate(images):
    q = img.GetPointData().GetArray("RGBA8")
    covered = sum(1 for p in range(size * size) if q.GetValue(4 * p + 3) > 0)
    check(covered > size * size // 10, f"panel {k} covers only {covered} pixels")
rmse1, _ = tetviz.rgba8_difference(images[1], images[0])
rmse4, _ = tetviz.rgba8_difference(images[2], images[0])
print(f"RMSE against the full resolution: 1% {rmse1:.2f}/255, 4% {rmse4:.2f}/255")
check(0 < rmse1 < rmse4, "the 1% image is not closer to the full resolution than the 4% one")

# Levels of detail while the camera turns: 8 moving frames, then the still
# frame. The frame times recorded are a cost model's (1 ms + 2 us per tet, a
# stand-in for the clock so that this check does not depend on the machine),
# the budget the cost of the 1% level: the moving frames settle near its size.
def cost(tets):
    return 1e-3 + 2e-6 * tets


frames, still = tetviz.render_lod_turntable(model, prop, camera, size, cost(tets[1]), frames=8, initial_tets=tets[2],
                                            frame_seconds=lambda level, s: cost(level.GetNumberOfCells()))
print("turntable: " + ", ".join(str(f["tets"]) for f in frames[:-1]) + f" tets moving; still {frames[-1]['tets']}")
check(all(f["tets"] < tets[0] for f in frames[:-1]), "a moving frame at full resolution")
check(all(cost(f["tets"]) <= cost(tets[1]) + 1e-12 for f in frames[1:-1]), "a moving frame over the budget")
check(frames[-1]["tets"] == tets[0] and not frames[-1]["moving"], "the still frame is not the full resolution")
_, worst = tetviz.rgba8_difference(still, images[0])
check(worst <= 1, f"the still frame differs from the full-resolution image by {worst}/255")
sys.exit(0 if ok else 1)
