// Smooth-basis lifting start for meshes split from a curvilinear grid; see
// LiftingBasis.h for the method.
//
// Measured (2-core machine shared with other jobs) on NASA Blunt Fin split 6
// per hex (224,874 tets, 442,799 rows, 442,722 kept): 36 functions of rank
// 35. The same LP in the raw frame (rows normalised, columns not whitened)
// stops at false optima (t ~ 0 or < 0, as in the issue note); whitened,
// column generation reaches t ~ 1e-5 > 0 on every row kept in 11-13 rounds
// (10-13k LP rows), 0.8-1.3 s; computeLifting then repairs 40 rows in ~50
// sweeps and certifies: 1.4-1.9 s in all. Split 5 per hex: 71 functions
// (with the parity products), 8 rounds, 94 rows repaired, 2.2-2.7 s.
#include "tetviz/sort/LiftingBasis.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <ClpSimplex.hpp>

#include <Eigen/Eigenvalues> // libeigen3-dev (scripts/install-deps.sh), header-only

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

namespace tetviz
{

std::vector<int> structuredGridIndex(const std::array<Id, 3>& dims)
{
  const Id n = std::max<Id>(0, dims[0]) * std::max<Id>(0, dims[1]) * std::max<Id>(0, dims[2]);
  std::vector<int> ijk(static_cast<size_t>(3 * n));
  Id p = 0;
  for (Id k = 0; k < dims[2]; ++k)
    for (Id j = 0; j < dims[1]; ++j)
      for (Id i = 0; i < dims[0]; ++i, ++p)
      {
        ijk[3 * p] = static_cast<int>(i);
        ijk[3 * p + 1] = static_cast<int>(j);
        ijk[3 * p + 2] = static_cast<int>(k);
      }
  return ijk;
}

namespace
{

/// One internal face: the vertex e of t opposite the face, the four vertices
/// of s, and the barycentric coordinates of e in s.
struct FaceRow
{
  Id e;
  Id v[4];
  double lambda[4];
};

bool barycentric(const Vec3 x[4], const Vec3& q, double lambda[4], double flatness)
{
  double longest = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
    {
      const Vec3 d = sub(x[a], x[b]);
      longest = std::max(longest, dot(d, d));
    }
  longest = std::sqrt(longest);
  const double det = barycentricCoordinates(x[0], x[1], x[2], x[3], q, lambda);
  if (!(std::fabs(det) > flatness * longest * longest * longest) || !std::isfinite(det))
    return false;
  return std::isfinite(lambda[1]) && std::isfinite(lambda[2]) && std::isfinite(lambda[3]);
}

bool tetIsFlat(const Vec3 x[4], double flatness)
{
  double lambda[4];
  return !barycentric(x, x[0], lambda, flatness);
}

} // namespace

std::vector<double> smoothBasisLiftingHeights(const MeshView& mesh, const StructuredGridOrigin& grid,
  const BasisLiftingOptions& opt, BasisLiftingInfo* infoOut, const Monitor& m)
{
  Timer total;
  BasisLiftingInfo info;
  const Id np = mesh.numberOfPoints();
  const Id nt = mesh.numberOfTets();
  mesh.checkIndices();
  if (!grid.valid())
    throw Error("smooth-basis lifting: grid dimensions must all be >= 2");
  const Id nGrid = grid.dims[0] * grid.dims[1] * grid.dims[2];
  if (grid.gridIndex.empty() ? np != nGrid : static_cast<Id>(grid.gridIndex.size()) != 3 * np)
  {
    throw Error("smooth-basis lifting: " +
      (grid.gridIndex.empty() ? std::to_string(np) + " points for a grid of " + std::to_string(nGrid)
                              : std::to_string(grid.gridIndex.size()) + " grid index values for " +
            std::to_string(np) + " points (3 per point expected)"));
  }
  const std::vector<int> ownIndex = grid.gridIndex.empty() ? structuredGridIndex(grid.dims) : std::vector<int>();
  const std::vector<int>& ijk = grid.gridIndex.empty() ? ownIndex : grid.gridIndex;
  for (Id p = 0; p < np; ++p)
    for (int c = 0; c < 3; ++c)
      if (ijk[3 * p + c] < 0 || ijk[3 * p + c] >= grid.dims[c])
        throw Error("smooth-basis lifting: grid index of point " + std::to_string(p) + " out of range");

  auto done = [&](std::vector<double> h, const std::string& why) {
    info.seconds = total.seconds();
    if (!why.empty())
      info.message = why;
    if (infoOut)
      *infoOut = info;
    return h;
  };
  if (nt == 0 || np == 0)
    return done({}, "no tets");

  // ---- coordinates scaled to [-1,1] (rows are affine invariant; the
  // monomials are better conditioned there).
  Vec3 lo{ std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  Vec3 hi{ -lo[0], -lo[1], -lo[2] };
  for (Id p = 0; p < np; ++p)
  {
    const Vec3 x = mesh.points[p];
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      throw Error("smooth-basis lifting: point " + std::to_string(p) + " has a non-finite coordinate");
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], x[c]);
      hi[c] = std::max(hi[c], x[c]);
    }
  }
  double half = 0;
  for (int c = 0; c < 3; ++c)
    half = std::max(half, 0.5 * (hi[c] - lo[c]));
  if (!(half > 0))
    half = 1;
  std::vector<double> xs(static_cast<size_t>(3 * np));
  for (Id p = 0; p < np; ++p)
    for (int c = 0; c < 3; ++c)
      xs[3 * p + c] = (mesh.points.coord(p, c) - 0.5 * (lo[c] + hi[c])) / half;
  auto X = [&](Id p) { return Vec3{ xs[3 * p], xs[3 * p + 1], xs[3 * p + 2] }; };

  // ---- merged positions, as computeLifting merges them (one height per
  // position).
  auto gridId = [&](Id p) {
    return static_cast<Id>(ijk[3 * p]) + grid.dims[0] * (ijk[3 * p + 1] + grid.dims[1] * static_cast<Id>(ijk[3 * p + 2]));
  };
  std::vector<Id> rep(static_cast<size_t>(np));
  {
    std::vector<Id> order(static_cast<size_t>(np));
    std::iota(order.begin(), order.end(), Id(0));
    auto pos = [&](Id p) { return std::array<double, 3>{ mesh.points.coord(p, 0), mesh.points.coord(p, 1), mesh.points.coord(p, 2) }; };
    std::sort(order.begin(), order.end(), [&](Id u, Id v) {
      const auto a = pos(u), b = pos(v);
      return a != b ? a < b : u < v;
    });
    for (size_t k = 0; k < order.size(); ++k)
      rep[order[k]] = k > 0 && pos(order[k]) == pos(order[k - 1]) ? rep[order[k - 1]] : order[k];
  }
  // ---- basis functions, column-major (one vector per function).
  m.report(0.0, "smooth-basis lifting: basis");
  std::vector<std::vector<double>> B;
  {
    const std::vector<double> H = structuredLiftingHeights(grid.dims, grid.split);
    std::vector<double> h(static_cast<size_t>(np));
    for (Id p = 0; p < np; ++p)
      h[p] = H[static_cast<size_t>(gridId(p))];
    B.push_back(std::move(h));
  }
  const double dmax = static_cast<double>(std::max({ grid.dims[0], grid.dims[1], grid.dims[2] }));
  // Monomials of degree minDegree..maxDegree of the coordinates coord(p)
  // (a vector of any length).
  auto addMonomials = [&](auto coord, int dim, int minDegree, int maxDegree) {
    std::vector<std::vector<int>> exps;
    std::vector<int> e(static_cast<size_t>(dim), 0);
    std::function<void(int, int)> gen = [&](int var, int left) {
      if (var == dim)
      {
        const int d = maxDegree - left;
        if (d >= minDegree)
          exps.push_back(e);
        return;
      }
      for (int k = 0; k <= left; ++k)
      {
        e[var] = k;
        gen(var + 1, left - k);
      }
      e[var] = 0;
    };
    gen(0, maxDegree);
    for (const auto& ex : exps)
    {
      std::vector<double> col(static_cast<size_t>(np));
      std::vector<double> u(static_cast<size_t>(dim));
      for (Id p = 0; p < np; ++p)
      {
        coord(p, u.data());
        double v = 1;
        for (int k = 0; k < dim; ++k)
          v *= std::pow(u[k], ex[k]);
        col[p] = v;
      }
      B.push_back(std::move(col));
    }
  };
  addMonomials(
    [&](Id p, double* u) {
      for (int c = 0; c < 3; ++c)
        u[c] = (ijk[3 * p + c] - 0.5 * static_cast<double>(grid.dims[c] - 1)) / dmax;
    },
    3, 1, 3);
  addMonomials(
    [&](Id p, double* u) {
      for (int c = 0; c < 3; ++c)
        u[c] = xs[3 * p + c];
    },
    3, 2, 3);
  if (grid.split == HexSplit::Five)
  {
    // The five-tet templates alternate in a checkerboard, and so does the
    // correction a curvilinear grid needs: the same functions times the
    // parity of i+j+k.
    const size_t smooth = B.size();
    for (size_t j = 1; j < smooth; ++j)
    {
      std::vector<double> col(B[j]);
      for (Id p = 0; p < np; ++p)
        if ((ijk[3 * p] + ijk[3 * p + 1] + ijk[3 * p + 2]) % 2 != 0)
          col[p] = -col[p];
      B.push_back(std::move(col));
    }
  }
  const int nb = static_cast<int>(B.size());
  info.functions = nb;
  m.checkAbort();

  // Merged points whose functions differ (duplicates with different grid
  // indices: a collapsed grid line, the seam of an O-grid): rows through them
  // are left out (the local repair of computeLifting takes them).
  std::vector<unsigned char> mixed(static_cast<size_t>(np), 0);
  for (Id p = 0; p < np; ++p)
  {
    const Id r = rep[p];
    if (r == p)
      continue;
    bool same = true;
    for (int j = 0; j < nb && same; ++j)
      same = std::fabs(B[j][p] - B[j][r]) <= 1e-9 * (1.0 + std::fabs(B[j][r]));
    if (!same)
      mixed[r] = 1;
  }

  // ---- rows: one per internal face (s < t) of the merged mesh without
  // zero-volume tets (the rows computeLifting has); near-flat tets and mixed
  // merged points left out.
  m.report(0.05, "smooth-basis lifting: rows");
  std::vector<Id> live;          // tets kept (exact orientation != 0)
  std::vector<Id> repTets;       // their vertices, merged
  {
    std::vector<unsigned char> ok(static_cast<size_t>(nt), 0);
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        const Id* v = mesh.tets[t];
        ok[t] = orientationExact(mesh.points[rep[v[0]]], mesh.points[rep[v[1]]], mesh.points[rep[v[2]]],
                  mesh.points[rep[v[3]]]) != 0 ? 1 : 0;
      }
    });
    for (Id t = 0; t < nt; ++t)
      if (ok[t])
      {
        live.push_back(t);
        const Id* v = mesh.tets[t];
        for (int a = 0; a < 4; ++a)
          repTets.push_back(rep[v[a]]);
      }
  }
  const Id nl = static_cast<Id>(live.size());
  const FaceAdjacency adj = buildFaceAdjacency(TetsView(repTets.data(), nl), np, m);
  std::vector<unsigned char> flat(static_cast<size_t>(nl), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nl, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const Id* v = &repTets[4 * t];
      const Vec3 x[4] = { X(v[0]), X(v[1]), X(v[2]), X(v[3]) };
      flat[t] = tetIsFlat(x, opt.flatness) || mixed[v[0]] || mixed[v[1]] || mixed[v[2]] || mixed[v[3]] ? 1 : 0;
    }
  });
  std::vector<Id> first(static_cast<size_t>(nl) + 1, 0);
  for (Id t = 0; t < nl; ++t)
  {
    Id c = 0;
    for (int f = 0; f < 4; ++f)
      c += adj.neighbor(t, f) > t ? 1 : 0;
    first[t + 1] = first[t] + c;
  }
  info.rows = first[nl];
  std::vector<FaceRow> rows(static_cast<size_t>(info.rows));
  std::vector<unsigned char> keep(static_cast<size_t>(info.rows), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nl, 2048), [&](const tbb::blocked_range<Id>& r) {
    for (Id s = r.begin(); s != r.end(); ++s)
    {
      Id k = first[s];
      const Id* sv = &repTets[4 * s];
      for (int f = 0; f < 4; ++f)
      {
        const Id t = adj.neighbor(s, f);
        if (t <= s)
          continue;
        FaceRow& row = rows[k];
        const Id* tv = &repTets[4 * t];
        Id e = -1;
        for (int a = 0; a < 4 && e < 0; ++a)
        {
          bool onFace = false;
          for (int b = 0; b < 3; ++b)
            onFace = onFace || tv[a] == sv[kTetFace[f][b]];
          if (!onFace)
            e = tv[a];
        }
        row.e = e;
        for (int a = 0; a < 4; ++a)
          row.v[a] = sv[a];
        const Vec3 x[4] = { X(sv[0]), X(sv[1]), X(sv[2]), X(sv[3]) };
        keep[k] = e >= 0 && !flat[s] && !flat[t] && !mixed[e] && barycentric(x, X(e), row.lambda, opt.flatness) ? 1 : 0;
        ++k;
      }
    }
  });
  m.checkAbort();

  // ---- bend matrix R (rows x nb, row-major), columns scaled to unit RMS,
  // rows to unit length. bend(f) = f(e) - sum lambda_k f(v_k)
  //                              = sum lambda_k (f(e) - f(v_k)).
  const Id nr = info.rows;
  std::vector<double> R(static_cast<size_t>(nr) * nb, 0.0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 2048), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      if (!keep[i])
        continue;
      const FaceRow& row = rows[i];
      double* Ri = &R[static_cast<size_t>(i) * nb];
      for (int j = 0; j < nb; ++j)
      {
        const std::vector<double>& f = B[j];
        double g = 0;
        for (int a = 0; a < 4; ++a)
          g += row.lambda[a] * (f[row.e] - f[row.v[a]]);
        Ri[j] = g;
      }
    }
  });
  std::vector<double> colScale(static_cast<size_t>(nb), 0.0);
  {
    const std::vector<double> sq = tbb::parallel_reduce(
      tbb::blocked_range<Id>(0, nr, 4096), std::vector<double>(static_cast<size_t>(nb), 0.0),
      [&](const tbb::blocked_range<Id>& r, std::vector<double> acc) {
        for (Id i = r.begin(); i != r.end(); ++i)
          for (int j = 0; j < nb; ++j)
          {
            const double v = R[static_cast<size_t>(i) * nb + j];
            acc[j] += v * v;
          }
        return acc;
      },
      [](std::vector<double> a, const std::vector<double>& b) {
        for (size_t j = 0; j < a.size(); ++j)
          a[j] += b[j];
        return a;
      });
    for (int j = 0; j < nb; ++j)
      colScale[j] = sq[j] > 0 ? 1.0 / std::sqrt(sq[j] / static_cast<double>(std::max<Id>(1, nr))) : 0.0;
  }
  auto normaliseRows = [&](int width) {
    tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        if (!keep[i])
          continue;
        double* Ri = &R[static_cast<size_t>(i) * nb];
        double s = 0;
        for (int j = 0; j < width; ++j)
          s += Ri[j] * Ri[j];
        s = std::sqrt(s);
        if (!(s > 0) || !std::isfinite(s))
        {
          keep[i] = 0;
          continue;
        }
        for (int j = 0; j < width; ++j)
          Ri[j] /= s;
      }
    });
  };
  tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
      for (int j = 0; j < nb; ++j)
        R[static_cast<size_t>(i) * nb + j] *= colScale[j];
  });
  normaliseRows(nb);
  m.checkAbort();

  // ---- whitening: Gram matrix of the normalised rows, its eigenvectors;
  // directions with eigenvalue below 1e-10 of the largest are dropped (the
  // functions bend alike there), the others scaled to unit variance.
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(nb, nb);
  {
    tbb::combinable<Eigen::MatrixXd> part([nb] { return Eigen::MatrixXd::Zero(nb, nb); });
    tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
      Eigen::MatrixXd& g = part.local();
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(r.size(), nb);
      Id n = 0;
      for (Id i = r.begin(); i != r.end(); ++i)
        if (keep[i])
        {
          for (int j = 0; j < nb; ++j)
            block(n, j) = R[static_cast<size_t>(i) * nb + j];
          ++n;
        }
      if (n > 0)
        g.selfadjointView<Eigen::Lower>().rankUpdate(block.topRows(n).transpose());
    });
    part.combine_each([&](const Eigen::MatrixXd& g) { gram += g; });
    gram = gram.selfadjointView<Eigen::Lower>();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  if (eig.info() != Eigen::Success)
    return done({}, "eigen-decomposition of the bend Gram matrix failed");
  const double lmax = eig.eigenvalues().maxCoeff();
  std::vector<int> dirs;
  for (int j = 0; j < nb; ++j)
    if (lmax > 0 && eig.eigenvalues()[j] > 1e-10 * lmax)
      dirs.push_back(j);
  const int rk = static_cast<int>(dirs.size());
  info.rank = rk;
  if (rk == 0)
    return done({}, "no basis function bends any face");
  Eigen::MatrixXd W(nb, rk); // alpha (scaled columns) = W y
  for (int k = 0; k < rk; ++k)
    W.col(k) = eig.eigenvectors().col(dirs[k]) / std::sqrt(eig.eigenvalues()[dirs[k]]);
  // Rows in the whitened frame, in place (rk <= nb), then normalised again.
  tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
    Eigen::VectorXd u(rk);
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      double* Ri = &R[static_cast<size_t>(i) * nb];
      const Eigen::Map<const Eigen::VectorXd> ri(Ri, nb);
      u.noalias() = W.transpose() * ri;
      for (int k = 0; k < rk; ++k)
        Ri[k] = u[k];
    }
  });
  normaliseRows(rk);
  Id kept = 0;
  for (Id i = 0; i < nr; ++i)
    kept += keep[i];
  info.skippedRows = nr - kept;
  info.secondsSetup = total.seconds();
  if (kept == 0)
    return done({}, "every internal face is next to a near-flat tet");
  m.checkAbort();

  // ---- the max-min LP in its dual form, by column generation.
  //   min sum_k (p_k + q_k)  s.t.  sum_i mu_i u_ik - p_k + q_k = 0 (k < rk),
  //                                sum_i mu_i = 1,  mu, p, q >= 0.
  // Its row duals pi give the primal: y = -pi[0..rk), t = pi[rk], with
  // u_i . y >= t for every column i in the LP and |y_k| <= 1.
  m.report(0.3, "smooth-basis lifting: LP");
  Timer tlp;
  ClpSimplex model;
  model.setLogLevel(0);
  {
    std::vector<double> rlo(static_cast<size_t>(rk) + 1, 0.0), rup(static_cast<size_t>(rk) + 1, 0.0);
    rlo[rk] = rup[rk] = 1.0;
    std::vector<CoinBigIndex> st;
    std::vector<int> ri;
    std::vector<double> el, clo, cup, obj;
    for (int k = 0; k < rk; ++k)
      for (const double sign : { -1.0, 1.0 })
      {
        st.push_back(static_cast<CoinBigIndex>(ri.size()));
        ri.push_back(k);
        el.push_back(sign);
        clo.push_back(0.0);
        cup.push_back(COIN_DBL_MAX);
        obj.push_back(1.0);
      }
    st.push_back(static_cast<CoinBigIndex>(ri.size()));
    model.loadProblem(2 * rk, rk + 1, st.data(), ri.data(), el.data(), clo.data(), cup.data(), obj.data(),
      rlo.data(), rup.data());
  }
  std::vector<unsigned char> inLP(static_cast<size_t>(nr), 0);
  std::vector<Id> add;
  {
    const Id step = std::max<Id>(1, kept / std::max<Id>(1, opt.initialRows));
    Id c = 0;
    for (Id i = 0; i < nr; ++i)
      if (keep[i] && c++ % step == 0)
        add.push_back(i);
  }
  std::vector<double> y(static_cast<size_t>(rk), 0.0), bestY;
  double t = 0, bestMin = -std::numeric_limits<double>::infinity();
  std::string why;
  for (int round = 0; round < opt.maxRounds; ++round)
  {
    m.checkAbort();
    {
      std::vector<CoinBigIndex> st;
      std::vector<int> ri;
      std::vector<double> el;
      for (const Id i : add)
      {
        inLP[i] = 1;
        st.push_back(static_cast<CoinBigIndex>(ri.size()));
        const double* Ri = &R[static_cast<size_t>(i) * nb];
        for (int k = 0; k < rk; ++k)
          if (Ri[k] != 0.0)
          {
            ri.push_back(k);
            el.push_back(Ri[k]);
          }
        ri.push_back(rk);
        el.push_back(1.0);
      }
      st.push_back(static_cast<CoinBigIndex>(ri.size()));
      const std::vector<double> clo(add.size(), 0.0), cup(add.size(), COIN_DBL_MAX), obj(add.size(), 0.0);
      model.addColumns(static_cast<int>(add.size()), clo.data(), cup.data(), obj.data(), st.data(), ri.data(),
        el.data());
      info.lpRows += static_cast<Id>(add.size());
    }
    if (round == 0)
      model.initialSolve();
    else
      model.primal(1);
    ++info.rounds;
    info.lpIterations += model.numberIterations();
    if (model.status() != 0)
    {
      why = "Clp status " + std::to_string(model.status()) + " in round " + std::to_string(round + 1);
      break;
    }
    const double* pi = model.getRowPrice();
    for (int k = 0; k < rk; ++k)
      y[k] = -pi[k];
    t = pi[rk];
    // Every row at this y; the most violated ones not yet in the LP.
    struct Scan
    {
      double min = std::numeric_limits<double>::infinity();
      Id nonPositive = 0;
      std::vector<std::pair<double, Id>> cand;
    };
    tbb::combinable<Scan> scans;
    const double limit = t - 1e-9 * std::fabs(t);
    tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
      Scan& sc = scans.local();
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        if (!keep[i])
          continue;
        const double* Ri = &R[static_cast<size_t>(i) * nb];
        double v = 0;
        for (int k = 0; k < rk; ++k)
          v += Ri[k] * y[k];
        sc.min = std::min(sc.min, v);
        sc.nonPositive += v > 0 ? 0 : 1;
        if (!inLP[i] && v < limit)
          sc.cand.emplace_back(v, i);
      }
    });
    Scan all;
    scans.combine_each([&](Scan& sc) {
      all.min = std::min(all.min, sc.min);
      all.nonPositive += sc.nonPositive;
      all.cand.insert(all.cand.end(), sc.cand.begin(), sc.cand.end());
    });
    if (all.min > bestMin)
    {
      bestMin = all.min;
      bestY = y;
      info.nonPositiveRows = all.nonPositive;
    }
    m.message(LogLevel::Debug, "smooth-basis LP round " + std::to_string(round + 1) + ": t = " + std::to_string(t) +
      ", smallest bend " + std::to_string(all.min) + ", " + std::to_string(all.nonPositive) + " rows <= 0, " +
      std::to_string(all.cand.size()) + " rows to add");
    if (all.cand.empty())
      break;
    if (opt.timeLimit > 0 && tlp.seconds() > opt.timeLimit)
    {
      why = "time limit";
      break;
    }
    const size_t K = std::min<size_t>(all.cand.size(), static_cast<size_t>(std::max<Id>(1, opt.rowsPerRound)));
    std::nth_element(all.cand.begin(), all.cand.begin() + (K - 1), all.cand.end());
    add.clear();
    for (size_t k = 0; k < K; ++k)
      add.push_back(all.cand[k].second);
    std::sort(add.begin(), add.end());
    if (round + 1 == opt.maxRounds)
      why = "rounds exhausted";
  }
  info.secondsLP = tlp.seconds();
  if (bestY.empty())
    return done({}, why.empty() ? "the LP gave no solution" : why);
  info.minBend = bestMin;

  // ---- heights: alpha = W y in the scaled columns, then per function.
  Eigen::VectorXd alpha = W * Eigen::Map<const Eigen::VectorXd>(bestY.data(), rk);
  std::vector<double> h(static_cast<size_t>(np), 0.0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, np, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id p = r.begin(); p != r.end(); ++p)
    {
      double v = 0;
      for (int j = 0; j < nb; ++j)
        v += alpha[j] * colScale[j] * B[j][p];
      h[p] = v;
    }
  });
  double hmax = 0;
  for (const double v : h)
    hmax = std::max(hmax, std::fabs(v));
  if (!(hmax > 0) || !std::isfinite(hmax))
    return done({}, "no combination of the functions bends every face (the LP optimum is alpha = 0)");
  for (double& v : h)
    v /= hmax;
  std::ostringstream msg;
  msg << nb << " functions (rank " << rk << "), " << info.rounds << " LP rounds on " << info.lpRows << " of "
      << kept << " rows (" << info.skippedRows << " left out): smallest normalised bend " << bestMin << ", "
      << info.nonPositiveRows << " rows not bent";
  if (!why.empty())
    msg << " (" << why << ")";
  return done(std::move(h), msg.str());
}

} // namespace tetviz
