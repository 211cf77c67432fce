// Face adjacency from the model (thesis 6.4, HySC face rings): for a
// refinement and a decimation model, the adjacency of uniform levels, focus
// extractions and random dependency-closed selections read off the rings
// equals buildFaceAdjacency rebuilt from scratch on the extracted tets,
// neighbour for neighbour; every model face has at most one tet of a
// conforming selection per side.
#include "tetviz/multires/ModelAdjacency.h"
#include "tetviz/multires/SelectiveRefinement.h"

#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <gtest/gtest.h>

#include "MultiresTestUtil.h"

#include <random>

using namespace tetviz;
using namespace tetviz::multirestest;

namespace
{
void expectSameAdjacency(const HistoricalModel& model, const ModelFaces& faces, const std::vector<Id>& ids,
  Id numberOfPoints, std::vector<Id>& mark)
{
  std::vector<Id> flat;
  for (Id t : ids)
    flat.insert(flat.end(), model.tets[t].begin(), model.tets[t].end());
  const FaceAdjacency rebuilt = buildFaceAdjacency(TetsView(flat.data(), static_cast<Id>(ids.size())), numberOfPoints);
  ASSERT_TRUE(rebuilt.nonManifoldFaces.empty());
  std::vector<Id> fromModel;
  extractedFaceAdjacency(faces, ids.data(), static_cast<Id>(ids.size()), fromModel, mark);
  ASSERT_EQ(fromModel.size(), rebuilt.neighbors.size());
  Id boundary = 0;
  for (std::size_t i = 0; i < fromModel.size(); ++i)
  {
    ASSERT_EQ(fromModel[i], rebuilt.neighbors[i]) << "tet " << i / 4 << " face " << i % 4;
    boundary += fromModel[i] == -1;
  }
  EXPECT_EQ(boundary, rebuilt.numberOfBoundaryFaces);
  for (Id m : mark)
    ASSERT_EQ(m, -1);
}

void checkAdjacency(const TetMesh& g, const History& h)
{
  const HistoricalModel model = buildHistoricalModel(h);
  std::vector<Id> flat;
  for (const auto& t : model.tets)
    flat.insert(flat.end(), t.begin(), t.end());
  const ModelFaces faces = buildModelFaces(TetsView(flat.data(), model.numberOfTets()), g.numberOfPoints());
  EXPECT_EQ(static_cast<Id>(faces.members.size()), 4 * model.numberOfTets());
  EXPECT_GT(faces.numberOfFaces(), model.numberOfTets());
  std::vector<Id> mark(static_cast<std::size_t>(model.numberOfTets()), -1);

  LevelOfDetail lod;
  lod.build(model);
  std::vector<Id> ids;
  for (double mu : { 0.0, 0.003, 0.01, 0.03, 0.1, 1.0 })
  {
    lod.extract(mu, ids);
    SCOPED_TRACE("uniform " + std::to_string(mu));
    expectSameAdjacency(model, faces, ids, g.numberOfPoints(), mark);
  }
  const FragmentDag dag = buildFragmentDag(model);
  SelectiveRefinement sr(dag);
  sr.extract(
    [&](Id t) {
      const Id v = model.tets[t][0];
      return g.points[3 * v] + g.points[3 * v + 1] < 0.6 ? 0.0 : 0.05;
    },
    ids);
  {
    SCOPED_TRACE("focus");
    expectSameAdjacency(model, faces, ids, g.numberOfPoints(), mark);
  }
  std::mt19937 rng(3);
  const Id n = dag.numberOfFragments();
  for (int trial = 0; trial < 4; ++trial)
  {
    std::vector<char> in(static_cast<std::size_t>(n), 0);
    std::uniform_real_distribution<double> u(0, 1);
    for (Id f = n - 1; f >= 0; --f)
      if (in[f] || u(rng) < 0.2 * (trial + 1))
      {
        in[f] = 1;
        dag.visitParents(f, [&](Id q) { in[q] = 1; });
      }
    ids.clear();
    for (Id t = 0; t < dag.numberOfTets; ++t)
      if ((dag.producer[t] < 0 || in[dag.producer[t]]) && (dag.consumer[t] < 0 || !in[dag.consumer[t]]))
        ids.push_back(t);
    SCOPED_TRACE("random closed set " + std::to_string(trial));
    expectSameAdjacency(model, faces, ids, g.numberOfPoints(), mark);
  }
}
} // namespace

TEST(ModelAdjacency, RefinementModelMatchesRebuild)
{
  const TetMesh g = grid(9);
  checkAdjacency(g, refinementHistory(g, 9, 0.05));
}

TEST(ModelAdjacency, DecimationModelMatchesRebuild)
{
  const TetMesh g = grid(7);
  SimplifyOptions o;
  o.maxError = o.maxWarping = 0.0;
  o.historyError = o.historyWarping = 0.1;
  checkAdjacency(g, decimateEdgeCollapse(g.view(), o).history);
}

TEST(ModelAdjacency, BadIdsThrow)
{
  const std::vector<Id> t = { 0, 1, 2, 7 };
  EXPECT_THROW(buildModelFaces(TetsView(t.data(), 1), 4), Error);
}
