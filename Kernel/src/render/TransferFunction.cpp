#include "tetviz/render/TransferFunction.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace tetviz
{
namespace
{
template <class N>
void insertNode(std::vector<N>& v, const N& n)
{
  auto it = std::lower_bound(v.begin(), v.end(), n.x, [](const N& a, double x) { return a.x < x; });
  if (it != v.end() && it->x == n.x)
  {
    *it = n;
  }
  else
  {
    v.insert(it, n);
  }
}

/// Index i of the node segment [x_i, x_{i+1}] containing s, for a sorted node
/// list of size >= 2 and x_0 <= s <= x_{n-1}.
template <class N>
std::size_t segmentOf(const std::vector<N>& v, double s)
{
  auto it = std::upper_bound(v.begin(), v.end(), s, [](double x, const N& a) { return x < a.x; });
  std::size_t i = static_cast<std::size_t>(it - v.begin());
  i = i == 0 ? 0 : i - 1;
  return std::min(i, v.size() - 2);
}

/// The piecewise-linear function of the sorted nodes o at s (opacity, or
/// extinction per unit length): 0 for no node; outside the nodes, the end
/// value when clamped, else 0.
double nodesAt(const std::vector<TransferFunction::OpacityNode>& o, double s, bool clamp)
{
  if (o.empty())
  {
    return 0.0;
  }
  if (s < o.front().x || s > o.back().x)
  {
    if (!clamp)
    {
      return 0.0;
    }
    return s < o.front().x ? o.front().a : o.back().a;
  }
  if (o.size() == 1)
  {
    return o[0].a;
  }
  const std::size_t i = segmentOf(o, s);
  const double w = (s - o[i].x) / (o[i + 1].x - o[i].x);
  return o[i].a + w * (o[i + 1].a - o[i].a);
}
} // namespace

double accumulatedExtinction(double a)
{
  if (!(a > 0.0))
  {
    return 0.0;
  }
  if (opaqueOpacity(a))
  {
    return HUGE_VAL;
  }
  return -std::log1p(-a);
}

namespace
{
/// The extinction per unit distance the table interpolates for opacity a
/// (a below kOpaqueOpacity: finite, at most kMaxFiniteExtinction).
double tableExtinction(double a)
{
  return std::min(a > 0.0 ? -std::log1p(-std::min(a, kOpaqueOpacity)) : 0.0, kMaxFiniteExtinction);
}

/// Largest error of the chord of the convex g(a) = -ln(1 - a) over [a0, a1]
/// (a linear along s, so the chord in s is the chord in a), and g at the
/// point where it is reached.
double chordError(double a0, double a1, double& gAt)
{
  const double lo = std::min(a0, a1), hi = std::max(a0, a1);
  const double glo = tableExtinction(lo), ghi = tableExtinction(hi);
  gAt = ghi;
  if (!(hi > lo))
  {
    return 0.0;
  }
  const double m = (ghi - glo) / (hi - lo);
  // g'(a) = 1 / (1 - a) = m at the farthest point from the chord.
  double a = m > 0.0 ? 1.0 - 1.0 / m : lo;
  a = std::min(std::max(a, lo), hi);
  gAt = tableExtinction(a);
  return glo + m * (a - lo) - gAt;
}

void refine(double x0, double a0, double x1, double a1, double rel, double abs, int depth,
  std::vector<TransferFunction::OpacityNode>& out)
{
  double g;
  const double err = chordError(a0, a1, g);
  // 0.99: margin for the rounding of the chord's evaluation.
  if (err <= 0.99 * (rel * g + abs) || depth >= 64)
  {
    return;
  }
  const double xm = 0.5 * (x0 + x1), am = 0.5 * (a0 + a1);
  if (!(xm > x0 && xm < x1))
  {
    return;
  }
  refine(x0, a0, xm, am, rel, abs, depth + 1, out);
  out.push_back({ xm, tableExtinction(am) });
  refine(xm, am, x1, a1, rel, abs, depth + 1, out);
}
} // namespace

void TransferFunction::setOpacityModel(OpacityModel m)
{
  this->Model = m;
  this->Compiled = false;
}

void TransferFunction::setExtinctionTolerance(double relative, double absolute)
{
  if (!(relative >= 0.0) || !(absolute >= 0.0) || !(relative + absolute > 0.0))
  {
    throw Error("transfer function: the extinction tolerances must be non-negative, not both zero");
  }
  this->TolRel = relative;
  this->TolAbs = absolute;
  this->Compiled = false;
}

double TransferFunction::extinction(double s) const
{
  const double a = this->opacity(s);
  return this->Model == OpacityModel::Attenuation ? a : accumulatedExtinction(a);
}

double TransferFunction::extinctionNodes(double s) const
{
  return nodesAt(this->Ext, s, this->ClampOpacity);
}

void TransferFunction::addColor(double x, double r, double g, double b)
{
  insertNode(this->Colors, ColorNode{ x, r, g, b });
  this->Compiled = false;
}

void TransferFunction::addOpacity(double x, double a)
{
  insertNode(this->Opacities, OpacityNode{ x, a });
  this->Compiled = false;
}

void TransferFunction::clear()
{
  this->Colors.clear();
  this->Opacities.clear();
  this->Compiled = false;
}

void TransferFunction::setClamping(bool on)
{
  this->ClampColor = this->ClampOpacity = on;
  this->Compiled = false;
}

void TransferFunction::setColorClamping(bool on)
{
  this->ClampColor = on;
  this->Compiled = false;
}

void TransferFunction::setOpacityClamping(bool on)
{
  this->ClampOpacity = on;
  this->Compiled = false;
}

std::array<double, 3> TransferFunction::color(double s) const
{
  const auto& c = this->Colors;
  if (c.empty())
  {
    return { 0.0, 0.0, 0.0 };
  }
  if (s < c.front().x || s > c.back().x)
  {
    if (!this->ClampColor)
    {
      return { 0.0, 0.0, 0.0 };
    }
    const ColorNode& e = s < c.front().x ? c.front() : c.back();
    return { e.r, e.g, e.b };
  }
  if (c.size() == 1)
  {
    return { c[0].r, c[0].g, c[0].b };
  }
  const std::size_t i = segmentOf(c, s);
  const ColorNode& a = c[i];
  const ColorNode& b = c[i + 1];
  const double w = (s - a.x) / (b.x - a.x);
  return { a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b) };
}

