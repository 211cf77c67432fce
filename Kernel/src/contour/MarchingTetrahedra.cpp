// TetViz kernel: Marching Tetrahedra with three-value classification
// (thesis section 2.2, Figures 2.3 and 2.4).
#include "tetviz/contour/MarchingTetrahedra.h"

#include "tetviz/mesh/Geometry.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

namespace tetviz
{
namespace
{

// Polygon corner codes: 0..5 = point on local edge k, 6..9 = grey vertex code-6.
constexpr std::uint8_t kGrey = 6;

struct CaseEntry
{
  std::uint8_t cls = 0;
  std::uint8_t size = 0; // 0, 3 or 4 polygon corners
  std::uint8_t poly[4] = { 0, 0, 0, 0 };
  std::int8_t faceVertex = -1; // class 5: the non-grey vertex (the face is opposite it)
};

int localEdge(int i, int j)
{
  for (int k = 0; k < 6; ++k)
  {
    if ((kTetEdge[k][0] == i && kTetEdge[k][1] == j) || (kTetEdge[k][0] == j && kTetEdge[k][1] == i))
    {
      return k;
    }
  }
  return -1;
}

// The 81 cases for a positive tet, oriented on a reference tet: the
// orientation of a facet relative to the tet's vertices is combinatorial
// (invariant under any orientation-preserving affine map and any values with
// the same signs), so one reference computation per case fixes it.
struct CaseTable
{
  CaseEntry entries[81];

  CaseTable()
  {
    const Vec3 P[4] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }; // positive
    for (int c = 0; c < 81; ++c)
    {
      int cl[4];
      int black[4], grey[4], white[4];
      int nb = 0, ng = 0, nw = 0;
      for (int i = 0, p = 1; i < 4; ++i, p *= 3)
      {
        cl[i] = (c / p) % 3;
        if (cl[i] == 0)
          black[nb++] = i;
        else if (cl[i] == 1)
          grey[ng++] = i;
        else
          white[nw++] = i;
      }
      CaseEntry& e = this->entries[c];
      auto edge = [](int i, int j) { return static_cast<std::uint8_t>(localEdge(i, j)); };
      auto g = [](int i) { return static_cast<std::uint8_t>(kGrey + i); };
      if (ng == 0 && (nb == 1 || nw == 1))
      {
        // class 1: the lone vertex and its three edges
        const int lone = nb == 1 ? black[0] : white[0];
        e.cls = 1;
        e.size = 3;
        int k = 0;
        for (int i = 0; i < 4; ++i)
        {
          if (i != lone)
          {
            e.poly[k++] = edge(lone, i);
          }
        }
      }
      else if (ng == 0 && nb == 2)
      {
        // class 2: quad B1A1, B1A2, B2A2, B2A1 (consecutive corners share a face)
        e.cls = 2;
        e.size = 4;
        e.poly[0] = edge(black[0], white[0]);
        e.poly[1] = edge(black[0], white[1]);
        e.poly[2] = edge(black[1], white[1]);
        e.poly[3] = edge(black[1], white[0]);
      }
      else if (ng == 1 && nb > 0 && nw > 0)
      {
        // class 3: grey vertex + the two edges of the lone vertex to the pair
        e.cls = 3;
        e.size = 3;
        const bool loneBlack = nb == 1;
        const int lone = loneBlack ? black[0] : white[0];
        const int* pair = loneBlack ? white : black;
        e.poly[0] = g(grey[0]);
        e.poly[1] = edge(lone, pair[0]);
        e.poly[2] = edge(lone, pair[1]);
      }
      else if (ng == 2 && nb == 1 && nw == 1)
      {
        // class 4: grey edge + the black-white edge
        e.cls = 4;
        e.size = 3;
        e.poly[0] = g(grey[0]);
        e.poly[1] = g(grey[1]);
        e.poly[2] = edge(black[0], white[0]);
      }
      else if (ng == 3)
      {
        // class 5: the face opposite the non-grey vertex
        e.cls = 5;
        e.size = 3;
        e.poly[0] = g(grey[0]);
        e.poly[1] = g(grey[1]);
        e.poly[2] = g(grey[2]);
        e.faceVertex = static_cast<std::int8_t>(nb == 1 ? black[0] : white[0]);
      }
      else
      {
        e.cls = 0; // empty, touching vertex/edge, or all grey
        e.size = 0;
        continue;
      }
      // Orientation: the normal must point to the white side.
      auto pos = [&](std::uint8_t code) -> Vec3 {
        if (code >= kGrey)
        {
          return P[code - kGrey];
        }
        return scale(add(P[kTetEdge[code][0]], P[kTetEdge[code][1]]), 0.5);
      };
      const Vec3 p0 = pos(e.poly[0]);
      const Vec3 n = cross(sub(pos(e.poly[1]), p0), sub(pos(e.poly[2]), p0));
      int ref = -1;
      for (int i = 0; i < 4 && ref < 0; ++i)
      {
        if (cl[i] != 1)
        {
          ref = i;
        }
      }
      const double side = dot(n, sub(P[ref], p0)) * (cl[ref] == 2 ? 1.0 : -1.0);
      if (side < 0)
      {
        if (e.size == 3)
        {
          std::swap(e.poly[1], e.poly[2]);
        }
        else
        {
          std::swap(e.poly[1], e.poly[3]);
        }
      }
    }
  }
};

const CaseTable& caseTable()
{
  static const CaseTable table;
  return table;
}

inline int classify(double f, double q)
{
  return f < q ? 0 : (f > q ? 2 : 1);
}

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

void addStats(MarchingTetrahedraStats& s, const MarchingTetrahedraStats& t)
{
  s.cellsProcessed += t.cellsProcessed;
  for (int i = 0; i < 6; ++i)
  {
    s.cellsPerClass[i] += t.cellsPerClass[i];
  }
  s.skippedNaN += t.skippedNaN;
  s.droppedDegenerate += t.droppedDegenerate;
  s.faceThesisRule += t.faceThesisRule;
  s.faceBoundary += t.faceBoundary;
  s.facePlateau += t.facePlateau;
  s.faceExtremumEmitted += t.faceExtremumEmitted;
  s.faceExtremumSkipped += t.faceExtremumSkipped;
  s.faceNonManifold += t.faceNonManifold;
  s.faceEmitted += t.faceEmitted;
}

inline bool isNaN(double f)
{
  return f != f;
}

/// Sign of det[p1-p0, p2-p0, p3-p0], exactly: the floating-point
/// determinant decides when it clears Shewchuk's orient3d error bound
/// (o3derrboundA; the differences are formed against p3 as in his
/// orient3dfast), otherwise CGAL's exact predicate does.
constexpr std::int8_t kBadTet = 2; // Orientation[] mark of a tet with a point id out of range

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

} // namespace

