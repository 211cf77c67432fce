// TetViz kernel: simplification by Delaunay refinement (thesis 5.3, 5.3.1).
//
// Starting from a coarse Delaunay mesh (the extreme points of the convex hull
// for scattered data; the 8 corners of the computational (i,j,k) block for
// regular and curvilinear grids, whose mesh lives in (i,j,k) space and is
// mapped to physical space: the Delaunay triangulation of a box's corners is
// degenerate and CGAL's symbolic perturbation splits it into 6 tets, where the
// thesis uses 5), the datum of largest error (or warping, whichever is
// further from its bound: largest max(E/epsilon, W/delta)) is inserted one at
// a time with CGAL's on-line Delaunay triangulation (exact predicates) until
// the accuracy holds. Every datum not yet inserted is bucketed in the tet that
// contains it; a tournament tree over the tets gives the worst datum and the
// mesh's error and warping; after an insertion only the data of the destroyed
// tets are relocated. A curvilinear tet flat or inverted in physical space
// has infinite warping and is refined first.
//
// History tets: the CGAL cell order in the refinement space, two vertices
// swapped when the grid is left-handed, so every consistent tet is positive
// in physical space; inconsistent tets (curvilinear, early steps) have
// physical orientation <= 0. The result's tets are all positive unless the
// data make it impossible (e.g. Blunt Fin's duplicated grid points give
// zero-volume tets once both copies are vertices): a warning says how many.
// Exact duplicate points of scattered data are left out (a warning says so).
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
/// parallel and joined conformingly (shared faces are refined identically:
/// a datum's priority on a shared face depends on that face's triangulation
/// only, so both blocks insert the same face data in the same order; an
/// inconsistent tet that only a shared datum could refine makes it a starting
/// vertex of every block holding it, and those blocks run again). The history
/// merges the blocks' steps by level: any prefix that reaches an accuracy is
/// the union of the blocks' meshes at that accuracy.
SimplifiedMesh refineDelaunayInBlocks(const RefinementInput& input, const SimplifyOptions& options,
  const BlockDecomposition& blocks, const Monitor& monitor = silentMonitor());

} // namespace tetviz
