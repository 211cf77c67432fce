// tvTetGenMesh end to end: VTK sources (cube, parametric torus) meshed by
// TetGen through the filter, checked for positive tets and exact volume;
// scalar interpolation from a vtkImageData source against the linear field;
// open and self-intersecting surfaces give an ErrorEvent, no crash.
#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvTetGenMesh.h"

#include "tetviz/mesh/Geometry.h"

#include <vtkAppendPolyData.h>
#include <vtkCellArray.h>
#include <vtkCellTypes.h>
#include <vtkCleanPolyData.h>
#include <vtkCommand.h>
#include <vtkCubeSource.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkParametricFunctionSource.h>
#include <vtkParametricTorus.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTriangleFilter.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using MessageObserver = tvtest::Messages;

tetviz::Vec3 pointOf(vtkPoints* p, vtkIdType i)
{
  double x[3];
  p->GetPoint(i, x);
  return { x[0], x[1], x[2] };
}

/// Every cell a VTK_TETRA, every tet positive (exact); returns the volume.
double checkTetsAndVolume(vtkUnstructuredGrid* grid)
{
  EXPECT_GT(grid->GetNumberOfCells(), 0);
  double volume = 0.0;
  vtkIdType nonPositive = 0, nonTet = 0;
  vtkPoints* pts = grid->GetPoints();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      ++nonTet;
      continue;
    }
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, npts, ids);
    const auto a = pointOf(pts, ids[0]), b = pointOf(pts, ids[1]), d = pointOf(pts, ids[2]),
               e = pointOf(pts, ids[3]);
    if (tetviz::orientationExact(a, b, d, e) <= 0)
      ++nonPositive;
    volume += tetviz::signedVolume(a, b, d, e);
  }
  EXPECT_EQ(nonTet, 0);
  EXPECT_EQ(nonPositive, 0);
  return volume;
}

/// Enclosed volume of a closed triangulated surface (divergence theorem);
/// the sign follows the triangles' orientation.
double enclosedVolume(vtkPolyData* surface)
{
  double v = 0.0;
  vtkCellArray* polys = surface->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
  {
    EXPECT_EQ(npts, 3);
    const auto a = pointOf(surface->GetPoints(), ids[0]), b = pointOf(surface->GetPoints(), ids[1]),
               c = pointOf(surface->GetPoints(), ids[2]);
    v += tetviz::dot(a, tetviz::cross(b, c)) / 6.0;
  }
  return v;
}

vtkSmartPointer<vtkPolyData> torusSurface(int uRes, int vRes)
{
  vtkNew<vtkParametricTorus> torus;
  torus->SetRingRadius(1.0);
  torus->SetCrossSectionRadius(0.4);
  vtkNew<vtkParametricFunctionSource> src;
  src->SetParametricFunction(torus);
  src->SetUResolution(uRes);
  src->SetVResolution(vRes);
  src->GenerateTextureCoordinatesOff();
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(src->GetOutputPort());
  // The source repeats the seam points (u = 0 and 2 pi) up to rounding:
  // merge them with a small absolute tolerance.
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(tri->GetOutputPort());
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(1e-9);
  clean->Update();
  vtkSmartPointer<vtkPolyData> out = clean->GetOutput();
  return out;
}
} // namespace

TEST(TetGenMesh, CubeSource)
{
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(2.0);
  cube->SetYLength(1.0);
  cube->SetZLength(0.5);
  cube->SetCenter(0.3, -0.2, 0.1);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(cube->GetOutputPort());
  vtkNew<tvTetGenMesh> mesh;
  mesh->SetInputConnection(tri->GetOutputPort());
  mesh->SetRadiusEdgeRatio(1.5);
  mesh->SetMaxVolume(0.002);
  vtkNew<MessageObserver> obs;
  obs->observe(mesh);
  mesh->Update();
  EXPECT_TRUE(obs->Errors.empty());
  vtkUnstructuredGrid* out = mesh->GetOutput();
  // The box's volume from its (float) corner coordinates.
  tri->Update();
  double b[6];
  tri->GetOutput()->GetBounds(b);
  const double boxVolume = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
  EXPECT_NEAR(boxVolume, 1.0, 1e-6);
  EXPECT_NEAR(checkTetsAndVolume(out), boxVolume, 1e-13);
  EXPECT_GE(out->GetNumberOfCells(), 500); // every tet <= 0.002
  // The 24 points of vtkCubeSource merge into the 8 corners, which come first.
  auto* surfacePoints = vtkIdTypeArray::SafeDownCast(out->GetFieldData()->GetArray("tvSurfacePoints"));
  ASSERT_NE(surfacePoints, nullptr);
  EXPECT_EQ(surfacePoints->GetValue(0), 8);
  for (vtkIdType i = 0; i < 8; ++i)
  {
    const auto p = pointOf(out->GetPoints(), i);
    EXPECT_NEAR(std::abs(p[0] - 0.3), 1.0, 1e-7);
    EXPECT_NEAR(std::abs(p[1] + 0.2), 0.5, 1e-7);
    EXPECT_NEAR(std::abs(p[2] - 0.1), 0.25, 1e-7);
  }
  auto* switches = vtkStringArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("tvTetGenSwitches"));
  ASSERT_NE(switches, nullptr);
  EXPECT_EQ(switches->GetValue(0), "p179.999999zJQq1.5a0.002");

  // Quads straight from vtkCubeSource are triangulated by the filter itself.
  vtkNew<tvTetGenMesh> direct;
  direct->SetInputConnection(cube->GetOutputPort());
  direct->Update();
  EXPECT_NEAR(checkTetsAndVolume(direct->GetOutput()), boxVolume, 1e-13);
}

