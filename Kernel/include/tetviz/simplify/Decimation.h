// TetViz kernel: simplification by edge-collapse decimation (thesis 5.4),
// for any tetrahedral mesh, non-convex included.
//
// Vertices are taken from a priority queue by an a priori cost (the difference
// of the solid-angle-weighted vertex gradients of an edge's ends, thesis 5.4.1;
// for boundary vertices the distance to the plane fitting their boundary
// neighbours) and removed by collapsing one edge when the collapse passes the
// topological tests (link condition, boundary edge and boundary vertex rules)
// and the geometric test (no tet flips or degenerates, by exact orientation).
// After each collapse the removed data are relocated into the new tets (points
// that fall outside are projected on the new boundary faces) and the exact
// error is updated; the boundary warping is the one-sided Hausdorff distance
// from the original boundary vertices to the current boundary.
#pragma once
#include "tetviz/mesh/MeshView.h"
#include "tetviz/simplify/Simplification.h"

namespace tetviz
{

/// Decimation options: the accuracy (SimplifyOptions) and the input repair.
struct DecimationOptions : SimplifyOptions
{
  /// Merge exactly coincident points first (e.g. the collapsed grid lines of
  /// a curvilinear grid); tets that then have a repeated vertex are dropped.
  /// The merged points stay data: each is located and measured like any
  /// other. Zero-volume tets with four distinct positions stay an error.
  bool mergeCoincidentPoints = false;
  /// Answer an attempt v -> x from the refusals remembered for star(v) while
  /// the reason holds (the tet that flipped, or held v, still alive; the same
  /// stars for a boundary fold), instead of evaluating it again. Off, every
  /// attempt is evaluated in full: the same collapses, slower (kept to test
  /// that the remembered refusals never change the result).
  bool reuseRefusals = true;
};

/// What the input repair did.
struct DecimationInputReport
{
  Id mergedPoints = 0; ///< points merged into a coincident one
  Id droppedTets = 0;  ///< tets dropped for a repeated vertex after the merge
};

/// Decimates while the accuracy of `options` holds (and on to historyError /
/// historyWarping when set). The input must be a valid tetrahedral mesh with
/// one scalar per point. Throws tetviz::Error on bad input (no scalars,
/// non-finite values, ids out of range, inverted or zero-volume tets,
/// negative bounds).
SimplifiedMesh decimateEdgeCollapse(
  const MeshView& mesh, const SimplifyOptions& options, const Monitor& monitor = silentMonitor());
/// The same with the input repair of DecimationOptions; `report` (optional)
/// receives what it did.
SimplifiedMesh decimateEdgeCollapse(const MeshView& mesh, const DecimationOptions& options,
  DecimationInputReport* report, const Monitor& monitor = silentMonitor());

} // namespace tetviz
