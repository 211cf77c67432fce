// tetviz_bench_multires: the thesis's Table 5.4 (issue 13), levels of detail of
// the historical multiresolution model, each next to the full-resolution mesh
// measured in the same run by the same mapper.
//
//   tetviz_bench_multires [--data bluntfin|c60] [--rows 0,1,4] [--size 512]
//                         [--repeat 3] [--iso V] [--no-vtk] [--json FILE]
//                         [--prefix 0.1] [--out DIR] [--extract-calls 200]
//                         [--extract-only]
//
// One refinement model (tvMultiresBuild, history to 0 %) per dataset; per row
// (mu %, mu %) the uniform level (tvMultiresExtract SetError(mu)): vertices,
// tets, triangles of the isosurface (tvIntervalTreeContour; Blunt Fin's 1.244
// by default), the time of one volume rendering at SIZE x SIZE by
// tvProjectedTetrahedraMapper (RenderToImage, MPVO visibility sort, no
// background lifting: the frame a user would see) and by
// vtkProjectedTetrahedraMapper (its default vtkCellCenterDepthSort, in an
// offscreen window; needs X: run under scripts/xvfb.sh), each as a ratio of
// the same mapper on the full-resolution 6-tet mesh ("full" row). Extraction
// rate: output tets per second of the query + copy (GetExtractSeconds; the
// median of --repeat), for every uniform row and for a focus extraction
// (the coarsest row outside, the finest inside a sphere at the centre of
// radius diagonal/5). Model sizes: .vtu of the model (plain, and compact:
// LZMA, 32-bit ids, no life intervals) against the full mesh's .vtu written
// the same way. Time to first image when streaming: the .tvstream cut at
// --prefix of its bytes (a download in progress), read + extract (finest level
// of the prefix) + first frame, against the whole stream. Extraction rate over
// many calls (--extract-calls, ExtractRate.h): per uniform row and for the
// focus level, the median wall time of the query + copy and of the whole
// Update, and the median CPU time (all threads, and the calling thread's);
// --extract-only: the model and these figures only (no rendering). Stream
// sizes: the .tvstream in its compact layout (version 3, the default) and in
// the plain one (version 2), the compact one read back and checked equal to
// the plain one; --decimate-sizes: the same for a decimation model of the
// full mesh (history to --decimate-limit %); --sizes-only: the model and the
// file sizes only.
// Checks (FAILED and exit 1): every level's error and warping measured at every
// datum (tetviz::measureAccuracy, curvilinear) within its accuracy; the focus
// level within the focus accuracy inside the sphere and the coarse one
// outside; the counts the filter reports equal its output's; the whole stream
// extracts to the same level as the .vtu model; a prefix loads as a valid
// coarser model (fewer tets at 0 % than the whole).
#include "ExtractRate.h"
#include "LevelRendering.h"
#include "tvDatasetReader.h"
#include "tvIntervalTreeContour.h"
#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvMultiresModelReader.h"
#include "tvMultiresModelWriter.h"
#include "tvTetrahedralize.h"

#include "tetviz/Core.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/simplify/Accuracy.h"

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVersion.h>
#include <vtkVolumeProperty.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
using json = nlohmann::ordered_json;
using tetviz::Id;
using multiresbench::median;
using multiresbench::now;
using multiresbench::TetVizFrame;

bool exists(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0;
}

long long fileSize(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0 ? static_cast<long long>(s.st_size) : -1;
}

std::string loadAverage()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

int failures = 0;
void check(bool ok, const std::string& what)
{
  if (!ok)
  {
    ++failures;
    std::printf("FAILED: %s\n", what.c_str());
  }
}

long long writeVtu(vtkUnstructuredGrid* g, const std::string& file, bool compact)
{
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(file.c_str());
  w->SetInputData(g);
  if (compact)
  {
    w->SetCompressorTypeToLZMA();
    w->SetIdTypeToInt32();
  }
  w->Write();
  return fileSize(file);
}

vtkIdType triangles(vtkUnstructuredGrid* g, double iso)
{
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(g);
  c->SetValue(0, iso);
  c->Update();
  return c->GetOutput()->GetNumberOfCells();
}

