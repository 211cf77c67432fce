// tvPowerDiagramSort through vtkVisibilitySort's interface, compared with
// VTK's vtkCellCenterDepthSort; the lifting stored as cell arrays; real data.
#include "tvTestData.h"
#include "tvTestMeshes.h"
#include "tvTestMessages.h"

#include "tvKernelBridgeInternal.h"
#include "tvPowerDiagramSort.h"
#include "tvPowerLifting.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvTetrahedralize.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Delaunay.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/sort/VisibilitySort.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkCellArray.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkThreshold.h>
#include <vtkTimerLog.h>
#include <vtkTransform.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace
{
using tetviz::Id;

vtkSmartPointer<vtkUnstructuredGrid> toGrid(const std::vector<double>& xyz, const std::vector<Id>& tets)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(xyz.size() / 3));
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i)
    pts->SetPoint(i, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  g->SetPoints(pts);
  vtkNew<vtkCellArray> cells;
  for (size_t t = 0; t < tets.size() / 4; ++t)
  {
    const vtkIdType ids[4] = { tets[4 * t], tets[4 * t + 1], tets[4 * t + 2], tets[4 * t + 3] };
    cells->InsertNextCell(4, ids);
  }
  g->SetCells(VTK_TETRA, cells);
  return g;
}

vtkSmartPointer<vtkUnstructuredGrid> kuhnGrid(int n)
{
  std::vector<double> xyz;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        xyz.insert(xyz.end(), { 1.0 * i, 1.0 * j, 1.0 * k });
  return toGrid(xyz, tetviz::splitStructuredGrid({ n + 1, n + 1, n + 1 }, tetviz::HexSplit::Six));
}

vtkSmartPointer<vtkUnstructuredGrid> delaunayGrid(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> xyz;
  for (int i = 0; i < 3 * n; ++i)
    xyz.push_back(U(rng));
  const auto dt = tetviz::delaunay3D(tetviz::PointsView(xyz.data(), n));
  auto g = toGrid(xyz, dt.tets);
  // A point scalar for thresholds.
  vtkNew<vtkDoubleArray> s;
  s->SetName("wavy");
  s->SetNumberOfValues(n);
  for (int i = 0; i < n; ++i)
    s->SetValue(i, std::sin(7 * xyz[3 * i]) * std::cos(5 * xyz[3 * i + 1]) + std::sin(6 * xyz[3 * i + 2]));
  g->GetPointData()->SetScalars(s);
  return g;
}

/// The kernel's view of an all-tet VTK grid and its face adjacency.
using KernelMesh = tvKernelBridge::MeshWithFaces;

/// Runs a vtkVisibilitySort the way vtkProjectedTetrahedraMapper does and
/// returns the full order.
std::vector<Id> traverse(vtkVisibilitySort* sort, vtkDataSet* input, vtkCamera* camera, vtkMatrix4x4* model = nullptr,
  int direction = vtkVisibilitySort::BACK_TO_FRONT)
{
  sort->SetInput(input);
  sort->SetCamera(camera);
  vtkNew<vtkMatrix4x4> identity;
  sort->SetModelTransform(model ? model : identity.Get());
  sort->SetDirection(direction);
  sort->SetMaxCellsReturned(1000);
  sort->InitTraversal();
  std::vector<Id> order;
  for (vtkIdTypeArray* a = sort->GetNextCells(); a; a = sort->GetNextCells())
  {
    EXPECT_LE(a->GetNumberOfValues(), 1000);
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
      order.push_back(a->GetValue(i));
  }
  return order;
}

