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
#include "cmd_render_tf.h"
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
/// The transfer-function options (tf, tfName, unitDistance, iso, isoScale,
/// dtf, shade) are those of cmd_render_tf.h.
struct RenderOptions : tvrender::TransferFunctionOptions
{
  tvcli::ReadOptions read;
  std::string size = "512x512";
  std::string out;
  double azimuth = 0.0, elevation = 0.0, zoom = 1.0;
  double viewAngle = 30.0;
  bool parallel = false;
  std::vector<double> background{ 0.0, 0.0, 0.0 };
  bool alpha = false;
  bool reference = false;
  bool compare = false;
  int tetsPerHex = 6;
  int orderRepair = 4;
  std::string sort = "default";
  double tolerance = 1e-6;
  std::string opacityModel; // empty: the file's, else accumulated
  // Isosurfaces and discontinuous transfer functions (issue 6).
  std::string dtfMode = "split";
  double c1Threshold = -1.0;
  long long c1Budget = -1;
  tvrender::LodOptions lod; // --lod-budget: levels of detail of a model (cmd_render_lod.cxx)
};

using tvcli::Failure;
using tvcli::json;
using tvrender::defaultTransferFunction;
using tvrender::loadDtf;
using tvrender::loadTransferFunction;

double seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
    // One frame: the default sort's first frame is MPVO's order anyway
    // unless the input has stored spheres (the background lifting serves
    // the frames after it).
    tvrender::sortWithoutLifting(mapper, grid);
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
  app.add_option("--sort", o->sort, "visibility sort: default (tvPowerDiagramSort when built, else VTK's centroid sort: the power sort when the input has stored spheres, e.g. from 'tetviz sort --save', MPVO otherwise, since one frame does not wait for a lifting) or centroid (vtkCellCenterDepthSort)");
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
