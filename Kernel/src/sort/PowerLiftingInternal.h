// Private to Kernel/src/sort (not installed): the declarations shared by the
// files of the lifting (thesis 3.3.4, PowerLifting.h):
//   PowerLifting.cpp             the driver computeLifting
//   PowerLiftingSetup.cpp        input check, scaling, merged positions, adjacency, face rows; spheres from heights
//   PowerLiftingStart.cpp        the start heights (paraboloid, index-perturbed paraboloid, startHeights,
//                                grid index heights, the smooth-basis heights of LiftingBasis.h)
//   PowerLiftingRelax.cpp        local repair by relaxation; the scan of violated rows
//   PowerLiftingLP.cpp           the LP (Clp): constraint generation, checked Farkas ray
//   PowerLiftingGlobal.cpp       the whole LP at once (Clp, its dual; LiftingOptions::globalLP)
//   PowerLiftingPatch.cpp        local proofs of non-projectivity: patches around violated rows,
//                                Gordan multipliers by Clp, made exact (CGAL's Exact_rational)
//   PowerLiftingBoundary.cpp     convexity of the domain; non-convex meshes: boundary rows from the
//                                regular triangulation (CGAL)
//   PowerLiftingCertificate.cpp  the exact tests: strict local Delaunay test, certificate (CGAL's exact power test)
//
// Notation: coordinates are scaled to x' = (x - o) / s in [-1,1]^3;
// heights there are h' = |x'|^2 + d (d: the correction of the
// paraboloid), and the power weights in the mesh's own coordinates are
// w = -s^2 d (the paraboloid of the original coordinates differs from
// s^2 |x'|^2 by an affine function, which changes no plane comparison).
//
// A face row, for internal face f of s with opposite vertex e of t: with
// lambda the barycentric coordinates of e in s,
//     g = h_e - sum_k lambda_k h_k      (height of lifted e above plane of s)
// and the row is g / (dist(e, plane f) * L_f) >= margin, i.e. the jump of the
// lifted gradient across f divided by the face's RMS edge length L_f. The
// row is the same (up to a positive factor) seen from t.
#pragma once

#include "tetviz/sort/PowerLifting.h"

#include "tetviz/mesh/Geometry.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace tetviz
{
namespace lifting
{

// ------------------------------------------------------------------ preparation

/// Everything derived from the mesh once: scaling, merged positions,
/// degenerate tets, adjacency of the non-degenerate tets, face rows.
struct Prepared
{
  Vec3 origin{ 0, 0, 0 };
  double scale = 1.0;
  Id nPoints = 0;
  Id nTets = 0;
  std::vector<double> xs;        // scaled coordinates, 3 per point
  std::vector<Id> rep;           // point -> representative point (same position)
  std::vector<int> var;          // point -> variable (per representative), -1 unused
  std::vector<Id> varPoint;      // variable -> representative point
  std::vector<unsigned char> degenerate; // per tet
  std::vector<int> orient;       // per tet: exact orientation sign
  std::vector<Id> nbr;           // 4 per tet: neighbour tet (original ids) in the merged non-degenerate mesh, -1 boundary, -2 ignored
  std::vector<unsigned char> boundaryTet; // per tet: non-degenerate with a face not shared with a non-degenerate tet
  Id nonManifold = 0;
  Id merged = 0;

  struct Row
  {
    int v[5];      // variables: the vertex (e / u) first, then the 4 of the tet
    double c[5];
    double par;    // the row's value for the paraboloid |x'|^2 (computed locally)
    /// The squared length of the coefficient vector.
    double norm2() const
    {
      double q = 0;
      for (int k = 0; k < 5; ++k)
        q += c[k] * c[k];
      return q;
    }
    /// The row's distinct variables (a vertex may stand twice when merged
    /// points meet) with their coefficients summed: vs, cs; returns how many.
    int merged(int vs[5], double cs[5]) const
    {
      int k = 0;
      for (int j = 0; j < 5; ++j)
      {
        int found = -1;
        for (int q = 0; q < k; ++q)
          if (vs[q] == v[j])
            found = q;
        if (found >= 0)
          cs[found] += c[j];
        else
        {
          vs[k] = v[j];
          cs[k] = c[j];
          ++k;
        }
      }
      return k;
    }
  };
  std::vector<Row> faceRows;
  std::vector<std::pair<Id, int>> faceOf; // row -> (tet s, local face f); e is the opposite vertex in nbr tet

  Vec3 x(Id p) const { return { xs[3 * p], xs[3 * p + 1], xs[3 * p + 2] }; }
  int numberOfVariables() const { return static_cast<int>(varPoint.size()); }
};

/// Barycentric coordinates of q in the tet (a,b,c,d) (double); false when degenerate in double.
inline bool barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& q, double lambda[4])
{
  const double det = barycentricCoordinates(a, b, c, d, q, lambda);
  return det != 0.0 && std::isfinite(det);
}

/// A constraint row "lifted q above the plane of lifted tet (v0..v3)", divided by `norm`.
inline bool makeRow(const Prepared& P, const int vars[4], const Id pts[4], int qVar, Id qPt, double norm,
  Prepared::Row& row)
{
  double lambda[4];
  if (!barycentric(P.x(pts[0]), P.x(pts[1]), P.x(pts[2]), P.x(pts[3]), P.x(qPt), lambda))
  {
    return false;
  }
  row.v[0] = qVar;
  row.c[0] = 1.0 / norm;
  // Paraboloid value: the row annihilates affine functions, so it is
  // evaluated on |x - x_q|^2, small numbers with no cancellation.
  const Vec3 q = P.x(qPt);
  row.par = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    row.v[k + 1] = vars[k];
    row.c[k + 1] = -lambda[k] / norm;
    const Vec3 r = sub(P.x(pts[k]), q);
    row.par += row.c[k + 1] * dot(r, r);
  }
  return std::isfinite(row.par);
}

