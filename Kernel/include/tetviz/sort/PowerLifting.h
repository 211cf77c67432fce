// TetViz kernel: lifting a tetrahedral complex to a convex surface in R^4,
// the preprocessing of power-diagram visibility sorting (thesis 3.3.4).
//
// Every vertex v gets a height h_v; the lifted tets form a convex surface
// when, for every internal face between tets s and t, the lifted vertex of t
// opposite the face lies strictly above the hyperplane of lifted s. Such a
// lifting exists iff the mesh is projective (a regular triangulation), and it
// is then a proof that the mesh is acyclic from every viewpoint.
//
// The lifting is stored as power weights w_v = |p_v|^2 - h_v (the weighted
// points of which the mesh is a regular triangulation); the plane of lifted
// tet s, z = a.x + b, becomes the power sphere of s: centre a/2, squared radius
// b + |a|^2/4 (the inverse of the thesis's transform Pi). Sorting by the power
// of the eye with respect to these spheres is then exact (VisibilitySort.h).
//
// How it is solved:
//  1. Delaunay fast path: when every internal face passes the strict local
//     Delaunay test (CGAL exact predicate), the paraboloid h = |p|^2 (w = 0)
//     is a lifting; no LP.
//  2. Start: the paraboloid, or the paraboloid plus a small concave function
//     of the point index (breaks cospherical ties the way a pulling
//     triangulation in index order does; the Kuhn split of a structured grid
//     in VTK's point order is one), whichever violates fewer face rows. For a
//     mesh split from a structured grid (LiftingOptions::grid) also the
//     index-space heights of the split and the smooth-basis heights of
//     LiftingBasis.h (a max-min LP with a few dozen unknowns), which leave
//     40 rows of Blunt Fin to repair where the paraboloid leaves 66k.
//  2a. Global LP (LiftingOptions::globalLP, off by default): every face row
//     at once in one Clp model, no relaxation first: max t s.t. every row
//     >= t, heights in a box around the paraboloid, given to Clp as its dual
//     (one row per height, one column per face row) and solved by the
//     barrier. t* > 0: its heights are the start (stats.startSource 4) of
//     the repair and of the exact check; t* = 0: its multipliers are Gordan
//     multipliers, confirmed exactly as in step 4 (NotProjective only then).
//     Measured on VTK's split of Blunt Fin (41K heights, 443K rows): 1.8e11
//     flops per Cholesky factorisation, about 25 s per barrier iteration on
//     this machine, ~40 iterations needed; the dual simplex was far from
//     done after 60 s: not within 10 s (docs/ARCHITECTURE.md). Small meshes
//     (a few thousand heights) are decided in about a second.
//  3. Local repair: relaxation for linear inequalities (Agmon, Motzkin and
//     Schoenberg, over-relaxed Gauss-Seidel sweeps over the violated rows),
//     one row per internal face "bend >= margin"; it ends in finitely many
//     projections when a lifting exists and is stopped when it stalls.
//  4. LP (Clp) when the relaxation stalls: constraint generation on the rows
//     still violated, an L1-minimal correction of the heights, rows added
//     when violated; a restricted LP that is infeasible proves the full one
//     infeasible once its Farkas ray checks numerically and then in exact
//     arithmetic (its support's rows rebuilt in rationals and multiplied out,
//     as the local proofs of 4a; else CGAL's exact LP on up to 300 of its
//     rows); a ray that fails the exact check leaves the mesh Unknown.
//  4a. Local proof (before the LP, and first after a few hundred sweeps):
//     patches of face rows around the rows still violated (the tets within
//     k = 1..4 face rings of a violated face) are tested alone, their heights
//     free. By Gordan's theorem a patch has no lifting iff non-negative
//     multipliers combine its (homogeneous) rows to zero; Clp finds them,
//     they are made exact on the support (CGAL's Exact_rational, rows rebuilt
//     from the mesh's coordinates) and checked by multiplying out. Such a
//     certificate proves the whole mesh NotProjective; a patch that lifts
//     proves nothing, so a projective mesh is never declared NotProjective.
//  5. Non-convex meshes: the thesis's extra constraint (no lifted vertex below
//     the plane of a tet with a boundary face) is generated lazily: the
//     regular triangulation (CGAL) of the weighted points is built, every
//     boundary tet that is not one of its cells yields its lowest vertex
//     relative to its plane (descent on the regular triangulation), added as
//     a row; steps 3-4 run again. When every boundary tet is a regular cell
//     (and every internal face is locally convex), every tet is, so the mesh
//     is a subcomplex of a regular triangulation: non-adjacent occlusions
//     through concavities sort exactly too. Skipped for convex meshes (exact
//     test of the boundary surface).
//  6. Certificate: every row of the final lifting is re-checked with CGAL's
//     exact power test (power_side_of_oriented_power_sphere_3) on the mesh's
//     own coordinates and the returned weights.
//
// Degenerate input: points at identical positions are merged (one height per
// position, so tets on both sides of a collapsed tet become adjacent);
// zero-volume tets (exact orientation 0) have no plane and take no part in the
// constraints: their faces to other tets are treated as boundary faces, and
// each of them takes the sphere of its non-degenerate neighbour across its
// largest face (they project to no area, so where they are drawn does not
// change an image). Faces shared by more than two tets are ignored (reported).
#pragma once

