"""Small helpers for TetViz pipelines in Python."""

import os

__all__ = ["data_dir", "real_data", "embedded_data", "tet_mesh", "diagonal", "frame_camera", "render_reference",
           "rgba8_difference", "write_panels"]


def data_dir():
    """Folder of the real datasets: $TETVIZ_DATA, else ../shared/data next to the
    source tree; None when neither exists."""
    env = os.environ.get("TETVIZ_DATA")
    if env and os.path.isdir(env):
        return env
    from . import _config

    if os.path.isdir(_config.DATA_DIR):
        return os.path.normpath(_config.DATA_DIR)
    return None


def real_data(name):
    """Full path of a real dataset, or None."""
    d = data_dir()
    if d is None:
        return None
    p = os.path.join(d, name)
    return p if os.path.exists(p) else None


def embedded_data(name):
    """Full path of a dataset the project generates itself (Data/)."""
    from . import _config

    return os.path.join(_config.EMBEDDED_DATA_DIR, name)


def tet_mesh(path, split=6):
    """Reads any dataset tvDatasetReader reads and returns it as a tetrahedral
    vtkUnstructuredGrid (tvTetrahedralize; `split` 5 or 6 tets per hexahedron)."""
    from . import tvDatasetReader, tvTetrahedralize

    reader = tvDatasetReader()
    reader.SetFileName(path)
    tets = tvTetrahedralize()
    tets.SetInputConnection(reader.GetOutputPort())
    if split == 5:
        tets.SetTetsPerHexToFive()
    tets.Update()
    return tets.GetOutput()


def diagonal(dataset):
    """Length of the bounding-box diagonal of a dataset."""
    import math

    b = dataset.GetBounds()
    return math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)


def frame_camera(camera, dataset, azimuth=0.0, elevation=0.0, zoom=1.0):
    """Points a vtkCamera at the centre of the dataset from along +z, at the
    distance where the bounding sphere fills the view angle, then turns it by
    azimuth and elevation (degrees) and zooms."""
    import math

    b = dataset.GetBounds()
    c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    camera.SetFocalPoint(c)
    camera.SetPosition(c[0], c[1], c[2] + 0.5 * diagonal(dataset) / math.sin(math.radians(camera.GetViewAngle() / 2)))
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    camera.OrthogonalizeViewUp()
    if zoom != 1.0:
        camera.Zoom(zoom)
    return camera


def render_reference(grid, camera, volume_property, size, dtf=None, opacity_model=None):
    """Renders grid with the reference ray tracer (tvReferenceVolumeRenderer)
    at size x size, with the optional discontinuous transfer function dtf and
    opacity model (tvReferenceVolumeRenderer.ACCUMULATED, the default, or
    ATTENUATION); returns the renderer, updated (GetOutput(), GetLastRenderTime())."""
    import tetviz

    reference = tetviz.tvReferenceVolumeRenderer()
    if opacity_model is not None:
        reference.SetOpacityModel(opacity_model)
    reference.SetInputData(grid)
    reference.SetCamera(camera)
    reference.SetVolumeProperty(volume_property)
    if dtf is not None:
        reference.SetDiscontinuousTransferFunction(dtf)
    reference.SetSize(size, size)
    reference.Update()
    return reference


def rgba8_difference(a, b):
    """RMSE and largest difference, in 1/255, between the "RGBA8" arrays of two
    images of the same size (RenderToImage, tvReferenceVolumeRenderer)."""
    import math

    qa = a.GetPointData().GetArray("RGBA8")
    qb = b.GetPointData().GetArray("RGBA8")
    if qa is None or qb is None or qa.GetNumberOfValues() != qb.GetNumberOfValues():
        raise ValueError("rgba8_difference: both images need RGBA8 arrays of the same size")
    d = [abs(qa.GetValue(k) - qb.GetValue(k)) for k in range(qa.GetNumberOfValues())]
    return math.sqrt(sum(x * x for x in d) / len(d)), max(d)


def write_panels(images, path):
    """Writes the RGB of the "RGBA8" arrays of equally sized images side by
    side, left to right, into one PNG (over black)."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    dims = images[0].GetDimensions()
    w, h = dims[0], dims[1]
    rgb = vtkImageData()
    rgb.SetDimensions(len(images) * w, h, 1)
    rgb.AllocateScalars(3, 3)  # VTK_UNSIGNED_CHAR, 3 components
    s = rgb.GetPointData().GetScalars()
    for k, img in enumerate(images):
        if tuple(img.GetDimensions()[:2]) != (w, h):
            raise ValueError("write_panels: the images differ in size")
        q = img.GetPointData().GetArray("RGBA8")
        for j in range(h):
            for i in range(w):
                p = j * w + i
                o = j * len(images) * w + k * w + i
                for ch in range(3):
                    s.SetValue(3 * o + ch, q.GetValue(4 * p + ch))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(rgb)
    writer.Write()
