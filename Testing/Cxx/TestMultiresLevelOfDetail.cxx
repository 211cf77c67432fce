// tvMultiresLevelOfDetail (levels of detail while the camera moves) on a
// decimation model of a synthetic 11^3 image, with an injected cost model
// (seconds = a + b * tets; no clock): the moving levels fit the calibrated tet
// count, have fewer tets than the full resolution, converge to a frame whose
// cost is within the budget, and are within their reported accuracy
// (measured at every datum); the still frame is the full resolution and its
// image equals a plain render of the full mesh; a bad budget or no extractor
// is one clear error. With the next view (SetCamera) the levels follow a
// turntable that zooms in and out (3x the fragments) within the budget, and the
// estimated fragments match the mapper's count.
#include "tvTestMeshes.h"
#include "tvTestMultires.h"

#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvMultiresLevelOfDetail.h"
#include "tvProjectedTetrahedraMapper.h"

#include "tetviz/simplify/Accuracy.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
/// The shared test image with a little deterministic noise: no collapse is
/// of zero error, so the model's level at 0 % is the whole input mesh.
vtkSmartPointer<vtkImageData> image(int n)
{
  return tvtestmr::image(n, 0.01);
}

double cost(vtkIdType tets)
{
  return 2e-4 + 1e-5 * static_cast<double>(tets);
}

vtkSmartPointer<vtkImageData> render(vtkUnstructuredGrid* g, vtkVolumeProperty* p, vtkCamera* cam)
{
  vtkNew<tvProjectedTetrahedraMapper> m;
  m->SetInputData(g);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(p);
  auto img = vtkSmartPointer<vtkImageData>::New();
  EXPECT_TRUE(m->RenderToImage(cam, vol, 96, 96, img));
  return img;
}

class ErrorCount : public vtkCommand
{
public:
  static ErrorCount* New() { return new ErrorCount; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->count;
    this->last = data ? static_cast<const char*>(data) : "";
  }
  int count = 0;
  std::string last;
};
} // namespace

