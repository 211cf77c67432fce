// TetViz kernel: simplification by Delaunay refinement (thesis 5.3, 5.3.1).
//
// Starting from a coarse Delaunay mesh (the corners of the convex hull for
// regular and scattered data; the 5-tet decomposition of the computational
// block for curvilinear data, whose mesh lives in (i,j,k) space and is mapped
// to physical space), the datum of largest error (or warping, whichever is
// further from its bound) is inserted one at a time with CGAL's on-line
// Delaunay triangulation (exact predicates) until the accuracy holds. Every
// datum not yet inserted is bucketed in the tet that contains it; a priority
// queue orders tets by their worst datum; after an insertion only the data of
// the destroyed tets are relocated.
#pragma once
#include "tetviz/mesh/MeshView.h"
#include "tetviz/simplify/Simplification.h"

#include <array>

namespace tetviz
{

enum class RefinementDomain
{
  Scattered,  ///< points anywhere; the domain is their convex hull
  Regular,    ///< a grid of gridDims points (i fastest) whose positions are affine in (i,j,k)
  Curvilinear ///< a grid of gridDims points with arbitrary positions: refined in (i,j,k) space
};

struct RefinementInput
{
  PointsView points;  ///< physical positions, one per datum
  ScalarView scalars; ///< one value per datum
  RefinementDomain domain = RefinementDomain::Scattered;
  std::array<Id, 3> gridDims{ { 0, 0, 0 } }; ///< Regular and Curvilinear: points per axis
};

struct BlockDecomposition
{
  /// Blocks per axis (thesis 5.3.1): k^3 blocks of (m/k+1) x (n/k+1) x (p/k+1)
  /// points sharing their faces; {1,1,1} refines the whole grid at once.
  std::array<int, 3> blocks{ { 1, 1, 1 } };
  /// Worker threads (TBB); 0: TBB's default.
  int threads = 0;
};

/// Refines until the accuracy of `options` holds (and on to historyError /
/// historyWarping when set). Throws tetviz::Error on bad input (no scalars,
/// non-finite values or coordinates, a grid whose size does not match, fewer
/// than 4 affinely independent points, negative bounds).
SimplifiedMesh refineDelaunay(
  const RefinementInput& input, const SimplifyOptions& options, const Monitor& monitor = silentMonitor());

/// The same by independent blocks of a Regular or Curvilinear grid, refined in
/// parallel and joined conformingly (shared faces are refined identically).
SimplifiedMesh refineDelaunayInBlocks(const RefinementInput& input, const SimplifyOptions& options,
  const BlockDecomposition& blocks, const Monitor& monitor = silentMonitor());

} // namespace tetviz
