// tetviz_bench_simplify: the thesis's Tables 5.1-5.3 (issue 12), both
// simplification methods, next to vtkUnstructuredGridQuadricDecimation.
//
//   tetviz_bench_simplify [--data bluntfin,post,post153,c60,c60-64,c60-128]
//                         [--methods refine,decimate,vtk] [--rows 4,3,2,1,0.5,0.2,0.1,0]
//                         [--blocks N] [--vtk-tets N,...] [--vtk-timeout S] [--json FILE]
//
// Per dataset and method, ONE run records the history from the coarsest row
// to the finest (refinement: 4% -> 0%; decimation: 0% -> 4%); every row is
// then the level of that history at delta = epsilon = the row's accuracy:
// vertices and tets, and its accuracy measured at every datum
// (tetviz::measureAccuracy: exact location, curvilinear warping for the
// refinement of a curvilinear grid, projection on the boundary for data
// outside a decimated mesh). Time and peak memory are the whole run's, in a
// child process of its own (peak resident set size, the dataset included;
// "data MiB" is the resident size before the run). The VTK row decimates the
// same 6-tet mesh with vtkUnstructuredGridQuadricDecimation to the tet count
// of each decimation row and measures its error the same way.
// A row whose measured accuracy is above the requested one prints FAILED and
// the bench exits 1.
#include "../ChildProcess.h"
#include "tvDatasetReader.h"
#include "tvKernelBridgeInternal.h"
#include "tvTetrahedralize.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/simplify/Accuracy.h"
#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridQuadricDecimation.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace
{
using json = nlohmann::json;
using tetviz::Id;

bool exists(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string dataDir()
{
  const char* d = std::getenv("TETVIZ_DATA");
  return d ? d : TETVIZ_DEFAULT_DATA_DIR;
}

struct Dataset
{
  std::string name, file;
  int function = -1;
  std::vector<long long> thesisVertices; // Tables 5.1-5.3 at the default rows, empty when none
};

/// The thesis's vertex counts at 4,3,2,1,0.5,0.2,0.1,0 %.
std::vector<Dataset> knownDatasets(const std::string& generated)
{
  return {
    { "bluntfin", dataDir() + "/bluntfinxyz.bin", -1, { 3612, 5296, 8263, 14162, 19620, 27351, 32945, 40960 } },
    { "post", dataDir() + "/postxyz.bin", -1, { 8282, 13177, 20773, 33681, 48418, 69568, 87085, 109744 } },
    { "post153", dataDir() + "/postxyz.bin", 153, {} },
    { "c60", std::string(TETVIZ_EMBEDDED_DATA_DIR) + "/c60.vti", -1,
      { 7125, 8680, 10808, 14372, 18090, 22982, 26854, 32768 } }, // the thesis's BuckyBall 32^3 (Table 5.2)
    // The thesis's BuckyBall 64^3 and 128^3 by block-decomposition refinement (Table 5.3); the C60-like
    // field is synthetic, so these rows compare sizes of like fields, not of the same data.
    { "c60-64", generated + "/c60-64.vti", -1, { 17164, 22833, 33202, 58014, 86633, 125711, 161378, 262144 } },
    { "c60-128", generated + "/c60-128.vti", -1,
      { 28272, 41262, 67878, 143936, 269195, 537843, 780509, 2097151 } },
  };
}

struct Loaded
{
  vtkSmartPointer<vtkDataSet> data;          // the grid as read
  vtkSmartPointer<vtkUnstructuredGrid> tets; // its 6-tet split
  std::vector<double> xyz, f;
  std::array<Id, 3> dims{ { 0, 0, 0 } };
  bool curvilinear = false;
};

Loaded load(const Dataset& d)
{
  Loaded L;
  vtkNew<tvDatasetReader> r;
  r->SetFileName(d.file.c_str());
  if (d.function >= 0)
    r->SetScalarFunctionNumber(d.function);
  r->Update();
  L.data = vtkDataSet::SafeDownCast(r->GetOutputDataObject(0));
  if (!L.data || !L.data->GetPointData()->GetScalars())
    throw std::runtime_error("cannot read " + d.file);
  const vtkIdType n = L.data->GetNumberOfPoints();
  L.xyz.resize(3 * static_cast<std::size_t>(n));
  L.f.resize(static_cast<std::size_t>(n));
  vtkDataArray* s = L.data->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < n; ++i)
  {
    L.data->GetPoint(i, &L.xyz[3 * i]);
    L.f[i] = s->GetComponent(i, 0);
  }
  int dims[3] = { 0, 0, 0 };
  if (auto* sg = vtkStructuredGrid::SafeDownCast(L.data))
  {
    sg->GetDimensions(dims);
    L.curvilinear = true;
  }
  else if (auto* im = vtkImageData::SafeDownCast(L.data))
    im->GetDimensions(dims);
  L.dims = { dims[0], dims[1], dims[2] };
  return L;
}

vtkSmartPointer<vtkUnstructuredGrid> tetrahedralize(vtkDataSet* data)
{
  vtkNew<tvTetrahedralize> t;
  t->SetInputData(data);
  t->SetTetsPerHex(6);
  t->Update();
  return t->GetOutput();
}

long rssKiB(const char* key)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0)
      return std::atol(line.c_str() + std::strlen(key));
  return -1;
}

