// TetViz kernel, private: the data of the direct Marching Tetrahedra scan
// (MarchingTetrahedraDirect.cpp): occurrences of crossed edges, the edge
// table, per-chunk results, and the scratch memory kept between calls
// (MarchingTetrahedraDirectScratch.cpp).
#pragma once

#include "MarchingTetrahedraInternal.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace tetviz
{
namespace mtdirect
{
using namespace mtdetail;

constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);
constexpr std::uint32_t kNoOwner = ~std::uint32_t(0);
constexpr std::uint32_t kExtraTag = kNoOwner - 1; // best of an edge numbered as an extra
constexpr std::uint64_t kPointCorner = std::uint64_t(1) << 63;
constexpr std::uint32_t kMayOwn = 1; // Occurrence::flags
constexpr std::uint32_t kOwner = 2;

struct Occurrence
{
  std::uint64_t key; // a << 32 | b, a < b
  Id a, b;
  double t;
  std::uint32_t flags; // kMayOwn: in a non-flat tet; kOwner: the edge's owner (pass C)
  std::uint32_t slot;  // in the edge table (pass B)
};

// One crossed edge in the table: its key, its owner (the smallest global
// occurrence index of a non-flat tet, by atomic min) and its vertex id.
struct EdgeSlot
{
  std::uint64_t key;
  std::uint32_t best;
  std::uint32_t vid;
};

struct GreyFace
{
  Id key[3]; // sorted point ids
  Id tet;
  int other; // class of the tet's fourth vertex: 0 black, 1 grey, 2 white, 3 NaN
  bool operator<(const GreyFace& o) const
  {
    if (key[0] != o.key[0])
      return key[0] < o.key[0];
    if (key[1] != o.key[1])
      return key[1] < o.key[1];
    if (key[2] != o.key[2])
      return key[2] < o.key[2];
    return tet < o.tet;
  }
};

struct PendingFace
{
  Id key[3];
  Id tet;
  std::int64_t tri; // triangle index in the chunk, -1: dropped as degenerate
  bool white;
};

struct DirectChunk
{
  PodBuffer<std::uint64_t> corners; // 3 per triangle: occurrence index, or kPointCorner | point
  PodBuffer<Id> tets;               // 1 per triangle; -1: class-5 facet not emitted
  PodBuffer<Occurrence> occ;
  std::vector<std::uint32_t> extraPos; // corners that may be extras (grey points, flat tets)
  std::vector<GreyFace> faces;
  std::vector<PendingFace> pending;
  MarchingTetrahedraStats stats;
  bool bad = false;
  Id triBase = 0, vertexBase = 0, owners = 0;
  std::uint32_t occBase = 0; // global index of occ[0]

  void clear()
  {
    this->corners.clear();
    this->tets.clear();
    this->occ.clear();
    this->extraPos.clear();
    this->faces.clear();
    this->pending.clear();
    this->stats = MarchingTetrahedraStats();
    this->bad = false;
    this->triBase = this->vertexBase = this->owners = 0;
    this->occBase = 0;
  }
};

// The contributions of a chunk of tets to the gradients of the marked
// points (gradientsAt), in tet order: point (compact index), the solid angle
// at it, the tet's gradient (3 per). The touched tets (a marked corner) and
// the terms pass through small structure-of-arrays batches for the batched
// geometry (tetGradients, solidAngleTermsBatch).
struct GradientChunk
{
  PodBuffer<std::uint32_t> point;
  PodBuffer<double> num, g;

  void clear()
  {
    this->point.clear();
    this->num.clear();
    this->g.clear();
  }
  std::uint64_t bytes() const
  {
    return 4 * this->point.capacity() + 8 * (this->num.capacity() + this->g.capacity());
  }
};

struct GradientScratch
{
  std::vector<std::uint8_t> marked; // one per point, all 0 between runs (unless dirty)
  bool dirty = false;
  std::vector<Id> index; // compact index of a marked point
  std::vector<Id> points; // the marked points
  std::vector<Id> blockCount;
  std::vector<GradientChunk> per;
  std::vector<double> grad;

  std::uint64_t bytes() const
  {
    std::uint64_t b = marked.capacity() + 8 * (index.capacity() + points.capacity() + grad.capacity());
    for (const auto& chunk : per)
      b += chunk.bytes();
    return b;
  }
};

// The memory of a run (chunk buffers, the edge table), kept by the calling
// thread between calls: a first isosurface otherwise spends much of its
// time faulting in fresh pages (measured: the table alone, about a third of
// the run on Blunt Fin). Buffers beyond kKeepBytes are released after the
// run; a nested call on the same thread (a TBB task stealing another
// isosurface while waiting) gets scratch of its own.
struct DirectScratch
{
  std::vector<DirectChunk> chunks;
  std::unique_ptr<EdgeSlot[]> slots;
  std::uint64_t slotCapacity = 0;
  GradientScratch gradients;
  bool inUse = false;
};

constexpr std::uint64_t kKeepBytes = std::uint64_t(64) << 20;

class ScratchLease
{
public:
  ScratchLease();
  ~ScratchLease();
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  DirectScratch& get() { return *this->Scratch; }

private:
  DirectScratch Own;
  DirectScratch* Shared = nullptr;
  DirectScratch* Scratch = nullptr;
};

// The first n chunks of the scratch.
struct ChunkSpan
{
  DirectChunk* first;
  std::size_t n;
  DirectChunk* begin() const { return first; }
  DirectChunk* end() const { return first + n; }
  DirectChunk& operator[](Id c) const { return first[c]; }
};

inline std::uint64_t hashKey(std::uint64_t k)
{
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

inline void sort3(Id k[3])
{
  if (k[0] > k[1])
    std::swap(k[0], k[1]);
  if (k[1] > k[2])
    std::swap(k[1], k[2]);
  if (k[0] > k[1])
    std::swap(k[0], k[1]);
}

/// Makes gs.marked all zero for np points (after a run that stopped
/// between marking and gradientsAt, or a larger mesh), and sets gs.dirty
/// until gradientsAt takes the marks back.
void prepareMarks(GradientScratch& gs, Id np);

/// Marks point p (the endpoints of the crossed edges are marked from several
/// threads: a relaxed store of the same value).
inline void markPoint(std::uint8_t* marked, Id p)
{
  __atomic_store_n(marked + p, std::uint8_t(1), __ATOMIC_RELAXED);
}

/// The vertex gradients (tetviz::vertexGradients, default options) of the
/// points marked in gs.marked, into gs.grad (3 per marked point, in
/// gs.points order: ascending point id; gs.index maps a point to its place);
/// the same per-tet gradients and solid angles (batched: tetGradients,
/// solidAngleTermsBatch, solidAnglesFromTerms), summed in ascending tet
/// order per point: bitwise the same values, for any number of threads.
/// Clears the marks (gs.dirty false) before it returns.
void gradientsAt(const MeshView& mesh, GradientScratch& gs);

} // namespace mtdirect
} // namespace tetviz
