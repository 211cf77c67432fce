// Table-driven tetrahedron splitting (thesis 4.1, 4.2): splitTetrahedron on
// random tets and values (volume, intervals, degenerate values), and a reused
// result. The tables: test_TetSplitTables.cpp; the visibility order:
// test_TetSplitOrder.cpp; the conforming variant: test_TetSplitConforming.cpp.
#include "TetSplitTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace tetviz;
using namespace splittest;

// ---------------------------------------------------------------- splitTetrahedron
TEST(TetSplit, VolumeAndIntervalsOnRandomTets)
{
  Random R(21);
  SplitResult r;
  int failures = 0, crossed = 0, faceFacets = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    Vec3 p[4];
    const bool positive = trial % 5 != 4;
    R.tet(p, positive);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    const int n = static_cast<int>(values.size());
    splitTetrahedron(s, values.data(), n, r);
    const double whole = tetVolume(p[0], p[1], p[2], p[3]);
    double sum = 0;
    crossed += r.pieces.size() > 1;
    for (const SplitPiece& piece : r.pieces)
    {
      Vec3 q[4];
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        q[k] = splitVertexPosition(r.vertices[piece.v[k]], p);
        const double f = pieceScalar(r, piece.v[k], s);
        lo = std::min(lo, f);
        hi = std::max(hi, f);
      }
      const double v = tetVolume(q[0], q[1], q[2], q[3]);
      if (!(positive ? v > 0 : v < 0))
      {
        ADD_FAILURE() << "trial " << trial << ": a piece of volume " << v << " in a tet of volume " << whole;
        ++failures;
      }
      sum += v;
      const double eps = 1e-12;
      const int b = piece.block;
      if (b < 0 || b > n || (b > 0 && lo < values[b - 1] - eps) || (b < n && hi > values[b] + eps))
      {
        ADD_FAILURE() << "trial " << trial << ": piece range [" << lo << ", " << hi << "] not in block " << b;
        ++failures;
      }
      if (hi - lo > eps)
      {
        // a piece spanning a range lies in one open interval: no value strictly inside it
        for (double x : values)
          if (x > lo + eps && x < hi - eps)
          {
            ADD_FAILURE() << "trial " << trial << ": value " << x << " inside piece range [" << lo << ", " << hi << "]";
            ++failures;
          }
      }
    }
    if (std::fabs(sum - whole) > 1e-9 * std::fabs(whole))
    {
      ADD_FAILURE() << "trial " << trial << ": pieces sum to " << sum << ", the tet is " << whole;
      ++failures;
    }
    // the pieces of each block sum to the clipped slab
    for (const SplitBlockRef& ref : r.blocks)
    {
      double bs = 0;
      for (int i = 0; i < ref.count; ++i)
      {
        const SplitPiece& piece = r.pieces[ref.firstPiece + i];
        bs += tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p), splitVertexPosition(r.vertices[piece.v[1]], p),
          splitVertexPosition(r.vertices[piece.v[2]], p), splitVertexPosition(r.vertices[piece.v[3]], p));
      }
      const double lo = ref.block > 0 ? values[ref.block - 1] : std::nan("");
      const double hi = ref.block < n ? values[ref.block] : std::nan("");
      const double clipped = slabVolume(p, s, lo, hi);
      if (std::fabs(std::fabs(bs) - std::fabs(clipped)) > 1e-9)
      {
        ADD_FAILURE() << "trial " << trial << ": block " << ref.block << " volume " << bs << ", clipped " << clipped;
        ++failures;
      }
    }
    // facets: on their value, positive area, normal along increasing field, convex
    const Field F = fieldOf(p, s);
    for (const SplitFacet& f : r.facets)
    {
      EXPECT_TRUE(f.count == 3 || f.count == 4);
      Vec3 area{ 0, 0, 0 };
      const Vec3 o = splitVertexPosition(r.vertices[f.v[0]], p);
      for (int k = 0; k < f.count; ++k)
      {
        const double fx = pieceScalar(r, f.v[k], s);
        if (std::fabs(fx - values[f.value]) > 1e-12)
        {
          ADD_FAILURE() << "trial " << trial << ": facet vertex off its value";
          ++failures;
        }
        if (k >= 1 && k + 1 < f.count)
          area = add(area, cross(sub(splitVertexPosition(r.vertices[f.v[k]], p), o),
                             sub(splitVertexPosition(r.vertices[f.v[k + 1]], p), o)));
      }
      const double along = dot(area, F.g) * (positive ? 1 : -1);
      if (!(along > 0))
      {
        ADD_FAILURE() << "trial " << trial << ": facet of value " << values[f.value] << " not along the gradient";
        ++failures;
      }
      if (f.onFace)
      {
        ++faceFacets;
        int onValue = 0;
        for (int i = 0; i < 4; ++i)
          onValue += s[i] == values[f.value];
        EXPECT_EQ(onValue, 3);
        EXPECT_NE(s[f.face], values[f.value]);
        for (int k = 0; k < 3; ++k)
          EXPECT_NE(f.v[k], f.face);
      }
    }
  }
  EXPECT_GT(crossed, 5000);
  EXPECT_GT(faceFacets, 10);
  EXPECT_EQ(failures, 0);
}

