// Table-driven tetrahedron splitting (thesis 4.1, 4.2), the generated tables:
// every block's tets positive and exactly filling the block, checked against
// an independent half-space clipping; no overlap by sampled points; every
// ordering free of visibility violations.
#include "TetSplitTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace tetviz;
using namespace splittest;

// ---------------------------------------------------------------- tables
TEST(TetSplitTables, Counts)
{
  const split::Stats s = split::tableStats();
  // counted again here from the tables
  int two = 0, maxSingle = 0;
  for (int c = 0; c < 81; ++c)
  {
    const split::Block b0 = split::singleBlock(c, 0), b1 = split::singleBlock(c, 1);
    two += (b0.tetCount > 0 && b1.tetCount > 0) ? 1 : 0;
    maxSingle = std::max({ maxSingle, b0.tetCount, b1.tetCount });
  }
  int inner = 0, strict = 0, maxInner = 0;
  for (int c = 0; c < 625; ++c)
  {
    const split::Block b = split::innerBlock(c);
    int has0 = 0, has4 = 0;
    for (int i = 0, x = c; i < 4; ++i, x /= 5)
    {
      has0 += x % 5 == 0;
      has4 += x % 5 == 4;
    }
    if (has0 && has4)
    {
      EXPECT_GT(b.tetCount, 0) << "configuration " << c << " crosses both values but has no inner block";
      ++strict;
    }
    inner += b.tetCount > 0;
    maxInner = std::max(maxInner, b.tetCount);
  }
  EXPECT_EQ(two, s.singleCasesWithTwoBlocks);
  EXPECT_EQ(strict, s.innerConfigurations);
  EXPECT_EQ(strict, 194); // 5^4 - 2*4^4 + 3^4: a vertex below both values and one above both
  EXPECT_EQ(inner, s.innerWithFaceFacets);
  EXPECT_EQ(s.innerThesisRule, 198); // the thesis's count (4.2, footnote 3)
  EXPECT_EQ(maxSingle, s.maxSingleTets);
  EXPECT_EQ(maxSingle, 3);
  EXPECT_EQ(maxInner, s.maxInnerTets);
  EXPECT_LE(maxInner, split::kMaxBlockTets);
  // the isosurface polygons are Marching Tetrahedra's
  for (int c = 0; c < 81; ++c)
  {
    int a[4], b[4];
    const int na = split::casePolygon(c, a), nb = mt::casePolygon(c, b);
    ASSERT_EQ(na, nb) << "case " << c;
    for (int k = 0; k < na; ++k)
      EXPECT_EQ(a[k], b[k]) << "case " << c;
  }
}

TEST(TetSplitTables, SingleBlocksFillTheirHalfSpaces)
{
  Random R(11);
  int failures = 0;
  for (int c = 0; c < 81; ++c)
  {
    for (int trial = 0; trial < 8; ++trial)
    {
      Vec3 p[4];
      R.tet(p);
      const double q = R.uniform(-1, 1);
      double s[4];
      valuesOf(c, 3, &q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
      {
        T.pos[i] = p[i];
        T.defined[i] = true;
      }
      addCorners(T, p, s, q, 4);
      const bool constant = s[0] == s[1] && s[1] == s[2] && s[2] == s[3];
      const split::Block below = split::singleBlock(c, 0), above = split::singleBlock(c, 1);
      if (constant)
      {
        EXPECT_EQ(below.tetCount, 0);
        EXPECT_EQ(above.tetCount, 1);
        continue;
      }
      failures += checkBlock(below, T, p, s, std::nan(""), q, R, "case (below)", c);
      failures += checkBlock(above, T, p, s, q, std::nan(""), R, "case (above)", c);
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(TetSplitTables, InnerBlocksFillTheirSlabs)
{
  Random R(12);
  int failures = 0, checked = 0;
  for (int c = 0; c < 625; ++c)
  {
    const split::Block b = split::innerBlock(c);
    if (b.tetCount == 0)
      continue;
    for (int trial = 0; trial < 6; ++trial)
    {
      Vec3 p[4];
      R.tet(p);
      const double q[2] = { R.uniform(-1, 0), R.uniform(0.1, 1) };
      double s[4];
      valuesOf(c, 5, q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
      {
        T.pos[i] = p[i];
        T.defined[i] = true;
      }
      addCorners(T, p, s, q[0], 4);
      addCorners(T, p, s, q[1], 8);
      failures += checkBlock(b, T, p, s, q[0], q[1], R, "configuration", c);
      ++checked;
    }
  }
  EXPECT_GT(checked, 194 * 6 - 1);
  EXPECT_EQ(failures, 0);
}

TEST(TetSplitTables, OrderingsHaveNoViolations)
{
  Random R(13);
  Id violations = 0, views = 0, reversedViolations = 0;
  auto run = [&](const split::Block& b, const TableFrame& T) {
    if (b.tetCount < 2)
      return;
    for (int k = 0; k < 40; ++k)
    {
      const View view = randomView(R, k % 4 == 3);
      violations += blockViolations(b, T, view);
      reversedViolations += blockViolations(b, T, view, true); // the checker is not blind
      ++views;
    }
  };
  for (int trial = 0; trial < 4; ++trial)
  {
    for (int c = 0; c < 81; ++c)
    {
      Vec3 p[4];
      R.tet(p);
      const double q = R.uniform(-1, 1);
      double s[4];
      valuesOf(c, 3, &q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
        T.pos[i] = p[i], T.defined[i] = true;
      addCorners(T, p, s, q, 4);
      run(split::singleBlock(c, 0), T);
      run(split::singleBlock(c, 1), T);
    }
    for (int c = 0; c < 625; ++c)
    {
      const split::Block b = split::innerBlock(c);
      if (b.tetCount == 0)
        continue;
      Vec3 p[4];
      R.tet(p);
      const double q[2] = { R.uniform(-1, 0), R.uniform(0.1, 1) };
      double s[4];
      valuesOf(c, 5, q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
        T.pos[i] = p[i], T.defined[i] = true;
      addCorners(T, p, s, q[0], 4);
      addCorners(T, p, s, q[1], 8);
      run(b, T);
    }
  }
  EXPECT_GT(views, 10000);
  EXPECT_GT(reversedViolations, views / 2);
  EXPECT_EQ(violations, 0);
}
