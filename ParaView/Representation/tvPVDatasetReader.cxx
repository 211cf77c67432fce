#include "tvPVDatasetReader.h"

#include "tvPVThreads.h"

#include "vtkDataSet.h"
#include "vtkDummyController.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

vtkStandardNewMacro(tvPVDatasetReader);

tvPVDatasetReader::tvPVDatasetReader()
{
  tvPVLimitThreads();
}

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

bool isStructured(vtkDataSet* d)
{
  return vtkImageData::SafeDownCast(d) || vtkRectilinearGrid::SafeDownCast(d) ||
    vtkStructuredGrid::SafeDownCast(d);
}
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
  // Structured data (the superclass set WHOLE_EXTENT): sub-extents, which
  // the executive derives from the piece request with vtkExtentTranslator
  // (block mode) and passes as UPDATE_EXTENT. Otherwise pieces: piece 0 is
  // the whole dataset.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataSet* out = vtkDataSet::SafeDownCast(outInfo->Get(vtkDataObject::DATA_OBJECT()));
  const bool sub = this->DistributeStructured && out && isStructured(out) &&
    outInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
  outInfo->Remove(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT());
  outInfo->Remove(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST());
  outInfo->Set(sub ? vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT() : vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

int tvPVDatasetReader::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const bool sub = outInfo->Has(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT()) != 0;
  if (piece > 0 && !sub)
  {
    if (vtkDataSet* out = vtkDataSet::GetData(outputVector))
    {
      out->Initialize(); // piece 0 holds the whole dataset
    }
    return 1;
  }
  // The executive's UPDATE_EXTENT before the superclass runs (it is this
  // piece's sub-extent).
  int ue[6] = { 0, -1, 0, -1, 0, -1 };
  const bool hasUE = sub && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
  if (hasUE)
  {
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), ue);
  }
  {
    SingleProcessScope single;
    if (!this->Superclass::RequestData(request, inputVector, outputVector))
    {
      return 0;
    }
  }
  vtkDataSet* out = vtkDataSet::GetData(outputVector);
  if (!hasUE || !out || !isStructured(out))
  {
    return 1;
  }
  if (ue[0] > ue[1] || ue[2] > ue[3] || ue[4] > ue[5])
  {
    out->Initialize(); // an empty piece (more pieces than cells to give)
    return 1;
  }
  // Each rank read the whole file; keep the sub-extent. Crop copies its
  // points or coordinates and its point/cell data (the PLOT3D blanking is
  // the point ghost array: kept with them).
  out->Crop(ue);
  return 1;
}
