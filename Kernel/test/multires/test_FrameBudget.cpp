// The frame budget (tetviz/multires/FrameBudget.h), with injected costs (no
// clock): under a linear cost a + b t the moving frames converge to the count
// whose cost is the budget, a slower renderer lowers the count, the window
// forgets old frames, and bad options are errors; under a cost dominated by
// pixel fragments that fall slowly with the tets (a ray-integrating mapper),
// the fragment term is tracked within a frame or two from above and below
// (where seconds per tet alone stays over the budget for frames), and a view
// that changes the fragments from frame to frame is covered by the safety
// factor.
#include "tetviz/multires/FrameBudget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace tetviz;

namespace
{
double linearCost(Id tets, double a, double b)
{
  return a + b * static_cast<double>(tets);
}
} // namespace

TEST(FrameBudget, ConvergesToTheCountWhoseCostIsTheBudget)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.05;
  o.initialTets = 1000;
  FrameBudget fb(o);
  EXPECT_EQ(fb.tetsForMovingFrame(), 1000);
  EXPECT_EQ(fb.secondsPerTet(), 0.0);
  const double a = 0.01, b = 1e-6; // budget 0.05 s -> (0.05 - 0.01) / 1e-6 = 40000 tets
  Id t = 0;
  for (int k = 0; k < 40; ++k)
  {
    t = fb.tetsForMovingFrame();
    fb.record(t, linearCost(t, a, b));
  }
  EXPECT_EQ(fb.framesRecorded(), 40);
  EXPECT_NEAR(static_cast<double>(t), 40000.0, 40.0);
  EXPECT_LE(linearCost(t, a, b), o.budgetSeconds * (1 + 1e-3));
  // From above too: a first guess far over the budget comes down.
  o.initialTets = 1000000;
  FrameBudget fromAbove(o);
  for (int k = 0; k < 40; ++k)
  {
    t = fromAbove.tetsForMovingFrame();
    fromAbove.record(t, linearCost(t, a, b));
  }
  EXPECT_NEAR(static_cast<double>(t), 40000.0, 40.0);
}

TEST(FrameBudget, ASlowerRendererGetsFewerTetsAndTheWindowForgets)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.1;
  o.window = 2;
  FrameBudget fb(o);
  fb.record(10000, 0.05); // 5 us per tet
  fb.record(10000, 0.05);
  EXPECT_EQ(fb.tetsForMovingFrame(), 20000);
  fb.record(10000, 0.2); // the view got expensive (zoomed in): 20 us per tet
  fb.record(10000, 0.2);
  EXPECT_EQ(fb.tetsForMovingFrame(), 5000); // the first two frames are out of the window
  EXPECT_DOUBLE_EQ(fb.secondsPerTet(), 2e-5);
  o.margin = 0.5;
  FrameBudget half(o);
  half.record(10000, 0.05);
  EXPECT_EQ(half.tetsForMovingFrame(), 10000);
  // Frames of no measurable time, of no tets or of a bad time.
  FrameBudget zero(o);
  zero.record(300, 0.0);
  zero.record(0, 5.0);
  zero.record(100, NAN);
  EXPECT_EQ(zero.framesRecorded(), 1);
  EXPECT_EQ(zero.tetsForMovingFrame(), 3000);
  zero.reset();
  EXPECT_EQ(zero.framesRecorded(), 0);
  EXPECT_EQ(zero.tetsForMovingFrame(), o.initialTets);
  o.minimumTets = 50000;
  FrameBudget floor(o);
  floor.record(10000, 10.0);
  EXPECT_EQ(floor.tetsForMovingFrame(), 50000);
}

namespace
{
// A ray-integrating mapper: fragments F(t) = 2e5 t^0.3 (times a view factor),
// seconds 0.02 + 2e-6 t + 1e-7 F.
double fragmentsOf(Id t, double view = 1.0)
{
  return view * 2e5 * std::pow(static_cast<double>(t), 0.3);
}
double fragmentCost(Id t, double view = 1.0)
{
  return 0.02 + 2e-6 * static_cast<double>(t) + 1e-7 * fragmentsOf(t, view);
}
/// The count whose cost is `seconds` (bisection on the increasing cost).
Id countCosting(double seconds)
{
  Id lo = 1, hi = 100000000;
  while (hi - lo > 1)
  {
    const Id mid = (lo + hi) / 2;
    (fragmentCost(mid) <= seconds ? lo : hi) = mid;
  }
  return lo;
}
} // namespace

