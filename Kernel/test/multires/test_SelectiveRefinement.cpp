// Variable resolution (thesis 6.3): on a refinement and a decimation history
// of a synthetic field, the fragment DAG gives a conforming mesh for every
// dependency-closed fragment set (random ones, and the selective refinements);
// a uniform selective refinement at mu is within mu measured at every datum;
// a focus extraction (fine inside a sphere, coarse outside) meets the fine
// bound at every datum inside the sphere and the coarse one outside, with
// fewer tets than the uniform fine level; larger thresholds never apply more
// fragments; the tet budget fits and the next finer candidate does not; bad
// arrays and impossible budgets throw.
#include "tetviz/multires/SelectiveRefinement.h"

#include "tetviz/mesh/Geometry.h"

#include <gtest/gtest.h>

#include "MultiresTestUtil.h"

#include <random>
#include <set>

using namespace tetviz;
using namespace tetviz::multirestest;

namespace
{
Vec3 pointOf(const TetMesh& g, Id v)
{
  return { g.points[3 * v], g.points[3 * v + 1], g.points[3 * v + 2] };
}

struct Sphere
{
  Vec3 c;
  double r;
};

/// The focus acceptance: fine for a tet inside the sphere, coarse for one
/// outside (box test: conservative), the smaller of the two for the others.
struct Focus
{
  const TetMesh* mesh;
  const HistoricalModel* model;
  Sphere s;
  double fine, coarse;
  double operator()(Id t) const
  {
    bool inside = true;
    Vec3 lo{ 1e300, 1e300, 1e300 }, hi{ -1e300, -1e300, -1e300 };
    for (Id v : model->tets[t])
    {
      const Vec3 p = pointOf(*mesh, v);
      inside = inside && norm(sub(p, s.c)) <= s.r;
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
    if (inside)
      return fine;
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
    {
      const double d = std::max({ lo[k] - s.c[k], 0.0, s.c[k] - hi[k] });
      d2 += d * d;
    }
    return d2 > s.r * s.r ? coarse : std::min(fine, coarse);
  }
};

void checkDag(const TetMesh& g, const History& h, double volume)
{
  const HistoricalModel model = buildHistoricalModel(h);
  const FragmentDag dag = buildFragmentDag(model);
  const Id n = static_cast<Id>(h.steps.size());
  ASSERT_EQ(dag.numberOfFragments(), n);
  ASSERT_EQ(dag.numberOfTets, model.numberOfTets());
  // the coarsest mesh and the finest
  const Tets coarsest = sorted(historyMesh(h, h.refinement ? 0 : n));
  const Tets finest = sorted(historyMesh(h, h.refinement ? n : 0));
  EXPECT_EQ(tetsOf(model, dag.roots), coarsest);
  // the distinct parents: visitParents without repeats
  for (Id f = 0; f < n; ++f)
  {
    std::set<Id> want, got;
    dag.visitParents(f, [&](Id q) { want.insert(q); });
    for (Id i = dag.parentStart[f]; i < dag.parentStart[f + 1]; ++i)
      got.insert(dag.parents[i]);
    ASSERT_EQ(got, want) << "fragment " << f;
    ASSERT_EQ(static_cast<std::size_t>(dag.parentStart[f + 1] - dag.parentStart[f]), want.size());
  }
  SelectiveRefinement sr(dag);
  std::vector<Id> out;
  sr.extract([](Id) { return 1e300; }, out);
  EXPECT_EQ(tetsOf(model, out), coarsest);
  sr.extract([](Id) { return -1.0; }, out);
  EXPECT_EQ(tetsOf(model, out), finest);
  EXPECT_EQ(sr.appliedFragments(), n);

  // Every tet's error bound holds in the meshes of the history: the measured
  // error at any datum is within the bound of the tet holding it (checked
  // on every level through the uniform selective refinements below).
  const PointsView points(g.points.data(), g.numberOfPoints());
  const ScalarView scalars(g.scalars.data(), g.numberOfPoints());

  // Random dependency-closed sets: conforming meshes.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial)
  {
    std::vector<char> in(static_cast<std::size_t>(n), 0);
    std::uniform_real_distribution<double> u(0, 1);
    const double p = 0.1 + 0.15 * trial;
    // closing in ascending fragment order: a parent always has a smaller id
    for (Id f = n - 1; f >= 0; --f)
      if (u(rng) < p)
        in[f] = 1;
    for (Id f = n - 1; f >= 0; --f)
      if (in[f])
        dag.visitParents(f, [&](Id q) {
          ASSERT_LT(q, f);
          in[q] = 1;
        });
    Tets mesh;
    for (Id t = 0; t < dag.numberOfTets; ++t)
      if ((dag.producer[t] < 0 || in[dag.producer[t]]) && (dag.consumer[t] < 0 || !in[dag.consumer[t]]))
        mesh.push_back(model.tets[t]);
    SCOPED_TRACE("random closed set, p = " + std::to_string(p));
    expectConforming(g, mesh, volume);
  }

  // Uniform selective refinement: within mu at every datum; coarser mu
  // never applies more fragments.
  Id lastApplied = n + 1;
  for (double mu : { 0.002, 0.005, 0.01, 0.02, 0.04, 0.08 })
  {
    const Id k = sr.extract([mu](Id) { return mu; }, out);
    ASSERT_GT(k, 0);
    EXPECT_LE(sr.appliedFragments(), lastApplied) << mu;
    lastApplied = sr.appliedFragments();
    const Tets mesh = tetsOf(model, out);
    SCOPED_TRACE("uniform mu " + std::to_string(mu));
    expectConforming(g, mesh, volume);
    const AccuracyReport a = measureAccuracy(points, scalars, mesh);
    EXPECT_LE(a.maxError, std::max(mu, model.finest) + 1e-12);
    EXPECT_LE(a.maxWarping, std::max(mu, model.finest) + 1e-12);
    for (Id t : out)
      EXPECT_TRUE(dag.tetError[t] <= mu || dag.consumer[t] < 0);
  }

  // Focus: fine inside the sphere, coarse outside.
  for (const Sphere s : { Sphere{ { 0.3, 0.4, 0.5 }, 0.25 }, Sphere{ { 1.0, 0.0, 0.0 }, 0.5 } })
  {
    const double fine = 0.003, coarse = 0.06;
    const Focus focus{ &g, &model, s, fine, coarse };
    const Id k = sr.extract(focus, out);
    const Tets mesh = tetsOf(model, out);
    {
      // the threshold bounds only skip calls: the same mesh
      std::vector<Id> bounded;
      sr.extract(focus, bounded, std::min(fine, coarse), std::max(fine, coarse));
      EXPECT_EQ(tetsOf(model, bounded), mesh);
    }
    SCOPED_TRACE("focus r " + std::to_string(s.r));
    expectConforming(g, mesh, volume);
    // worst error (and warping) at the data inside / outside the sphere
    auto worst = [&](const Tets& m, double& in, double& outside) {
      return worstBySide(g, m, [&](Id i) { return norm(sub(pointOf(g, i), s.c)) <= s.r; }, in, outside);
    };
    double worstIn, worstOut;
    ASSERT_GT(worst(mesh, worstIn, worstOut), 10);
    EXPECT_LE(worstIn, fine + 1e-12);
    EXPECT_LE(worstOut, coarse + 1e-12);
    const Id uniformFine = sr.extract([fine](Id) { return fine; }, out);
    const Id uniformCoarse = sr.extract([coarse](Id) { return coarse; }, out);
    // the coarse level misses the fine bound inside: the focus had work to do
    double coarseIn, coarseOut;
    worst(tetsOf(model, out), coarseIn, coarseOut);
    EXPECT_GT(coarseIn, fine);
    EXPECT_LT(k, uniformFine);
    EXPECT_GT(k, uniformCoarse);

    // Budget: the focus thresholds raised to the smallest candidate that fits.
    for (Id budget : { Id(coarsest.size()), (k + uniformCoarse) / 2, k, k + 100 })
    {
      const double m = sr.extractWithin(focus, budget, out);
      EXPECT_LE(static_cast<Id>(out.size()), budget);
      expectConforming(g, tetsOf(model, out), volume);
      if (m > 0)
      {
        const auto it = std::lower_bound(dag.accuracies.begin(), dag.accuracies.end(), m);
        ASSERT_TRUE(it != dag.accuracies.end() && *it == m);
        const double finer = it == dag.accuracies.begin() ? 0.0 : *(it - 1);
        std::vector<Id> other;
        const Id more = finer > 0 ? sr.extract([&](Id t) { return std::max(focus(t), finer); }, other)
                                  : sr.extract(focus, other);
        EXPECT_GT(more, budget) << "m " << m << " finer " << finer;
      }
      else
      {
        EXPECT_LE(k, budget);
      }
    }
    EXPECT_THROW(sr.extractWithin(focus, static_cast<Id>(coarsest.size()) - 1, out), Error);
  }
}
} // namespace

TEST(SelectiveRefinement, RefinementFocusAndBudget)
{
  const TetMesh g = grid(13);
  checkDag(g, refinementHistory(g, 13, 0.05), 1.0);
}

TEST(SelectiveRefinement, DecimationFocusAndBudget)
{
  const TetMesh g = grid(8);
  checkDag(g, decimationHistory(g), -1.0);
}

TEST(SelectiveRefinement, BadArraysThrow)
{
  const Id created[2] = { -1, 0 }, destroyed[2] = { 0, -1 };
  EXPECT_NO_THROW(buildFragmentDag(created, destroyed, 2, { 0.1, 0.0 }, true));
  EXPECT_THROW(buildFragmentDag(created, destroyed, 2, {}, true), Error);
  EXPECT_THROW(buildFragmentDag(created, destroyed, 2, { 0.1 }, true), Error); // step 0 out of range
  EXPECT_THROW(buildFragmentDag(created, destroyed, 2, { 0.1, -1.0 }, true), Error);
  const Id badCreated[2] = { 0, 0 }, badDestroyed[2] = { 0, -1 }; // destroyed by the step that made it
  EXPECT_THROW(buildFragmentDag(badCreated, badDestroyed, 2, { 0.1, 0.0 }, true), Error);
}