double TransferFunction::opacity(double s) const
{
  return nodesAt(this->Opacities, s, this->ClampOpacity);
}

bool TransferFunction::sameTable(const TransferFunction& o) const
{
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  };
  return this->Compiled && o.Compiled && same(this->X, o.X) && same(this->PieceVal, o.PieceVal) &&
    same(this->PieceX0, o.PieceX0) && same(this->PieceInvW, o.PieceInvW);
}

double TransferFunction::maxOpacity() const
{
  double m = 0.0;
  for (const auto& n : this->Opacities)
  {
    m = std::max(m, n.a);
  }
  return m;
}

void TransferFunction::compile()
{
  if (this->Colors.empty())
  {
    throw Error("transfer function: the colour function has no node");
  }
  if (this->Opacities.empty())
  {
    throw Error("transfer function: the opacity function has no node");
  }
  for (const auto& n : this->Colors)
  {
    if (!std::isfinite(n.x) || !std::isfinite(n.r) || !std::isfinite(n.g) || !std::isfinite(n.b))
    {
      throw Error("transfer function: a colour node is not finite");
    }
    if (n.r < 0 || n.g < 0 || n.b < 0)
    {
      throw Error("transfer function: negative colour at x = " + std::to_string(n.x));
    }
  }
  for (const auto& n : this->Opacities)
  {
    if (!std::isfinite(n.x) || !std::isfinite(n.a))
    {
      throw Error("transfer function: an opacity node is not finite");
    }
    if (n.a < 0)
    {
      throw Error("transfer function: negative opacity at x = " + std::to_string(n.x));
    }
  }

  // The extinction nodes.
  this->Ext.clear();
  this->ExtAdded = 0;
  if (this->Model == OpacityModel::Attenuation)
  {
    this->Ext = this->Opacities;
  }
  else
  {
    // Stretches where a >= kOpaqueOpacity are opaque: a breakpoint where a
    // crosses it; their nodes only mark breakpoints (an opaque piece's value
    // is kOpaqueExtinction: opacityOn() below).
    const auto& o = this->Opacities;
    for (std::size_t i = 0; i < o.size(); ++i)
    {
      if (i > 0)
      {
        const std::size_t before = this->Ext.size();
        const double x0 = o[i - 1].x, a0 = o[i - 1].a, x1 = o[i].x, a1 = o[i].a;
        const bool op0 = opaqueOpacity(a0), op1 = opaqueOpacity(a1);
        if (op0 != op1)
        {
          const double xc = x0 + (kOpaqueOpacity - a0) / (a1 - a0) * (x1 - x0);
          if (xc > x0 && xc < x1)
          {
            if (!op0)
            {
              refine(x0, a0, xc, kOpaqueOpacity, this->TolRel, this->TolAbs, 0, this->Ext);
            }
            this->Ext.push_back({ xc, kMaxFiniteExtinction });
            if (op0)
            {
              refine(xc, kOpaqueOpacity, x1, a1, this->TolRel, this->TolAbs, 0, this->Ext);
            }
          }
          else
          {
            refine(x0, std::min(a0, kOpaqueOpacity), x1, std::min(a1, kOpaqueOpacity), this->TolRel, this->TolAbs,
              0, this->Ext);
          }
        }
        else if (!op0)
        {
          refine(x0, a0, x1, a1, this->TolRel, this->TolAbs, 0, this->Ext);
        }
        this->ExtAdded += this->Ext.size() - before;
      }
      this->Ext.push_back({ o[i].x, tableExtinction(o[i].a) });
    }
  }

  this->X.clear();
  for (const auto& n : this->Colors)
  {
    this->X.push_back(n.x);
  }
  for (const auto& n : this->Ext)
  {
    this->X.push_back(n.x);
  }
  std::sort(this->X.begin(), this->X.end());
  this->X.erase(std::unique(this->X.begin(), this->X.end()), this->X.end());

  const std::size_t m = this->X.size();
  this->PieceVal.assign(8 * (m + 1), 0.0);
  this->PieceX0.assign(m + 1, 0.0);
  this->PieceInvW.assign(m + 1, 0.0);

  // Value of one function on piece p at abscissa x (x is an end of piece p).
  // mid is a point strictly inside the piece, telling on which side of the
  // function's range the piece lies.
  auto colorOn = [&](double mid, double x, double out[3]) {
    const auto& c = this->Colors;
    if (mid < c.front().x || mid > c.back().x)
    {
      if (!this->ClampColor)
      {
        out[0] = out[1] = out[2] = 0.0;
        return;
      }
      const ColorNode& e = mid < c.front().x ? c.front() : c.back();
      out[0] = e.r;
      out[1] = e.g;
      out[2] = e.b;
      return;
    }
    const auto v = this->color(x);
    out[0] = v[0];
    out[1] = v[1];
    out[2] = v[2];
  };
  const bool accumulated = this->Model == OpacityModel::Accumulated;
  auto opacityOn = [&](double mid, double x) {
    if (accumulated && opaqueOpacity(this->opacity(mid)))
    {
      return kOpaqueExtinction; // an opaque piece
    }
    const auto& o = this->Ext;
    if (mid < o.front().x || mid > o.back().x)
    {
      if (!this->ClampOpacity)
      {
        return 0.0;
      }
      return mid < o.front().x ? o.front().a : o.back().a;
    }
    return this->extinctionNodes(x);
  };

  for (std::size_t p = 0; p <= m; ++p)
  {
    double* v = &this->PieceVal[8 * p];
    if (p == 0 || p == m)
    {
      // Outside piece: constant.
      const double x = p == 0 ? this->X.front() : this->X.back();
      const double mid = p == 0 ? -HUGE_VAL : HUGE_VAL;
      colorOn(mid, x, v);
      v[3] = opacityOn(mid, x);
      v[4] = v[0];
      v[5] = v[1];
      v[6] = v[2];
      v[7] = v[3];
      this->PieceX0[p] = x;
      this->PieceInvW[p] = 0.0;
      continue;
    }
    const double x0 = this->X[p - 1];
    const double x1 = this->X[p];
    const double mid = 0.5 * (x0 + x1);
    colorOn(mid, x0, v);
    v[3] = opacityOn(mid, x0);
    colorOn(mid, x1, v + 4);
    v[7] = opacityOn(mid, x1);
    this->PieceX0[p] = x0;
    this->PieceInvW[p] = 1.0 / (x1 - x0);
  }
  this->Compiled = true;
}

} // namespace tetviz
