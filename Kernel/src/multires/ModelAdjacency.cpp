// TetViz kernel: the HySC face rings of a model and the adjacency of an
// extracted mesh (tetviz/multires/ModelAdjacency.h).
#include "tetviz/multires/ModelAdjacency.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <sstream>

namespace tetviz
{

ModelFaces buildModelFaces(const TetsView& tets, Id numberOfPoints, const Monitor& m)
{
  const Id nt = tets.size();
  struct Entry
  {
    std::array<Id, 3> key;
    Id ref; // 4 t + f, times 2, plus the side
  };
  std::vector<Entry> e(static_cast<std::size_t>(4 * nt));
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t < r.end(); ++t)
    {
      const Id* v = tets[t];
      for (int f = 0; f < 4; ++f)
      {
        std::array<Id, 3> k{ v[kTetFace[f][0]], v[kTetFace[f][1]], v[kTetFace[f][2]] };
        // sort the triple, counting transpositions
        int swaps = 0;
        if (k[0] > k[1])
        {
          std::swap(k[0], k[1]);
          ++swaps;
        }
        if (k[1] > k[2])
        {
          std::swap(k[1], k[2]);
          ++swaps;
        }
        if (k[0] > k[1])
        {
          std::swap(k[0], k[1]);
          ++swaps;
        }
        e[4 * t + f] = Entry{ k, 2 * (4 * t + f) + (swaps & 1) };
      }
    }
  });
  for (Id t = 0; t < nt; ++t)
  {
    for (int j = 0; j < 4; ++j)
    {
      if (tets[t][j] < 0 || tets[t][j] >= numberOfPoints)
      {
        std::ostringstream s;
        s << "multires: model tet " << t << " has point id " << tets[t][j] << " out of range";
        throw Error(s.str());
      }
    }
  }
  m.checkAbort();
  tbb::parallel_sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key < b.key : (a.ref & 1) != (b.ref & 1) ? (a.ref & 1) < (b.ref & 1) : a.ref < b.ref;
  });
  m.report(0.7, "model faces");
  ModelFaces out;
  out.ringOf.resize(static_cast<std::size_t>(4 * nt));
  out.members.resize(static_cast<std::size_t>(4 * nt));
  out.start.reserve(static_cast<std::size_t>(2 * nt + 1));
  std::size_t i = 0;
  Id pos = 0;
  while (i < e.size())
  {
    std::size_t j = i;
    while (j < e.size() && e[j].key == e[i].key)
    {
      ++j;
    }
    for (int side = 0; side < 2; ++side)
    {
      const Id ring = static_cast<Id>(out.start.size());
      out.start.push_back(pos);
      for (std::size_t k = i; k < j; ++k)
      {
        if ((e[k].ref & 1) == side)
        {
          out.members[pos++] = e[k].ref >> 1;
          out.ringOf[e[k].ref >> 1] = ring;
        }
      }
    }
    i = j;
  }
  out.start.push_back(pos);
  m.report(1.0, "model faces");
  return out;
}

void extractedFaceAdjacency(
  const ModelFaces& faces, const Id* ids, Id n, std::vector<Id>& neighbors, std::vector<Id>& mark)
{
  neighbors.assign(static_cast<std::size_t>(4 * n), -1);
  for (Id i = 0; i < n; ++i)
  {
    mark[ids[i]] = i;
  }
  tbb::parallel_for(tbb::blocked_range<Id>(0, n), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i < r.end(); ++i)
    {
      const Id t = ids[i];
      for (int f = 0; f < 4; ++f)
      {
        const Id other = faces.ringOf[4 * t + f] ^ 1;
        Id found = -1;
        for (Id k = faces.start[other]; k < faces.start[other + 1]; ++k)
        {
          const Id s = mark[faces.members[k] >> 2];
          if (s >= 0)
          {
            found = found == -1 ? s : -2;
          }
        }
        neighbors[4 * i + f] = found;
      }
    }
  });
  for (Id i = 0; i < n; ++i)
  {
    mark[ids[i]] = -1;
  }
}

} // namespace tetviz
