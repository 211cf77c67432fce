// Range-based acceptance (thesis 6.5): the important scalars of a transfer
// function hold every scalar of positive opacity (above the threshold) and
// nothing of zero opacity but the closure's ends, the C0 discontinuities of a
// DTF included; on a refinement and a decimation history of a synthetic
// field, the selective refinement with the transfer-function acceptance is
// conforming, every datum whose value has a positive opacity is within the
// fine accuracy and every other within the coarse one, with fewer tets than
// the uniform fine level (and the uniform coarse level misses the fine bound
// at the visible data: the acceptance had work to do); and the error
// widening matters: on a narrow bump, coarse tets whose vertex values all
// miss the opaque range hold visible data (left coarse by vertex values
// alone), which the widened acceptance refines.
#include "tetviz/multires/FieldRangeAcceptance.h"

#include "tetviz/render/TransferFunction.h"
#include "tetviz/split/DiscontinuousTransferFunction.h"

#include <gtest/gtest.h>

#include "MultiresTestUtil.h"

#include <functional>
#include <random>

using namespace tetviz;
using namespace tetviz::multirestest;

namespace
{
TransferFunction band(double a, double b, double c, bool clamp = true)
{
  TransferFunction tf;
  tf.addColor(-2.0, 0, 0, 1);
  tf.addColor(2.0, 1, 0, 0);
  tf.addOpacity(-2.0, 0.0);
  tf.addOpacity(a, 0.0);
  tf.addOpacity(b, 0.8);
  tf.addOpacity(c, 0.0);
  tf.setClamping(clamp);
  return tf;
}

void checkRange(const TetMesh& g, const History& h, double volume)
{
  const HistoricalModel model = buildHistoricalModel(h);
  const FragmentDag dag = buildFragmentDag(model);
  SelectiveRefinement sr(dag);
  const TetsView modelTets(reinterpret_cast<const Id*>(model.tets.data()), model.numberOfTets());
  ASSERT_GT(model.scalarRange, 0.0);
  const double fine = 0.003, coarse = 0.06;

  // A band of opacity inside the field's range; a DTF with that base and a
  // surface at a value of zero opacity.
  const TransferFunction wide = band(0.2, 0.3, 0.4), spike = band(0.29, 0.3, 0.31);
  DiscontinuousTransferFunction dtf;
  dtf.setBase(wide);
  const double iso = 1.0; // inside the field range, at zero opacity
  dtf.addIsosurface(iso, { 1, 1, 1, 0.6 });
  dtf.compile();
  for (int which = 0; which < 3; ++which)
  {
    SCOPED_TRACE(which == 0 ? "band" : which == 1 ? "dtf" : "spike");
    // a narrow spike: few data in it (on this field the coarse tets' vertex
    // values reach it anyway; the case where only the error widening finds
    // the visible data is TheErrorWideningFindsVisibleDataInCoarseTets)
    const TransferFunction& tf = which == 2 ? spike : wide;
    const ScalarRangeSet set = which == 0 ? visibleRanges(wide) : which == 1 ? visibleRanges(dtf) : visibleRanges(spike);
    const FieldRangeThreshold thr{ &dag, &modelTets, g.scalars.data(), model.scalarRange, &set, fine, coarse };
    std::vector<Id> out;
    const Id k = sr.extract(thr, out);
    const Tets mesh = tetsOf(model, out);
    expectConforming(g, mesh, volume);
    auto worst = [&](const Tets& m, double& vis, double& other) {
      return worstBySide(g, m, [&](Id i) { return tf.opacity(g.scalars[i]) > 0.0; }, vis, other);
    };
    double worstVis, worstOther;
    ASSERT_GT(worst(mesh, worstVis, worstOther), which == 2 ? 0 : 10);
    EXPECT_LE(worstVis, std::max(fine, model.finest) + 1e-12);
    EXPECT_LE(worstOther, coarse + 1e-12);
    // the DTF's surface: every output tet it crosses is within the fine bound
    if (which == 1)
    {
      Id crossed = 0;
      for (Id t : out)
      {
        const Id* v = modelTets[t];
        double lo = 1e300, hi = -1e300;
        for (int j = 0; j < 4; ++j)
        {
          lo = std::min(lo, g.scalars[v[j]]);
          hi = std::max(hi, g.scalars[v[j]]);
        }
        if (lo <= iso && iso <= hi)
        {
          ++crossed;
          EXPECT_TRUE(dag.tetError[t] <= fine || dag.consumer[t] < 0) << "tet " << t;
        }
      }
      EXPECT_GT(crossed, 0);
    }
    std::vector<Id> other;
    const Id uniformFine = sr.extract([fine](Id) { return fine; }, other);
    const Id uniformCoarse = sr.extract([coarse](Id) { return coarse; }, other);
    double coarseVis, coarseOther;
    worst(tetsOf(model, other), coarseVis, coarseOther);
    EXPECT_GT(coarseVis, fine);
    EXPECT_LT(k, uniformFine);
    EXPECT_GT(k, uniformCoarse);
    // nothing important: the uniform coarse level
    const ScalarRangeSet none;
    const FieldRangeThreshold thrNone{ &dag, &modelTets, g.scalars.data(), model.scalarRange, &none, fine, coarse };
    EXPECT_EQ(sr.extract(thrNone, out), uniformCoarse);
  }
}
} // namespace

