// Helpers of the multires kernel tests: a synthetic grid, its refinement and
// decimation histories, the tets of a selection, the worst error on either
// side of a partition of the data, and the conformity check of an extracted
// mesh.
#pragma once
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/mesh/Validation.h"
#include "tetviz/multires/HistoricalModel.h"
#include "tetviz/multires/ModelStream.h"
#include "tetviz/simplify/Accuracy.h"
#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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

/// n^3 points on the unit cube, 6 tets a hex, scalars f(x, y, z) (default field()).
inline TetMesh grid(Id n, const std::function<double(double, double, double)>& f = field)
{
  TetMesh m;
  for (Id k = 0; k < n; ++k)
    for (Id j = 0; j < n; ++j)
      for (Id i = 0; i < n; ++i)
      {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1), z = double(k) / (n - 1);
        m.addPoint(x, y, z);
        m.scalars.push_back(f(x, y, z));
      }
  m.tets = splitStructuredGrid({ { n, n, n } }, HexSplit::Six);
  return m;
}

/// The refinement history of a grid(n) mesh `g` (Delaunay over the regular
/// grid) until the accuracy maxError holds (0: the whole history, to 0).
inline History refinementHistory(const TetMesh& g, Id n, double maxError = 0.0)
{
  RefinementInput in;
  in.points = PointsView(g.points.data(), g.numberOfPoints());
  in.scalars = ScalarView(g.scalars.data(), g.numberOfPoints());
  in.domain = RefinementDomain::Regular;
  in.gridDims = { { n, n, n } };
  SimplifyOptions o;
  o.maxError = o.maxWarping = maxError;
  o.historyError = o.historyWarping = 0.0;
  return refineDelaunay(in, o).history;
}

/// The stream header of model `m` built from `g` (scalar array "f").
inline ModelStreamInfo streamInfoOf(const TetMesh& g, const HistoricalModel& m)
{
  ModelStreamInfo info;
  info.refinement = m.refinement;
  info.scalarRange = m.scalarRange;
  info.diagonal = m.diagonal;
  info.numberOfInputPoints = g.numberOfPoints();
  info.scalarName = "f";
  return info;
}

/// The decimation history of `g` (edge collapses from the full mesh, recorded
/// up to the accuracy historyError).
inline History decimationHistory(const TetMesh& g, double historyError = 0.1)
{
  SimplifyOptions o;
  o.maxError = o.maxWarping = 0.0;
  o.historyError = o.historyWarping = historyError;
  return decimateEdgeCollapse(g.view(), o).history;
}

/// The model's tets `ids`, sorted.
inline std::vector<std::array<Id, 4>> tetsOf(const HistoricalModel& m, const std::vector<Id>& ids)
{
  std::vector<std::array<Id, 4>> t;
  for (Id i : ids)
    t.push_back(m.tets[i]);
  std::sort(t.begin(), t.end());
  return t;
}

/// The worst error and warping at every datum of `g` located in `mesh`:
/// `in` over the data i with side(i), `out` over the others; returns how
/// many data have side(i).
template <class Side>
Id worstBySide(const TetMesh& g, const std::vector<std::array<Id, 4>>& mesh, Side side, double& in, double& out)
{
  std::vector<double> err, warp;
  measureAccuracyPerDatum(PointsView(g.points.data(), g.numberOfPoints()),
    ScalarView(g.scalars.data(), g.numberOfPoints()), mesh, err, warp);
  Id count = 0;
  in = out = 0;
  for (Id i = 0; i < g.numberOfPoints(); ++i)
  {
    const bool s = side(i);
    count += s;
    double& w = s ? in : out;
    w = std::max({ w, err[i], warp[i] });
  }
  return count;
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
