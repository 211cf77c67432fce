// Lifting (thesis 3.3.4), local proofs of non-projectivity: when the
// relaxation leaves rows violated, small patches around them (the face rows
// among the tets within k face rings of a violated face, k = 1, 2, ...) are
// tested alone. The patch's heights are free, so a lifting of the whole mesh
// would lift the patch: a patch without one proves the whole mesh not
// projective. See PowerLifting.h, step 4a.
//
// A patch has no lifting iff (Gordan's theorem; the rows "lifted e strictly
// above the plane of lifted s" are homogeneous in the heights, so no margin
// or scale enters) there are multipliers y >= 0, y != 0 with y^T A = 0. Clp
// finds such a y (a basic solution of y^T A = 0, sum y = 1, y >= 0, on the
// rows scaled to unit length); it is then made exact: the rows of its support
// are rebuilt in exact rational arithmetic (CGAL's Exact_rational) on the
// mesh's own coordinates, each a positive multiple of the double row (the
// lifted orientation determinant: coefficient |D| for e and -sign(D) D_k for
// vertex k of s, D the orientation determinant of s, D_k with e in place of
// vertex k), the null space of the support's columns is computed exactly,
// and the exact null vector closest to Clp's y (Clp's values on the free
// columns) must be strictly positive and annihilate every exact row (checked
// by multiplying out). When it is not (Clp's double rows see points that are
// coplanar up to rounding as coplanar, and its support may rest on that), a
// small patch (PatchOptions::maxExactRows) is solved again exactly by CGAL's
// QP solver (solve_linear_program on Exact_rational) and its solution
// multiplied out the same way. Only such an exact certificate is trusted.
// The same check confirms the infeasibility ray of the global LP
// (confirmFarkas): its support on the face rows is made exact the same way.
#include "PowerLiftingInternal.h"

