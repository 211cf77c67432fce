// Marching Tetrahedra on Kuhn grids: analytic areas of planar sections and
// spheres, closed and oriented surfaces, mixed tet orientations, jittered and
// shuffled grids.
#include "MarchingTetrahedraTestUtil.h"

#include "tetviz/contour/IntervalTree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>
#include <vector>

using namespace tetviz;
using namespace mttest;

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
  MtCase s = jitteredShuffledGrid(n, rng, [](Id i, Id j, Id k) {
    return static_cast<double>((2 * i - 9) * (2 * i - 9) + (2 * j - 9) * (2 * j - 9) + (2 * k - 9) * (2 * k - 9));
  });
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
