// TetViz kernel: simplification by edge-collapse decimation (thesis 5.4).
// The driver: input validation, the a priori costs (5.4.1), the priority
// queues, the accuracy phases of the history, and the result. The mesh and
// the collapse itself are in DecimationMesh.cpp.
#include "tetviz/simplify/Decimation.h"

#include "DecimationMesh.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/mesh/Validation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>

namespace tetviz
{
using decimation::Tet;

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
/// A refusal by the error at v, with v on a face of the new tet that holds
/// it, is reused only when that error is above the bound by more than this
/// (fraction of the range): another new tet through that face (as a new
/// evaluation may find first) interpolates the same value but for rounding.
constexpr double kFaceMargin = 1e-6;
/// Ratio between the bounds of two successive phases of a history run.
constexpr double kPhaseRatio = 1.05;
/// The finest phase of a history run, relative to the coarsest.
constexpr double kPhaseRange = 1e-3;

struct QueueEntry
{
  double key1, key2;
  Id v;
  std::uint32_t version;
  bool operator>(const QueueEntry& o) const
  {
    return this->key1 != o.key1 ? this->key1 > o.key1 : (this->key2 != o.key2 ? this->key2 > o.key2 : this->v > o.v);
  }
};
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>>;

std::string count(std::size_t n, const char* what)
{
  std::ostringstream s;
  s << n << " " << what;
  return s.str();
}

/// Validates the input and returns its tets, positively oriented. With
/// options.mergeCoincidentPoints, exactly coincident points are merged into
/// the lowest id first, the tets with a repeated vertex dropped, and `extra`
/// receives (merged datum, its vertex) for the merged points the tets used.
std::vector<Tet> checkedTets(const MeshView& input, const DecimationOptions& options,
  std::vector<std::pair<Id, Id>>& extra, DecimationInputReport& report, const Monitor& monitor)
{
  MeshView mesh = input;
  if (!(options.maxError >= 0.0) || !(options.maxWarping >= 0.0) || !std::isfinite(options.maxError) ||
    !std::isfinite(options.maxWarping))
  {
    std::ostringstream s;
    s << "decimation: the error and warping bounds must be finite and >= 0 (got " << options.maxError << ", "
      << options.maxWarping << ")";
    throw Error(s.str());
  }
  if (!mesh.hasScalars())
  {
    throw Error("decimation: the mesh has no scalar field");
  }
  if (mesh.numberOfTets() == 0)
  {
    throw Error("decimation: the mesh has no tetrahedra");
  }
  mesh.checkIndices();
  const Id np = mesh.numberOfPoints();
  for (Id i = 0; i < np; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (!std::isfinite(mesh.points.coord(i, c)))
      {
        throw Error("decimation: point " + std::to_string(i) + " has a non-finite coordinate");
      }
    }
  }
  std::vector<Id> merged; // the remapped tets, 4 ids each
  if (options.mergeCoincidentPoints)
  {
    std::vector<Id> order(static_cast<size_t>(np));
    for (Id i = 0; i < np; ++i)
    {
      order[i] = i;
    }
    auto key = [&](Id i) { return mesh.points[i]; };
    std::sort(order.begin(), order.end(), [&](Id a, Id b) { return key(a) != key(b) ? key(a) < key(b) : a < b; });
    std::vector<Id> rep(static_cast<size_t>(np));
    for (size_t k = 0; k < order.size(); ++k)
    {
      rep[order[k]] = k > 0 && key(order[k]) == key(order[k - 1]) ? rep[order[k - 1]] : order[k];
    }
    std::vector<std::uint8_t> used(static_cast<size_t>(np), 0);
    for (Id t = 0; t < mesh.numberOfTets(); ++t)
    {
      const Id* q = mesh.tets[t];
      const Id r[4] = { rep[q[0]], rep[q[1]], rep[q[2]], rep[q[3]] };
      for (int k = 0; k < 4; ++k)
      {
        used[q[k]] = 1;
      }
      if (r[0] == r[1] || r[0] == r[2] || r[0] == r[3] || r[1] == r[2] || r[1] == r[3] || r[2] == r[3])
      {
        ++report.droppedTets;
        continue;
      }
      merged.insert(merged.end(), r, r + 4);
    }
    for (Id i = 0; i < np; ++i)
    {
      if (used[i] && rep[i] != i)
      {
        extra.push_back({ i, rep[i] });
      }
    }
    report.mergedPoints = static_cast<Id>(extra.size());
    if (merged.empty())
    {
      throw Error("decimation: no tetrahedra are left after merging the coincident points");
    }
    mesh.tets = TetsView(merged.data(), static_cast<Id>(merged.size() / 4));
  }
  ValidationOptions vo;
  vo.checkDuplicatePoints = false;
  const ValidationReport r = validate(mesh, vo, monitor);
  if (!r.nonFiniteScalars.empty())
  {
    throw Error("decimation: " + count(r.nonFiniteScalars.size(), "points have a NaN or infinite scalar") +
      " (first: point " + std::to_string(r.nonFiniteScalars.front()) + ")");
  }
  if (!r.repeatedVertexTets.empty())
  {
    throw Error("decimation: " + count(r.repeatedVertexTets.size(), "tetrahedra have a repeated vertex") +
      " (first: tet " + std::to_string(r.repeatedVertexTets.front()) + ")");
  }
  if (!r.zeroVolumeTets.empty())
  {
    throw Error("decimation: " + count(r.zeroVolumeTets.size(), "tetrahedra have zero volume") + " (first: tet " +
      std::to_string(r.zeroVolumeTets.front()) + ")");
  }
  if (!r.nonManifoldFaces.empty())
  {
    throw Error("decimation: " + count(r.nonManifoldFaces.size(), "faces are shared by more than two tetrahedra"));
  }
  const bool flipAll = static_cast<Id>(r.invertedTets.size()) == mesh.numberOfTets();
  if (!r.invertedTets.empty() && !flipAll)
  {
    throw Error("decimation: " + count(r.invertedTets.size(), "tetrahedra are inverted") + " out of " +
      std::to_string(mesh.numberOfTets()) + " (first: tet " + std::to_string(r.invertedTets.front()) +
      "); the mesh is not consistently oriented");
  }
  std::vector<Tet> tets(static_cast<size_t>(mesh.numberOfTets()));
  for (Id t = 0; t < mesh.numberOfTets(); ++t)
  {
    const Id* q = mesh.tets[t];
    tets[t] = flipAll ? Tet{ { q[0], q[2], q[1], q[3] } } : Tet{ { q[0], q[1], q[2], q[3] } };
  }
  return tets;
}

