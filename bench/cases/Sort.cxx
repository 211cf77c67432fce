// Case "sort": visibility sorting of a tetrahedral complex (thesis chapter 3).
// TetViz: tvPowerDiagramSort (Filters/Sort): power-diagram sort from a
// lifting, or MPVO. VTK peer: vtkCellCenterDepthSort, the default sort of
// vtkProjectedTetrahedraMapper (cell centres along the view direction).
//
// Inputs: structured grids split 6 tets per hexahedron (Kuhn, the kernel's
// tetviz::splitStructuredGrid) and scattered points tetrahedralized by
// tetviz::delaunay3D, before the measurement. Datasets added here: "bucky"
// (Bucky.raw, the thesis's 32^3 BuckyBall) and "delaunay1m" (170,000 random
// points, about 1.1M Delaunay tets, generated with a fixed seed).
//
// Variants:
//  - "per frame, power": one frame = InitTraversal + every GetNextCells, the
//    way vtkProjectedTetrahedraMapper drives a vtkVisibilitySort, from the
//    next of 20 fixed viewpoints at each run. The lifting is made before the
//    measurement (and cached on disk in $TMPDIR, as a saved mesh would carry
//    its "PowerSphere" array). On a mesh that does not lift, tvPowerDiagramSort
//    falls back to MPVO (figure "method": 1 power, 2 MPVO).
//  - "per frame, MPVO": the same with Method MPVO.
//  - "lifting": tvPowerLifting (the per-mesh preprocessing: Delaunay test,
//    relaxation, LP) next to vtkCellCenterDepthSort's per-mesh preprocessing
//    (its first traversal computes the cell centres). Structured inputs carry
//    the grid index (as tvTetrahedralize writes it), so the CFD meshes
//    ("bluntfin", "post") start from the smooth-basis heights.
// Figures: "violations %" = misordered face-adjacent pairs (exact
// predicates) over the 20 viewpoints, per 100 face checks.
#include "Bench.h"

#if __has_include("tvPowerDiagramSort.h")
#include "tvPowerDiagramSort.h"
#include "tvPowerLifting.h"
#include "tvTetrahedralize.h"
#define TVBENCH_HAVE_SORT 1
#else
#define TVBENCH_HAVE_SORT 0
#endif
#if __has_include("tvDatasetReader.h")
#include "tvDatasetReader.h"
#define TVBENCH_SORT_HAVE_READER 1
#else
#define TVBENCH_SORT_HAVE_READER 0
#endif

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Delaunay.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/sort/VisibilitySort.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#if TVBENCH_HAVE_SORT
#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkCellData.h>
#include <vtkMatrix4x4.h>
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

