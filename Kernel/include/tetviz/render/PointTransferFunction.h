// TetViz kernel: a transfer function given point by point, the reference
// renderer's integrand (no table, no conversion, no breakpoint of its own).
//
// The reference renderer (ReferenceRenderer.h) must not share the
// projected-tetrahedra renderer's conversion of the transfer function (the
// compiled table of TransferFunction.h, the piecewise-linear extinction of
// the Accumulated model), so that a convention error there cannot hide: it
// evaluates colour C(s) and opacity a(s) where it needs them, through this
// interface, and turns a into the extinction of the optical model itself:
//   Accumulated: tau = -ln(1 - a) / u, opaque where a >= kOpaqueOpacity
//                (TransferFunction.h: the model's stated bound);
//   Attenuation: tau = a / u.
// The VTK layer implements it with vtkColorTransferFunction::GetColor and
// vtkPiecewiseFunction::GetValue (tvReferenceVolumeRenderer); the kernel's
// own adapter, NodeListFunction, evaluates a TransferFunction from its node
// lists (TransferFunction::color / opacity, never the compiled table).
//
// integrateSegmentAdaptive() integrates one ray segment (scalar linear along
// it) by adaptive Gauss-Kronrod (7/15) quadrature: the segment is cut at the
// kinks (the functions' nodes) and where a crosses kOpaqueOpacity (found by
// bisection: between two kinks a is monotone); on each sub-interval both the
// emission int C tau exp(-D) and the optical depth D = int tau are
// integrated, D at the Kronrod nodes from the degree-14 interpolant of tau
// on the same nodes (exact integration of the interpolant, no extra
// evaluation), and the interval is halved until |Kronrod - Gauss| of the
// colour plus exp(-D) times that of the depth is within its share of the
// tolerance.
#pragma once

#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/render/TransferFunction.h"

#include <vector>

namespace tetviz
{

class PointTransferFunction
{
public:
  virtual ~PointTransferFunction() = default;
  /// Colour and opacity (as given: a, before the optical model) at s. Called
  /// from several threads at once.
  virtual void evaluate(double s, double rgb[3], double& a) const = 0;
  /// Sorted abscissae where the colour or the opacity may be non-smooth or
  /// jump (the nodes of both functions). Between two consecutive ones both
  /// are smooth and the opacity is monotone.
  virtual const std::vector<double>& kinks() const = 0;
  virtual OpacityModel opacityModel() const = 0;
};

/// A TransferFunction evaluated from its node lists.
class NodeListFunction final : public PointTransferFunction
{
public:
  explicit NodeListFunction(const TransferFunction& tf);
  void evaluate(double s, double rgb[3], double& a) const override;
  const std::vector<double>& kinks() const override { return this->Kinks; }
  OpacityModel opacityModel() const override { return this->Tf->opacityModel(); }

private:
  const TransferFunction* Tf;
  std::vector<double> Kinks;
};

/// The segment of length `length` along which the scalar goes linearly from
/// s0 (front) to s1 (back), by adaptive quadrature with the absolute error
/// target `tolerance` on every colour channel and on the transmittance.
/// `evaluations` (optional) is incremented by the number of evaluate() calls.
SegmentColor integrateSegmentAdaptive(const PointTransferFunction& f, double s0, double s1, double length,
  double invUnitDistance, double tolerance, long long* evaluations = nullptr);

} // namespace tetviz
