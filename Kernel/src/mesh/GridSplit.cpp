#include "tetviz/mesh/GridSplit.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <sstream>

namespace tetviz
{
namespace
{
using Template = std::vector<std::array<int, 4>>;

// Corner coordinates of VTK_HEXAHEDRON's eight points in the unit cube.
constexpr int kHexCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
  { 1, 1, 1 }, { 0, 1, 1 } };

// Orient a template tet positively on the unit cube.
std::array<int, 4> orient(std::array<int, 4> t)
{
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c)
      e[k][c] = kHexCorner[t[k + 1]][c] - kHexCorner[t[0]][c];
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  if (det < 0)
    std::swap(t[2], t[3]);
  return t;
}

const Template& kuhnTemplate()
{
  // The six monotone paths v0 -> v6, one per permutation of the axes.
  static const Template t = { orient({ 0, 1, 2, 6 }), orient({ 0, 1, 5, 6 }), orient({ 0, 3, 2, 6 }),
    orient({ 0, 3, 7, 6 }), orient({ 0, 4, 5, 6 }), orient({ 0, 4, 7, 6 }) };
  return t;
}

const Template& fiveTemplate(int parity)
{
  // parity 0: central tet (1,3,4,6), corners 0,2,5,7 cut off;
  // parity 1: the mirror image, central tet (0,2,5,7).
  static const Template even = { orient({ 1, 3, 4, 6 }), orient({ 0, 1, 3, 4 }), orient({ 2, 3, 1, 6 }),
    orient({ 5, 4, 6, 1 }), orient({ 7, 6, 4, 3 }) };
  static const Template odd = { orient({ 0, 2, 5, 7 }), orient({ 1, 0, 2, 5 }), orient({ 3, 2, 0, 7 }),
    orient({ 4, 5, 7, 0 }), orient({ 6, 7, 5, 2 }) };
  return parity ? odd : even;
}
} // namespace

std::vector<double> structuredLiftingHeights(const std::array<Id, 3>& dims, HexSplit split)
{
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    throw Error("structured grid dimensions must be positive");
  }
  const Id ni = dims[0], nj = dims[1], nk = dims[2];
  std::vector<double> h(static_cast<size_t>(ni * nj * nk));
  tbb::parallel_for(tbb::blocked_range<Id>(0, nk), [&](const tbb::blocked_range<Id>& r) {
    for (Id k = r.begin(); k != r.end(); ++k)
      for (Id j = 0; j < nj; ++j)
        for (Id i = 0; i < ni; ++i)
        {
          const double x = static_cast<double>(i), y = static_cast<double>(j), z = static_cast<double>(k);
          double v = x * x + y * y + z * z;
          if (split == HexSplit::Six)
            v += (x - y) * (x - y) + (y - z) * (y - z) + (x - z) * (x - z);
          else
            v += ((i + j + k) & 1) == 0 ? 0.5 : 0.0;
          h[static_cast<size_t>(i + ni * (j + nj * k))] = v;
        }
  });
  return h;
}

void splitHexahedron(const Id hex[8], HexSplit split, int parity, std::vector<Id>& out)
{
  const Template& t = split == HexSplit::Six ? kuhnTemplate() : fiveTemplate(parity & 1);
  for (const auto& tet : t)
    for (int k = 0; k < 4; ++k)
      out.push_back(hex[tet[k]]);
}

Id numberOfStructuredTets(const std::array<Id, 3>& dims, HexSplit split, const std::vector<unsigned char>& cellMask)
{
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
    return 0;
  const Id ncells = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1);
  const Id kept =
    cellMask.empty() ? ncells : static_cast<Id>(std::count_if(cellMask.begin(), cellMask.end(), [](unsigned char c) { return c != 0; }));
  return kept * static_cast<int>(split);
}

void splitStructuredGridInto(const std::array<Id, 3>& dims, HexSplit split, const std::vector<unsigned char>& cellMask,
  Id* tets, Id* sourceCell, const Monitor& m, int parity)
{
  const Id ni = dims[0], nj = dims[1], nk = dims[2];
  if (ni < 1 || nj < 1 || nk < 1)
  {
    throw Error("structured grid dimensions must be positive");
  }
  if (ni < 2 || nj < 2 || nk < 2)
  {
    return;
  }
  const Id ci = ni - 1, cj = nj - 1, ck = nk - 1;
  const Id ncells = ci * cj * ck;
  if (!cellMask.empty() && static_cast<Id>(cellMask.size()) != ncells)
  {
    std::ostringstream s;
    s << "cell mask has " << cellMask.size() << " entries for " << ncells << " cells";
    throw Error(s.str());
  }
  const int per = static_cast<int>(split);
  // Output position of each kept cell (prefix sum over the mask).
  std::vector<Id> start;
  if (!cellMask.empty())
  {
    start.resize(static_cast<size_t>(ncells));
    Id kept = 0;
    for (Id c = 0; c < ncells; ++c)
    {
      start[c] = kept;
      kept += cellMask[c] ? 1 : 0;
    }
  }
  const Id slab = std::max<Id>(1, (Id(1) << 16) / std::max<Id>(1, ci * cj));
  for (Id k0 = 0; k0 < ck; k0 += slab)
  {
    m.checkAbort();
    m.report(static_cast<double>(k0) / static_cast<double>(ck), "split hexahedra");
    tbb::parallel_for(tbb::blocked_range<Id>(k0, std::min(ck, k0 + slab)), [&](const tbb::blocked_range<Id>& r) {
      std::vector<Id> local;
      local.reserve(4 * 6);
      for (Id k = r.begin(); k != r.end(); ++k)
        for (Id j = 0; j < cj; ++j)
          for (Id i = 0; i < ci; ++i)
          {
            const Id cell = i + ci * (j + cj * k);
            if (!cellMask.empty() && !cellMask[cell])
              continue;
            const Id p0 = i + ni * (j + nj * k);
            const Id hex[8] = { p0, p0 + 1, p0 + 1 + ni, p0 + ni, p0 + ni * nj, p0 + 1 + ni * nj,
              p0 + 1 + ni + ni * nj, p0 + ni + ni * nj };
            local.clear();
            splitHexahedron(hex, split, static_cast<int>((i + j + k + parity) & 1), local);
            const Id pos = cellMask.empty() ? cell : start[cell];
            std::copy(local.begin(), local.end(), tets + 4 * per * pos);
            if (sourceCell)
              std::fill(sourceCell + per * pos, sourceCell + per * (pos + 1), cell);
          }
    });
  }
  m.report(1.0, "split hexahedra");
}

std::vector<Id> splitStructuredGrid(const std::array<Id, 3>& dims, HexSplit split,
  const std::vector<unsigned char>& cellMask, std::vector<Id>* sourceCell, const Monitor& m, int parity)
{
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    throw Error("structured grid dimensions must be positive");
  }
  if (!cellMask.empty() && dims[0] >= 2 && dims[1] >= 2 && dims[2] >= 2 &&
    static_cast<Id>(cellMask.size()) != (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1))
  {
    std::ostringstream s;
    s << "cell mask has " << cellMask.size() << " entries for " << (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
      << " cells";
    throw Error(s.str());
  }
  const Id n = numberOfStructuredTets(dims, split, cellMask);
  std::vector<Id> tets(static_cast<size_t>(4 * n));
  if (sourceCell)
    sourceCell->assign(static_cast<size_t>(n), 0);
  splitStructuredGridInto(dims, split, cellMask, tets.data(), sourceCell ? sourceCell->data() : nullptr, m, parity);
  return tets;
}

} // namespace tetviz
