// Marching Tetrahedra with three-value classification (thesis section 2.2,
// Figures 2.3 and 2.4): all 81 cases, class-5 faces produced once,
// orientation, watertightness and analytic areas on Kuhn grids.
#include "tetviz/contour/MarchingTetrahedra.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/contour/IntervalTree.h"

#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace tetviz;

namespace
{

const double kPi = 3.14159265358979323846;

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
MtCase kuhnGrid(Id n, double lo, double hi, const std::function<double(double, double, double)>& f)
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

Vec3 vertex(const Isosurface& iso, Id v)
{
  return { iso.points[3 * v], iso.points[3 * v + 1], iso.points[3 * v + 2] };
}

Vec3 triNormal(const Isosurface& iso, Id t)
{
  const Vec3 a = vertex(iso, iso.triangles[3 * t]);
  const Vec3 b = vertex(iso, iso.triangles[3 * t + 1]);
  const Vec3 c = vertex(iso, iso.triangles[3 * t + 2]);
  return cross(sub(b, a), sub(c, a));
}

double area(const Isosurface& iso, Id t0 = 0, Id t1 = -1)
{
  if (t1 < 0)
    t1 = iso.numberOfTriangles();
  double s = 0;
  for (Id t = t0; t < t1; ++t)
    s += 0.5 * norm(triNormal(iso, t));
  return s;
}

// No triangle twice (as a sorted vertex-id triple), none with repeated ids.
void expectNoDuplicates(const Isosurface& iso)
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
void expectClosedOriented(const Isosurface& iso, Id t0 = 0, Id t1 = -1)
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
void expectNormalsAlongGradient(const MtCase& s, const Isosurface& iso)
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
void expectSourcesConsistent(const MtCase& s, const Isosurface& iso, const std::vector<double>& values)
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
double cubeDiagonalSection(double L, double c)
{
  const double s = c / L;
  auto sq = [](double x) { return x > 0 ? x * x : 0.0; };
  return L * L * std::sqrt(3.0) / 2 * (sq(s) - 3 * sq(s - 1) + 3 * sq(s - 2));
}

} // namespace

// ------------------------------------------------------------ the 81 cases

TEST(MarchingTetrahedra, CaseTableClasses)
{
  std::array<int, 6> perClass = {};
  for (int c = 0; c < 81; ++c)
  {
    const int cls = mt::caseClass(c);
    ++perClass[cls];
    const int expectTris[6] = { 0, 1, 2, 1, 1, 1 };
    EXPECT_EQ(mt::caseTriangleCount(c), expectTris[cls]) << "case " << c;
  }
  // class 0: 2 uniform + 8 touching vertex + 12 touching edge + 1 all grey
  EXPECT_EQ(perClass, (std::array<int, 6>{ 23, 8, 6, 24, 12, 8 }));
  const double f[4] = { -1, 0, 1, 0 };
  EXPECT_EQ(mt::caseIndex(f, 0.0), 0 + 1 * 3 + 2 * 9 + 1 * 27);
  const double g[4] = { -1, std::nan(""), 1, 0 };
  EXPECT_EQ(mt::caseIndex(g, 0.0), -1);
  EXPECT_THROW(mt::caseClass(81), Error);
}

