// TetViz kernel: Discontinuous Transfer Functions (thesis 4.3) and the
// surface shading model shared by the renderers.
//
// A DTF T maps a scalar to colour/opacity. It is piecewise linear with a
// finite, sorted set of C0 discontinuities d_1 < ... < d_k; at each d_i
//   lim_{v -> d_i-} T(v) = left_i,   T(d_i) = point_i,   lim_{v -> d_i+} T(v) = right_i.
// It is stored as a continuous base TransferFunction (colour and opacity
// nodes, TransferFunction.h) cut at the discontinuities: on the open interval
// between d_{i-1} and d_i ("block" i, 0 below d_1, k above d_k) T is the
// piecewise linear function through (d_{i-1}, right_{i-1}), the base nodes
// strictly inside the interval, and (d_i, left_i). blockFunction(i) is that
// interval's continuous TransferFunction (the one-sided limits at its ends);
// outside the base's node range the base's clamping rule holds.
//
// Meaning of the values (the optical model of TransferFunction.h):
// - the colour and opacity of the blocks are the volume's emission colour and
//   attenuation per unit distance, as for a continuous transfer function;
// - point_i is the colour of the isosurface at d_i, a surface of zero
//   thickness: point_i.a in [0, 1] is its opacity as a fraction (0: no
//   surface, 1: opaque), not an attenuation. It is composited, premultiplied,
//   as rgb += T a shade(point.rgb), T *= 1 - a where a ray crosses d_i.
// An isosurface inside a continuous volume is the special case left = right =
// base(d_i) (addIsosurface); a jump without a surface has point.a = 0.
//
// C1 breakpoints (thesis 4.3.1): inside a block the function has kinks at the
// base nodes. A renderer that evaluates T only at the vertices of a
// tetrahedron and interpolates the colours linearly makes the colour error
//   Q(v) = || T(f(v)) - f^T(v) ||,
// zero at the vertices and largest on one of the breakpoints crossing the
// tetrahedron. colorError() computes Q(sigma) for a tetrahedron from its four
// scalars: over the breakpoints x inside its range, the max-norm of the
// (r, g, b, a) difference, which is linear on the level-set polygon of x and
// so largest at one of its corners (the points of the tet's edges at x),
// times the thesis's opacity weight (errors on opaque points count more): the
// largest alpha 1 - exp(-a) of the two values over the same corners, an upper
// bound of the weight on the polygon. So Q(sigma) bounds the weighted error
// max_v |T(f(v)) - f^T(v)| * alpha(v) from above.
#pragma once

#include "tetviz/mesh/Geometry.h"
#include "tetviz/render/TransferFunction.h"

#include <algorithm>
#include <array>
#include <vector>

namespace tetviz
{

struct Rgba
{
  double r = 0.0, g = 0.0, b = 0.0, a = 0.0;
};

/// Shading of isosurfaces, the same in every renderer: a headlight (light at
/// the eye, along the ray), two-sided, with the normal the vertex gradients
/// (Gradient.h) interpolated linearly at the crossing point:
///   colour = c (ambient + diffuse |n.l|) + specular |n.l|^power,
/// each channel clamped to [0, 1]; l is the unit vector from the point to the
/// eye. A zero interpolated gradient is shaded as |n.l| = 1. Disabled:
/// colour = c (unshaded).
struct SurfaceShading
{
  bool enabled = false;
  double ambient = 0.25;
  double diffuse = 0.75;
  double specular = 0.0;
  double power = 20.0;

  /// Shades `c` for the (unnormalized) normal g and the ray direction d.
  void shade(const double c[3], const Vec3& g, const Vec3& d, double out[3]) const;
};

class DiscontinuousTransferFunction
{
public:
  struct Discontinuity
  {
    double x = 0.0;
    Rgba left;  // limit from below
    Rgba point; // the value at x: the isosurface's colour and opacity (a in [0,1])
    Rgba right; // limit from above
  };