/// The level's tets over the dataset's point ids (tvModelPoint).
std::vector<std::array<Id, 4>> tetsOverInput(vtkUnstructuredGrid* level)
{
  std::vector<std::array<Id, 4>> tets;
  vtkDataArray* ids = level->GetPointData()->GetArray("tvModelPoint");
  if (!ids)
    return tets;
  tets.reserve(level->GetNumberOfCells());
  for (vtkIdType c = 0; c < level->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* p;
    level->GetCellPoints(c, n, p);
    tets.push_back({ { static_cast<Id>(ids->GetTuple1(p[0])), static_cast<Id>(ids->GetTuple1(p[1])),
      static_cast<Id>(ids->GetTuple1(p[2])), static_cast<Id>(ids->GetTuple1(p[3])) } });
  }
  return tets;
}

struct Extraction
{
  vtkSmartPointer<vtkUnstructuredGrid> level;
  double seconds = 0; // median query + copy
};

Extraction extract(tvMultiresExtract* ex, int repeat)
{
  std::vector<double> t;
  for (int k = 0; k < std::max(repeat, 1); ++k)
  {
    ex->Modified();
    ex->Update();
    t.push_back(ex->GetExtractSeconds());
  }
  Extraction e;
  e.level = vtkSmartPointer<vtkUnstructuredGrid>::New();
  e.level->ShallowCopy(ex->GetOutput());
  e.seconds = median(t);
  check(ex->GetNumberOfOutputTetrahedra() == e.level->GetNumberOfCells() &&
      ex->GetNumberOfOutputVertices() == e.level->GetNumberOfPoints(),
    "the counts tvMultiresExtract reports differ from its output's");
  return e;
}
/// The mesh without its flat tets (exact orientation 0: Blunt Fin's 6-tet
/// split on its coincident grid lines), which the decimation refuses; the
/// same points and point data (as bench/simplify does).
vtkSmartPointer<vtkUnstructuredGrid> withoutFlatTets(vtkUnstructuredGrid* g, vtkIdType& dropped)
{
  auto r = vtkSmartPointer<vtkUnstructuredGrid>::New();
  r->SetPoints(g->GetPoints());
  r->GetPointData()->ShallowCopy(g->GetPointData());
  r->Allocate(g->GetNumberOfCells());
  dropped = 0;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* p;
    g->GetCellPoints(c, n, p);
    tetviz::Vec3 x[4];
    for (int k = 0; k < 4 && n == 4; ++k)
      g->GetPoint(p[k], x[k].data());
    if (n == 4 && tetviz::orientationExact(x[0], x[1], x[2], x[3]) != 0)
      r->InsertNextCell(VTK_TETRA, 4, p);
    else
      ++dropped;
  }
  return r;
}

/// A model's .tvstream in both layouts (BASE.tvstream compact, BASE-plain.tvstream).
struct StreamSizes
{
  long long compact = 0, plain = 0, chunks = 0, explicitTets = 0, tets = 0;
};

