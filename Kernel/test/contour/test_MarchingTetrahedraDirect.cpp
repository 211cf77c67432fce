// The first-request path (tetviz::extractDirect): no edge table, adjacency,
// tree or mesh gradients built. It must give exactly the output of
// MarchingTetrahedra with the adjacency and vertexGradients (same triangles,
// order, vertex numbering, bitwise points/sources/normals, counters), and on
// its own: watertight, class-5 faces once, each crossed edge one vertex.
#include "MarchingTetrahedraTestUtil.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>

using namespace mttest;

namespace
{

void expectBitwise(const std::vector<double>& a, const std::vector<double>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(0, a.empty() ? 0 : std::memcmp(a.data(), b.data(), a.size() * sizeof(double))) << what;
}

void expectSameStats(const MarchingTetrahedraStats& a, const MarchingTetrahedraStats& b)
{
  EXPECT_EQ(a.cellsProcessed, b.cellsProcessed);
  EXPECT_EQ(a.cellsPerClass, b.cellsPerClass);
  EXPECT_EQ(a.skippedNaN, b.skippedNaN);
  EXPECT_EQ(a.droppedDegenerate, b.droppedDegenerate);
  EXPECT_EQ(a.droppedZeroArea, b.droppedZeroArea);
  EXPECT_EQ(a.faceThesisRule, b.faceThesisRule);
  EXPECT_EQ(a.faceBoundary, b.faceBoundary);
  EXPECT_EQ(a.facePlateau, b.facePlateau);
  EXPECT_EQ(a.faceExtremumEmitted, b.faceExtremumEmitted);
  EXPECT_EQ(a.faceExtremumSkipped, b.faceExtremumSkipped);
  EXPECT_EQ(a.faceNonManifold, b.faceNonManifold);
  EXPECT_EQ(a.faceEmitted, b.faceEmitted);
}

// extractDirect against the full scan and the tree path, both class-5 rules,
// local and given gradients, several grain sizes.
void expectSameAsExtractor(const MtCase& s, const std::vector<double>& values)
{
  const MeshView mv = s.mesh.view();
  IntervalTree tree;
  tree.build(mv);
  for (bool adj : { true, false })
  {
    const Isosurface ref = s.run(values, adj);
    MarchingTetrahedra mt(mv, s.edges, adj ? &s.adjacency : nullptr);
    mt.setGradients(&s.gradients);
    const Isosurface viaTree = mt.extract(values, tree);
    for (Id grain : { Id(1), Id(7), Id(2048) })
    {
      for (bool given : { false, true })
      {
        SCOPED_TRACE(::testing::Message() << "adjacency " << adj << " grain " << grain << " given gradients " << given);
        DirectExtractOptions o;
        o.mt.useAdjacency = adj;
        o.mt.grainSize = grain;
        o.normals = true;
        o.gradients = given ? &s.gradients : nullptr;
        const Isosurface d = extractDirect(mv, values, o);
        expectBitwise(d.points, ref.points, "points");
        EXPECT_EQ(d.triangles, ref.triangles);
        EXPECT_EQ(d.triangleTet, ref.triangleTet);
        EXPECT_EQ(d.triangleValue, ref.triangleValue);
        EXPECT_EQ(d.triangleOffsets, ref.triangleOffsets);
        EXPECT_EQ(d.vertexOffsets, ref.vertexOffsets);
        EXPECT_EQ(d.vertexValue, ref.vertexValue);
        expectBitwise(d.normals, ref.normals, "normals");
        ASSERT_EQ(d.sources.size(), ref.sources.size());
        for (std::size_t i = 0; i < d.sources.size(); ++i)
        {
          ASSERT_EQ(d.sources[i].a, ref.sources[i].a);
          ASSERT_EQ(d.sources[i].b, ref.sources[i].b);
          ASSERT_EQ(0, std::memcmp(&d.sources[i].t, &ref.sources[i].t, sizeof(double)));
        }
        expectSameStats(d.stats, ref.stats);
        // the tree path (sortActiveCells) gives the same triangles and vertices
        EXPECT_EQ(d.triangles, viaTree.triangles);
        expectBitwise(d.points, viaTree.points, "points vs tree");
      }
    }
  }
}

// Brute-force checks of the direct output alone: each crossed edge (and grey
// point) of a level gives exactly one vertex; each non-class-5 active tet the
// case table's triangle count; no duplicated triangle.
void expectDirectSound(const MtCase& s, const std::vector<double>& values)
{
  const MeshView mv = s.mesh.view();
  DirectExtractOptions o;
  const Isosurface d = extractDirect(mv, values, o);
  expectNoDuplicates(d);
  expectSourcesConsistent(s, d, values);
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    std::set<std::pair<Id, Id>> seen;
    for (Id v = d.vertexOffsets[j]; v < d.vertexOffsets[j + 1]; ++v)
      ASSERT_TRUE(seen.insert({ d.sources[v].a, d.sources[v].b }).second) << "vertex twice";
    std::map<Id, int> perTet;
    for (Id t = d.triangleOffsets[j]; t < d.triangleOffsets[j + 1]; ++t)
      ++perTet[d.triangleTet[t]];
    for (Id t = 0; t < mv.numberOfTets(); ++t)
    {
      double f[4];
      for (int k = 0; k < 4; ++k)
        f[k] = mv.scalars[mv.tets[t][k]];
      const int c = mt::caseIndex(f, values[j]);
      if (c < 0 || mt::caseClass(c) == 5)
        continue;
      EXPECT_EQ(perTet.count(t) ? perTet[t] : 0, mt::caseTriangleCount(c)) << "tet " << t;
    }
  }
}

