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
#include "tetviz/mesh/Geometry.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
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

/// Sign of det[p1-p0, p2-p0, p3-p0], exactly: the floating-point
/// determinant decides when it clears Shewchuk's orient3d error bound
/// (o3derrboundA; the differences are formed against p3 as in his
/// orient3dfast), otherwise CGAL's exact predicate does.
inline int orientationSign(const std::array<Vec3, 4>& P)
{
  const double adx = P[0][0] - P[3][0], bdx = P[1][0] - P[3][0], cdx = P[2][0] - P[3][0];
  const double ady = P[0][1] - P[3][1], bdy = P[1][1] - P[3][1], cdy = P[2][1] - P[3][1];
  const double adz = P[0][2] - P[3][2], bdz = P[1][2] - P[3][2], cdz = P[2][2] - P[3][2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  // Shewchuk's orient3d(a,b,c,d) is positive when d lies below the plane of
  // a,b,c seen counter-clockwise from above: it equals -det[b-a, c-a, d-a].
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
    (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) + (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  constexpr double eps = 1.1102230246251565e-16; // 2^-53
  const double errbound = (7.0 + 56.0 * eps) * eps * permanent;
  if (det > errbound)
    return -1; // orient3d > 0  <=>  det[b-a, c-a, d-a] < 0
  if (-det > errbound)
    return 1;
  return orientationExact(P[0], P[1], P[2], P[3]);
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
  /// Capacity for n values, growing geometrically (for pushes of unknown total).
  void ensure(std::size_t n)
  {
    if (n > this->Capacity)
    {
      this->reserve(std::max<std::size_t>(n, std::max<std::size_t>(2 * this->Capacity, 256)));
    }
  }
  void push_back(const T& v) { this->Data[this->Size++] = v; }
  void clear() { this->Size = 0; }
  /// n values (n <= capacity(); new ones uninitialised).
  void setSize(std::size_t n) { this->Size = n; }
  std::size_t size() const { return this->Size; }
  std::size_t capacity() const { return this->Capacity; }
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

/// NormalMode::TriangleAverage for one isovalue's block, after its points
/// and triangles are written: blk.normals / blk.normalsFloat (one of them
/// non-null) = the normalized sum of the unit normals of the block's nTri
/// triangles around each of its nV vertices (vtkContour3DLinearGrid's
/// normals), summed in triangle order. MarchingTetrahedraNormals.cpp.
void triangleAverageNormals(const IsosurfaceBlock& blk, Id nTri, Id nV);

/// NormalMode::Gradients for vertex v of a block (both extraction paths):
/// the gradients ga, gb of the edge's ends interpolated at t and normalized
/// (0 where they cancel), into blk.normals or blk.normalsFloat.
inline void writeGradientNormal(const IsosurfaceBlock& blk, Id v, const double* ga, const double* gb, double t)
{
  double nrm[3];
  for (int c = 0; c < 3; ++c)
  {
    nrm[c] = (1.0 - t) * ga[c] + t * gb[c];
  }
  const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  for (int c = 0; c < 3; ++c)
  {
    const double o = len > 0 ? nrm[c] / len : 0.0;
    if (blk.normals)
      blk.normals[3 * v + c] = o;
    else
      blk.normalsFloat[3 * v + c] = static_cast<float>(o);
  }
}

/// Adds the counters of one chunk to the totals (both extraction paths).
inline void addStats(MarchingTetrahedraStats& s, const MarchingTetrahedraStats& t)
{
  s.cellsProcessed += t.cellsProcessed;
  for (int i = 0; i < 6; ++i)
  {
    s.cellsPerClass[i] += t.cellsPerClass[i];
  }
  s.skippedNaN += t.skippedNaN;
  s.droppedDegenerate += t.droppedDegenerate;
  s.droppedZeroArea += t.droppedZeroArea;
  s.faceThesisRule += t.faceThesisRule;
  s.faceBoundary += t.faceBoundary;
  s.facePlateau += t.facePlateau;
  s.faceExtremumEmitted += t.faceExtremumEmitted;
  s.faceExtremumSkipped += t.faceExtremumSkipped;
  s.faceNonManifold += t.faceNonManifold;
  s.faceEmitted += t.faceEmitted;
}

/// Whether the triangle (ia, ib, ic) of a tet's polygon is dropped (and
/// counted in stats): two of its corners the same isosurface vertex (corner
/// keys k), or, in a zero-volume tet (flat; corner positions cp), a zero
/// cross product of its edges (distinct corners that coincide or are
/// collinear). Both extractors (MarchingTetrahedraExtract.cpp, ...Direct.cpp).
inline bool droppedTriangle(const std::uint64_t k[], const Vec3 cp[], bool flat, int ia, int ib, int ic,
  MarchingTetrahedraStats& stats)
{
  if (k[ia] == k[ib] || k[ib] == k[ic] || k[ia] == k[ic])
  {
    ++stats.droppedDegenerate;
    return true;
  }
  if (flat)
  {
    const Vec3 n = cross(sub(cp[ib], cp[ia]), sub(cp[ic], cp[ia]));
    if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0)
    {
      ++stats.droppedZeroArea;
      return true;
    }
  }
  return false;
}

/// A four-vertex cut (class 3 of thesis Figure 2.3) as two triangles: along
/// the shorter diagonal when `shortest` (point(c) gives the position of the
/// polygon's vertex c), else along 0-2. emitTri(a, b, c) takes polygon
/// vertex indices.
template <class Point, class Emit>
inline void emitQuad(bool shortest, Point&& point, Emit&& emitTri)
{
  bool diag02 = true;
  if (shortest)
  {
    Vec3 p[4];
    for (int c = 0; c < 4; ++c)
    {
      p[c] = point(c);
    }
    const Vec3 d02 = sub(p[2], p[0]);
    const Vec3 d13 = sub(p[3], p[1]);
    diag02 = dot(d02, d02) <= dot(d13, d13);
  }
  if (diag02)
  {
    emitTri(0, 1, 2);
    emitTri(0, 2, 3);
  }
  else
  {
    emitTri(1, 2, 3);
    emitTri(1, 3, 0);
  }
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
