// Visibility ordering, the checks of an order: violations between
// face-adjacent cells (exact predicates) and ray-sampled pairs of cells for
// occlusions of any kind (also through concavities and holes). See
// VisibilitySort.h.
#include "VisibilitySortInternal.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace tetviz
{

using visibility::eyeSide;
using visibility::normalized;

// ------------------------------------------------------------------ checkers

namespace
{
std::vector<Id> positions(Id nt, const Id* order, Id count)
{
  std::vector<Id> pos(static_cast<size_t>(nt), -1);
  for (Id i = 0; i < count; ++i)
  {
    const Id c = order[i];
    if (c < 0 || c >= nt)
      throw Error("visibility check: cell id " + std::to_string(c) + " out of range");
    pos[c] = i;
  }
  return pos;
}
} // namespace

FaceViolations countFaceViolations(const MeshView& mesh, const FaceAdjacency& adjacency, const View& view,
  const Id* order, Id count)
{
  const Id nt = mesh.numberOfTets();
  if (adjacency.numberOfTets() != nt)
    throw Error("visibility check: adjacency does not match the mesh");
  const std::vector<Id> pos = positions(nt, order, count);
  struct Acc
  {
    Id faces = 0, violations = 0, onPlane = 0, degenerate = 0;
  };
  const Acc total = tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, nt, 4096), Acc{},
    [&](const tbb::blocked_range<Id>& r, Acc acc) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        if (pos[t] < 0)
          continue;
        const Id* v = mesh.tets[t];
        for (int f = 0; f < 4; ++f)
        {
          const Id u = adjacency.neighbor(t, f);
          if (u <= t || pos[u] < 0)
            continue;
          const Id* w = mesh.tets[u];
          const Vec3 a = mesh.points[v[kTetFace[f][0]]], b = mesh.points[v[kTetFace[f][1]]],
                     c = mesh.points[v[kTetFace[f][2]]];
          // Zero-volume cells: not checked.
          if (orientationExact(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]) == 0 ||
            orientationExact(mesh.points[w[0]], mesh.points[w[1]], mesh.points[w[2]], mesh.points[w[3]]) == 0)
          {
            ++acc.degenerate;
            continue;
          }
          const int side = eyeSide(a, b, c, mesh.points[v[f]], view);
          if (side == 0)
          {
            ++acc.onPlane;
            continue;
          }
          ++acc.faces;
          // side > 0: eye on t's side, t in front: t must come later.
          const bool ok = side > 0 ? pos[t] > pos[u] : pos[u] > pos[t];
          acc.violations += ok ? 0 : 1;
        }
      }
      return acc;
    },
    [](Acc x, const Acc& y) {
      x.faces += y.faces;
      x.violations += y.violations;
      x.onPlane += y.onPlane;
      x.degenerate += y.degenerate;
      return x;
    });
  FaceViolations out;
  out.faces = total.faces;
  out.violations = total.violations;
  out.onPlane = total.onPlane;
  out.degenerate = total.degenerate;
  return out;
}