/// Cameras: perspective from outside, some inside the box, some parallel.
std::vector<vtkSmartPointer<vtkCamera>> cameras(vtkDataSet* g, int n, unsigned seed)
{
  double b[6];
  g->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = 0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<vtkSmartPointer<vtkCamera>> out;
  for (int k = 0; k < n; ++k)
  {
    double d[3] = { N(rng), N(rng), N(rng) };
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    auto cam = vtkSmartPointer<vtkCamera>::New();
    double dist = r * (1.5 + 2.5 * U(rng));
    double focal[3] = { c[0], c[1], c[2] };
    if (k % 5 == 3)
    {
      // Inside: the eye in the box, looking at the centre.
      dist = 0.3 * r * U(rng);
      focal[0] += 0.1 * r;
    }
    cam->SetFocalPoint(focal);
    cam->SetPosition(c[0] + dist * d[0] / l, c[1] + dist * d[1] / l, c[2] + dist * d[2] / l);
    cam->SetViewUp(d[1], -d[0], 0.3);
    cam->OrthogonalizeViewUp();
    cam->SetParallelProjection(k % 5 == 4);
    out.push_back(cam);
  }
  return out;
}

tetviz::View viewOf(vtkCamera* cam)
{
  if (cam->GetParallelProjection())
  {
    double d[3];
    cam->GetDirectionOfProjection(d);
    return tetviz::View::orthographic({ d[0], d[1], d[2] });
  }
  double p[3];
  cam->GetPosition(p);
  return tetviz::View::perspective({ p[0], p[1], p[2] });
}

struct Counts
{
  Id faces = 0, violations = 0;
  double fraction() const { return faces ? static_cast<double>(violations) / faces : 0.0; }
};

Counts check(const KernelMesh& m, vtkCamera* cam, const std::vector<Id>& order)
{
  EXPECT_EQ(order.size(), static_cast<size_t>(m.view.numberOfTets()));
  const auto fv = tetviz::countFaceViolations(m.view, m.adj, viewOf(cam), order.data(), static_cast<Id>(order.size()));
  return { fv.faces, fv.violations };
}
} // namespace

TEST(VisibilitySort, PowerSortKuhnGridThroughVTK)
{
  auto g = kuhnGrid(8);
  KernelMesh m(g);
  vtkNew<tvPowerDiagramSort> sort;
  vtkNew<vtkCellCenterDepthSort> centroid;
  Counts power, cc;
  for (auto& cam : cameras(g, 30, 1))
  {
    const Counts p = check(m, cam, traverse(sort, g, cam));
    EXPECT_EQ(p.violations, 0);
    power.faces += p.faces;
    power.violations += p.violations;
    const Counts c = check(m, cam, traverse(centroid, g, cam));
    cc.faces += c.faces;
    cc.violations += c.violations;
  }
  EXPECT_EQ(sort->GetProjectivity(), 1) << sort->GetLiftingMessage();
  EXPECT_TRUE(sort->GetCertified());
  EXPECT_FALSE(sort->GetDelaunay());
  EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::POWER);
  EXPECT_GT(cc.violations, 0);
  std::printf("Kuhn 8^3 (%lld tets): power sort %lld violations, vtkCellCenterDepthSort %.1f%% of %lld face checks\n",
    static_cast<long long>(g->GetNumberOfCells()), static_cast<long long>(power.violations), 100 * cc.fraction(),
    static_cast<long long>(cc.faces));
  // MPVO through the same interface.
  sort->SetMethodToMPVO();
  for (auto& cam : cameras(g, 10, 2))
  {
    EXPECT_EQ(check(m, cam, traverse(sort, g, cam)).violations, 0);
    EXPECT_EQ(sort->GetCyclesBroken(), 0);
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::MPVO);
  }
}

TEST(VisibilitySort, PowerSortDelaunayThroughVTK)
{
  auto g = delaunayGrid(3000, 7);
  KernelMesh m(g);
  vtkNew<tvPowerDiagramSort> sort;
  vtkNew<vtkCellCenterDepthSort> centroid;
  Counts cc;
  for (auto& cam : cameras(g, 30, 3))
  {
    EXPECT_EQ(check(m, cam, traverse(sort, g, cam)).violations, 0);
    const Counts c = check(m, cam, traverse(centroid, g, cam));
    cc.faces += c.faces;
    cc.violations += c.violations;
    // Front to back is the exact reverse.
    std::vector<Id> b2f = traverse(sort, g, cam), f2b = traverse(sort, g, cam, nullptr, vtkVisibilitySort::FRONT_TO_BACK);
    std::reverse(f2b.begin(), f2b.end());
    EXPECT_EQ(b2f, f2b);
  }
  EXPECT_TRUE(sort->GetDelaunay()) << sort->GetLiftingMessage();
  EXPECT_GT(cc.fraction(), 0.05);
  std::printf("Delaunay 3000 points (%lld tets): power sort 0 violations, vtkCellCenterDepthSort %.1f%%\n",
    static_cast<long long>(g->GetNumberOfCells()), 100 * cc.fraction());
}

