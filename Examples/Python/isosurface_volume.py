#!/usr/bin/env python3
"""Example: isosurfaces inside a volume and a discontinuous transfer function.

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/isosurface_volume.py [INPUT] [OUT.png]

Thesis chapter 4: drawing an isosurface facet before or after the tetrahedron
that contains it is wrong either way; tvProjectedTetrahedraMapper splits every
crossed tetrahedron on the fly along the isosurfaces (tables, no extra
storage) and composites the pieces and the facets in their local depth order.
A tvDiscontinuousTransferFunction holds the isosurfaces (AddIsosurface) and
jumps of the volume's colour/opacity (AddJump, AddDiscontinuity). The picture
has three panels: the split rendering, the trivial one (no split, facet behind
its tetrahedron, the jump applied at the vertices), and the reference ray
tracer evaluating the same function exactly; the RMSE of both against the
reference is printed, and the example fails if the split one is above 1/255.
"""
import sys

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "isosurface_volume.png"
size = 200

grid = tetviz.tet_mesh(src)
lo, hi = grid.GetPointData().GetScalars().GetRange()
w = hi - lo

# The volume: a faint colour ramp.
color = vtkColorTransferFunction()
color.AddRGBPoint(lo, 0.1, 0.2, 0.8)
color.AddRGBPoint(lo + 0.4 * w, 0.3, 0.8, 0.5)
color.AddRGBPoint(hi, 0.9, 0.3, 0.1)
opacity = vtkPiecewiseFunction()
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(lo + 0.15 * w, 0.05)
opacity.AddPoint(lo + 0.5 * w, 0.4)
opacity.AddPoint(hi, 0.8)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(tetviz.diagonal(grid) / 25)

# The DTF: the property's functions are its base; a jump of the volume at
# 0.2 of the range (blue, faint -> yellow, dense) and two shaded isosurfaces.
dtf = tetviz.tvDiscontinuousTransferFunction()
dtf.AddJump(lo + 0.2 * w, [0.1, 0.3, 0.9, 0.02], [1.0, 0.8, 0.1, 0.6])
dtf.AddIsosurface(lo + 0.45 * w, 1.0, 1.0, 1.0, 0.5)
dtf.AddIsosurface(lo + 0.7 * w, 0.9, 0.2, 0.2, 0.8)
dtf.ShadingOn()
dtf.SetSpecular(0.15)

camera = tetviz.frame_camera(vtkCamera(), grid, azimuth=20, elevation=35, zoom=1.2)

mapper = tetviz.tvProjectedTetrahedraMapper()
mapper.SetInputData(grid)
mapper.SetDiscontinuousTransferFunction(dtf)
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

images = {}
for name, mode in (("split", mapper.SPLIT), ("trivial", mapper.TRIVIAL_FACET_BEHIND)):
    mapper.SetDiscontinuityRendering(mode)
    img = vtkImageData()
    if not mapper.RenderToImage(camera, volume, size, size, img):
        sys.exit(1)
    images[name] = img
    if name == "split":
        print(f"{grid.GetNumberOfCells()} tetrahedra: {mapper.GetLastNumberOfTetrahedraCrossed()} crossed by a "
              f"discontinuity, split into {mapper.GetLastNumberOfSplitPieces()} pieces on the fly; "
              f"{mapper.GetLastNumberOfIsosurfaceTriangles()} isosurface triangles; "
              f"{mapper.GetLastRenderTime():.3f} s")

images["reference"] = tetviz.render_reference(grid, camera, prop, size, dtf).GetOutput()

rmse = {name: tetviz.rgba8_difference(images[name], images["reference"])[0] for name in ("split", "trivial")}
print(f"RMSE against the reference: split {rmse['split']:.3f}/255, trivial {rmse['trivial']:.3f}/255")

# Three panels side by side, over black.
tetviz.write_panels([images["split"], images["trivial"], images["reference"]], out)
print("wrote", out, "(split | trivial | reference)")
sys.exit(0 if rmse["split"] <= 1.0 and rmse["trivial"] > rmse["split"] else 1)
