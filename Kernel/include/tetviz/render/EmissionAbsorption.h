// TetViz kernel: the emission-absorption integral along one ray segment
// (thesis section 2.3.1, the density-emitter model with g = C tau).
//
// Along a segment of length L inside one tetrahedron the scalar is linear, so
// with piecewise-linear transfer functions (TransferFunction.h) the colour C
// and the attenuation tau are piecewise linear along the segment, with
// breakpoints where the scalar crosses a node of either function. On one
// piece of length l, with zeta0 = tau(front) l and zeta1 = tau(back) l
// (optical depths), u in [0,1] the position along the piece:
//
//   optical depth      D(u) = zeta0 u + (zeta1 - zeta0) u^2 / 2
//   transmittance      T    = exp(-D(1)) = exp(-(zeta0 + zeta1) / 2)
//   colour             I    = int_0^1 C(u) D'(u) exp(-D(u)) du
//                           = C(front) (1 - G) + C(back) (G - T)
//   with               G    = int_0^1 exp(-D(u)) du        (psi() below)
//
// (integration by parts, C linear; G is the "Psi" of Moreland and Angel,
// "A fast high accuracy volume renderer for unstructured data", 2004, which
// VTK's vtkUnstructuredGridLinearRayIntegrator evaluates in single precision
// through erf/Dawson fits). The pieces are composited front to back.
//
// Two evaluators are provided, deliberately independent:
// - integrateSegment(): the projected-tetrahedra renderer's, the closed form
//   above. For optical depths D = (z0 + z1)/2 <= 0.1 (most segments of a
//   fine mesh) 1 - G is the Taylor series of 1 - exp(-D(u)) integrated term
//   by term, to order 7 (the truncation bound 3 e^D D^K/(K+1)! on its
//   relative error is below 1e-11; one fixed order, no branch, so that a
//   renderer's batch of segments vectorizes), and 1 - T its own series of
//   order 10; for 0.1 < D <= 0.5 the same with orders 12 and 17; above,
//   Gauss-Legendre rules of 3 to 6
//   points (composite 8-point rules on sub-intervals of optical depth <= 2
//   beyond depth 1, stopping where exp(-40) makes the rest negligible) with
//   T and 1 - T from exp / expm1. The relative error of G, 1 - G and G - T is
//   below kPsiRelativeError: measured against an extended-precision
//   integration on 3000 log-uniform samples over 17 decades (max 2.2e-12;
//   Kernel/test/render/test_EmissionAbsorption.cpp). Breakpoints come from the
//   transfer function's compiled merged table.
// - integrateSegmentAdaptive(): the reference renderer's, adaptive
//   Gauss-Kronrod (7/15) quadrature of int C tau exp(-int tau) dt and of the
//   optical depth on each piece to an absolute tolerance, with the transfer
//   function evaluated point by point (PointTransferFunction.h: VTK's own
//   functions in tvReferenceVolumeRenderer, the node lists here) and the
//   extinction of the optical model computed there, not from the table.
#pragma once

#include "tetviz/render/TransferFunction.h"

