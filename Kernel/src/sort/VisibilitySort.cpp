// Visibility ordering: power-diagram sort (parallel keys + LSD radix sort on
// doubles), MPVO with the non-convex extension and cycle breaking, and the
// face and ray violation checkers. See VisibilitySort.h.
#include "tetviz/sort/VisibilitySort.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace tetviz
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

inline std::uint64_t orderedBits(double x)
{
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return (u >> 63) ? ~u : (u | 0x8000000000000000ULL);
}

constexpr int kDigitBits = 11;
constexpr int kBuckets = 1 << kDigitBits;
constexpr int kPasses = (64 + kDigitBits - 1) / kDigitBits; // 6

/// LSD radix sort of (key, id) pairs, ascending, stable. Sorted data ends in
/// (ka, ia); kb/ib are scratch of the same size.
void radixSort(std::vector<std::uint64_t>& ka, std::vector<std::uint32_t>& ia, std::vector<std::uint64_t>& kb,
  std::vector<std::uint32_t>& ib)
{
  const size_t n = ka.size();
  kb.resize(n);
  ib.resize(n);
  if (n < 2)
    return;
  // Chunks for the parallel histogram/scatter (stable: chunk order kept).
  const size_t chunk = n < (1u << 16) ? n : std::max<size_t>(1u << 15, (n + 15) / 16);
  const size_t nc = (n + chunk - 1) / chunk;
  // Histograms of every digit at once (the digit values do not depend on the
  // order), to skip the passes where all keys share the digit.
  std::vector<std::array<std::uint32_t, kBuckets>> whole(kPasses);
  {
    tbb::enumerable_thread_specific<std::vector<std::array<std::uint32_t, kBuckets>>> local(
      [] { return std::vector<std::array<std::uint32_t, kBuckets>>(kPasses, std::array<std::uint32_t, kBuckets>{}); });
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
      auto& h = local.local();
      for (size_t i = r.begin(); i != r.end(); ++i)
      {
        const std::uint64_t k = ka[i];
        for (int p = 0; p < kPasses; ++p)
          ++h[p][(k >> (p * kDigitBits)) & (kBuckets - 1)];
      }
    });
    for (auto& h : whole)
      h.fill(0);
    for (const auto& h : local)
      for (int p = 0; p < kPasses; ++p)
        for (int b = 0; b < kBuckets; ++b)
          whole[p][b] += h[p][b];
  }
  std::vector<std::uint32_t> counts(nc * kBuckets);
  for (int p = 0; p < kPasses; ++p)
  {
    bool trivial = false;
    for (int b = 0; b < kBuckets && !trivial; ++b)
      trivial = whole[p][b] == n;
    if (trivial)
      continue;
    const int shift = p * kDigitBits;
    if (nc == 1)
    {
      std::array<std::uint32_t, kBuckets> off;
      std::uint32_t s = 0;
      for (int b = 0; b < kBuckets; ++b)
      {
        off[b] = s;
        s += whole[p][b];
      }
      for (size_t i = 0; i < n; ++i)
      {
        const std::uint32_t pos = off[(ka[i] >> shift) & (kBuckets - 1)]++;
        kb[pos] = ka[i];
        ib[pos] = ia[i];
      }
    }
    else
    {
      tbb::parallel_for(size_t(0), nc, [&](size_t c) {
        std::uint32_t* h = counts.data() + c * kBuckets;
        std::fill(h, h + kBuckets, 0u);
        const size_t e = std::min(n, (c + 1) * chunk);
        for (size_t i = c * chunk; i < e; ++i)
          ++h[(ka[i] >> shift) & (kBuckets - 1)];
      });
      std::uint32_t s = 0;
      for (int b = 0; b < kBuckets; ++b)
        for (size_t c = 0; c < nc; ++c)
        {
          std::uint32_t& v = counts[c * kBuckets + b];
          const std::uint32_t t = v;
          v = s;
          s += t;
        }
      tbb::parallel_for(size_t(0), nc, [&](size_t c) {
        std::uint32_t* off = counts.data() + c * kBuckets;
        const size_t e = std::min(n, (c + 1) * chunk);
        for (size_t i = c * chunk; i < e; ++i)
        {
          const std::uint32_t pos = off[(ka[i] >> shift) & (kBuckets - 1)]++;
          kb[pos] = ka[i];
          ib[pos] = ia[i];
        }
      });
    }
    ka.swap(kb);
    ia.swap(ib);
  }
}

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 normalized(const Vec3& d)
{
  const double n = norm(d);
  return n > 0 ? scale(d, 1.0 / n) : Vec3{ 0, 0, -1 };
}

