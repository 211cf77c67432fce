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

// ------------------------------------------------------------ adaptive reference

namespace
{
// Gauss-Kronrod 7/15 on [-1,1] (the standard QUADPACK abscissae/weights).
constexpr double kXgk[8] = { 0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
  0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
  0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
  0.207784955007898467600689403773245, 0.000000000000000000000000000000000 };
constexpr double kWgk[8] = { 0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
  0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
  0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
  0.204432940075298892414161999234649, 0.209482141084727828012999174891714 };
constexpr double kWg[4] = { 0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
  0.381830050505118944950369775488975, 0.417959183673469387755102040816327 };

/// The emission integrand on one piece [0, len]: scalar linear from sa to sb,
/// transfer function evaluated from the node lists.
/// Accumulated model: optical depth (per unit distance, times the length)
/// of -ln(1 - a) with a linear from aA to aB over [0, len], integrated in
/// closed form from 0 to t: with b = 1 - a, int -ln b = -t * (mean of ln b
/// over [b(t), b(0)]) and F(y) = y ln y - y an antiderivative of ln y.
double accumulatedDepth(double aA, double aB, double len, double t)
{
  const double b0 = 1.0 - std::min(std::max(aA, 0.0), 1.0);
  const double b1 = 1.0 - std::min(std::max(aB, 0.0), 1.0);
  const double bt = b0 + (b1 - b0) * (t / len);
  const double hi = std::max(b0, bt), lo = std::min(b0, bt);
  if (!(hi > 0.0))
  {
    return t > 0.0 ? HUGE_VAL : 0.0;
  }
  auto F = [](double y) { return y > 0.0 ? y * std::log(y) - y : 0.0; };
  double meanLog;
  if (hi - lo <= 1e-6 * hi)
  {
    meanLog = std::log(0.5 * (hi + lo));
  }
  else
  {
    meanLog = (F(hi) - F(lo)) / (hi - lo);
  }
  return -t * meanLog;
}

struct PieceIntegrand
{
  const TransferFunction* tf;
  double sa, sb, len, invUnit;
  double tauA, tauB; // attenuation at both ends (linear in between; Attenuation)
  double aA = 0, aB = 0; // opacity at both ends (linear in between; Accumulated)
  bool accumulated = false;
  long long* evals;

  double depthAt(double t) const
  {
    if (accumulated)
    {
      return accumulatedDepth(aA, aB, len, t) * invUnit;
    }
    // Optical depth from the piece's front: integral of the linear
    // attenuation tauA + (tauB - tauA) t / len.
    return t * (tauA + 0.5 * (tauB - tauA) * (t / len));
  }

