// TetViz kernel: interval tree of cell ranges (thesis section 2.2.2).
#include "tetviz/contour/IntervalTree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

namespace tetviz
{
namespace
{



// Work split into sequential blocks (progress and abort between them), each
// block processed in parallel. Blocks depend only on n, never on threads.
template <class F>
void blockedParallel(Id n, const Monitor& m, const char* stage, double f0, double f1, F&& body)
{
  const Id block = std::max<Id>(Id(1) << 16, n / 32 + 1);
  for (Id b0 = 0; b0 < n; b0 += block)
  {
    m.checkAbort();
    m.report(f0 + (f1 - f0) * static_cast<double>(b0) / static_cast<double>(std::max<Id>(n, 1)), stage);
    const Id b1 = std::min(n, b0 + block);
    tbb::parallel_for(tbb::blocked_range<Id>(b0, b1, 4096),
      [&](const tbb::blocked_range<Id>& r) { body(r.begin(), r.end()); });
  }
}

// Indices i with bucket[i] >= 0, ordered by bucket, stable (ascending i
// inside a bucket): one counting-sort pass, O(n + buckets).
std::vector<Id> stableBucketOrder(const std::vector<Id>& bucket, Id buckets, Id valid)
{
  std::vector<Id> start(static_cast<std::size_t>(buckets + 1), 0);
  const Id n = static_cast<Id>(bucket.size());
  for (Id i = 0; i < n; ++i)
  {
    if (bucket[i] >= 0)
    {
      ++start[bucket[i] + 1];
    }
  }
  for (Id k = 0; k < buckets; ++k)
  {
    start[k + 1] += start[k];
  }
  std::vector<Id> order(static_cast<std::size_t>(valid));
  for (Id i = 0; i < n; ++i)
  {
    if (bucket[i] >= 0)
    {
      order[start[bucket[i]]++] = i;
    }
  }
  return order;
}

// Sorted distinct values of v (NaN excluded) and the rank of each entry in
// them (kNoChild for NaN). One parallel sort of (value, index) pairs and a
// scan: no binary searches (random memory accesses) afterwards.
void rankValues(const std::vector<double>& v, std::vector<double>& distinct, std::vector<Id>& rank)
{
  const Id n = static_cast<Id>(v.size());
  std::vector<std::pair<double, Id>> pairs;
  pairs.reserve(v.size());
  rank.assign(v.size(), IntervalTree::kNoChild);
  for (Id i = 0; i < n; ++i)
  {
    if (!std::isnan(v[i]))
    {
      pairs.emplace_back(v[i] + 0.0, i); // -0.0 -> +0.0
    }
  }
  tbb::parallel_sort(pairs.begin(), pairs.end(),
    [](const std::pair<double, Id>& x, const std::pair<double, Id>& y) { return x.first < y.first; });
  distinct.clear();
  for (const auto& p : pairs)
  {
    if (distinct.empty() || distinct.back() != p.first)
    {
      distinct.push_back(p.first);
    }
    rank[p.second] = static_cast<Id>(distinct.size()) - 1;
  }
}

} // namespace

void IntervalTree::clear()
{
  this->Nodes.clear();
  this->ALCells.clear();
  this->ALKeys.clear();
  this->DRCells.clear();
  this->DRKeys.clear();
  this->Nodes.shrink_to_fit();
  this->ALCells.shrink_to_fit();
  this->ALKeys.shrink_to_fit();
  this->DRCells.shrink_to_fit();
  this->DRKeys.shrink_to_fit();
  this->Root = kNoChild;
  this->Stats = IntervalTreeStats();
}

void IntervalTree::build(const MeshView& mesh, const Monitor& m)
{
  if (!mesh.hasScalars())
  {
    throw Error("IntervalTree: the mesh has no scalars");
  }
  Timer timer;
  this->clear();
  const Id nt = mesh.numberOfTets();
  const Id np = std::min(mesh.numberOfPoints(), mesh.scalars.size());

  // 1. Point values as doubles (-0.0 -> +0.0), and their ranks among the
  //    sorted distinct values: sorting n point values instead of 2m extremes,
  //    and every later step works on integer ranks.
  std::vector<double> values(static_cast<std::size_t>(np));
  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    blockedParallel(np, m, "interval tree: point values", 0.0, 0.05, [&](Id p0, Id p1) {
      for (Id p = p0; p < p1; ++p)
      {
        values[p] = static_cast<double>(s[p * stride + comp]);
      }
    });
  });
  m.checkAbort();
  m.report(0.05, "interval tree: sorting values");
  std::vector<double> sorted;
  std::vector<Id> rank;
  rankValues(values, sorted, rank);
  std::vector<double>().swap(values);

  // 2. Cell ranges as ranks (a NaN vertex: no interval).
  std::vector<Id> lo(static_cast<std::size_t>(nt));
  std::vector<Id> hi(static_cast<std::size_t>(nt));
  std::atomic<bool> badIndex{ false };
  const Id* conn = mesh.tets.data;
  blockedParallel(nt, m, "interval tree: cell ranges", 0.15, 0.3, [&](Id t0, Id t1) {
    bool bad = false;
    for (Id t = t0; t < t1; ++t)
    {
      const Id* v = conn + 4 * t;
      if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0 || v[0] >= np || v[1] >= np || v[2] >= np || v[3] >= np)
      {
        bad = true;
        lo[t] = hi[t] = kNoChild;
        continue;
      }
      const Id r0 = rank[v[0]], r1 = rank[v[1]], r2 = rank[v[2]], r3 = rank[v[3]];
      if (r0 < 0 || r1 < 0 || r2 < 0 || r3 < 0)
      {
        lo[t] = hi[t] = kNoChild;
        continue;
      }
      lo[t] = std::min(std::min(r0, r1), std::min(r2, r3));
      hi[t] = std::max(std::max(r0, r1), std::max(r2, r3));
    }
    if (bad)
    {
      badIndex = true;
    }
  });
  if (badIndex)
  {
    throw Error("IntervalTree: a tetrahedron references a point without a scalar value");
  }
  std::vector<Id>().swap(rank);

  // 3. X = the values that are an extreme of some cell; ranks renumbered.
  m.checkAbort();
  std::vector<Id> newRank(sorted.size() + 1, 0);
  for (Id t = 0; t < nt; ++t)
  {
    if (lo[t] >= 0)
    {
      newRank[lo[t] + 1] = 1;
      newRank[hi[t] + 1] = 1;
    }
  }
  std::vector<double> xs;
  for (std::size_t i = 0; i < sorted.size(); ++i)
  {
    if (newRank[i + 1])
    {
      xs.push_back(sorted[i]);
    }
    newRank[i + 1] += newRank[i];
  }
  std::vector<double>().swap(sorted);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t < r.end(); ++t)
    {
      if (lo[t] >= 0)
      {
        lo[t] = newRank[lo[t]];
        hi[t] = newRank[hi[t]];
      }
    }
  });
  std::vector<Id>().swap(newRank);
  this->buildFromRanks(xs, lo, hi, m);
  this->Stats.buildSeconds = timer.seconds();
}