class Decimator
{
public:
  Decimator(decimation::Mesh& m, std::vector<Vec3> g, bool record, bool reuse, const Monitor& mon)
    : M(m)
    , Grad(std::move(g))
    , Record(record)
    , Reuse(reuse)
    , Mon(mon)
  {
    const size_t np = this->M.P.size();
    this->Version.assign(np, 0);
    this->Blocked.assign(np, 0);
    this->Needs.assign(np, {});
    this->ErrCost.assign(np, kInf);
    this->WarpCost.assign(np, 0.0);
    this->Cache.assign(np, {});
  }

  std::vector<HistoryStep> Steps;
  Id Collapses = 0;
  Id Trials = 0;
  Id Folds = 0; ///< collapses within the bound refused by the fold test
  Id Cached = 0; ///< attempts answered by the star cache (not evaluated again)

  void seed()
  {
    for (Id v = 0; v < static_cast<Id>(this->M.P.size()); ++v)
    {
      if (this->M.vertexAlive[v])
      {
        this->update(v);
      }
    }
  }

  /// Runs collapses within bound (e, d) until no vertex can be removed.
  /// Returns the number of collapses.
  Id run(double e, double d, double fromProgress, double toProgress)
  {
    Id done = 0;
    const Id start = this->M.aliveVertices;
    while (true)
    {
      if (++this->Ticks % 512 == 0)
      {
        this->Mon.checkAbort();
        const double f = start > 0 ? static_cast<double>(done) / static_cast<double>(start) : 0.0;
        this->Mon.report(fromProgress + (toProgress - fromProgress) * std::min(1.0, 4.0 * f), "decimation");
      }
      const double E = this->M.meshError(), W = this->M.meshWarping();
      const bool warpingMode = W * e > E * d;
      Id v = this->pop(warpingMode ? this->HeapW : this->HeapE);
      if (v < 0)
      {
        v = this->pop(warpingMode ? this->HeapE : this->HeapW);
      }
      if (v < 0)
      {
        break;
      }
      if (this->tryVertex(v, e, d, E, W))
      {
        ++done;
      }
    }
    return done;
  }

