// TetViz kernel: the historical model and its uniform extraction
// (tetviz/multires/HistoricalModel.h).
#include "tetviz/multires/HistoricalModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace tetviz
{

namespace
{
constexpr Id kUnset = -2;
constexpr double kInf = std::numeric_limits<double>::infinity();

double stepAccuracy(const HistoryStep& s)
{
  return std::max(s.errorAfter, s.warpingAfter);
}
} // namespace

HistoricalModel buildHistoricalModel(const History& history)
{
  HistoricalModel m;
  const Id nt = static_cast<Id>(history.tets.size());
  const Id n = static_cast<Id>(history.steps.size());
  m.tets = history.tets;
  m.refinement = history.refinement;
  m.scalarRange = history.scalarRange;
  m.diagonal = history.diagonal;
  m.numberOfSteps = n;
  m.createdBy.assign(static_cast<std::size_t>(nt), kUnset);
  m.destroyedBy.assign(static_cast<std::size_t>(nt), -1);
  auto checkId = [nt](Id t) {
    if (t < 0 || t >= nt)
    {
      throw Error("multires: history tet id " + std::to_string(t) + " out of range [0, " + std::to_string(nt) + ")");
    }
  };
  for (Id t : history.initial)
  {
    checkId(t);
    if (m.createdBy[t] != kUnset)
    {
      throw Error("multires: tet " + std::to_string(t) + " is twice in the initial mesh");
    }
    m.createdBy[t] = -1;
  }
  for (Id k = 0; k < n; ++k)
  {
    const HistoryStep& s = history.steps[k];
    for (Id t : s.removed)
    {
      checkId(t);
      if (m.createdBy[t] == kUnset || m.destroyedBy[t] != -1)
      {
        std::ostringstream e;
        e << "multires: step " << k << " removes tet " << t << ", which is not alive";
        throw Error(e.str());
      }
      m.destroyedBy[t] = k;
    }
    for (Id t : s.created)
    {
      checkId(t);
      if (m.createdBy[t] != kUnset)
      {
        std::ostringstream e;
        e << "multires: step " << k << " creates tet " << t << ", which already existed";
        throw Error(e.str());
      }
      m.createdBy[t] = k;
    }
  }
  for (Id t = 0; t < nt; ++t)
  {
    if (m.createdBy[t] == kUnset)
    {
      throw Error("multires: history tet " + std::to_string(t) + " is never created");
    }
  }
  if (history.refinement)
  {
    m.stepAccuracy.assign(1, n > 0 ? std::max(history.steps[0].errorBefore, history.steps[0].warpingBefore) : 0.0);
  }
  else
  {
    m.stepAccuracy.assign(1, 0.0);
  }
  for (Id k = 0; k < n; ++k)
  {
    m.stepAccuracy.push_back(stepAccuracy(history.steps[k]));
  }
  // the monotone level accuracies: coarsest and finest
  double lo = m.stepAccuracy[0], hi = m.stepAccuracy[0];
  for (Id k = 1; k <= n; ++k)
  {
    lo = history.refinement ? std::min(lo, m.stepAccuracy[k]) : lo;
    hi = history.refinement ? hi : std::max(hi, m.stepAccuracy[k]);
  }
  m.coarsest = history.refinement ? m.stepAccuracy[0] : hi;
  m.finest = history.refinement ? lo : 0.0;
  m.born.resize(static_cast<std::size_t>(nt));
  m.dies.resize(static_cast<std::size_t>(nt));
  intervalsFromHistory(
    m.createdBy.data(), m.destroyedBy.data(), nt, m.stepAccuracy, history.refinement, m.born.data(), m.dies.data());
  return m;
}

void intervalsFromHistory(const Id* createdBy, const Id* destroyedBy, Id count, const std::vector<double>& stepAccuracy,
  bool refinement, double* born, double* dies)
{
  if (stepAccuracy.empty())
  {
    throw Error("multires: no step accuracies (a model needs at least the accuracy of its initial mesh)");
  }
  const Id n = static_cast<Id>(stepAccuracy.size()) - 1;
  // A[k + 1] = monotone accuracy after step k; A[0] = before step 0 (running
  // minimum for a refinement, running maximum for a decimation from 0).
  std::vector<double> A(static_cast<std::size_t>(n + 1));
  A[0] = refinement ? stepAccuracy[0] : 0.0;
  for (Id k = 0; k < n; ++k)
  {
    A[k + 1] = refinement ? std::min(A[k], stepAccuracy[k + 1]) : std::max(A[k], stepAccuracy[k + 1]);
  }
  auto after = [&](Id k) { return A[static_cast<std::size_t>(k + 1)]; }; // k >= -1
  for (Id t = 0; t < count; ++t)
  {
    const Id c = createdBy[t];
    const Id r = destroyedBy[t] < 0 ? n : destroyedBy[t];
    if (c < -1 || c >= n || r <= c || r > n)
    {
      std::ostringstream e;
      e << "multires: tet " << t << " created by step " << c << " and destroyed by step " << destroyedBy[t]
        << " (the model has " << n << " steps)";
      throw Error(e.str());
    }
    if (refinement)
    {
      born[t] = r == n ? 0.0 : after(r - 1);
      dies[t] = c < 0 ? kInf : after(c - 1);
    }
    else
    {
      born[t] = c < 0 ? 0.0 : after(c);
      dies[t] = r == n ? kInf : after(r);
    }
  }
}

History historyOfModel(const std::vector<std::array<Id, 4>>& tets, const Id* createdBy, const Id* destroyedBy,
  const std::vector<double>& stepAccuracy, bool refinement, double scalarRange, double diagonal)
{
  if (stepAccuracy.empty())
  {
    throw Error("multires: no step accuracies (a model needs at least the accuracy of its initial mesh)");
  }
  History h;
  const Id n = static_cast<Id>(stepAccuracy.size()) - 1;
  const Id nt = static_cast<Id>(tets.size());
  h.tets = tets;
  h.refinement = refinement;
  h.scalarRange = scalarRange;
  h.diagonal = diagonal;
  h.steps.resize(static_cast<std::size_t>(n));
  for (Id k = 0; k < n; ++k)
  {
    h.steps[k].errorBefore = stepAccuracy[k];
    h.steps[k].errorAfter = stepAccuracy[k + 1];
  }
  for (Id t = 0; t < nt; ++t)
  {
    const Id c = createdBy[t], r = destroyedBy[t];
    if (c < -1 || c >= n || r < -1 || r >= n || (r >= 0 && r <= c))
    {
      std::ostringstream e;
      e << "multires: tet " << t << " created by step " << c << " and destroyed by step " << r
        << " (the model has " << n << " steps)";
      throw Error(e.str());
    }
    if (c < 0)
    {
      h.initial.push_back(t);
    }
    else
    {
      h.steps[c].created.push_back(t);
    }
    if (r >= 0)
    {
      h.steps[r].removed.push_back(t);
    }
  }
  return h;
}

void LevelOfDetail::checkAccuracy(double mu)
{
  if (!(mu >= 0.0))
  {
    std::ostringstream e;
    e << "multires: accuracy " << mu << " out of range (must be >= 0)";
    throw Error(e.str());
  }
}

void LevelOfDetail::clear()
{
  this->Tree.clear();
  this->Count = 0;
  this->Breaks.clear();
  this->Counts.clear();
}

void LevelOfDetail::build(const HistoricalModel& model, const Monitor& m)
{
  this->build(model.born.data(), model.dies.data(), model.numberOfTets(), m);
}

void LevelOfDetail::build(const double* born, const double* dies, Id count, const Monitor& m)
{
  if (count < 0 || (count > 0 && (born == nullptr || dies == nullptr)))
  {
    throw Error("multires: bad interval arrays");
  }
  this->clear();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lo(static_cast<std::size_t>(count)), hi(static_cast<std::size_t>(count));
  std::vector<std::pair<double, int>> events;
  events.reserve(static_cast<std::size_t>(2 * count));
  for (Id i = 0; i < count; ++i)
  {
    if (born[i] < 0.0)
    {
      throw Error("multires: tet " + std::to_string(i) + " has a negative life interval");
    }
    if (born[i] < dies[i]) // false for NaN
    {
      lo[i] = born[i];
      // half-open [born, dies) as the closed [born, the double just below dies]
      hi[i] = std::nextafter(dies[i], -kInf);
      events.emplace_back(born[i], +1);
      if (dies[i] < kInf)
      {
        events.emplace_back(dies[i], -1);
      }
    }
    else
    {
      lo[i] = hi[i] = nan;
    }
  }
  m.checkAbort();
  this->Tree.build(lo.data(), hi.data(), count, m);
  this->Count = count;
  std::sort(events.begin(), events.end());
  Id alive = 0;
  for (std::size_t i = 0; i < events.size();)
  {
    const double x = events[i].first;
    for (; i < events.size() && events[i].first == x; ++i)
    {
      alive += events[i].second;
    }
    this->Breaks.push_back(x);
    this->Counts.push_back(alive);
  }
}

void LevelOfDetail::extract(double mu, std::vector<Id>& out) const
{
  checkAccuracy(mu);
  out.clear();
  this->Tree.visit(mu, [&out](const Id* ids, Id k) { out.insert(out.end(), ids, ids + k); });
}

Id LevelOfDetail::count(double mu) const
{
  checkAccuracy(mu);
  return this->Tree.count(mu);
}

double LevelOfDetail::finestWithin(Id maxTets) const
{
  for (std::size_t i = 0; i < this->Breaks.size(); ++i)
  {
    if (this->Counts[i] > 0 && this->Counts[i] <= maxTets)
    {
      return this->Breaks[i];
    }
  }
  std::ostringstream e;
  Id fewest = -1;
  for (Id c : this->Counts)
  {
    if (c > 0 && (fewest < 0 || c < fewest))
    {
      fewest = c;
    }
  }
  e << "multires: no level of detail has at most " << maxTets << " tets (the coarsest has " << fewest << ")";
  throw Error(e.str());
}

std::size_t LevelOfDetail::memoryBytes() const
{
  return this->Tree.memoryBytes() + this->Breaks.capacity() * sizeof(double) + this->Counts.capacity() * sizeof(Id);
}

} // namespace tetviz