TEST(VisibilitySort, ModelTransformIsHonoured)
{
  auto g = delaunayGrid(1500, 9);
  KernelMesh m(g);
  vtkNew<tvPowerDiagramSort> sort;
  vtkNew<vtkTransform> xf;
  xf->Translate(3, -1, 2);
  xf->RotateWXYZ(40, 1, 2, 0.5);
  xf->Scale(2, 2, 2);
  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(xf->GetMatrix(), inverse);
  for (auto& cam : cameras(g, 10, 4))
  {
    // The camera in world space: move it by the model matrix; in object
    // space it is where it was.
    auto world = vtkSmartPointer<vtkCamera>::New();
    world->DeepCopy(cam);
    world->ApplyTransform(xf);
    EXPECT_EQ(check(m, cam, traverse(sort, g, world, xf->GetMatrix())).violations, 0);
  }
}

TEST(VisibilitySort, StoredSpheresSortWithoutSolving)
{
  auto g = delaunayGrid(2000, 13);
  vtkNew<tvPowerLifting> lift;
  lift->SetInputData(g);
  lift->Update();
  EXPECT_EQ(lift->GetProjectivity(), 1);
  vtkUnstructuredGrid* lifted = lift->GetOutput();
  ASSERT_NE(lifted->GetCellData()->GetArray("PowerSphere"), nullptr);
  EXPECT_EQ(lifted->GetCellData()->GetArray("PowerSphere")->GetNumberOfComponents(), 4);
  // Saved and read back.
  const std::string file = tvtest::outputDir() + "/TestVisibilitySort_lifted.vtu";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(lifted);
  w->SetFileName(file.c_str());
  ASSERT_EQ(w->Write(), 1);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  vtkUnstructuredGrid* back = r->GetOutput();
  KernelMesh m(back);
  vtkNew<tvPowerDiagramSort> sort;
  for (auto& cam : cameras(back, 10, 5))
    EXPECT_EQ(check(m, cam, traverse(sort, back, cam)).violations, 0);
  EXPECT_TRUE(sort->GetUsedStoredSpheres());
  EXPECT_EQ(sort->GetLiftingSeconds(), 0.0);
  EXPECT_EQ(sort->GetProjectivity(), 1);

  // A threshold keeps the cell data: the subset sorts with its parent's spheres.
  vtkNew<vtkThreshold> th;
  th->SetInputData(lifted);
  th->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "wavy");
  th->SetLowerThreshold(0.0);
  th->SetUpperThreshold(10.0);
  th->SetThresholdFunction(vtkThreshold::THRESHOLD_BETWEEN);
  th->AllScalarsOn();
  th->Update();
  vtkUnstructuredGrid* sub = th->GetOutput();
  ASSERT_GT(sub->GetNumberOfCells(), 100);
  ASSERT_LT(sub->GetNumberOfCells(), lifted->GetNumberOfCells());
  KernelMesh ms(sub);
  vtkNew<tvPowerDiagramSort> subSort;
  Id nonAdjacent = 0;
  for (auto& cam : cameras(sub, 10, 6))
  {
    const std::vector<Id> order = traverse(subSort, sub, cam);
    EXPECT_EQ(check(ms, cam, order).violations, 0);
    const auto rv = tetviz::countRayViolations(ms.view, ms.adj, viewOf(cam), order.data(), static_cast<Id>(order.size()), 400, 3);
    EXPECT_EQ(rv.violations, 0);
    nonAdjacent += rv.nonAdjacentPairs;
  }
  EXPECT_TRUE(subSort->GetUsedStoredSpheres());
  EXPECT_GT(nonAdjacent, 0);
}