TEST(FieldRangeAcceptance, RangeSet)
{
  ScalarRangeSet s;
  s.add(3, 4);
  s.add(0, 1);
  s.add(0.5, 2);
  s.add(5, 5);
  ASSERT_EQ(s.intervals().size(), 3u);
  EXPECT_EQ(s.intervals()[0], std::make_pair(0.0, 2.0));
  EXPECT_TRUE(s.intersects(2, 2.5));
  EXPECT_FALSE(s.intersects(2.1, 2.9));
  EXPECT_TRUE(s.intersects(4.5, 6));
  EXPECT_FALSE(s.intersects(5.1, 1e300));
  EXPECT_TRUE(s.intersects(-1e300, 0));
  s.add(1.5, 3.5);
  EXPECT_EQ(s.intervals().size(), 2u);
  EXPECT_THROW(s.add(std::nan(""), 1), Error);
}

TEST(FieldRangeAcceptance, VisibleRanges)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (bool clamp : { true, false })
    for (double thr : { 0.0, 0.3 })
    {
      // a band, a ramp to the right, and a constant end (clamped or not)
      TransferFunction tf = band(-1.0, -0.5, 0.0, clamp);
      tf.addOpacity(1.0, 0.0);
      tf.addOpacity(1.5, 0.6);
      tf.addOpacity(2.0, 0.6);
      const ScalarRangeSet set = visibleRanges(tf, thr);
      for (int i = 0; i < 20000; ++i)
      {
        const double s = u(rng);
        if (tf.opacity(s) > thr)
          EXPECT_TRUE(set.contains(s)) << s;
        // outside the set nothing is visible; inside, only the closure's ends
        // (within rounding) are not
        if (!set.contains(s))
          EXPECT_LE(tf.opacity(s), thr) << s;
        else if (tf.opacity(s) <= thr)
        {
          bool nearEnd = false;
          for (const auto& iv : set.intervals())
            nearEnd = nearEnd || std::abs(s - iv.first) < 1e-12 || std::abs(s - iv.second) < 1e-12;
          EXPECT_TRUE(nearEnd) << s;
        }
      }
      EXPECT_EQ(set.contains(2.5), clamp);
      EXPECT_EQ(set.contains(1e300), clamp);
    }
  // a DTF: its jumps and surfaces count even where the base is transparent,
  // a jump into an opaque block opens it
  TransferFunction zero;
  zero.addColor(0, 1, 1, 1);
  zero.addOpacity(0, 0);
  DiscontinuousTransferFunction dtf;
  dtf.setBase(zero);
  dtf.addIsosurface(0.25, { 1, 1, 1, 0.5 });
  dtf.addIsosurface(0.5, { 1, 1, 1, 0.0 }); // invisible, no jump: not important
  dtf.addJump(0.75, { 0, 0, 0, 0 }, { 1, 0, 0, 0.4 });
  dtf.addDiscontinuity(0.9, { 1, 0, 0, 0.4 }, { 1, 1, 1, 0 }, { 0, 0, 0, 0 });
  dtf.compile();
  const ScalarRangeSet set = visibleRanges(dtf);
  EXPECT_TRUE(set.contains(0.25));
  EXPECT_FALSE(set.contains(0.26));
  EXPECT_FALSE(set.contains(0.5));
  EXPECT_TRUE(set.contains(0.75));
  EXPECT_TRUE(set.contains(0.8));
  EXPECT_TRUE(set.contains(0.9));
  EXPECT_FALSE(set.contains(0.95));
  EXPECT_FALSE(set.contains(0.0));
  TransferFunction empty;
  EXPECT_THROW(visibleRanges(empty), Error);
  EXPECT_THROW(visibleRanges(band(0, 1, 2), -1.0), Error);
}

