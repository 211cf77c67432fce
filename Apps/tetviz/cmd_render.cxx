// tetviz render IN [--tf TF.json] --size 512x512 [--azimuth a --elevation e
// --zoom z] -o out.png [--json]: direct volume rendering of a dataset
// (tetrahedralized first if needed) with tvProjectedTetrahedraMapper, without
// a window; --reference renders with tvReferenceVolumeRenderer instead and
// --compare renders with both and reports how far apart they are.
//
// The transfer-function file is documented in Apps/tetviz/transfer-function.md:
// either TetViz's own format
//   { "color": [[x, r, g, b], ...], "opacity": [[x, a], ...],
//     "scale": "absolute" | "relative", "unit_distance": u,
//     "unit_distance_fraction": f, "color_space": "rgb", "clamping": true }
// or a ParaView colour-map preset (an object with "RGBPoints", or an array of
// them as ParaView exports; "Points" gives the opacity function when saved).
#include "cmd_render_lod.h"
#include "tvCli.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

namespace
{
struct RenderOptions
{
  tvcli::ReadOptions read;
  std::string tf;
  std::string tfName;
  std::string size = "512x512";
  std::string out;
  double azimuth = 0.0, elevation = 0.0, zoom = 1.0;
  double viewAngle = 30.0;
  bool parallel = false;
  std::vector<double> background{ 0.0, 0.0, 0.0 };
  bool alpha = false;
  bool reference = false;
  bool compare = false;
  double unitDistance = 0.0; // > 0 overrides the file
  int tetsPerHex = 6;
  int orderRepair = 4;
  std::string sort = "default";
  double tolerance = 1e-6;
  std::string opacityModel; // empty: the file's, else accumulated
  // Isosurfaces and discontinuous transfer functions (issue 6).
  std::vector<std::string> iso;
  std::string isoScale = "absolute";
  std::string dtf;
  std::string dtfMode = "split";
  bool shade = false;
  double c1Threshold = -1.0;
  long long c1Budget = -1;
  tvrender::LodOptions lod; // --lod-budget: levels of detail of a model (cmd_render_lod.cxx)
};

using tvcli::Failure;
using tvcli::json;

double seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A vtkVolumeProperty from a transfer-function file; `info` describes it.
vtkSmartPointer<vtkVolumeProperty> loadTransferFunction(
  const RenderOptions& o, const double range[2], double diagonal, json& info)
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

/// The transfer function used without --tf: ParaView's default colour map
/// ("Cool to Warm", diverging colour space) over the data's range, a linear
/// opacity ramp from 0 at the minimum to 1 at the maximum, and the unit
/// distance of the preset path (bounding-box diagonal / 50; --unit-distance
/// overrides it). `info` says so ("format": "default").
vtkSmartPointer<vtkVolumeProperty> defaultTransferFunction(
  const RenderOptions& o, const double range[2], double diagonal, json& info)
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

/// The discontinuous transfer function of --dtf FILE and --iso values (see
/// Apps/tetviz/transfer-function.md); `base` receives a volume property made
/// from the file's own base when it has one (colour and opacity).
vtkSmartPointer<tvDiscontinuousTransferFunction> loadDtf(const RenderOptions& o, const double range[2],
  double diagonal, json& info, vtkSmartPointer<vtkVolumeProperty>& base)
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

/// RGB (over the background) or straight-alpha RGBA PNG of a renderer image.
void writePng(vtkImageData* img, const RenderOptions& o, const std::string& file)
{
  auto* rgba = vtkFloatArray::SafeDownCast(img->GetPointData()->GetArray("RGBA"));
  int dims[3];
  img->GetDimensions(dims);
  vtkNew<vtkImageData> out;
  out->SetDimensions(dims[0], dims[1], 1);
  const int nc = o.alpha ? 4 : 3;
  out->AllocateScalars(VTK_UNSIGNED_CHAR, nc);
  auto* q = static_cast<unsigned char*>(out->GetScalarPointer());
  auto to8 = [](double v) {
    return static_cast<unsigned char>(std::min(255.0, std::max(0.0, std::floor(255.0 * v + 0.5))));
  };
  for (vtkIdType p = 0; p < rgba->GetNumberOfTuples(); ++p)
  {
    const double a = rgba->GetComponent(p, 3);
    for (int c = 0; c < 3; ++c)
    {
      const double v = rgba->GetComponent(p, c);
      q[nc * p + c] = to8(o.alpha ? (a > 0 ? v / a : 0.0) : v + (1 - a) * o.background[c]);
    }
    if (o.alpha)
      q[nc * p + 3] = to8(a);
  }
  // atomic: a temporary file next to the target, renamed when complete
  tvcli::AtomicOutput output(file);
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(output.temp().c_str());
  w->SetInputData(out);
  w->Write();
  if (w->GetErrorCode() != 0)
    throw Failure{ "cannot write " + file, 4 };
  output.commit();
}

std::string withSuffix(const std::string& file, const std::string& suffix)
{
  const auto dot = file.rfind('.');
  const auto slash = file.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return file + suffix;
  return file.substr(0, dot) + suffix + file.substr(dot);
}

void runRender(const RenderOptions& o)
{
  int width = 0, height = 0;
  {
    char x = 0;
    std::istringstream s(o.size);
    if (!(s >> width >> x >> height) || (x != 'x' && x != 'X') || width <= 0 || height <= 0 || width > 16384 ||
      height > 16384)
      throw Failure{ "--size must be WIDTHxHEIGHT (e.g. 512x512), got '" + o.size + "'", 2 };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool lod = o.lod.budget != 0.0;
  vtkSmartPointer<vtkUnstructuredGrid> grid =
    lod ? tvrender::readModel(o.read) : tvcli::toTets(tvcli::read(o.read), o.tetsPerHex);
  vtkDataArray* scalars = grid->GetPointData()->GetScalars();
  if (!scalars)
    throw Failure{ o.read.file + " has no point scalars to render (use --scalars NAME)", 2 };
  double range[2];
  scalars->GetRange(range, 0);
  double b[6];
  grid->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  json tfInfo, dtfInfo;
  // (the opacity model is decided below, once the files are read)
  vtkSmartPointer<tvDiscontinuousTransferFunction> dtf;
  vtkSmartPointer<vtkVolumeProperty> property;
  if (!o.dtf.empty() || !o.iso.empty())
  {
    vtkSmartPointer<vtkVolumeProperty> base;
    dtf = loadDtf(o, range, diag, dtfInfo, base);
    if (o.tf.empty() && !base)
      throw Failure{ "--iso and a --dtf file without a base of its own need --tf (the volume's transfer function)",
        2 };
    if (!o.tf.empty())
      property = loadTransferFunction(o, range, diag, tfInfo);
    else
      property = base;
  }
  else
  {
    property = o.tf.empty() ? defaultTransferFunction(o, range, diag, tfInfo)
                            : loadTransferFunction(o, range, diag, tfInfo);
  }
  const double readSeconds = seconds(t0);
  // Optical model: --opacity-model, else the --tf file's "opacity_model", else accumulated.
  const std::string model = !o.opacityModel.empty() ? o.opacityModel
    : tfInfo.contains("opacity_model")             ? tfInfo["opacity_model"].get<std::string>()
                                                   : std::string("accumulated");
  const bool attenuation = model == "attenuation";
  tfInfo["opacity_model"] = model;

  // Camera: VTK's default view (down -z, y up) fitted to the bounding
  // sphere, then azimuth, elevation and zoom as vtkCamera applies them.
  vtkNew<vtkCamera> camera;
  camera->SetViewAngle(o.viewAngle);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double radius = std::max(0.5 * diag, 1e-12);
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0], c[1], c[2] + radius / std::sin(0.5 * o.viewAngle * M_PI / 180.0));
  camera->SetViewUp(0, 1, 0);
  camera->SetParallelScale(radius);
  camera->SetParallelProjection(o.parallel);
  camera->Azimuth(o.azimuth);
  camera->Elevation(o.elevation);
  camera->OrthogonalizeViewUp();
  if (o.zoom > 0 && o.zoom != 1.0)
    camera->Zoom(o.zoom);