TEST(VisibilitySort, PluggedIntoTheProjectedTetrahedraMapper)
{
  vtkNew<vtkProjectedTetrahedraMapper> mapper;
  vtkNew<tvPowerDiagramSort> sort;
  mapper->SetVisibilitySort(sort);
  EXPECT_EQ(mapper->GetVisibilitySort(), sort.Get());
}

// tvProjectedTetrahedraMapper sorts with the power sort by default: on the
// Kuhn grid (cospherical: the circumsphere order ties) and with the k-buffer
// off, its own count of segments composited out of depth order is 0 from
// every camera, and it is not with VTK's centroid sort (the count can fail).
TEST(VisibilitySort, DefaultSortOfTheVolumeMapperIsExact)
{
  auto g = kuhnGrid(6);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(g->GetNumberOfPoints());
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    double x[3];
    g->GetPoint(p, x);
    f->SetValue(p, x[0] + 0.5 * x[1] - 0.25 * x[2]);
  }
  g->GetPointData()->SetScalars(f);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-3.0, 0.05);
  opacity->AddPoint(10.0, 0.3);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(-3.0, 0.2, 0.4, 1.0);
  color->AddRGBPoint(10.0, 1.0, 0.6, 0.2);
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  property->SetScalarOpacityUnitDistance(4.0);

  vtkNew<tvProjectedTetrahedraMapper> mapper;
  // Keep it alive while the mapper holds the centroid sort in between.
  vtkSmartPointer<tvPowerDiagramSort> power = tvPowerDiagramSort::SafeDownCast(mapper->GetVisibilitySort());
  ASSERT_NE(power, nullptr);
  EXPECT_EQ(power->GetMethod(), tvPowerDiagramSort::AUTO);
  EXPECT_GT(power->GetTimeLimit(), 0.0); // a first frame never waits without bound
  mapper->SetInputData(g);
  mapper->SetOrderRepair(0);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  {
    // The first frame is MPVO's (the lifting runs in the background): wait
    // for it, so that the frames below are the power sort's.
    vtkNew<vtkImageData> img;
    ASSERT_EQ(mapper->RenderToImage(cameras(g, 1, 7)[0], volume, 32, 32, img), 1);
    EXPECT_EQ(mapper->GetLastSortMethod(), tvProjectedTetrahedraMapper::MPVO_SORT);
    ASSERT_TRUE(power->WaitForLifting());
  }
  vtkIdType powerViolations = 0, centroidViolations = 0, fragments = 0;
  for (const auto& cam : cameras(g, 10, 29))
  {
    vtkNew<vtkImageData> img;
    mapper->SetVisibilitySort(power);
    ASSERT_EQ(mapper->RenderToImage(cam, volume, 96, 96, img), 1);
    powerViolations += mapper->GetLastNumberOfOrderViolations();
    fragments += mapper->GetLastNumberOfFragments();
    vtkNew<vtkCellCenterDepthSort> centroid;
    mapper->SetVisibilitySort(centroid);
    ASSERT_EQ(mapper->RenderToImage(cam, volume, 96, 96, img), 1);
    centroidViolations += mapper->GetLastNumberOfOrderViolations();
  }
  EXPECT_EQ(power->GetProjectivity(), 1);
  EXPECT_GT(fragments, 10000);
  EXPECT_EQ(powerViolations, 0);
  EXPECT_GT(centroidViolations, 0);

  // The order is certified exact, so with the default k-buffer the mapper
  // skips it (SkipOrderRepairWhenExact) and gives the same bytes as with the
  // k-buffer forced on; VTK's centroid order keeps it.
  mapper->SetOrderRepair(4);
  int compared = 0;
  for (const auto& cam : cameras(g, 4, 31))
  {
    mapper->SetVisibilitySort(power);
    mapper->SkipOrderRepairWhenExactOn();
    vtkNew<vtkImageData> skipped, repaired;
    ASSERT_EQ(mapper->RenderToImage(cam, volume, 96, 96, skipped), 1);
    EXPECT_TRUE(power->GetLastOrderIsExact());
    EXPECT_EQ(mapper->GetLastOrderRepair(), 0);
    mapper->SkipOrderRepairWhenExactOff();
    ASSERT_EQ(mapper->RenderToImage(cam, volume, 96, 96, repaired), 1);
    EXPECT_EQ(mapper->GetLastOrderRepair(), 4);
    vtkDataArray* a = skipped->GetPointData()->GetScalars();
    vtkDataArray* b = repaired->GetPointData()->GetScalars();
    ASSERT_EQ(a->GetNumberOfValues(), b->GetNumberOfValues());
    for (vtkIdType k = 0; k < a->GetNumberOfValues(); ++k)
      ASSERT_EQ(a->GetVariantValue(k), b->GetVariantValue(k)) << "value " << k;
    ++compared;
    vtkNew<vtkCellCenterDepthSort> centroid;
    mapper->SetVisibilitySort(centroid);
    mapper->SkipOrderRepairWhenExactOn();
    ASSERT_EQ(mapper->RenderToImage(cam, volume, 96, 96, skipped), 1);
    EXPECT_EQ(mapper->GetLastOrderRepair(), 4);
  }
  EXPECT_EQ(compared, 4);
}

