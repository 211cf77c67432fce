// The whole LP of the lifting at once (PowerLifting.h, step 2a; issue 15
// part 3) on the case that stalls the relaxation: a curvilinear, strongly
// stretched grid split the way VTK's vtkDataSetTriangleFilter splits
// hexahedra (one translation-invariant pattern in every hex: the Delaunay of
// the cube's corners for the metric Q = I + offdiag(q12 = a, q13 = q23 = 2a),
// built here as the lower hull of the lifted corners), without a grid index.
// The result must be decided, and certified: every row checked exactly
// (countLiftingFailures) for a lifting, or the exact Gordan certificate
// multiplied out again for a proof.
#include "tetviz/mesh/Geometry.h"
#include "tetviz/sort/PowerLifting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

using namespace tetviz;

namespace
{
/// The tets (corner numbers c = x + 2y + 4z) of the unit cube's regular
/// triangulation for heights x^T Q x: the 4-subsets whose lifted plane has
/// the other corners strictly above.
std::vector<std::array<int, 4>> metricCubePattern(double a)
{
  auto h = [&](int c) {
    const double x = c & 1, y = (c >> 1) & 1, z = (c >> 2) & 1;
    return x * x + y * y + z * z + 2 * a * x * y + 4 * a * x * z + 4 * a * y * z;
  };
  auto pt = [](int c) { return Vec3{ double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1) }; };
  std::vector<std::array<int, 4>> out;
  for (int p = 0; p < 8; ++p)
    for (int q = p + 1; q < 8; ++q)
      for (int r = q + 1; r < 8; ++r)
        for (int s = r + 1; s < 8; ++s)
        {
          const int c[4] = { p, q, r, s };
          // plane z = n.x + b through the 4 lifted corners (4x4 solve by Cramer on differences)
          const Vec3 e1 = sub(pt(q), pt(p)), e2 = sub(pt(r), pt(p)), e3 = sub(pt(s), pt(p));
          const double det = dot(e1, cross(e2, e3));
          if (std::fabs(det) < 1e-12)
            continue;
          const double d1 = h(q) - h(p), d2 = h(r) - h(p), d3 = h(s) - h(p);
          const Vec3 c23 = cross(e2, e3), c31 = cross(e3, e1), c12 = cross(e1, e2);
          Vec3 n;
          for (int k = 0; k < 3; ++k)
            n[k] = (d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det;
          bool lower = true;
          for (int o = 0; o < 8 && lower; ++o)
          {
            if (o == p || o == q || o == r || o == s)
              continue;
            const double above = h(o) - h(p) - dot(n, sub(pt(o), pt(p)));
            lower = above > 1e-9;
          }
          if (lower)
            out.push_back({ c[0], c[1], c[2], c[3] });
        }
  return out;
}

/// An n^3-point grid bent around the y axis (a quarter annulus in x-z), with
/// a wall-normal spacing growing geometrically from `firstCell` (radius 1 to
/// 2), a twist along y, each hex split by metricCubePattern(a); tets
/// oriented positively. No grid index is given to the lifting.
TetMesh stretchedCurvilinearVtkSplit(int n, double firstCell, double a, double bend, int* folds)
{
  Id mismatch = 0;
  TetMesh m;
  // geometric growth: sum_{k<n-1} firstCell * g^k = 1
  double g = 1.5;
  for (int it = 0; it < 200; ++it)
  {
    double s = 0, p = 1;
    for (int k = 0; k < n - 1; ++k, p *= g)
      s += firstCell * p;
    g *= s > 1 ? 0.995 : 1.005;
  }
  std::vector<double> rk(static_cast<size_t>(n), 1.0);
  for (int k = 1; k < n; ++k)
    rk[k] = rk[k - 1] + firstCell * std::pow(g, k - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double th = bend * i / (n - 1) + 0.2 * bend * j / (n - 1);
        const double r = rk[k] / rk[n - 1] * 2.0;
        m.addPoint(r * std::cos(th), 1.5 * j / (n - 1) + 0.05 * std::sin(3.0 * th), r * std::sin(th));
      }
  const auto pattern = metricCubePattern(a);
  auto id = [&](int i, int j, int k) { return static_cast<Id>(i + n * (j + n * k)); };
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
        for (const auto& t : pattern)
        {
          Id q[4];
          for (int c = 0; c < 4; ++c)
            q[c] = id(i + (t[c] & 1), j + ((t[c] >> 1) & 1), k + ((t[c] >> 2) & 1));
          // orientation in index space (the pattern's) and in space must agree: no fold
          auto corner = [](int c) { return Vec3{ double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1) }; };
          const int oi = orientationExact(corner(t[0]), corner(t[1]), corner(t[2]), corner(t[3]));
          const MeshView v = m.view();
          const int ox = orientationExact(v.point(q[0]), v.point(q[1]), v.point(q[2]), v.point(q[3]));
          if (ox != oi)
            ++mismatch;
          if (ox < 0)
            std::swap(q[1], q[2]);
          m.addTet(q[0], q[1], q[2], q[3]);
        }
  // the map may reverse orientation as a whole: a fold is a tet against the majority
  *folds = static_cast<int>(std::min(mismatch, m.numberOfTets() - mismatch));
  return m;
}

