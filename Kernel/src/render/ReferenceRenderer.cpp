#include "tetviz/render/ReferenceRenderer.h"

#include "tetviz/split/DiscontinuousTransferFunction.h"
#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/render/PointTransferFunction.h"
#include "tetviz/mesh/Geometry.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace tetviz
{
namespace
{
struct RaySegment
{
  double t0, t1; // depths along the view direction
  double s0, s1; // scalars at both ends
  Id tet;
  Vec3 g0, g1;   // interpolated vertex gradients at both ends (shaded surfaces only)
};

struct LocalStats
{
  Id segments = 0;
  int maxSegments = 0;
  long long evaluations = 0;
};

bool lexLess(const Vec3& a, const Vec3& b)
{
  return a[0] < b[0] || (a[0] == b[0] && (a[1] < b[1] || (a[1] == b[1] && a[2] < b[2])));
}

/// Exact (to rounding) interval of the ray o + t d inside tet `t`, and the
/// scalar at both ends; false when the ray misses the interior.
///
/// Face i (opposite corner i) is the half-space m . x <= k with m the
/// outward normal. So that neighbours agree exactly, m and k are computed
/// from the face's corners taken in lexicographic order of their positions
/// (the neighbour gets exactly -m, -k), and a ray lying in the plane belongs
/// to the side whose outward normal points against the perturbation
/// (eps, eps^2, eps^3): exactly one of the two tets sharing the face.
bool intersectTet(const MeshView& mesh, Id t, int sign, const Vec3& o, const Vec3& d, const double* gradients,
  RaySegment& seg)
{
  const Id* v = mesh.tets[t];
  const std::array<Vec3, 4> P = { mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]] };
  double num[4], den[4], scaleH[4];
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  for (int i = 0; i < 4; ++i)
  {
    int c[3] = { kTetFace[i][0], kTetFace[i][1], kTetFace[i][2] };
    int parity = 1;
    for (int pass = 0; pass < 2; ++pass)
    {
      for (int k = 0; k < 2; ++k)
      {
        if (lexLess(P[c[k + 1]], P[c[k]]))
        {
          std::swap(c[k], c[k + 1]);
          parity = -parity;
        }
      }
    }
    Vec3 m = cross(sub(P[c[1]], P[c[0]]), sub(P[c[2]], P[c[0]]));
    double k0 = dot(m, P[c[0]]);
    if (sign * parity < 0)
    {
      m = scale(m, -1.0);
      k0 = -k0;
    }
    // Inside: t (m . d) <= k0 - m . o.
    den[i] = dot(m, d);
    num[i] = k0 - dot(m, o);
    scaleH[i] = k0 - dot(m, P[i]); // > 0: distance-like value of the opposite corner
    if (den[i] > 0.0)
    {
      hi = std::min(hi, num[i] / den[i]);
    }
    else if (den[i] < 0.0)
    {
      lo = std::max(lo, num[i] / den[i]);
    }
    else
    {
      const bool tieInside = m[0] < 0.0 || (m[0] == 0.0 && (m[1] < 0.0 || (m[1] == 0.0 && m[2] < 0.0)));
      if (num[i] < 0.0 || (num[i] == 0.0 && !tieInside))
      {
        return false; // parallel to the face plane, outside it
      }
    }
  }
  if (!(hi > lo))
  {
    return false;
  }
  // Barycentric coordinates: lambda_i = (num_i - t den_i) / scaleH_i.
  auto scalarAt = [&](double tt) {
    double l[4], sum = 0.0;
    for (int i = 0; i < 4; ++i)
    {
      l[i] = scaleH[i] > 0.0 ? std::max((num[i] - tt * den[i]) / scaleH[i], 0.0) : 0.0;
      sum += l[i];
    }
    double s = 0.0;
    if (sum > 0.0)
    {
      for (int i = 0; i < 4; ++i)
      {
        s += mesh.scalars[v[i]] * (l[i] / sum);
      }
    }
    else
    {
      for (int i = 0; i < 4; ++i)
      {
        s += 0.25 * mesh.scalars[v[i]];
      }
    }
    return s;
  };
  seg.t0 = lo;
  seg.t1 = hi;
  seg.s0 = scalarAt(lo);
  seg.s1 = scalarAt(hi);
  seg.tet = t;
  if (gradients)
  {
    // The vertex gradients interpolated with the same barycentric weights.
    auto gradientAt = [&](double tt) {
      double l[4], sum = 0.0;
      for (int i = 0; i < 4; ++i)
      {
        l[i] = scaleH[i] > 0.0 ? std::max((num[i] - tt * den[i]) / scaleH[i], 0.0) : 0.0;
        sum += l[i];
      }
      Vec3 g{ 0.0, 0.0, 0.0 };
      for (int i = 0; i < 4; ++i)
      {
        const double w = sum > 0.0 ? l[i] / sum : 0.25;
        const double* gv = gradients + 3 * v[i];
        g[0] += w * gv[0];
        g[1] += w * gv[1];
        g[2] += w * gv[2];
      }
      return g;
    };
    seg.g0 = gradientAt(lo);
    seg.g1 = gradientAt(hi);
  }
  return true;
}
/// One ray segment through a DTF, exactly: the scalar is linear along it, so
/// it is cut where it crosses a discontinuity; every part is integrated
/// with the continuous function of its block (adaptive quadrature, the
/// one-sided limits at its ends) and the surface at each crossing is
/// composited with its colour (shaded with the gradient interpolated there)
/// and opacity. A discontinuity x is crossed by the segment when
/// min(s0, s1) < x <= max(s0, s1), so that a crossing on the face shared by
/// two consecutive segments is counted once.
void integrateDtfSegment(const DiscontinuousTransferFunction& dtf, const SurfaceShading& shading,
  const RaySegment& seg, const Vec3& dir, double len, double invUnit, double tolerance, double rgb[3], double& T,
  long long& evaluations)
{
  const std::vector<double>& X = dtf.values();
  // Snap the ends onto a discontinuity they lie on up to rounding (see
  // DiscontinuousTransferFunction::snap); the crossing rule below then
  // counts a surface on a shared face exactly once.
  RaySegment g = seg;
  const double tol = 1e-11 * (std::fabs(g.s0) + std::fabs(g.s1));
  g.s0 = dtf.snap(g.s0, tol);
  g.s1 = dtf.snap(g.s1, tol);
  const double lo = std::min(g.s0, g.s1), hi = std::max(g.s0, g.s1);
  // Discontinuities crossed, in ray order.
  int i0 = static_cast<int>(std::upper_bound(X.begin(), X.end(), lo) - X.begin()); // first x > lo
  int i1 = static_cast<int>(std::upper_bound(X.begin(), X.end(), hi) - X.begin()); // one past the last x <= hi
  const bool increasing = g.s1 > g.s0;
  const int n = hi > lo ? i1 - i0 : 0;
  double uPrev = 0.0, sPrev = g.s0;
  auto part = [&](double u0, double u1, double sa, double sb) {
    const double l = (u1 - u0) * len;
    if (!(l > 0.0))
    {
      return;
    }
    const int block = dtf.blockOf(0.5 * (sa + sb));
    const SegmentColor c =
      integrateSegmentAdaptive(dtf.blockFunction(block), sa, sb, l, invUnit, tolerance * (u1 - u0), &evaluations);
    for (int k = 0; k < 3; ++k)
    {
      rgb[k] += T * c.rgb[k];
    }
    T *= c.transmittance;
  };
  for (int q = 0; q < n; ++q)
  {
    const int i = increasing ? i0 + q : i1 - 1 - q;
    const double x = X[i];
    const double u = std::min(std::max((x - g.s0) / (g.s1 - g.s0), uPrev), 1.0);
    part(uPrev, u, sPrev, x);
    const Rgba& p = dtf.discontinuities()[i].point;
    if (p.a > 0.0)
    {
      const double c[3] = { p.r, p.g, p.b };
      double sh[3];
      const Vec3 gu = add(g.g0, scale(sub(g.g1, g.g0), u));
      shading.shade(c, gu, dir, sh);
      for (int k = 0; k < 3; ++k)
      {
        rgb[k] += T * p.a * sh[k];
      }
      T *= 1.0 - p.a;
    }
    uPrev = u;
    sPrev = x;
  }
  part(uPrev, 1.0, sPrev, g.s1);
}
} // namespace

