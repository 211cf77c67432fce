// Private to Kernel/src/sort (not installed): the helpers shared by the
// files of the visibility sort (thesis chapter 3, VisibilitySort.h):
//   PowerSort.cpp         the per-frame power-diagram sort (keys of the lifted planes, LSD radix sort on doubles)
//   MPVOSort.cpp          the MPVO topological sort, non-convex extension and cycle breaking (the fallback)
//   VisibilityChecks.cpp  checks of an order: face violations (exact), ray-sampled pairs
#pragma once

#include "tetviz/sort/VisibilitySort.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace tetviz
{
namespace visibility
{

/// The unit vector of d; (0, 0, -1) for a zero d.
inline Vec3 normalized(const Vec3& d)
{
  const double n = norm(d);
  return n > 0 ? scale(d, 1.0 / n) : Vec3{ 0, 0, -1 };
}

/// Exact side of the eye relative to the plane (a,b,c) compared with point p:
/// +1 same side as p, -1 opposite, 0 on the plane (or p on it).
inline int eyeSide(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const View& view)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const int op = orientationExact(a, b, c, p);
  if (op == 0)
    return 0;
  int oe;
  if (!view.parallel)
  {
    oe = orientationExact(a, b, c, view.eye);
  }
  else
  {
    // Eye at -infinity along d: sign of det[b-a, c-a, -d].
    const K::Vector_3 u(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    const K::Vector_3 v(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    const K::Vector_3 w(-view.direction[0], -view.direction[1], -view.direction[2]);
    oe = static_cast<int>(CGAL::orientation(u, v, w));
  }
  if (oe == 0)
    return 0;
  return oe == op ? 1 : -1;
}

} // namespace visibility
} // namespace tetviz
