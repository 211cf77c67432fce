// TetViz kernel: Marching Tetrahedra, the output of one isovalue after pass 1
// (MarchingTetrahedraExtract.cpp): the triangle and vertex counts per chunk,
// the serial numbering of the extra vertices (grey points, edges whose owner
// is not in the cell list), the sink's storage, and pass 2 in parallel:
// vertex positions, normals (or, NormalMode::TriangleAverage, after it:
// MarchingTetrahedraNormals.cpp) and sources, triangle corners through the slot
// table, source tets and offsets. Chunk order throughout, so the output
// depends neither on the grain nor on the thread count.
#include "MarchingTetrahedraInternal.h"

#include "tetviz/mesh/Geometry.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tetviz
{
using namespace mtdetail;

void MarchingTetrahedra::Scratch::assemble(const MarchingTetrahedra& mt, double q, std::int32_t j, double f0,
  double fspan, Id nChunks, bool complete, IsosurfaceSink& sink, MarchingTetrahedraStats& stats, const Monitor& m)
{
  Scratch& w = *this;
  std::vector<ChunkOut>& chunks = w.chunks;
  const MeshView& mesh = mt.Mesh;
  const EdgeTable& edges = mt.Edges;
  const Id nEdges = edges.numberOfEdges();
  const std::uint64_t stamp = w.epoch << kEpochShift;
  std::uint64_t* slot = w.slot.data();
  auto slotIndex = [nEdges](std::uint64_t key) -> Id {
    return (key & 1u) ? nEdges + static_cast<Id>(key >> 1) : static_cast<Id>(key >> 1);
  };

  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    auto value = [&](Id p) { return static_cast<double>(s[p * stride + comp]); };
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
    const bool sources = mt.Options.computeSources && blk.sources;
    const bool triangleAverage = mt.Options.normalMode == NormalMode::TriangleAverage;
    const double* grad = mt.Gradients && !triangleAverage ? mt.Gradients->data() : nullptr;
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
          writeGradientNormal(blk, vid, grad + 3 * a, grad + 3 * b, t);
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
    if (triangleAverage)
    {
      triangleAverageNormals(blk, nTri, nV);
    }
  });
}

} // namespace tetviz
