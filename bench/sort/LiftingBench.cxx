// The lifting (thesis 3.3.4, issue 15 part 3) on meshes that are not grid
// splits, i.e. without the grid index that lets tvTetrahedralize's splits
// start from the smooth-basis heights: does it decide (a certified lifting,
// or an exact proof that none exists) within the time limit?
//
// Datasets (the mesh is built before the clock starts):
//   bluntfin-vtk  Blunt Fin through vtkAppendFilter then vtkDataSetTriangleFilter
//                 (VTK's own split of the hexahedra, no grid index)
//   post-vtk      the same for NASA Post
//   bluntfin6     tvTetrahedralize's 6-tet split of Blunt Fin, grid index dropped
//   post6         the same for NASA Post
//   torus         a TetGen mesh of a torus (radius-edge 1.5, max volume --torus-volume)
// Each row: tetviz::computeLifting with --time-limit (default 10 s), its
// decision, the step that decided, seconds per step. --global-lp N adds the
// whole LP at once (LiftingOptions::globalLP, step 2a) before the relaxation.
#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include "tetviz/mesh/TetGenMesher.h"
#include "tetviz/sort/PowerLifting.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <vtkAppendFilter.h>
#include <vtkCellArray.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace
{
using tetviz::Id;

std::string dataDir()
{
  const char* e = std::getenv("TETVIZ_DATA");
  return e && *e ? e : TETVIZ_DEFAULT_DATA_DIR;
}

tetviz::TetMesh fromGrid(vtkUnstructuredGrid* g)
{
  tetviz::TetMesh m;
  m.points.resize(static_cast<size_t>(3 * g->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
    g->GetPoint(i, m.points.data() + 3 * i);
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    if (g->GetCellType(c) != VTK_TETRA)
      continue;
    vtkIdType n;
    const vtkIdType* p;
    g->GetCellPoints(c, n, p);
    m.addTet(p[0], p[1], p[2], p[3]);
  }
  return m;
}

tetviz::TetMesh plot3d(const std::string& file, bool vtkSplit)
{
  vtkNew<tvDatasetReader> r;
  r->SetFileName(file.c_str());
  vtkNew<vtkUnstructuredGrid> out;
  if (vtkSplit)
  {
    vtkNew<vtkAppendFilter> a;
    a->SetInputConnection(r->GetOutputPort());
    vtkNew<vtkDataSetTriangleFilter> t;
    t->SetInputConnection(a->GetOutputPort());
    t->Update();
    out->ShallowCopy(t->GetOutput());
  }
  else
  {
    vtkNew<tvTetrahedralize> t;
    t->SetInputConnection(r->GetOutputPort());
    t->SetTetsPerHex(6);
    t->Update();
    out->ShallowCopy(t->GetOutput());
  }
  return fromGrid(out);
}

tetviz::TetMesh torus(double maxVolume)
{
  std::vector<double> pts;
  std::vector<Id> tri;
  const int nu = 48, nv = 16;
  const double R = 2.0, r = 0.7, pi = std::acos(-1.0);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      pts.insert(pts.end(), { (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v) });
    }
  auto id = [&](int i, int j) { return static_cast<Id>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      tri.insert(tri.end(), { id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      tri.insert(tri.end(), { id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  tetviz::SurfaceView s;
  s.points = tetviz::PointsView(pts.data(), static_cast<Id>(pts.size() / 3));
  s.triangles = tri.data();
  s.numberOfTriangles = static_cast<Id>(tri.size() / 3);
  tetviz::TetGenOptions o;
  o.radiusEdgeRatio = 1.5;
  o.maxVolume = maxVolume;
  return tetviz::tetgenMesh(s, o).mesh;
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "lifting on meshes that are not grid splits (issue 15 part 3)" };
  std::vector<std::string> names{ "bluntfin-vtk", "post-vtk", "bluntfin6", "post6", "torus" };
  double timeLimit = 10.0, torusVolume = 2e-4;
  bool patch = true, verbose = false;
  int clpLog = 0;
  int globalLP = 0;
  double margin = -1, omega = -1;
  long long patchAfter = -1, seeds = -1, lpRows = -1, maxSweeps = 0;
  std::string json;
  app.add_option("--data", names, "bluntfin-vtk, post-vtk, bluntfin6, post6, torus")->delimiter(',');
  app.add_option("--time-limit", timeLimit, "seconds for the lifting");
  app.add_option("--torus-volume", torusVolume, "TetGen's maximum tet volume for the torus");
  app.add_flag("!--no-patch", patch, "without the local proof (step 4a)");
  app.add_option("--patch-after", patchAfter, "relaxation sweeps before the first local proof (default: the option's)");
  app.add_option("--patch-seeds", seeds, "seeds of the local proof at most (default: the option's)");
  app.add_option("--lp-rows", lpRows, "maxLPRows (default: the option's)");
  app.add_option("--max-sweeps", maxSweeps, "relaxation sweeps at most (0: the option's)");
  app.add_option("--global-lp", globalLP, "the whole LP first: 1 barrier, 2 barrier without crossover, 3 dual, 4 primal, 5 Clp's choice");
  app.add_option("--margin", margin, "LiftingOptions::margin (default: the option's)");
  app.add_option("--omega", omega, "LiftingOptions::relaxOmega (default: the option's)");
  app.add_flag("--verbose", verbose, "the lifting's messages on stderr");
  app.add_option("--clp-log", clpLog, "Clp's log level");
  app.add_option("--json", json, "write the rows as JSON");
  CLI11_PARSE(app, argc, argv);

  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-13s %8s %8s  %-15s %6s %7s %7s %7s %7s  %s\n", "dataset", "tets", "rows", "decision", "total",
    "relax", "patch", "LP", "certif", "how");
  for (const std::string& n : names)
  {
    tetviz::TetMesh m;
    const std::string d = dataDir();
    if (n == "bluntfin-vtk" || n == "bluntfin6")
      m = plot3d(d + "/bluntfinxyz.bin", n == "bluntfin-vtk");
    else if (n == "post-vtk" || n == "post6")
      m = plot3d(d + "/postxyz.bin", n == "post-vtk");
    else if (n == "torus")
      m = torus(torusVolume);
    else
    {
      std::fprintf(stderr, "unknown dataset %s\n", n.c_str());
      return 2;
    }
    tetviz::LiftingOptions o;
    o.timeLimit = timeLimit;
    o.patchProof = patch;
    o.globalLP = globalLP;
    o.lpLogLevel = clpLog;
    if (margin > 0)
      o.margin = margin;
    if (omega > 0)
      o.relaxOmega = omega;
    if (patchAfter >= 0)
      o.patchAfterSweeps = patchAfter;
    if (lpRows >= 0)
      o.maxLPRows = lpRows;
    if (maxSweeps > 0)
      o.maxSweeps = maxSweeps;
    if (seeds >= 0)
      o.patchMaxSeeds = static_cast<int>(seeds);
    tetviz::Monitor mon;
    if (verbose)
      mon.log = [](tetviz::LogLevel l, const std::string& s) {
        if (l != tetviz::LogLevel::Debug)
          std::fprintf(stderr, "  %s\n", s.c_str());
      };
    const tetviz::LiftingResult L = tetviz::computeLifting(m.view(), o, mon);
    const tetviz::LiftingStats& S = L.stats;
    std::string decision = tetviz::projectivityName(L.projectivity);
    if (L.projectivity == tetviz::Projectivity::Projective && L.certified)
      decision += ", certified";
    if (L.projectivity == tetviz::Projectivity::NotProjective && !L.certificateFaces.empty())
      decision += ", exact";
    std::printf("%-13s %8lld %8lld  %-15s %6.2f %7.2f %7.2f %7.2f %7.2f  %s\n", n.c_str(),
      static_cast<long long>(S.tets), static_cast<long long>(S.internalFaces), decision.c_str(), S.secondsTotal,
      S.secondsRelax, S.secondsPatch, S.secondsLP, S.secondsCertify, L.message.c_str());
    std::fflush(stdout);
    rows.push_back({ { "dataset", n }, { "tets", S.tets }, { "faceRows", S.internalFaces },
      { "decision", tetviz::projectivityName(L.projectivity) }, { "certified", L.certified },
      { "exactProof", !L.certificateFaces.empty() }, { "seconds", S.secondsTotal }, { "secondsRelax", S.secondsRelax },
      { "secondsPatch", S.secondsPatch }, { "secondsLP", S.secondsLP }, { "secondsSetup", S.secondsSetup },
      { "secondsCertify", S.secondsCertify }, { "relaxSweeps", S.relaxSweeps }, { "startViolations", S.startViolations },
      { "patchSeeds", S.patchSeeds }, { "patchLPs", S.patchLPs }, { "patchLiftable", S.patchLiftable },
      { "patchExactFailures", S.patchExactFailures }, { "patchRing", S.patchRing }, { "patchRows", S.patchRows },
      { "certificateRows", S.certificateRows }, { "globalLPStatus", S.globalLPStatus },
      { "globalLPClpStatus", S.globalLPClpStatus }, { "globalLPMargin", S.globalLPMargin },
      { "globalLPIterations", S.globalLPIterations }, { "secondsGlobalLP", S.secondsGlobalLP },
      { "message", L.message } });
  }
  if (!json.empty())
    std::ofstream(json) << rows.dump(2) << "\n";
  return 0;
}