// ---------------------------------------------------------------- case table API
namespace mt
{
int caseIndex(const double f[4], double q)
{
  int c = 0;
  for (int i = 0, p = 1; i < 4; ++i, p *= 3)
  {
    if (isNaN(f[i]))
    {
      return -1;
    }
    c += classify(f[i], q) * p;
  }
  return c;
}

int caseClass(int c)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::caseClass: case index out of range");
  }
  return caseTable().entries[c].cls;
}

int caseTriangleCount(int c)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::caseTriangleCount: case index out of range");
  }
  const CaseEntry& e = caseTable().entries[c];
  return e.size == 4 ? 2 : (e.size == 3 ? 1 : 0);
}

int casePolygon(int c, int corners[4], int* faceVertex)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::casePolygon: case index out of range");
  }
  const CaseEntry& e = caseTable().entries[c];
  for (int k = 0; k < 4; ++k)
  {
    corners[k] = k < e.size ? e.poly[k] : -1;
  }
  if (faceVertex)
  {
    *faceVertex = e.faceVertex;
  }
  return e.size;
}
} // namespace mt


// ---------------------------------------------------------------- extractor
struct MarchingTetrahedra::Scratch
{
  std::vector<ChunkOut> chunks;
  std::vector<std::uint64_t> slot; // nEdges + nPoints entries, epoch-stamped
  std::uint64_t epoch = 0;
  std::vector<std::uint64_t> extraKeys;
  std::vector<Id> chunkVertexBase;
  // tree path: the active cells in ascending order
  std::vector<Id> cells;
  std::vector<std::uint64_t> bits; // all zero between calls
  std::vector<Id> sorted;
  std::vector<IntervalTree::CellRun> runs;
};

MarchingTetrahedra::~MarchingTetrahedra() = default;

