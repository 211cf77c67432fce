// TetViz kernel: the measured accuracy of an approximated model (thesis 5.2).
// See tetviz/simplify/Accuracy.h.
#include "tetviz/simplify/Accuracy.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/render/Bvh.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace tetviz
{
namespace
{

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct Worst
{
  double error = 0.0;
  double warping = 0.0;
  Id errorDatum = -1;
  Id warpingDatum = -1;
  Id outside = 0;
  Id unlocated = 0;
  void merge(const Worst& o)
  {
    if (o.error > error || (o.error == error && o.errorDatum >= 0 && (errorDatum < 0 || o.errorDatum < errorDatum)))
    {
      error = o.error;
      errorDatum = o.errorDatum;
    }
    if (o.warping > warping ||
      (o.warping == warping && o.warpingDatum >= 0 && (warpingDatum < 0 || o.warpingDatum < warpingDatum)))
    {
      warping = o.warping;
      warpingDatum = o.warpingDatum;
    }
    outside += o.outside;
    unlocated += o.unlocated;
  }
};

/// Position of datum i in the space where the mesh is located: physical, or
/// (i,j,k) for a curvilinear grid.
struct LocationSpace
{
  const PointsView* points;
  std::array<Id, 3> dims;
  bool computational;
  Vec3 operator()(Id i) const
  {
    if (!computational)
    {
      return (*points)[i];
    }
    const Id ni = dims[0], nj = dims[1];
    return { static_cast<double>(i % ni), static_cast<double>((i / ni) % nj), static_cast<double>(i / (ni * nj)) };
  }
};

/// Exact closed containment of q in the tet c (any orientation; a flat tet
/// contains nothing). Writes the barycentric coordinates when inside.
bool contains(const std::array<Vec3, 4>& c, const Vec3& q, double lambda[4])
{
  const int s = orientationExact(c[0], c[1], c[2], c[3]);
  if (s == 0)
  {
    return false;
  }
  if (orientationExact(q, c[1], c[2], c[3]) * s < 0 || orientationExact(c[0], q, c[2], c[3]) * s < 0 ||
    orientationExact(c[0], c[1], q, c[3]) * s < 0 || orientationExact(c[0], c[1], c[2], q) * s < 0)
  {
    return false;
  }
  const double det = barycentricCoordinates(c[0], c[1], c[2], c[3], q, lambda);
  if (!(std::isfinite(det) && det != 0.0))
  {
    return false;
  }
  // Inside by the exact test: clamp the rounding, and renormalise so that the
  // weights still sum to 1 (a constant field then interpolates to itself).
  double sum = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    lambda[k] = std::min(1.0, std::max(0.0, lambda[k]));
    sum += lambda[k];
  }
  if (sum > 0.0)
  {
    for (int k = 0; k < 4; ++k)
    {
      lambda[k] /= sum;
    }
  }
  return true;
}

} // namespace

