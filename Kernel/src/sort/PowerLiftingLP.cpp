// Lifting (thesis 3.3.4), the LP: when the relaxation stalls, constraint
// generation with Clp on the rows still violated (an L1-minimal correction of
// the heights, rows added when violated); a restricted LP that is infeasible
// proves the full one infeasible, once its Farkas ray checks numerically
// (and then exactly: PowerLifting.cpp confirms it with confirmFarkas).
// See PowerLifting.h, step 4.
#include "PowerLiftingInternal.h"

#include <ClpSimplex.hpp>
#include <CoinHelperFunctions.hpp>

#include <algorithm>
#include <cmath>

namespace tetviz
{
namespace lifting
{
namespace
{
/// min sum (u + v) s.t. rows: sum_k c_k sigma_k (u - v)_k >= rhs, u, v >= 0;
/// the correction of variable j is sigma_j (u_j - v_j). sigma_j = 1 / (the
/// largest coefficient of j in any face row): corrections are measured in
/// the local scale (rows of tiny cells have coefficients ~ 1/L^2), which keeps
/// the LP well scaled when cell sizes vary by orders of magnitude.
struct LP
{
  ClpSimplex model;
  int nv = 0;
  std::vector<double> sigma;
  std::vector<double> rowScale; // f of each row added (the LP's row = f * (c .* sigma))
  Id iterations = 0;

  LP(const std::vector<double>& columnScale, int logLevel)
    : nv(static_cast<int>(columnScale.size()))
    , sigma(columnScale)
  {
    model.setLogLevel(logLevel);
    std::vector<double> lo(static_cast<size_t>(2 * nv), 0.0), up(static_cast<size_t>(2 * nv), COIN_DBL_MAX),
      obj(static_cast<size_t>(2 * nv), 1.0);
    std::vector<CoinBigIndex> starts(static_cast<size_t>(2 * nv + 1), 0);
    model.loadProblem(2 * nv, 0, starts.data(), nullptr, nullptr, lo.data(), up.data(), obj.data(), nullptr, nullptr);
    model.setOptimizationDirection(1.0);
  }

  /// Adds rows sum c_k d_k >= rhs (d the correction), each scaled to a largest entry of 1.
  void addRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& rhs)
  {
    std::vector<double> up(rhs.size(), COIN_DBL_MAX);
    addRows(rows, rhs, up);
  }
  /// Adds rows lo <= sum c_k d_k <= up.
  void addRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& rhs, const std::vector<double>& rup)
  {
    const int n = static_cast<int>(rows.size());
    if (n == 0)
      return;
    std::vector<CoinBigIndex> starts(static_cast<size_t>(n + 1));
    std::vector<int> cols;
    std::vector<double> el;
    cols.reserve(static_cast<size_t>(10 * n));
    el.reserve(static_cast<size_t>(10 * n));
    std::vector<double> lo(static_cast<size_t>(n)), up(static_cast<size_t>(n), COIN_DBL_MAX);
    for (int i = 0; i < n; ++i)
    {
      starts[i] = static_cast<CoinBigIndex>(cols.size());
      int vs[5];
      double cs[5];
      const int k = rows[i].merged(vs, cs);
      double mx = 0.0;
      for (int q = 0; q < k; ++q)
      {
        cs[q] *= sigma[vs[q]];
        mx = std::max(mx, std::fabs(cs[q]));
      }
      const double f = mx > 0 ? 1.0 / mx : 1.0;
      for (int q = 0; q < k; ++q)
      {
        if (cs[q] == 0.0)
          continue;
        cols.push_back(vs[q]);
        el.push_back(f * cs[q]);
        cols.push_back(vs[q] + nv);
        el.push_back(-f * cs[q]);
      }
      rowScale.push_back(f);
      lo[i] = f * rhs[i];
      up[i] = rup[i] >= COIN_DBL_MAX ? COIN_DBL_MAX : f * rup[i];
    }
    starts[n] = static_cast<CoinBigIndex>(cols.size());
    model.addRows(n, lo.data(), up.data(), starts.data(), cols.data(), el.data());
  }

