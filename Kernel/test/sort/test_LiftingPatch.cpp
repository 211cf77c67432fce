// The local proof of non-projectivity (PowerLifting.h, step 4a): a
// non-regular configuration inside a larger mesh is decided NotProjective by
// a patch with an exact certificate (checked here again, exactly, and against
// the LP of the certificate's own tets); regular triangulations of weighted
// points (CGAL) stay Projective and certified, also when the patch method is
// made to run on thousands of violated rows after a single sweep.
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Delaunay.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/sort/PowerLifting.h"

#include "VolumeTestUtil.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>

using namespace tetviz;
using tvtest::delaunayMesh;

namespace
{
/// The "mother of all examples" (a triangle in a triangle, the three
/// quadrilaterals between them split cyclically; rotation > 0: not regular,
/// rotation < 0: regular), coned to an apex above and one below the plane
/// (a bipyramid of 14 tets), shifted by `dx`. A lifting of the bipyramid
/// restricted to the plane would lift the planar triangulation strictly
/// (the plane's triangles are internal faces), so the bipyramid is regular
/// iff the planar triangulation is, robustly for a rotation away from 0.
/// (The extruded prisms of test_VisibilitySort.cpp are not: their vertical
/// faces are only coplanar up to rounding.)
void addCyclicBipyramid(TetMesh& m, double shrink, double rotation, double dx)
{
  const Id base = m.numberOfPoints();
  for (int i = 0; i < 3; ++i)
    m.addPoint(dx + std::cos(2 * M_PI * i / 3), std::sin(2 * M_PI * i / 3), 0.0);
  for (int i = 0; i < 3; ++i)
    m.addPoint(dx + shrink * std::cos(2 * M_PI * i / 3 + rotation), shrink * std::sin(2 * M_PI * i / 3 + rotation), 0.0);
  const Id up = m.addPoint(dx + 0.1, 0.05, 1.0), down = m.addPoint(dx - 0.07, 0.02, -1.0);
  std::vector<std::array<int, 3>> T = { { 3, 4, 5 } };
  for (int i = 0; i < 3; ++i)
  {
    const int o0 = i, o1 = (i + 1) % 3, i0 = 3 + i, i1 = 3 + (i + 1) % 3;
    T.push_back({ o0, o1, i1 });
    T.push_back({ o0, i1, i0 });
  }
  for (const auto& t : T)
    for (const Id apex : { up, down })
    {
      Id q[4] = { base + t[0], base + t[1], base + t[2], apex };
      const MeshView v = m.view();
      if (orientationExact(v.point(q[0]), v.point(q[1]), v.point(q[2]), v.point(q[3])) < 0)
        std::swap(q[1], q[2]);
      m.addTet(q[0], q[1], q[2], q[3]);
    }
}

/// The regular triangulation (CGAL) of n random points in the unit cube with
/// random weights in [0, wmax]; only the points that are vertices are kept.
TetMesh regularMesh(int n, double wmax, unsigned seed)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using RT = CGAL::Regular_triangulation_3<K>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<K::Weighted_point_3> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(K::Point_3(U(rng), U(rng), U(rng)), wmax * U(rng));
  RT rt(pts.begin(), pts.end());
  TetMesh m;
  std::map<RT::Vertex_handle, Id> id;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
  {
    const auto& p = v->point().point();
    id[v] = m.addPoint(p.x(), p.y(), p.z());
  }
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c)
    m.addTet(id[c->vertex(0)], id[c->vertex(1)], id[c->vertex(2)], id[c->vertex(3)]);
  return m;
}

