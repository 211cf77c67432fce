// Transfer functions and the emission-absorption integral of one segment:
// against extended-precision integration, closed forms and each other.
#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/render/TransferFunction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace tetviz;

namespace
{
// Gauss-Legendre on [0,1] in long double (Newton on the Legendre recurrence).
void gaussLD(int n, std::vector<long double>& x, std::vector<long double>& w)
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
        p1 = ((2 * j + 1) * z * p2 - j * p3) / (j + 1);
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      const long double z1 = z;
      z = z1 - p1 / pp;
      if (std::fabs(static_cast<double>(z - z1)) < 1e-19)
        break;
    }
    x[i] = (1 - z) / 2;
    w[i] = 1 / ((1 - z * z) * pp * pp);
  }
}

/// 1 - G and G - T in long double by a 30-point rule on m sub-intervals
/// (graded for large optical depths).
void referenceWeights(long double z0, long double z1, long double& w0, long double& w1)
{
  static std::vector<long double> x, w;
  if (x.empty())
    gaussLD(30, x, w);
  const long double zmax = std::max(z0, z1);
  const int m = static_cast<int>(std::min<long double>(2000, 20 + zmax)); // sub-intervals of optical depth <= 1
  const long double d = z1 - z0, D1 = (z0 + z1) / 2;
  long double s0 = 0, s1 = 0;
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < 30; ++i)
    {
      const long double u = (k + x[i]) / m;
      const long double D = z0 * u + d * u * u / 2;
      s0 += w[i] / m * (-std::expm1(-D));
      s1 += w[i] / m * std::exp(-D) * (-std::expm1(-(D1 - D)));
    }
  w0 = s0;
  w1 = s1;
}
} // namespace

TEST(EmissionAbsorption, WeightsMatchExtendedPrecision)
{
  // Log-uniform optical depths over 17 decades, plus zeros and equal pairs.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> e(-14.0, 3.0);
  double worst0 = 0, worst1 = 0;
  for (int k = 0; k < 3000; ++k)
  {
    double z0 = std::pow(10.0, e(rng)), z1 = std::pow(10.0, e(rng));
    if (k % 10 == 0)
      z0 = 0;
    if (k % 10 == 1)
      z1 = 0;
    if (k % 10 == 2)
      z1 = z0;
    if (k % 10 == 3)
      z1 = z0 * (1 + 1e-9);
    long double r0, r1;
    referenceWeights(z0, z1, r0, r1);
    double w0, w1, T;
    pieceWeights(z0, z1, w0, w1, T);
    EXPECT_NEAR(T, std::exp(-0.5 * (z0 + z1)), 4e-16);
    if (r0 > 1e-300)
      worst0 = std::max(worst0, static_cast<double>(std::fabs((w0 - r0) / r0)));
    if (r1 > 1e-300)
      worst1 = std::max(worst1, static_cast<double>(std::fabs((w1 - r1) / r1)));
    const double g = psi(z0, z1);
    EXPECT_NEAR(g, static_cast<double>(1 - r0), kPsiRelativeError * static_cast<double>(1 - r0) + 1e-16);
  }
  EXPECT_LT(worst0, kPsiRelativeError) << "relative error of 1 - G";
  EXPECT_LT(worst1, kPsiRelativeError) << "relative error of G - T";
  std::printf("max relative error: 1-G %.3g, G-T %.3g (bound %.1g)\n", worst0, worst1, kPsiRelativeError);
}

TEST(EmissionAbsorption, ClosedFormsOfConstantAndLinearAttenuation)
{
  // Constant attenuation: G = (1 - e^-z) / z.
  for (double z : { 1e-12, 1e-6, 1e-3, 0.1, 1.0, 5.0, 50.0, 800.0 })
  {
    EXPECT_NEAR(psi(z, z), -std::expm1(-z) / z, 1e-13 * (-std::expm1(-z) / z)) << z;
  }
  // z0 = 0: G = sqrt(pi / (2 z1)) erf(sqrt(z1 / 2)).
  for (double z1 : { 1e-6, 0.01, 0.5, 2.0, 10.0, 100.0, 3000.0 })
  {
    const double expect = std::sqrt(M_PI / (2 * z1)) * std::erf(std::sqrt(z1 / 2));
    EXPECT_NEAR(psi(0.0, z1), expect, 1e-12 * expect) << z1;
  }
}

