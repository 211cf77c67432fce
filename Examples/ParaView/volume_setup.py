"""The scene shared by volume.py (ParaView) and volume_reference.py (plain VTK):
the same data, maps, camera and image size, and the image comparison."""

FILE = "bluntfinxyz.bin"
ARRAY = "Density"
SIZE = (320, 240)
# (value, r, g, b) and (value, opacity): piecewise linear in RGB
COLORS = [(0.19, 0.0, 0.0, 1.0), (1.0, 0.0, 1.0, 1.0), (2.0, 0.0, 1.0, 0.0),
          (3.0, 1.0, 1.0, 0.0), (4.98, 1.0, 0.0, 0.0)]
OPACITIES = [(0.19, 0.0), (0.9, 0.02), (1.6, 0.25), (4.98, 0.6)]
UNIT_DISTANCE = 1.0
# DTF isosurfaces (--isosurface V): colour and opacity, shaded by a headlight
DTF_RGBA = (1.0, 1.0, 1.0, 0.6)
DTF_SHADING = 1


def unit_colors():
    """COLORS over [0, 1] (the same map over another scalar range)."""
    lo, hi = COLORS[0][0], COLORS[-1][0]
    return [((v - lo) / (hi - lo), r, g, b) for v, r, g, b in COLORS]


def unit_opacities():
    lo, hi = OPACITIES[0][0], OPACITIES[-1][0]
    return [((v - lo) / (hi - lo), a) for v, a in OPACITIES]


CAMERA = {"position": (3.27, -18.0, 14.0), "focal_point": (3.27, 4.16, 2.86),
          "view_up": (0.0, 0.45, 0.89), "view_angle": 30.0}


def coverage(png):
    """Share of the pixels with any colour (over the black background)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader

    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    a = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3]
    return float((a.sum(axis=1) > 0).mean())


def rmse(a_png, b_png):
    """Root mean square error of two PNG images' RGB in [0, 1]."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader

    def load(f):
        r = vtkPNGReader()
        r.SetFileName(f)
        r.Update()
        img = r.GetOutput()
        a = vtk_to_numpy(img.GetPointData().GetScalars()).astype(np.float64) / 255.0
        return img.GetDimensions(), a[:, :3]

    da, a = load(a_png)
    db, b = load(b_png)
    if da != db:
        raise SystemExit("FAIL: image sizes differ: %s %s" % (da, db))
    return float(np.sqrt(np.mean((a - b) ** 2)))
