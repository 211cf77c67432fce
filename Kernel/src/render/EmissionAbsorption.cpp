#include "tetviz/render/EmissionAbsorption.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace tetviz
{
namespace
{
// ------------------------------------------------------------ Gauss-Legendre
// Nodes and weights on [0,1], computed once by Newton iteration on the
// Legendre polynomials (converges to rounding in a few steps).
struct GaussRule
{
  int n = 0;
  double x[16];
  double w[16];
};

GaussRule makeGauss(int n)
{
  GaussRule r;
  r.n = n;
  for (int i = 0; i < n; ++i)
  {
    long double z = std::cos(3.14159265358979323846264338327950288L * (i + 0.75L) / (n + 0.5L));
    long double pp = 0;
    for (int it = 0; it < 100; ++it)
    {
      long double p1 = 1, p2 = 0;
      for (int j = 0; j < n; ++j)
      {
        const long double p3 = p2;
        p2 = p1;
        p1 = ((2 * j + 1) * z * p2 - j * p3) / (j + 1);
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      const long double z1 = z;
      z = z1 - p1 / pp;
      if (std::fabs(static_cast<double>(z - z1)) < 1e-19)
      {
        break;
      }
    }
    r.x[i] = static_cast<double>((1 - z) / 2);
    r.w[i] = static_cast<double>(1 / ((1 - z * z) * pp * pp));
  }
  return r;
}

const GaussRule& gauss(int n)
{
  static const std::array<GaussRule, 9> rules = [] {
    std::array<GaussRule, 9> a;
    for (int k = 1; k <= 8; ++k)
    {
      a[k] = makeGauss(k);
    }
    return a;
  }();
  return rules[n];
}

// Tiers of the single-interval rules: the largest optical depth zmax of the
// piece selects the number of points. Measured maximal relative errors of
// 1 - G and G - T over a 41x41 grid of (zeta0, zeta1) in [0, h]^2 against a
// 30-point x 100-interval rule in long double (see test_EmissionAbsorption):
//   n=3, h=0.001: 4.5e-11    n=4, h=0.05: 4.7e-11 (the series cover depth <= 0.5 now)
//   n=5, h=0.3:  ~2.5e-11    n=6, h=1.0:  3.4e-11
// Above zmax = 1 the piece is cut into sub-intervals of optical depth <= 2,
// each integrated by the 8-point rule (relative error 7e-14 for G).
constexpr double kTier3 = 1e-3;
constexpr double kTier4 = 0.05;
constexpr double kTier5 = 0.3;
constexpr double kTier6 = 1.0;
constexpr double kSubDepth = 2.0;
constexpr double kNegligibleDepth = 40.0; // exp(-40) = 4.2e-18

inline double oneMinusGSingle(const GaussRule& r, double z0, double half)
{
  // 1 - G = int_0^1 -expm1(-D(u)) du, D(u) = z0 u + half u^2.
  double s = 0.0;
  for (int i = 0; i < r.n; ++i)
  {
    const double u = r.x[i];
    s -= r.w[i] * std::expm1(-(z0 + half * u) * u);
  }
  return s;
}

double psiComposite(double z0, double z1)
{
  const GaussRule& r = gauss(8);
  const double delta = z1 - z0;
  double g = 0.0;
  double u = 0.0;
  double du = 0.0; // D(u)
  for (int guard = 0; guard < 100000 && u < 1.0; ++guard)
  {
    const double zu = z0 + delta * u; // rate at u (per unit of u)
    const double grow = std::max(delta, 0.0);
    double step = 2.0 * kSubDepth / (zu + std::sqrt(zu * zu + 4.0 * grow * kSubDepth));
    if (!(step < 1.0 - u))
    {
      step = 1.0 - u;
    }
    const double a = zu * step;                       // local zeta0
    const double b = (z0 + delta * (u + step)) * step; // local zeta1
    const double half = 0.5 * (b - a);
    double local = 0.0;
    for (int i = 0; i < r.n; ++i)
    {
      const double v = r.x[i];
      local += r.w[i] * std::exp(-(a + half * v) * v);
    }
    g += std::exp(-du) * step * local;
    du += 0.5 * (a + b);
    u += step;
    if (du > kNegligibleDepth)
    {
      break;
    }
  }
  return g;
}
} // namespace


void pieceWeightsQuadrature(double z0, double z1, double& w0, double& w1, double& T)
{
  z0 = z0 > 0.0 ? z0 : 0.0;
  z1 = z1 > 0.0 ? z1 : 0.0;
  const double d1 = 0.5 * (z0 + z1);
  T = std::exp(-d1);
  const double alpha = -std::expm1(-d1);
  const double zmax = std::max(z0, z1);
  if (zmax == 0.0)
  {
    w0 = w1 = 0.0;
    return;
  }
  const double half = 0.5 * (z1 - z0);
  if (zmax <= kTier6)
  {
    const int n = zmax <= kTier3 ? 3 : zmax <= kTier4 ? 4 : zmax <= kTier5 ? 5 : 6;
    w0 = oneMinusGSingle(gauss(n), z0, half);
  }
  else
  {
    w0 = 1.0 - psiComposite(z0, z1);
  }
  w0 = std::min(std::max(w0, 0.0), alpha);
  w1 = alpha - w0;
}

double psi(double z0, double z1)
{
  z0 = z0 > 0.0 ? z0 : 0.0;
  z1 = z1 > 0.0 ? z1 : 0.0;
  if (std::max(z0, z1) <= kTier6)
  {
    double w0, w1, T;
    pieceWeights(z0, z1, w0, w1, T);
    return 1.0 - w0;
  }
  return psiComposite(z0, z1);
}

// ------------------------------------------------------------ exact segments

namespace
{
inline void compositePiece(SegmentColor& acc, const TransferFunction& tf, int piece, double sa, double sb,
  double len, double invUnit)
{
  if (!(len > 0.0))
  {
    return;
  }
  double ca[3], cb[3], oa, ob;
  tf.evalPiece(piece, sa, ca, oa);
  tf.evalPiece(piece, sb, cb, ob);
  const double z0 = std::max(oa, 0.0) * invUnit * len;
  const double z1 = std::max(ob, 0.0) * invUnit * len;
  double w0, w1, T;
  pieceWeights(z0, z1, w0, w1, T);
  const double t = acc.transmittance;
  acc.rgb[0] += t * (ca[0] * w0 + cb[0] * w1);
  acc.rgb[1] += t * (ca[1] * w0 + cb[1] * w1);
  acc.rgb[2] += t * (ca[2] * w0 + cb[2] * w1);
  acc.transmittance = t * T;
  ++acc.pieces;
}
} // namespace

SegmentColor integrateSegment(
  const TransferFunction& tf, double s0, double s1, double length, double invUnitDistance)
{
  SegmentColor acc;
  if (!(length > 0.0))
  {
    return acc;
  }
  const int p0 = tf.pieceOf(s0);
  const int p1 = tf.pieceOf(s1);
  if (p0 == p1)
  {
    compositePiece(acc, tf, p0, s0, s1, length, invUnitDistance);
    return acc;
  }
  const std::vector<double>& X = tf.breakpoints();
  const double inv = 1.0 / (s1 - s0);
  double uPrev = 0.0;
  double sPrev = s0;
  if (s1 > s0)
  {
    // Pieces p0, p0+1, ..., p1; piece p ends at X[p].
    for (int p = p0; p < p1; ++p)
    {
      const double x = X[p];
      const double u = std::min(std::max((x - s0) * inv, uPrev), 1.0);
      compositePiece(acc, tf, p, sPrev, x, (u - uPrev) * length, invUnitDistance);
      uPrev = u;
      sPrev = x;
    }
  }
  else
  {
    // Pieces p0, p0-1, ..., p1; piece p begins at X[p-1].
    for (int p = p0; p > p1; --p)
    {
      const double x = X[p - 1];
      const double u = std::min(std::max((x - s0) * inv, uPrev), 1.0);
      compositePiece(acc, tf, p, sPrev, x, (u - uPrev) * length, invUnitDistance);
      uPrev = u;
      sPrev = x;
    }
  }
  compositePiece(acc, tf, p1, sPrev, s1, (1.0 - uPrev) * length, invUnitDistance);
  return acc;
}

} // namespace tetviz
