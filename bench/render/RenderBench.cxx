// tetviz_bench_render: direct volume rendering of tetrahedral grids, TetViz's
// tvProjectedTetrahedraMapper next to VTK 9.1's unstructured-grid volume
// mappers, on the same grids, camera and transfer function, in the same run
// (issue 5). Every image is compared with tvReferenceVolumeRenderer's.
//
//   tetviz_bench_render [--data bluntfin,post,bucky,c60] [--size 512]
//                       [--repeat 3] [--out DIR] [--json FILE]
//                       [--skip zsweep,...] [--slow-repeat 1]
//
// Needs an X display (Debian's VTK renders through X only): run it under
// scripts/xvfb.sh. Rows per dataset:
//   tvProjectedTetrahedraMapper   in a render window (Render), default sort,
//                                 ACCUMULATED (vtkVolumeProperty's rule)
//   tvProjectedTetrahedraMapper   the same, ATTENUATION (tau = a/u, VTK's
//                                 unstructured-grid convention)
//   tvProjectedTetrahedraMapper   RenderToImage (no window: the kernel alone)
//                                 (TetViz's rows: after the first frame the bench
//                                 waits for the background lifting of the
//                                 default sort before the timed frames, and
//                                 prints the wait and the sort they used)
//   vtkProjectedTetrahedraMapper  its default sort (vtkCellCenterDepthSort):
//                                 the comparator of the speed-up line
//   vtkResampleToImage (128^3) + vtkFixedPointVolumeRayCastMapper: what a
//                                 ParaView user picks for speed on a CPU
//                                 ("Resample To Image"); the resample is
//                                 timed apart; the mapper as
//                                 vtkSmartVolumeMapper sets it up
//                                 (LockSampleDistanceToInputSpacing), with
//                                 AutoAdjustSampleDistances off
//   vtkProjectedTetrahedraMapper  tvPowerDiagramSort (when built)
//   vtkUnstructuredGridVolumeRayCastMapper  default integrator
//                                 (vtkUnstructuredGridPreIntegration, incremental off)
//   vtkUnstructuredGridVolumeRayCastMapper  vtkUnstructuredGridLinearRayIntegrator
//                                 (the integrator that is exact for linear
//                                 transfer functions, up to its float fits)
//   vtkUnstructuredGridVolumeRayCastMapper  vtkUnstructuredGridPartialPreIntegration
//   vtkUnstructuredGridVolumeZSweepMapper   default integrator, and with
//                                 vtkUnstructuredGridLinearRayIntegrator
// Opacity models: every row's image is compared with the reference of the
// model it follows ("model" column): TetViz's rows as set, VTK's
// unstructured-grid mappers (projected tetrahedra, ray caster, ZSweep)
// ATTENUATION, the image ray caster ACCUMULATED. The datasets: bluntfin and
// post split by tvTetrahedralize (6 tets per hexahedron, with a grid index);
// bluntfin-vtk is VTK's own 6-tet split (vtkAppendFilter then
// vtkDataSetTriangleFilter: no grid index, so the default sort starts by
// MPVO while the lifting runs in the background; its "1st frame" column is
// the first-frame time of issue 15).
// Fairness (vtk-peers.md): the transfer function has a colour node at every
// opacity node (VTK's integrators only see the first opacity node otherwise),
// the ray caster runs with AutoAdjustSampleDistances off and
// ImageSampleDistance 1, pre-integration with IncrementalPreIntegration off;
// every mapper's first frame (which builds its structures) is timed apart
// ("1st frame"), ZSweep's too, then --repeat more (--slow-repeat for ZSweep)
// give the median reported as s/frame. "aligned" is the RMSE/max against the
// reference shifted by the best half pixel (VTK's ray caster and ZSweep
// sample pixel corners); a VTK mapper counts as within tolerance when either
// comparison is (RMSE <= 1/255 and max <= 4/255). The
// error figures compare the 8-bit RGB of the window (over black) with the
// reference's premultiplied colour rounded to 8 bits, over the pixels that
// either image covers: RMSE, max error, share of pixels off by more than 2/255.
#include "../ChildProcess.h"
#include "RenderBenchImages.h"
#include "tvDatasetReader.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"
#include "tvTestCamera.h"
#include "tvTetrahedralize.h"

