// tvMultiresExtract's range-based acceptance (thesis 6.5) and the check that
// a model belongs to the data it is applied to.
// Range: on a refinement model (13^3 image) and a decimation model (its
// tetrahedralization), through .vtu files, with an opacity band of a
// vtkPiecewiseFunction: the output is conforming, every datum of non-zero
// opacity is within TransferFunctionError and every other within Error
// (measured at every datum), with fewer tets than the uniform fine level and
// more than the coarse one; a DTF surface at a transparent value adds fine
// tets where it crosses; editing the function re-executes; bad settings are
// one error each.
// Data: the model built from an image accepts that image (and its copy
// through a stream) and measures the output within the requested accuracy;
// other scalars, other points, another point count, a missing scalar array:
// one clear error each.
#include "tvTestMeshes.h"
#include "tvTestMultires.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvMultiresModelReader.h"
#include "tvMultiresModelWriter.h"

#include <vtkFieldData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkStringArray.h>

#include "tetviz/simplify/Accuracy.h"

#include <gtest/gtest.h>

using namespace tvtestmr;

namespace
{
/// Worst error/warping at the data of non-zero opacity and at the others.
tetviz::Id worstByOpacity(
  const Data& d, const Tets& tets, vtkPiecewiseFunction* tf, double& visible, double& other)
{
  const tetviz::Id n = static_cast<tetviz::Id>(d.f.size());
  std::vector<double> err, warp;
  tetviz::measureAccuracyPerDatum(
    tetviz::PointsView(d.xyz.data(), n), tetviz::ScalarView(d.f.data(), n), tets, err, warp);
  visible = other = 0;
  tetviz::Id count = 0;
  for (tetviz::Id i = 0; i < n; ++i)
  {
    const bool v = tf->GetValue(d.f[i]) > 0.0;
    count += v;
    double& w = v ? visible : other;
    w = std::max({ w, err[i], warp[i] });
  }
  return count;
}

vtkSmartPointer<vtkPiecewiseFunction> band(double a, double b, double c)
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->AddPoint(-2.0, 0.0);
  f->AddPoint(a, 0.0);
  f->AddPoint(b, 0.8);
  f->AddPoint(c, 0.0);
  return f;
}

void checkRange(vtkUnstructuredGrid* model, const Data& data, double volume, double fine, double coarse)
{
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  ex->SetError(100 * fine);
  ex->Update();
  const vtkIdType uniformFine = ex->GetNumberOfOutputTetrahedra();
  ex->SetError(100 * coarse);
  ex->Update();
  const vtkIdType uniformCoarse = ex->GetNumberOfOutputTetrahedra();
  auto tf = band(0.2, 0.3, 0.4);
  double coarseVis, coarseOther;
  worstByOpacity(data, modelTets(ex->GetOutput()), tf, coarseVis, coarseOther);
  EXPECT_GT(coarseVis, fine) << "the coarse level is already fine where visible: the test would prove nothing";

  ex->SetTransferFunction(tf);
  EXPECT_TRUE(ex->GetTransferFunctionAcceptance());
  ex->SetTransferFunctionError(100 * fine);
  ex->Update();
  const Tets tets = modelTets(ex->GetOutput());
  ASSERT_FALSE(tets.empty());
  expectConforming(tets, data.xyz, volume);
  double vis, other;
  EXPECT_GT(worstByOpacity(data, tets, tf, vis, other), 10);
  EXPECT_LE(vis, fine + 1e-12);
  EXPECT_LE(other, coarse + 1e-12);
  const vtkIdType k = ex->GetNumberOfOutputTetrahedra();
  EXPECT_LT(k, uniformFine);
  EXPECT_GT(k, uniformCoarse);
  EXPECT_EQ(ex->GetTransferFunctionLevelError(), fine);
  EXPECT_NE(ex->GetOutput()->GetFieldData()->GetArray("tvTransferFunctionError"), nullptr);
  std::printf("range extraction: %lld tets (uniform %g %%: %lld, %g %%: %lld), worst visible %g, other %g\n",
    static_cast<long long>(k), 100 * fine, static_cast<long long>(uniformFine), 100 * coarse,
    static_cast<long long>(uniformCoarse), vis, other);

  // editing the function re-executes (its MTime is the filter's): a wider band, more tets
  tf->AddPoint(0.6, 0.8);
  tf->AddPoint(0.7, 0.0);
  ex->Update();
  const vtkIdType wider = ex->GetNumberOfOutputTetrahedra();
  EXPECT_GT(wider, k);
  expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
  tf->RemovePoint(0.6);
  tf->RemovePoint(0.7);

  // a DTF: the band as its base and a surface at a transparent value (1.0):
  // the tets it crosses are fine too, so more tets than the band alone
  vtkNew<tvDiscontinuousTransferFunction> dtf;
  dtf->AddIsosurface(1.0, 1, 1, 1, 0.6);
  ex->SetDiscontinuousTransferFunction(dtf);
  ex->Update();
  const vtkIdType withSurface = ex->GetNumberOfOutputTetrahedra();
  EXPECT_GT(withSurface, k);
  expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
  worstByOpacity(data, modelTets(ex->GetOutput()), tf, vis, other);
  EXPECT_LE(vis, fine + 1e-12);
  EXPECT_LE(other, coarse + 1e-12);
  ex->SetDiscontinuousTransferFunction(nullptr);

  // with a focus too: each tet the smaller threshold; both bounds hold
  ex->SetFocusCenter(0.8, 0.8, 0.8);
  ex->SetFocusRadius(0.2);
  ex->SetFocusError(100 * fine);
  ex->Update();
  EXPECT_GE(ex->GetNumberOfOutputTetrahedra(), k);
  worstByOpacity(data, modelTets(ex->GetOutput()), tf, vis, other);
  EXPECT_LE(vis, fine + 1e-12);
  EXPECT_LE(other, coarse + 1e-12);
  ex->FocusOff();

  // off again: the uniform level
  ex->TransferFunctionAcceptanceOff();
  ex->Update();
  EXPECT_EQ(ex->GetNumberOfOutputTetrahedra(), uniformCoarse);
}
} // namespace

