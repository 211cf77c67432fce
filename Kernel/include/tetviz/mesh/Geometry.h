// TetViz kernel: geometric primitives on tetrahedra.
// Orientation uses CGAL's filtered exact predicate (Epick): the sign is exact
// for the double coordinates given, fast in the non-degenerate case.
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <array>
#include <cstddef>
#include <cstdint>

namespace tetviz
{
using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) { return { a[0] - b[0], a[1] - b[1], a[2] - b[2] }; }
inline Vec3 add(const Vec3& a, const Vec3& b) { return { a[0] + b[0], a[1] + b[1], a[2] + b[2] }; }
inline Vec3 scale(const Vec3& a, double s) { return { a[0] * s, a[1] * s, a[2] * s }; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double norm(const Vec3& a);

/// Barycentric coordinates lambda of q in the tetrahedron (a, b, c, d), in
/// double (lambda[0] for a). Returns det[b-a, c-a, d-a]; lambda is written
/// only when that is finite and non-zero.
inline double barycentricCoordinates(
  const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& q, double lambda[4])
{
  const Vec3 e1 = sub(b, a), e2 = sub(c, a), e3 = sub(d, a), r = sub(q, a);
  const Vec3 c23 = cross(e2, e3);
  const double det = dot(e1, c23);
  if (det != 0.0 && det - det == 0.0)
  {
    const double l1 = dot(r, c23) / det;
    const double l2 = dot(e1, cross(r, e3)) / det;
    const double l3 = dot(e1, cross(e2, r)) / det;
    lambda[0] = 1.0 - l1 - l2 - l3;
    lambda[1] = l1;
    lambda[2] = l2;
    lambda[3] = l3;
  }
  return det;
}

/// det[b-a, c-a, d-a] / 6 (floating point).
double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Exact sign of det[b-a, c-a, d-a]: +1, 0 or -1 (CGAL filtered predicate).
int orientationExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Exact: is e strictly inside (+1), on (0) or outside (-1) the circumsphere
/// of the positive tetrahedron (a,b,c,d)? (CGAL side_of_oriented_sphere)
int sideOfSphereExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e);

/// Solid angle (steradians) at vertex a of the tetrahedron (a,b,c,d)
/// (Van Oosterom-Strackee: 2 atan2(num, den), solidAngleTerms); 0 for a
/// degenerate tetrahedron. Bitwise solidAnglesFromTerms of the terms.
double solidAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The two terms of Van Oosterom-Strackee's formula at a: tan(omega / 2) =
/// num / den, num = |r1 . (r2 x r3)| >= 0 (num = 0, den = 1 when an edge at
/// a has length 0).
void solidAngleTerms(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& num, double& den);

/// omega[i] = 2 atan2(num[i], den[i]) (+ 4 pi if negative) for i < n: the
/// solid angles of n pairs of terms at once, each value independent of the
/// others (the same as solidAngle's, alone or in any batch). Vectorised
/// where the C library has vector math (glibc's libmvec, AVX2), otherwise
/// std::atan2; within 4 ulp of std::atan2 either way.
void solidAnglesFromTerms(const double* num, const double* den, double* omega, std::size_t n);

/// Gradient of the linear function taking f[i] at p[i]. Returns false (and a
/// zero vector) when the tetrahedron is degenerate.
bool tetGradient(const std::array<Vec3, 4>& p, const std::array<double, 4>& f, Vec3& grad);

/// A batch of tetrahedra stored structure-of-arrays: corner k of tet i at
/// (x[k][i], y[k][i], z[k][i]), its value f[k][i] (f unused by
/// solidAngleTermsBatch).
struct TetBatch
{
  const double* x[4];
  const double* y[4];
  const double* z[4];
  const double* f[4];
};

/// tetGradient of the n tets of b: (gx, gy, gz)[i] and ok[i] (1, or 0 and a
/// zero vector for a degenerate tet), bitwise tetGradient's values (vector
/// lanes where the CPU has them, chosen at load time).
void tetGradients(const TetBatch& b, std::size_t n, double* gx, double* gy, double* gz, std::int64_t* ok);

/// solidAngleTerms(a, b, c, d) of the n tets of b at their corner 0 (a =
/// corner 0, b, c, d = corners 1, 2, 3): num[i], den[i], bitwise the scalar
/// function's (vector lanes where the CPU has them).
void solidAngleTermsBatch(const TetBatch& b, std::size_t n, double* num, double* den);

/// Total signed volume of the mesh.
double totalVolume(const MeshView& mesh);

} // namespace tetviz
