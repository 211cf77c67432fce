// Table-driven tetrahedron splitting (thesis 4.2): orderSplit's visibility
// order of pieces and facets from random viewpoints.
#include "TetSplitTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace tetviz;
using namespace splittest;

// ---------------------------------------------------------------- orderSplit
TEST(TetSplit, OrderHasNoViolations)
{
  Random R(31);
  SplitResult r;
  std::vector<SplitItem> order;
  Id faceViolations = 0, facetViolations = 0, rayViolations = 0, checks = 0, facetChecks = 0;
  Id reversedFace = 0, reversedFacet = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    Vec3 p[4];
    R.tet(p, trial % 4 != 3);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    splitTetrahedron(s, values.data(), static_cast<int>(values.size()), r);
    // the pieces as a small mesh
    TetMesh m;
    for (const SplitVertex& v : r.vertices)
    {
      const Vec3 x = splitVertexPosition(v, p);
      m.addPoint(x[0], x[1], x[2]);
    }
    for (const SplitPiece& piece : r.pieces)
      m.addTet(piece.v[0], piece.v[1], piece.v[2], piece.v[3]);
    const MeshView mv = m.view();
    const FaceAdjacency adj = buildFaceAdjacency(mv.tets, mv.numberOfPoints());
    for (int k = 0; k < 10; ++k)
    {
      const View view = randomView(R, k % 3 == 2);
      const SortDirection dir = k % 2 ? SortDirection::FrontToBack : SortDirection::BackToFront;
      orderSplit(r, p, view, dir, order);
      ASSERT_EQ(order.size(), r.pieces.size() + r.facets.size());
      if (dir == SortDirection::FrontToBack)
        std::reverse(order.begin(), order.end());
      std::vector<Id> pieces;
      std::vector<int> rank(r.pieces.size() + r.facets.size(), -1);
      for (std::size_t i = 0; i < order.size(); ++i)
      {
        const SplitItem& it = order[i];
        if (it.kind == 0)
          pieces.push_back(it.index);
        const int key = it.kind == 0 ? it.index : static_cast<int>(r.pieces.size()) + it.index;
        ASSERT_EQ(rank[key], -1) << "an item twice";
        rank[key] = static_cast<int>(i);
      }
      faceViolations += countFaceViolations(mv, adj, view, pieces.data(), static_cast<Id>(pieces.size())).violations;
      {
        std::vector<Id> rev(pieces.rbegin(), pieces.rend()); // the checker is not blind
        reversedFace += countFaceViolations(mv, adj, view, rev.data(), static_cast<Id>(rev.size())).violations;
      }
      rayViolations += countRayViolations(mv, adj, view, pieces.data(), static_cast<Id>(pieces.size()), 8,
        static_cast<std::uint64_t>(trial * 16 + k)).violations;
      ++checks;
      // every facet against every piece with a face on it: the piece on the eye's side comes later
      for (std::size_t fi = 0; fi < r.facets.size(); ++fi)
      {
        const SplitFacet& f = r.facets[fi];
        const Vec3 a = splitVertexPosition(r.vertices[f.v[0]], p);
        const Vec3 b = splitVertexPosition(r.vertices[f.v[1]], p);
        const Vec3 c = splitVertexPosition(r.vertices[f.v[2]], p);
        for (std::size_t pi = 0; pi < r.pieces.size(); ++pi)
        {
          const SplitPiece& piece = r.pieces[pi];
          int on = 0, off = -1;
          for (int k2 = 0; k2 < 4; ++k2)
          {
            const SplitVertex& v = r.vertices[piece.v[k2]];
            const bool onValue = v.a == v.b ? s[v.a] == values[f.value] : v.value == f.value;
            if (onValue)
              ++on;
            else
              off = piece.v[k2];
          }
          if (on != 3)
            continue;
          const Vec3 x = splitVertexPosition(r.vertices[off], p);
          const int pieceSide = orientationExact(a, b, c, x);
          int eyeSide;
          if (view.parallel)
          {
            const Vec3 n = cross(sub(b, a), sub(c, a));
            const double d = -dot(n, view.direction);
            eyeSide = d > 0 ? 1 : (d < 0 ? -1 : 0);
          }
          else
            eyeSide = orientationExact(a, b, c, view.eye);
          if (eyeSide == 0 || pieceSide == 0)
            continue;
          ++facetChecks;
          const int rp = rank[pi], rf = rank[r.pieces.size() + fi];
          const bool pieceNearer = eyeSide == pieceSide;
          if (pieceNearer ? rp < rf : rp > rf)
            ++facetViolations;
          if (pieceNearer ? rp > rf : rp < rf)
            ++reversedFacet; // the opposite placement of the facet would be wrong
        }
      }
    }
  }
  EXPECT_GT(checks, 20000);
  EXPECT_GT(facetChecks, 10000);
  EXPECT_GT(reversedFace, checks / 4);
  EXPECT_EQ(reversedFacet, facetChecks - facetViolations);
  EXPECT_EQ(faceViolations, 0);
  EXPECT_EQ(rayViolations, 0);
  EXPECT_EQ(facetViolations, 0);
}
