// TetViz kernel: Marching Tetrahedra with three-value classification
// (thesis section 2.2, Figures 2.3 and 2.4).
#include "tetviz/MarchingTetrahedra.h"

#include "tetviz/Geometry.h"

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

struct ChunkOut
{
  std::vector<std::uint64_t> keys; // 3 per triangle
  std::vector<Id> tets;            // 1 per triangle
  MarchingTetrahedraStats stats;
  bool badCell = false;
};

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
MarchingTetrahedra::MarchingTetrahedra(const MeshView& mesh, const EdgeTable& edges, const FaceAdjacency* adjacency)
  : Mesh(mesh)
  , Edges(edges)
  , Adjacency(adjacency)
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
  // Exact orientation of every tet, once: the case table is for positive
  // tets (negative ones get their triangles reversed), and only zero-volume
  // tets can yield geometrically degenerate triangles (checked per triangle).
  this->Orientation.assign(static_cast<std::size_t>(nt), 1);
  const Id np = mesh.numberOfPoints();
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
    }
  });
  // Packed per-tet records for the extraction's hot loop (vertices, edge ids
  // and orientation in 48 bytes instead of three arrays), when every id fits
  // in 32 bits: one memory access per active cell instead of three.
  if (np < (Id(1) << 32) && edges.numberOfEdges() < (Id(1) << 32))
  {
    this->Packed.resize(static_cast<std::size_t>(nt));
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        TetRecord& rec = this->Packed[t];
        const Id* v = mesh.tets[t];
        for (int k = 0; k < 4; ++k)
          rec.v[k] = static_cast<std::uint32_t>(v[k]);
        for (int k = 0; k < 6; ++k)
          rec.e[k] = static_cast<std::uint32_t>(edges.tetEdges[6 * t + k]);
        rec.orientation = this->Orientation[t];
      }
    });
  }
}

void MarchingTetrahedra::begin(Isosurface& out, std::size_t values) const
{
  out = Isosurface();
  out.triangleOffsets.reserve(values + 1);
  out.vertexOffsets.reserve(values + 1);
  out.triangleOffsets.push_back(0);
  out.vertexOffsets.push_back(0);
  if (this->Gradients && static_cast<Id>(this->Gradients->size()) != 3 * this->Mesh.numberOfPoints())
  {
    throw Error("MarchingTetrahedra: gradients must have 3 values per point");
  }
}

Isosurface MarchingTetrahedra::extract(const std::vector<double>& isovalues, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  this->begin(out, isovalues.size());
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), nullptr, this->Mesh.numberOfTets(), out, m);
  }
  m.report(1.0, "marching tetrahedra");
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const IntervalTree& tree, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  this->begin(out, isovalues.size());
  std::vector<Id> cells;
  std::vector<std::uint64_t> bits;
  const Id nt = this->Mesh.numberOfTets();
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    if (this->Options.sortActiveCells)
    {
      // ascending cell order through a bitmap: O(m/64 + k), no comparison sort
      bits.assign(static_cast<std::size_t>((nt + 63) / 64), 0);
      Id k = 0;
      tree.visit(isovalues[j], [&](const Id* run, Id n) {
        for (Id i = 0; i < n; ++i)
        {
          bits[static_cast<std::size_t>(run[i] >> 6)] |= std::uint64_t(1) << (run[i] & 63);
        }
        k += n;
      });
      cells.resize(static_cast<std::size_t>(k));
      Id* out = cells.data();
      for (std::size_t w = 0; w < bits.size(); ++w)
      {
        std::uint64_t word = bits[w];
        while (word)
        {
          *out++ = static_cast<Id>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(word)));
          word &= word - 1;
        }
      }
    }
    else
    {
      tree.query(isovalues[j], cells);
    }
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), cells.data(), static_cast<Id>(cells.size()), out, m);
  }
  m.report(1.0, "marching tetrahedra");
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const std::vector<std::vector<Id>>& cells, const Monitor& m) const
{
  Timer timer;
  if (!(cells.size() == 1 || cells.size() == isovalues.size()))
  {
    throw Error("MarchingTetrahedra: need one cell list, or one per isovalue");
  }
  Isosurface out;
  this->begin(out, isovalues.size());
  std::vector<Id> sorted;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const std::vector<Id>& list = cells.size() == 1 ? cells[0] : cells[j];
    const Id* data = list.data();
    if (this->Options.sortActiveCells && !std::is_sorted(list.begin(), list.end()))
    {
      sorted = list;
      tbb::parallel_sort(sorted.begin(), sorted.end());
      data = sorted.data();
    }
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), data, static_cast<Id>(list.size()), out, m);
  }
  m.report(1.0, "marching tetrahedra");
  out.stats.seconds = timer.seconds();
  return out;
}

