// TetViz kernel: tetGradient and solidAngleTerms over batches stored
// structure-of-arrays (Geometry.h: tetGradients, solidAngleTermsBatch), for
// the gradients of the direct contour's normals. The same operations in the
// same order as the scalar functions, lane by lane: bitwise their values.
// Compiled (target_clones, picked at load time) for AVX-512, AVX2 and the
// baseline; this file is built with -ffp-contract=off (no fused multiply-add
// where the scalar code has none) and -fno-math-errno (a vector square root;
// the value of sqrt does not depend on errno) and -fno-rounding-math (no CGAL
// here; the default rounding mode), see Kernel/CMakeLists.txt.
#include "tetviz/mesh/Geometry.h"

#include <cfloat>
#include <cmath>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(TETVIZ_NO_SIMD_CLONES)
#define TETVIZ_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TETVIZ_BATCH_CLONES
#endif

namespace tetviz
{
namespace
{

TETVIZ_BATCH_CLONES void gradientLanes(const TetBatch& b, std::size_t n, double* gx, double* gy, double* gz,
  std::int64_t* ok)
{
  const double* __restrict x0 = b.x[0];
  const double* __restrict x1 = b.x[1];
  const double* __restrict x2 = b.x[2];
  const double* __restrict x3 = b.x[3];
  const double* __restrict y0 = b.y[0];
  const double* __restrict y1 = b.y[1];
  const double* __restrict y2 = b.y[2];
  const double* __restrict y3 = b.y[3];
  const double* __restrict z0 = b.z[0];
  const double* __restrict z1 = b.z[1];
  const double* __restrict z2 = b.z[2];
  const double* __restrict z3 = b.z[3];
  const double* __restrict f0 = b.f[0];
  const double* __restrict f1 = b.f[1];
  const double* __restrict f2 = b.f[2];
  const double* __restrict f3 = b.f[3];
  double* __restrict ox = gx;
  double* __restrict oy = gy;
  double* __restrict oz = gz;
  std::int64_t* __restrict oo = ok;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i)
  {
    // tetGradient, term by term
    const double e1x = x1[i] - x0[i], e1y = y1[i] - y0[i], e1z = z1[i] - z0[i];
    const double e2x = x2[i] - x0[i], e2y = y2[i] - y0[i], e2z = z2[i] - z0[i];
    const double e3x = x3[i] - x0[i], e3y = y3[i] - y0[i], e3z = z3[i] - z0[i];
    const double c23x = e2y * e3z - e2z * e3y, c23y = e2z * e3x - e2x * e3z, c23z = e2x * e3y - e2y * e3x;
    const double c31x = e3y * e1z - e3z * e1y, c31y = e3z * e1x - e3x * e1z, c31z = e3x * e1y - e3y * e1x;
    const double c12x = e1y * e2z - e1z * e2y, c12y = e1z * e2x - e1x * e2z, c12z = e1x * e2y - e1y * e2x;
    const double det = e1x * c23x + e1y * c23y + e1z * c23z;
    const double n1 = e1x * e1x + e1y * e1y + e1z * e1z;
    const double n2 = e2x * e2x + e2y * e2y + e2z * e2z;
    const double n3 = e3x * e3x + e3y * e3y + e3z * e3z;
    const double rhs = 1e-28 * (n1 * n2 * n3);
    const bool normal = (rhs >= DBL_MIN) & (rhs <= DBL_MAX);
    const bool flatSquared = det * det <= rhs;
    const bool flatNorms = std::fabs(det) <= 1e-14 * (std::sqrt(n1) * std::sqrt(n2) * std::sqrt(n3));
    const bool flat = (normal & flatSquared) | (!normal & flatNorms);
    const bool bad = (det == 0.0) | !(std::fabs(det) <= DBL_MAX) | flat;
    const double d1 = f1[i] - f0[i], d2 = f2[i] - f0[i], d3 = f3[i] - f0[i];
    const double rx = (d1 * c23x + d2 * c31x + d3 * c12x) / det;
    const double ry = (d1 * c23y + d2 * c31y + d3 * c12y) / det;
    const double rz = (d1 * c23z + d2 * c31z + d3 * c12z) / det;
    ox[i] = bad ? 0.0 : rx;
    oy[i] = bad ? 0.0 : ry;
    oz[i] = bad ? 0.0 : rz;
    oo[i] = bad ? 0 : 1;
  }
}

TETVIZ_BATCH_CLONES void termLanes(const TetBatch& b, std::size_t n, double* num, double* den)
{
  const double* __restrict ax = b.x[0];
  const double* __restrict bx = b.x[1];
  const double* __restrict cx = b.x[2];
  const double* __restrict dx = b.x[3];
  const double* __restrict ay = b.y[0];
  const double* __restrict by = b.y[1];
  const double* __restrict cy = b.y[2];
  const double* __restrict dy = b.y[3];
  const double* __restrict az = b.z[0];
  const double* __restrict bz = b.z[1];
  const double* __restrict cz = b.z[2];
  const double* __restrict dz = b.z[3];
  double* __restrict on = num;
  double* __restrict od = den;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i)
  {
    // solidAngleTerms, term by term
    const double r1x = bx[i] - ax[i], r1y = by[i] - ay[i], r1z = bz[i] - az[i];
    const double r2x = cx[i] - ax[i], r2y = cy[i] - ay[i], r2z = cz[i] - az[i];
    const double r3x = dx[i] - ax[i], r3y = dy[i] - ay[i], r3z = dz[i] - az[i];
    const double l1 = std::sqrt(r1x * r1x + r1y * r1y + r1z * r1z);
    const double l2 = std::sqrt(r2x * r2x + r2y * r2y + r2z * r2z);
    const double l3 = std::sqrt(r3x * r3x + r3y * r3y + r3z * r3z);
    const double kx = r2y * r3z - r2z * r3y, ky = r2z * r3x - r2x * r3z, kz = r2x * r3y - r2y * r3x;
    const double v = std::fabs(r1x * kx + r1y * ky + r1z * kz);
    const double d12 = r1x * r2x + r1y * r2y + r1z * r2z;
    const double d13 = r1x * r3x + r1y * r3y + r1z * r3z;
    const double d23 = r2x * r3x + r2y * r3y + r2z * r3z;
    const double w = l1 * l2 * l3 + d12 * l3 + d13 * l2 + d23 * l1;
    const bool zero = (l1 == 0.0) | (l2 == 0.0) | (l3 == 0.0);
    on[i] = zero ? 0.0 : v;
    od[i] = zero ? 1.0 : w;
  }
}

} // namespace

void tetGradients(const TetBatch& b, std::size_t n, double* gx, double* gy, double* gz, std::int64_t* ok)
{
  gradientLanes(b, n, gx, gy, gz, ok);
}

void solidAngleTermsBatch(const TetBatch& b, std::size_t n, double* num, double* den)
{
  termLanes(b, n, num, den);
}

} // namespace tetviz