  /// Unblocks the vertices that failed only by the bound and whose best
  /// attempt fits (e, d); all blocked vertices when `all`.
  void unblock(double e, double d, bool all)
  {
    for (Id v = 0; v < static_cast<Id>(this->M.P.size()); ++v)
    {
      if (!this->M.vertexAlive[v] || !this->Blocked[v])
      {
        continue;
      }
      bool fits = all;
      for (const auto& n : this->Needs[v])
      {
        fits = fits || (n.first <= e && n.second <= d);
      }
      if (fits)
      {
        this->enqueue(v);
      }
    }
  }

private:
  decimation::Mesh& M;
  std::vector<Vec3> Grad;
  bool Record;
  bool Reuse; ///< DecimationOptions::reuseRefusals
  const Monitor& Mon;
  MinQueue HeapE, HeapW;
  std::vector<std::uint32_t> Version;
  std::vector<std::uint8_t> Blocked;
  std::vector<std::vector<std::pair<double, double>>> Needs;
  std::vector<double> ErrCost, WarpCost;
  decimation::Trial T;
  std::vector<Id> Nbr, Created, Touched, Changed;
  /// An attempt v -> x refused for a reason that holds while the tet
  /// `witness` of star(v) is alive: the geometric test (that tet flips or
  /// goes flat when v moves to x; error kInf) or the error at v itself (v
  /// inside that tet moved; the error, less `margin`). Evaluating it again
  /// would give the same answer.
  struct Refusal
  {
    Id x;
    Id witness;
    double error;
    double margin; ///< 0, or kFaceMargin when v is on the witness's boundary
  };
  /// Per vertex v: its candidates (neighbours by ascending edge cost), valid
  /// while Mesh::starVersion[v] is `version`, and its refusals.
  struct StarCache
  {
    std::uint32_t version = ~0u;
    std::vector<std::pair<double, Id>> candidates;
    std::vector<Refusal> refused;
    /// Attempts v -> x refused by the fold test at this version of star(v):
    /// x, starVersion[x] then, and Mesh::foldWitness.
    std::vector<std::array<Id, 3>> folds;
  };
  bool foldStillRefused(const std::array<Id, 3>& f) const
  {
    if (static_cast<Id>(this->M.starVersion[f[0]]) != f[1])
    {
      return false;
    }
    const Id g = f[2];
    return g < 0 || (this->M.alive[g >> 2] && (this->M.bflags[g >> 2] >> (g & 3) & 1u));
  }
  std::vector<StarCache> Cache;
  Id Ticks = 0;

  /// Expected error of collapsing v onto x (thesis 5.4.1): the difference of
  /// the vertex gradients over the edge's length, fraction of the range.
  double edgeCost(Id v, Id x) const
  {
    return norm(sub(this->Grad[v], this->Grad[x])) * norm(sub(this->M.P[v], this->M.P[x])) * this->M.invRange;
  }

  StarCache& cache(Id v)
  {
    StarCache& c = this->Cache[v];
    if (c.version != this->M.starVersion[v])
    {
      c.version = this->M.starVersion[v];
      c.folds.clear();
      c.refused.erase(std::remove_if(c.refused.begin(), c.refused.end(),
                        [this](const Refusal& r) { return !this->M.alive[r.witness]; }),
        c.refused.end());
      this->M.neighbours(v, this->M.isBoundaryVertex(v), this->Nbr);
      c.candidates.clear();
      for (Id x : this->Nbr)
      {
        c.candidates.push_back({ this->edgeCost(v, x), x });
      }
      std::sort(c.candidates.begin(), c.candidates.end());
    }
    return c;
  }

