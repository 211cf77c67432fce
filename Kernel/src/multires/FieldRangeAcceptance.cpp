// TetViz kernel: the important scalars of a transfer function
// (tetviz/multires/FieldRangeAcceptance.h).
#include "tetviz/multires/FieldRangeAcceptance.h"

#include "tetviz/render/TransferFunction.h"
#include "tetviz/split/DiscontinuousTransferFunction.h"

#include <cmath>

namespace tetviz
{

void ScalarRangeSet::add(double lo, double hi)
{
  if (std::isnan(lo) || std::isnan(hi))
  {
    throw Error("field-range acceptance: an interval bound is NaN");
  }
  if (lo > hi)
  {
    std::swap(lo, hi);
  }
  auto it = std::lower_bound(this->I.begin(), this->I.end(), std::make_pair(lo, hi));
  it = this->I.insert(it, { lo, hi });
  // merge with the overlapping neighbours (closed intervals: touching ones merge)
  std::size_t i = static_cast<std::size_t>(it - this->I.begin());
  if (i > 0 && this->I[i - 1].second >= this->I[i].first)
  {
    this->I[i - 1].second = std::max(this->I[i - 1].second, this->I[i].second);
    this->I.erase(this->I.begin() + static_cast<std::ptrdiff_t>(i));
    --i;
  }
  while (i + 1 < this->I.size() && this->I[i].second >= this->I[i + 1].first)
  {
    this->I[i].second = std::max(this->I[i].second, this->I[i + 1].second);
    this->I.erase(this->I.begin() + static_cast<std::ptrdiff_t>(i + 1));
  }
}

namespace
{
/// The closure of {s in [from, to] : a(s) > thr} for the piecewise-linear
/// opacity of `tf` (clamped or 0 beyond its nodes), into `set`.
void addVisible(const TransferFunction& tf, double thr, double from, double to, ScalarRangeSet& set)
{
  const auto& o = tf.opacityNodes();
  if (o.empty())
  {
    throw Error("field-range acceptance: the transfer function has no opacity node");
  }
  auto clip = [&](double lo, double hi) {
    lo = std::max(lo, from);
    hi = std::min(hi, to);
    if (lo <= hi)
    {
      set.add(lo, hi);
    }
  };
  const bool clamp = tf.opacityClamping();
  if (clamp && o.front().a > thr)
  {
    clip(-HUGE_VAL, o.front().x);
  }
  if (clamp && o.back().a > thr)
  {
    clip(o.back().x, HUGE_VAL);
  }
  for (std::size_t i = 0; i < o.size(); ++i)
  {
    if (o[i].a > thr)
    {
      clip(o[i].x, o[i].x);
    }
    if (i + 1 == o.size())
    {
      break;
    }
    const double x0 = o[i].x, x1 = o[i + 1].x, a0 = o[i].a, a1 = o[i + 1].a;
    if (a0 > thr && a1 > thr)
    {
      clip(x0, x1);
    }
    else if (a0 > thr || a1 > thr)
    {
      // the crossing of thr, rounded outwards (a closure, never smaller)
      double xc = x0 + (thr - a0) / (a1 - a0) * (x1 - x0);
      xc = std::min(std::max(xc, x0), x1);
      if (a0 > thr)
      {
        clip(x0, std::min(x1, std::nextafter(xc, HUGE_VAL)));
      }
      else
      {
        clip(std::max(x0, std::nextafter(xc, -HUGE_VAL)), x1);
      }
    }
  }
}
} // namespace

ScalarRangeSet visibleRanges(const TransferFunction& tf, double opacityThreshold)
{
  if (!(opacityThreshold >= 0.0))
  {
    throw Error("field-range acceptance: the opacity threshold must be >= 0");
  }
  ScalarRangeSet set;
  addVisible(tf, opacityThreshold, -HUGE_VAL, HUGE_VAL, set);
  return set;
}

ScalarRangeSet visibleRanges(const DiscontinuousTransferFunction& dtf, double opacityThreshold)
{
  if (!dtf.compiled())
  {
    throw Error("field-range acceptance: the discontinuous transfer function is not compiled");
  }
  if (!(opacityThreshold >= 0.0))
  {
    throw Error("field-range acceptance: the opacity threshold must be >= 0");
  }
  ScalarRangeSet set;
  const std::vector<double>& x = dtf.values();
  const int k = static_cast<int>(x.size());
  for (int b = 0; b <= k; ++b)
  {
    addVisible(dtf.blockFunction(b), opacityThreshold, b == 0 ? -HUGE_VAL : x[b - 1], b == k ? HUGE_VAL : x[b], set);
  }
  for (const auto& d : dtf.discontinuities())
  {
    const bool jump = d.left.r != d.right.r || d.left.g != d.right.g || d.left.b != d.right.b || d.left.a != d.right.a;
    if (jump || d.point.a > 0.0)
    {
      set.add(d.x, d.x);
    }
  }
  return set;
}

} // namespace tetviz
