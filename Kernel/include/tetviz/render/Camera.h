// TetViz kernel: a camera with VTK's conventions (vtkCamera) and the pixel
// rays it defines.
//
// Camera: position, focal point, view-up, vertical view angle (degrees) for
// perspective, parallel scale (half the viewport height in world units) for
// parallel projection, and the clipping range (near, far) as distances along
// the direction of projection. The frame is vtkCamera's: forward f =
// normalize(focal - position), right = normalize(f x viewUp), up = right x f.
//
// PixelRays: for an image of width x height pixels, pixel (i, j) (row j = 0
// at the bottom, as in a vtkImageData read back from a render window) has its
// centre at the continuous position (i + 0.5, j + 0.5) and covers the same
// part of the view as VTK's viewport pixel. Its ray is o + t d with
// dot(d, f) = 1, so that the ray parameter t is the depth along the view
// direction (the quantity the near/far planes and depth buffers measure);
// the Euclidean length of a piece [t0, t1] is (t1 - t0) |d|.
#pragma once

#include "tetviz/Core.h"
#include "tetviz/mesh/Geometry.h"

#include <array>

namespace tetviz
{

struct Camera
{
  Vec3 position{ 0.0, 0.0, 1.0 };
  Vec3 focalPoint{ 0.0, 0.0, 0.0 };
  Vec3 viewUp{ 0.0, 1.0, 0.0 };
  double viewAngle = 30.0; // degrees, vertical (vtkCamera's default)
  bool parallelProjection = false;
  double parallelScale = 1.0;
  double nearClip = 0.01;
  double farClip = 1000.01;

  /// Like vtkRenderer::ResetCamera: keeps the direction of projection and
  /// view-up, looks at the centre of `bounds` (xmin,xmax,ymin,ymax,zmin,zmax)
  /// from the distance where the bounding sphere fits the view angle, sets
  /// the parallel scale to the sphere's radius and resets the clipping range.
  void resetToBounds(const double bounds[6]);
  /// Near and far planes enclosing `bounds` (with a small margin); the near
  /// plane stays at least farClip * 1e-3 away (VTK's default tolerance)
  /// when the camera is inside the bounds.
  void resetClippingRange(const double bounds[6]);
  /// Rotations about the view-up vector (azimuth) and the right vector
  /// (elevation) through the focal point, in degrees, as vtkCamera's;
  /// dolly moves towards the focal point (factor > 1: closer).
  void azimuth(double degrees);
  void elevation(double degrees);
  void dolly(double factor);
  /// Throws tetviz::Error for an unusable camera (position = focal point,
  /// view-up parallel to the view direction, non-positive angle / scale /
  /// near plane, far <= near).
  void validate() const;
};

class PixelRays
{
public:
  PixelRays() = default;
  PixelRays(const Camera& camera, int width, int height);

  int width() const { return this->W; }
  int height() const { return this->H; }
  bool parallel() const { return this->Parallel; }
  double nearDepth() const { return this->Near; }
  double farDepth() const { return this->Far; }
  const Vec3& origin() const { return this->O; }
  const Vec3& forward() const { return this->F; }
  const Vec3& right() const { return this->R; }
  const Vec3& up() const { return this->U; }
  /// Eye-space step per pixel: at depth 1 (perspective) or in world units
  /// (parallel); square pixels, so the same in x and y.
  double pixelSize() const { return this->S; }

  /// Ray through the continuous pixel position (px, py), in world space.
  void ray(double px, double py, Vec3& o, Vec3& d) const;
  /// Eye coordinates of a world point: (right, up, depth along forward),
  /// relative to the camera position.
  Vec3 toEye(const Vec3& p) const
  {
    const Vec3 q = sub(p, this->O);
    return { dot(q, this->R), dot(q, this->U), dot(q, this->F) };
  }
  /// Image-plane offset of pixel coordinate px (or py): eye x (or y) at
  /// depth 1 for perspective, eye x (or y) for parallel.
  double planeX(double px) const { return (px - 0.5 * this->W) * this->S; }
  double planeY(double py) const { return (py - 0.5 * this->H) * this->S; }
  /// Pixel position of an eye-space point (perspective needs e[2] > 0).
  void eyeToPixel(const Vec3& e, double& px, double& py) const
  {
    if (this->Parallel)
    {
      px = 0.5 * this->W + e[0] / this->S;
      py = 0.5 * this->H + e[1] / this->S;
    }
    else
    {
      px = 0.5 * this->W + e[0] / (e[2] * this->S);
      py = 0.5 * this->H + e[1] / (e[2] * this->S);
    }
  }

private:
  int W = 0, H = 0;
  bool Parallel = false;
  double Near = 0.0, Far = 0.0;
  Vec3 O{}, F{}, R{}, U{};
  double S = 0.0;
};

} // namespace tetviz