  /// Recomputes v's costs and queues it (its neighbourhood changed).
  void update(Id v)
  {
    const StarCache& c = this->cache(v);
    this->ErrCost[v] = c.candidates.empty() ? kInf : c.candidates.front().first;
    this->WarpCost[v] = this->M.isBoundaryVertex(v) ? this->M.boundaryPlaneDistance(v) : 0.0;
    this->enqueue(v);
  }

  void enqueue(Id v)
  {
    ++this->Version[v];
    this->Blocked[v] = 0;
    this->Needs[v].clear();
    this->HeapE.push({ this->ErrCost[v], this->WarpCost[v], v, this->Version[v] });
    this->HeapW.push({ this->WarpCost[v], this->ErrCost[v], v, this->Version[v] });
  }

  Id pop(MinQueue& q)
  {
    while (!q.empty())
    {
      const QueueEntry top = q.top();
      q.pop();
      if (this->M.vertexAlive[top.v] && !this->Blocked[top.v] && top.version == this->Version[top.v])
      {
        return top.v;
      }
    }
    return -1;
  }

  bool tryVertex(Id v, double e, double d, double errorBefore, double warpingBefore)
  {
    StarCache& sc = this->cache(v);
    this->Needs[v].clear();
    for (size_t i = 0; i < sc.candidates.size(); ++i)
    {
      const Id x = sc.candidates[i].second;
      auto known = std::find_if(sc.refused.begin(), sc.refused.end(),
        [this, x](const Refusal& r) { return r.x == x && this->M.alive[r.witness]; });
      if (!this->Reuse)
      {
        known = sc.refused.end();
      }
      if (known != sc.refused.end() && known->error > e + known->margin)
      {
        ++this->Cached;
        if (known->error < kInf)
        {
          this->Needs[v].push_back({ known->error - known->margin, 0.0 });
        }
        continue;
      }
      if (this->Reuse && std::any_of(sc.folds.begin(), sc.folds.end(),
            [this, x](const std::array<Id, 3>& f) { return f[0] == x && this->foldStillRefused(f); }))
      {
        ++this->Cached;
        continue;
      }
      ++this->Trials;
      const decimation::TrialResult result = this->M.evaluate(v, x, this->T, e, d);
      if (result == decimation::TrialResult::Geometry && this->Reuse)
      {
        sc.refused.push_back({ x, this->T.witness, kInf, 0.0 });
      }
      if (result == decimation::TrialResult::Exceeded)
      {
        // Lower bounds of this attempt's accuracy: unblock() retries it for
        // any bounds they fit (possibly in vain, never too late).
        this->Needs[v].push_back({ this->T.maxError, this->T.maxWarping });
        const auto& p = this->T.placements;
        if (this->Reuse && known == sc.refused.end() && p.size() == 1 && p[0].datum == v && this->T.witness >= 0)
        {
          sc.refused.push_back({ x, this->T.witness, p[0].error, this->T.witnessStrict ? 0.0 : kFaceMargin });
        }
        continue;
      }
      if (result != decimation::TrialResult::Located)
      {
        continue;
      }
      if (this->T.maxError <= e && this->T.maxWarping <= d)
      {
        if (!this->M.linkCondition(v, x))
        {
          continue;
        }
        // A boundary collapse must not fold the boundary over the mesh (the
        // orientation test of evaluate() suffices for an interior v).
        if (this->M.isBoundaryVertex(v) && this->M.foldsBoundary(this->T))
        {
          ++this->Folds;
          if (this->Reuse)
          {
            sc.folds.push_back({ { x, static_cast<Id>(this->M.starVersion[x]), this->M.foldWitness } });
          }
          continue;
        }
        this->apply(errorBefore, warpingBefore);
        return true;
      }
      this->Needs[v].push_back({ this->T.maxError, this->T.maxWarping });
    }
    // No valid collapse: infinite cost until the neighbourhood changes.
    this->Blocked[v] = 1;
    ++this->Version[v];
    return false;
  }