namespace tetviz
{

/// Bound on the relative error of psi() (and of the weights 1 - G, G - T).
inline constexpr double kPsiRelativeError = 1e-10;

/// G(z0, z1) = int_0^1 exp(-z0 u - (z1 - z0) u^2 / 2) du, for z0, z1 >= 0
/// (negative arguments are treated as 0).
double psi(double z0, double z1);

/// The weights of one linear piece: colour = c0 * w0 + c1 * w1 with
/// w0 = 1 - G, w1 = G - T, and the transmittance T. w0 + w1 = 1 - T.
/// Optical depth D = (z0 + z1) / 2 <= 0.5: Taylor series of 1 - exp(-D(u))
/// integrated term by term (order 7 up to D = 0.1, 12 up to 0.5, so that
/// the truncation bound 3 e^D D^K / (K+1)! on the relative error is below
/// 1e-11; seriesWeights(), seriesWeightsDeep()); larger: Gauss-Legendre
/// rules (see the .cpp).
inline void pieceWeights(double z0, double z1, double& w0, double& w1, double& T);
void pieceWeightsQuadrature(double z0, double z1, double& w0, double& w1, double& T);

/// Colour (premultiplied, front to back) and transmittance of a segment.
struct SegmentColor
{
  double rgb[3] = { 0.0, 0.0, 0.0 };
  double transmittance = 1.0;
  int pieces = 0; // transfer-function pieces integrated
};

/// Exact integral over a segment of length `length` along which the scalar
/// goes linearly from s0 (front) to s1 (back); attenuation = opacity *
/// invUnitDistance. `tf` must be compiled.
SegmentColor integrateSegment(
  const TransferFunction& tf, double s0, double s1, double length, double invUnitDistance);

/// Reference: the same integral by adaptive Gauss-Kronrod quadrature with
/// an absolute error target `tolerance` on each colour channel and the
/// transmittance of the segment, the transfer function evaluated from its
/// node lists (PointTransferFunction.h's NodeListFunction; the overload there
/// takes any point-wise function). `evaluations` (optional) is incremented
/// by the number of evaluations.
SegmentColor integrateSegmentAdaptive(const TransferFunction& tf, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations = nullptr);

// ------------------------------------------------------------ inline part

namespace detail
{
/// Coefficients of the order-K series of 1 - G as a polynomial in z0^a z1^b
/// (a + b <= K), laid out as c[a * (K + 1) + b]:
///   1 - G = sum_{k=1..K} (-1)^(k+1)/k! M_k,  M_k = int_0^1 (z0 u + b u^2)^k du
///         = sum_j C(k,j) z0^(k-j) b^j / (k+j+1),  b = (z1 - z0)/2.
template <int K>
struct Series
{
  double c[(K + 1) * (K + 1)] = {};
  constexpr Series()
  {
    double fact = 1.0;
    for (int k = 1; k <= K; ++k)
    {
      fact *= k;
      const double sk = ((k & 1) ? 1.0 : -1.0) / fact;
      double ckj = 1.0; // C(k, j)
      for (int j = 0; j <= k; ++j)
      {
        double pow2 = 1.0;
        for (int q = 0; q < j; ++q)
          pow2 *= 2.0;
        const double base = sk * ckj / (k + j + 1) / pow2;
        double cji = 1.0; // C(j, i)
        for (int i = 0; i <= j; ++i)
        {
          // b^j = 2^-j sum_i C(j,i) z1^i (-z0)^(j-i)
          const int az = (k - j) + (j - i), bz = i;
          this->c[az * (K + 1) + bz] += base * cji * (((j - i) & 1) ? -1.0 : 1.0);
          cji = cji * (j - i) / (i + 1);
        }
        ckj = ckj * (k - j) / (j + 1);
      }
    }
  }
};

/// Estrin's scheme: sum_{i<N} c[i] x^i with pw[k] = x^(2^k), split as
/// P_lo(x) + x^m P_hi(x) (m the largest power of two below N), so the
/// dependency chain is about log2(N) multiply-adds deep instead of N (the
/// series below are latency-bound otherwise). C is double or V.
template <int N, class V, class C>
inline V estrin(const C* c, const V* pw)
{
  if constexpr (N == 1)
  {
    return V{} + c[0];
  }
  else
  {
    constexpr int m = N > 16 ? 16 : N > 8 ? 8 : N > 4 ? 4 : N > 2 ? 2 : 1;
    constexpr int k = m == 16 ? 4 : m == 8 ? 3 : m == 4 ? 2 : m == 2 ? 1 : 0;
    return estrin<m, V>(c, pw) + pw[k] * estrin<N - m, V>(c + m, pw);
  }
}

/// rows[a] = sum_b c[a (K+1) + b] z1^b for a = A..K (a compile-time loop:
/// row a has K - a + 1 terms).
template <int K, int A, class V>
inline void rowsOf(const double* c, const V* p1, V* rows)
{
  if constexpr (A <= K)
  {
    rows[A] = estrin<K - A + 1, V>(c + A * (K + 1), p1);
    rowsOf<K, A + 1>(c, p1, rows);
  }
}

/// x, x^2, x^4, x^8, x^16.
template <class V>
inline void estrinPowers(const V& x, V pw[5])
{
  pw[0] = x;
  for (int k = 1; k < 5; ++k)
    pw[k] = pw[k - 1] * pw[k - 1];
}

/// 1 - G for small optical depths: the order-K series, as a polynomial in
/// z0 whose coefficients are polynomials in z1, both levels by Estrin's
/// scheme. V is double or a GCC vector of doubles (the same arithmetic on
/// every lane).
template <int K, class V = double>
inline V oneMinusGSeries(const V& z0, const V& z1)
{
  static constexpr Series<K> S{};
  V p1[5], p0[5];
  estrinPowers(z1, p1);
  estrinPowers(z0, p0);
  V rows[K + 1];
  detail::rowsOf<K, 0>(S.c, p1, rows);
  return estrin<K + 1, V>(rows, p0);
}

/// 1 - exp(-d) = sum_{k=1..N} (-1)^(k+1) d^k / k! (N = K + 3: truncation
/// below d^(K+4)/(K+4)!, < 2e-19 in the range where it is used).
template <int N>
struct AlphaSeries
{
  double t[N + 1] = {};
  constexpr AlphaSeries()
  {
    double f = 1.0;
    for (int k = 1; k <= N; ++k)
    {
      f /= k;
      this->t[k] = (k & 1) ? f : -f;
    }
  }
};

template <int N, class V = double>
inline V alphaSeries(const V& d)
{
  static constexpr AlphaSeries<N> A{};
  V pw[5];
  estrinPowers(d, pw);
  // d (t_1 + t_2 d + ... + t_N d^(N-1))
  return d * estrin<N, V>(A.t + 1, pw);
}
} // namespace detail

/// The weights of the series tiers, without branches (so that a batch of
/// segments vectorizes), for z0, z1 >= 0 and the optical depth
/// d = (z0 + z1) / 2 in the tier's range. The truncation bound of the order-K
/// series of 1 - G is 3 e^d d^K / (K+1)! relative; 1 - T has its own series
/// of order N (truncation d^(N+1) / (N+1)! relative to d, below 1e-16):
/// - seriesWeights: d <= kSeriesDepth = 0.1, K = 7, N = 10 (8.2e-12);
/// - seriesWeightsDeep: d <= kDeepSeriesDepth = 0.5, K = 12, N = 17
///   (1.9e-13).
/// Beyond, pieceWeightsQuadrature().
inline constexpr double kSeriesDepth = 0.1;
inline constexpr double kDeepSeriesDepth = 0.5;
template <int K, int N, class V>
inline void seriesWeightsOfOrder(const V& z0, const V& z1, V& w0, V& w1, V& T)
{
  const V s = detail::oneMinusGSeries<K, V>(z0, z1);
  const V alpha = detail::alphaSeries<N, V>(0.5 * (z0 + z1));
  const V zero{};
  w0 = s < 0.0 ? zero : (s > alpha ? alpha : s);
  w1 = alpha - w0;
  T = 1.0 - alpha;
}
template <class V>
inline void seriesWeights(const V& z0, const V& z1, V& w0, V& w1, V& T)
{
  seriesWeightsOfOrder<7, 10>(z0, z1, w0, w1, T);
}
template <class V>
inline void seriesWeightsDeep(const V& z0, const V& z1, V& w0, V& w1, V& T)
{
  seriesWeightsOfOrder<12, 17>(z0, z1, w0, w1, T);
}

inline void pieceWeights(double z0, double z1, double& w0, double& w1, double& T)
{
  z0 = z0 > 0.0 ? z0 : 0.0;
  z1 = z1 > 0.0 ? z1 : 0.0;
  const double d = 0.5 * (z0 + z1);
  if (d <= kSeriesDepth)
  {
    seriesWeights(z0, z1, w0, w1, T);
  }
  else if (d <= kDeepSeriesDepth)
  {
    seriesWeightsDeep(z0, z1, w0, w1, T);
  }
  else
  {
    pieceWeightsQuadrature(z0, z1, w0, w1, T);
  }
}

} // namespace tetviz
