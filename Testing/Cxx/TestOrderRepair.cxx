// tvProjectedTetrahedraMapper's order repair (the per-pixel k-buffer) with
// OptimisticOrderRepair: tiles drawn first without the k-buffer, again with
// it where a pixel's segments arrive out of depth order. On a graded mesh
// sorted by cell centres (vtkCellCenterDepthSort, whose order is wrong along
// some rays there) the image is the same bytes with the switch on and off,
// some tiles are drawn again (on) and none (off), and the repaired image
// differs from the one composited in the sort's order (OrderRepair 0), so the
// repair had something to do.
#include "tvProjectedTetrahedraMapper.h"
#include "tvTestMeshes.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace
{
/// The analytic dataset on a 12^3 grid (6 tets per cube), its points graded
/// (x -> x^3, y -> y^2: cells from tiny to large).
vtkSmartPointer<vtkUnstructuredGrid> gradedMesh()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tvtest::analyticGrid(12);
  vtkPoints* p = g->GetPoints();
  for (vtkIdType v = 0; v < p->GetNumberOfPoints(); ++v)
  {
    double x[3];
    p->GetPoint(v, x);
    p->SetPoint(v, x[0] * x[0] * x[0], x[1] * x[1], x[2]);
  }
  return g;
}

std::vector<float> bytesOf(vtkImageData* img)
{
  auto* f = vtkFloatArray::SafeDownCast(img->GetPointData()->GetArray("RGBA"));
  return f ? std::vector<float>(f->GetPointer(0), f->GetPointer(0) + f->GetNumberOfValues()) : std::vector<float>();
}
} // namespace

TEST(OrderRepair, OptimisticTilesGiveTheKBufferBytes)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = gradedMesh();
  double range[2];
  g->GetPointData()->GetScalars()->GetRange(range);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(range[0], 0.1, 0.3, 0.9);
  c->AddRGBPoint(range[1], 0.9, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(range[0], 0.2);
  o->AddPoint(0.5 * (range[0] + range[1]), 0.9);
  o->AddPoint(range[1], 0.4);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(c);
  prop->SetScalarOpacity(o);
  prop->SetScalarOpacityUnitDistance(0.3);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(1.9, 1.4, 2.3);
  cam->SetFocalPoint(0.5, 0.5, 0.5);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(30);
  vtkNew<tvProjectedTetrahedraMapper> m;
  vtkNew<vtkCellCenterDepthSort> sort;
  m->SetVisibilitySort(sort);
  m->ReuseProjectionOff();
  m->SetInputData(g);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(prop);
  EXPECT_EQ(m->GetOptimisticOrderRepair(), 1);
  EXPECT_EQ(m->GetOrderRepair(), 4);
  vtkNew<vtkImageData> a, b, none;
  ASSERT_EQ(m->RenderToImage(cam, vol, 200, 160, a), 1);
  const vtkIdType redrawn = m->GetLastNumberOfOrderRepairTiles();
  m->OptimisticOrderRepairOff();
  ASSERT_EQ(m->RenderToImage(cam, vol, 200, 160, b), 1);
  EXPECT_EQ(m->GetLastNumberOfOrderRepairTiles(), 0);
  m->SetOrderRepair(0);
  ASSERT_EQ(m->RenderToImage(cam, vol, 200, 160, none), 1);
  const vtkIdType violationsUnrepaired = m->GetLastNumberOfOrderViolations();
  const std::vector<float> fa = bytesOf(a), fb = bytesOf(b), fn = bytesOf(none);
  ASSERT_FALSE(fa.empty());
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_EQ(std::memcmp(fa.data(), fb.data(), sizeof(float) * fa.size()), 0);
  // The centre order is wrong along some rays of this mesh: composited in it
  // (no repair) the image differs, and the optimistic frame drew tiles again.
  EXPECT_GT(violationsUnrepaired, 0);
  ASSERT_EQ(fn.size(), fa.size());
  EXPECT_NE(std::memcmp(fa.data(), fn.data(), sizeof(float) * fa.size()), 0);
  EXPECT_GT(redrawn, 0);
  EXPECT_LT(redrawn, 7 * 5); // 200x160 in tiles of 32: not every tile
}
