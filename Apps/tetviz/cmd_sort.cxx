// tetviz sort IN --eye x,y,z: visibility order of the tetrahedra of a
// dataset (thesis chapter 3): power-diagram sort from a lifting, MPVO, or
// VTK's vtkCellCenterDepthSort; with --check, the visibility violations of
// the order (every internal face, exact predicates; plus ray samples for
// occlusions through empty space).
#include "tvCli.h"

#include "tvKernelBridgeInternal.h"
#include "tvPowerDiagramSort.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/Core.h"
#include "tetviz/sort/VisibilitySort.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkSmartPointer.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace
{
using tetviz::Id;

struct SortOptions
{
  tvcli::ReadOptions read;
  int tetsPerHex = 6;
  std::vector<double> eye;
  std::vector<double> direction;
  std::string method = "auto";
  bool check = false;
  long long rays = 2000;
  double timeLimit = 0.0;
  bool nonConvex = true;
  std::string save;
};

/// The kernel's view of an all-tet VTK grid and its face adjacency.
using KernelMesh = tvKernelBridge::MeshWithFaces;

struct Outcome
{
  std::string method;
  std::string used;
  double seconds = 0; // per-frame sort (InitTraversal + GetNextCells)
  long long cycles = -1;
  std::vector<Id> order;
};

Outcome sortWith(vtkVisibilitySort* sort, const std::string& name, vtkUnstructuredGrid* grid, vtkCamera* cam)
{
  vtkNew<vtkMatrix4x4> identity;
  sort->SetInput(grid);
  sort->SetCamera(cam);
  sort->SetModelTransform(identity);
  sort->SetDirectionToBackToFront();
  sort->SetMaxCellsReturned(1000);
  // A first traversal prepares (lifting, caches); the second is the frame.
  Outcome o;
  o.method = name;
  for (int pass = 0; pass < 2; ++pass)
  {
    o.order.clear();
    tetviz::Timer t;
    sort->InitTraversal();
    for (vtkIdTypeArray* a = sort->GetNextCells(); a; a = sort->GetNextCells())
      for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
        o.order.push_back(a->GetValue(i));
    o.seconds = t.seconds();
  }
  return o;
}

void runSort(const SortOptions& o)
{
  if (o.eye.empty() == o.direction.empty())
    throw tvcli::Failure{ "give exactly one of --eye x,y,z (perspective) or --direction dx,dy,dz (parallel)", 2 };
  const std::vector<double>& v3 = o.eye.empty() ? o.direction : o.eye;
  if (v3.size() != 3)
    throw tvcli::Failure{ "--eye and --direction take three comma-separated numbers", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvcli::toTets(ds, o.tetsPerHex);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    if (grid->GetCellType(c) != VTK_TETRA)
      throw tvcli::Failure{ "cell " + std::to_string(c) + " is not a tetrahedron", 2 };

  double b[6];
  grid->GetBounds(b);
  const double centre[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  vtkNew<vtkCamera> cam;
  tetviz::View view;
  if (!o.eye.empty())
  {
    cam->SetPosition(o.eye[0], o.eye[1], o.eye[2]);
    const double d = std::hypot(o.eye[0] - centre[0], o.eye[1] - centre[1], o.eye[2] - centre[2]);
    if (d > 0)
      cam->SetFocalPoint(centre);
    else
      cam->SetFocalPoint(centre[0] + 1, centre[1], centre[2]);
    view = tetviz::View::perspective({ o.eye[0], o.eye[1], o.eye[2] });
  }
  else
  {
    const double n = std::hypot(o.direction[0], o.direction[1], o.direction[2]);
    if (!(n > 0))
      throw tvcli::Failure{ "--direction must not be zero", 2 };
    cam->SetFocalPoint(centre);
    cam->SetPosition(centre[0] - o.direction[0] / n, centre[1] - o.direction[1] / n, centre[2] - o.direction[2] / n);
    cam->ParallelProjectionOn();
    view = tetviz::View::orthographic({ o.direction[0], o.direction[1], o.direction[2] });
  }
  cam->OrthogonalizeViewUp();

  std::vector<std::string> methods;
  if (o.method == "all")
    methods = { "auto", "mpvo", "centroid" };
  else
    methods = { o.method };

  tvcli::json j;
  j["file"] = o.read.file;
  j["tets"] = grid->GetNumberOfCells();
  j["points"] = grid->GetNumberOfPoints();
  if (!o.eye.empty())
    j["eye"] = o.eye;
  else
    j["direction"] = o.direction;
  std::ostringstream text;
  text << o.read.file << ": " << tvcli::humanCount(grid->GetNumberOfCells()) << " tetrahedra\n";

  std::unique_ptr<KernelMesh> km;
  if (o.check)
    km.reset(new KernelMesh(grid));
  vtkNew<tvPowerDiagramSort> power;
  power->SetNonConvex(o.nonConvex);
  power->SetTimeLimit(o.timeLimit);
  tvcli::json results = tvcli::json::array();
  vtkSmartPointer<vtkDoubleArray> spheresToSave;
  for (const std::string& m : methods)
  {
    Outcome out;
    tvcli::json r;
    if (m == "centroid")
    {
      vtkNew<vtkCellCenterDepthSort> cc;
      out = sortWith(cc, "centroid", grid, cam);
      out.used = "vtkCellCenterDepthSort";
    }
    else
    {
      power->SetMethod(m == "mpvo" ? tvPowerDiagramSort::MPVO : m == "power" ? tvPowerDiagramSort::POWER
                                                                             : tvPowerDiagramSort::AUTO);
      out = sortWith(power, m, grid, cam);
      out.used = power->GetLastMethod() == tvPowerDiagramSort::MPVO ? "mpvo" : "power";
      if (power->GetLastMethod() == tvPowerDiagramSort::MPVO)
        out.cycles = power->GetCyclesBroken();
      if (m != "mpvo")
      {
        tvcli::json l;
        auto name = [](int p) { return p == 1 ? "projective" : p == 2 ? "not projective" : "unknown"; };
        l["projectivity"] = name(power->GetProjectivity());
        l["global"] = name(power->GetGlobalProjectivity());
        l["certified"] = power->GetCertified();
        l["delaunay"] = power->GetDelaunay();
        l["stored_spheres"] = power->GetUsedStoredSpheres();
        l["seconds"] = power->GetLiftingSeconds();
        l["message"] = power->GetLiftingMessage();
        r["lifting"] = l;
        if (vtkDoubleArray* a = power->GetSphereArray())
        {
          // Kept now: a later method of --method all prepares the sort again.
          spheresToSave = vtkSmartPointer<vtkDoubleArray>::New();
          spheresToSave->DeepCopy(a);
          spheresToSave->SetName(a->GetName());
        }
        text << "  lifting: " << name(power->GetProjectivity()) << (power->GetCertified() ? " (certified)" : "")
             << ", " << std::fixed << std::setprecision(2) << power->GetLiftingSeconds() << " s: "
             << power->GetLiftingMessage() << "\n";
      }
    }
    r["method"] = m;
    r["used"] = out.used;
    r["sort_ms"] = 1e3 * out.seconds;
    if (out.cycles >= 0)
      r["cycles_broken"] = out.cycles;
    text << "  " << std::left << std::setw(9) << m << " -> " << std::setw(22) << out.used << std::right << std::fixed
         << std::setprecision(2) << std::setw(9) << 1e3 * out.seconds << " ms per frame";
    if (out.cycles >= 0)
      text << ", " << out.cycles << " cycles broken";
    if (km)
    {
      const auto fv =
        tetviz::countFaceViolations(km->view, km->adj, view, out.order.data(), static_cast<Id>(out.order.size()));
      tvcli::json c;
      c["faces"] = fv.faces;
      c["violations"] = fv.violations;
      c["fraction"] = fv.fraction();
      c["faces_on_plane"] = fv.onPlane;
      c["degenerate_faces"] = fv.degenerate;
      text << ", violations " << fv.violations << " of " << fv.faces << " faces (" << std::setprecision(3)
           << 100 * fv.fraction() << "%)";
      if (o.rays > 0)
      {
        const auto rv = tetviz::countRayViolations(
          km->view, km->adj, view, out.order.data(), static_cast<Id>(out.order.size()), o.rays, 1);
        c["rays"] = rv.rays;
        c["ray_pairs"] = rv.pairs;
        c["ray_violations"] = rv.violations;
        c["non_adjacent_pairs"] = rv.nonAdjacentPairs;
        c["non_adjacent_violations"] = rv.nonAdjacentViolations;
        text << ", rays: " << rv.violations << " of " << rv.pairs << " pairs (" << rv.nonAdjacentViolations << " of "
             << rv.nonAdjacentPairs << " non-adjacent)";
      }
      r["check"] = c;
    }
    text << "\n";
    results.push_back(r);
  }
  j["results"] = results;
  if (!o.save.empty())
  {
    vtkDoubleArray* spheres = spheresToSave;
    if (!spheres)
      throw tvcli::Failure{ "--save: no lifting (run with --method auto or power on a projective mesh)", 4 };
    vtkNew<vtkUnstructuredGrid> out;
    out->ShallowCopy(grid);
    out->GetCellData()->AddArray(spheres);
    tvcli::write(out, o.save);
    j["saved"] = o.save;
    text << "  wrote " << o.save << " with cell array " << spheres->GetName() << "\n";
  }
  tvcli::emit(j, text.str());
}

void setupSort(CLI::App& app)
{
  auto o = std::make_shared<SortOptions>();
  app.description("visibility order of the tetrahedra: power-diagram sort (lifting), MPVO, or VTK's centroid sort");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--eye", o->eye, "eye position x,y,z (perspective)")->delimiter(',')->expected(3);
  app.add_option("--direction", o->direction, "direction of projection dx,dy,dz (parallel)")->delimiter(',')->expected(3);
  app.add_option("--method", o->method, "auto (power when the mesh lifts, else MPVO), power, mpvo, centroid, or all")
    ->check(CLI::IsMember({ "auto", "power", "mpvo", "centroid", "all" }));
  app.add_flag("--check", o->check, "count visibility violations (every internal face, exact; plus ray samples)");
  app.add_option("--rays", o->rays, "rays for the check of non-adjacent occlusions (0: none)")->check(CLI::NonNegativeNumber);
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.add_option("--time-limit", o->timeLimit, "seconds for the lifting (0: none)")->check(CLI::NonNegativeNumber);
  app.add_flag("!--convex-only", o->nonConvex, "skip the boundary constraints of non-convex meshes");
  app.add_option("--save", o->save, "write the mesh with its power spheres (cell array PowerSphere)");
  app.callback([o]() { runSort(*o); });
}
} // namespace

TV_CLI_COMMAND("sort", setupSort);