  void operator()(double t, double out[3]) const
  {
    const double w = t / len;
    const double s = sa + w * (sb - sa);
    const auto c = tf->color(s);
    // The exact extinction of the model, from the node list.
    const double tau = std::max(tf->extinction(s), 0.0) * invUnit;
    const double depth = this->depthAt(t);
    const double f = tau * std::exp(-depth);
    const double fs = std::isfinite(f) ? f : 0.0; // a = 1 at an isolated point
    out[0] = c[0] * fs;
    out[1] = c[1] * fs;
    out[2] = c[2] * fs;
    if (evals)
    {
      ++*evals;
    }
  }
};

void gk15(const PieceIntegrand& f, double a, double b, double res[3], double& err)
{
  const double c = 0.5 * (a + b);
  const double h = 0.5 * (b - a);
  double k[3] = { 0, 0, 0 }, g[3] = { 0, 0, 0 };
  double fc[3];
  f(c, fc);
  for (int j = 0; j < 3; ++j)
  {
    k[j] = kWgk[7] * fc[j];
    g[j] = kWg[3] * fc[j];
  }
  for (int i = 0; i < 7; ++i)
  {
    double f1[3], f2[3];
    f(c - h * kXgk[i], f1);
    f(c + h * kXgk[i], f2);
    for (int j = 0; j < 3; ++j)
    {
      k[j] += kWgk[i] * (f1[j] + f2[j]);
      if (i % 2 == 1)
      {
        g[j] += kWg[i / 2] * (f1[j] + f2[j]);
      }
    }
  }
  err = 0.0;
  for (int j = 0; j < 3; ++j)
  {
    res[j] = k[j] * h;
    err = std::max(err, std::fabs((k[j] - g[j]) * h));
  }
}

void adaptive(const PieceIntegrand& f, double a, double b, double tol, int depth, double out[3])
{
  double res[3], err;
  gk15(f, a, b, res, err);
  if (err <= tol || depth >= 40 || !(b - a > 0.0))
  {
    for (int j = 0; j < 3; ++j)
    {
      out[j] += res[j];
    }
    return;
  }
  const double m = 0.5 * (a + b);
  adaptive(f, a, m, 0.5 * tol, depth + 1, out);
  adaptive(f, m, b, 0.5 * tol, depth + 1, out);
}

/// Breakpoints of both functions strictly between lo and hi, by a plain scan.
void scanBreakpoints(const TransferFunction& tf, double lo, double hi, std::vector<double>& out)
{
  out.clear();
  for (const auto& n : tf.colorNodes())
  {
    if (n.x > lo && n.x < hi)
    {
      out.push_back(n.x);
    }
  }
  const auto& on = tf.opacityNodes();
  for (std::size_t i = 0; i < on.size(); ++i)
  {
    const auto& n = on[i];
    if (n.x > lo && n.x < hi)
    {
      out.push_back(n.x);
    }
    // Accumulated: where a crosses 1 (opaque on one side).
    if (i > 0 && tf.opacityModel() == OpacityModel::Accumulated && (on[i - 1].a < 1.0) != (n.a < 1.0))
    {
      const double xc = on[i - 1].x + (1.0 - on[i - 1].a) / (n.a - on[i - 1].a) * (n.x - on[i - 1].x);
      if (xc > lo && xc < hi)
      {
        out.push_back(xc);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}
} // namespace

SegmentColor integrateSegmentAdaptive(const TransferFunction& tf, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations)
{
  SegmentColor acc;
  if (!(length > 0.0))
  {
    return acc;
  }
  // Fractions along the segment where the scalar crosses a node.
  std::vector<double> xs;
  scanBreakpoints(tf, std::min(s0, s1), std::max(s0, s1), xs);
  std::vector<double> us;
  us.push_back(0.0);
  for (double x : xs)
  {
    us.push_back((x - s0) / (s1 - s0));
  }
  us.push_back(1.0);
  std::sort(us.begin(), us.end());

  for (std::size_t k = 0; k + 1 < us.size(); ++k)
  {
    const double ua = us[k], ub = us[k + 1];
    const double len = (ub - ua) * length;
    if (!(len > 0.0))
    {
      continue;
    }
    PieceIntegrand f;
    f.tf = &tf;
    // Ends of the piece: the node abscissa itself where the piece ends on one.
    f.sa = k == 0 ? s0 : (s1 > s0 ? xs[k - 1] : xs[xs.size() - k]);
    f.sb = k + 2 == us.size() ? s1 : (s1 > s0 ? xs[k] : xs[xs.size() - 1 - k]);
    f.len = len;
    f.invUnit = invUnitDistance;
    // The attenuation at the piece's ends, from the side of the piece (the
    // functions are continuous inside their range; with clamping off they
    // jump at the range ends, so evaluate just inside the piece).
    const double mid = 0.5 * (f.sa + f.sb);
    auto inside = [&](double s) {
      // Value of the opacity's affine function of this piece at s: evaluate
      // at two interior points and extrapolate linearly.
      const double qa = f.sa + 0.25 * (f.sb - f.sa);
      const double qb = f.sa + 0.75 * (f.sb - f.sa);
      const double va = tf.opacity(qa), vb = tf.opacity(qb);
      if (qb == qa)
      {
        return tf.opacity(mid);
      }
      return va + (s - qa) * (vb - va) / (qb - qa);
    };
    f.accumulated = tf.opacityModel() == OpacityModel::Accumulated;
    f.aA = inside(f.sa);
    f.aB = inside(f.sb);
    f.tauA = std::max(f.aA, 0.0) * invUnitDistance;
    f.tauB = std::max(f.aB, 0.0) * invUnitDistance;
    f.evals = evaluations;
    if (f.accumulated && f.aA >= 1.0 && f.aB >= 1.0)
    {
      // Opaque piece (a = 1 over a positive length): its front colour.
      const auto c = tf.color(mid);
      for (int j = 0; j < 3; ++j)
      {
        acc.rgb[j] += acc.transmittance * c[j];
      }
      acc.transmittance = 0.0;
      ++acc.pieces;
      break;
    }
    double res[3] = { 0, 0, 0 };
    adaptive(f, 0.0, len, tolerance / static_cast<double>(us.size() - 1), 0, res);
    const double T = std::exp(-f.depthAt(len));
    for (int j = 0; j < 3; ++j)
    {
      acc.rgb[j] += acc.transmittance * res[j];
    }
    acc.transmittance *= T;
    ++acc.pieces;
  }
  return acc;
}

} // namespace tetviz
