// Shared helpers of the volume-rendering kernel tests: analytic meshes and an
// exact visibility order for convex meshes (MPVO: topological sort of the
// "behind" relation across shared faces, Williams 1992), checked acyclic.
#pragma once

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Delaunay.h"
#include "tetviz/render/Camera.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/render/VolumeRendering.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <queue>
#include <random>
#include <stdexcept>
#include <vector>

namespace tvtest
{
using namespace tetviz;

/// A box [x0,x1]x[y0,y1]x[z0,z1] as a grid of n[0] x n[1] x n[2] cubes, six
/// tets each (Kuhn split), scalars from f(x,y,z).
inline TetMesh boxMesh(const double lo[3], const double hi[3], const int n[3],
  const std::function<double(double, double, double)>& f)
{
  TetMesh m;
  const std::array<Id, 3> dims = { n[0] + 1, n[1] + 1, n[2] + 1 };
  for (Id k = 0; k < dims[2]; ++k)
    for (Id j = 0; j < dims[1]; ++j)
      for (Id i = 0; i < dims[0]; ++i)
      {
        const double x = lo[0] + (hi[0] - lo[0]) * i / n[0];
        const double y = lo[1] + (hi[1] - lo[1]) * j / n[1];
        const double z = lo[2] + (hi[2] - lo[2]) * k / n[2];
        m.addPoint(x, y, z);
        m.scalars.push_back(f(x, y, z));
      }
  m.tets = splitStructuredGrid(dims, HexSplit::Six);
  return m;
}

/// Adds the tets of the grid `dims` of m's points (i fastest) split 5 or 6
/// per hexahedron, each positively oriented (exact orientation; curvilinear
/// or mirrored grids may need a swap).
inline void addGridTets(TetMesh& m, const std::array<Id, 3>& dims, HexSplit split)
{
  const std::vector<Id> tets = splitStructuredGrid(dims, split);
  for (std::size_t t = 0; t + 3 < tets.size(); t += 4)
  {
    Id q[4] = { tets[t], tets[t + 1], tets[t + 2], tets[t + 3] };
    const MeshView v = m.view();
    if (orientationExact(v.point(q[0]), v.point(q[1]), v.point(q[2]), v.point(q[3])) < 0)
      std::swap(q[2], q[3]);
    m.addTet(q[0], q[1], q[2], q[3]);
  }
}

/// Exact back-to-front order of a convex mesh whose "in front" relation is
/// acyclic (e.g. a Delaunay or Kuhn-grid mesh), by a topological sort over
/// the internal faces. Throws when a cycle prevents a complete order.
inline std::vector<Id> mpvoOrder(const MeshView& mesh, const Camera& cam)
{
  const Id n = mesh.numberOfTets();
  const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints());
  Vec3 f = sub(cam.focalPoint, cam.position);
  f = scale(f, 1.0 / norm(f));
  // indegree[t] = number of tets that must be drawn before t (behind it).
  std::vector<std::vector<Id>> after(static_cast<std::size_t>(n));
  std::vector<int> indeg(static_cast<std::size_t>(n), 0);
  for (Id t = 0; t < n; ++t)
  {
    const auto c = mesh.corners(t);
    const int o = orientationExact(c[0], c[1], c[2], c[3]);
    for (int k = 0; k < 4; ++k)
    {
      const Id u = adj.neighbor(t, k);
      if (u < 0 || u < t)
        continue;
      const Vec3& a = c[kTetFace[k][0]];
      Vec3 nn = cross(sub(c[kTetFace[k][1]], a), sub(c[kTetFace[k][2]], a));
      if (o < 0)
        nn = scale(nn, -1.0);
      // Eye on the outer side of t's face: u is in front of t (t first).
      const double side = cam.parallelProjection ? -dot(nn, f) : dot(nn, sub(cam.position, a));
      Id back = t, front = u;
      if (side < 0)
        std::swap(back, front);
      after[back].push_back(front);
      ++indeg[front];
    }
  }
  std::priority_queue<Id, std::vector<Id>, std::greater<Id>> q;
  for (Id t = 0; t < n; ++t)
    if (indeg[t] == 0)
      q.push(t);
  std::vector<Id> order;
  order.reserve(static_cast<std::size_t>(n));
  while (!q.empty())
  {
    const Id t = q.top();
    q.pop();
    order.push_back(t);
    for (Id u : after[t])
      if (--indeg[u] == 0)
        q.push(u);
  }
  if (static_cast<Id>(order.size()) != n)
    throw std::runtime_error("mpvoOrder: the in-front relation has a cycle");
  return order;
}

/// Ray of pixel centre (i, j).
/// Delaunay tets of n random points in the unit cube (fixed seed).
inline TetMesh delaunayMesh(int n, unsigned seed)
{
  TetMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < n; ++i)
    m.addPoint(U(rng), U(rng), U(rng));
  m.tets = delaunay3D(m.view().points).tets;
  return m;
}

