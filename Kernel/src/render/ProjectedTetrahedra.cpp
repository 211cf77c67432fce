// TetViz kernel: the projected-tetrahedra renderer (ProjectedTetrahedra.h):
// per frame, the points to eye space, every tetrahedron of the order
// projected (its record for the tiles written) and binned into tiles, the
// tiles rendered in parallel (renderTile, ProjectedTetrahedraTiles.cpp);
// and the centroid depth order. What it shares with the
// other ProjectedTetrahedra*.cpp files: ProjectedTetrahedraInternal.h.
#include "ProjectedTetrahedraInternal.h"

#include "tetviz/mesh/LargeBuffer.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>

namespace tetviz
{

using namespace projected;

// ------------------------------------------------------------------ renderer

namespace projected
{
struct Box
{
  std::int32_t x0, x1, y0, y1;
};

/// What steps 2 and 3 of a frame without a DTF depend on, besides the eye
/// points and scalars (compared bit for bit in step 1) and the order.
struct ProjectionKey
{
  Camera camera;
  int width = 0, height = 0, handed = 0, tileSize = 0;
  bool tetRecords = false;
  std::size_t maxTetRecordBytes = 0;
  TransferFunction tf;
  bool same(const Camera& c, int w, int h, int hd, const ProjectedTetrahedraOptions& o, const TransferFunction& f) const
  {
    auto eq3 = [](const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    auto eqd = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    return eq3(camera.position, c.position) && eq3(camera.focalPoint, c.focalPoint) && eq3(camera.viewUp, c.viewUp) &&
      eqd(camera.viewAngle, c.viewAngle) && camera.parallelProjection == c.parallelProjection &&
      eqd(camera.parallelScale, c.parallelScale) && eqd(camera.nearClip, c.nearClip) &&
      eqd(camera.farClip, c.farClip) && width == w && height == h && handed == hd && tileSize == o.tileSize &&
      tetRecords == o.tetRecords && maxTetRecordBytes == o.maxTetRecordBytes && tf.sameTable(f);
  }
};

/// The projection pass's records, one per order position, in storage that
/// is not value-initialized (LargeBuffer: huge pages where the system has
/// them): the pass writes the record of every tet it bins (the only ones the
/// tiles read), so a first frame neither clears up to maxTetRecordBytes
/// serially nor touches the pages of tets it does not draw.
using RecordStore = LargeBuffer<TetRecord>;

struct __attribute__((visibility("hidden"))) FrameScratch
{
  RecordStore records;
  std::vector<Vec3> eye;
  std::vector<double> scalars;
  std::vector<std::uint8_t> seen;
  tbb::enumerable_thread_specific<TileState> states;
  // Steps 2 and 3 of the last frame (kept between frames: no page faults),
  // and whether they still hold for the next frame (projectionValid: the
  // frame had no DTF; its key, order, eye points and scalars).
  std::vector<Box> boxes;
  std::vector<std::uint8_t> info;
  std::vector<std::int64_t> offsets;
  std::vector<std::int32_t> lists;
  std::vector<std::int64_t> binCursor; // binning: per chunk of the order and tile
  bool projectionValid = false;
  ProjectionKey key;
  std::vector<Id> order;
  ProjectedTetrahedraStats projectionStats; // the counts of steps 2 and 3
};
} // namespace projected

ProjectedTetrahedraRenderer::ScratchPtr::ScratchPtr()
  : p(new FrameScratch)
{
}
ProjectedTetrahedraRenderer::ScratchPtr::ScratchPtr(const ScratchPtr&)
  : p(new FrameScratch)
{
}
ProjectedTetrahedraRenderer::ScratchPtr::~ScratchPtr()
{
  delete this->p;
}

void ProjectedTetrahedraRenderer::setMesh(const MeshView& mesh, const Monitor& monitor)
{
  mesh.checkIndices();
  if (!mesh.hasScalars())
  {
    throw Error("volume rendering needs point scalars");
  }
  this->Mesh = mesh;
  this->Scratch->projectionValid = false;
  const Id n = mesh.numberOfTets();
  this->Orientation.assign(static_cast<std::size_t>(n), 0);
  monitor.report(0.0, "projected tetrahedra: orientation");
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const auto c = mesh.corners(t);
      this->Orientation[t] = static_cast<signed char>(orientationExact(c[0], c[1], c[2], c[3]));
    }
  });
  this->Degenerate = static_cast<Id>(std::count(this->Orientation.begin(), this->Orientation.end(), 0));
  monitor.report(1.0, "projected tetrahedra: orientation");
}

