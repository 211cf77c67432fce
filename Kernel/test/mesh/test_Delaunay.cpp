// Delaunay tetrahedralization (CGAL) against exact and analytic answers:
// empty circumspheres (exact local test), convex hull volume, duplicates,
// degenerate (cospherical grid) input, and the error cases.
#include "tetviz/mesh/Delaunay.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

using namespace tetviz;

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::vector<double> randomPoints(unsigned seed, int n)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p(3 * static_cast<size_t>(n));
  for (double& x : p)
    x = u(rng);
  return p;
}

TetMesh asMesh(const std::vector<double>& pts, const DelaunayResult& r)
{
  TetMesh m;
  m.points = pts;
  m.tets = r.tets;
  return m;
}

/// Every tet positive with the exact predicate, ids in range.
void expectAllPositive(const TetMesh& mesh)
{
  const MeshView v = mesh.view();
  Id bad = 0;
  for (Id t = 0; t < v.numberOfTets(); ++t)
  {
    const Id* ids = v.tets[t];
    for (int k = 0; k < 4; ++k)
      ASSERT_TRUE(ids[k] >= 0 && ids[k] < v.numberOfPoints());
    const auto c = v.corners(t);
    if (orientationExact(c[0], c[1], c[2], c[3]) <= 0)
      ++bad;
  }
  EXPECT_EQ(bad, 0);
}

/// Volume of the convex hull, by CGAL's convex_hull_3 and the divergence theorem.
double hullVolume(const std::vector<double>& pts)
{
  std::vector<K::Point_3> p;
  for (size_t i = 0; i + 2 < pts.size(); i += 3)
    p.emplace_back(pts[i], pts[i + 1], pts[i + 2]);
  CGAL::Surface_mesh<K::Point_3> hull;
  CGAL::convex_hull_3(p.begin(), p.end(), hull);
  double vol = 0.0;
  for (auto f : hull.faces())
  {
    std::vector<K::Point_3> c;
    for (auto v : hull.vertices_around_face(hull.halfedge(f)))
      c.push_back(hull.point(v));
    for (size_t k = 1; k + 1 < c.size(); ++k)
    {
      const Vec3 a{ c[0].x(), c[0].y(), c[0].z() }, b{ c[k].x(), c[k].y(), c[k].z() },
        d{ c[k + 1].x(), c[k + 1].y(), c[k + 1].z() };
      vol += dot(a, cross(b, d)) / 6.0;
    }
  }
  return vol;
}

/// Brute force: for each tet, no input point strictly inside its circumsphere.
Id bruteForceViolations(const TetMesh& mesh)
{
  const MeshView v = mesh.view();
  Id bad = 0;
  for (Id t = 0; t < v.numberOfTets(); ++t)
  {
    const auto c = v.corners(t);
    for (Id i = 0; i < v.numberOfPoints(); ++i)
      if (sideOfSphereExact(c[0], c[1], c[2], c[3], v.point(i)) > 0)
        ++bad;
  }
  return bad;
}
} // namespace

TEST(Delaunay, RandomPointsAreDelaunayAndFillTheHull)
{
  const std::vector<double> pts = randomPoints(20240601u, 5000);
  const DelaunayResult r = delaunay3D(PointsView(pts.data(), 5000));
  EXPECT_TRUE(r.duplicates.empty());
  // Random points in general position: about 6.5 tets per point.
  EXPECT_GT(r.numberOfTets(), 5 * 5000);
  const TetMesh mesh = asMesh(pts, r);
  expectAllPositive(mesh);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);
  EXPECT_NEAR(totalVolume(mesh.view()), hullVolume(pts), 1e-12 * 8);

  // Every point is a vertex, and every face is shared by at most two tets.
  std::set<Id> used(r.tets.begin(), r.tets.end());
  EXPECT_EQ(static_cast<Id>(used.size()), 5000);
  const FaceAdjacency adj = buildFaceAdjacency(mesh.view().tets, 5000);
  EXPECT_TRUE(adj.nonManifoldFaces.empty());
  // Euler characteristic of a 3-ball: V - E + F - T = 1.
  const EdgeTable edges = buildEdgeTable(mesh.view().tets, 5000);
  const Id faces = adj.numberOfInternalFaces + adj.numberOfBoundaryFaces;
  EXPECT_EQ(5000 - edges.numberOfEdges() + faces - r.numberOfTets(), 1);
}