namespace
{
using namespace tvbench;
using tetviz::Id;

#if TVBENCH_HAVE_SORT
constexpr int kViews = 20;
/// Time limit of the lifting, as tvPowerDiagramSort's default: a mesh that
/// does not lift in it (NASA Post) is sorted by MPVO.
constexpr double kLiftSeconds = 60.0;

/// The tetrahedral complex both sides sort, and the kernel's view of it.
struct Mesh
{
  std::string name;
  std::vector<double> xyz;
  std::vector<Id> tets;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  tetviz::MeshView view;
  tetviz::FaceAdjacency adj;
};

std::shared_ptr<Mesh> makeMesh(const Input& in)
{
  auto m = std::make_shared<Mesh>();
  m->name = in.info ? in.info->name : "dataset";
  vtkDataSet* d = in.data;
  const vtkIdType np = d->GetNumberOfPoints();
  m->xyz.resize(static_cast<size_t>(3 * np));
  for (vtkIdType i = 0; i < np; ++i)
    d->GetPoint(i, m->xyz.data() + 3 * i);
  int dims[3] = { 0, 0, 0 };
  if (auto* sg = vtkStructuredGrid::SafeDownCast(d))
    sg->GetDimensions(dims);
  else if (auto* im = vtkImageData::SafeDownCast(d))
    im->GetDimensions(dims);
  if (dims[0] > 1 && dims[1] > 1 && dims[2] > 1)
    m->tets = tetviz::splitStructuredGrid({ dims[0], dims[1], dims[2] }, tetviz::HexSplit::Six);
  else
    m->tets = tetviz::delaunay3D(tetviz::PointsView(m->xyz.data(), np)).tets;
  m->view.points = tetviz::PointsView(m->xyz.data(), np);
  m->view.tets = tetviz::TetsView(m->tets.data(), static_cast<Id>(m->tets.size() / 4));
  m->adj = tetviz::buildFaceAdjacency(m->view.tets, np);
  // The same complex as a vtkUnstructuredGrid of VTK_TETRA.
  m->grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(np);
  for (vtkIdType i = 0; i < np; ++i)
    pts->SetPoint(i, m->xyz.data() + 3 * i);
  m->grid->SetPoints(pts);
  const vtkIdType nt = m->view.numberOfTets();
  vtkNew<vtkIdTypeArray> conn, off;
  conn->SetNumberOfValues(4 * nt);
  off->SetNumberOfValues(nt + 1);
  for (vtkIdType i = 0; i < 4 * nt; ++i)
    conn->SetValue(i, m->tets[i]);
  for (vtkIdType i = 0; i <= nt; ++i)
    off->SetValue(i, 4 * i);
  vtkNew<vtkCellArray> cells;
  cells->SetData(off, conn);
  m->grid->SetCells(VTK_TETRA, cells);
  if (dims[0] > 1 && dims[1] > 1 && dims[2] > 1)
  {
    // What tvTetrahedralize records for a structured split: the grid index
    // of every point and the split, from which the lifting starts (the
    // smooth-basis start, tetviz::smoothBasisLiftingHeights).
    vtkNew<vtkIntArray> index;
    index->SetName(tvTetrahedralize::GridIndexArrayName());
    index->SetNumberOfComponents(3);
    index->SetNumberOfTuples(np);
    for (vtkIdType p = 0; p < np; ++p)
    {
      index->SetTypedComponent(p, 0, static_cast<int>(p % dims[0]));
      index->SetTypedComponent(p, 1, static_cast<int>((p / dims[0]) % dims[1]));
      index->SetTypedComponent(p, 2, static_cast<int>(p / (vtkIdType(dims[0]) * dims[1])));
    }
    m->grid->GetPointData()->AddArray(index);
    vtkNew<vtkIntArray> gd;
    gd->SetName(tvTetrahedralize::GridDimensionsArrayName());
    for (int c = 0; c < 3; ++c)
      gd->InsertNextValue(dims[c]);
    m->grid->GetFieldData()->AddArray(gd);
    vtkNew<vtkIntArray> th;
    th->SetName(tvTetrahedralize::TetsPerHexArrayName());
    th->InsertNextValue(6);
    m->grid->GetFieldData()->AddArray(th);
  }
  return m;
}

/// 20 fixed perspective viewpoints at 2 to 4 radii from the centre.
std::vector<std::array<double, 3>> viewpoints(const Mesh& m)
{
  double b[6];
  m.grid->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = 0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  std::mt19937 rng(2024);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(2, 4);
  std::vector<std::array<double, 3>> out;
  for (int k = 0; k < kViews; ++k)
  {
    double d[3] = { N(rng), N(rng), N(rng) };
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double s = U(rng) * r / l;
    out.push_back({ c[0] + s * d[0], c[1] + s * d[1], c[2] + s * d[2] });
  }
  return out;
}

/// Sorts once the way vtkProjectedTetrahedraMapper does; returns the order.
void traverse(vtkVisibilitySort* sort, vtkUnstructuredGrid* grid, vtkCamera* cam, std::vector<Id>* order)
{
  sort->SetInput(grid);
  sort->SetCamera(cam);
  sort->SetDirectionToBackToFront();
  sort->SetMaxCellsReturned(1000);
  sort->InitTraversal();
  if (order)
    order->clear();
  for (vtkIdTypeArray* a = sort->GetNextCells(); a; a = sort->GetNextCells())
    if (order)
      for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
        order->push_back(a->GetValue(i));
}

vtkSmartPointer<vtkCamera> cameraAt(const Mesh& m, const std::array<double, 3>& eye)
{
  double b[6];
  m.grid->GetBounds(b);
  auto cam = vtkSmartPointer<vtkCamera>::New();
  cam->SetFocalPoint(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  cam->SetPosition(eye[0], eye[1], eye[2]);
  cam->OrthogonalizeViewUp();
  return cam;
}

/// Percent of misordered face-adjacent pairs over the 20 viewpoints.
double violationPercent(const Mesh& m, vtkVisibilitySort* sort)
{
  Id faces = 0, bad = 0;
  std::vector<Id> order;
  for (const auto& e : viewpoints(m))
  {
    auto cam = cameraAt(m, e);
    traverse(sort, m.grid, cam, &order);
    const auto fv = tetviz::countFaceViolations(
      m.view, m.adj, tetviz::View::perspective({ e[0], e[1], e[2] }), order.data(), static_cast<Id>(order.size()));
    faces += fv.faces;
    bad += fv.violations;
  }
  return faces ? 100.0 * static_cast<double>(bad) / static_cast<double>(faces) : 0.0;
}

/// The spheres of the mesh's lifting, cached in $TMPDIR (a saved mesh carries
/// them the same way).
bool cachedSpheres(const Mesh& m, std::vector<double>& spheres, double& liftSeconds, int& projectivity)
{
  const char* tmp = std::getenv("TMPDIR");
  const std::string file = std::string(tmp ? tmp : "/tmp") + "/tetviz_bench_sort_" + m.name + "_" +
    std::to_string(m.view.numberOfTets()) + ".bin";
  {
    std::ifstream f(file, std::ios::binary);
    if (f)
    {
      std::int64_t n = 0;
      f.read(reinterpret_cast<char*>(&n), sizeof n);
      f.read(reinterpret_cast<char*>(&liftSeconds), sizeof liftSeconds);
      f.read(reinterpret_cast<char*>(&projectivity), sizeof projectivity);
      if (f && n == 0 && projectivity != 1)
      {
        spheres.clear(); // cached: no lifting within the time limit
        return false;
      }
      if (n == 4 * m.view.numberOfTets())
      {
        spheres.resize(static_cast<size_t>(n));
        f.read(reinterpret_cast<char*>(spheres.data()), static_cast<std::streamsize>(n * sizeof(double)));
        if (f)
          return true;
      }
    }
  }
  vtkNew<tvPowerLifting> lift;
  lift->SetInputData(m.grid);
  lift->SetTimeLimit(kLiftSeconds);
  lift->Update();
  liftSeconds = lift->GetSeconds();
  projectivity = lift->GetProjectivity();
  vtkDataArray* a = lift->GetOutput()->GetCellData()->GetArray("PowerSphere");
  spheres.clear();
  if (a && projectivity == 1)
  {
    spheres.resize(static_cast<size_t>(4 * a->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      for (int c = 0; c < 4; ++c)
        spheres[4 * i + c] = a->GetComponent(i, c);
  }
  std::ofstream f(file, std::ios::binary);
  const std::int64_t n = static_cast<std::int64_t>(spheres.size());
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(&liftSeconds), sizeof liftSeconds);
  f.write(reinterpret_cast<const char*>(&projectivity), sizeof projectivity);
  f.write(reinterpret_cast<const char*>(spheres.data()), static_cast<std::streamsize>(n * sizeof(double)));
  return !spheres.empty();
}

struct FrameState
{
  std::shared_ptr<Mesh> mesh;
  vtkSmartPointer<vtkUnstructuredGrid> input; // the grid the sort sees
  vtkSmartPointer<vtkVisibilitySort> sort;
  std::vector<vtkSmartPointer<vtkCamera>> cameras;
  size_t next = 0;
  double liftSeconds = -1;
  int projectivity = 0;
};

Work frameWork(std::shared_ptr<FrameState> s, bool power)
{
  Work w;
  w.run = [s] {
    traverse(s->sort, s->input, s->cameras[s->next % s->cameras.size()], nullptr);
    ++s->next;
  };
  w.figures = [s, power] {
    Figures f = { { "tets", double(s->mesh->view.numberOfTets()) },
      { "violations %", std::round(violationPercent(*s->mesh, s->sort) * 1000) / 1000 } };
    if (auto* p = tvPowerDiagramSort::SafeDownCast(s->sort))
    {
      f.emplace_back("method", p->GetLastMethod() == tvPowerDiagramSort::MPVO ? 2 : 1);
      if (power)
      {
        f.emplace_back("projective", s->projectivity);
        f.emplace_back("lifting s", std::round(s->liftSeconds * 10) / 10);
      }
      else
      {
        // Cycles over the 20 viewpoints.
        double cycles = 0;
        for (const auto& e : viewpoints(*s->mesh))
        {
          traverse(p, s->input, cameraAt(*s->mesh, e), nullptr);
          cycles += static_cast<double>(p->GetCyclesBroken());
        }
        f.emplace_back("cycles", cycles);
      }
    }
    return f;
  };
  return w;
}

std::shared_ptr<FrameState> frameState(const Input& in)
{
  auto s = std::make_shared<FrameState>();
  s->mesh = makeMesh(in);
  s->input = s->mesh->grid;
  for (const auto& e : viewpoints(*s->mesh))
    s->cameras.push_back(cameraAt(*s->mesh, e));
  return s;
}

void prime(FrameState& s)
{
  vtkNew<vtkMatrix4x4> identity;
  s.sort->SetModelTransform(identity);
  traverse(s.sort, s.input, s.cameras[0], nullptr); // per-mesh preparation, not measured
}

Side oursPower()
{
  return { "tvPowerDiagramSort (power)", [](const Input& in) {
            auto s = frameState(in);
            std::vector<double> spheres;
            const bool ok = cachedSpheres(*s->mesh, spheres, s->liftSeconds, s->projectivity);
            auto sort = vtkSmartPointer<tvPowerDiagramSort>::New();
            if (ok)
            {
              // Stored spheres, as tvPowerLifting leaves them on the mesh.
              s->input = vtkSmartPointer<vtkUnstructuredGrid>::New();
              s->input->ShallowCopy(s->mesh->grid);
              vtkNew<vtkDoubleArray> a;
              a->SetName("PowerSphere");
              a->SetNumberOfComponents(4);
              a->SetNumberOfTuples(s->mesh->view.numberOfTets());
              std::copy(spheres.begin(), spheres.end(), a->GetPointer(0));
              s->input->GetCellData()->AddArray(a);
            }
            else
            {
              sort->SetMethodToMPVO(); // no lifting: what AUTO would do
            }
            s->sort = sort;
            prime(*s);
            return frameWork(s, true);
          } };
}

Side oursMPVO()
{
  return { "tvPowerDiagramSort (MPVO)", [](const Input& in) {
            auto s = frameState(in);
            auto sort = vtkSmartPointer<tvPowerDiagramSort>::New();
            sort->SetMethodToMPVO();
            s->sort = sort;
            prime(*s);
            return frameWork(s, false);
          } };
}

Side peerCentroid()
{
  return { "vtkCellCenterDepthSort", [](const Input& in) {
            auto s = frameState(in);
            s->sort = vtkSmartPointer<vtkCellCenterDepthSort>::New();
            prime(*s);
            return frameWork(s, false);
          } };
}

struct LiftState
{
  std::shared_ptr<Mesh> mesh;
  vtkSmartPointer<tvPowerLifting> lift;
  vtkSmartPointer<vtkCellCenterDepthSort> centroid;
};

Side oursLifting()
{
  return { "tvPowerLifting", [](const Input& in) {
            auto s = std::make_shared<LiftState>();
            s->mesh = makeMesh(in);
            Work w;
            w.run = [s] {
              s->lift = vtkSmartPointer<tvPowerLifting>::New();
              s->lift->SetInputData(s->mesh->grid);
              s->lift->SetTimeLimit(kLiftSeconds);
              s->lift->Update();
            };
            w.reset = [s] { s->lift = nullptr; };
            w.figures = [s] {
              return Figures{ { "tets", double(s->mesh->view.numberOfTets()) },
                { "projective", double(s->lift->GetProjectivity()) },
                { "certified", s->lift->GetCertified() ? 1.0 : 0.0 },
                { "Delaunay", s->lift->GetDelaunay() ? 1.0 : 0.0 } };
            };
            return w;
          } };
}

Side peerCentroidSetup()
{
  return { "vtkCellCenterDepthSort (first traversal)", [](const Input& in) {
            auto s = std::make_shared<LiftState>();
            s->mesh = makeMesh(in);
            auto cam = cameraAt(*s->mesh, viewpoints(*s->mesh)[0]);
            Work w;
            w.run = [s, cam] {
              s->centroid = vtkSmartPointer<vtkCellCenterDepthSort>::New();
              vtkNew<vtkMatrix4x4> identity;
              s->centroid->SetModelTransform(identity);
              traverse(s->centroid, s->mesh->grid, cam, nullptr);
            };
            w.reset = [s] { s->centroid = nullptr; };
            w.figures = [s] { return Figures{ { "tets", double(s->mesh->view.numberOfTets()) } }; };
            return w;
          } };
}
#endif

[[maybe_unused]] Side unavailable(const char* label)
{
  return { label, [](const Input&) -> Work { throw NotAvailable("TetViz::FiltersSort is not linked into tetviz_bench"); } };
}

vtkSmartPointer<vtkDataSet> loadBucky()
{
#if TVBENCH_SORT_HAVE_READER
  vtkNew<tvDatasetReader> r;
  r->SetFileName((realDataDir() + "/Bucky.raw").c_str());
  r->Update();
  auto* image = vtkImageData::SafeDownCast(r->GetOutputDataObject(0));
  if (!image || image->GetNumberOfPoints() == 0)
    throw std::runtime_error("cannot read Bucky.raw");
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->CopyStructure(image);
  out->GetPointData()->SetScalars(image->GetPointData()->GetScalars());
  return out;
#else
  throw std::runtime_error("tvDatasetReader is not in this build");
#endif
}

vtkSmartPointer<vtkDataSet> randomPoints(int n)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int i = 0; i < n; ++i)
  {
    const double x = U(rng), y = U(rng), z = U(rng);
    pts->InsertNextPoint(x, y, z);
    f->InsertNextValue(std::sin(6 * x) * std::cos(5 * y) + z);
  }
  poly->SetPoints(pts);
  poly->GetPointData()->SetScalars(f);
  return poly;
}
} // namespace

