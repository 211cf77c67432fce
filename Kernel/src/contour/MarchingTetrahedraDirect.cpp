// TetViz kernel: Marching Tetrahedra without any set-up, for the first
// isosurface of a mesh (tetviz::extractDirect, MarchingTetrahedra.h).
//
// Per isovalue:
//  A  parallel scan of every tet in fixed chunks: classification, the exact
//     orientation of the active tets only (orientationSign), the crossed edges
//     as occurrences (point pair, interpolation parameter, whether the tet may
//     own the edge: non-flat), triangles whose corners refer to occurrences or
//     grey points; faces with three vertices exactly on q recorded (rare);
//  F  class-5 decisions from those faces (the FaceAdjacency rule, computed
//     from the tets on the face instead of the adjacency);
//  B  an open-addressing table of the crossed edges (size 2x the
//     occurrences, 16 bytes a slot), the owner of an edge = its occurrence
//     in the smallest non-flat tet (an atomic min on the global occurrence
//     index): MarchingTetrahedra's edge owner;
//  C  vertex numbering: owners in (tet, local edge) order, then the extras
//     (grey points, edges of flat tets only) at their first use in triangle
//     order, exactly as MarchingTetrahedra numbers them;
//  E  the sink's storage, positions/sources/normals, corners, tets, offsets.
// NormalMode::TriangleAverage: no gradient, the normals from the output
// triangles after E (MarchingTetrahedraNormals.cpp).
// Normals without given gradients: tetviz::vertexGradients at the needed
// points only (the same sums in the same order: ascending tet per point).
// Tets with all four values on one side of q are rejected before any other
// work. The chunk buffers and the edge table are the calling thread's
// scratch, kept between calls (MarchingTetrahedraDirectInternal.h): fresh
// pages cost more than the scan itself on this machine kind.
#include "MarchingTetrahedraDirectInternal.h"

