// TetViz kernel: Delaunay tetrahedralization of scattered points, through
// CGAL's Delaunay_triangulation_3 (exact predicates, inexact constructions).
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <vector>

namespace tetviz
{

struct DelaunayResult
{
  std::vector<Id> tets; // 4 ids per tet, into the input points, positive orientation
  /// Input points that are exact duplicates of an earlier point (CGAL keeps
  /// one vertex per position): (point, representative).
  std::vector<std::pair<Id, Id>> duplicates;
  Id numberOfTets() const { return static_cast<Id>(this->tets.size() / 4); }
};

/// Throws tetviz::Error when fewer than 4 points, NaN coordinates, or all
/// points coplanar (no tetrahedron exists).
DelaunayResult delaunay3D(const PointsView& points, const Monitor& m = silentMonitor());

/// Exact check: number of (tet, point) pairs where a point of the triangulation
/// lies strictly inside a tet's circumsphere, tested on each internal face's
/// opposite vertex (local Delaunay property, equivalent to the global one).
Id countLocalDelaunayViolations(const MeshView& mesh, const Monitor& m = silentMonitor());

} // namespace tetviz
