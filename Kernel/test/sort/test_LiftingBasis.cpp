// Smooth-basis lifting start (LiftingBasis.h) on a warped curvilinear grid
// that neither the paraboloid nor the index-space heights of the split lift.
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/sort/LiftingBasis.h"
#include "tetviz/sort/PowerLifting.h"
#include "tetviz/sort/VisibilitySort.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

using namespace tetviz;

namespace
{
/// A C-grid around half a cylinder (like Blunt Fin's around the fin), graded
/// in the radial direction (cells 7x thinner at the wall than outside),
/// flared and wavy along the axis: non-affine, cell shapes changing from
/// flat to round. (Graded much more strongly, 3 times as much, no
/// combination of the 36 functions lifts its 6-tet split.)
TetMesh warpedGrid(const std::array<Id, 3>& dims, HexSplit split)
{
  TetMesh m;
  for (Id k = 0; k < dims[2]; ++k)
    for (Id j = 0; j < dims[1]; ++j)
      for (Id i = 0; i < dims[0]; ++i)
      {
        const double u = double(i) / double(dims[0] - 1), v = double(j) / double(dims[1] - 1),
                     w = double(k) / double(dims[2] - 1);
        const double r = 0.2 + 0.8 * (std::exp(2.0 * u) - 1.0) / (std::exp(2.0) - 1.0);
        const double theta = M_PI * v;
        const double z = w + 0.05 * std::sin(2.0 * M_PI * u) * std::cos(M_PI * v);
        m.addPoint(r * std::cos(theta), r * std::sin(theta) * (1.0 + 0.2 * w), z);
      }
  tvtest::addGridTets(m, dims, split);
  return m;
}

/// Power weights w = |x|^2 - h of heights h.
std::vector<double> weightsOf(const MeshView& v, const std::vector<double>& h)
{
  std::vector<double> w(h.size());
  for (Id p = 0; p < v.numberOfPoints(); ++p)
  {
    const Vec3 x = v.point(p);
    w[p] = dot(x, x) - h[p];
  }
  return w;
}

Id sortViolations(const MeshView& v, const std::vector<double>& spheres, unsigned seed)
{
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  PowerSort sorter;
  sorter.setSpheres(spheres);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Id total = 0;
  std::vector<Id> order;
  for (int k = 0; k < 20; ++k)
  {
    Vec3 d{ N(rng), N(rng), N(rng) };
    d = scale(d, 1.0 / norm(d));
    const View view = k % 4 == 3 ? View::orthographic(d) : View::perspective(scale(d, 3.0 + k % 3));
    sorter.sort(view, SortDirection::BackToFront, order);
    const FaceViolations fv = countFaceViolations(v, adj, view, order.data(), static_cast<Id>(order.size()));
    EXPECT_GT(fv.faces, 0);
    total += fv.violations;
  }
  return total;
}
} // namespace

TEST(LiftingBasis, LiftsAWarpedGridThatTheParaboloidDoesNot)
{
  const std::array<Id, 3> dims{ 14, 12, 9 };
  for (const HexSplit split : { HexSplit::Six, HexSplit::Five })
  {
    SCOPED_TRACE(static_cast<int>(split));
    const TetMesh m = warpedGrid(dims, split);
    const MeshView v = m.view();
    Id faces = 0;
    // The test can fail: the paraboloid (w = 0) and the index-space heights
    // of the split leave faces unlifted (exact count).
    const std::vector<double> zero(static_cast<size_t>(v.numberOfPoints()), 0.0);
    EXPECT_GT(countLiftingFailures(v, zero, &faces), faces / 50);
    EXPECT_GT(countLiftingFailures(v, weightsOf(v, structuredLiftingHeights(dims, split))), 0);

    StructuredGridOrigin grid;
    grid.dims = dims;
    grid.split = split;
    BasisLiftingInfo info;
    const std::vector<double> h = smoothBasisLiftingHeights(v, grid, {}, &info);
    ASSERT_EQ(static_cast<Id>(h.size()), v.numberOfPoints()) << info.message;
    EXPECT_EQ(info.skippedRows, 0) << info.message;
    EXPECT_EQ(info.nonPositiveRows, 0) << info.message;
    EXPECT_GT(info.minBend, 0.0) << info.message;
    EXPECT_GT(info.rank, 1);
    EXPECT_LE(info.rank, info.functions);
    // The heights alone bend every internal face strictly (exact check).
    Id checked = 0;
    EXPECT_EQ(countLiftingFailures(v, weightsOf(v, h), &checked), 0) << info.message;
    EXPECT_EQ(checked, faces);

    // computeLifting takes the smooth-basis start from the grid origin and
    // certifies; the power sort is then exact.
    LiftingOptions opt;
    opt.grid = grid;
    const LiftingResult L = computeLifting(v, opt);
    EXPECT_EQ(L.projectivity, Projectivity::Projective) << L.message;
    EXPECT_TRUE(L.certified) << L.message;
    EXPECT_EQ(L.stats.startSource, 3) << L.message;
    EXPECT_EQ(L.stats.basisViolations, 0) << L.message;
    EXPECT_GT(L.stats.paraboloidViolations, 0);
    EXPECT_EQ(countLiftingFailures(v, L.weights), 0);
    EXPECT_EQ(sortViolations(v, L.spheres, 7u), 0);

    // With the smooth-basis start off, only the cheap starts are tried
    // (stopped after one sweep: this is about the start only).
    LiftingOptions off = opt;
    off.smoothBasisStart = false;
    off.maxSweeps = 1;
    off.maxLPRows = 0;
    const LiftingResult L0 = computeLifting(v, off);
    EXPECT_EQ(L0.stats.basisViolations, -1);
    EXPECT_GT(L0.stats.gridHeightsViolations, 0);
    EXPECT_NE(L0.stats.startSource, 3);
  }
}