#include "tetviz/mesh/Geometry.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tetviz
{
using namespace mtdetail;
using namespace mtdirect;

namespace
{

// Per-isovalue work of extractDirect.
struct DirectRun
{
  const MeshView& mesh;
  const DirectExtractOptions& opt;
  double q;
  Id grain;
  Id nChunks;
  DirectScratch& scratch;
  ChunkSpan chunks;

  DirectRun(const MeshView& m, const DirectExtractOptions& o, double value, DirectScratch& sc)
    : mesh(m)
    , opt(o)
    , q(value)
    , scratch(sc)
  {
    const Id nt = m.numberOfTets();
    grain = std::min<Id>(kMaxGrain, std::max<Id>(1024, o.mt.grainSize));
    nChunks = (nt + grain - 1) / grain;
    if (sc.chunks.size() < static_cast<std::size_t>(nChunks))
      sc.chunks.resize(static_cast<std::size_t>(nChunks));
    chunks = ChunkSpan{ sc.chunks.data(), static_cast<std::size_t>(nChunks) };
  }

  template <class S>
  void scan(const S* s, int stride, int comp, const Monitor& m);
  void decideFaces(MarchingTetrahedraStats& stats);
  template <class S>
  void output(const S* s, int stride, int comp, std::int32_t j, IsosurfaceSink& sink, MarchingTetrahedraStats& stats,
    const Monitor& m);
};

template <class S>
void DirectRun::scan(const S* s, int stride, int comp, const Monitor& m)
{
  const CaseTable& table = caseTable();
  const Id nt = mesh.numberOfTets();
  const Id np = mesh.numberOfPoints();
  const bool faceRule = opt.mt.useAdjacency;
  const bool shortest = opt.mt.shortestDiagonal;
  const double q = this->q;
  auto value = [&](Id p) { return static_cast<double>(s[p * stride + comp]); };
  auto edgePoint = [&](Id a, Id b) -> Vec3 {
    const double fa = value(a);
    const double t = (q - fa) / (value(b) - fa);
    const Vec3 pa = mesh.points[a];
    const Vec3 pb = mesh.points[b];
    return { pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2]) };
  };
  const std::uint64_t unp = static_cast<std::uint64_t>(np);
  const int clsBlack = table.entries[0].cls, clsWhite = table.entries[80].cls;
  auto processChunk = [&](Id c) {
    DirectChunk& co = chunks[c];
    co.clear();
    const Id i0 = c * grain, i1 = std::min(nt, i0 + grain);
    Id nBlack = 0, nWhite = 0; // cheap rejection: all four values on one side of q
    for (Id t = i0; t < i1; ++t)
    {
      const Id* v = mesh.tets[t];
      if ((static_cast<std::uint64_t>(v[0]) >= unp) | (static_cast<std::uint64_t>(v[1]) >= unp) |
        (static_cast<std::uint64_t>(v[2]) >= unp) | (static_cast<std::uint64_t>(v[3]) >= unp))
      {
        co.bad = true;
        continue;
      }
      {
        const double f0 = value(v[0]), f1 = value(v[1]), f2 = value(v[2]), f3 = value(v[3]);
        const int below = (f0 < q) + (f1 < q) + (f2 < q) + (f3 < q);
        const int above = (f0 > q) + (f1 > q) + (f2 > q) + (f3 > q);
        if (below == 4 || above == 4) // no NaN, no value on q
        {
          nBlack += below == 4;
          nWhite += above == 4;
          continue;
        }
      }
      double f[4];
      bool nan = false;
      int code = 0, grey = 0;
      for (int k = 0, p3 = 1; k < 4; ++k, p3 *= 3)
      {
        f[k] = value(v[k]);
        nan = nan || isNaN(f[k]);
        code += classify(f[k], q) * p3;
        grey += f[k] == q;
      }
      ++co.stats.cellsProcessed;
      if (grey >= 3 && faceRule)
      {
        // the faces lying on the isovalue: what the adjacency would tell
        for (int x = 0; x < 4; ++x)
        {
          if (f[(x + 1) & 3] == q && f[(x + 2) & 3] == q && f[(x + 3) & 3] == q)
          {
            GreyFace g;
            g.key[0] = v[(x + 1) & 3], g.key[1] = v[(x + 2) & 3], g.key[2] = v[(x + 3) & 3];
            sort3(g.key);
            g.tet = t;
            g.other = isNaN(f[x]) ? 3 : classify(f[x], q);
            co.faces.push_back(g);
          }
        }
      }
      if (nan)
      {
        ++co.stats.skippedNaN;
        continue;
      }
      const CaseEntry& e = table.entries[code];
      ++co.stats.cellsPerClass[e.cls];
      if (e.size == 0)
        continue;
      const std::array<Vec3, 4> P = mesh.corners(t);
      const int orient = orientationSign(P);
      PendingFace* pend = nullptr;
      if (e.cls == 5)
      {
        const int x = e.faceVertex;
        const bool white = f[x] > q;
        if (!faceRule)
        {
          ++co.stats.faceThesisRule;
          if (!white)
            continue;
          ++co.stats.faceEmitted;
        }
        else
        {
          PendingFace pf;
          pf.key[0] = v[(x + 1) & 3], pf.key[1] = v[(x + 2) & 3], pf.key[2] = v[(x + 3) & 3];
          sort3(pf.key);
          pf.tet = t;
          pf.tri = -1;
          pf.white = white;
          co.pending.push_back(pf);
          pend = &co.pending.back();
        }
      }
      // crossed edges as occurrences, in local edge order (the owner's order)
      co.occ.ensure(co.occ.size() + 6);
      co.corners.ensure(co.corners.size() + 6);
      co.tets.ensure(co.tets.size() + 2);
      std::uint32_t occOf[6];
      for (int lk = 0; lk < 6; ++lk)
      {
        const int ia = kTetEdge[lk][0], ib = kTetEdge[lk][1];
        const double fa = f[ia], fb = f[ib];
        if ((fa < q && fb > q) || (fa > q && fb < q))
        {
          const bool swap = v[ib] < v[ia];
          const Id a = swap ? v[ib] : v[ia];
          const Id b = swap ? v[ia] : v[ib];
          const double ga = swap ? fb : fa, gb = swap ? fa : fb;
          occOf[lk] = static_cast<std::uint32_t>(co.occ.size());
          Occurrence o;
          o.key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
          o.a = a, o.b = b;
          o.t = (q - ga) / (gb - ga);
          o.flags = orient != 0 ? kMayOwn : 0;
          o.slot = 0;
          co.occ.push_back(o);
        }
      }
      std::uint64_t k[4];   // corner identity (degeneracy test)
      std::uint64_t ref[4]; // corner reference
      Id ea[4], eb[4];
      for (int c2 = 0; c2 < e.size; ++c2)
      {
        const std::uint8_t pc = e.poly[c2];
        if (pc >= kGrey)
        {
          k[c2] = ref[c2] = kPointCorner | static_cast<std::uint64_t>(v[pc - kGrey]);
        }
        else
        {
          const Occurrence& o = co.occ[occOf[pc]];
          k[c2] = o.key;
          ref[c2] = occOf[pc];
          ea[c2] = o.a, eb[c2] = o.b;
        }
      }
      const bool flip = orient < 0;
      Vec3 cp[4];
      if (orient == 0)
      {
        for (int c2 = 0; c2 < e.size; ++c2)
        {
          const std::uint8_t pc = e.poly[c2];
          cp[c2] = pc >= kGrey ? mesh.points[v[pc - kGrey]] : edgePoint(ea[c2], eb[c2]);
        }
      }
      auto emitTri = [&](int ia, int ib, int ic) {
        if (droppedTriangle(k, cp, orient == 0, ia, ib, ic, co.stats))
          return;
        const int second = flip ? ic : ib, third = flip ? ib : ic;
        const std::uint32_t pos = static_cast<std::uint32_t>(co.corners.size());
        const int order[3] = { ia, second, third };
        for (int r = 0; r < 3; ++r)
        {
          co.corners.push_back(ref[order[r]]);
          if ((ref[order[r]] & kPointCorner) || orient == 0)
            co.extraPos.push_back(pos + r);
        }
        if (pend)
          pend->tri = static_cast<std::int64_t>(co.tets.size());
        co.tets.push_back(t);
      };
      if (e.size == 3)
      {
        emitTri(0, 1, 2);
      }
      else
      {
        emitQuad(shortest, [&](int c2) { return edgePoint(ea[c2], eb[c2]); }, emitTri);
      }
    }
    co.stats.cellsProcessed += nBlack + nWhite;
    co.stats.cellsPerClass[clsBlack] += nBlack;
    co.stats.cellsPerClass[clsWhite] += nWhite;
  };
  constexpr Id kChunksPerBlock = 64;
  for (Id b0 = 0; b0 < nChunks; b0 += kChunksPerBlock)
  {
    m.checkAbort();
    const Id b1 = std::min(nChunks, b0 + kChunksPerBlock);
    forChunks(b1 - b0, [&](Id c) { processChunk(b0 + c); });
  }
}

