// TetViz kernel: Marching Tetrahedra, the declarations its source files share
// (private to Kernel/src/contour, not installed):
//   MarchingTetrahedraCases.cpp     the 81-case table (thesis Figure 2.3), the mt:: API
//   MarchingTetrahedra.cpp          the extractor's set-up (orientation, edge owners,
//                                   packed records), the extract() entry points
//   MarchingTetrahedraExtract.cpp   pass 1: per-tet classification and triangles
//   MarchingTetrahedraAssembly.cpp  counts, vertex numbering, pass 2 (the output)
#pragma once

#include "tetviz/contour/IntervalTree.h"
#include "tetviz/contour/MarchingTetrahedra.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace tetviz
{
namespace mtdetail
{

// ---------------------------------------------------------------- case table
// Polygon corner codes: 0..5 = point on local edge k, 6..9 = grey vertex code-6.
constexpr std::uint8_t kGrey = 6;

struct CaseEntry
{
  std::uint8_t cls = 0;
  std::uint8_t size = 0; // 0, 3 or 4 polygon corners
  std::uint8_t poly[4] = { 0, 0, 0, 0 };
  std::int8_t faceVertex = -1; // class 5: the non-grey vertex (the face is opposite it)
};

// The 81 cases for a positive tet, oriented on a reference tet: the
// orientation of a facet relative to the tet's vertices is combinatorial
// (invariant under any orientation-preserving affine map and any values with
// the same signs), so one reference computation per case fixes it.
struct CaseTable
{
  CaseEntry entries[81];
  CaseTable();
};

// The table, built once (MarchingTetrahedraCases.cpp).
const CaseTable& caseTable();

// Three-value classification: 0 black (f < q), 1 grey (f == q), 2 white (f > q).
inline int classify(double f, double q)
{
  return f < q ? 0 : (f > q ? 2 : 1);
}

inline bool isNaN(double f)
{
  return f != f;
}

// Orientation[] mark of a tet with a point id out of range.
constexpr std::int8_t kBadTet = 2;

// ---------------------------------------------------------------- vertex slots
inline std::uint64_t edgeKey(Id e)
{
  return static_cast<std::uint64_t>(e) << 1;
}
inline std::uint64_t pointKey(Id p)
{
  return (static_cast<std::uint64_t>(p) << 1) | 1u;
}

// Slot table entries (one per edge, then one per point): epoch (23 bits) |
// extra flag (bit 40) | provisional vertex index (40 bits). The provisional
// index of an owned edge vertex is chunk << 20 | local index in the chunk;
// of an extra vertex (numbered serially), its index among the extras.
constexpr int kEpochShift = 41;
constexpr std::uint64_t kExtraFlag = std::uint64_t(1) << 40;
constexpr std::uint64_t kIndexMask = kExtraFlag - 1;
constexpr int kLocalBits = 20;
constexpr std::uint64_t kLocalMask = (std::uint64_t(1) << kLocalBits) - 1;
constexpr std::uint64_t kMaxEpoch = std::uint64_t(1) << 23;
constexpr Id kMaxGrain = Id(1) << 17; // 6 * grain owned vertices < 2^20
constexpr Id kMaxChunks = Id(1) << 20;
// A corner key with this bit holds its provisional vertex index already
// (resolved in pass 1 when the owner was met earlier in the same chunk).
constexpr std::uint64_t kResolved = std::uint64_t(1) << 63;

// Slots are written by the owner's chunk and may be read by other chunks of
// the same pass (which then only use a value stamped by their own chunk):
// relaxed atomic accesses on the plain array.
inline std::uint64_t loadSlot(const std::uint64_t* p)
{
  return __atomic_load_n(p, __ATOMIC_RELAXED);
}
inline void storeSlot(std::uint64_t* p, std::uint64_t v)
{
  __atomic_store_n(p, v, __ATOMIC_RELAXED);
}

// ---------------------------------------------------------------- chunk output
struct OwnedVertex
{
  Id a;
  Id b;
  double t;
};

// A growable array of trivial values without initialization and with an
// unchecked push: the hot loop reserves the worst case of a chunk first.
template <class T>
class PodBuffer
{
public:
  void reserve(std::size_t n)
  {
    if (n > this->Capacity)
    {
      std::unique_ptr<T[]> p(new T[n]);
      std::copy(this->Data.get(), this->Data.get() + this->Size, p.get());
      this->Data = std::move(p);
      this->Capacity = n;
    }
  }
  void push_back(const T& v) { this->Data[this->Size++] = v; }
  void clear() { this->Size = 0; }
  std::size_t size() const { return this->Size; }
  T* data() { return this->Data.get(); }
  const T* data() const { return this->Data.get(); }
  T& operator[](std::size_t i) { return this->Data[i]; }
  const T& operator[](std::size_t i) const { return this->Data[i]; }
  const T* begin() const { return this->Data.get(); }
  const T* end() const { return this->Data.get() + this->Size; }

private:
  std::unique_ptr<T[]> Data;
  std::size_t Size = 0;
  std::size_t Capacity = 0;
};

struct ChunkOut
{
  PodBuffer<std::uint64_t> keys;        // 3 per triangle: edge key 2e, point key 2p+1
  PodBuffer<Id> tets;                   // 1 per triangle
  PodBuffer<OwnedVertex> owned;         // the vertices this chunk creates
  std::vector<std::uint32_t> extraPos;  // positions in keys of the corners numbered serially
  MarchingTetrahedraStats stats;
  bool badCell = false;
  Id triBase = 0;                       // first triangle of the chunk (in the isovalue)
  Id vertexBase = 0;                    // first owned vertex of the chunk
  Id extraBegin = 0, extraEnd = 0;      // its range of extra vertices

  void clear()
  {
    this->keys.clear();
    this->tets.clear();
    this->owned.clear();
    this->extraPos.clear();
    this->stats = MarchingTetrahedraStats();
    this->badCell = false;
  }
};

// Runs f(c) for c in [0, n): inline for one chunk (no task overhead for
// small isosurfaces), else in parallel.
template <class F>
void forChunks(Id n, F&& f)
{
  if (n <= 0)
  {
    return;
  }
  if (n == 1)
  {
    f(Id(0));
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 1), [&](const tbb::blocked_range<Id>& r) {
    for (Id c = r.begin(); c < r.end(); ++c)
    {
      f(c);
    }
  });
}

} // namespace mtdetail

// ---------------------------------------------------------------- extractor scratch
// A nested class of MarchingTetrahedra: its member functions see the
// extractor's private state.
struct MarchingTetrahedra::Scratch
{
  std::vector<mtdetail::ChunkOut> chunks;
  std::vector<std::uint64_t> slot; // nEdges + nPoints entries, epoch-stamped
  std::uint64_t epoch = 0;
  std::vector<std::uint64_t> extraKeys;
  std::vector<Id> chunkVertexBase;
  // tree path: the active cells in ascending order
  std::vector<Id> cells;
  std::vector<std::uint64_t> bits; // all zero between calls
  std::vector<Id> sorted;
  std::vector<IntervalTree::CellRun> runs;

  // After pass 1 of isovalue q (index j, progress from f0 over fspan) left
  // nChunks chunks: the counts, the extra vertices, the sink's storage and
  // pass 2 (vertex positions, triangle corners, source tets, offsets)
  // (MarchingTetrahedraAssembly.cpp). `complete`: as in extractOne.
  void assemble(const MarchingTetrahedra& mt, double q, std::int32_t j, double f0, double fspan, Id nChunks,
    bool complete, IsosurfaceSink& sink, MarchingTetrahedraStats& stats, const Monitor& m);
};

} // namespace tetviz