TEST(Delaunay, LocalCheckAgreesWithBruteForce)
{
  const std::vector<double> pts = randomPoints(7u, 300);
  const DelaunayResult r = delaunay3D(PointsView(pts.data(), 300));
  TetMesh mesh = asMesh(pts, r);
  EXPECT_EQ(bruteForceViolations(mesh), 0);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);

  // Replace two tets sharing a face by the three around the segment joining
  // their apexes (a 2-3 flip, valid when that segment crosses the face): the
  // five points are not cospherical, so exactly one of the two configurations
  // is Delaunay and the flipped one must be caught by both tests.
  const FaceAdjacency adj = buildFaceAdjacency(mesh.view().tets, 300);
  Id flippedPair = 0;
  for (Id t = 0; t < mesh.numberOfTets() && flippedPair == 0; ++t)
  {
    for (int f = 0; f < 4 && flippedPair == 0; ++f)
    {
      const Id n = adj.neighbor(t, f);
      if (n < 0)
        continue;
      const Id* a = &mesh.tets[4 * t];
      const Id* b = &mesh.tets[4 * n];
      const Id apex = a[f];
      Id other = -1;
      for (int k = 0; k < 4; ++k)
        if (b[k] != a[kTetFace[f][0]] && b[k] != a[kTetFace[f][1]] && b[k] != a[kTetFace[f][2]])
          other = b[k];
      const Id f0 = a[kTetFace[f][0]], f1 = a[kTetFace[f][1]], f2 = a[kTetFace[f][2]];
      // Face (f0,f1,f2) points out of tet t, towards `other`; the three new
      // tets (f_i, f_i+1, apex, other) are positive when the segment
      // apex-other crosses the face's interior.
      const Id nt[3][4] = { { f0, f1, apex, other }, { f1, f2, apex, other }, { f2, f0, apex, other } };
      bool ok = true;
      for (const auto& q : nt)
        ok = ok &&
          orientationExact(mesh.view().point(q[0]), mesh.view().point(q[1]), mesh.view().point(q[2]),
            mesh.view().point(q[3])) > 0;
      if (!ok)
        continue;
      TetMesh flippedMesh = mesh;
      std::vector<Id> tets;
      for (Id u = 0; u < mesh.numberOfTets(); ++u)
        if (u != t && u != n)
          tets.insert(tets.end(), &mesh.tets[4 * u], &mesh.tets[4 * u] + 4);
      for (const auto& q : nt)
        tets.insert(tets.end(), q, q + 4);
      flippedMesh.tets = tets;
      expectAllPositive(flippedMesh);
      EXPECT_NEAR(totalVolume(flippedMesh.view()), totalVolume(mesh.view()), 1e-12);
      const Id local = countLocalDelaunayViolations(flippedMesh.view());
      EXPECT_GT(local, 0);
      EXPECT_GT(bruteForceViolations(flippedMesh), 0);
      flippedPair = 1;
    }
  }
  EXPECT_EQ(flippedPair, 1);
}

TEST(Delaunay, CubeWithCornersHasCubeVolume)
{
  std::vector<double> pts = randomPoints(99u, 2000);
  for (double& x : pts)
    x = 0.5 * (x + 1.0) * 3.0; // inside [0,3]^3
  for (int c = 0; c < 8; ++c)
  {
    pts.push_back(3.0 * (c & 1));
    pts.push_back(3.0 * ((c >> 1) & 1));
    pts.push_back(3.0 * ((c >> 2) & 1));
  }
  const Id n = static_cast<Id>(pts.size() / 3);
  const DelaunayResult r = delaunay3D(PointsView(pts.data(), n));
  const TetMesh mesh = asMesh(pts, r);
  expectAllPositive(mesh);
  EXPECT_NEAR(totalVolume(mesh.view()), 27.0, 1e-11);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);
}

TEST(Delaunay, FloatPoints)
{
  const std::vector<double> d = randomPoints(3u, 1000);
  std::vector<float> f(d.begin(), d.end());
  const DelaunayResult r = delaunay3D(PointsView(f.data(), 1000));
  TetMesh mesh;
  mesh.points.assign(f.begin(), f.end());
  mesh.tets = r.tets;
  expectAllPositive(mesh);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);
}