// The mapper's first frame never waits for a lifting (issue 15, section 3):
// a mesh without grid index or stored spheres is sorted by MPVO at once while
// the lifting runs in the background; once it is certified, a later frame uses
// the power sort, with the same image (both orders are exact on this convex,
// acyclic mesh), and the spheres are kept on the input for the next run.
TEST(VisibilitySort, VolumeMapperFirstFrameDoesNotWaitForTheLifting)
{
  auto g = kuhnGrid(7);
  ASSERT_EQ(g->GetPointData()->GetArray(tvTetrahedralize::GridIndexArrayName()), nullptr);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(g->GetNumberOfPoints());
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    double x[3];
    g->GetPoint(p, x);
    f->SetValue(p, x[0] - 0.5 * x[1] + 0.3 * x[2] * x[0]);
  }
  g->GetPointData()->SetScalars(f);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-4.0, 0.02);
  opacity->AddPoint(20.0, 0.4);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(-4.0, 0.1, 0.3, 1.0);
  color->AddRGBPoint(20.0, 1.0, 0.7, 0.1);
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  property->SetScalarOpacityUnitDistance(3.0);

  vtkNew<tvProjectedTetrahedraMapper> mapper;
  auto* sort = tvPowerDiagramSort::SafeDownCast(mapper->GetVisibilitySort());
  ASSERT_NE(sort, nullptr);
  EXPECT_TRUE(sort->GetBackgroundLifting());
  mapper->SetInputData(g);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  auto cam = cameras(g, 1, 41)[0];

  vtkNew<vtkImageData> first, later;
  ASSERT_EQ(mapper->RenderToImage(cam, volume, 80, 80, first), 1);
  EXPECT_EQ(mapper->GetLastSortMethod(), tvProjectedTetrahedraMapper::MPVO_SORT);
  EXPECT_STREQ(mapper->GetLastSortMethodName(), "MPVO");
  EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::MPVO);
  EXPECT_EQ(sort->GetCyclesBroken(), 0);
  EXPECT_EQ(mapper->GetLastNumberOfOrderViolations(), 0);

  ASSERT_TRUE(sort->WaitForLifting());
  EXPECT_FALSE(sort->GetLiftingPending());
  EXPECT_EQ(sort->GetProjectivity(), 1) << sort->GetLiftingMessage();
  EXPECT_TRUE(sort->GetCertified());
  ASSERT_EQ(mapper->RenderToImage(cam, volume, 80, 80, later), 1);
  EXPECT_EQ(mapper->GetLastSortMethod(), tvProjectedTetrahedraMapper::POWER_SORT);
  EXPECT_STREQ(mapper->GetLastSortMethodName(), "power");
  EXPECT_TRUE(sort->GetLastOrderIsExact());
  EXPECT_EQ(mapper->GetLastNumberOfOrderViolations(), 0);

  auto* a = vtkFloatArray::SafeDownCast(first->GetPointData()->GetArray("RGBA"));
  auto* b = vtkFloatArray::SafeDownCast(later->GetPointData()->GetArray("RGBA"));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->GetNumberOfValues(), b->GetNumberOfValues());
  double maxDiff = 0, maxAlpha = 0;
  for (vtkIdType k = 0; k < a->GetNumberOfValues(); ++k)
  {
    maxDiff = std::max(maxDiff, std::abs(double(a->GetValue(k)) - b->GetValue(k)));
    if (k % 4 == 3)
      maxAlpha = std::max(maxAlpha, double(a->GetValue(k)));
  }
  EXPECT_GT(maxAlpha, 0.1); // something was drawn
  EXPECT_LT(maxDiff, 1e-5);

  // The spheres were kept on the input: another mapper power sorts its first
  // frame from them without lifting.
  vtkDataArray* spheres = g->GetCellData()->GetArray("PowerSphere");
  ASSERT_NE(spheres, nullptr);
  EXPECT_EQ(spheres->GetNumberOfTuples(), g->GetNumberOfCells());
  vtkNew<tvProjectedTetrahedraMapper> next;
  next->SetInputData(g);
  vtkNew<vtkVolume> volume2;
  volume2->SetMapper(next);
  volume2->SetProperty(property);
  vtkNew<vtkImageData> again;
  ASSERT_EQ(next->RenderToImage(cam, volume2, 80, 80, again), 1);
  EXPECT_EQ(next->GetLastSortMethod(), tvProjectedTetrahedraMapper::POWER_SORT);
  EXPECT_TRUE(tvPowerDiagramSort::SafeDownCast(next->GetVisibilitySort())->GetUsedStoredSpheres());
}

