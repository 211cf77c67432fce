// TetViz kernel: what both simplification methods of thesis chapter 5 take and
// give (refinement, 5.3: tetviz/simplify/Refinement.h; decimation, 5.4:
// tetviz/simplify/Decimation.h), and the history they record for the
// multiresolution model (thesis 6.2).
//
// Accuracy (thesis 5.2): mu = (delta, epsilon). epsilon bounds the field error
// at every original datum, as a fraction of the scalar range; delta bounds the
// warping of the domain, as a fraction of the bounding-box diagonal. Both are
// fractions here (the VTK layer and the CLI take percent).
//
// Vertex ids in a SimplifiedMesh and in a History are the ids of the input
// points: a simplified mesh has a subset of the input's points as vertices.
#pragma once
#include "tetviz/Core.h"

#include <array>
#include <limits>
#include <vector>

namespace tetviz
{

struct SimplifyOptions
{
  /// epsilon: largest field error allowed, fraction of the scalar range (>= 0).
  double maxError = 0.01;
  /// delta: largest warping allowed, fraction of the bounding-box diagonal (>= 0).
  double maxWarping = 0.01;
  /// Record the history (every tet that ever existed, every step).
  bool recordHistory = true;
  /// Go on past the requested accuracy to this one (<= maxError/maxWarping),
  /// so that one history serves every level between the two (Table 5.1 rows).
  /// Negative: stop at the requested accuracy.
  double historyError = -1.0;
  double historyWarping = -1.0;
};

/// One step of the simplification: the insertion of a vertex (refinement) or
/// the collapse of edge (vertex -> onto) (decimation). Tets are ids into
/// History::tets.
struct HistoryStep
{
  Id vertex = -1;       ///< inserted (refinement) or removed (decimation) input point
  Id onto = -1;         ///< decimation: the vertex it was collapsed onto; refinement: -1
  double errorBefore = 0.0;   ///< mesh error (fraction of the range) before the step
  double errorAfter = 0.0;    ///< ... and after it
  double warpingBefore = 0.0; ///< mesh warping (fraction of the diagonal) before the step
  double warpingAfter = 0.0;  ///< ... and after it
  std::vector<Id> removed;    ///< tets destroyed by the step
  std::vector<Id> created;    ///< tets created by the step
};

/// Every tetrahedron that existed during the simplification, and the steps in
/// order. The mesh before step 0 is `initial`; after step k it is the initial
/// tets plus everything created in steps 0..k minus everything removed.
struct History
{
  std::vector<std::array<Id, 4>> tets; ///< input point ids, positively oriented
  std::vector<Id> initial;             ///< ids of the tets of the starting mesh
  std::vector<HistoryStep> steps;
  /// Refinement: accuracy decreases along the steps (coarse -> fine);
  /// decimation: it increases (fine -> coarse).
  bool refinement = true;
  /// Scalar range and bounding-box diagonal the fractions refer to.
  double scalarRange = 0.0;
  double diagonal = 0.0;
};

struct SimplifiedMesh
{
  /// Tets over input point ids, positively oriented (exact orientation > 0).
  std::vector<std::array<Id, 4>> tets;
  /// Input point ids used by the tets, ascending.
  std::vector<Id> vertices;
  /// Measured accuracy of the result (fractions, as in SimplifyOptions).
  double maxError = 0.0;
  double maxWarping = 0.0;
  double scalarRange = 0.0;
  double diagonal = 0.0;
  double seconds = 0.0;
  /// Peak bytes held by the algorithm's own structures (estimate).
  std::size_t peakBytes = 0;
  History history; ///< empty when SimplifyOptions::recordHistory is false
};

/// The mesh after the first `steps` steps of `history` (0: the initial mesh),
/// as tets over input point ids, in ascending History::tets id order.
std::vector<std::array<Id, 4>> historyMesh(const History& history, Id steps);

/// How many steps of `history` to replay for accuracy (maxError, maxWarping)
/// (fractions): decimation, the longest prefix of steps after each of which
/// the mesh is within it; refinement, the first step after which it is
/// (all steps when none is).
Id historyStepsFor(const History& history, double maxError, double maxWarping);

} // namespace tetviz
