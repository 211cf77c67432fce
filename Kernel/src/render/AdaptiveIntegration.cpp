// The reference renderer's segment integral (PointTransferFunction.h):
// adaptive Gauss-Kronrod (7/15) quadrature of the emission and of the optical
// depth, the depth at the Kronrod nodes from the interpolant of the
// extinction on the same nodes.
#include "tetviz/render/PointTransferFunction.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tetviz
{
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

constexpr int kNodes = 15;

/// The 15 Kronrod nodes in increasing order with their Kronrod and Gauss
/// weights (0 at the nodes of the Kronrod extension), and the matrix
/// W[i][j] = int_{-1}^{x_i} l_j(x) dx of the Lagrange basis l_j on the
/// nodes: the integral from -1 to x_i of the degree-14 interpolant of values
/// v_j is sum_j W[i][j] v_j.
struct KronrodRule
{
  double x[kNodes], wk[kNodes], wg[kNodes];
  double W[kNodes][kNodes];

  KronrodRule()
  {
    for (int i = 0; i < 8; ++i)
    {
      // i = 0..6: -kXgk[i] (increasing); i = 7: 0.
      this->x[i] = -kXgk[i];
      this->wk[i] = kWgk[i];
      this->wg[i] = (i % 2 == 1) ? kWg[i / 2] : 0.0;
      this->x[kNodes - 1 - i] = kXgk[i];
      this->wk[kNodes - 1 - i] = kWgk[i];
      this->wg[kNodes - 1 - i] = this->wg[i];
    }
    this->x[7] = 0.0;
    this->wg[7] = kWg[3];
    // 16-point Gauss-Legendre on [-1, 1] (exact to degree 31), by Newton.
    constexpr int G = 16;
    long double gx[G], gw[G];
    for (int i = 0; i < G; ++i)
    {
      long double z = std::cos(3.141592653589793238462643383279L * (i + 0.75L) / (G + 0.5L)), pp = 0;
      for (int it = 0; it < 100; ++it)
      {
        long double p1 = 1, p2 = 0;
        for (int j = 0; j < G; ++j)
        {
          const long double p3 = p2;
          p2 = p1;
          p1 = ((2.0L * j + 1) * z * p2 - j * p3) / (j + 1);
        }
        pp = G * (z * p1 - p2) / (z * z - 1);
        const long double dz = p1 / pp;
        z -= dz;
        if (std::fabs(static_cast<double>(dz)) < 1e-19)
          break;
      }
      gx[i] = z;
      gw[i] = 2.0L / ((1 - z * z) * pp * pp);
    }
    for (int i = 0; i < kNodes; ++i)
    {
      const long double a = -1.0L, b = this->x[i];
      for (int j = 0; j < kNodes; ++j)
      {
        long double sum = 0;
        for (int g = 0; g < G; ++g)
        {
          const long double t = 0.5L * (a + b) + 0.5L * (b - a) * gx[g];
          long double l = 1;
          for (int k = 0; k < kNodes; ++k)
          {
            if (k != j)
            {
              l *= (t - this->x[k]) / (static_cast<long double>(this->x[j]) - this->x[k]);
            }
          }
          sum += gw[g] * l;
        }
        this->W[i][j] = static_cast<double>(0.5L * (b - a) * sum);
      }
    }
  }
};

const KronrodRule& rule()
{
  static const KronrodRule r;
  return r;
}

/// One piece of a segment: the scalar at fraction u of the segment is
/// s0 + u (s1 - s0), the ray parameter t = (u - u0) length from the piece's
/// front; no kink inside, not opaque.
struct Piece
{
  const PointTransferFunction* f;
  double s0, s1, length, u0, invUnit;
  bool accumulated;
  long long evals = 0;

  void at(double t, double rgb[3], double& tau)
  {
    const double u = this->u0 + t / this->length;
    double a;
    this->f->evaluate(this->s0 + u * (this->s1 - this->s0), rgb, a);
    ++this->evals;
    double e = a > 0.0 ? a : 0.0;
    if (this->accumulated)
    {
      // Not opaque here (the piece ends where a reaches kOpaqueOpacity): the
      // clamp only catches rounding at that end.
      e = -std::log1p(-std::min(e, kOpaqueOpacity));
    }
    tau = e * this->invUnit;
  }

  /// Adds the emission over [a, b] (from the piece's front, not yet
  /// attenuated by what lies before it) to out, given the optical depth Da
  /// at a; returns the depth at b.
  double interval(double a, double b, double Da, double tol, int depth, double out[3])
  {
    const KronrodRule& R = rule();
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    double tau[kNodes], col[kNodes][3];
    for (int i = 0; i < kNodes; ++i)
    {
      this->at(m + h * R.x[i], col[i], tau[i]);
    }
    double K[3] = { 0, 0, 0 }, Gs[3] = { 0, 0, 0 }, dK = 0, dG = 0;
    for (int i = 0; i < kNodes; ++i)
    {
      double Di = 0.0;
      for (int j = 0; j < kNodes; ++j)
      {
        Di += R.W[i][j] * tau[j];
      }
      const double w = tau[i] * std::exp(-(Da + h * Di));
      for (int c = 0; c < 3; ++c)
      {
        K[c] += R.wk[i] * col[i][c] * w;
        Gs[c] += R.wg[i] * col[i][c] * w;
      }
      dK += R.wk[i] * tau[i];
      dG += R.wg[i] * tau[i];
    }
    // A depth error d changes the colour behind a by at most exp(-Da) d.
    const double depthErr = std::exp(-Da) * std::fabs(dK - dG) * h;
    double err = depthErr;
    for (int c = 0; c < 3; ++c)
    {
      err = std::max(err, std::fabs(K[c] - Gs[c]) * h + depthErr);
    }
    // Below 1e-10 of the interval's own contribution the difference is
    // rounding noise (near a = 1, 1 - a loses digits: relative noise
    // 1e-16 / (1 - a) in tau); halving cannot reduce it while the tolerance
    // halves each level.
    double scale = std::exp(-Da) * std::fabs(dK) * h;
    for (int c = 0; c < 3; ++c)
    {
      scale = std::max(scale, std::fabs(K[c]) * h);
    }
    if (err <= tol || err <= 1e-10 * scale || depth >= 40 || !(m > a && m < b))
    {
      for (int c = 0; c < 3; ++c)
      {
        out[c] += K[c] * h;
      }
      return Da + dK * h;
    }
    const double Dm = this->interval(a, m, Da, 0.5 * tol, depth + 1, out);
    return this->interval(m, b, Dm, 0.5 * tol, depth + 1, out);
  }
};
} // namespace

