// Lifting (thesis 3.3.4), the boundary: the exact convexity test of the
// domain (convex: local convexity of the lifting is global) and, for a
// non-convex mesh, the thesis's extra constraints (no lifted vertex below the
// plane of a tet with a boundary face), generated lazily from the regular
// triangulation (CGAL) of the weighted points. See PowerLifting.h, step 5.
#include "PowerLiftingInternal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <iterator>
#include <numeric>

namespace tetviz
{
namespace lifting
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;
using Point3 = K::Point_3;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, Vb0>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using RTds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using RT = CGAL::Regular_triangulation_3<K, RTds>;
} // namespace

// ------------------------------------------------------------------ convexity

/// Exact: the boundary of the non-degenerate tets (merged positions) is one
/// connected edge-manifold surface, convex (or flat) at every edge.
bool boundaryIsConvex(const MeshView& mesh, const Prepared& P, Id* boundaryFaceCount)
{
  struct BFace
  {
    Id v[3]; // outward orientation (representative ids)
    Id apex; // the tet's fourth vertex
  };
  std::vector<BFace> faces;
  for (Id t = 0; t < P.nTets; ++t)
  {
    if (P.degenerate[t])
      continue;
    for (int f = 0; f < 4; ++f)
    {
      if (P.nbr[4 * t + f] >= 0)
        continue;
      if (P.nbr[4 * t + f] == -2)
      {
        if (boundaryFaceCount)
          *boundaryFaceCount = -1;
        return false;
      }
      const Id* v = mesh.tets[t];
      BFace b;
      for (int k = 0; k < 3; ++k)
        b.v[k] = P.rep[v[kTetFace[f][k]]];
      if (P.orient[t] < 0)
        std::swap(b.v[1], b.v[2]);
      b.apex = P.rep[v[f]];
      faces.push_back(b);
    }
  }
  if (boundaryFaceCount)
    *boundaryFaceCount = static_cast<Id>(faces.size());
  if (faces.empty())
    return false;
  // Directed edges (a,b) of each face; the twin (b,a) must exist exactly once.
  struct HalfEdge
  {
    Id a, b;
    Id face;
    Id other; // third vertex
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * faces.size());
  for (Id i = 0; i < static_cast<Id>(faces.size()); ++i)
    for (int k = 0; k < 3; ++k)
      he.push_back({ faces[i].v[k], faces[i].v[(k + 1) % 3], i, faces[i].v[(k + 2) % 3] });
  std::vector<Id> idx(he.size());
  std::iota(idx.begin(), idx.end(), Id(0));
  auto key = [&](Id i) { return std::make_pair(std::min(he[i].a, he[i].b), std::max(he[i].a, he[i].b)); };
  std::sort(idx.begin(), idx.end(), [&](Id x, Id y) { return key(x) < key(y); });
  std::vector<Id> parent(faces.size());
  std::iota(parent.begin(), parent.end(), Id(0));
  auto find = [&](Id x) {
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (size_t k = 0; k < idx.size();)
  {
    size_t e = k;
    while (e < idx.size() && key(idx[e]) == key(idx[k]))
      ++e;
    if (e - k != 2)
      return false; // not edge-manifold
    const HalfEdge& h1 = he[idx[k]];
    const HalfEdge& h2 = he[idx[k + 1]];
    if (h1.a != h2.b || h1.b != h2.a)
      return false; // inconsistent orientation
    const BFace& f1 = faces[h1.face];
    const Vec3 a = mesh.points[f1.v[0]], b = mesh.points[f1.v[1]], c = mesh.points[f1.v[2]];
    const int inner = orientationExact(a, b, c, mesh.points[f1.apex]);
    const int o = orientationExact(a, b, c, mesh.points[h2.other]);
    if (o != 0 && o != inner)
      return false; // reflex edge
    parent[find(h1.face)] = find(h2.face);
    k = e;
  }
  const Id root = find(0);
  for (Id i = 1; i < static_cast<Id>(faces.size()); ++i)
    if (find(i) != root)
      return false; // several boundary components (cavities)
  return true;
}

// ------------------------------------------------------------------ regular triangulation (non-convex)

/// A row "lifted u above the plane of lifted tet t", normalised by the tet's
/// mean squared edge length.
bool boundaryRow(const MeshView& mesh, const Prepared& P, Id t, int u, Prepared::Row& row)
{
  const Id* v = mesh.tets[t];
  const Id pts[4] = { P.rep[v[0]], P.rep[v[1]], P.rep[v[2]], P.rep[v[3]] };
  const int vars[4] = { P.var[v[0]], P.var[v[1]], P.var[v[2]], P.var[v[3]] };
  double L2 = 0.0;
  for (int e = 0; e < 6; ++e)
  {
    const Vec3 r = sub(P.x(pts[kTetEdge[e][0]]), P.x(pts[kTetEdge[e][1]]));
    L2 += dot(r, r) / 6.0;
  }
  return makeRow(P, vars, pts, u, P.varPoint[u], L2 > 0 ? L2 : 1.0, row);
}

/// Builds the regular triangulation of the weighted points (scaled
/// coordinates, weight -d) and, for every boundary tet that is not one of its
/// cells, finds the lowest vertex relative to the tet's lifted plane by
/// descent on the regular triangulation (a linear function on the vertices
/// of the lower convex hull: a local minimum is the global one).
/// Returns the boundary tets that are not regular cells; appends new rows
/// (tet, vertex) whose value is below `threshold`.
Id boundaryCheck(const MeshView& mesh, const Prepared& P, const std::vector<double>& dVar, double threshold,
  std::vector<BoundaryRow>& newRows, const Monitor& m)
{
  const int nv = P.numberOfVariables();
  std::vector<std::pair<WPoint, int>> wp;
  wp.reserve(static_cast<size_t>(nv));
  for (int j = 0; j < nv; ++j)
  {
    const Vec3 x = P.x(P.varPoint[j]);
    wp.emplace_back(WPoint(Point3(x[0], x[1], x[2]), -dVar[j]), j);
  }
  RT rt;
  rt.insert(wp.begin(), wp.end());
  m.checkAbort();
  std::vector<RT::Vertex_handle> handle(static_cast<size_t>(nv));
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    handle[v->info()] = v;

  Id notRegular = 0;
  std::vector<RT::Vertex_handle> adjv;
  ProgressTicker ticker(m, "lifting: boundary tets", P.nTets);
  for (Id t = 0; t < P.nTets; ++t)
  {
    ticker.tick(t);
    if (!P.boundaryTet[t])
      continue;
    const Id* v = mesh.tets[t];
    int vars[4];
    RT::Vertex_handle vh[4];
    bool allPresent = true;
    for (int k = 0; k < 4; ++k)
    {
      vars[k] = P.var[v[k]];
      vh[k] = handle[vars[k]];
      allPresent = allPresent && vh[k] != RT::Vertex_handle();
    }
    RT::Cell_handle ch;
    int i0, i1, i2, i3;
    if (allPresent && rt.is_cell(vh[0], vh[1], vh[2], vh[3], ch, i0, i1, i2, i3))
      continue;
    ++notRegular;
    // f(u): height of lifted u above the plane of lifted t (row value).
    Prepared::Row row;
    auto f = [&](int j) {
      if (j == vars[0] || j == vars[1] || j == vars[2] || j == vars[3])
        return 0.0;
      return boundaryRow(mesh, P, t, j, row) ? rowValue(row, dVar) : 0.0;
    };
    RT::Vertex_handle cur;
    for (int k = 0; k < 4 && cur == RT::Vertex_handle(); ++k)
      if (vh[k] != RT::Vertex_handle())
        cur = vh[k];
    if (cur == RT::Vertex_handle())
    {
      Vec3 c{ 0, 0, 0 };
      for (int k = 0; k < 4; ++k)
        c = add(c, scale(P.x(v[k]), 0.25));
      RT::Cell_handle loc = rt.locate(WPoint(Point3(c[0], c[1], c[2]), 0.0));
      for (int k = 0; k < 4; ++k)
        if (!rt.is_infinite(loc->vertex(k)))
        {
          cur = loc->vertex(k);
          break;
        }
    }
    if (cur == RT::Vertex_handle())
      continue;
    double fc = f(cur->info());
    for (int guard = 0; guard < 100000; ++guard)
    {
      adjv.clear();
      rt.finite_adjacent_vertices(cur, std::back_inserter(adjv));
      RT::Vertex_handle best = cur;
      double fb = fc;
      for (const auto& u : adjv)
      {
        const double fu = f(u->info());
        if (fu < fb)
        {
          fb = fu;
          best = u;
        }
      }
      if (best == cur)
        break;
      cur = best;
      fc = fb;
    }
    const int u = cur->info();
    if (fc < threshold && u != vars[0] && u != vars[1] && u != vars[2] && u != vars[3])
      newRows.push_back({ t, u });
  }
  ticker.done();
  return notRegular;
}

} // namespace lifting
} // namespace tetviz