using tvbench::runChild;

std::vector<Id> usedVertices(const std::vector<std::array<Id, 4>>& tets)
{
  std::vector<Id> v;
  v.reserve(tets.size());
  for (const auto& t : tets)
    v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// One method's history run and every row measured (in the child).
json runMethod(const Dataset& d, const std::string& method, const std::vector<double>& rows, int blocks)
{
  Loaded L = load(d);
  const Id n = static_cast<Id>(L.f.size());
  const tetviz::PointsView pts(L.xyz.data(), n);
  const tetviz::ScalarView sc(L.f.data(), n);
  const double coarse = *std::max_element(rows.begin(), rows.end()) / 100.0;
  const double fine = *std::min_element(rows.begin(), rows.end()) / 100.0;
  tetviz::SimplifyOptions o;
  o.recordHistory = true;
  tetviz::SimplifiedMesh r;
  std::vector<Id> inputTets;
  const long dataKiB = rssKiB("VmRSS:");
  tetviz::Timer timer;
  if (method == "refine")
  {
    tetviz::RefinementInput in;
    in.points = pts;
    in.scalars = sc;
    in.domain = L.curvilinear ? tetviz::RefinementDomain::Curvilinear : tetviz::RefinementDomain::Regular;
    in.gridDims = L.dims;
    o.maxError = o.maxWarping = coarse;
    o.historyError = o.historyWarping = fine;
    if (blocks > 1)
    {
      tetviz::BlockDecomposition b;
      b.blocks = { { blocks, blocks, blocks } };
      r = tetviz::refineDelaunayInBlocks(in, o, b);
    }
    else
      r = tetviz::refineDelaunay(in, o);
  }
  else
  {
    // The 6-tet split, without the tets that are flat on coincident points
    // (Blunt Fin's grid lines (i,0,0) and (i,1,0)): the decimation takes a
    // valid mesh only.
    L.tets = tetrahedralize(L.data);
    tetviz::TetsView tv;
    std::vector<Id> buf;
    tvKernelBridge::viewTets(L.tets, tv, buf);
    for (Id t = 0; t < tv.size(); ++t)
    {
      const Id* v = tv[t];
      if (tetviz::orientationExact(pts[v[0]], pts[v[1]], pts[v[2]], pts[v[3]]) != 0)
        inputTets.insert(inputTets.end(), v, v + 4);
    }
    tetviz::MeshView mesh;
    mesh.points = pts;
    mesh.tets = tetviz::TetsView(inputTets.data(), static_cast<Id>(inputTets.size() / 4));
    mesh.scalars = sc;
    o.maxError = o.maxWarping = fine;
    o.historyError = o.historyWarping = coarse;
    timer.reset();
    r = tetviz::decimateEdgeCollapse(mesh, o);
  }
  const double seconds = timer.seconds();
  json j;
  j["seconds"] = seconds;
  j["data_mib"] = dataKiB / 1024.0;
  j["peak_mib"] = rssKiB("VmHWM:") / 1024.0;
  j["steps"] = r.history.steps.size();
  j["tets_ever"] = r.history.tets.size();
  j["input_tets"] = inputTets.size() / 4;
  json jr = json::array();
  for (double row : rows)
  {
    const double mu = row / 100.0;
    const Id steps = tetviz::historyStepsFor(r.history, mu, mu);
    const auto tets = tetviz::historyMesh(r.history, steps);
    const auto acc = tetviz::measureAccuracy(pts, sc, tets,
      method == "refine" && L.curvilinear ? L.dims : std::array<Id, 3>{ { 0, 0, 0 } });
    Id flat = 0;
    for (const auto& t : tets)
      flat += tetviz::orientationExact(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]) == 0 ? 1 : 0;
    jr.push_back({ { "accuracy", row }, { "vertices", usedVertices(tets).size() }, { "tets", tets.size() },
      { "flat_tets", flat }, { "measured_error", acc.maxError }, { "measured_warping", acc.maxWarping },
      { "outside", acc.outside } });
  }
  j["rows"] = jr;
  return j;
}

