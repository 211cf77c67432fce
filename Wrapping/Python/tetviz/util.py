"""Small helpers for TetViz pipelines in Python."""

import os

__all__ = ["data_dir", "real_data", "embedded_data", "tet_mesh", "diagonal", "frame_camera", "render_reference",
           "rgba8_difference", "write_panels", "render_lod_turntable"]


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


def render_lod_turntable(model, volume_property, camera, size, budget, frames=36, still_error=0.0,
                         initial_tets=20000, clock=None, on_frame=None, frame_seconds=None):
    """Interactive rendering with levels of detail (thesis 6.1) over a turntable:
    `frames` moving frames (the camera turns 360/frames degrees a frame), each
    the finest level of the multiresolution `model` (tvMultiresBuild's output
    or a model file read back) that tvMultiresLevelOfDetail expects to render
    within `budget` seconds, calibrated from the frames so far (each
    candidate level's fragments estimated in the frame's view first); then the still
    frame at `still_error` percent (0: full resolution) from the view of frame
    0, where the turntable stops. Rendered by
    tvProjectedTetrahedraMapper.RenderToImage at size x size (MPVO sort).
    `clock` (default time.perf_counter) is called around each render;
    `frame_seconds(level, seconds)`, when given, returns the seconds recorded
    for the calibration instead (e.g. a cost model, for a test that must not
    depend on the machine); `on_frame(index, moving, level, image)` sees
    every frame. Returns
    (frames, still_image): one dict per frame (moving, tets, max_tets,
    error_percent, seconds, estimated_fragments) and a copy of the still frame's image."""
    import time

    import tetviz
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkUnstructuredGrid
    from vtkmodules.vtkRenderingCore import vtkCamera, vtkVolume

    clock = clock or time.perf_counter
    extract = tetviz.tvMultiresExtract()
    extract.SetInputData(model)
    lod = tetviz.tvMultiresLevelOfDetail()
    lod.SetExtract(extract)
    lod.SetFrameBudget(budget)
    lod.SetStillError(still_error)
    lod.SetInitialNumberOfTets(initial_tets)
    mapper = tetviz.tvProjectedTetrahedraMapper()
    if hasattr(tetviz, "tvPowerDiagramSort"):
        sort = tetviz.tvPowerDiagramSort()
        sort.SetMethodToMPVO()
        sort.BackgroundLiftingOff()
        mapper.SetVisibilitySort(sort)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property)
    image = vtkImageData()
    level = vtkUnstructuredGrid()
    view = vtkCamera()
    lod.SetCamera(view)  # the next frame's view (set up before each SelectLevel)
    lod.SetViewSize(size, size)
    out = []
    stamp = [0]
    for k in range(frames + 1):
        moving = k < frames
        view.DeepCopy(camera)
        if moving and k > 0:  # the still frame: the view of frame 0 again, where the turntable stops
            view.Azimuth(360.0 * k / frames)
            view.OrthogonalizeViewUp()
        selected = lod.SelectLevel(moving)
        if selected is None:
            raise RuntimeError("render_lod_turntable: the level-of-detail extraction failed")
        if selected.GetMTime() != stamp[0]:
            level.ShallowCopy(selected)
            stamp[0] = selected.GetMTime()
        mapper.SetInputData(level)
        t0 = clock()
        if not mapper.RenderToImage(view, volume, size, size, image):
            raise RuntimeError("render_lod_turntable: render failed")
        seconds = clock() - t0
        if frame_seconds is not None:
            seconds = frame_seconds(level, seconds)
            lod.RecordFrame(seconds)  # an injected cost model: its seconds, not the mapper's fragments
        else:
            lod.RecordFrame(seconds, float(mapper.GetLastNumberOfFragments()))
        out.append({"moving": moving, "tets": lod.GetLastNumberOfTets(), "max_tets": lod.GetLastMaximumNumberOfTets(),
                    "error_percent": lod.GetLastError(), "seconds": seconds,
                    "estimated_fragments": lod.GetLastEstimatedFragments()})
        if on_frame is not None:
            on_frame(k, moving, level, image)
    still = vtkImageData()
    still.DeepCopy(image)
    return out, still
