// Simplification by Delaunay refinement (thesis 5.3, 5.3.1): input checks,
// the starting mesh, the selection rule, the block decomposition and the
// merge of the blocks' histories. The engine is RefinementCore.cpp.
//
// Refinement space. Scattered data are refined where they are. Regular and
// curvilinear grids are refined in computational (i,j,k) space, integer
// coordinates, where the exact predicates see the grid's true degeneracies
// (every unit cube's corners are cospherical; CGAL's symbolic perturbation
// chooses, the same way for any insertion order). The starting mesh is the
// Delaunay triangulation of the 8 corners of the block, which for a box is
// degenerate too: the perturbation picks the split (counted in the tests). For
// a regular grid the positions are affine in (i,j,k): warping is 0 and the
// error is the same as in physical space (barycentric coordinates are affine
// invariants).
//
// Selection (thesis 5.3 item 2): the thesis inserts the datum of largest
// warping when W(S)/E(S) > delta/epsilon, else the one of largest error. With
// priority(v) = max(E(v)/epsilon, W(v)/delta) the datum of largest priority is
// that very datum (W(S)/delta > E(S)/epsilon exactly when warping is further
// from its bound), and the rule becomes a property of each datum alone, which
// is what lets two blocks refine their common face the same way: a datum on a
// shared face has a priority that depends on the face's triangulation only,
// so a block inserts it only when it is the face's worst datum. Ties go to the
// smallest input id. Zero bounds: the other quantity weighs 1e-12 as much.
// The weights are (1, epsilon/delta): only the ratio matters.
//
// Inconsistent tets (curvilinear: flat or inverted once lifted to physical
// space) have infinite warping: they are refined first, by their worst datum,
// or, when they contain none, by a not-inserted datum of a nearby cell inside
// their circumsphere (its insertion destroys them). In a block run the data on
// faces shared with another block are never chosen that way (it would break
// the face argument above). A tet with no such datum stays, and is reported.
//
// History: every tet over input ids, in the CGAL cell order of the refinement
// space, two vertices swapped when the grid is left-handed, so that every
// consistent tet is positive in physical space; the inconsistent tets of the
// early steps of a curvilinear run are the ones with orientation <= 0.
#include "tetviz/simplify/Refinement.h"

#include "RefinementCore.h"
#include "tetviz/mesh/Geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>
#include <thread>

