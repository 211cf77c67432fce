// Generator of the tetrahedron-splitting tables: the exact blocks (see
// split_tables_blocks.h). All arithmetic rational; CGAL's Delaunay
// triangulation on the exact kernel breaks the ties of cospherical points by
// its symbolic perturbation (deterministic).
#include "split_tables_blocks.h"

#include "tetviz/contour/MarchingTetrahedra.h"
#include "tetviz/mesh/MeshView.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <utility>

namespace splitgen
{
namespace
{
using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using DT = CGAL::Delaunay_triangulation_3<K, Tds>;

const int kRef[4][3] = { { 1, 1, 1 }, { -1, 1, -1 }, { 1, -1, -1 }, { -1, -1, 1 } };

} // namespace

[[noreturn]] void fail(const std::string& what)
{
  std::cerr << "generate_split_tables: " << what << "\n";
  std::exit(1);
}

QP refPoint(int i)
{
  return { Q(kRef[i][0]), Q(kRef[i][1]), Q(kRef[i][2]) };
}

Q det6(const QP& a, const QP& b, const QP& c, const QP& d)
{
  const Q ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const Q vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const Q wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

int sign(const Q& q)
{
  return q > 0 ? 1 : (q < 0 ? -1 : 0);
}

Polygon polygonOf(int c81)
{
  Polygon p;
  p.size = tetviz::mt::casePolygon(c81, p.corners, &p.faceVertex);
  p.cls = tetviz::mt::caseClass(c81);
  return p;
}

int case81(const Q s[4], const Q& q)
{
  int c = 0;
  for (int i = 0, p = 1; i < 4; ++i, p *= 3)
  {
    c += (s[i] < q ? 0 : (s[i] > q ? 2 : 1)) * p;
  }
  return c;
}

namespace
{
// Adds the edge corners of value q's polygon (table indices base + k).
void addIsoCorners(PointSet& ps, const Q s[4], const Q& q, int base)
{
  const Polygon poly = polygonOf(case81(s, q));
  for (int k = 0; k < poly.size; ++k)
  {
    const int code = poly.corners[k];
    if (code >= 6)
    {
      continue; // a tet vertex: index code-6, added as such
    }
    const int a = tetviz::kTetEdge[code][0], b = tetviz::kTetEdge[code][1];
    const Q t = (q - s[a]) / (s[b] - s[a]);
    if (!(t > 0 && t < 1))
    {
      fail("edge corner outside its edge");
    }
    const QP pa = refPoint(a), pb = refPoint(b);
    ps.add(base + k, { pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2]) });
  }
}
} // namespace

// The block of the tet between lo and hi (closed; null = unbounded) for values s.
PointSet blockPoints(const Q s[4], const Q* lo, int loBase, const Q* hi, int hiBase)
{
  PointSet ps;
  for (int i = 0; i < 4; ++i)
  {
    if ((!lo || s[i] >= *lo) && (!hi || s[i] <= *hi))
    {
      ps.add(i, refPoint(i));
    }
  }
  if (lo)
  {
    addIsoCorners(ps, s, *lo, loBase);
  }
  if (hi)
  {
    addIsoCorners(ps, s, *hi, hiBase);
  }
  return ps;
}

namespace
{
// Even permutations of (0,1,2,3): the canonical (lexicographically smallest)
// rotation of a tet keeps its orientation.
Tet canonical(const Tet& t)
{
  static const int even[12][4] = { { 0, 1, 2, 3 }, { 0, 2, 3, 1 }, { 0, 3, 1, 2 }, { 1, 0, 3, 2 }, { 1, 2, 0, 3 },
    { 1, 3, 2, 0 }, { 2, 0, 1, 3 }, { 2, 1, 3, 0 }, { 2, 3, 0, 1 }, { 3, 0, 2, 1 }, { 3, 1, 0, 2 }, { 3, 2, 1, 0 } };
  Tet best = t;
  for (const auto& p : even)
  {
    const Tet c{ t[p[0]], t[p[1]], t[p[2]], t[p[3]] };
    best = std::min(best, c);
  }
  return best;
}

QP pointOf(const PointSet& ps, int id)
{
  for (std::size_t i = 0; i < ps.ids.size(); ++i)
  {
    if (ps.ids[i] == id)
    {
      return ps.pts[i];
    }
  }
  fail("table index " + std::to_string(id) + " not in the block");
}

std::vector<Tet> delaunay(const PointSet& ps)
{
  if (ps.ids.size() < 4)
  {
    return {};
  }
  DT dt;
  for (std::size_t i = 0; i < ps.ids.size(); ++i)
  {
    auto v = dt.insert(K::Point_3(K::FT(ps.pts[i][0]), K::FT(ps.pts[i][1]), K::FT(ps.pts[i][2])));
    v->info() = ps.ids[i];
  }
  if (dt.number_of_vertices() != ps.ids.size())
  {
    fail("duplicated block vertices");
  }
  if (dt.dimension() < 3)
  {
    return {};
  }
  std::vector<Tet> tets;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
  {
    Tet t{ c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info() };
    if (sign(det6(pointOf(ps, t[0]), pointOf(ps, t[1]), pointOf(ps, t[2]), pointOf(ps, t[3]))) < 0)
    {
      std::swap(t[2], t[3]);
    }
    tets.push_back(canonical(t));
  }
  std::sort(tets.begin(), tets.end());
  return tets;
}

int fourth(const Tet& t, const int f[3])
{
  for (int k = 0; k < 4; ++k)
  {
    if (t[k] != f[0] && t[k] != f[1] && t[k] != f[2])
      return t[k];
  }
  fail("no fourth vertex");
}

Q tetVolume6(const PointSet& ps, const Tet& t)
{
  return det6(pointOf(ps, t[0]), pointOf(ps, t[1]), pointOf(ps, t[2]), pointOf(ps, t[3]));
}

} // namespace

