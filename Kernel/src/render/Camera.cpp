#include "tetviz/render/Camera.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tetviz
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

Vec3 normalized(const Vec3& v)
{
  const double n = norm(v);
  return n > 0.0 ? scale(v, 1.0 / n) : Vec3{ 0.0, 0.0, 0.0 };
}

/// Rotation of v about the unit axis k by angle (radians), Rodrigues.
Vec3 rotate(const Vec3& v, const Vec3& k, double angle)
{
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec3 kxv = cross(k, v);
  const double kv = dot(k, v);
  return { v[0] * c + kxv[0] * s + k[0] * kv * (1 - c), v[1] * c + kxv[1] * s + k[1] * kv * (1 - c),
    v[2] * c + kxv[2] * s + k[2] * kv * (1 - c) };
}
} // namespace

void Camera::validate() const
{
  const Vec3 dop = sub(this->focalPoint, this->position);
  const double d = norm(dop);
  if (!(d > 0.0) || !std::isfinite(d))
  {
    throw Error("camera: the position and the focal point coincide (or are not finite)");
  }
  const Vec3 side = cross(dop, this->viewUp);
  if (!(norm(side) > 1e-12 * d * norm(this->viewUp)))
  {
    throw Error("camera: the view-up vector is parallel to the direction of projection");
  }
  if (this->parallelProjection)
  {
    if (!(this->parallelScale > 0.0) || !std::isfinite(this->parallelScale))
    {
      throw Error("camera: the parallel scale must be positive");
    }
  }
  else if (!(this->viewAngle > 0.0 && this->viewAngle < 180.0))
  {
    throw Error("camera: the view angle must be in (0, 180) degrees");
  }
  if (!(this->nearClip > 0.0) && !this->parallelProjection)
  {
    throw Error("camera: the near clipping plane must be in front of a perspective camera");
  }
  if (!(this->farClip > this->nearClip) || !std::isfinite(this->farClip) || !std::isfinite(this->nearClip))
  {
    throw Error("camera: the clipping range must satisfy near < far");
  }
}

void Camera::resetClippingRange(const double b[6])
{
  const Vec3 f = normalized(sub(this->focalPoint, this->position));
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (int k = 0; k < 8; ++k)
  {
    const Vec3 p{ b[(k & 1) ? 1 : 0], b[(k & 2) ? 3 : 2], b[(k & 4) ? 5 : 4] };
    const double z = dot(sub(p, this->position), f);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  if (!(hi > 0.0))
  {
    // Everything behind the camera: keep a usable range.
    hi = 1.0;
    lo = 0.001;
  }
  const double span = std::max(hi - lo, 1e-12 * std::max(1.0, std::fabs(hi)));
  lo = lo - 0.01 * span;
  hi = hi + 0.01 * span;
  const double minNear = 1e-3 * hi;
  this->nearClip = std::max(lo, minNear);
  this->farClip = hi;
  if (this->parallelProjection)
  {
    // Parallel rays start on the near plane; it may lie behind the camera.
    this->nearClip = lo;
  }
}

void Camera::resetToBounds(const double b[6])
{
  const Vec3 centre{ 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double w0 = b[1] - b[0], w1 = b[3] - b[2], w2 = b[5] - b[4];
  double radius = 0.5 * std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
  if (!(radius > 0.0))
  {
    radius = 0.5;
  }
  Vec3 f = normalized(sub(this->focalPoint, this->position));
  if (norm(f) == 0.0)
  {
    f = { 0.0, 0.0, -1.0 };
  }
  const double angle = this->viewAngle * kPi / 180.0;
  const double distance = radius / std::sin(0.5 * angle);
  if (std::fabs(dot(normalized(this->viewUp), f)) > 0.999)
  {
    this->viewUp = { -this->viewUp[2], this->viewUp[0], this->viewUp[1] };
  }
  this->focalPoint = centre;
  this->position = sub(centre, scale(f, distance));
  this->parallelScale = radius;
  this->resetClippingRange(b);
}

void Camera::azimuth(double degrees)
{
  const Vec3 k = normalized(this->viewUp);
  const Vec3 v = sub(this->position, this->focalPoint);
  this->position = add(this->focalPoint, rotate(v, k, degrees * kPi / 180.0));
}

void Camera::elevation(double degrees)
{
  const Vec3 f = normalized(sub(this->focalPoint, this->position));
  const Vec3 right = normalized(cross(f, this->viewUp));
  const Vec3 k = scale(right, -1.0);
  const Vec3 v = sub(this->position, this->focalPoint);
  this->position = add(this->focalPoint, rotate(v, k, degrees * kPi / 180.0));
}

void Camera::dolly(double factor)
{
  if (!(factor > 0.0))
  {
    return;
  }
  const Vec3 v = sub(this->position, this->focalPoint);
  this->position = add(this->focalPoint, scale(v, 1.0 / factor));
}

PixelRays::PixelRays(const Camera& c, int width, int height)
{
  c.validate();
  if (width <= 0 || height <= 0)
  {
    throw Error("image size must be positive (got " + std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  this->W = width;
  this->H = height;
  this->Parallel = c.parallelProjection;
  this->Near = c.nearClip;
  this->Far = c.farClip;
  this->O = c.position;
  this->F = normalized(sub(c.focalPoint, c.position));
  this->R = normalized(cross(this->F, c.viewUp));
  this->U = cross(this->R, this->F);
  if (this->Parallel)
  {
    this->S = 2.0 * c.parallelScale / height;
  }
  else
  {
    this->S = 2.0 * std::tan(0.5 * c.viewAngle * kPi / 180.0) / height;
  }
}

void PixelRays::ray(double px, double py, Vec3& o, Vec3& d) const
{
  const double x = this->planeX(px);
  const double y = this->planeY(py);
  if (this->Parallel)
  {
    o = add(this->O, add(scale(this->R, x), scale(this->U, y)));
    d = this->F;
  }
  else
  {
    o = this->O;
    d = add(this->F, add(scale(this->R, x), scale(this->U, y)));
  }
}

} // namespace tetviz