#include "tetviz/sort/LiftingBasis.h"
#include "tetviz/mesh/MeshView.h"

#include <string>
#include <vector>

namespace tetviz
{

enum class Projectivity
{
  Unknown = 0,   // not decided (limit hit, numerical trouble)
  Projective,    // a lifting exists (certified when LiftingResult::certified)
  NotProjective  // the LP is infeasible: no lifting exists
};
const char* projectivityName(Projectivity p);

struct LiftingOptions
{
  /// Try the strict local Delaunay test first (exact predicates).
  bool delaunayFastPath = true;
  /// Generate the boundary constraints of non-convex meshes (step 3).
  bool nonConvex = true;
  /// Minimum bend per internal face, relative to the paraboloid's: a row is
  /// (jump of the lifted gradient across the face) / (face size) >= margin in
  /// coordinates scaled to [-1,1] (the paraboloid gives O(1) on a
  /// well-shaped Delaunay face). Any positive value decides projectivity the
  /// same way; a larger one gives larger key gaps per frame.
  double margin = 3e-3;
  /// Rows whose value is at least this are accepted as they are (the exact
  /// certificate has the last word); only rows below it enter the LP.
  double acceptMargin = 1e-9;
  /// Also try starting from the paraboloid plus a small concave function of
  /// the point index (breaks cospherical ties like a pulling triangulation in
  /// index order, e.g. the Kuhn split of a structured grid); the start that
  /// violates fewer rows is used.
  bool indexPerturbation = true;
  /// Optional start: heights, one per input point, of a lifting that nearly
  /// works (e.g. structuredLiftingHeights() of the grid a mesh was split
  /// from: exact for an affine grid, a few faces off on a curvilinear one).
  /// The starts |p|^2 + beta * startHeights for beta over 13 decades, and
  /// the start heights alone, are tried besides the others, and the one
  /// leaving the fewest rows violated is kept. Empty: not used. Wrong size:
  /// tetviz::Error.
  std::vector<double> startHeights;
  /// Optional: the structured grid the mesh was split from (dims, split,
  /// grid index of every point; LiftingBasis.h). When valid, the index-space
  /// heights of the split (structuredLiftingHeights) are tried as a start like
  /// startHeights, and, when rows are still violated, the smooth-basis start
  /// (smoothBasisLiftingHeights: a max-min LP with a few dozen unknowns over
  /// smooth functions of the grid index and position), which lifts a smooth
  /// curvilinear grid but for a few rows that the local repair then fixes.
  /// Invalid dims: not used; a grid index that does not match the mesh:
  /// tetviz::Error.
  StructuredGridOrigin grid;
  /// Use the smooth-basis start when `grid` is valid.
  bool smoothBasisStart = true;
  BasisLiftingOptions basis;
  /// Relaxation: over-relaxation factor (0 < omega < 2) and sweeps at most
  /// (0: until it converges or stalls).
  double relaxOmega = 1.8;
  Id maxSweeps = 0;
  /// Stop the relaxation when the number of violated rows stops shrinking
  /// (checked at sweeps 8000, 16000, 32000, ...). Off: only maxSweeps and
  /// timeLimit stop it.
  bool stallDetection = true;
  /// Local proof of non-projectivity (step 4a): after patchAfterSweeps
  /// relaxation sweeps (and again when the relaxation stalls or is stopped),
  /// patches of face rows around the rows still violated are tested alone;
  /// one without a lifting, with an exact certificate, proves the mesh not
  /// projective. Seeds (the worst rows first), rings and rows per patch at
  /// most, and its share of timeLimit (at least patchSeconds, 0: no limit
  /// of its own).
  bool patchProof = true;
  Id patchAfterSweeps = 500;
  int patchMaxSeeds = 64;
  int patchMaxRing = 4;
  Id patchMaxRows = 2000;
  double patchSeconds = 2.0;
  /// The global LP's infeasibility ray (step 4) decides NotProjective only
  /// once confirmed in exact arithmetic like a patch's multipliers; a ray
  /// with more rows than this is not checked (the result stays Unknown).
  Id maxExactCertificateRows = 2000;
  /// The LP is tried after the relaxation only when at most this many rows
  /// are still violated (Clp needs about one pivot per row, and on the badly
  /// scaled rows of large meshes it is unreliable); else Unknown.
  Id maxLPRows = 60000;
  /// The whole LP at once (step 2a): every face row in one Clp model (its
  /// dual), before the relaxation, when the start leaves rows violated.
  /// 0 off; 1 barrier with crossover, 2 barrier without crossover (the
  /// crossover met dual infeasibilities of 1e15 on a stretched grid and did
  /// not finish), 3 dual simplex, 4 primal simplex, 5 Clp's choice. Clp's
  /// time limit is checked between its iterations only (a barrier iteration
  /// on 40K heights takes ~25 s); Monitor abort before and after Clp.
  int globalLP = 0;
  /// Half-width of the box around the paraboloid (scaled coordinates) in
  /// which the global LP maximises the margin (> 3).
  double globalLPBox = 10.0;
  /// Constraint-generation rounds (LP solves) at most.
  int maxRounds = 200;
  /// Non-convex meshes: rounds of boundary constraints at most.
  int maxBoundaryRounds = 50;
  /// Seconds for the whole lifting (0: no limit); Unknown when exceeded.
  double timeLimit = 0.0;
  /// Exact check of every constraint of the result.
  bool certify = true;
  /// Clp log level (0 quiet).
  int lpLogLevel = 0;
};

struct LiftingStats
{
  Id points = 0;             // input points
  Id mergedPoints = 0;       // points sharing the position of an earlier point
  Id tets = 0;
  Id degenerateTets = 0;     // zero volume (exact orientation 0), excluded
  Id internalFaces = 0;      // faces between two non-degenerate tets: one row each
  Id boundaryTets = 0;       // non-degenerate tets with a boundary face
  Id nonManifoldFaces = 0;   // faces with more than two non-degenerate tets (ignored)
  Id boundaryFaces = 0;      // faces of non-degenerate tets not shared with another
  bool convex = false;       // the boundary is one closed surface, convex at every edge (exact)
  Id paraboloidViolations = 0; // internal faces the paraboloid does not bend strictly (>= 0 Delaunay test fails or ties)
  Id delaunayTies = 0;       // of which cospherical (exact side-of-sphere 0)
  Id startViolations = 0;    // face rows below acceptMargin at the start of the LP
  double startPerturbation = 0; // factor of the index perturbation used (0: plain paraboloid)
  double startHeightsFactor = 0; // beta of the startHeights start used (0: not used)
  Id startHeightsViolations = -1; // rows below acceptMargin for the best startHeights start (-1: none given)
  Id gridHeightsViolations = -1;  // the same for the index-space heights of LiftingOptions::grid (-1: not tried)
  Id basisViolations = -1;   // the same for the smooth-basis heights (-1: not tried)
  int startSource = 0;       // the start used: 0 paraboloid (perturbed or not), 1 startHeights, 2 grid index heights, 3 smooth basis
  BasisLiftingInfo basis;    // the smooth-basis start, when tried
  double secondsBasis = 0;   // of which the smooth-basis start
  Id lpRows = 0;             // face rows in the final LP
  Id lpBoundaryRows = 0;     // boundary (non-convex) rows in the final LP
  Id lpColumns = 0;
  Id lpIterations = 0;       // simplex iterations, all rounds
  Id relaxSweeps = 0;        // relaxation sweeps (local repair)
  Id relaxProjections = 0;   // row projections done by the relaxation
  double farkasResidual = -1; // infeasible LP: relative residual of its checked Farkas ray
  bool farkasExact = false;   // ... and the ray confirmed exactly (the certificate fields then hold it)
  int patchSeeds = 0;        // step 4a: seeds tried
  int patchLPs = 0;          // patch LPs solved
  int patchLiftable = 0;     // of which lifted (numerically)
  int patchExactFailures = 0;// Clp found multipliers the exact check rejected
  int patchRing = 0;         // the proof: face rings of its patch
  Id patchTets = 0;          // the proof: tets and face rows of its patch
  Id patchRows = 0;
  Id certificateRows = 0;    // the proof: face rows with a positive exact multiplier
  double secondsPatch = 0;
  int rounds = 0;            // LP solves
  int boundaryRounds = 0;    // regular-triangulation checks
  Id correctedPoints = 0;    // points whose height differs from the paraboloid
  Id certifiedRows = 0;      // rows checked exactly
  Id certificateFailures = 0;// rows failing the exact check (0 for a proof)
  Id boundaryTetsNotRegular = 0; // boundary tets that are not cells of the regular triangulation at the end
  double secondsSetup = 0;   // merge, orientation, adjacency, rows
  double secondsDelaunayTest = 0;
  double secondsRelax = 0;
  double secondsLP = 0;
  int globalLPStatus = -1;   // step 2a: -1 not tried, 0 lifting, 1 no lifting (multipliers), 2 undecided
  int globalLPClpStatus = -1;
  Id globalLPIterations = 0;
  Id globalLPViolations = -1;// face rows below acceptMargin for its heights
  double globalLPMargin = 0; // its optimum t*
  double secondsGlobalLP = 0;
  double secondsCheck = 0;   // row evaluation between rounds
  double secondsBoundary = 0;// regular triangulations and boundary searches
  double secondsCertify = 0;
  double secondsTotal = 0;
};

struct LiftingResult
{
  /// Whether a lifting of the internal faces exists (the local problem): the
  /// order of every pair of face-adjacent tets is then exact from every viewpoint.
  Projectivity projectivity = Projectivity::Unknown;
  /// Non-convex meshes: whether the mesh is a subcomplex of a regular
  /// triangulation of its points with these weights (every occlusion, also
  /// through empty space, sorts exactly). Projective for a convex mesh whose
  /// local problem is; Unknown when not attempted.
  Projectivity global = Projectivity::Unknown;
  /// The fast path was taken: strictly Delaunay, weights all zero.
  bool delaunay = false;
  /// Every constraint of the result passed the exact check.
  bool certified = false;
  /// Per input point: the power weight (w = |p|^2 - h). Empty when no lifting.
  std::vector<double> weights;
  /// Per tet: power sphere (cx, cy, cz, squared radius), in the mesh's
  /// coordinates. Filled whenever weights are (also for an Unknown result,
  /// as the best effort); empty otherwise.
  std::vector<double> spheres;
  /// Per tet: 1 when degenerate (zero volume) and excluded.
  std::vector<unsigned char> degenerate;
  /// NotProjective by a local proof (step 4a): the internal faces of the
  /// exact certificate, as (tet, local face) pairs, and their multipliers
  /// (exact rationals rounded to double) on the rows "lifted opposite vertex
  /// of the neighbour above the plane of the tet", scaled as the lifted
  /// orientation determinant (|D| for the vertex, -sign(D) D_k for vertex k
  /// of the tet); the combination vanishes exactly. Empty otherwise.
  std::vector<Id> certificateFaces;
  std::vector<double> certificateMultipliers;
  LiftingStats stats;
  std::string message; // one line: what was decided and how
};

/// Computes a lifting (see the top of this file). Throws tetviz::Error on bad
/// input (indices out of range, non-finite coordinates) and tetviz::Aborted.
LiftingResult computeLifting(const MeshView& mesh, const LiftingOptions& options = {},
  const Monitor& m = silentMonitor());

/// Power spheres (4 doubles per tet: cx, cy, cz, r^2) of the weighted points:
/// sphere of tet t is the orthosphere of its four weighted vertices (w = 0:
/// the circumsphere). Degenerate tets get the sphere of a neighbour (see the
/// top of this file). `weights` has one value per point.
std::vector<double> powerSpheres(const MeshView& mesh, const std::vector<double>& weights,
  const Monitor& m = silentMonitor());

/// Exact check of a lifting: number of internal faces (between non-degenerate
/// tets, after merging identical positions) whose lifted dihedral angle is not
/// strictly convex for these weights (0: the weights prove projectivity).
/// `faces` receives the number of faces checked.
Id countLiftingFailures(const MeshView& mesh, const std::vector<double>& weights, Id* faces = nullptr,
  const Monitor& m = silentMonitor());

} // namespace tetviz
