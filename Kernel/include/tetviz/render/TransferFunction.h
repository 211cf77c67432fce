// TetViz kernel: piecewise-linear transfer functions for direct volume
// rendering (thesis section 2.3.1), the counterpart of VTK's
// vtkColorTransferFunction (RGB) + vtkPiecewiseFunction (scalar opacity).
//
// A TransferFunction maps a scalar s to a colour C(s) = (r,g,b) and an
// opacity a(s). Both are piecewise linear with their own, independent node
// sets; evaluation is in double precision. Outside the nodes' range the end
// values are kept (clamping, VTK's default) or, with clamping off, colour and
// opacity are zero (VTK's behaviour with ClampingOff).
//
// Optical models (opacityModel()):
// - Accumulated (default; the one vtkVolumeProperty documents for
//   ScalarOpacityUnitDistance, and VTK's image ray casters follow): a(s) is
//   the opacity accumulated over one unit distance, so a constant a over a
//   length L gives 1 - (1 - a)^(L/u): the extinction is
//     tau(s) = -ln(1 - a(s)) / unitDistance   (a >= kOpaqueOpacity: opaque).
//   -ln(1 - a(s)) is not linear between the opacity nodes: compile() replaces
//   it by a piecewise-linear extinction with adaptive breakpoints (the chord
//   of a convex function, bisected until its exact largest error is at most
//   extinctionRelativeTolerance() * tau + extinctionAbsoluteTolerance() per
//   unit distance; defaults 1e-3 and 1e-5), so the renderers' exact
//   piecewise-linear integration applies. The chord lies above the curve;
//   the transmittance error of a ray is then at most 1e-3 / e + 1e-5 L / u.
//   Opaque: -ln(1 - a) is infinite at a = 1, so the model is stated with a
//   bound: an opacity a >= kOpaqueOpacity = 1 - 1e-6 is opaque (infinite
//   extinction: a ray stops there, with the colour where it enters), below it
//   tau = -ln(1 - a) / u <= -ln(1e-6) / u = 13.8 / u. compile() puts a
//   breakpoint where a crosses kOpaqueOpacity; the table's extinction on an
//   opaque piece is kOpaqueExtinction = 1e12 per unit distance (a length l
//   there transmits exp(-1e12 l / u): below exp(-40) for l > 4e-11 u; the
//   reference renderer stops the ray exactly). extinction(s) evaluates the
//   exact model from the node list (+inf where opaque).
// - Attenuation (VTK's unstructured-grid integrators, e.g.
//   vtkUnstructuredGridLinearRayIntegrator): the opacity value is an
//   attenuation coefficient per ScalarOpacityUnitDistance,
//     tau(s) = a(s) / unitDistance.
// The compiled table (evalPiece, eval, pieceLine, maxOpacityOver) holds the
// extinction per unit distance, u tau(s), in its "opacity" channel. In both
// models the medium glows with intensity C(s) tau(s) (thesis 2.3.1, "absorbing
// and emitting medium" with g = C tau). Along a ray, with T(t) = exp(-int_0^t
// tau), the colour is int C tau T dt and the opacity is 1 - T(end). Because
// tau is linear in a, tau stays piecewise linear in s, so along a segment of a
// tetrahedron (where s is linear) C and tau are piecewise linear with
// breakpoints at the union of both node sets: compile() builds that union.
#pragma once

#include "tetviz/Core.h"

#include <algorithm>
#include <array>
#include <vector>

namespace tetviz
{

/// How the opacity function is read (see the top of this file).
enum class OpacityModel
{
  Accumulated, // tau = -ln(1 - a) / u (vtkVolumeProperty's documentation; default)
  Attenuation  // tau = a / u (VTK's unstructured-grid integrators)
};

/// Accumulated model: an opacity at or above this value is opaque (a_max).
inline constexpr double kOpaqueOpacity = 1.0 - 1e-6;
/// Accumulated model: the largest finite extinction per unit distance,
/// -ln(1 - kOpaqueOpacity) (13.8).
inline constexpr double kMaxFiniteExtinction = 13.815510557964274;
/// Extinction per unit distance of the compiled table's opaque pieces.
inline constexpr double kOpaqueExtinction = 1e12;

/// -ln(1 - a), the extinction per unit distance of an accumulated opacity a
/// (a >= kOpaqueOpacity: +inf, opaque; a <= 0: 0).
double accumulatedExtinction(double a);
/// Whether the accumulated opacity a is opaque (a >= kOpaqueOpacity).
inline bool opaqueOpacity(double a) { return a >= kOpaqueOpacity; }

class TransferFunction
{
public:
  struct ColorNode
  {
    double x;
    double r, g, b;
  };
  struct OpacityNode
  {
    double x;
    double a;
  };

  /// Adds a colour node; a node at the same x replaces the previous one (as
  /// vtkColorTransferFunction::AddRGBPoint does).
  void addColor(double x, double r, double g, double b);
  /// Adds an opacity node (a >= 0; values above 1 are allowed: they are
  /// attenuations); a node at the same x replaces the previous one.
  void addOpacity(double x, double a);
  void clear();
  /// Clamping on (default): outside the node range the end values are kept.
  /// Off: outside the range of a function its value is 0. setClamping sets
  /// both functions' flags.
  void setClamping(bool on);
  void setColorClamping(bool on);
  void setOpacityClamping(bool on);
  bool colorClamping() const { return this->ClampColor; }
  /// The optical model (default Accumulated).
  void setOpacityModel(OpacityModel m);
  OpacityModel opacityModel() const { return this->Model; }
  /// Accumulated model: bound of the piecewise-linear extinction's error,
  /// relative (to tau) and absolute (per unit distance).
  void setExtinctionTolerance(double relative, double absolute);
  double extinctionRelativeTolerance() const { return this->TolRel; }
  double extinctionAbsoluteTolerance() const { return this->TolAbs; }
  /// Exact extinction per unit distance at s (u tau(s)) from the node list:
  /// a(s) (Attenuation) or -ln(1 - a(s)) (Accumulated; +inf where
  /// a >= kOpaqueOpacity).
  double extinction(double s) const;
  /// Accumulated model: the opacity nodes compile() added (0 otherwise).
  std::size_t extinctionNodesAdded() const { return this->ExtAdded; }
  bool opacityClamping() const { return this->ClampOpacity; }