StreamSizes streamSizes(vtkUnstructuredGrid* model, const std::string& base)
{
  StreamSizes r;
  const std::string files[2] = { base + ".tvstream", base + "-plain.tvstream" };
  vtkSmartPointer<vtkUnstructuredGrid> read[2];
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<tvMultiresModelWriter> w;
    w->SetInputData(model);
    w->SetFileName(files[k].c_str());
    w->SetCompact(k == 0);
    check(w->Write() == 1, "cannot write " + files[k]);
    (k == 0 ? r.compact : r.plain) = fileSize(files[k]);
    if (k == 0)
    {
      r.chunks = w->GetNumberOfChunks();
      r.explicitTets = w->GetNumberOfExplicitTets();
    }
    vtkNew<tvMultiresModelReader> rd;
    rd->SetFileName(files[k].c_str());
    rd->Update();
    check(rd->GetComplete() && rd->GetVersion() == (k == 0 ? 3 : 2), "cannot read " + files[k] + " back");
    read[k] = rd->GetOutput();
  }
  // the compact file reads back to the plain one's model: every tet's
  // corners, its history steps, the points
  r.tets = model->GetNumberOfCells();
  bool same = read[0]->GetNumberOfCells() == read[1]->GetNumberOfCells() &&
    read[0]->GetNumberOfPoints() == read[1]->GetNumberOfPoints() && read[0]->GetNumberOfCells() == r.tets;
  for (const char* name : { "tvCreatedBy", "tvDestroyedBy" })
  {
    vtkDataArray* a = read[0]->GetCellData()->GetArray(name);
    vtkDataArray* b = read[1]->GetCellData()->GetArray(name);
    same = same && a && b;
    for (vtkIdType c = 0; same && c < read[0]->GetNumberOfCells(); ++c)
      same = a->GetTuple1(c) == b->GetTuple1(c);
  }
  for (vtkIdType c = 0; same && c < read[0]->GetNumberOfCells(); ++c)
  {
    vtkIdType na, nb;
    const vtkIdType *pa, *pb;
    read[0]->GetCellPoints(c, na, pa);
    read[1]->GetCellPoints(c, nb, pb);
    same = na == nb && std::equal(pa, pa + na, pb);
  }
  for (vtkIdType p = 0; same && p < read[0]->GetNumberOfPoints(); ++p)
    for (int k = 0; k < 3; ++k)
      same = same && read[0]->GetPoint(p)[k] == read[1]->GetPoint(p)[k];
  check(same, base + ": the compact stream does not read back to the plain stream's model");
  return r;
}

