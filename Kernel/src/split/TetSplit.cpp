// TetViz kernel: table-driven splitting of a tetrahedron by parallel
// isosurfaces and the local visibility order of the pieces (thesis 4.1, 4.2).
#include "tetviz/split/TetSplit.h"

#include "tetviz/mesh/MeshView.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tetviz
{
namespace split
{
namespace generated
{
struct BlockRecord
{
  std::uint32_t tet, facet, order, face;
  std::uint8_t tets, facets, faces;
};
} // namespace generated
} // namespace split
} // namespace tetviz

#include "generated/TetSplitTables.inc"

namespace tetviz
{
namespace
{
namespace G = split::generated;

constexpr int kBlockCount = static_cast<int>(sizeof(G::kBlocks) / sizeof(G::kBlocks[0]));

inline bool isNaN(double x)
{
  return x != x;
}

inline int case81(const double s[4], double q)
{
  int c = 0;
  for (int i = 0, p = 1; i < 4; ++i, p *= 3)
  {
    c += (s[i] < q ? 0 : (s[i] > q ? 2 : 1)) * p;
  }
  return c;
}

inline int config625(const double s[4], double q1, double q2)
{
  int c = 0;
  for (int i = 0, p = 1; i < 4; ++i, p *= 5)
  {
    const double f = s[i];
    const int k = f < q1 ? 0 : (f == q1 ? 1 : (f < q2 ? 2 : (f == q2 ? 3 : 4)));
    c += k * p;
  }
  return c;
}

// The polygon of value q (value index j): result vertex index of every corner;
// edge corners become new vertices. Returns the corner count.
int addPolygon(const double s[4], double q, int j, int c81, SplitResult& out, int corner[4])
{
  const std::int8_t* poly = G::kPolygon[c81];
  const int size = poly[0];
  for (int k = 0; k < size; ++k)
  {
    const int code = poly[1 + k];
    if (code >= 6)
    {
      corner[k] = code - 6;
      continue;
    }
    const int a = kTetEdge[code][0], b = kTetEdge[code][1];
    SplitVertex v;
    v.a = a;
    v.b = b;
    v.t = (q - s[a]) / (s[b] - s[a]);
    v.value = j;
    corner[k] = static_cast<int>(out.vertices.size());
    out.vertices.push_back(v);
  }
  return size;
}

// Appends the pieces of pool block `id`; table indices 4..7 -> lower[k], 8..11 -> upper[k].
void addBlock(int id, int block, const int* lower, const int* upper, SplitResult& out)
{
  const G::BlockRecord& rec = G::kBlocks[id];
  SplitBlockRef ref{ id, static_cast<int>(out.pieces.size()), rec.tets, block };
  for (int i = 0; i < rec.tets; ++i)
  {
    SplitPiece piece;
    for (int k = 0; k < 4; ++k)
    {
      const int x = G::kTets[rec.tet + i][k];
      piece.v[k] = x < 4 ? x : (x < 8 ? lower[x - 4] : upper[x - 8]);
    }
    piece.block = block;
    out.pieces.push_back(piece);
  }
  out.blocks.push_back(ref);
}

void addWhole(int block, SplitResult& out)
{
  out.blocks.push_back(SplitBlockRef{ -1, static_cast<int>(out.pieces.size()), 1, block });
  out.pieces.push_back(SplitPiece{ { 0, 1, 2, 3 }, block });
}

} // namespace

void SplitResult::clear()
{
  this->vertices.clear();
  this->pieces.clear();
  this->facets.clear();
  this->blocks.clear();
}

namespace
{
// Global order of the conforming variant.
struct GlobalKeys
{
  const Id* points;
  const Id* edges;
};

int localEdge(int a, int b)
{
  static const int k[4][4] = { { -1, 0, 1, 2 }, { 0, -1, 3, 4 }, { 1, 3, -1, 5 }, { 2, 4, 5, -1 } };
  return k[a][b];
}

// Appends pool block `id` decomposed by the pulling triangulation of the global order.
void addPulledBlock(int id, int block, const int* lower, const int* upper, const GlobalKeys& g, SplitResult& out)
{
  const G::BlockRecord& rec = G::kBlocks[id];
  auto result = [&](int x) { return x < 4 ? x : (x < 8 ? lower[x - 4] : upper[x - 8]); };
  auto less = [&](int x, int y) {
    // table indices x, y: their result vertices compared by global key
    const SplitVertex& a = out.vertices[result(x)];
    const SplitVertex& b = out.vertices[result(y)];
    const bool ea = a.a != a.b, eb = b.a != b.b;
    if (ea != eb)
      return eb; // tet vertices first
    if (!ea)
      return g.points[a.a] < g.points[b.a];
    const Id ka = g.edges[localEdge(a.a, a.b)], kb = g.edges[localEdge(b.a, b.b)];
    return ka != kb ? ka < kb : a.value < b.value;
  };
  // faces and the smallest vertex
  const std::uint8_t* faces[8];
  int nf = 0;
  int v = -1;
  for (std::uint32_t p = rec.face; nf < rec.faces; ++nf)
  {
    faces[nf] = G::kFaces + p;
    const int size = G::kFaces[p];
    for (int k = 0; k < size; ++k)
    {
      const int x = G::kFaces[p + 1 + k];
      if (v < 0 || less(x, v))
        v = x;
    }
    p += 1 + size;
  }
  SplitBlockRef ref{ -2, static_cast<int>(out.pieces.size()), 0, block };
  for (int f = 0; f < nf; ++f)
  {
    const int size = faces[f][0];
    const std::uint8_t* fv = faces[f] + 1;
    int m = 0;
    bool hasV = false;
    for (int k = 0; k < size; ++k)
    {
      hasV = hasV || fv[k] == v;
      if (less(fv[k], fv[m]))
        m = k;
    }
    if (hasV)
      continue;
    for (int k = 1; k + 1 < size; ++k)
    {
      // outward face (a, b, c) with v inside: (a, c, b, v) is positive
      SplitPiece piece;
      piece.v[0] = result(fv[m]);
      piece.v[1] = result(fv[(m + k + 1) % size]);
      piece.v[2] = result(fv[(m + k) % size]);
      piece.v[3] = result(v);
      piece.block = block;
      out.pieces.push_back(piece);
      ++ref.count;
    }
  }
  out.blocks.push_back(ref);
}

void splitImpl(const double s[4], const double* values, int n, const GlobalKeys* g, SplitResult& out)
{
  auto addBlock = [&](int id, int block, const int* lower, const int* upper, SplitResult& o) {
    if (g)
      addPulledBlock(id, block, lower, upper, *g, o);
    else
      tetviz::addBlock(id, block, lower, upper, o);
  };
  out.clear();
  for (int i = 0; i < 4; ++i)
  {
    SplitVertex v;
    v.a = v.b = i;
    out.vertices.push_back(v);
  }
  if (isNaN(s[0]) || isNaN(s[1]) || isNaN(s[2]) || isNaN(s[3]))
  {
    addWhole(-1, out);
    return;
  }
  const double lo = std::min(std::min(s[0], s[1]), std::min(s[2], s[3]));
  const double hi = std::max(std::max(s[0], s[1]), std::max(s[2], s[3]));
  int below = 0;          // values <= lo
  bool have = false;      // a distinct value seen
  double last = 0;        // the last distinct value
  int crossings = 0;
  double prevQ = 0;       // the previous crossing value
  int prevCase = -1;      // its 81-case
  int prevLast = -1;      // the last index of its run of equal values
  int prevCorner[4] = { -1, -1, -1, -1 };
  int corner[4];
  for (int j = 0; j < n; ++j)
  {
    const double q = values[j];
    if (isNaN(q))
    {
      continue;
    }
    if (q <= lo)
    {
      ++below;
    }
    if (have && q <= last)
    {
      if (crossings > 0 && q == prevQ)
      {
        prevLast = j; // a repeated crossing value: the block above it starts after the run
      }
      continue;
    }
    have = true;
    last = q;
    if (q < lo || q > hi)
    {
      continue;
    }
    for (int i = 0; i < 4; ++i)
    {
      if (s[i] == q)
      {
        out.vertices[i].value = j;
      }
    }
    if (lo == hi)
    {
      continue; // constant tet: no facet
    }
    const int c = case81(s, q);
    if (q == lo || q == hi)
    {
      // touching: a facet only when a whole face lies on q (class 5)
      if (G::kPolygon[c][0] == 3 && G::kPolygon[c][5] >= 0)
      {
        SplitFacet f;
        f.count = 3;
        f.v[3] = -1;
        for (int k = 0; k < 3; ++k)
        {
          f.v[k] = G::kPolygon[c][1 + k] - 6;
        }
        f.value = j;
        f.onFace = true;
        f.face = G::kPolygon[c][5];
        out.facets.push_back(f);
      }
      continue;
    }
    // a crossing: the block below q, then q's facet
    const int size = addPolygon(s, q, j, c, out, corner);
    if (crossings == 0)
    {
      addBlock(G::kSingle[c][0], j, corner, corner, out);
    }
    else
    {
      addBlock(G::kInner[config625(s, prevQ, q)], j, prevCorner, corner, out);
    }
    SplitFacet f;
    f.count = size;
    for (int k = 0; k < 4; ++k)
    {
      f.v[k] = k < size ? corner[k] : -1;
      prevCorner[k] = corner[k];
    }
    f.value = j;
    f.onFace = false;
    f.face = -1;
    out.facets.push_back(f);
    ++crossings;
    prevQ = q;
    prevCase = c;
    prevLast = j;
  }
  if (crossings == 0)
  {
    addWhole(below, out);
    return;
  }
  addBlock(G::kSingle[prevCase][1], prevLast + 1, prevCorner, prevCorner, out);
  // the facet on the face at the maximum belongs after the crossing ones: it
  // was met in value order already (values ascending), nothing to move.
}
} // namespace

void splitTetrahedron(const double s[4], const double* values, int n, SplitResult& out)
{
  splitImpl(s, values, n, nullptr, out);
}

void splitTetrahedronConforming(const double s[4], const double* values, int n, const Id pointIds[4],
  const Id edgeIds[6], SplitResult& out)
{
  const GlobalKeys g{ pointIds, edgeIds };
  splitImpl(s, values, n, &g, out);
}

Vec3 splitVertexPosition(const SplitVertex& v, const Vec3 p[4])
{
  if (v.a == v.b)
  {
    return p[v.a];
  }
  const Vec3& a = p[v.a];
  const Vec3& b = p[v.b];
  const double t = v.t;
  return { a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]) };
}

