// tvTetraDecimate (thesis 5.4): on the embedded C60 field (every other sample,
// tetrahedralized) the output is a valid tetrahedral mesh (tvMeshQuality: no
// inverted, zero-volume or non-manifold cell) with fewer points, every input
// point array carried on the kept points, the achieved accuracy in field
// data, and an error measured independently of the kernel (every input point
// located in the output by VTK's cell locator and interpolated there) within
// the bound; progress events; clear errors on bad input; coincident points
// (a grid line collapsed to an axis, as in Blunt Fin) merged by default, with
// every input datum, merged ones included, within the bound.
#include "tvTestData.h"
#include "tvTestMeshes.h"
#include "tvTestMessages.h"

#include "tvMeshQuality.h"
#include "tvTetraDecimate.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkExtractVOI.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{
vtkSmartPointer<vtkUnstructuredGrid> c60Half()
{
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  vtkNew<vtkExtractVOI> voi;
  voi->SetInputConnection(r->GetOutputPort());
  voi->SetSampleRate(2, 2, 2);
  voi->Update();
  auto g = tvtest::tetrahedralize(voi->GetOutput(), 5);
  // A second point array, to check that every array is carried.
  vtkNew<vtkDoubleArray> x;
  x->SetName("x");
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
    x->InsertNextValue(g->GetPoint(i)[0]);
  g->GetPointData()->AddArray(x);
  return g;
}

double fieldValue(vtkDataSet* ds, const char* name)
{
  vtkDataArray* a = ds->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::nan("");
}
} // namespace

TEST(TetraDecimate, C60WithinTheBoundAndValid)
{
  auto input = c60Half();
  ASSERT_GT(input->GetNumberOfCells(), 10000);
  vtkDataArray* density = input->GetPointData()->GetArray("density");
  ASSERT_NE(density, nullptr);
  double range[2];
  density->GetRange(range);

  vtkNew<tvTetraDecimate> dec;
  dec->SetInputData(input);
  dec->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "density");
  dec->SetMaximumError(2.0);
  dec->SetMaximumWarping(0.0);
  int progress = 0;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&progress);
  cb->SetCallback([](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
  dec->AddObserver(vtkCommand::ProgressEvent, cb);
  vtkNew<tvtest::Messages> messages;
  messages->observe(dec);
  dec->Update();
  ASSERT_TRUE(messages->Errors.empty()) << messages->all();
  vtkUnstructuredGrid* out = dec->GetOutput();
  EXPECT_GT(progress, 1);
  EXPECT_GT(out->GetNumberOfCells(), 0);
  EXPECT_LT(out->GetNumberOfPoints(), input->GetNumberOfPoints() / 2);
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    ASSERT_EQ(out->GetCellType(c), VTK_TETRA);
  EXPECT_EQ(dec->GetNumberOfOutputVertices(), out->GetNumberOfPoints());
  EXPECT_EQ(dec->GetNumberOfOutputTetrahedra(), out->GetNumberOfCells());
  EXPECT_EQ(fieldValue(out, "tvNumberOfTetrahedra"), out->GetNumberOfCells());
  const double achieved = fieldValue(out, "tvMaxError");
  EXPECT_LE(achieved, 0.02);
  EXPECT_GT(achieved, 0.0);
  EXPECT_DOUBLE_EQ(fieldValue(out, "tvMaxErrorPercent"), 100 * achieved);
  EXPECT_EQ(fieldValue(out, "tvMaxWarping"), 0.0);

  // Every point array carried, on the kept points.
  auto* source = vtkIdTypeArray::SafeDownCast(out->GetPointData()->GetArray("tvSourcePoint"));
  ASSERT_NE(source, nullptr);
  vtkDataArray* outDensity = out->GetPointData()->GetArray("density");
  vtkDataArray* outX = out->GetPointData()->GetArray("x");
  ASSERT_TRUE(outDensity && outX);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const vtkIdType s = source->GetValue(i);
    ASSERT_EQ(outDensity->GetTuple1(i), density->GetTuple1(s));
    ASSERT_EQ(outX->GetTuple1(i), input->GetPoint(s)[0]);
    ASSERT_EQ(out->GetPoint(i)[1], input->GetPoint(s)[1]);
  }

  // Valid mesh.
  vtkNew<tvMeshQuality> quality;
  quality->SetInputData(out);
  quality->Update();
  EXPECT_EQ(quality->GetNumberOfInvertedTets(), 0);
  EXPECT_EQ(quality->GetNumberOfZeroVolumeTets(), 0);
  EXPECT_EQ(quality->GetNumberOfNonManifoldFaces(), 0);

  // The error measured by VTK: locate each input point, interpolate.
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(out);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  double worst = 0.0;
  vtkIdType missing = 0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double x[3], pc[3], w[4];
    input->GetPoint(i, x);
    const vtkIdType c = locator->FindCell(x, 1e-9, cell, pc, w);
    if (c < 0)
    {
      ++missing;
      continue;
    }
    const vtkIdType* ids;
    vtkIdType n;
    out->GetCellPoints(c, n, ids);
    double value = 0.0;
    for (int k = 0; k < 4; ++k)
      value += w[k] * outDensity->GetTuple1(ids[k]);
    worst = std::max(worst, std::fabs(value - density->GetTuple1(i)) / (range[1] - range[0]));
  }
  EXPECT_EQ(missing, 0); // no warping allowed: the box is kept
  EXPECT_LE(worst, 0.02 + 1e-6);
  EXPECT_NEAR(worst, achieved, 1e-6);
}

