// tetviz_bench_contour: isosurface extraction, TetViz next to VTK, in the
// style of the thesis's Tables 2.1 and 2.2, measured in one run on the same
// tetrahedral meshes.
//
// Columns per isovalue: triangles out; tvIntervalTreeContour (interval-tree
// query + marching tetrahedra, shared vertices); vtkContour3DLinearGrid with a
// full scan (its fastest path: threaded, unmerged points), with vtkSpanSpace,
// with tvIntervalTree plugged in through SetScalarTree, and with vtkSpanSpace
// and MergePointsOn ("Span+mrg"). Every time is the median of --repeat runs
// of the filter's Update() after the contour value changed (output assembly
// included for both); the runs of one side follow one another (each side in
// its own steady state, as when a user sweeps isovalues with that filter),
// sides one after the other per isovalue. The sweep uses the same --repeat.
// Search structures are built before the timed runs and reported separately:
// build time, memory, time to the first isosurface including the build, and
// the number of isovalues after which each tree has paid for itself against
// the full scan.
//
// What each side computes (fairness):
//  - TetViz: triangles with SHARED vertices (each isovalue vertex once, the
//    issue's contract), the cell arrays tvSourceCell (source tet of each
//    triangle, required by the issue) and tvContourIndex; normals and point
//    data interpolation are OFF (VTK computes neither here). Output points in
//    the input's precision (float for these meshes).
//  - VTK "scan", "Span", "tvIT": vtkContour3DLinearGrid's fast path: no point
//    merging (3 points per triangle), no normals, no attributes, no cell
//    arrays: less work than TetViz's output. "Span+mrg": the same filter with
//    MergePointsOn (shared vertices, like TetViz's output): the like-for-like
//    comparison; both ratios are printed.
//  - Threads: one TBB pool for both (TetViz's kernel calls TBB directly,
//    vtkSMPTools without Initialize runs in the same default arena). --threads N
//    limits both with a tbb::global_control (vtkSMPTools::Initialize would only
//    size VTK's own arena).
//  - Both read the same vtkUnstructuredGrid (float points, float scalars).
//  - The sweep checks that TetViz's triangle count matches VTK's (up to VTK's
//    few degenerate triangles): a failed extraction cannot pass for a fast one.
// The machine may be shared: the load average at the start is printed, and
// ratios from a loaded machine are not comparable.
//
// --profile N [--profile-side tetviz|span|scan]: runs only one side over the
// sweep N times and prints its wall and process CPU time (for a profiler).
//
// vtkSimpleScalarTree is left out: in VTK 9.1 it returns no cell batches, so
// vtkContour3DLinearGrid gives no output with it.
#include "tvDatasetReader.h"
#include "tvIntervalTree.h"
#include "tvIntervalTreeContour.h"
#include "tvTetrahedralize.h"

#include <vtkContour3DLinearGrid.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkSpanSpace.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVersion.h>
#include <vtkXMLImageDataReader.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <functional>
#include <numeric>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <malloc.h>
#include <memory>
#include <set>
#include <sys/stat.h>

using json = nlohmann::ordered_json;

