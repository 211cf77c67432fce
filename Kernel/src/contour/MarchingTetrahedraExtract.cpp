// TetViz kernel: Marching Tetrahedra, pass 1 of one isovalue (thesis section
// 2.2, Figures 2.3 and 2.4): per active tet, the three-value classification,
// the class-5 face decision, the owned edge vertices and the triangles as
// corner keys, chunk by chunk in parallel. The output (vertex numbering and
// pass 2) is MarchingTetrahedraAssembly.cpp.
#include "MarchingTetrahedraInternal.h"

#include "tetviz/mesh/Geometry.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace tetviz
{
using namespace mtdetail;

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
          if (droppedTriangle(k, cp, orient == 0, ia, ib, ic, co.stats))
            return;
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
          emitQuad(shortest, [&](int c2) { return edgePoint(te[e.poly[c2]]); }, emitTri);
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
  });

  w.assemble(*this, q, j, f0, fspan, nChunks, complete, sink, stats, m);
}

} // namespace tetviz
