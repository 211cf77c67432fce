#include "tvMultiresLevelOfDetail.h"

#include "tvMultiresExtract.h"

#include "tetviz/multires/FrameBudget.h"

#include <vtkDataSet.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>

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
  const vtkIdType n = moving ? static_cast<vtkIdType>(s.budget->tetsForMovingFrame()) : 0;
  s.extract->SetError(this->StillError);
  s.extract->SetMaximumNumberOfTets(n);
  s.extract->Update();
  vtkUnstructuredGrid* level = s.extract->GetOutput();
  this->LastMoving = moving;
  this->LastMaximumNumberOfTets = n;
  this->LastNumberOfTets = level ? level->GetNumberOfCells() : 0;
  this->LastError = 100.0 * s.extract->GetLevelError();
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
    this->State->budget->record(static_cast<tetviz::Id>(this->LastNumberOfTets), seconds, fragments);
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
}
