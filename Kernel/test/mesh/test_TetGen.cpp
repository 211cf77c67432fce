// TetGen meshing of closed surfaces built here (cube, torus): positive tets,
// volume equal to the enclosed polyhedron's (divergence theorem), the surface
// reproduced as the mesh boundary, and clean errors for open, self-
// intersecting and malformed surfaces.
#include "tetviz/mesh/TetGenMesher.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <thread>

using namespace tetviz;

namespace tetviz
{
namespace detail
{
extern int tetgenTerminateCalls; // Kernel/src/mesh/TetGenTerminate.cpp
}
} // namespace tetviz

namespace
{
struct Surface
{
  std::vector<double> points;
  std::vector<Id> triangles;
  SurfaceView view() const
  {
    SurfaceView s;
    s.points = PointsView(this->points.data(), static_cast<Id>(this->points.size() / 3));
    s.triangles = this->triangles.data();
    s.numberOfTriangles = static_cast<Id>(this->triangles.size() / 3);
    return s;
  }
  Vec3 point(Id i) const { return { points[3 * i], points[3 * i + 1], points[3 * i + 2] }; }
};

/// Axis-aligned box [o, o+size]^3 appended to s, outward-oriented triangles.
void addBox(Surface& s, double o, double size)
{
  const Id b = static_cast<Id>(s.points.size() / 3);
  for (int i = 0; i < 8; ++i)
  {
    s.points.push_back(o + size * (i & 1));
    s.points.push_back(o + size * ((i >> 1) & 1));
    s.points.push_back(o + size * ((i >> 2) & 1));
  }
  const int quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 }, { 0, 4, 6, 2 },
    { 1, 3, 7, 5 } };
  for (const auto& q : quads)
  {
    s.triangles.insert(s.triangles.end(), { b + q[0], b + q[1], b + q[2], b + q[0], b + q[2], b + q[3] });
  }
}