/// The certificate of L re-checked here, independently of the kernel's code:
/// every listed face is internal, every multiplier positive, and on the
/// lifted orientation rows (long double determinants) the multipliers leave,
/// per vertex, a residual tiny against the terms (the kernel's exact
/// multipliers vanish exactly on its exact rows).
/// Returns the tets of the certificate (both sides of each face).
std::vector<Id> checkCertificate(const TetMesh& m, const LiftingResult& L)
{
  using Q = long double;
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  const size_t n = L.certificateMultipliers.size();
  EXPECT_EQ(L.certificateFaces.size(), 2 * n);
  std::map<Id, double> residual, scale;
  std::vector<Id> tets;
  auto det = [&](const Vec3 p[4]) {
    Q a[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        a[r][c] = static_cast<Q>(p[r + 1][c]) - static_cast<Q>(p[0][c]);
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
      a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  for (size_t i = 0; i < n; ++i)
  {
    const Id s = L.certificateFaces[2 * i];
    const int f = static_cast<int>(L.certificateFaces[2 * i + 1]);
    const Id t = adj.neighbor(s, f);
    EXPECT_GE(t, 0);
    if (t < 0)
      continue;
    tets.push_back(s);
    tets.push_back(t);
    EXPECT_GT(L.certificateMultipliers[i], 0.0);
    const Id* sv = v.tets[s];
    const Id* tv = v.tets[t];
    Id e = -1;
    for (int k = 0; k < 4; ++k)
      if (tv[k] != sv[0] && tv[k] != sv[1] && tv[k] != sv[2] && tv[k] != sv[3])
        e = tv[k];
    EXPECT_GE(e, 0);
    if (e < 0)
      continue;
    Vec3 p[4];
    for (int k = 0; k < 4; ++k)
      p[k] = v.point(sv[k]);
    const Q D = det(p);
    const int sg = D > 0 ? 1 : -1;
    const double y = L.certificateMultipliers[i];
    const double ce = static_cast<double>(sg > 0 ? D : -D);
    residual[e] += y * ce;
    scale[e] += std::fabs(y * ce);
    for (int k = 0; k < 4; ++k)
    {
      Vec3 q[4] = { p[0], p[1], p[2], p[3] };
      q[k] = v.point(e);
      const double c = -sg * static_cast<double>(det(q));
      residual[sv[k]] += y * c;
      scale[sv[k]] += std::fabs(y * c);
    }
  }
  for (const auto& r : residual)
    EXPECT_LE(std::fabs(r.second), 1e-9 * scale[r.first]) << "vertex " << r.first;
  std::sort(tets.begin(), tets.end());
  tets.erase(std::unique(tets.begin(), tets.end()), tets.end());
  return tets;
}

TetMesh subMesh(const TetMesh& m, const std::vector<Id>& tets)
{
  TetMesh s;
  std::map<Id, Id> id;
  for (const Id t : tets)
    for (int k = 0; k < 4; ++k)
    {
      const Id p = m.tets[4 * t + k];
      if (!id.count(p))
        id[p] = s.addPoint(m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]);
    }
  for (const Id t : tets)
    s.addTet(id[m.tets[4 * t]], id[m.tets[4 * t + 1]], id[m.tets[4 * t + 2]], id[m.tets[4 * t + 3]]);
  return s;
}
} // namespace

TEST(LiftingPatch, CyclicConfigurationInALargerMeshIsProvedLocally)
{
  for (const double rotation : { 0.3, 0.1 })
  {
    // A Delaunay mesh (lifts by the paraboloid) and, beside it, the cyclic
    // configuration; the LP is kept out (maxLPRows 0), so only the patch
    // method can decide.
    TetMesh m = delaunayMesh(3000, 5);
    addCyclicBipyramid(m, 0.4, rotation, 3.0);
    LiftingOptions o;
    o.maxLPRows = 0;
    o.patchAfterSweeps = 20;
    const LiftingResult L = computeLifting(m.view(), o);
    ASSERT_EQ(L.projectivity, Projectivity::NotProjective)
      << L.message << "; patch: " << L.stats.patchSeeds << " seeds, " << L.stats.patchLPs << " LPs, "
      << L.stats.patchLiftable << " lift, " << L.stats.patchExactFailures << " rejected exactly";
    EXPECT_FALSE(L.certified);
    EXPECT_GT(L.stats.certificateRows, 0);
    EXPECT_LE(L.stats.patchRows, 200);
    EXPECT_NE(L.message.find("exact certificate"), std::string::npos) << L.message;
    const std::vector<Id> tets = checkCertificate(m, L);
    // Every certificate tet is one of the configuration's 14 (the last ones).
    for (const Id t : tets)
      EXPECT_GE(t, m.numberOfTets() - 14);
    // Independently: the certificate's tets alone, by the full LP (no patch
    // method), are not projective either.
    LiftingOptions lp;
    lp.patchProof = false;
    const LiftingResult sub = computeLifting(subMesh(m, tets).view(), lp);
    EXPECT_EQ(sub.projectivity, Projectivity::NotProjective) << sub.message;
  }
}

TEST(LiftingPatch, RegularTriangulationStaysProjectiveAndCertified)
{
  const TetMesh m = regularMesh(3000, 2e-3, 11);
  const LiftingResult L = computeLifting(m.view());
  EXPECT_FALSE(L.delaunay);
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified) << L.message;
  EXPECT_EQ(countLiftingFailures(m.view(), L.weights), 0);
}

TEST(LiftingPatch, NoFalseProofOnALargeRegularTriangulation)
{
  // 20K weighted points: the paraboloid violates thousands of rows; the
  // patch method runs after one sweep (a handicapped start: corrections have
  // not spread yet), on up to 400 seeds. No patch may be proved infeasible.
  const TetMesh m = regularMesh(20000, 4e-4, 13);
  ASSERT_GT(m.numberOfTets(), 100000);
  LiftingOptions o;
  o.patchAfterSweeps = 1;
  o.patchMaxSeeds = 400;
  o.patchSeconds = 60;
  const LiftingResult L = computeLifting(m.view(), o);
  EXPECT_GT(L.stats.startViolations, 1000);
  EXPECT_GT(L.stats.patchLPs, 400);
  EXPECT_NE(L.projectivity, Projectivity::NotProjective) << L.message;
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified) << L.message;
}
