// Lifting (thesis 3.3.4), the start of the repair: the paraboloid, the
// paraboloid plus a small concave function of the point index, the given
// start heights, the index-space heights of the structured grid a mesh was
// split from and the smooth-basis heights (LiftingBasis.h), whichever
// leaves the fewest face rows violated. See PowerLifting.h, step 2.
#include "PowerLiftingInternal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace tetviz
{
namespace lifting
{

void chooseStart(const MeshView& mesh, const Prepared& P, const LiftingOptions& opt, double deadline,
  const Timer& total, std::vector<double>& dVar, LiftingStats& S, const Monitor& m)
{
  const std::vector<Prepared::Row>& rows = P.faceRows;
  const Id nFace = static_cast<Id>(rows.size());
  const double accept = opt.acceptMargin;
  const int nv = P.numberOfVariables();
  // The paraboloid, or the paraboloid plus a small concave function of the
  // point index, p_v = -(v/n)^2, which breaks cospherical ties the way a
  // pulling triangulation in index order does (the Kuhn split of a structured
  // grid in VTK's point order is one: the mixed second differences of p are
  // negative along increasing index). The factor that leaves the fewest rows
  // below `accept` is kept.
  Timer t;
  auto countBelow = [&](const std::vector<double>& d) {
    return tbb::parallel_reduce(
      tbb::blocked_range<Id>(0, nFace, 4096), Id(0),
      [&](const tbb::blocked_range<Id>& r, Id acc) {
        for (Id i = r.begin(); i != r.end(); ++i)
          acc += rowValue(rows[i], d) < accept ? 1 : 0;
        return acc;
      },
      std::plus<Id>());
  };
  Id best = countBelow(dVar);
  double bestEta = 0.0;
  if (opt.indexPerturbation && best > 0)
  {
    std::vector<double> pIdx(static_cast<size_t>(nv)), d(static_cast<size_t>(nv));
    const double n = static_cast<double>(std::max<Id>(1, S.points));
    for (int j = 0; j < nv; ++j)
    {
      const double v = static_cast<double>(P.varPoint[j]) / n;
      pIdx[j] = -v * v;
    }
    for (double eta = 1e-2; eta > 1e-13; eta *= 0.1)
    {
      for (int j = 0; j < nv; ++j)
        d[j] = eta * pIdx[j];
      const Id c = countBelow(d);
      if (c < best)
      {
        best = c;
        bestEta = eta;
      }
    }
    for (int j = 0; j < nv; ++j)
      dVar[j] = bestEta * pIdx[j];
  }
  S.startPerturbation = bestEta;
  // h = |x'|^2 + beta * hint: beta from the ratio of the typical row
  // values of the paraboloid and of the hint (90th percentiles: on a Kuhn
  // split of a regular grid most paraboloid rows are ties, about 0), over
  // 13 decades around it; and the hint alone (h = beta * hint, the
  // paraboloid subtracted), the limit of large beta. Returns the fewest
  // rows below `accept` and the corrections d in `bestD`.
  auto scanHint = [&](const std::vector<double>& hintPoint, std::vector<double>& bestD, double& bestBeta) {
    std::vector<double> hint(static_cast<size_t>(nv)), d(static_cast<size_t>(nv));
    for (int j = 0; j < nv; ++j)
      hint[j] = hintPoint[static_cast<size_t>(P.varPoint[j])];
    const Id sampleStep = std::max<Id>(1, nFace / 4096);
    std::vector<double> par, hv;
    for (Id i = 0; i < nFace; i += sampleStep)
    {
      const Prepared::Row& r = rows[i];
      double v = 0;
      for (int k = 0; k < 5; ++k)
        v += r.c[k] * (hint[r.v[k]] - hint[r.v[0]]);
      par.push_back(std::fabs(r.par));
      hv.push_back(std::fabs(v));
    }
    double ratio = 1.0;
    if (!par.empty())
    {
      const size_t q = (9 * par.size()) / 10;
      std::nth_element(par.begin(), par.begin() + q, par.end());
      std::nth_element(hv.begin(), hv.begin() + q, hv.end());
      if (hv[q] > 0 && par[q] > 0)
        ratio = par[q] / hv[q];
    }
    Id bestHint = std::numeric_limits<Id>::max();
    bestBeta = 0;
    for (int e = -6; e <= 7; ++e)
    {
      const double beta = ratio * std::pow(10.0, std::min(e, 6));
      for (int j = 0; j < nv; ++j)
      {
        d[j] = beta * hint[j];
        if (e == 7) // the hint alone
        {
          const Vec3 x = P.x(P.varPoint[j]);
          d[j] -= dot(x, x);
        }
      }
      const Id c = countBelow(d);
      if (c < bestHint)
      {
        bestHint = c;
        bestBeta = beta;
        bestD = d;
      }
    }
    return bestHint;
  };
  auto tryHint = [&](const std::vector<double>& hintPoint, int source, Id& violations) {
    double beta = 0;
    std::vector<double> d;
    violations = scanHint(hintPoint, d, beta);
    if (violations < best)
    {
      best = violations;
      S.startPerturbation = 0;
      S.startHeightsFactor = beta;
      S.startSource = source;
      dVar = std::move(d);
    }
  };
  if (!opt.startHeights.empty() && best > 0)
    tryHint(opt.startHeights, 1, S.startHeightsViolations);
  if (opt.grid.valid() && best > 0)
  {
    const std::vector<double> H = structuredLiftingHeights(opt.grid.dims, opt.grid.split);
    std::vector<double> h(static_cast<size_t>(S.points));
    const std::vector<int>& g = opt.grid.gridIndex;
    for (Id p = 0; p < S.points; ++p)
      h[p] = g.empty() ? H[p]
                       : H[static_cast<size_t>(g[3 * p] + opt.grid.dims[0] * (g[3 * p + 1] + opt.grid.dims[1] * g[3 * p + 2]))];
    tryHint(h, 2, S.gridHeightsViolations);
  }
  if (opt.grid.valid() && opt.smoothBasisStart && best > 0)
  {
    Timer tb;
    m.report(0.06, "lifting: smooth-basis start");
    BasisLiftingOptions bo = opt.basis;
    if (deadline > 0)
    {
      const double left = std::max(1e-3, deadline - total.seconds());
      bo.timeLimit = bo.timeLimit > 0 ? std::min(bo.timeLimit, left) : left;
    }
    const std::vector<double> h = smoothBasisLiftingHeights(mesh, opt.grid, bo, &S.basis, m);
    if (!h.empty())
      tryHint(h, 3, S.basisViolations);
    S.secondsBasis = tb.seconds();
    m.message(LogLevel::Info, "smooth-basis start: " + S.basis.message + "; " + std::to_string(S.basisViolations) +
      " rows violated, " + std::to_string(S.secondsBasis) + " s");
  }
  S.startViolations = best;
  S.secondsCheck += t.seconds() - S.secondsBasis;
}

} // namespace lifting
} // namespace tetviz
