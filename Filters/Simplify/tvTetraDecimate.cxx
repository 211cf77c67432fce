// tvTetraDecimate: edge-collapse decimation with a guaranteed accuracy (see the header).
#include "tvTetraDecimate.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/simplify/Accuracy.h"

#include "tetviz/simplify/Decimation.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <vector>

vtkStandardNewMacro(tvTetraDecimate);

tvTetraDecimate::tvTetraDecimate()
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void tvTetraDecimate::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaximumError: " << this->MaximumError << " %\n";
  os << indent << "MaximumWarping: " << this->MaximumWarping << " %\n";
  os << indent << "Component: " << this->Component << "\n";
  os << indent << "MergeCoincidentPoints: " << (this->MergeCoincidentPoints ? "on" : "off") << "\n";
}

int tvTetraDecimate::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

int tvTetraDecimate::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  this->AchievedError = this->AchievedWarping = 0.0;
  this->NumberOfOutputVertices = this->NumberOfOutputTetrahedra = 0;
  this->NumberOfMergedPoints = this->NumberOfDroppedTetrahedra = 0;
  if (!input || !output)
  {
    vtkErrorMacro("tvTetraDecimate: no input");
    return 0;
  }
  if (!(this->MaximumError >= 0.0) || !(this->MaximumWarping >= 0.0) || !std::isfinite(this->MaximumError) ||
    !std::isfinite(this->MaximumWarping))
  {
    vtkErrorMacro("tvTetraDecimate: MaximumError and MaximumWarping must be finite percentages >= 0 (got "
      << this->MaximumError << ", " << this->MaximumWarping << ")");
    return 0;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  const auto scalarInput = tvKernelBridge::checkScalarInput(
    this, "tvTetraDecimate", input, scalars, this->Component, "to bound the error of");
  if (scalarInput != tvKernelBridge::ScalarInput::Ok)
  {
    return scalarInput == tvKernelBridge::ScalarInput::EmptyPiece ? 1 : 0; // an empty piece: empty output
  }
  tvKernelBridge::MeshBridge bridge;
  try
  {
    tvKernelBridge::makeMeshView(input, scalars, this->Component, bridge);
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro("tvTetraDecimate: " << e.what());
    return 0;
  }
  if (!bridge.allTets())
  {
    vtkErrorMacro("tvTetraDecimate: the input must be made of tetrahedra only: "
      << tvKernelBridge::describeNonTetCells(input, bridge.nonTetCells)
      << "; tetrahedralize it first (tvTetrahedralize)");
    return 0;
  }
  tetviz::DecimationOptions options;
  options.mergeCoincidentPoints = this->MergeCoincidentPoints;
  tetviz::DecimationInputReport repair;
  options.maxError = this->MaximumError / 100.0;
  options.maxWarping = this->MaximumWarping / 100.0;
  options.recordHistory = false;
  tetviz::SimplifiedMesh result;
  const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this, 0.0, 0.95);
  const auto status = tvKernelBridge::runKernel(
    this, "tvTetraDecimate", [&]() { result = tetviz::decimateEdgeCollapse(bridge.view, options, &repair, monitor); });
  if (status != tvKernelBridge::KernelStatus::Ok)
  {
    return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
  }

  // The accuracy reported is measured, not the kernel's own record: every
  // datum located in the result (exact predicates; data outside projected on
  // the closest boundary face). A result above the requested bound is said so.
  tetviz::AccuracyReport measured;
  const auto mstatus = tvKernelBridge::runKernel(this, "tvTetraDecimate", [&]() {
    measured = tetviz::measureAccuracy(bridge.view.points, bridge.view.scalars, result.tets);
  });
  if (mstatus != tvKernelBridge::KernelStatus::Ok)
  {
    return mstatus == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
  }
  if (measured.maxError > options.maxError + 1e-12 || measured.maxWarping > options.maxWarping + 1e-12)
  {
    vtkWarningMacro("tvTetraDecimate: the result misses the requested accuracy: measured error "
      << 100.0 * measured.maxError << " % (recorded " << 100.0 * result.maxError << " %), warping "
      << 100.0 * measured.maxWarping << " % (recorded " << 100.0 * result.maxWarping << " %)");
  }
  result.maxError = measured.maxError;
  result.maxWarping = measured.maxWarping;

  this->NumberOfMergedPoints = repair.mergedPoints;
  this->NumberOfDroppedTetrahedra = repair.droppedTets;
  if (repair.droppedTets > 0)
  {
    vtkWarningMacro("tvTetraDecimate: " << repair.mergedPoints << " coincident points merged, "
      << repair.droppedTets << " tetrahedra with a repeated vertex dropped (their data are still measured)");
  }
  // Output: the kept points (ascending input ids) and their data.
  const tetviz::Id nv = static_cast<tetviz::Id>(result.vertices.size());
  std::vector<tetviz::Id> newId(static_cast<std::size_t>(input->GetNumberOfPoints()), -1);
  std::vector<double> xyz(static_cast<std::size_t>(3 * nv));
  for (tetviz::Id i = 0; i < nv; ++i)
  {
    const tetviz::Id p = result.vertices[i];
    newId[p] = i;
    const auto x = bridge.view.points[p];
    xyz[3 * i] = x[0], xyz[3 * i + 1] = x[1], xyz[3 * i + 2] = x[2];
  }
  std::vector<tetviz::Id> tets(4 * result.tets.size());
  for (std::size_t t = 0; t < result.tets.size(); ++t)
  {
    for (int k = 0; k < 4; ++k)
    {
      tets[4 * t + k] = newId[result.tets[t][k]];
    }
  }
  output->Initialize();
  output->SetPoints(tvKernelBridge::newPoints(xyz));
  tvKernelBridge::setTets(output, tets);
  tvKernelBridge::gatherAttributes(input->GetPointData(), output->GetPointData(), result.vertices.data(), nv);
  output->GetPointData()->AddArray(tvKernelBridge::newIdArray("tvSourcePoint", result.vertices));
  vtkFieldData* fd = output->GetFieldData();
  tvKernelBridge::addFieldValue(fd, "tvMaxError", result.maxError);
  tvKernelBridge::addFieldValue(fd, "tvMaxWarping", result.maxWarping);
  tvKernelBridge::addFieldValue(fd, "tvMaxErrorPercent", 100.0 * result.maxError);
  tvKernelBridge::addFieldValue(fd, "tvMaxWarpingPercent", 100.0 * result.maxWarping);
  tvKernelBridge::addFieldValue(fd, "tvNumberOfVertices", static_cast<double>(nv));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfTetrahedra", static_cast<double>(result.tets.size()));
  tvKernelBridge::addFieldValue(fd, "tvScalarRange", result.scalarRange);
  tvKernelBridge::addFieldValue(fd, "tvDiagonal", result.diagonal);
  tvKernelBridge::addFieldValue(fd, "tvDataOutside", static_cast<double>(measured.outside));
  tvKernelBridge::addFieldValue(fd, "tvMergedPoints", static_cast<double>(repair.mergedPoints));
  tvKernelBridge::addFieldValue(fd, "tvDroppedTetrahedra", static_cast<double>(repair.droppedTets));
  this->AchievedError = result.maxError;
  this->AchievedWarping = result.maxWarping;
  this->NumberOfOutputVertices = nv;
  this->NumberOfOutputTetrahedra = static_cast<vtkIdType>(result.tets.size());
  this->UpdateProgress(1.0);
  return 1;
}
