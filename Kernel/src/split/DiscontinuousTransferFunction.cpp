#include "tetviz/split/DiscontinuousTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tetviz
{

void SurfaceShading::shade(const double c[3], const Vec3& g, const Vec3& d, double out[3]) const
{
  if (!this->enabled)
  {
    out[0] = c[0];
    out[1] = c[1];
    out[2] = c[2];
    return;
  }
  const double gg = dot(g, g), dd = dot(d, d);
  double cosine = 1.0;
  if (gg > 0.0 && dd > 0.0)
  {
    cosine = std::fabs(dot(g, d)) / std::sqrt(gg * dd);
    cosine = std::min(cosine, 1.0);
  }
  const double k = this->ambient + this->diffuse * cosine;
  const double s = this->specular > 0.0 ? this->specular * std::pow(cosine, this->power) : 0.0;
  for (int i = 0; i < 3; ++i)
  {
    out[i] = std::min(1.0, std::max(0.0, c[i] * k + s));
  }
}

namespace
{
Rgba baseValue(const TransferFunction& tf, double x)
{
  const auto c = tf.color(x);
  return Rgba{ c[0], c[1], c[2], tf.opacity(x) };
}

void checkRgba(const Rgba& v, const char* what, double x, bool surface)
{
  if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b) || !std::isfinite(v.a))
  {
    throw Error(std::string("discontinuous transfer function: a ") + what + " value is not finite");
  }
  if (v.r < 0 || v.g < 0 || v.b < 0 || v.a < 0)
  {
    throw Error(std::string("discontinuous transfer function: negative ") + what + " value at x = " +
      std::to_string(x));
  }
  if (surface && v.a > 1.0)
  {
    throw Error("discontinuous transfer function: the surface opacity at x = " + std::to_string(x) +
      " must lie in [0, 1]");
  }
}

Rgba evalTf(const TransferFunction& tf, double s)
{
  double rgb[3], a;
  tf.eval(s, rgb, a);
  return Rgba{ rgb[0], rgb[1], rgb[2], a };
}
} // namespace

void DiscontinuousTransferFunction::setBase(const TransferFunction& base)
{
  this->Base = base;
  this->Compiled = false;
}

void DiscontinuousTransferFunction::addDiscontinuity(double x, const Rgba& left, const Rgba& point, const Rgba& right)
{
  Discontinuity d;
  d.x = x;
  d.left = left;
  d.point = point;
  d.right = right;
  auto it = std::lower_bound(
    this->D.begin(), this->D.end(), x, [](const Discontinuity& a, double v) { return a.x < v; });
  const std::size_t k = static_cast<std::size_t>(it - this->D.begin());
  if (it != this->D.end() && it->x == x)
  {
    *it = d;
    this->Iso[k] = false;
  }
  else
  {
    this->D.insert(it, d);
    this->Iso.insert(this->Iso.begin() + static_cast<std::ptrdiff_t>(k), false);
  }
  this->Compiled = false;
}

void DiscontinuousTransferFunction::addIsosurface(double x, const Rgba& surface)
{
  this->addDiscontinuity(x, Rgba{}, surface, Rgba{});
  auto it = std::lower_bound(
    this->D.begin(), this->D.end(), x, [](const Discontinuity& a, double v) { return a.x < v; });
  this->Iso[static_cast<std::size_t>(it - this->D.begin())] = true;
}

void DiscontinuousTransferFunction::addJump(double x, const Rgba& left, const Rgba& right)
{
  Rgba p = left;
  p.a = 0.0;
  this->addDiscontinuity(x, left, p, right);
}

void DiscontinuousTransferFunction::removeDiscontinuities()
{
  this->D.clear();
  this->Iso.clear();
  this->Compiled = false;
}

void DiscontinuousTransferFunction::clear()
{
  this->Base.clear();
  this->removeDiscontinuities();
}

void DiscontinuousTransferFunction::compile()
{
  this->Base.compile();
  const std::size_t k = this->D.size();
  this->X.resize(k);
  for (std::size_t i = 0; i < k; ++i)
  {
    Discontinuity& d = this->D[i];
    if (!std::isfinite(d.x))
    {
      throw Error("discontinuous transfer function: a discontinuity is not finite");
    }
    if (this->Iso[i])
    {
      d.left = d.right = baseValue(this->Base, d.x);
    }
    checkRgba(d.left, "left-limit", d.x, false);
    checkRgba(d.right, "right-limit", d.x, false);
    checkRgba(d.point, "surface", d.x, true);
    this->X[i] = d.x;
  }
  // Block functions: the base cut at the discontinuities.
  this->Blocks.assign(k + 1, TransferFunction());
  const auto& cn = this->Base.colorNodes();
  const auto& on = this->Base.opacityNodes();
  this->SurfacesOnly = true;
  for (std::size_t b = 0; b <= k; ++b)
  {
    TransferFunction& tf = this->Blocks[b];
    tf.setColorClamping(this->Base.colorClamping());
    tf.setOpacityClamping(this->Base.opacityClamping());
    tf.setOpacityModel(this->Base.opacityModel());
    tf.setExtinctionTolerance(this->Base.extinctionRelativeTolerance(), this->Base.extinctionAbsoluteTolerance());
    const double lo = b == 0 ? -HUGE_VAL : this->X[b - 1];
    const double hi = b == k ? HUGE_VAL : this->X[b];
    if (b > 0)
    {
      const Rgba& r = this->D[b - 1].right;
      tf.addColor(lo, r.r, r.g, r.b);
      tf.addOpacity(lo, r.a);
    }
    for (const auto& n : cn)
    {
      if (n.x > lo && n.x < hi)
      {
        tf.addColor(n.x, n.r, n.g, n.b);
      }
    }
    for (const auto& n : on)
    {
      if (n.x > lo && n.x < hi)
      {
        tf.addOpacity(n.x, n.a);
      }
    }
    if (b < k)
    {
      const Rgba& l = this->D[b].left;
      tf.addColor(hi, l.r, l.g, l.b);
      tf.addOpacity(hi, l.a);
    }
    tf.compile();
    // Opacity anywhere in the block (the interval (lo, hi) intersected with
    // what the function can reach).
    if (tf.maxOpacityOver(b == 0 ? -std::numeric_limits<double>::max() : lo,
          b == k ? std::numeric_limits<double>::max() : hi) > 0.0)
    {
      this->SurfacesOnly = false;
    }
  }
  this->Compiled = true;
}