namespace
{
/// The measure of `tets` over the points `mpoints` (values `mscalars`)
/// against the data (`points`, `scalars`). Curvilinear (gridDims set): the
/// mesh's points are the data's, located in (i,j,k) space.
AccuracyReport measure(const PointsView& points, const ScalarView& scalars, const PointsView& mpoints,
  const ScalarView& mscalars, const std::vector<std::array<Id, 4>>& tets, const std::array<Id, 3>& gridDims,
  const Monitor& monitor, std::vector<double>* errors = nullptr, std::vector<double>* warpings = nullptr)
{
  const Id n = points.size();
  const Id nm = mpoints.size();
  if (mscalars.size() != nm)
  {
    throw Error("measureAccuracy: " + std::to_string(mscalars.size()) + " scalars for the " + std::to_string(nm) +
      " points of the simplified mesh");
  }
  if (scalars.size() != n)
  {
    throw Error("measureAccuracy: " + std::to_string(scalars.size()) + " scalars for " + std::to_string(n) +
      " points");
  }
  const bool curvilinear = gridDims[0] > 0 || gridDims[1] > 0 || gridDims[2] > 0;
  if (curvilinear && gridDims[0] * gridDims[1] * gridDims[2] != n)
  {
    throw Error("measureAccuracy: grid of " + std::to_string(gridDims[0]) + "x" + std::to_string(gridDims[1]) + "x" +
      std::to_string(gridDims[2]) + " points does not match " + std::to_string(n) + " points");
  }
  if (tets.empty())
  {
    throw Error("measureAccuracy: the simplified mesh has no tetrahedra");
  }
  for (std::size_t t = 0; t < tets.size(); ++t)
  {
    for (Id v : tets[t])
    {
      if (v < 0 || v >= nm)
      {
        throw Error("measureAccuracy: tet " + std::to_string(t) + " has point id " + std::to_string(v) +
          " out of range [0, " + std::to_string(nm) + ")");
      }
    }
  }

  AccuracyReport report;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  Aabb box;
  for (Id i = 0; i < n; ++i)
  {
    const double f = scalars[i];
    if (!std::isfinite(f))
    {
      throw Error("measureAccuracy: scalar of point " + std::to_string(i) + " is not finite");
    }
    lo = std::min(lo, f);
    hi = std::max(hi, f);
    box.extend(points[i]);
  }
  report.scalarRange = hi - lo;
  report.diagonal = std::sqrt((box.hi[0] - box.lo[0]) * (box.hi[0] - box.lo[0]) +
    (box.hi[1] - box.lo[1]) * (box.hi[1] - box.lo[1]) + (box.hi[2] - box.lo[2]) * (box.hi[2] - box.lo[2]));
  const double range = report.scalarRange > 0.0 ? report.scalarRange : 1.0;
  const double diag = report.diagonal > 0.0 ? report.diagonal : 1.0;

  // Location structure: a BVH over the tets' boxes in location space.
  const LocationSpace where{ &points, gridDims, curvilinear };
  const LocationSpace meshWhere{ &mpoints, gridDims, curvilinear };
  for (Id v = 0; v < nm; ++v)
  {
    if (!std::isfinite(mscalars[v]))
    {
      throw Error("measureAccuracy: scalar of point " + std::to_string(v) + " of the simplified mesh is not finite");
    }
  }
  const Id m = static_cast<Id>(tets.size());
  std::vector<Aabb> boxes(static_cast<std::size_t>(m));
  tbb::parallel_for(tbb::blocked_range<Id>(0, m), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t < r.end(); ++t)
    {
      for (Id v : tets[t])
      {
        boxes[t].extend(meshWhere(v));
      }
    }
  });
  Bvh bvh;
  bvh.build(boxes);
  monitor.report(0.1, "accuracy");

  // Boundary faces (each face of exactly one tet), for data outside the
  // simplified domain (physical space only).
  std::vector<Triangle> faces;
  std::vector<std::array<Id, 3>> faceIds;
  Tree tree;
  if (!curvilinear)
  {
    static const int F[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    struct FaceHash
    {
      std::size_t operator()(const std::array<Id, 3>& f) const
      {
        return static_cast<std::size_t>((static_cast<std::uint64_t>(f[0]) * 0x9E3779B97F4A7C15ULL) ^
          (static_cast<std::uint64_t>(f[1]) * 0xC2B2AE3D27D4EB4FULL) ^
          (static_cast<std::uint64_t>(f[2]) * 0x165667B19E3779F9ULL));
      }
    };
    // sorted face -> (count, the face as the tet orients it)
    std::unordered_map<std::array<Id, 3>, std::pair<int, std::array<Id, 3>>, FaceHash> count;
    count.reserve(static_cast<std::size_t>(2 * m));
    auto key = [](std::array<Id, 3> f) {
      std::sort(f.begin(), f.end());
      return f;
    };
    for (const auto& t : tets)
    {
      for (const auto& f : F)
      {
        const std::array<Id, 3> ids{ t[f[0]], t[f[1]], t[f[2]] };
        auto& e = count[key(ids)];
        e.first += 1;
        e.second = ids;
      }
    }
    for (const auto& kv : count)
    {
      if (kv.second.first == 1)
      {
        faceIds.push_back(kv.second.second);
      }
    }
    std::sort(faceIds.begin(), faceIds.end());
    faces.reserve(faceIds.size());
    for (const auto& f : faceIds)
    {
      const Vec3 a = mpoints[f[0]], b = mpoints[f[1]], c = mpoints[f[2]];
      faces.emplace_back(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]), K::Point_3(c[0], c[1], c[2]));
    }
    tree.insert(faces.begin(), faces.end());
    tree.accelerate_distance_queries();
  }
  monitor.report(0.2, "accuracy");
  monitor.checkAbort();

  if (errors)
  {
    errors->assign(static_cast<std::size_t>(n), 0.0);
  }
  if (warpings)
  {
    warpings->assign(static_cast<std::size_t>(n), 0.0);
  }
  tbb::enumerable_thread_specific<Worst> local;
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 4096), [&](const tbb::blocked_range<Id>& r) {
    Worst& w = local.local();
    std::array<Vec3, 4> c;
    double lambda[4];
    for (Id i = r.begin(); i < r.end(); ++i)
    {
      const Vec3 q = where(i);
      const Vec3 p = points[i];
      const double f = scalars[i];
      bool found = false;
      double err = 0.0, warp = 0.0;
      bvh.intersectRay(q, Vec3{ 0.0, 0.0, 0.0 }, 0.0, 0.0, [&](Id t) {
        if (found)
        {
          return;
        }
        for (int k = 0; k < 4; ++k)
        {
          c[k] = meshWhere(tets[t][k]);
        }
        if (!contains(c, q, lambda))
        {
          return;
        }
        found = true;
        double g = 0.0;
        Vec3 image{ 0.0, 0.0, 0.0 };
        for (int k = 0; k < 4; ++k)
        {
          g += lambda[k] * mscalars[tets[t][k]];
          if (curvilinear)
          {
            image = add(image, scale(mpoints[tets[t][k]], lambda[k]));
          }
        }
        err = std::abs(f - g) / range;
        warp = curvilinear ? norm(sub(p, image)) / diag : 0.0;
      });
      if (!found)
      {
        if (curvilinear || faces.empty())
        {
          ++w.unlocated;
          continue;
        }
        // Outside: project on the closest boundary face (thesis Figure 5.9).
        const auto hit = tree.closest_point_and_primitive(K::Point_3(p[0], p[1], p[2]));
        const std::size_t fi = static_cast<std::size_t>(hit.second - faces.cbegin());
        const Vec3 x{ hit.first.x(), hit.first.y(), hit.first.z() };
        const auto& ids = faceIds[fi];
        const Vec3 a = mpoints[ids[0]], b = mpoints[ids[1]], cc = mpoints[ids[2]];
        const Vec3 nrm = cross(sub(b, a), sub(cc, a));
        const double area2 = dot(nrm, nrm);
        double g = mscalars[ids[0]];
        if (area2 > 0.0)
        {
          const double la = dot(cross(sub(b, x), sub(cc, x)), nrm) / area2;
          const double lb = dot(cross(sub(cc, x), sub(a, x)), nrm) / area2;
          const double lc = 1.0 - la - lb;
          g = la * mscalars[ids[0]] + lb * mscalars[ids[1]] + lc * mscalars[ids[2]];
        }
        err = std::abs(f - g) / range;
        warp = norm(sub(p, x)) / diag;
        ++w.outside;
      }
      if (errors)
      {
        (*errors)[static_cast<std::size_t>(i)] = err;
      }
      if (warpings)
      {
        (*warpings)[static_cast<std::size_t>(i)] = warp;
      }
      if (err > w.error || (err == w.error && w.errorDatum < 0))
      {
        w.error = err;
        w.errorDatum = i;
      }
      if (warp > w.warping || (warp == w.warping && w.warpingDatum < 0))
      {
        w.warping = warp;
        w.warpingDatum = i;
      }
    }
  });
  Worst total;
  for (const Worst& w : local)
  {
    total.merge(w);
  }
  if (total.unlocated > 0)
  {
    throw Error("measureAccuracy: " + std::to_string(total.unlocated) +
      " data lie outside the simplified mesh of a curvilinear grid (its computational block is not covered)");
  }
  report.maxError = total.error;
  report.maxWarping = total.warping;
  report.worstErrorDatum = total.errorDatum;
  report.worstWarpingDatum = total.warpingDatum;
  report.outside = total.outside;
  monitor.report(1.0, "accuracy");
  return report;
}
} // namespace