/// The row's value for heights |x'|^2 + d (d: correction of the paraboloid per variable).
inline double rowValue(const Prepared::Row& r, const std::vector<double>& d)
{
  return r.par + r.c[0] * d[r.v[0]] + r.c[1] * d[r.v[1]] + r.c[2] * d[r.v[2]] + r.c[3] * d[r.v[3]] +
    r.c[4] * d[r.v[4]];
}

// PowerLiftingSetup.cpp

/// Indices in range, float or double coordinates, all finite; else tetviz::Error.
void checkInput(const MeshView& mesh);
/// Fills P from the mesh; the face rows only when `buildRows`.
void prepare(const MeshView& mesh, Prepared& P, bool buildRows, const Monitor& m);
/// Spheres from scaled heights h' per point (via P.var or per point).
std::vector<double> spheresFromHeights(const MeshView& mesh, const Prepared& P, const std::vector<double>& hPoint);

// PowerLiftingRelax.cpp

/// Rows (indices, increasing) whose value is below `threshold` and that are
/// not flagged in `inLP`. Parallel over fixed chunks, concatenated in order.
std::vector<Id> violatedRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& d, double threshold,
  const std::vector<unsigned char>* inLP);

struct RelaxResult
{
  bool converged = false;
  bool stalled = false;
  Id sweeps = 0;
  Id projections = 0;
  Id remaining = 0;
  double seconds = 0;
  double scanSeconds = 0;
};

/// Local repair by relaxation for linear inequalities (Agmon, Motzkin and
/// Schoenberg; over-relaxed Gauss-Seidel sweeps over the violated rows): each
/// row below `accept` is projected towards value = target (step times
/// omega), then every row is re-checked. For a feasible system it ends after
/// finitely many projections (target > accept leaves room); it is stopped
/// when the number of violated rows stops shrinking (compared at sweeps
/// 2^k * 1000), at maxSweeps or at the deadline.
RelaxResult relaxSweeps(const std::vector<Prepared::Row>& rows, std::vector<double>& d, double target, double accept,
  double omega, double deadline, Id maxSweeps, bool stallDetection, const Timer& clock, const Monitor& m);

// PowerLiftingLP.cpp

struct CGResult
{
  int status = 2;           // 0 solved, 1 infeasible (Farkas ray checked), 2 stopped
  std::vector<double> d;    // base + correction
  Id rows = 0;
  Id iterations = 0;
  int rounds = 0;
  double seconds = 0;
  double farkasResidual = -1; // relative residual of the infeasibility ray (-1: none)
  std::vector<Id> rayRows;      // status 1: the rows of the LP (indices into allRows) ...
  std::vector<double> rayUnit;  // ... and the ray's multipliers on them, each row scaled to unit length
  std::string why;
};

/// Finds d = base + correction with every row >= accept, by constraint
/// generation on an L1-minimal-correction LP (Clp); see the file.
CGResult constraintGeneration(const std::vector<Prepared::Row>& allRows, const std::vector<double>& base, double margin,
  double accept, int maxRounds, double deadline, const Timer& clock, int logLevel, const Monitor& m);

// PowerLiftingGlobal.cpp

struct GlobalLPResult
{
  int status = 2;          // 0 a lifting (t* > 0), 1 none (t* <= 0, multipliers in y), 2 undecided
  int clpStatus = -1;
  std::vector<double> d;   // corrections of the paraboloid from the duals (status 0, 1)
  Id violated = -1;        // face rows below 0 for d
  std::vector<double> y;   // multipliers on the face rows (as normalised in Prepared)
  double objective = 0;    // t*
  double margin = 0;
  double pqSum = 0;        // the box multipliers (0 for a Gordan certificate)
  Id iterations = 0;
  double setupSeconds = 0;
  double seconds = 0;
  std::string why;
};

/// The whole LP of the face rows at once (max margin in a box of half-width
/// `box` around the paraboloid), solved as its dual by Clp; method 1 barrier
/// with crossover, 2 barrier without, 3 dual simplex, 4 primal simplex,
/// else Clp's choice. See the file.
GlobalLPResult globalLP(const Prepared& P, int method, double box, double deadline, const Timer& clock, int logLevel,
  const Monitor& m);