TEST(FrameBudget, TracksACostWithAFragmentTerm)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.5;
  o.margin = 0.9;
  const Id best = countCosting(o.margin * o.budgetSeconds); // ~20,000 tets
  ASSERT_GT(best, 10000);
  ASSERT_LT(best, 40000);
  for (Id initial : { Id(2000), Id(200000) })
  {
    SCOPED_TRACE("initial " + std::to_string(initial));
    o.initialTets = initial;
    FrameBudget withFragments(o), perTetOnly(o);
    int overWith = 0, overPerTet = 0;
    Id t = 0;
    for (int k = 0; k < 12; ++k)
    {
      t = withFragments.tetsForMovingFrame();
      const double s = fragmentCost(t);
      withFragments.record(t, s, fragmentsOf(t));
      overWith += s > o.budgetSeconds;
      if (k >= 2)
        EXPECT_LE(s, o.budgetSeconds) << "frame " << k; // tracked after two frames
      const Id u = perTetOnly.tetsForMovingFrame();
      perTetOnly.record(u, fragmentCost(u));
      overPerTet += fragmentCost(u) > o.budgetSeconds;
    }
    EXPECT_TRUE(withFragments.usesFragments());
    EXPECT_FALSE(perTetOnly.usesFragments());
    // converged to the count whose cost is the aimed share of the budget
    EXPECT_NEAR(static_cast<double>(t), static_cast<double>(best), 0.02 * best);
    EXPECT_NEAR(withFragments.predictedSeconds(t), fragmentCost(t), 0.02 * fragmentCost(t));
    EXPECT_LE(overWith, 2);
    if (initial > best)
      EXPECT_GE(overPerTet, overWith + 2); // seconds per tet alone comes down slowly: the cost hardly falls with t
  }
}

TEST(FrameBudget, ASafetyFactorCoversAViewThatChangesTheFragments)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.5;
  o.margin = 0.9;
  FrameBudget fb(o);
  int over = 0;
  double worst = 0;
  for (int k = 0; k < 36; ++k)
  {
    // a turntable: the projected area, so the fragments, change with the view (+-15 %)
    const double view = 1.0 + 0.15 * std::sin(2.0 * M_PI * k / 12.0);
    const Id t = fb.tetsForMovingFrame();
    const double s = fragmentCost(t, view);
    fb.record(t, s, fragmentsOf(t, view));
    if (k >= 4)
    {
      over += s > o.budgetSeconds;
      worst = std::max(worst, s);
    }
  }
  EXPECT_GT(fb.safety(), 1.0);
  EXPECT_LE(fb.safety(), o.maxSafety);
  EXPECT_EQ(over, 0) << "worst " << worst;
  // without the safety factor some frames of the dearer views are over
  o.maxSafety = 1.0;
  FrameBudget bare(o);
  int bareOver = 0;
  for (int k = 0; k < 36; ++k)
  {
    const double view = 1.0 + 0.15 * std::sin(2.0 * M_PI * k / 12.0);
    const Id t = bare.tetsForMovingFrame();
    const double s = fragmentCost(t, view);
    bare.record(t, s, fragmentsOf(t, view));
    bareOver += k >= 4 && s > o.budgetSeconds;
  }
  EXPECT_GT(bareOver, 0);
}

TEST(FrameBudget, BadOptionsAreErrors)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.budgetSeconds = NAN;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.budgetSeconds = 1;
  o.window = 0;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.window = 1;
  o.margin = 1.5;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.margin = 1;
  o.initialTets = 0;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.initialTets = 1;
  o.maxGrowth = 0.5;
  EXPECT_THROW(FrameBudget{ o }, Error);
  o.maxGrowth = 2;
  o.maxSafety = NAN;
  EXPECT_THROW(FrameBudget{ o }, Error);
}