void ReferenceRenderer::setMesh(const MeshView& mesh, const Monitor& monitor)
{
  mesh.checkIndices();
  if (!mesh.hasScalars())
  {
    throw Error("volume rendering needs point scalars");
  }
  this->Mesh = mesh;
  const Id n = mesh.numberOfTets();
  this->Orientation.assign(static_cast<std::size_t>(n), 0);
  std::vector<Aabb> boxes(static_cast<std::size_t>(n));
  monitor.report(0.0, "reference renderer: BVH");
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const auto c = mesh.corners(t);
      const int o = orientationExact(c[0], c[1], c[2], c[3]);
      this->Orientation[t] = static_cast<signed char>(o);
      if (o != 0)
      {
        for (const auto& p : c)
        {
          boxes[t].extend(p);
        }
      }
    }
  });
  this->Degenerate = static_cast<Id>(std::count(this->Orientation.begin(), this->Orientation.end(), 0));
  this->Tree.build(boxes);
  monitor.report(1.0, "reference renderer: BVH");
}

VolumeImage ReferenceRenderer::render(const VolumeRenderSettings& s, const Monitor& monitor)
{
  Timer timer;
  const PixelRays rays(s.camera, s.width, s.height);
  const TransferFunction& tf = s.transferFunction;
  if (!s.dtf && !s.pointFunction && (tf.colorNodes().empty() || tf.opacityNodes().empty()))
  {
    throw Error("transfer function: both the colour and the opacity function need a node");
  }
  if (!(s.unitDistance > 0.0) || !std::isfinite(s.unitDistance))
  {
    throw Error("the scalar opacity unit distance must be positive");
  }
  const double invUnit = 1.0 / s.unitDistance;
  // Discontinuous transfer function (optional): compiled copy.
  DiscontinuousTransferFunction dtfCopy;
  const DiscontinuousTransferFunction* dtf = nullptr;
  if (s.dtf)
  {
    dtfCopy = *s.dtf;
    dtfCopy.compile();
    dtf = &dtfCopy;
  }
  const double* gradients = dtf && s.shading.enabled && dtf->hasSurfaces() ? s.gradients : nullptr;
  if (dtf && s.shading.enabled && dtf->hasSurfaces() && !s.gradients)
  {
    throw Error("shaded isosurfaces need the vertex gradients (VolumeRenderSettings::gradients)");
  }
  // The function the segments integrate (without a DTF): the given point
  // function, or the node lists of transferFunction.
  const NodeListFunction nodeLists(tf);
  const PointTransferFunction& pf = s.pointFunction ? *s.pointFunction : nodeLists;
  VolumeImage img;
  img.resize(s.width, s.height);

  tbb::combinable<LocalStats> stats;
  tbb::combinable<std::vector<RaySegment>> buffers;
  const int block = 8;
  for (int j0 = 0; j0 < s.height; j0 += block)
  {
    monitor.checkAbort();
    monitor.report(static_cast<double>(j0) / s.height, "reference renderer");
    const int j1 = std::min(s.height, j0 + block);
    tbb::parallel_for(tbb::blocked_range<int>(j0, j1, 1), [&](const tbb::blocked_range<int>& r) {
      LocalStats& st = stats.local();
      std::vector<RaySegment>& segs = buffers.local();
      for (int j = r.begin(); j != r.end(); ++j)
      {
        for (int i = 0; i < s.width; ++i)
        {
          const std::size_t pix = static_cast<std::size_t>(j) * s.width + i;
          Vec3 o, d;
          rays.ray(i + 0.5, j + 0.5, o, d);
          const double tNear = rays.nearDepth();
          double tFar = rays.farDepth();
          if (s.opaqueDepth)
          {
            tFar = std::min(tFar, static_cast<double>(s.opaqueDepth[pix]));
          }
          segs.clear();
          if (tFar > tNear)
          {
            this->Tree.intersectRay(o, d, tNear, tFar, [&](Id t) {
              RaySegment seg;
              if (intersectTet(this->Mesh, t, this->Orientation[t], o, d, gradients, seg))
              {
                // Clip to [tNear, tFar], re-interpolating the scalar linearly.
                const double a = std::max(seg.t0, tNear), b = std::min(seg.t1, tFar);
                if (b > a)
                {
                  const double w = seg.t1 - seg.t0;
                  const double sa = seg.s0 + (seg.s1 - seg.s0) * ((a - seg.t0) / w);
                  const double sb = seg.s0 + (seg.s1 - seg.s0) * ((b - seg.t0) / w);
                  if (gradients)
                  {
                    const double ua = (a - seg.t0) / w, ub = (b - seg.t0) / w;
                    const Vec3 dg = sub(seg.g1, seg.g0);
                    const Vec3 ga = add(seg.g0, scale(dg, ua)), gb = add(seg.g0, scale(dg, ub));
                    seg.g0 = ga;
                    seg.g1 = gb;
                  }
                  seg.t0 = a;
                  seg.t1 = b;
                  seg.s0 = sa;
                  seg.s1 = sb;
                  segs.push_back(seg);
                }
              }
            });
          }
          std::sort(segs.begin(), segs.end(), [](const RaySegment& x, const RaySegment& y) {
            if (x.t0 != y.t0)
              return x.t0 < y.t0;
            if (x.t1 != y.t1)
              return x.t1 < y.t1;
            return x.tet < y.tet;
          });
          const double dl = norm(d);
          double total = 0.0;
          for (const auto& g : segs)
          {
            total += g.t1 - g.t0;
          }
          double rgb[3] = { 0, 0, 0 }, T = 1.0;
          for (const auto& g : segs)
          {
            const double len = (g.t1 - g.t0) * dl;
            const double tol = this->Tolerance * ((g.t1 - g.t0) / total);
            if (dtf)
            {
              integrateDtfSegment(*dtf, s.shading, g, d, len, invUnit, tol, rgb, T, st.evaluations);
              continue;
            }
            const SegmentColor c = integrateSegmentAdaptive(pf, g.s0, g.s1, len, invUnit, tol, &st.evaluations);
            for (int k = 0; k < 3; ++k)
            {
              rgb[k] += T * c.rgb[k];
            }
            T *= c.transmittance;
          }
          float* out = img.rgba.data() + 4 * pix;
          out[0] = static_cast<float>(rgb[0]);
          out[1] = static_cast<float>(rgb[1]);
          out[2] = static_cast<float>(rgb[2]);
          out[3] = static_cast<float>(1.0 - T);
          img.segments[pix] = static_cast<std::int32_t>(segs.size());
          st.segments += static_cast<Id>(segs.size());
          st.maxSegments = std::max(st.maxSegments, static_cast<int>(segs.size()));
        }
      }
    });
  }
  monitor.report(1.0, "reference renderer");
  this->Stats = ReferenceRenderStats();
  this->Stats.rays = static_cast<Id>(s.width) * s.height;
  stats.combine_each([&](const LocalStats& l) {
    this->Stats.segments += l.segments;
    this->Stats.maxSegmentsPerPixel = std::max(this->Stats.maxSegmentsPerPixel, l.maxSegments);
    this->Stats.evaluations += l.evaluations;
  });
  this->Stats.seconds = timer.seconds();
  return img;
}

} // namespace tetviz