TEST(TransferFunction, MergedTableMatchesDirectEvaluation)
{
  for (bool clamp : { true, false })
  {
    TransferFunction tf;
    tf.setClamping(clamp);
    tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
    tf.addColor(0.0, 1, 0, 0);
    tf.addColor(0.7, 0, 1, 0);
    tf.addColor(2.0, 0, 0, 1);
    tf.addOpacity(-0.5, 0.0);
    tf.addOpacity(0.3, 0.9);
    tf.addOpacity(1.1, 0.2);
    tf.addOpacity(1.5, 0.6);
    tf.addColor(0.7, 0.2, 1, 0.3); // replaces the node at 0.7
    tf.compile();
    ASSERT_EQ(tf.breakpoints().size(), 7u); // -0.5 0 0.3 0.7 1.1 1.5 2
    for (int k = 0; k <= 400; ++k)
    {
      const double s = -1.0 + 3.5 * k / 400.0;
      double rgb[3], a;
      tf.eval(s, rgb, a);
      const auto c = tf.color(s);
      EXPECT_NEAR(rgb[0], c[0], 1e-15);
      EXPECT_NEAR(rgb[1], c[1], 1e-15);
      EXPECT_NEAR(rgb[2], c[2], 1e-15);
      EXPECT_NEAR(a, tf.opacity(s), 1e-15) << s;
    }
    EXPECT_DOUBLE_EQ(tf.color(0.7)[0], 0.2);
    EXPECT_DOUBLE_EQ(tf.opacity(-3.0), clamp ? 0.0 : 0.0);
    EXPECT_DOUBLE_EQ(tf.opacity(5.0), clamp ? 0.6 : 0.0);
    EXPECT_DOUBLE_EQ(tf.color(-0.2)[0], clamp ? 1.0 : 0.0);
  }
  TransferFunction empty;
  EXPECT_THROW(empty.compile(), Error);
  TransferFunction neg;
  neg.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  neg.addColor(0, 1, 1, 1);
  neg.addOpacity(0, -0.1);
  EXPECT_THROW(neg.compile(), Error);
}

TEST(EmissionAbsorption, SegmentOfConstantTransferFunction)
{
  TransferFunction tf;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addColor(0.0, 0.9, 0.5, 0.1);
  tf.addOpacity(0.0, 0.3);
  tf.compile();
  for (double L : { 1e-9, 0.01, 1.0, 10.0, 200.0 })
  {
    const double unit = 2.0;
    const SegmentColor c = integrateSegment(tf, 0.2, 0.8, L, 1.0 / unit);
    const double T = std::exp(-0.3 / unit * L), A = -std::expm1(-0.3 / unit * L);
    EXPECT_NEAR(c.transmittance, T, 1e-15);
    EXPECT_NEAR(c.rgb[0], 0.9 * A, 1e-13 * A);
    EXPECT_NEAR(c.rgb[2], 0.1 * A, 1e-13 * A);
    const SegmentColor r = integrateSegmentAdaptive(tf, 0.2, 0.8, L, 1.0 / unit, 1e-12);
    EXPECT_NEAR(r.transmittance, T, 1e-15);
    EXPECT_NEAR(r.rgb[1], 0.5 * A, 1e-11);
  }
}