/// Exact side of the eye relative to the plane (a,b,c) compared with point p:
/// +1 same side as p, -1 opposite, 0 on the plane (or p on it).
int eyeSide(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const View& view)
{
  const int op = orientationExact(a, b, c, p);
  if (op == 0)
    return 0;
  int oe;
  if (!view.parallel)
  {
    oe = orientationExact(a, b, c, view.eye);
  }
  else
  {
    // Eye at -infinity along d: sign of det[b-a, c-a, -d].
    const K::Vector_3 u(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    const K::Vector_3 v(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    const K::Vector_3 w(-view.direction[0], -view.direction[1], -view.direction[2]);
    oe = static_cast<int>(CGAL::orientation(u, v, w));
  }
  if (oe == 0)
    return 0;
  return oe == op ? 1 : -1;
}
} // namespace

// ------------------------------------------------------------------ power sort

void radixSortDoubles(std::vector<double>& keys, std::vector<std::uint32_t>& ids)
{
  std::vector<std::uint64_t> ka(keys.size()), kb;
  std::vector<std::uint32_t> ib;
  for (size_t i = 0; i < keys.size(); ++i)
    ka[i] = orderedBits(keys[i]);
  radixSort(ka, ids, kb, ib);
  for (size_t i = 0; i < keys.size(); ++i)
  {
    const std::uint64_t u = (ka[i] >> 63) ? (ka[i] & 0x7FFFFFFFFFFFFFFFULL) : ~ka[i];
    std::memcpy(&keys[i], &u, sizeof u);
  }
}

void PowerSort::setSpheres(const double* spheres, Id n)
{
  if (n < 0 || (n > 0 && !spheres))
    throw Error("power sort: no spheres");
  if (n > static_cast<Id>(std::numeric_limits<std::uint32_t>::max()))
    throw Error("power sort: more than 2^32 cells");
  for (Id i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(spheres[4 * i + c]))
        throw Error("power sort: sphere " + std::to_string(i) + " is not finite");
  // A robust frame: the median centre, and the median distance to it. (Flat
  // boundary cells have spheres far away; a bounding box of all centres would
  // shrink the keys of every other cell below double precision.)
  this->Origin = { 0, 0, 0 };
  this->Scale = 1.0;
  if (n > 0)
  {
    std::vector<double> v(static_cast<size_t>(n));
    for (int c = 0; c < 3; ++c)
    {
      for (Id i = 0; i < n; ++i)
        v[i] = spheres[4 * i + c];
      std::nth_element(v.begin(), v.begin() + n / 2, v.end());
      this->Origin[c] = v[n / 2];
    }
    for (Id i = 0; i < n; ++i)
    {
      double m = 0;
      for (int c = 0; c < 3; ++c)
        m = std::max(m, std::fabs(spheres[4 * i + c] - this->Origin[c]));
      v[i] = m;
    }
    std::nth_element(v.begin(), v.begin() + n / 2, v.end());
    this->Scale = v[n / 2] > 0 ? v[n / 2] : 1.0;
  }
  this->Planes.resize(static_cast<size_t>(4 * n));
  const double s = this->Scale;
  const Vec3 o = this->Origin;
  double* P = this->Planes.data();
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const double cx = (spheres[4 * i] - o[0]) / s, cy = (spheres[4 * i + 1] - o[1]) / s,
                   cz = (spheres[4 * i + 2] - o[2]) / s;
      const double r2 = spheres[4 * i + 3] / (s * s);
      P[4 * i] = 2 * cx;
      P[4 * i + 1] = 2 * cy;
      P[4 * i + 2] = 2 * cz;
      P[4 * i + 3] = r2 - (cx * cx + cy * cy + cz * cz);
    }
  });
}

void PowerSort::keys(const View& view, std::vector<double>& out) const
{
  const Id n = this->size();
  out.resize(static_cast<size_t>(n));
  const double* P = this->Planes.data();
  if (!view.parallel)
  {
    const double e[3] = { (view.eye[0] - this->Origin[0]) / this->Scale, (view.eye[1] - this->Origin[1]) / this->Scale,
      (view.eye[2] - this->Origin[2]) / this->Scale };
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 16384), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
        out[i] = dot3(P + 4 * i, e) + P[4 * i + 3];
    });
  }
  else
  {
    const Vec3 d = normalized(view.direction);
    const double md[3] = { -d[0], -d[1], -d[2] };
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 16384), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
        out[i] = dot3(P + 4 * i, md);
    });
  }
}