TEST(TetSplit, DegenerateCases)
{
  Vec3 p[4] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  SplitResult r;
  // no values / no crossing: one piece
  {
    const double s[4] = { 0, 1, 2, 3 };
    splitTetrahedron(s, nullptr, 0, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 0);
    EXPECT_TRUE(r.facets.empty());
    const double v[2] = { 5, 6 };
    splitTetrahedron(s, v, 2, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 0);
    const double w[2] = { -2, -1 };
    splitTetrahedron(s, w, 2, r);
    EXPECT_EQ(r.pieces[0].block, 2);
  }
  // a value through a vertex only (touching): nothing
  {
    const double s[4] = { 0, 1, 2, 3 };
    const double v[1] = { 0 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 1);
    EXPECT_TRUE(r.facets.empty());
    EXPECT_EQ(r.vertices[0].value, 0);
  }
  // a face on the value (class 5): one piece, a facet on the face
  {
    const double s[4] = { 2, 1, 1, 1 };
    const double v[1] = { 1 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 1);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_TRUE(r.facets[0].onFace);
    EXPECT_EQ(r.facets[0].face, 0);
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], -2, 0, 1));   // thesis rule: the white side draws it
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], -1, 0, 1));   // boundary
    EXPECT_FALSE(faceFacetOwner(s, v, r.facets[0], 2, 5, 1));   // extremum: the smaller id
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], 2, 1, 5));
    const double t[4] = { 0, 1, 1, 1 };
    splitTetrahedron(t, v, 1, r);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_FALSE(faceFacetOwner(t, v, r.facets[0], -2, 0, 1));
    EXPECT_FALSE(faceFacetOwner(t, v, r.facets[0], 2, 0, 1)); // the other tet is above: it draws it
    EXPECT_TRUE(faceFacetOwner(t, v, r.facets[0], 0, 0, 1));  // extremum (both below): the smaller id
  }
  // constant tet: one piece, no facet
  {
    const double s[4] = { 1, 1, 1, 1 };
    const double v[3] = { 0, 1, 2 };
    splitTetrahedron(s, v, 3, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 2);
    EXPECT_TRUE(r.facets.empty());
  }
  // a grey edge (class 4) and a grey vertex (class 3): one triangle each, two tets
  {
    const double s[4] = { 0, 1, 1, 2 };
    const double v[1] = { 1 };
    splitTetrahedron(s, v, 1, r);
    EXPECT_EQ(r.pieces.size(), 2u);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_EQ(r.facets[0].count, 3);
    EXPECT_EQ(r.vertices.size(), 5u);
    const double t[4] = { 0, 1, 2, 2 };
    splitTetrahedron(t, v, 1, r);
    EXPECT_EQ(r.pieces.size(), 3u); // a tet and a pyramid (two tets)
  }
  // NaN scalar: one piece, block -1
  {
    const double s[4] = { 0, std::nan(""), 1, 2 };
    const double v[1] = { 0.5 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, -1);
  }
  // repeated values: one facet, the block above after the run
  {
    const double s[4] = { 0, 1, 2, 3 };
    const double v[3] = { 1.5, 1.5, 1.5 };
    splitTetrahedron(s, v, 3, r);
    EXPECT_EQ(r.facets.size(), 1u);
    for (const SplitPiece& piece : r.pieces)
      EXPECT_TRUE(piece.block == 0 || piece.block == 3);
  }
  // many isosurfaces in one tet
  {
    const double s[4] = { 0, 1, 2, 3 };
    std::vector<double> v;
    for (int i = 1; i < 30; ++i)
      v.push_back(0.1 * i);
    splitTetrahedron(s, v.data(), static_cast<int>(v.size()), r);
    EXPECT_EQ(r.facets.size(), v.size());
    EXPECT_EQ(r.blocks.size(), v.size() + 1);
    double sum = 0;
    for (const SplitPiece& piece : r.pieces)
      sum += tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p), splitVertexPosition(r.vertices[piece.v[1]], p),
        splitVertexPosition(r.vertices[piece.v[2]], p), splitVertexPosition(r.vertices[piece.v[3]], p));
    EXPECT_NEAR(sum, 1.0 / 6.0, 1e-12);
  }
}

TEST(TetSplit, ReusedResultDoesNotAllocate)
{
  SplitResult r;
  const double s[4] = { 0, 1, 2, 3 };
  const double v[3] = { 0.5, 1.5, 2.5 };
  splitTetrahedron(s, v, 3, r);
  const auto* pv = r.vertices.data();
  const auto* pp = r.pieces.data();
  const auto* pf = r.facets.data();
  for (int i = 0; i < 100; ++i)
  {
    const double w[3] = { 0.25 + 0.001 * i, 1.25, 2.75 };
    splitTetrahedron(s, w, 3, r);
  }
  EXPECT_EQ(pv, r.vertices.data());
  EXPECT_EQ(pp, r.pieces.data());
  EXPECT_EQ(pf, r.facets.data());
}