namespace
{
// Side of the eye w.r.t. the plane through a with normal nrm: > 0 on the normal's side.
inline double eyeSide(const View& view, const Vec3& nrm, const Vec3& a)
{
  return view.parallel ? -dot(nrm, view.direction) : dot(nrm, sub(view.eye, a));
}

struct OrderScratch
{
  std::vector<Vec3> pos;
  std::vector<SplitItem> seq;    // ascending
  std::vector<int> facetPos;     // position of facet i in seq
  std::vector<double> height;    // per facet
};
} // namespace

void orderSplit(const SplitResult& r, const Vec3 p[4], const View& view, SortDirection direction, std::vector<SplitItem>& out)
{
  thread_local OrderScratch S;
  out.clear();
  const int nv = static_cast<int>(r.vertices.size());
  S.pos.resize(static_cast<std::size_t>(nv));
  for (int i = 0; i < nv; ++i)
  {
    S.pos[i] = splitVertexPosition(r.vertices[i], p);
  }
  const double sgn = signedVolume(p[0], p[1], p[2], p[3]) < 0 ? -1.0 : 1.0;

  // common normal of the (parallel) isosurface planes, along increasing field
  const int nf = static_cast<int>(r.facets.size());
  auto areaVector = [&](const SplitFacet& f) {
    Vec3 a{ 0, 0, 0 };
    const Vec3& o = S.pos[f.v[0]];
    for (int k = 1; k + 1 < f.count; ++k)
    {
      a = add(a, cross(sub(S.pos[f.v[k]], o), sub(S.pos[f.v[k + 1]], o)));
    }
    return scale(a, sgn);
  };
  Vec3 nrm{ 0, 0, 0 };
  for (const SplitFacet& f : r.facets)
  {
    nrm = add(nrm, areaVector(f));
  }

  // the ascending sequence: face facet at the minimum, B0 F1 B1 ... Fk Bk, face facet at the maximum
  S.seq.clear();
  S.facetPos.assign(static_cast<std::size_t>(nf), -1);
  int first = 0, end = nf;
  int loFace = -1, hiFace = -1;
  for (int i = 0; i < nf; ++i)
  {
    const SplitFacet& f = r.facets[i];
    if (!f.onFace)
    {
      continue;
    }
    // at the minimum when the opposite vertex is on the positive (increasing) side
    const double side = dot(areaVector(f), sub(p[f.face], S.pos[f.v[0]]));
    (side > 0 ? loFace : hiFace) = i;
  }
  if (loFace >= 0)
  {
    S.facetPos[loFace] = static_cast<int>(S.seq.size());
    S.seq.push_back({ 1, loFace });
  }
  {
    int fi = 0; // next crossing facet
    for (std::size_t b = 0; b < r.blocks.size(); ++b)
    {
      if (b > 0)
      {
        while (fi < nf && r.facets[fi].onFace)
        {
          ++fi;
        }
        if (fi < nf)
        {
          S.facetPos[fi] = static_cast<int>(S.seq.size());
          S.seq.push_back({ 1, fi });
          ++fi;
        }
      }
      S.seq.push_back({ 0, -1 - static_cast<int>(b) }); // a block, expanded below
    }
  }
  if (hiFace >= 0)
  {
    S.facetPos[hiFace] = static_cast<int>(S.seq.size());
    S.seq.push_back({ 1, hiFace });
  }
  (void)first;
  (void)end;

  // the eye's level: m = facets below the eye
  int m = 0;
  int F = 0;
  S.height.clear();
  const int L = static_cast<int>(S.seq.size());
  if (view.parallel)
  {
    const double dd = dot(nrm, view.direction);
    for (int i = 0; i < L; ++i)
    {
      F += S.seq[i].kind == 1 ? 1 : 0;
    }
    m = dd < 0 ? F : 0; // looking down the field: the eye is above every plane
  }
  else
  {
    const double he = dot(nrm, view.eye);
    for (int i = 0; i < L; ++i)
    {
      if (S.seq[i].kind != 1)
      {
        continue;
      }
      ++F;
      const SplitFacet& f = r.facets[S.seq[i].index];
      Vec3 c{ 0, 0, 0 };
      for (int k = 0; k < f.count; ++k)
      {
        c = add(c, S.pos[f.v[k]]);
      }
      c = scale(c, 1.0 / f.count);
      if (dot(nrm, c) < he)
      {
        ++m;
      }
    }
  }
  // positions in seq of the m-th gap
  int gapStart = 0, gapEnd = L;
  {
    int k = 0;
    for (int i = 0; i < L; ++i)
    {
      if (S.seq[i].kind != 1)
      {
        continue;
      }
      if (k == m - 1)
      {
        gapStart = i + 1;
      }
      if (k == m)
      {
        gapEnd = i;
      }
      ++k;
    }
  }
  (void)F;

  auto emit = [&](const SplitItem& item) {
    if (item.kind == 1)
    {
      out.push_back(item);
      return;
    }
    const SplitBlockRef& ref = r.blocks[static_cast<std::size_t>(-1 - item.index)];
    if (ref.table < 0 || G::kBlocks[ref.table].facets == 0)
    {
      for (int i = 0; i < ref.count; ++i)
      {
        out.push_back({ 0, ref.firstPiece + i });
      }
      return;
    }
    const G::BlockRecord& rec = G::kBlocks[ref.table];
    int pattern = 0;
    for (int i = 0; i < rec.facets; ++i)
    {
      const std::uint8_t* fr = G::kFacets[rec.facet + i];
      const SplitPiece& X = r.pieces[ref.firstPiece + fr[3]];
      const SplitPiece& Y = r.pieces[ref.firstPiece + fr[4]];
      // the shared triangle and X's fourth vertex
      int shared[3], ns = 0, x4 = -1;
      for (int a = 0; a < 4; ++a)
      {
        const int v = X.v[a];
        const bool inY = v == Y.v[0] || v == Y.v[1] || v == Y.v[2] || v == Y.v[3];
        if (inY && ns < 3)
        {
          shared[ns++] = v;
        }
        else
        {
          x4 = v;
        }
      }
      if (ns != 3 || x4 < 0)
      {
        continue;
      }
      const Vec3& a = S.pos[shared[0]];
      const Vec3 n = cross(sub(S.pos[shared[1]], a), sub(S.pos[shared[2]], a));
      const double sx = dot(n, sub(S.pos[x4], a));
      const double se = eyeSide(view, n, a);
      if (sx * se < 0)
      {
        pattern |= 1 << i; // the eye on Y's side: X before Y
      }
    }
    const std::uint8_t* order = G::kOrders + rec.order + pattern * rec.tets;
    for (int i = 0; i < rec.tets; ++i)
    {
      out.push_back({ 0, ref.firstPiece + order[i] });
    }
  };

  // back to front: ascending up to the eye's gap, descending from the top down to it, the gap last
  for (int i = 0; i < gapStart; ++i)
  {
    emit(S.seq[i]);
  }
  for (int i = L - 1; i >= gapEnd; --i)
  {
    emit(S.seq[i]);
  }
  for (int i = gapStart; i < gapEnd; ++i)
  {
    emit(S.seq[i]);
  }
  if (direction == SortDirection::FrontToBack)
  {
    std::reverse(out.begin(), out.end());
  }
}