NodeListFunction::NodeListFunction(const TransferFunction& tf)
  : Tf(&tf)
{
  for (const auto& n : tf.colorNodes())
  {
    this->Kinks.push_back(n.x);
  }
  for (const auto& n : tf.opacityNodes())
  {
    this->Kinks.push_back(n.x);
  }
  std::sort(this->Kinks.begin(), this->Kinks.end());
  this->Kinks.erase(std::unique(this->Kinks.begin(), this->Kinks.end()), this->Kinks.end());
}

void NodeListFunction::evaluate(double s, double rgb[3], double& a) const
{
  const auto c = this->Tf->color(s);
  rgb[0] = c[0];
  rgb[1] = c[1];
  rgb[2] = c[2];
  a = this->Tf->opacity(s);
}

SegmentColor integrateSegmentAdaptive(const PointTransferFunction& f, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations)
{
  SegmentColor acc;
  if (!(length > 0.0))
  {
    return acc;
  }
  // Fractions along the segment where the scalar crosses a kink.
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  std::vector<double> us;
  us.push_back(0.0);
  for (double x : f.kinks())
  {
    if (x > lo && x < hi)
    {
      us.push_back((x - s0) / (s1 - s0));
    }
  }
  us.push_back(1.0);
  std::sort(us.begin(), us.end());
  const bool accumulated = f.opacityModel() == OpacityModel::Accumulated;
  const double tolPiece = tolerance / static_cast<double>(us.size() - 1);
  long long evals = 0;
  auto sAt = [&](double u) { return s0 + u * (s1 - s0); };
  auto opaqueAt = [&](double u, double rgb[3]) {
    double a;
    f.evaluate(sAt(u), rgb, a);
    ++evals;
    return accumulated && opaqueOpacity(a);
  };

  for (std::size_t k = 0; k + 1 < us.size(); ++k)
  {
    const double ua = us[k];
    double ub = us[k + 1];
    if (!((ub - ua) * length > 0.0))
    {
      continue;
    }
    bool opaqueBack = false;
    double cOpaque[3] = { 0, 0, 0 };
    if (accumulated)
    {
      // a is monotone on the piece; probe just inside both ends (at a kink
      // itself a function may jump: clamping off at the end of its range).
      const double e = 1e-9 * (ub - ua);
      double c[3];
      if (opaqueAt(ua + e, c))
      {
        // Opaque from the front: the ray stops with the colour there.
        for (int j = 0; j < 3; ++j)
        {
          acc.rgb[j] += acc.transmittance * c[j];
        }
        acc.transmittance = 0.0;
        ++acc.pieces;
        break;
      }
      if (opaqueAt(ub - e, c))
      {
        // a reaches kOpaqueOpacity inside: bisection for where.
        double uo = ua + e, u1 = ub - e;
        for (int it = 0; it < 200 && u1 - uo > 1e-15 * (ub - ua); ++it)
        {
          const double um = 0.5 * (uo + u1);
          if (!(um > uo && um < u1))
          {
            break;
          }
          (opaqueAt(um, c) ? u1 : uo) = um;
        }
        opaqueAt(u1, cOpaque);
        ub = u1;
        opaqueBack = true;
      }
    }
    Piece p{ &f, s0, s1, length, ua, invUnitDistance, accumulated };
    double res[3] = { 0, 0, 0 };
    const double D = p.interval(0.0, (ub - ua) * length, 0.0, tolPiece, 0, res);
    evals += p.evals;
    for (int j = 0; j < 3; ++j)
    {
      acc.rgb[j] += acc.transmittance * res[j];
    }
    acc.transmittance *= std::exp(-D);
    ++acc.pieces;
    if (opaqueBack)
    {
      for (int j = 0; j < 3; ++j)
      {
        acc.rgb[j] += acc.transmittance * cOpaque[j];
      }
      acc.transmittance = 0.0;
      break;
    }
  }
  if (evaluations)
  {
    *evaluations += evals;
  }
  return acc;
}

SegmentColor integrateSegmentAdaptive(const TransferFunction& tf, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations)
{
  return integrateSegmentAdaptive(NodeListFunction(tf), s0, s1, length, invUnitDistance, tolerance, evaluations);
}

} // namespace tetviz
