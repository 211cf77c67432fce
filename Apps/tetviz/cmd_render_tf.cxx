// The transfer functions of `tetviz render`: see cmd_render_tf.h.
#include "cmd_render_tf.h"

#include "tvDiscontinuousTransferFunction.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace
{
using tvcli::Failure;
using tvcli::json;

/// An RGBA quadruple [r, g, b, a] of a DTF file.
void rgbaOf(const json& v, const std::string& file, const char* what, double out[4])
{
  if (!v.is_array() || v.size() != 4)
    throw Failure{ file + ": \"" + what + "\" must be [r, g, b, a]", 2 };
  for (int k = 0; k < 4; ++k)
  {
    out[k] = v[k].get<double>();
    if (!std::isfinite(out[k]) || out[k] < 0)
      throw Failure{ file + ": \"" + what + "\" must hold finite non-negative numbers", 2 };
  }
}

/// A value of the wrong JSON type (a string where a number belongs, ...):
/// one line naming the file, nlohmann's "[json.exception...] " prefix left out.
[[noreturn]] void wrongType(const std::string& file, const json::exception& e)
{
  std::string what = e.what();
  const auto close = what.find("] ");
  if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
    what = what.substr(close + 2);
  throw Failure{ file + ": a value of the wrong type (" + what + ")", 2 };
}

} // namespace

