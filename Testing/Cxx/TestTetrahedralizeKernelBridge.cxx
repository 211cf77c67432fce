// The kernel bridge (tvKernelBridgeInternal.h): zero-copy views of a tet
// grid, scalars of any type (component or magnitude), non-tet cells reported
// and skipped, tuples gathered from any array.
#include "tvTestTetrahedralize.h"

#include "../../Filters/Mesh/tvKernelBridgeInternal.h"

#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>

using namespace tvtest::tetra;

// ------------------------------------------------------------------ the kernel bridge

TEST(KernelBridge, ZeroCopyViewsOfATetGrid)
{
  tetviz::TetMesh mesh;
  mesh.addPoint(0, 0, 0);
  mesh.addPoint(1, 0, 0);
  mesh.addPoint(0, 1, 0);
  mesh.addPoint(0, 0, 1);
  mesh.addPoint(1, 1, 1);
  mesh.addTet(0, 1, 2, 3);
  mesh.addTet(1, 2, 3, 4);
  mesh.scalars = { 0.5, 1.5, 2.5, 3.5, 4.5 };
  auto ug = tvKernelBridge::toUnstructuredGrid(mesh, "s");
  ASSERT_EQ(ug->GetNumberOfCells(), 2);
  EXPECT_EQ(ug->GetCellType(1), VTK_TETRA);
  EXPECT_STREQ(ug->GetPointData()->GetScalars()->GetName(), "s");

  tvKernelBridge::MeshBridge b;
  tvKernelBridge::makeMeshView(ug, ug->GetPointData()->GetScalars(), 0, b);
  EXPECT_TRUE(b.zeroCopyPoints);
  EXPECT_TRUE(b.zeroCopyTets);
  EXPECT_TRUE(b.zeroCopyScalars);
  EXPECT_TRUE(b.allTets());
  EXPECT_EQ(static_cast<const void*>(b.view.tets.data),
    static_cast<const void*>(ug->GetCells()->GetConnectivityArray64()->GetPointer(0)));
  EXPECT_EQ(b.view.points.data, ug->GetPoints()->GetVoidPointer(0));
  ASSERT_EQ(b.view.numberOfTets(), 2);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(b.view.tets.data[k], mesh.tets[k]);
  for (int i = 0; i < 5; ++i)
  {
    EXPECT_EQ(b.view.scalars[i], mesh.scalars[i]);
    EXPECT_EQ(b.view.point(i), (std::array<double, 3>{ mesh.points[3 * i], mesh.points[3 * i + 1], mesh.points[3 * i + 2] }));
  }
  // Moving the bridge keeps the view valid.
  tvKernelBridge::MeshBridge moved = std::move(b);
  EXPECT_EQ(moved.view.tets[1][3], 4);

  // 32-bit storage: copied, same values.
  ug->GetCells()->ConvertTo32BitStorage();
  tvKernelBridge::MeshBridge c;
  tvKernelBridge::makeMeshView(ug, nullptr, 0, c);
  EXPECT_FALSE(c.zeroCopyTets);
  EXPECT_FALSE(c.view.hasScalars());
  ASSERT_EQ(c.view.numberOfTets(), 2);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(c.view.tets.data[k], mesh.tets[k]);
}

