// The frame budget (tetviz/multires/FrameBudget.h), with injected costs (no
// clock): under a linear cost a + b t the moving frames converge to the count
// whose cost is the budget, a slower renderer lowers the count, the window
// forgets old frames, and bad options are errors.
#include "tetviz/multires/FrameBudget.h"

#include <gtest/gtest.h>

#include <cmath>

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
}