  json j;
  j["input"] = o.read.file;
  j["points"] = grid->GetNumberOfPoints();
  j["tets"] = grid->GetNumberOfCells();
  j["scalars"] = scalars->GetName() ? scalars->GetName() : "";
  j["scalar_range"] = { range[0], range[1] };
  j["width"] = width;
  j["height"] = height;
  j["camera"] = { { "azimuth", o.azimuth }, { "elevation", o.elevation }, { "zoom", o.zoom },
    { "parallel", o.parallel }, { "view_angle", o.viewAngle } };
  j["transfer_function"] = tfInfo;
  if (dtf)
    j["dtf"] = dtfInfo;
  j["seconds_read"] = readSeconds;

  vtkSmartPointer<vtkImageData> ptImage, refImage;
  std::ostringstream text;
  if (tfInfo.value("format", std::string()) == "default")
    text << "transfer function: default (no --tf): ParaView's \"Cool to Warm\" over the scalar range ["
         << tfInfo["range"][0].get<double>() << ", " << tfInfo["range"][1].get<double>()
         << "], linear opacity ramp 0..1, unit distance " << tfInfo["unit_distance"].get<double>() << " ("
         << tfInfo["unit_distance_rule"].get<std::string>() << ")\n";
  const auto configure = [&](tvProjectedTetrahedraMapper* mapper) {
    mapper->SetOrderRepair(o.orderRepair);
    mapper->SetOpacityModel(attenuation ? tvProjectedTetrahedraMapper::ATTENUATION
                                        : tvProjectedTetrahedraMapper::ACCUMULATED);
    if (o.sort == "centroid")
    {
      vtkNew<vtkCellCenterDepthSort> sort;
      mapper->SetVisibilitySort(sort);
    }
    else if (o.sort != "default")
      throw Failure{ "--sort must be default or centroid", 2 };
    if (dtf)
    {
      mapper->SetDiscontinuousTransferFunction(dtf);
      if (o.dtfMode == "split")
        mapper->SetDiscontinuityRenderingToSplit();
      else if (o.dtfMode == "trivial-behind")
        mapper->SetDiscontinuityRenderingToTrivialFacetBehind();
      else if (o.dtfMode == "trivial-front")
        mapper->SetDiscontinuityRenderingToTrivialFacetInFront();
      else if (o.dtfMode == "vertex")
        mapper->SetDiscontinuityRenderingToVertexColors();
      else
        throw Failure{ "--dtf-mode must be split, trivial-behind, trivial-front or vertex", 2 };
      mapper->SetC1Threshold(o.c1Threshold);
      mapper->SetC1Budget(static_cast<vtkIdType>(o.c1Budget));
    }
  };
  if (lod)
  {
    if (o.reference || o.compare)
      throw Failure{ "--lod-budget renders with the projected tetrahedra only (no --reference or --compare)", 2 };
    j["lod"] = tvrender::renderLod(o.lod, { grid, property, camera, width, height, o.out, configure,
      [&](vtkImageData* img, const std::string& file) { writePng(img, o, file); } }, text);
    j["output"] = o.out;
    text << "wrote " << o.out << " (" << width << "x" << height << ", the still frame)\n";
    tvcli::emit(j, text.str());
    return;
  }
  if (!o.reference || o.compare)
  {
    vtkNew<tvProjectedTetrahedraMapper> mapper;
    mapper->SetInputData(grid);
    configure(mapper);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    ptImage = vtkSmartPointer<vtkImageData>::New();
    if (!mapper->RenderToImage(camera, volume, width, height, ptImage))
      throw Failure{ "render failed (see the message above)", 4 };
    json r;
    r["renderer"] = "tvProjectedTetrahedraMapper";
    r["visibility_sort"] = mapper->GetVisibilitySort()->GetClassName();
    r["sort_method"] = mapper->GetLastSortMethodName();
    r["opacity_model"] = model;
    r["seconds_sort"] = mapper->GetLastSortTime();
    r["seconds_render"] = mapper->GetLastRenderTime();
    r["fragments"] = mapper->GetLastNumberOfFragments();
    r["tets_drawn"] = mapper->GetLastNumberOfTetrahedraDrawn();
    r["tets_near_clipped"] = mapper->GetLastNumberOfTetrahedraClipped();
    r["order_repair"] = mapper->GetLastOrderRepair();
    r["order_violations"] = mapper->GetLastNumberOfOrderViolations();
    r["pixels_with_order_violations"] = mapper->GetLastNumberOfPixelsWithViolations();
    if (dtf)
    {
      json d;
      d["mode"] = o.dtfMode;
      d["tets_crossed"] = mapper->GetLastNumberOfTetrahedraCrossed();
      d["split_pieces"] = mapper->GetLastNumberOfSplitPieces();
      d["tets_rendered"] = mapper->GetLastNumberOfTetrahedraDrawn() - mapper->GetLastNumberOfTetrahedraCrossed() +
        (o.dtfMode == "split" || o.dtfMode == "vertex" ? mapper->GetLastNumberOfSplitPieces()
                                                        : mapper->GetLastNumberOfTetrahedraCrossed());
      d["isosurface_triangles"] = mapper->GetLastNumberOfIsosurfaceTriangles();
      d["surface_fragments"] = mapper->GetLastNumberOfSurfaceFragments();
      d["local_order_violations"] = mapper->GetLastNumberOfLocalOrderViolations();
      if (o.c1Threshold >= 0)
      {
        d["c1_threshold"] = o.c1Threshold;
        d["c1_budget"] = o.c1Budget;
        d["c1_candidates"] = mapper->GetLastNumberOfC1Candidates();
        d["c1_split"] = mapper->GetLastNumberOfC1Split();
        d["c1_max_error"] = mapper->GetLastMaximumColorError();
      }
      r["dtf"] = d;
      text << "discontinuities (" << o.dtfMode << "): " << tvcli::humanCount(mapper->GetLastNumberOfTetrahedraCrossed())
           << " tetrahedra crossed";
      if (o.dtfMode == "split" || o.dtfMode == "vertex")
        text << ", split into " << tvcli::humanCount(mapper->GetLastNumberOfSplitPieces()) << " pieces";
      text << ", " << tvcli::humanCount(mapper->GetLastNumberOfIsosurfaceTriangles()) << " isosurface triangles\n";
      if (o.c1Threshold >= 0)
        text << "C1 breakpoints: " << tvcli::humanCount(mapper->GetLastNumberOfC1Candidates())
             << " tetrahedra with colour error above " << o.c1Threshold << ", " << tvcli::humanCount(mapper->GetLastNumberOfC1Split())
             << " within the budget" << (o.dtfMode == "vertex" ? ", split at their worst breakpoint" : "")
             << " (max error " << mapper->GetLastMaximumColorError() << ")\n";
    }
    j["projected_tetrahedra"] = r;
    text << "projected tetrahedra (" << mapper->GetVisibilitySort()->GetClassName() << "): "
         << mapper->GetLastSortTime() + mapper->GetLastRenderTime() << " s (sort " << mapper->GetLastSortTime()
         << " s), " << tvcli::humanCount(mapper->GetLastNumberOfFragments()) << " fragments, "
         << tvcli::humanCount(mapper->GetLastNumberOfOrderViolations()) << " order violations on "
         << tvcli::humanCount(mapper->GetLastNumberOfPixelsWithViolations()) << " pixels\n";
  }
  if (o.reference || o.compare)
  {
    vtkNew<tvReferenceVolumeRenderer> ref;
    ref->SetInputData(grid);
    ref->SetCamera(camera);
    ref->SetVolumeProperty(property);
    ref->SetDiscontinuousTransferFunction(dtf);
    ref->SetSize(width, height);
    ref->SetTolerance(o.tolerance);
    ref->SetOpacityModel(attenuation ? tvReferenceVolumeRenderer::ATTENUATION : tvReferenceVolumeRenderer::ACCUMULATED);
    tvcli::run(ref, "reference render");
    refImage = vtkSmartPointer<vtkImageData>::New();
    refImage->ShallowCopy(ref->GetOutput());
    json r;
    r["renderer"] = "tvReferenceVolumeRenderer";
    r["seconds"] = ref->GetLastRenderTime();
    r["segments"] = ref->GetLastNumberOfSegments();
    r["max_segments_per_pixel"] = ref->GetLastMaximumSegmentsPerPixel();
    r["tolerance"] = o.tolerance;
    j["reference"] = r;
    text << "reference: " << ref->GetLastRenderTime() << " s, " << tvcli::humanCount(ref->GetLastNumberOfSegments())
         << " segments\n";
  }
  vtkImageData* main = o.reference ? refImage : ptImage;
  writePng(main, o, o.out);
  j["output"] = o.out;
  if (o.compare)
  {
    const std::string refFile = withSuffix(o.out, "-reference");
    writePng(refImage, o, refFile);
    auto* qa = vtkUnsignedCharArray::SafeDownCast(ptImage->GetPointData()->GetArray("RGBA8"));
    auto* qb = vtkUnsignedCharArray::SafeDownCast(refImage->GetPointData()->GetArray("RGBA8"));
    double sum = 0, covSum = 0;
    long long covered = 0, above = 0;
    int mx = 0;
    for (vtkIdType p = 0; p < qa->GetNumberOfTuples(); ++p)
    {
      int pm = 0;
      double ps = 0;
      for (int k = 0; k < 4; ++k)
      {
        const int e = std::abs(int(qa->GetValue(4 * p + k)) - int(qb->GetValue(4 * p + k)));
        ps += double(e) * e;
        pm = std::max(pm, e);
      }
      sum += ps;
      mx = std::max(mx, pm);
      if (qa->GetValue(4 * p + 3) || qb->GetValue(4 * p + 3))
      {
        ++covered;
        covSum += ps;
        above += pm > 2;
      }
    }
    const double n = static_cast<double>(qa->GetNumberOfTuples());
    json cmp;
    cmp["rmse"] = std::sqrt(sum / (4 * n)) / 255;
    cmp["rmse_covered"] = covered ? std::sqrt(covSum / (4.0 * covered)) / 255 : 0.0;
    cmp["max_error"] = mx / 255.0;
    cmp["share_above_2_of_255"] = covered ? double(above) / covered : 0.0;
    cmp["covered_pixels"] = covered;
    cmp["reference_image"] = refFile;
    j["compare"] = cmp;
    text << "projected tetrahedra vs reference: rmse " << 255 * cmp["rmse"].get<double>() << "/255 (covered "
         << 255 * cmp["rmse_covered"].get<double>() << "/255), max " << mx << "/255, "
         << 100 * cmp["share_above_2_of_255"].get<double>() << "% of covered pixels off by more than 2/255\n";
  }
  text << "wrote " << o.out << " (" << width << "x" << height << ", "
       << tvcli::humanCount(grid->GetNumberOfCells()) << " tetrahedra)\n";
  tvcli::emit(j, text.str());
}