void MarchingTetrahedra::extractOne(double q, std::int32_t j, std::size_t nValues, const Id* cells, Id count,
  Isosurface& out, const Monitor& m) const
{
  if (isNaN(q))
  {
    throw Error("MarchingTetrahedra: the isovalue is NaN");
  }
  const double f0 = static_cast<double>(j) / static_cast<double>(std::max<std::size_t>(nValues, 1));
  const double fspan = 1.0 / static_cast<double>(std::max<std::size_t>(nValues, 1));
  const CaseTable& table = caseTable();
  const MeshView& mesh = this->Mesh;
  const Id nt = mesh.numberOfTets();
  const Id np = mesh.numberOfPoints();
  const Id* conn = mesh.tets.data;
  const std::int8_t* orientation = this->Orientation.data();
  const TetRecord* packed = this->Packed.empty() ? nullptr : this->Packed.data();
  const EdgeTable& edges = this->Edges;
  const FaceAdjacency* adj = this->Options.useAdjacency ? this->Adjacency : nullptr;
  const bool shortest = this->Options.shortestDiagonal;
  const Id grain = std::max<Id>(1, this->Options.grainSize);
  const Id nChunks = (count + grain - 1) / grain;
  std::vector<ChunkOut> chunks(static_cast<std::size_t>(nChunks));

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

    // ---- pass 1: classification and triangles as corner keys, per chunk
    auto processChunk = [&](Id c) {
      ChunkOut& co = chunks[c];
      const Id i0 = c * grain;
      const Id i1 = std::min(count, i0 + grain);
      co.keys.reserve(static_cast<std::size_t>(3 * (i1 - i0) * 3 / 2));
      co.tets.reserve(static_cast<std::size_t>((i1 - i0) * 3 / 2));
      for (Id i = i0; i < i1; ++i)
      {
        const Id t = cells ? cells[i] : i;
        if (cells && i + 8 < i1)
        {
          // active cells are sparse in the mesh arrays: fetch ahead
          const Id ahead = cells[i + 8];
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
        if (t < 0 || t >= nt)
        {
          co.badCell = true;
          continue;
        }
        // the tet's vertices, edge ids and orientation: one packed record
        // (one cache line) when the ids fit in 32 bits, else the mesh arrays
        Id v[4];
        Id te[6];
        int orient;
        if (packed)
        {
          const TetRecord& rec = packed[t];
          for (int k = 0; k < 4; ++k)
            v[k] = rec.v[k];
          for (int k = 0; k < 6; ++k)
            te[k] = rec.e[k];
          orient = rec.orientation;
        }
        else
        {
          for (int k = 0; k < 4; ++k)
            v[k] = conn[4 * t + k];
          for (int k = 0; k < 6; ++k)
            te[k] = edges.tetEdges[6 * t + k];
          orient = orientation[t];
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
              const Id* w = conn + 4 * n;
              int other = -1; // class of the neighbour's fourth vertex, -1 unknown
              for (int k = 0; k < 4; ++k)
              {
                if (w[k] != v[(x + 1) & 3] && w[k] != v[(x + 2) & 3] && w[k] != v[(x + 3) & 3])
                {
                  if (w[k] >= 0 && w[k] < np)
                  {
                    const double fw = value(w[k]);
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
        // orientation of the tet: the table is for positive tets
        const bool flip = orient < 0;
        std::uint64_t k[4];
        for (int c2 = 0; c2 < e.size; ++c2)
        {
          const std::uint8_t pc = e.poly[c2];
          k[c2] = pc >= kGrey ? pointKey(v[pc - kGrey]) : edgeKey(te[pc]);
        }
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
        auto emitTri = [&](int ia, int ib, int ic) {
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
          co.keys.push_back(a);
          if (flip)
          {
            co.keys.push_back(cc);
            co.keys.push_back(b);
          }
          else
          {
            co.keys.push_back(b);
            co.keys.push_back(cc);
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
      tbb::parallel_for(tbb::blocked_range<Id>(b0, b1, 1), [&](const tbb::blocked_range<Id>& r) {
        for (Id c = r.begin(); c < r.end(); ++c)
        {
          processChunk(c);
        }
      });
    }

    // ---- merge: triangle corner keys in chunk order
    m.checkAbort();
    std::vector<Id> triStart(static_cast<std::size_t>(nChunks + 1), 0);
    for (Id c = 0; c < nChunks; ++c)
    {
      if (chunks[c].badCell)
      {
        throw Error("MarchingTetrahedra: a cell id or a point id is out of range");
      }
      addStats(out.stats, chunks[c].stats);
      triStart[c + 1] = triStart[c] + static_cast<Id>(chunks[c].tets.size());
    }
    const Id nTri = triStart[nChunks];
    const Id triBase = out.numberOfTriangles();
    out.triangleTet.resize(static_cast<std::size_t>(triBase + nTri));
    out.triangleValue.resize(static_cast<std::size_t>(triBase + nTri), j);
    for (Id c = 0; c < nChunks; ++c)
    {
      std::copy(chunks[c].tets.begin(), chunks[c].tets.end(), out.triangleTet.begin() + triBase + triStart[c]);
      std::vector<Id>().swap(chunks[c].tets);
    }

    // ---- shared vertices: each corner key (global edge id, or point id for
    //      a grey vertex) gets its vertex the first time it is met, in
    //      triangle order, through the slot table: O(1) per corner, no
    //      sorting, no hashing; deterministic.
    m.report(f0 + fspan * 0.85, "marching tetrahedra: vertices");
    const Id vBase = out.numberOfPoints();
    out.triangles.resize(static_cast<std::size_t>(3 * (triBase + nTri)));
    std::vector<std::uint64_t> vkeys;
    vkeys.reserve(static_cast<std::size_t>(nTri / 2 + 16));
    {
      std::lock_guard<std::mutex> lock(this->SlotMutex);
      const Id nEdges = edges.numberOfEdges();
      if (static_cast<Id>(this->Slot.size()) != nEdges + np)
      {
        this->Slot.assign(static_cast<std::size_t>(nEdges + np), -1);
      }
      Id* slot = this->Slot.data();
      Id* tri = out.triangles.data() + 3 * triBase;
      for (Id c = 0; c < nChunks; ++c)
      {
        for (const std::uint64_t key : chunks[c].keys)
        {
          const Id idx = (key & 1u) ? nEdges + static_cast<Id>(key >> 1) : static_cast<Id>(key >> 1);
          Id vtx = slot[idx];
          if (vtx < 0)
          {
            vtx = static_cast<Id>(vkeys.size());
            slot[idx] = vtx;
            vkeys.push_back(key);
          }
          *tri++ = vBase + vtx;
        }
        std::vector<std::uint64_t>().swap(chunks[c].keys);
      }
      for (const std::uint64_t key : vkeys)
      {
        slot[(key & 1u) ? nEdges + static_cast<Id>(key >> 1) : static_cast<Id>(key >> 1)] = -1;
      }
    }
    const Id nV = static_cast<Id>(vkeys.size());

    // ---- vertex positions, sources, normals
    m.checkAbort();
    m.report(f0 + fspan * 0.95, "marching tetrahedra: vertices");
    out.points.resize(static_cast<std::size_t>(3 * (vBase + nV)));
    out.vertexValue.resize(static_cast<std::size_t>(vBase + nV), j);
    const bool sources = this->Options.computeSources;
    if (sources)
    {
      out.sources.resize(static_cast<std::size_t>(vBase + nV));
    }
    const std::vector<double>* grad = this->Gradients;
    if (grad)
    {
      out.normals.resize(static_cast<std::size_t>(3 * (vBase + nV)));
    }
    tbb::parallel_for(tbb::blocked_range<Id>(0, nV, 4096), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i < r.end(); ++i)
      {
        const std::uint64_t key = vkeys[i];
        const Id id = static_cast<Id>(key >> 1);
        Id a, b;
        double t;
        if (key & 1u)
        {
          a = b = id;
          t = 0.0;
        }
        else
        {
          a = edges.endpoints[2 * id];
          b = edges.endpoints[2 * id + 1];
          const double fa = value(a);
          t = (q - fa) / (value(b) - fa);
        }
        const Vec3 pa = mesh.points[a];
        const Vec3 pb = mesh.points[b];
        double* x = out.points.data() + 3 * (vBase + i);
        for (int c = 0; c < 3; ++c)
        {
          x[c] = a == b ? pa[c] : pa[c] + t * (pb[c] - pa[c]);
        }
        if (sources)
        {
          out.sources[vBase + i] = IsoVertexSource{ a, b, t };
        }
        if (grad)
        {
          const double* ga = grad->data() + 3 * a;
          const double* gb = grad->data() + 3 * b;
          double nrm[3];
          for (int c = 0; c < 3; ++c)
          {
            nrm[c] = (1.0 - t) * ga[c] + t * gb[c];
          }
          const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
          double* o = out.normals.data() + 3 * (vBase + i);
          for (int c = 0; c < 3; ++c)
          {
            o[c] = len > 0 ? nrm[c] / len : 0.0;
          }
        }
      }
    });

  });

  out.triangleOffsets.push_back(out.numberOfTriangles());
  out.vertexOffsets.push_back(out.numberOfPoints());
}

} // namespace tetviz
