// Visibility sorting (thesis chapter 3): lifting, power sort, MPVO, checkers.
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Delaunay.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/sort/PowerLifting.h"
#include "tetviz/sort/VisibilitySort.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <memory>
#include <random>

#include <tbb/global_control.h>

using namespace tetviz;
using tvtest::delaunayMesh;

namespace
{
TetMesh kuhnGrid(int n, HexSplit split = HexSplit::Six)
{
  TetMesh m;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.addPoint(i, j, k);
  m.tets = splitStructuredGrid({ n + 1, n + 1, n + 1 }, split);
  return m;
}

/// The "mother of all examples" (a triangle in a triangle, the three
/// quadrilaterals between them split cyclically; not regular), rotated
/// inner triangle, extruded one layer and split into tets by vertex index.
TetMesh cyclicPrisms(double shrink, double rotation)
{
  TetMesh m;
  std::vector<std::array<double, 2>> P;
  for (int i = 0; i < 3; ++i)
    P.push_back({ std::cos(2 * M_PI * i / 3), std::sin(2 * M_PI * i / 3) });
  for (int i = 0; i < 3; ++i)
    P.push_back({ shrink * std::cos(2 * M_PI * i / 3 + rotation), shrink * std::sin(2 * M_PI * i / 3 + rotation) });
  std::vector<std::array<int, 3>> T = { { 3, 4, 5 } };
  for (int i = 0; i < 3; ++i)
  {
    const int o0 = i, o1 = (i + 1) % 3, i0 = 3 + i, i1 = 3 + (i + 1) % 3;
    T.push_back({ o0, o1, i1 });
    T.push_back({ o0, i1, i0 });
  }
  for (int z = 0; z < 2; ++z)
    for (const auto& p : P)
      m.addPoint(p[0], p[1], z);
  for (auto t : T)
  {
    std::sort(t.begin(), t.end());
    const int a = t[0], b = t[1], c = t[2], A = a + 6, B = b + 6, C = c + 6;
    Id tets[3][4] = { { a, b, c, C }, { a, b, B, C }, { a, A, B, C } };
    for (auto& q : tets)
    {
      const MeshView v = m.view();
      if (orientationExact(v.point(q[0]), v.point(q[1]), v.point(q[2]), v.point(q[3])) < 0)
        std::swap(q[2], q[3]);
      m.addTet(q[0], q[1], q[2], q[3]);
    }
  }
  return m;
}

struct Box
{
  Vec3 lo, hi;
  Vec3 centre() const { return scale(add(lo, hi), 0.5); }
  double radius() const { return 0.5 * norm(sub(hi, lo)); }
};
Box boxOf(const TetMesh& m)
{
  Box b{ { 1e300, 1e300, 1e300 }, { -1e300, -1e300, -1e300 } };
  for (Id i = 0; i < m.numberOfPoints(); ++i)
    for (int c = 0; c < 3; ++c)
    {
      b.lo[c] = std::min(b.lo[c], m.points[3 * i + c]);
      b.hi[c] = std::max(b.hi[c], m.points[3 * i + c]);
    }
  return b;
}

/// `count` views: 60% perspective from outside (1.5..4 radii), 20% from
/// inside the box, 20% parallel.
std::vector<View> randomViews(const TetMesh& m, int count, unsigned seed)
{
  const Box b = boxOf(m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<View> out;
  for (int k = 0; k < count; ++k)
  {
    Vec3 dir{ N(rng), N(rng), N(rng) };
    dir = scale(dir, 1.0 / norm(dir));
    const int kind = k % 5;
    if (kind < 3)
      out.push_back(View::perspective(add(b.centre(), scale(dir, b.radius() * (1.5 + 2.5 * U(rng))))));
    else if (kind == 3)
    {
      Vec3 e;
      for (int c = 0; c < 3; ++c)
        e[c] = b.lo[c] + (b.hi[c] - b.lo[c]) * (0.05 + 0.9 * U(rng));
      out.push_back(View::perspective(e));
    }
    else
      out.push_back(View::orthographic(dir));
  }
  return out;
}

/// The subset of the tets whose four vertices all have f > threshold.
TetMesh subset(const TetMesh& m, double (*f)(const Vec3&), double threshold, std::vector<Id>& kept, double unit = 1.0)
{
  TetMesh s;
  s.points = m.points;
  kept.clear();
  const MeshView v = m.view();
  for (Id t = 0; t < m.numberOfTets(); ++t)
  {
    const Id* q = v.tets[t];
    bool in = true;
    for (int k = 0; k < 4 && in; ++k)
      in = f(scale(v.point(q[k]), 1.0 / unit)) > threshold;
    if (in)
    {
      kept.push_back(t);
      s.addTet(q[0], q[1], q[2], q[3]);
    }
  }
  return s;
}

double wavy(const Vec3& p) { return std::sin(7.0 * p[0]) * std::cos(5.0 * p[1]) + std::sin(6.0 * p[2]); }

FaceViolations violationsOf(const TetMesh& m, const FaceAdjacency& adj, const View& v, const std::vector<Id>& order)
{
  return countFaceViolations(m.view(), adj, v, order.data(), static_cast<Id>(order.size()));
}
} // namespace

TEST(VisibilitySort, RadixSortMatchesStdSort)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1e3);
  for (int n : { 0, 1, 7, 1000, 200000 })
  {
    std::vector<double> keys(static_cast<size_t>(n));
    for (auto& k : keys)
      k = (rng() % 4 == 0) ? std::round(N(rng)) : N(rng); // with ties
    if (n > 10)
    {
      keys[3] = -0.0;
      keys[4] = 0.0;
      keys[5] = -1e-300;
    }
    std::vector<std::uint32_t> ids(static_cast<size_t>(n));
    std::iota(ids.begin(), ids.end(), 0u);
    std::vector<std::pair<double, std::uint32_t>> ref;
    for (int i = 0; i < n; ++i)
      ref.emplace_back(keys[i], static_cast<std::uint32_t>(i));
    std::stable_sort(ref.begin(), ref.end(), [](const auto& a, const auto& b) {
      // -0.0 sorts before +0.0 in the bit order; compare as the radix sort does.
      return a.first < b.first || (a.first == b.first && std::signbit(a.first) && !std::signbit(b.first));
    });
    radixSortDoubles(keys, ids);
    for (int i = 0; i < n; ++i)
    {
      ASSERT_EQ(keys[i], ref[i].first) << i;
      ASSERT_EQ(ids[i], ref[i].second) << i;
    }
  }
}