namespace
{
double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

size_t heapBytes()
{
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

bool exists(const std::string& p)
{
  struct stat s;
  return ::stat(p.c_str(), &s) == 0;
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
  std::string name;
  vtkSmartPointer<vtkUnstructuredGrid> tets;
  std::vector<double> tableValues; // the thesis's isovalues where it gives them
};

/// Tetrahedralize and give both sides float scalars (VTK's contouring takes
/// int, unsigned int, float or double only: BuckyBall's bytes are widened).
vtkSmartPointer<vtkUnstructuredGrid> prepare(vtkDataSet* ds, int perHex)
{
  vtkNew<tvTetrahedralize> t;
  t->SetInputData(ds);
  t->SetTetsPerHex(perHex);
  t->Update();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->ShallowCopy(t->GetOutput());
  vtkDataArray* s = g->GetPointData()->GetScalars();
  if (s->GetDataType() != VTK_FLOAT && s->GetDataType() != VTK_DOUBLE)
  {
    vtkNew<vtkFloatArray> f;
    f->SetName("scalars");
    f->SetNumberOfTuples(s->GetNumberOfTuples());
    for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
      f->SetValue(i, static_cast<float>(s->GetComponent(i, 0)));
    g->GetPointData()->Initialize();
    g->GetPointData()->SetScalars(f);
  }
  else
  {
    vtkSmartPointer<vtkDataArray> keep = s;
    g->GetPointData()->Initialize();
    g->GetPointData()->SetScalars(keep);
  }
  return g;
}

vtkSmartPointer<vtkDataSet> read(const std::string& file, int function = -1)
{
  vtkNew<tvDatasetReader> r;
  r->SetFileName(file.c_str());
  if (function >= 0)
    r->SetScalarFunctionNumber(function);
  r->Update();
  vtkDataSet* ds = vtkDataSet::SafeDownCast(r->GetOutputDataObject(0));
  if (!ds || ds->GetNumberOfPoints() == 0)
    return nullptr;
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/// Times Update() after changing the value, median of `repeat` runs.
template <class Filter>
double timeUpdate(Filter* f, double q, int repeat)
{
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r)
  {
    f->SetValue(0, q);
    f->Modified();
    const double t0 = now();
    f->Update();
    t.push_back(1e3 * (now() - t0));
  }
  return median(t);
}

vtkIdType triangles(vtkDataObject* d) { return vtkPolyData::SafeDownCast(d)->GetNumberOfPolys(); }

struct Row
{
  double q;
  vtkIdType ours = 0, vtkTris = 0;
  double tOurs, tScan, tSpan, tVtkTree;
  double tSpanMerged = 0;
  double tDirect = 0;
  vtkIdType directTris = 0;
};

struct Peers
{
  vtkNew<tvIntervalTreeContour> ours;   // steady state: search structures built (LazyBuildIsovalues 0)
  vtkNew<tvIntervalTreeContour> direct; // never builds: every request by the direct scan
  vtkNew<vtkContour3DLinearGrid> scan;
  vtkNew<vtkContour3DLinearGrid> span;
  vtkNew<vtkContour3DLinearGrid> withTree;
  vtkNew<vtkContour3DLinearGrid> spanMerged; // MergePointsOn: shared vertices, like TetViz's output
  vtkNew<vtkSpanSpace> spanMergedTree;
  vtkNew<vtkSpanSpace> spanTree;
  vtkNew<tvIntervalTree> tvTree;
};

/// One isovalue on every side, side after side: each side's runs follow one
/// another (as when a user sweeps isovalues with that one filter), so each
/// is measured in its own steady state, not in the cache state another side
/// left (the full scan evicts everything). Median of `repeat` runs each.
Row measure(Peers& p, double q, int repeat)
{
  Row r;
  r.q = q;
  r.tOurs = timeUpdate(p.ours.GetPointer(), q, repeat);
  r.ours = triangles(p.ours->GetOutput());
  r.tDirect = timeUpdate(p.direct.GetPointer(), q, repeat);
  r.directTris = triangles(p.direct->GetOutput());
  r.tScan = timeUpdate(p.scan.GetPointer(), q, repeat);
  r.vtkTris = triangles(p.scan->GetOutput());
  r.tSpan = timeUpdate(p.span.GetPointer(), q, repeat);
  r.tVtkTree = timeUpdate(p.withTree.GetPointer(), q, repeat);
  r.tSpanMerged = timeUpdate(p.spanMerged.GetPointer(), q, repeat);
  return r;
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "tetviz_bench_contour: isosurface extraction, TetViz next to VTK (thesis Table 2.2 style)" };
  int repeat = 5;
  int sweep = 100;
  std::string jsonFile;
  std::vector<std::string> only;
  app.add_option("--repeat", repeat, "timed runs per isovalue (median)");
  app.add_option("--sweep", sweep, "isovalues in the sweep (0: none)");
  app.add_option("--json", jsonFile, "write every figure as JSON");
  app.add_option("--data", only, "datasets: c60 bluntfin5 bluntfin post bucky (default: all found)");
  int profile = 0;
  std::string profileSide = "tetviz";
  app.add_option("--profile-side", profileSide, "with --profile: tetviz (default), span (VTK+SpanSpace) or scan");
  int profileFirst = 0;
  app.add_option("--profile-first", profileFirst,
    "run only the first isosurface of a fresh filter (40% of the range) this many times, the mesh marked modified "
    "before each (for a profiler); --profile-side tetviz, tetviz-normals (vertex gradients), tetviz-normals-triangle "
    "(NormalMode TRIANGLE_AVERAGE, VTK's normals), merged (VTK MergePointsOn) or merged-normals");
  app.add_option("--profile", profile,
    "run only tvIntervalTreeContour over the sweep this many times (for a profiler), print its total time");
  int threads = 0;
  app.add_option("--threads", threads, "threads for vtkSMPTools and TBB, both sides (default: all cores)");
  CLI11_PARSE(app, argc, argv);
  // One limit for both sides: a tbb::global_control caps every TBB arena
  // (VTK 9.1's vtkSMPTools::Initialize(n) would only size VTK's own arena,
  // not the default arena that TetViz's kernel and an uninitialized
  // vtkSMPTools both run in).
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit.reset(new tbb::global_control(tbb::global_control::max_allowed_parallelism, threads));

  std::vector<Dataset> sets;
  auto want = [&](const std::string& n) { return only.empty() || std::count(only.begin(), only.end(), n); };
  const std::string dir = dataDir();
  if (want("c60"))
  {
    vtkNew<vtkXMLImageDataReader> r;
    r->SetFileName(TETVIZ_EMBEDDED_DATA_DIR "/c60.vti");
    r->Update();
    sets.push_back({ "c60 (embedded) 6-tet", prepare(r->GetOutput(), 6), {} });
  }
  if (dir.empty())
    std::cout << "real datasets not found (set TETVIZ_DATA): only the embedded data\n";
  else
  {
    const std::vector<double> table22 = { 4.8722, 0.3409, 4.2741, 3.2071, 2.1305, 0.5371 };
    if (auto bf = read(dir + "/bluntfinxyz.bin"))
    {
      if (want("bluntfin5"))
        sets.push_back({ "Blunt Fin 5-tet", prepare(bf, 5), table22 });
      if (want("bluntfin"))
        sets.push_back({ "Blunt Fin 6-tet", prepare(bf, 6), table22 });
    }
    if (want("post"))
      if (auto post = read(dir + "/postxyz.bin", 153))
        sets.push_back({ "Post 6-tet (velocity magnitude)", prepare(post, 6), {} });
    if (want("bucky"))
      if (auto b = read(dir + "/Bucky.raw"))
        sets.push_back({ "BuckyBall 6-tet", prepare(b, 6), {} });
  }

  json all;
  all["vtk_version"] = vtkVersion::GetVTKVersion();
  all["smp_backend"] = vtkSMPTools::GetBackend();
  const int nThreads = threads > 0 ? threads
                                   : static_cast<int>(tbb::global_control::active_value(
                                       tbb::global_control::max_allowed_parallelism));
  all["threads"] = nThreads;
  double load[3] = { 0, 0, 0 };
  if (getloadavg(load, 3) < 0)
    load[0] = -1;
  all["load_average"] = load[0];
  std::printf("VTK %s, SMP %s, %d threads (both sides, one TBB pool), load average %.2f\n",
    vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend(), nThreads, load[0]);
  std::printf("times: median of %d Update() calls after a value change, ms; ratios TetViz / VTK\n\n", repeat);

  int status = 0;
  for (Dataset& d : sets)
  {
    vtkUnstructuredGrid* g = d.tets;
    double range[2];
    g->GetPointData()->GetScalars()->GetRange(range, 0);
    json dj;
    dj["dataset"] = d.name;
    dj["tets"] = g->GetNumberOfCells();
    dj["points"] = g->GetNumberOfPoints();

    Peers p;
    if (profileFirst > 0)
    {
      const double q = range[0] + 0.4 * (range[1] - range[0]);
      const double t0 = now();
      double best = 1e300, cpuTotal = 0.0;
      vtkIdType tris = 0;
      for (int k = 0; k < profileFirst; ++k)
      {
        g->Modified();
        g->GetPointData()->GetScalars()->Modified();
        vtkSmartPointer<vtkAlgorithm> f;
        if (profileSide == "merged" || profileSide == "merged-normals")
        {
          vtkNew<vtkContour3DLinearGrid> c;
          c->SetMergePoints(true);
          c->SetComputeNormals(profileSide == "merged-normals");
          c->SetValue(0, q);
          f = c.GetPointer();
        }
        else
        {
          vtkNew<tvIntervalTreeContour> c;
          c->SetComputeNormals(profileSide == "tetviz-normals" || profileSide == "tetviz-normals-triangle");
          c->SetNormalMode(profileSide == "tetviz-normals-triangle" ? tvIntervalTreeContour::TRIANGLE_AVERAGE
                                                                    : tvIntervalTreeContour::VERTEX_GRADIENTS);
          c->InterpolateAttributesOff();
          c->SetValue(0, q);
          f = c.GetPointer();
        }
        f->SetInputDataObject(0, g);
        timespec c0, c1;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
        const double t1 = now();
        f->Update();
        best = std::min(best, now() - t1);
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        cpuTotal += 1e3 * (c1.tv_sec - c0.tv_sec) + 1e-6 * (c1.tv_nsec - c0.tv_nsec);
        tris = triangles(f->GetOutputDataObject(0));
      }
      std::printf("%s, first isosurface, %s: %d runs, %lld triangles, best %.2f ms, total %.1f ms, "
                  "process cpu per run %.2f ms\n",
        d.name.c_str(), profileSide.c_str(), profileFirst, static_cast<long long>(tris), 1e3 * best,
        1e3 * (now() - t0), cpuTotal / profileFirst);
      continue;
    }
    if (profile > 0)
    {
      p.ours->SetInputData(g);
      p.ours->ComputeNormalsOff();
      p.ours->InterpolateAttributesOff();
      p.span->SetInputData(g);
      p.span->UseScalarTreeOn();
      p.span->SetScalarTree(p.spanTree);
      p.scan->SetInputData(g);
      vtkContour3DLinearGrid* peer = profileSide == "span" ? p.span.GetPointer()
        : profileSide == "scan"                              ? p.scan.GetPointer()
                                                             : nullptr;
      vtkAlgorithm* f = peer ? static_cast<vtkAlgorithm*>(peer) : static_cast<vtkAlgorithm*>(p.ours.GetPointer());
      auto setValue = [&](double q) {
        if (peer)
          peer->SetValue(0, q);
        else
          p.ours->SetValue(0, q);
      };
      setValue(range[0]);
      f->Update();
      timespec c0, c1;
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      const double t0 = now();
      vtkIdType tris = 0;
      for (int k = 0; k < profile; ++k)
        for (int i = 1; i <= sweep; ++i)
        {
          setValue(range[0] + (range[1] - range[0]) * i / (sweep + 1.0));
          f->Update();
          tris += triangles(f->GetOutputDataObject(0));
        }
      const double wall = 1e3 * (now() - t0);
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
      const double cpu = 1e3 * (c1.tv_sec - c0.tv_sec) + 1e-6 * (c1.tv_nsec - c0.tv_nsec);
      std::printf("%s, %s: %d x %d isovalues, %lld triangles, cpu %.1f ms, %.1f ms\n", d.name.c_str(),
        profileSide.c_str(), profile, sweep, static_cast<long long>(tris), cpu, wall);
      continue;
    }
    // --- the first isosurface of a mesh never seen before: a new
    //     vtkUnstructuredGrid (deep copy, not timed) and a new filter for
    //     every run, everything the filter builds included; best of 3.
    //     One isovalue at 40% of the range.
    const double q0 = range[0] + 0.4 * (range[1] - range[0]);
    struct FirstResult
    {
      double ms = 1e300;
      vtkIdType tris = 0;
    };
    auto firstIso = [&](const std::function<vtkAlgorithm*(vtkUnstructuredGrid*)>& make) {
      FirstResult best;
      for (int run = 0; run < 3; ++run)
      {
        auto fresh = vtkSmartPointer<vtkUnstructuredGrid>::New();
        fresh->DeepCopy(g);
        vtkAlgorithm* f = make(fresh);
        const double t0 = now();
        f->Update();
        const double ms = 1e3 * (now() - t0);
        best.ms = std::min(best.ms, ms);
        best.tris = triangles(f->GetOutputDataObject(0));
        f->Delete();
      }
      return best;
    };
    auto makeOurs = [&](int lazy, bool normals, int mode = tvIntervalTreeContour::VERTEX_GRADIENTS) {
      return [=](vtkUnstructuredGrid* fresh) -> vtkAlgorithm* {
        tvIntervalTreeContour* f = tvIntervalTreeContour::New();
        f->SetInputData(fresh);
        f->SetComputeNormals(normals);
        f->SetNormalMode(mode);
        f->InterpolateAttributesOff();
        f->SetLazyBuildIsovalues(lazy);
        f->SetValue(0, q0);
        return f;
      };
    };
    auto makeVtk = [&](bool merge, int tree, bool normals = false) {
      return [=](vtkUnstructuredGrid* fresh) -> vtkAlgorithm* {
        vtkContour3DLinearGrid* f = vtkContour3DLinearGrid::New();
        f->SetInputData(fresh);
        f->SetMergePoints(merge);
        f->SetComputeNormals(normals);
        if (tree == 1)
        {
          vtkNew<vtkSpanSpace> s;
          f->UseScalarTreeOn();
          f->SetScalarTree(s);
        }
        else if (tree == 2)
        {
          vtkNew<tvIntervalTree> s;
          f->UseScalarTreeOn();
          f->SetScalarTree(s);
        }
        f->SetValue(0, q0);
        return f;
      };
    };
    const FirstResult fDirect = firstIso(makeOurs(-1, false)); // the default (automatic) lazy build
    const FirstResult fDirectN = firstIso(makeOurs(-1, true));
    const FirstResult fDirectNT = firstIso(makeOurs(-1, true, tvIntervalTreeContour::TRIANGLE_AVERAGE));
    const FirstResult fBuild = firstIso(makeOurs(0, false));
    const FirstResult fVtkMerged = firstIso(makeVtk(true, 0));
    const FirstResult fVtkMergedN = firstIso(makeVtk(true, 0, true));
    const FirstResult fVtkScan = firstIso(makeVtk(false, 0));
    const FirstResult fVtkSpan = firstIso(makeVtk(false, 1));
    const FirstResult fVtkSpanMerged = firstIso(makeVtk(true, 1));
    const FirstResult fVtkTvIT = firstIso(makeVtk(false, 2));
    // --- a new field on a known mesh (a new time step): the filter has
    //     contoured the mesh's field once; the grid then gets a new point
    //     array as its active scalars (the old values x 1.001 + 1e-4 of the
    //     range), best of 3; VTK's filter the same way
    auto timeStep = [&](const std::function<vtkAlgorithm*(vtkUnstructuredGrid*)>& make) {
      FirstResult best;
      for (int run = 0; run < 3; ++run)
      {
        auto fresh = vtkSmartPointer<vtkUnstructuredGrid>::New();
        fresh->DeepCopy(g);
        vtkAlgorithm* f = make(fresh);
        f->Update();
        vtkDataArray* old = fresh->GetPointData()->GetScalars();
        vtkSmartPointer<vtkDataArray> next;
        next.TakeReference(old->NewInstance());
        next->DeepCopy(old);
        next->SetName("next time step");
        for (vtkIdType i = 0; i < next->GetNumberOfTuples(); ++i)
          next->SetComponent(i, 0, 1.001 * old->GetComponent(i, 0) + 1e-4 * (range[1] - range[0]));
        fresh->GetPointData()->SetScalars(next);
        const double t0 = now();
        f->Update();
        best.ms = std::min(best.ms, 1e3 * (now() - t0));
        best.tris = triangles(f->GetOutputDataObject(0));
        f->Delete();
      }
      return best;
    };
    const FirstResult stepOurs = timeStep(makeOurs(-1, false));
    const FirstResult stepVtk = timeStep(makeVtk(true, 0));
    const double firstOurs = fBuild.ms, firstScan = fVtkScan.ms, firstSpan = fVtkSpan.ms, firstVtkTree = fVtkTvIT.ms;
    if (fDirect.tris != fBuild.tris || fDirectN.tris != fBuild.tris || fDirectNT.tris != fBuild.tris)
    {
      std::printf("FAILED: first isosurface: direct %lld triangles, with the build %lld\n",
        static_cast<long long>(fDirect.tris), static_cast<long long>(fBuild.tris));
      status = 1;
    }

    // steady-state filters (the table and the sweep)
    p.ours->SetInputData(g);
    p.ours->ComputeNormalsOff();
    p.ours->InterpolateAttributesOff();
    p.ours->SetLazyBuildIsovalues(0);
    p.ours->SetValue(0, q0);
    p.ours->Update();
    p.direct->SetInputData(g);
    p.direct->ComputeNormalsOff();
    p.direct->InterpolateAttributesOff();
    p.direct->SetLazyBuildIsovalues(VTK_INT_MAX);
    p.direct->SetValue(0, q0);
    p.direct->Update();
    p.scan->SetInputData(g);
    p.scan->SetValue(0, q0);
    p.scan->Update();
    p.span->SetInputData(g);
    p.span->UseScalarTreeOn();
    p.span->SetScalarTree(p.spanTree);
    p.span->SetValue(0, q0);
    p.span->Update();
    p.withTree->SetInputData(g);
    p.withTree->UseScalarTreeOn();
    p.withTree->SetScalarTree(p.tvTree);
    p.withTree->SetValue(0, q0);
    p.withTree->Update();
    p.spanMerged->SetInputData(g);
    p.spanMerged->MergePointsOn();
    p.spanMerged->UseScalarTreeOn();
    p.spanMerged->SetScalarTree(p.spanMergedTree);
    p.spanMerged->SetValue(0, q0);
    p.spanMerged->Update();
    // TetViz's one-time cost of the tree path: the first request with every
    // build (edge table, face adjacency, tree, extractor set-up) minus a
    // steady request at the same value
    const double steadyQ0 = timeUpdate(p.ours.GetPointer(), q0, std::max(repeat, 3));
    const double oursOneTime = std::max(0.0, firstOurs - steadyQ0);

    // tree build alone: time and heap growth, each on a fresh tree
    size_t h0 = heapBytes();
    vtkNew<tvIntervalTree> it;
    it->SetDataSet(g);
    double t0 = now();
    it->BuildTree();
    const double itBuild = 1e3 * (now() - t0);
    const double itMiB = (heapBytes() - h0) / 1048576.0;
    h0 = heapBytes();
    vtkNew<vtkSpanSpace> ss;
    ss->SetDataSet(g);
    ss->SetScalars(g->GetPointData()->GetScalars());
    t0 = now();
    ss->BuildTree();
    const double ssBuild = 1e3 * (now() - t0);
    const double ssMiB = (heapBytes() - h0) / 1048576.0;

    std::printf("== %s: %lld tets, %lld points, scalar range [%g, %g]\n", d.name.c_str(),
      static_cast<long long>(g->GetNumberOfCells()), static_cast<long long>(g->GetNumberOfPoints()), range[0],
      range[1]);
    std::printf("interval tree: h = %lld nodes, depth %d, m = %lld intervals, build %.1f ms, %.1f MiB\n",
      static_cast<long long>(it->GetNumberOfNodes()), it->GetDepth(),
      static_cast<long long>(it->GetNumberOfIntervals()), itBuild, itMiB);
    std::printf("vtkSpanSpace: build %.1f ms, %.1f MiB\n", ssBuild, ssMiB);
    std::printf("first isosurface of a fresh mesh (new vtkUnstructuredGrid and filter each run, everything built "
                "included, best of 3, isovalue %g = 40%% of the range, %lld triangles), ms:\n"
                "  TetViz direct (default, lazy build) %.2f, with normals %.2f, TetViz building everything first %.2f\n"
                "  VTK merged (MergePointsOn) %.2f, VTK fast path (unmerged) %.2f, VTK+SpanSpace %.2f, "
                "VTK+SpanSpace merged %.2f, VTK+tvIntervalTree %.2f\n"
                "  TetViz direct / VTK merged %.2f, / VTK fast %.2f; with normals (TetViz: solid-angle-weighted vertex "
                "gradients; VTK: averaged triangle normals) %.2f against VTK merged %.2f, ratio %.2f\n"
                "  TetViz direct with VTK's normals (NormalMode TRIANGLE_AVERAGE) %.2f against VTK merged with "
                "normals %.2f, ratio %.2f\n",
      q0, static_cast<long long>(fDirect.tris), fDirect.ms, fDirectN.ms, fBuild.ms, fVtkMerged.ms, fVtkScan.ms,
      fVtkSpan.ms, fVtkSpanMerged.ms, fVtkTvIT.ms, fDirect.ms / fVtkMerged.ms, fDirect.ms / fVtkScan.ms, fDirectN.ms,
      fVtkMergedN.ms, fDirectN.ms / fVtkMergedN.ms, fDirectNT.ms, fVtkMergedN.ms, fDirectNT.ms / fVtkMergedN.ms);
    std::printf("a new field on a known mesh (a time step, the filter kept; best of 3): TetViz direct %.2f ms "
                "(%lld triangles), VTK merged %.2f ms (%lld triangles), TetViz / VTK merged %.2f\n",
      stepOurs.ms, static_cast<long long>(stepOurs.tris), stepVtk.ms, static_cast<long long>(stepVtk.tris),
      stepOurs.ms / stepVtk.ms);
    std::printf("TetViz one-time cost of the tree path (first request with every build - steady request): %.1f ms\n",
      oursOneTime);
    dj["interval_tree"] = { { "nodes", it->GetNumberOfNodes() }, { "depth", it->GetDepth() },
      { "intervals", it->GetNumberOfIntervals() }, { "build_ms", itBuild }, { "heap_mib", itMiB } };
    dj["span_space"] = { { "build_ms", ssBuild }, { "heap_mib", ssMiB } };
    dj["first_isosurface_ms"] = { { "isovalue", q0 }, { "triangles", fDirect.tris }, { "tetviz_direct", fDirect.ms },
      { "tetviz_direct_normals", fDirectN.ms }, { "tetviz_direct_normals_triangle", fDirectNT.ms },
      { "tetviz_build_all", fBuild.ms },
      { "vtk_merged", fVtkMerged.ms }, { "vtk_merged_normals", fVtkMergedN.ms }, { "vtk_scan", firstScan }, { "vtk_spanspace", firstSpan },
      { "vtk_spanspace_merged", fVtkSpanMerged.ms }, { "vtk_tvintervaltree", firstVtkTree } };
    dj["new_field_ms"] = { { "tetviz_direct", stepOurs.ms }, { "vtk_merged", stepVtk.ms },
      { "triangles", stepOurs.tris }, { "vtk_triangles", stepVtk.tris } };
    dj["tetviz_one_time_ms"] = oursOneTime;

    // --- table (thesis values where given, else quantile-spread values)
    std::vector<double> qs = d.tableValues;
    if (qs.empty())
      for (double f : { 0.98, 0.9, 0.75, 0.5, 0.3, 0.1 })
        qs.push_back(range[0] + f * (range[1] - range[0]));
    std::printf("\n%10s %9s %9s | %9s %9s %9s %9s %9s %9s | %7s %7s %7s\n", "isovalue", "tris", "VTK tris", "TetViz",
      "TV direct", "VTK scan", "VTK+Span", "VTK+tvIT", "Span+mrg", "/scan", "/Span", "/mrg");
    json rows = json::array();
    for (double q : qs)
    {
      const Row r = measure(p, q, repeat);
      std::printf("%10.4f %9lld %9lld | %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f | %7.2f %7.2f %7.2f\n", q,
        static_cast<long long>(r.ours), static_cast<long long>(r.vtkTris), r.tOurs, r.tDirect, r.tScan, r.tSpan,
        r.tVtkTree,
        r.tSpanMerged, r.tOurs / r.tScan, r.tOurs / r.tSpan, r.tOurs / r.tSpanMerged);
      rows.push_back({ { "isovalue", q }, { "triangles", r.ours }, { "vtk_triangles", r.vtkTris },
        { "tetviz_ms", r.tOurs }, { "tetviz_direct_ms", r.tDirect }, { "vtk_scan_ms", r.tScan },
        { "vtk_spanspace_ms", r.tSpan }, { "vtk_tvintervaltree_ms", r.tVtkTree },
        { "vtk_spanspace_merged_ms", r.tSpanMerged } });
    }
    dj["table"] = rows;

    // --- sweep
    if (sweep > 0)
    {
      std::vector<double> rSpan, rScan, rMerged, gainScan, gainSpan, gainDirect, rDirectMerged;
      double worst = 0.0, worstQ = 0.0;
      json sw = json::array();
      for (int i = 1; i <= sweep; ++i)
      {
        const double q = range[0] + (range[1] - range[0]) * i / (sweep + 1.0);
        const Row r = measure(p, q, repeat);
        // a failed or wrong extraction must not pass for a fast one: the
        // counts may differ only by VTK's degenerate triangles (a few)
        if (std::llabs(static_cast<long long>(r.ours - r.vtkTris)) > 16 + r.vtkTris / 100)
        {
          std::printf("FAILED: %lld triangles at %g, VTK %lld\n", static_cast<long long>(r.ours), q,
            static_cast<long long>(r.vtkTris));
          status = 1;
        }
        if (r.directTris != r.ours)
        {
          std::printf("FAILED: direct path %lld triangles at %g, tree path %lld\n",
            static_cast<long long>(r.directTris), q, static_cast<long long>(r.ours));
          status = 1;
        }
        gainDirect.push_back(r.tDirect - r.tOurs);
        rDirectMerged.push_back(r.tDirect / r.tSpanMerged);
        rSpan.push_back(r.tOurs / r.tSpan);
        rScan.push_back(r.tOurs / r.tScan);
        rMerged.push_back(r.tOurs / r.tSpanMerged);
        gainScan.push_back(r.tScan - r.tOurs);
        gainSpan.push_back(r.tScan - r.tSpan);
        if (r.tOurs / r.tSpan > worst)
        {
          worst = r.tOurs / r.tSpan;
          worstQ = q;
        }
        sw.push_back({ { "isovalue", q }, { "triangles", r.ours }, { "vtk_triangles", r.vtkTris },
          { "tetviz_ms", r.tOurs }, { "tetviz_direct_ms", r.tDirect }, { "vtk_scan_ms", r.tScan }, { "vtk_spanspace_ms", r.tSpan },
          { "vtk_tvintervaltree_ms", r.tVtkTree }, { "vtk_spanspace_merged_ms", r.tSpanMerged } });
      }
      const double mSpan = median(rSpan), mScan = median(rScan), mMerged = median(rMerged);
      const double worstMerged = *std::max_element(rMerged.begin(), rMerged.end());
      const double avgGainOurs = std::accumulate(gainScan.begin(), gainScan.end(), 0.0) / gainScan.size();
      const double avgGainSpan = std::accumulate(gainSpan.begin(), gainSpan.end(), 0.0) / gainSpan.size();
      std::printf("\nsweep of %d isovalues: median ratio TetViz / VTK+SpanSpace %.3f (%.2fx faster), "
                  "TetViz / VTK scan %.3f; worst TetViz / VTK+SpanSpace %.3f at %g\n",
        sweep, mSpan, 1.0 / mSpan, mScan, worst, worstQ);
      std::printf("like for like (VTK+SpanSpace with MergePointsOn: shared vertices, as TetViz's output): median "
                  "ratio %.3f (%.2fx faster), worst %.3f\n",
        mMerged, 1.0 / mMerged, worstMerged);
      const double avgGainDirect = std::accumulate(gainDirect.begin(), gainDirect.end(), 0.0) / gainDirect.size();
      std::printf("TetViz direct path (nothing built) over the sweep: median ratio to VTK+SpanSpace merged %.3f\n",
        median(rDirectMerged));
      std::printf("break-even, every one-time build counted (TetViz: edge table, face adjacency, tree, extractor "
                  "set-up = %.1f ms; the tree alone %.1f ms):\n"
                  "  TetViz tree path against its direct scan after %.1f isovalues (saves %.2f ms each), against "
                  "the VTK scan after %.1f (saves %.2f ms each); vtkSpanSpace against the VTK scan after %.1f "
                  "(build %.1f ms, saves %.2f ms each)\n\n",
        oursOneTime, itBuild, avgGainDirect > 0 ? oursOneTime / avgGainDirect : INFINITY, avgGainDirect,
        avgGainOurs > 0 ? oursOneTime / avgGainOurs : INFINITY, avgGainOurs,
        avgGainSpan > 0 ? ssBuild / avgGainSpan : INFINITY, ssBuild, avgGainSpan);
      dj["sweep"] = { { "isovalues", sweep }, { "median_ratio_vs_spanspace", mSpan }, { "median_ratio_vs_scan", mScan },
        { "median_ratio_vs_spanspace_merged", mMerged }, { "worst_ratio_vs_spanspace_merged", worstMerged },
        { "worst_ratio_vs_spanspace", worst }, { "worst_isovalue", worstQ },
        { "breakeven_isovalues_interval_tree", avgGainOurs > 0 ? oursOneTime / avgGainOurs : -1 },
        { "breakeven_isovalues_vs_direct", avgGainDirect > 0 ? oursOneTime / avgGainDirect : -1 },
        { "median_ratio_direct_vs_spanspace_merged", median(rDirectMerged) },
        { "breakeven_isovalues_spanspace", avgGainSpan > 0 ? ssBuild / avgGainSpan : -1 }, { "samples", sw } };
    }
    all["datasets"].push_back(dj);
  }
  if (!jsonFile.empty())
  {
    std::ofstream(jsonFile) << all.dump(2) << "\n";
    std::printf("wrote %s\n", jsonFile.c_str());
  }
  return status;
}