TEST(MarchingTetrahedra, All81ConfigurationsOnOneTet)
{
  // a positive reference tet, a skewed positive tet and a negative tet
  const std::vector<std::array<Vec3, 4>> shapes = {
    { { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } },
    { { { 0.2, -0.1, 0.3 }, { 2.0, 0.4, -0.2 }, { 0.5, 1.7, 0.1 }, { 0.3, 0.6, 1.4 } } },
    { { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, { 0, 1, 0 } } },
  };
  for (std::size_t shape = 0; shape < shapes.size(); ++shape)
  {
    for (int useAdj = 0; useAdj < 2; ++useAdj)
    {
      for (int c = 0; c < 81; ++c)
      {
        SCOPED_TRACE("shape " + std::to_string(shape) + " case " + std::to_string(c) + " adjacency " +
          std::to_string(useAdj));
        MtCase s;
        std::array<double, 4> f;
        for (int i = 0, p = 1; i < 4; ++i, p *= 3)
        {
          const Vec3& x = shapes[shape][i];
          s.mesh.addPoint(x[0], x[1], x[2]);
          f[i] = static_cast<double>((c / p) % 3) - 1.0;
          s.mesh.scalars.push_back(f[i]);
        }
        s.mesh.addTet(0, 1, 2, 3);
        s.finish();
        const Isosurface iso = s.run({ 0.0 }, useAdj == 1);
        const int cls = mt::caseClass(c);
        int expect = mt::caseTriangleCount(c);
        if (cls == 5 && useAdj == 0)
        {
          // thesis rule: only when the non-grey vertex is white
          expect = (f[0] + f[1] + f[2] + f[3]) > 0 ? 1 : 0;
        }
        ASSERT_EQ(iso.numberOfTriangles(), expect) << "class " << cls;
        EXPECT_EQ(iso.stats.cellsPerClass[cls], 1);
        expectNoDuplicates(iso);
        expectSourcesConsistent(s, iso, { 0.0 });
        std::array<Vec3, 4> p = s.mesh.view().corners(0);
        Vec3 g;
        ASSERT_TRUE(tetGradient(p, f, g));
        for (Id t = 0; t < iso.numberOfTriangles(); ++t)
        {
          const Vec3 n = triNormal(iso, t);
          EXPECT_GT(0.5 * norm(n), 1e-3) << "zero-area triangle";
          EXPECT_GT(dot(n, g), 0.0) << "normal against the gradient";
          EXPECT_EQ(iso.triangleTet[t], 0);
          EXPECT_EQ(iso.triangleValue[t], 0);
        }
        // vertex normals (from vertex gradients) point the same way
        for (Id v = 0; v < iso.numberOfPoints(); ++v)
        {
          const Vec3 nv = { iso.normals[3 * v], iso.normals[3 * v + 1], iso.normals[3 * v + 2] };
          EXPECT_NEAR(norm(nv), 1.0, 1e-12);
          EXPECT_GT(dot(nv, g), 0.0);
        }
        // the class-2 quad: the two triangles share the diagonal and are coplanar
        if (cls == 2)
        {
          EXPECT_EQ(iso.numberOfPoints(), 4);
          EXPECT_NEAR(dot(triNormal(iso, 0), triNormal(iso, 1)) / (norm(triNormal(iso, 0)) * norm(triNormal(iso, 1))),
            1.0, 1e-12);
        }
      }
    }
  }
}

// ------------------------------------------------------------ class 5

TEST(MarchingTetrahedra, Figure24LocalExtremumFaceOnce)
{
  // Two tets sharing the face (0,1,2), apexes on both sides of it.
  auto make = [](double apexAbove, double apexBelow) {
    MtCase s;
    s.mesh.addPoint(0, 0, 0);
    s.mesh.addPoint(1, 0, 0);
    s.mesh.addPoint(0, 1, 0);
    s.mesh.addPoint(0.3, 0.3, 1);
    s.mesh.addPoint(0.3, 0.3, -1);
    s.mesh.scalars = { 0, 0, 0, apexAbove, apexBelow };
    s.mesh.addTet(0, 1, 2, 3);
    s.mesh.addTet(0, 2, 1, 4);
    s.finish();
    return s;
  };
  {
    // local minimum: both fourth vertices white
    MtCase s = make(1, 1);
    const Isosurface withAdj = s.run({ 0.0 }, true);
    ASSERT_EQ(withAdj.numberOfTriangles(), 1);
    EXPECT_EQ(withAdj.triangleTet[0], 0); // the smaller tet id
    EXPECT_EQ(withAdj.stats.faceExtremumEmitted, 1);
    EXPECT_EQ(withAdj.stats.faceExtremumSkipped, 1);
    // normal towards the white apex of tet 0 (+z)
    EXPECT_GT(triNormal(withAdj, 0)[2], 0.0);
    // the thesis rule alone produces it twice (the case the thesis names)
    EXPECT_EQ(s.run({ 0.0 }, false).numberOfTriangles(), 2);
  }
  {
    // local maximum: both black
    MtCase s = make(-1, -1);
    const Isosurface withAdj = s.run({ 0.0 }, true);
    ASSERT_EQ(withAdj.numberOfTriangles(), 1);
    EXPECT_EQ(withAdj.triangleTet[0], 0);
    EXPECT_LT(triNormal(withAdj, 0)[2], 0.0); // towards increasing field: away from apex 3
    EXPECT_EQ(s.run({ 0.0 }, false).numberOfTriangles(), 0);
  }
  {
    // regular: the face separates white from black, both rules agree
    MtCase s = make(1, -1);
    const Isosurface a = s.run({ 0.0 }, true);
    const Isosurface b = s.run({ 0.0 }, false);
    ASSERT_EQ(a.numberOfTriangles(), 1);
    ASSERT_EQ(b.numberOfTriangles(), 1);
    EXPECT_EQ(a.triangleTet[0], 0); // the tet whose fourth vertex is white
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_GT(triNormal(a, 0)[2], 0.0);
  }
  {
    // the other regular orientation: tet 1 has the white apex
    MtCase s = make(-1, 1);
    const Isosurface a = s.run({ 0.0 }, true);
    ASSERT_EQ(a.numberOfTriangles(), 1);
    EXPECT_EQ(a.triangleTet[0], 1);
    EXPECT_LT(triNormal(a, 0)[2], 0.0);
  }
}

