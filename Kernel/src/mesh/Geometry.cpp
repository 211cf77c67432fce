#include "tetviz/mesh/Geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <limits>
#if defined(TETVIZ_HAVE_LIBMVEC)
#include <immintrin.h>
#endif

namespace tetviz
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
inline K::Point_3 P(const Vec3& a) { return K::Point_3(a[0], a[1], a[2]); }
}

double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
}

int orientationExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  // CGAL::orientation(p,q,r,s) is the sign of det[q-p, r-p, s-p].
  return static_cast<int>(CGAL::orientation(P(a), P(b), P(c), P(d)));
}

int sideOfSphereExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e)
{
  // ON_POSITIVE_SIDE (+1) is the bounded side for a positively oriented tet.
  return static_cast<int>(CGAL::side_of_oriented_sphere(P(a), P(b), P(c), P(d), P(e)));
}

void solidAngleTerms(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& num, double& den)
{
  const Vec3 r1 = sub(b, a), r2 = sub(c, a), r3 = sub(d, a);
  const double l1 = norm(r1), l2 = norm(r2), l3 = norm(r3);
  if (l1 == 0.0 || l2 == 0.0 || l3 == 0.0)
  {
    num = 0.0; // 2 atan2(0, 1) = 0
    den = 1.0;
    return;
  }
  num = std::fabs(dot(r1, cross(r2, r3)));
  den = l1 * l2 * l3 + dot(r1, r2) * l3 + dot(r1, r3) * l2 + dot(r2, r3) * l1;
}

namespace
{
#if defined(TETVIZ_HAVE_LIBMVEC)
// glibc's vector math (x86_64 vector function ABI, "d": AVX2, 4 lanes);
// each lane is computed on its own (special inputs fall back to the scalar
// function for that lane only), so a value does not depend on its batch.
extern "C" __m256d _ZGVdN4vv_atan2(__m256d, __m256d);

__attribute__((target("avx2"))) void halfAnglesAvx2(const double* y, const double* x, double* out, std::size_t n)
{
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(out + i, _ZGVdN4vv_atan2(_mm256_loadu_pd(y + i), _mm256_loadu_pd(x + i)));
  if (i < n)
  {
    double yy[4] = { 0.0, 0.0, 0.0, 0.0 }, xx[4] = { 1.0, 1.0, 1.0, 1.0 }, oo[4];
    for (std::size_t k = i; k < n; ++k)
      yy[k - i] = y[k], xx[k - i] = x[k];
    _mm256_storeu_pd(oo, _ZGVdN4vv_atan2(_mm256_loadu_pd(yy), _mm256_loadu_pd(xx)));
    for (std::size_t k = i; k < n; ++k)
      out[k] = oo[k - i];
  }
}

const bool kVectorAtan2 = [] {
  __builtin_cpu_init(); // may run before libgcc's own constructor
  return __builtin_cpu_supports("avx2") != 0;
}();
#endif
} // namespace

void solidAnglesFromTerms(const double* num, const double* den, double* omega, std::size_t n)
{
#if defined(TETVIZ_HAVE_LIBMVEC)
  if (kVectorAtan2)
  {
    halfAnglesAvx2(num, den, omega, n);
  }
  else
#endif
  {
    for (std::size_t i = 0; i < n; ++i)
      omega[i] = std::atan2(num[i], den[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    omega[i] *= 2.0;
    if (omega[i] < 0.0)
      omega[i] += 4.0 * M_PI;
  }
}

double solidAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  double num, den, omega;
  solidAngleTerms(a, b, c, d, num, den);
  solidAnglesFromTerms(&num, &den, &omega, 1);
  return omega;
}

bool tetGradient(const std::array<Vec3, 4>& p, const std::array<double, 4>& f, Vec3& grad)
{
  // Solve [e1;e2;e3] g = [f1-f0; f2-f0; f3-f0] by Cramer's rule.
  const Vec3 e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]), e3 = sub(p[3], p[0]);
  const Vec3 c23 = cross(e2, e3), c31 = cross(e3, e1), c12 = cross(e1, e2);
  const double det = dot(e1, c23);
  // degenerate: |det| <= 1e-14 |e1| |e2| |e3|, compared squared (no square
  // root) while both sides are normal numbers
  const double rhs = 1e-28 * (dot(e1, e1) * dot(e2, e2) * dot(e3, e3));
  const bool flat = rhs >= std::numeric_limits<double>::min() && rhs <= std::numeric_limits<double>::max()
    ? det * det <= rhs
    : std::fabs(det) <= 1e-14 * (norm(e1) * norm(e2) * norm(e3));
  if (det == 0.0 || !std::isfinite(det) || flat)
  {
    grad = { 0.0, 0.0, 0.0 };
    return false;
  }
  const double d1 = f[1] - f[0], d2 = f[2] - f[0], d3 = f[3] - f[0];
  // g = (d1 * (e2 x e3) + d2 * (e3 x e1) + d3 * (e1 x e2)) / det
  for (int k = 0; k < 3; ++k)
  {
    grad[k] = (d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det;
  }
  return true;
}

double totalVolume(const MeshView& mesh)
{
  double v = 0.0;
  for (Id t = 0; t < mesh.numberOfTets(); ++t)
  {
    const auto c = mesh.corners(t);
    v += signedVolume(c[0], c[1], c[2], c[3]);
  }
  return v;
}

} // namespace tetviz