MtCase twoTets(double apexAbove, double apexBelow)
{
  MtCase s;
  s.mesh.addPoint(0, 0, 0);
  s.mesh.addPoint(1, 0, 0);
  s.mesh.addPoint(0, 1, 0);
  s.mesh.addPoint(0.3, 0.3, 1);
  s.mesh.addPoint(0.3, 0.3, -1);
  s.mesh.scalars = { 0, 0, 0, apexAbove, apexBelow };
  s.mesh.addTet(0, 1, 2, 3);
  s.mesh.addTet(0, 2, 1, 4);
  s.finish();
  return s;
}

} // namespace

TEST(MarchingTetrahedraDirect, Figure24AndBoundaryFaces)
{
  for (double a : { -1.0, 0.0, 1.0 })
    for (double b : { -1.0, 0.0, 1.0 })
    {
      SCOPED_TRACE(::testing::Message() << "apexes " << a << " " << b);
      MtCase s = twoTets(a, b);
      expectSameAsExtractor(s, { 0.0, 0.5, -0.5 });
    }
  // local extremum: the shared face exactly once, by the smaller tet
  const Isosurface d = extractDirect(twoTets(1, 1).mesh.view(), { 0.0 });
  ASSERT_EQ(d.numberOfTriangles(), 1);
  EXPECT_EQ(d.triangleTet[0], 0);
}

TEST(MarchingTetrahedraDirect, NonManifoldFace)
{
  // three tets on the face (0,1,2)
  MtCase s;
  s.mesh.addPoint(0, 0, 0);
  s.mesh.addPoint(1, 0, 0);
  s.mesh.addPoint(0, 1, 0);
  s.mesh.addPoint(0.3, 0.3, 1);
  s.mesh.addPoint(0.3, 0.3, -1);
  s.mesh.addPoint(0.2, 0.2, 2);
  s.mesh.scalars = { 0, 0, 0, 1, -1, 2 };
  s.mesh.addTet(0, 1, 2, 3);
  s.mesh.addTet(0, 2, 1, 4);
  s.mesh.addTet(0, 1, 2, 5);
  s.finish();
  ASSERT_FALSE(s.adjacency.nonManifoldFaces.empty());
  expectSameAsExtractor(s, { 0.0, 0.5 });
}

TEST(MarchingTetrahedraDirect, GridPlanesAndPlateaus)
{
  MtCase planes = kuhnGrid(5, 0.0, 4.0, [](double, double, double z) { return z; });
  expectSameAsExtractor(planes, { 0, 1, 2, 3, 4, 2.5 });
  expectDirectSound(planes, { 0, 1, 2, 3, 4, 2.5 });
  const Isosurface d = extractDirect(planes.mesh.view(), { 0, 4 });
  EXPECT_EQ(d.triangleOffsets, (std::vector<Id>{ 0, 32, 64 })); // both boundary planes, once
  MtCase plateau = kuhnGrid(5, 0.0, 4.0, [](double, double, double z) { return std::max(0.0, z - 2.0); });
  expectSameAsExtractor(plateau, { 0.0, 0.5, 1.0 });
  expectDirectSound(plateau, { 0.0, 0.5 });
}

TEST(MarchingTetrahedraDirect, SpheresClosedAndIdentical)
{
  MtCase s = kuhnGrid(12, -1.0, 1.0, [](double x, double y, double z) { return x * x + y * y + z * z; });
  const std::vector<double> values = { 0.1, 0.3, 0.55, 0.8 };
  expectSameAsExtractor(s, values);
  expectDirectSound(s, values);
  const Isosurface d = extractDirect(s.mesh.view(), values);
  for (std::size_t j = 0; j < values.size(); ++j)
    expectClosedOriented(d, d.triangleOffsets[j], d.triangleOffsets[j + 1]);
}

