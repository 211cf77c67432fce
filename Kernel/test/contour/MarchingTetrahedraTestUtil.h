// Shared helpers of the Marching Tetrahedra tests (test_MarchingTetrahedra*.cpp):
// a mesh with its edge table, adjacency and gradients (Kuhn grids of a field),
// triangle geometry, and the checks every surface must pass (no duplicated
// triangle, closed and oriented, normals along the gradient, sources on
// their level).
#pragma once

#include "tetviz/contour/MarchingTetrahedra.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/mesh/GridSplit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace mttest
{
using namespace tetviz;

constexpr double kPi = 3.14159265358979323846;

// A mesh with everything MT needs, kept alive together.
struct MtCase
{
  TetMesh mesh;
  EdgeTable edges;
  FaceAdjacency adjacency;
  std::vector<double> gradients;

  void finish()
  {
    const MeshView v = this->mesh.view();
    this->edges = buildEdgeTable(v.tets, v.numberOfPoints());
    this->adjacency = buildFaceAdjacency(v.tets, v.numberOfPoints());
    this->gradients = vertexGradients(v);
  }
  Isosurface run(const std::vector<double>& values, bool useAdjacency = true,
    const MarchingTetrahedraOptions& options = {}) const
  {
    MarchingTetrahedra mt(this->mesh.view(), this->edges, useAdjacency ? &this->adjacency : nullptr);
    mt.setGradients(&this->gradients);
    mt.setOptions(options);
    return mt.extract(values);
  }
};

// Kuhn grid (6 tets per cube) with n points per axis on [lo, hi]^3 and the
// field f(x, y, z) (or g(i, j, k) on the lattice indices).
inline MtCase kuhnGrid(Id n, double lo, double hi, const std::function<double(double, double, double)>& f)
{
  MtCase s;
  const std::array<Id, 3> dims = { n, n, n };
  s.mesh.tets = splitStructuredGrid(dims, HexSplit::Six);
  const double h = (hi - lo) / static_cast<double>(n - 1);
  for (Id k = 0; k < n; ++k)
    for (Id j = 0; j < n; ++j)
      for (Id i = 0; i < n; ++i)
      {
        const double x = lo + h * i, y = lo + h * j, z = lo + h * k;
        s.mesh.addPoint(x, y, z);
        s.mesh.scalars.push_back(f(x, y, z));
      }
  s.finish();
  return s;
}

// Irregular geometry and numbering: an n^3 lattice of points jittered by up
// to 0.25, with shuffled point ids (perm: lattice index -> point id), split 6
// tets per cube, the tets shuffled and each one's vertices permuted at random
// (half of them inverted); integer-valued scalars g(i, j, k) of the lattice
// index. finish() is left to the caller (which may add cells first);
// permOut, when given, receives perm.
inline MtCase jitteredShuffledGrid(
  Id n, std::mt19937& rng, const std::function<double(Id, Id, Id)>& g, std::vector<Id>* permOut = nullptr)
{
  std::vector<Id> perm;
  perm.resize(static_cast<std::size_t>(n * n * n));
  std::iota(perm.begin(), perm.end(), Id(0));
  std::shuffle(perm.begin(), perm.end(), rng);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  MtCase s;
  s.mesh.points.resize(3 * perm.size());
  s.mesh.scalars.resize(perm.size());
  for (Id k = 0; k < n; ++k)
    for (Id j = 0; j < n; ++j)
      for (Id i = 0; i < n; ++i)
      {
        const Id p = perm[i + n * (j + n * k)];
        s.mesh.points[3 * p] = i + jitter(rng);
        s.mesh.points[3 * p + 1] = j + jitter(rng);
        s.mesh.points[3 * p + 2] = k + jitter(rng);
        s.mesh.scalars[p] = g(i, j, k);
      }
  const std::vector<Id> grid = splitStructuredGrid({ n, n, n }, HexSplit::Six);
  std::vector<Id> order(grid.size() / 4);
  std::iota(order.begin(), order.end(), Id(0));
  std::shuffle(order.begin(), order.end(), rng);
  for (Id t : order)
  {
    std::array<Id, 4> v = { perm[grid[4 * t]], perm[grid[4 * t + 1]], perm[grid[4 * t + 2]], perm[grid[4 * t + 3]] };
    std::shuffle(v.begin(), v.end(), rng);
    s.mesh.addTet(v[0], v[1], v[2], v[3]);
  }
  if (permOut)
    *permOut = std::move(perm);
  return s;
}

inline Vec3 vertex(const Isosurface& iso, Id v)
{
  return { iso.points[3 * v], iso.points[3 * v + 1], iso.points[3 * v + 2] };
}

inline Vec3 triNormal(const Isosurface& iso, Id t)
{
  const Vec3 a = vertex(iso, iso.triangles[3 * t]);
  const Vec3 b = vertex(iso, iso.triangles[3 * t + 1]);
  const Vec3 c = vertex(iso, iso.triangles[3 * t + 2]);
  return cross(sub(b, a), sub(c, a));
}

inline double area(const Isosurface& iso, Id t0 = 0, Id t1 = -1)
{
  if (t1 < 0)
    t1 = iso.numberOfTriangles();
  double s = 0;
  for (Id t = t0; t < t1; ++t)
    s += 0.5 * norm(triNormal(iso, t));
  return s;
}

// No triangle twice (as a sorted vertex-id triple), none with repeated ids.
inline void expectNoDuplicates(const Isosurface& iso)
{
  std::set<std::array<Id, 3>> seen;
  for (Id t = 0; t < iso.numberOfTriangles(); ++t)
  {
    std::array<Id, 3> k = { iso.triangles[3 * t], iso.triangles[3 * t + 1], iso.triangles[3 * t + 2] };
    ASSERT_TRUE(k[0] != k[1] && k[1] != k[2] && k[0] != k[2]) << "triangle " << t;
    std::sort(k.begin(), k.end());
    ASSERT_TRUE(seen.insert(k).second) << "duplicated triangle " << t << " from tet " << iso.triangleTet[t];
  }
}

// Closed and consistently oriented: every directed edge exactly once and its
// reverse exactly once (so each edge is shared by exactly two triangles that
// traverse it in opposite directions).
inline void expectClosedOriented(const Isosurface& iso, Id t0 = 0, Id t1 = -1)
{
  if (t1 < 0)
    t1 = iso.numberOfTriangles();
  std::map<std::pair<Id, Id>, int> directed;
  for (Id t = t0; t < t1; ++t)
    for (int e = 0; e < 3; ++e)
      ++directed[{ iso.triangles[3 * t + e], iso.triangles[3 * t + (e + 1) % 3] }];
  for (const auto& [edge, count] : directed)
  {
    ASSERT_EQ(count, 1) << "directed edge " << edge.first << "->" << edge.second << " used " << count << " times";
    const auto rev = directed.find({ edge.second, edge.first });
    ASSERT_TRUE(rev != directed.end()) << "edge " << edge.first << "-" << edge.second << " is a border";
  }
}

// Each triangle's normal agrees with the gradient of its source tet.
inline void expectNormalsAlongGradient(const MtCase& s, const Isosurface& iso)
{
  const MeshView mv = s.mesh.view();
  for (Id t = 0; t < iso.numberOfTriangles(); ++t)
  {
    const Id tet = iso.triangleTet[t];
    const Id* v = mv.tets[tet];
    std::array<Vec3, 4> p = mv.corners(tet);
    std::array<double, 4> f = { mv.scalars[v[0]], mv.scalars[v[1]], mv.scalars[v[2]], mv.scalars[v[3]] };
    Vec3 g;
    ASSERT_TRUE(tetGradient(p, f, g));
    const Vec3 n = triNormal(iso, t);
    ASSERT_GT(dot(n, g), 0.0) << "triangle " << t << " of tet " << tet;
  }
}

// Every vertex reproduces its source record and lies on its level.
inline void expectSourcesConsistent(const MtCase& s, const Isosurface& iso, const std::vector<double>& values)
{
  const MeshView mv = s.mesh.view();
  ASSERT_EQ(static_cast<Id>(iso.sources.size()), iso.numberOfPoints());
  for (Id v = 0; v < iso.numberOfPoints(); ++v)
  {
    const IsoVertexSource& src = iso.sources[v];
    const double q = values[iso.vertexValue[v]];
    const double f = (1 - src.t) * mv.scalars[src.a] + src.t * mv.scalars[src.b];
    ASSERT_NEAR(f, q, 1e-9 * (1 + std::fabs(q)));
    if (src.a == src.b)
    {
      ASSERT_EQ(src.t, 0.0);
      ASSERT_EQ(mv.scalars[src.a], q);
    }
    else
    {
      ASSERT_LT(src.a, src.b);
      ASSERT_GT(src.t, 0.0);
      ASSERT_LT(src.t, 1.0);
    }
    const Vec3 pa = mv.point(src.a), pb = mv.point(src.b), x = vertex(iso, v);
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(x[c], (1 - src.t) * pa[c] + src.t * pb[c], 1e-12);
  }
}

// Cross-section of the cube [0, L]^3 by x + y + z = c (piecewise quadratic).
inline double cubeDiagonalSection(double L, double c)
{
  const double s = c / L;
  auto sq = [](double x) { return x > 0 ? x * x : 0.0; };
  return L * L * std::sqrt(3.0) / 2 * (sq(s) - 3 * sq(s - 1) + 3 * sq(s - 2));
}

} // namespace mttest