TEST(MarchingTetrahedra, BoundaryFaceOnce)
{
  for (double apex : { -1.0, 1.0 })
  {
    MtCase s;
    s.mesh.addPoint(0, 0, 0);
    s.mesh.addPoint(1, 0, 0);
    s.mesh.addPoint(0, 1, 0);
    s.mesh.addPoint(0, 0, 1);
    s.mesh.scalars = { 0, 0, 0, apex };
    s.mesh.addTet(0, 1, 2, 3);
    s.finish();
    const Isosurface a = s.run({ 0.0 }, true);
    ASSERT_EQ(a.numberOfTriangles(), 1);
    EXPECT_EQ(a.stats.faceBoundary, 1);
    EXPECT_GT(triNormal(a, 0)[2] * apex, 0.0);
    // thesis rule: a boundary face below a black vertex is lost
    EXPECT_EQ(s.run({ 0.0 }, false).numberOfTriangles(), apex > 0 ? 1 : 0);
  }
}

TEST(MarchingTetrahedra, GridPlanesOnTetFaces)
{
  // f = z on a Kuhn grid: every integer level is a plane of tet faces
  // (class 5 everywhere), the bottom and top ones on the mesh boundary.
  MtCase s = kuhnGrid(5, 0.0, 4.0, [](double, double, double z) { return z; });
  const std::vector<double> levels = { 0, 1, 2, 3, 4 };
  const Isosurface iso = s.run(levels, true);
  expectNoDuplicates(iso);
  expectNormalsAlongGradient(s, iso);
  expectSourcesConsistent(s, iso, levels);
  for (std::size_t j = 0; j < levels.size(); ++j)
  {
    const Id t0 = iso.triangleOffsets[j], t1 = iso.triangleOffsets[j + 1];
    EXPECT_EQ(t1 - t0, 32) << "level " << levels[j]; // 16 squares x 2
    EXPECT_NEAR(area(iso, t0, t1), 16.0, 1e-12) << "level " << levels[j];
    for (Id t = t0; t < t1; ++t)
    {
      EXPECT_GT(triNormal(iso, t)[2], 0.0);
    }
  }
  // thesis rule only: the top boundary plane is lost, the others are right
  const Isosurface thesis = s.run(levels, false);
  for (std::size_t j = 0; j < levels.size(); ++j)
  {
    const Id n = thesis.triangleOffsets[j + 1] - thesis.triangleOffsets[j];
    EXPECT_EQ(n, j + 1 < levels.size() ? 32 : 0) << "level " << levels[j];
  }
}

TEST(MarchingTetrahedra, PlateauBoundaryOnce)
{
  // f = max(0, z - 2): the region z <= 2 is all at the isovalue 0; its
  // all-grey tets produce nothing and the face layer z = 2 is produced once
  // by the tets above it.
  MtCase s = kuhnGrid(5, 0.0, 4.0, [](double, double, double z) { return std::max(0.0, z - 2.0); });
  const Isosurface iso = s.run({ 0.0 }, true);
  expectNoDuplicates(iso);
  EXPECT_EQ(iso.numberOfTriangles(), 32);
  EXPECT_NEAR(area(iso), 16.0, 1e-12);
  for (Id t = 0; t < iso.numberOfTriangles(); ++t)
  {
    EXPECT_NEAR(vertex(iso, iso.triangles[3 * t])[2], 2.0, 0);
    EXPECT_GT(triNormal(iso, t)[2], 0.0);
  }
  EXPECT_GT(iso.stats.cellsPerClass[0], 0);
  EXPECT_EQ(iso.stats.facePlateau, 32);
  EXPECT_EQ(iso.stats.faceBoundary, 0);
}