TEST(MarchingTetrahedraDirect, JitteredShuffledMixedOrientationIntegerData)
{
  const Id n = 8;
  std::mt19937 rng(99);
  std::vector<Id> perm;
  MtCase s = jitteredShuffledGrid(n, rng, [](Id i, Id j, Id k) {
    return static_cast<double>((2 * i - 7) * (2 * i - 7) + (2 * j - 7) * (2 * j - 7) + (k % 3));
  }, &perm);
  // a flat tet (coplanar corners) and a tet with a repeated vertex
  s.mesh.addPoint(s.mesh.points[3 * perm[0]], s.mesh.points[3 * perm[0] + 1], s.mesh.points[3 * perm[0] + 2]);
  s.mesh.scalars.push_back(3.0);
  const Id extra = s.mesh.numberOfPoints() - 1;
  s.mesh.addTet(perm[0], extra, perm[1], perm[2]); // zero volume: a duplicated point
  s.mesh.addTet(perm[0], perm[0], perm[9], perm[70]);
  s.finish();
  std::set<double> data(s.mesh.scalars.begin(), s.mesh.scalars.end());
  std::vector<double> values(data.begin(), data.end());
  values.push_back(10.5);
  values.push_back(2.25);
  expectSameAsExtractor(s, values);
}

TEST(MarchingTetrahedraDirect, NaNAndBadInput)
{
  MtCase s = kuhnGrid(5, 0.0, 4.0, [](double x, double y, double) { return x + 0.5 * y; });
  s.mesh.scalars[7] = std::nan("");
  s.mesh.scalars[30] = 2.0; // and grey points next to it
  s.finish();
  expectSameAsExtractor(s, { 1.5, 2.0, 3.0 });
  EXPECT_THROW(extractDirect(s.mesh.view(), { std::nan("") }), Error);
  MtCase bad = kuhnGrid(3, 0.0, 1.0, [](double x, double, double) { return x; });
  bad.mesh.tets[5] = 1000;
  EXPECT_THROW(extractDirect(bad.mesh.view(), { 0.5 }), Error);
  const Isosurface none = extractDirect(s.mesh.view(), {});
  EXPECT_EQ(none.numberOfTriangles(), 0);
}

// The chunk buffers, edge table and gradient marks are the calling thread's
// scratch, kept between calls: meshes of other sizes one after the other, a
// call that fails half-way, two threads at once and calls nested in TBB
// tasks (a waiting thread may start another extraction) must each give what
// MarchingTetrahedra gives (same triangles, bitwise points and normals).
TEST(MarchingTetrahedraDirect, ScratchReusedAcrossMeshesThreadsAndNesting)
{
  std::vector<MtCase> cases;
  cases.push_back(kuhnGrid(14, -1.0, 1.0, [](double x, double y, double z) { return x * x + y * y + z * z; }));
  cases.push_back(twoTets(1, 1));
  cases.push_back(kuhnGrid(6, 0.0, 1.0, [](double x, double y, double z) { return x + 2 * y * y - z; }));
  cases.push_back(kuhnGrid(20, -1.0, 1.0, [](double x, double y, double z) { return std::sin(3 * x) + y * z; }));
  const std::vector<double> values = { 0.0, 0.3 };
  std::vector<Isosurface> ref;
  for (const MtCase& s : cases)
    ref.push_back(s.run(values));
  auto check = [&](std::size_t k) {
    DirectExtractOptions o;
    o.normals = true;
    const Isosurface d = extractDirect(cases[k].mesh.view(), values, o);
    const Isosurface& r = ref[k];
    return d.triangles == r.triangles && d.points.size() == r.points.size() &&
      std::memcmp(d.points.data(), r.points.data(), d.points.size() * sizeof(double)) == 0 &&
      d.normals.size() == r.normals.size() &&
      std::memcmp(d.normals.data(), r.normals.data(), d.normals.size() * sizeof(double)) == 0;
  };
  for (std::size_t k : { 3, 1, 0, 2, 3, 0, 1 })
    EXPECT_TRUE(check(k)) << "sequential, case " << k;
  // a call that throws after its scan (an id out of range), then a normal one
  MtCase bad = kuhnGrid(9, 0.0, 1.0, [](double x, double, double) { return x; });
  bad.mesh.tets[40] = 100000;
  EXPECT_THROW(extractDirect(bad.mesh.view(), values), Error);
  EXPECT_TRUE(check(3)) << "after a failed call";
  std::atomic<int> wrong{ 0 };
  std::thread a([&] {
    for (int i = 0; i < 6; ++i)
      wrong += !check(static_cast<std::size_t>(i % 2 ? 3 : 0));
  });
  std::thread b([&] {
    for (int i = 0; i < 6; ++i)
      wrong += !check(static_cast<std::size_t>(i % 2 ? 2 : 3));
  });
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0) << "two threads at once";
  tbb::parallel_for(0, 16, [&](int i) { wrong += !check(static_cast<std::size_t>(i % 4)); });
  EXPECT_EQ(wrong.load(), 0) << "nested in TBB tasks";
  // the gradient sums are split among the threads by point: the same bits
  // for any number of threads (1, 3 and 4 parts; case 3 needs > 1000 points)
  for (int threads : { 1, 3, 4 })
  {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      for (std::size_t k : { 3, 0 })
        EXPECT_TRUE(check(k)) << threads << " threads, case " << k;
    });
  }
}