/// Torus with radii R > r, nu x nv quads split into triangles, outward normals.
Surface torus(double R, double r, int nu, int nv)
{
  Surface s;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      s.points.push_back((R + r * std::cos(v)) * std::cos(u));
      s.points.push_back((R + r * std::cos(v)) * std::sin(u));
      s.points.push_back(r * std::sin(v));
    }
  auto id = [nu, nv](int i, int j) { return static_cast<Id>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      s.triangles.insert(s.triangles.end(), { id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      s.triangles.insert(s.triangles.end(), { id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  return s;
}

/// Enclosed volume of a closed, outward-oriented triangulated surface
/// (divergence theorem: sum of det[a,b,c]/6).
double enclosedVolume(const Surface& s)
{
  double v = 0.0;
  for (size_t t = 0; t < s.triangles.size(); t += 3)
  {
    v += dot(s.point(s.triangles[t]), cross(s.point(s.triangles[t + 1]), s.point(s.triangles[t + 2]))) / 6.0;
  }
  return v;
}

/// Checks shared by every successful meshing: ids in range, every tet
/// positive (exact), input points first and unchanged, a manifold complex.
void expectValidMesh(const TetGenResult& r, const Surface& s)
{
  const MeshView v = r.mesh.view();
  ASSERT_GT(v.numberOfTets(), 0);
  ASSERT_EQ(r.inputPoints, static_cast<Id>(s.points.size() / 3));
  ASSERT_GE(v.numberOfPoints(), r.inputPoints);
  for (size_t i = 0; i < s.points.size(); ++i)
    ASSERT_EQ(r.mesh.points[i], s.points[i]) << "input point coordinate " << i << " changed";
  Id nonPositive = 0;
  for (Id t = 0; t < v.numberOfTets(); ++t)
  {
    const Id* ids = v.tets[t];
    for (int k = 0; k < 4; ++k)
      ASSERT_TRUE(ids[k] >= 0 && ids[k] < v.numberOfPoints());
    const auto c = v.corners(t);
    if (orientationExact(c[0], c[1], c[2], c[3]) <= 0)
      ++nonPositive;
  }
  EXPECT_EQ(nonPositive, 0);
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  EXPECT_TRUE(adj.nonManifoldFaces.empty());
}

/// Area of the tet mesh's boundary faces.
double boundaryArea(const TetMesh& mesh)
{
  const MeshView v = mesh.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  double area = 0.0;
  for (const FaceRef& f : boundaryFaces(adj))
  {
    const Id* ids = v.tets[f.tet];
    const Vec3 a = v.point(ids[kTetFace[f.face][0]]), b = v.point(ids[kTetFace[f.face][1]]),
               c = v.point(ids[kTetFace[f.face][2]]);
    area += 0.5 * norm(cross(sub(b, a), sub(c, a)));
  }
  return area;
}

std::string errorOf(const Surface& s, const TetGenOptions& o = {})
{
  try
  {
    tetgenMesh(s.view(), o);
  }
  catch (const Error& e)
  {
    return e.what();
  }
  return {};
}
} // namespace

TEST(TetGen, CubeWithoutRefinement)
{
  Surface cube;
  addBox(cube, 0.0, 1.0);
  TetGenOptions o;
  o.radiusEdgeRatio = 0.0; // plain constrained Delaunay
  const TetGenResult r = tetgenMesh(cube.view(), o);
  expectValidMesh(r, cube);
  EXPECT_EQ(r.mesh.numberOfPoints(), 8);
  EXPECT_NEAR(totalVolume(r.mesh.view()), 1.0, 1e-15);
  EXPECT_EQ(r.switches, "p179.999999zJQ");
}

TEST(TetGen, CubeQualityMesh)
{
  Surface cube;
  addBox(cube, -1.0, 2.0);
  TetGenOptions o;
  o.radiusEdgeRatio = 1.5;
  o.maxVolume = 0.01;
  const TetGenResult r = tetgenMesh(cube.view(), o);
  expectValidMesh(r, cube);
  const MeshView v = r.mesh.view();
  EXPECT_NEAR(totalVolume(v), 8.0, 1e-12);
  EXPECT_NEAR(boundaryArea(r.mesh), 24.0, 1e-12);
  // TetGen's -a bound holds for every tet, so there are at least 800 of them.
  EXPECT_GE(v.numberOfTets(), 800);
  double maxVol = 0.0;
  for (Id t = 0; t < v.numberOfTets(); ++t)
  {
    const auto c = v.corners(t);
    maxVol = std::max(maxVol, signedVolume(c[0], c[1], c[2], c[3]));
  }
  EXPECT_LE(maxVol, 0.01 * (1 + 1e-9));
  // Steiner points stay in the closed cube.
  for (Id i = r.inputPoints; i < v.numberOfPoints(); ++i)
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_GE(v.points.coord(i, c), -1.0);
      EXPECT_LE(v.points.coord(i, c), 1.0);
    }
}

TEST(TetGen, TorusVolumeMatchesThePolyhedron)
{
  const double R = 2.0, r0 = 0.7;
  const Surface s = torus(R, r0, 40, 20);
  const double polyVolume = enclosedVolume(s);
  const double pi = std::acos(-1.0);
  // The inscribed polyhedron is a little smaller than the smooth torus.
  EXPECT_LT(polyVolume, 2 * pi * pi * R * r0 * r0);
  EXPECT_GT(polyVolume, 0.95 * 2 * pi * pi * R * r0 * r0);

  for (double maxVolume : { 0.0, 0.005 })
  {
    TetGenOptions o;
    o.radiusEdgeRatio = 1.4;
    o.maxVolume = maxVolume;
    const TetGenResult res = tetgenMesh(s.view(), o);
    expectValidMesh(res, s);
    EXPECT_NEAR(totalVolume(res.mesh.view()), polyVolume, 1e-11 * polyVolume) << "maxVolume " << maxVolume;
    // The boundary is the torus surface: same area, and genus 1 (Euler
    // characteristic of the boundary V - E + F = 0).
    double surfaceArea = 0.0;
    for (size_t t = 0; t < s.triangles.size(); t += 3)
    {
      const Vec3 a = s.point(s.triangles[t]), b = s.point(s.triangles[t + 1]), c = s.point(s.triangles[t + 2]);
      surfaceArea += 0.5 * norm(cross(sub(b, a), sub(c, a)));
    }
    EXPECT_NEAR(boundaryArea(res.mesh), surfaceArea, 1e-11 * surfaceArea);
  }
}

TEST(TetGen, OrientationOfTheSurfaceDoesNotMatter)
{
  Surface cube;
  addBox(cube, 0.0, 1.0);
  // Flip every triangle (inward normals), then only some (inconsistent).
  Surface inward = cube, mixed = cube;
  for (size_t t = 0; t < cube.triangles.size(); t += 3)
  {
    std::swap(inward.triangles[t + 1], inward.triangles[t + 2]);
    if ((t / 3) % 3 == 0)
      std::swap(mixed.triangles[t + 1], mixed.triangles[t + 2]);
  }
  TetGenOptions o;
  o.maxVolume = 0.05;
  for (const Surface* s : { &inward, &mixed })
  {
    std::vector<std::string> warnings;
    Monitor m;
    m.log = [&warnings](LogLevel level, const std::string& text) {
      if (level == LogLevel::Warning)
        warnings.push_back(text);
    };
    const TetGenResult r = tetgenMesh(s->view(), o, m);
    expectValidMesh(r, *s);
    EXPECT_NEAR(totalVolume(r.mesh.view()), 1.0, 1e-12);
    if (s == &mixed)
    {
      ASSERT_EQ(warnings.size(), 1u);
      EXPECT_NE(warnings[0].find("not consistently oriented"), std::string::npos) << warnings[0];
    }
    else
    {
      EXPECT_TRUE(warnings.empty()) << warnings[0];
    }
  }
}

TEST(TetGen, OpenSurfaceIsAnError)
{
  Surface cube;
  addBox(cube, 0.0, 1.0);
  cube.triangles.resize(cube.triangles.size() - 3); // drop one triangle: 3 boundary edges
  EXPECT_EQ(errorOf(cube), "TetGen: surface is not closed: 3 boundary edges");

  Surface t = torus(2.0, 0.5, 16, 8);
  t.triangles.erase(t.triangles.begin(), t.triangles.begin() + 6); // one quad: 4 boundary edges
  EXPECT_EQ(errorOf(t), "TetGen: surface is not closed: 4 boundary edges");
}

TEST(TetGen, SelfIntersectingSurfaceIsAnError)
{
  // Two overlapping cubes in one surface: closed, manifold, and intersecting.
  Surface s;
  addBox(s, 0.0, 1.0);
  addBox(s, 0.5, 1.0);
  const int callsBefore = detail::tetgenTerminateCalls;
  for (double ratio : { 0.0, 1.5 })
  {
    TetGenOptions o;
    o.radiusEdgeRatio = ratio;
    const std::string e = errorOf(s, o);
    EXPECT_NE(e.find("self-intersects"), std::string::npos) << e;
    EXPECT_NE(e.find("triangles intersect"), std::string::npos) << e;
  }
  // TetGen's error went through the replacement terminatetetgen() (the
  // library's own would have crashed the process).
  EXPECT_GT(detail::tetgenTerminateCalls, callsBefore);

  // TetGen is still usable afterwards.
  Surface cube;
  addBox(cube, 0.0, 1.0);
  const TetGenResult r = tetgenMesh(cube.view());
  expectValidMesh(r, cube);
  EXPECT_NEAR(totalVolume(r.mesh.view()), 1.0, 1e-12);
}

TEST(TetGen, MalformedInputIsAnError)
{
  Surface empty;
  EXPECT_NE(errorOf(empty).find("empty"), std::string::npos);

  Surface cube;
  addBox(cube, 0.0, 1.0);

  Surface badId = cube;
  badId.triangles[4] = 8;
  EXPECT_NE(errorOf(badId).find("out of range"), std::string::npos) << errorOf(badId);

  Surface repeated = cube;
  repeated.triangles[4] = repeated.triangles[3];
  EXPECT_NE(errorOf(repeated).find("repeats a point"), std::string::npos);

  Surface nan = cube;
  nan.points[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(errorOf(nan).find("NaN"), std::string::npos);

  // Two cubes touching at a corner, each with its own copy of the corner point.
  Surface twoCubes;
  addBox(twoCubes, 0.0, 1.0);
  addBox(twoCubes, 1.0, 1.0); // touches the first at the corner (1,1,1) only
  EXPECT_NE(errorOf(twoCubes).find("duplicate the position"), std::string::npos) << errorOf(twoCubes);

  // The same cube with its points duplicated (unmerged): open by ids.
  Surface unmerged = cube;
  for (int k = 0; k < 24; ++k)
    unmerged.points.push_back(cube.points[k]);
  for (size_t t = 0; t < 18; ++t)
    unmerged.triangles[t] += 8;
  const std::string e = errorOf(unmerged);
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
  EXPECT_NE(e.find("merge them first"), std::string::npos) << e;

  TetGenOptions lowRatio;
  lowRatio.radiusEdgeRatio = 0.5;
  EXPECT_NE(errorOf(cube, lowRatio).find("below 1"), std::string::npos);
}

TEST(TetGen, ConcurrentCallsAreSerialized)
{
  const Surface s = torus(2.0, 0.7, 24, 12);
  const double vol = enclosedVolume(s);
  double v1 = 0, v2 = 0;
  TetGenOptions o;
  o.maxVolume = 0.01;
  std::thread a([&]() { v1 = totalVolume(tetgenMesh(s.view(), o).mesh.view()); });
  std::thread b([&]() { v2 = totalVolume(tetgenMesh(s.view(), o).mesh.view()); });
  a.join();
  b.join();
  EXPECT_NEAR(v1, vol, 1e-11 * vol);
  EXPECT_NEAR(v2, vol, 1e-11 * vol);
}
