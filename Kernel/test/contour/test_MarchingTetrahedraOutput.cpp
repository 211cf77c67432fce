// Marching Tetrahedra output: deterministic and independent of the cell
// source, the grain and the thread count; the sink API; partial cell lists;
// typed scalars; bad input, NaN and abort.
#include "MarchingTetrahedraTestUtil.h"

#include "tetviz/contour/IntervalTree.h"

#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace tetviz;
using namespace mttest;

// ------------------------------------------------------------ determinism and inputs

namespace
{
void expectSame(const Isosurface& a, const Isosurface& b)
{
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangleTet, b.triangleTet);
  EXPECT_EQ(a.triangleValue, b.triangleValue);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.vertexValue, b.vertexValue);
  EXPECT_EQ(a.triangleOffsets, b.triangleOffsets);
  EXPECT_EQ(a.vertexOffsets, b.vertexOffsets);
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i)
  {
    EXPECT_EQ(a.sources[i].a, b.sources[i].a);
    EXPECT_EQ(a.sources[i].b, b.sources[i].b);
    EXPECT_EQ(a.sources[i].t, b.sources[i].t);
  }
}
} // namespace

TEST(MarchingTetrahedra, DeterministicAndIndependentOfCellSource)
{
  MtCase s = kuhnGrid(16, -1.0, 1.0, [](double x, double y, double z) {
    return std::round(20 * (x * x + 0.7 * y * y + 1.3 * z * z + 0.3 * std::sin(5 * x)));
  });
  const std::vector<double> values = { 3, 7, 10, 10.5, 15, 22 };
  MarchingTetrahedraOptions small;
  small.grainSize = 37;
  const Isosurface ref = s.run(values);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    expectSame(ref, s.run(values));
    expectSame(ref, s.run(values, true, small));
  }
  expectSame(ref, s.run(values, true, small));

  // active cells from the interval tree, and from brute-force lists
  const MeshView mv = s.mesh.view();
  IntervalTree tree;
  tree.build(mv);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  expectSame(ref, mt.extract(values, tree));
  std::vector<std::vector<Id>> lists(values.size());
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    for (Id t = mv.numberOfTets() - 1; t >= 0; --t) // reversed: sorted inside
    {
      const Id* v = mv.tets[t];
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        lo = std::min(lo, mv.scalars[v[k]]);
        hi = std::max(hi, mv.scalars[v[k]]);
      }
      if (lo <= values[j] && values[j] <= hi)
        lists[j].push_back(t);
    }
  }
  expectSame(ref, mt.extract(values, lists));
  expectNoDuplicates(ref);
  expectNormalsAlongGradient(s, ref);

  // one isovalue at a time gives the same blocks
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    const Isosurface one = s.run({ values[j] });
    const Id t0 = ref.triangleOffsets[j], v0 = ref.vertexOffsets[j];
    ASSERT_EQ(one.numberOfTriangles(), ref.triangleOffsets[j + 1] - t0);
    ASSERT_EQ(one.numberOfPoints(), ref.vertexOffsets[j + 1] - v0);
    for (Id i = 0; i < 3 * one.numberOfTriangles(); ++i)
      ASSERT_EQ(one.triangles[i] + v0, ref.triangles[3 * t0 + i]);
    for (Id v = v0; v < ref.vertexOffsets[j + 1]; ++v)
      ASSERT_EQ(ref.vertexValue[v], static_cast<std::int32_t>(j));
  }
}

