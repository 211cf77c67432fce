#include "tetviz/multires/FrameBudget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tetviz
{

FrameBudget::FrameBudget(const FrameBudgetOptions& options)
  : opts(options)
{
  if (!(opts.budgetSeconds > 0) || !std::isfinite(opts.budgetSeconds))
    throw Error("frame budget: the budget must be a positive number of seconds, got " +
      std::to_string(opts.budgetSeconds));
  if (opts.window < 1)
    throw Error("frame budget: the calibration window must be at least one frame");
  if (!(opts.margin > 0 && opts.margin <= 1))
    throw Error("frame budget: the margin must lie in (0, 1]");
  if (opts.initialTets < 1 || opts.minimumTets < 1)
    throw Error("frame budget: the initial and minimum tet counts must be at least 1");
}

double FrameBudget::secondsPerTet() const
{
  double s = 0, t = 0;
  for (const Frame& f : this->frames)
  {
    s += f.seconds;
    t += static_cast<double>(f.tets);
  }
  return t > 0 ? s / t : 0.0;
}

Id FrameBudget::tetsForMovingFrame() const
{
  if (this->frames.empty())
    return std::max(this->opts.initialTets, this->opts.minimumTets);
  const double spt = this->secondsPerTet();
  if (!(spt > 0))
  {
    // Frames took no measurable time: allow ten times the largest one so far.
    Id most = 0;
    for (const Frame& f : this->frames)
      most = std::max(most, f.tets);
    return std::max<Id>(10 * most, this->opts.minimumTets);
  }
  const double n = std::floor(this->opts.margin * this->opts.budgetSeconds / spt);
  const double cap = static_cast<double>(std::numeric_limits<Id>::max() / 2);
  return std::max<Id>(static_cast<Id>(std::min(n, cap)), this->opts.minimumTets);
}

void FrameBudget::record(Id tets, double seconds)
{
  if (tets <= 0 || !(seconds >= 0) || !std::isfinite(seconds))
    return;
  this->frames.push_back({ tets, seconds });
  while (static_cast<int>(this->frames.size()) > this->opts.window)
    this->frames.pop_front();
  ++this->recorded;
}

void FrameBudget::reset()
{
  this->frames.clear();
  this->recorded = 0;
}

} // namespace tetviz
