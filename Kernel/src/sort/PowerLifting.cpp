// Lifting a tetrahedral complex (thesis 3.3.4): Delaunay fast path, local
// repair by relaxation, LP (Clp) by constraint generation when it stalls,
// lazy boundary constraints for non-convex meshes, exact certificate. See
// PowerLifting.h for the method.
//
// Measured (2-core machine shared with other jobs, see the issue note):
// Kuhn 6-tet grids are solved by the start perturbation alone (0 rows to
// repair); Kuhn 5-tet grids in a few sweeps; Blunt Fin split 6 per hex
// (224,874 tets, 442,799 face rows, 189,009 not strictly Delaunay of which
// 170,843 cospherical) by ~91,000 relaxation sweeps, certified exactly.
// The plain LP (min sum of heights, or an L1 correction of the paraboloid
// over all violated rows) was tried with Clp first: it needs ~n simplex
// pivots and, on these badly scaled rows (cells 1e-4 to 1 in size), dual
// simplex claimed false infeasibilities; hence the relaxation first.
// Given the grid it was split from (LiftingOptions::grid), Blunt Fin starts
// from the smooth-basis heights (LiftingBasis.h) instead: 40 rows to repair,
// ~50 sweeps, about 1.5 s in all.
//
// This file is the driver, computeLifting; the steps are in the other
// PowerLifting*.cpp files (listed in PowerLiftingInternal.h, with the
// notation of the scaled heights and of the face rows).
#include "PowerLiftingInternal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_set>

