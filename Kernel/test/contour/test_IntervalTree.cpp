// Interval tree (thesis section 2.2.2) against a brute-force scan, plus the
// structural invariants of Edelsbrunner's tree. Fixed seeds throughout.
#include "tetviz/contour/IntervalTree.h"

#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

using namespace tetviz;

namespace
{

std::vector<Id> bruteForce(const std::vector<double>& a, const std::vector<double>& b, double q)
{
  std::vector<Id> r;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (a[i] <= q && q <= b[i])
    {
      r.push_back(static_cast<Id>(i));
    }
  }
  return r;
}

// Queries that stress the boundaries: every distinct extreme, the midpoints
// between consecutive extremes, outside the range, and random values.
std::vector<double> queryValues(
  const std::vector<double>& a, const std::vector<double>& b, std::mt19937& rng, std::size_t cap = 600)
{
  std::vector<double> x(a);
  x.insert(x.end(), b.begin(), b.end());
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  std::vector<double> q(x);
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
  {
    q.push_back(0.5 * (x[i] + x[i + 1]));
  }
  if (!x.empty())
  {
    q.push_back(x.front() - 1.0);
    q.push_back(x.back() + 1.0);
    q.push_back(std::nextafter(x.front(), -1e300));
    q.push_back(std::nextafter(x.back(), 1e300));
    std::uniform_real_distribution<double> u(x.front() - 0.5, x.back() + 0.5);
    for (int i = 0; i < 50; ++i)
    {
      q.push_back(u(rng));
    }
  }
  // keep the number of queries bounded on large sets
  if (q.size() > cap)
  {
    std::shuffle(q.begin(), q.end(), rng);
    q.resize(cap);
    q.push_back(x.front());
    q.push_back(x.back());
  }
  return q;
}

void checkStructure(const IntervalTree& tree, const std::vector<double>& a, const std::vector<double>& b)
{
  std::set<double> distinct;
  Id valid = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (!std::isnan(a[i]) && !std::isnan(b[i]))
    {
      distinct.insert(a[i]);
      distinct.insert(b[i]);
      ++valid;
    }
  }
  const Id h = static_cast<Id>(distinct.size());
  ASSERT_EQ(tree.numberOfNodes(), h);
  ASSERT_EQ(tree.numberOfIntervals(), valid);
  if (h == 0)
  {
    EXPECT_EQ(tree.root(), IntervalTree::kNoChild);
    EXPECT_EQ(tree.depth(), 0);
    return;
  }
  // depth of a balanced tree with h nodes
  int levels = 0;
  for (Id n = h; n > 0; n /= 2)
  {
    ++levels;
  }
  EXPECT_EQ(tree.depth(), levels);
  EXPECT_LE(tree.stats().listDepth, tree.depth());
  // nodes: ascending discriminants = X
  const auto& nodes = tree.nodes();
  auto it = distinct.begin();
  Id entries = 0;
  for (Id i = 0; i < h; ++i, ++it)
  {
    ASSERT_EQ(nodes[i].discriminant, *it);
    ASSERT_EQ(nodes[i].begin, entries);
    entries += nodes[i].count;
  }
  ASSERT_EQ(entries, valid);
  // root is x_ceil(h/2) (1-based)
  EXPECT_EQ(tree.root(), (h + 1) / 2 - 1);
  // every valid cell exactly once in AL and in DR; lists sorted; each list
  // interval straddles the node's discriminant; subtree partition by b < d < a.
  std::vector<int> inAL(a.size(), 0), inDR(a.size(), 0);
  for (Id i = 0; i < h; ++i)
  {
    const auto& n = nodes[i];
    for (Id k = n.begin; k < n.begin + n.count; ++k)
    {
      const Id c = tree.alCells()[k];
      ++inAL[c];
      ++inDR[tree.drCells()[k]];
      ASSERT_EQ(tree.alKeys()[k], a[c]);
      ASSERT_EQ(tree.drKeys()[k], b[tree.drCells()[k]]);
      ASSERT_LE(a[c], n.discriminant);
      ASSERT_GE(b[c], n.discriminant);
      if (k > n.begin)
      {
        ASSERT_LE(tree.alKeys()[k - 1], tree.alKeys()[k]);
        ASSERT_GE(tree.drKeys()[k - 1], tree.drKeys()[k]);
      }
    }
  }
  for (std::size_t c = 0; c < a.size(); ++c)
  {
    const int expect = (std::isnan(a[c]) || std::isnan(b[c])) ? 0 : 1;
    ASSERT_EQ(inAL[c], expect) << c;
    ASSERT_EQ(inDR[c], expect) << c;
  }
  // A cell is stored at the first node on its root path that it straddles.
  std::vector<Id> nodeOfCell(a.size(), IntervalTree::kNoChild);
  for (Id i = 0; i < h; ++i)
    for (Id k = nodes[i].begin; k < nodes[i].begin + nodes[i].count; ++k)
      nodeOfCell[tree.alCells()[k]] = i;
  for (std::size_t c = 0; c < a.size(); ++c)
  {
    if (std::isnan(a[c]) || std::isnan(b[c]))
      continue;
    Id node = tree.root();
    while (node != IntervalTree::kNoChild)
    {
      const double d = nodes[node].discriminant;
      if (b[c] < d)
        node = nodes[node].left;
      else if (a[c] > d)
        node = nodes[node].right;
      else
        break;
    }
    ASSERT_NE(node, IntervalTree::kNoChild) << "cell " << c << " unreachable";
    ASSERT_EQ(nodeOfCell[c], node) << "cell " << c;
  }
}