#if __has_include("tvPowerDiagramSort.h")
#include "tvPowerDiagramSort.h"
#define TVBENCH_HAVE_POWER_SORT 1
#endif

#include <vtkAppendFilter.h>
#include <vtkCamera.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkResampleToImage.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridLinearRayIntegrator.h>
#include <vtkUnstructuredGridPartialPreIntegration.h>
#include <vtkUnstructuredGridPreIntegration.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkUnstructuredGridVolumeZSweepMapper.h>
#include <vtkVersion.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <cstring>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace
{
using json = nlohmann::ordered_json;

bool exists(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0;
}

std::string dataDir()
{
  if (const char* e = std::getenv("TETVIZ_DATA"))
    if (exists(e))
      return e;
  return exists(TETVIZ_DEFAULT_DATA_DIR) ? TETVIZ_DEFAULT_DATA_DIR : "";
}

struct Dataset
{
  std::string name, file;
  int function = -1;
  bool vtkSplit = false; // VTK's own split (vtkAppendFilter + vtkDataSetTriangleFilter)
  vtkSmartPointer<vtkUnstructuredGrid> grid;
};

bool load(Dataset& d)
{
  vtkNew<tvDatasetReader> r;
  r->SetFileName(d.file.c_str());
  if (d.function >= 0)
    r->SetScalarFunctionNumber(d.function);
  r->Update();
  d.grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (d.vtkSplit)
  {
    vtkNew<vtkAppendFilter> a;
    a->SetInputConnection(r->GetOutputPort());
    vtkNew<vtkDataSetTriangleFilter> t;
    t->SetInputConnection(a->GetOutputPort());
    t->Update();
    d.grid->ShallowCopy(t->GetOutput());
  }
  else
  {
    vtkNew<tvTetrahedralize> t;
    t->SetInputConnection(r->GetOutputPort());
    t->SetTetsPerHex(6);
    t->Update();
    d.grid->ShallowCopy(t->GetOutput());
  }
  return d.grid->GetNumberOfCells() > 0 && d.grid->GetPointData()->GetScalars();
}

/// Colours blue - green - white - red; opacity peaks; a colour node at every
/// opacity node (fair to VTK's integrators).
vtkSmartPointer<vtkVolumeProperty> makeProperty(vtkUnstructuredGrid* g)
{
  double r[2];
  g->GetPointData()->GetScalars()->GetRange(r);
  double b[6];
  g->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  vtkNew<vtkColorTransferFunction> base;
  const double w = r[1] - r[0];
  base->AddRGBPoint(r[0], 0.05, 0.2, 0.9);
  base->AddRGBPoint(r[0] + 0.35 * w, 0.2, 0.9, 0.6);
  base->AddRGBPoint(r[0] + 0.6 * w, 1.0, 0.95, 0.8);
  base->AddRGBPoint(r[1], 0.9, 0.15, 0.05);
  const double opacity[][2] = { { 0.0, 0.0 }, { 0.12, 0.02 }, { 0.2, 0.3 }, { 0.3, 0.05 }, { 0.55, 0.6 },
    { 1.0, 0.9 } };
  vtkNew<vtkPiecewiseFunction> o;
  vtkNew<vtkColorTransferFunction> c;
  for (int k = 0; k < base->GetSize(); ++k)
  {
    double n[6];
    base->GetNodeValue(k, n);
    c->AddRGBPoint(n[0], n[1], n[2], n[3]);
  }
  for (const auto& n : opacity)
  {
    const double x = r[0] + n[0] * w;
    o->AddPoint(x, n[1]);
    double rgb[3];
    base->GetColor(x, rgb);
    c->AddRGBPoint(x, rgb[0], rgb[1], rgb[2]); // the same function, a node more
  }
  return tvtest::linearProperty(c, o, diag / 40);
}

void frame(vtkCamera* cam, const double b[6], double az, double el, double zoom)
{
  tvtest::frameBounds(cam, b, az, el, zoom);
}

/// 8-bit RGB of an image: the window's, or a renderer image's premultiplied colour.
std::vector<unsigned char> rgbOf(vtkImageData* img)
{
  std::vector<unsigned char> out;
  if (auto* q = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetArray("RGBA8")))
  {
    out.resize(3 * q->GetNumberOfTuples());
    for (vtkIdType p = 0; p < q->GetNumberOfTuples(); ++p)
      for (int c = 0; c < 3; ++c)
        out[3 * p + c] = q->GetValue(4 * p + c);
    return out;
  }
  auto* s = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  const int nc = s->GetNumberOfComponents();
  out.resize(3 * s->GetNumberOfTuples());
  for (vtkIdType p = 0; p < s->GetNumberOfTuples(); ++p)
    for (int c = 0; c < 3; ++c)
      out[3 * p + c] = s->GetValue(nc * p + c);
  return out;
}

