// Delaunay tetrahedralization of scattered points with CGAL's
// Delaunay_triangulation_3 (Epick: exact predicates, inexact constructions).
//
// The points are spatially sorted (CGAL::spatial_sort, the same Hilbert sort
// the range insert uses) and inserted one by one with the previous vertex's
// cell as the location hint, which is what CGAL's range-with-info insert does
// internally. Doing the loop here gives two things the range insert cannot:
// progress/abort between insertions, and the exact duplicates (CGAL keeps one
// vertex per position and silently overwrites its info otherwise).
#include "tetviz/mesh/Delaunay.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

namespace tetviz
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<Id, K>;
using Cb = CGAL::Delaunay_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using DT = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;

std::string pointText(Id i, const std::array<double, 3>& p)
{
  return "point " + std::to_string(i) + " (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
    std::to_string(p[2]) + ")";
}
} // namespace

DelaunayResult delaunay3D(const PointsView& points, const Monitor& m)
{
  const Id n = points.count;
  if (n < 4)
  {
    throw Error("Delaunay: at least 4 points are needed, got " + std::to_string(n));
  }
  if (points.data == nullptr)
  {
    throw Error("Delaunay: no point coordinates");
  }
  if (points.type != ValueType::Float32 && points.type != ValueType::Float64)
  {
    throw Error("Delaunay: point coordinates must be float or double");
  }

  // Copy into CGAL points, rejecting NaN and infinite coordinates (they would
  // break every predicate).
  std::vector<Point> pts;
  pts.reserve(static_cast<size_t>(n));
  for (Id i = 0; i < n; ++i)
  {
    const std::array<double, 3> p = points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      throw Error("Delaunay: " + pointText(i, p) + " has a NaN or infinite coordinate");
    }
    pts.emplace_back(p[0], p[1], p[2]);
  }
  m.checkAbort();

  std::vector<std::size_t> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), std::size_t(0));
  {
    ScopedTimer st(m, "Delaunay spatial sort");
    using Pmap = CGAL::Pointer_property_map<Point>::type;
    using Traits = CGAL::Spatial_sort_traits_adapter_3<K, Pmap>;
    CGAL::spatial_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(pts)));
  }
  m.checkAbort();

  DT dt;
  DelaunayResult result;
  // Duplicates found during insertion: (input index, its vertex). The vertex
  // keeps the smallest input index as info; the representative is read at the end.
  std::vector<std::pair<Id, DT::Vertex_handle>> dups;
  {
    ScopedTimer st(m, "Delaunay insertion");
    ProgressTicker ticker(m, "Delaunay", n);
    DT::Cell_handle hint;
    for (Id k = 0; k < n; ++k)
    {
      ticker.tick(k);
      const Id i = static_cast<Id>(order[static_cast<size_t>(k)]);
      const auto before = dt.number_of_vertices();
      DT::Vertex_handle v = dt.insert(pts[static_cast<size_t>(i)], hint);
      if (dt.number_of_vertices() == before)
      {
        // Exact duplicate of an existing vertex.
        if (i < v->info())
        {
          dups.emplace_back(v->info(), v);
          v->info() = i;
        }
        else
        {
          dups.emplace_back(i, v);
        }
      }
      else
      {
        v->info() = i;
      }
      hint = v->cell();
    }
    ticker.done();
  }

  result.duplicates.reserve(dups.size());
  for (const auto& d : dups)
  {
    result.duplicates.emplace_back(d.first, d.second->info());
  }
  std::sort(result.duplicates.begin(), result.duplicates.end());

  if (dt.dimension() < 3)
  {
    const char* what = dt.dimension() == 2 ? "coplanar" : (dt.dimension() == 1 ? "collinear" : "identical");
    throw Error(std::string("Delaunay: all ") + std::to_string(n) + " points are " + what +
      " (the triangulation has dimension " + std::to_string(dt.dimension()) + "), no tetrahedron exists");
  }
  m.checkAbort();

  // Finite cells. CGAL's cells are positively oriented (orientation(p0..p3)
  // is the sign of det[p1-p0, p2-p0, p3-p0], VTK's convention); checked
  // anyway with the exact predicate, which costs little next to the insertion.
  const auto nc = dt.number_of_finite_cells();
  result.tets.reserve(4 * nc);
  Id flipped = 0;
  Id c = 0;
  ProgressTicker ticker(m, "Delaunay output", static_cast<Id>(nc));
  for (DT::Cell_handle ch : dt.finite_cell_handles())
  {
    ticker.tick(c++);
    Id v[4];
    for (int k = 0; k < 4; ++k)
    {
      v[k] = ch->vertex(k)->info();
    }
    const CGAL::Orientation o = CGAL::orientation(ch->vertex(0)->point(), ch->vertex(1)->point(),
      ch->vertex(2)->point(), ch->vertex(3)->point());
    if (o == CGAL::NEGATIVE)
    {
      std::swap(v[2], v[3]);
      ++flipped;
    }
    result.tets.insert(result.tets.end(), v, v + 4);
  }
  ticker.done();
  if (flipped > 0)
  {
    m.warning("Delaunay: " + std::to_string(flipped) + " cells were negatively oriented and were flipped");
  }
  if (!result.duplicates.empty())
  {
    m.info("Delaunay: " + std::to_string(result.duplicates.size()) +
      " duplicate points merged (they are not used by any tetrahedron)");
  }
  m.message(LogLevel::Debug,
    "Delaunay: " + std::to_string(n) + " points, " + std::to_string(result.numberOfTets()) + " tetrahedra");
  return result;
}