// The sink API writes the same output as the Isosurface API (float points,
// VTK-style offsets, source tets), block by block.
TEST(MarchingTetrahedra, SinkWritesTheSameOutput)
{
  MtCase s = kuhnGrid(12, -1.0, 1.0, [](double x, double y, double z) { return x * x + 2 * y * y + z * z + 0.3 * x; });
  const std::vector<double> values = { 0.2, 0.5, 0.9 };
  const MeshView mv = s.mesh.view();
  IntervalTree tree;
  tree.build(mv);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  const Isosurface ref = mt.extract(values, tree);

  struct Sink : IsosurfaceSink
  {
    std::vector<float> points, normals;
    std::vector<Id> triangles, tets, offsets{ 0 };
    std::vector<IsoVertexSource> sources;
    std::vector<std::int32_t> order;
    IsosurfaceBlock allocate(std::int32_t j, Id nTri, Id nV) override
    {
      order.push_back(j);
      const Id t0 = static_cast<Id>(tets.size()), v0 = static_cast<Id>(points.size() / 3);
      points.resize(3 * (v0 + nV));
      normals.resize(3 * (v0 + nV));
      sources.resize(v0 + nV);
      triangles.resize(3 * (t0 + nTri));
      tets.resize(t0 + nTri);
      offsets.resize(t0 + nTri + 1);
      IsosurfaceBlock b;
      b.pointsFloat = points.data() + 3 * v0;
      b.normalsFloat = normals.data() + 3 * v0;
      b.sources = sources.data() + v0;
      b.triangles = triangles.data() + 3 * t0;
      b.vertexBase = v0;
      b.triangleTet = tets.data() + t0;
      b.offsets = offsets.data() + t0;
      b.offsetBase = 3 * t0;
      return b;
    }
  } sink;
  const MarchingTetrahedraStats st = mt.extract(values, tree, sink);
  EXPECT_EQ(sink.order, (std::vector<std::int32_t>{ 0, 1, 2 }));
  EXPECT_EQ(st.cellsProcessed, ref.stats.cellsProcessed);
  EXPECT_EQ(sink.triangles, ref.triangles);
  EXPECT_EQ(sink.tets, ref.triangleTet);
  ASSERT_EQ(sink.points.size(), ref.points.size());
  for (std::size_t i = 0; i < ref.points.size(); ++i)
  {
    ASSERT_EQ(sink.points[i], static_cast<float>(ref.points[i]));
    ASSERT_EQ(sink.normals[i], static_cast<float>(ref.normals[i]));
  }
  for (std::size_t i = 0; i < sink.offsets.size(); ++i)
    ASSERT_EQ(sink.offsets[i], static_cast<Id>(3 * i));
  for (std::size_t v = 0; v < ref.sources.size(); ++v)
  {
    EXPECT_EQ(sink.sources[v].a, ref.sources[v].a);
    EXPECT_EQ(sink.sources[v].t, ref.sources[v].t);
  }
}

// A caller's list may leave out the tets that own (create) shared vertices:
// the cells it holds give exactly their triangles of the full extraction,
// every vertex once and used.
TEST(MarchingTetrahedra, PartialCellListGivesItsCellsTriangles)
{
  MtCase s = kuhnGrid(10, -1.0, 1.0, [](double x, double y, double z) { return std::round(8 * (x * x + y * y + z * z)) + 0.25 * z; });
  const std::vector<double> values = { 2.0, 3.25, 5.0 };
  const MeshView mv = s.mesh.view();
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  mt.setGradients(&s.gradients);
  const Isosurface full = mt.extract(values);
  std::vector<Id> every(static_cast<std::size_t>(mv.numberOfTets()));
  std::iota(every.begin(), every.end(), Id(0));
  std::mt19937 rng(7);
  std::vector<Id> some;
  for (Id t : every)
    if (rng() % 3 == 0)
      some.push_back(t);
  const Isosurface part = mt.extract(values, std::vector<std::vector<Id>>{ some });
  const std::set<Id> keep(some.begin(), some.end());
  auto corners = [](const Isosurface& iso, Id t) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        c[k][d] = iso.points[3 * iso.triangles[3 * t + k] + d];
    return c;
  };
  std::multiset<std::pair<Id, std::array<std::array<double, 3>, 3>>> want, got;
  for (Id t = 0; t < full.numberOfTriangles(); ++t)
    if (keep.count(full.triangleTet[t]))
      want.insert({ full.triangleTet[t] * 8 + full.triangleValue[t], corners(full, t) });
  for (Id t = 0; t < part.numberOfTriangles(); ++t)
    got.insert({ part.triangleTet[t] * 8 + part.triangleValue[t], corners(part, t) });
  EXPECT_FALSE(got.empty());
  EXPECT_EQ(got, want);
  // every vertex used, and no two vertices of one isovalue from the same source
  std::vector<int> used(static_cast<std::size_t>(part.numberOfPoints()), 0);
  for (Id c : part.triangles)
    used[c] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  std::set<std::tuple<std::int32_t, Id, Id>> src;
  for (Id v = 0; v < part.numberOfPoints(); ++v)
    EXPECT_TRUE(src.insert({ part.vertexValue[v], part.sources[v].a, part.sources[v].b }).second);
}

