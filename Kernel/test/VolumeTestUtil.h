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

} // namespace tvtest