TEST(Lifting, DelaunayFastPathAndExactOrder)
{
  const TetMesh m = delaunayMesh(2000, 11);
  const LiftingResult L = computeLifting(m.view());
  EXPECT_EQ(L.projectivity, Projectivity::Projective);
  EXPECT_EQ(L.global, Projectivity::Projective);
  EXPECT_TRUE(L.delaunay) << L.message;
  EXPECT_TRUE(L.certified);
  EXPECT_TRUE(L.stats.convex);
  EXPECT_EQ(L.stats.relaxSweeps, 0);
  EXPECT_EQ(L.stats.rounds, 0);
  ASSERT_EQ(L.spheres.size(), 4 * static_cast<size_t>(m.numberOfTets()));
  for (double w : L.weights)
    EXPECT_EQ(w, 0.0);
  // The spheres are the circumspheres: every vertex of the tet lies on them.
  const MeshView v = m.view();
  for (Id t = 0; t < m.numberOfTets(); t += 97)
  {
    const Vec3 c{ L.spheres[4 * t], L.spheres[4 * t + 1], L.spheres[4 * t + 2] };
    for (int k = 0; k < 4; ++k)
    {
      const Vec3 p = v.point(v.tets[t][k]);
      EXPECT_NEAR(dot(sub(p, c), sub(p, c)), L.spheres[4 * t + 3], 1e-9 * (1 + L.spheres[4 * t + 3]));
    }
  }
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  MPVOSort mpvo;
  mpvo.setMesh(v, &adj);
  std::vector<Id> order;
  int views = 0;
  for (const View& view : randomViews(m, 100, 3))
  {
    ps.sort(view, SortDirection::BackToFront, order);
    const FaceViolations fv = violationsOf(m, adj, view, order);
    EXPECT_EQ(fv.violations, 0) << "view " << views;
    EXPECT_GT(fv.faces, 0);
    if (views % 10 == 0)
    {
      const RayViolations rv = countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 300, 7);
      EXPECT_GT(rv.pairs, 0);
      EXPECT_EQ(rv.violations, 0) << "view " << views;
      // MPVO: convex and acyclic, so exact too.
      MPVOSort::Stats st;
      mpvo.sort(view, SortDirection::BackToFront, order, &st);
      EXPECT_EQ(st.cyclesBroken, 0);
      EXPECT_EQ(violationsOf(m, adj, view, order).violations, 0);
    }
    ++views;
  }
  // Front to back is the reverse.
  std::vector<Id> b2f, f2b;
  const View view = View::perspective({ 3, -2, 1 });
  ps.sort(view, SortDirection::BackToFront, b2f);
  ps.sort(view, SortDirection::FrontToBack, f2b);
  std::reverse(f2b.begin(), f2b.end());
  EXPECT_EQ(b2f, f2b);
}

