// TetViz kernel: quality tetrahedral meshing of a closed triangulated surface
// with TetGen (Si, 2015), the library Debian packages as libtet.
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <string>
#include <vector>

namespace tetviz
{

struct TetGenOptions
{
  /// Radius-edge ratio bound (TetGen -q); <= 0 disables quality refinement.
  double radiusEdgeRatio = 2.0;
  /// Maximum tet volume (TetGen -a); <= 0 means unbounded.
  double maxVolume = 0.0;
  /// Extra TetGen switches appended verbatim (advanced).
  std::string extraSwitches;
};

struct SurfaceView
{
  PointsView points;
  const Id* triangles = nullptr; // 3 ids each
  Id numberOfTriangles = 0;
};

struct TetGenResult
{
  TetMesh mesh;        // input surface points come first, in their order
  Id inputPoints = 0;  // how many of mesh's points are the surface's
  std::string switches;
};

/// Meshes the volume enclosed by the surface with TetGen, switches
/// "p179.999999zJQ" + q<ratio> + a<volume> + extraSwitches (result.switches).
/// The output tets are all positive (checked with the exact predicate); the
/// surface points come first, unchanged, then TetGen's Steiner points.
/// Throws tetviz::Error with a clear message for an empty, open (an edge not
/// shared by exactly two triangles), non-manifold, self-intersecting surface,
/// duplicate point positions, NaN coordinates, bad ids, or any TetGen error
/// code (TetGen's errors are thrown, never a crash: see TetGenTerminate.cpp).
/// TetGen runs one call at a time (its predicates use global state); it has
/// no progress or abort hook, so the monitor is polled before and after.
TetGenResult tetgenMesh(const SurfaceView& surface, const TetGenOptions& options = {},
  const Monitor& m = silentMonitor());

} // namespace tetviz
