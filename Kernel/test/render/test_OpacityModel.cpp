// The two optical models of TransferFunction (issue 15): Accumulated (the
// rule vtkVolumeProperty documents: tau = -ln(1 - a) / u) and Attenuation
// (tau = a / u). The piecewise-linear extinction of the Accumulated model
// against its stated bound, the closed-form answer of a constant opacity, and
// the mapper's segment integral against the reference's and a 200-point
// Gauss-Legendre integral of the exact model.
#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/render/TransferFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace tetviz;

namespace
{
TransferFunction ramp(OpacityModel m, double aMax)
{
  TransferFunction tf;
  tf.setOpacityModel(m);
  tf.addColor(0.0, 0.2, 0.6, 1.0);
  tf.addColor(1.0, 1.0, 0.4, 0.1);
  tf.addOpacity(0.0, 0.0);
  tf.addOpacity(1.0, aMax);
  tf.compile();
  return tf;
}

/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the recurrence).
void gauss(int n, std::vector<double>& x, std::vector<double>& w)
{
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i)
  {
    long double z = std::cos(3.141592653589793238462643383279L * (i + 0.75L) / (n + 0.5L)), pp = 0;
    for (int it = 0; it < 100; ++it)
    {
      long double p1 = 1, p2 = 0;
      for (int j = 0; j < n; ++j)
      {
        const long double p3 = p2;
        p2 = p1;
        p1 = ((2.0L * j + 1) * z * p2 - j * p3) / (j + 1);
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      const long double dz = p1 / pp;
      z -= dz;
      if (std::fabs(static_cast<double>(dz)) < 1e-19)
        break;
    }
    x[i] = static_cast<double>(0.5L * (1 - z));
    w[i] = static_cast<double>(1.0L / ((1 - z * z) * pp * pp));
  }
}
} // namespace

TEST(OpacityModel, DefaultIsAccumulated)
{
  TransferFunction tf;
  EXPECT_EQ(tf.opacityModel(), OpacityModel::Accumulated);
  EXPECT_DOUBLE_EQ(accumulatedExtinction(0.5), std::log(2.0));
  EXPECT_EQ(accumulatedExtinction(0.0), 0.0);
  EXPECT_TRUE(std::isinf(accumulatedExtinction(1.0)));
}

// The table's extinction lies above -ln(1 - a(s)) (a chord of a convex
// function) and within the stated bound 1e-3 tau + 1e-5, checked densely;
// Attenuation keeps the opacity nodes as they are.
TEST(OpacityModel, PiecewiseLinearExtinctionWithinItsBound)
{
  for (double aMax : { 0.3, 0.9, 0.999, 1.0 })
  {
    const TransferFunction tf = ramp(OpacityModel::Accumulated, aMax);
    EXPECT_GT(tf.extinctionNodesAdded(), 0u);
    double worst = 0.0;
    for (int k = 0; k <= 200000; ++k)
    {
      const double s = k / 200000.0;
      const double a = aMax * s;
      double rgb[3], e;
      tf.eval(s, rgb, e);
      if (opaqueOpacity(a))
      {
        ASSERT_EQ(e, kOpaqueExtinction) << "s " << s << " aMax " << aMax;
        continue;
      }
      const double exact = -std::log1p(-a);
      ASSERT_GE(e, exact - 1e-12 * (1 + exact)) << "s " << s << " aMax " << aMax;
      const double bound = tf.extinctionRelativeTolerance() * exact + tf.extinctionAbsoluteTolerance();
      ASSERT_LE(e - exact, bound * (1 + 1e-9)) << "s " << s << " aMax " << aMax;
      worst = std::max(worst, (e - exact) / bound);
    }
    EXPECT_GT(worst, 0.05) << "the bound is not vacuous"; // the chord is used, not the curve
  }
  const TransferFunction att = ramp(OpacityModel::Attenuation, 0.9);
  EXPECT_EQ(att.extinctionNodesAdded(), 0u);
  EXPECT_EQ(att.breakpoints().size(), 2u);
  double rgb[3], e;
  att.eval(0.5, rgb, e);
  EXPECT_DOUBLE_EQ(e, 0.45);
}