TEST(MultiresLevelOfDetail, MovingLevelsFitTheBudgetAndTheStillFrameIsTheFullResolution)
{
  auto img = image(11);
  auto mesh = tvtest::tetrahedralize(img, 6);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(mesh);
  build->SetMethodToDecimate();
  build->SetLimitError(20.0);
  build->Update();
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputConnection(build->GetOutputPort());
  vtkNew<tvMultiresLevelOfDetail> lod;
  lod->SetExtract(ex);
  const double budget = 0.01; // the full mesh (6000 tets) costs 0.06 s under `cost`
  lod->SetFrameBudget(budget);
  lod->SetInitialNumberOfTets(400);
  const vtkIdType full = mesh->GetNumberOfCells();
  ASSERT_GT(cost(full), 5 * budget);

  std::vector<double> xyz(3 * mesh->GetNumberOfPoints()), f(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    mesh->GetPoint(i, xyz.data() + 3 * i);
    f[i] = mesh->GetPointData()->GetScalars()->GetTuple1(i);
  }
  std::vector<double> recorded;
  vtkIdType last = 0;
  for (int frame = 0; frame < 16; ++frame)
  {
    vtkUnstructuredGrid* level = lod->SelectLevel(true);
    ASSERT_NE(level, nullptr);
    EXPECT_TRUE(lod->GetLastMoving());
    const vtkIdType n = level->GetNumberOfCells();
    EXPECT_EQ(n, lod->GetLastNumberOfTets());
    EXPECT_GT(lod->GetLastMaximumNumberOfTets(), 0);
    EXPECT_LE(n, lod->GetLastMaximumNumberOfTets()) << frame; // the coarsest level (4 tets) always fits here
    EXPECT_LT(n, full) << frame;
    EXPECT_GT(lod->GetLastError(), 0.0);
    if (frame == 0)
      EXPECT_EQ(lod->GetLastMaximumNumberOfTets(), 400);
    if (frame % 5 == 0)
    {
      // Within its accuracy at every datum.
      vtkDataArray* ids = level->GetPointData()->GetArray("tvModelPoint");
      ASSERT_NE(ids, nullptr);
      std::vector<std::array<tetviz::Id, 4>> tets;
      for (vtkIdType c = 0; c < n; ++c)
      {
        vtkIdType np;
        const vtkIdType* p;
        level->GetCellPoints(c, np, p);
        tets.push_back({ { static_cast<tetviz::Id>(ids->GetTuple1(p[0])), static_cast<tetviz::Id>(ids->GetTuple1(p[1])),
          static_cast<tetviz::Id>(ids->GetTuple1(p[2])), static_cast<tetviz::Id>(ids->GetTuple1(p[3])) } });
      }
      const auto a = tetviz::measureAccuracy(tetviz::PointsView(xyz.data(), mesh->GetNumberOfPoints()),
        tetviz::ScalarView(f.data(), mesh->GetNumberOfPoints()), tets);
      EXPECT_LE(a.maxError, lod->GetLastError() / 100 + 1e-12) << frame;
    }
    const double s = cost(n);
    recorded.push_back(s);
    lod->RecordFrame(s);
    last = n;
  }
  EXPECT_EQ(lod->GetNumberOfRecordedFrames(), 16);
  EXPECT_EQ(recorded.size(), 16u);
  // Calibrated: the last frames are within the budget and use most of it.
  EXPECT_LE(cost(last), budget);
  EXPECT_GT(cost(last), 0.5 * budget);
  EXPECT_GT(last, 400); // more than the first guess: the calibration raised it
  EXPECT_GT(lod->GetSecondsPerTet(), 1e-5);

  // A slower renderer (each frame 4x dearer): fewer tets.
  for (int frame = 0; frame < 8; ++frame)
  {
    vtkUnstructuredGrid* level = lod->SelectLevel(true);
    ASSERT_NE(level, nullptr);
    lod->RecordFrame(4 * cost(level->GetNumberOfCells()));
  }
  EXPECT_LT(lod->SelectLevel(true)->GetNumberOfCells(), last);

  // The still frame: the full resolution, equal to a plain render of the full mesh.
  vtkUnstructuredGrid* still = lod->SelectLevel(false);
  ASSERT_NE(still, nullptr);
  EXPECT_FALSE(lod->GetLastMoving());
  EXPECT_EQ(lod->GetLastMaximumNumberOfTets(), 0);
  EXPECT_EQ(still->GetNumberOfCells(), full);
  EXPECT_EQ(still->GetNumberOfPoints(), mesh->GetNumberOfPoints());
  EXPECT_EQ(lod->GetLastError(), 0.0);
  vtkNew<vtkUnstructuredGrid> stillCopy;
  stillCopy->DeepCopy(still);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(-1.0, 0.1, 0.2, 0.9);
  color->AddRGBPoint(1.0, 1.0, 0.4, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-1.0, 0.0);
  opacity->AddPoint(0.2, 0.6);
  opacity->AddPoint(1.0, 0.9);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.1);
  vtkNew<vtkCamera> cam;
  cam->SetFocalPoint(0.5, 0.5, 0.5);
  cam->SetPosition(0.5, 0.5, 4.0);
  cam->Azimuth(30);
  cam->Elevation(20);
  cam->OrthogonalizeViewUp();
  auto a = render(stillCopy, prop, cam);
  auto b = render(mesh, prop, cam);
  auto* qa = vtkUnsignedCharArray::SafeDownCast(a->GetPointData()->GetArray("RGBA8"));
  auto* qb = vtkUnsignedCharArray::SafeDownCast(b->GetPointData()->GetArray("RGBA8"));
  ASSERT_NE(qa, nullptr);
  ASSERT_NE(qb, nullptr);
  ASSERT_EQ(qa->GetNumberOfValues(), qb->GetNumberOfValues());
  int worst = 0;
  long covered = 0;
  for (vtkIdType k = 0; k < qa->GetNumberOfValues(); ++k)
  {
    worst = std::max(worst, std::abs(int(qa->GetValue(k)) - int(qb->GetValue(k))));
    covered += (k % 4 == 3 && qb->GetValue(k) > 0) ? 1 : 0;
  }
  EXPECT_LE(worst, 1); // the same tets, numbered differently: equal up to the last bit's rounding
  EXPECT_GT(covered, 96 * 96 / 10);
  // A coarse moving level renders differently (the comparison can fail).
  vtkNew<vtkUnstructuredGrid> coarse;
  coarse->DeepCopy(lod->SelectLevel(true));
  auto c = render(coarse, prop, cam);
  auto* qc = vtkUnsignedCharArray::SafeDownCast(c->GetPointData()->GetArray("RGBA8"));
  int coarseWorst = 0;
  for (vtkIdType k = 0; k < qc->GetNumberOfValues(); ++k)
    coarseWorst = std::max(coarseWorst, std::abs(int(qc->GetValue(k)) - int(qb->GetValue(k))));
  EXPECT_GT(coarseWorst, 1);
}