#include <CGAL/Exact_rational.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace tetviz
{
namespace lifting
{
namespace
{
using Q = CGAL::Exact_rational;

Q det3(const Q m[3][3])
{
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
    m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/// Orientation determinant det[b - a, c - a, d - a] of four points, exact.
Q orient4(const Vec3 p[4])
{
  Q m[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[r][c] = Q(p[r + 1][c]) - Q(p[0][c]);
  return det3(m);
}

/// Exact face row i, a positive multiple of P.faceRows[i]: (variable, coefficient) pairs.
bool exactRow(const MeshView& mesh, const Prepared& P, Id i, std::vector<std::pair<int, Q>>& out, Q& absD)
{
  const Id s = P.faceOf[i].first;
  const Id* sv = mesh.tets[s];
  const Prepared::Row& row = P.faceRows[i];
  const Id e = P.varPoint[row.v[0]];
  Vec3 p[4];
  for (int k = 0; k < 4; ++k)
    p[k] = mesh.points[P.rep[sv[k]]];
  const Q D = orient4(p);
  if (CGAL::sign(D) == CGAL::ZERO)
    return false;
  const bool pos = CGAL::sign(D) == CGAL::POSITIVE;
  absD = pos ? D : -D;
  out.clear();
  out.emplace_back(row.v[0], absD);
  for (int k = 0; k < 4; ++k)
  {
    Vec3 q[4] = { p[0], p[1], p[2], p[3] };
    q[k] = mesh.points[e];
    const Q Dk = orient4(q);
    out.emplace_back(P.var[sv[k]], pos ? Q(-Dk) : Dk);
  }
  return true;
}

/// Exact check of Clp's multipliers y (on rows `S`, numbering of the LP):
/// see the top of the file. Fills `z` (doubles of the exact multipliers).
bool exactCertificate(const MeshView& mesh, const Prepared& P, const std::vector<Id>& S, const std::vector<double>& yApprox,
  std::vector<double>& zOut)
{
  const size_t n = S.size();
  std::vector<std::vector<std::pair<int, Q>>> rowsQ(n);
  std::vector<double> guess(n);
  std::unordered_map<int, int> local;
  for (size_t i = 0; i < n; ++i)
  {
    Q absD;
    if (!exactRow(mesh, P, S[i], rowsQ[i], absD))
      return false;
    for (const auto& vc : rowsQ[i])
      local.emplace(vc.first, static_cast<int>(local.size()));
    // Clp's multiplier is on the unit-length double row; the exact row is
    // that row times |c| |D| / c_e (c_e = 1 / norm of the row).
    const Prepared::Row& r = P.faceRows[S[i]];
    const double len = std::sqrt(r.norm2());
    guess[i] = yApprox[i] * r.c[0] / (len * CGAL::to_double(absD));
    if (!(guess[i] > 0) || !std::isfinite(guess[i]))
      return false;
  }
  // M: one row per variable, one column per certificate row; reduced row echelon form.
  const size_t m = local.size();
  std::vector<std::vector<Q>> M(m, std::vector<Q>(n, Q(0)));
  for (size_t i = 0; i < n; ++i)
    for (const auto& vc : rowsQ[i])
      M[static_cast<size_t>(local[vc.first])][i] += vc.second;
  std::vector<int> pivotRowOfCol(n, -1);
  size_t r = 0;
  for (size_t c = 0; c < n && r < m; ++c)
  {
    size_t p = r;
    while (p < m && CGAL::sign(M[p][c]) == CGAL::ZERO)
      ++p;
    if (p == m)
      continue;
    std::swap(M[p], M[r]);
    const Q inv = Q(1) / M[r][c];
    for (size_t k = c; k < n; ++k)
      M[r][k] *= inv;
    for (size_t q = 0; q < m; ++q)
    {
      if (q == r || CGAL::sign(M[q][c]) == CGAL::ZERO)
        continue;
      const Q f = M[q][c];
      for (size_t k = c; k < n; ++k)
        if (CGAL::sign(M[r][k]) != CGAL::ZERO)
          M[q][k] -= f * M[r][k];
    }
    pivotRowOfCol[c] = static_cast<int>(r);
    ++r;
  }
  if (r == n)
    return false; // the columns are independent: no null vector
  // Free columns take the guess, pivot columns follow.
  std::vector<Q> z(n, Q(0));
  for (size_t c = 0; c < n; ++c)
    if (pivotRowOfCol[c] < 0)
      z[c] = Q(guess[c]);
  for (size_t c = 0; c < n; ++c)
  {
    if (pivotRowOfCol[c] < 0)
      continue;
    Q v(0);
    const auto& row = M[static_cast<size_t>(pivotRowOfCol[c])];
    for (size_t k = 0; k < n; ++k)
      if (pivotRowOfCol[k] < 0 && CGAL::sign(row[k]) != CGAL::ZERO)
        v -= row[k] * z[k];
    z[c] = v;
  }
  zOut.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i)
  {
    if (CGAL::sign(z[i]) != CGAL::POSITIVE)
      return false;
    zOut[i] = CGAL::to_double(z[i]);
  }
  // Multiply out: sum_i z_i row_i = 0 for every variable (on the exact rows).
  std::vector<Q> sum(m, Q(0));
  for (size_t i = 0; i < n; ++i)
    for (const auto& vc : rowsQ[i])
      sum[static_cast<size_t>(local[vc.first])] += z[i] * vc.second;
  for (const Q& s : sum)
    if (CGAL::sign(s) != CGAL::ZERO)
      return false;
  return true;
}

/// The same system solved exactly (CGAL's QP solver on Exact_rational):
/// y >= 0, sum_i y_i row_i = 0 on the exact rows of `S`, sum y = 1. Used when
/// the exact null space of Clp's support has no positive vector (Clp's rows
/// see near-coplanar points as coplanar; the exact rows may need others).
bool exactFarkasLP(const MeshView& mesh, const Prepared& P, const std::vector<Id>& S, std::vector<Id>& support,
  std::vector<double>& zOut)
{
  const int n = static_cast<int>(S.size());
  CGAL::Quadratic_program<Q> lp(CGAL::EQUAL, true, Q(0), false, Q(0));
  std::unordered_map<int, int> local;
  std::vector<std::vector<std::pair<int, Q>>> rowsQ(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    Q absD;
    if (!exactRow(mesh, P, S[i], rowsQ[i], absD))
      return false;
    for (const auto& vc : rowsQ[i])
    {
      const int r = local.emplace(vc.first, static_cast<int>(local.size())).first->second;
      lp.set_a(i, r, vc.second);
    }
  }
  const int norm = static_cast<int>(local.size());
  for (int i = 0; i < n; ++i)
    lp.set_a(i, norm, Q(1));
  for (int r = 0; r < norm; ++r)
    lp.set_b(r, Q(0));
  lp.set_b(norm, Q(1));
  const CGAL::Quadratic_program_solution<Q> sol = CGAL::solve_linear_program(lp, Q());
  if (!sol.is_optimal())
    return false;
  std::vector<Q> y;
  for (auto it = sol.variable_values_begin(); it != sol.variable_values_end(); ++it)
    y.push_back(Q(it->numerator()) / Q(it->denominator()));
  if (static_cast<int>(y.size()) != n)
    return false;
  // Multiply out.
  std::vector<Q> sum(static_cast<size_t>(norm), Q(0));
  Q total(0);
  support.clear();
  zOut.clear();
  for (int i = 0; i < n; ++i)
  {
    if (CGAL::sign(y[i]) == CGAL::NEGATIVE)
      return false;
    if (CGAL::sign(y[i]) == CGAL::ZERO)
      continue;
    total += y[i];
    for (const auto& vc : rowsQ[i])
      sum[static_cast<size_t>(local[vc.first])] += y[i] * vc.second;
    support.push_back(S[i]);
    zOut.push_back(CGAL::to_double(y[i]));
  }
  if (CGAL::sign(total) != CGAL::POSITIVE)
    return false;
  for (const Q& v : sum)
    if (CGAL::sign(v) != CGAL::ZERO)
      return false;
  return true;
}

/// Clp: y >= 0 with sum_i y_i rhat_i = 0 (per variable) and sum y = 1, on
/// the unit-length rows `rowsIn`. 0: found (y filled), 1: none (the patch
/// lifts numerically), other: Clp stopped.
int farkasLP(const Prepared& P, const std::vector<Id>& rowsIn, std::vector<double>& y, Id& iterations)
{
  std::unordered_map<int, int> local;
  std::vector<int> rowIdx;
  std::vector<double> el;
  std::vector<CoinBigIndex> starts;
  const int n = static_cast<int>(rowsIn.size());
  for (int i = 0; i < n; ++i)
  {
    const Prepared::Row& r = P.faceRows[rowsIn[i]];
    const double len = std::sqrt(r.norm2());
    starts.push_back(static_cast<CoinBigIndex>(rowIdx.size()));
    for (int k = 0; k < 5; ++k)
    {
      const auto it = local.emplace(r.v[k], static_cast<int>(local.size())).first;
      rowIdx.push_back(it->second);
      el.push_back(r.c[k] / len);
    }
  }
  const int nVarRows = static_cast<int>(local.size());
  // The normalisation row, appended to every column.
  std::vector<int> ri;
  std::vector<double> ev;
  std::vector<CoinBigIndex> st;
  for (int i = 0; i < n; ++i)
  {
    st.push_back(static_cast<CoinBigIndex>(ri.size()));
    const CoinBigIndex b = starts[i], e = i + 1 < n ? starts[i + 1] : static_cast<CoinBigIndex>(rowIdx.size());
    for (CoinBigIndex k = b; k < e; ++k)
    {
      ri.push_back(rowIdx[k]);
      ev.push_back(el[k]);
    }
    ri.push_back(nVarRows);
    ev.push_back(1.0);
  }
  st.push_back(static_cast<CoinBigIndex>(ri.size()));
  std::vector<int> lens(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    lens[i] = static_cast<int>(st[i + 1] - st[i]);
  CoinPackedMatrix A(true, nVarRows + 1, n, st.back(), ev.data(), ri.data(), st.data(), lens.data());
  std::vector<double> colLo(static_cast<size_t>(n), 0.0), colUp(static_cast<size_t>(n), COIN_DBL_MAX),
    obj(static_cast<size_t>(n), 0.0), rowLo(static_cast<size_t>(nVarRows + 1), 0.0),
    rowUp(static_cast<size_t>(nVarRows + 1), 0.0);
  rowLo[nVarRows] = rowUp[nVarRows] = 1.0;
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(A, colLo.data(), colUp.data(), obj.data(), rowLo.data(), rowUp.data());
  model.primal();
  iterations += model.numberIterations();
  const int status = model.status();
  if (status == 0)
  {
    const double* x = model.getColSolution();
    y.assign(x, x + n);
    // Clp's own tolerances are loose for a certificate: the residual of
    // sum y_i rhat_i (per variable) must be tiny against sum y = 1.
    std::vector<double> res(static_cast<size_t>(nVarRows), 0.0);
    double sum = 0;
    for (int i = 0; i < n; ++i)
    {
      y[i] = std::max(0.0, y[i]);
      sum += y[i];
      for (CoinBigIndex k = starts[i]; k < (i + 1 < n ? starts[i + 1] : static_cast<CoinBigIndex>(rowIdx.size())); ++k)
        res[rowIdx[k]] += y[i] * el[k];
    }
    double worst = 0;
    for (const double r : res)
      worst = std::max(worst, std::fabs(r));
    if (!(sum > 0.5) || !(worst <= 1e-9))
      return 2;
  }
  return status;
}
/// The support of Clp's multipliers y on `rows`: the rows with y > 1e-9 max(y), and their y.
void supportOf(const std::vector<Id>& rows, const std::vector<double>& y, std::vector<Id>& S, std::vector<double>& yS)
{
  double ymax = 0;
  for (const double v : y)
    ymax = std::max(ymax, v);
  S.clear();
  yS.clear();
  for (size_t c = 0; c < y.size(); ++c)
    if (y[c] > 1e-9 * ymax)
    {
      S.push_back(rows[c]);
      yS.push_back(y[c]);
    }
}
} // namespace

bool confirmFarkas(const MeshView& mesh, const Prepared& P, const std::vector<Id>& rows,
  const std::vector<double>& unitMultipliers, Id maxRows, Id maxExactRows, std::vector<Id>& certificate,
  std::vector<double>& multipliers, std::string& why)
{
  certificate.clear();
  multipliers.clear();
  for (const Id r : rows)
    if (r < 0 || r >= static_cast<Id>(P.faceRows.size()))
    {
      why = "its ray uses rows that are not face rows (the boundary constraints): no exact check";
      return false;
    }
  std::vector<Id> S;
  std::vector<double> yS;
  supportOf(rows, unitMultipliers, S, yS);
  if (S.empty())
  {
    why = "its ray is zero";
    return false;
  }
  if (static_cast<Id>(S.size()) > maxRows)
  {
    why = "its ray has " + std::to_string(S.size()) + " rows, more than the exact check takes (" +
      std::to_string(maxRows) + ")";
    return false;
  }
  std::vector<Id> exactS;
  bool ok = exactCertificate(mesh, P, S, yS, multipliers);
  if (ok)
    exactS = S;
  // Clp's support may rest on rows that are degenerate only in doubles:
  // solve exactly on the support, then on every row of the LP.
  if (!ok && static_cast<Id>(S.size()) <= maxExactRows)
    ok = exactFarkasLP(mesh, P, S, exactS, multipliers);
  if (!ok)
  {
    // every row with a positive multiplier (none dropped as tiny), then every row
    std::vector<Id> positive;
    for (size_t i = 0; i < rows.size(); ++i)
      if (unitMultipliers[i] > 0)
        positive.push_back(rows[i]);
    if (positive.size() > S.size() && static_cast<Id>(positive.size()) <= maxExactRows)
      ok = exactFarkasLP(mesh, P, positive, exactS, multipliers);
    if (!ok && rows.size() > positive.size() && static_cast<Id>(rows.size()) <= maxExactRows)
      ok = exactFarkasLP(mesh, P, rows, exactS, multipliers);
  }
  if (!ok)
  {
    why = "its ray (" + std::to_string(S.size()) + " of " + std::to_string(rows.size()) +
      " rows) does not check in exact arithmetic (solved exactly up to " + std::to_string(maxExactRows) + " rows)";
    multipliers.clear();
    return false;
  }
  certificate = exactS;
  return true;
}

PatchResult patchProof(const MeshView& mesh, const Prepared& P, const std::vector<double>& d, double accept,
  const PatchOptions& opt, double deadline, const Timer& clock, const Monitor& m)
{
  PatchResult R;
  Timer t;
  const std::vector<Prepared::Row>& rows = P.faceRows;
  const Id nFace = static_cast<Id>(rows.size());
  // Rows of each tet (a row joins tet s and its neighbour t across face f).
  std::vector<Id> start(static_cast<size_t>(P.nTets + 1), 0);
  for (Id i = 0; i < nFace; ++i)
  {
    const Id s = P.faceOf[i].first, u = P.nbr[4 * s + P.faceOf[i].second];
    ++start[s + 1];
    ++start[u + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Id> tetRows(static_cast<size_t>(start.back()));
  {
    std::vector<Id> fill(start.begin(), start.end() - 1);
    for (Id i = 0; i < nFace; ++i)
    {
      const Id s = P.faceOf[i].first, u = P.nbr[4 * s + P.faceOf[i].second];
      tetRows[fill[s]++] = i;
      tetRows[fill[u]++] = i;
    }
  }
  auto usable = [&](Id i) {
    const double len = rows[i].norm2();
    return len > 0 && std::isfinite(len);
  };

  // Seeds: the violated rows, the worst first.
  std::vector<Id> bad = violatedRows(rows, d, accept, nullptr);
  std::vector<double> val(bad.size());
  for (size_t k = 0; k < bad.size(); ++k)
    val[k] = rowValue(rows[bad[k]], d);
  std::vector<size_t> ord(bad.size());
  std::iota(ord.begin(), ord.end(), size_t(0));
  std::sort(ord.begin(), ord.end(), [&](size_t a, size_t b) { return val[a] < val[b] || (val[a] == val[b] && a < b); });

  std::vector<int> mark(static_cast<size_t>(P.nTets), 0); // patch stamp per tet
  std::vector<unsigned char> covered(static_cast<size_t>(P.nTets), 0); // in the core (ring 1) of a tried seed
  int stamp = 0;
  std::vector<Id> patch, frontier, next, prow, ycols;
  std::vector<double> y, z;
  for (const size_t k : ord)
  {
    if (R.seeds >= opt.maxSeeds)
      break;
    if ((deadline > 0 && clock.seconds() > deadline) || (opt.timeLimit > 0 && t.seconds() > opt.timeLimit))
    {
      R.why = "time limit reached";
      break;
    }
    m.checkAbort();
    const Id seed = bad[k];
    const Id s0 = P.faceOf[seed].first, t0 = P.nbr[4 * s0 + P.faceOf[seed].second];
    if (covered[s0] && covered[t0])
      continue;
    ++R.seeds;
    ++stamp;
    patch = { s0, t0 };
    mark[s0] = mark[t0] = stamp;
    frontier = patch;
    for (int ring = 1; ring <= opt.maxRing; ++ring)
    {
      next.clear();
      for (const Id a : frontier)
        for (int f = 0; f < 4; ++f)
        {
          const Id b = P.nbr[4 * a + f];
          if (b >= 0 && mark[b] != stamp)
          {
            mark[b] = stamp;
            next.push_back(b);
          }
        }
      patch.insert(patch.end(), next.begin(), next.end());
      frontier.swap(next);
      if (ring == 1)
        for (const Id a : patch)
          covered[a] = 1;
      // The rows between two tets of the patch.
      prow.clear();
      for (const Id a : patch)
        for (Id q = start[a]; q < start[a + 1]; ++q)
        {
          const Id i = tetRows[q];
          const Id s = P.faceOf[i].first, u = P.nbr[4 * s + P.faceOf[i].second];
          const Id other = s == a ? u : s;
          if (mark[other] == stamp && (other > a || s == u) && usable(i))
            prow.push_back(i);
        }
      if (static_cast<Id>(prow.size()) > opt.maxRows)
        break;
      ++R.patches;
      const int status = farkasLP(P, prow, y, R.iterations);
      if (status != 0)
      {
        if (status == 1)
          ++R.liftable;
        continue;
      }
      ++R.numeric;
      // Support of y, then the exact check.
      std::vector<Id> S;
      std::vector<double> yS;
      supportOf(prow, y, S, yS);
      std::vector<Id> exactS;
      bool ok = exactCertificate(mesh, P, S, yS, z);
      if (ok)
        exactS = S;
      else if (static_cast<Id>(prow.size()) <= opt.maxExactRows)
        ok = exactFarkasLP(mesh, P, prow, exactS, z);
      if (ok)
      {
        S = exactS;
        R.proved = true;
        R.ring = ring;
        R.patchRows = static_cast<Id>(prow.size());
        R.patchTets = static_cast<Id>(patch.size());
        R.certificate = S;
        R.multipliers = z;
        R.seconds = t.seconds();
        return R;
      }
      ++R.exactFailures;
    }
  }
  if (R.why.empty())
    R.why = "no patch without a lifting";
  R.seconds = t.seconds();
  return R;
}

} // namespace lifting
} // namespace tetviz
