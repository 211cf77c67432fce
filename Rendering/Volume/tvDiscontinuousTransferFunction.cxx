#include "tvDiscontinuousTransferFunction.h"

#include "tvVolumeRenderingInternal.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(tvDiscontinuousTransferFunction);

struct tvDiscontinuousTransferFunction::Internals
{
  tetviz::DiscontinuousTransferFunction f;
};

tvDiscontinuousTransferFunction::tvDiscontinuousTransferFunction()
  : Internal(new Internals)
{
}

tvDiscontinuousTransferFunction::~tvDiscontinuousTransferFunction() = default;

void tvDiscontinuousTransferFunction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const auto& b = this->Internal->f.base();
  os << indent << "Base: " << b.colorNodes().size() << " colour nodes, " << b.opacityNodes().size()
     << " opacity nodes\n";
  os << indent << "Discontinuities: " << this->Internal->f.discontinuities().size() << "\n";
  for (const auto& d : this->Internal->f.discontinuities())
  {
    os << indent.GetNextIndent() << d.x << ": surface (" << d.point.r << ", " << d.point.g << ", " << d.point.b
       << ", " << d.point.a << ")\n";
  }
  os << indent << "JumpWidth: " << this->JumpWidth << "\n";
  os << indent << "Shading: " << this->Shading << " (ambient " << this->Ambient << ", diffuse " << this->Diffuse
     << ", specular " << this->Specular << ", power " << this->SpecularPower << ")\n";
}