// Class-5 facets: the FaceAdjacency rule of MarchingTetrahedra, with the tets
// on each face found among the recorded faces (every tet containing a face
// whose three vertices are on q recorded it).
void DirectRun::decideFaces(MarchingTetrahedraStats& stats)
{
  std::vector<GreyFace> faces;
  bool any = false;
  for (const DirectChunk& co : chunks)
  {
    any = any || !co.pending.empty();
  }
  if (!any)
    return;
  for (const DirectChunk& co : chunks)
    faces.insert(faces.end(), co.faces.begin(), co.faces.end());
  std::sort(faces.begin(), faces.end());
  for (DirectChunk& co : chunks)
  {
    for (const PendingFace& pf : co.pending)
    {
      GreyFace probe;
      probe.key[0] = pf.key[0], probe.key[1] = pf.key[1], probe.key[2] = pf.key[2];
      probe.tet = -1;
      auto lo = std::lower_bound(faces.begin(), faces.end(), probe);
      auto hi = lo;
      while (hi != faces.end() && hi->key[0] == pf.key[0] && hi->key[1] == pf.key[1] && hi->key[2] == pf.key[2])
        ++hi;
      const Id onFace = static_cast<Id>(hi - lo); // tets on the face, this one included
      bool emit = pf.white;
      if (onFace <= 1)
      {
        emit = true;
        ++stats.faceBoundary;
      }
      else if (onFace > 2)
      {
        ++stats.faceNonManifold;
      }
      else
      {
        const GreyFace& n = lo->tet == pf.tet ? *(lo + 1) : *lo;
        const int mine = pf.white ? 2 : 0;
        if (n.other == 1 || n.other == 3)
        {
          emit = true;
          ++stats.facePlateau;
        }
        else if (n.other == mine)
        {
          emit = pf.tet < n.tet;
          ++(emit ? stats.faceExtremumEmitted : stats.faceExtremumSkipped);
        }
        else
        {
          ++stats.faceThesisRule;
        }
      }
      if (emit)
        ++stats.faceEmitted;
      else if (pf.tri >= 0)
        co.tets[static_cast<std::size_t>(pf.tri)] = -1;
    }
  }
}


