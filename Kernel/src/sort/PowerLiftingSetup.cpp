// Lifting (thesis 3.3.4), the setup: input check, scaling to [-1,1], merged
// positions, exact orientations, adjacency of the non-degenerate tets, one
// face row per internal face; and the power spheres of given heights.
// See PowerLiftingInternal.h for the notation.
#include "PowerLiftingInternal.h"

#include "tetviz/mesh/Adjacency.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

namespace tetviz
{
namespace lifting
{

void checkInput(const MeshView& mesh)
{
  mesh.checkIndices();
  if (mesh.points.count > 0 && mesh.points.type != ValueType::Float32 && mesh.points.type != ValueType::Float64)
  {
    throw Error("lifting: point coordinates must be float or double");
  }
  for (Id i = 0; i < mesh.points.count; ++i)
  {
    const Vec3 p = mesh.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      throw Error("lifting: point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

void prepare(const MeshView& mesh, Prepared& P, bool buildRows, const Monitor& m)
{
  const Id np = mesh.numberOfPoints();
  const Id nt = mesh.numberOfTets();
  P.nPoints = np;
  P.nTets = nt;

  // Scaling to [-1,1].
  Vec3 lo{ std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  Vec3 hi{ -lo[0], -lo[1], -lo[2] };
  for (Id i = 0; i < np; ++i)
  {
    const Vec3 p = mesh.points[i];
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  double half = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    P.origin[c] = np ? 0.5 * (lo[c] + hi[c]) : 0.0;
    half = std::max(half, np ? 0.5 * (hi[c] - lo[c]) : 0.0);
  }
  P.scale = half > 0 ? half : 1.0;
  P.xs.resize(static_cast<size_t>(3 * np));
  tbb::parallel_for(tbb::blocked_range<Id>(0, np), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const Vec3 p = mesh.points[i];
      for (int c = 0; c < 3; ++c)
        P.xs[3 * i + c] = (p[c] - P.origin[c]) / P.scale;
    }
  });
  m.checkAbort();

  // Merge identical positions.
  {
    std::vector<Id> order(static_cast<size_t>(np));
    std::iota(order.begin(), order.end(), Id(0));
    std::sort(order.begin(), order.end(), [&](Id a, Id b) {
      const Vec3 pa = mesh.points[a], pb = mesh.points[b];
      if (pa != pb)
        return pa < pb;
      return a < b;
    });
    P.rep.resize(static_cast<size_t>(np));
    P.merged = 0;
    for (size_t k = 0; k < order.size(); ++k)
    {
      if (k > 0 && mesh.points[order[k]] == mesh.points[order[k - 1]])
      {
        P.rep[order[k]] = P.rep[order[k - 1]];
        ++P.merged;
      }
      else
      {
        P.rep[order[k]] = order[k];
      }
    }
  }
  m.checkAbort();

  // Exact orientation of every tet (merged positions are identical anyway).
  P.orient.resize(static_cast<size_t>(nt));
  P.degenerate.assign(static_cast<size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const Id* v = mesh.tets[t];
      const int o = orientationExact(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]);
      P.orient[t] = o;
      P.degenerate[t] = o == 0 ? 1 : 0;
    }
  });
  m.checkAbort();

  // Variables: one per representative used by a non-degenerate tet.
  P.var.assign(static_cast<size_t>(np), -1);
  P.varPoint.clear();
  std::vector<Id> good;
  good.reserve(static_cast<size_t>(nt));
  for (Id t = 0; t < nt; ++t)
  {
    if (P.degenerate[t])
      continue;
    good.push_back(t);
    const Id* v = mesh.tets[t];
    for (int k = 0; k < 4; ++k)
    {
      const Id r = P.rep[v[k]];
      if (P.var[r] < 0)
      {
        P.var[r] = static_cast<int>(P.varPoint.size());
        P.varPoint.push_back(r);
      }
    }
  }
  for (Id i = 0; i < np; ++i)
  {
    P.var[i] = P.var[P.rep[i]];
  }