// ------------------------------------------------------------ planes: analytic areas

TEST(MarchingTetrahedra, PlanarSectionsOfLinearFields)
{
  const double L = 4.0;
  {
    // f = x + y + z: integer isovalues hit grid points (class 3), others class 1/2
    MtCase s = kuhnGrid(5, 0.0, L, [](double x, double y, double z) { return x + y + z; });
    const std::vector<double> values = { 0, 1, 2.5, 4, 5.5, 6, 6.5, 8, 11, 12 };
    const Isosurface iso = s.run(values);
    expectNoDuplicates(iso);
    expectNormalsAlongGradient(s, iso);
    expectSourcesConsistent(s, iso, values);
    for (std::size_t j = 0; j < values.size(); ++j)
    {
      const double a = area(iso, iso.triangleOffsets[j], iso.triangleOffsets[j + 1]);
      EXPECT_NEAR(a, cubeDiagonalSection(L, values[j]), 1e-9) << "c = " << values[j];
    }
    EXPECT_GT(iso.stats.cellsPerClass[3], 0);
    EXPECT_GT(iso.stats.cellsPerClass[1], 0);
    EXPECT_GT(iso.stats.cellsPerClass[2], 0);
    // vertex normals of a linear field: the normalized gradient (1,1,1)/sqrt(3)
    for (double c : iso.normals)
      EXPECT_NEAR(c, 1 / std::sqrt(3.0), 1e-9);
  }
  {
    // f = x + y: the plane x + y = 4 contains vertical grid edges (class 4)
    MtCase s = kuhnGrid(5, 0.0, L, [](double x, double y, double) { return x + y; });
    const Isosurface iso = s.run({ 4.0, 2.0, 1.5 });
    expectNoDuplicates(iso);
    expectNormalsAlongGradient(s, iso);
    EXPECT_NEAR(area(iso, iso.triangleOffsets[0], iso.triangleOffsets[1]), L * L * std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(area(iso, iso.triangleOffsets[1], iso.triangleOffsets[2]), 2.0 * std::sqrt(2.0) * L, 1e-9);
    EXPECT_NEAR(area(iso, iso.triangleOffsets[2], iso.triangleOffsets[3]), 1.5 * std::sqrt(2.0) * L, 1e-9);
    EXPECT_GT(iso.stats.cellsPerClass[4], 0);
  }
  {
    // a generic linear field on a jittered-free grid with a non-unit spacing
    MtCase s = kuhnGrid(7, -1.0, 2.0, [](double x, double y, double z) { return 0.25 * z - 3.0; });
    const Isosurface iso = s.run({ -3.0 + 0.25 * 0.3, -3.0 + 0.25 * 1.5 });
    EXPECT_NEAR(area(iso, iso.triangleOffsets[0], iso.triangleOffsets[1]), 9.0, 1e-9);
    EXPECT_NEAR(area(iso, iso.triangleOffsets[1], iso.triangleOffsets[2]), 9.0, 1e-9);
  }
}

// ------------------------------------------------------------ closed surfaces

TEST(MarchingTetrahedra, IntegerSphereClosedAndOriented)
{
  // f = squared distance to the centre, integer data, isovalues equal to
  // data values (many grey vertices, classes 3-5).
  const Id n = 11;
  for (double cshift : { 0.0, 0.5 })
  {
    MtCase s = kuhnGrid(n, 0.0, static_cast<double>(n - 1), [&](double x, double y, double z) {
      const double c = 5.0 + cshift;
      // scaled by 4 so the half-integer centre still gives integers
      return 4 * ((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
    });
    // every distinct data value whose level set stays inside the grid
    std::set<double> data(s.mesh.scalars.begin(), s.mesh.scalars.end());
    std::vector<double> values;
    for (double v : data)
      if (v >= 3 && v <= 80)
        values.push_back(v);
    values.push_back(4 * 7.3);
    values.push_back(4 * 2.5);
    const Isosurface iso = s.run(values);
    expectNoDuplicates(iso);
    expectNormalsAlongGradient(s, iso);
    expectSourcesConsistent(s, iso, values);
    for (std::size_t j = 0; j < values.size(); ++j)
    {
      SCOPED_TRACE("shift " + std::to_string(cshift) + " value " + std::to_string(values[j]));
      ASSERT_GT(iso.triangleOffsets[j + 1], iso.triangleOffsets[j]);
      expectClosedOriented(iso, iso.triangleOffsets[j], iso.triangleOffsets[j + 1]);
    }
    EXPECT_GT(iso.stats.cellsPerClass[3], 0);
    EXPECT_GT(iso.stats.cellsPerClass[4], 0);
    if (cshift > 0)
      EXPECT_GT(iso.stats.cellsPerClass[5], 0);
    std::printf("[ info ] shift %.1f: %zu isovalues, %lld triangles, cells per class %lld %lld %lld %lld %lld %lld, "
                "class-5 emitted %lld (thesis rule %lld, boundary %lld, plateau %lld, extremum %lld)\n",
      cshift, values.size(), static_cast<long long>(iso.numberOfTriangles()),
      static_cast<long long>(iso.stats.cellsPerClass[0]), static_cast<long long>(iso.stats.cellsPerClass[1]),
      static_cast<long long>(iso.stats.cellsPerClass[2]), static_cast<long long>(iso.stats.cellsPerClass[3]),
      static_cast<long long>(iso.stats.cellsPerClass[4]), static_cast<long long>(iso.stats.cellsPerClass[5]),
      static_cast<long long>(iso.stats.faceEmitted), static_cast<long long>(iso.stats.faceThesisRule),
      static_cast<long long>(iso.stats.faceBoundary), static_cast<long long>(iso.stats.facePlateau),
      static_cast<long long>(iso.stats.faceExtremumEmitted));
  }
}

TEST(MarchingTetrahedra, SphereAreaConverges)
{
  const double R2 = 0.5;
  const double exact = 4 * kPi * R2;
  double previous = 1e300;
  for (Id n : { 9, 17, 33 })
  {
    MtCase s = kuhnGrid(n, -1.0, 1.0, [](double x, double y, double z) { return x * x + y * y + z * z; });
    const Isosurface iso = s.run({ R2 });
    expectClosedOriented(iso);
    const double err = std::fabs(area(iso) - exact) / exact;
    EXPECT_LT(err, previous * 0.6) << "n = " << n;
    previous = err;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(MarchingTetrahedra, MixedTetOrientation)
{
  // Reversing half of the tets must not change the surface or its orientation.
  auto field = [](double x, double y, double z) { return 4 * ((x - 4) * (x - 4) + (y - 4) * (y - 4) + (z - 4) * (z - 4)); };
  MtCase a = kuhnGrid(9, 0.0, 8.0, field);
  MtCase b = kuhnGrid(9, 0.0, 8.0, field);
  std::mt19937 rng(77);
  for (Id t = 0; t < b.mesh.numberOfTets(); ++t)
    if (rng() & 1u)
      std::swap(b.mesh.tets[4 * t + 2], b.mesh.tets[4 * t + 3]);
  b.finish();
  const std::vector<double> values = { 16, 36, 50, 4 * 7.7 };
  const Isosurface ia = a.run(values);
  const Isosurface ib = b.run(values);
  ASSERT_EQ(ia.numberOfTriangles(), ib.numberOfTriangles());
  auto sortedPoints = [](const Isosurface& iso) {
    std::vector<Vec3> p;
    for (Id v = 0; v < iso.numberOfPoints(); ++v)
      p.push_back(vertex(iso, v));
    std::sort(p.begin(), p.end());
    return p;
  };
  EXPECT_EQ(sortedPoints(ia), sortedPoints(ib));
  expectNormalsAlongGradient(b, ib);
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    expectClosedOriented(ib, ib.triangleOffsets[j], ib.triangleOffsets[j + 1]);
    EXPECT_NEAR(area(ia, ia.triangleOffsets[j], ia.triangleOffsets[j + 1]),
      area(ib, ib.triangleOffsets[j], ib.triangleOffsets[j + 1]), 1e-9);
  }
}

TEST(MarchingTetrahedra, JitteredShuffledGrid)
{
  // Irregular geometry and numbering: jittered points, shuffled point ids,
  // shuffled tets with random vertex permutations (half of them inverted);
  // integer data, isovalues equal to data values.
  const Id n = 10;
  std::mt19937 rng(2024);
  std::vector<Id> perm(static_cast<std::size_t>(n * n * n));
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
        s.mesh.scalars[p] = static_cast<double>((2 * i - 9) * (2 * i - 9) + (2 * j - 9) * (2 * j - 9) + (2 * k - 9) * (2 * k - 9));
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
  s.finish();
  std::set<double> data(s.mesh.scalars.begin(), s.mesh.scalars.end());
  std::vector<double> values;
  for (double v : data)
    if (v >= 3 && v <= 60)
      values.push_back(v);
  values.push_back(20.5);
  const Isosurface iso = s.run(values);
  expectNoDuplicates(iso);
  expectNormalsAlongGradient(s, iso);
  expectSourcesConsistent(s, iso, values);
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    SCOPED_TRACE("value " + std::to_string(values[j]));
    ASSERT_GT(iso.triangleOffsets[j + 1], iso.triangleOffsets[j]);
    expectClosedOriented(iso, iso.triangleOffsets[j], iso.triangleOffsets[j + 1]);
  }
  EXPECT_GT(iso.stats.cellsPerClass[5], 0);
  // the interval tree gives the same output
  IntervalTree tree;
  tree.build(s.mesh.view());
  MarchingTetrahedra mt(s.mesh.view(), s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  const Isosurface viaTree = mt.extract(values, tree);
  EXPECT_EQ(viaTree.triangles, iso.triangles);
  EXPECT_EQ(viaTree.points, iso.points);
}

// ------------------------------------------------------------ determinism and inputs

namespace
{
void expectSame(const Isosurface& a, const Isosurface& b)
{
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangleTet, b.triangleTet);
  EXPECT_EQ(a.triangleValue, b.triangleValue);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.vertexValue, b.vertexValue);
  EXPECT_EQ(a.triangleOffsets, b.triangleOffsets);
  EXPECT_EQ(a.vertexOffsets, b.vertexOffsets);
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i)
  {
    EXPECT_EQ(a.sources[i].a, b.sources[i].a);
    EXPECT_EQ(a.sources[i].b, b.sources[i].b);
    EXPECT_EQ(a.sources[i].t, b.sources[i].t);
  }
}
} // namespace

TEST(MarchingTetrahedra, DeterministicAndIndependentOfCellSource)
{
  MtCase s = kuhnGrid(16, -1.0, 1.0, [](double x, double y, double z) {
    return std::round(20 * (x * x + 0.7 * y * y + 1.3 * z * z + 0.3 * std::sin(5 * x)));
  });
  const std::vector<double> values = { 3, 7, 10, 10.5, 15, 22 };
  MarchingTetrahedraOptions small;
  small.grainSize = 37;
  const Isosurface ref = s.run(values);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    expectSame(ref, s.run(values));
    expectSame(ref, s.run(values, true, small));
  }
  expectSame(ref, s.run(values, true, small));

  // active cells from the interval tree, and from brute-force lists
  const MeshView mv = s.mesh.view();
  IntervalTree tree;
  tree.build(mv);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  expectSame(ref, mt.extract(values, tree));
  std::vector<std::vector<Id>> lists(values.size());
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    for (Id t = mv.numberOfTets() - 1; t >= 0; --t) // reversed: sorted inside
    {
      const Id* v = mv.tets[t];
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        lo = std::min(lo, mv.scalars[v[k]]);
        hi = std::max(hi, mv.scalars[v[k]]);
      }
      if (lo <= values[j] && values[j] <= hi)
        lists[j].push_back(t);
    }
  }
  expectSame(ref, mt.extract(values, lists));
  expectNoDuplicates(ref);
  expectNormalsAlongGradient(s, ref);

  // one isovalue at a time gives the same blocks
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    const Isosurface one = s.run({ values[j] });
    const Id t0 = ref.triangleOffsets[j], v0 = ref.vertexOffsets[j];
    ASSERT_EQ(one.numberOfTriangles(), ref.triangleOffsets[j + 1] - t0);
    ASSERT_EQ(one.numberOfPoints(), ref.vertexOffsets[j + 1] - v0);
    for (Id i = 0; i < 3 * one.numberOfTriangles(); ++i)
      ASSERT_EQ(one.triangles[i] + v0, ref.triangles[3 * t0 + i]);
    for (Id v = v0; v < ref.vertexOffsets[j + 1]; ++v)
      ASSERT_EQ(ref.vertexValue[v], static_cast<std::int32_t>(j));
  }
}