namespace tvrender
{
using tvcli::Failure;
using tvcli::json;

/// A vtkVolumeProperty from a transfer-function file; `info` describes it.
vtkSmartPointer<vtkVolumeProperty> loadTransferFunction(
  const TransferFunctionOptions& o, const double range[2], double diagonal, json& info)
{
  try
  {
    std::ifstream in(o.tf);
    if (!in)
      throw Failure{ "no such file: " + o.tf, 3 };
    json j;
    try
    {
      in >> j;
    }
    catch (const std::exception& e)
    {
      throw Failure{ o.tf + ": not valid JSON (" + std::string(e.what()) + ")", 2 };
    }
    auto property = vtkSmartPointer<vtkVolumeProperty>::New();
    vtkNew<vtkColorTransferFunction> color;
    vtkNew<vtkPiecewiseFunction> opacity;
    double unit = 1.0;
    const auto isPreset = [](const json& v) { return v.is_object() && v.contains("RGBPoints"); };
    auto setColorSpace = [&](std::string cs) {
      std::transform(cs.begin(), cs.end(), cs.begin(), [](unsigned char c) { return std::tolower(c); });
      if (cs == "rgb")
        color->SetColorSpaceToRGB();
      else if (cs == "hsv")
        color->SetColorSpaceToHSV();
      else if (cs == "lab" || cs == "cielab")
        color->SetColorSpaceToLab();
      else if (cs == "lab/ciede2000" || cs == "ciede2000")
        color->SetColorSpaceToLabCIEDE2000();
      else if (cs == "diverging")
        color->SetColorSpaceToDiverging();
      else if (cs == "step")
        color->SetColorSpaceToStep();
      else
        throw Failure{ o.tf + ": unknown colour space '" + cs + "'", 2 };
      info["color_space"] = cs;
    };

    if (j.is_array() || isPreset(j))
    {
      // ParaView colour-map preset(s): the points are rescaled to the data range
      // (as ParaView does when it applies a preset).
      json p;
      if (j.is_array())
      {
        for (const auto& e : j)
        {
          if (isPreset(e) && (o.tfName.empty() || (e.contains("Name") && e["Name"] == o.tfName)))
          {
            p = e;
            break;
          }
        }
        if (p.is_null())
          throw Failure{ o.tf + ": no ParaView preset" + (o.tfName.empty() ? "" : " named '" + o.tfName + "'"), 2 };
      }
      else
        p = j;
      const auto& rgb = p["RGBPoints"];
      if (!rgb.is_array() || rgb.size() < 4 || rgb.size() % 4 != 0)
        throw Failure{ o.tf + ": RGBPoints must hold x, r, g, b quadruples", 2 };
      const double x0 = rgb[0].get<double>(), x1 = rgb[rgb.size() - 4].get<double>();
      const double span = x1 > x0 ? x1 - x0 : 1.0;
      auto rescale = [&](double x) { return range[0] + (x - x0) / span * (range[1] - range[0]); };
      for (std::size_t k = 0; k < rgb.size(); k += 4)
        color->AddRGBPoint(rescale(rgb[k].get<double>()), rgb[k + 1].get<double>(), rgb[k + 2].get<double>(),
          rgb[k + 3].get<double>());
      setColorSpace(p.value("ColorSpace", std::string("RGB")));
      if (p.contains("Points") && p["Points"].is_array() && p["Points"].size() >= 4)
      {
        const auto& pts = p["Points"];
        for (std::size_t k = 0; k + 3 < pts.size(); k += 4)
          opacity->AddPoint(rescale(pts[k].get<double>()), pts[k + 1].get<double>(), pts[k + 2].get<double>(),
            pts[k + 3].get<double>());
        info["opacity"] = "preset Points";
      }
      else
      {
        opacity->AddPoint(range[0], 0.0);
        opacity->AddPoint(range[1], 1.0);
        info["opacity"] = "linear ramp 0..1 (the preset has no opacity Points)";
      }
      unit = diagonal / 50.0;
      info["format"] = "paraview-preset";
      if (p.contains("Name"))
        info["name"] = p["Name"];
    }
    else if (j.is_object())
    {
      const bool relative = j.value("scale", std::string("absolute")) == "relative";
      auto x = [&](double v) { return relative ? range[0] + v * (range[1] - range[0]) : v; };
      const json& c = j.contains("color") ? j["color"] : (j.contains("rgb") ? j["rgb"] : json());
      if (!c.is_array() || c.empty())
        throw Failure{ o.tf + ": \"color\" must be a non-empty array of [x, r, g, b]", 2 };
      for (const auto& n : c)
      {
        if (!n.is_array() || n.size() != 4)
          throw Failure{ o.tf + ": every colour node is [x, r, g, b]", 2 };
        color->AddRGBPoint(x(n[0].get<double>()), n[1].get<double>(), n[2].get<double>(), n[3].get<double>());
      }
      const json& a = j.contains("opacity") ? j["opacity"] : json();
      if (!a.is_array() || a.empty())
        throw Failure{ o.tf + ": \"opacity\" must be a non-empty array of [x, a]", 2 };
      for (const auto& n : a)
      {
        if (!n.is_array() || n.size() != 2)
          throw Failure{ o.tf + ": every opacity node is [x, a]", 2 };
        if (n[1].get<double>() < 0)
          throw Failure{ o.tf + ": negative opacity", 2 };
        opacity->AddPoint(x(n[0].get<double>()), n[1].get<double>());
      }
      setColorSpace(j.value("color_space", std::string("rgb")));
      const bool clamping = j.value("clamping", true);
      color->SetClamping(clamping);
      opacity->SetClamping(clamping);
      if (j.contains("unit_distance"))
        unit = j["unit_distance"].get<double>();
      else if (j.contains("unit_distance_fraction"))
        unit = j["unit_distance_fraction"].get<double>() * diagonal;
      info["format"] = "tetviz";
      info["scale"] = relative ? "relative" : "absolute";
      if (j.contains("opacity_model"))
      {
        const std::string m = j["opacity_model"].is_string() ? j["opacity_model"].get<std::string>() : "";
        if (m != "accumulated" && m != "attenuation")
          throw Failure{ o.tf + ": \"opacity_model\" must be \"accumulated\" or \"attenuation\"", 2 };
        info["opacity_model"] = m;
      }
    }
    else
    {
      throw Failure{ o.tf + ": expected a JSON object or a ParaView preset array", 2 };
    }
    if (o.unitDistance > 0)
      unit = o.unitDistance;
    if (!(unit > 0))
      throw Failure{ o.tf + ": the unit distance must be positive", 2 };
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetScalarOpacityUnitDistance(unit);
    property->SetInterpolationTypeToLinear();
    info["color_nodes"] = color->GetSize();
    info["opacity_nodes"] = opacity->GetSize();
    info["unit_distance"] = unit;
    return property;
  }
  catch (const json::exception& e)
  {
    wrongType(o.tf, e);
  }
}

/// The transfer function used without --tf: ParaView's default colour map
/// ("Cool to Warm", diverging colour space) over the data's range, a linear
/// opacity ramp from 0 at the minimum to 1 at the maximum, and the unit
/// distance of the preset path (bounding-box diagonal / 50; --unit-distance
/// overrides it). `info` says so ("format": "default").
vtkSmartPointer<vtkVolumeProperty> defaultTransferFunction(
  const TransferFunctionOptions& o, const double range[2], double diagonal, json& info)
{
  // ParaView's "Cool to Warm" (Moreland's diverging map), as its presets list it.
  static const double kCoolToWarm[3][4] = { { 0.0, 0.23137254902, 0.298039215686, 0.752941176471 },
    { 0.5, 0.865, 0.865, 0.865 }, { 1.0, 0.705882352941, 0.0156862745098, 0.149019607843 } };
  const double lo = range[0], hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  vtkNew<vtkColorTransferFunction> color;
  for (const auto& n : kCoolToWarm)
    color->AddRGBPoint(lo + n[0] * (hi - lo), n[1], n[2], n[3]);
  color->SetColorSpaceToDiverging();
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, 1.0);
  double unit = o.unitDistance > 0 ? o.unitDistance : diagonal / 50.0;
  if (!(unit > 0))
    unit = 1.0;
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(unit);
  property->SetInterpolationTypeToLinear();
  info["format"] = "default";
  info["name"] = "Cool to Warm";
  info["color_space"] = "diverging";
  info["opacity"] = "linear ramp 0..1 over the scalar range";
  info["range"] = { lo, hi };
  info["color_nodes"] = color->GetSize();
  info["opacity_nodes"] = opacity->GetSize();
  info["unit_distance"] = unit;
  info["unit_distance_rule"] = o.unitDistance > 0 ? "--unit-distance" : "bounding-box diagonal / 50";
  return property;
}