TEST(TetGenMesh, ParametricTorus)
{
  vtkSmartPointer<vtkPolyData> surface = torusSurface(40, 16);
  const double pi = std::acos(-1.0);
  const double smooth = 2 * pi * pi * 1.0 * 0.4 * 0.4;
  const double poly = std::abs(enclosedVolume(surface));
  EXPECT_NEAR(poly, smooth, 0.05 * smooth); // the polyhedron is inscribed

  vtkNew<tvTetGenMesh> mesh;
  mesh->SetInputData(surface);
  mesh->SetRadiusEdgeRatio(1.4);
  mesh->SetMaxVolume(0.001);
  vtkNew<MessageObserver> obs;
  obs->observe(mesh);
  mesh->Update();
  EXPECT_TRUE(obs->Errors.empty()) << (obs->Errors.empty() ? "" : obs->Errors[0]);
  vtkUnstructuredGrid* out = mesh->GetOutput();
  // The grid quads of a surface of revolution are planar trapezoids; with
  // float coordinates their two triangles are coplanar up to rounding, and
  // TetGen may re-triangulate such a pair (facet angle tolerance 179.999999
  // degrees): the volume moves at the rounding level only.
  EXPECT_NEAR(checkTetsAndVolume(out), poly, 1e-10 * poly);
  ASSERT_GT(out->GetNumberOfPoints(), surface->GetNumberOfPoints());
  // The surface points come first, unchanged.
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    const auto a = pointOf(surface->GetPoints(), i), b = pointOf(out->GetPoints(), i);
    ASSERT_EQ(a, b) << "point " << i;
  }

  // The raw source output (seam points not merged) is open for an exact
  // merge, and closed with the filter's MergeTolerance.
  vtkNew<vtkParametricTorus> torus;
  torus->SetRingRadius(1.0);
  torus->SetCrossSectionRadius(0.4);
  vtkNew<vtkParametricFunctionSource> raw;
  raw->SetParametricFunction(torus);
  raw->SetUResolution(40);
  raw->SetVResolution(16);
  vtkNew<tvTetGenMesh> rawMesh;
  rawMesh->SetInputConnection(raw->GetOutputPort());
  vtkNew<MessageObserver> rawObs;
  rawObs->observe(rawMesh);
  rawMesh->Update();
  EXPECT_TRUE(rawObs->hasError("surface is not closed"));
  EXPECT_EQ(rawMesh->GetOutput()->GetNumberOfCells(), 0);
  rawObs->Errors.clear();
  rawMesh->SetMergeTolerance(1e-9);
  rawMesh->Update();
  EXPECT_TRUE(rawObs->Errors.empty()) << (rawObs->Errors.empty() ? "" : rawObs->Errors[0]);
  EXPECT_NEAR(checkTetsAndVolume(rawMesh->GetOutput()), poly, 1e-10 * poly);
}