void PowerSort::sort(const View& view, SortDirection direction, Id* order)
{
  const Id n = this->size();
  this->KeyA.resize(static_cast<size_t>(n));
  this->IdA.resize(static_cast<size_t>(n));
  const double* P = this->Planes.data();
  std::uint64_t* K = this->KeyA.data();
  std::uint32_t* I = this->IdA.data();
  if (!view.parallel)
  {
    const double e[3] = { (view.eye[0] - this->Origin[0]) / this->Scale, (view.eye[1] - this->Origin[1]) / this->Scale,
      (view.eye[2] - this->Origin[2]) / this->Scale };
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 16384), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        K[i] = orderedBits(dot3(P + 4 * i, e) + P[4 * i + 3]);
        I[i] = static_cast<std::uint32_t>(i);
      }
    });
  }
  else
  {
    const Vec3 d = normalized(view.direction);
    const double md[3] = { -d[0], -d[1], -d[2] };
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 16384), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        K[i] = orderedBits(dot3(P + 4 * i, md));
        I[i] = static_cast<std::uint32_t>(i);
      }
    });
  }
  radixSort(this->KeyA, this->IdA, this->KeyB, this->IdB);
  const std::uint32_t* sorted = this->IdA.data();
  if (direction == SortDirection::BackToFront)
  {
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 65536), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
        order[i] = sorted[i];
    });
  }
  else
  {
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 65536), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
        order[i] = sorted[n - 1 - i];
    });
  }
}

// ------------------------------------------------------------------ MPVO

void MPVOSort::setMesh(const MeshView& mesh, const FaceAdjacency* adjacency, const Monitor& m)
{
  mesh.checkIndices();
  FaceAdjacency own;
  if (!adjacency)
  {
    own = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints(), m);
    adjacency = &own;
  }
  const Id nt = mesh.numberOfTets();
  if (adjacency->numberOfTets() != nt)
    throw Error("MPVO: adjacency of " + std::to_string(adjacency->numberOfTets()) + " tets for " +
      std::to_string(nt) + " tets");
  this->NumberOfCells = nt;
  this->Points.resize(static_cast<size_t>(3 * mesh.numberOfPoints()));
  for (Id i = 0; i < mesh.numberOfPoints(); ++i)
  {
    const Vec3 p = mesh.points[i];
    for (int c = 0; c < 3; ++c)
      this->Points[3 * i + c] = p[c];
  }
  this->FaceCells.clear();
  this->FacePlane.clear();
  this->FacePoints.clear();
  this->CellFace.assign(static_cast<size_t>(4 * nt), -1);
  this->BoundaryCells.clear();
  this->Centroids.clear();
  for (Id t = 0; t < nt; ++t)
  {
    const Id* v = mesh.tets[t];
    bool boundary = false;
    for (int f = 0; f < 4; ++f)
    {
      const Id u = adjacency->neighbor(t, f);
      if (u < 0)
      {
        boundary = true;
        continue;
      }
      if (u < t)
        continue;
      const Vec3 a = mesh.points[v[kTetFace[f][0]]], b = mesh.points[v[kTetFace[f][1]]],
                 c = mesh.points[v[kTetFace[f][2]]], p = mesh.points[v[f]];
      Vec3 n = cross(sub(b, a), sub(c, a));
      if (dot(n, sub(p, a)) > 0)
        n = scale(n, -1.0); // point from t into u
      const Id id = static_cast<Id>(this->FaceCells.size() / 2);
      this->FaceCells.push_back(t);
      this->FaceCells.push_back(u);
      this->FacePlane.insert(this->FacePlane.end(), { n[0], n[1], n[2], dot(n, a) });
      this->FacePoints.insert(this->FacePoints.end(), { v[kTetFace[f][0]], v[kTetFace[f][1]], v[kTetFace[f][2]], v[f] });
      this->CellFace[4 * t + f] = id;
      // The neighbour's face index.
      const Id* w = mesh.tets[u];
      for (int g = 0; g < 4; ++g)
      {
        if (adjacency->neighbor(u, g) != t)
          continue;
        bool same = true;
        for (int k = 0; k < 3 && same; ++k)
        {
          const Id q = w[kTetFace[g][k]];
          same = q == v[kTetFace[f][0]] || q == v[kTetFace[f][1]] || q == v[kTetFace[f][2]];
        }
        if (same)
        {
          this->CellFace[4 * u + g] = id;
          break;
        }
      }
    }
    if (boundary)
    {
      this->BoundaryCells.push_back(t);
      for (int c = 0; c < 3; ++c)
        this->Centroids.push_back(0.25 * (mesh.points[v[0]][c] + mesh.points[v[1]][c] + mesh.points[v[2]][c] + mesh.points[v[3]][c]));
    }
  }
}