using tvbench::Errors;
using tvbench::compare;

void writePng(const std::vector<unsigned char>& rgb, int w, int h, const std::string& file)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(w, h, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(rgb.begin(), rgb.end(), static_cast<unsigned char*>(img->GetScalarPointer()));
  vtkNew<vtkPNGWriter> wr;
  wr->SetFileName(file.c_str());
  wr->SetInputData(img);
  wr->Write();
}

/// Runs f in a forked child; empty on success, else what went wrong.
using tvbench::runChild;

std::vector<unsigned char> readPng(const std::string& file)
{
  vtkNew<vtkPNGReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  return rgbOf(r->GetOutput());
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// CPU seconds of the process (all threads): less sensitive to the load of
/// a shared machine than the wall clock.
double cpuNow()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using IntegratorMaker = std::function<vtkSmartPointer<vtkUnstructuredGridVolumeRayIntegrator>()>;

/// A maker of VTK's ray caster or ZSweep (M), timed fairly
/// (AutoAdjustSampleDistances off, ImageSampleDistance 1), with the
/// integrator `integrator` makes (empty: the mapper's default).
template <class M>
std::function<vtkSmartPointer<vtkAbstractVolumeMapper>()> unstructured(IntegratorMaker integrator)
{
  return [integrator]() {
    auto m = vtkSmartPointer<M>::New();
    m->AutoAdjustSampleDistancesOff();
    m->SetImageSampleDistance(1.0f);
    if (integrator)
      m->SetRayIntegrator(integrator());
    return vtkSmartPointer<vtkAbstractVolumeMapper>(m);
  };
}

struct Variant
{
  std::string name, label;
  bool slow = false;
  bool cpu = true; // a CPU mapper (vtkProjectedTetrahedraMapper draws with OpenGL; llvmpipe here)
  std::function<vtkSmartPointer<vtkAbstractVolumeMapper>()> make;
  bool attenuation = true; // the optical model the row follows (the reference it is compared with)
  bool resample = false;   // vtkResampleToImage first (the mapper takes its image)
};
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "tetviz_bench_render: TetViz's projected tetrahedra vs VTK's unstructured-grid volume mappers" };
  std::vector<std::string> names{ "bluntfin", "post", "bucky" };
  int size = 512, repeat = 3, slowRepeat = 1;
  std::string out = "bench-render", jsonFile;
  std::vector<std::string> skip;
  double az = 30, el = 20, zoom = 1.2;
  app.add_option("--data", names, "datasets: bluntfin, post, bluntfin-vtk, bucky, c60")->delimiter(',');
  app.add_option("--size", size, "image width and height (default 512)");
  app.add_option("--repeat", repeat, "timed frames per mapper (default 3; the median is reported)");
  app.add_option("--slow-repeat", slowRepeat, "timed frames of ZSweep (default 1)");
  app.add_option("--out", out, "folder for the images (default bench-render)");
  app.add_option("--json", jsonFile, "write every figure as JSON");
  app.add_option("--skip", skip, "variants to skip: tv-window, tv-window-attenuation, tv-image, vtk-pt-centroid, "
                                 "vtk-pt-power, resample-fixedpoint, raycast-preint, raycast-linear, raycast-partial, zsweep, zsweep-linear")
    ->delimiter(',');
  bool reuseReference = false;
  bool reuseProjection = false;
  app.add_flag("--reuse-projection", reuseProjection,
    "let TetViz's mapper reuse the last frame's projection pass in the timed frames (tvProjectedTetrahedraMapper::"
    "ReuseProjection, its default: a redraw of the same view); without it every timed frame projects, as with a moving "
    "camera and as vtkProjectedTetrahedraMapper does");
  app.add_flag("--reuse-reference", reuseReference,
    "keep the reference images and figures already in --out (same data, size and camera) instead of rendering them again");
  app.add_option("--azimuth", az);
  app.add_option("--elevation", el);
  app.add_option("--zoom", zoom);
  CLI11_PARSE(app, argc, argv);
  ::mkdir(out.c_str(), 0755);

  const std::string real = dataDir();
  std::vector<Dataset> sets;
  for (const auto& n : names)
  {
    Dataset d;
    d.name = n;
    if (n == "bluntfin")
    {
      d.file = real + "/bluntfinxyz.bin";
      d.function = 100;
    }
    else if (n == "post")
    {
      d.file = real + "/postxyz.bin";
      d.function = 153;
    }
    else if (n == "bluntfin-vtk")
    {
      d.file = real + "/bluntfinxyz.bin";
      d.function = 100;
      d.vtkSplit = true;
    }
    else if (n == "bucky")
      d.file = real + "/Bucky.raw";
    else if (n == "c60")
      d.file = std::string(TETVIZ_EMBEDDED_DATA_DIR) + "/c60.vti";
    else
    {
      std::fprintf(stderr, "unknown dataset %s\n", n.c_str());
      return 2;
    }
    if (exists(d.file))
      sets.push_back(d);
    else
      std::printf("%s: %s not found, skipped\n", d.name.c_str(), d.file.c_str());
  }

  std::vector<Variant> variants;
  variants.push_back({ "tv-window", "tvProjectedTetrahedraMapper (window, ACCUMULATED)", false, true,
    [] { return vtkSmartPointer<tvProjectedTetrahedraMapper>::New(); }, false });
  variants.push_back({ "tv-window-attenuation", "tvProjectedTetrahedraMapper (window, ATTENUATION)", false, true, [] {
                        auto m = vtkSmartPointer<tvProjectedTetrahedraMapper>::New();
                        m->SetOpacityModelToAttenuation();
                        return vtkSmartPointer<vtkAbstractVolumeMapper>(m);
                      } });
  variants.push_back({ "tv-image", "tvProjectedTetrahedraMapper (RenderToImage, ACCUMULATED)", false, true, nullptr,
    false });
  variants.push_back({ "vtk-pt-centroid", "vtkProjectedTetrahedraMapper (default: vtkCellCenterDepthSort)", false,
    false, [] {
                        auto m = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
                        vtkNew<vtkCellCenterDepthSort> s;
                        m->SetVisibilitySort(s);
                        return vtkSmartPointer<vtkAbstractVolumeMapper>(m);
                      } });