// Constant opacity a over a length L with unit distance u: the documented
// rule gives the opacity 1 - (1 - a)^(L/u) and the colour C times it; the
// issue's case (a = 0.5, u = 0.5, L = 0.5) is exactly half the colour. Both
// integrators, both models.
TEST(OpacityModel, ConstantOpacityClosedForm)
{
  for (OpacityModel m : { OpacityModel::Accumulated, OpacityModel::Attenuation })
  {
    TransferFunction tf;
    tf.setOpacityModel(m);
    tf.addColor(0.0, 0.2, 0.6, 1.0);
    tf.addOpacity(0.0, 0.5);
    tf.compile();
    for (double L : { 0.5, 0.01, 3.0 })
    {
      const double u = 0.5;
      const double alpha =
        m == OpacityModel::Accumulated ? 1.0 - std::pow(0.5, L / u) : -std::expm1(-0.5 * L / u);
      const SegmentColor a = integrateSegment(tf, 0.3, 0.7, L, 1.0 / u);
      const SegmentColor b = integrateSegmentAdaptive(tf, 0.3, 0.7, L, 1.0 / u, 1e-12);
      EXPECT_NEAR(1.0 - a.transmittance, alpha, 1e-12);
      EXPECT_NEAR(1.0 - b.transmittance, alpha, 1e-12);
      const double c[3] = { 0.2, 0.6, 1.0 };
      for (int j = 0; j < 3; ++j)
      {
        EXPECT_NEAR(a.rgb[j], c[j] * alpha, 1e-10);
        EXPECT_NEAR(b.rgb[j], c[j] * alpha, 1e-10);
      }
    }
  }
  // a = 1 over a positive length is opaque: the front colour, no transmittance.
  TransferFunction op;
  op.addColor(0.0, 0.2, 0.6, 1.0);
  op.addOpacity(0.0, 1.0);
  op.compile();
  const SegmentColor r = integrateSegmentAdaptive(op, 0.2, 0.4, 0.05, 2.0, 1e-10);
  EXPECT_EQ(r.transmittance, 0.0);
  EXPECT_NEAR(r.rgb[1], 0.6, 1e-12);
  const SegmentColor q = integrateSegment(op, 0.2, 0.4, 0.05, 2.0);
  EXPECT_LT(q.transmittance, 1e-40);
  EXPECT_NEAR(q.rgb[1], 0.6, 1e-9);
}

// A linear scalar through the ramp (Accumulated): the mapper's closed form
// on the piecewise-linear extinction, the reference's adaptive quadrature of
// the exact extinction, and a 200-point Gauss-Legendre integral of the exact
// model (per piece of the colour, with the optical depth in closed form)
// agree within the stated bound.
TEST(OpacityModel, LinearScalarThroughARampAgainstGaussLegendre)
{
  std::vector<double> gx, gw;
  gauss(200, gx, gw);
  for (double aMax : { 0.5, 0.95 })
  {
    const TransferFunction tf = ramp(OpacityModel::Accumulated, aMax);
    for (double L : { 0.2, 1.0, 4.0 })
    {
      const double s0 = 0.05, s1 = 0.9, u = 0.5;
      // Exact: s(t) = s0 + (s1 - s0) t / L, a = aMax s, tau = -ln(1 - a) / u,
      // depth(t) = int_0^t tau by the antiderivative of -ln(1 - a(s(t))).
      const double k = aMax * (s1 - s0) / L; // da/dt
      auto depth = [&](double t) {
        const double b0 = 1 - aMax * s0, bt = b0 - k * t;
        auto F = [](double y) { return y * std::log(y) - y; };
        return (F(bt) - F(b0)) / k / u; // int_0^t -ln(b0 - k tau) dtau / u
      };
      double I[3] = { 0, 0, 0 };
      for (int i = 0; i < 200; ++i)
      {
        const double t = gx[i] * L;
        const double s = s0 + (s1 - s0) * gx[i];
        const auto c = tf.color(s);
        const double tau = -std::log1p(-aMax * s) / u;
        const double f = tau * std::exp(-depth(t)) * gw[i] * L;
        for (int j = 0; j < 3; ++j)
          I[j] += c[j] * f;
      }
      const double T = std::exp(-depth(L));
      const SegmentColor a = integrateSegment(tf, s0, s1, L, 1.0 / u);
      const SegmentColor b = integrateSegmentAdaptive(tf, s0, s1, L, 1.0 / u, 1e-12);
      // Reference: exact model; mapper: within 1e-3/e + 1e-5 L/u (colour <= 1).
      const double bound = 1e-3 / std::exp(1.0) + 1e-5 * L / u;
      EXPECT_NEAR(b.transmittance, T, 1e-10) << aMax << " " << L;
      EXPECT_NEAR(a.transmittance, T, bound) << aMax << " " << L;
      for (int j = 0; j < 3; ++j)
      {
        EXPECT_NEAR(b.rgb[j], I[j], 1e-9) << aMax << " " << L;
        EXPECT_NEAR(a.rgb[j], I[j], 2 * bound) << aMax << " " << L;
      }
      // And the models differ here (the test can tell them apart).
      const TransferFunction att = ramp(OpacityModel::Attenuation, aMax);
      EXPECT_GT(std::fabs(integrateSegment(att, s0, s1, L, 1.0 / u).transmittance - T), 1e-3);
    }
  }
}

