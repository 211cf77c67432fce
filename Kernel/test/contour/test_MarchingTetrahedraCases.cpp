// Marching Tetrahedra with three-value classification (thesis section 2.2,
// Figures 2.3 and 2.4): all 81 cases, class-5 faces produced once.
#include "MarchingTetrahedraTestUtil.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

using namespace tetviz;
using namespace mttest;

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