TEST(Lifting, KuhnGridLiftsWhereCircumspheresTie)
{
  const TetMesh m = kuhnGrid(8);
  const LiftingResult L = computeLifting(m.view());
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified) << L.message;
  EXPECT_FALSE(L.delaunay);
  EXPECT_GT(L.stats.delaunayTies, 0); // cospherical: 6 tets per cube share a circumsphere
  EXPECT_EQ(L.stats.certificateFailures, 0);
  Id faces = 0;
  EXPECT_EQ(countLiftingFailures(m.view(), L.weights, &faces), 0);
  EXPECT_EQ(faces, L.stats.internalFaces);

  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  // Plain circumspheres (weights 0): adjacent cells of a cube tie.
  PowerSort circ;
  circ.setSpheres(powerSpheres(v, std::vector<double>(static_cast<size_t>(v.numberOfPoints()), 0.0)));
  std::vector<Id> order;
  std::vector<double> keys;
  Id circViolations = 0;
  int n = 0;
  for (const View& view : randomViews(m, 100, 17))
  {
    ps.sort(view, SortDirection::BackToFront, order);
    EXPECT_EQ(violationsOf(m, adj, view, order).violations, 0) << "view " << n;
    if (n % 20 == 0)
    {
      const RayViolations rv = countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 200, 3);
      EXPECT_EQ(rv.violations, 0);
    }
    // Circumsphere keys: exactly equal across the intra-cube faces.
    circ.keys(view, keys);
    Id ties = 0;
    for (Id t = 0; t < v.numberOfTets(); ++t)
      for (int f = 0; f < 4; ++f)
      {
        const Id u = adj.neighbor(t, f);
        if (u > t && t / 6 == u / 6)
          ties += std::fabs(keys[t] - keys[u]) <= 1e-12 * (std::fabs(keys[t]) + 1) ? 1 : 0;
      }
    EXPECT_EQ(ties, 6 * 8 * 8 * 8) << "view " << n; // the 6 internal faces of every cube
    circ.sort(view, SortDirection::BackToFront, order);
    circViolations += violationsOf(m, adj, view, order).violations;
    ++n;
  }
  EXPECT_GT(circViolations, 0); // the tie order is arbitrary, so the circumsphere order fails
}

TEST(Lifting, KuhnFiveTetGridLifts)
{
  const TetMesh m = kuhnGrid(6, HexSplit::Five);
  const LiftingResult L = computeLifting(m.view());
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified);
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  std::vector<Id> order;
  for (const View& view : randomViews(m, 40, 23))
  {
    ps.sort(view, SortDirection::BackToFront, order);
    EXPECT_EQ(violationsOf(m, adj, view, order).violations, 0);
  }
}