MarchingTetrahedra::MarchingTetrahedra(const MeshView& mesh, const EdgeTable& edges, const FaceAdjacency* adjacency)
  : Mesh(mesh)
  , Edges(edges)
  , Adjacency(adjacency)
  , Work(new Scratch)
{
  const Id nt = mesh.numberOfTets();
  if (!mesh.hasScalars())
  {
    throw Error("MarchingTetrahedra: the mesh has no scalars");
  }
  if (mesh.scalars.size() < mesh.numberOfPoints())
  {
    throw Error("MarchingTetrahedra: fewer scalars than points");
  }
  if (static_cast<Id>(edges.tetEdges.size()) != 6 * nt)
  {
    throw Error("MarchingTetrahedra: the edge table does not match the mesh");
  }
  if (adjacency && static_cast<Id>(adjacency->neighbors.size()) != 4 * nt)
  {
    throw Error("MarchingTetrahedra: the face adjacency does not match the mesh");
  }
  const Id ne = edges.numberOfEdges();
  // Exact orientation of every tet, once: the case table is for positive
  // tets (negative ones get their triangles reversed), and only zero-volume
  // tets can yield geometrically degenerate triangles (checked per triangle).
  this->Orientation.assign(static_cast<std::size_t>(nt), 1);
  const Id np = mesh.numberOfPoints();
  std::vector<std::uint8_t> usable(static_cast<std::size_t>(nt), 0); // may own edges
  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        const Id* v = mesh.tets[t];
        if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0 || v[0] >= np || v[1] >= np || v[2] >= np || v[3] >= np)
        {
          this->Orientation[t] = kBadTet; // reported as a bad cell by the extraction
          continue;
        }
        const std::array<Vec3, 4> P = mesh.corners(t);
        this->Orientation[t] = static_cast<std::int8_t>(orientationSign(P));
        bool nan = false;
        for (int k = 0; k < 4; ++k)
        {
          nan = nan || isNaN(static_cast<double>(s[v[k] * stride + comp]));
        }
        usable[t] = this->Orientation[t] != 0 && !nan;
      }
    });
  });
  // Edge owners: the smallest usable (non-flat, no NaN, valid) tet around
  // each edge. Such a tet is active whenever the edge is crossed, so it
  // creates the edge's vertex; every other tet finds it in the slot table.
  std::unique_ptr<std::atomic<Id>[]> owner(new std::atomic<Id>[static_cast<std::size_t>(std::max<Id>(ne, 1))]);
  tbb::parallel_for(tbb::blocked_range<Id>(0, ne, 16384), [&](const tbb::blocked_range<Id>& r) {
    for (Id e = r.begin(); e != r.end(); ++e)
      owner[e].store(nt, std::memory_order_relaxed);
  });
  const Id* te = edges.tetEdges.data();
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      if (!usable[t])
        continue;
      for (int k = 0; k < 6; ++k)
      {
        const Id e = te[6 * t + k];
        if (e < 0 || e >= ne)
          continue;
        Id cur = owner[e].load(std::memory_order_relaxed);
        while (t < cur && !owner[e].compare_exchange_weak(cur, t, std::memory_order_relaxed))
        {
        }
      }
    }
  });
  this->EdgeMasks.assign(static_cast<std::size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      std::uint16_t m = 0;
      for (int k = 0; k < 6; ++k)
      {
        const Id e = te[6 * t + k];
        if (e < 0 || e >= ne)
          continue;
        const Id o = owner[e].load(std::memory_order_relaxed);
        if (o < nt)
        {
          m |= static_cast<std::uint16_t>(1u << (8 + k));
          if (o == t)
            m |= static_cast<std::uint16_t>(1u << k);
        }
      }
      this->EdgeMasks[t] = m;
    }
  });
  // Packed per-tet records for the extraction's hot loop (vertices, edge ids,
  // orientation and edge masks in 32 bytes instead of four arrays), when
  // every id fits in 32 bits: one memory access per active cell, two records
  // per cache line.
  static_assert(sizeof(TetRecord) == 32, "TetRecord must be 32 bytes");
  if (np < (Id(1) << 32) && ne < (Id(1) << 32))
  {
    this->Packed.resize(static_cast<std::size_t>(nt));
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        TetRecord& rec = this->Packed[t];
        rec = TetRecord();
        const Id* v = mesh.tets[t];
        const Id* e = edges.tetEdges.data() + 6 * t;
        bool wide = this->Orientation[t] == kBadTet;
        Id e0 = e[0];
        for (int k = 1; k < 6; ++k)
          e0 = std::min(e0, e[k]);
        wide = wide || e0 < 0;
        if (!wide)
        {
          rec.v0 = static_cast<std::uint32_t>(v[0]);
          rec.e0 = static_cast<std::uint32_t>(e0);
          for (int k = 1; k < 4; ++k)
          {
            const Id d = v[k] - v[0];
            wide = wide || d < -32768 || d > 32767;
            rec.dv[k - 1] = static_cast<std::int16_t>(d);
          }
          for (int k = 0; k < 6; ++k)
          {
            const Id d = e[k] - e0;
            wide = wide || d > 65535;
            rec.de[k] = static_cast<std::uint16_t>(d);
          }
        }
        rec.orientation = this->Orientation[t];
        rec.masks = this->EdgeMasks[t];
        rec.wide = wide ? 1 : 0;
      }
    });
  }
}

void MarchingTetrahedra::checkGradients() const
{
  if (this->Gradients && static_cast<Id>(this->Gradients->size()) != 3 * this->Mesh.numberOfPoints())
  {
    throw Error("MarchingTetrahedra: gradients must have 3 values per point");
  }
}

namespace
{
// The Isosurface as a sink: appends every isovalue's block to its vectors.
class VectorSink : public IsosurfaceSink
{
public:
  VectorSink(Isosurface& out, bool sources, bool normals, std::size_t values)
    : Out(out)
    , Sources(sources)
    , Normals(normals)
  {
    out = Isosurface();
    out.triangleOffsets.reserve(values + 1);
    out.vertexOffsets.reserve(values + 1);
    out.triangleOffsets.push_back(0);
    out.vertexOffsets.push_back(0);
  }

  IsosurfaceBlock allocate(std::int32_t j, Id nTri, Id nV) override
  {
    Isosurface& o = this->Out;
    const Id t0 = o.numberOfTriangles(), v0 = o.numberOfPoints();
    o.triangles.resize(static_cast<std::size_t>(3 * (t0 + nTri)));
    o.triangleTet.resize(static_cast<std::size_t>(t0 + nTri));
    o.triangleValue.resize(static_cast<std::size_t>(t0 + nTri), j);
    o.points.resize(static_cast<std::size_t>(3 * (v0 + nV)));
    o.vertexValue.resize(static_cast<std::size_t>(v0 + nV), j);
    IsosurfaceBlock b;
    b.points = o.points.data() + 3 * v0;
    b.triangles = o.triangles.data() + 3 * t0;
    b.vertexBase = v0;
    b.triangleTet = o.triangleTet.data() + t0;
    if (this->Sources)
    {
      o.sources.resize(static_cast<std::size_t>(v0 + nV));
      b.sources = o.sources.data() + v0;
    }
    if (this->Normals)
    {
      o.normals.resize(static_cast<std::size_t>(3 * (v0 + nV)));
      b.normals = o.normals.data() + 3 * v0;
    }
    o.triangleOffsets.push_back(t0 + nTri);
    o.vertexOffsets.push_back(v0 + nV);
    return b;
  }

private:
  Isosurface& Out;
  bool Sources;
  bool Normals;
};
} // namespace