void setupRender(CLI::App& app)
{
  auto o = std::make_shared<RenderOptions>();
  app.description("direct volume rendering into a PNG (exact projected tetrahedra; --reference: the reference "
                  "ray tracer). Transfer-function files: see Apps/tetviz/transfer-function.md");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--tf", o->tf, "transfer function (TetViz JSON or a ParaView colour-map preset); without it "
                                "ParaView's default \"Cool to Warm\" over the scalar range with a linear opacity "
                                "ramp (unit distance: bounding-box diagonal / 50), or the base of a --dtf file");
  app.add_option("--tf-name", o->tfName, "preset name in a ParaView preset list (default: the first)");
  app.add_option("--size", o->size, "image size WIDTHxHEIGHT (default 512x512)");
  app.add_option("-o,--output", o->out, "output PNG")->required();
  app.add_option("--azimuth", o->azimuth, "camera azimuth in degrees (about the view-up)");
  app.add_option("--elevation", o->elevation, "camera elevation in degrees");
  app.add_option("--zoom", o->zoom, "zoom factor (> 1 closer)");
  app.add_option("--view-angle", o->viewAngle, "vertical view angle in degrees (default 30)");
  app.add_flag("--parallel", o->parallel, "parallel projection");
  app.add_option("--background", o->background, "background colour r g b in [0,1] (default black)")->expected(3);
  app.add_flag("--alpha", o->alpha, "write RGBA (straight alpha) instead of compositing over the background");
  app.add_flag("--reference", o->reference, "render with the reference renderer (slow, exact)");
  app.add_flag("--compare", o->compare,
    "render with both, write OUT-reference.png and report RMSE / max error of the mapper against the reference");
  app.add_option("--unit-distance", o->unitDistance, "scalar opacity unit distance (overrides the file)");
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.add_option("--order-repair", o->orderRepair, "per-pixel k-buffer depth repairing the sort (0-64, default 4; not used when the power sort proves its order exact)")
    ->check(CLI::Range(0, 64));
  app.add_option("--sort", o->sort, "visibility sort: default (power diagram when built, else centroid) or centroid");
  app.add_option("--tolerance", o->tolerance, "reference quadrature tolerance (default 1e-6)");
  app.add_option("--opacity-model", o->opacityModel,
       "accumulated (default: the opacity accumulated over one unit distance, as vtkVolumeProperty documents it) "
       "or attenuation (an attenuation per unit distance, as VTK's unstructured-grid integrators); overrides "
       "the --tf file's \"opacity_model\"")
    ->check(CLI::IsMember({ "accumulated", "attenuation" }));
  app.add_option("--iso", o->iso,
    "isosurface inside the volume: VALUE or VALUE:r,g,b,a (colour and opacity in [0,1], default 1,1,1,0.5); "
    "repeatable");
  app.add_option("--iso-scale", o->isoScale, "--iso values: absolute (default) or relative to the scalar range")
    ->check(CLI::IsMember({ "absolute", "relative" }));
  app.add_option("--dtf", o->dtf, "discontinuous transfer function (JSON, see Apps/tetviz/transfer-function.md)");
  app.add_option("--dtf-mode", o->dtfMode,
    "split (default: crossed tetrahedra split on the fly), trivial-behind or trivial-front (no split, for comparison), "
    "vertex (split, colours from the vertices: the thesis's hardware model, with C1 splitting by --c1-threshold)")
    ->check(CLI::IsMember({ "split", "trivial-behind", "trivial-front", "vertex" }));
  app.add_flag("--shade", o->shade, "shade the isosurfaces (headlight, interpolated gradient normals)");
  app.add_option("--c1-threshold", o->c1Threshold,
    "tetrahedra whose colour error Q exceeds this (thesis 4.3.1): reported, and split at their worst breakpoint with --dtf-mode vertex");
  app.add_option("--c1-budget", o->c1Budget, "at most this many C1 splits per frame (default: no limit)");
  tvrender::addLodOptions(app, o->lod);
  app.callback([o]() { runRender(*o); });
}
} // namespace

TV_CLI_COMMAND("render", setupRender);