TEST(Lifting, CyclicConfigurationIsNotProjectiveAndMPVOFindsACycle)
{
  const TetMesh m = cyclicPrisms(0.4, 0.3);
  LiftingOptions lpOnly; // the LP's Farkas ray (step 4); the patch proof: test_LiftingPatch.cpp
  lpOnly.patchProof = false;
  const LiftingResult L = computeLifting(m.view(), lpOnly);
  EXPECT_EQ(L.projectivity, Projectivity::NotProjective) << L.message;
  EXPECT_GE(L.stats.farkasResidual, 0.0);
  EXPECT_LT(L.stats.farkasResidual, 1e-6);
  EXPECT_FALSE(L.certified);
  // the ray confirmed in exact arithmetic: the certificate's faces and multipliers
  EXPECT_TRUE(L.stats.farkasExact) << L.message;
  EXPECT_GT(L.stats.certificateRows, 0);
  EXPECT_EQ(L.certificateFaces.size(), 2 * static_cast<std::size_t>(L.stats.certificateRows));
  ASSERT_EQ(L.certificateMultipliers.size(), static_cast<std::size_t>(L.stats.certificateRows));
  for (const double y : L.certificateMultipliers)
    EXPECT_GT(y, 0.0);
  // The unrotated (homothetic) configuration, the classic non-regular one, is
  // the degenerate position between the two: its side quads are planar up to
  // the rounding of 0.4. The LP with its margin finds it infeasible, but no
  // exact certificate exists on the LP's rows, so it is not called NotProjective.
  const LiftingResult homothetic = computeLifting(cyclicPrisms(0.4, 0.0).view());
  EXPECT_NE(homothetic.projectivity, Projectivity::NotProjective) << homothetic.message;
  EXPECT_FALSE(homothetic.stats.farkasExact);
  // Rotated the other way it is regular (and acyclic).
  const LiftingResult ok = computeLifting(cyclicPrisms(0.4, -0.3).view());
  EXPECT_EQ(ok.projectivity, Projectivity::Projective);
  EXPECT_TRUE(ok.certified);

  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  MPVOSort mpvo;
  mpvo.setMesh(v, &adj);
  std::vector<Id> order;
  Id cyclicViews = 0;
  bool checked = false;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j)
      for (int k = -5; k <= 10; ++k)
      {
        const View view = View::perspective({ 0.05 * i, 0.05 * j, 0.1 * k });
        MPVOSort::Stats st;
        mpvo.sort(view, SortDirection::BackToFront, order, &st);
        ASSERT_EQ(order.size(), static_cast<size_t>(m.numberOfTets()));
        if (st.cyclesBroken > 0)
        {
          ++cyclicViews;
          // A cycle cannot be ordered: some face is violated whatever the order.
          if (!checked)
          {
            EXPECT_GT(violationsOf(m, adj, view, order).violations, 0);
            checked = true;
          }
        }
      }
  EXPECT_GT(cyclicViews, 0);
}

TEST(Lifting, SubsetsSortWithTheParentSpheres)
{
  for (int which = 0; which < 2; ++which)
  {
    const TetMesh m = which == 0 ? delaunayMesh(3000, 29) : kuhnGrid(10);
    const LiftingResult L = computeLifting(m.view());
    ASSERT_TRUE(L.certified) << L.message;
    std::vector<Id> kept;
    const TetMesh s = subset(m, wavy, which == 0 ? 0.0 : -0.2, kept, which == 0 ? 1.0 : 10.0);
    ASSERT_GT(s.numberOfTets(), m.numberOfTets() / 5);
    ASSERT_LT(s.numberOfTets(), m.numberOfTets());
    std::vector<double> spheres;
    for (Id t : kept)
      spheres.insert(spheres.end(), L.spheres.begin() + 4 * t, L.spheres.begin() + 4 * t + 4);
    const MeshView v = s.view();
    const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
    PowerSort ps;
    ps.setSpheres(spheres);
    std::vector<Id> order;
    Id nonAdjacent = 0;
    for (const View& view : randomViews(s, 20, 41 + which))
    {
      ps.sort(view, SortDirection::BackToFront, order);
      EXPECT_EQ(violationsOf(s, adj, view, order).violations, 0);
      const RayViolations rv = countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 400, 9);
      EXPECT_EQ(rv.violations, 0);
      nonAdjacent += rv.nonAdjacentPairs;
    }
    EXPECT_GT(nonAdjacent, 0); // the subset is non-convex: occlusions through empty space were checked
  }
}

TEST(Lifting, NonConvexMeshIsASubcomplexOfARegularTriangulation)
{
  // An L-shaped Kuhn grid (one octant of the cube removed).
  TetMesh full = kuhnGrid(6);
  TetMesh m;
  m.points = full.points;
  const MeshView fv = full.view();
  for (Id t = 0; t < full.numberOfTets(); ++t)
  {
    Vec3 c{ 0, 0, 0 };
    for (int k = 0; k < 4; ++k)
      c = add(c, scale(fv.point(fv.tets[t][k]), 0.25));
    if (c[0] > 3 && c[1] > 3 && c[2] > 3)
      continue;
    m.addTet(fv.tets[t][0], fv.tets[t][1], fv.tets[t][2], fv.tets[t][3]);
  }
  const LiftingResult L = computeLifting(m.view());
  EXPECT_FALSE(L.stats.convex);
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_EQ(L.global, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified);
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  std::vector<Id> order;
  Id nonAdjacent = 0;
  for (const View& view : randomViews(m, 20, 5))
  {
    ps.sort(view, SortDirection::BackToFront, order);
    EXPECT_EQ(violationsOf(m, adj, view, order).violations, 0);
    const RayViolations rv = countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 400, 13);
    EXPECT_EQ(rv.violations, 0);
    nonAdjacent += rv.nonAdjacentPairs;
  }
  EXPECT_GT(nonAdjacent, 0);
}

