#include "tvMultiresLevelOfDetail.h"

#include "tvMultiresExtract.h"

#include "tetviz/multires/FragmentEstimate.h"
#include "tetviz/multires/FrameBudget.h"
#include "tvKernelBridgeInternal.h"

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>

#include <vtkDataSet.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <vector>

struct tvMultiresLevelOfDetail::Internal
{
  vtkSmartPointer<tvMultiresExtract> extract;
  std::unique_ptr<tetviz::FrameBudget> budget;
  tetviz::FrameBudgetOptions options; // of `budget`
  // Tets of the model's coarsest level (a moving frame never asks for
  // fewer), for the model of that modification time.
  vtkIdType coarsest = -1;
  vtkDataObject* coarsestModel = nullptr;
  vtkMTimeType coarsestTime = 0;
  vtkSmartPointer<vtkCamera> camera;
  std::vector<double> pointBuffer;
  std::vector<tetviz::Id> tetBuffer;
};

vtkStandardNewMacro(tvMultiresLevelOfDetail);

tvMultiresLevelOfDetail::tvMultiresLevelOfDetail()
  : State(new Internal)
{
}

tvMultiresLevelOfDetail::~tvMultiresLevelOfDetail() = default;

void tvMultiresLevelOfDetail::SetExtract(tvMultiresExtract* extract)
{
  if (this->State->extract.Get() != extract)
  {
    this->State->extract = extract;
    this->ResetCalibration();
    this->Modified();
  }
}

tvMultiresExtract* tvMultiresLevelOfDetail::GetExtract()
{
  return this->State->extract;
}

void tvMultiresLevelOfDetail::SetCamera(vtkCamera* camera)
{
  if (this->State->camera.Get() != camera)
  {
    this->State->camera = camera;
    this->Modified();
  }
}

vtkCamera* tvMultiresLevelOfDetail::GetCamera()
{
  return this->State->camera;
}

double tvMultiresLevelOfDetail::GetFragmentRatio() const
{
  return this->State->budget ? this->State->budget->fragmentRatio() : 1.0;
}

