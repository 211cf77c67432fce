// The projected-tetrahedra renderer's k-buffer (order repair): its short
// path for segments that arrive behind every pending one (the common case of
// an MPVO-sorted frame) gives the same bytes, counts and violation mask as
// the general insertion, for exact, approximate and locally shuffled orders;
// with an order that is exact along every ray, the k-buffer gives the bytes
// of the unbuffered composite (what the power-sorted frames use); the
// optimistic tiles (drawn without the k-buffer, again with it at a segment
// out of order) give the k-buffer's bytes.
#include "tetviz/render/ProjectedTetrahedra.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

using namespace tetviz;

namespace
{
using tvtest::field;
using tvtest::sameBytes;

VolumeRenderSettings settings(bool parallel)
{
  VolumeRenderSettings s = tvtest::boxViewSettings(97, 83);
  s.camera.parallelProjection = parallel;
  s.camera.parallelScale = 0.9;
  TransferFunction& tf = s.transferFunction;
  tf.addOpacity(-1.0, 0.0);
  tf.addOpacity(0.0, 0.9);
  tf.addOpacity(0.2, 0.3);
  tf.addOpacity(0.9, 0.95);
  tf.addOpacity(1.2, 0.1);
  tf.addOpacity(1.6, 0.6);
  s.unitDistance = 0.7;
  return s;
}

struct Frame
{
  VolumeImage img;
  std::vector<std::uint8_t> violations;
  ProjectedTetrahedraStats stats;
};

Frame render(const TetMesh& m, const VolumeRenderSettings& s, const std::vector<Id>& order, int repair, bool fast,
  bool optimistic = true, int tileSize = 32)
{
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  pt.options().orderRepair = repair;
  pt.options().kBufferFastPath = fast;
  pt.options().optimisticKBuffer = optimistic;
  pt.options().tileSize = tileSize;
  Frame f;
  f.img = pt.render(s, order.data(), static_cast<Id>(order.size()));
  f.violations = pt.violationMask();
  f.stats = pt.lastStats();
  return f;
}

TetMesh box()
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 6, 5, 5 };
  return tvtest::boxMesh(lo, hi, n, field);
}

/// The orders the tests draw with: exact MPVO, the centroid order, and the
/// MPVO order with windows of `window` tets shuffled every `step` tets.
struct Orders
{
  std::vector<Id> list[3];
};

Orders testOrders(const TetMesh& m, const VolumeRenderSettings& s, unsigned seed, std::size_t window, std::size_t step)
{
  Orders o;
  o.list[0] = tvtest::mpvoOrder(m.view(), s.camera);
  o.list[1] = centroidDepthOrder(m.view(), s.camera);
  o.list[2] = o.list[0];
  std::mt19937 rng(seed);
  std::vector<Id>& sh = o.list[2];
  for (std::size_t k = 0; k + window <= sh.size(); k += step)
  {
    std::shuffle(sh.begin() + static_cast<std::ptrdiff_t>(k), sh.begin() + static_cast<std::ptrdiff_t>(k + window), rng);
  }
  return o;
}

/// Two frames that must be the same: bytes, mask and counts.
void expectSameFrames(const Frame& a, const Frame& b, const std::string& what)
{
  EXPECT_TRUE(sameBytes(a.img, b.img)) << what;
  EXPECT_EQ(a.violations, b.violations) << what;
  EXPECT_EQ(a.stats.fragments, b.stats.fragments) << what;
  EXPECT_EQ(a.stats.pieces, b.stats.pieces) << what;
  EXPECT_EQ(a.stats.orderRepairs, b.stats.orderRepairs) << what;
  EXPECT_EQ(a.stats.orderViolations, b.stats.orderViolations) << what;
  EXPECT_EQ(a.stats.pixelsWithViolations, b.stats.pixelsWithViolations) << what;
  EXPECT_EQ(a.stats.terminatedFragments, b.stats.terminatedFragments) << what;
}
} // namespace

