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
//   above with G and 1 - G by Gauss-Legendre rules chosen so that the
//   relative error of G, 1 - G and G - T is below kPsiRelativeError
//   (measured against an extended-precision integration on a dense grid and
//   on random samples, see Kernel/test/test_EmissionAbsorption.cpp); T and
//   1 - T are exact to rounding (exp / expm1). Breakpoints come from the
//   transfer function's compiled merged table.
// - integrateSegmentAdaptive(): the reference renderer's, adaptive
//   Gauss-Kronrod (7/15) quadrature of int C tau exp(-int tau) dt on each
//   piece to an absolute tolerance, with the transfer function evaluated
//   from its node lists and the breakpoints found by a plain scan of them.
#pragma once

#include "tetviz/TransferFunction.h"

namespace tetviz
{

/// Bound on the relative error of psi() (and of the weights 1 - G, G - T).
inline constexpr double kPsiRelativeError = 1e-10;

/// G(z0, z1) = int_0^1 exp(-z0 u - (z1 - z0) u^2 / 2) du, for z0, z1 >= 0
/// (negative arguments are treated as 0).
double psi(double z0, double z1);

/// The weights of one linear piece: colour = c0 * w0 + c1 * w1 with
/// w0 = 1 - G, w1 = G - T, and the transmittance T. w0 + w1 = 1 - T.
void pieceWeights(double z0, double z1, double& w0, double& w1, double& T);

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
/// an absolute error target `tolerance` on each colour channel of the
/// segment (the transmittance is exact: the optical depth of a linear
/// attenuation is a quadratic). `evaluations` (optional) is incremented by
/// the number of integrand evaluations.
SegmentColor integrateSegmentAdaptive(const TransferFunction& tf, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations = nullptr);

} // namespace tetviz