// The sink API writes the same output as the Isosurface API (float points,
// VTK-style offsets, source tets), block by block.
TEST(MarchingTetrahedra, SinkWritesTheSameOutput)
{
  MtCase s = kuhnGrid(12, -1.0, 1.0, [](double x, double y, double z) { return x * x + 2 * y * y + z * z + 0.3 * x; });
  const std::vector<double> values = { 0.2, 0.5, 0.9 };
  const MeshView mv = s.mesh.view();
  IntervalTree tree;
  tree.build(mv);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  const Isosurface ref = mt.extract(values, tree);

  struct Sink : IsosurfaceSink
  {
    std::vector<float> points, normals;
    std::vector<Id> triangles, tets, offsets{ 0 };
    std::vector<IsoVertexSource> sources;
    std::vector<std::int32_t> order;
    IsosurfaceBlock allocate(std::int32_t j, Id nTri, Id nV) override
    {
      order.push_back(j);
      const Id t0 = static_cast<Id>(tets.size()), v0 = static_cast<Id>(points.size() / 3);
      points.resize(3 * (v0 + nV));
      normals.resize(3 * (v0 + nV));
      sources.resize(v0 + nV);
      triangles.resize(3 * (t0 + nTri));
      tets.resize(t0 + nTri);
      offsets.resize(t0 + nTri + 1);
      IsosurfaceBlock b;
      b.pointsFloat = points.data() + 3 * v0;
      b.normalsFloat = normals.data() + 3 * v0;
      b.sources = sources.data() + v0;
      b.triangles = triangles.data() + 3 * t0;
      b.vertexBase = v0;
      b.triangleTet = tets.data() + t0;
      b.offsets = offsets.data() + t0;
      b.offsetBase = 3 * t0;
      return b;
    }
  } sink;
  const MarchingTetrahedraStats st = mt.extract(values, tree, sink);
  EXPECT_EQ(sink.order, (std::vector<std::int32_t>{ 0, 1, 2 }));
  EXPECT_EQ(st.cellsProcessed, ref.stats.cellsProcessed);
  EXPECT_EQ(sink.triangles, ref.triangles);
  EXPECT_EQ(sink.tets, ref.triangleTet);
  ASSERT_EQ(sink.points.size(), ref.points.size());
  for (std::size_t i = 0; i < ref.points.size(); ++i)
  {
    ASSERT_EQ(sink.points[i], static_cast<float>(ref.points[i]));
    ASSERT_EQ(sink.normals[i], static_cast<float>(ref.normals[i]));
  }
  for (std::size_t i = 0; i < sink.offsets.size(); ++i)
    ASSERT_EQ(sink.offsets[i], static_cast<Id>(3 * i));
  for (std::size_t v = 0; v < ref.sources.size(); ++v)
  {
    EXPECT_EQ(sink.sources[v].a, ref.sources[v].a);
    EXPECT_EQ(sink.sources[v].t, ref.sources[v].t);
  }
}