// The short path and the general insertion: the same composites in the same
// sequence, so the same bytes, counts and mask, whatever the order's errors
// (exact MPVO, the centroid order, windows of the MPVO order shuffled), the
// buffer depth (1, 2, 4, 7) and the projection.
TEST(ProjectedTetrahedraKBuffer, FastPathChangesNoByte)
{
  const TetMesh m = box();
  for (bool parallel : { false, true })
  {
    const VolumeRenderSettings s = settings(parallel);
    const Orders orders = testOrders(m, s, 7, 6, 6);
    Id repairsSeen = 0, violationsSeen = 0;
    for (int o = 0; o < 3; ++o)
    {
      for (int repair : { 1, 2, 4, 7 })
      {
        const Frame a = render(m, s, orders.list[o], repair, true);
        const Frame b = render(m, s, orders.list[o], repair, false);
        ASSERT_GT(a.stats.fragments, 5000);
        expectSameFrames(a, b,
          "parallel " + std::to_string(parallel) + " order " + std::to_string(o) + " repair " + std::to_string(repair));
        if (o > 0)
        {
          repairsSeen += a.stats.orderRepairs;
          violationsSeen += a.stats.orderViolations;
        }
      }
    }
    // The wrong orders did take the general insertion (and past it).
    EXPECT_GT(repairsSeen, 100);
    EXPECT_GT(violationsSeen, 0);
  }
}

// A box is convex: its MPVO order is exact along every ray, the k-buffer
// repairs nothing, and the image is the unbuffered composite's (the path of
// the power-sorted frames, orderRepair 0), byte for byte.
TEST(ProjectedTetrahedraKBuffer, ExactOrderGivesTheUnbufferedBytes)
{
  const TetMesh m = box();
  for (bool parallel : { false, true })
  {
    const VolumeRenderSettings s = settings(parallel);
    const std::vector<Id> mpvo = tvtest::mpvoOrder(m.view(), s.camera);
    const Frame none = render(m, s, mpvo, 0, true);
    ASSERT_GT(none.stats.fragments, 5000);
    EXPECT_EQ(none.stats.orderViolations, 0);
    for (int repair : { 1, 4 })
    {
      const Frame buffered = render(m, s, mpvo, repair, true);
      EXPECT_EQ(buffered.stats.orderRepairs, 0);
      EXPECT_TRUE(sameBytes(buffered.img, none.img)) << "parallel " << parallel << " repair " << repair;
      EXPECT_EQ(buffered.violations, none.violations);
    }
  }
}

// Optimistic tiles (ProjectedTetrahedraOptions::optimisticKBuffer) against
// the k-buffer alone: the same bytes, counts and mask for every order and
// depth; with the exact order no tile is drawn twice, with the wrong ones
// some are and (small tiles) others are not, so both ends of the check run
// in one frame.
TEST(ProjectedTetrahedraKBuffer, OptimisticTilesChangeNoByte)
{
  const TetMesh m = box();
  for (bool parallel : { false, true })
  {
    const VolumeRenderSettings s = settings(parallel);
    const Orders orders = testOrders(m, s, 11, 4, 40);
    const int tile = 8, tiles = ((97 + tile - 1) / tile) * ((83 + tile - 1) / tile);
    for (int o = 0; o < 3; ++o)
    {
      Id redrawn = 0;
      for (int repair : { 1, 2, 4, 7 })
      {
        const Frame a = render(m, s, orders.list[o], repair, true, true, tile);
        const Frame b = render(m, s, orders.list[o], repair, true, false, tile);
        ASSERT_GT(a.stats.fragments, 5000);
        expectSameFrames(a, b,
          "parallel " + std::to_string(parallel) + " order " + std::to_string(o) + " repair " + std::to_string(repair));
        EXPECT_EQ(b.stats.kBufferTiles, 0);
        EXPECT_LT(a.stats.kBufferTiles, tiles);
        if (o == 0)
        {
          EXPECT_EQ(a.stats.kBufferTiles, 0) << "the exact order draws every tile once";
        }
        else
        {
          // A tile is drawn again exactly when the k-buffer has something to
          // repair in it: none repaired, none drawn again.
          EXPECT_EQ(a.stats.kBufferTiles > 0, a.stats.orderRepairs > 0);
        }
        redrawn += a.stats.kBufferTiles;
      }
      if (o == 2)
      {
        EXPECT_GT(redrawn, 0) << "the shuffled order";
      }
    }
  }
}
