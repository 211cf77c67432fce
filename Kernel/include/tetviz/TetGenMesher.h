// TetViz kernel: quality tetrahedral meshing of a closed triangulated surface
// with TetGen (Si, 2015), the library Debian packages as libtet.
#pragma once

#include "tetviz/MeshView.h"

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

/// Throws tetviz::Error with a clear message for an empty, open (an edge not
/// shared by exactly two triangles), or self-intersecting surface.
TetGenResult tetgenMesh(const SurfaceView& surface, const TetGenOptions& options = {},
  const Monitor& m = silentMonitor());

} // namespace tetviz