void printStreamSizes(const char* what, const StreamSizes& s, long long fullBytes, long long fullCompactBytes)
{
  std::printf("sizes: %s .tvstream compact %lld B (%.2fx the full .vtu, %.2fx the full .vtu compact; %lld chunks, "
              "%lld of %lld tets stored explicitly), plain %lld B (%.2fx the full .vtu); read back equal to the plain one\n",
    what, s.compact, double(s.compact) / fullBytes, double(s.compact) / fullCompactBytes, s.chunks, s.explicitTets,
    s.tets, s.plain, double(s.plain) / fullBytes);
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "tetviz_bench_multires: levels of detail of the multiresolution model (thesis Table 5.4)" };
  std::string data = "bluntfin", out = "bench-multires", jsonFile;
  std::vector<double> rows{ 0, 1, 4 };
  int size = 512, repeat = 3, extractCalls = 200;
  bool extractOnly = false, sizesOnly = false;
  double iso = NAN, prefix = 0.1;
  bool noVtk = false;
  app.add_option("--data", data, "bluntfin (default) or c60 (embedded)");
  app.add_option("--rows", rows, "accuracies in % (default 0,1,4)")->delimiter(',');
  app.add_option("--size", size, "image width and height (default 512)");
  app.add_option("--repeat", repeat, "timed frames and extractions (default 3; the median)");
  app.add_option("--iso", iso, "isovalue (default 1.244 on bluntfin, the mid-range otherwise)");
  app.add_option("--prefix", prefix, "share of the stream's bytes of the streamed first image (default 0.1)");
  app.add_flag("--no-vtk", noVtk, "skip vtkProjectedTetrahedraMapper (no X display)");
  app.add_option("--out", out, "folder for the model files (default bench-multires)");
  app.add_option("--json", jsonFile, "write every figure as JSON");
  app.add_option("--extract-calls", extractCalls, "extractions per level for the extraction rate (default 200; 0: none)");
  app.add_flag("--extract-only", extractOnly, "build the model and measure the extraction rate only");
  app.add_flag("--sizes-only", sizesOnly, "build the model and measure the file sizes only");
  bool decimateSizes = false;
  double decimateLimit = 4.0;
  app.add_flag("--decimate-sizes", decimateSizes, "also the sizes of a decimation model of the full mesh");
  app.add_option("--decimate-limit", decimateLimit, "the decimation history's coarsest accuracy, % (default 4)");
  CLI11_PARSE(app, argc, argv);
  ::mkdir(out.c_str(), 0755);

  std::string file;
  int function = -1;
  if (data == "bluntfin")
  {
    const char* e = std::getenv("TETVIZ_DATA");
    file = std::string(e ? e : TETVIZ_DEFAULT_DATA_DIR) + "/bluntfinxyz.bin";
    function = 100;
    if (std::isnan(iso))
      iso = 1.244;
  }
  else if (data == "c60")
    file = std::string(TETVIZ_EMBEDDED_DATA_DIR) + "/c60.vti";
  else
  {
    std::fprintf(stderr, "unknown dataset %s\n", data.c_str());
    return 2;
  }
  if (!exists(file))
  {
    std::printf("%s: %s not found, skipped\n", data.c_str(), file.c_str());
    return 0;
  }
  std::printf("tetviz_bench_multires: %s, %dx%d, repeat %d, VTK %s, load average %s\n", data.c_str(), size, size,
    repeat, vtkVersion::GetVTKVersion(), loadAverage().c_str());

  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(file.c_str());
  if (function >= 0)
    reader->SetScalarFunctionNumber(function);
  reader->Update();
  vtkDataSet* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds || !ds->GetPointData()->GetScalars())
  {
    std::fprintf(stderr, "cannot read %s\n", file.c_str());
    return 2;
  }
  double range[2];
  ds->GetPointData()->GetScalars()->GetRange(range, 0);
  if (std::isnan(iso))
    iso = 0.5 * (range[0] + range[1]);
  vtkNew<tvTetrahedralize> tet;
  tet->SetInputData(ds);
  tet->SetTetsPerHex(6);
  tet->Update();
  vtkUnstructuredGrid* full = tet->GetOutput();
  double b[6];
  full->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  auto property = multiresbench::makeProperty(range, diag);
  vtkNew<vtkCamera> camera;
  multiresbench::frameCamera(camera, b);

  // The data, for the accuracy measured at every datum.
  const Id n = ds->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(n)), f(static_cast<std::size_t>(n));
  for (Id i = 0; i < n; ++i)
  {
    ds->GetPoint(i, &xyz[3 * i]);
    f[i] = ds->GetPointData()->GetScalars()->GetComponent(i, 0);
  }
  std::array<Id, 3> dims{ { 0, 0, 0 } };
  if (auto* sg = vtkStructuredGrid::SafeDownCast(ds))
  {
    int d[3];
    sg->GetDimensions(d);
    dims = { d[0], d[1], d[2] };
  }
  const tetviz::PointsView pts(xyz.data(), n);
  const tetviz::ScalarView sc(f.data(), n);

  json j;
  j["dataset"] = data;
  j["size"] = size;
  j["load_average"] = loadAverage();
  j["isovalue"] = iso;

  // Build: plain and compact.
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(ds);
  build->SetMethodToRefine();
  build->SetLimitError(0.0);
  double t0 = now();
  build->Update();
  const double buildSeconds = now() - t0;
  vtkUnstructuredGrid* model = build->GetOutput();
  std::printf("model: %lld tets ever, build %.2f s\n", static_cast<long long>(model->GetNumberOfCells()), buildSeconds);
  if (extractCalls > 0)
  {
    // The extraction rate over many calls, uniform rows and the focus level.
    json jx = json::array();
    vtkNew<tvMultiresExtract> rx;
    rx->SetInputData(model);
    auto one = [&](const std::string& label, int calls, bool keep = false) {
      const multiresbench::ExtractRate r = multiresbench::measureExtractRate(rx, calls, keep);
      std::printf("%s\n", multiresbench::describe(label, r).c_str());
      jx.push_back({ { "level", label }, { "levels_kept", keep }, { "tets", r.tets }, { "calls", r.calls },
        { "extract_seconds_median", r.extractSeconds }, { "extract_seconds_fastest", r.fastestSeconds },
        { "update_seconds_median", r.updateSeconds }, { "cpu_seconds_median", r.cpuSeconds },
        { "thread_cpu_seconds_median", r.threadCpuSeconds } });
    };
    std::printf("extraction rate, load average %s\n", loadAverage().c_str());
    for (double mu : rows)
    {
      rx->SetError(mu);
      char label[64];
      std::snprintf(label, sizeof label, "uniform (%g%%,%g%%)", mu, mu);
      one(label, extractCalls);
      one(std::string(label) + ", each level kept by a consumer", extractCalls, true);
    }
    const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    rx->SetError(*std::max_element(rows.begin(), rows.end()));
    rx->SetFocusCenter(c[0], c[1], c[2]);
    rx->SetFocusRadius(diag / 5);
    rx->SetFocusError(*std::min_element(rows.begin(), rows.end()));
    one("focus", std::max(3, extractCalls / 20)); // a selective refinement: 0.1-1 s a call
    std::printf("load average after %s\n", loadAverage().c_str());
    j["extract_rate"] = jx;
    if (extractOnly)
    {
      if (!jsonFile.empty())
      {
        std::ofstream o(jsonFile);
        o << j.dump(2) << "\n";
      }
      return failures ? 1 : 0;
    }
  }
  vtkNew<tvMultiresBuild> buildCompact;
  buildCompact->SetInputData(ds);
  buildCompact->SetMethodToRefine();
  buildCompact->SetLimitError(0.0);
  buildCompact->CompactModelOn();
  buildCompact->Update();
  const long long fullBytes = writeVtu(full, out + "/full.vtu", false);
  const long long fullCompactBytes = writeVtu(full, out + "/full-compact.vtu", true);
  const long long modelBytes = writeVtu(model, out + "/model.vtu", false);
  const long long compactBytes = writeVtu(buildCompact->GetOutput(), out + "/model-compact.vtu", true);
  const std::string stream = out + "/model.tvstream";
  const StreamSizes ss = streamSizes(model, out + "/model");
  const long long streamBytes = ss.compact;
  std::printf("model: %lld tets ever, %lld steps, build %.2f s; full mesh %lld tets\n",
    static_cast<long long>(model->GetNumberOfCells()), static_cast<long long>(build->GetNumberOfSteps()),
    buildSeconds, static_cast<long long>(full->GetNumberOfCells()));
  std::printf("sizes: full .vtu %lld B; full .vtu compact %lld B; model .vtu %lld B (%.2fx the full .vtu); compact model "
              ".vtu %lld B (%.2fx the full .vtu, %.2fx the full .vtu compact)\n",
    fullBytes, fullCompactBytes, modelBytes, double(modelBytes) / fullBytes, compactBytes,
    double(compactBytes) / fullBytes, double(compactBytes) / fullCompactBytes);
  printStreamSizes("refinement", ss, fullBytes, fullCompactBytes);
  j["bytes"] = { { "full", fullBytes }, { "full_compact", fullCompactBytes }, { "model", modelBytes },
    { "model_compact", compactBytes }, { "stream", streamBytes }, { "stream_plain", ss.plain },
    { "stream_chunks", ss.chunks }, { "stream_explicit_tets", ss.explicitTets } };
  if (decimateSizes)
  {
    vtkIdType flat = 0;
    const auto valid = withoutFlatTets(full, flat);
    std::printf("decimation input: the full mesh without its %lld flat tets, %lld tets\n", static_cast<long long>(flat),
      static_cast<long long>(valid->GetNumberOfCells()));
    vtkNew<tvMultiresBuild> dec;
    dec->SetInputData(valid);
    dec->SetMethodToDecimate();
    dec->SetLimitError(decimateLimit);
    tetviz::Timer dt;
    dec->Update();
    const double decSeconds = dt.seconds();
    vtkUnstructuredGrid* dm = dec->GetOutput();
    check(dm->GetNumberOfCells() > 0, "the decimation model is empty");
    if (dm->GetNumberOfCells() == 0)
      return 1;
    std::printf("decimation model (to %g %%): %lld tets ever, %lld steps, build %.2f s\n", decimateLimit,
      static_cast<long long>(dm->GetNumberOfCells()), static_cast<long long>(dec->GetNumberOfSteps()), decSeconds);
    const long long dmBytes = writeVtu(dm, out + "/model-decimate.vtu", false);
    const StreamSizes ds = streamSizes(dm, out + "/model-decimate");
    std::printf("sizes: decimation model .vtu %lld B (%.2fx the full .vtu)\n", dmBytes, double(dmBytes) / fullBytes);
    printStreamSizes("decimation", ds, fullBytes, fullCompactBytes);
    j["decimation"] = { { "limit", decimateLimit }, { "tets", dm->GetNumberOfCells() },
      { "steps", dec->GetNumberOfSteps() }, { "build_seconds", decSeconds }, { "model", dmBytes },
      { "stream", ds.compact }, { "stream_plain", ds.plain }, { "stream_chunks", ds.chunks },
      { "stream_explicit_tets", ds.explicitTets } };
  }
  if (sizesOnly)
  {
    if (!jsonFile.empty())
    {
      std::ofstream o(jsonFile);
      o << j.dump(2) << "\n";
    }
    return failures ? 1 : 0;
  }
  j["build_seconds"] = buildSeconds;
  j["model_tets"] = model->GetNumberOfCells();
  j["steps"] = build->GetNumberOfSteps();

  // The full-resolution rows: the peers of every ratio.
  double fullFirst = 0;
  TetVizFrame fullFig;
  const double fullTv = multiresbench::renderTetViz(full, property, camera, size, repeat, &fullFirst, &fullFig);
  const double fullVtk = noVtk ? 0.0 : multiresbench::renderVtk(full, property, camera, size, repeat);
  const vtkIdType fullTri = triangles(full, iso);

  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  vtkNew<tvMultiresModelReader> whole;
  whole->SetFileName(stream.c_str());
  whole->Update();
  vtkNew<tvMultiresExtract> exStream;
  exStream->SetInputConnection(whole->GetOutputPort());

  std::printf("\n%-12s %9s %9s %10s %11s %8s %8s %11s %8s %8s %11s %8s %12s %11s %11s\n", "row", "vertices", "tets",
    "triangles", "TetViz s", "ratio", "sort s", "fragments", "tiles s", "ns/frag", "VTK PT s", "ratio", "extract s",
    "M tets/s", "error %");
  std::printf("%-12s %9lld %9lld %10lld %11.3f %8s %8.3f %11lld %8.3f %8.2f %11.3f %8s %12s %11s %11s\n", "full",
    (long long)full->GetNumberOfPoints(), (long long)full->GetNumberOfCells(), (long long)fullTri, fullTv, "1",
    fullFig.sortSeconds, fullFig.fragments, fullFig.tileSeconds, fullFig.nsPerFragment(), fullVtk, "1", "-", "-", "0");
  json jr = json::array();
  jr.push_back({ { "row", "full" }, { "vertices", full->GetNumberOfPoints() }, { "tets", full->GetNumberOfCells() },
    { "triangles", fullTri }, { "tetviz_seconds", fullTv }, { "tetviz_first_frame_seconds", fullFirst },
    { "tetviz_sort_seconds", fullFig.sortSeconds }, { "tetviz_fragments", fullFig.fragments },
    { "tetviz_tile_seconds", fullFig.tileSeconds }, { "vtk_pt_seconds", fullVtk } });
  long long fragmentsAt1 = -1;
  double ratioAt1 = NAN, ratioAt1Vtk = NAN;
  double tvAt0 = NAN, vtAt0 = NAN, tvAt1 = NAN, vtAt1 = NAN; // (0%,0%): the thesis's full-accuracy row
  for (double mu : rows)
  {
    ex->FocusOff();
    ex->SetMaximumNumberOfTets(0);
    ex->SetError(mu);
    const Extraction e = extract(ex, repeat);
    vtkUnstructuredGrid* level = e.level;
    const auto tets = tetsOverInput(level);
    const auto acc = tetviz::measureAccuracy(pts, sc, tets, dims);
    char label[64];
    std::snprintf(label, sizeof label, "(%g%%,%g%%)", mu, mu);
    check(acc.maxError <= mu / 100 + 1e-12 && acc.maxWarping <= mu / 100 + 1e-12,
      std::string(label) + ": measured error " + std::to_string(100 * acc.maxError) + " % / warping " +
        std::to_string(100 * acc.maxWarping) + " % above the accuracy");
    exStream->SetError(mu);
    exStream->Update();
    check(exStream->GetOutput()->GetNumberOfCells() == level->GetNumberOfCells(),
      std::string(label) + ": the whole stream's level differs from the .vtu model's");
    check(level->GetNumberOfCells() <= full->GetNumberOfCells() + full->GetNumberOfCells() / 10,
      std::string(label) + ": the level has far more tets than the full mesh");
    double first = 0;
    TetVizFrame fig;
    const double tv = multiresbench::renderTetViz(level, property, camera, size, repeat, &first, &fig);
    const double vt = noVtk ? 0.0 : multiresbench::renderVtk(level, property, camera, size, repeat);
    const vtkIdType tri = triangles(level, iso);
    const double rate = e.seconds > 0 ? level->GetNumberOfCells() / e.seconds : 0.0;
    if (mu == 0.0)
    {
      tvAt0 = tv;
      vtAt0 = noVtk ? NAN : vt;
    }
    if (mu == 1.0)
    {
      tvAt1 = tv;
      vtAt1 = noVtk ? NAN : vt;
      ratioAt1 = tv / fullTv;
      fragmentsAt1 = fig.fragments;
      ratioAt1Vtk = noVtk ? NAN : vt / fullVtk;
    }
    std::printf("%-12s %9lld %9lld %10lld %11.3f %8.3f %8.3f %11lld %8.3f %8.2f %11.3f %8.3f %12.5f %11.2f %11.3f\n",
      label, (long long)level->GetNumberOfPoints(), (long long)level->GetNumberOfCells(), (long long)tri, tv,
      tv / fullTv, fig.sortSeconds, fig.fragments, fig.tileSeconds, fig.nsPerFragment(), vt,
      noVtk ? 0.0 : vt / fullVtk, e.seconds, rate / 1e6, 100 * acc.maxError);
    jr.push_back({ { "row", label }, { "accuracy", mu }, { "vertices", level->GetNumberOfPoints() },
      { "tets", level->GetNumberOfCells() }, { "triangles", tri }, { "tetviz_seconds", tv },
      { "tetviz_first_frame_seconds", first }, { "tetviz_ratio", tv / fullTv },
      { "tetviz_sort_seconds", fig.sortSeconds }, { "tetviz_fragments", fig.fragments },
      { "tetviz_tile_seconds", fig.tileSeconds }, { "vtk_pt_seconds", vt },
      { "vtk_pt_ratio", noVtk ? 0.0 : vt / fullVtk }, { "extract_seconds", e.seconds }, { "tets_per_second", rate },
      { "measured_error", acc.maxError }, { "measured_warping", acc.maxWarping } });
  }
  j["rows"] = jr;

  // A focus extraction: the coarsest row outside, the finest inside.
  {
    const double coarse = *std::max_element(rows.begin(), rows.end());
    const double fine = *std::min_element(rows.begin(), rows.end());
    const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    const double r = diag / 5;
    ex->SetError(coarse);
    ex->SetFocusCenter(c[0], c[1], c[2]);
    ex->SetFocusRadius(r);
    ex->SetFocusError(fine);
    const Extraction e = extract(ex, repeat);
    std::vector<double> errs, warps;
    tetviz::measureAccuracyPerDatum(pts, sc, tetsOverInput(e.level), errs, warps, dims);
    double inside = 0, outside = 0;
    for (Id i = 0; i < n; ++i)
    {
      const double* p = &xyz[3 * i];
      const double d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]);
      (d2 < r * r ? inside : outside) = std::max(d2 < r * r ? inside : outside, errs[i]);
    }
    check(inside <= fine / 100 + 1e-12 && outside <= coarse / 100 + 1e-12,
      "focus: measured error " + std::to_string(100 * inside) + " % inside, " + std::to_string(100 * outside) +
        " % outside, above the accuracies");
    const double rate = e.seconds > 0 ? e.level->GetNumberOfCells() / e.seconds : 0.0;
    std::printf("\nfocus (%g%% outside, %g%% inside a sphere of radius diagonal/5 at the centre): %lld tets in %.5f s "
                "(%.2f M tets/s); measured error %.3f %% inside, %.3f %% outside\n",
      coarse, fine, (long long)e.level->GetNumberOfCells(), e.seconds, rate / 1e6, 100 * inside, 100 * outside);
    j["focus"] = { { "error", coarse }, { "focus_error", fine }, { "radius", r }, { "tets", e.level->GetNumberOfCells() },
      { "extract_seconds", e.seconds }, { "tets_per_second", rate }, { "measured_inside", inside },
      { "measured_outside", outside } };
  }

  // Time to first image when streaming: a prefix of the file against the whole.
  {
    const std::string cut = out + "/model-prefix.tvstream";
    {
      std::ifstream in(stream, std::ios::binary);
      std::vector<char> bytes(static_cast<std::size_t>(streamBytes * std::min(std::max(prefix, 0.0), 1.0)));
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      std::ofstream o(cut, std::ios::binary | std::ios::trunc);
      o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    auto firstImage = [&](const std::string& file, vtkIdType& tets, bool& complete, double& readS, double& extractS) {
      const double s0 = now();
      vtkNew<tvMultiresModelReader> rd;
      rd->SetFileName(file.c_str());
      rd->Update();
      readS = now() - s0;
      complete = rd->GetComplete();
      vtkNew<tvMultiresExtract> e;
      e->SetInputConnection(rd->GetOutputPort());
      e->SetError(0.0);
      const double s1 = now();
      e->Update();
      extractS = now() - s1;
      tets = e->GetOutput()->GetNumberOfCells();
      vtkNew<vtkUnstructuredGrid> level;
      level->ShallowCopy(e->GetOutput());
      double first = 0;
      multiresbench::renderTetViz(level, property, camera, size, 0, &first);
      return now() - s0;
    };
    vtkIdType tetsCut = 0, tetsWhole = 0;
    bool completeCut = true, completeWhole = false;
    double rc = 0, ec = 0, rw = 0, ew = 0;
    const double tCut = firstImage(cut, tetsCut, completeCut, rc, ec);
    const double tWhole = firstImage(stream, tetsWhole, completeWhole, rw, ew);
    check(completeWhole && (prefix >= 1.0 || !completeCut), "stream: the whole file is not complete or the cut one is");
    check(tetsCut > 0 && (prefix >= 1.0 || tetsCut < tetsWhole), "stream: the prefix did not load as a coarser model");
    std::printf("first image when streaming: %.0f %% of the stream (%lld B): %.3f s (read %.3f, extract %.3f), "
                "%lld tets; whole stream: %.3f s (read %.3f, extract %.3f), %lld tets; ratio %.3f\n",
      100 * prefix, static_cast<long long>(streamBytes * prefix), tCut, rc, ec, (long long)tetsCut, tWhole, rw, ew,
      (long long)tetsWhole, tCut / tWhole);
    j["streaming"] = { { "prefix", prefix }, { "prefix_seconds", tCut }, { "prefix_read_seconds", rc },
      { "prefix_tets", tetsCut }, { "whole_seconds", tWhole }, { "whole_read_seconds", rw }, { "whole_tets", tetsWhole } };
  }
  if (!std::isnan(ratioAt1))
    std::printf("rendering time at (1%%,1%%): tvProjectedTetrahedraMapper %.3fx the full mesh's, "
                "vtkProjectedTetrahedraMapper %.3fx (target <= 0.4x)\n",
      ratioAt1, ratioAt1Vtk);
  if (!std::isnan(ratioAt1) && fragmentsAt1 > 0 && fullFig.fragments > 0)
    std::printf("fragments at (1%%,1%%): %.3fx the full mesh's (TetViz's frame is mostly its tiles, whose cost is "
                "per fragment: see the ns/frag column)\n",
      static_cast<double>(fragmentsAt1) / fullFig.fragments);
  if (tvAt0 == tvAt0 && tvAt1 == tvAt1)
    std::printf("rendering time at (1%%,1%%) against the (0%%,0%%) level (Table 5.4's full-accuracy row, the model's "
                "full resolution): tvProjectedTetrahedraMapper %.3fx, vtkProjectedTetrahedraMapper %.3fx\n",
      tvAt1 / tvAt0, vtAt1 / vtAt0);
  if (!jsonFile.empty())
  {
    std::ofstream o(jsonFile);
    o << j.dump(2) << "\n";
  }
  std::printf(failures ? "multires bench: %d check(s) FAILED\n" : "multires bench: every check passed\n", failures);
  return failures ? 1 : 0;
}