TEST(Lifting, DegenerateTetsAndDuplicatePoints)
{
  // A Kuhn grid whose layer k = 3 is doubled (a second copy of its points at
  // the same positions): the tets between the copies have zero volume.
  const int n = 5;
  TetMesh m;
  for (int k = 0; k <= n + 1; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.addPoint(i, j, k <= 3 ? k : k - 1);
  m.tets = splitStructuredGrid({ n + 1, n + 1, n + 2 }, HexSplit::Six);
  const LiftingResult L = computeLifting(m.view());
  EXPECT_EQ(L.stats.mergedPoints, (n + 1) * (n + 1));
  EXPECT_EQ(L.stats.degenerateTets, 6 * n * n);
  EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_TRUE(L.certified);
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  std::vector<Id> order;
  for (const View& view : randomViews(m, 20, 77))
  {
    ps.sort(view, SortDirection::BackToFront, order);
    const FaceViolations fv = violationsOf(m, adj, view, order);
    EXPECT_EQ(fv.violations, 0);
    EXPECT_GT(fv.degenerate, 0);
    // Across the collapsed layer the cells overlap face to face: the ray check sees them.
    EXPECT_EQ(countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 300, 3).violations, 0);
  }
}

TEST(VisibilityCheck, ReversedOrderViolatesEveryFace)
{
  const TetMesh m = delaunayMesh(500, 2);
  const LiftingResult L = computeLifting(m.view());
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  std::vector<Id> order;
  const View view = View::perspective({ 2.5, 1.5, -1.0 });
  ps.sort(view, SortDirection::FrontToBack, order); // the wrong direction for the checker
  const FaceViolations fv = violationsOf(m, adj, view, order);
  EXPECT_GT(fv.faces, 0);
  EXPECT_EQ(fv.violations, fv.faces);
  const RayViolations rv = countRayViolations(v, adj, view, order.data(), static_cast<Id>(order.size()), 200, 1);
  EXPECT_GT(rv.pairs, 0);
  EXPECT_EQ(rv.violations, rv.pairs);
}

TEST(VisibilitySort, ParallelIsTheLimitOfPerspective)
{
  const TetMesh m = delaunayMesh(800, 8);
  const LiftingResult L = computeLifting(m.view());
  PowerSort ps;
  ps.setSpheres(L.spheres);
  const Vec3 d = scale(Vec3{ 1, 2, -2 }, 1.0 / 3.0);
  std::vector<Id> par, far;
  ps.sort(View::orthographic(d), SortDirection::BackToFront, par);
  ps.sort(View::perspective(scale(d, -1e7)), SortDirection::BackToFront, far);
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  EXPECT_EQ(violationsOf(m, adj, View::orthographic(d), par).violations, 0);
  EXPECT_EQ(violationsOf(m, adj, View::orthographic(d), far).violations, 0);
}