  void apply(double errorBefore, double warpingBefore)
  {
    const Id v = this->T.v, w = this->T.w;
    this->M.commit(this->T, this->Created, this->Touched);
    StarCache().candidates.swap(this->Cache[v].candidates);
    StarCache().refused.swap(this->Cache[v].refused);
    StarCache().folds.swap(this->Cache[v].folds);
    ++this->Collapses;
    if (this->Record)
    {
      HistoryStep s;
      s.vertex = v;
      s.onto = w;
      s.errorBefore = errorBefore;
      s.warpingBefore = warpingBefore;
      s.errorAfter = this->M.meshError();
      s.warpingAfter = this->M.meshWarping();
      s.removed = this->T.oldTets;
      s.created = this->Created;
      this->Steps.push_back(std::move(s));
    }
    // Every vertex whose star changed (the old link of v is in the new link of
    // w), w's neighbours (the star of their candidate w changed) and the
    // vertices of tets that received data.
    this->M.neighbours(w, false, this->Changed);
    this->Changed.push_back(w);
    for (Id t : this->Touched)
    {
      this->Changed.insert(this->Changed.end(), this->M.tets[t].begin(), this->M.tets[t].end());
    }
    std::sort(this->Changed.begin(), this->Changed.end());
    this->Changed.erase(std::unique(this->Changed.begin(), this->Changed.end()), this->Changed.end());
    for (Id u : this->Changed)
    {
      this->update(u);
    }
  }
};

} // namespace

SimplifiedMesh decimateEdgeCollapse(const MeshView& mesh, const SimplifyOptions& options, const Monitor& monitor)
{
  DecimationOptions o;
  static_cast<SimplifyOptions&>(o) = options;
  return decimateEdgeCollapse(mesh, o, nullptr, monitor);
}