  /// 0 optimal, 1 infeasible, other: Clp's status (stopped).
  int solve(double secondsLeft)
  {
    if (secondsLeft > 0)
      model.setMaximumSeconds(secondsLeft);
    model.initialSolve();
    iterations += model.numberIterations();
    int status = model.status();
    if (status == 0 && model.numberPrimalInfeasibilities() > 0)
    {
      model.primal(1);
      iterations += model.numberIterations();
      status = model.status();
    }
    return status;
  }

  /// The correction (in height units) of every variable.
  void correction(std::vector<double>& d) const
  {
    const double* x = model.getColSolution();
    d.resize(static_cast<size_t>(nv));
    for (int j = 0; j < nv; ++j)
      d[j] = sigma[j] * (x[j] - x[j + nv]);
  }
};

/// Checks Clp's infeasibility ray y of rows lo <= A x (x >= 0 here): a
/// certificate needs y >= 0, y^T A <= 0 and y^T lo > 0. Returns the relative
/// residual max(y^T A)_+ / (|y| |A|) when y^T lo > 0, else -1; `yOut`
/// (optional) receives the ray with the sign taken.
double checkFarkas(ClpSimplex& model, std::vector<double>* yOut = nullptr)
{
  double* ray = model.infeasibilityRay();
  if (!ray)
    return -1;
  const int nr = model.numberRows(), nc = model.numberColumns();
  const CoinPackedMatrix* A = model.matrix();
  const double* lo = model.rowLower();
  double best = -1;
  for (int sign = -1; sign <= 1; sign += 2)
  {
    std::vector<double> y(static_cast<size_t>(nr));
    double yn = 0, gap = 0, neg = 0;
    for (int i = 0; i < nr; ++i)
    {
      y[i] = sign * ray[i];
      neg = std::max(neg, -y[i]);
      if (y[i] < 0)
        y[i] = 0;
      yn = std::max(yn, y[i]);
      gap += y[i] * lo[i];
    }
    if (!(yn > 0) || !(gap > 0))
      continue;
    double worst = 0, amax = 0;
    for (int j = 0; j < nc; ++j)
    {
      double s = 0;
      for (CoinBigIndex k = A->getVectorStarts()[j]; k < A->getVectorStarts()[j] + A->getVectorLengths()[j]; ++k)
      {
        s += y[A->getIndices()[k]] * A->getElements()[k];
        amax = std::max(amax, std::fabs(A->getElements()[k]));
      }
      worst = std::max(worst, s);
    }
    const double res = std::max(worst, neg) / (yn * std::max(amax, 1e-300));
    // The certificate must also beat the residual: y^T lo relative to |y|.
    if (gap / yn > 10 * res && (best < 0 || res < best))
    {
      best = res;
      if (yOut)
        *yOut = y;
    }
  }
  delete[] ray;
  return best;
}
} // namespace