TEST(MultiresLevelOfDetail, BadBudgetOrNoExtractorIsAnError)
{
  vtkNew<ErrorCount> errors;
  vtkNew<tvMultiresLevelOfDetail> lod;
  lod->AddObserver(vtkCommand::ErrorEvent, errors);
  EXPECT_EQ(lod->SelectLevel(true), nullptr);
  EXPECT_EQ(errors->count, 1);
  EXPECT_NE(errors->last.find("no extractor"), std::string::npos) << errors->last;
  auto mesh = tvtest::tetrahedralize(image(5), 6);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(mesh);
  build->SetMethodToDecimate();
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputConnection(build->GetOutputPort());
  lod->SetExtract(ex);
  lod->SetFrameBudget(0.0);
  EXPECT_EQ(lod->SelectLevel(true), nullptr);
  EXPECT_EQ(errors->count, 2);
  EXPECT_NE(errors->last.find("budget"), std::string::npos) << errors->last;
  lod->SetFrameBudget(0.5);
  EXPECT_NE(lod->SelectLevel(true), nullptr);
  EXPECT_EQ(errors->count, 2);
  // A budget below the coarsest level's cost: the coarsest level, no error.
  lod->RecordFrame(1000.0);
  vtkUnstructuredGrid* level = lod->SelectLevel(true);
  ASSERT_NE(level, nullptr);
  vtkNew<tvMultiresExtract> top;
  top->SetInputConnection(build->GetOutputPort());
  top->SetError(100.0);
  top->Update();
  EXPECT_EQ(level->GetNumberOfCells(), top->GetOutput()->GetNumberOfCells());
  EXPECT_EQ(lod->GetLastMaximumNumberOfTets(), top->GetOutput()->GetNumberOfCells());
  EXPECT_EQ(errors->count, 2);
}

namespace
{
struct ZoomRun
{
  int over = 0;         // moving frames after the third over the budget
  double worstRatio = 0; // of estimate to the mapper's fragments (with a camera)
  int frames = 0;
};

/// A turntable that also zooms in and out (the fragments of one level change
/// about 3x from frame to frame), with seconds injected from the mapper's own
/// fragment count: 1e-4 + 1e-6 tets + 1e-8 fragments.
ZoomRun zoomTurntable(vtkDataObject* model, vtkVolumeProperty* prop, bool withCamera)
{
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  vtkNew<tvMultiresLevelOfDetail> lod;
  lod->SetExtract(ex);
  const double budget = 0.006;
  lod->SetFrameBudget(budget);
  lod->SetInitialNumberOfTets(500);
  vtkNew<vtkCamera> cam;
  if (withCamera)
  {
    lod->SetCamera(cam);
    lod->SetViewSize(128, 128);
  }
  vtkNew<tvProjectedTetrahedraMapper> mapper;
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkImageData> img;
  vtkNew<vtkUnstructuredGrid> level;
  ZoomRun run;
  for (int k = 0; k < 18; ++k)
  {
    cam->SetFocalPoint(0.5, 0.5, 0.5);
    cam->SetPosition(0.5, 0.5, 4.0);
    cam->SetViewUp(0, 1, 0);
    cam->Azimuth(20.0 * k);
    cam->Elevation(15);
    cam->OrthogonalizeViewUp();
    cam->SetViewAngle(30);
    cam->Zoom(k % 2 ? 2.2 : 1.0); // zoomed in: the level crosses the image's border
    vtkUnstructuredGrid* selected = lod->SelectLevel(true);
    EXPECT_NE(selected, nullptr);
    if (!selected)
      return run;
    level->DeepCopy(selected);
    mapper->SetInputData(level);
    EXPECT_TRUE(mapper->RenderToImage(cam, vol, 128, 128, img));
    const double fragments = static_cast<double>(mapper->GetLastNumberOfFragments());
    const double seconds = 1e-4 + 1e-6 * level->GetNumberOfCells() + 1e-8 * fragments;
    if (withCamera)
    {
      EXPECT_GE(lod->GetLastNumberOfExtractions(), 1);
      EXPECT_LE(lod->GetLastNumberOfExtractions(), 4);
      const double e = lod->GetLastEstimatedFragments();
      EXPECT_GT(e, 0.0);
      run.worstRatio = std::max(run.worstRatio, std::fabs(e / fragments - 1.0));
    }
    else
      EXPECT_EQ(lod->GetLastEstimatedFragments(), -1.0);
    lod->RecordFrame(seconds, fragments);
    if (k >= 3)
    {
      run.over += seconds > budget;
      ++run.frames;
    }
  }
  if (withCamera)
    EXPECT_NEAR(lod->GetFragmentRatio(), 1.0, 0.05);
  return run;
}
} // namespace

TEST(MultiresLevelOfDetail, TheNextViewsEstimatedFragmentsHoldTheBudget)
{
  auto mesh = tvtest::tetrahedralize(image(13), 6);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(mesh);
  build->SetMethodToDecimate();
  build->SetLimitError(20.0);
  build->Update();
  // Opaque enough everywhere that the mapper culls no tet: its fragments are
  // then what the estimate counts (the pixel centres each tet covers).
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(-1.0, 0.1, 0.2, 0.9);
  color->AddRGBPoint(1.0, 1.0, 0.4, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-1.0, 0.05);
  opacity->AddPoint(1.0, 0.3);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.2);
  const ZoomRun with = zoomTurntable(build->GetOutput(), prop, true);
  const ZoomRun without = zoomTurntable(build->GetOutput(), prop, false);
  EXPECT_EQ(with.over, 0) << "of " << with.frames;
  EXPECT_LT(with.worstRatio, 0.05); // the estimate against the mapper's count, every frame
  EXPECT_GT(without.over, 0) << "the safety factor alone covers a 3x zoom: the test shows nothing";
}