// A background lifting is stopped and joined when the input changes and when
// the sort goes away (no thread outlives it); the new input gets its own.
TEST(VisibilitySort, BackgroundLiftingStopsWithItsInput)
{
  auto big = kuhnGrid(18);
  auto small = kuhnGrid(3);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(-20, -30, -40);
  cam->SetFocalPoint(9, 9, 9);
  {
    vtkNew<tvPowerDiagramSort> sort;
    sort->BackgroundLiftingOn();
    sort->SetCamera(cam);
    sort->SetInput(big);
    sort->InitTraversal();
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::MPVO);
    EXPECT_EQ(sort->GetOrderSize(), big->GetNumberOfCells());
    sort->SetInput(small); // stops the big one
    sort->InitTraversal();
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::MPVO);
    EXPECT_EQ(sort->GetOrderSize(), small->GetNumberOfCells());
    ASSERT_TRUE(sort->WaitForLifting());
    sort->InitTraversal();
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::POWER);
    EXPECT_EQ(sort->GetOrderSize(), small->GetNumberOfCells());
    EXPECT_EQ(big->GetCellData()->GetArray("PowerSphere"), nullptr); // the stopped one stored nothing
    sort->SetInput(big);
    sort->InitTraversal(); // a new lifting starts, and the sort is deleted while it runs
  }
  SUCCEED();
}

TEST(VisibilitySort, RejectsNonTetrahedra)
{
  auto g = kuhnGrid(2);
  // Replace the cells by one hexahedron.
  vtkNew<vtkUnstructuredGrid> h;
  h->SetPoints(g->GetPoints());
  const vtkIdType hex[8] = { 0, 1, 4, 3, 9, 10, 13, 12 };
  h->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  vtkNew<tvPowerDiagramSort> sort;
  vtkNew<vtkCamera> cam;
  sort->SetInput(h);
  sort->SetCamera(cam);
  vtkNew<tvtest::Messages> messages;
  sort->AddObserver(vtkCommand::ErrorEvent, messages);
  sort->InitTraversal();
  EXPECT_TRUE(messages->errorContains("tetrahedra only")) << messages->all();
  // Still returns every cell (unsorted) rather than nothing.
  vtkIdTypeArray* a = sort->GetNextCells();
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetNumberOfValues(), 1);
}

