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

namespace
{

template <class S>
void gradientsAtTyped(const MeshView& mesh, const S* s, int stride, int comp, GradientScratch& gs)
{
  const std::uint8_t* marked = gs.marked.data();
  const Id* index = gs.index.data();
  const Id nt = mesh.numberOfTets();
  const Id grain = 8192;
  const Id nChunks = (nt + grain - 1) / grain;
  std::vector<GradientChunk>& per = gs.per;
  if (per.size() < static_cast<std::size_t>(nChunks))
    per.resize(static_cast<std::size_t>(nChunks));
  // per-tet gradients (once, for the tets touching a marked point) and the
  // solid angles at their marked corners, chunk by chunk in tet order
  tbb::parallel_for(tbb::blocked_range<Id>(0, nChunks, 1), [&](const tbb::blocked_range<Id>& r) {
    for (Id c = r.begin(); c != r.end(); ++c)
    {
      GradientChunk& out = per[c];
      out.clear();
      const Id t0 = c * grain, t1 = std::min(nt, t0 + grain);
      // the tets with a marked corner, without a branch per tet
      out.touched.ensure(static_cast<std::size_t>(t1 - t0));
      std::uint32_t* touched = out.touched.data();
      std::size_t nTouched = 0;
      for (Id t = t0; t < t1; ++t)
      {
        const Id* v = mesh.tets[t];
        const std::uint32_t m = static_cast<std::uint32_t>(marked[v[0]]) |
          (static_cast<std::uint32_t>(marked[v[1]]) << 1) | (static_cast<std::uint32_t>(marked[v[2]]) << 2) |
          (static_cast<std::uint32_t>(marked[v[3]]) << 3);
        touched[nTouched] = (static_cast<std::uint32_t>(t - t0) << 4) | m;
        nTouched += m != 0;
      }
      out.point.ensure(4 * nTouched);
      out.num.ensure(4 * nTouched);
      out.den.ensure(4 * nTouched);
      out.g.ensure(12 * nTouched);
      std::uint32_t* P = out.point.data();
      double* N = out.num.data();
      double* D = out.den.data();
      double* G = out.g.data();
      std::size_t n = 0;
      for (std::size_t i = 0; i < nTouched; ++i)
      {
        const Id t = t0 + static_cast<Id>(touched[i] >> 4);
        const std::uint32_t m = touched[i] & 15u;
        const Id* v = mesh.tets[t];
        const auto p = mesh.corners(t);
        const std::array<double, 4> f = { static_cast<double>(s[v[0] * stride + comp]),
          static_cast<double>(s[v[1] * stride + comp]), static_cast<double>(s[v[2] * stride + comp]),
          static_cast<double>(s[v[3] * stride + comp]) };
        Vec3 g;
        if (!tetGradient(p, f, g))
          continue;
        for (int k = 0; k < 4; ++k)
        {
          if (!(m & (1u << k)))
            continue;
          bool seen = false; // a repeated vertex: the tet is once in its star
          for (int j = 0; j < k; ++j)
            seen = seen || v[j] == v[k];
          if (seen)
            continue;
          int kk = 0; // vertexGradients takes the first corner equal to the point
          while (v[kk] != v[k])
            ++kk;
          solidAngleTerms(p[kk], p[(kk + 1) % 4], p[(kk + 2) % 4], p[(kk + 3) % 4], N[n], D[n]);
          P[n] = static_cast<std::uint32_t>(index[v[k]]);
          G[3 * n] = g[0];
          G[3 * n + 1] = g[1];
          G[3 * n + 2] = g[2];
          ++n;
        }
      }
      out.point.setSize(n);
      out.num.setSize(n);
      out.den.setSize(n);
      out.g.setSize(3 * n);
      solidAnglesFromTerms(out.num.data(), out.den.data(), out.num.data(), out.num.size());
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
  mesh.scalars.visit([&](auto* s, int stride, int comp) { gradientsAtTyped(mesh, s, stride, comp, gs); });
}

} // namespace mtdirect
} // namespace tetviz
