// tetviz render IN --tf TF.json --size 512x512 [--azimuth a --elevation e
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
#include "tvCli.h"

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
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(file.c_str());
  w->SetInputData(out);
  w->Write();
  if (w->GetErrorCode() != 0)
    throw Failure{ "cannot write " + file, 4 };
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
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvcli::toTets(ds, o.tetsPerHex);
  vtkDataArray* scalars = grid->GetPointData()->GetScalars();
  if (!scalars)
    throw Failure{ o.read.file + " has no point scalars to render (use --scalars NAME)", 2 };
  double range[2];
  scalars->GetRange(range, 0);
  double b[6];
  grid->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  json tfInfo;
  vtkSmartPointer<vtkVolumeProperty> property = loadTransferFunction(o, range, diag, tfInfo);
  const double readSeconds = seconds(t0);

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
  j["seconds_read"] = readSeconds;

  vtkSmartPointer<vtkImageData> ptImage, refImage;
  std::ostringstream text;
  if (!o.reference || o.compare)
  {
    vtkNew<tvProjectedTetrahedraMapper> mapper;
    mapper->SetInputData(grid);
    mapper->SetOrderRepair(o.orderRepair);
    if (o.sort == "centroid")
    {
      vtkNew<vtkCellCenterDepthSort> sort;
      mapper->SetVisibilitySort(sort);
    }
    else if (o.sort != "default")
      throw Failure{ "--sort must be default or centroid", 2 };
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    ptImage = vtkSmartPointer<vtkImageData>::New();
    if (!mapper->RenderToImage(camera, volume, width, height, ptImage))
      throw Failure{ "render failed (see the message above)", 4 };
    json r;
    r["renderer"] = "tvProjectedTetrahedraMapper";
    r["visibility_sort"] = mapper->GetVisibilitySort()->GetClassName();
    r["seconds_sort"] = mapper->GetLastSortTime();
    r["seconds_render"] = mapper->GetLastRenderTime();
    r["fragments"] = mapper->GetLastNumberOfFragments();
    r["tets_drawn"] = mapper->GetLastNumberOfTetrahedraDrawn();
    r["tets_near_clipped"] = mapper->GetLastNumberOfTetrahedraClipped();
    r["order_violations"] = mapper->GetLastNumberOfOrderViolations();
    r["pixels_with_order_violations"] = mapper->GetLastNumberOfPixelsWithViolations();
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
    ref->SetSize(width, height);
    ref->SetTolerance(o.tolerance);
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
  app.add_option("--tf", o->tf, "transfer function (TetViz JSON or a ParaView colour-map preset)")->required();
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
  app.add_option("--order-repair", o->orderRepair, "per-pixel k-buffer depth repairing the sort (0-64, default 4)")
    ->check(CLI::Range(0, 64));
  app.add_option("--sort", o->sort, "visibility sort: default (power diagram when built, else centroid) or centroid");
  app.add_option("--tolerance", o->tolerance, "reference quadrature tolerance (default 1e-6)");
  app.callback([o]() { runRender(*o); });
}
} // namespace

TV_CLI_COMMAND("render", setupRender);