void MPVOSort::sort(const View& view, SortDirection direction, Id* order, Stats* stats)
{
  const Id nt = this->NumberOfCells;
  const Id nf = static_cast<Id>(this->FaceCells.size() / 2);
  this->Side.resize(static_cast<size_t>(nf));
  const Vec3 d = normalized(view.direction);
  auto pt = [&](Id i) { return Vec3{ this->Points[3 * i], this->Points[3 * i + 1], this->Points[3 * i + 2] }; };
  // Side of the eye for every internal face (+1: eye on the first cell's side).
  const Id onPlane = tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, nf, 8192), Id(0),
    [&](const tbb::blocked_range<Id>& r, Id acc) {
      for (Id f = r.begin(); f != r.end(); ++f)
      {
        const double* P = this->FacePlane.data() + 4 * f;
        double s, bound;
        if (!view.parallel)
        {
          s = P[0] * view.eye[0] + P[1] * view.eye[1] + P[2] * view.eye[2] - P[3];
          bound = 1e-12 * (std::fabs(P[0] * view.eye[0]) + std::fabs(P[1] * view.eye[1]) + std::fabs(P[2] * view.eye[2]) +
                            std::fabs(P[3]));
        }
        else
        {
          s = -(P[0] * d[0] + P[1] * d[1] + P[2] * d[2]);
          bound = 1e-12 * (std::fabs(P[0]) + std::fabs(P[1]) + std::fabs(P[2]));
        }
        signed char side;
        if (std::fabs(s) > bound)
        {
          side = s < 0 ? 1 : -1;
        }
        else
        {
          const Id* q = this->FacePoints.data() + 4 * f;
          side = static_cast<signed char>(eyeSide(pt(q[0]), pt(q[1]), pt(q[2]), pt(q[3]), view));
        }
        this->Side[f] = side;
        acc += side == 0 ? 1 : 0;
      }
      return acc;
    },
    std::plus<Id>());

  // Roots: boundary cells, farthest centroid first.
  const Id nb = static_cast<Id>(this->BoundaryCells.size());
  this->RootOrder.resize(static_cast<size_t>(nb));
  tbb::parallel_for(tbb::blocked_range<Id>(0, nb, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const double* c = this->Centroids.data() + 3 * i;
      double key;
      if (!view.parallel)
      {
        const double dx = c[0] - view.eye[0], dy = c[1] - view.eye[1], dz = c[2] - view.eye[2];
        key = dx * dx + dy * dy + dz * dz;
      }
      else
      {
        key = c[0] * d[0] + c[1] * d[1] + c[2] * d[2];
      }
      this->RootOrder[i] = { -key, this->BoundaryCells[i] };
    }
  });
  std::sort(this->RootOrder.begin(), this->RootOrder.end());

  this->Color.assign(static_cast<size_t>(nt), 0);
  Id out = 0;
  Id backEdges = 0;
  Id roots = 0;
  auto visit = [&](Id root) {
    if (this->Color[root])
      return;
    ++roots;
    this->Stack.clear();
    this->Stack.emplace_back(root, 0);
    this->Color[root] = 1;
    while (!this->Stack.empty())
    {
      auto& top = this->Stack.back();
      const Id c = top.first;
      bool descended = false;
      while (top.second < 4)
      {
        const int f = top.second++;
        const Id face = this->CellFace[4 * c + f];
        if (face < 0)
          continue;
        const Id first = this->FaceCells[2 * face], second = this->FaceCells[2 * face + 1];
        const signed char side = this->Side[face];
        // The neighbour is behind c when the eye is on c's side.
        Id behind = -1;
        if (c == first && side > 0)
          behind = second;
        else if (c == second && side < 0)
          behind = first;
        if (behind < 0)
          continue;
        const unsigned char col = this->Color[behind];
        if (col == 1)
        {
          ++backEdges; // a cycle: break it here
          continue;
        }
        if (col == 2)
          continue;
        this->Color[behind] = 1;
        this->Stack.emplace_back(behind, 0);
        descended = true;
        break;
      }
      if (descended)
        continue;
      this->Color[c] = 2;
      order[out++] = c;
      this->Stack.pop_back();
    }
  };
  for (const auto& r : this->RootOrder)
    visit(r.second);
  for (Id c = 0; c < nt; ++c)
    visit(c);
  if (direction == SortDirection::FrontToBack)
    std::reverse(order, order + nt);
  if (stats)
  {
    stats->cyclesBroken = backEdges;
    stats->facesOnPlane = onPlane;
    stats->roots = roots;
  }
}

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