  const std::vector<ColorNode>& colorNodes() const { return this->Colors; }
  const std::vector<OpacityNode>& opacityNodes() const { return this->Opacities; }

  /// Direct evaluation from the node lists (binary search); needs no compile().
  std::array<double, 3> color(double s) const;
  double opacity(double s) const;

  // ---------------------------------------------------------- merged table
  /// Builds the merged breakpoint table. Throws tetviz::Error when a function
  /// has no node or a node is not finite / has a negative opacity or colour.
  /// Called automatically by the renderers; call again after changes.
  void compile();
  bool compiled() const { return this->Compiled; }

  /// Sorted union of both node sets' abscissae (distinct values).
  const std::vector<double>& breakpoints() const { return this->X; }
  /// Number of pieces: breakpoints().size() + 1. Piece p covers
  /// [x_{p-1}, x_p) with x_{-1} = -inf and x_m = +inf; pieces 0 and m are the
  /// outside ones (constant).
  int numberOfPieces() const { return static_cast<int>(this->X.size()) + 1; }
  /// The piece containing s (s exactly on a breakpoint belongs to the piece
  /// on its right).
  int pieceOf(double s) const
  {
    return static_cast<int>(std::upper_bound(this->X.begin(), this->X.end(), s) - this->X.begin());
  }
  /// Colour and opacity of piece p's linear function at s (s need not lie in
  /// the piece: the piece's affine function is extended, so both ends of a
  /// sub-segment are evaluated with the same function).
  void evalPiece(int p, double s, double rgb[3], double& opacity) const
  {
    const double* v = &this->PieceVal[8 * static_cast<std::size_t>(p)];
    const double w = (s - this->PieceX0[p]) * this->PieceInvW[p];
    rgb[0] = v[0] + w * (v[4] - v[0]);
    rgb[1] = v[1] + w * (v[5] - v[1]);
    rgb[2] = v[2] + w * (v[6] - v[2]);
    opacity = v[3] + w * (v[7] - v[3]);
  }
  /// Piece p's affine function as c(s) = c0 + (s - x0) invW cd (rgba), the
  /// same arithmetic as evalPiece().
  void pieceLine(int p, double c0[4], double cd[4], double& x0, double& invW) const
  {
    const double* v = &this->PieceVal[8 * static_cast<std::size_t>(p)];
    for (int k = 0; k < 4; ++k)
    {
      c0[k] = v[k];
      cd[k] = v[4 + k] - v[k];
    }
    x0 = this->PieceX0[p];
    invW = this->PieceInvW[p];
  }
  /// Evaluation through the merged table (same values as color()/opacity()).
  void eval(double s, double rgb[3], double& opacity) const { this->evalPiece(this->pieceOf(s), s, rgb, opacity); }

  /// Largest opacity over the scalar interval [lo, hi] (requires compile()):
  /// zero means a tetrahedron whose scalars lie in [lo, hi] is invisible.
  double maxOpacityOver(double lo, double hi) const
  {
    const int p0 = this->pieceOf(lo), p1 = this->pieceOf(hi);
    double rgb[3], a, m;
    this->evalPiece(p0, lo, rgb, m);
    this->evalPiece(p1, hi, rgb, a);
    m = std::max(m, a);
    for (int p = p0; p <= p1; ++p)
    {
      const double* v = &this->PieceVal[8 * static_cast<std::size_t>(p)];
      if (p > p0)
        m = std::max(m, v[3]); // left end X[p-1] lies in [lo, hi]
      if (p < p1)
        m = std::max(m, v[7]); // right end X[p] lies in [lo, hi]
    }
    return m;
  }

  /// True when both are compiled with the same merged table (breakpoints and
  /// pieces, bit for bit): pieceOf, evalPiece, pieceLine and maxOpacityOver
  /// then give the same numbers.
  bool sameTable(const TransferFunction& o) const;

  /// Largest opacity value of the function (0 when empty).
  double maxOpacity() const;
  /// Smallest and largest abscissa of all nodes (requires compile()).
  double firstBreakpoint() const { return this->X.front(); }
  double lastBreakpoint() const { return this->X.back(); }

private:
  std::vector<ColorNode> Colors;     // sorted by x, distinct x
  std::vector<OpacityNode> Opacities; // sorted by x, distinct x
  bool ClampColor = true;
  bool ClampOpacity = true;
  OpacityModel Model = OpacityModel::Accumulated;
  double TolRel = 1e-3, TolAbs = 1e-5;

  bool Compiled = false;
  // The extinction nodes (x, u tau) the table interpolates: the opacity
  // nodes (Attenuation) or their adaptive conversion (Accumulated).
  std::vector<OpacityNode> Ext;
  std::size_t ExtAdded = 0;
  double extinctionNodes(double s) const;
  std::vector<double> X; // merged breakpoints
  // Per piece p (0..m): r,g,b,a of the piece's affine function at its left
  // and right ends (8 values). Outside pieces are constant; with clamping
  // off a function is 0 beyond its own range, so values may jump at a
  // breakpoint, never inside a piece.
  std::vector<double> PieceVal;
  std::vector<double> PieceX0, PieceInvW; // left end and 1/width of inside pieces
};

} // namespace tetviz