void checkQueries(const IntervalTree& tree, const std::vector<double>& a, const std::vector<double>& b, unsigned seed,
  std::size_t cap = 600)
{
  std::mt19937 rng(seed);
  std::vector<Id> got;
  std::vector<IntervalTree::CellRun> runs;
  for (double q : queryValues(a, b, rng, cap))
  {
    const std::vector<Id> expect = bruteForce(a, b, q);
    tree.query(q, got);
    ASSERT_EQ(got.size(), expect.size()) << "q=" << q;
    std::vector<Id> sorted(got);
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, expect) << "q=" << q;
    ASSERT_EQ(tree.count(q), static_cast<Id>(expect.size()));
    // visitor runs: at most one per level, same cells in the same order
    std::vector<Id> fromVisit;
    int nRuns = 0;
    tree.visit(q, [&](const Id* c, Id n) {
      ++nRuns;
      ASSERT_GT(n, 0);
      fromVisit.insert(fromVisit.end(), c, c + n);
    });
    ASSERT_LE(nRuns, tree.depth());
    ASSERT_EQ(fromVisit, got);
    // batches split to at most 7 cells, all active
    tree.activeRuns(q, runs, 7);
    Id total = 0;
    for (const auto& r : runs)
    {
      ASSERT_GT(r.count, 0);
      ASSERT_LE(r.count, 7);
      for (Id k = 0; k < r.count; ++k)
      {
        const Id c = r.cells[k];
        ASSERT_TRUE(a[c] <= q && q <= b[c]);
      }
      total += r.count;
    }
    ASSERT_EQ(total, static_cast<Id>(expect.size()));
  }
}

struct Intervals
{
  std::vector<double> a, b;
};

Intervals randomIntervals(unsigned seed, Id m, int kind)
{
  std::mt19937 rng(seed);
  Intervals s;
  s.a.resize(static_cast<std::size_t>(m));
  s.b.resize(static_cast<std::size_t>(m));
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::uniform_int_distribution<int> small(0, 12);
  std::exponential_distribution<double> len(2.0);
  for (Id i = 0; i < m; ++i)
  {
    double x, y;
    switch (kind)
    {
      case 0: // uniform reals
        x = u(rng);
        y = u(rng);
        break;
      case 1: // integers in a tiny range: many duplicates and degenerate intervals
        x = small(rng);
        y = small(rng);
        break;
      case 2: // short intervals
        x = u(rng);
        y = x + len(rng);
        break;
      case 3: // a few distinct intervals repeated many times
        x = static_cast<double>(i % 3);
        y = x + static_cast<double>(i % 2);
        break;
      default: // points (a == b)
        x = y = static_cast<double>(small(rng)) * 0.25;
        break;
    }
    s.a[i] = std::min(x, y);
    s.b[i] = std::max(x, y);
  }
  return s;
}

} // namespace