  /// The continuous part (colour and opacity nodes); resets nothing else.
  void setBase(const TransferFunction& base);
  const TransferFunction& base() const { return this->Base; }
  TransferFunction& base() { this->Compiled = false; return this->Base; }

  /// A C0 discontinuity at x with explicit limits and value; one at the same
  /// x is replaced.
  void addDiscontinuity(double x, const Rgba& left, const Rgba& point, const Rgba& right);
  /// An isosurface at x with colour/opacity `surface` inside the continuous
  /// base volume: left = right = base(x) (evaluated at compile()).
  void addIsosurface(double x, const Rgba& surface);
  /// A jump from left to right at x with no surface (point = left, a = 0).
  void addJump(double x, const Rgba& left, const Rgba& right);
  void removeDiscontinuities();
  void clear();

  /// Builds the block functions. Throws tetviz::Error on a base without
  /// nodes, a non-finite value, a negative colour/opacity or a surface
  /// opacity outside [0, 1].
  void compile();
  bool compiled() const { return this->Compiled; }

  int numberOfDiscontinuities() const { return static_cast<int>(this->D.size()); }
  const std::vector<Discontinuity>& discontinuities() const { return this->D; }
  /// Sorted discontinuity abscissae (compiled).
  const std::vector<double>& values() const { return this->X; }
  /// Number of blocks: numberOfDiscontinuities() + 1.
  int numberOfBlocks() const { return static_cast<int>(this->X.size()) + 1; }
  /// The block of scalar s (s on a discontinuity belongs to the block above).
  int blockOf(double s) const;
  /// The continuous function of block k (compiled).
  const TransferFunction& blockFunction(int k) const { return this->Blocks[k]; }
  /// True when some surface has a positive opacity.
  bool hasSurfaces() const;
  /// True when the volume (every block) has zero opacity everywhere: only
  /// the isosurfaces are visible (thesis 2.2.3).
  bool surfacesOnly() const { return this->SurfacesOnly; }

  /// s, or the discontinuity within `tolerance` of it. Renderers snap the
  /// scalars at the ends of their ray segments, so that a surface lying on
  /// the faces shared by two tetrahedra (as in an explicitly split mesh,
  /// whose vertices carry the values exactly) is crossed by exactly one of
  /// the two segments whatever the rounding of the interpolation.
  double snap(double s, double tolerance) const
  {
    if (this->X.empty())
    {
      return s;
    }
    auto it = std::lower_bound(this->X.begin(), this->X.end(), s);
    if (it != this->X.end() && *it - s <= tolerance)
    {
      return *it;
    }
    if (it != this->X.begin() && s - *(it - 1) <= tolerance)
    {
      return *(it - 1);
    }
    return s;
  }

  /// T(s): the point value on a discontinuity, the block's function elsewhere.
  Rgba value(double s) const;
  /// One-sided limits (equal to value() off the discontinuities).
  Rgba leftLimit(double s) const;
  Rgba rightLimit(double s) const;
  /// The value a vertex-only renderer gives a vertex of scalar s: the block
  /// function of s's block (a vertex exactly on a discontinuity takes the
  /// right limit, as blockOf).
  Rgba vertexValue(double s) const;

  /// Colour error Q(sigma) of a tetrahedron with scalars s[4] (see above);
  /// `where` (optional) receives the breakpoint of the maximum (NaN when the
  /// error is 0). Only breakpoints strictly inside one block and strictly
  /// inside the tet's range count (C0 discontinuities are split anyway).
  double colorError(const double s[4], double* where = nullptr) const;

private:
  TransferFunction Base;
  std::vector<Discontinuity> D; // sorted by x, distinct
  std::vector<bool> Iso;        // per discontinuity: limits from the base at compile()
  bool Compiled = false;
  bool SurfacesOnly = false;
  std::vector<double> X;
  std::vector<TransferFunction> Blocks;
};

} // namespace tetviz
