// Visibility ordering, the per-frame power-diagram sort: the lifted plane of
// every cell evaluated at the eye (or the limit for a parallel projection),
// in parallel, then an LSD radix sort on the doubles. See VisibilitySort.h.
#include "VisibilitySortInternal.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace tetviz
{
namespace
{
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

} // namespace

using visibility::normalized;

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

} // namespace tetviz