namespace tetviz
{
namespace
{
using namespace refine_detail;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// What every run of one dataset shares.
struct Prepared
{
  std::vector<double> f;
  double range = 0.0;
  double diagonal = 0.0;
  int handedness = 1;
  double wError = 1.0, wWarping = 1.0;
  double stopError = 0.0, stopWarping = 0.0;
  bool history = true;
};

std::string num(double x)
{
  char b[64];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

Id gridId(const std::array<Id, 3>& n, Id i, Id j, Id k)
{
  return i + n[0] * (j + n[1] * k);
}

Prepared prepare(const RefinementInput& in, const SimplifyOptions& o)
{
  const Id n = in.points.count;
  if (in.scalars.empty())
    throw Error("refinement: no scalars (one value per point is needed)");
  if (in.points.data == nullptr || n == 0)
    throw Error("refinement: no points");
  if (in.points.type != ValueType::Float32 && in.points.type != ValueType::Float64)
    throw Error("refinement: point coordinates must be float or double");
  if (in.scalars.count != n)
    throw Error("refinement: " + std::to_string(in.scalars.count) + " scalars for " + std::to_string(n) + " points");
  if (!(o.maxError >= 0.0) || !(o.maxWarping >= 0.0) || !std::isfinite(o.maxError) || !std::isfinite(o.maxWarping))
    throw Error("refinement: the error and warping bounds must be finite and >= 0 (got " + num(o.maxError) + ", " +
      num(o.maxWarping) + ")");
  if (std::isnan(o.historyError) || std::isnan(o.historyWarping))
    throw Error("refinement: the history bounds must not be NaN");
  if (in.domain != RefinementDomain::Scattered)
  {
    const auto& d = in.gridDims;
    if (d[0] < 2 || d[1] < 2 || d[2] < 2)
      throw Error("refinement: a grid needs at least 2 points along each axis (got " + std::to_string(d[0]) + " x " +
        std::to_string(d[1]) + " x " + std::to_string(d[2]) + ")");
    if (d[0] * d[1] * d[2] != n)
      throw Error("refinement: the grid " + std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " +
        std::to_string(d[2]) + " does not match the " + std::to_string(n) + " points");
  }
  Prepared p;
  p.f.resize(static_cast<std::size_t>(n));
  double lo = 0, hi = 0, blo[3] = { 0, 0, 0 }, bhi[3] = { 0, 0, 0 };
  for (Id i = 0; i < n; ++i)
  {
    const double v = in.scalars[i];
    if (!std::isfinite(v))
      throw Error("refinement: the scalar of point " + std::to_string(i) + " is NaN or infinite");
    p.f[static_cast<std::size_t>(i)] = v;
    lo = i == 0 ? v : std::min(lo, v);
    hi = i == 0 ? v : std::max(hi, v);
    for (int c = 0; c < 3; ++c)
    {
      const double x = in.points.coord(i, c);
      if (!std::isfinite(x))
        throw Error("refinement: point " + std::to_string(i) + " has a NaN or infinite coordinate");
      blo[c] = i == 0 ? x : std::min(blo[c], x);
      bhi[c] = i == 0 ? x : std::max(bhi[c], x);
    }
  }
  p.range = hi - lo;
  p.diagonal = std::sqrt((bhi[0] - blo[0]) * (bhi[0] - blo[0]) + (bhi[1] - blo[1]) * (bhi[1] - blo[1]) +
    (bhi[2] - blo[2]) * (bhi[2] - blo[2]));
  if (!(p.diagonal > 0.0))
    throw Error("refinement: all points coincide (fewer than 4 affinely independent points)");

  // handedness of a grid: the sign of most lifted cell corners (i,j,k)
  if (in.domain != RefinementDomain::Scattered)
  {
    const auto& d = in.gridDims;
    Id pos = 0, neg = 0;
    const Id kmax = in.domain == RefinementDomain::Regular ? 1 : d[2] - 1;
    const Id jmax = in.domain == RefinementDomain::Regular ? 1 : d[1] - 1;
    const Id imax = in.domain == RefinementDomain::Regular ? 1 : d[0] - 1;
    for (Id k = 0; k < kmax; ++k)
      for (Id j = 0; j < jmax; ++j)
        for (Id i = 0; i < imax; ++i)
        {
          const int s = orientationExact(in.points[gridId(d, i, j, k)], in.points[gridId(d, i + 1, j, k)],
            in.points[gridId(d, i, j + 1, k)], in.points[gridId(d, i, j, k + 1)]);
          pos += s > 0;
          neg += s < 0;
        }
    if (pos == 0 && neg == 0)
      throw Error("refinement: the grid's positions are degenerate (its cells have no volume)");
    p.handedness = pos >= neg ? 1 : -1;
  }

  // the selection rule's weights and where the run stops
  // (the error's weight is 1, so that a regular grid's priorities are its
  // errors exactly, whatever the bound: one history serves every level)
  const double e = o.maxError, w = o.maxWarping;
  p.wError = 1.0;
  p.wWarping = w > 0 ? (e > 0 ? e / w : 1e-12 / w) : (e > 0 ? 1e12 / e : 1.0);
  p.history = o.recordHistory;
  p.stopError = o.recordHistory && o.historyError >= 0 ? std::min(o.historyError, o.maxError) : o.maxError;
  p.stopWarping = o.recordHistory && o.historyWarping >= 0 ? std::min(o.historyWarping, o.maxWarping) : o.maxWarping;
  return p;
}

void fillCommon(CoreInput& c, const RefinementInput& in, const Prepared& p, const SimplifyOptions& o)
{
  c.f = p.f.data();
  c.physical = in.points;
  c.curvilinear = in.domain == RefinementDomain::Curvilinear;
  c.handedness = p.handedness;
  c.range = p.range;
  c.diagonal = p.diagonal;
  c.wError = p.wError;
  c.wWarping = p.wWarping;
  c.maxError = o.maxError;
  c.maxWarping = o.maxWarping;
  c.stopError = p.stopError;
  c.stopWarping = p.stopWarping;
  c.recordHistory = p.history;
}

/// Scattered: all points, duplicates skipped, the extreme points to start.
void scatteredInput(CoreInput& c, const RefinementInput& in)
{
  const Id n = in.points.count;
  c.gid.resize(static_cast<std::size_t>(n));
  std::iota(c.gid.begin(), c.gid.end(), Id(0));
  c.coord.resize(static_cast<std::size_t>(n));
  for (Id i = 0; i < n; ++i)
    c.coord[static_cast<std::size_t>(i)] = in.points[i];
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return c.coord[static_cast<std::size_t>(a)] < c.coord[static_cast<std::size_t>(b)] ||
      (c.coord[static_cast<std::size_t>(a)] == c.coord[static_cast<std::size_t>(b)] && a < b);
  });
  c.skip.assign(static_cast<std::size_t>(n), 0);
  std::vector<K::Point_3> unique;
  for (std::size_t r = 0; r < order.size(); ++r)
  {
    const auto& x = c.coord[static_cast<std::size_t>(order[r])];
    if (r > 0 && x == c.coord[static_cast<std::size_t>(order[r - 1])])
      c.skip[static_cast<std::size_t>(order[r])] = 1;
    else
      unique.emplace_back(x[0], x[1], x[2]);
  }
  // 4 affinely independent points?
  const std::size_t u = unique.size();
  std::size_t i1 = 1, i2 = 0, i3 = 0;
  bool ok = false;
  if (u >= 4)
  {
    for (i2 = 2; i2 < u && CGAL::collinear(unique[0], unique[i1], unique[i2]); ++i2)
      ;
    for (i3 = i2 + 1; i2 < u && i3 < u && CGAL::coplanar(unique[0], unique[i1], unique[i2], unique[i3]); ++i3)
      ;
    ok = i2 < u && i3 < u;
  }
  if (!ok)
    throw Error("refinement: fewer than 4 affinely independent points (" + std::to_string(u) +
      " distinct positions, all coplanar or fewer than 4)");
  std::vector<K::Point_3> extreme;
  CGAL::extreme_points_3(unique, std::back_inserter(extreme));
  for (const K::Point_3& e : extreme)
  {
    const std::array<double, 3> x = { e.x(), e.y(), e.z() };
    const auto it = std::lower_bound(order.begin(), order.end(), x,
      [&](int a, const std::array<double, 3>& v) { return c.coord[static_cast<std::size_t>(a)] < v; });
    c.start.push_back(*it);
  }
  std::sort(c.start.begin(), c.start.end());
}

/// A box [lo, hi] of a grid (indices inclusive); `shared` marks the faces of
/// the box that other blocks share.
void gridInput(CoreInput& c, const RefinementInput& in, const std::array<Id, 3>& lo, const std::array<Id, 3>& hi,
  const std::vector<Id>& forced = {})
{
  const auto& d = in.gridDims;
  const std::size_t m = static_cast<std::size_t>((hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1));
  c.gid.reserve(m);
  c.coord.reserve(m);
  const bool blocks = lo != std::array<Id, 3>{ { 0, 0, 0 } } ||
    hi != std::array<Id, 3>{ { d[0] - 1, d[1] - 1, d[2] - 1 } };
  if (blocks)
    c.shared.reserve(m);
  for (Id k = lo[2]; k <= hi[2]; ++k)
    for (Id j = lo[1]; j <= hi[1]; ++j)
      for (Id i = lo[0]; i <= hi[0]; ++i)
      {
        const Id x[3] = { i, j, k };
        bool shared = false, corner = true;
        for (int a = 0; a < 3; ++a)
        {
          shared = shared || (x[a] == lo[a] && lo[a] > 0) || (x[a] == hi[a] && hi[a] < d[a] - 1);
          corner = corner && (x[a] == lo[a] || x[a] == hi[a]);
        }
        if (corner || (!forced.empty() && std::binary_search(forced.begin(), forced.end(), gridId(d, i, j, k))))
          c.start.push_back(static_cast<int>(c.gid.size()));
        if (blocks)
          c.shared.push_back(shared ? 1 : 0);
        c.gid.push_back(gridId(d, i, j, k));
        c.coord.push_back({ static_cast<double>(i), static_cast<double>(j), static_cast<double>(k) });
      }
}

void report(const Monitor& m, const CoreResult& r, const char* what)
{
  if (r.inconsistent > 0)
    m.warning(std::string(what) + ": " + std::to_string(r.inconsistent) +
      " tets of the result are flat or inverted in physical space and no datum could refine them");
  if (r.skipped > 0)
    m.warning(std::string(what) + ": " + std::to_string(r.skipped) + " points duplicate another point's position and were left out");
}

SimplifiedMesh finish(CoreResult&& r, const Prepared& p, const Timer& t)
{
  SimplifiedMesh s;
  s.tets = std::move(r.tets);
  s.vertices = std::move(r.vertices);
  s.maxError = r.maxError;
  s.maxWarping = r.maxWarping;
  s.scalarRange = p.range;
  s.diagonal = p.diagonal;
  s.peakBytes = r.peakBytes;
  if (p.history)
  {
    s.history = std::move(r.history);
    s.history.refinement = true;
    s.history.scalarRange = p.range;
    s.history.diagonal = p.diagonal;
  }
  s.seconds = t.seconds();
  return s;
}
} // namespace