void IntervalTree::build(const std::vector<double>& mins, const std::vector<double>& maxs, const Monitor& m)
{
  if (mins.size() != maxs.size())
  {
    throw Error("IntervalTree: mins and maxs differ in size");
  }
  this->build(mins.data(), maxs.data(), static_cast<Id>(mins.size()), m);
}

void IntervalTree::build(const double* mins, const double* maxs, Id count, const Monitor& m)
{
  Timer timer;
  if (count < 0 || (count > 0 && (mins == nullptr || maxs == nullptr)))
  {
    throw Error("IntervalTree: bad interval arrays");
  }
  this->clear();
  std::vector<double> ext(static_cast<std::size_t>(2 * count));
  for (Id i = 0; i < count; ++i)
  {
    if (mins[i] > maxs[i])
    {
      throw Error("IntervalTree: interval " + std::to_string(i) + " has min > max");
    }
    const bool nan = std::isnan(mins[i]) || std::isnan(maxs[i]);
    ext[2 * i] = nan ? std::numeric_limits<double>::quiet_NaN() : mins[i];
    ext[2 * i + 1] = nan ? std::numeric_limits<double>::quiet_NaN() : maxs[i];
  }
  m.checkAbort();
  m.report(0.0, "interval tree: sorting extremes");
  std::vector<double> xs;
  std::vector<Id> rank;
  rankValues(ext, xs, rank);
  std::vector<double>().swap(ext);
  std::vector<Id> lo(static_cast<std::size_t>(count));
  std::vector<Id> hi(static_cast<std::size_t>(count));
  tbb::parallel_for(tbb::blocked_range<Id>(0, count, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i < r.end(); ++i)
    {
      lo[i] = rank[2 * i];
      hi[i] = rank[2 * i + 1];
    }
  });
  std::vector<Id>().swap(rank);
  this->buildFromRanks(xs, lo, hi, m);
  this->Stats.buildSeconds = timer.seconds();
}

