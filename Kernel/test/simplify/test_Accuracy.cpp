// The accuracy checker of the simplification (thesis 5.2) against analytic
// answers: exact interpolation of a linear field, the known error of x^2 on
// the cube's corner mesh, the projection of a datum outside a non-convex
// (here: one-tet) domain, and the warping of a curvilinear grid.
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/simplify/Accuracy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace tetviz;

namespace
{
std::vector<std::array<Id, 4>> asTets(const std::vector<Id>& flat, const std::array<Id, 3>& coarseDims,
  const std::array<Id, 3>& fineDims, Id stride)
{
  // Map a coarse grid's ids to the fine grid's (every stride-th point).
  std::vector<std::array<Id, 4>> out;
  for (std::size_t t = 0; t < flat.size(); t += 4)
  {
    std::array<Id, 4> q;
    for (int k = 0; k < 4; ++k)
    {
      const Id c = flat[t + k];
      const Id i = c % coarseDims[0], j = (c / coarseDims[0]) % coarseDims[1], l = c / (coarseDims[0] * coarseDims[1]);
      q[k] = i * stride + fineDims[0] * (j * stride + fineDims[1] * l * stride);
    }
    out.push_back(q);
  }
  return out;
}

struct Grid
{
  std::array<Id, 3> dims;
  std::vector<double> xyz;
  std::vector<double> f;
};

Grid unitGrid(Id n, double (*field)(double, double, double))
{
  Grid g;
  g.dims = { n, n, n };
  for (Id k = 0; k < n; ++k)
    for (Id j = 0; j < n; ++j)
      for (Id i = 0; i < n; ++i)
      {
        const double x = double(i) / double(n - 1), y = double(j) / double(n - 1), z = double(k) / double(n - 1);
        g.xyz.insert(g.xyz.end(), { x, y, z });
        g.f.push_back(field(x, y, z));
      }
  return g;
}
} // namespace

TEST(Accuracy, LinearFieldOnTheCornerMeshIsExact)
{
  const Grid g = unitGrid(5, [](double x, double y, double z) { return 2.0 * x - 3.0 * y + 0.5 * z + 1.0; });
  for (HexSplit split : { HexSplit::Five, HexSplit::Six })
  {
    const auto tets = asTets(splitStructuredGrid({ 2, 2, 2 }, split), { 2, 2, 2 }, g.dims, 4);
    const AccuracyReport r = measureAccuracy(PointsView(g.xyz.data(), 125), ScalarView(g.f.data(), 125), tets);
    EXPECT_LT(r.maxError, 1e-14);
    EXPECT_EQ(r.maxWarping, 0.0);
    EXPECT_EQ(r.outside, 0);
    EXPECT_DOUBLE_EQ(r.scalarRange, 5.5);
    EXPECT_DOUBLE_EQ(r.diagonal, std::sqrt(3.0));
  }
}

TEST(Accuracy, QuadraticFieldHasTheAnalyticError)
{
  // x^2 equals x at the corners, so every corner mesh interpolates x: the
  // error is max |x^2 - x| over x in {0, 1/4, 1/2, 3/4, 1} = 1/4 at x = 1/2.
  const Grid g = unitGrid(5, [](double x, double, double) { return x * x; });
  const auto tets = asTets(splitStructuredGrid({ 2, 2, 2 }, HexSplit::Six), { 2, 2, 2 }, g.dims, 4);
  const AccuracyReport r = measureAccuracy(PointsView(g.xyz.data(), 125), ScalarView(g.f.data(), 125), tets);
  EXPECT_NEAR(r.maxError, 0.25, 1e-14);
  ASSERT_GE(r.worstErrorDatum, 0);
  EXPECT_DOUBLE_EQ(g.xyz[3 * r.worstErrorDatum], 0.5);
  // The full-resolution mesh has no error.
  const auto full = asTets(splitStructuredGrid(g.dims, HexSplit::Six), g.dims, g.dims, 1);
  EXPECT_LT(measureAccuracy(PointsView(g.xyz.data(), 125), ScalarView(g.f.data(), 125), full).maxError, 1e-15);
}