TEST(IntervalTree, EmptyAndSingle)
{
  IntervalTree tree;
  tree.build(std::vector<double>{}, std::vector<double>{});
  EXPECT_TRUE(tree.empty());
  EXPECT_EQ(tree.numberOfNodes(), 0);
  std::vector<Id> out{ 42 };
  tree.query(0.0, out);
  EXPECT_TRUE(out.empty());

  tree.build(std::vector<double>{ 2.0 }, std::vector<double>{ 2.0 });
  EXPECT_EQ(tree.numberOfNodes(), 1);
  EXPECT_EQ(tree.depth(), 1);
  tree.query(2.0, out);
  EXPECT_EQ(out, std::vector<Id>{ 0 });
  tree.query(std::nextafter(2.0, 3.0), out);
  EXPECT_TRUE(out.empty());
  tree.query(std::nextafter(2.0, 1.0), out);
  EXPECT_TRUE(out.empty());
}

TEST(IntervalTree, RandomSetsMatchBruteForce)
{
  const Id sizes[] = { 1, 2, 3, 5, 17, 100, 1000, 20000 };
  for (int kind = 0; kind < 5; ++kind)
  {
    for (Id m : sizes)
    {
      SCOPED_TRACE("kind " + std::to_string(kind) + " m " + std::to_string(m));
      const unsigned seed = static_cast<unsigned>(1000 * kind + m);
      Intervals s = randomIntervals(seed, m, kind);
      IntervalTree tree;
      tree.build(s.a, s.b);
      checkStructure(tree, s.a, s.b);
      checkQueries(tree, s.a, s.b, seed + 7);
      EXPECT_GE(tree.memoryBytes(), static_cast<std::size_t>(m) * 32);
      EXPECT_EQ(tree.stats().memoryBytes, tree.memoryBytes());
      EXPECT_EQ(tree.minimum(), *std::min_element(s.a.begin(), s.a.end()));
      EXPECT_EQ(tree.maximum(), *std::max_element(s.b.begin(), s.b.end()));
    }
  }
}

TEST(IntervalTree, LargeRootList)
{
  // Most intervals straddle 0: a root list of about 50000 entries with many
  // equal keys, plus a few intervals on the side.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Intervals s;
  for (int i = 0; i < 100000; ++i)
  {
    s.a.push_back(-std::floor(100 * u(rng)));
    s.b.push_back(std::floor(100 * u(rng)));
  }
  for (int i = 0; i < 100; ++i)
  {
    s.a.push_back(200 + i);
    s.b.push_back(300 + i);
  }
  IntervalTree tree;
  tree.build(s.a, s.b);
  checkStructure(tree, s.a, s.b);
  checkQueries(tree, s.a, s.b, 11, 150);
  EXPECT_GE(tree.stats().maxListLength, 100000 / 2);
}

TEST(IntervalTree, NaNIntervalsAreNeverActive)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> a{ 0, nan, 1, 2, nan };
  std::vector<double> b{ 3, 1, nan, 4, nan };
  IntervalTree tree;
  tree.build(a, b);
  EXPECT_EQ(tree.stats().skippedIntervals, 3);
  EXPECT_EQ(tree.numberOfIntervals(), 2);
  checkStructure(tree, a, b);
  std::vector<Id> out;
  tree.query(2.5, out);
  std::sort(out.begin(), out.end());
  EXPECT_EQ(out, (std::vector<Id>{ 0, 3 }));
  tree.query(nan, out);
  EXPECT_TRUE(out.empty());
}

TEST(IntervalTree, BadInputThrows)
{
  IntervalTree tree;
  EXPECT_THROW(tree.build(std::vector<double>{ 2.0 }, std::vector<double>{ 1.0 }), Error);
  EXPECT_THROW(tree.build(std::vector<double>{ 1.0, 2.0 }, std::vector<double>{ 3.0 }), Error);
  MeshView noScalars;
  EXPECT_THROW(tree.build(noScalars), Error);
  // a tet referencing a point without a scalar
  std::vector<double> pts(12, 0.0);
  std::vector<Id> tets{ 0, 1, 2, 7 };
  std::vector<double> f{ 0, 1, 2, 3 };
  MeshView mv;
  mv.points = PointsView(pts.data(), 4);
  mv.tets = TetsView(tets.data(), 1);
  mv.scalars = ScalarView(f.data(), 4);
  EXPECT_THROW(tree.build(mv), Error);
}