// A caller's list may leave out the tets that own (create) shared vertices:
// the cells it holds give exactly their triangles of the full extraction,
// every vertex once and used.
TEST(MarchingTetrahedra, PartialCellListGivesItsCellsTriangles)
{
  MtCase s = kuhnGrid(10, -1.0, 1.0, [](double x, double y, double z) { return std::round(8 * (x * x + y * y + z * z)) + 0.25 * z; });
  const std::vector<double> values = { 2.0, 3.25, 5.0 };
  const MeshView mv = s.mesh.view();
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  const Isosurface full = mt.extract(values);
  std::vector<Id> every(static_cast<std::size_t>(mv.numberOfTets()));
  std::iota(every.begin(), every.end(), Id(0));
  std::mt19937 rng(7);
  std::vector<Id> some;
  for (Id t : every)
    if (rng() % 3 == 0)
      some.push_back(t);
  const Isosurface part = mt.extract(values, std::vector<std::vector<Id>>{ some });
  const std::set<Id> keep(some.begin(), some.end());
  auto corners = [](const Isosurface& iso, Id t) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        c[k][d] = iso.points[3 * iso.triangles[3 * t + k] + d];
    return c;
  };
  std::multiset<std::pair<Id, std::array<std::array<double, 3>, 3>>> want, got;
  for (Id t = 0; t < full.numberOfTriangles(); ++t)
    if (keep.count(full.triangleTet[t]))
      want.insert({ full.triangleTet[t] * 8 + full.triangleValue[t], corners(full, t) });
  for (Id t = 0; t < part.numberOfTriangles(); ++t)
    got.insert({ part.triangleTet[t] * 8 + part.triangleValue[t], corners(part, t) });
  EXPECT_FALSE(got.empty());
  EXPECT_EQ(got, want);
  // every vertex used, and no two vertices of one isovalue from the same source
  std::vector<int> used(static_cast<std::size_t>(part.numberOfPoints()), 0);
  for (Id c : part.triangles)
    used[c] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  std::set<std::tuple<std::int32_t, Id, Id>> src;
  for (Id v = 0; v < part.numberOfPoints(); ++v)
    EXPECT_TRUE(src.insert({ part.vertexValue[v], part.sources[v].a, part.sources[v].b }).second);
}

