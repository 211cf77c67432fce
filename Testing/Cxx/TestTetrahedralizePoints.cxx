// tvTetrahedralize on point clouds: Delaunay tetrahedralization (locally
// Delaunay, hull volume against vtkDelaunay3D), vertex-only grids, too few
// points, empty input.
#include "tvTestTetrahedralize.h"

#include "../../Filters/Mesh/tvKernelBridgeInternal.h"

#include "tetviz/mesh/Delaunay.h"

#include <vtkDelaunay3D.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>

using namespace tvtest::tetra;

// ------------------------------------------------------------------ point clouds

TEST(Tetrahedralize, PointCloudDelaunay)
{
  std::mt19937 gen(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int i = 0; i < 300; ++i)
    pts->InsertNextPoint(u(gen), u(gen), 0.5 * u(gen));
  cloud->SetPoints(pts);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int i = 0; i < 300; ++i)
    f->InsertNextValue(i);
  cloud->GetPointData()->SetScalars(f);

  auto r = tetrahedralize(cloud);
  ASSERT_TRUE(r.messages->Errors.empty());
  vtkUnstructuredGrid* out = r.output;
  EXPECT_EQ(method(out), "delaunay");
  EXPECT_EQ(out->GetPoints(), cloud->GetPoints());
  EXPECT_EQ(out->GetPointData()->GetScalars(), cloud->GetPointData()->GetScalars());
  EXPECT_EQ(fieldInt(out, tvTetrahedralize::DuplicatePointsArrayName()), 0);
  ASSERT_GT(out->GetNumberOfCells(), 0);
  const auto tets = tetsOf(out);
  double vol = 0.0;
  for (const auto& t : tets)
  {
    const double v = signedVolume(out->GetPoints(), t);
    EXPECT_GT(v, 0.0);
    vol += v;
  }
  EXPECT_EQ(faceStats(tets).overShared, 0);
  tvKernelBridge::MeshBridge b;
  tvKernelBridge::makeMeshView(out, nullptr, 0, b);
  EXPECT_EQ(tetviz::countLocalDelaunayViolations(b.view), 0);
  vtkIdTypeArray* src = sourceCells(out);
  ASSERT_NE(src, nullptr);
  EXPECT_EQ(src->GetValue(0), -1);

  // The union of the tets is the convex hull: every boundary face (oriented
  // outward from its tet) has every point on its inner side or on it (exact).
  std::map<Tri, std::pair<int, std::array<Id, 3>>> faces; // sorted -> (count, outward order)
  for (const auto& t : tets)
    for (const auto& lf : tetviz::kTetFace)
    {
      std::array<Id, 3> o = { t[lf[0]], t[lf[1]], t[lf[2]] };
      Tri key = o;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      ++e.first;
      e.second = o;
    }
  Id hullFaces = 0, outside = 0;
  for (const auto& kv : faces)
  {
    if (kv.second.first != 1)
      continue;
    ++hullFaces;
    const auto& o = kv.second.second;
    for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
    {
      // (a,b,c) has the outward right-hand normal: a point beyond the face
      // gives orientation(a,b,c,p) > 0.
      if (tetviz::orientationExact(point(pts, o[0]), point(pts, o[1]), point(pts, o[2]), point(pts, p)) > 0)
        ++outside;
    }
  }
  EXPECT_GT(hullFaces, 0);
  EXPECT_EQ(outside, 0) << "points beyond a boundary face: the union is not convex";

  // VTK's Delaunay covers at most the hull.
  vtkNew<vtkDelaunay3D> vtkDel;
  vtkDel->SetInputData(cloud);
  vtkDel->Update();
  double vtkVol = 0.0;
  for (const auto& t : tetsOf(vtkDel->GetOutput()))
    vtkVol += std::abs(signedVolume(vtkDel->GetOutput()->GetPoints(), t));
  std::cout << "  Delaunay: " << tets.size() << " tets, hull volume " << vol << " (vtkDelaunay3D: "
            << vtkDel->GetOutput()->GetNumberOfCells() << " tets, " << vtkVol << ")\n";
  EXPECT_LE(vtkVol, vol * (1 + 1e-12));
}

TEST(Tetrahedralize, VerticesOnlyGridIsAPointCloud)
{
  vtkNew<vtkUnstructuredGrid> ug;
  vtkNew<vtkPoints> pts;
  const double p[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 }, { 1, 0, 0 } };
  for (const auto& x : p)
    pts->InsertNextPoint(x);
  ug->SetPoints(pts);
  for (vtkIdType i = 0; i < 6; ++i)
    ug->InsertNextCell(VTK_VERTEX, 1, &i);
  auto r = tetrahedralize(ug);
  ASSERT_TRUE(r.messages->Errors.empty());
  EXPECT_EQ(method(r.output), "delaunay");
  EXPECT_EQ(fieldInt(r.output, tvTetrahedralize::DuplicatePointsArrayName()), 1);
  double vol = 0.0;
  for (const auto& t : tetsOf(r.output))
    vol += signedVolume(r.output->GetPoints(), t);
  // hull of the unit corner tet plus (1,1,1): 1/6 + the tet (1,0,0),(0,1,0),(0,0,1),(1,1,1) = 1/6 + 1/3
  EXPECT_NEAR(vol, 0.5, 1e-12);
}

TEST(Tetrahedralize, TooFewPointsIsAnError)
{
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  cloud->SetPoints(pts);
  auto r = tetrahedralize(cloud);
  EXPECT_FALSE(r.messages->Errors.empty());
  EXPECT_EQ(r.output->GetNumberOfCells(), 0);
}

TEST(Tetrahedralize, EmptyInputGivesEmptyOutput)
{
  vtkNew<vtkUnstructuredGrid> ug;
  auto r = tetrahedralize(ug);
  EXPECT_TRUE(r.messages->Errors.empty());
  EXPECT_EQ(r.output->GetNumberOfCells(), 0);
}
