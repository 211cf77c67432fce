// TetViz kernel: the fragments of a mesh in a view (tetviz/multires/FragmentEstimate.h).
#include "tetviz/multires/FragmentEstimate.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tetviz
{

namespace
{
/// The area of triangle (x, y) clipped to [0, w] x [0, h] (Sutherland-Hodgman).
double clippedArea(const double x[3], const double y[3], double w, double h)
{
  double px[16], py[16], qx[16], qy[16];
  int n = 3;
  for (int k = 0; k < 3; ++k)
  {
    px[k] = x[k];
    py[k] = y[k];
  }
  // the four half-planes: x >= 0, x <= w, y >= 0, y <= h
  for (int side = 0; side < 4 && n > 0; ++side)
  {
    auto inside = [&](double a, double b) {
      return side == 0 ? a >= 0 : side == 1 ? a <= w : side == 2 ? b >= 0 : b <= h;
    };
    auto cross = [&](double ax, double ay, double bx, double by, double& cx, double& cy) {
      const double t = side == 0 ? ax / (ax - bx)
        : side == 1              ? (ax - w) / (ax - bx)
        : side == 2              ? ay / (ay - by)
                                 : (ay - h) / (ay - by);
      cx = ax + t * (bx - ax);
      cy = ay + t * (by - ay);
    };
    int m = 0;
    for (int k = 0; k < n; ++k)
    {
      const int j = (k + 1) % n;
      const bool ik = inside(px[k], py[k]), ij = inside(px[j], py[j]);
      if (ik)
      {
        qx[m] = px[k];
        qy[m++] = py[k];
      }
      if (ik != ij)
      {
        cross(px[k], py[k], px[j], py[j], qx[m], qy[m]);
        ++m;
      }
    }
    n = m;
    for (int k = 0; k < n; ++k)
    {
      px[k] = qx[k];
      py[k] = qy[k];
    }
  }
  double twice = 0;
  for (int k = 0; k < n; ++k)
  {
    const int j = (k + 1) % n;
    twice += px[k] * py[j] - px[j] * py[k];
  }
  return 0.5 * std::fabs(twice);
}
} // namespace

double estimateFragments(const PointsView& points, const TetsView& tets, const ViewProjection& view)
{
  if (view.width <= 0 || view.height <= 0)
    throw Error("fragment estimate: the view has no pixels (" + std::to_string(view.width) + "x" +
      std::to_string(view.height) + ")");
  const double* m = view.matrix;
  const double hx = 0.5 * view.width, hy = 0.5 * view.height;
  // Every point in pixels once (NaN marks a point on or behind the eye plane).
  const Id n = points.size();
  std::vector<double> px(static_cast<std::size_t>(2 * n));
  for (Id i = 0; i < n; ++i)
  {
    const double x = points.coord(i, 0), y = points.coord(i, 1), z = points.coord(i, 2);
    const double w = m[12] * x + m[13] * y + m[14] * z + m[15];
    if (!(w > 0))
    {
      px[2 * i] = px[2 * i + 1] = NAN;
      continue;
    }
    px[2 * i] = hx * ((m[0] * x + m[1] * y + m[2] * z + m[3]) / w + 1.0);
    px[2 * i + 1] = hy * ((m[4] * x + m[5] * y + m[6] * z + m[7]) / w + 1.0);
  }
  static constexpr int kFaces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  double total = 0;
  for (Id t = 0; t < tets.size(); ++t)
  {
    const Id* v = tets[t];
    double x[4], y[4];
    bool ok = true;
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
    for (int k = 0; k < 4; ++k)
    {
      x[k] = px[2 * v[k]];
      y[k] = px[2 * v[k] + 1];
      ok = ok && !std::isnan(x[k]);
      xmin = std::min(xmin, x[k]);
      xmax = std::max(xmax, x[k]);
      ymin = std::min(ymin, y[k]);
      ymax = std::max(ymax, y[k]);
    }
    if (!ok || xmax < 0 || ymax < 0 || xmin > view.width || ymin > view.height)
      continue;
    if (xmin >= 0 && ymin >= 0 && xmax <= view.width && ymax <= view.height)
    {
      double twice = 0; // twice the silhouette's area times 2 (front + back faces)
      for (const auto& f : kFaces)
      {
        const double ax = x[f[1]] - x[f[0]], ay = y[f[1]] - y[f[0]];
        const double bx = x[f[2]] - x[f[0]], by = y[f[2]] - y[f[0]];
        twice += std::fabs(ax * by - ay * bx);
      }
      total += 0.25 * twice; // |cross| / 2 per face, half of the sum
    }
    else
    {
      // across the image's border: each face clipped to the image
      double area = 0;
      for (const auto& f : kFaces)
      {
        const double fx[3] = { x[f[0]], x[f[1]], x[f[2]] }, fy[3] = { y[f[0]], y[f[1]], y[f[2]] };
        area += clippedArea(fx, fy, view.width, view.height);
      }
      total += 0.5 * area;
    }
  }
  return total;
}

} // namespace tetviz