namespace
{
struct RealResult
{
  Counts power, mpvo, centroid;
  Id cycles = 0;
  double powerMs = 0, mpvoMs = 0, centroidMs = 0;
};

/// Sorts `g` from `views` cameras with each method and counts violations.
RealResult compareMethods(vtkUnstructuredGrid* g, tvPowerDiagramSort* power, int views, unsigned seed)
{
  KernelMesh m(g);
  RealResult r;
  vtkNew<tvPowerDiagramSort> mpvo;
  mpvo->SetMethodToMPVO();
  vtkNew<vtkCellCenterDepthSort> centroid;
  vtkNew<vtkTimerLog> t;
  for (auto& cam : cameras(g, views, seed))
  {
    auto add = [](Counts& a, const Counts& b) {
      a.faces += b.faces;
      a.violations += b.violations;
    };
    t->StartTimer();
    std::vector<Id> o = traverse(power, g, cam);
    t->StopTimer();
    r.powerMs += 1e3 * t->GetElapsedTime() / views;
    add(r.power, check(m, cam, o));
    t->StartTimer();
    o = traverse(mpvo, g, cam);
    t->StopTimer();
    r.mpvoMs += 1e3 * t->GetElapsedTime() / views;
    add(r.mpvo, check(m, cam, o));
    r.cycles += mpvo->GetCyclesBroken();
    t->StartTimer();
    o = traverse(centroid, g, cam);
    t->StopTimer();
    r.centroidMs += 1e3 * t->GetElapsedTime() / views;
    add(r.centroid, check(m, cam, o));
  }
  return r;
}

void report(const char* name, vtkUnstructuredGrid* g, tvPowerDiagramSort* s, const RealResult& r)
{
  std::printf("%s (%lld tets): lifting %s in %.1f s (%s); violations: power %lld (%.3f%%), MPVO %lld (%lld cycles), "
              "vtkCellCenterDepthSort %lld (%.1f%%) of %lld face checks\n",
    name, static_cast<long long>(g->GetNumberOfCells()),
    s->GetProjectivity() == 1 ? "projective" : s->GetProjectivity() == 2 ? "not projective" : "undecided",
    s->GetLiftingSeconds(), s->GetLiftingMessage(), static_cast<long long>(r.power.violations), 100 * r.power.fraction(),
    static_cast<long long>(r.mpvo.violations), static_cast<long long>(r.cycles),
    static_cast<long long>(r.centroid.violations), 100 * r.centroid.fraction(), static_cast<long long>(r.centroid.faces));
}
} // namespace

TEST(VisibilitySortRealData, BuckyBallKuhnSplit)
{
  const std::string f = TV_REQUIRE_DATA("Bucky.raw");
  auto g = tvtest::tetMesh(f, 6);
  ASSERT_TRUE(g);
  ASSERT_GT(g->GetNumberOfCells(), 100000);
  vtkNew<tvPowerDiagramSort> sort;
  const RealResult r = compareMethods(g, sort, 5, 11);
  report("BuckyBall 32^3, 6 tets/hex", g, sort, r);
  EXPECT_EQ(sort->GetProjectivity(), 1);
  EXPECT_TRUE(sort->GetCertified());
  EXPECT_EQ(r.power.violations, 0);
  EXPECT_EQ(r.mpvo.violations, 0); // convex and projective: acyclic
  EXPECT_EQ(r.cycles, 0);
  EXPECT_GT(r.centroid.violations, 0);
}

/// Seconds the real-data tests give the lifting: TETVIZ_TEST_LIFT_SECONDS
/// (0 = no limit), default 60. Blunt Fin lifts from the smooth-basis start in
/// a few seconds (the grid index that tvTetrahedralize records); without it
/// (the paraboloid start) it did not finish in 15 minutes.
double liftSeconds()
{
  const char* e = std::getenv("TETVIZ_TEST_LIFT_SECONDS");
  return e ? std::atof(e) : 60.0;
}