TEST(TetGenMesh, InterpolatesSourceScalars)
{
  vtkSmartPointer<vtkPolyData> surface = torusSurface(32, 12);
  // A grid covering the torus ([-1.4,1.4]^2 x [-0.4,0.4]) with f = x + 2y + 3z:
  // trilinear interpolation of a linear function is exact.
  vtkNew<vtkImageData> image;
  image->SetOrigin(-1.5, -1.5, -0.5);
  image->SetSpacing(0.1, 0.1, 0.1);
  image->SetDimensions(31, 31, 11);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    f->SetValue(i, x[0] + 2 * x[1] + 3 * x[2]);
  }
  image->GetPointData()->SetScalars(f);

  vtkNew<tvTetGenMesh> mesh;
  mesh->SetInputData(surface);
  mesh->SetSourceData(image);
  mesh->SetMaxVolume(0.002);
  vtkNew<MessageObserver> obs;
  obs->observe(mesh);
  mesh->Update();
  EXPECT_TRUE(obs->Errors.empty());
  EXPECT_TRUE(obs->Warnings.empty());
  vtkUnstructuredGrid* out = mesh->GetOutput();
  checkTetsAndVolume(out);
  vtkDataArray* g = out->GetPointData()->GetArray("f");
  vtkDataArray* mask = out->GetPointData()->GetArray("vtkValidPointMask");
  ASSERT_NE(g, nullptr);
  ASSERT_NE(mask, nullptr);
  ASSERT_EQ(g->GetNumberOfTuples(), out->GetNumberOfPoints());
  double maxErr = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto p = pointOf(out->GetPoints(), i);
    maxErr = std::max(maxErr, std::abs(g->GetComponent(i, 0) - (p[0] + 2 * p[1] + 3 * p[2])));
    EXPECT_EQ(mask->GetComponent(i, 0), 1.0);
  }
  EXPECT_LT(maxErr, 1e-6);

  // A source covering only x <= 0: the points beyond are flagged invalid.
  vtkNew<vtkImageData> half;
  half->SetOrigin(-1.5, -1.5, -0.5);
  half->SetSpacing(0.1, 0.1, 0.1);
  half->SetDimensions(16, 31, 11);
  vtkNew<vtkDoubleArray> h;
  h->SetName("f");
  h->SetNumberOfTuples(half->GetNumberOfPoints());
  for (vtkIdType i = 0; i < half->GetNumberOfPoints(); ++i)
  {
    double x[3];
    half->GetPoint(i, x);
    h->SetValue(i, x[0] + 2 * x[1] + 3 * x[2]);
  }
  half->GetPointData()->SetScalars(h);
  mesh->SetSourceData(half);
  mesh->Update();
  out = mesh->GetOutput();
  g = out->GetPointData()->GetArray("f");
  mask = out->GetPointData()->GetArray("vtkValidPointMask");
  ASSERT_NE(g, nullptr);
  ASSERT_NE(mask, nullptr);
  vtkIdType inside = 0, outside = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto p = pointOf(out->GetPoints(), i);
    if (p[0] < -1e-3)
    {
      EXPECT_EQ(mask->GetComponent(i, 0), 1.0);
      EXPECT_NEAR(g->GetComponent(i, 0), p[0] + 2 * p[1] + 3 * p[2], 1e-6);
      ++inside;
    }
    else if (p[0] > 1e-3)
    {
      EXPECT_EQ(mask->GetComponent(i, 0), 0.0);
      ++outside;
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  ASSERT_EQ(obs->Warnings.size(), 1u);
  EXPECT_NE(obs->Warnings[0].find("outside the source"), std::string::npos) << obs->Warnings[0];
}

TEST(TetGenMesh, OpenSurfaceIsAnError)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(10);
  sphere->Update();
  // Drop three triangles: a hole.
  vtkNew<vtkPolyData> holed;
  holed->SetPoints(sphere->GetOutput()->GetPoints());
  vtkNew<vtkCellArray> polys;
  vtkCellArray* in = sphere->GetOutput()->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  vtkIdType c = 0;
  for (in->InitTraversal(); in->GetNextCell(npts, ids); ++c)
    if (c < 40 || c > 42)
      polys->InsertNextCell(npts, ids);
  holed->SetPolys(polys);

  vtkNew<tvTetGenMesh> mesh;
  mesh->SetInputData(holed);
  vtkNew<MessageObserver> obs;
  obs->observe(mesh);
  mesh->Update();
  EXPECT_TRUE(obs->hasError("surface is not closed")) << (obs->Errors.empty() ? "no error" : obs->Errors[0]);
  EXPECT_EQ(mesh->GetOutput()->GetNumberOfCells(), 0);

  // The same filter recovers with the closed sphere.
  mesh->SetInputConnection(sphere->GetOutputPort());
  obs->Errors.clear();
  mesh->Update();
  EXPECT_TRUE(obs->Errors.empty());
  EXPECT_GT(mesh->GetOutput()->GetNumberOfCells(), 0);
  EXPECT_NEAR(checkTetsAndVolume(mesh->GetOutput()), std::abs(enclosedVolume(sphere->GetOutput())), 1e-12);
}

TEST(TetGenMesh, SelfIntersectingSurfaceIsAnError)
{
  vtkNew<vtkCubeSource> a;
  vtkNew<vtkCubeSource> b;
  b->SetCenter(0.5, 0.4, 0.3);
  vtkNew<vtkAppendPolyData> both;
  both->AddInputConnection(a->GetOutputPort());
  both->AddInputConnection(b->GetOutputPort());
  vtkNew<tvTetGenMesh> mesh;
  mesh->SetInputConnection(both->GetOutputPort());
  vtkNew<MessageObserver> obs;
  obs->observe(mesh);
  mesh->Update();
  EXPECT_TRUE(obs->hasError("self-intersects")) << (obs->Errors.empty() ? "no error" : obs->Errors[0]);
  EXPECT_EQ(mesh->GetOutput()->GetNumberOfCells(), 0);

  // No polygons at all.
  vtkNew<vtkPolyData> empty;
  mesh->SetInputData(empty);
  obs->Errors.clear();
  mesh->Update();
  EXPECT_TRUE(obs->hasError("no polygons"));
}