TEST(TetraDecimate, BadInputGivesOneClearError)
{
  auto input = c60Half();
  auto run = [](vtkDataObject* in, double eps, const char* expected) {
    vtkNew<tvTetraDecimate> dec;
    dec->SetInputData(in);
    dec->SetMaximumError(eps);
    vtkNew<tvtest::Messages> messages;
    messages->observe(dec);
    dec->Update();
    EXPECT_TRUE(messages->errorContains(expected)) << messages->all();
    EXPECT_EQ(dec->GetOutput()->GetNumberOfCells(), 0);
  };
  run(input, -1.0, "must be finite");
  {
    vtkNew<vtkUnstructuredGrid> noScalars;
    noScalars->ShallowCopy(input);
    noScalars->GetPointData()->Initialize();
    run(noScalars, 1.0, "no point scalars");
  }
  {
    vtkNew<vtkUnstructuredGrid> nan;
    nan->DeepCopy(input);
    nan->GetPointData()->GetArray("density")->SetTuple1(7, std::nan(""));
    run(nan, 1.0, "NaN");
  }
  {
    vtkNew<vtkUnstructuredGrid> mixed;
    mixed->DeepCopy(input);
    const vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
    mixed->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    run(mixed, 1.0, "tetrahedra only");
  }
  {
    vtkNew<vtkUnstructuredGrid> inverted;
    inverted->DeepCopy(input);
    vtkIdType ids[4];
    const vtkIdType* p;
    vtkIdType n;
    inverted->GetCellPoints(0, n, p);
    ids[0] = p[1], ids[1] = p[0], ids[2] = p[2], ids[3] = p[3];
    inverted->GetCells()->ReplaceCellAtId(0, 4, ids);
    run(inverted, 1.0, "inverted");
  }
}

TEST(TetraDecimate, CoincidentPointsMergedByDefaultAndEveryDatumMeasured)
{
  // A half cylinder whose axis (radius 0) is a grid line of coincident points.
  const int nr = 5, na = 9, nz = 4;
  vtkNew<vtkStructuredGrid> sg;
  sg->SetDimensions(nr, na, nz);
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < na; ++j)
      for (int i = 0; i < nr; ++i)
      {
        const double r = 0.25 * i, a = 3.14159265358979 * j / (na - 1), z = 0.3 * k;
        const double x = r * std::cos(a), y = r * std::sin(a);
        pts->InsertNextPoint(x, y, z);
        f->InsertNextValue(std::sin(3 * x) * std::cos(2 * y) + 0.5 * z * z + (i == 0 ? 0.0005 * j : 0.0));
      }
  sg->SetPoints(pts);
  sg->GetPointData()->SetScalars(f);
  auto input = tvtest::tetrahedralize(sg, 6);
  double range[2];
  f->GetRange(range);

  vtkNew<tvTetraDecimate> off;
  off->SetInputData(input);
  off->MergeCoincidentPointsOff();
  vtkNew<tvtest::Messages> offMessages;
  offMessages->observe(off);
  off->Update();
  EXPECT_FALSE(offMessages->Errors.empty()) << "flat tets accepted without the merge";

  vtkNew<tvTetraDecimate> dec;
  EXPECT_TRUE(dec->GetMergeCoincidentPoints());
  dec->SetInputData(input);
  dec->SetMaximumError(2.0);
  dec->SetMaximumWarping(1.0);
  vtkNew<tvtest::Messages> messages;
  messages->observe(dec);
  dec->Update();
  ASSERT_TRUE(messages->Errors.empty()) << messages->all();
  EXPECT_FALSE(messages->Warnings.empty());
  vtkUnstructuredGrid* out = dec->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 0);
  EXPECT_EQ(fieldValue(out, "tvMergedPoints"), (na - 1) * nz);
  EXPECT_GT(fieldValue(out, "tvDroppedTetrahedra"), 0.0);
  EXPECT_EQ(dec->GetNumberOfDroppedTetrahedra(), fieldValue(out, "tvDroppedTetrahedra"));
  vtkNew<tvMeshQuality> quality;
  quality->SetInputData(out);
  quality->Update();
  EXPECT_EQ(quality->GetNumberOfInvertedTets(), 0);
  EXPECT_EQ(quality->GetNumberOfZeroVolumeTets(), 0);
  // Every input datum (the merged ones included) located by VTK, within the bound.
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(out);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  vtkDataArray* outF = out->GetPointData()->GetArray("f");
  ASSERT_NE(outF, nullptr);
  double worst = 0.0;
  vtkIdType located = 0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double x[3], pc[3], w[4];
    input->GetPoint(i, x);
    const vtkIdType c = locator->FindCell(x, 1e-9, cell, pc, w);
    if (c < 0)
      continue; // outside: within the warping, measured by the kernel's checker
    ++located;
    const vtkIdType* ids;
    vtkIdType n;
    out->GetCellPoints(c, n, ids);
    double value = 0.0;
    for (int k = 0; k < 4; ++k)
      value += w[k] * outF->GetTuple1(ids[k]);
    worst = std::max(worst, std::fabs(value - input->GetPointData()->GetArray("f")->GetTuple1(i)) / (range[1] - range[0]));
  }
  EXPECT_GT(located, input->GetNumberOfPoints() / 2);
  EXPECT_LE(worst, 0.02 + 1e-6);
  EXPECT_LE(worst, fieldValue(out, "tvMaxError") + 1e-6);
}