template <class S>
void DirectRun::output(const S* s, int stride, int comp, std::int32_t j, IsosurfaceSink& sink,
  MarchingTetrahedraStats& stats, const Monitor& m)
{
  const double q = this->q;
  auto value = [&](Id p) { return static_cast<double>(s[p * stride + comp]); };
  (void)value;
  // ---- B: the table of crossed edges, owners by atomic min
  Id nOcc = 0;
  for (DirectChunk& co : chunks)
  {
    if (co.bad)
      throw Error("extractDirect: a point id is out of range");
    co.occBase = static_cast<std::uint32_t>(nOcc); // checked below
    nOcc += static_cast<Id>(co.occ.size());
  }
  std::uint64_t cap = 64;
  while (cap < 2 * static_cast<std::uint64_t>(nOcc) + 1)
    cap <<= 1;
  if (cap > (std::uint64_t(1) << 32) || static_cast<std::uint64_t>(nOcc) >= kExtraTag)
    throw Error("extractDirect: too many crossed edges");
  const std::uint64_t mask = cap - 1;
  if (scratch.slotCapacity < cap)
  {
    scratch.slots.reset(); // before the new one: no two tables at once
    scratch.slots.reset(new EdgeSlot[cap]);
    scratch.slotCapacity = cap;
  }
  EdgeSlot* T = scratch.slots.get();
  tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, cap, 1 << 15), [&](const tbb::blocked_range<std::uint64_t>& r) {
    for (std::uint64_t h = r.begin(); h != r.end(); ++h)
    {
      T[h].key = kEmptyKey;
      T[h].best = kNoOwner;
    }
  });
  forChunks(nChunks, [&](Id c) {
    DirectChunk& co = chunks[c];
    const std::size_t n = co.occ.size();
    for (std::size_t i = 0; i < n; ++i)
    {
      Occurrence& o = co.occ[i];
      std::uint64_t h = hashKey(o.key) & mask;
      for (;;)
      {
        std::uint64_t cur = __atomic_load_n(&T[h].key, __ATOMIC_RELAXED);
        if (cur == kEmptyKey)
        {
          if (__atomic_compare_exchange_n(&T[h].key, &cur, o.key, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED))
            break;
        }
        if (cur == o.key)
          break;
        h = (h + 1) & mask;
      }
      o.slot = static_cast<std::uint32_t>(h);
      if (o.flags & kMayOwn)
      {
        const std::uint32_t mine = co.occBase + static_cast<std::uint32_t>(i);
        std::uint32_t cur = __atomic_load_n(&T[h].best, __ATOMIC_RELAXED);
        while (mine < cur &&
          !__atomic_compare_exchange_n(&T[h].best, &cur, mine, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED))
        {
        }
      }
    }
  });
  // ---- C: owners marked, counted and numbered in chunk order
  forChunks(nChunks, [&](Id c) {
    DirectChunk& co = chunks[c];
    Id n = 0;
    for (std::size_t i = 0; i < co.occ.size(); ++i)
    {
      Occurrence& o = co.occ[i];
      if ((o.flags & kMayOwn) && T[o.slot].best == co.occBase + static_cast<std::uint32_t>(i))
      {
        o.flags |= kOwner;
        ++n;
      }
    }
    co.owners = n;
  });
  Id nOwned = 0, nTri = 0;
  for (DirectChunk& co : chunks)
  {
    addStats(stats, co.stats);
    co.vertexBase = nOwned;
    nOwned += co.owners;
    co.triBase = nTri;
    for (std::size_t i = 0; i < co.tets.size(); ++i)
      nTri += co.tets[i] >= 0;
  }
  forChunks(nChunks, [&](Id c) {
    DirectChunk& co = chunks[c];
    Id next = co.vertexBase;
    for (std::size_t i = 0; i < co.occ.size(); ++i)
      if (co.occ[i].flags & kOwner)
        T[co.occ[i].slot].vid = static_cast<std::uint32_t>(next++);
  });
  // extras at their first use, in triangle order (grey points; edges of flat tets only)
  struct Extra
  {
    Id a, b;
    double t;
  };
  std::vector<Extra> extras;
  std::unordered_map<Id, Id> pointExtra;
  for (DirectChunk& co : chunks)
  {
    for (const std::uint32_t pos : co.extraPos)
    {
      if (co.tets[pos / 3] < 0)
        continue; // class-5 facet not emitted
      const std::uint64_t r = co.corners[pos];
      if (r & kPointCorner)
      {
        const Id p = static_cast<Id>(r & ~kPointCorner);
        if (pointExtra.emplace(p, nOwned + static_cast<Id>(extras.size())).second)
          extras.push_back(Extra{ p, p, 0.0 });
      }
      else
      {
        const Occurrence& o = co.occ[r];
        EdgeSlot& e = T[o.slot];
        if (e.best == kNoOwner)
        {
          if (nOwned + static_cast<Id>(extras.size()) >= static_cast<Id>(kExtraTag))
            throw Error("extractDirect: too many isosurface vertices");
          e.best = kExtraTag;
          e.vid = static_cast<std::uint32_t>(nOwned + static_cast<Id>(extras.size()));
          extras.push_back(Extra{ o.a, o.b, o.t });
        }
      }
    }
  }
  const Id nV = nOwned + static_cast<Id>(extras.size());

  // ---- normals: the gradients of the needed points (when not given)
  const bool triangleAverage = opt.normals && opt.mt.normalMode == NormalMode::TriangleAverage;
  const bool wantNormals = opt.normals && !triangleAverage;
  const double* grad = nullptr;
  GradientScratch& gs = scratch.gradients;
  const bool useIndex = wantNormals && !opt.gradients;
  if (wantNormals && opt.gradients)
  {
    if (static_cast<Id>(opt.gradients->size()) != 3 * mesh.numberOfPoints())
      throw Error("extractDirect: gradients must have 3 values per point");
    grad = opt.gradients->data();
  }
  else if (useIndex && nV > 0)
  {
    // the endpoints of the crossed edges (in parallel) and the grey points
    // (a superset of the vertices' sources: the same gradients)
    prepareMarks(gs, mesh.numberOfPoints());
    std::uint8_t* marks = gs.marked.data();
    forChunks(nChunks, [&](Id c) {
      const DirectChunk& co = chunks[c];
      for (std::size_t i = 0; i < co.occ.size(); ++i)
      {
        markPoint(marks, co.occ[i].a);
        markPoint(marks, co.occ[i].b);
      }
    });
    for (const Extra& x : extras)
      marks[x.a] = 1;
    gradientsAt(mesh, gs);
    grad = gs.grad.data();
  }
  m.checkAbort();

  // ---- E: the caller's storage and the output
  const IsosurfaceBlock blk = sink.allocate(j, nTri, nV);
  if ((!blk.points && !blk.pointsFloat && nV > 0) || (!blk.triangles && nTri > 0))
    throw Error("extractDirect: the sink gave no point or triangle storage");
  const bool sources = opt.mt.computeSources && blk.sources;
  const bool normals = grad && (blk.normals || blk.normalsFloat);
  const Id* gIndex = useIndex ? gs.index.data() : nullptr;
  auto writeAll = [&](auto* X) {
    auto writeVertex = [&](Id v, Id a, Id b, double t) {
      const double pa[3] = { static_cast<double>(X[3 * a]), static_cast<double>(X[3 * a + 1]),
        static_cast<double>(X[3 * a + 2]) };
      double x[3];
      if (a == b)
      {
        x[0] = pa[0], x[1] = pa[1], x[2] = pa[2];
      }
      else
      {
        for (int c = 0; c < 3; ++c)
          x[c] = pa[c] + t * (static_cast<double>(X[3 * b + c]) - pa[c]);
      }
      if (blk.points)
      {
        for (int c = 0; c < 3; ++c)
          blk.points[3 * v + c] = x[c];
      }
      else
      {
        for (int c = 0; c < 3; ++c)
          blk.pointsFloat[3 * v + c] = static_cast<float>(x[c]);
      }
      if (sources)
        blk.sources[v] = IsoVertexSource{ a, b, t };
      if (normals)
        writeGradientNormal(blk, v, grad + 3 * (gIndex ? gIndex[a] : a), grad + 3 * (gIndex ? gIndex[b] : b), t);
    };
    forChunks(nChunks, [&](Id c) {
      DirectChunk& co = chunks[c];
      for (std::size_t i = 0; i < co.occ.size(); ++i)
      {
        const Occurrence& o = co.occ[i];
        if (o.flags & kOwner)
          writeVertex(T[o.slot].vid, o.a, o.b, o.t);
      }
      Id out = co.triBase;
      const std::size_t ntc = co.tets.size();
      for (std::size_t i = 0; i < ntc; ++i)
      {
        if (co.tets[i] < 0)
          continue;
        for (int r = 0; r < 3; ++r)
        {
          const std::uint64_t ref = co.corners[3 * i + r];
          const Id id = (ref & kPointCorner) ? pointExtra.find(static_cast<Id>(ref & ~kPointCorner))->second
                                             : static_cast<Id>(T[co.occ[ref].slot].vid);
          blk.triangles[3 * out + r] = blk.vertexBase + id;
        }
        if (blk.triangleTet)
          blk.triangleTet[out] = co.tets[i];
        if (blk.offsets)
          blk.offsets[out] = blk.offsetBase + 3 * out;
        ++out;
      }
    });
    for (std::size_t x = 0; x < extras.size(); ++x)
      writeVertex(nOwned + static_cast<Id>(x), extras[x].a, extras[x].b, extras[x].t);
  };
  if (mesh.points.type == ValueType::Float32)
    writeAll(static_cast<const float*>(mesh.points.data));
  else
    writeAll(static_cast<const double*>(mesh.points.data));
  if (blk.offsets)
    blk.offsets[nTri] = blk.offsetBase + 3 * nTri;
  if (triangleAverage)
    triangleAverageNormals(blk, nTri, nV);
  (void)q;
}

} // namespace

