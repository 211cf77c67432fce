// Helpers of the multires kernel tests: a synthetic grid and the
// conformity check of an extracted mesh.
#pragma once
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/mesh/Validation.h"
#include "tetviz/multires/HistoricalModel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

namespace tetviz
{
namespace multirestest
{
using Tets = std::vector<std::array<Id, 4>>;

inline double field(double x, double y, double z)
{
  return std::sin(3.0 * x) * std::cos(2.0 * y) + 0.5 * z * z + 0.3 * x * y;
}

inline TetMesh grid(Id n)
{
  TetMesh m;
  for (Id k = 0; k < n; ++k)
    for (Id j = 0; j < n; ++j)
      for (Id i = 0; i < n; ++i)
      {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1), z = double(k) / (n - 1);
        m.addPoint(x, y, z);
        m.scalars.push_back(field(x, y, z));
      }
  m.tets = splitStructuredGrid({ { n, n, n } }, HexSplit::Six);
  return m;
}

inline Tets sorted(Tets t)
{
  std::sort(t.begin(), t.end());
  return t;
}

inline Tets extracted(const HistoricalModel& model, const LevelOfDetail& lod, double mu)
{
  std::vector<Id> ids;
  lod.extract(mu, ids);
  EXPECT_EQ(static_cast<Id>(ids.size()), lod.count(mu));
  Tets t;
  for (Id i : ids)
    t.push_back(model.tets[i]);
  return sorted(t);
}

/// Conforming: valid, no face in more than two tets, and the boundary faces
/// form a closed 2-manifold (every boundary edge in exactly two of them) with
/// the Euler characteristic of a ball.
inline void expectConforming(const TetMesh& input, const Tets& tets, double volume)
{
  MeshView v = input.view();
  v.tets = TetsView(reinterpret_cast<const Id*>(tets.data()), static_cast<Id>(tets.size()));
  ValidationOptions o;
  o.checkDuplicatePoints = false;
  const ValidationReport r = validate(v, o);
  EXPECT_TRUE(r.badIndexTets.empty());
  EXPECT_TRUE(r.repeatedVertexTets.empty());
  EXPECT_TRUE(r.zeroVolumeTets.empty());
  EXPECT_TRUE(r.invertedTets.empty());
  EXPECT_TRUE(r.nonManifoldFaces.empty());
  EXPECT_EQ(4 * static_cast<Id>(tets.size()), r.boundaryFaces + 2 * r.internalFaces);
  if (volume > 0)
    EXPECT_NEAR(r.totalVolume, volume, 1e-9);
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  std::map<std::pair<Id, Id>, int> edges;
  std::set<Id> verts;
  Id faces = 0;
  for (const FaceRef& f : boundaryFaces(adj))
  {
    const Id* t = v.tets[f.tet];
    const Id a[3] = { t[kTetFace[f.face][0]], t[kTetFace[f.face][1]], t[kTetFace[f.face][2]] };
    ++faces;
    for (int k = 0; k < 3; ++k)
    {
      verts.insert(a[k]);
      ++edges[{ std::min(a[k], a[(k + 1) % 3]), std::max(a[k], a[(k + 1) % 3]) }];
    }
  }
  for (const auto& e : edges)
    EXPECT_EQ(e.second, 2) << "boundary edge " << e.first.first << "-" << e.first.second;
  EXPECT_EQ(static_cast<Id>(verts.size()) - static_cast<Id>(edges.size()) + faces, 2);
}

} // namespace multirestest
} // namespace tetviz