  // Adjacency of the non-degenerate tets on representative ids.
  std::vector<Id> compact(4 * good.size());
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id* v = mesh.tets[good[g]];
    for (int k = 0; k < 4; ++k)
      compact[4 * g + k] = P.rep[v[k]];
  }
  const FaceAdjacency adj = buildFaceAdjacency(TetsView(compact.data(), static_cast<Id>(good.size())), np, m);
  P.nbr.assign(static_cast<size_t>(4 * nt), -2);
  P.boundaryTet.assign(static_cast<size_t>(nt), 0);
  P.nonManifold = static_cast<Id>(adj.nonManifoldFaces.size());
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id t = good[g];
    for (int f = 0; f < 4; ++f)
    {
      const Id n = adj.neighbors[4 * g + f];
      if (n >= 0)
      {
        P.nbr[4 * t + f] = good[n];
      }
      else
      {
        P.nbr[4 * t + f] = n == FaceAdjacency::kBoundary ? -1 : -2;
        P.boundaryTet[t] = 1;
      }
    }
  }
  m.checkAbort();

  if (!buildRows)
    return;

  // Face rows, one per internal face (s < t).
  P.faceRows.clear();
  P.faceOf.clear();
  // Count first, then fill in parallel.
  std::vector<Id> start(good.size() + 1, 0);
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id t = good[g];
    Id c = 0;
    for (int f = 0; f < 4; ++f)
      c += P.nbr[4 * t + f] > t ? 1 : 0;
    start[g + 1] = start[g] + c;
  }
  P.faceRows.resize(static_cast<size_t>(start.back()));
  P.faceOf.resize(static_cast<size_t>(start.back()));
  std::atomic<Id> badRows{ 0 };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, good.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t g = r.begin(); g != r.end(); ++g)
    {
      const Id s = good[g];
      Id slot = start[g];
      const Id* sv = mesh.tets[s];
      Id pts[4];
      int vars[4];
      for (int k = 0; k < 4; ++k)
      {
        pts[k] = P.rep[sv[k]];
        vars[k] = P.var[sv[k]];
      }
      for (int f = 0; f < 4; ++f)
      {
        const Id t = P.nbr[4 * s + f];
        if (t <= s)
          continue;
        // Opposite vertex of t: not among the face's representatives.
        const Id* tv = mesh.tets[t];
        Id e = -1;
        for (int k = 0; k < 4; ++k)
        {
          const Id rk = P.rep[tv[k]];
          bool onFace = false;
          for (int j = 0; j < 3; ++j)
            onFace = onFace || rk == pts[kTetFace[f][j]];
          if (!onFace)
            e = rk;
        }
        const Vec3 a = P.x(pts[kTetFace[f][0]]), b = P.x(pts[kTetFace[f][1]]), c = P.x(pts[kTetFace[f][2]]);
        const Vec3 n = cross(sub(b, a), sub(c, a));
        const double area2 = norm(n);
        const double dist = area2 > 0 ? std::fabs(dot(sub(P.x(e), a), n)) / area2 : 0.0;
        const double L = std::sqrt((dot(sub(b, a), sub(b, a)) + dot(sub(c, b), sub(c, b)) + dot(sub(a, c), sub(a, c))) / 3.0);
        Prepared::Row& row = P.faceRows[slot];
        P.faceOf[slot] = { s, f };
        if (!(dist > 0 && L > 0) || !makeRow(P, vars, pts, P.var[e], e, dist * L, row))
        {
          // Degenerate in double although exactly not: keep an unnormalised row.
          ++badRows;
          if (!makeRow(P, vars, pts, P.var[e], e, 1.0, row))
          {
            row.v[0] = P.var[e];
            row.c[0] = 0;
            row.par = 0;
            for (int k = 0; k < 4; ++k)
            {
              row.v[k + 1] = vars[k];
              row.c[k + 1] = 0;
            }
          }
        }
        ++slot;
      }
    }
  });
  (void)badRows;
}

namespace
{
/// The plane z = a.x + b through the lifted vertices of a tet (scaled coordinates).
bool liftedPlane(const Vec3 p[4], const double h[4], double a[3], double& b)
{
  const Vec3 e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]), e3 = sub(p[3], p[0]);
  const Vec3 c23 = cross(e2, e3), c31 = cross(e3, e1), c12 = cross(e1, e2);
  const double det = dot(e1, c23);
  if (det == 0.0 || !std::isfinite(det))
    return false;
  const double d1 = h[1] - h[0], d2 = h[2] - h[0], d3 = h[3] - h[0];
  for (int k = 0; k < 3; ++k)
    a[k] = (d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det;
  b = h[0] - (a[0] * p[0][0] + a[1] * p[0][1] + a[2] * p[0][2]);
  return true;
}

} // namespace

