// Shared by the rendering tests and the render, split and multires benches
// (which add this folder to their include path): a camera framing a
// bounding box, and the volume property of piecewise-linear functions they
// build. VTK only (no gtest), so the benches can include it.
#pragma once

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkPiecewiseFunction.h>
#include <vtkSmartPointer.h>
#include <vtkVolumeProperty.h>

#include <cmath>

namespace tvtest
{
/// Half the diagonal of the box b: the radius of its bounding sphere.
inline double boundsRadius(const double b[6])
{
  return 0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

/// The camera looks at the centre of the box `b` from (azimuth, elevation)
/// degrees, far enough for the sphere of radius `radius` (default: half the
/// box diagonal) to fill its view angle, then zooms by `zoom`; view up +y.
inline void frameBounds(
  vtkCamera* cam, const double b[6], double azimuth, double elevation, double zoom, double radius = -1.0)
{
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = radius > 0.0 ? radius : boundsRadius(b);
  cam->SetFocalPoint(c);
  cam->SetPosition(c[0], c[1], c[2] + r / std::sin(0.5 * cam->GetViewAngle() * M_PI / 180.0));
  cam->SetViewUp(0, 1, 0);
  cam->Azimuth(azimuth);
  cam->Elevation(elevation);
  cam->OrthogonalizeViewUp();
  cam->Zoom(zoom);
}

/// A volume property of the given colour and opacity functions, opacity
/// unit distance `unitDistance`, linear interpolation.
inline vtkSmartPointer<vtkVolumeProperty> linearProperty(
  vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity, double unitDistance)
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(color);
  p->SetScalarOpacity(opacity);
  p->SetScalarOpacityUnitDistance(unitDistance);
  p->SetInterpolationTypeToLinear();
  return p;
}
} // namespace tvtest
