#include "tvPVDatasetReader.h"

#include "vtkDataSet.h"
#include "vtkDummyController.h"
#include "vtkMultiProcessController.h"
#include "vtkSmartPointer.h"
#include "vtkNew.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(tvPVDatasetReader);

namespace
{
/// While alive, VTK's readers see a single process: vtkMultiBlockPLOT3DReader
/// (inside tvDatasetReader) would otherwise read collectively through the
/// global controller, which the ranks do not reach together here.
class SingleProcessScope
{
public:
  SingleProcessScope()
    : Saved(vtkMultiProcessController::GetGlobalController())
  {
    vtkMultiProcessController::SetGlobalController(this->Dummy);
  }
  ~SingleProcessScope() { vtkMultiProcessController::SetGlobalController(this->Saved); }

private:
  vtkSmartPointer<vtkMultiProcessController> Saved;
  vtkNew<vtkDummyController> Dummy;
};
}

int tvPVDatasetReader::RequestDataObject(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  SingleProcessScope single;
  return this->Superclass::RequestDataObject(request, inputVector, outputVector);
}

int tvPVDatasetReader::RequestInformation(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  {
    SingleProcessScope single;
    if (!this->Superclass::RequestInformation(request, inputVector, outputVector))
    {
      return 0;
    }
  }
  // No extent-based streaming: the whole dataset is piece 0 (a structured
  // grid keeps its extent; the other pieces are empty).
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

int tvPVDatasetReader::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0)
  {
    if (vtkDataSet* out = vtkDataSet::GetData(outputVector))
    {
      out->Initialize(); // piece 0 holds the whole dataset
    }
    return 1;
  }
  SingleProcessScope single;
  return this->Superclass::RequestData(request, inputVector, outputVector);
}