#ifdef TVBENCH_HAVE_POWER_SORT
  variants.push_back({ "vtk-pt-power", "vtkProjectedTetrahedraMapper + tvPowerDiagramSort", false, false, [] {
                        auto m = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
                        vtkNew<tvPowerDiagramSort> s;
                        m->SetVisibilitySort(s);
                        return vtkSmartPointer<vtkAbstractVolumeMapper>(m);
                      } });
#endif
  const IntegratorMaker preIntegration = [] {
    auto i = vtkSmartPointer<vtkUnstructuredGridPreIntegration>::New();
    i->IncrementalPreIntegrationOff();
    return vtkSmartPointer<vtkUnstructuredGridVolumeRayIntegrator>(i);
  };
  const IntegratorMaker linear = [] {
    return vtkSmartPointer<vtkUnstructuredGridVolumeRayIntegrator>(
      vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
  };
  const IntegratorMaker partial = [] {
    return vtkSmartPointer<vtkUnstructuredGridVolumeRayIntegrator>(
      vtkSmartPointer<vtkUnstructuredGridPartialPreIntegration>::New());
  };
  variants.push_back({ "raycast-preint", "vtkUnstructuredGridVolumeRayCastMapper (PreIntegration, non-incremental)",
    false, true, unstructured<vtkUnstructuredGridVolumeRayCastMapper>(preIntegration) });
  variants.push_back({ "raycast-linear", "vtkUnstructuredGridVolumeRayCastMapper (LinearRayIntegrator)", false, true,
    unstructured<vtkUnstructuredGridVolumeRayCastMapper>(linear) });
  variants.push_back({ "raycast-partial", "vtkUnstructuredGridVolumeRayCastMapper (PartialPreIntegration)", false,
    true, unstructured<vtkUnstructuredGridVolumeRayCastMapper>(partial) });
  variants.push_back({ "resample-fixedpoint", "vtkResampleToImage 128^3 + vtkFixedPointVolumeRayCastMapper", false,
    true,
    [] {
      auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
      m->LockSampleDistanceToInputSpacingOn();
      m->AutoAdjustSampleDistancesOff();
      m->SetImageSampleDistance(1.0f);
      return vtkSmartPointer<vtkAbstractVolumeMapper>(m);
    },
    false, true });
  variants.push_back({ "zsweep", "vtkUnstructuredGridVolumeZSweepMapper", true, true,
    unstructured<vtkUnstructuredGridVolumeZSweepMapper>(nullptr) });
  variants.push_back({ "zsweep-linear", "vtkUnstructuredGridVolumeZSweepMapper (LinearRayIntegrator)", true, true,
    unstructured<vtkUnstructuredGridVolumeZSweepMapper>(linear) });

  double loadavg[3] = { 0, 0, 0 };
  if (getloadavg(loadavg, 3) < 1)
    loadavg[0] = -1;
  std::printf("VTK %s, SMP %s, %d threads, load average %.2f at start; %dx%d; median of %d frames "
              "(ZSweep: %d)\n\n",
    vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend(), vtkSMPTools::GetEstimatedNumberOfThreads(), loadavg[0],
    size, size, repeat, slowRepeat);
  json all;
  all["vtk"] = vtkVersion::GetVTKVersion();
  all["threads"] = vtkSMPTools::GetEstimatedNumberOfThreads();
  all["load_average"] = loadavg[0];
  all["size"] = size;
  all["repeat"] = repeat;
  bool failed = false;

  for (auto& d : sets)
  {
    // Every renderer runs in its own forked process (the orchestrator runs
    // no VTK or TBB code, so each child starts TBB fresh; a crash fails one
    // row only). The children exchange images and figures through files.
    // One reference per optical model.
    auto refPngOf = [&](bool att) { return out + "/" + d.name + (att ? "-reference-attenuation.png" : "-reference.png"); };
    json jr;
    bool refFailed = false;
    for (bool att : { false, true })
    {
      const std::string refJson = out + "/" + d.name + (att ? "-reference-attenuation.json" : "-reference.json");
      std::string crash;
      if (!(reuseReference && exists(refJson) && exists(refPngOf(att))))
        crash = runChild([&]() {
        if (!load(d))
          return 3;
        auto property = makeProperty(d.grid);
        vtkNew<vtkCamera> camera;
        double b[6];
        d.grid->GetBounds(b);
        frame(camera, b, az, el, zoom);
        vtkNew<tvReferenceVolumeRenderer> ref;
        ref->SetInputData(d.grid);
        ref->SetCamera(camera);
        ref->SetVolumeProperty(property);
        ref->SetSize(size, size);
        if (att)
          ref->SetOpacityModelToAttenuation();
        ref->Update();
        writePng(rgbOf(ref->GetOutput()), size, size, refPngOf(att));
        json j;
        j["tets"] = d.grid->GetNumberOfCells();
        j["seconds"] = ref->GetLastRenderTime();
        j["segments"] = ref->GetLastNumberOfSegments();
        std::ofstream(refJson) << j.dump();
        return 0;
      });
      if (!crash.empty())
      {
        std::printf("%s: reference (%s) failed (%s), skipped\n", d.name.c_str(), att ? "attenuation" : "accumulated",
          crash.c_str());
        refFailed = true;
        break;
      }
      json j;
      std::ifstream(refJson) >> j;
      jr[att ? "attenuation" : "accumulated"] = j;
    }
    if (refFailed)
    {
      failed = true;
      continue;
    }
    std::string crash;
    std::printf("%s: %lld tets, reference %.2f s ACCUMULATED, %.2f s ATTENUATION (%lld segments)\n", d.name.c_str(),
      jr["accumulated"]["tets"].get<long long>(), jr["accumulated"]["seconds"].get<double>(),
      jr["attenuation"]["seconds"].get<double>(), jr["accumulated"]["segments"].get<long long>());
    std::printf("  %-64s %5s %9s %8s %6s %8s %9s %9s %9s\n", "mapper", "model", "s/frame", "rmse", "max", ">2/255",
      "aligned", "1st frame", "resample");
    json jd;
    jd["tets"] = jr["accumulated"]["tets"];
    jd["reference_seconds"] = jr["accumulated"]["seconds"];
    jd["reference_seconds_attenuation"] = jr["attenuation"]["seconds"];
    double bestVtk = HUGE_VAL, ours = HUGE_VAL, vtkPt = HUGE_VAL;
    std::string bestVtkName;

    for (const auto& v : variants)
    {
      if (std::find(skip.begin(), skip.end(), v.name) != skip.end())
        continue;
      const std::string rowJson = out + "/" + d.name + "-" + v.name + ".json";
      std::remove(rowJson.c_str());
      crash = runChild([&]() {
        if (!load(d))
          return 3;
        auto property = makeProperty(d.grid);
        vtkNew<vtkCamera> camera;
        double b[6];
        d.grid->GetBounds(b);
        frame(camera, b, az, el, zoom);
        std::vector<double> times;
        std::vector<unsigned char> rgb;
        double firstFrame = 0.0, resampleSeconds = 0.0, liftingWait = -1.0, cpuSeconds = -1.0, cpuSecondsMin = -1.0;
        // TetViz's default sort lifts in the background after the first
        // frame (MPVO meanwhile): the timed frames start once it is done, so
        // that they do not share the cores with it (and use its result).
        auto waitLifting = [&](tvProjectedTetrahedraMapper* tm) {
#ifdef TVBENCH_HAVE_POWER_SORT
          if (auto* ps = tm ? tvPowerDiagramSort::SafeDownCast(tm->GetVisibilitySort()) : nullptr)
          {
            const double t0 = now();
            ps->WaitForLifting(600.0);
            liftingWait = now() - t0;
          }
#else
          (void)tm;
#endif
        };
        vtkSmartPointer<vtkImageData> resampled;
        vtkSmartPointer<vtkAbstractVolumeMapper> lastMapper;
        const int n = v.slow ? slowRepeat : repeat;
        if (!v.make)
        {
          // The kernel alone, through RenderToImage.
          vtkNew<tvProjectedTetrahedraMapper> m;
          lastMapper = m.Get();
          m->SetReuseProjection(reuseProjection);
          m->SetInputData(d.grid);
          vtkNew<vtkVolume> vol;
          vol->SetMapper(m);
          vol->SetProperty(property);
          vtkNew<vtkImageData> img;
          {
            const double t0 = now();
            m->RenderToImage(camera, vol, size, size, img);
            firstFrame = now() - t0;
          }
          waitLifting(m);
          std::vector<double> cpu;
          for (int k = 0; k < n; ++k)
          {
            const double t0 = now(), c0 = cpuNow();
            m->RenderToImage(camera, vol, size, size, img);
            times.push_back(now() - t0);
            cpu.push_back(cpuNow() - c0);
          }
          std::sort(cpu.begin(), cpu.end());
          if (!cpu.empty())
          {
            cpuSeconds = cpu[cpu.size() / 2];
            cpuSecondsMin = cpu.front();
          }
          rgb = rgbOf(img);
        }
        else
        {
          vtkNew<vtkRenderWindow> win;
          win->SetSize(size, size);
          win->SetMultiSamples(0);
          win->OffScreenRenderingOn();
          vtkNew<vtkRenderer> ren;
          ren->SetBackground(0, 0, 0);
          win->AddRenderer(ren);
          auto mapper = v.make();
          lastMapper = mapper;
          if (auto* tm = tvProjectedTetrahedraMapper::SafeDownCast(mapper))
            tm->SetReuseProjection(reuseProjection);
          if (v.resample)
          {
            // Resample To Image at 128^3, timed apart (done once per data).
            const double t0 = now();
            vtkNew<vtkResampleToImage> rs;
            rs->SetInputDataObject(d.grid);
            rs->SetSamplingDimensions(128, 128, 128);
            rs->Update();
            resampleSeconds = now() - t0;
            resampled = vtkSmartPointer<vtkImageData>::New();
            resampled->ShallowCopy(rs->GetOutput());
            const char* name = d.grid->GetPointData()->GetScalars()->GetName();
            resampled->GetPointData()->SetActiveScalars(name ? name : "");
            mapper->SetInputDataObject(resampled);
          }
          else
            mapper->SetInputDataObject(d.grid);
          vtkNew<vtkVolume> vol;
          vol->SetMapper(mapper);
          vol->SetProperty(property);
          ren->AddVolume(vol);
          ren->GetActiveCamera()->DeepCopy(camera);
          ren->ResetCameraClippingRange();
          // The first frame builds the mapper's structures: timed apart, for
          // every mapper alike (ZSweep included), and not in the median.
          {
            const double t0 = now();
            win->Render();
            firstFrame = now() - t0;
          }
          waitLifting(tvProjectedTetrahedraMapper::SafeDownCast(mapper));
          for (int k = 0; k < n; ++k)
          {
            const double t0 = now();
            win->Render();
            times.push_back(now() - t0);
          }
          vtkNew<vtkWindowToImageFilter> w2i;
          w2i->SetInput(win);
          w2i->SetInputBufferTypeToRGB();
          w2i->ReadFrontBufferOff();
          w2i->Update();
          rgb = rgbOf(w2i->GetOutput());
        }
        writePng(rgb, size, size, out + "/" + d.name + "-" + v.name + ".png");
        const std::vector<unsigned char> refRgb = readPng(refPngOf(v.attenuation));
        const Errors e = compare(rgb, refRgb, size, size);
        json jv;
        jv["label"] = v.label;
        jv["seconds_median"] = median(times);
        jv["seconds"] = times;
        jv["rmse"] = e.rmse;
        jv["max_error"] = e.maxErr;
        jv["share_above_2_of_255"] = e.above2;
        jv["covered_pixels"] = e.covered;
        jv["first_frame_seconds"] = firstFrame;
        jv["model"] = v.attenuation ? "attenuation" : "accumulated";
        if (liftingWait >= 0.0)
          jv["background_lifting_wait_seconds"] = liftingWait;
        if (cpuSeconds >= 0.0)
          jv["cpu_seconds_median"] = cpuSeconds;
        if (cpuSecondsMin >= 0.0)
          jv["cpu_seconds_min"] = cpuSecondsMin;
        if (auto* tm = tvProjectedTetrahedraMapper::SafeDownCast(lastMapper))
        {
          jv["sort_of_timed_frames"] = tm->GetLastSortMethodName();
          jv["order_repair_of_timed_frames"] = tm->GetLastOrderRepair();
          jv["fragments"] = tm->GetLastNumberOfFragments();
          jv["last_sort_seconds"] = tm->GetLastSortTime();
          jv["last_kernel_seconds"] = tm->GetLastRenderTime();
          jv["last_kernel_steps_seconds"] = { { "setup", tm->GetLastSetupTime() },
            { "projection", tm->GetLastProjectionTime() }, { "binning", tm->GetLastBinningTime() },
            { "tiles", tm->GetLastTileTime() } };
          jv["projection_reused_in_timed_frames"] = tm->GetLastProjectionReused() != 0;
        }
        if (v.resample)
          jv["resample_seconds"] = resampleSeconds;
        jv["rmse_best_half_pixel_shift"] = e.rmseAligned;
        jv["max_error_best_half_pixel_shift"] = e.maxAligned;
        jv["within_tolerance"] = e.rmse <= 1.0 / 255 && e.maxErr <= 4.0 / 255;
        // VTK's ray caster and ZSweep sample pixel corners: judged on the
        // half-pixel-aligned comparison as well (the better of the two).
        jv["within_tolerance_aligned"] =
          jv["within_tolerance"].get<bool>() || (e.rmseAligned <= 1.0 / 255 && e.maxAligned <= 4.0 / 255);
        std::ofstream(rowJson) << jv.dump();
        return 0;
      });
      if (!crash.empty())
      {
        std::printf("  %-64s %s\n", v.label.c_str(), ("FAILED: " + crash).c_str());
        std::fflush(stdout);
        jd["mappers"][v.name] = { { "label", v.label }, { "failed", crash } };
        if (v.name == "tv-window")
          failed = true;
        continue;
      }
      json jv;
      std::ifstream(rowJson) >> jv;
      const double t = jv["seconds_median"].get<double>();
      const bool within = jv["within_tolerance"].get<bool>();
      const bool withinAligned = jv["within_tolerance_aligned"].get<bool>();
      const std::string rs = jv.contains("resample_seconds")
        ? std::to_string(jv["resample_seconds"].get<double>()).substr(0, 6)
        : std::string("-");
      std::printf("  %-64s %5s %9.3f %8.3f %6.0f %7.2f%% %5.3f/%-3.0f %9.3f %9s %s\n", v.label.c_str(),
        v.attenuation ? "att" : "acc", t, 255 * jv["rmse"].get<double>(), 255 * jv["max_error"].get<double>(),
        100 * jv["share_above_2_of_255"].get<double>(), 255 * jv["rmse_best_half_pixel_shift"].get<double>(),
        255 * jv["max_error_best_half_pixel_shift"].get<double>(), jv["first_frame_seconds"].get<double>(), rs.c_str(),
        within ? "within tolerance" : (withinAligned ? "within tolerance (half-pixel aligned)" : ""));
      if (jv.contains("background_lifting_wait_seconds"))
      {
        std::printf("  %-64s after the first frame, waited %.3f s for the background lifting; timed frames "
                    "sorted by %s (k-buffer %d, %lld fragments",
          "", jv["background_lifting_wait_seconds"].get<double>(),
          jv.value("sort_of_timed_frames", std::string("?")).c_str(), jv.value("order_repair_of_timed_frames", -1),
          jv.value("fragments", -1LL));
        if (jv.contains("cpu_seconds_median"))
          std::printf(", %.3f CPU s/frame (min %.3f)", jv["cpu_seconds_median"].get<double>(),
            jv.value("cpu_seconds_min", -1.0));
        if (jv.contains("last_sort_seconds"))
        {
          const auto& k = jv["last_kernel_steps_seconds"];
          std::printf("; last frame: sort %.3f s, kernel %.3f s = set-up %.3f + projection %.3f + binning %.3f + "
                      "tiles %.3f",
            jv["last_sort_seconds"].get<double>(), jv["last_kernel_seconds"].get<double>(),
            k["setup"].get<double>(), k["projection"].get<double>(), k["binning"].get<double>(),
            k["tiles"].get<double>());
        }
        std::printf(")\n");
      }
      std::fflush(stdout);
      jd["mappers"][v.name] = jv;
      if (v.name == "tv-window" || v.name == "tv-window-attenuation")
      {
        if (v.name == "tv-window")
          ours = t;
        failed = failed || !within;
      }
      if (v.name == "vtk-pt-centroid")
        vtkPt = t;
      else if (v.name.rfind("tv-", 0) != 0 && v.cpu && withinAligned && t < bestVtk)
      {
        bestVtk = t;
        bestVtkName = v.label;
      }
    }
    if (vtkPt < HUGE_VAL && ours < HUGE_VAL)
    {
      std::printf("  vtkProjectedTetrahedraMapper as VTK ships it (default sort, SetMultiSamples(0)) %.3f s, "
                  "tvProjectedTetrahedraMapper %.3f s: %.2fx\n",
        vtkPt, ours, vtkPt / ours);
      jd["speedup_vs_vtk_projected_tetrahedra"] = vtkPt / ours;
    }
    if (bestVtk < HUGE_VAL && ours < HUGE_VAL)
    {
      std::printf("  fastest VTK CPU mapper within tolerance: %s, %.3f s; tvProjectedTetrahedraMapper is %.1fx faster\n",
        bestVtkName.c_str(), bestVtk, bestVtk / ours);
      jd["fastest_vtk_within_tolerance"] = bestVtkName;
      jd["speedup"] = bestVtk / ours;
    }
    else
      std::printf("  no VTK CPU mapper within tolerance (RMSE <= 1/255 and max <= 4/255)\n");
    std::printf("\n");
    all["datasets"][d.name] = jd;
  }
  if (!jsonFile.empty())
  {
    std::ofstream(jsonFile) << all.dump(2) << "\n";
  }
  return failed ? 1 : 0;
}