int tvDiscontinuousTransferFunction::SetBase(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity)
{
  tetviz::TransferFunction& base = this->Internal->f.base();
  try
  {
    // The renderers' conversion (exact for piecewise-linear RGB, sampled
    // otherwise), through a temporary property.
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkColorTransferFunction> c;
    vtkNew<vtkPiecewiseFunction> o;
    if (color)
      c->DeepCopy(color);
    else
      c->AddRGBPoint(0.0, 0.0, 0.0, 0.0);
    if (opacity)
      o->DeepCopy(opacity);
    else
      o->AddPoint(0.0, 0.0);
    p->SetColor(c);
    p->SetScalarOpacity(o);
    const tvVolumeInternal::PropertyConversion conv = tvVolumeInternal::convertProperty(p, 0);
    tetviz::TransferFunction next;
    next.setColorClamping(color ? conv.tf.colorClamping() : base.colorClamping());
    next.setOpacityClamping(opacity ? conv.tf.opacityClamping() : base.opacityClamping());
    for (const auto& n : (color ? conv.tf : base).colorNodes())
      next.addColor(n.x, n.r, n.g, n.b);
    for (const auto& n : (opacity ? conv.tf : base).opacityNodes())
      next.addOpacity(n.x, n.a);
    base = next;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->Modified();
  return 1;
}

void tvDiscontinuousTransferFunction::AddBaseColor(double x, double r, double g, double b)
{
  this->Internal->f.base().addColor(x, r, g, b);
  this->Modified();
}

void tvDiscontinuousTransferFunction::AddBaseOpacity(double x, double a)
{
  this->Internal->f.base().addOpacity(x, a);
  this->Modified();
}

void tvDiscontinuousTransferFunction::RemoveBase()
{
  this->Internal->f.base().clear();
  this->Modified();
}

bool tvDiscontinuousTransferFunction::HasBase()
{
  const auto& b = this->Internal->f.base();
  return !b.colorNodes().empty() && !b.opacityNodes().empty();
}

namespace
{
tetviz::Rgba rgba(const double v[4])
{
  return tetviz::Rgba{ v[0], v[1], v[2], v[3] };
}
void put(const tetviz::Rgba& c, double v[4])
{
  v[0] = c.r;
  v[1] = c.g;
  v[2] = c.b;
  v[3] = c.a;
}
} // namespace

void tvDiscontinuousTransferFunction::AddDiscontinuity(
  double x, const double left[4], const double value[4], const double right[4])
{
  this->Internal->f.addDiscontinuity(x, rgba(left), rgba(value), rgba(right));
  this->Modified();
}

void tvDiscontinuousTransferFunction::AddIsosurface(double x, double r, double g, double b, double a)
{
  this->Internal->f.addIsosurface(x, tetviz::Rgba{ r, g, b, a });
  this->Modified();
}

void tvDiscontinuousTransferFunction::AddJump(double x, const double left[4], const double right[4])
{
  this->Internal->f.addJump(x, rgba(left), rgba(right));
  this->Modified();
}

void tvDiscontinuousTransferFunction::RemoveAllDiscontinuities()
{
  this->Internal->f.removeDiscontinuities();
  this->Modified();
}

int tvDiscontinuousTransferFunction::GetNumberOfDiscontinuities()
{
  return this->Internal->f.numberOfDiscontinuities();
}

double tvDiscontinuousTransferFunction::GetDiscontinuityValue(int i)
{
  const auto& d = this->Internal->f.discontinuities();
  return i >= 0 && i < static_cast<int>(d.size()) ? d[i].x : 0.0;
}

int tvDiscontinuousTransferFunction::GetDiscontinuity(int i, double left[4], double value[4], double right[4])
{
  if (i < 0 || i >= this->Internal->f.numberOfDiscontinuities())
  {
    return 0;
  }
  try
  {
    tetviz::DiscontinuousTransferFunction f = this->Internal->f;
    if (this->HasBase())
    {
      f.compile(); // the isosurfaces' limits come from the base
    }
    const auto& d = f.discontinuities()[i];
    put(d.left, left);
    put(d.point, value);
    put(d.right, right);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

int tvDiscontinuousTransferFunction::GetValue(double x, double out[4])
{
  try
  {
    put(this->GetKernelFunction(nullptr, tetviz::OpacityModel::Attenuation).value(x), out);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

int tvDiscontinuousTransferFunction::GetLeftLimit(double x, double out[4])
{
  try
  {
    put(this->GetKernelFunction(nullptr, tetviz::OpacityModel::Attenuation).leftLimit(x), out);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

int tvDiscontinuousTransferFunction::GetRightLimit(double x, double out[4])
{
  try
  {
    put(this->GetKernelFunction(nullptr, tetviz::OpacityModel::Attenuation).rightLimit(x), out);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

int tvDiscontinuousTransferFunction::BuildFromVTK(
  vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity, double tolerance)
{
  if (!color || !opacity || color->GetSize() == 0 || opacity->GetSize() == 0)
  {
    vtkErrorMacro("BuildFromVTK needs a colour and an opacity function with nodes");
    return 0;
  }
  // Jumps: pairs of consecutive nodes of either function closer than the
  // tolerance.
  std::vector<double> xs;
  for (int i = 0; i < color->GetSize(); ++i)
  {
    double n[6];
    color->GetNodeValue(i, n);
    xs.push_back(n[0]);
  }
  for (int i = 0; i < opacity->GetSize(); ++i)
  {
    double n[4];
    opacity->GetNodeValue(i, n);
    xs.push_back(n[0]);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<std::pair<double, double>> pairs;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k)
  {
    if (xs[k + 1] - xs[k] < tolerance)
    {
      pairs.emplace_back(xs[k], xs[k + 1]);
      ++k;
    }
  }
  auto inPair = [&](double x) {
    for (const auto& p : pairs)
      if (x == p.first || x == p.second)
        return true;
    return false;
  };
  vtkNew<vtkColorTransferFunction> c;
  vtkNew<vtkPiecewiseFunction> o;
  c->SetColorSpace(color->GetColorSpace());
  c->SetClamping(color->GetClamping());
  o->SetClamping(opacity->GetClamping());
  for (int i = 0; i < color->GetSize(); ++i)
  {
    double n[6];
    color->GetNodeValue(i, n);
    if (!inPair(n[0]))
      c->AddRGBPoint(n[0], n[1], n[2], n[3], n[4], n[5]);
  }
  for (int i = 0; i < opacity->GetSize(); ++i)
  {
    double n[4];
    opacity->GetNodeValue(i, n);
    if (!inPair(n[0]))
      o->AddPoint(n[0], n[1], n[2], n[3]);
  }
  if (c->GetSize() == 0)
    c->AddRGBPoint(pairs.empty() ? 0.0 : pairs.front().first, 0, 0, 0);
  if (o->GetSize() == 0)
    o->AddPoint(pairs.empty() ? 0.0 : pairs.front().first, 0);
  this->Internal->f.clear();
  if (!this->SetBase(c, o))
  {
    return 0;
  }
  for (const auto& p : pairs)
  {
    double l[4], r[4];
    color->GetColor(p.first, l);
    color->GetColor(p.second, r);
    l[3] = opacity->GetValue(p.first);
    r[3] = opacity->GetValue(p.second);
    this->Internal->f.addJump(0.5 * (p.first + p.second), rgba(l), rgba(r));
  }
  this->Modified();
  return 1;
}

int tvDiscontinuousTransferFunction::ConvertToVTK(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity)
{
  if (!color || !opacity)
  {
    vtkErrorMacro("ConvertToVTK needs a colour and an opacity function");
    return 0;
  }
  try
  {
    const tetviz::DiscontinuousTransferFunction f = this->GetKernelFunction(nullptr, tetviz::OpacityModel::Attenuation);
    const double w = 0.5 * this->JumpWidth;
    auto nearJump = [&](double x) {
      for (const auto& d : f.discontinuities())
        if (std::fabs(x - d.x) <= w)
          return true;
      return false;
    };
    color->RemoveAllPoints();
    opacity->RemoveAllPoints();
    color->SetColorSpaceToRGB();
    color->SetClamping(f.base().colorClamping());
    opacity->SetClamping(f.base().opacityClamping());
    for (const auto& n : f.base().colorNodes())
      if (!nearJump(n.x))
        color->AddRGBPoint(n.x, n.r, n.g, n.b);
    for (const auto& n : f.base().opacityNodes())
      if (!nearJump(n.x))
        opacity->AddPoint(n.x, n.a);
    for (const auto& d : f.discontinuities())
    {
      color->AddRGBPoint(d.x - w, d.left.r, d.left.g, d.left.b);
      color->AddRGBPoint(d.x + w, d.right.r, d.right.g, d.right.b);
      opacity->AddPoint(d.x - w, d.left.a);
      opacity->AddPoint(d.x + w, d.right.a);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

tetviz::DiscontinuousTransferFunction tvDiscontinuousTransferFunction::GetKernelFunction(
  const tetviz::TransferFunction* fallbackBase, tetviz::OpacityModel model) const
{
  tetviz::DiscontinuousTransferFunction f = this->Internal->f;
  const auto& b = f.base();
  if ((b.colorNodes().empty() || b.opacityNodes().empty()) && fallbackBase)
  {
    f.setBase(*fallbackBase);
  }
  f.base().setOpacityModel(model);
  f.compile();
  return f;
}

tetviz::SurfaceShading tvDiscontinuousTransferFunction::GetKernelShading() const
{
  tetviz::SurfaceShading s;
  s.enabled = this->Shading != 0;
  s.ambient = this->Ambient;
  s.diffuse = this->Diffuse;
  s.specular = this->Specular;
  s.power = this->SpecularPower;
  return s;
}