inline void pixelRay(const PixelRays& r, int i, int j, Vec3& o, Vec3& d) { r.ray(i + 0.5, j + 0.5, o, d); }

/// The render tests' view of the unit box (from (2.6,-1.4,1.9), 35 degrees)
/// at width x height, with the colour nodes the box tests share (blue, green,
/// orange at -1, 0.4, 1.6) and no opacity node yet.
inline VolumeRenderSettings boxViewSettings(int width, int height)
{
  VolumeRenderSettings s;
  s.camera.position = { 2.6, -1.4, 1.9 };
  s.camera.focalPoint = { 0.5, 0.5, 0.5 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 35;
  s.camera.nearClip = 0.1;
  s.camera.farClip = 20;
  s.width = width;
  s.height = height;
  TransferFunction& tf = s.transferFunction;
  tf.addColor(-1.0, 0.1, 0.2, 1.0);
  tf.addColor(0.4, 0.1, 1.0, 0.3);
  tf.addColor(1.6, 1.0, 0.4, 0.0);
  return s;
}

/// The unit tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), scalar s = z.
inline TetMesh unitTet()
{
  TetMesh m;
  m.addPoint(0, 0, 0);
  m.addPoint(1, 0, 0);
  m.addPoint(0, 1, 0);
  m.addPoint(0, 0, 1);
  m.addTet(0, 1, 2, 3);
  m.scalars = { 0, 0, 0, 1 }; // s = z
  return m;
}

/// Orthographic camera looking down -z at the unit square.
inline Camera topCamera()
{
  Camera c;
  c.parallelProjection = true;
  c.position = { 0.5, 0.5, 5.0 };
  c.focalPoint = { 0.5, 0.5, 0.0 };
  c.viewUp = { 0, 1, 0 };
  c.parallelScale = 0.6;
  c.nearClip = 0.1;
  c.farClip = 10.0;
  return c;
}

/// The smooth test field of the renderer tests.
inline double field(double x, double y, double z) { return std::sin(2.5 * x) * std::cos(1.7 * y) + 0.8 * z * z; }

/// Bit-identical images: the same float RGBA bytes and segment counts.
inline bool sameBytes(const VolumeImage& a, const VolumeImage& b)
{
  return a.rgba.size() == b.rgba.size() &&
    std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0 && a.segments == b.segments;
}

/// The analytic slab of the renderer tests: [0,1]^2 x [0,0.2] as 5 x 5 x 2
/// cubes of constant scalar, seen in perspective, colour (0.2, 0.6, 1) and
/// extinction 1.5 (written for tau = a / u): along a ray through the top and
/// bottom faces, T = exp(-1.5 L) and the colour is (0.2, 0.6, 1) (1 - T).
inline TetMesh slabMesh()
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 0.2 };
  const int n[3] = { 5, 5, 2 };
  return boxMesh(lo, hi, n, [](double, double, double) { return 0.5; });
}

inline VolumeRenderSettings slabSettings()
{
  VolumeRenderSettings s;
  s.camera.position = { 0.3, -0.4, 1.7 };
  s.camera.focalPoint = { 0.5, 0.5, 0.1 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 40;
  s.camera.nearClip = 0.05;
  s.camera.farClip = 10;
  s.width = 64;
  s.height = 48;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation);
  s.transferFunction.addColor(0.0, 0.2, 0.6, 1.0);
  s.transferFunction.addOpacity(0.0, 1.5);
  return s;
}

/// The largest difference, over the four channels of every pixel whose ray
/// crosses the slab's top and bottom faces (1e-6 inside their edges), from
/// the closed form; `checked` = the number of those pixels.
inline double slabMaxError(const VolumeImage& img, const VolumeRenderSettings& s, int& checked)
{
  const PixelRays rays(s.camera, s.width, s.height);
  const double rgb[3] = { 0.2, 0.6, 1.0 };
  double err = 0.0;
  checked = 0;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      pixelRay(rays, i, j, o, d);
      const double tTop = (0.2 - o[2]) / d[2], tBot = (0.0 - o[2]) / d[2];
      const Vec3 a = add(o, scale(d, tTop)), b = add(o, scale(d, tBot));
      const double m0 = 1e-6;
      if (!(a[0] > m0 && a[0] < 1 - m0 && a[1] > m0 && a[1] < 1 - m0 && b[0] > m0 && b[0] < 1 - m0 && b[1] > m0 &&
            b[1] < 1 - m0))
        continue;
      ++checked;
      const double T = std::exp(-1.5 * (tBot - tTop) * norm(d));
      const float* p = img.pixel(i, j);
      for (int c = 0; c < 3; ++c)
        err = std::max(err, std::fabs(p[c] - rgb[c] * (1 - T)));
      err = std::max(err, std::fabs(p[3] - (1 - T)));
    }
  return err;
}

} // namespace tvtest