TEST(Delaunay, DuplicatesAreReported)
{
  std::vector<double> pts = randomPoints(11u, 200);
  // Point 200 duplicates 5, 201 duplicates 17, 202 duplicates 5 again; and
  // point 3 is moved onto 150 so the representative is the smaller id.
  auto copyPoint = [&pts](Id from) {
    pts.push_back(pts[3 * from]);
    pts.push_back(pts[3 * from + 1]);
    pts.push_back(pts[3 * from + 2]);
  };
  copyPoint(5);
  copyPoint(17);
  copyPoint(5);
  for (int c = 0; c < 3; ++c)
    pts[3 * 150 + c] = pts[3 * 3 + c];
  const Id n = static_cast<Id>(pts.size() / 3);
  const DelaunayResult r = delaunay3D(PointsView(pts.data(), n));
  const std::vector<std::pair<Id, Id>> expected = { { 150, 3 }, { 200, 5 }, { 201, 17 }, { 202, 5 } };
  EXPECT_EQ(r.duplicates, expected);
  std::set<Id> used(r.tets.begin(), r.tets.end());
  EXPECT_EQ(static_cast<Id>(used.size()), n - 4);
  for (const auto& d : expected)
  {
    EXPECT_EQ(used.count(d.first), 0u);
    EXPECT_EQ(used.count(d.second), 1u);
  }
  const TetMesh mesh = asMesh(pts, r);
  expectAllPositive(mesh);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);
}

TEST(Delaunay, RegularGridIsDegenerateButValid)
{
  // 6x5x4 lattice points: every unit cube is cospherical (8 points on one
  // sphere), the worst case for Delaunay. CGAL's symbolic perturbation still
  // yields a valid triangulation with no point strictly inside a circumsphere.
  std::vector<double> pts;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i)
      {
        pts.push_back(i);
        pts.push_back(j);
        pts.push_back(k);
      }
  const Id n = static_cast<Id>(pts.size() / 3);
  const DelaunayResult r = delaunay3D(PointsView(pts.data(), n));
  const TetMesh mesh = asMesh(pts, r);
  expectAllPositive(mesh);
  EXPECT_NEAR(totalVolume(mesh.view()), 5.0 * 4.0 * 3.0, 1e-12);
  EXPECT_EQ(countLocalDelaunayViolations(mesh.view()), 0);
  EXPECT_EQ(bruteForceViolations(mesh), 0);
  std::set<Id> used(r.tets.begin(), r.tets.end());
  EXPECT_EQ(static_cast<Id>(used.size()), n);
  const FaceAdjacency adj = buildFaceAdjacency(mesh.view().tets, n);
  EXPECT_TRUE(adj.nonManifoldFaces.empty());
  // Boundary: 2*(5*4 + 5*3 + 4*3) unit squares, two triangles each.
  EXPECT_EQ(adj.numberOfBoundaryFaces, 4 * (20 + 15 + 12));
}

TEST(Delaunay, ErrorsOnBadInput)
{
  // Fewer than four points.
  std::vector<double> three = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  EXPECT_THROW(delaunay3D(PointsView(three.data(), 3)), Error);

  // All coplanar.
  std::vector<double> plane;
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i)
  {
    const double x = u(rng), y = u(rng);
    plane.push_back(x);
    plane.push_back(y);
    plane.push_back(0.25); // exactly coplanar
  }
  try
  {
    delaunay3D(PointsView(plane.data(), 100));
    ADD_FAILURE() << "coplanar points did not throw";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }

  // Collinear, identical.
  std::vector<double> line, same;
  for (int i = 0; i < 10; ++i)
  {
    line.insert(line.end(), { double(i), double(2 * i), double(3 * i) });
    same.insert(same.end(), { 1.0, 2.0, 3.0 });
  }
  EXPECT_THROW(delaunay3D(PointsView(line.data(), 10)), Error);
  EXPECT_THROW(delaunay3D(PointsView(same.data(), 10)), Error);

  // NaN and infinity.
  std::vector<double> pts = randomPoints(1u, 10);
  pts[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(delaunay3D(PointsView(pts.data(), 10)), Error);
  pts[7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(delaunay3D(PointsView(pts.data(), 10)), Error);
}

TEST(Delaunay, ProgressAndAbort)
{
  const std::vector<double> pts = randomPoints(2u, 20000);
  Monitor m;
  double last = -1.0;
  int calls = 0;
  bool monotone = true;
  m.progress = [&](double f, const char* stage) {
    if (std::string(stage) == "Delaunay")
    {
      monotone = monotone && f >= last;
      last = f;
      ++calls;
    }
  };
  delaunay3D(PointsView(pts.data(), 20000), m);
  EXPECT_GT(calls, 2);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);

  int polls = 0;
  Monitor stop;
  stop.abort = [&polls]() { return ++polls > 3; };
  EXPECT_THROW(delaunay3D(PointsView(pts.data(), 20000), stop), Aborted);
}
