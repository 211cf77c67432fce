// TetViz kernel: the scratch memory of the direct Marching Tetrahedra scan
// kept between calls, and the gradients of the points it needs for normals
// (MarchingTetrahedraDirectInternal.h).
#include "MarchingTetrahedraDirectInternal.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Gradient.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

void gradientsAt(const MeshView& mesh, GradientScratch& gs)
{
  const std::vector<std::uint8_t>& marked = gs.marked;
  const std::vector<Id>& points = gs.points;
  const std::vector<Id>& index = gs.index;
  std::vector<double>& out = gs.grad;
  const Id nt = mesh.numberOfTets();
  const Id grain = 8192;
  const Id nChunks = (nt + grain - 1) / grain;
  std::vector<std::vector<Contribution>>& per = gs.per;
  if (per.size() < static_cast<std::size_t>(nChunks))
    per.resize(static_cast<std::size_t>(nChunks));
  for (Id c = 0; c < nChunks; ++c)
    per[c].clear();
  tbb::parallel_for(tbb::blocked_range<Id>(0, nChunks, 1), [&](const tbb::blocked_range<Id>& r) {
    for (Id c = r.begin(); c != r.end(); ++c)
    {
      std::vector<Contribution>& out = per[c];
      const Id t1 = std::min(nt, (c + 1) * grain);
      for (Id t = c * grain; t < t1; ++t)
      {
        const Id* v = mesh.tets[t];
        if (!(marked[v[0]] | marked[v[1]] | marked[v[2]] | marked[v[3]]))
          continue;
        const auto p = mesh.corners(t);
        const std::array<double, 4> f = { mesh.scalars[v[0]], mesh.scalars[v[1]], mesh.scalars[v[2]],
          mesh.scalars[v[3]] };
        Vec3 g;
        if (!tetGradient(p, f, g))
          continue;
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
          Contribution ct;
          ct.point = index[v[k]];
          ct.a = solidAngle(p[kk], p[(kk + 1) % 4], p[(kk + 2) % 4], p[(kk + 3) % 4]);
          ct.g[0] = g[0], ct.g[1] = g[1], ct.g[2] = g[2];
          out.push_back(ct);
        }
      }
    }
  });
  const std::size_t n = points.size();
  std::vector<double>& w = gs.w;
  std::vector<double>& acc = gs.acc;
  w.assign(n, 0.0);
  acc.assign(3 * n, 0.0);
  for (Id c = 0; c < nChunks; ++c) // chunk order = tet order
    for (const Contribution& ct : per[c])
    {
      w[ct.point] += ct.a;
      for (int c = 0; c < 3; ++c)
        acc[3 * ct.point + c] += ct.a * ct.g[c];
    }
  out.assign(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (w[i] > 0)
      for (int c = 0; c < 3; ++c)
        out[3 * i + c] = acc[3 * i + c] / w[i];
}

} // namespace mtdirect
} // namespace tetviz