// Opacity nodes at 1 and near 1 (issue 15): a >= kOpaqueOpacity = 1 - 1e-6 is
// opaque (the ray stops there with the colour where it enters), below it the
// extinction is -ln(1 - a) / u. An opacity peak of height `top` at s = 0.5
// (nodes (0, 0), (0.5, top), (1, 0.2)), the colour linear in s; a segment with
// s linear from s0 to s1 across the peak. a is linear in t on both sides of
// the peak, so the optical depth D(t) has a closed form, and integration by
// parts gives the exact colour: reaching the opaque point at t_c,
//   I = C(0) + C' int_0^tc T dt,
// else I = C(0) - C(L) T(L) + C' int_0^L T dt (T = exp(-D)), int T dt by
// 200-point Gauss-Legendre rules on both sides of the peak. The mapper's
// closed form on its table (within the chord bound 1e-3 / e + 1e-5 L / u),
// the reference's adaptive quadrature (to 1e-8) and this value agree: a
// node at 1 between lower ones is the case that was off by 12.3/255.
TEST(OpacityModel, OpacityNodesAtAndNearOne)
{
  std::vector<double> gx, gw;
  gauss(200, gx, gw);
  const double C0[3] = { 0.2, 0.6, 1.0 }, C1[3] = { 1.0, 0.4, 0.1 }, u = 0.5;
  for (double top : { 1.0, 0.9999995, 0.999998, 0.999, 0.9999 })
  {
    TransferFunction tf;
    tf.addColor(0.0, C0[0], C0[1], C0[2]);
    tf.addColor(1.0, C1[0], C1[1], C1[2]);
    tf.addOpacity(0.0, 0.0);
    tf.addOpacity(0.5, top);
    tf.addOpacity(1.0, 0.2);
    tf.compile();
    const bool opaque = opaqueOpacity(top);
    EXPECT_EQ(opaque, top >= 1.0 - 1e-6);
    for (double L : { 0.05, 0.5, 3.0 })
    {
      for (bool down : { false, true })
      {
        const double s0 = down ? 0.95 : 0.05, s1 = down ? 0.05 : 0.95;
        const double ds = (s1 - s0) / L; // ds/dt
        const double tp = (0.5 - s0) / ds; // the peak
        const double a0 = tf.opacity(s0), a1 = tf.opacity(s1);
        const double k1 = (top - a0) / tp, k2 = (a1 - top) / (L - tp); // da/dt on both sides
        auto G = [&](double aStart, double k, double tau) {
          auto F = [](double y) { return y * std::log(y) - y; };
          const double b0 = 1 - aStart;
          return (F(b0 - k * tau) - F(b0)) / k / u; // int_0^tau -ln(1 - a) / u
        };
        auto depth = [&](double t) { return t <= tp ? G(a0, k1, t) : G(a0, k1, tp) + G(top, k2, t - tp); };
        const double tc = opaque ? (kOpaqueOpacity - a0) / k1 : L;
        double intT = 0.0;
        const double e1 = std::min(tc, tp);
        for (int i = 0; i < 200; ++i)
        {
          intT += gw[i] * e1 * std::exp(-depth(gx[i] * e1));
          if (!opaque)
            intT += gw[i] * (L - tp) * std::exp(-depth(tp + gx[i] * (L - tp)));
        }
        const double T = opaque ? 0.0 : std::exp(-depth(L));
        double I[3];
        for (int j = 0; j < 3; ++j)
        {
          const double c0 = C0[j] + (C1[j] - C0[j]) * s0, cd = (C1[j] - C0[j]) * ds;
          I[j] = c0 + cd * intT - (opaque ? 0.0 : (c0 + cd * L) * T);
        }
        const SegmentColor a = integrateSegment(tf, s0, s1, L, 1.0 / u);
        const SegmentColor b = integrateSegmentAdaptive(tf, s0, s1, L, 1.0 / u, 1e-12);
        const double bound = 1e-3 / std::exp(1.0) + 1e-5 * L / u;
        const std::string what =
          "top " + std::to_string(top) + " L " + std::to_string(L) + (down ? " down" : " up");
        EXPECT_NEAR(b.transmittance, T, 1e-9) << what;
        EXPECT_NEAR(a.transmittance, T, bound) << what;
        if (opaque)
        {
          EXPECT_EQ(b.transmittance, 0.0) << what;
          EXPECT_LT(a.transmittance, 1e-30) << what;
        }
        for (int j = 0; j < 3; ++j)
        {
          EXPECT_NEAR(b.rgb[j], I[j], 1e-8) << what;
          EXPECT_NEAR(a.rgb[j], I[j], 2 * bound) << what;
        }
      }
    }
  }
}