namespace tetviz
{

const char* projectivityName(Projectivity p)
{
  switch (p)
  {
    case Projectivity::Projective:
      return "projective";
    case Projectivity::NotProjective:
      return "not projective";
    default:
      return "unknown";
  }
}

LiftingResult computeLifting(const MeshView& mesh, const LiftingOptions& opt, const Monitor& m)
{
  Timer total;
  using namespace lifting;
  checkInput(mesh);
  if (!opt.startHeights.empty())
  {
    if (static_cast<Id>(opt.startHeights.size()) != mesh.numberOfPoints())
    {
      throw Error("lifting: " + std::to_string(opt.startHeights.size()) + " start heights for " +
        std::to_string(mesh.numberOfPoints()) + " points");
    }
    for (const double h : opt.startHeights)
      if (!std::isfinite(h))
        throw Error("lifting: a start height is not finite");
  }
  if (opt.grid.valid())
  {
    const Id nGrid = opt.grid.dims[0] * opt.grid.dims[1] * opt.grid.dims[2];
    if (opt.grid.gridIndex.empty() ? mesh.numberOfPoints() != nGrid
                                   : static_cast<Id>(opt.grid.gridIndex.size()) != 3 * mesh.numberOfPoints())
    {
      throw Error("lifting: the grid origin does not match the mesh (" + std::to_string(mesh.numberOfPoints()) +
        " points, " + std::to_string(opt.grid.gridIndex.size()) + " grid index values, grid of " +
        std::to_string(nGrid) + " points)");
    }
    for (size_t i = 0; i < opt.grid.gridIndex.size(); ++i)
      if (opt.grid.gridIndex[i] < 0 || opt.grid.gridIndex[i] >= opt.grid.dims[i % 3])
        throw Error("lifting: grid index of point " + std::to_string(i / 3) + " out of range");
  }
  LiftingResult R;
  LiftingStats& S = R.stats;
  S.points = mesh.numberOfPoints();
  S.tets = mesh.numberOfTets();
  if (S.tets == 0)
  {
    R.projectivity = Projectivity::Projective;
    R.global = Projectivity::Projective;
    R.certified = true;
    R.delaunay = true;
    R.weights.assign(static_cast<size_t>(S.points), 0.0);
    R.message = "empty mesh";
    return R;
  }

  Prepared P;
  {
    Timer t;
    m.report(0.0, "lifting: setup");
    prepare(mesh, P, true, m);
    S.secondsSetup = t.seconds();
  }
  R.degenerate = P.degenerate;
  S.mergedPoints = P.merged;
  S.degenerateTets = std::count(P.degenerate.begin(), P.degenerate.end(), 1);
  S.internalFaces = static_cast<Id>(P.faceRows.size());
  S.boundaryTets = std::count(P.boundaryTet.begin(), P.boundaryTet.end(), 1);
  S.nonManifoldFaces = P.nonManifold;
  const int nv = P.numberOfVariables();
  S.lpColumns = 2 * nv;
  m.checkAbort();

  // Delaunay test of every internal face (exact), on representative positions.
  delaunayTest(mesh, P, S, m);

  // ---- convexity of the domain: every boundary edge convex (or flat) and
  // the boundary one connected surface. Then local convexity is global.
  {
    Timer t;
    S.convex = boundaryIsConvex(mesh, P, &S.boundaryFaces);
    S.secondsSetup += t.seconds();
  }
  const bool convexCheckNeeded = opt.nonConvex && !S.convex;
  const double deadline = opt.timeLimit > 0 ? opt.timeLimit : 0.0;

  std::vector<double> dVar(static_cast<size_t>(nv), 0.0);
  auto finish = [&](const std::vector<double>& d) {
    R.weights.assign(static_cast<size_t>(S.points), 0.0);
    std::vector<double> hPoint(static_cast<size_t>(S.points), 0.0);
    const double s2 = P.scale * P.scale;
    for (Id i = 0; i < S.points; ++i)
    {
      const Vec3 x = P.x(i);
      const int j = P.var[i];
      const double dj = j >= 0 ? d[j] : 0.0;
      R.weights[i] = dj != 0.0 ? -s2 * dj : 0.0;
      hPoint[i] = dot(x, x) + dj;
    }
    S.correctedPoints = 0;
    for (int j = 0; j < nv; ++j)
      S.correctedPoints += d[j] != 0.0 ? 1 : 0;
    R.spheres = spheresFromHeights(mesh, P, hPoint);
  };

  // ---- fast path
  if (opt.delaunayFastPath && S.paraboloidViolations == 0)
  {
    bool ok = true;
    if (convexCheckNeeded)
    {
      Timer t;
      std::vector<BoundaryRow> rows;
      S.boundaryTetsNotRegular = boundaryCheck(mesh, P, dVar, 0.0, rows, m);
      S.boundaryRounds = 1;
      S.secondsBoundary = t.seconds();
      ok = S.boundaryTetsNotRegular == 0;
    }
    if (ok)
    {
      R.delaunay = true;
      R.projectivity = Projectivity::Projective;
      R.global = S.convex || convexCheckNeeded ? Projectivity::Projective : Projectivity::Unknown;
      finish(dVar);
      S.certifiedRows = S.internalFaces;
      R.certified = true; // the exact Delaunay test is the certificate
      S.secondsTotal = total.seconds();
      R.message = "Delaunay: every internal face passes the strict local Delaunay test; paraboloid lifting, no LP";
      if (!S.convex)
        R.message += convexCheckNeeded ? "; non-convex, every boundary tet is a Delaunay cell" : "; non-convex (not checked)";
      m.report(1.0, "lifting");
      return R;
    }
  }

  const double eps = opt.margin > 0 ? opt.margin : 3e-3;
  const double accept = opt.acceptMargin;
  std::vector<Prepared::Row> rows = P.faceRows; // face rows, then boundary rows
  std::vector<Id> rowTet;                         // tet of each boundary row
  const Id nFace = static_cast<Id>(rows.size());

  // ---- start: the paraboloid, the index-perturbed paraboloid, the start
  // heights, the grid's index heights or the smooth-basis heights, whichever
  // leaves the fewest face rows below `accept`.
  chooseStart(mesh, P, opt, deadline, total, dVar, S, m);

  // An exact certificate of non-projectivity: its rows as (tet, local face)
  // pairs and their multipliers.
  auto setCertificate = [&](const std::vector<Id>& cert, const std::vector<double>& mult) {
    S.certificateRows = static_cast<Id>(cert.size());
    R.certificateFaces.clear();
    for (const Id i : cert)
    {
      R.certificateFaces.push_back(P.faceOf[i].first);
      R.certificateFaces.push_back(P.faceOf[i].second);
    }
    R.certificateMultipliers = mult;
  };
  bool decided = false; // by the global LP's exact certificate
  std::string why0;
  if (opt.globalLP > 0 && S.startViolations > 0)
  {
    m.report(0.08, "lifting: global LP");
    const GlobalLPResult g = globalLP(P, opt.globalLP, opt.globalLPBox, deadline, total, opt.lpLogLevel, m);
    S.globalLPStatus = g.status;
    S.globalLPClpStatus = g.clpStatus;
    S.globalLPIterations = g.iterations;
    S.globalLPMargin = g.objective;
    S.secondsGlobalLP = g.seconds;
    if (!g.d.empty())
      S.globalLPViolations = static_cast<Id>(violatedRows(rows, g.d, accept, nullptr).size());
    m.message(LogLevel::Info, "global LP: status " + std::to_string(g.status) + ", Clp " + std::to_string(g.clpStatus) +
      ", t* " + std::to_string(g.objective) + ", " + std::to_string(g.iterations) + " iterations, " +
      std::to_string(g.seconds) + " s (setup " + std::to_string(g.setupSeconds) + "), " +
      std::to_string(S.globalLPViolations) + " rows violated, box multipliers " + std::to_string(g.pqSum) + " " + g.why);
    if (g.status == 0 && S.globalLPViolations >= 0 && S.globalLPViolations < S.startViolations)
    {
      dVar = g.d;
      S.startSource = 4;
      S.startViolations = S.globalLPViolations;
    }
    else if (g.status == 1)
    {
      std::vector<Id> all(static_cast<size_t>(nFace));
      std::vector<double> unit(static_cast<size_t>(nFace));
      for (Id i = 0; i < nFace; ++i)
      {
        all[i] = i;
        unit[i] = std::max(0.0, g.y[i]) * std::sqrt(rows[i].norm2());
      }
      std::vector<Id> cert;
      std::vector<double> mult;
      std::string fail;
      S.farkasExact = confirmFarkas(mesh, P, all, unit, opt.maxExactCertificateRows, 300, cert, mult, fail);
      m.message(LogLevel::Info, std::string("global LP multipliers: ") + (S.farkasExact ? "exact" : fail));
      if (S.farkasExact)
      {
        setCertificate(cert, mult);
        decided = true;
        why0 = "not projective: the global LP (every face row) has margin " + std::to_string(g.objective) +
          " <= 0; exact certificate: " + std::to_string(cert.size()) +
          " rows combine to zero with positive multipliers";
      }
      else
        why0 = "global LP margin " + std::to_string(g.objective) + " <= 0 but " + fail;
    }
  }

  Projectivity local = Projectivity::Unknown, global = Projectivity::Unknown;
  std::vector<double> dLocal;
  bool haveLocal = false;
  bool boundaryPhase = false;
  std::string why;
  std::unordered_set<std::uint64_t> boundaryIn;
  // Step 4a, the local proof of non-projectivity around the rows violated by dVar.
  auto tryPatch = [&]() {
    PatchOptions po;
    po.maxSeeds = opt.patchMaxSeeds;
    po.maxRing = opt.patchMaxRing;
    po.maxRows = opt.patchMaxRows;
    po.timeLimit = opt.patchSeconds;
    m.report(0.5, "lifting: local proof");
    const PatchResult pr = patchProof(mesh, P, dVar, accept, po, deadline, total, m);
    S.patchSeeds += pr.seeds;
    S.patchLPs += pr.patches;
    S.patchLiftable += pr.liftable;
    S.patchExactFailures += pr.exactFailures;
    S.lpIterations += pr.iterations;
    S.secondsPatch += pr.seconds;
    m.message(LogLevel::Info, "local proof: " + std::to_string(pr.seeds) + " seeds, " + std::to_string(pr.patches) +
      " patch LPs, " + std::to_string(pr.liftable) + " lift, " + std::to_string(pr.numeric) + " with multipliers, " +
      std::to_string(pr.exactFailures) + " rejected exactly, " + std::to_string(pr.seconds) + " s");
    if (!pr.proved)
      return false;
    S.patchRing = pr.ring;
    S.patchTets = pr.patchTets;
    S.patchRows = pr.patchRows;
    setCertificate(pr.certificate, pr.multipliers);
    local = global = Projectivity::NotProjective;
    why = "not projective: a patch of " + std::to_string(pr.patchRows) + " face rows (" +
      std::to_string(pr.patchTets) + " tets, " + std::to_string(pr.ring) +
      " face rings around a violated face) admits no lifting; exact certificate: " +
      std::to_string(pr.certificate.size()) + " rows combine to zero with positive multipliers";
    return true;
  };
  if (decided)
  {
    local = global = Projectivity::NotProjective;
    why = why0;
  }
  while (!decided)
  {
    // 1. Local repair: relaxation; a first try of the local proof after
    // patchAfterSweeps sweeps, a second one when the relaxation stops.
    m.report(0.1, "lifting: relaxation");
    const bool patchHere = opt.patchProof && !boundaryPhase;
    RelaxResult rr;
    bool proved = false;
    for (int part = patchHere && opt.patchAfterSweeps > 0 ? 0 : 1; part < 2; ++part)
    {
      Id sweeps = opt.maxSweeps;
      double relaxDeadline = deadline;
      if (part == 0)
        sweeps = sweeps > 0 ? std::min(sweeps, opt.patchAfterSweeps) : opt.patchAfterSweeps;
      else if (sweeps > 0)
        sweeps = std::max<Id>(1, sweeps - S.relaxSweeps);
      if (patchHere && deadline > 0) // time left for the proof
        relaxDeadline = std::max(0.5 * deadline, deadline - (part == 0 ? 2.0 : 1.0) * opt.patchSeconds);
      rr = relaxSweeps(rows, dVar, eps, accept, opt.relaxOmega, relaxDeadline, sweeps, opt.stallDetection, total, m);
      S.relaxSweeps += rr.sweeps;
      S.relaxProjections += rr.projections;
      S.secondsRelax += rr.seconds;
      m.message(LogLevel::Info, "relaxation: " + std::to_string(rr.sweeps) + " sweeps, " +
        std::to_string(rr.seconds) + " s of which scanning " + std::to_string(rr.scanSeconds) + " s");
      if (rr.converged)
        break;
      if (patchHere && (proved = tryPatch()))
        break;
    }
    if (proved)
      break;
    bool solved = rr.converged;
    if (!solved && rr.remaining > opt.maxLPRows)
    {
      why = std::string(rr.stalled ? "the relaxation stalled" : "the relaxation was stopped") + " after " +
        std::to_string(S.relaxSweeps) + " sweeps with " + std::to_string(rr.remaining) +
        " rows violated, too many for the LP (maxLPRows " + std::to_string(opt.maxLPRows) + ")";
      break;
    }
    if (!solved)
    {
      // 2. LP (Clp) from where the relaxation stopped.
      m.report(0.6, "lifting: LP");
      CGResult lr = constraintGeneration(rows, dVar, eps, accept, opt.maxRounds, deadline, total, opt.lpLogLevel, m);
      S.rounds += lr.rounds;
      S.lpIterations += lr.iterations;
      S.lpRows = lr.rows;
      S.secondsLP += lr.seconds;
      S.farkasResidual = lr.farkasResidual;
      if (lr.status == 0)
      {
        dVar = lr.d;
        solved = true;
      }
      else if (lr.status == 1)
      {
        // Clp's ray checks numerically; only its exact confirmation decides
        // (the rows of near-coplanar points are ill-conditioned).
        std::vector<Id> cert;
        std::vector<double> mult;
        std::string fail;
        const bool exact =
          confirmFarkas(mesh, P, lr.rayRows, lr.rayUnit, opt.maxExactCertificateRows, 300, cert, mult, fail);
        S.farkasExact = exact;
        if (exact)
          setCertificate(cert, mult);
        if (!boundaryPhase && exact)
        {
          local = global = Projectivity::NotProjective;
          why = "LP infeasible on " + std::to_string(lr.rows) + " of " + std::to_string(S.internalFaces) +
            " face rows: not projective" + lr.why + "; exact certificate: " + std::to_string(cert.size()) +
            " rows combine to zero with positive multipliers";
        }
        else if (exact)
        {
          // the face rows alone are infeasible: not even locally projective
          local = global = Projectivity::NotProjective;
          why = "the face rows of the LP with the boundary constraints are infeasible: not projective" + lr.why +
            "; exact certificate: " + std::to_string(cert.size()) + " rows";
        }
        else if (!boundaryPhase)
        {
          why = "LP infeasible on " + std::to_string(lr.rows) + " face rows numerically" + lr.why +
            ", but " + fail + ": undecided";
        }
        else
        {
          global = Projectivity::Unknown;
          why = "locally projective; the boundary constraints are infeasible numerically" + lr.why + ", but " +
            fail + ": undecided whether it is a subcomplex of a regular triangulation";
        }
        break;
      }
      else
      {
        why = (rr.stalled ? "relaxation stalled, " : "relaxation stopped, ") + lr.why;
        break;
      }
    }
    if (!boundaryPhase)
      local = Projectivity::Projective;
    dLocal = dVar;
    haveLocal = true;
    if (!convexCheckNeeded)
    {
      global = S.convex ? Projectivity::Projective : Projectivity::Unknown;
      break;
    }
    // 3. Non-convex: boundary tets must be cells of the regular triangulation.
    boundaryPhase = true;
    if (S.boundaryRounds >= opt.maxBoundaryRounds)
    {
      why = "boundary rounds exhausted";
      break;
    }
    m.report(0.8, "lifting: boundary");
    Timer tb;
    std::vector<BoundaryRow> found;
    S.boundaryTetsNotRegular = boundaryCheck(mesh, P, dVar, accept, found, m);
    ++S.boundaryRounds;
    Id added = 0;
    for (const BoundaryRow& br : found)
    {
      const std::uint64_t key = static_cast<std::uint64_t>(br.tet) * 0x100000000ULL + static_cast<std::uint64_t>(br.var);
      if (!boundaryIn.insert(key).second)
        continue;
      Prepared::Row row;
      if (!boundaryRow(mesh, P, br.tet, br.var, row))
        continue;
      rows.push_back(row);
      rowTet.push_back(br.tet);
      ++added;
    }
    S.lpBoundaryRows = static_cast<Id>(rows.size()) - nFace;
    S.secondsBoundary += tb.seconds();
    if (added == 0)
    {
      if (S.boundaryTetsNotRegular == 0)
        global = Projectivity::Projective;
      else
        why = std::to_string(S.boundaryTetsNotRegular) +
          " boundary tets are not cells of the regular triangulation but no vertex below their plane was found";
      break;
    }
  }
  R.projectivity = local;
  R.global = global;
  if (haveLocal)
    finish(global == Projectivity::Projective ? dVar : dLocal);
  else if (local != Projectivity::NotProjective)
    finish(dVar); // best effort (not a lifting)

  // ---- exact certificate
  if (opt.certify && !R.weights.empty())
  {
    Timer t;
    m.report(0.95, "lifting: certificate");
    S.certificateFailures = certifyFaceRows(mesh, P, R.weights);
    S.certifiedRows = S.internalFaces;
    if (global == Projectivity::Projective && convexCheckNeeded)
    {
      for (size_t i = 0; i < rowTet.size(); ++i)
      {
        const Id* v = mesh.tets[rowTet[i]];
        const Id pts[4] = { P.rep[v[0]], P.rep[v[1]], P.rep[v[2]], P.rep[v[3]] };
        ++S.certifiedRows;
        if (!liftedAbove(mesh, pts, P.orient[rowTet[i]], P.varPoint[rows[nFace + i].v[0]], R.weights))
          ++S.certificateFailures;
      }
    }
    R.certified = S.certificateFailures == 0 && local == Projectivity::Projective;
    S.secondsCertify = t.seconds();
  }
  S.secondsTotal = total.seconds();

  std::ostringstream msg;
  if (local == Projectivity::Projective)
  {
    msg << "lifting found: " << S.startViolations << " of " << S.internalFaces << " face rows repaired"
        << (S.startSource == 1 ? " from the given start heights"
             : S.startSource == 2 ? " from the grid's index heights"
             : S.startSource == 3 ? " from the smooth-basis heights"
             : S.startSource == 4 ? " from the global LP's heights"
                                  : "")
        << " (" << S.relaxSweeps
        << " relaxation sweeps";
    if (S.rounds)
      msg << ", " << S.rounds << " LP rounds on " << S.lpRows << " rows";
    if (S.lpBoundaryRows)
      msg << ", " << S.lpBoundaryRows << " boundary rows";
    msg << ")";
    if (opt.certify)
      msg << (R.certified ? ", certified exactly" : ", exact check failed on " + std::to_string(S.certificateFailures) + " rows");
    if (convexCheckNeeded)
      msg << "; non-convex mesh: " << (global == Projectivity::Projective ? "a subcomplex of a regular triangulation"
                                                                        : std::string("global ") + projectivityName(global));
    if (!why.empty())
      msg << " (" << why << ")";
  }
  else
  {
    msg << why;
  }
  if (!R.delaunay)
  {
    msg << "; start: " << S.startViolations << " of " << S.internalFaces << " rows violated by "
        << (S.startSource == 1 ? std::string("the given start heights")
            : S.startSource == 2 ? std::string("the grid's index heights")
            : S.startSource == 3 ? "the smooth-basis heights (" + std::to_string(S.basis.functions) + " functions, " +
                std::to_string(S.basis.rounds) + " LP rounds, " + std::to_string(S.basis.lpRows) + " LP rows)"
            : S.startSource == 4 ? "the global LP's heights (margin " + std::to_string(S.globalLPMargin) + ", " +
                std::to_string(S.secondsGlobalLP) + " s)"
            : S.startPerturbation > 0 ? std::string("the index-perturbed paraboloid")
                                      : std::string("the paraboloid"));
    if (S.startHeightsViolations >= 0 && S.startSource != 1)
      msg << " (start heights: " << S.startHeightsViolations << ")";
    if (S.gridHeightsViolations >= 0 && S.startSource != 2)
      msg << " (grid index heights: " << S.gridHeightsViolations << ")";
    if (S.basisViolations >= 0 && S.startSource != 3)
      msg << " (smooth-basis heights: " << S.basisViolations << ")";
    if (S.globalLPStatus == 2)
      msg << " (global LP undecided after " << S.secondsGlobalLP << " s, Clp status " << S.globalLPClpStatus << ")";
  }
  R.message = msg.str();
  m.report(1.0, "lifting");
  return R;
}

} // namespace tetviz
