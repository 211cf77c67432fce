// Lifting (thesis 3.3.4), the local repair: relaxation for linear
// inequalities (Agmon, Motzkin and Schoenberg) over the face rows, and the
// parallel scan of the violated rows it and the LP use. See PowerLifting.h,
// step 3.
#include "PowerLiftingInternal.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace tetviz
{
namespace lifting
{

std::vector<Id> violatedRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& d, double threshold,
  const std::vector<unsigned char>* inLP)
{
  const Id n = static_cast<Id>(rows.size());
  const Id chunk = 16384;
  const Id nc = (n + chunk - 1) / chunk;
  std::vector<std::vector<Id>> parts(static_cast<size_t>(nc));
  tbb::parallel_for(Id(0), nc, [&](Id c) {
    std::vector<Id>& out = parts[c];
    const Id e = std::min(n, (c + 1) * chunk);
    for (Id i = c * chunk; i < e; ++i)
    {
      if (inLP && (*inLP)[i])
        continue;
      if (!(rowValue(rows[i], d) >= threshold)) // NaN counts as violated
        out.push_back(i);
    }
  });
  size_t total = 0;
  for (const auto& p : parts)
    total += p.size();
  std::vector<Id> out;
  out.reserve(total);
  for (const auto& p : parts)
    out.insert(out.end(), p.begin(), p.end());
  return out;
}

RelaxResult relaxSweeps(const std::vector<Prepared::Row>& rows, std::vector<double>& d, double target, double accept,
  double omega, double deadline, Id maxSweeps, bool stallDetection, const Timer& clock, const Monitor& m)
{
  RelaxResult R;
  Timer t;
  const Id nr = static_cast<Id>(rows.size());
  std::vector<double> inv(static_cast<size_t>(nr), 0.0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const double q = rows[i].norm2();
      inv[i] = q > 0 ? omega / q : 0.0;
    }
  });
  // Stall test at sweeps c = 8000, 16000, ...: the fewest violated rows seen
  // in [c/2, c) must be below 98% of the fewest in [c/4, c/2). (The count
  // often rises first, while corrections spread, then falls.)
  Id checkpoint = 8000;
  Id minPrev = std::numeric_limits<Id>::max(), minCur = std::numeric_limits<Id>::max();
  for (;;)
  {
    Timer tscan;
    std::vector<Id> bad = violatedRows(rows, d, accept, nullptr);
    R.scanSeconds += tscan.seconds();
    R.remaining = static_cast<Id>(bad.size());
    if (bad.empty())
    {
      R.converged = true;
      break;
    }
    if (R.sweeps >= checkpoint / 4 && R.sweeps < checkpoint / 2)
      minPrev = std::min(minPrev, R.remaining);
    else if (R.sweeps >= checkpoint / 2)
      minCur = std::min(minCur, R.remaining);
    if (R.sweeps == checkpoint)
    {
      if (stallDetection && static_cast<double>(minCur) >= 0.98 * static_cast<double>(minPrev))
      {
        R.stalled = true;
        break;
      }
      checkpoint *= 2;
      minPrev = minCur; // approximately the window [c/4, c/2) of the next checkpoint
      minCur = std::numeric_limits<Id>::max();
    }
    if ((maxSweeps > 0 && R.sweeps >= maxSweeps) || (deadline > 0 && clock.seconds() > deadline))
      break;
    if ((R.sweeps & 63) == 0)
    {
      m.checkAbort();
      m.message(LogLevel::Debug, "relaxation sweep " + std::to_string(R.sweeps) + ": " + std::to_string(bad.size()) + " rows violated");
    }
    // Two passes over the violated rows per scan of all rows (the scan is the
    // expensive part; a row fixed in the first pass is skipped in the second).
    for (int pass = 0; pass < 2; ++pass)
      for (const Id i : bad)
      {
        const Prepared::Row& r = rows[i];
        const double v = rowValue(r, d);
        if (v >= accept)
          continue;
        const double step = (target - v) * inv[i];
        for (int k = 0; k < 5; ++k)
          d[r.v[k]] += step * r.c[k];
        ++R.projections;
      }
    ++R.sweeps;
  }
  R.seconds = t.seconds();
  return R;
}

} // namespace lifting
} // namespace tetviz