Block makeBlock(const PointSet& ps)
{
  Block b;
  b.tets = delaunay(ps);
  const int n = static_cast<int>(b.tets.size());
  // internal facets: the faces shared by two tets
  std::map<std::array<int, 3>, std::vector<int>> faces;
  for (int i = 0; i < n; ++i)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<int, 3> key{ b.tets[i][tetviz::kTetFace[f][0]], b.tets[i][tetviz::kTetFace[f][1]],
        b.tets[i][tetviz::kTetFace[f][2]] };
      std::sort(key.begin(), key.end());
      faces[key].push_back(i);
    }
  }
  for (const auto& kv : faces)
  {
    if (kv.second.size() > 2)
    {
      fail("a face shared by more than two tetrahedra");
    }
    if (kv.second.size() == 2)
    {
      Facet f{ { kv.first[0], kv.first[1], kv.first[2] }, kv.second[0], kv.second[1] };
      const int x = fourth(b.tets[f.from], f.v);
      // normal (right-hand rule) from `from` into `to`: from's fourth vertex below
      if (sign(det6(pointOf(ps, f.v[0]), pointOf(ps, f.v[1]), pointOf(ps, f.v[2]), pointOf(ps, x))) > 0)
      {
        std::swap(f.v[1], f.v[2]);
      }
      b.facets.push_back(f);
    }
  }
  std::sort(b.facets.begin(), b.facets.end(), [](const Facet& a, const Facet& c) {
    return std::make_pair(a.from, a.to) < std::make_pair(c.from, c.to);
  });
  const int nf = static_cast<int>(b.facets.size());
  if (nf > 12)
  {
    fail("too many internal facets");
  }
  // orderings: pattern bit i set = eye on the normal side of facet i (`to` is nearer: from before to)
  for (int p = 0; p < (1 << nf); ++p)
  {
    std::vector<std::vector<int>> after(n);
    std::vector<int> indeg(n, 0);
    for (int i = 0; i < nf; ++i)
    {
      const Facet& f = b.facets[i];
      const int first = (p >> i) & 1 ? f.from : f.to;
      const int second = (p >> i) & 1 ? f.to : f.from;
      after[first].push_back(second);
      ++indeg[second];
    }
    std::vector<bool> done(n, false);
    bool cyclic = false;
    for (int k = 0; k < n; ++k)
    {
      int pick = -1;
      for (int i = 0; i < n; ++i)
      {
        if (!done[i] && indeg[i] == 0)
        {
          pick = i;
          break;
        }
      }
      if (pick < 0)
      {
        // a cycle: no viewpoint gives this pattern; break it at the smallest in-degree
        cyclic = true;
        for (int i = 0; i < n; ++i)
        {
          if (!done[i] && (pick < 0 || indeg[i] < indeg[pick]))
            pick = i;
        }
      }
      done[pick] = true;
      b.orders.push_back(pick);
      for (int j : after[pick])
      {
        --indeg[j];
      }
    }
    b.cyclicPatterns += cyclic ? 1 : 0;
  }
  // boundary faces: the tets' faces met once, outward, merged into polygons by coplanarity
  {
    std::vector<std::array<int, 3>> tris;
    for (const auto& kv : faces)
    {
      if (kv.second.size() != 1)
        continue;
      const Tet& t = b.tets[kv.second[0]];
      std::array<int, 3> tri{ kv.first[0], kv.first[1], kv.first[2] };
      const int x = fourth(t, tri.data());
      if (sign(det6(pointOf(ps, tri[0]), pointOf(ps, tri[1]), pointOf(ps, tri[2]), pointOf(ps, x))) > 0)
        std::swap(tri[1], tri[2]); // the fourth vertex below: the normal points out
      tris.push_back(tri);
    }
    const int nt = static_cast<int>(tris.size());
    std::vector<int> group(nt);
    for (int i = 0; i < nt; ++i)
      group[i] = i;
    auto findRoot = [&](int i) {
      while (group[i] != i)
        i = group[i] = group[group[i]];
      return i;
    };
    for (int i = 0; i < nt; ++i)
      for (int j = i + 1; j < nt; ++j)
      {
        bool coplanar = true;
        for (int k = 0; k < 3 && coplanar; ++k)
          coplanar = sign(det6(pointOf(ps, tris[i][0]), pointOf(ps, tris[i][1]), pointOf(ps, tris[i][2]),
                       pointOf(ps, tris[j][k]))) == 0;
        if (coplanar)
          group[findRoot(i)] = findRoot(j);
      }
    std::map<int, std::vector<int>> members;
    for (int i = 0; i < nt; ++i)
      members[findRoot(i)].push_back(i);
    for (const auto& kv : members)
    {
      // directed boundary edges of the group, chained into the polygon
      std::map<int, int> next;
      std::set<std::pair<int, int>> edges;
      for (int i : kv.second)
        for (int k = 0; k < 3; ++k)
          edges.insert({ tris[i][k], tris[i][(k + 1) % 3] });
      for (const auto& e : edges)
        if (!edges.count({ e.second, e.first }))
          next[e.first] = e.second;
      std::vector<int> poly;
      int start = next.begin()->first, v = start;
      do
      {
        poly.push_back(v);
        if (!next.count(v) || poly.size() > next.size())
          fail("a block face is not a simple polygon");
        v = next[v];
      } while (v != start);
      if (poly.size() != next.size())
        fail("a block face has a hole");
      // start at the smallest index (deterministic), keep the orientation
      std::rotate(poly.begin(), std::min_element(poly.begin(), poly.end()), poly.end());
      b.faces.push_back(poly);
    }
    std::sort(b.faces.begin(), b.faces.end());
  }
  return b;
}

