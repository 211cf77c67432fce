// TetViz kernel: the accuracy of an approximated model, measured and not
// assumed (thesis 5.2). Every original datum is located in the simplified mesh
// with exact orientation predicates and interpolated linearly there:
// - inside the simplified domain: error = |f(v) - interpolant(v)|;
// - outside it (decimated non-convex boundaries): the datum is projected on the
//   closest boundary face, its warping is that distance and its error is
//   measured at the projection;
// - curvilinear data: the datum is located in computational (i,j,k) space and
//   its warping is the distance between its position and its warped image
//   (the point of the physical tet with the same barycentric coordinates).
#pragma once
#include "tetviz/mesh/MeshView.h"
#include "tetviz/simplify/Simplification.h"

#include <array>
#include <vector>

namespace tetviz
{

struct AccuracyReport
{
  double maxError = 0.0;   ///< fraction of the scalar range
  double maxWarping = 0.0; ///< fraction of the bounding-box diagonal
  Id worstErrorDatum = -1;
  Id worstWarpingDatum = -1;
  Id outside = 0;     ///< data outside the simplified domain (projected on its boundary)
  double scalarRange = 0.0;
  double diagonal = 0.0;
};

/// Measures the simplified mesh `tets` (over ids of `points`) against every
/// datum. gridDims non-zero: curvilinear measure in (i,j,k) space.
AccuracyReport measureAccuracy(const PointsView& points, const ScalarView& scalars,
  const std::vector<std::array<Id, 4>>& tets, const std::array<Id, 3>& gridDims = { { 0, 0, 0 } },
  const Monitor& monitor = silentMonitor());

/// measureAccuracy, also giving each datum's error and warping (fractions,
/// index = datum id): for checks that differ by region.
AccuracyReport measureAccuracyPerDatum(const PointsView& points, const ScalarView& scalars,
  const std::vector<std::array<Id, 4>>& tets, std::vector<double>& errors, std::vector<double>& warpings,
  const std::array<Id, 3>& gridDims = { { 0, 0, 0 } }, const Monitor& monitor = silentMonitor());

/// The same for an approximation with points of its own (e.g. a decimator
/// that moves vertices, such as vtkUnstructuredGridQuadricDecimation): the
/// data (`points`, `scalars`) are located in `approximation` (physical space)
/// and compared with its interpolated scalars.
AccuracyReport measureAccuracyOf(const MeshView& approximation, const PointsView& points, const ScalarView& scalars,
  const Monitor& monitor = silentMonitor());

} // namespace tetviz