/// The CFD meshes: whatever the lifting decides in the time given, the order
/// used must be exact when it claims to be: the power sort when the mesh was
/// proved projective, else MPVO, whose order has no violation unless it
/// broke a cycle (a projective mesh has none).
void checkCFD(const char* name, vtkUnstructuredGrid* g, unsigned seed)
{
  vtkNew<tvPowerDiagramSort> sort;
  sort->SetTimeLimit(liftSeconds());
  const RealResult r = compareMethods(g, sort, 5, seed);
  report(name, g, sort, r);
  EXPECT_NE(sort->GetProjectivity(), 2) << sort->GetLiftingMessage(); // never disproved
  if (sort->GetProjectivity() == 1)
  {
    EXPECT_TRUE(sort->GetCertified());
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::POWER);
    EXPECT_EQ(r.power.violations, 0);
  }
  else
  {
    EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::MPVO); // AUTO fell back
  }
  if (r.cycles == 0)
    EXPECT_EQ(r.mpvo.violations, 0);
  EXPECT_GT(r.centroid.fraction(), 0.05);
}

/// Blunt Fin (the thesis's mesh): tvTetrahedralize records the grid index,
/// the lifting starts from the smooth basis of the grid (LiftingBasis.h) and
/// is certified exactly; the power sort then has no face violation where
/// vtkCellCenterDepthSort misorders a third of the face checks.
void checkBluntFin(int tetsPerHex, Id tets, unsigned seed)
{
  const std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  auto g = tvtest::tetMesh(f, tetsPerHex);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->GetNumberOfCells(), tets);
  ASSERT_NE(g->GetPointData()->GetArray(tvTetrahedralize::GridIndexArrayName()), nullptr);
  vtkNew<tvPowerDiagramSort> sort;
  sort->SetTimeLimit(liftSeconds());
  const RealResult r = compareMethods(g, sort, 5, seed);
  const std::string name = "Blunt Fin, " + std::to_string(tetsPerHex) + " tets/hex";
  report(name.c_str(), g, sort, r);
  EXPECT_EQ(sort->GetProjectivity(), 1) << sort->GetLiftingMessage();
  EXPECT_TRUE(sort->GetCertified()) << sort->GetLiftingMessage();
  EXPECT_NE(std::string(sort->GetLiftingMessage()).find("smooth-basis"), std::string::npos)
    << sort->GetLiftingMessage();
  EXPECT_EQ(sort->GetLastMethod(), tvPowerDiagramSort::POWER);
  EXPECT_GT(r.power.faces, 0);
  EXPECT_EQ(r.power.violations, 0);
  EXPECT_EQ(r.cycles, 0); // projective: acyclic
  EXPECT_EQ(r.mpvo.violations, 0);
  EXPECT_GT(r.centroid.fraction(), 0.05);

  // tvPowerLifting (the stored lifting) takes the same start.
  vtkNew<tvPowerLifting> lift;
  lift->SetInputData(g);
  lift->SetTimeLimit(liftSeconds());
  lift->Update();
  EXPECT_EQ(lift->GetProjectivity(), 1) << lift->GetMessage();
  EXPECT_TRUE(lift->GetCertified());
  EXPECT_NE(std::string(lift->GetMessage()).find("smooth-basis"), std::string::npos) << lift->GetMessage();
}

TEST(VisibilitySortRealData, BluntFinSixTetsPerHex) { checkBluntFin(6, 224874, 12); }

TEST(VisibilitySortRealData, BluntFinFiveTetsPerHex) { checkBluntFin(5, 187395, 14); }

TEST(VisibilitySortRealData, PostSixTetsPerHex)
{
  const std::string f = TV_REQUIRE_DATA("postxyz.bin");
  auto g = tvtest::tetMesh(f, 6, 153);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->GetNumberOfCells(), 616050);
  checkCFD("Post, 6 tets/hex", g, 13);
}
