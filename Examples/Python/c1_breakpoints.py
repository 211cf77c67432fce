#!/usr/bin/env python3
"""Example: vertex colours and splitting at C1 breakpoints (thesis 4.3, 4.3.1).

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/c1_breakpoints.py [INPUT] [OUT.png]

A renderer that evaluates the transfer function at the vertices only and
interpolates the colours linearly inside each tetrahedron (the hardware model
of the thesis; tvProjectedTetrahedraMapper's VERTEX_COLORS mode) loses the
kinks of the function that fall inside a tetrahedron. The colour error Q of
each tetrahedron (the largest difference, weighted by opacity, between the
function and its vertex interpolation at a breakpoint) says where: the
tetrahedra with Q above a threshold, at most a budget of them, are split at
their worst breakpoint on the fly. The picture has three panels: vertex
colours without C1 splitting, with every tetrahedron of Q > 0 split, and the
reference ray tracer evaluating the function exactly; the RMSE of both against
the reference is printed, and the example fails unless the splitting helps.
"""
import sys

import tetviz
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")
out = sys.argv[2] if len(sys.argv) > 2 else "c1_breakpoints.png"
size = 200

grid = tetviz.tet_mesh(src)
lo, hi = grid.GetPointData().GetScalars().GetRange()
w = hi - lo

# A transfer function with sharp kinks: a narrow opacity peak and colour
# nodes between the opacity nodes.
color = vtkColorTransferFunction()
color.AddRGBPoint(lo, 0.1, 0.2, 0.8)
color.AddRGBPoint(lo + 0.3 * w, 0.2, 0.9, 0.4)
color.AddRGBPoint(lo + 0.55 * w, 1.0, 0.9, 0.2)
color.AddRGBPoint(hi, 0.9, 0.2, 0.1)
opacity = vtkPiecewiseFunction()
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(lo + 0.2 * w, 0.05)
opacity.AddPoint(lo + 0.35 * w, 2.0)
opacity.AddPoint(lo + 0.5 * w, 0.1)
opacity.AddPoint(hi, 0.6)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(tetviz.diagonal(grid) / 25)

# No discontinuities: the DTF is the property's functions (its base); the
# mapper needs one for the vertex-colour mode.
dtf = tetviz.tvDiscontinuousTransferFunction()

camera = tetviz.frame_camera(vtkCamera(), grid, azimuth=20, elevation=35, zoom=1.2)

mapper = tetviz.tvProjectedTetrahedraMapper()
mapper.SetInputData(grid)
mapper.SetDiscontinuousTransferFunction(dtf)
mapper.SetDiscontinuityRenderingToVertexColors()
# The thesis's vertex-colour model interpolates the extinction linearly: this
# example runs in VTK's unstructured-grid convention (tau = a / u), where the
# extinction has kinks only at the nodes. In the documented model (ACCUMULATED,
# tau = -ln(1 - a) / u, the default; opacities 2.0 and 1.5 are opaque there)
# -ln(1 - a) is curved between the nodes: the mapper's table cuts it into
# hundreds of linear pieces, Q is largest at one of them and a single split per
# tetrahedron removes little of the error (measured on c60 with the peak at
# 0.95: RMSE 13.2/255 vertex colours, 11.7/255 with C1 splitting). Mapper and
# reference agree in both models (tetviz render --compare); what is left open
# is the C1 split for a curved extinction (issue 15).
mapper.SetOpacityModelToAttenuation()
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

images = {}
for name, threshold in (("vertex", -1.0), ("vertex+C1", 0.0)):
    mapper.SetC1Threshold(threshold)
    img = vtkImageData()
    if not mapper.RenderToImage(camera, volume, size, size, img):
        sys.exit(1)
    images[name] = img
    if threshold >= 0:
        print(f"{grid.GetNumberOfCells()} tetrahedra: {mapper.GetLastNumberOfC1Candidates()} with a colour error "
              f"Q > {threshold} (largest {mapper.GetLastMaximumColorError():.3f}), "
              f"{mapper.GetLastNumberOfC1Split()} split at their worst breakpoint; "
              f"{mapper.GetLastRenderTime():.3f} s")

images["reference"] = tetviz.render_reference(
    grid, camera, prop, size, dtf, opacity_model=tetviz.tvReferenceVolumeRenderer.ATTENUATION).GetOutput()

rmse = {name: tetviz.rgba8_difference(images[name], images["reference"])[0] for name in ("vertex", "vertex+C1")}
print(f"RMSE against the reference: vertex colours {rmse['vertex']:.3f}/255, "
      f"with C1 splitting {rmse['vertex+C1']:.3f}/255")

# Three panels side by side, over black.
tetviz.write_panels([images["vertex"], images["vertex+C1"], images["reference"]], out)
print("wrote", out, "(vertex colours | with C1 splitting | reference)")
sys.exit(0 if rmse["vertex+C1"] < 0.5 * rmse["vertex"] else 1)