int DiscontinuousTransferFunction::blockOf(double s) const
{
  return static_cast<int>(std::upper_bound(this->X.begin(), this->X.end(), s) - this->X.begin());
}

bool DiscontinuousTransferFunction::hasSurfaces() const
{
  for (const auto& d : this->D)
  {
    if (d.point.a > 0.0)
    {
      return true;
    }
  }
  return false;
}

Rgba DiscontinuousTransferFunction::value(double s) const
{
  auto it = std::lower_bound(this->X.begin(), this->X.end(), s);
  if (it != this->X.end() && *it == s)
  {
    return this->D[static_cast<std::size_t>(it - this->X.begin())].point;
  }
  return evalTf(this->Blocks[this->blockOf(s)], s);
}

Rgba DiscontinuousTransferFunction::leftLimit(double s) const
{
  auto it = std::lower_bound(this->X.begin(), this->X.end(), s);
  if (it != this->X.end() && *it == s)
  {
    return this->D[static_cast<std::size_t>(it - this->X.begin())].left;
  }
  return evalTf(this->Blocks[this->blockOf(s)], s);
}

Rgba DiscontinuousTransferFunction::rightLimit(double s) const
{
  return evalTf(this->Blocks[this->blockOf(s)], s);
}

Rgba DiscontinuousTransferFunction::vertexValue(double s) const
{
  return evalTf(this->Blocks[this->blockOf(s)], s);
}

double DiscontinuousTransferFunction::colorError(const double s[4], double* where) const
{
  if (where)
  {
    *where = std::numeric_limits<double>::quiet_NaN();
  }
  const double lo = std::min(std::min(s[0], s[1]), std::min(s[2], s[3]));
  const double hi = std::max(std::max(s[0], s[1]), std::max(s[2], s[3]));
  if (!(hi > lo))
  {
    return 0.0;
  }
  Rgba vv[4];
  for (int i = 0; i < 4; ++i)
  {
    vv[i] = this->vertexValue(s[i]);
  }
  const int b0 = this->blockOf(lo), b1 = this->blockOf(hi);
  double best = 0.0;
  auto weightOf = [](double a) { return -std::expm1(-std::max(a, 0.0)); };
  for (int b = b0; b <= b1; ++b)
  {
    const TransferFunction& tf = this->Blocks[b];
    for (double x : tf.breakpoints())
    {
      if (!(x > lo && x < hi))
      {
        continue;
      }
      // Only breakpoints strictly inside block b (its end nodes are the
      // discontinuities, split anyway).
      if ((b > 0 && !(x > this->X[b - 1])) || (b < static_cast<int>(this->X.size()) && !(x < this->X[b])))
      {
        continue;
      }
      const Rgba T = evalTf(tf, x);
      // The level set of x in the tet is a polygon with corners on the
      // edges that cross x; the vertex-interpolated colour is linear on it,
      // so the largest difference with T(x) (and the largest alpha) is at
      // one of those corners.
      double diff = 0.0, weight = 0.0;
      for (const auto& e : kTetEdge)
      {
        const double sa = s[e[0]], sb = s[e[1]];
        if (!((sa - x) * (sb - x) < 0.0))
        {
          continue;
        }
        const double t = (x - sa) / (sb - sa);
        const Rgba& A = vv[e[0]];
        const Rgba& B = vv[e[1]];
        const Rgba I{ A.r + t * (B.r - A.r), A.g + t * (B.g - A.g), A.b + t * (B.b - A.b), A.a + t * (B.a - A.a) };
        diff = std::max(diff, std::max(std::max(std::fabs(T.r - I.r), std::fabs(T.g - I.g)),
                                std::max(std::fabs(T.b - I.b), std::fabs(T.a - I.a))));
        weight = std::max(weight, std::max(weightOf(T.a), weightOf(I.a)));
      }
      const double q = diff * weight;
      if (q > best)
      {
        best = q;
        if (where)
        {
          *where = x;
        }
      }
    }
  }
  return best;
}

} // namespace tetviz