RayViolations countRayViolations(const MeshView& mesh, const FaceAdjacency& adjacency, const View& view,
  const Id* order, Id count, Id numberOfRays, std::uint64_t seed)
{
  RayViolations out;
  const Id nt = mesh.numberOfTets();
  if (nt == 0 || numberOfRays <= 0)
    return out;
  const std::vector<Id> pos = positions(nt, order, count);
  // Cells in the order, non-degenerate: the ones rays are aimed at.
  std::vector<Id> targets;
  for (Id t = 0; t < nt; ++t)
    if (pos[t] >= 0)
      targets.push_back(t);
  if (targets.empty())
    return out;

  // Outward face planes of every cell (n.x <= off inside).
  std::vector<double> planes(static_cast<size_t>(16 * nt));
  std::vector<double> boxes(static_cast<size_t>(6 * nt));
  Vec3 lo{ std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max() };
  Vec3 hi{ -lo[0], -lo[1], -lo[2] };
  for (Id t = 0; t < nt; ++t)
  {
    const auto p = mesh.corners(t);
    const double vol = signedVolume(p[0], p[1], p[2], p[3]);
    for (int f = 0; f < 4; ++f)
    {
      const Vec3 a = p[kTetFace[f][0]], b = p[kTetFace[f][1]], c = p[kTetFace[f][2]];
      Vec3 n = cross(sub(b, a), sub(c, a));
      if (vol < 0)
        n = scale(n, -1.0);
      double* P = planes.data() + 16 * t + 4 * f;
      P[0] = n[0];
      P[1] = n[1];
      P[2] = n[2];
      P[3] = dot(n, a);
    }
    for (int c = 0; c < 3; ++c)
    {
      double mn = p[0][c], mx = p[0][c];
      for (int k = 1; k < 4; ++k)
      {
        mn = std::min(mn, p[k][c]);
        mx = std::max(mx, p[k][c]);
      }
      boxes[6 * t + c] = mn;
      boxes[6 * t + 3 + c] = mx;
      lo[c] = std::min(lo[c], mn);
      hi[c] = std::max(hi[c], mx);
    }
  }
  // Uniform grid of cell ids by bounding box.
  double ext = 0;
  for (int c = 0; c < 3; ++c)
    ext = std::max(ext, hi[c] - lo[c]);
  if (!(ext > 0))
    return out;
  for (int c = 0; c < 3; ++c)
  {
    lo[c] -= 1e-9 * ext;
    hi[c] += 1e-9 * ext;
  }
  const double cellsPerBin = 4.0;
  const double volume = std::max(1e-300, (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
  const double h = std::cbrt(volume * cellsPerBin / static_cast<double>(nt));
  int G[3];
  for (int c = 0; c < 3; ++c)
    G[c] = std::max(1, std::min(256, static_cast<int>(std::ceil((hi[c] - lo[c]) / h))));
  const double bw[3] = { (hi[0] - lo[0]) / G[0], (hi[1] - lo[1]) / G[1], (hi[2] - lo[2]) / G[2] };
  auto binOf = [&](double x, int c) {
    int b = static_cast<int>((x - lo[c]) / bw[c]);
    return std::max(0, std::min(G[c] - 1, b));
  };
  const size_t nbins = static_cast<size_t>(G[0]) * G[1] * G[2];
  std::vector<Id> binStart(nbins + 1, 0);
  std::vector<Id> cellsOfBins;
  auto forBins = [&](Id t, auto&& f) {
    const double* B = boxes.data() + 6 * t;
    const int i0 = binOf(B[0], 0), i1 = binOf(B[3], 0), j0 = binOf(B[1], 1), j1 = binOf(B[4], 1), k0 = binOf(B[2], 2),
              k1 = binOf(B[5], 2);
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          f(static_cast<size_t>(i) + static_cast<size_t>(G[0]) * (j + static_cast<size_t>(G[1]) * k));
  };
  for (Id t = 0; t < nt; ++t)
    forBins(t, [&](size_t b) { ++binStart[b + 1]; });
  for (size_t b = 0; b < nbins; ++b)
    binStart[b + 1] += binStart[b];
  {
    std::vector<Id> fill(binStart.begin(), binStart.end() - 1);
    cellsOfBins.assign(static_cast<size_t>(binStart[nbins]), 0);
    for (Id t = 0; t < nt; ++t)
      forBins(t, [&](size_t b) { cellsOfBins[fill[b]++] = t; });
  }

  const Vec3 dirPar = normalized(view.direction);
  struct Local
  {
    std::vector<std::uint32_t> stamp;
    std::uint32_t current = 0;
    std::vector<std::array<double, 2>> hitT;
    std::vector<Id> hitCell;
    std::vector<std::pair<Id, Id>> pairs; // (front, back)
    std::vector<Id> idx;
  };
  tbb::enumerable_thread_specific<Local> locals;
  tbb::parallel_for(tbb::blocked_range<Id>(0, numberOfRays, 64), [&](const tbb::blocked_range<Id>& range) {
    Local& L = locals.local();
    if (L.stamp.empty())
      L.stamp.assign(static_cast<size_t>(nt), 0);
    for (Id ray = range.begin(); ray != range.end(); ++ray)
    {
      std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(ray));
      std::uniform_real_distribution<double> U(0.0, 1.0);
      const Id target = targets[static_cast<size_t>(rng() % targets.size())];
      const auto p = mesh.corners(target);
      double w[4], sw = 0;
      for (double& x : w)
      {
        x = -std::log(std::max(1e-300, U(rng)));
        sw += x;
      }
      Vec3 q{ 0, 0, 0 };
      for (int k = 0; k < 4; ++k)
        q = add(q, scale(p[k], w[k] / sw));
      Vec3 origin, dir;
      double tmin0;
      if (!view.parallel)
      {
        origin = view.eye;
        dir = sub(q, view.eye);
        const double len = norm(dir);
        if (!(len > 0))
          continue;
        dir = scale(dir, 1.0 / len);
        tmin0 = 0.0;
      }
      else
      {
        origin = q;
        dir = dirPar;
        tmin0 = -std::numeric_limits<double>::infinity();
      }
      // Clip the ray to the grid box.
      double t0 = tmin0, t1 = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 3; ++c)
      {
        if (dir[c] != 0)
        {
          double a = (lo[c] - origin[c]) / dir[c], b = (hi[c] - origin[c]) / dir[c];
          if (a > b)
            std::swap(a, b);
          t0 = std::max(t0, a);
          t1 = std::min(t1, b);
        }
        else if (origin[c] < lo[c] || origin[c] > hi[c])
        {
          t1 = -1;
          t0 = 1;
        }
      }
      if (!(t0 < t1))
        continue;
      ++L.current;
      if (L.current == 0)
      {
        std::fill(L.stamp.begin(), L.stamp.end(), 0u);
        L.current = 1;
      }
      L.hitT.clear();
      L.hitCell.clear();
      // 3D DDA over the bins.
      const Vec3 start = add(origin, scale(dir, t0));
      int cell[3], stepDir[3];
      double tNext[3], tDelta[3];
      for (int c = 0; c < 3; ++c)
      {
        cell[c] = binOf(start[c], c);
        if (dir[c] > 0)
        {
          stepDir[c] = 1;
          tNext[c] = t0 + (lo[c] + (cell[c] + 1) * bw[c] - start[c]) / dir[c];
          tDelta[c] = bw[c] / dir[c];
        }
        else if (dir[c] < 0)
        {
          stepDir[c] = -1;
          tNext[c] = t0 + (lo[c] + cell[c] * bw[c] - start[c]) / dir[c];
          tDelta[c] = -bw[c] / dir[c];
        }
        else
        {
          stepDir[c] = 0;
          tNext[c] = std::numeric_limits<double>::infinity();
          tDelta[c] = std::numeric_limits<double>::infinity();
        }
      }
      for (int guard = 0; guard < 3 * 256 + 3; ++guard)
      {
        const size_t b = static_cast<size_t>(cell[0]) + static_cast<size_t>(G[0]) * (cell[1] + static_cast<size_t>(G[1]) * cell[2]);
        for (Id k = binStart[b]; k < binStart[b + 1]; ++k)
        {
          const Id t = cellsOfBins[k];
          if (L.stamp[t] == L.current)
            continue;
          L.stamp[t] = L.current;
          double ta = tmin0, tb = std::numeric_limits<double>::infinity();
          const double* P = planes.data() + 16 * t;
          bool empty = false;
          for (int f = 0; f < 4 && !empty; ++f)
          {
            const double den = P[4 * f] * dir[0] + P[4 * f + 1] * dir[1] + P[4 * f + 2] * dir[2];
            const double num = P[4 * f + 3] - (P[4 * f] * origin[0] + P[4 * f + 1] * origin[1] + P[4 * f + 2] * origin[2]);
            if (den > 0)
              tb = std::min(tb, num / den);
            else if (den < 0)
              ta = std::max(ta, num / den);
            else if (num < 0)
              empty = true;
          }
          if (empty || !(ta < tb))
            continue;
          L.hitT.push_back({ ta, tb });
          L.hitCell.push_back(t);
        }
        // Next bin.
        int axis = 0;
        if (tNext[1] < tNext[axis])
          axis = 1;
        if (tNext[2] < tNext[axis])
          axis = 2;
        if (!(tNext[axis] <= t1))
          break;
        cell[axis] += stepDir[axis];
        if (cell[axis] < 0 || cell[axis] >= G[axis])
          break;
        tNext[axis] += tDelta[axis];
      }
      // Sort hits by entry; consecutive non-overlapping hits give ordered pairs.
      const size_t nh = L.hitCell.size();
      L.idx.resize(nh);
      for (size_t i = 0; i < nh; ++i)
        L.idx[i] = static_cast<Id>(i);
      std::sort(L.idx.begin(), L.idx.end(), [&](Id x, Id y) { return L.hitT[x][0] < L.hitT[y][0]; });
      double scaleT = 0;
      for (size_t i = 0; i < nh; ++i)
        scaleT = std::max(scaleT, std::fabs(L.hitT[i][1]));
      const double tol = 1e-9 * std::max(scaleT, ext);
      Id prev = -1;
      for (size_t k = 0; k < nh; ++k)
      {
        const Id i = L.idx[k];
        if (L.hitT[i][1] - L.hitT[i][0] <= tol)
          continue; // grazed (edge or vertex)
        if (prev >= 0)
        {
          if (L.hitT[prev][1] <= L.hitT[i][0] + tol)
          {
            const Id front = L.hitCell[prev], back = L.hitCell[i];
            if (pos[front] >= 0 && pos[back] >= 0)
              L.pairs.emplace_back(front, back);
          }
        }
        prev = i;
      }
    }
  });
  std::vector<std::pair<Id, Id>> all;
  for (auto& L : locals)
    all.insert(all.end(), L.pairs.begin(), L.pairs.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  out.rays = numberOfRays;
  for (const auto& pr : all)
  {
    const Id front = pr.first, back = pr.second;
    bool adjacent = false;
    for (int f = 0; f < 4; ++f)
      adjacent = adjacent || adjacency.neighbor(front, f) == back;
    const bool bad = pos[front] < pos[back]; // the front cell must come later
    ++out.pairs;
    out.violations += bad ? 1 : 0;
    if (!adjacent)
    {
      ++out.nonAdjacentPairs;
      out.nonAdjacentViolations += bad ? 1 : 0;
    }
  }
  return out;
}

} // namespace tetviz