TEST(Accuracy, DatumOutsideIsProjectedOnTheBoundary)
{
  // One tet with f = x, and a datum below its face z = 0 at distance 0.5.
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.25, 0.25, -0.5 };
  const std::vector<double> f = { 0, 1, 0, 0, 3 };
  const std::vector<std::array<Id, 4>> tets = { { 0, 1, 2, 3 } };
  const AccuracyReport r = measureAccuracy(PointsView(xyz.data(), 5), ScalarView(f.data(), 5), tets);
  EXPECT_EQ(r.outside, 1);
  EXPECT_NEAR(r.maxError, (3.0 - 0.25) / 3.0, 1e-14);
  EXPECT_NEAR(r.maxWarping, 0.5 / std::sqrt(4.25), 1e-14);
  EXPECT_EQ(r.worstErrorDatum, 4);
  EXPECT_EQ(r.worstWarpingDatum, 4);
}

TEST(Accuracy, CurvilinearWarpingIsTheDistanceToTheWarpedImage)
{
  // 3x3x3 grid on [0,2]^3, the centre point moved by 0.3 along x; the coarse
  // mesh (the 8 corners) maps the centre's (1,1,1) to the physical (1,1,1).
  Grid g = unitGrid(3, [](double x, double y, double z) { return x + y + z; });
  for (double& c : g.xyz)
  {
    c *= 2.0;
  }
  const Id centre = 1 + 3 * (1 + 3 * 1);
  g.xyz[3 * centre] += 0.3;
  const auto tets = asTets(splitStructuredGrid({ 2, 2, 2 }, HexSplit::Five), { 2, 2, 2 }, g.dims, 2);
  const AccuracyReport r =
    measureAccuracy(PointsView(g.xyz.data(), 27), ScalarView(g.f.data(), 27), tets, g.dims);
  EXPECT_NEAR(r.maxWarping, 0.3 / std::sqrt(12.0), 1e-14);
  EXPECT_EQ(r.worstWarpingDatum, centre);
  EXPECT_LT(r.maxError, 1e-14); // the field is linear in (i,j,k)
  EXPECT_EQ(r.outside, 0);
}

TEST(Accuracy, BadInputIsAnError)
{
  const Grid g = unitGrid(2, [](double x, double, double) { return x; });
  std::vector<std::array<Id, 4>> tets = { { 0, 1, 2, 9 } };
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(g.f.data(), 8), tets), Error);
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(g.f.data(), 8), {}), Error);
  std::vector<double> nan = g.f;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  tets = { { 0, 1, 2, 4 } };
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(nan.data(), 8), tets), Error);
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(g.f.data(), 7), tets), Error);
  // A curvilinear block not covered by the mesh.
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(g.f.data(), 8), tets, { 2, 2, 2 }), Error);
  EXPECT_THROW(measureAccuracy(PointsView(g.xyz.data(), 8), ScalarView(g.f.data(), 8), tets, { 2, 2, 3 }), Error);
}

TEST(Accuracy, ApproximationWithPointsOfItsOwn)
{
  // The 8 corners as a mesh of their own (as a decimator that moves vertices
  // would give), with x^2 at them, against the 5^3 data: the same 1/4.
  const Grid g = unitGrid(5, [](double x, double, double) { return x * x; });
  const Grid c = unitGrid(2, [](double x, double, double) { return x * x; });
  const std::vector<Id> tets = splitStructuredGrid({ 2, 2, 2 }, HexSplit::Five);
  MeshView m;
  m.points = PointsView(c.xyz.data(), 8);
  m.tets = TetsView(tets.data(), static_cast<Id>(tets.size() / 4));
  m.scalars = ScalarView(c.f.data(), 8);
  const AccuracyReport r = measureAccuracyOf(m, PointsView(g.xyz.data(), 125), ScalarView(g.f.data(), 125));
  EXPECT_NEAR(r.maxError, 0.25, 1e-14);
  EXPECT_EQ(r.outside, 0);
  // Shrunk by 10% towards the origin: the data beyond are projected on it.
  std::vector<double> small = c.xyz;
  for (double& v : small)
  {
    v *= 0.9;
  }
  m.points = PointsView(small.data(), 8);
  const AccuracyReport s = measureAccuracyOf(m, PointsView(g.xyz.data(), 125), ScalarView(g.f.data(), 125));
  EXPECT_GT(s.outside, 0);
  EXPECT_NEAR(s.maxWarping, std::sqrt(3.0) * 0.1 / std::sqrt(3.0), 1e-12); // the corner (1,1,1) to (0.9,0.9,0.9)
}