// The index-space heights of a structured split lift the tets of any affine
// image of the grid (every bend strictly positive, exact check), and the
// heights of the other split do not: the test can fail.
TEST(Lifting, StructuredHeightsLiftAffineGrids)
{
  const std::array<Id, 3> dims{ 7, 5, 6 };
  // An anisotropic, sheared, rotated image of the lattice.
  const double A[3][3] = { { 1.0, 0.3, 0.0 }, { -0.2, 0.25, 0.1 }, { 0.05, 0.0, 2.5 } };
  for (const HexSplit split : { HexSplit::Six, HexSplit::Five })
  {
    TetMesh m;
    for (Id k = 0; k < dims[2]; ++k)
      for (Id j = 0; j < dims[1]; ++j)
        for (Id i = 0; i < dims[0]; ++i)
        {
          const double v[3] = { double(i), double(j), double(k) };
          double p[3];
          for (int r = 0; r < 3; ++r)
            p[r] = A[r][0] * v[0] + A[r][1] * v[1] + A[r][2] * v[2] + 10.0;
          m.addPoint(p[0], p[1], p[2]);
        }
    tvtest::addGridTets(m, dims, split);
    const MeshView v = m.view();
    auto weightsOf = [&](const std::vector<double>& h) {
      std::vector<double> w(h.size());
      for (Id p = 0; p < v.numberOfPoints(); ++p)
      {
        const Vec3 x = v.point(p);
        w[p] = dot(x, x) - h[p];
      }
      return w;
    };
    const std::vector<double> h = structuredLiftingHeights(dims, split);
    Id faces = 0;
    EXPECT_EQ(countLiftingFailures(v, weightsOf(h), &faces), 0) << static_cast<int>(split);
    EXPECT_GT(faces, 0);
    const HexSplit other = split == HexSplit::Six ? HexSplit::Five : HexSplit::Six;
    EXPECT_GT(countLiftingFailures(v, weightsOf(structuredLiftingHeights(dims, other))), 0);
    // As a start, the lifting needs no repair.
    LiftingOptions opt;
    opt.startHeights = h;
    opt.indexPerturbation = false;
    const LiftingResult L = computeLifting(v, opt);
    EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
    EXPECT_TRUE(L.certified);
    EXPECT_EQ(L.stats.startViolations, 0) << L.message;
    EXPECT_GT(L.stats.startHeightsFactor, 0.0);
    opt.startHeights.pop_back();
    EXPECT_THROW(computeLifting(v, opt), Error);
  }
}

namespace
{
/// MPVO as Williams (1992) defines it, written out from the mesh in the
/// plainest way (no precomputed face planes, sides or neighbour masks):
/// the cell across face f of c is behind c when the eye is on c's side of
/// the face; depth-first visits, behind cells first, faces in the order
/// 0..3, post-order back to front; roots the cells with a boundary face by
/// decreasing centroid distance (ties by id), then every cell by id; a back
/// edge is ignored. `backEdges` counts those.
std::vector<Id> textbookMPVO(const TetMesh& m, const FaceAdjacency& adj, const View& view, Id& backEdges)
{
  const MeshView v = m.view();
  const Id nt = v.numberOfTets();
  auto behindOf = [&](Id c, int f) -> Id {
    const Id u = adj.neighbor(c, f);
    if (u < 0)
      return -1;
    const Id* t = v.tets[c];
    const Vec3 a = v.point(t[kTetFace[f][0]]), b = v.point(t[kTetFace[f][1]]), d = v.point(t[kTetFace[f][2]]);
    const Vec3 n = cross(sub(b, a), sub(d, a));
    const double cellSide = dot(n, sub(v.point(t[f]), a));
    const double eyeSide = view.parallel ? -dot(n, view.direction) : dot(n, sub(view.eye, a));
    return (cellSide > 0) == (eyeSide > 0) ? u : -1;
  };
  std::vector<std::pair<double, Id>> roots;
  for (Id c = 0; c < nt; ++c)
  {
    bool boundary = false;
    for (int f = 0; f < 4; ++f)
      boundary = boundary || adj.neighbor(c, f) < 0;
    if (!boundary)
      continue;
    Vec3 ctr{ 0, 0, 0 };
    for (int k = 0; k < 4; ++k)
      ctr = add(ctr, scale(v.point(v.tets[c][k]), 0.25));
    const double key = view.parallel ? dot(ctr, scale(view.direction, 1.0 / norm(view.direction))) : dot(sub(ctr, view.eye), sub(ctr, view.eye));
    roots.push_back({ -key, c });
  }
  std::sort(roots.begin(), roots.end());
  std::vector<int> colour(static_cast<size_t>(nt), 0);
  std::vector<Id> order;
  backEdges = 0;
  std::function<void(Id)> visit = [&](Id c) {
    colour[c] = 1;
    for (int f = 0; f < 4; ++f)
    {
      const Id u = behindOf(c, f);
      if (u < 0)
        continue;
      if (colour[u] == 1)
        ++backEdges;
      else if (colour[u] == 0)
        visit(u);
    }
    colour[c] = 2;
    order.push_back(c);
  };
  for (const auto& r : roots)
    if (!colour[r.second])
      visit(r.second);
  for (Id c = 0; c < nt; ++c)
    if (!colour[c])
      visit(c);
  return order;
}
} // namespace