MarchingTetrahedraStats extractDirect(const MeshView& mesh, const std::vector<double>& isovalues,
  IsosurfaceSink& sink, const DirectExtractOptions& options, const Monitor& m)
{
  Timer timer;
  if (!mesh.hasScalars())
    throw Error("extractDirect: the mesh has no scalars");
  if (mesh.scalars.size() < mesh.numberOfPoints())
    throw Error("extractDirect: fewer scalars than points");
  if (mesh.numberOfPoints() >= (Id(1) << 31))
    throw Error("extractDirect: point ids must fit in 31 bits");
  MarchingTetrahedraStats stats;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const double q = isovalues[j];
    if (isNaN(q))
      throw Error("MarchingTetrahedra: the isovalue is NaN");
    m.report(static_cast<double>(j) / static_cast<double>(isovalues.size()), "marching tetrahedra (direct)");
    ScratchLease lease;
    DirectRun run(mesh, options, q, lease.get());
    mesh.scalars.visit([&](auto* s, int stride, int comp) {
      run.scan(s, stride, comp, m);
      run.decideFaces(stats);
      run.output(s, stride, comp, static_cast<std::int32_t>(j), sink, stats, m);
    });
  }
  m.report(1.0, "marching tetrahedra (direct)");
  stats.seconds = timer.seconds();
  return stats;
}

} // namespace tetviz
