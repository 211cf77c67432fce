// TetViz kernel: the scratch memory of the direct Marching Tetrahedra scan
// kept between calls, and the gradients of the points it needs for normals
// (MarchingTetrahedraDirectInternal.h).
#include "MarchingTetrahedraDirectInternal.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Gradient.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace tetviz
{
namespace mtdirect
{

ScratchLease::ScratchLease()
{
  static thread_local DirectScratch shared;
  if (!shared.inUse)
  {
    this->Shared = &shared;
    shared.inUse = true;
    this->Scratch = &shared;
  }
  else
  {
    this->Scratch = &this->Own;
  }
}
ScratchLease::~ScratchLease()
{
  if (!this->Shared)
    return;
  std::uint64_t bytes = this->Shared->slotCapacity * sizeof(EdgeSlot);
  for (const DirectChunk& co : this->Shared->chunks)
    bytes += co.occ.capacity() * sizeof(Occurrence) + co.corners.capacity() * 8 + co.tets.capacity() * sizeof(Id);
  bytes += this->Shared->gradients.bytes();
  if (bytes > kKeepBytes)
  {
    this->Shared->chunks = std::vector<DirectChunk>();
    this->Shared->slots.reset();
    this->Shared->slotCapacity = 0;
    this->Shared->gradients = GradientScratch();
  }
  this->Shared->inUse = false;
}

void prepareMarks(GradientScratch& gs, Id np)
{
  const std::size_t n = static_cast<std::size_t>(np);
  if (gs.dirty || gs.marked.size() < n)
    gs.marked.assign(std::max(n, gs.marked.size()), 0);
  gs.dirty = true; // until gradientsAt takes the marks back
}

namespace
{

// The marked points in ascending id order (gs.points) and their compact
// index (gs.index), by blocks of points counted in parallel.
void numberMarks(const Id np, GradientScratch& gs)
{
  constexpr Id kBlock = 1 << 14;
  const Id nb = (np + kBlock - 1) / kBlock;
  gs.blockCount.assign(static_cast<std::size_t>(nb) + 1, 0);
  if (gs.index.size() < static_cast<std::size_t>(np))
    gs.index.resize(static_cast<std::size_t>(np));
  const std::uint8_t* marked = gs.marked.data();
  Id* count = gs.blockCount.data();
  tbb::parallel_for(tbb::blocked_range<Id>(0, nb, 1), [&](const tbb::blocked_range<Id>& r) {
    for (Id b = r.begin(); b != r.end(); ++b)
    {
      Id c = 0;
      for (Id p = b * kBlock, e = std::min(np, p + kBlock); p < e; ++p)
        c += marked[p];
      count[b + 1] = c;
    }
  });
  for (Id b = 0; b < nb; ++b)
    count[b + 1] += count[b];
  gs.points.resize(static_cast<std::size_t>(count[nb]));
  Id* index = gs.index.data();
  Id* pts = gs.points.data();
  tbb::parallel_for(tbb::blocked_range<Id>(0, nb, 1), [&](const tbb::blocked_range<Id>& r) {
    for (Id b = r.begin(); b != r.end(); ++b)
    {
      Id next = count[b];
      for (Id p = b * kBlock, e = std::min(np, p + kBlock); p < e; ++p)
      {
        if (marked[p])
        {
          index[p] = next;
          pts[next++] = p;
        }
      }
    }
  });
}

template <class X, class S>
void gradientsAtTyped(const MeshView& mesh, const X* xyz, const S* s, int stride, int comp, GradientScratch& gs)
{
  const Id* index = gs.index.data();
  const Id nt = mesh.numberOfTets();
  const Id grain = 8192;
  const Id nChunks = (nt + grain - 1) / grain;
  std::vector<GradientChunk>& per = gs.per;
  if (per.size() < static_cast<std::size_t>(nChunks))
    per.resize(static_cast<std::size_t>(nChunks));
  // per-tet gradients (once, for the tets touching a marked point) and the
  // solid angles at their marked corners, chunk by chunk in tet order, the
  // touched tets in batches of kBatch (structure-of-arrays on the stack)
  constexpr std::size_t kBatch = 64;
  tbb::parallel_for(tbb::blocked_range<Id>(0, nChunks, 1), [&](const tbb::blocked_range<Id>& r) {
    const std::uint8_t* const marked = gs.marked.data();
    alignas(64) double C[16 * kBatch];     // x0..x3, y0..y3, z0..z3, f0..f3 of the batch's tets
    alignas(64) double TG[3 * kBatch];     // their gradients
    alignas(64) std::int64_t ok[kBatch];   // not degenerate
    alignas(64) double R[12 * 4 * kBatch]; // the corners of each term from its point's
    alignas(64) double den[4 * kBatch];
    std::uint32_t touched[kBatch]; // offset in the chunk << 4 | corner marks
    TetBatch tb, rb;
    for (int k = 0; k < 4; ++k)
    {
      tb.x[k] = C + k * kBatch;
      tb.y[k] = C + (4 + k) * kBatch;
      tb.z[k] = C + (8 + k) * kBatch;
      tb.f[k] = C + (12 + k) * kBatch;
      rb.x[k] = R + k * 4 * kBatch;
      rb.y[k] = R + (4 + k) * 4 * kBatch;
      rb.z[k] = R + (8 + k) * 4 * kBatch;
      rb.f[k] = nullptr;
    }
    for (Id c = r.begin(); c != r.end(); ++c)
    {
      GradientChunk& out = per[c];
      out.clear();
      const Id t0 = c * grain, t1 = std::min(nt, t0 + grain);
      // the terms of the batch's tets: point, angle, the tet's gradient
      auto flush = [&](std::size_t nT) {
        for (std::size_t i = 0; i < nT; ++i)
        {
          const Id* v = mesh.tets[t0 + static_cast<Id>(touched[i] >> 4)];
          for (int k = 0; k < 4; ++k)
          {
            const X* p = xyz + 3 * v[k];
            C[k * kBatch + i] = static_cast<double>(p[0]);
            C[(4 + k) * kBatch + i] = static_cast<double>(p[1]);
            C[(8 + k) * kBatch + i] = static_cast<double>(p[2]);
            C[(12 + k) * kBatch + i] = static_cast<double>(s[v[k] * stride + comp]);
          }
        }
        tetGradients(tb, nT, TG, TG + kBatch, TG + 2 * kBatch, ok);
        // one term per (non-degenerate tet, marked point): the corners from
        // the point's (vertexGradients takes the first corner equal to it)
        const std::size_t base = out.point.size();
        out.point.ensure(base + 4 * nT);
        out.num.ensure(base + 4 * nT);
        out.g.ensure(3 * (base + 4 * nT));
        std::uint32_t* P = out.point.data() + base;
        double* G = out.g.data() + 3 * base;
        std::size_t n = 0;
        for (std::size_t i = 0; i < nT; ++i)
        {
          if (!ok[i])
            continue;
          const std::uint32_t m = touched[i] & 15u;
          const Id* v = mesh.tets[t0 + static_cast<Id>(touched[i] >> 4)];
          for (int k = 0; k < 4; ++k)
          {
            if (!(m & (1u << k)))
              continue;
            bool seen = false; // a repeated vertex: the tet is once in its star
            for (int j = 0; j < k; ++j)
              seen = seen || v[j] == v[k];
            if (seen)
              continue;
            for (int r2 = 0; r2 < 4; ++r2)
            {
              const std::size_t from = static_cast<std::size_t>((k + r2) & 3) * kBatch + i;
              R[r2 * 4 * kBatch + n] = C[from];
              R[(4 + r2) * 4 * kBatch + n] = C[4 * kBatch + from];
              R[(8 + r2) * 4 * kBatch + n] = C[8 * kBatch + from];
            }
            P[n] = static_cast<std::uint32_t>(index[v[k]]);
            G[3 * n] = TG[i];
            G[3 * n + 1] = TG[kBatch + i];
            G[3 * n + 2] = TG[2 * kBatch + i];
            ++n;
          }
        }
        double* A = out.num.data() + base;
        solidAngleTermsBatch(rb, n, A, den);
        solidAnglesFromTerms(A, den, A, n);
        out.point.setSize(base + n);
        out.num.setSize(base + n);
        out.g.setSize(3 * (base + n));
      };
      // the tets with a marked corner, without a branch per tet
      std::size_t nT = 0;
      const Id* const ids = mesh.tets.data;
      for (Id t = t0; t < t1; ++t)
      {
        const Id* v = ids + 4 * t;
        const std::uint32_t m = static_cast<std::uint32_t>(marked[v[0]]) |
          (static_cast<std::uint32_t>(marked[v[1]]) << 1) | (static_cast<std::uint32_t>(marked[v[2]]) << 2) |
          (static_cast<std::uint32_t>(marked[v[3]]) << 3);
        touched[nT] = (static_cast<std::uint32_t>(t - t0) << 4) | m;
        nT += m != 0;
        if (nT == kBatch)
        {
          flush(nT);
          nT = 0;
        }
      }
      if (nT > 0)
        flush(nT);
    }
  });
  // the sums per point in ascending tet order (chunk order), the points
  // split among the threads by compact index: the same sums for any split
  const std::size_t n = gs.points.size();
  std::vector<double>& grad = gs.grad;
  if (grad.size() < 3 * n)
    grad.resize(3 * n);
  const std::size_t parts =
    std::max<std::size_t>(1, std::min<std::size_t>(n / 256 + 1, tbb::this_task_arena::max_concurrency()));
  tbb::parallel_for(std::size_t(0), parts, [&](std::size_t part) {
    const std::uint32_t p0 = static_cast<std::uint32_t>(n * part / parts);
    const std::uint32_t p1 = static_cast<std::uint32_t>(n * (part + 1) / parts);
    double* G = grad.data();
    std::vector<double> w(p1 - p0, 0.0);
    std::fill(G + 3 * std::size_t(p0), G + 3 * std::size_t(p1), 0.0);
    for (Id c = 0; c < nChunks; ++c)
    {
      const GradientChunk& ch = per[c];
      const std::size_t m = ch.point.size();
      const std::uint32_t* pt = ch.point.data();
      const double* a = ch.num.data();
      const double* g = ch.g.data();
      for (std::size_t i = 0; i < m; ++i)
      {
        const std::uint32_t q = pt[i];
        if (q < p0 || q >= p1)
          continue;
        w[q - p0] += a[i];
        for (int k = 0; k < 3; ++k)
          G[3 * q + k] += a[i] * g[3 * i + k];
      }
    }
    for (std::uint32_t q = p0; q < p1; ++q)
    {
      const double wq = w[q - p0];
      for (int k = 0; k < 3; ++k)
        G[3 * q + k] = wq > 0 ? G[3 * q + k] / wq : 0.0;
    }
  });
}

} // namespace

void gradientsAt(const MeshView& mesh, GradientScratch& gs)
{
  const Id np = mesh.numberOfPoints();
  numberMarks(np, gs);
  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    if (mesh.points.type == ValueType::Float32)
      gradientsAtTyped(mesh, static_cast<const float*>(mesh.points.data), s, stride, comp, gs);
    else
      gradientsAtTyped(mesh, static_cast<const double*>(mesh.points.data), s, stride, comp, gs);
  });
  // the marks taken back (the marked points only)
  std::uint8_t* marked = gs.marked.data();
  for (const Id p : gs.points)
    marked[p] = 0;
  gs.dirty = false;
}

} // namespace mtdirect
} // namespace tetviz
