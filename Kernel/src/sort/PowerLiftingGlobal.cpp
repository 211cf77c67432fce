// Lifting (thesis 3.3.4), the whole LP at once (issue 15 part 3): every face
// row in one Clp model, no relaxation first. See PowerLifting.h, step 2a.
//
// The primal is "max t s.t. C h >= t (every face row as normalised in
// Prepared), -H <= h_j - |x_j|^2 <= H": bounded and always feasible (h = 0
// gives t = 0), so t* > 0 iff a lifting exists (t* is then its margin within
// the box), and t* = 0 iff none exists. Clp is given its dual,
//     min H sum (p_j + q_j) + par^T y  s.t.  C^T y - p + q = 0,  sum y = 1,  y, p, q >= 0
// which has one row per height (about 41K for Blunt Fin) and one column per
// face row (443K): the normal equations of the barrier are then of the size
// of the heights, not of the rows. With the box written around the
// paraboloid, h = |x|^2 + d with |d_j| <= H, the dual's rows are
// C^T y - p + q = 0 and its objective H sum (p + q) + sum_i y_i par_i (par:
// the paraboloid's row values); H > 3 (|x'|^2 <= 3) keeps h = 0 in the box.
//  - Lifting: the heights are minus the duals of the height rows (checked
//    both ways against the rows), then the usual repair and exact check.
//  - No lifting (t* <= 0): the y of the optimum are Gordan multipliers
//    (y >= 0, y^T C = 0 when p = q = 0); they go to the exact confirmation
//    (confirmFarkas) like the ray of the constraint-generation LP.
#include "PowerLiftingInternal.h"

#include <ClpEventHandler.hpp>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>

#include <algorithm>
#include <cmath>

namespace tetviz
{
namespace lifting
{
namespace
{
/// Stops Clp's simplex at the end of an iteration when the monitor asks to
/// abort (the barrier does not call it; the abort is checked after it).
class AbortHandler : public ClpEventHandler
{
public:
  AbortHandler(const Monitor& m)
    : mon(&m)
  {
  }
  AbortHandler(const AbortHandler& o) = default;
  ClpEventHandler* clone() const override { return new AbortHandler(*this); }
  int event(Event e) override
  {
    if (e == endOfIteration && mon->abort && mon->abort())
      return 5; // stopped
    return -1;
  }

private:
  const Monitor* mon;
};
} // namespace

GlobalLPResult globalLP(const Prepared& P, int method, double box, double deadline, const Timer& clock, int logLevel,
  const Monitor& m)
{
  GlobalLPResult R;
  Timer t;
  const std::vector<Prepared::Row>& rows = P.faceRows;
  const int nv = P.numberOfVariables();
  const Id nr = static_cast<Id>(rows.size());
  const int nRows = nv + 1; // one per height, the normalisation
  // Columns: y_i (one per face row), then p_j, q_j.
  const Id nCols = nr + 2 * static_cast<Id>(nv);
  std::vector<CoinBigIndex> starts(static_cast<size_t>(nCols + 1), 0);
  std::vector<int> idx;
  std::vector<double> el;
  idx.reserve(static_cast<size_t>(6 * nr + 2 * nv));
  el.reserve(idx.capacity());
  std::vector<double> obj(static_cast<size_t>(nCols), 0.0), clo(static_cast<size_t>(nCols), 0.0),
    cup(static_cast<size_t>(nCols), COIN_DBL_MAX);
  for (Id i = 0; i < nr; ++i)
  {
    starts[i] = static_cast<CoinBigIndex>(idx.size());
    const Prepared::Row& r = rows[i];
    int vs[5];
    double cs[5];
    const int k = r.merged(vs, cs);
    // column entries sorted by row index
    for (int a = 1; a < k; ++a)
      for (int b = a; b > 0 && vs[b - 1] > vs[b]; --b)
      {
        std::swap(vs[b - 1], vs[b]);
        std::swap(cs[b - 1], cs[b]);
      }
    for (int q = 0; q < k; ++q)
      if (cs[q] != 0.0)
      {
        idx.push_back(vs[q]);
        el.push_back(cs[q]);
      }
    idx.push_back(nv);
    el.push_back(1.0);
    obj[i] = r.par;
  }
  for (int pass = 0; pass < 2; ++pass) // p, then q
    for (int j = 0; j < nv; ++j)
    {
      const Id c = nr + pass * nv + j;
      starts[c] = static_cast<CoinBigIndex>(idx.size());
      idx.push_back(j);
      el.push_back(pass == 0 ? -1.0 : 1.0);
      obj[c] = box;
    }
  starts[nCols] = static_cast<CoinBigIndex>(idx.size());
  std::vector<double> rlo(static_cast<size_t>(nRows), 0.0), rup(static_cast<size_t>(nRows), 0.0);
  rlo[nv] = rup[nv] = 1.0;
  m.checkAbort();

  ClpSimplex model;
  model.setLogLevel(logLevel);
  model.loadProblem(static_cast<int>(nCols), nRows, starts.data(), idx.data(), el.data(), clo.data(), cup.data(),
    obj.data(), rlo.data(), rup.data());
  model.setOptimizationDirection(1.0);
  if (deadline > 0)
  {
    const double left = deadline - clock.seconds();
    if (left <= 0)
    {
      R.why = "time limit reached before the global LP";
      R.seconds = t.seconds();
      return R;
    }
    model.setMaximumSeconds(left);
  }
  AbortHandler handler(m);
  model.passInEventHandler(&handler);
  R.setupSeconds = t.seconds();
  ClpSolve so;
  switch (method)
  {
    case 1:
      so.setSolveType(ClpSolve::useBarrier);
      break;
    case 2:
      so.setSolveType(ClpSolve::useBarrierNoCross);
      break;
    case 3:
      so.setSolveType(ClpSolve::useDual);
      break;
    case 4:
      so.setSolveType(ClpSolve::usePrimal);
      break;
    default:
      so.setSolveType(ClpSolve::automatic);
      break;
  }
  model.initialSolve(so);
  m.checkAbort();
  R.iterations = model.numberIterations();
  R.clpStatus = model.status();
  R.seconds = t.seconds();
  if (R.clpStatus != 0)
  {
    R.why = "Clp status " + std::to_string(R.clpStatus) + " (" + std::to_string(model.secondaryStatus()) + ")";
    return R;
  }
  R.objective = model.objectiveValue();
  // The heights from the duals of the height rows: h = |x|^2 + d, d = -/+ pi.
  const double* pi = model.getRowPrice();
  const double* yv = model.getColSolution();
  std::vector<double> dm(static_cast<size_t>(nv)), dp(static_cast<size_t>(nv));
  for (int j = 0; j < nv; ++j)
  {
    dm[j] = -pi[j];
    dp[j] = pi[j];
  }
  const Id badM = static_cast<Id>(violatedRows(rows, dm, 0.0, nullptr).size());
  const Id badP = static_cast<Id>(violatedRows(rows, dp, 0.0, nullptr).size());
  R.d = badM <= badP ? dm : dp;
  R.violated = std::min(badM, badP);
  R.margin = R.objective;
  double pq = 0;
  for (Id j = nr; j < nCols; ++j)
    pq += yv[j];
  R.y.assign(yv, yv + nr);
  R.pqSum = pq;
  // t* is the margin of the best lifting in the box (O(1) on well-shaped
  // meshes); a value this small is taken for 0, and the exact checks decide.
  R.status = R.objective > 1e-9 ? 0 : 1;
  return R;
}

} // namespace lifting
} // namespace tetviz