TEST(VisibilitySort, MPVOIsTheTextbookDepthFirstOrder)
{
  // A non-convex mesh (an L-shaped Kuhn grid, tets shuffled so that ids do
  // not follow the geometry) and the cyclic prisms (back edges): the order,
  // both directions, and the cycles counted, against textbookMPVO().
  TetMesh full = kuhnGrid(7);
  std::vector<Id> keep;
  const MeshView fv = full.view();
  for (Id t = 0; t < full.numberOfTets(); ++t)
  {
    Vec3 c{ 0, 0, 0 };
    for (int k = 0; k < 4; ++k)
      c = add(c, scale(fv.point(fv.tets[t][k]), 0.25));
    if (!(c[0] > 3.5 && c[1] > 3.5))
      keep.push_back(t);
  }
  std::mt19937 rng(17);
  std::shuffle(keep.begin(), keep.end(), rng);
  TetMesh lshape;
  lshape.points = full.points;
  for (Id t : keep)
    lshape.addTet(fv.tets[t][0], fv.tets[t][1], fv.tets[t][2], fv.tets[t][3]);
  Id cyclesSeen = 0;
  const TetMesh prisms = cyclicPrisms(0.4, 0.3);
  for (const TetMesh* m : std::vector<const TetMesh*>{ &lshape, &prisms })
  {
    const MeshView v = m->view();
    const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
    MPVOSort mpvo;
    mpvo.setMesh(v, &adj);
    std::vector<View> views = randomViews(*m, 40, 23);
    for (int i = -2; i <= 2; ++i) // eyes near the prisms' axis: cyclic views
      for (int j = -2; j <= 2; ++j)
        views.push_back(View::perspective({ 0.05 * i + 0.013, 0.05 * j + 0.007, 2.1 + 0.3 * i }));
    int k = 0;
    for (const View& view : views)
    {
      Id backEdges = 0;
      const std::vector<Id> expected = textbookMPVO(*m, adj, view, backEdges);
      std::vector<Id> order;
      MPVOSort::Stats st;
      mpvo.sort(view, SortDirection::BackToFront, order, &st);
      ASSERT_EQ(order, expected) << "view " << k;
      EXPECT_EQ(st.cyclesBroken, backEdges) << "view " << k;
      cyclesSeen += backEdges;
      mpvo.sort(view, SortDirection::FrontToBack, order);
      std::reverse(order.begin(), order.end());
      EXPECT_EQ(order, expected) << "view " << k;
      ++k;
    }
  }
  EXPECT_GT(cyclesSeen, 0); // the prisms' cycle was met from some view
}

TEST(VisibilitySort, MPVOOfAMeshOfManyChunksIsTheTextbookOrderOnAnyThreadCount)
{
  // setMesh numbers the faces in parallel over chunks of 8192 cells: a
  // shuffled Kuhn grid of 16,464 tets spans three chunks. Its back-to-front
  // order is the textbook one, with one thread and with all of them.
  TetMesh grid = kuhnGrid(14);
  std::mt19937 rng(29);
  std::vector<std::array<Id, 4>> tets;
  const MeshView gv = grid.view();
  for (Id t = 0; t < grid.numberOfTets(); ++t)
    tets.push_back({ gv.tets[t][0], gv.tets[t][1], gv.tets[t][2], gv.tets[t][3] });
  std::shuffle(tets.begin(), tets.end(), rng);
  TetMesh m;
  m.points = grid.points;
  for (const auto& t : tets)
    m.addTet(t[0], t[1], t[2], t[3]);
  const MeshView v = m.view();
  ASSERT_GT(v.numberOfTets(), 2 * 8192);
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  const std::vector<View> views = randomViews(m, 6, 31);
  std::vector<std::vector<Id>> orders[2]; // [0]: one thread, [1]: all of them
  for (int all = 0; all < 2; ++all)
  {
    std::unique_ptr<tbb::global_control> one;
    if (!all)
      one = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
    MPVOSort mpvo;
    mpvo.setMesh(v, &adj);
    for (const View& view : views)
    {
      std::vector<Id> order;
      mpvo.sort(view, SortDirection::BackToFront, order);
      orders[all].push_back(order);
    }
  }
  for (std::size_t k = 0; k < views.size(); ++k)
  {
    Id backEdges = 0;
    const std::vector<Id> expected = textbookMPVO(m, adj, views[k], backEdges);
    EXPECT_EQ(orders[0][k], expected) << "view " << k << ", one thread";
    EXPECT_EQ(orders[1][k], expected) << "view " << k << ", all threads";
  }
}
