// The historical model (thesis 6.2): for a refinement and a decimation
// history, the uniform extraction at mu (one interval-tree query) equals the
// simplification replayed to mu (historyMesh(historyStepsFor(mu, mu))) for
// every distinct level accuracy, just above and below it and in between; the
// extracted mesh is conforming (valid, no face shared by more than two tets,
// closed boundary, the domain's volume for refinement) and its accuracy
// measured at every datum (measureAccuracy) is within mu; the tet budget picks
// the finest level within N tets (checked against every level); bad input
// throws.
#include "tetviz/multires/HistoricalModel.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/Validation.h"
#include "tetviz/simplify/Accuracy.h"
#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <gtest/gtest.h>

#include "MultiresTestUtil.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <vector>

using namespace tetviz;

namespace
{
using namespace tetviz::multirestest;

/// The accuracies to try: every distinct born/dies value, the doubles just
/// around them, midpoints, 0 and far beyond the coarsest level.
std::vector<double> accuracies(const HistoricalModel& m)
{
  std::set<double> v;
  for (Id t = 0; t < m.numberOfTets(); ++t)
    for (double x : { m.born[t], m.dies[t] })
      if (std::isfinite(x))
        v.insert(x);
  std::vector<double> xs(v.begin(), v.end()), out{ 0.0, 10.0 };
  for (std::size_t i = 0; i < xs.size(); ++i)
  {
    out.push_back(xs[i]);
    out.push_back(std::nextafter(xs[i], 1e300));
    if (xs[i] > 0)
      out.push_back(std::nextafter(xs[i], -1e300));
    if (i + 1 < xs.size())
      out.push_back(0.5 * (xs[i] + xs[i + 1]));
  }
  return out;
}

void checkModel(const TetMesh& input, const History& h, double volume, double accurateFrom)
{
  const HistoricalModel model = buildHistoricalModel(h);
  ASSERT_EQ(model.numberOfTets(), static_cast<Id>(h.tets.size()));
  LevelOfDetail lod;
  lod.build(model);
  const std::vector<double> mus = accuracies(model);
  ASSERT_GT(mus.size(), 20u);
  std::set<std::size_t> levelsSeen;
  const PointsView points(input.points.data(), input.numberOfPoints());
  const ScalarView scalars(input.scalars.data(), input.numberOfPoints());
  for (std::size_t i = 0; i < mus.size(); ++i)
  {
    const double mu = mus[i];
    const Id steps = historyStepsFor(h, mu, mu);
    levelsSeen.insert(static_cast<std::size_t>(steps));
    const Tets level = extracted(model, lod, mu);
    ASSERT_EQ(level, sorted(historyMesh(h, steps))) << "mu " << mu << " steps " << steps;
    if (i % 7 == 0 || i < 3)
    {
      expectConforming(input, level, volume);
      const AccuracyReport a = measureAccuracy(points, scalars, level);
      if (mu >= accurateFrom)
      {
        EXPECT_LE(a.maxError, mu + 1e-12) << "mu " << mu << " steps " << steps << " of " << h.steps.size() << " rec " << (steps ? h.steps[steps-1].errorAfter : -1.0) << " datum " << a.worstErrorDatum;
        EXPECT_LE(a.maxWarping, mu + 1e-12) << "mu " << mu;
      }
    }
  }
  // Many distinct levels were visited (steps of equal accuracy make one
  // level), the finest and the coarsest among them.
  EXPECT_GT(levelsSeen.size(), 20u);
  EXPECT_TRUE(levelsSeen.count(0));
  EXPECT_TRUE(levelsSeen.count(h.steps.size()));

  // Budget: the finest accuracy whose level has at most N tets, against the
  // level of every candidate accuracy.
  std::vector<double> candidates = mus;
  std::sort(candidates.begin(), candidates.end());
  for (Id budget : { Id(1), Id(20), Id(60), Id(150), Id(100000) })
  {
    double best = -1;
    for (double mu : candidates)
    {
      const Id k = static_cast<Id>(historyMesh(h, historyStepsFor(h, mu, mu)).size());
      if (k > 0 && k <= budget)
      {
        best = mu;
        break;
      }
    }
    if (best < 0)
    {
      EXPECT_THROW(lod.finestWithin(budget), Error) << budget;
      continue;
    }
    const double mu = lod.finestWithin(budget);
    EXPECT_EQ(mu, best) << budget;
    EXPECT_LE(lod.count(mu), budget);
  }
}

} // namespace

TEST(HistoricalModel, RefinementLevelsAreTheReplayedHistory)
{
  const TetMesh g = grid(9);
  RefinementInput in;
  in.points = PointsView(g.points.data(), g.numberOfPoints());
  in.scalars = ScalarView(g.scalars.data(), g.numberOfPoints());
  in.domain = RefinementDomain::Regular;
  in.gridDims = { { 9, 9, 9 } };
  SimplifyOptions o;
  o.maxError = 0.05;
  o.maxWarping = 0.05;
  o.historyError = 0.0;
  o.historyWarping = 0.0;
  const SimplifiedMesh s = refineDelaunay(in, o);
  ASSERT_TRUE(s.history.refinement);
  ASSERT_GT(s.history.steps.size(), 50u);
  const HistoricalModel m = buildHistoricalModel(s.history);
  EXPECT_EQ(m.finest, 0.0);
  EXPECT_GT(m.coarsest, 0.05);
  checkModel(g, s.history, 1.0, 0.0);
}

TEST(HistoricalModel, DecimationLevelsAreTheReplayedHistory)
{
  const TetMesh g = grid(7);
  SimplifyOptions o;
  o.maxError = 0.02;
  o.maxWarping = 0.02;
  o.historyError = 0.15;
  o.historyWarping = 0.15;
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), o);
  ASSERT_FALSE(s.history.refinement);
  ASSERT_GT(s.history.steps.size(), 50u);
  const HistoricalModel m = buildHistoricalModel(s.history);
  EXPECT_EQ(m.finest, 0.0);
  EXPECT_GT(m.coarsest, 0.02);
  // Every initial tet is born at 0; every level is within mu (the initial mesh is exact).
  for (Id t : s.history.initial)
    EXPECT_EQ(m.born[t], 0.0);
  checkModel(g, s.history, -1.0, 0.0);
}

TEST(HistoricalModel, BadInputThrows)
{
  History h;
  h.tets = { { { 0, 1, 2, 3 } }, { { 0, 1, 2, 4 } } };
  h.initial = { 0 };
  HistoryStep s;
  s.removed = { 0 };
  s.created = { 1 };
  h.steps = { s };
  EXPECT_NO_THROW(buildHistoricalModel(h));
  History twice = h;
  twice.steps.push_back(s); // removes tet 0 again
  EXPECT_THROW(buildHistoricalModel(twice), Error);
  History never = h;
  never.steps[0].created.clear(); // tet 1 never created
  EXPECT_THROW(buildHistoricalModel(never), Error);
  History out = h;
  out.initial = { 7 };
  EXPECT_THROW(buildHistoricalModel(out), Error);

  LevelOfDetail lod;
  lod.build(buildHistoricalModel(h));
  std::vector<Id> ids;
  EXPECT_THROW(lod.extract(-0.01, ids), Error);
  EXPECT_THROW(lod.extract(std::numeric_limits<double>::quiet_NaN(), ids), Error);
  EXPECT_THROW(lod.finestWithin(0), Error);
  const double born[1] = { -1.0 }, dies[1] = { 1.0 };
  EXPECT_THROW(lod.build(born, dies, 1), Error);
}