Id countLocalDelaunayViolations(const MeshView& mesh, const Monitor& m)
{
  mesh.checkIndices();
  const Id nt = mesh.numberOfTets();
  const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints(), m);

  // Violations of tet t: the opposite vertices of its neighbours inside its circumsphere.
  auto countTet = [&mesh, &adj](Id t) -> Id {
    const Id* v = mesh.tets[t];
    std::array<Vec3, 4> p = mesh.corners(t);
    const int o = orientationExact(p[0], p[1], p[2], p[3]);
    if (o == 0)
    {
      return 0; // flat tet: no circumsphere
    }
    if (o < 0)
    {
      std::swap(p[2], p[3]); // sideOfSphereExact wants a positive tet
    }
    Id bad = 0;
    for (int f = 0; f < 4; ++f)
    {
      const Id nb = adj.neighbor(t, f);
      if (nb < 0)
      {
        continue; // boundary or non-manifold face
      }
      // The vertex of the neighbour that is not on the shared face.
      const Id* w = mesh.tets[nb];
      Id opposite = -1;
      for (int k = 0; k < 4 && opposite < 0; ++k)
      {
        bool onFace = false;
        for (int j = 0; j < 3; ++j)
        {
          onFace = onFace || w[k] == v[kTetFace[f][j]];
        }
        if (!onFace)
        {
          opposite = w[k];
        }
      }
      if (opposite >= 0 && sideOfSphereExact(p[0], p[1], p[2], p[3], mesh.points[opposite]) > 0)
      {
        ++bad;
      }
    }
    return bad;
  };

  // Blocks of tets in parallel (TBB); progress and abort between blocks, on
  // the calling thread.
  Id violations = 0;
  const Id block = 1 << 16;
  ProgressTicker ticker(m, "local Delaunay check", nt, block);
  for (Id b = 0; b < nt; b += block)
  {
    ticker.tick(b);
    const Id e = std::min(nt, b + block);
    violations += tbb::parallel_reduce(
      tbb::blocked_range<Id>(b, e, 1024), Id(0),
      [&countTet](const tbb::blocked_range<Id>& r, Id acc) {
        for (Id t = r.begin(); t != r.end(); ++t)
        {
          acc += countTet(t);
        }
        return acc;
      },
      [](Id x, Id y) { return x + y; });
  }
  ticker.done();
  return violations;
}

} // namespace tetviz