void ProjectedTetrahedraRenderer::setModelMatrix(const double* m)
{
  if (!m)
  {
    this->HaveModel = false;
    return;
  }
  bool identity = true;
  for (int k = 0; k < 16; ++k)
  {
    this->Model[k] = m[k];
    identity = identity && m[k] == ((k % 5 == 0) ? 1.0 : 0.0);
  }
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
  {
    throw Error("the model matrix must be affine (last row 0 0 0 1)");
  }
  this->HaveModel = !identity;
}

VolumeImage ProjectedTetrahedraRenderer::render(
  const VolumeRenderSettings& s, const Id* order, Id n, const Monitor& monitor)
{
  VolumeImage img;
  this->render(s, order, n, img, monitor);
  return img;
}

void ProjectedTetrahedraRenderer::render(
  const VolumeRenderSettings& s, const Id* order, Id n, VolumeImage& img, const Monitor& monitor)
{
  Timer timer;
  this->Stats = ProjectedTetrahedraStats();
  const PixelRays rays(s.camera, s.width, s.height);
  TransferFunction tf = s.transferFunction;
  // Discontinuous transfer function (optional): a compiled copy, and which
  // of its discontinuities are jumps.
  DiscontinuousTransferFunction dtfCopy;
  const DiscontinuousTransferFunction* dtf = nullptr;
  std::vector<std::uint8_t> jump;
  if (s.dtf)
  {
    dtfCopy = *s.dtf;
    dtfCopy.compile();
    dtf = &dtfCopy;
    for (const auto& d : dtf->discontinuities())
    {
      jump.push_back(d.left.r != d.right.r || d.left.g != d.right.g || d.left.b != d.right.b || d.left.a != d.right.a);
    }
    if (s.shading.enabled && dtf->hasSurfaces() && !s.gradients)
    {
      throw Error("shaded isosurfaces need the vertex gradients (VolumeRenderSettings::gradients)");
    }
  }
  else
  {
    tf.compile();
  }
  if (!(s.unitDistance > 0.0) || !std::isfinite(s.unitDistance))
  {
    throw Error("the scalar opacity unit distance must be positive");
  }
  const double invUnit = 1.0 / s.unitDistance;
  const Id numTets = this->Mesh.numberOfTets();
  if (n > 0 && !order)
  {
    throw Error("projected tetrahedra: no visibility order given");
  }
  if (n > numTets)
  {
    throw Error("projected tetrahedra: the visibility order has more entries (" + std::to_string(n) +
      ") than the mesh has tetrahedra (" + std::to_string(numTets) + ")");
  }
  if (n > std::numeric_limits<std::int32_t>::max())
  {
    throw Error("projected tetrahedra: too many tetrahedra");
  }
  {
    std::vector<std::uint8_t>& seen = this->Scratch->seen;
    seen.assign(static_cast<std::size_t>(numTets), 0);
    for (Id k = 0; k < n; ++k)
    {
      const Id t = order[k];
      if (t < 0 || t >= numTets)
      {
        throw Error("projected tetrahedra: the visibility order lists tet " + std::to_string(t) +
          ", out of range [0, " + std::to_string(numTets) + ")");
      }
      if (seen[t])
      {
        throw Error("projected tetrahedra: the visibility order lists tet " + std::to_string(t) + " twice");
      }
      seen[t] = 1;
    }
  }
  const int W = s.width, H = s.height;
  img.resize(W, H);
  this->Violations.assign(img.pixels(), 0);
  this->Stats.tetsInOrder = n;

  // 1. Eye coordinates of all points.
  const Id np = this->Mesh.numberOfPoints();
  std::vector<Vec3>& eye = this->Scratch->eye;
  // The scalars as doubles, for the projection pass (one load each, not a
  // dispatch on the value type).
  std::vector<double>& scal = this->Scratch->scalars;
  monitor.report(0.0, "projected tetrahedra: transform");
  // Steps 2 and 3 of the last frame may be reused (ProjectedTetrahedraOptions::
  // reuseProjection) when everything they depend on is the same bit for bit:
  // the eye points and scalars are compared here with those of the last
  // frame as they are overwritten.
  FrameScratch& scratch = *this->Scratch.p;
  const bool wasValid = scratch.projectionValid && eye.size() == static_cast<std::size_t>(np);
  scratch.projectionValid = false;
  std::atomic<bool> pointsChanged{ !wasValid };
  eye.resize(static_cast<std::size_t>(np));
  scal.resize(static_cast<std::size_t>(np));
  tbb::parallel_for(tbb::blocked_range<Id>(0, np, 8192), [&](const tbb::blocked_range<Id>& r) {
    bool changed = false;
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      Vec3 p = this->Mesh.points[i];
      if (this->HaveModel)
      {
        const double* M = this->Model;
        p = { M[0] * p[0] + M[1] * p[1] + M[2] * p[2] + M[3], M[4] * p[0] + M[5] * p[1] + M[6] * p[2] + M[7],
          M[8] * p[0] + M[9] * p[1] + M[10] * p[2] + M[11] };
      }
      const Vec3 e = rays.toEye(p);
      const double sc = this->Mesh.scalars[i];
      changed = changed || std::memcmp(&e, &eye[i], sizeof e) != 0 || std::memcmp(&sc, &scal[i], sizeof sc) != 0;
      eye[i] = e;
      scal[i] = sc;
    }
    if (changed)
    {
      pointsChanged.store(true, std::memory_order_relaxed);
    }
  });
  // The orientation in eye space: the model matrix may mirror.
  int mirror = 1;
  if (this->HaveModel)
  {
    const double* M = this->Model;
    const double det = M[0] * (M[5] * M[10] - M[6] * M[9]) - M[1] * (M[4] * M[10] - M[6] * M[8]) +
      M[2] * (M[4] * M[9] - M[5] * M[8]);
    if (det == 0.0)
    {
      throw Error("the model matrix is singular");
    }
    mirror = det > 0.0 ? 1 : -1;
  }
  // Eye space (right, up, forward) is left-handed relative to world space.
  const int handed = -mirror;

  // 2. Footprints (bounding pixel ranges) of every tet in the order.
  const double tProjection = timer.seconds();
  double tBinning = tProjection, tTiles = tProjection; // (a reused frame runs neither step 2 nor 3)
  monitor.checkAbort();
  monitor.report(0.05, "projected tetrahedra: project");
  const double farDepth = rays.farDepth();
  // Without a DTF the pass also writes every binned tet's record for the
  // tiles (TetRecord; count 0: the tile sets the tet up itself); the records
  // of the tets it does not bin (degenerate, transparent, culled) are
  // neither written nor read.
  // Within ProjectedTetrahedraOptions::maxTetRecordBytes only; else the
  // store is released.
  const bool useRecords = !dtf && this->Options.tetRecords &&
    static_cast<double>(n) * sizeof(TetRecord) <= static_cast<double>(this->Options.maxTetRecordBytes);
  RecordStore& recordStore = scratch.records;
  const int ts = std::max(4, this->Options.tileSize);
  const int tilesX = (W + ts - 1) / ts, tilesY = (H + ts - 1) / ts;
  const int numTiles = tilesX * tilesY;
  std::vector<std::int64_t>& offsets = scratch.offsets;
  std::vector<std::int32_t>& lists = scratch.lists;
  const bool c1On = dtf && this->Options.c1Threshold >= 0.0;
  const bool c1Apply = c1On && this->Options.dtfRendering == DtfRendering::VertexColors && !dtf->surfacesOnly();
  std::vector<double> c1Where(c1Apply ? static_cast<std::size_t>(n) : 0, std::numeric_limits<double>::quiet_NaN());
  // Steps 2 and 3 hold from the last frame when nothing they depend on
  // changed (their records, boxes and tile lists are kept).
  const bool reuse = this->Options.reuseProjection && !dtf && wasValid &&
    !pointsChanged.load(std::memory_order_relaxed) && n == static_cast<Id>(scratch.order.size()) &&
    (n == 0 || std::memcmp(order, scratch.order.data(), static_cast<std::size_t>(n) * sizeof(Id)) == 0) &&
    scratch.key.same(s.camera, W, H, handed, this->Options, tf) &&
    (!useRecords || recordStore.size() >= static_cast<std::size_t>(n));
  TetRecord* records = useRecords ? recordStore.data() : nullptr;
  if (reuse)
  {
    const ProjectedTetrahedraStats& ps = scratch.projectionStats;
    this->Stats.tetsDegenerate = ps.tetsDegenerate;
    this->Stats.tetsTransparent = ps.tetsTransparent;
    this->Stats.tetsNearClipped = ps.tetsNearClipped;
    this->Stats.tetsCulled = ps.tetsCulled;
    this->Stats.classCounts = ps.classCounts;
    this->Stats.tetsDrawn = ps.tetsDrawn;
    this->Stats.tetRecordBytes = ps.tetRecordBytes;
    this->Stats.projectionReused = true;
    scratch.projectionValid = true;
  }
  else
  {
    std::vector<Box>& boxes = scratch.boxes;
    boxes.resize(static_cast<std::size_t>(n));
    std::vector<std::uint8_t>& info = scratch.info; // 0..4 class, 8 clipped, 16 culled, 32 degenerate, 64 transparent
    info.resize(static_cast<std::size_t>(n));
    struct DtfCounts
    {
      Id crossed = 0, pieces = 0, facets = 0, triangles = 0;
      SplitResult split;
    };
    tbb::combinable<DtfCounts> dtfCounts;
    std::vector<float> colorErrors(c1On ? static_cast<std::size_t>(n) : 0, 0.0f);
    if (useRecords)
      recordStore.reserve(static_cast<std::size_t>(n));
    else
      recordStore.release();
    records = useRecords ? recordStore.data() : nullptr;
    this->Stats.tetRecordBytes = useRecords ? static_cast<std::size_t>(n) * sizeof(TetRecord) : 0;
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 2048), [&](const tbb::blocked_range<Id>& r) {
      for (Id k = r.begin(); k != r.end(); ++k)
      {
        // The order is a permutation: the tets, their points and scalars are
        // read at random. Prefetched: the tet 16 positions on, the points of
        // the tet 8 on (its corners are in the cache by then).
        if (k + 16 < r.end())
        {
          __builtin_prefetch(this->Mesh.tets[order[k + 16]]);
          __builtin_prefetch(&this->Orientation[order[k + 16]]);
        }
        if (k + 8 < r.end())
        {
          const Id* w = this->Mesh.tets[order[k + 8]];
          for (int c = 0; c < 4; ++c)
          {
            __builtin_prefetch(&eye[w[c]]);
            __builtin_prefetch(&scal[w[c]]);
          }
        }
        const Id t = order[k];
        const int o = this->Orientation[t];
        if (o == 0)
        {
          info[k] = 32;
          continue;
        }
        const Id* v = this->Mesh.tets[t];
        {
          double lo = scal[v[0]], hi = lo;
          for (int c = 1; c < 4; ++c)
          {
            const double sc = scal[v[c]];
            lo = std::min(lo, sc);
            hi = std::max(hi, sc);
          }
          if (dtf ? !dtfVisible(*dtf, lo, hi) : !(tf.maxOpacityOver(lo, hi) > 0.0))
          {
            info[k] = 64;
            continue;
          }
          if (dtf)
          {
            DtfCounts& dc = dtfCounts.local();
            const double sc[4] = { scal[v[0]], scal[v[1]], scal[v[2]], scal[v[3]] };
            if (c1On)
            {
              colorErrors[k] = static_cast<float>(dtf->colorError(sc, c1Apply ? &c1Where[k] : nullptr));
            }
            const std::vector<double>& DX = dtf->values();
            const int c0 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), lo) - DX.begin());
            const int c1 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), hi) - DX.begin());
            if (hi > lo && c1 > c0)
            {
              ++dc.crossed;
              splitTetrahedron(sc, DX.data() + c0, c1 - c0, dc.split);
              dc.pieces += static_cast<Id>(dc.split.pieces.size());
              dc.facets += static_cast<Id>(dc.split.facets.size());
              for (const auto& f : dc.split.facets)
              {
                dc.triangles += f.count - 2;
              }
            }
          }
        }
        const Vec3 E[4] = { eye[v[0]], eye[v[1]], eye[v[2]], eye[v[3]] };
        int fs[4];
        FacePlane planes[4];
        for (int f = 0; f < 4; ++f)
        {
          planes[f] = canonicalPlane(E, f, o * handed);
          fs[f] = faceSign(planes[f].n, planes[f].a, rays.parallel());
        }
        Footprint fp;
        if (!computeFootprint(E, fs, rays, farDepth, fp))
        {
          info[k] = 16 | (fp.clipped ? 8 : 0);
          continue;
        }
        boxes[k] = Box{ fp.x0, fp.x1, fp.y0, fp.y1 };
        info[k] = static_cast<std::uint8_t>(fp.clipped ? 8 : static_cast<int>(fp.cls));
        if (useRecords)
        {
          // What renderTile computes of the tet, once (the same arithmetic).
          TetRecord& R = records[k];
          R.count = 0;
          if (!fp.clipped && fp.count <= 4)
          {
            TetPlanes& tp = R.tp;
            double smin = HUGE_VAL, smax = -HUGE_VAL;
            for (int f = 0; f < 4; ++f)
            {
              const FacePlane& fpl = planes[f];
              tp.nx[f] = fpl.n[0];
              tp.ny[f] = fpl.n[1];
              tp.nz[f] = fpl.n[2];
              tp.h[f] = fpl.h;
              const double Hf = fpl.h - dot(fpl.n, E[f]);
              const double invH = Hf > 0.0 ? 1.0 / Hf : 0.0;
              tp.tie[f] = fpl.tieInside;
              const double sv = scal[v[f]];
              tp.ws[f] = sv * invH;
              smin = std::min(smin, sv);
              smax = std::max(smax, sv);
            }
            tp.smin = smin;
            tp.smax = smax;
            for (int c = 0; c < fp.count; ++c)
              R.poly[c] = fp.poly[c];
            R.x0 = fp.x0;
            R.x1 = fp.x1;
            R.y0 = fp.y0;
            R.y1 = fp.y1;
            R.pieceLo = tf.pieceOf(smin);
            R.pieceHi = tf.pieceOf(smax);
            R.count = fp.count;
          }
        }
      }
    });

    if (dtf)
    {
      dtfCounts.combine_each([&](const DtfCounts& c) {
        this->Stats.tetsCrossed += c.crossed;
        this->Stats.splitPieces += c.pieces;
        this->Stats.isosurfaceFacets += c.facets;
        this->Stats.isosurfaceTriangles += c.triangles;
      });
    }
    if (c1On)
    {
      // C1 breakpoints: the tets whose colour error exceeds the threshold,
      // largest first, within the budget (culled tets do not count).
      std::vector<Id> q;
      for (Id k = 0; k < n; ++k)
      {
        if (!(info[k] & (16 | 32 | 64)))
        {
          this->Stats.c1MaxError = std::max(this->Stats.c1MaxError, static_cast<double>(colorErrors[k]));
          if (colorErrors[k] > this->Options.c1Threshold)
          {
            q.push_back(k);
          }
        }
      }
      this->Stats.c1Candidates = static_cast<Id>(q.size());
      const Id budget = this->Options.c1Budget;
      this->Stats.c1Split = budget < 0 ? this->Stats.c1Candidates : std::min(budget, this->Stats.c1Candidates);
      if (c1Apply)
      {
        // Split the largest errors first (ties: the order position), the rest
        // keep the vertex-interpolated colour.
        std::sort(q.begin(), q.end(), [&](Id a, Id b) {
          return colorErrors[a] != colorErrors[b] ? colorErrors[a] > colorErrors[b] : a < b;
        });
        for (std::size_t r = static_cast<std::size_t>(this->Stats.c1Split); r < q.size(); ++r)
        {
          c1Where[q[r]] = std::numeric_limits<double>::quiet_NaN();
        }
        for (Id k = 0; k < n; ++k)
        {
          if (!(colorErrors[k] > this->Options.c1Threshold) || (info[k] & (16 | 32 | 64)))
          {
            c1Where[k] = std::numeric_limits<double>::quiet_NaN();
          }
        }
      }
    }

    tBinning = timer.seconds();
    // 3. Binning into tiles, front to back (the order is back to front), in
    // chunks of the order in parallel: each chunk counts its tets per tile;
    // a chunk's part of a tile's list follows those of the chunks after it
    // (the fill goes from the back of the order to its front), and each
    // chunk fills its parts from its last tet to its first. The same lists,
    // entry for entry, as one pass from k = n - 1 down to 0.
    struct ChunkCounts
    {
      Id degenerate = 0, transparent = 0, nearClipped = 0, culled = 0, drawn = 0;
      std::array<Id, 5> classes{};
    };
    const Id minChunk = 16384;
    const Id maxCells = Id(1) << 20; // chunks x tiles counters at most
    const Id nChunks = n == 0 ? 0
                              : std::max<Id>(1, std::min<Id>({ 64, (n + minChunk - 1) / minChunk,
                                                  std::max<Id>(1, maxCells / numTiles) }));
    const Id chunk = nChunks ? (n + nChunks - 1) / nChunks : 0;
    std::vector<std::int64_t>& cursor = scratch.binCursor; // per chunk and tile
    cursor.assign(static_cast<std::size_t>(nChunks * numTiles), 0);
    std::vector<ChunkCounts> chunkCounts(static_cast<std::size_t>(nChunks));
    auto forEachTile = [&](const Box& b, auto&& f) {
      for (int ty = b.y0 / ts; ty <= b.y1 / ts; ++ty)
      {
        for (int tx = b.x0 / ts; tx <= b.x1 / ts; ++tx)
        {
          f(static_cast<std::size_t>(ty) * tilesX + tx);
        }
      }
    };
    tbb::parallel_for(Id(0), nChunks, [&](Id c) {
      ChunkCounts& cc = chunkCounts[static_cast<std::size_t>(c)];
      std::int64_t* count = cursor.data() + static_cast<std::size_t>(c * numTiles);
      for (Id k = c * chunk, e = std::min(n, (c + 1) * chunk); k < e; ++k)
      {
        const std::uint8_t f = info[k];
        if (f & 32)
        {
          ++cc.degenerate;
          continue;
        }
        if (f & 64)
        {
          ++cc.transparent;
          continue;
        }
        if (f & 8)
        {
          ++cc.nearClipped;
        }
        if (f & 16)
        {
          ++cc.culled;
          continue;
        }
        if (!(f & 8))
        {
          ++cc.classes[f & 7];
        }
        ++cc.drawn;
        forEachTile(boxes[k], [&](std::size_t tile) { ++count[tile]; });
      }
    });
    for (const ChunkCounts& cc : chunkCounts)
    {
      this->Stats.tetsDegenerate += cc.degenerate;
      this->Stats.tetsTransparent += cc.transparent;
      this->Stats.tetsNearClipped += cc.nearClipped;
      this->Stats.tetsCulled += cc.culled;
      this->Stats.tetsDrawn += cc.drawn;
      for (int k = 0; k < 5; ++k)
      {
        this->Stats.classCounts[k] += cc.classes[k];
      }
    }
    // Per tile: its list's start, and each chunk's start in it (the last
    // chunk first); the counters become the chunks' fill cursors.
    offsets.assign(static_cast<std::size_t>(numTiles) + 1, 0);
    for (int tile = 0; tile < numTiles; ++tile)
    {
      std::int64_t at = offsets[tile];
      for (Id c = nChunks - 1; c >= 0; --c)
      {
        std::int64_t& q = cursor[static_cast<std::size_t>(c * numTiles + tile)];
        const std::int64_t m = q;
        q = at;
        at += m;
      }
      offsets[tile + 1] = at;
    }
    lists.resize(static_cast<std::size_t>(offsets[numTiles]));
    tbb::parallel_for(Id(0), nChunks, [&](Id c) {
      std::int64_t* fill = cursor.data() + static_cast<std::size_t>(c * numTiles);
      for (Id k = std::min(n, (c + 1) * chunk) - 1; k >= c * chunk; --k)
      {
        if (info[k] & (16 | 32 | 64))
        {
          continue;
        }
        forEachTile(boxes[k], [&](std::size_t tile) { lists[fill[tile]++] = static_cast<std::int32_t>(k); });
      }
    });
    if (!dtf)
    {
      // What the next frame may reuse.
      scratch.key.camera = s.camera;
      scratch.key.width = W;
      scratch.key.height = H;
      scratch.key.handed = handed;
      scratch.key.tileSize = this->Options.tileSize;
      scratch.key.tetRecords = this->Options.tetRecords;
      scratch.key.maxTetRecordBytes = this->Options.maxTetRecordBytes;
      scratch.key.tf = tf;
      scratch.order.assign(order, order + n);
      scratch.projectionStats = this->Stats;
      scratch.projectionValid = true;
    }
    tTiles = timer.seconds();
  }

  // 4. Tiles in parallel.
  TileJob job{ rays, this->Mesh, this->Orientation, eye, tf, order, lists, offsets, s.opaqueDepth,
    this->Violations, img, handed, std::min(std::max(this->Options.orderRepair, 0), 64),
    this->Options.terminationTransmittance, invUnit, farDepth, ts, tilesX };
  job.dtf = dtf;
  job.dtfMode = this->Options.dtfRendering;
  job.shading = &s.shading;
  job.gradients = s.gradients;
  job.jump = &jump;
  job.c1Values = c1Apply ? c1Where.data() : nullptr;
  job.records = records;
  job.isa = projectedTetrahedraInstructionSet(this->Options.instructionSet);
  job.fastKBuffer = this->Options.kBufferFastPath;
  job.optimisticKBuffer = this->Options.optimisticKBuffer;
  // The pieces of the transfer function(s), for the lanes.
  PieceTable table;
  std::vector<PieceTable> blockTables;
  if (dtf)
  {
    blockTables.resize(static_cast<std::size_t>(dtf->numberOfBlocks()));
    for (int k = 0; k < dtf->numberOfBlocks(); ++k)
    {
      blockTables[k].build(dtf->blockFunction(k));
    }
    job.blockTables = &blockTables;
  }
  else
  {
    table.build(tf);
    job.table = &table;
  }
  {
    // World gradients to eye space: [R; U; F] M^-T (M the model matrix's 3x3).
    double Minv[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    if (this->HaveModel)
    {
      const double* M = this->Model;
      const double a = M[0], b = M[1], c = M[2], d = M[4], e = M[5], f = M[6], g = M[8], hh = M[9], i = M[10];
      const double det = a * (e * i - f * hh) - b * (d * i - f * g) + c * (d * hh - e * g);
      const double adj[9] = { e * i - f * hh, c * hh - b * i, b * f - c * e, f * g - d * i, a * i - c * g,
        c * d - a * f, d * hh - e * g, b * g - a * hh, a * e - b * d };
      for (int k = 0; k < 9; ++k)
      {
        Minv[k] = adj[k] / det;
      }
    }
    // M^-T: element (r, c) = Minv(c, r).
    const Vec3 rows[3] = { rays.right(), rays.up(), rays.forward() };
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        double acc = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          acc += rows[r][k] * Minv[c * 3 + k];
        }
        job.gradToEye[r * 3 + c] = acc;
      }
    }
  }
  tbb::enumerable_thread_specific<TileState>& states = this->Scratch->states;
  tbb::combinable<TileCounters> counters;
  // One parallel loop over the tiles (dynamic: tiles differ in cost by
  // orders of magnitude); progress and the abort check from the thread that
  // called render(), between its tiles.
  std::atomic<int> tilesDone{ 0 };
  std::atomic<bool> stop{ false };
  const auto caller = std::this_thread::get_id();
  monitor.report(0.1, "projected tetrahedra: composite");
  tbb::parallel_for(
    tbb::blocked_range<int>(0, numTiles, 1),
    [&](const tbb::blocked_range<int>& r) {
      TileState& st = states.local();
      TileCounters& cnt = counters.local();
      for (int tile = r.begin(); tile != r.end(); ++tile)
      {
        if (stop.load(std::memory_order_relaxed))
        {
          return;
        }
        if (rays.parallel())
          renderTile<true>(job, tile, st, cnt);
        else
          renderTile<false>(job, tile, st, cnt);
        const int done = tilesDone.fetch_add(1, std::memory_order_relaxed) + 1;
        if (std::this_thread::get_id() == caller)
        {
          if (monitor.abort && monitor.abort())
          {
            stop = true;
            return;
          }
          monitor.report(0.1 + 0.9 * done / numTiles, "projected tetrahedra: composite");
        }
      }
    },
    tbb::simple_partitioner());
  if (stop)
  {
    throw Aborted();
  }
  counters.combine_each([&](const TileCounters& c) {
    this->Stats.fragments += c.fragments;
    this->Stats.pieces += c.pieces;
    this->Stats.orderRepairs += c.repairs;
    this->Stats.kBufferTiles += c.kBufferTiles;
    this->Stats.orderViolations += c.violations;
    this->Stats.pixelsWithViolations += c.violationPixels;
    this->Stats.terminatedFragments += c.terminated;
    this->Stats.surfaceFragments += c.surfaces;
    this->Stats.localOrderViolations += c.localViolations;
  });
  monitor.report(1.0, "projected tetrahedra: composite");
  this->Stats.seconds = timer.seconds();
  this->Stats.setupSeconds = tProjection;
  this->Stats.projectionSeconds = tBinning - tProjection;
  this->Stats.binningSeconds = tTiles - tBinning;
  this->Stats.tileSeconds = this->Stats.seconds - tTiles;
}

std::vector<Id> centroidDepthOrder(const MeshView& mesh, const Camera& camera)
{
  camera.validate();
  const Vec3 o = camera.position;
  Vec3 f = sub(camera.focalPoint, camera.position);
  f = scale(f, 1.0 / norm(f));
  const Id n = mesh.numberOfTets();
  std::vector<std::pair<double, Id>> keys(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const auto c = mesh.corners(t);
      const Vec3 m{ 0.25 * (c[0][0] + c[1][0] + c[2][0] + c[3][0]), 0.25 * (c[0][1] + c[1][1] + c[2][1] + c[3][1]),
        0.25 * (c[0][2] + c[1][2] + c[2][2] + c[3][2]) };
      // Back to front: largest depth first.
      keys[t] = { -dot(sub(m, o), f), t };
    }
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<Id> order(static_cast<std::size_t>(n));
  for (Id k = 0; k < n; ++k)
  {
    order[k] = keys[k].second;
  }
  return order;
}

} // namespace tetviz