AccuracyReport measureAccuracy(const PointsView& points, const ScalarView& scalars,
  const std::vector<std::array<Id, 4>>& tets, const std::array<Id, 3>& gridDims, const Monitor& monitor)
{
  return measure(points, scalars, points, scalars, tets, gridDims, monitor);
}

AccuracyReport measureAccuracyPerDatum(const PointsView& points, const ScalarView& scalars,
  const std::vector<std::array<Id, 4>>& tets, std::vector<double>& errors, std::vector<double>& warpings,
  const std::array<Id, 3>& gridDims, const Monitor& monitor)
{
  return measure(points, scalars, points, scalars, tets, gridDims, monitor, &errors, &warpings);
}

AccuracyReport measureAccuracyOf(
  const MeshView& approximation, const PointsView& points, const ScalarView& scalars, const Monitor& monitor)
{
  if (!approximation.hasScalars())
  {
    throw Error("measureAccuracy: the approximated mesh has no scalars");
  }
  approximation.checkIndices();
  std::vector<std::array<Id, 4>> tets(static_cast<std::size_t>(approximation.numberOfTets()));
  for (Id t = 0; t < approximation.numberOfTets(); ++t)
  {
    const Id* v = approximation.tets[t];
    tets[t] = { v[0], v[1], v[2], v[3] };
  }
  return measure(points, scalars, approximation.points, approximation.scalars, tets, { { 0, 0, 0 } }, monitor);
}

} // namespace tetviz