// PowerLiftingPatch.cpp

struct PatchOptions
{
  int maxSeeds = 64;   // violated rows tried as seeds (the worst first)
  int maxRing = 4;     // face rings around a seed, 1..maxRing
  Id maxRows = 2000;   // rows of a patch at most
  Id maxExactRows = 60;  // rows of a patch solved exactly (CGAL's QP solver) when Clp's support does not check
  double timeLimit = 0; // seconds (0: none)
};

struct PatchResult
{
  bool proved = false;        // an exact certificate was found
  int seeds = 0;              // seeds tried
  int patches = 0;            // patch LPs solved
  int liftable = 0;           // of which with a lifting (Clp: no multipliers)
  int numeric = 0;            // of which Clp found multipliers
  int exactFailures = 0;      // of which the exact check rejected them
  Id iterations = 0;          // simplex iterations
  int ring = 0;               // the proof: rings of its patch
  Id patchTets = 0, patchRows = 0;
  std::vector<Id> certificate;       // the proof: face rows with a positive multiplier
  std::vector<double> multipliers;   // their exact multipliers (rounded), on the exact rows
  double seconds = 0;
  std::string why;
};

/// Confirms an infeasibility ray of the face rows `rows` (multipliers on the
/// rows scaled to unit length, from Clp) exactly, as a patch's multipliers
/// are: its support (at most maxRows rows) made exact, or else solved exactly
/// by CGAL on the support, then on all of `rows`, each when it has at most
/// maxExactRows rows. True: `certificate` (face
/// rows) and `multipliers` (exact, rounded) prove the mesh not projective.
/// False: `why` says what failed.
bool confirmFarkas(const MeshView& mesh, const Prepared& P, const std::vector<Id>& rows,
  const std::vector<double>& unitMultipliers, Id maxRows, Id maxExactRows, std::vector<Id>& certificate,
  std::vector<double>& multipliers, std::string& why);

/// Looks for a patch of face rows around the rows violated by d that admits
/// no lifting, with an exact certificate (see the file).
PatchResult patchProof(const MeshView& mesh, const Prepared& P, const std::vector<double>& d, double accept,
  const PatchOptions& opt, double deadline, const Timer& clock, const Monitor& m);

// PowerLiftingStart.cpp

/// The start of the repair: the paraboloid, the index-perturbed paraboloid,
/// the given start heights, the grid's index heights and the smooth-basis
/// heights (as the options allow), whichever leaves the fewest face rows
/// below opt.acceptMargin; its corrections go to dVar (on entry: zeros, one
/// per variable), the choice and the counts to S (startViolations,
/// startSource, ...; secondsCheck, secondsBasis). `total` is the clock of the
/// whole lifting, `deadline` its limit in seconds on it (0: none).
void chooseStart(const MeshView& mesh, const Prepared& P, const LiftingOptions& opt, double deadline,
  const Timer& total, std::vector<double>& dVar, LiftingStats& S, const Monitor& m);

// PowerLiftingBoundary.cpp

/// Exact: the boundary of the non-degenerate tets (merged positions) is one
/// connected edge-manifold surface, convex (or flat) at every edge.
bool boundaryIsConvex(const MeshView& mesh, const Prepared& P, Id* boundaryFaceCount = nullptr);

struct BoundaryRow
{
  Id tet;
  int var; // the vertex below the tet's plane
};

/// A row "lifted u above the plane of lifted tet t", normalised by the tet's
/// mean squared edge length.
bool boundaryRow(const MeshView& mesh, const Prepared& P, Id t, int u, Prepared::Row& row);

/// Builds the regular triangulation of the weighted points and appends a row
/// (tet, lowest vertex) below `threshold` for every boundary tet that is not
/// one of its cells; returns the number of those tets (see the file).
Id boundaryCheck(const MeshView& mesh, const Prepared& P, const std::vector<double>& dVar, double threshold,
  std::vector<BoundaryRow>& newRows, const Monitor& m);

// PowerLiftingCertificate.cpp

/// Strict local Delaunay test of every internal face (exact, on the
/// representative positions): fills S.paraboloidViolations, S.delaunayTies
/// and S.secondsDelaunayTest.
void delaunayTest(const MeshView& mesh, const Prepared& P, LiftingStats& S, const Monitor& m);

/// Exact: is lifted q strictly above the plane of lifted tet (p0..p3)?
/// (the tet is reordered positively first). orient = exact orientation of p0..p3.
bool liftedAbove(const MeshView& mesh, const Id p[4], int orient, Id q, const std::vector<double>& wPoint);

/// Face rows failing the exact check for the weights wPoint (one per point).
Id certifyFaceRows(const MeshView& mesh, const Prepared& P, const std::vector<double>& wPoint);

} // namespace lifting
} // namespace tetviz