Isosurface MarchingTetrahedra::extract(const std::vector<double>& isovalues, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->Gradients != nullptr, isovalues.size());
  out.stats = this->extract(isovalues, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const IntervalTree& tree, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->Gradients != nullptr, isovalues.size());
  out.stats = this->extract(isovalues, tree, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const std::vector<std::vector<Id>>& cells, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->Gradients != nullptr, isovalues.size());
  out.stats = this->extract(isovalues, cells, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  MarchingTetrahedraStats stats;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), nullptr,
      this->Mesh.numberOfTets(), true, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const IntervalTree& tree, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  Scratch& w = *this->Work;
  MarchingTetrahedraStats stats;
  std::vector<Id>& cells = w.cells;
  const Id nt = this->Mesh.numberOfTets();
  const std::size_t nWords = static_cast<std::size_t>((nt + 63) / 64);
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const double q = isovalues[j];
    if (this->Options.sortActiveCells)
    {
      // ascending cell order: few cells are sorted, many go through a
      // bitmap (O(m/64 + k), no comparison sort), cleared while read
      Id k = 0;
      w.runs.clear();
      tree.visit(q, [&](const Id* run, Id n) {
        w.runs.push_back(IntervalTree::CellRun{ run, n });
        k += n;
      });
      if (static_cast<std::size_t>(k) * 16 < nWords)
      {
        cells.resize(static_cast<std::size_t>(k));
        Id* o = cells.data();
        for (const IntervalTree::CellRun& run : w.runs)
        {
          o = std::copy(run.cells, run.cells + run.count, o);
        }
        std::sort(cells.begin(), cells.end());
      }
      else
      {
        if (w.bits.size() != nWords)
        {
          w.bits.assign(nWords, 0);
        }
        std::uint64_t* bits = w.bits.data();
        // the active cells as bits, then read (and cleared) in order
        bool bad = false;
        for (const IntervalTree::CellRun& run : w.runs)
        {
          for (Id i = 0; i < run.count; ++i)
          {
            const Id c = run.cells[i];
            if (c < 0 || c >= nt)
            {
              bad = true;
              continue;
            }
            bits[c >> 6] |= std::uint64_t(1) << (c & 63);
          }
        }
        cells.resize(static_cast<std::size_t>(k));
        Id* o = cells.data();
        for (std::size_t wd = 0; wd < nWords; ++wd)
        {
          std::uint64_t word = bits[wd];
          if (!word)
          {
            continue;
          }
          bits[wd] = 0;
          while (word)
          {
            *o++ = static_cast<Id>(wd * 64 + static_cast<std::size_t>(__builtin_ctzll(word)));
            word &= word - 1;
          }
        }
        if (bad)
        {
          throw Error("MarchingTetrahedra: the interval tree holds a cell id out of range");
        }
        cells.resize(static_cast<std::size_t>(o - cells.data())); // repeated ids collapse
      }
    }
    else
    {
      tree.query(q, cells);
    }
    this->extractOne(q, static_cast<std::int32_t>(j), isovalues.size(), cells.data(), static_cast<Id>(cells.size()),
      true, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(const std::vector<double>& isovalues,
  const std::vector<std::vector<Id>>& cells, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  if (!(cells.size() == 1 || cells.size() == isovalues.size()))
  {
    throw Error("MarchingTetrahedra: need one cell list, or one per isovalue");
  }
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  Scratch& w = *this->Work;
  MarchingTetrahedraStats stats;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const std::vector<Id>& list = cells.size() == 1 ? cells[0] : cells[j];
    const Id* data = list.data();
    if (this->Options.sortActiveCells && !std::is_sorted(list.begin(), list.end()))
    {
      w.sorted = list;
      tbb::parallel_sort(w.sorted.begin(), w.sorted.end());
      data = w.sorted.data();
    }
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), data,
      static_cast<Id>(list.size()), false, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

void MarchingTetrahedra::extractOne(double q, std::int32_t j, std::size_t nValues, const Id* cells, Id count,
  bool complete, IsosurfaceSink& sink, MarchingTetrahedraStats& stats, const Monitor& m) const
{
  if (isNaN(q))
  {
    throw Error("MarchingTetrahedra: the isovalue is NaN");
  }
  Scratch& w = *this->Work;
  const double f0 = static_cast<double>(j) / static_cast<double>(std::max<std::size_t>(nValues, 1));
  const double fspan = 1.0 / static_cast<double>(std::max<std::size_t>(nValues, 1));
  const CaseTable& table = caseTable();
  const MeshView& mesh = this->Mesh;
  const Id nt = mesh.numberOfTets();
  const Id np = mesh.numberOfPoints();
  const Id* conn = mesh.tets.data;
  const std::int8_t* orientation = this->Orientation.data();
  const std::uint16_t* edgeMasks = this->EdgeMasks.data();
  const TetRecord* packed = this->Packed.empty() ? nullptr : this->Packed.data();
  const EdgeTable& edges = this->Edges;
  const Id nEdges = edges.numberOfEdges();
  const FaceAdjacency* adj = this->Options.useAdjacency ? this->Adjacency : nullptr;
  const bool shortest = this->Options.shortestDiagonal;
  Id grain = std::min(kMaxGrain, std::max<Id>(1, this->Options.grainSize));
  if ((count + grain - 1) / grain > kMaxChunks)
  {
    grain = (count + kMaxChunks - 1) / kMaxChunks;
    if (grain > kMaxGrain)
    {
      throw Error("MarchingTetrahedra: too many cells for one extraction");
    }
  }
  const Id nChunks = (count + grain - 1) / grain;
  if (static_cast<Id>(w.chunks.size()) < nChunks)
  {
    w.chunks.resize(static_cast<std::size_t>(nChunks));
  }
  std::vector<ChunkOut>& chunks = w.chunks;
  // a fresh epoch: every slot of an earlier extraction is stale
  if (static_cast<Id>(w.slot.size()) != nEdges + np)
  {
    w.slot.assign(static_cast<std::size_t>(nEdges + np), 0);
    w.epoch = 0;
  }
  if (++w.epoch >= kMaxEpoch)
  {
    std::fill(w.slot.begin(), w.slot.end(), 0);
    w.epoch = 1;
  }
  const std::uint64_t stamp = w.epoch << kEpochShift;
  std::uint64_t* slot = w.slot.data();
  auto slotIndex = [nEdges](std::uint64_t key) -> Id {
    return (key & 1u) ? nEdges + static_cast<Id>(key >> 1) : static_cast<Id>(key >> 1);
  };

  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    auto value = [&](Id p) { return static_cast<double>(s[p * stride + comp]); };
    auto edgePoint = [&](Id e) -> Vec3 {
      const Id a = edges.endpoints[2 * e];
      const Id b = edges.endpoints[2 * e + 1];
      const double fa = value(a);
      const double t = (q - fa) / (value(b) - fa);
      const Vec3 pa = mesh.points[a];
      const Vec3 pb = mesh.points[b];
      return { pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2]) };
    };

    // ---- pass 1: classification, triangles as corner keys, owned vertices
    auto processChunk = [&](Id c) {
      ChunkOut& co = chunks[c];
      co.clear();
      const Id* cl = cells; // the chunk's cells are cl[i0 .. i1) (null: tets i0 .. i1)
      const Id i0 = c * grain;
      const Id i1 = std::min(count, i0 + grain);
      // the worst case of the chunk: 2 triangles and 4 crossed edges per cell
      co.keys.reserve(static_cast<std::size_t>(6 * (i1 - i0)));
      co.tets.reserve(static_cast<std::size_t>(2 * (i1 - i0)));
      co.owned.reserve(static_cast<std::size_t>(4 * (i1 - i0)));
      const std::uint64_t chunkTag = stamp | (static_cast<std::uint64_t>(c) << kLocalBits);
      constexpr std::uint64_t kChunkTagMask = ~kLocalMask & ~kExtraFlag; // epoch and chunk
      for (Id i = i0; i < i1; ++i)
      {
        const Id t = cl ? cl[i] : i;
        if (cl && i + 16 < i1)
        {
          // active cells are sparse in the mesh arrays: fetch ahead
          const Id ahead = cl[i + 16];
          if (ahead >= 0 && ahead < nt)
          {
            if (packed)
            {
              __builtin_prefetch(packed + ahead);
            }
            else
            {
              __builtin_prefetch(conn + 4 * ahead);
              __builtin_prefetch(edges.tetEdges.data() + 6 * ahead);
              __builtin_prefetch(orientation + ahead);
            }
          }
        }
        if (packed && cl && i + 8 < i1)
        {
          // second stage: the slots the tet 8 cells ahead may own (its
          // record has arrived by now)
          const Id ahead = cl[i + 8];
          if (ahead >= 0 && ahead < nt)
          {
            const TetRecord& rec = packed[ahead];
            unsigned own = rec.wide ? 0u : (rec.masks & 0x3Fu);
            while (own)
            {
              __builtin_prefetch(slot + rec.e0 + rec.de[__builtin_ctz(own)], 1);
              own &= own - 1;
            }
          }
        }
        if (t < 0 || t >= nt)
        {
          co.badCell = true;
          continue;
        }
        // the tet's vertices, edge ids, orientation and edge masks: one
        // packed record when the ids fit in 32 bits, else the mesh arrays
        Id v[4];
        Id te[6];
        int orient;
        unsigned masks;
        if (packed && !packed[t].wide)
        {
          const TetRecord& rec = packed[t];
          const Id v0 = rec.v0, e0 = rec.e0;
          v[0] = v0;
          for (int k = 1; k < 4; ++k)
            v[k] = v0 + rec.dv[k - 1];
          for (int k = 0; k < 6; ++k)
            te[k] = e0 + rec.de[k];
          orient = rec.orientation;
          masks = rec.masks;
        }
        else
        {
          for (int k = 0; k < 4; ++k)
            v[k] = conn[4 * t + k];
          for (int k = 0; k < 6; ++k)
            te[k] = edges.tetEdges[6 * t + k];
          orient = orientation[t];
          masks = edgeMasks[t];
        }
        if (orient == kBadTet)
        {
          co.badCell = true;
          continue;
        }
        double f[4];
        bool nan = false;
        int code = 0;
        for (int k = 0, p3 = 1; k < 4; ++k, p3 *= 3)
        {
          f[k] = value(v[k]);
          nan = nan || isNaN(f[k]);
          code += classify(f[k], q) * p3;
        }
        ++co.stats.cellsProcessed;
        if (nan)
        {
          ++co.stats.skippedNaN;
          continue;
        }
        const CaseEntry& e = table.entries[code];
        ++co.stats.cellsPerClass[e.cls];
        if (e.size == 0)
        {
          continue;
        }
        if (e.cls == 5)
        {
          const int x = e.faceVertex;
          const bool white = f[x] > q;
          bool emit = white;
          if (!adj)
          {
            ++co.stats.faceThesisRule;
          }
          else
          {
            const Id n = adj->neighbor(t, x);
            if (n == FaceAdjacency::kBoundary)
            {
              emit = true;
              ++co.stats.faceBoundary;
            }
            else if (n < 0 || n >= nt)
            {
              ++co.stats.faceNonManifold; // kNonManifold: thesis rule
            }
            else
            {
              // the fourth vertex of the neighbour
              const Id* wv = conn + 4 * n;
              int other = -1; // class of the neighbour's fourth vertex, -1 unknown
              for (int k = 0; k < 4; ++k)
              {
                if (wv[k] != v[(x + 1) & 3] && wv[k] != v[(x + 2) & 3] && wv[k] != v[(x + 3) & 3])
                {
                  if (wv[k] >= 0 && wv[k] < np)
                  {
                    const double fw = value(wv[k]);
                    other = isNaN(fw) ? 3 : classify(fw, q);
                  }
                  break;
                }
              }
              const int mine = white ? 2 : 0;
              if (other == 1 || other == 3)
              {
                emit = true; // all-grey (or skipped NaN) neighbour: only this tet can
                ++co.stats.facePlateau;
              }
              else if (other == mine)
              {
                emit = t < n; // Figure 2.4: local extremum, emit once
                ++(emit ? co.stats.faceExtremumEmitted : co.stats.faceExtremumSkipped);
              }
              else
              {
                ++co.stats.faceThesisRule; // opposite sides (or unknown): thesis rule
              }
            }
          }
          if (!emit)
          {
            continue;
          }
          ++co.stats.faceEmitted;
        }
        // the crossed edges this tet owns: their vertices are created here,
        // in local edge order (a non-flat tet uses every crossed edge in an
        // emitted triangle; a flat tet owns none)
        const unsigned own = masks & 0x3Fu;
        std::uint64_t k[4];
        bool extra[4];
        for (int c2 = 0; c2 < e.size; ++c2)
        {
          const std::uint8_t pc = e.poly[c2];
          if (pc >= kGrey)
          {
            k[c2] = pointKey(v[pc - kGrey]);
            extra[c2] = true;
          }
          else
          {
            const Id eid = te[pc];
            k[c2] = edgeKey(eid);
            extra[c2] = !(masks & (1u << (8 + pc)));
          }
        }
        for (unsigned bitsLeft = own; bitsLeft; bitsLeft &= bitsLeft - 1)
        {
          const int lk = __builtin_ctz(bitsLeft);
          const int ia = kTetEdge[lk][0], ib = kTetEdge[lk][1];
          const double fa = f[ia], fb = f[ib];
          if ((fa < q && fb > q) || (fa > q && fb < q))
          {
            // global endpoint order: the smaller point id first
            const bool swap = v[ib] < v[ia];
            const Id a = swap ? v[ib] : v[ia];
            const Id b = swap ? v[ia] : v[ib];
            const double ga = swap ? fb : fa, gb = swap ? fa : fb;
            storeSlot(slot + te[lk], chunkTag | static_cast<std::uint64_t>(co.owned.size()));
            co.owned.push_back(OwnedVertex{ a, b, (q - ga) / (gb - ga) });
          }
        }
        // corners whose owner this chunk has met already: resolved now,
        // while the slot is hot
        std::uint64_t r[4];
        for (int c2 = 0; c2 < e.size; ++c2)
        {
          r[c2] = k[c2];
          if (!extra[c2])
          {
            const std::uint64_t sl = loadSlot(slot + (k[c2] >> 1));
            if ((sl & kChunkTagMask) == chunkTag)
            {
              r[c2] = kResolved | (sl & kIndexMask);
            }
          }
        }
        // orientation of the tet: the table is for positive tets
        const bool flip = orient < 0;
        // a zero-volume tet (duplicated points, flat cells) may give a
        // triangle whose distinct corners coincide or are collinear: zero
        // area, dropped. Corner positions only matter there.
        Vec3 cp[4];
        if (orient == 0)
        {
          for (int c2 = 0; c2 < e.size; ++c2)
          {
            const std::uint8_t pc = e.poly[c2];
            cp[c2] = pc >= kGrey ? mesh.points[v[pc - kGrey]] : edgePoint(te[pc]);
          }
        }
        auto emitTri = [&](int ia, int ib, int ic) __attribute__((always_inline)) {
          const std::uint64_t a = k[ia], b = k[ib], cc = k[ic];
          if (a == b || b == cc || a == cc)
          {
            ++co.stats.droppedDegenerate;
            return;
          }
          if (orient == 0)
          {
            const Vec3 n = cross(sub(cp[ib], cp[ia]), sub(cp[ic], cp[ia]));
            if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0)
            {
              ++co.stats.droppedZeroArea;
              return;
            }
          }
          const int second = flip ? ic : ib, third = flip ? ib : ic;
          const std::uint32_t pos = static_cast<std::uint32_t>(co.keys.size());
          co.keys.push_back(r[ia]);
          co.keys.push_back(r[second]);
          co.keys.push_back(r[third]);
          if (extra[ia] | extra[second] | extra[third])
          {
            if (extra[ia])
              co.extraPos.push_back(pos);
            if (extra[second])
              co.extraPos.push_back(pos + 1);
            if (extra[third])
              co.extraPos.push_back(pos + 2);
          }
          co.tets.push_back(t);
        };
        if (e.size == 3)
        {
          emitTri(0, 1, 2);
        }
        else
        {
          bool diag02 = true;
          if (shortest)
          {
            Vec3 p[4];
            for (int c2 = 0; c2 < 4; ++c2)
            {
              p[c2] = edgePoint(te[e.poly[c2]]);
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
      }
    };

    constexpr Id kChunksPerBlock = 64;
    for (Id b0 = 0; b0 < nChunks; b0 += kChunksPerBlock)
    {
      m.checkAbort();
      m.report(f0 + fspan * 0.8 * static_cast<double>(b0) / static_cast<double>(nChunks), "marching tetrahedra");
      const Id b1 = std::min(nChunks, b0 + kChunksPerBlock);
      forChunks(b1 - b0, [&](Id c) { processChunk(b0 + c); });
    }

    // ---- counts: triangles and owned vertices per chunk (chunk order)
    m.checkAbort();
    Id nTri = 0, nOwned = 0;
    for (Id c = 0; c < nChunks; ++c)
    {
      ChunkOut& co = chunks[c];
      if (co.badCell)
      {
        throw Error("MarchingTetrahedra: a cell id or a point id is out of range");
      }
      addStats(stats, co.stats);
      co.triBase = nTri;
      co.vertexBase = nOwned;
      nTri += static_cast<Id>(co.tets.size());
      nOwned += static_cast<Id>(co.owned.size());
    }
    w.chunkVertexBase.resize(static_cast<std::size_t>(nChunks));
    for (Id c = 0; c < nChunks; ++c)
    {
      w.chunkVertexBase[c] = chunks[c].vertexBase;
    }

    // A caller's list may miss an owner: its edges are numbered with the
    // extras (found after pass 1, when every owner has stamped its slots).
    if (!complete)
    {
      forChunks(nChunks, [&](Id c) {
        ChunkOut& co = chunks[c];
        co.extraPos.clear();
        const Id nk = static_cast<Id>(co.keys.size());
        for (Id i = 0; i < nk; ++i)
        {
          const std::uint64_t key = co.keys[i];
          if (key & kResolved)
          {
            continue;
          }
          if ((key & 1u) || (slot[key >> 1] >> kEpochShift) != w.epoch)
          {
            co.extraPos.push_back(static_cast<std::uint32_t>(i));
          }
        }
      });
    }

    // ---- extras (grey points, edges without an owner here): numbered
    //      serially at their first use, in triangle order; rare
    w.extraKeys.clear();
    for (Id c = 0; c < nChunks; ++c)
    {
      ChunkOut& co = chunks[c];
      co.extraBegin = static_cast<Id>(w.extraKeys.size());
      for (const std::uint32_t pos : co.extraPos)
      {
        const std::uint64_t key = co.keys[pos];
        std::uint64_t& sl = slot[slotIndex(key)];
        if ((sl >> kEpochShift) != w.epoch)
        {
          sl = stamp | kExtraFlag | static_cast<std::uint64_t>(w.extraKeys.size());
          w.extraKeys.push_back(key);
        }
      }
      co.extraEnd = static_cast<Id>(w.extraKeys.size());
    }
    const Id nV = nOwned + static_cast<Id>(w.extraKeys.size());

    // ---- the caller's storage
    m.report(f0 + fspan * 0.85, "marching tetrahedra: vertices");
    const IsosurfaceBlock blk = sink.allocate(j, nTri, nV);
    if ((!blk.points && !blk.pointsFloat && nV > 0) || (!blk.triangles && nTri > 0))
    {
      throw Error("MarchingTetrahedra: the sink gave no point or triangle storage");
    }
    const bool sources = this->Options.computeSources && blk.sources;
    const double* grad = this->Gradients ? this->Gradients->data() : nullptr;
    const bool normals = grad && (blk.normals || blk.normalsFloat);
    const Id* chunkVBase = w.chunkVertexBase.data();
    const std::uint64_t* extraKeys = w.extraKeys.data();

    // ---- pass 2: vertex positions (owned, then this chunk's extras),
    //      triangle corners through the slot table, source tets, offsets
    std::atomic<bool> stale(false);
    auto finishAll = [&](auto* X) {
      auto writeVertex = [&](Id vid, Id a, Id b, double t) __attribute__((always_inline)) {
        const Vec3 pa = { static_cast<double>(X[3 * a]), static_cast<double>(X[3 * a + 1]),
          static_cast<double>(X[3 * a + 2]) };
        if (blk.points)
        {
          double* x = blk.points + 3 * vid;
          if (a == b)
          {
            x[0] = pa[0], x[1] = pa[1], x[2] = pa[2];
          }
          else
          {
            const Vec3 pb = { static_cast<double>(X[3 * b]), static_cast<double>(X[3 * b + 1]),
              static_cast<double>(X[3 * b + 2]) };
            for (int c = 0; c < 3; ++c)
              x[c] = pa[c] + t * (pb[c] - pa[c]);
          }
        }
        else
        {
          float* x = blk.pointsFloat + 3 * vid;
          if (a == b)
          {
            for (int c = 0; c < 3; ++c)
              x[c] = static_cast<float>(pa[c]);
          }
          else
          {
            const Vec3 pb = { static_cast<double>(X[3 * b]), static_cast<double>(X[3 * b + 1]),
              static_cast<double>(X[3 * b + 2]) };
            for (int c = 0; c < 3; ++c)
              x[c] = static_cast<float>(pa[c] + t * (pb[c] - pa[c]));
          }
        }
        if (sources)
        {
          blk.sources[vid] = IsoVertexSource{ a, b, t };
        }
        if (normals)
        {
          const double* ga = grad + 3 * a;
          const double* gb = grad + 3 * b;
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
              blk.normals[3 * vid + c] = o;
            else
              blk.normalsFloat[3 * vid + c] = static_cast<float>(o);
          }
        }
      };
      auto finishChunk = [&](Id c) {
        const ChunkOut& co = chunks[c];
        const Id nOwn = static_cast<Id>(co.owned.size());
        for (Id i = 0; i < nOwn; ++i)
        {
          const OwnedVertex& ov = co.owned[i];
          writeVertex(co.vertexBase + i, ov.a, ov.b, ov.t);
        }
        for (Id x = co.extraBegin; x < co.extraEnd; ++x)
        {
          const std::uint64_t key = extraKeys[x];
          const Id id = static_cast<Id>(key >> 1);
          if (key & 1u)
          {
            writeVertex(nOwned + x, id, id, 0.0);
          }
          else
          {
            const Id a = edges.endpoints[2 * id];
            const Id b = edges.endpoints[2 * id + 1];
            const double fa = value(a);
            writeVertex(nOwned + x, a, b, (q - fa) / (value(b) - fa));
          }
        }
        const Id nk = static_cast<Id>(co.keys.size());
        Id* tri = blk.triangles + 3 * co.triBase;
        const std::uint64_t* keys = co.keys.data();
        bool bad = false;
        for (Id i = 0; i < nk; ++i)
        {
          const std::uint64_t key = keys[i];
          std::uint64_t idx;
          std::uint64_t sl;
          if (key & kResolved)
          {
            sl = key; // owned vertex (no extra flag)
            idx = key & kIndexMask;
          }
          else
          {
            sl = slot[slotIndex(key)];
            bad |= (sl >> kEpochShift) != w.epoch;
            idx = sl & kIndexMask;
          }
          tri[i] = blk.vertexBase +
            ((sl & kExtraFlag) ? nOwned + static_cast<Id>(idx)
                               : chunkVBase[idx >> kLocalBits] + static_cast<Id>(idx & kLocalMask));
        }
        if (bad)
        {
          stale = true;
        }
        const Id ntc = static_cast<Id>(co.tets.size());
        if (blk.triangleTet)
        {
          std::copy(co.tets.begin(), co.tets.end(), blk.triangleTet + co.triBase);
        }
        if (blk.offsets)
        {
          Id* off = blk.offsets + co.triBase;
          const Id base = blk.offsetBase + 3 * co.triBase;
          for (Id i = 0; i < ntc; ++i)
          {
            off[i] = base + 3 * i;
          }
        }
      };
      forChunks(nChunks, finishChunk);
    };
    if (mesh.points.type == ValueType::Float32)
    {
      finishAll(static_cast<const float*>(mesh.points.data));
    }
    else
    {
      finishAll(static_cast<const double*>(mesh.points.data));
    }
    if (blk.offsets)
    {
      blk.offsets[nTri] = blk.offsetBase + 3 * nTri;
    }
    if (stale)
    {
      throw Error("MarchingTetrahedra: a crossed edge has no vertex (were the scalars changed after the extractor "
                  "was built?)");
    }
  });
}

} // namespace tetviz
