// TetViz kernel: Marching Tetrahedra, the case table (thesis section 2.2,
// Figure 2.3): the 81 three-value configurations of a tet's vertices, their
// six classes and their oriented facet polygons; the mt:: API on it.
#include "MarchingTetrahedraInternal.h"

#include "tetviz/mesh/Geometry.h"

#include <utility>

namespace tetviz
{
namespace mtdetail
{
namespace
{

int localEdge(int i, int j)
{
  for (int k = 0; k < 6; ++k)
  {
    if ((kTetEdge[k][0] == i && kTetEdge[k][1] == j) || (kTetEdge[k][0] == j && kTetEdge[k][1] == i))
    {
      return k;
    }
  }
  return -1;
}

} // namespace

CaseTable::CaseTable()
{
  const Vec3 P[4] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }; // positive
  for (int c = 0; c < 81; ++c)
  {
    int cl[4];
    int black[4], grey[4], white[4];
    int nb = 0, ng = 0, nw = 0;
    for (int i = 0, p = 1; i < 4; ++i, p *= 3)
    {
      cl[i] = (c / p) % 3;
      if (cl[i] == 0)
        black[nb++] = i;
      else if (cl[i] == 1)
        grey[ng++] = i;
      else
        white[nw++] = i;
    }
    CaseEntry& e = this->entries[c];
    auto edge = [](int i, int j) { return static_cast<std::uint8_t>(localEdge(i, j)); };
    auto g = [](int i) { return static_cast<std::uint8_t>(kGrey + i); };
    if (ng == 0 && (nb == 1 || nw == 1))
    {
      // class 1: the lone vertex and its three edges
      const int lone = nb == 1 ? black[0] : white[0];
      e.cls = 1;
      e.size = 3;
      int k = 0;
      for (int i = 0; i < 4; ++i)
      {
        if (i != lone)
        {
          e.poly[k++] = edge(lone, i);
        }
      }
    }
    else if (ng == 0 && nb == 2)
    {
      // class 2: quad B1A1, B1A2, B2A2, B2A1 (consecutive corners share a face)
      e.cls = 2;
      e.size = 4;
      e.poly[0] = edge(black[0], white[0]);
      e.poly[1] = edge(black[0], white[1]);
      e.poly[2] = edge(black[1], white[1]);
      e.poly[3] = edge(black[1], white[0]);
    }
    else if (ng == 1 && nb > 0 && nw > 0)
    {
      // class 3: grey vertex + the two edges of the lone vertex to the pair
      e.cls = 3;
      e.size = 3;
      const bool loneBlack = nb == 1;
      const int lone = loneBlack ? black[0] : white[0];
      const int* pair = loneBlack ? white : black;
      e.poly[0] = g(grey[0]);
      e.poly[1] = edge(lone, pair[0]);
      e.poly[2] = edge(lone, pair[1]);
    }
    else if (ng == 2 && nb == 1 && nw == 1)
    {
      // class 4: grey edge + the black-white edge
      e.cls = 4;
      e.size = 3;
      e.poly[0] = g(grey[0]);
      e.poly[1] = g(grey[1]);
      e.poly[2] = edge(black[0], white[0]);
    }
    else if (ng == 3)
    {
      // class 5: the face opposite the non-grey vertex
      e.cls = 5;
      e.size = 3;
      e.poly[0] = g(grey[0]);
      e.poly[1] = g(grey[1]);
      e.poly[2] = g(grey[2]);
      e.faceVertex = static_cast<std::int8_t>(nb == 1 ? black[0] : white[0]);
    }
    else
    {
      e.cls = 0; // empty, touching vertex/edge, or all grey
      e.size = 0;
      continue;
    }
    // Orientation: the normal must point to the white side.
    auto pos = [&](std::uint8_t code) -> Vec3 {
      if (code >= kGrey)
      {
        return P[code - kGrey];
      }
      return scale(add(P[kTetEdge[code][0]], P[kTetEdge[code][1]]), 0.5);
    };
    const Vec3 p0 = pos(e.poly[0]);
    const Vec3 n = cross(sub(pos(e.poly[1]), p0), sub(pos(e.poly[2]), p0));
    int ref = -1;
    for (int i = 0; i < 4 && ref < 0; ++i)
    {
      if (cl[i] != 1)
      {
        ref = i;
      }
    }
    const double side = dot(n, sub(P[ref], p0)) * (cl[ref] == 2 ? 1.0 : -1.0);
    if (side < 0)
    {
      if (e.size == 3)
      {
        std::swap(e.poly[1], e.poly[2]);
      }
      else
      {
        std::swap(e.poly[1], e.poly[3]);
      }
    }
  }
}

const CaseTable& caseTable()
{
  static const CaseTable table;
  return table;
}

} // namespace mtdetail

// ---------------------------------------------------------------- case table API
namespace mt
{
using namespace mtdetail;

int caseIndex(const double f[4], double q)
{
  int c = 0;
  for (int i = 0, p = 1; i < 4; ++i, p *= 3)
  {
    if (isNaN(f[i]))
    {
      return -1;
    }
    c += classify(f[i], q) * p;
  }
  return c;
}

int caseClass(int c)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::caseClass: case index out of range");
  }
  return caseTable().entries[c].cls;
}

int caseTriangleCount(int c)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::caseTriangleCount: case index out of range");
  }
  const CaseEntry& e = caseTable().entries[c];
  return e.size == 4 ? 2 : (e.size == 3 ? 1 : 0);
}

int casePolygon(int c, int corners[4], int* faceVertex)
{
  if (c < 0 || c >= 81)
  {
    throw Error("mt::casePolygon: case index out of range");
  }
  const CaseEntry& e = caseTable().entries[c];
  for (int k = 0; k < 4; ++k)
  {
    corners[k] = k < e.size ? e.poly[k] : -1;
  }
  if (faceVertex)
  {
    *faceVertex = e.faceVertex;
  }
  return e.size;
}
} // namespace mt

} // namespace tetviz
