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
      const Id t1 = std::min(nt, (c + 1) * grain);
      for (Id t = c * grain; t < t1; ++t)
      {
        const Id* v = mesh.tets[t];
        if (!(marked[v[0]] | marked[v[1]] | marked[v[2]] | marked[v[3]]))
          continue;
        const auto p = mesh.corners(t);
        const std::array<double, 4> f = { static_cast<double>(s[v[0] * stride + comp]),
          static_cast<double>(s[v[1] * stride + comp]), static_cast<double>(s[v[2] * stride + comp]),
          static_cast<double>(s[v[3] * stride + comp]) };
        Vec3 g;
        if (!tetGradient(p, f, g))
          continue;
        out.point.ensure(out.point.size() + 4);
        out.num.ensure(out.num.size() + 4);
        out.den.ensure(out.den.size() + 4);
        out.g.ensure(out.g.size() + 12);
        for (int k = 0; k < 4; ++k)
        {
          if (!marked[v[k]])
            continue;
          bool seen = false; // a repeated vertex: the tet is once in its star
          for (int i = 0; i < k; ++i)
            seen = seen || v[i] == v[k];
          if (seen)
            continue;
          int kk = 0; // vertexGradients takes the first corner equal to the point
          while (v[kk] != v[k])
            ++kk;
          double num, den;
          solidAngleTerms(p[kk], p[(kk + 1) % 4], p[(kk + 2) % 4], p[(kk + 3) % 4], num, den);
          out.point.push_back(static_cast<std::uint32_t>(index[v[k]]));
          out.num.push_back(num);
          out.den.push_back(den);
          out.g.push_back(g[0]);
          out.g.push_back(g[1]);
          out.g.push_back(g[2]);
        }
      }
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