namespace
{
// A turntable whose views change the fragments by +-45 % (Blunt Fin's
// levels: 1.1 M to 2.9 M fragments at about the same tets).
double turntableView(int k)
{
  return 1.0 + 0.45 * std::sin(2.0 * M_PI * k / 12.0);
}
struct TurntableRun
{
  int over = 0;
  double medianSeconds = 0;
};
// 36 moving frames; with `estimates` the caller estimates the fragments of
// each candidate in the next view (within +-5 %, biased by 1/1.3 like a
// renderer that culls transparent tets) and asks again once, as
// tvMultiresLevelOfDetail does.
TurntableRun runTurntable(FrameBudgetOptions o, bool estimates)
{
  FrameBudget fb(o);
  TurntableRun run;
  std::vector<double> seconds;
  for (int k = 0; k < 36; ++k)
  {
    const double view = turntableView(k);
    auto estimateOf = [&](Id t) { return fragmentsOf(t, view) / 1.3 * (1.0 + 0.05 * std::cos(7.0 * k + t)); };
    Id t = fb.tetsForMovingFrame();
    double e = estimateOf(t);
    if (estimates)
    {
      t = fb.tetsForMovingFrame(t, e);
      e = estimateOf(t);
      const double p = fb.predictedSeconds(t, e);
      if (fb.usesEstimates())
        EXPECT_NEAR(p / fb.safety(), fragmentCost(t, view), 0.1 * fragmentCost(t, view)) << "frame " << k;
    }
    const double s = fragmentCost(t, view);
    fb.record(t, s, fragmentsOf(t, view), estimates ? e : -1.0);
    if (k >= 4)
    {
      run.over += s > o.budgetSeconds;
      seconds.push_back(s);
    }
  }
  if (estimates)
  {
    EXPECT_TRUE(fb.usesEstimates());
    EXPECT_NEAR(fb.fragmentRatio(), 1.3, 0.1);
  }
  std::sort(seconds.begin(), seconds.end());
  run.medianSeconds = seconds[seconds.size() / 2];
  return run;
}
} // namespace

TEST(FrameBudget, TheNextViewsEstimatedFragmentsHoldTheBudget)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.5;
  o.margin = 0.9;
  const TurntableRun withEstimates = runTurntable(o, true);
  const TurntableRun safetyOnly = runTurntable(o, false);
  EXPECT_EQ(withEstimates.over, 0);
  // the budget used: within 15 % of the aimed share on the median frame
  EXPECT_GT(withEstimates.medianSeconds, 0.85 * o.margin * o.budgetSeconds);
  // without the view's estimate the safety factor (capped at 2) cannot cover
  // a 2.6x range: frames over the budget, or a median far below it
  EXPECT_TRUE(safetyOnly.over > 0 || safetyOnly.medianSeconds < 0.7 * o.margin * o.budgetSeconds)
    << safetyOnly.over << " over, median " << safetyOnly.medianSeconds;
  EXPECT_GT(withEstimates.medianSeconds, safetyOnly.medianSeconds);
}

TEST(FrameBudget, EstimatesAreIgnoredUntilEveryFrameOfTheWindowHasOne)
{
  FrameBudgetOptions o;
  o.budgetSeconds = 0.5;
  o.window = 3;
  FrameBudget fb(o);
  fb.record(10000, fragmentCost(10000), fragmentsOf(10000), fragmentsOf(10000));
  EXPECT_TRUE(fb.usesEstimates());
  fb.record(20000, fragmentCost(20000), fragmentsOf(20000)); // no estimate
  EXPECT_FALSE(fb.usesEstimates());
  EXPECT_EQ(fb.tetsForMovingFrame(20000, 1.0), fb.tetsForMovingFrame());
  EXPECT_EQ(fb.predictedSeconds(20000, 1.0), fb.predictedSeconds(20000));
  fb.record(30000, fragmentCost(30000), -1.0, 5.0); // an estimate without fragments is dropped
  fb.record(40000, fragmentCost(40000), fragmentsOf(40000), 2.0 * fragmentsOf(40000));
  EXPECT_FALSE(fb.usesEstimates());
  for (Id t : { Id(50000), Id(60000), Id(70000) })
    fb.record(t, fragmentCost(t), fragmentsOf(t), 0.5 * fragmentsOf(t));
  EXPECT_TRUE(fb.usesEstimates());
  EXPECT_DOUBLE_EQ(fb.fragmentRatio(), 2.0);
  // a view twice as dear gets fewer tets than the calibrated one
  const double e = 0.5 * fragmentsOf(60000);
  EXPECT_LT(fb.tetsForMovingFrame(60000, 2.0 * e), fb.tetsForMovingFrame(60000, e));
}