TEST(EmissionAbsorption, OpacityPeakBetweenColourNodesIsHonoured)
{
  // Colour nodes only at the ends, an opacity peak in the middle: VTK's
  // integrators stop gathering opacity nodes after the first and see a zero
  // opacity here (the image is black). The exact answer: the opacity averages
  // 0.5 over s in [0,1], so T = exp(-0.5 L), and the colour is the peak's.
  TransferFunction tf;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addColor(0.0, 1, 0, 0);
  tf.addColor(1.0, 0, 0, 1);
  tf.addOpacity(0.0, 0.0);
  tf.addOpacity(0.5, 1.0);
  tf.addOpacity(1.0, 0.0);
  tf.compile();
  const double L = 3.0;
  const SegmentColor c = integrateSegment(tf, 0.0, 1.0, L, 1.0);
  EXPECT_NEAR(c.transmittance, std::exp(-0.5 * L), 1e-14);
  EXPECT_EQ(c.pieces, 2);
  // Brute force: fine midpoint rule of the ODE in long double.
  long double I[3] = { 0, 0, 0 }, T = 1;
  const int N = 2000000;
  for (int k = 0; k < N; ++k)
  {
    const long double u = (k + 0.5L) / N;
    const double s = static_cast<double>(u);
    const auto col = tf.color(s);
    const long double tau = tf.opacity(s), dt = static_cast<long double>(L) / N;
    const long double a = -std::expm1(-tau * dt);
    for (int j = 0; j < 3; ++j)
      I[j] += T * col[j] * a;
    T *= 1 - a;
  }
  EXPECT_NEAR(c.rgb[0], static_cast<double>(I[0]), 1e-7);
  EXPECT_NEAR(c.rgb[2], static_cast<double>(I[2]), 1e-7);
  EXPECT_GT(c.rgb[0], 0.2);
  EXPECT_GT(c.rgb[2], 0.2);
}

TEST(EmissionAbsorption, ExactAndAdaptiveAgreeOnRandomSegments)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    TransferFunction tf;
    tf.setClamping(trial % 3 != 0);
    const int nc = 1 + trial % 5, no = 1 + (trial / 5) % 6;
    tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
    for (int k = 0; k < nc; ++k)
      tf.addColor(4 * u01(rng) - 2, u01(rng), u01(rng), u01(rng));
    tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
    for (int k = 0; k < no; ++k)
      tf.addOpacity(4 * u01(rng) - 2, (trial % 7 == 0) ? 1e-4 * u01(rng) : 3 * u01(rng));
    tf.compile();
    const double s0 = 5 * u01(rng) - 2.5, s1 = (trial % 11 == 0) ? s0 : 5 * u01(rng) - 2.5;
    const double L = std::pow(10.0, 4 * u01(rng) - 2);
    const double inv = 1.0 / (0.1 + u01(rng));
    const SegmentColor a = integrateSegment(tf, s0, s1, L, inv);
    const SegmentColor b = integrateSegmentAdaptive(tf, s0, s1, L, inv, 1e-10);
    EXPECT_NEAR(a.transmittance, b.transmittance, 1e-13 + 1e-12 * b.transmittance) << trial;
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a.rgb[j], b.rgb[j], 2e-10) << trial << " channel " << j;
    EXPECT_EQ(a.pieces, b.pieces) << trial;
  }
}

TEST(EmissionAbsorption, LowOpacityLongPathKeepsFullPrecision)
{
  // Opacity 1e-4 per unit length (0.026/255: zero in 8 bits) over a path of
  // 1000 units cut into 10^4 segments: alpha = 1 - e^-0.1 = 0.095 (24/255).
  TransferFunction tf;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addColor(0.0, 1, 1, 1);
  tf.addOpacity(0.0, 1e-4);
  tf.addOpacity(1.0, 1e-4);
  tf.compile();
  double rgb = 0, T = 1;
  const int n = 10000;
  for (int k = 0; k < n; ++k)
  {
    const SegmentColor c = integrateSegment(tf, 0.5, 0.5, 1000.0 / n, 1.0);
    rgb += T * c.rgb[0];
    T *= c.transmittance;
  }
  EXPECT_NEAR(1 - T, -std::expm1(-0.1), 1e-12);
  EXPECT_NEAR(rgb, -std::expm1(-0.1), 1e-12);
}