TEST(FieldRangeAcceptance, RefinementHistory)
{
  const TetMesh g = grid(13);
  checkRange(g, refinementHistory(g, 13), 1.0);
}

TEST(FieldRangeAcceptance, DecimationHistory)
{
  const TetMesh g = grid(8);
  checkRange(g, decimationHistory(g), -1.0);
}

// The error widening: a field of ~0 but for a narrow bump (peak ~0.6) between
// grid nodes, opaque only above 0.5 (a few data near the bump's top), and a
// coarse accuracy of 100 % (the coarsest level is within it). The coarse
// tets around the bump have every vertex value near 0, far below the opaque
// range, while data inside them reach it: by vertex values alone they look
// transparent and stay coarse (the visible data then miss the fine bound:
// checked with that unwidened acceptance); widened by their error bound they
// meet the opaque range and are refined, so every visible datum is within the
// fine accuracy.
namespace
{
void checkWidening(const TetMesh& g, const History& h)
{
  const HistoricalModel model = buildHistoricalModel(h);
  const FragmentDag dag = buildFragmentDag(model);
  SelectiveRefinement sr(dag);
  const TetsView modelTets(reinterpret_cast<const Id*>(model.tets.data()), model.numberOfTets());
  TransferFunction tf;
  tf.addColor(0.0, 1, 1, 1);
  tf.addOpacity(0.0, 0.0);
  tf.addOpacity(0.5, 0.0);
  tf.addOpacity(0.6, 0.8);
  tf.setClamping(true);
  const ScalarRangeSet set = visibleRanges(tf);
  const double fine = 0.003, coarse = 1.0;
  auto visible = [&](Id i) { return tf.opacity(g.scalars[i]) > 0.0; };
  const FieldRangeThreshold widened{ &dag, &modelTets, g.scalars.data(), model.scalarRange, &set, fine, coarse };
  // the same acceptance over the vertex values alone
  auto unwidened = [&](Id t) {
    const Id* v = modelTets[t];
    double lo = g.scalars[v[0]], hi = lo;
    for (int k = 1; k < 4; ++k)
    {
      lo = std::min(lo, g.scalars[v[k]]);
      hi = std::max(hi, g.scalars[v[k]]);
    }
    return set.intersects(lo, hi) ? fine : coarse;
  };
  std::vector<Id> out;
  double vis = 0, other = 0;
  // the case: with vertex values alone, visible data stay in coarse tets
  sr.extract(unwidened, out);
  ASSERT_GT(worstBySide(g, tetsOf(model, out), visible, vis, other), 0);
  ASSERT_GT(vis, 0.1) << "the unwidened acceptance leaves the visible data coarse";
  // widened: every visible datum within the fine accuracy
  const Id k = sr.extract(widened, out);
  const Tets mesh = tetsOf(model, out);
  expectConforming(g, mesh, h.refinement ? 1.0 : -1.0);
  worstBySide(g, mesh, visible, vis, other);
  EXPECT_LE(vis, std::max(fine, model.finest) + 1e-12);
  EXPECT_LE(other, coarse + 1e-12);
  std::vector<Id> uniform;
  EXPECT_LT(k, sr.extract([fine](Id) { return fine; }, uniform)); // still variable: fewer than the fine level
}
} // namespace

TEST(FieldRangeAcceptance, TheErrorWideningFindsVisibleDataInCoarseTets)
{
  auto bump = [](double x, double y, double z) {
    const double r2 = (x - 0.55) * (x - 0.55) + (y - 0.45) * (y - 0.45) + (z - 0.5) * (z - 0.5);
    return std::exp(-r2 / 0.01);
  };
  const TetMesh g = grid(11, bump);
  {
    SCOPED_TRACE("refinement");
    checkWidening(g, refinementHistory(g, 11));
  }
  {
    SCOPED_TRACE("decimation");
    checkWidening(g, decimationHistory(g, 1.0));
  }
}
