// TetViz kernel, internal: the engine of the Delaunay refinement (thesis 5.3)
// for one domain, the whole dataset or one block of it (5.3.1). Shared by
// Refinement.cpp (input checks, blocks, history merge) and RefinementCore.cpp.
#pragma once
#include "tetviz/mesh/MeshView.h"
#include "tetviz/simplify/Simplification.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace tetviz
{
namespace refine_detail
{

/// What one run refines. Data are "local" indices into the arrays below;
/// `gid` maps them to the input point ids (the ids of every output).
struct CoreInput
{
  std::vector<Id> gid;                      ///< local -> input point id
  std::vector<std::array<double, 3>> coord; ///< refinement-space position: physical (Scattered) or (i,j,k)
  std::vector<int> start;                   ///< local ids of the starting vertices
  /// Block runs: data on a face shared with another block (never chosen
  /// because of an inconsistent tet, so that shared faces are refined by
  /// their own data only). Empty: none.
  std::vector<std::uint8_t> shared;
  /// Data to leave out (exact duplicates of another datum's position).
  std::vector<std::uint8_t> skip;

  const double* f = nullptr;     ///< scalars, by input id (double copy)
  PointsView physical;           ///< positions, by input id
  bool curvilinear = false;      ///< warping measured, physical orientation checked
  int handedness = 1;            ///< ijk runs: sign of the physical orientation of a positive ijk tet
  double range = 1.0;            ///< scalar range the errors are divided by (0: errors are 0)
  double diagonal = 1.0;         ///< bounding-box diagonal the warping is divided by

  /// Priority of a datum: max(E * wError, W * wWarping) (the thesis's rule:
  /// the datum further from its bound, see Refinement.cpp).
  double wError = 1.0;
  double wWarping = 1.0;
  double maxError = 0.0, maxWarping = 0.0;   ///< requested accuracy: the result mesh
  double stopError = 0.0, stopWarping = 0.0; ///< where the run stops (<= requested: the history's end)
  bool recordHistory = true;

  /// Called on the caller's thread only (may be null): steps done so far.
  std::function<void(Id)> tick;
  /// Polled by every run (may be null): true stops with tetviz::Aborted.
  std::function<bool()> aborted;
};

struct CoreResult
{
  std::vector<std::array<Id, 4>> tets; ///< the mesh at the requested accuracy
  std::vector<Id> vertices;            ///< its vertices (input ids, ascending)
  double maxError = 0.0, maxWarping = 0.0;
  double initialError = 0.0, initialWarping = 0.0;
  History history;                     ///< input ids; scalarRange/diagonal left to the caller
  std::vector<double> levelBefore;     ///< per step: max priority before it (block merge)
  Id inconsistent = 0;                 ///< tets of the result flat or inverted in physical space
  std::vector<Id> wishes;              ///< input ids whose insertion would refine them (shared data included)
  Id skipped = 0;
  std::size_t peakBytes = 0;
};

CoreResult runRefinement(const CoreInput& in);

} // namespace refine_detail
} // namespace tetviz