SimplifiedMesh refineDelaunay(const RefinementInput& input, const SimplifyOptions& options, const Monitor& monitor)
{
  const Timer timer;
  const Prepared p = prepare(input, options);
  CoreInput c;
  if (input.domain == RefinementDomain::Scattered)
    scatteredInput(c, input);
  else
    gridInput(c, input, { { 0, 0, 0 } }, { { input.gridDims[0] - 1, input.gridDims[1] - 1, input.gridDims[2] - 1 } });
  fillCommon(c, input, p, options);
  ProgressTicker ticker(monitor, "refinement", input.points.count, 1);
  c.tick = [&](Id steps) { ticker.tick(steps); };
  c.aborted = [&]() { return static_cast<bool>(monitor.abort) && monitor.abort(); };
  CoreResult r = runRefinement(c);
  ticker.done();
  report(monitor, r, "refinement");
  return finish(std::move(r), p, timer);
}

SimplifiedMesh refineDelaunayInBlocks(const RefinementInput& input, const SimplifyOptions& options,
  const BlockDecomposition& blocks, const Monitor& monitor)
{
  if (input.domain == RefinementDomain::Scattered)
    throw Error("refinement by blocks: only Regular and Curvilinear grids can be cut into blocks");
  const Timer timer;
  const Prepared p = prepare(input, options);
  const auto& d = input.gridDims;
  // cuts per axis: blocks share their boundary planes
  std::array<std::vector<Id>, 3> cuts;
  for (int a = 0; a < 3; ++a)
  {
    if (blocks.blocks[static_cast<std::size_t>(a)] < 1)
      throw Error("refinement by blocks: at least 1 block per axis");
    const Id b = std::min<Id>(blocks.blocks[static_cast<std::size_t>(a)], d[a] - 1);
    for (Id t = 0; t <= b; ++t)
      cuts[a].push_back((t * (d[a] - 1) + b / 2) / b);
  }
  std::vector<std::array<Id, 6>> boxes;
  for (std::size_t k = 0; k + 1 < cuts[2].size(); ++k)
    for (std::size_t j = 0; j + 1 < cuts[1].size(); ++j)
      for (std::size_t i = 0; i + 1 < cuts[0].size(); ++i)
        boxes.push_back({ cuts[0][i], cuts[1][j], cuts[2][k], cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1] });
  const int nb = static_cast<int>(boxes.size());

  std::vector<CoreResult> results(static_cast<std::size_t>(nb));
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<Id> done{ 0 };
  std::atomic<bool> stop{ false };
  ProgressTicker ticker(monitor, "refinement (blocks)", input.points.count, 1);
  std::vector<Id> forced; // shared data every block holding them starts with
  auto run = [&](int b) {
    CoreInput c;
    const auto& x = boxes[static_cast<std::size_t>(b)];
    gridInput(c, input, { { x[0], x[1], x[2] } }, { { x[3], x[4], x[5] } }, forced);
    fillCommon(c, input, p, options);
    c.tick = [&](Id) {
      const Id all = done.fetch_add(256) + 256;
      if (std::this_thread::get_id() == caller)
        ticker.tick(all);
    };
    c.aborted = [&]() {
      if (std::this_thread::get_id() == caller && monitor.abort && monitor.abort())
        stop = true;
      return stop.load();
    };
    results[static_cast<std::size_t>(b)] = runRefinement(c);
  };
  // Rounds: an inconsistent tet that only a datum of a shared face could
  // refine makes that datum a starting vertex of every block holding it (so
  // the face stays refined the same way on both sides); those blocks run again.
  tbb::task_arena arena(blocks.threads > 0 ? blocks.threads : tbb::task_arena::automatic);
  std::vector<int> todo(static_cast<std::size_t>(nb));
  std::iota(todo.begin(), todo.end(), 0);
  for (int round = 0; round < 8 && !todo.empty(); ++round)
  {
    arena.execute([&]() {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
          run(todo[b]);
      });
    });
    std::vector<Id> wish;
    for (const CoreResult& r : results)
      for (Id g : r.wishes)
        if (!std::binary_search(forced.begin(), forced.end(), g))
          wish.push_back(g);
    std::sort(wish.begin(), wish.end());
    wish.erase(std::unique(wish.begin(), wish.end()), wish.end());
    todo.clear();
    for (int b = 0; b < nb && !wish.empty(); ++b)
    {
      const auto& x = boxes[static_cast<std::size_t>(b)];
      for (Id g : wish)
      {
        const Id i = g % d[0], j = (g / d[0]) % d[1], k = g / (d[0] * d[1]);
        if (i >= x[0] && i <= x[3] && j >= x[1] && j <= x[4] && k >= x[2] && k <= x[5])
        {
          todo.push_back(b);
          break;
        }
      }
    }
    forced.insert(forced.end(), wish.begin(), wish.end());
    std::sort(forced.begin(), forced.end());
    if (!wish.empty())
      monitor.info("refinement (blocks): " + std::to_string(wish.size()) + " shared data forced, " +
        std::to_string(todo.size()) + " blocks again");
  }
  ticker.done();

  // join: the blocks' tets, the union of their vertices, the worst accuracy
  CoreResult all;
  for (CoreResult& r : results)
  {
    all.tets.insert(all.tets.end(), r.tets.begin(), r.tets.end());
    all.vertices.insert(all.vertices.end(), r.vertices.begin(), r.vertices.end());
    all.maxError = std::max(all.maxError, r.maxError);
    all.maxWarping = std::max(all.maxWarping, r.maxWarping);
    all.inconsistent += r.inconsistent;
    all.peakBytes += r.peakBytes;
  }
  std::sort(all.vertices.begin(), all.vertices.end());
  all.vertices.erase(std::unique(all.vertices.begin(), all.vertices.end()), all.vertices.end());

  // merged history: step k of block b has the key min_{j<=k} levelBefore_b(j)
  // (the finest level at which the block still needs it); sorted by key,
  // decreasing, any prefix at level L is the union of the blocks' meshes at L.
  if (p.history)
  {
    History& h = all.history;
    std::vector<Id> offset(static_cast<std::size_t>(nb) + 1, 0);
    struct Ref
    {
      double key;
      int b;
      Id k;
    };
    std::vector<Ref> refs;
    for (int b = 0; b < nb; ++b)
    {
      const CoreResult& r = results[static_cast<std::size_t>(b)];
      offset[static_cast<std::size_t>(b) + 1] = offset[static_cast<std::size_t>(b)] + static_cast<Id>(r.history.tets.size());
      h.tets.insert(h.tets.end(), r.history.tets.begin(), r.history.tets.end());
      for (Id t : r.history.initial)
        h.initial.push_back(t + offset[static_cast<std::size_t>(b)]);
      double key = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < r.levelBefore.size(); ++k)
      {
        key = std::min(key, r.levelBefore[k]);
        refs.push_back({ key, b, static_cast<Id>(k) });
      }
    }
    std::stable_sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.key > b.key; });
    std::vector<double> e(static_cast<std::size_t>(nb)), w(static_cast<std::size_t>(nb));
    for (int b = 0; b < nb; ++b)
    {
      e[static_cast<std::size_t>(b)] = results[static_cast<std::size_t>(b)].initialError;
      w[static_cast<std::size_t>(b)] = results[static_cast<std::size_t>(b)].initialWarping;
    }
    auto maxOf = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
    h.steps.reserve(refs.size());
    for (const Ref& ref : refs)
    {
      HistoryStep s = std::move(results[static_cast<std::size_t>(ref.b)].history.steps[static_cast<std::size_t>(ref.k)]);
      const Id off = offset[static_cast<std::size_t>(ref.b)];
      for (Id& t : s.removed)
        t += off;
      for (Id& t : s.created)
        t += off;
      s.errorBefore = maxOf(e);
      s.warpingBefore = maxOf(w);
      e[static_cast<std::size_t>(ref.b)] = s.errorAfter;
      w[static_cast<std::size_t>(ref.b)] = s.warpingAfter;
      s.errorAfter = maxOf(e);
      s.warpingAfter = maxOf(w);
      h.steps.push_back(std::move(s));
    }
  }
  results.clear();
  report(monitor, all, "refinement (blocks)");
  return finish(std::move(all), p, timer);
}

} // namespace tetviz
