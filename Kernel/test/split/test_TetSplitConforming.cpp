// Table-driven tetrahedron splitting: the conforming variant
// (splitTetrahedronConforming) on random tets, and the conforming mesh it
// gives on a Kuhn grid.
#include "TetSplitTestUtil.h"

#include "tetviz/mesh/GridSplit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

using namespace tetviz;
using namespace splittest;

// ---------------------------------------------------------------- conforming variant
TEST(TetSplit, ConformingVariantOnRandomTets)
{
  Random R(41);
  SplitResult r;
  int failures = 0;
  for (int trial = 0; trial < 10000; ++trial)
  {
    Vec3 p[4];
    const bool positive = trial % 5 != 4;
    R.tet(p, positive);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    Id pid[4], eid[6];
    for (int i = 0; i < 4; ++i)
      pid[i] = R.integer(0, 1000000);
    for (int k = 0; k < 6; ++k)
      eid[k] = R.integer(0, 1000000);
    splitTetrahedronConforming(s, values.data(), static_cast<int>(values.size()), pid, eid, r);
    double sum = 0;
    for (const SplitPiece& piece : r.pieces)
    {
      const double v = tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p),
        splitVertexPosition(r.vertices[piece.v[1]], p), splitVertexPosition(r.vertices[piece.v[2]], p),
        splitVertexPosition(r.vertices[piece.v[3]], p));
      failures += (positive ? v > 0 : v < 0) ? 0 : 1;
      sum += v;
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        lo = std::min(lo, pieceScalar(r, piece.v[k], s));
        hi = std::max(hi, pieceScalar(r, piece.v[k], s));
      }
      const int b = piece.block, n = static_cast<int>(values.size());
      failures += (b < 0 || b > n || (b > 0 && lo < values[b - 1] - 1e-12) || (b < n && hi > values[b] + 1e-12)) ? 1 : 0;
    }
    const double whole = tetVolume(p[0], p[1], p[2], p[3]);
    failures += std::fabs(sum - whole) > 1e-9 * std::fabs(whole) ? 1 : 0;
  }
  EXPECT_EQ(failures, 0);
}

TEST(TetSplit, ConformingVariantGivesAConformingMesh)
{
  // a Kuhn grid of 4^3 cubes with integer scalars (many values exactly on vertices) and with random ones
  for (int variant = 0; variant < 2; ++variant)
  {
    Random R(51 + variant);
    const Id n = 5;
    TetMesh mesh;
    const std::array<Id, 3> dims = { n, n, n };
    mesh.tets = splitStructuredGrid(dims, HexSplit::Six);
    for (Id k = 0; k < n; ++k)
      for (Id j = 0; j < n; ++j)
        for (Id i = 0; i < n; ++i)
        {
          mesh.addPoint(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
          mesh.scalars.push_back(variant == 0 ? static_cast<double>(R.integer(0, 3)) : R.uniform(0, 3));
        }
    const MeshView mv = mesh.view();
    const EdgeTable edges = buildEdgeTable(mv.tets, mv.numberOfPoints());
    const std::vector<double> values = { 0.5, 1.0, 2.0, 2.25 };
    // the split mesh: input points, then one point per (edge, value)
    TetMesh out;
    out.points = mesh.points;
    std::map<std::pair<Id, int>, Id> edgePoint;
    SplitResult r;
    double volume = 0;
    int bad = 0;
    for (Id t = 0; t < mesh.numberOfTets(); ++t)
    {
      const Id* v = mv.tets[t];
      const double s[4] = { mesh.scalars[v[0]], mesh.scalars[v[1]], mesh.scalars[v[2]], mesh.scalars[v[3]] };
      Id eid[6];
      for (int k = 0; k < 6; ++k)
        eid[k] = edges.edgeId(t, k);
      splitTetrahedronConforming(s, values.data(), static_cast<int>(values.size()), v, eid, r);
      std::vector<Id> ids(r.vertices.size());
      for (std::size_t i = 0; i < r.vertices.size(); ++i)
      {
        const SplitVertex& x = r.vertices[i];
        if (x.a == x.b)
        {
          ids[i] = v[x.a];
          continue;
        }
        const Id e = eid[localEdgeIndex(x.a, x.b)];
        auto it = edgePoint.find({ e, x.value });
        if (it == edgePoint.end())
        {
          const Id a = edges.endpoints[2 * e], b = edges.endpoints[2 * e + 1];
          const double tt = (values[x.value] - mesh.scalars[a]) / (mesh.scalars[b] - mesh.scalars[a]);
          const Vec3 pa = mv.points[a], pb = mv.points[b];
          const Vec3 xx = add(pa, scale(sub(pb, pa), tt));
          it = edgePoint.emplace(std::make_pair(e, x.value), out.addPoint(xx[0], xx[1], xx[2])).first;
        }
        ids[i] = it->second;
      }
      for (const SplitPiece& piece : r.pieces)
      {
        out.addTet(ids[piece.v[0]], ids[piece.v[1]], ids[piece.v[2]], ids[piece.v[3]]);
        const MeshView ov = out.view();
        const auto c = ov.corners(ov.numberOfTets() - 1);
        const double vol = signedVolume(c[0], c[1], c[2], c[3]);
        bad += vol > 0 ? 0 : 1;
        volume += vol;
      }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_NEAR(volume, 64.0, 1e-9);
    EXPECT_GT(out.numberOfTets(), 2 * mesh.numberOfTets());
    // conforming: every face is shared by two tets or lies on the box's boundary
    const MeshView ov = out.view();
    const FaceAdjacency adj = buildFaceAdjacency(ov.tets, ov.numberOfPoints());
    EXPECT_TRUE(adj.nonManifoldFaces.empty());
    double boundaryArea = 0;
    int interiorBoundary = 0;
    for (const FaceRef& f : boundaryFaces(adj))
    {
      const Id* tv = ov.tets[f.tet];
      const Vec3 a = ov.points[tv[kTetFace[f.face][0]]], b = ov.points[tv[kTetFace[f.face][1]]],
                 c = ov.points[tv[kTetFace[f.face][2]]];
      boundaryArea += 0.5 * norm(cross(sub(b, a), sub(c, a)));
      bool onBox = false;
      for (int d = 0; d < 3; ++d)
        onBox = onBox || (a[d] == b[d] && b[d] == c[d] && (a[d] == 0.0 || a[d] == 4.0));
      interiorBoundary += onBox ? 0 : 1;
    }
    EXPECT_EQ(interiorBoundary, 0) << "variant " << variant;
    EXPECT_NEAR(boundaryArea, 6 * 16.0, 1e-9);
  }
}