namespace
{
/// The fragments of `level` in the camera's view (tetviz::estimateFragments);
/// -1 when the level is not all tets or the view has no pixels.
double estimateLevelFragments(vtkUnstructuredGrid* level, vtkCamera* camera, const int size[2],
  std::vector<double>& pointBuffer, std::vector<tetviz::Id>& tetBuffer)
{
  if (!level || !camera || size[0] <= 0 || size[1] <= 0)
    return -1.0;
  tetviz::PointsView points;
  tetviz::TetsView tets;
  std::vector<vtkIdType> nonTets;
  tvKernelBridge::viewPoints(level->GetPoints(), points, pointBuffer);
  tvKernelBridge::viewTets(level, tets, tetBuffer, &nonTets);
  if (!nonTets.empty())
    return -1.0;
  tetviz::ViewProjection view;
  view.width = size[0];
  view.height = size[1];
  vtkMatrix4x4* m =
    camera->GetCompositeProjectionTransformMatrix(static_cast<double>(size[0]) / size[1], -1.0, 1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      view.matrix[4 * r + c] = m->GetElement(r, c);
  return tetviz::estimateFragments(points, tets, view);
}
} // namespace

void tvMultiresLevelOfDetail::ResetCalibration()
{
  this->State->budget.reset();
}

double tvMultiresLevelOfDetail::GetSecondsPerTet() const
{
  return this->State->budget ? this->State->budget->secondsPerTet() : 0.0;
}

int tvMultiresLevelOfDetail::GetNumberOfRecordedFrames() const
{
  return this->State->budget ? this->State->budget->framesRecorded() : 0;
}

vtkUnstructuredGrid* tvMultiresLevelOfDetail::SelectLevel(bool moving)
{
  Internal& s = *this->State;
  if (!s.extract)
  {
    vtkErrorMacro("tvMultiresLevelOfDetail: no extractor (SetExtract)");
    return nullptr;
  }
  if (!(this->StillError >= 0 && this->StillError <= 100))
  {
    vtkErrorMacro("tvMultiresLevelOfDetail: StillError " << this->StillError << " outside [0, 100]");
    return nullptr;
  }
  if (moving)
  {
    // The coarsest level's size (once per model; with a focus sphere on, by
    // an extractor of its own).
    if (s.extract->GetNumberOfInputConnections(0) > 0)
    {
      int port = 0;
      s.extract->GetInputAlgorithm(0, 0, port)->Update(port);
    }
    vtkDataObject* model = s.extract->GetInputDataObject(0, 0);
    if (model && (model != s.coarsestModel || model->GetMTime() != s.coarsestTime || s.coarsest < 0))
    {
      if (!s.extract->GetFocus())
      {
        // The caller's extractor, whose search structure the levels share.
        s.extract->SetError(100.0);
        s.extract->SetMaximumNumberOfTets(0);
        s.extract->Update();
        s.coarsest = std::max<vtkIdType>(1, s.extract->GetOutput()->GetNumberOfCells());
      }
      else
      {
        vtkNew<tvMultiresExtract> top;
        top->SetInputData(model);
        top->SetError(100.0);
        top->Update();
        s.coarsest = std::max<vtkIdType>(1, top->GetOutput()->GetNumberOfCells());
      }
      s.coarsestModel = model;
      s.coarsestTime = model->GetMTime();
      s.budget.reset();
    }
  }
  tetviz::FrameBudgetOptions o;
  o.minimumTets = s.coarsest > 0 ? static_cast<tetviz::Id>(s.coarsest) : 1;
  o.budgetSeconds = this->FrameBudget;
  o.initialTets = this->InitialNumberOfTets;
  o.window = this->CalibrationFrames;
  o.margin = this->BudgetMargin;
  if (!s.budget || o.budgetSeconds != s.options.budgetSeconds || o.initialTets != s.options.initialTets ||
    o.window != s.options.window || o.margin != s.options.margin || o.minimumTets != s.options.minimumTets)
  {
    try
    {
      s.budget.reset(new tetviz::FrameBudget(o));
      s.options = o;
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro("tvMultiresLevelOfDetail: " << e.what());
      return nullptr;
    }
  }
  vtkIdType n = moving ? static_cast<vtkIdType>(s.budget->tetsForMovingFrame()) : 0;
  auto extractLevel = [&](vtkIdType count) {
    s.extract->SetError(this->StillError);
    s.extract->SetMaximumNumberOfTets(count);
    s.extract->Update();
    return s.extract->GetOutput();
  };
  vtkUnstructuredGrid* level = extractLevel(n);
  int extractions = 1;
  double estimate = -1.0;
  try
  {
    estimate = estimateLevelFragments(level, s.camera, this->ViewSize, s.pointBuffer, s.tetBuffer);
    // The view of the next frame: ask again with the candidate's estimate,
    // and extract again when another count fits (3 tries, then back to the
    // largest count that fitted).
    const double target = o.margin * o.budgetSeconds;
    vtkIdType fitting = -1; // the largest count asked for whose level was predicted within the budget
    while (moving && estimate >= 0 && s.budget->usesEstimates() && level)
    {
      const vtkIdType got = level->GetNumberOfCells();
      const bool fits = s.budget->predictedSeconds(got, estimate) <= target;
      if (fits)
        fitting = std::max(fitting, n);
      const vtkIdType next = static_cast<vtkIdType>(s.budget->tetsForMovingFrame(got, estimate));
      // done: the level fits and no count 10 % larger does, or no other count
      const bool settled = fits ? next <= n + n / 10 : next >= n;
      if (settled || extractions == 3)
      {
        if (!fits && fitting >= 0 && fitting != n)
        {
          n = fitting; // the last one predicted over the budget: go back to one that fits
          level = extractLevel(n);
          ++extractions;
          estimate = estimateLevelFragments(level, s.camera, this->ViewSize, s.pointBuffer, s.tetBuffer);
        }
        break;
      }
      n = next;
      level = extractLevel(n);
      ++extractions;
      estimate = estimateLevelFragments(level, s.camera, this->ViewSize, s.pointBuffer, s.tetBuffer);
    }
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro("tvMultiresLevelOfDetail: " << e.what());
    return nullptr;
  }
  this->LastMoving = moving;
  this->LastMaximumNumberOfTets = n;
  this->LastNumberOfTets = level ? level->GetNumberOfCells() : 0;
  this->LastError = 100.0 * s.extract->GetLevelError();
  this->LastEstimatedFragments = estimate;
  this->LastPredictedSeconds =
    estimate >= 0 && s.budget->usesEstimates() ? s.budget->predictedSeconds(this->LastNumberOfTets, estimate) : 0.0;
  this->LastNumberOfExtractions = extractions;
  vtkDataSet* model = vtkDataSet::SafeDownCast(s.extract->GetInput());
  if (!level || (level->GetNumberOfCells() == 0 && model && model->GetNumberOfCells() > 0))
    return nullptr; // the extractor reported its error
  return level;
}

void tvMultiresLevelOfDetail::RecordFrame(double seconds)
{
  this->RecordFrame(seconds, -1.0);
}

void tvMultiresLevelOfDetail::RecordFrame(double seconds, double fragments)
{
  if (this->State->budget)
    this->State->budget->record(
      static_cast<tetviz::Id>(this->LastNumberOfTets), seconds, fragments, this->LastEstimatedFragments);
}

double tvMultiresLevelOfDetail::GetPredictedSeconds(vtkIdType n) const
{
  return this->State->budget ? this->State->budget->predictedSeconds(static_cast<tetviz::Id>(n)) : 0.0;
}

double tvMultiresLevelOfDetail::GetSafetyFactor() const
{
  return this->State->budget ? this->State->budget->safety() : 1.0;
}

void tvMultiresLevelOfDetail::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FrameBudget: " << this->FrameBudget << "\n";
  os << indent << "StillError: " << this->StillError << "\n";
  os << indent << "InitialNumberOfTets: " << this->InitialNumberOfTets << "\n";
  os << indent << "CalibrationFrames: " << this->CalibrationFrames << "\n";
  os << indent << "BudgetMargin: " << this->BudgetMargin << "\n";
  os << indent << "SecondsPerTet: " << this->GetSecondsPerTet() << "\n";
  os << indent << "Camera: " << this->State->camera.Get() << "\n";
  os << indent << "ViewSize: " << this->ViewSize[0] << " " << this->ViewSize[1] << "\n";
  os << indent << "FragmentRatio: " << this->GetFragmentRatio() << "\n";
}