// The conforming decomposition of TetSplit.h (splitTetrahedronConforming): the
// pulling triangulation from vertex v (the cone from v over every face not
// containing it, each face fanned from its first vertex). Checked here for
// every v on the reference values: positive tets filling the block. Returns
// the largest number of tets over v.
int checkPulling(const Block& b, const PointSet& ps, const std::string& where)
{
  Q whole = 0;
  for (const Tet& t : b.tets)
    whole += tetVolume6(ps, t);
  int most = 0;
  for (int v : ps.ids)
  {
    Q sum = 0;
    int count = 0;
    for (const auto& f : b.faces)
    {
      if (std::find(f.begin(), f.end(), v) != f.end())
        continue;
      for (std::size_t k = 1; k + 1 < f.size(); ++k)
      {
        // outward face (f0, fk, fk+1), v inside: (f0, fk+1, fk, v) is positive
        const Q vol = tetVolume6(ps, Tet{ f[0], f[k + 1], f[k], v });
        if (!(vol > 0))
          fail(where + ": a pulled tetrahedron of non-positive volume");
        sum += vol;
        ++count;
      }
    }
    if (sum != whole)
      fail(where + ": the pulling triangulation does not fill the block");
    most = std::max(most, count);
  }
  return most;
}

// Sum of 6*volume over a block's tets for the values s; fails on a non-positive tet.
Q blockVolume6(const Block& b, const PointSet& ps, const std::string& where)
{
  Q sum = 0;
  for (const Tet& t : b.tets)
  {
    const Q v = tetVolume6(ps, t);
    if (!(v > 0))
    {
      fail(where + ": a tetrahedron of non-positive volume");
    }
    sum += v;
  }
  return sum;
}

// Sum of 6*volume over a block's tets; false when one is not positive.
bool volume6(const Block& b, const PointSet& ps, Q& sum)
{
  sum = 0;
  for (const Tet& t : b.tets)
  {
    const Q v = tetVolume6(ps, t);
    if (!(v > 0))
      return false;
    sum += v;
  }
  return true;
}
} // namespace splitgen
