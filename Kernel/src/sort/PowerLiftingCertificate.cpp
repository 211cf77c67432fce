// Lifting (thesis 3.3.4), the exact tests: the strict local Delaunay test of
// the fast path (the paraboloid is a lifting when every internal face passes
// it) and the certificate, every face row of a lifting re-checked with
// CGAL's exact power test (power_side_of_oriented_power_sphere_3) on the
// mesh's own coordinates and the weights. See PowerLifting.h, steps 1 and 6.
#include "PowerLiftingInternal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <functional>
#include <utility>

namespace tetviz
{
namespace lifting
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;
using Point3 = K::Point_3;

inline WPoint wpoint(const MeshView& mesh, Id p, double w)
{
  const Vec3 x = mesh.points[p];
  return WPoint(Point3(x[0], x[1], x[2]), w);
}
} // namespace

void delaunayTest(const MeshView& mesh, const Prepared& P, LiftingStats& S, const Monitor& m)
{
  std::vector<signed char> side(P.faceRows.size(), 0);
  Timer t;
  m.report(0.05, "lifting: Delaunay test");
  const Id n = static_cast<Id>(P.faceRows.size());
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 2048), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const Id s = P.faceOf[i].first;
      const Id* sv = mesh.tets[s];
      Vec3 a = mesh.points[P.rep[sv[0]]], b = mesh.points[P.rep[sv[1]]], c = mesh.points[P.rep[sv[2]]],
           d = mesh.points[P.rep[sv[3]]];
      if (P.orient[s] < 0)
        std::swap(c, d);
      const Vec3 e = mesh.points[P.varPoint[P.faceRows[i].v[0]]];
      side[i] = static_cast<signed char>(sideOfSphereExact(a, b, c, d, e));
    }
  });
  for (signed char sd : side)
  {
    if (sd >= 0)
      ++S.paraboloidViolations;
    if (sd == 0)
      ++S.delaunayTies;
  }
  S.secondsDelaunayTest = t.seconds();
}

/// Exact: is lifted q strictly above the plane of lifted tet (p0..p3)?
/// (the tet is reordered positively first). orient = exact orientation of p0..p3.
bool liftedAbove(const MeshView& mesh, const Id p[4], int orient, Id q, const std::vector<double>& wPoint)
{
  WPoint a = wpoint(mesh, p[0], wPoint[p[0]]), b = wpoint(mesh, p[1], wPoint[p[1]]),
         c = wpoint(mesh, p[2], wPoint[p[2]]), d = wpoint(mesh, p[3], wPoint[p[3]]);
  if (orient < 0)
    std::swap(c, d);
  const WPoint e = wpoint(mesh, q, wPoint[q]);
  return CGAL::power_side_of_oriented_power_sphere(a, b, c, d, e) == CGAL::ON_NEGATIVE_SIDE;
}

Id certifyFaceRows(const MeshView& mesh, const Prepared& P, const std::vector<double>& wPoint)
{
  const Id n = static_cast<Id>(P.faceOf.size());
  return tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, n, 2048), Id(0),
    [&](const tbb::blocked_range<Id>& r, Id acc) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        const Id s = P.faceOf[i].first;
        const Id t = P.nbr[4 * s + P.faceOf[i].second];
        const Id* sv = mesh.tets[s];
        const Id pts[4] = { P.rep[sv[0]], P.rep[sv[1]], P.rep[sv[2]], P.rep[sv[3]] };
        const Prepared::Row& row = P.faceRows[i];
        const Id e = P.varPoint[row.v[0]];
        (void)t;
        if (!liftedAbove(mesh, pts, P.orient[s], e, wPoint))
          ++acc;
      }
      return acc;
    },
    std::plus<Id>());
}

} // namespace lifting

// ------------------------------------------------------------------ public

Id countLiftingFailures(const MeshView& mesh, const std::vector<double>& weights, Id* faces, const Monitor& m)
{
  lifting::checkInput(mesh);
  if (static_cast<Id>(weights.size()) != mesh.numberOfPoints())
  {
    throw Error("lifting check: " + std::to_string(weights.size()) + " weights for " +
      std::to_string(mesh.numberOfPoints()) + " points");
  }
  lifting::Prepared P;
  lifting::prepare(mesh, P, true, m);
  // Weights of merged points: those of their representative.
  std::vector<double> w(weights);
  for (Id i = 0; i < P.nPoints; ++i)
    w[i] = weights[P.rep[i]];
  if (faces)
    *faces = static_cast<Id>(P.faceRows.size());
  return lifting::certifyFaceRows(mesh, P, w);
}

} // namespace tetviz