bool faceFacetOwner(const double s[4], const double* values, const SplitFacet& f, int fourth, Id self, Id other)
{
  if (!f.onFace || f.face < 0)
  {
    return true;
  }
  const int mine = s[f.face] > values[f.value] ? 2 : 0;
  if (fourth == -2)
  {
    return mine == 2; // thesis rule
  }
  if (fourth == -1 || fourth == 1)
  {
    return true; // boundary face, or an all-grey neighbour: only this tet can draw it
  }
  if (fourth == mine)
  {
    return self < other; // local extremum (thesis Figure 2.4): the smaller id
  }
  return mine == 2;
}

namespace split
{
Block blockById(int id)
{
  Block b;
  if (id <= 0 || id >= kBlockCount)
  {
    return b;
  }
  const G::BlockRecord& rec = G::kBlocks[id];
  b.tetCount = rec.tets;
  b.facetCount = rec.facets;
  b.tets = G::kTets + rec.tet;
  b.facets = G::kFacets + rec.facet;
  b.orders = G::kOrders + rec.order;
  return b;
}

Block singleBlock(int caseIndex, int side)
{
  if (caseIndex < 0 || caseIndex >= 81 || side < 0 || side > 1)
  {
    throw Error("split::singleBlock: case index or side out of range");
  }
  return blockById(G::kSingle[caseIndex][side]);
}

int blockFaces(int id, const std::uint8_t* faces[8])
{
  if (id <= 0 || id >= kBlockCount)
  {
    return 0;
  }
  const G::BlockRecord& rec = G::kBlocks[id];
  std::uint32_t p = rec.face;
  for (int f = 0; f < rec.faces && f < 8; ++f)
  {
    faces[f] = G::kFaces + p;
    p += 1 + G::kFaces[p];
  }
  return rec.faces;
}

int casePolygon(int caseIndex, int corners[4])
{
  if (caseIndex < 0 || caseIndex >= 81)
  {
    throw Error("split::casePolygon: case index out of range");
  }
  for (int k = 0; k < 4; ++k)
  {
    corners[k] = G::kPolygon[caseIndex][1 + k];
  }
  return G::kPolygon[caseIndex][0];
}

Block innerBlock(int config)
{
  if (config < 0 || config >= 625)
  {
    throw Error("split::innerBlock: configuration out of range");
  }
  return blockById(G::kInner[config]);
}

int configIndex(const double s[4], double q1, double q2)
{
  if (isNaN(s[0]) || isNaN(s[1]) || isNaN(s[2]) || isNaN(s[3]) || isNaN(q1) || isNaN(q2))
  {
    return -1;
  }
  return config625(s, q1, q2);
}

Stats tableStats()
{
  Stats s;
  s.singleCasesWithTwoBlocks = G::kStats[0];
  s.innerConfigurations = G::kStats[1];
  s.innerWithFaceFacets = G::kStats[2];
  s.innerThesisRule = G::kStats[3];
  s.maxSingleTets = G::kStats[4];
  s.maxInnerTets = G::kStats[5];
  s.maxSingleFacets = G::kStats[6];
  s.maxInnerFacets = G::kStats[7];
  return s;
}
} // namespace split

} // namespace tetviz