TEST(MarchingTetrahedra, TypedScalarsMatchDouble)
{
  MtCase s = kuhnGrid(9, 0.0, 8.0, [](double x, double y, double z) { return (x - 3) * (x - 3) + y * z - 2 * z; });
  std::vector<std::int16_t> f16(s.mesh.scalars.begin(), s.mesh.scalars.end());
  std::vector<float> f32x3;
  for (double v : s.mesh.scalars)
  {
    f32x3.push_back(-1.f);
    f32x3.push_back(static_cast<float>(v));
    f32x3.push_back(7.f);
  }
  const std::vector<double> values = { 0, 5, 12.5, 30 };
  const Isosurface ref = s.run(values);
  MeshView mv = s.mesh.view();
  mv.scalars = ScalarView(f16.data(), mv.numberOfPoints());
  MarchingTetrahedra mt16(mv, s.edges, &s.adjacency);
  mt16.setGradients(&s.gradients);
  expectSame(ref, mt16.extract(values));
  mv.scalars = ScalarView(f32x3.data(), mv.numberOfPoints(), 3, 1);
  MarchingTetrahedra mt32(mv, s.edges, &s.adjacency);
  mt32.setGradients(&s.gradients);
  expectSame(ref, mt32.extract(values));
}

TEST(MarchingTetrahedra, BadInputAndNaN)
{
  MtCase s = kuhnGrid(4, 0.0, 3.0, [](double x, double, double) { return x; });
  const MeshView mv = s.mesh.view();
  EdgeTable wrong;
  EXPECT_THROW({ MarchingTetrahedra bad(mv, wrong, nullptr); }, Error);
  MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
  EXPECT_THROW(mt.extract({ std::nan("") }), Error);
  EXPECT_THROW(mt.extract({ 1.0 }, std::vector<std::vector<Id>>{ { 0, mv.numberOfTets() } }), Error);
  EXPECT_THROW(mt.extract({ 1.0, 2.0, 3.0 }, std::vector<std::vector<Id>>{ {}, {} }), Error);
  std::vector<double> shortGrad(3);
  mt.setGradients(&shortGrad);
  EXPECT_THROW(mt.extract({ 1.0 }), Error);
  mt.setGradients(nullptr);
  const Isosurface none = mt.extract({});
  EXPECT_EQ(none.numberOfTriangles(), 0);
  EXPECT_EQ(none.triangleOffsets, std::vector<Id>{ 0 });

  // NaN at one point: its tets are skipped, the rest is unchanged
  MtCase n = s;
  n.mesh.scalars[5] = std::nan("");
  MarchingTetrahedra mtn(n.mesh.view(), n.edges, &n.adjacency);
  const Isosurface withNaN = mtn.extract({ 1.5 });
  Id star = 0;
  for (Id t = 0; t < mv.numberOfTets(); ++t)
    for (int k = 0; k < 4; ++k)
      star += mv.tets[t][k] == 5 ? 1 : 0;
  EXPECT_EQ(withNaN.stats.skippedNaN, star);
  for (Id t : withNaN.triangleTet)
    for (int k = 0; k < 4; ++k)
      EXPECT_NE(mv.tets[t][k], 5);
  EXPECT_TRUE(withNaN.normals.empty());
}

TEST(MarchingTetrahedra, AbortThrows)
{
  MtCase s = kuhnGrid(6, 0.0, 1.0, [](double x, double y, double z) { return x + y + z; });
  MarchingTetrahedra mt(s.mesh.view(), s.edges, &s.adjacency);
  Monitor m;
  m.abort = [] { return true; };
  EXPECT_THROW(mt.extract({ 1.5 }, m), Aborted);
}