TEST(KernelBridge, ScalarsOfAnyTypeComponentAndMagnitude)
{
  vtkNew<vtkIntArray> ints;
  ints->SetNumberOfComponents(3);
  ints->SetNumberOfTuples(4);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c)
      ints->SetTypedComponent(i, c, 10 * i + c);
  tetviz::ScalarView v;
  std::vector<double> buffer;
  EXPECT_TRUE(tvKernelBridge::viewScalars(ints, 2, v, buffer));
  EXPECT_EQ(v.type, tetviz::ValueType::Int32);
  EXPECT_EQ(v.stride, 3);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(v[i], 10 * i + 2);
  EXPECT_FALSE(tvKernelBridge::viewScalars(ints, -1, v, buffer)); // magnitude: converted
  for (int i = 0; i < 4; ++i)
  {
    const double a = 10 * i, b = a + 1, c = a + 2;
    EXPECT_DOUBLE_EQ(v[i], std::sqrt(a * a + b * b + c * c));
  }
  EXPECT_THROW(tvKernelBridge::viewScalars(ints, 3, v, buffer), tetviz::Error);

  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->InsertNextValue(200);
  bytes->InsertNextValue(7);
  EXPECT_TRUE(tvKernelBridge::viewScalars(bytes, 0, v, buffer));
  EXPECT_EQ(v.type, tetviz::ValueType::UInt8);
  EXPECT_EQ(v[0], 200.0);

  vtkNew<vtkIdTypeArray> ids;
  ids->InsertNextValue(-5);
  EXPECT_TRUE(tvKernelBridge::viewScalars(ids, 0, v, buffer));
  EXPECT_EQ(v.type, tetviz::ValueType::Int64);
  EXPECT_EQ(v[0], -5.0);
}

TEST(KernelBridge, NonTetCellsAreReportedAndSkipped)
{
  auto ug = mixedGrid(true);
  tvKernelBridge::MeshBridge b;
  tvKernelBridge::makeMeshView(ug, ug->GetPointData()->GetScalars(), 0, b);
  EXPECT_FALSE(b.zeroCopyTets);
  EXPECT_TRUE(b.zeroCopyPoints); // float points
  ASSERT_EQ(b.view.numberOfTets(), 2);
  // cells: hex 0, triangle 1, pyramid 2, wedge 3, tet 4, vertex 5, tet 6
  EXPECT_EQ(b.nonTetCells, (std::vector<vtkIdType>{ 0, 1, 2, 3, 5 }));
  EXPECT_EQ(b.cellOfTet(0), 4);
  EXPECT_EQ(b.cellOfTet(1), 6);
  EXPECT_EQ(b.view.tets[1][1], 8);
  const std::string d = tvKernelBridge::describeNonTetCells(ug, b.nonTetCells);
  EXPECT_NE(d.find("5 cell(s)"), std::string::npos) << d;

  // Scalars with the wrong number of tuples.
  vtkNew<vtkDoubleArray> wrong;
  wrong->SetNumberOfTuples(3);
  EXPECT_THROW(tvKernelBridge::makeMeshView(ug, wrong, 0, b), tetviz::Error);
}

TEST(KernelBridge, CopyTuplesGathersAnyArray)
{
  vtkNew<vtkDoubleArray> d;
  d->SetName("d");
  d->SetNumberOfComponents(2);
  for (int i = 0; i < 5; ++i)
    d->InsertNextTuple2(i, -i);
  vtkNew<vtkStringArray> s;
  s->SetName("s");
  for (const char* x : { "a", "b", "c", "d", "e" })
    s->InsertNextValue(x);
  const Id ids[4] = { 4, 0, 0, 2 };
  vtkSmartPointer<vtkAbstractArray> dHeld = tvKernelBridge::copyTuples(d, ids, 4);
  auto* dd = vtkDoubleArray::SafeDownCast(dHeld);
  ASSERT_NE(dd, nullptr);
  EXPECT_STREQ(dd->GetName(), "d");
  EXPECT_EQ(dd->GetNumberOfTuples(), 4);
  EXPECT_EQ(dd->GetComponent(0, 1), -4.0);
  EXPECT_EQ(dd->GetComponent(3, 0), 2.0);
  vtkSmartPointer<vtkAbstractArray> sHeld = tvKernelBridge::copyTuples(s, ids, 4);
  auto* ss = vtkStringArray::SafeDownCast(sHeld);
  ASSERT_NE(ss, nullptr);
  EXPECT_EQ(ss->GetValue(0), "e");
  EXPECT_EQ(ss->GetValue(3), "c");
}
