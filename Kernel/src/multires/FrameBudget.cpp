// TetViz kernel: the frame budget's cost model (tetviz/multires/FrameBudget.h).
#include "tetviz/multires/FrameBudget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tetviz
{

namespace
{
constexpr double kAlphaPrior = 1.0 / 3.0; // a ray crosses ~ t^(1/3) tets of a uniform level
constexpr double kAlphaLow = 0.2, kAlphaHigh = 1.0;
constexpr double kSpreadForAlpha = 1.5; // tets max / min of the window before alpha is fitted
} // namespace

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
  if (!(opts.maxGrowth >= 1) || !std::isfinite(opts.maxGrowth) || !(opts.maxSafety >= 1) ||
    !std::isfinite(opts.maxSafety))
    throw Error("frame budget: the growth and safety caps must be finite and >= 1");
  this->lastAlpha = kAlphaPrior;
  this->model.alpha = kAlphaPrior;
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

double FrameBudget::safety() const
{
  return this->model.safety;
}

bool FrameBudget::usesFragments() const
{
  return this->model.fragments;
}

double FrameBudget::costWith(double t, double f) const
{
  const Model& m = this->model;
  if (!m.fragments)
    return m.perTet * t;
  return m.conservative ? std::max(m.b1 * t, m.c1 * f) : m.perTet * t + m.perFragment * f;
}

double FrameBudget::cost(double t) const
{
  return this->costWith(t, this->model.k * std::pow(t, this->model.alpha));
}

double FrameBudget::predictedSeconds(Id tets, double estimate) const
{
  if (this->frames.empty() || !this->model.estimates || !(estimate >= 0))
    return this->predictedSeconds(tets);
  return this->model.safety * this->costWith(static_cast<double>(tets), this->model.ratio * estimate);
}

double FrameBudget::predictedSeconds(Id tets) const
{
  return this->frames.empty() ? 0.0 : this->model.safety * this->cost(static_cast<double>(tets));
}

void FrameBudget::fit()
{
  Model m;
  m.alpha = this->lastAlpha;
  m.perTet = this->secondsPerTet();
  bool fragments = !this->frames.empty();
  double seconds = 0;
  for (const Frame& f : this->frames)
  {
    fragments = fragments && f.fragments >= 0;
    seconds += f.seconds;
  }
  if (fragments && seconds > 0)
  {
    m.fragments = true;
    // F(t) = k t^alpha, in log-log space (a fragment count of 0 counts as 1)
    const double n = static_cast<double>(this->frames.size());
    double tmin = HUGE_VAL, tmax = 0, mx = 0, my = 0;
    for (const Frame& f : this->frames)
    {
      const double t = static_cast<double>(f.tets);
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
      mx += std::log(t) / n;
      my += std::log(std::max(f.fragments, 1.0)) / n;
    }
    if (tmax >= kSpreadForAlpha * tmin)
    {
      double sxy = 0, sxx = 0;
      for (const Frame& f : this->frames)
      {
        const double x = std::log(static_cast<double>(f.tets)) - mx;
        sxy += x * (std::log(std::max(f.fragments, 1.0)) - my);
        sxx += x * x;
      }
      m.alpha = std::min(std::max(sxy / sxx, kAlphaLow), kAlphaHigh);
      this->lastAlpha = m.alpha;
    }
    m.k = std::exp(my - m.alpha * mx);
    // s = b t + c F, least squares on the relative residuals (b t + c F) / s - 1
    double suu = 0, svv = 0, suv = 0, su = 0, sv = 0;
    for (const Frame& f : this->frames)
    {
      if (!(f.seconds > 0))
        continue;
      const double u = static_cast<double>(f.tets) / f.seconds, v = f.fragments / f.seconds;
      suu += u * u;
      svv += v * v;
      suv += u * v;
      su += u;
      sv += v;
    }
    const double det = suu * svv - suv * suv;
    bool ok = false;
    if (svv > 0 && det > 1e-6 * suu * svv)
    {
      const double b = (su * svv - sv * suv) / det, c = (sv * suu - su * suv) / det;
      if (b >= 0 && c >= 0)
      {
        m.perTet = b;
        m.perFragment = c;
        ok = true;
      }
    }
    if (!ok)
    {
      m.conservative = true;
      m.b1 = su / suu;
      m.c1 = svv > 0 ? sv / svv : 0.0;
    }
  }
  // r = measured / estimated fragments, the median of the window
  if (m.fragments)
  {
    std::vector<double> ratios;
    for (const Frame& f : this->frames)
      if (f.estimate > 0)
        ratios.push_back(f.fragments / f.estimate);
    m.estimates = !ratios.empty() && ratios.size() == this->frames.size();
    if (m.estimates)
    {
      std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
      m.ratio = ratios[ratios.size() / 2];
    }
  }
  this->model = m;
  // safety: the worst measured / predicted seconds over the window (the
  // prediction of each frame from its own estimate when there are estimates)
  double worst = 1.0;
  for (const Frame& f : this->frames)
  {
    const double t = static_cast<double>(f.tets);
    const double p = m.estimates ? this->costWith(t, m.ratio * f.estimate) : this->cost(t);
    if (f.seconds > 0 && p > 0)
      worst = std::max(worst, f.seconds / p);
  }
  this->model.safety = std::min(worst, this->opts.maxSafety);
}

template <class Cost>
Id FrameBudget::largestFitting(const Cost& cost) const
{
  if (this->frames.empty())
    return std::max(this->opts.initialTets, this->opts.minimumTets);
  Id most = 0;
  for (const Frame& f : this->frames)
    most = std::max(most, f.tets);
  if (!(cost(static_cast<double>(most)) > 0))
  {
    // Frames took no measurable time: allow ten times the largest one so far.
    return std::max<Id>(10 * most, this->opts.minimumTets);
  }
  const double target = this->opts.margin * this->opts.budgetSeconds;
  auto fits = [&](Id t) { return this->model.safety * cost(static_cast<double>(t)) <= target; };
  const double capD = std::min(this->opts.maxGrowth * static_cast<double>(most),
    static_cast<double>(std::numeric_limits<Id>::max() / 4));
  Id hi = std::max<Id>(static_cast<Id>(capD), this->opts.minimumTets);
  Id lo = this->opts.minimumTets;
  if (!fits(lo))
    return lo;
  if (fits(hi))
    return hi;
  while (hi - lo > 1) // fits(lo), !fits(hi): the cost is increasing in t
  {
    const Id mid = lo + (hi - lo) / 2;
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

Id FrameBudget::tetsForMovingFrame() const
{
  return this->largestFitting([this](double t) { return this->cost(t); });
}

Id FrameBudget::tetsForMovingFrame(Id anchorTets, double anchorEstimate) const
{
  if (!this->model.estimates || anchorTets < 1 || !(anchorEstimate >= 0) || !std::isfinite(anchorEstimate))
    return this->tetsForMovingFrame();
  const double f0 = this->model.ratio * anchorEstimate, t0 = static_cast<double>(anchorTets);
  const double alpha = this->model.alpha;
  return this->largestFitting(
    [this, f0, t0, alpha](double t) { return this->costWith(t, f0 * std::pow(t / t0, alpha)); });
}

void FrameBudget::record(Id tets, double seconds, double fragments, double estimate)
{
  if (tets <= 0 || !(seconds >= 0) || !std::isfinite(seconds))
    return;
  if (!std::isfinite(fragments))
    fragments = -1.0;
  if (!std::isfinite(estimate) || fragments < 0)
    estimate = -1.0;
  this->frames.push_back({ tets, seconds, fragments, estimate });
  while (static_cast<int>(this->frames.size()) > this->opts.window)
    this->frames.pop_front();
  ++this->recorded;
  this->fit();
}

void FrameBudget::reset()
{
  this->frames.clear();
  this->recorded = 0;
  this->lastAlpha = kAlphaPrior;
  this->model = Model{};
  this->model.alpha = kAlphaPrior;
}

} // namespace tetviz
