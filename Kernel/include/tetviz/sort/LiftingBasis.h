// TetViz kernel: a start for the lifting of a tet mesh split from a
// curvilinear structured grid (thesis 3.3.4, the lifted complex and its power
// diagram; 3.3.3 for the sort it serves).
//
// The lifting LP has one unknown height per vertex and one row per internal
// face; on a large curvilinear grid (NASA Blunt Fin: 442,722 rows) neither
// the paraboloid nor the index-space heights of the split
// (structuredLiftingHeights) come close, and a local repair from them does
// not converge. Here the heights are restricted to a small space of smooth
// functions of the grid index and of the position,
//     h = sum_j alpha_j b_j,
//   b: the index-space heights of the split; the monomials of degree 1..3 of
//      the normalised grid index (i, j, k); the monomials of degree 2..3 of
//      the normalised coordinates (x, y, z),
// and alpha (one unknown per function, 36 in all whatever the mesh size) is
// chosen to maximise the smallest normalised bend over all internal faces:
//     max t  s.t.  r_i . alpha / |r_i| >= t,
// where r_ij = bend of b_j across face i (the height of the lifted vertex
// opposite the face above the plane of the lifted tet, a linear function of
// the heights). An alpha with t > 0 lifts every row kept; computeLifting then
// repairs the few rows left out (near-flat tets) and certifies the result
// exactly.
//
// The rows are those of computeLifting: points at identical positions
// merged (one height per position), zero-volume tets left out (their
// neighbours become adjacent). Rows at near-flat tets, and rows through a
// merged point whose copies have different grid indices (a collapsed grid
// line; the seam of an O-grid, whose Kuhn split is not projective anyway,
// see the tests) are left out of the LP.
//
// Solving it robustly: the bend matrix is rank deficient (some functions
// bend alike on a given grid) and the optimum is tiny in the raw frame, on
// which Clp's dual simplex stops at false optima. So the columns are first
// whitened (eigen-decomposition of the 36x36 Gram matrix of the
// row-normalised bends, directions of rank deficiency dropped, the rest made
// isotropic), the rows normalised again in that frame, and the max-min LP is
// solved in its dual form (min ||U_W^T mu||_1 over the simplex, 37 rows)
// with Clp's primal simplex by column generation: a uniform sample of rows
// first, then the most violated rows of the full set, until none is violated.
#pragma once

#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/MeshView.h"

#include <array>
#include <string>
#include <vector>

namespace tetviz
{

/// Where the points of a tet mesh sit in the structured grid it was split
/// from (e.g. by tvTetrahedralize).
struct StructuredGridOrigin
{
  /// Point dimensions (ni, nj, nk) of the grid; all >= 2 for a valid origin.
  std::array<Id, 3> dims{ 0, 0, 0 };
  HexSplit split = HexSplit::Six;
  /// (i, j, k) of every mesh point, 3 per point. Empty: mesh point p is grid
  /// point p in VTK's structured order (p = i + ni*(j + nj*k)), and the mesh
  /// has ni*nj*nk points.
  std::vector<int> gridIndex;

  /// dims all >= 2.
  bool valid() const { return this->dims[0] >= 2 && this->dims[1] >= 2 && this->dims[2] >= 2; }
};

struct BasisLiftingOptions
{
  /// Rows of the first LP (a uniform sample of the internal faces).
  Id initialRows = 2000;
  /// Most violated rows added per round.
  Id rowsPerRound = 1000;
  /// LP rounds at most.
  int maxRounds = 200;
  /// Seconds at most for the LP rounds (0: no limit); the best alpha so far is returned.
  double timeLimit = 0.0;
  /// Rows of tets flatter than this (|det| / (longest edge)^3) are left out:
  /// no smooth function bends both sides of a nearly flat tet.
  double flatness = 1e-9;
};

struct BasisLiftingInfo
{
  int functions = 0;     // basis functions
  int rank = 0;          // independent directions of their bends (columns of the LP)
  Id rows = 0;           // internal faces (non-manifold faces excluded)
  Id skippedRows = 0;    // left out: near-flat tets, or no function bends them
  Id lpRows = 0;         // rows in the last LP
  int rounds = 0;        // LP solves
  Id lpIterations = 0;   // simplex iterations, all rounds
  double minBend = 0;    // smallest normalised bend over the rows kept (> 0: all lifted)
  Id nonPositiveRows = 0; // rows kept whose bend is <= 0 for the heights returned
  double secondsSetup = 0; // rows, basis, whitening
  double secondsLP = 0;
  double seconds = 0;
  std::string message;
};

/// Heights (one per mesh point, up to a positive factor) of the best lifting
/// in the span of the smooth basis (see the top of this file). Empty (and
/// info->message says why) when the mesh has no internal face, the bends
/// have rank 0, or no combination of the functions bends every row kept
/// (the LP optimum is t = 0 at alpha = 0). When the LP stops early (time or
/// rounds), the best heights so far are returned and
/// info->nonPositiveRows may be > 0. Throws tetviz::Error when the origin is invalid or does not
/// match the mesh (gridIndex size or values, point count), tetviz::Aborted.
std::vector<double> smoothBasisLiftingHeights(const MeshView& mesh, const StructuredGridOrigin& grid,
  const BasisLiftingOptions& options = {}, BasisLiftingInfo* info = nullptr, const Monitor& m = silentMonitor());

/// The grid index of every point as (i, j, k), 3 per point, of a mesh whose
/// points are the grid's in VTK's structured order.
std::vector<int> structuredGridIndex(const std::array<Id, 3>& dims);

} // namespace tetviz