TVBENCH_REGISTER(registerSortCases)
{
  {
    DatasetInfo d;
    d.name = "bucky";
    d.group = "real";
    d.kind = DatasetKind::Grid;
    d.description = "Bucky.raw: the thesis's 32^3 BuckyBall electron density (uint8)";
    d.missing = [] {
      const std::string dir = realDataDir();
      if (dir.empty())
        return std::string("no real data folder");
      return fileExists(dir + "/Bucky.raw") ? std::string() : dir + "/Bucky.raw not found";
    };
    d.load = [] { return loadBucky(); };
    registerDataset(d);
  }
  {
    DatasetInfo d;
    d.name = "delaunay1m";
    d.group = "generated";
    d.kind = DatasetKind::Points;
    d.description = "170,000 random points in the unit cube (fixed seed): about 1.1M Delaunay tets";
    d.missing = [] { return std::string(); };
    d.load = [] { return randomPoints(170000); };
    registerDataset(d);
  }
  for (DatasetKind kind : { DatasetKind::Grid, DatasetKind::Points })
  {
    const char* split = kind == DatasetKind::Grid ? "6 tets/hex" : "Delaunay";
    {
      Comparison c;
      c.caseName = "sort";
      c.variant = std::string("per frame, power (") + split + ")";
      c.datasetKind = kind;
      c.order = 60;
#if TVBENCH_HAVE_SORT
      c.ours = oursPower();
      c.peer = peerCentroid();
#else
      c.ours = unavailable("tvPowerDiagramSort (power)");
      c.peer = unavailable("vtkCellCenterDepthSort");
#endif
      c.note = "one frame = InitTraversal + all GetNextCells (batches of 1000), from the next of 20 fixed viewpoints; "
               "per-mesh preparation (lifting, cell centres) done before; violations % = misordered adjacent pairs "
               "over the 20 viewpoints (exact predicates)";
      registerComparison(std::move(c));
    }
    {
      Comparison c;
      c.caseName = "sort";
      c.variant = std::string("per frame, MPVO (") + split + ")";
      c.datasetKind = kind;
      c.order = 61;
#if TVBENCH_HAVE_SORT
      c.ours = oursMPVO();
      c.peer = peerCentroid();
#else
      c.ours = unavailable("tvPowerDiagramSort (MPVO)");
      c.peer = unavailable("vtkCellCenterDepthSort");
#endif
      c.note = "MPVO: depth-first topological sort of the face graph oriented by the eye; cycles = back edges broken";
      registerComparison(std::move(c));
    }
    {
      Comparison c;
      c.caseName = "sort";
      c.variant = std::string("lifting (") + split + ")";
      c.datasetKind = kind;
      c.order = 62;
#if TVBENCH_HAVE_SORT
      c.ours = oursLifting();
      c.peer = peerCentroidSetup();
#else
      c.ours = unavailable("tvPowerLifting");
      c.peer = unavailable("vtkCellCenterDepthSort (first traversal)");
#endif
      c.note = "per-mesh preprocessing (structured grids: from the smooth-basis start of the grid index), 60 s at most";
      registerComparison(std::move(c));
    }
  }
}