/// Spheres from scaled heights h' per point (via P.var or per point).
std::vector<double> spheresFromHeights(const MeshView& mesh, const Prepared& P, const std::vector<double>& hPoint)
{
  const Id nt = mesh.numberOfTets();
  std::vector<double> sph(static_cast<size_t>(4 * nt), 0.0);
  std::vector<unsigned char> ok(static_cast<size_t>(nt), 0);
  const double s = P.scale;
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      if (P.degenerate[t])
        continue;
      const Id* v = mesh.tets[t];
      Vec3 p[4];
      double h[4];
      for (int k = 0; k < 4; ++k)
      {
        p[k] = P.x(v[k]);
        h[k] = hPoint[v[k]];
      }
      double a[3], b;
      if (!liftedPlane(p, h, a, b))
        continue;
      // centre a/2, squared radius b + |a|^2/4 (scaled), then to mesh coordinates.
      const double r2 = b + 0.25 * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      for (int c = 0; c < 3; ++c)
        sph[4 * t + c] = P.origin[c] + s * 0.5 * a[c];
      sph[4 * t + 3] = s * s * r2;
      ok[t] = 1;
    }
  });
  // Degenerate tets (and the rare double-degenerate one): the sphere of a
  // neighbour across the largest face, searched in the original adjacency.
  bool missing = false;
  for (Id t = 0; t < nt && !missing; ++t)
    missing = !ok[t];
  if (missing)
  {
    const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints());
    // Several passes so that chains of degenerate tets inherit too.
    for (int pass = 0; pass < 8 && missing; ++pass)
    {
      missing = false;
      for (Id t = 0; t < nt; ++t)
      {
        if (ok[t])
          continue;
        const Id* v = mesh.tets[t];
        double best = -1;
        Id bestN = -1;
        for (int f = 0; f < 4; ++f)
        {
          const Id n = adj.neighbor(t, f);
          if (n < 0 || !ok[n])
            continue;
          const Vec3 a = mesh.points[v[kTetFace[f][0]]], b = mesh.points[v[kTetFace[f][1]]],
                     c = mesh.points[v[kTetFace[f][2]]];
          const double area = norm(cross(sub(b, a), sub(c, a)));
          if (area > best)
          {
            best = area;
            bestN = n;
          }
        }
        if (bestN >= 0)
        {
          for (int c = 0; c < 4; ++c)
            sph[4 * t + c] = sph[4 * bestN + c];
          ok[t] = 2;
        }
        else
        {
          missing = true;
        }
      }
    }
    // Isolated degenerate tets: the circumsphere-free fallback, centre at the centroid.
    for (Id t = 0; t < nt; ++t)
    {
      if (ok[t])
        continue;
      const Id* v = mesh.tets[t];
      for (int c = 0; c < 3; ++c)
      {
        sph[4 * t + c] = 0.25 * (mesh.points[v[0]][c] + mesh.points[v[1]][c] + mesh.points[v[2]][c] + mesh.points[v[3]][c]);
      }
      sph[4 * t + 3] = 0.0;
    }
  }
  return sph;
}

} // namespace lifting

// ------------------------------------------------------------------ public

std::vector<double> powerSpheres(const MeshView& mesh, const std::vector<double>& weights, const Monitor& m)
{
  lifting::checkInput(mesh);
  if (static_cast<Id>(weights.size()) != mesh.numberOfPoints())
  {
    throw Error("power spheres: " + std::to_string(weights.size()) + " weights for " +
      std::to_string(mesh.numberOfPoints()) + " points");
  }
  lifting::Prepared P;
  lifting::prepare(mesh, P, false, m);
  // Scaled heights h' = |x'|^2 - w / s^2 (w = |x|^2 - h in mesh coordinates,
  // up to the affine difference between the two paraboloids).
  std::vector<double> h(static_cast<size_t>(P.nPoints));
  const double s2 = P.scale * P.scale;
  for (Id i = 0; i < P.nPoints; ++i)
  {
    const Vec3 x = P.x(i);
    h[i] = dot(x, x) - weights[i] / s2;
  }
  return lifting::spheresFromHeights(mesh, P, h);
}

} // namespace tetviz