/// The "mother of all examples" (test_LiftingPatch.cpp): a triangle in a
/// triangle, the quadrilaterals between them split cyclically (rotation > 0:
/// not regular), coned to an apex above and one below (14 tets).
TetMesh cyclicBipyramid(double shrink, double rotation)
{
  TetMesh m;
  for (int i = 0; i < 3; ++i)
    m.addPoint(std::cos(2 * M_PI * i / 3), std::sin(2 * M_PI * i / 3), 0.0);
  for (int i = 0; i < 3; ++i)
    m.addPoint(shrink * std::cos(2 * M_PI * i / 3 + rotation), shrink * std::sin(2 * M_PI * i / 3 + rotation), 0.0);
  const Id up = m.addPoint(0.1, 0.05, 1.0), down = m.addPoint(-0.07, 0.02, -1.0);
  std::vector<std::array<int, 3>> T = { { 3, 4, 5 } };
  for (int i = 0; i < 3; ++i)
  {
    T.push_back({ i, (i + 1) % 3, 3 + (i + 1) % 3 });
    T.push_back({ i, 3 + (i + 1) % 3, 3 + i });
  }
  for (const auto& t : T)
    for (const Id apex : { up, down })
    {
      Id q[4] = { t[0], t[1], t[2], apex };
      const MeshView v = m.view();
      if (orientationExact(v.point(q[0]), v.point(q[1]), v.point(q[2]), v.point(q[3])) < 0)
        std::swap(q[1], q[2]);
      m.addTet(q[0], q[1], q[2], q[3]);
    }
  return m;
}
} // namespace

TEST(LiftingGlobal, MetricCubePatternIsASixTetSplitWithoutFolds)
{
  EXPECT_EQ(metricCubePattern(0.05).size(), 6u);
  int folds = -1;
  const TetMesh m = stretchedCurvilinearVtkSplit(8, 1e-2, 0.05, 0.6, &folds);
  EXPECT_EQ(m.numberOfTets(), 6 * 7 * 7 * 7);
  EXPECT_EQ(folds, 0);
}

TEST(LiftingGlobal, StretchedCurvilinearVtkSplitIsDecidedAndCertified)
{
  // 2058 tets, a wall-normal spacing growing from 1e-2 of the radius: the
  // paraboloid violates about a third of the rows.
  int folds = -1;
  const TetMesh m = stretchedCurvilinearVtkSplit(8, 1e-2, 0.05, 0.6, &folds);
  ASSERT_EQ(folds, 0);
  for (const int method : { 0, 2, 1 })
  {
    LiftingOptions o;
    o.globalLP = method;
    o.timeLimit = 120; // a safety net only: the assertions are on the decision
    const LiftingResult L = computeLifting(m.view(), o);
    SCOPED_TRACE("globalLP " + std::to_string(method) + ": " + L.message);
    EXPECT_GT(L.stats.paraboloidViolations, 500);
    ASSERT_EQ(L.projectivity, Projectivity::Projective);
    EXPECT_TRUE(L.certified);
    EXPECT_EQ(countLiftingFailures(m.view(), L.weights), 0); // every row, exactly
    if (method > 0)
    {
      EXPECT_EQ(L.stats.globalLPStatus, 0);
      EXPECT_GT(L.stats.globalLPMargin, 0);
      EXPECT_EQ(L.stats.startSource, 4); // the global LP's heights were the start
      EXPECT_LT(L.stats.startViolations, L.stats.paraboloidViolations / 10);
    }
  }
}

TEST(LiftingGlobal, NonRegularConfigurationIsProvedByTheGlobalLP)
{
  const TetMesh m = cyclicBipyramid(0.4, 0.3);
  for (const int method : { 2, 1 })
  {
    LiftingOptions o;
    o.globalLP = method;
    o.patchProof = false; // only the global LP's multipliers can prove it
    const LiftingResult L = computeLifting(m.view(), o);
    SCOPED_TRACE("globalLP " + std::to_string(method) + ": " + L.message);
    EXPECT_EQ(L.stats.globalLPStatus, 1);
    ASSERT_EQ(L.projectivity, Projectivity::NotProjective);
    EXPECT_TRUE(L.stats.farkasExact); // the multipliers, made exact, multiplied out to zero
    EXPECT_GT(L.stats.certificateRows, 0);
    EXPECT_EQ(L.certificateFaces.size(), 2 * L.certificateMultipliers.size());
    for (const double y : L.certificateMultipliers)
      EXPECT_GT(y, 0);
  }
  // The same configuration turned the other way is regular: the global LP lifts it.
  const TetMesh r = cyclicBipyramid(0.4, -0.3);
  LiftingOptions o;
  o.globalLP = 2;
  const LiftingResult L = computeLifting(r.view(), o);
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified) << L.message;
}