void IntervalTree::buildFromRanks(const std::vector<double>& xs, const std::vector<Id>& lo, const std::vector<Id>& hi,
  const Monitor& m)
{
  const Id total = static_cast<Id>(lo.size());
  const Id h = static_cast<Id>(xs.size());
  Id mValid = 0;
  for (Id i = 0; i < total; ++i)
  {
    mValid += lo[i] >= 0 ? 1 : 0;
  }
  this->Stats.skippedIntervals = total - mValid;
  this->Stats.intervals = mValid;
  if (mValid == 0)
  {
    this->Stats.memoryBytes = this->memoryBytes();
    m.report(1.0, "interval tree");
    return;
  }

  // 1. Node of each interval: the first node on the root path whose
  //    discriminant d has a <= d <= b (the thesis's I_delta set). On ranks
  //    this is integer arithmetic only.
  m.checkAbort();
  m.report(0.4, "interval tree: node assignment");
  std::vector<Id> nodeOf(static_cast<std::size_t>(total), kNoChild);
  tbb::parallel_for(tbb::blocked_range<Id>(0, total, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i < r.end(); ++i)
    {
      const Id a = lo[i];
      const Id b = hi[i];
      if (a < 0)
      {
        continue;
      }
      Id l = 0;
      Id u = h - 1;
      while (true)
      {
        const Id mid = l + (u - l + 2) / 2 - 1; // x_{ceil(n/2)} of (x_l..x_u)
        if (b < mid)
        {
          u = mid - 1;
        }
        else if (a > mid)
        {
          l = mid + 1;
        }
        else
        {
          nodeOf[i] = mid;
          break;
        }
      }
    }
  });

  // 2. List ranges: node i owns entries [offsets[i], offsets[i+1]).
  m.checkAbort();
  m.report(0.55, "interval tree: lists");
  std::vector<Id> offsets(static_cast<std::size_t>(h + 1), 0);
  for (Id i = 0; i < total; ++i)
  {
    if (nodeOf[i] != kNoChild)
    {
      ++offsets[nodeOf[i] + 1];
    }
  }
  for (Id i = 0; i < h; ++i)
  {
    offsets[i + 1] += offsets[i];
  }
  // 3. AL ascending by a, DR descending by b, ties by cell id: a stable
  //    counting sort by rank, then a stable scatter by node (two-key radix
  //    sort, O(m + h), no comparison sort).
  m.checkAbort();
  m.report(0.65, "interval tree: AL lists");
  this->ALCells.resize(static_cast<std::size_t>(mValid));
  this->ALKeys.resize(static_cast<std::size_t>(mValid));
  this->DRCells.resize(static_cast<std::size_t>(mValid));
  this->DRKeys.resize(static_cast<std::size_t>(mValid));
  {
    const std::vector<Id> byLo = stableBucketOrder(lo, h, mValid);
    std::vector<Id> cursor(offsets.begin(), offsets.end() - 1);
    for (const Id i : byLo)
    {
      const Id p = cursor[nodeOf[i]]++;
      this->ALCells[p] = i;
      this->ALKeys[p] = xs[lo[i]];
    }
  }
  m.checkAbort();
  m.report(0.8, "interval tree: DR lists");
  {
    std::vector<Id> desc(hi.size());
    tbb::parallel_for(tbb::blocked_range<Id>(0, total, 8192), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i < r.end(); ++i)
      {
        desc[i] = hi[i] >= 0 ? h - 1 - hi[i] : kNoChild;
      }
    });
    const std::vector<Id> byHi = stableBucketOrder(desc, h, mValid);
    std::vector<Id>().swap(desc);
    std::vector<Id> cursor(offsets.begin(), offsets.end() - 1);
    for (const Id i : byHi)
    {
      const Id p = cursor[nodeOf[i]]++;
      this->DRCells[p] = i;
      this->DRKeys[p] = xs[hi[i]];
    }
  }
  std::vector<Id>().swap(nodeOf);

  // 4. Nodes: discriminants, list ranges, children (pruned when empty).
  m.report(0.95, "interval tree: nodes");
  this->Nodes.resize(static_cast<std::size_t>(h));
  Id nonEmpty = 0;
  Id maxList = 0;
  for (Id i = 0; i < h; ++i)
  {
    Node& n = this->Nodes[i];
    n.discriminant = xs[i];
    n.begin = offsets[i];
    n.count = offsets[i + 1] - offsets[i];
    if (n.count > 0)
    {
      ++nonEmpty;
      maxList = std::max(maxList, n.count);
    }
  }
  int depth = 0;
  int listDepth = 0;
  // Recursion over (l, u) ranges; returns the number of intervals in the subtree.
  struct Builder
  {
    std::vector<Node>& nodes;
    int& depth;
    int& listDepth;
    static Id middle(Id l, Id u) { return l + (u - l + 2) / 2 - 1; }
    Id operator()(Id l, Id u, int level)
    {
      if (l > u)
      {
        return 0;
      }
      const Id mid = middle(l, u);
      depth = std::max(depth, level);
      const Id left = (*this)(l, mid - 1, level + 1);
      const Id right = (*this)(mid + 1, u, level + 1);
      Node& n = nodes[mid];
      n.left = left > 0 ? middle(l, mid - 1) : kNoChild;
      n.right = right > 0 ? middle(mid + 1, u) : kNoChild;
      if (n.count > 0)
      {
        listDepth = std::max(listDepth, level);
      }
      return left + right + n.count;
    }
  };
  Builder builder{ this->Nodes, depth, listDepth };
  builder(0, h - 1, 1);
  this->Root = Builder::middle(0, h - 1);

  this->Stats.nodes = h;
  this->Stats.nonEmptyNodes = nonEmpty;
  this->Stats.depth = depth;
  this->Stats.listDepth = listDepth;
  this->Stats.maxListLength = maxList;
  this->Stats.memoryBytes = this->memoryBytes();
  m.report(1.0, "interval tree");
}

void IntervalTree::query(double q, std::vector<Id>& out) const
{
  out.clear();
  this->visit(q, [&out](const Id* cells, Id n) { out.insert(out.end(), cells, cells + n); });
}

Id IntervalTree::count(double q) const
{
  Id total = 0;
  this->visit(q, [&total](const Id*, Id n) { total += n; });
  return total;
}

void IntervalTree::activeRuns(double q, std::vector<CellRun>& runs, Id maxRunLength) const
{
  runs.clear();
  this->visit(q, [&](const Id* cells, Id n) {
    if (maxRunLength <= 0)
    {
      runs.push_back(CellRun{ cells, n });
      return;
    }
    for (Id i = 0; i < n; i += maxRunLength)
    {
      runs.push_back(CellRun{ cells + i, std::min(maxRunLength, n - i) });
    }
  });
}

std::size_t IntervalTree::memoryBytes() const
{
  return this->Nodes.size() * sizeof(Node) + this->ALCells.size() * sizeof(Id) +
    this->ALKeys.size() * sizeof(double) + this->DRCells.size() * sizeof(Id) + this->DRKeys.size() * sizeof(double);
}

} // namespace tetviz