TEST(MultiresRange, RefinementModelIsFineWhereTheTransferFunctionShows)
{
  auto img = image(13);
  auto model = refinementModel(img, "multires_range_refine.vtu");
  checkRange(model, dataOf(img), 1.0, 0.003, 0.06);
}

TEST(MultiresRange, DecimationModelIsFineWhereTheTransferFunctionShows)
{
  auto mesh = tvtest::tetrahedralize(image(9), 6);
  auto model = decimationModel(mesh, 10.0, "multires_range_decimate.vtu");
  checkRange(model, dataOf(mesh), -1.0, 0.003, 0.06);
}

TEST(MultiresRange, BadTransferFunctionSettingsAreOneError)
{
  auto img = image(7);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(img);
  build->Update();
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputConnection(build->GetOutputPort());
  tvtest::Messages* log = tvtest::Messages::New();
  log->observe(ex);
  auto tf = band(0.2, 0.3, 0.4);
  ex->SetTransferFunction(tf);
  for (double e : { -1.0, 101.0 })
  {
    ex->SetTransferFunctionError(e);
    ex->Update();
    EXPECT_TRUE(log->hasError("transfer-function accuracy")) << log->all();
    EXPECT_EQ(ownErrors(*log), 1) << log->all();
    log->Errors.clear();
  }
  ex->SetTransferFunctionError(0.5);
  ex->SetTransferFunctionOpacityThreshold(-0.1);
  ex->Update();
  EXPECT_TRUE(log->hasError("opacity threshold")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  log->Errors.clear();
  ex->SetTransferFunctionOpacityThreshold(0.0);
  vtkNew<vtkPiecewiseFunction> empty;
  ex->SetTransferFunction(empty);
  ex->Update();
  EXPECT_TRUE(log->hasError("no node")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  log->Errors.clear();
  // a DTF without a base and no piecewise function: one error
  ex->SetTransferFunction(nullptr);
  vtkNew<tvDiscontinuousTransferFunction> dtf;
  dtf->AddIsosurface(0.5, 1, 1, 1, 0.5);
  ex->SetDiscontinuousTransferFunction(dtf);
  ex->Update();
  EXPECT_TRUE(log->hasError("transfer function")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  log->Errors.clear();
  ex->SetTransferFunction(tf);
  ex->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  EXPECT_GT(ex->GetNumberOfOutputTetrahedra(), 0);
  log->Delete();
}

TEST(MultiresRange, ModelAppliedToItsOwnDataOnly)
{
  auto img = image(9);
  auto model = refinementModel(img, "multires_data_refine.vtu");
  auto* fp = vtkStringArray::SafeDownCast(model->GetFieldData()->GetAbstractArray("tvDataFingerprint"));
  ASSERT_NE(fp, nullptr);
  EXPECT_EQ(fp->GetValue(0).size(), 16u);

  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  ex->SetDataInputData(img);
  ex->SetError(1.0);
  ex->MeasureAccuracyOn();
  tvtest::Messages* log = tvtest::Messages::New();
  log->observe(ex);
  ex->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  EXPECT_GE(ex->GetMeasuredError(), 0.0);
  EXPECT_LE(ex->GetMeasuredError(), 0.01 + 1e-12);
  EXPECT_LE(ex->GetMeasuredWarping(), 0.01 + 1e-12);
  EXPECT_GT(ex->GetMeasuredError(), 0.0); // a coarse level: something to measure
  EXPECT_NE(ex->GetOutput()->GetPointData()->GetArray("f"), nullptr);

  // the model through a stream keeps its fingerprint: same data fine, other data refused
  const std::string file = tvtest::outputDir() + "/multires_data.tvstream";
  vtkNew<tvMultiresModelWriter> w;
  w->SetInputData(model);
  w->SetFileName(file.c_str());
  ASSERT_EQ(w->Write(), 1);
  vtkNew<tvMultiresModelReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  auto* streamed = vtkStringArray::SafeDownCast(r->GetOutput()->GetFieldData()->GetAbstractArray("tvDataFingerprint"));
  ASSERT_NE(streamed, nullptr);
  EXPECT_EQ(streamed->GetValue(0), fp->GetValue(0));
  vtkNew<tvMultiresExtract> fromStream;
  fromStream->SetInputConnection(r->GetOutputPort());
  fromStream->SetDataInputData(img);
  fromStream->MeasureAccuracyOn();
  log->observe(fromStream);
  fromStream->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  EXPECT_LE(fromStream->GetMeasuredError(), 0.01 + 1e-12);
  // the data's arrays on the output, gathered through tvInputPoint
  vtkDataArray* f = fromStream->GetOutput()->GetPointData()->GetArray("f");
  ASSERT_NE(f, nullptr);
  vtkDataArray* inputPoint = fromStream->GetOutput()->GetPointData()->GetArray("tvModelPoint");
  ASSERT_NE(inputPoint, nullptr);

  // other data: one clear error each
  auto otherScalars = vtkSmartPointer<vtkImageData>::New();
  otherScalars->DeepCopy(img);
  otherScalars->GetPointData()->GetScalars()->SetTuple1(17, 5.0);
  auto otherPoints = vtkSmartPointer<vtkImageData>::New();
  otherPoints->DeepCopy(img);
  otherPoints->SetOrigin(0.5, 0.0, 0.0);
  auto otherCount = image(8);
  auto otherName = vtkSmartPointer<vtkImageData>::New();
  otherName->DeepCopy(img);
  otherName->GetPointData()->GetScalars()->SetName("g");
  struct Case
  {
    vtkDataSet* data;
    const char* message;
  };
  for (const Case& c : { Case{ otherScalars, "other points or 'f' values" }, Case{ otherPoints, "other points" },
         Case{ otherCount, "points, this one has" }, Case{ otherName, "no point array 'f'" } })
  {
    for (tvMultiresExtract* e : { ex.Get(), fromStream.Get() })
    {
      log->Errors.clear();
      e->SetDataInputData(c.data);
      e->Update();
      EXPECT_TRUE(log->hasError("built from other data than the one it is applied to")) << log->all();
      EXPECT_TRUE(log->hasError(c.message)) << log->all();
      EXPECT_EQ(ownErrors(*log), 1) << log->all();
    }
  }
  // MeasureAccuracy without data: one error
  log->Errors.clear();
  ex->SetDataInputData(nullptr);
  ex->Update();
  EXPECT_TRUE(log->hasError("MeasureAccuracy needs the data")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  // without data (and measurement) the model alone works
  log->Errors.clear();
  ex->MeasureAccuracyOff();
  ex->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  log->Delete();
}