TEST(IntervalTree, AbortThrows)
{
  Intervals s = randomIntervals(3, 1000, 0);
  Monitor m;
  m.abort = [] { return true; };
  IntervalTree tree;
  EXPECT_THROW(tree.build(s.a, s.b, m), Aborted);
}

TEST(IntervalTree, ProgressIsReported)
{
  Intervals s = randomIntervals(4, 5000, 0);
  Monitor m;
  double last = -1;
  bool monotone = true;
  m.progress = [&](double f, const char*) {
    monotone = monotone && f >= last;
    last = f;
  };
  IntervalTree tree;
  tree.build(s.a, s.b, m);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
}

namespace
{
template <class T>
void meshCase(unsigned seed, Id np, Id nt, int stride, int comp, double lo, double hi)
{
  std::mt19937 rng(seed);
  std::vector<double> pts(static_cast<std::size_t>(3 * np), 0.0);
  std::vector<Id> tets(static_cast<std::size_t>(4 * nt));
  std::uniform_int_distribution<Id> pick(0, np - 1);
  for (auto& v : tets)
  {
    v = pick(rng);
  }
  std::vector<T> f(static_cast<std::size_t>(np * stride));
  std::uniform_real_distribution<double> u(lo, hi);
  for (auto& x : f)
  {
    x = static_cast<T>(u(rng));
  }
  MeshView mv;
  mv.points = PointsView(pts.data(), np);
  mv.tets = TetsView(tets.data(), nt);
  mv.scalars = ScalarView(f.data(), np, stride, comp);
  IntervalTree tree;
  tree.build(mv);
  Intervals s;
  for (Id t = 0; t < nt; ++t)
  {
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (int k = 0; k < 4; ++k)
    {
      const double x = static_cast<double>(f[tets[4 * t + k] * stride + comp]);
      a = std::min(a, x);
      b = std::max(b, x);
    }
    s.a.push_back(a);
    s.b.push_back(b);
  }
  checkStructure(tree, s.a, s.b);
  checkQueries(tree, s.a, s.b, seed + 1);
}
} // namespace

TEST(IntervalTree, RandomMeshesAnyScalarType)
{
  meshCase<double>(21, 500, 3000, 1, 0, -1.0, 1.0);
  meshCase<float>(22, 800, 4000, 3, 1, -5.0, 5.0);
  meshCase<std::int16_t>(23, 300, 2000, 1, 0, -20.0, 20.0);
  meshCase<std::uint8_t>(24, 400, 2500, 2, 1, 0.0, 9.0); // integer-valued: many duplicates
  meshCase<std::int64_t>(25, 200, 1500, 1, 0, -1000.0, 1000.0);
}

TEST(IntervalTree, IndependentOfThreadCount)
{
  Intervals s = randomIntervals(31, 200000, 1);
  Intervals r = randomIntervals(32, 200000, 0);
  s.a.insert(s.a.end(), r.a.begin(), r.a.end());
  s.b.insert(s.b.end(), r.b.begin(), r.b.end());
  IntervalTree t1, t2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    t1.build(s.a, s.b);
  }
  t2.build(s.a, s.b);
  ASSERT_EQ(t1.numberOfNodes(), t2.numberOfNodes());
  const Id m = t1.numberOfIntervals();
  EXPECT_TRUE(std::equal(t1.alCells(), t1.alCells() + m, t2.alCells()));
  EXPECT_TRUE(std::equal(t1.drCells(), t1.drCells() + m, t2.drCells()));
  EXPECT_TRUE(std::equal(t1.alKeys(), t1.alKeys() + m, t2.alKeys()));
  EXPECT_TRUE(std::equal(t1.drKeys(), t1.drKeys() + m, t2.drKeys()));
  for (Id i = 0; i < t1.numberOfNodes(); ++i)
  {
    EXPECT_EQ(t1.nodes()[i].left, t2.nodes()[i].left);
    EXPECT_EQ(t1.nodes()[i].right, t2.nodes()[i].right);
  }
}