// Points in another order than the grid's: the grid index says where each is.
TEST(LiftingBasis, GridIndexOfShuffledPoints)
{
  const std::array<Id, 3> dims{ 10, 9, 7 };
  const TetMesh g = warpedGrid(dims, HexSplit::Six);
  const Id np = g.numberOfPoints();
  std::vector<Id> perm(static_cast<size_t>(np)); // new id of grid point p
  std::iota(perm.begin(), perm.end(), Id(0));
  std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
  TetMesh m;
  m.points.resize(g.points.size());
  const std::vector<int> ijk = structuredGridIndex(dims);
  StructuredGridOrigin grid;
  grid.dims = dims;
  grid.gridIndex.resize(ijk.size());
  for (Id p = 0; p < np; ++p)
    for (int c = 0; c < 3; ++c)
    {
      m.points[3 * perm[p] + c] = g.points[3 * p + c];
      grid.gridIndex[3 * perm[p] + c] = ijk[3 * p + c];
    }
  for (Id t = 0; t < g.numberOfTets(); ++t)
  {
    const Id* q = g.view().tets[t];
    m.addTet(perm[q[0]], perm[q[1]], perm[q[2]], perm[q[3]]);
  }
  const MeshView v = m.view();
  BasisLiftingInfo info;
  const std::vector<double> h = smoothBasisLiftingHeights(v, grid, {}, &info);
  ASSERT_FALSE(h.empty()) << info.message;
  EXPECT_EQ(countLiftingFailures(v, weightsOf(v, h)), 0) << info.message;
  LiftingOptions opt;
  opt.grid = grid;
  const LiftingResult L = computeLifting(v, opt);
  EXPECT_TRUE(L.certified) << L.message;

  // Mismatches are input errors.
  StructuredGridOrigin bad = grid;
  bad.gridIndex.pop_back();
  EXPECT_THROW(smoothBasisLiftingHeights(v, bad), Error);
  opt.grid = bad;
  EXPECT_THROW(computeLifting(v, opt), Error);
  bad = grid;
  bad.gridIndex[5] = static_cast<int>(dims[2]);
  EXPECT_THROW(smoothBasisLiftingHeights(v, bad), Error);
  bad = grid;
  bad.gridIndex.clear(); // then the point count must be the grid's
  bad.dims[0] += 1;
  EXPECT_THROW(smoothBasisLiftingHeights(v, bad), Error);
  bad.dims = { 1, 9, 7 };
  EXPECT_THROW(smoothBasisLiftingHeights(v, bad), Error);
}

// The limit of the method, and why NASA Post does not lift: the Kuhn split
// of an O-grid that closes on itself (the seam's points merged, as Post's
// 38x38 seam plane is) turns all its face diagonals the same way around the
// hole, the cyclic pattern of the thesis's non-projective example. The LP
// finds it infeasible (a numerically checked Farkas ray); the smooth-basis
// start leaves the seam rows (their points have two grid indices) to the
// repair, which cannot fix them, and no lifting is claimed. The vertical
// quads of this grid are exactly planar, so its rows are degenerate: the
// ray does not survive the exact check, and NotProjective is claimed only
// with an exact certificate (session 9; before, the numerical ray decided).
TEST(LiftingBasis, ClosedOGridKuhnSplitIsNotProjective)
{
  const std::array<Id, 3> dims{ 5, 33, 2 };
  TetMesh m;
  for (Id k = 0; k < dims[2]; ++k)
    for (Id j = 0; j < dims[1]; ++j)
      for (Id i = 0; i < dims[0]; ++i)
      {
        const double r = 1.0 + double(i) / double(dims[0] - 1);
        const double theta = 2.0 * M_PI * double(j == dims[1] - 1 ? 0 : j) / double(dims[1] - 1);
        m.addPoint(r * std::cos(theta), r * std::sin(theta), 0.3 * double(k));
      }
  tvtest::addGridTets(m, dims, HexSplit::Six);
  const MeshView v = m.view();
  StructuredGridOrigin grid;
  grid.dims = dims;
  BasisLiftingInfo info;
  const std::vector<double> h = smoothBasisLiftingHeights(v, grid, {}, &info);
  EXPECT_FALSE(h.empty()) << info.message;
  EXPECT_GT(info.skippedRows, 0) << info.message; // the seam rows
  LiftingOptions opt;
  opt.grid = grid;
  const LiftingResult L = computeLifting(v, opt);
  EXPECT_NE(L.projectivity, Projectivity::Projective) << L.message;
  EXPECT_GE(L.stats.farkasResidual, 0.0) << L.message; // the ray was checked numerically
  if (L.projectivity == Projectivity::NotProjective)
    EXPECT_TRUE(L.stats.farkasExact && !L.certificateFaces.empty()) << L.message;
  else
    EXPECT_NE(L.message.find("exact"), std::string::npos) << L.message; // says why it is undecided
  EXPECT_FALSE(L.certified);
  EXPECT_GT(L.stats.mergedPoints, 0);
}