SimplifiedMesh decimateEdgeCollapse(
  const MeshView& mesh, const DecimationOptions& options, DecimationInputReport* report, const Monitor& monitor)
{
  Timer timer;
  decimation::Mesh m;
  std::vector<std::pair<Id, Id>> extra;
  DecimationInputReport repair;
  m.tets = checkedTets(mesh, options, extra, repair, monitor);
  if (report)
  {
    *report = repair;
  }
  if (repair.droppedTets > 0)
  {
    monitor.info("decimation: " + std::to_string(repair.mergedPoints) + " coincident points merged, " +
      std::to_string(repair.droppedTets) + " tetrahedra with a repeated vertex dropped");
  }
  const Id initialTets = static_cast<Id>(m.tets.size());
  monitor.checkAbort();
  const Id np = mesh.numberOfPoints();
  m.P.resize(static_cast<size_t>(np));
  m.F.resize(static_cast<size_t>(np));
  for (Id i = 0; i < np; ++i)
  {
    m.P[i] = mesh.points[i];
    m.F[i] = mesh.scalars[i];
  }
  m.build(monitor);
  // Scalar range and bounding-box diagonal over the data (the points the
  // tets use, merged ones included).
  double fmin = kInf, fmax = -kInf;
  Vec3 lo{ { kInf, kInf, kInf } }, hi{ { -kInf, -kInf, -kInf } };
  std::vector<std::uint8_t> isDatum(m.vertexAlive);
  for (const auto& x : extra)
  {
    isDatum[x.first] = 1;
  }
  for (Id i = 0; i < np; ++i)
  {
    if (!isDatum[i])
    {
      continue;
    }
    fmin = std::min(fmin, m.F[i]);
    fmax = std::max(fmax, m.F[i]);
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], m.P[i][c]);
      hi[c] = std::max(hi[c], m.P[i][c]);
    }
  }
  const double range = fmax - fmin;
  const double diagonal = norm(sub(hi, lo));
  m.invRange = range > 0.0 ? 1.0 / range : 1.0;
  m.invDiag = diagonal > 0.0 ? 1.0 / diagonal : 1.0;

  // Vertex gradients of the reference model (solid-angle weighted).
  std::vector<Vec3> grad(static_cast<size_t>(np));
  {
    MeshView oriented = mesh;
    oriented.tets = TetsView(reinterpret_cast<const Id*>(m.tets.data()), static_cast<Id>(m.tets.size()));
    const std::vector<double> g = vertexGradients(oriented, {}, monitor);
    for (Id i = 0; i < np; ++i)
    {
      grad[i] = { { g[3 * i], g[3 * i + 1], g[3 * i + 2] } };
    }
  }
  for (Id t = 0; t < static_cast<Id>(m.tets.size()); ++t)
  {
    m.errorMax.push(0.0, t);
    m.warpingMax.push(0.0, t);
  }
  m.setupLocation(extra);

  // Phases: the requested accuracy first, then (history runs) coarser bounds
  // in geometric steps up to the history accuracy.
  const double he = options.historyError >= 0.0 ? std::max(options.historyError, options.maxError) : options.maxError;
  const double hd =
    options.historyWarping >= 0.0 ? std::max(options.historyWarping, options.maxWarping) : options.maxWarping;
  std::vector<std::pair<double, double>> phases{ { options.maxError, options.maxWarping } };
  if (options.recordHistory && (he > options.maxError || hd > options.maxWarping))
  {
    std::vector<std::pair<double, double>> coarse;
    for (double s = 1.0; s >= kPhaseRange; s /= kPhaseRatio)
    {
      const double e = std::max(options.maxError, he * s), d = std::max(options.maxWarping, hd * s);
      if (e > options.maxError || d > options.maxWarping)
      {
        coarse.push_back({ e, d });
      }
    }
    phases.insert(phases.end(), coarse.rbegin(), coarse.rend());
  }

  Decimator dec(m, std::move(grad), options.recordHistory, options.reuseRefusals, monitor);
  dec.seed();
  SimplifiedMesh result;
  result.scalarRange = range;
  result.diagonal = diagonal;
  const double share = 1.0 / static_cast<double>(phases.size());
  for (size_t k = 0; k < phases.size(); ++k)
  {
    const double e = phases[k].first, d = phases[k].second;
    if (k > 0)
    {
      dec.unblock(e, d, false);
    }
    dec.run(e, d, k * share, (k + 1) * share);
    if (k == 0)
    {
      // The requested accuracy is exhausted exactly: sweep every vertex again
      // until none can go (a collapse far from a blocked vertex may have
      // changed its candidates), so that a history run and a plain run agree.
      while (true)
      {
        dec.unblock(e, d, true);
        if (dec.run(e, d, k * share, (k + 1) * share) == 0)
        {
          break;
        }
      }
      for (Id t = 0; t < static_cast<Id>(m.tets.size()); ++t)
      {
        if (m.alive[t])
        {
          result.tets.push_back(m.tets[t]);
        }
      }
      result.maxError = m.meshError();
      result.maxWarping = m.meshWarping();
    }
  }
  monitor.report(1.0, "decimation");
  for (const Tet& t : result.tets)
  {
    result.vertices.insert(result.vertices.end(), t.begin(), t.end());
  }
  std::sort(result.vertices.begin(), result.vertices.end());
  result.vertices.erase(std::unique(result.vertices.begin(), result.vertices.end()), result.vertices.end());
  // Own structures: tets (ids, flags, maxima, bucket headers), stars, data.
  result.peakBytes = m.tets.size() * (sizeof(Tet) + 2 + 2 * sizeof(double) + sizeof(std::vector<Id>)) +
    static_cast<size_t>(np) * (sizeof(Vec3) * 2 + sizeof(double) * 3 + sizeof(std::vector<Id>) * 2 + 32) +
    static_cast<size_t>(4 * m.aliveTets + np) * sizeof(Id);
  if (options.recordHistory)
  {
    result.history.tets = std::move(m.tets);
    result.history.initial.resize(static_cast<size_t>(initialTets));
    for (Id t = 0; t < initialTets; ++t)
    {
      result.history.initial[t] = t;
    }
    result.history.steps = std::move(dec.Steps);
    result.history.refinement = false;
    result.history.scalarRange = range;
    result.history.diagonal = diagonal;
  }
  std::ostringstream s;
  s << "decimation: " << result.vertices.size() << " vertices, " << result.tets.size() << " tets, error "
    << result.maxError << ", warping " << result.maxWarping << ", " << dec.Collapses << " collapses of "
    << dec.Trials << " trials (" << dec.Cached << " more answered by the star cache), " << dec.Folds
    << " refused as folding the boundary";
  monitor.info(s.str());
  result.seconds = timer.seconds();
  return result;
}

} // namespace tetviz