/// vtkUnstructuredGridQuadricDecimation to one tet count, measured.
json runVtk(const Dataset& d, long long target)
{
  Loaded L = load(d);
  const Id n = static_cast<Id>(L.f.size());
  L.tets = tetrahedralize(L.data);
  const char* name = L.tets->GetPointData()->GetScalars()->GetName();
  {
    vtkNew<vtkUnstructuredGridQuadricDecimation> q;
    q->SetInputData(L.tets);
    q->SetTargetReduction(1.0 - double(target) / double(L.tets->GetNumberOfCells()));
    if (name)
      q->SetScalarsName(name);
    tetviz::Timer timer;
    q->Update();
    const double seconds = timer.seconds();
    vtkUnstructuredGrid* out = q->GetOutput();
    tetviz::MeshView m;
    std::vector<double> pbuf, sbuf;
    std::vector<Id> tbuf;
    tvKernelBridge::viewPoints(out->GetPoints(), m.points, pbuf);
    tvKernelBridge::viewTets(out, m.tets, tbuf);
    // VTK 9.1's decimator writes the decimated field as "scalars".
    vtkDataArray* s = name ? out->GetPointData()->GetArray(name) : nullptr;
    if (!s)
      s = out->GetPointData()->GetArray("scalars");
    if (!s)
      s = out->GetPointData()->GetScalars();
    if (!s)
      throw std::runtime_error("vtkUnstructuredGridQuadricDecimation dropped the scalars");
    tvKernelBridge::viewScalars(s, 0, m.scalars, sbuf);
    const auto acc =
      tetviz::measureAccuracyOf(m, tetviz::PointsView(L.xyz.data(), n), tetviz::ScalarView(L.f.data(), n));
    return json{ { "target_tets", target }, { "tets", out->GetNumberOfCells() },
      { "vertices", out->GetNumberOfPoints() }, { "seconds", seconds }, { "measured_error", acc.maxError },
      { "measured_warping", acc.maxWarping } };
  }
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "tetviz_bench_simplify: refinement and decimation (thesis Tables 5.1-5.3) next to "
                "vtkUnstructuredGridQuadricDecimation" };
  std::vector<std::string> names{ "bluntfin", "post", "c60" };
  std::vector<std::string> methods{ "refine", "decimate", "vtk" };
  std::vector<double> rows{ 4, 3, 2, 1, 0.5, 0.2, 0.1, 0 };
  int blocks = 1;
  std::vector<long long> vtkTets;
  double vtkTimeout = 0;
  std::string jsonFile, generated = ".";
  app.add_option("--data", names, "bluntfin, post, post153 (velocity magnitude), c60, c60-64, c60-128")->delimiter(',');
  app.add_option("--methods", methods, "refine, decimate, vtk")->delimiter(',');
  app.add_option("--rows", rows, "accuracies delta = epsilon, percent")->delimiter(',');
  app.add_option("--blocks", blocks, "refine by N^3 parallel blocks (thesis 5.3.1)");
  app.add_option("--generated", generated, "folder of c60-64.vti / c60-128.vti (tetviz_generate_data --c60-size N)");
  app.add_option("--vtk-tets", vtkTets,
       "VTK row: these tet counts (one per row) instead of the decimation's (e.g. from an earlier run)")
    ->delimiter(',');
  app.add_option("--vtk-timeout", vtkTimeout, "VTK row: stop a row after this many seconds (0: no limit)");
  app.add_option("--json", jsonFile, "write the figures as JSON");
  CLI11_PARSE(app, argc, argv);

  json all;
  bool failed = false;
  const std::string tmp = "/tmp/tetviz-bench-simplify-" + std::to_string(getpid()) + ".json";
  for (const std::string& name : names)
  {
    const auto known = knownDatasets(generated);
    auto it = std::find_if(known.begin(), known.end(), [&](const Dataset& d) { return d.name == name; });
    if (it == known.end())
    {
      std::fprintf(stderr, "unknown dataset %s\n", name.c_str());
      return 2;
    }
    const Dataset& d = *it;
    if (!exists(d.file))
    {
      std::printf("%s: %s not found, skipped\n", name.c_str(), d.file.c_str());
      continue;
    }
    std::printf("%s (%s%s)\n", name.c_str(), d.file.c_str(), d.function >= 0 ? ", function 153" : "");
    json jd;
    std::vector<long long> decimatedTets;
    for (const std::string& m : methods)
    {
      if (m == "vtk")
        continue;
      std::remove(tmp.c_str());
      const std::string crash = runChild([&]() {
        std::ofstream(tmp) << runMethod(d, m, rows, blocks).dump();
        return 0;
      });
      if (!crash.empty())
      {
        std::printf("  %s: FAILED (%s)\n", m.c_str(), crash.c_str());
        failed = true;
        continue;
      }
      json j;
      std::ifstream(tmp) >> j;
      std::printf("  %s: %.2f s for the whole history (%lld steps, %lld tets ever), peak %.0f MiB (data %.0f MiB)\n",
        m.c_str(), j["seconds"].get<double>(), j["steps"].get<long long>(), j["tets_ever"].get<long long>(),
        j["peak_mib"].get<double>(), j["data_mib"].get<double>());
      std::printf("  %8s %9s %9s %9s %6s %12s %12s\n", "d = e %", "vertices", "thesis", "tets", "flat", "meas. err %",
        "meas. warp %");
      std::size_t k = 0;
      for (const auto& row : j["rows"])
      {
        const double mu = row["accuracy"].get<double>();
        const bool ok = row["measured_error"].get<double>() <= mu / 100.0 + 1e-12 &&
          row["measured_warping"].get<double>() <= mu / 100.0 + 1e-12;
        const bool defaultRow = rows.size() == d.thesisVertices.size();
        std::printf("  %8g %9lld %9s %9lld %6lld %12.4f %12.4f%s\n", mu, row["vertices"].get<long long>(),
          defaultRow ? std::to_string(d.thesisVertices[k]).c_str() : "-", row["tets"].get<long long>(),
          row["flat_tets"].get<long long>(), 100 * row["measured_error"].get<double>(),
          100 * row["measured_warping"].get<double>(), ok ? "" : "  FAILED: above the requested accuracy");
        failed = failed || !ok;
        if (m == "decimate")
          decimatedTets.push_back(row["tets"].get<long long>());
        ++k;
      }
      jd[m] = j;
    }
    if (!vtkTets.empty())
      decimatedTets = vtkTets;
    if (std::find(methods.begin(), methods.end(), "vtk") != methods.end() && !decimatedTets.empty())
    {
      // One child per row (a row that crashes or runs out of time fails alone).
      std::printf("  vtkUnstructuredGridQuadricDecimation at the %s tet counts:\n",
        vtkTets.empty() ? "decimation's" : "given");
      std::printf("  %8s %9s %9s %9s %12s %12s %12s\n", "d = e %", "tets", "vertices", "seconds", "meas. err %",
        "TetViz err %", "VTK / TetViz");
      json jv = json::array();
      for (std::size_t k = 0; k < decimatedTets.size(); ++k)
      {
        std::remove(tmp.c_str());
        const std::string crash = runChild([&]() {
          if (vtkTimeout > 0)
            alarm(static_cast<unsigned>(std::ceil(vtkTimeout)));
          std::ofstream(tmp) << runVtk(d, decimatedTets[k]).dump();
          return 0;
        });
        const double mu = k < rows.size() ? rows[k] : -1;
        if (!crash.empty())
        {
          const bool timedOut = crash.find("Alarm") != std::string::npos;
          std::printf("  %8g %9lld  %s\n", mu, decimatedTets[k],
            timedOut ? ("did not finish within " + std::to_string(static_cast<long long>(std::ceil(vtkTimeout))) + " s").c_str()
                     : ("FAILED (" + crash + ")").c_str());
          jv.push_back({ { "target_tets", decimatedTets[k] }, { "error", timedOut ? "timeout" : crash },
            { "timeout_seconds", vtkTimeout } });
          continue;
        }
        json r;
        std::ifstream(tmp) >> r;
        const bool haveOurs = jd.contains("decimate") && k < jd["decimate"]["rows"].size();
        const double ours = haveOurs ? jd["decimate"]["rows"][k]["measured_error"].get<double>() : -1;
        const double theirs = r["measured_error"].get<double>();
        std::printf("  %8g %9lld %9lld %9.1f %12.4f %12s %12s\n", mu, r["tets"].get<long long>(),
          r["vertices"].get<long long>(), r["seconds"].get<double>(), 100 * theirs,
          haveOurs ? std::to_string(100 * ours).substr(0, 6).c_str() : "-",
          ours > 0 ? std::to_string(theirs / ours).substr(0, 6).c_str() : "-");
        jv.push_back(r);
      }
      jd["vtk"] = jv;
    }
    all[name] = jd;
    std::printf("\n");
  }
  std::remove(tmp.c_str());
  if (!jsonFile.empty())
    std::ofstream(jsonFile) << all.dump(2) << "\n";
  return failed ? 1 : 0;
}