/// The discontinuous transfer function of --dtf FILE and --iso values (see
/// Apps/tetviz/transfer-function.md); `base` receives a volume property made
/// from the file's own base when it has one (colour and opacity).
vtkSmartPointer<tvDiscontinuousTransferFunction> loadDtf(const TransferFunctionOptions& o, const double range[2],
  double diagonal, json& info, vtkSmartPointer<vtkVolumeProperty>& base)
{
  try
  {
    auto dtf = vtkSmartPointer<tvDiscontinuousTransferFunction>::New();
    if (!o.dtf.empty())
    {
      std::ifstream in(o.dtf);
      if (!in)
        throw Failure{ "no such file: " + o.dtf, 3 };
      json j;
      try
      {
        in >> j;
      }
      catch (const std::exception& e)
      {
        throw Failure{ o.dtf + ": not valid JSON (" + std::string(e.what()) + ")", 2 };
      }
      if (!j.is_object())
        throw Failure{ o.dtf + ": expected a JSON object", 2 };
      const std::string scale = j.value("scale", std::string("absolute"));
      if (scale != "absolute" && scale != "relative")
        throw Failure{ o.dtf + ": \"scale\" must be \"absolute\" or \"relative\"", 2 };
      const bool relative = scale == "relative";
      auto x = [&](const json& v) {
        const double t = v.get<double>();
        return relative ? range[0] + t * (range[1] - range[0]) : t;
      };
      const bool hasColor = j.contains("color"), hasOpacity = j.contains("opacity");
      if (hasColor != hasOpacity)
        throw Failure{ o.dtf + ": a base needs both \"color\" and \"opacity\"", 2 };
      if (hasColor)
      {
        vtkNew<vtkColorTransferFunction> c;
        vtkNew<vtkPiecewiseFunction> a;
        if (!j["color"].is_array() || j["color"].empty() || !j["opacity"].is_array() || j["opacity"].empty())
          throw Failure{ o.dtf + ": \"color\" and \"opacity\" must be non-empty arrays", 2 };
        for (const auto& n : j["color"])
        {
          if (!n.is_array() || n.size() != 4)
            throw Failure{ o.dtf + ": every colour node is [x, r, g, b]", 2 };
          c->AddRGBPoint(x(n[0]), n[1].get<double>(), n[2].get<double>(), n[3].get<double>());
        }
        for (const auto& n : j["opacity"])
        {
          if (!n.is_array() || n.size() != 2 || n[1].get<double>() < 0)
            throw Failure{ o.dtf + ": every opacity node is [x, a] with a >= 0", 2 };
          a->AddPoint(x(n[0]), n[1].get<double>());
        }
        const bool clamping = j.value("clamping", true);
        c->SetClamping(clamping);
        a->SetClamping(clamping);
        dtf->SetBase(c, a);
        double unit = diagonal / 50.0;
        if (j.contains("unit_distance"))
          unit = j["unit_distance"].get<double>();
        else if (j.contains("unit_distance_fraction"))
          unit = j["unit_distance_fraction"].get<double>() * diagonal;
        if (o.unitDistance > 0)
          unit = o.unitDistance;
        if (!(unit > 0))
          throw Failure{ o.dtf + ": the unit distance must be positive", 2 };
        base = vtkSmartPointer<vtkVolumeProperty>::New();
        base->SetColor(c);
        base->SetScalarOpacity(a);
        base->SetScalarOpacityUnitDistance(unit);
        base->SetInterpolationTypeToLinear();
        info["base"] = "own";
        info["unit_distance"] = unit;
      }
      else
        info["base"] = "the --tf transfer function";
      if (j.contains("discontinuities"))
      {
        if (!j["discontinuities"].is_array())
          throw Failure{ o.dtf + ": \"discontinuities\" must be an array", 2 };
        for (const auto& d : j["discontinuities"])
        {
          if (!d.is_object() || !d.contains("x"))
            throw Failure{ o.dtf + ": every discontinuity is an object with \"x\"", 2 };
          double l[4], r[4], v[4] = { 0, 0, 0, 0 };
          const char* valueKey = d.contains("surface") ? "surface" : "value";
          if (d.contains(valueKey))
            rgbaOf(d[valueKey], o.dtf, valueKey, v);
          if (v[3] > 1)
            throw Failure{ o.dtf + ": a surface opacity must lie in [0, 1]", 2 };
          const bool hasL = d.contains("left"), hasR = d.contains("right");
          if (hasL != hasR)
            throw Failure{ o.dtf + ": a discontinuity has both \"left\" and \"right\", or neither (an isosurface)", 2 };
          if (hasL)
          {
            rgbaOf(d["left"], o.dtf, "left", l);
            rgbaOf(d["right"], o.dtf, "right", r);
            dtf->AddDiscontinuity(x(d["x"]), l, v, r);
          }
          else
            dtf->AddIsosurface(x(d["x"]), v[0], v[1], v[2], v[3]);
        }
      }
      if (j.contains("isosurfaces"))
      {
        for (const auto& d : j["isosurfaces"])
        {
          double v[4] = { 1, 1, 1, 0.5 };
          if (!d.is_object() || !d.contains("x"))
            throw Failure{ o.dtf + ": every isosurface is an object with \"x\"", 2 };
          if (d.contains("color"))
            rgbaOf(d["color"], o.dtf, "color", v);
          if (v[3] > 1)
            throw Failure{ o.dtf + ": a surface opacity must lie in [0, 1]", 2 };
          dtf->AddIsosurface(x(d["x"]), v[0], v[1], v[2], v[3]);
        }
      }
      if (j.contains("shading"))
      {
        const json& sh = j["shading"];
        dtf->SetShading(sh.value("enabled", true));
        dtf->SetAmbient(sh.value("ambient", dtf->GetAmbient()));
        dtf->SetDiffuse(sh.value("diffuse", dtf->GetDiffuse()));
        dtf->SetSpecular(sh.value("specular", dtf->GetSpecular()));
        dtf->SetSpecularPower(sh.value("power", dtf->GetSpecularPower()));
      }
      info["file"] = o.dtf;
    }
    // --iso v[:r,g,b,a]
    for (const std::string& spec : o.iso)
    {
      const auto colon = spec.find(':');
      double v[4] = { 1, 1, 1, 0.5 };
      double value = 0;
      try
      {
        std::size_t used = 0;
        const std::string head = spec.substr(0, colon);
        value = std::stod(head, &used);
        if (used != head.size())
          throw std::invalid_argument(spec);
        if (colon != std::string::npos)
        {
          std::istringstream c(spec.substr(colon + 1));
          char comma = 0;
          if (!(c >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3]) || !c.eof())
            throw std::invalid_argument(spec);
        }
      }
      catch (const std::exception&)
      {
        throw Failure{ "--iso must be VALUE or VALUE:r,g,b,a (e.g. 0.3:1,0.8,0.2,0.6), got '" + spec + "'", 2 };
      }
      for (double c : v)
        if (!(c >= 0 && c <= 1))
          throw Failure{ "--iso " + spec + ": colour and opacity must lie in [0, 1]", 2 };
      if (o.isoScale == "relative")
        value = range[0] + value * (range[1] - range[0]);
      dtf->AddIsosurface(value, v[0], v[1], v[2], v[3]);
    }
    if (o.shade)
      dtf->ShadingOn();
    info["discontinuities"] = dtf->GetNumberOfDiscontinuities();
    json values = json::array();
    for (int i = 0; i < dtf->GetNumberOfDiscontinuities(); ++i)
      values.push_back(dtf->GetDiscontinuityValue(i));
    info["values"] = values;
    info["shading"] = dtf->GetShading() != 0;
    return dtf;
  }
  catch (const json::exception& e)
  {
    wrongType(o.dtf.empty() ? std::string("--iso") : o.dtf, e);
  }
}
} // namespace tvrender