TEST(MarchingTetrahedra, TypedScalarsMatchDouble)
{
  MtCase s = kuhnGrid(9, 0.0, 8.0, [](double x, double y, double z) { return (x - 3) * (x - 3) + y * z - 2 * z; });
  std::vector<std::int16_t> f16(s.mesh.scalars.begin(), s.mesh.scalars.end());
  std::vector<float> f32x3;
  for (double v : s.mesh.scalars)
  {
    f32x3.push_back(-1.f);
    f32x3.push_back(static_cast<float>(v));
    f32x3.push_back(7.f);
  }
  const std::vector<double> values = { 0, 5, 12.5, 30 };
  const Isosurface ref = s.run(values);
  MeshView mv = s.mesh.view();
  mv.scalars = ScalarView(f16.data(), mv.numberOfPoints());
  MarchingTetrahedra mt16(mv, s.edges, &s.adjacency);
  mt16.setGradients(&s.gradients);
  expectSame(ref, mt16.extract(values));
  mv.scalars = ScalarView(f32x3.data(), mv.numberOfPoints(), 3, 1);
  MarchingTetrahedra mt32(mv, s.edges, &s.adjacency);
  mt32.setGradients(&s.gradients);
  expectSame(ref, mt32.extract(values));
}

TEST(MarchingTetrahedra, BadInputAndNaN)
{
  MtCase s = kuhnGrid(4, 0.0, 3.0, [](double x, double, double) { return x; });
  const MeshView mv = s.mesh.view();
  EdgeTable wrong;
  EXPECT_THROW({ MarchingTetrahedra bad(mv, wrong, nullptr); }, Error);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  EXPECT_THROW(mt.extract({ std::nan("") }), Error);
  EXPECT_THROW(mt.extract({ 1.0 }, std::vector<std::vector<Id>>{ { 0, mv.numberOfTets() } }), Error);
  EXPECT_THROW(mt.extract({ 1.0, 2.0, 3.0 }, std::vector<std::vector<Id>>{ {}, {} }), Error);
  std::vector<double> shortGrad(3);
  mt.setGradients(&shortGrad);
  EXPECT_THROW(mt.extract({ 1.0 }), Error);
  mt.setGradients(nullptr);
  const Isosurface none = mt.extract({});
  EXPECT_EQ(none.numberOfTriangles(), 0);
  EXPECT_EQ(none.triangleOffsets, std::vector<Id>{ 0 });

  // NaN at one point: its tets are skipped, the rest is unchanged
  MtCase n = s;
  n.mesh.scalars[5] = std::nan("");
  MarchingTetrahedra mtn(n.mesh.view(), n.edges, &n.adjacency);
  const Isosurface withNaN = mtn.extract({ 1.5 });
  Id star = 0;
  for (Id t = 0; t < mv.numberOfTets(); ++t)
    for (int k = 0; k < 4; ++k)
      star += mv.tets[t][k] == 5 ? 1 : 0;
  EXPECT_EQ(withNaN.stats.skippedNaN, star);
  for (Id t : withNaN.triangleTet)
    for (int k = 0; k < 4; ++k)
      EXPECT_NE(mv.tets[t][k], 5);
  EXPECT_TRUE(withNaN.normals.empty());
}

TEST(MarchingTetrahedra, AbortThrows)
{
  MtCase s = kuhnGrid(6, 0.0, 1.0, [](double x, double y, double z) { return x + y + z; });
  MarchingTetrahedra mt(s.mesh.view(), s.edges, &s.adjacency);
  Monitor m;
  m.abort = [] { return true; };
  EXPECT_THROW(mt.extract({ 1.5 }, m), Aborted);
}