/// Finds d = base + correction with every row >= accept, by constraint
/// generation: rows below `accept` enter an L1-minimal-correction LP with the
/// margin; the solution is re-checked against all rows and the violated ones
/// added, until none is. A fresh Clp model each round, solved by
/// initialSolve (presolve + dual simplex), which behaved where dual() from a
/// warm start claimed false infeasibilities on these (badly conditioned)
/// rows. An infeasible restricted LP proves the whole system infeasible; its
/// Farkas ray is checked numerically before it is believed.
CGResult constraintGeneration(const std::vector<Prepared::Row>& allRows, const std::vector<double>& base, double margin,
  double accept, int maxRounds, double deadline, const Timer& clock, int logLevel, const Monitor& m)
{
  const int nv = static_cast<int>(base.size());
  const Id nr = static_cast<Id>(allRows.size());
  CGResult R;
  R.d = base;
  Timer t;
  std::vector<unsigned char> inLP(static_cast<size_t>(nr), 0);
  std::vector<double> colScale(static_cast<size_t>(nv), 0.0);
  for (const auto& r : allRows)
    for (int k = 0; k < 5; ++k)
      colScale[r.v[k]] = std::max(colScale[r.v[k]], std::fabs(r.c[k]));
  for (double& c : colScale)
    c = c > 0 && std::isfinite(c) ? 1.0 / c : 1.0;
  std::vector<Prepared::Row> lpRows;
  std::vector<Id> lpIds; // allRows index of each LP row
  std::vector<double> lo;
  std::vector<Id> todo = violatedRows(allRows, base, accept, &inLP);
  std::vector<double> delta;
  for (;;)
  {
    m.checkAbort();
    if (todo.empty())
    {
      R.status = 0;
      break;
    }
    if (R.rounds >= maxRounds)
    {
      R.why = "stopped after " + std::to_string(R.rounds) + " LP rounds";
      break;
    }
    double left = 0;
    if (deadline > 0)
    {
      left = deadline - clock.seconds();
      if (left <= 0)
      {
        R.why = "time limit reached";
        break;
      }
    }
    for (Id i : todo)
    {
      inLP[i] = 1;
      lpRows.push_back(allRows[i]);
      lpIds.push_back(i);
      lo.push_back(margin - rowValue(allRows[i], base));
    }
    R.rows = static_cast<Id>(lpRows.size());
    LP lp(colScale, logLevel);
    lp.addRows(lpRows, lo);
    const int status = lp.solve(left);
    R.iterations += lp.iterations;
    ++R.rounds;
    if (logLevel > 0)
      m.info("lifting LP round " + std::to_string(R.rounds) + ": " + std::to_string(R.rows) + " rows, status " +
        std::to_string(status) + ", " + std::to_string(R.iterations) + " iterations, " + std::to_string(clock.seconds()) + " s");
    if (status == 1)
    {
      std::vector<double> ray;
      R.farkasResidual = checkFarkas(lp.model, &ray);
      if (R.farkasResidual < 0)
      {
        // Presolve can detect infeasibility without leaving a ray: solve
        // again without it (dual, then primal simplex) to get one.
        for (int pass = 0; pass < 2 && R.farkasResidual < 0; ++pass)
        {
          if (pass == 0)
            lp.model.dual(0);
          else
            lp.model.primal(0);
          R.iterations += lp.model.numberIterations();
          if (lp.model.status() == 1)
            R.farkasResidual = checkFarkas(lp.model, &ray);
        }
      }
      if (R.farkasResidual >= 0 && R.farkasResidual < 1e-6)
      {
        R.status = 1;
        R.why = " (Farkas ray residual " + std::to_string(R.farkasResidual) + ")";
        // The multipliers on the rows as given, scaled to unit length: the
        // LP's row i is f_i (c_i .* sigma), so y_i f_i on c_i (the column
        // scale cancels in y^T A = 0), times |c_i| on the unit row.
        for (size_t i = 0; i < ray.size() && i < lpIds.size(); ++i)
        {
          R.rayRows.push_back(lpIds[i]);
          R.rayUnit.push_back(std::max(ray[i], 0.0) * lp.rowScale[i] * std::sqrt(lpRows[i].norm2()));
        }
      }
      else
      {
        R.why = "LP claims infeasibility but its Farkas ray does not check";
      }
      break;
    }
    if (status != 0)
    {
      R.why = "LP stopped (Clp status " + std::to_string(status) + ")";
      break;
    }
    lp.correction(delta);
    for (int j = 0; j < nv; ++j)
      R.d[j] = base[j] + delta[j];
    todo = violatedRows(allRows, R.d, accept, &inLP);
  }
  R.seconds = t.seconds();
  return R;
}

} // namespace lifting
} // namespace tetviz
