#include "tetviz/mesh/Adjacency.h"

#include "tetviz/mesh/LargeBuffer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <utility>

namespace tetviz
{
namespace
{
inline void sortedFace(const Id* v, int f, Id out[3])
{
  Id a = v[kTetFace[f][0]], b = v[kTetFace[f][1]], c = v[kTetFace[f][2]];
  if (a > b)
    std::swap(a, b);
  if (b > c)
    std::swap(b, c);
  if (a > b)
    std::swap(a, b);
  out[0] = a;
  out[1] = b;
  out[2] = c;
}

inline std::uint64_t mix(std::uint64_t h)
{
  // splitmix64 finalizer
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

inline std::uint64_t hashFace(const Id k[3])
{
  return mix(static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ULL ^
    mix(static_cast<std::uint64_t>(k[1]) + 0x632BE59BD9B4E019ULL) ^
    (static_cast<std::uint64_t>(k[2]) << 1));
}
} // namespace

FaceAdjacency buildFaceAdjacency(const TetsView& tets, Id numberOfPoints, const Monitor& m)
{
  (void)numberOfPoints;
  FaceAdjacency adj;
  const Id nt = tets.count;
  adj.neighbors.assign(static_cast<size_t>(4 * nt), FaceAdjacency::kBoundary);
  if (nt == 0)
  {
    return adj;
  }
  // Open addressing over face references (4*t+f); the key (sorted triple) is
  // recomputed from the tets. Each slot packs the reference (low 40 bits)
  // with 24 bits of the hash, which avoid most recomputations. The capacity
  // exceeds 4*nt, the most distinct faces there can be, so probing ends; a
  // conforming mesh has about 2*nt faces, a load factor below one half.
  if (4 * nt >= (Id(1) << 40))
  {
    throw Error("face adjacency: too many tetrahedra");
  }
  std::uint64_t capacity = 1;
  while (capacity <= static_cast<std::uint64_t>(4 * nt))
  {
    capacity <<= 1;
  }
  const std::uint64_t mask = capacity - 1;
  constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  constexpr std::uint64_t kRefMask = (std::uint64_t(1) << 40) - 1;
  // (LargeBuffer: its first touch, the fill, on huge pages where the system
  // has them; a table of 8M slots is 64 MB.)
  LargeBuffer<std::uint64_t> slot;
  slot.reserve(static_cast<std::size_t>(capacity));
  std::fill(slot.data(), slot.data() + capacity, kEmpty);

  ProgressTicker ticker(m, "face adjacency", nt);
  Id internal = 0;
  for (Id t = 0; t < nt; ++t)
  {
    ticker.tick(t);
    const Id* v = tets[t];
    for (int f = 0; f < 4; ++f)
    {
      Id key[3];
      sortedFace(v, f, key);
      const std::uint64_t h = hashFace(key);
      const std::uint64_t tg = (h >> 40) << 40;
      std::uint64_t i = h & mask;
      const Id ref = 4 * t + f;
      for (;;)
      {
        const std::uint64_t word = slot[i];
        if (word == kEmpty)
        {
          slot[i] = tg | static_cast<std::uint64_t>(ref);
          break;
        }
        if ((word & ~kRefMask) == tg)
        {
          const Id s = static_cast<Id>(word & kRefMask);
          Id other[3];
          sortedFace(tets[s / 4], static_cast<int>(s % 4), other);
          if (other[0] == key[0] && other[1] == key[1] && other[2] == key[2])
          {
            Id& ns = adj.neighbors[s];
            if (ns == FaceAdjacency::kBoundary)
            {
              ns = t;
              adj.neighbors[ref] = s / 4;
              ++internal;
            }
            else
            {
              // third (or later) tet on this face: the face is non-manifold
              if (ns >= 0)
              {
                const Id partner = ns;
                for (int g = 0; g < 4; ++g)
                {
                  if (adj.neighbors[4 * partner + g] == s / 4)
                  {
                    Id pk[3];
                    sortedFace(tets[partner], g, pk);
                    if (pk[0] == key[0] && pk[1] == key[1] && pk[2] == key[2])
                    {
                      adj.neighbors[4 * partner + g] = FaceAdjacency::kNonManifold;
                      break;
                    }
                  }
                }
                ns = FaceAdjacency::kNonManifold;
                --internal;
                adj.nonManifoldFaces.push_back({ key[0], key[1], key[2] });
              }
              adj.neighbors[ref] = FaceAdjacency::kNonManifold;
            }
            break;
          }
        }
        i = (i + 1) & mask;
      }
    }
  }
  adj.numberOfInternalFaces = internal;
  adj.numberOfBoundaryFaces = static_cast<Id>(
    std::count(adj.neighbors.begin(), adj.neighbors.end(), FaceAdjacency::kBoundary));
  ticker.done();
  return adj;
}

std::vector<FaceRef> boundaryFaces(const FaceAdjacency& adj)
{
  std::vector<FaceRef> out;
  out.reserve(static_cast<size_t>(adj.numberOfBoundaryFaces));
  const Id n = static_cast<Id>(adj.neighbors.size());
  for (Id r = 0; r < n; ++r)
  {
    if (adj.neighbors[r] == FaceAdjacency::kBoundary)
    {
      out.push_back({ r / 4, static_cast<int>(r % 4) });
    }
  }
  return out;
}

VertexStars buildVertexStars(const TetsView& tets, Id numberOfPoints, const Monitor& m)
{
  VertexStars s;
  s.offsets.assign(static_cast<size_t>(numberOfPoints + 1), 0);
  const Id nt = tets.count;
  // a tet with a repeated vertex is listed once in that vertex's star: at
  // the vertex's first place in the tet
  auto firstPlace = [](const Id* v, int k) {
    for (int j = 0; j < k; ++j)
      if (v[j] == v[k])
        return false;
    return true;
  };
  for (Id t = 0; t < nt; ++t)
  {
    const Id* v = tets[t];
    for (int k = 0; k < 4; ++k)
    {
      if (firstPlace(v, k))
        ++s.offsets[v[k] + 1];
    }
  }
  for (Id i = 0; i < numberOfPoints; ++i)
  {
    s.offsets[i + 1] += s.offsets[i];
  }
  s.tets.resize(static_cast<size_t>(s.offsets[numberOfPoints]));
  std::vector<Id> fill(s.offsets.begin(), s.offsets.end() - 1);
  ProgressTicker ticker(m, "vertex stars", nt);
  for (Id t = 0; t < nt; ++t)
  {
    ticker.tick(t);
    const Id* v = tets[t];
    for (int k = 0; k < 4; ++k)
    {
      if (firstPlace(v, k))
        s.tets[fill[v[k]]++] = t;
    }
  }
  ticker.done();
  return s;
}

EdgeTable buildEdgeTable(const TetsView& tets, Id numberOfPoints, const Monitor& m)
{
  EdgeTable e;
  const Id nt = tets.count;
  e.tetEdges.assign(static_cast<size_t>(6 * nt), -1);
  // 1. Bucket the larger endpoint of every tet edge by its smaller endpoint
  //    (counting sort). 2. Deduplicate each bucket in place (a bucket holds
  //    the edge uses of one vertex, a few dozen: a short linear search), in
  //    parallel. 3. Number the distinct edges bucket after bucket. 4. Look
  //    every tet edge up in its bucket, in parallel. Linear time, no
  //    comparison sort, no hashing; ids are grouped by the smaller endpoint,
  //    in first-use order within a group, the same for any thread count.
  std::vector<Id> offsets(static_cast<size_t>(numberOfPoints + 1), 0);
  for (Id t = 0; t < nt; ++t)
  {
    const Id* v = tets[t];
    for (int k = 0; k < 6; ++k)
    {
      ++offsets[std::min(v[kTetEdge[k][0]], v[kTetEdge[k][1]]) + 1];
    }
  }
  for (Id i = 0; i < numberOfPoints; ++i)
  {
    offsets[i + 1] += offsets[i];
  }
  m.checkAbort();
  m.report(0.2, "edge table");
  std::vector<Id> other(static_cast<size_t>(offsets[numberOfPoints]));
  {
    std::vector<Id> fill(offsets.begin(), offsets.end() - 1);
    for (Id t = 0; t < nt; ++t)
    {
      const Id* v = tets[t];
      for (int k = 0; k < 6; ++k)
      {
        const Id a = v[kTetEdge[k][0]], b = v[kTetEdge[k][1]];
        other[fill[std::min(a, b)]++] = std::max(a, b);
      }
    }
  }
  m.checkAbort();
  m.report(0.45, "edge table");
  std::vector<Id> first(static_cast<size_t>(numberOfPoints + 1), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, numberOfPoints, 2048), [&](const tbb::blocked_range<Id>& r) {
    for (Id a = r.begin(); a != r.end(); ++a)
    {
      Id* b0 = other.data() + offsets[a];
      Id* b1 = other.data() + offsets[a + 1];
      Id* end = b0; // distinct prefix [b0, end)
      for (Id* it = b0; it != b1; ++it)
      {
        if (std::find(b0, end, *it) == end)
          *end++ = *it;
      }
      first[a + 1] = static_cast<Id>(end - b0);
    }
  });
  std::vector<Id> distinct(first.begin() + 1, first.end()); // per-bucket distinct counts
  for (Id i = 0; i < numberOfPoints; ++i)
  {
    first[i + 1] += first[i];
  }
  m.checkAbort();
  m.report(0.65, "edge table");
  e.endpoints.resize(static_cast<size_t>(2 * first[numberOfPoints]));
  tbb::parallel_for(tbb::blocked_range<Id>(0, numberOfPoints, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id a = r.begin(); a != r.end(); ++a)
    {
      const Id* b0 = other.data() + offsets[a];
      for (Id k = 0; k < distinct[a]; ++k)
      {
        e.endpoints[2 * (first[a] + k)] = a;
        e.endpoints[2 * (first[a] + k) + 1] = b0[k];
      }
    }
  });
  m.checkAbort();
  m.report(0.75, "edge table");
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const Id* v = tets[t];
      for (int k = 0; k < 6; ++k)
      {
        const Id x = v[kTetEdge[k][0]], y = v[kTetEdge[k][1]];
        const Id a = std::min(x, y), b = std::max(x, y);
        const Id* b0 = other.data() + offsets[a];
        e.tetEdges[6 * t + k] = first[a] + static_cast<Id>(std::find(b0, b0 + distinct[a], b) - b0);
      }
    }
  });
  m.report(1.0, "edge table");
  return e;
}

} // namespace tetviz
