// tvMultiresBuild: the historical multiresolution model (see the header).
#include "tvMultiresBuild.h"

#include "tvKernelBridgeInternal.h"
#include "tvMultiresModelInternal.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/multires/HistoricalModel.h"
#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkRectilinearGrid.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <cfloat>
#include <cmath>
#include <vector>

vtkStandardNewMacro(tvMultiresBuild);

tvMultiresBuild::tvMultiresBuild()
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void tvMultiresBuild::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << (this->Method == REFINE ? "refine" : "decimate") << "\n";
  os << indent << "LimitError: " << this->LimitError << " %\n";
}

int tvMultiresBuild::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}


int tvMultiresBuild::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->NumberOfModelTetrahedra = this->NumberOfSteps = 0;
  this->Seconds = 0.0;
  if (!input || !output)
  {
    vtkErrorMacro("tvMultiresBuild: no input");
    return 0;
  }
  const bool refine = this->Method == REFINE;
  const double limit = this->LimitError < 0 ? (refine ? 0.0 : 4.0) : this->LimitError;
  if (!std::isfinite(limit) || limit > 100.0)
  {
    vtkErrorMacro("tvMultiresBuild: LimitError " << this->LimitError << " out of range [0, 100] (percent)");
    return 0;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  const auto scalarInput = tvKernelBridge::checkScalarInput(this, "tvMultiresBuild", input, scalars, 0, "to simplify by");
  if (scalarInput != tvKernelBridge::ScalarInput::Ok)
  {
    return scalarInput == tvKernelBridge::ScalarInput::EmptyPiece ? 1 : 0; // an empty piece: empty output
  }
  const vtkIdType n = input->GetNumberOfPoints();
  tetviz::SimplifyOptions options;
  options.recordHistory = true;
  options.maxError = options.maxWarping = limit / 100.0;
  tetviz::SimplifiedMesh result;
  tetviz::PointsView points;
  std::vector<double> pointBuffer;
  tvKernelBridge::MeshBridge bridge;
  const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this, 0.0, 0.9);
  tvKernelBridge::KernelStatus status;
  if (refine)
  {
    tetviz::RefinementInput in;
    int dims[3] = { 0, 0, 0 };
    if (auto* image = vtkImageData::SafeDownCast(input))
    {
      in.domain = tetviz::RefinementDomain::Regular;
      image->GetDimensions(dims);
    }
    else if (auto* sg = vtkStructuredGrid::SafeDownCast(input))
    {
      in.domain = tetviz::RefinementDomain::Curvilinear;
      sg->GetDimensions(dims);
    }
    else if (auto* rg = vtkRectilinearGrid::SafeDownCast(input))
    {
      in.domain = tetviz::RefinementDomain::Curvilinear;
      rg->GetDimensions(dims);
    }
    in.gridDims = { { dims[0], dims[1], dims[2] } };
    tvKernelBridge::viewDataSetPoints(input, in.points, pointBuffer);
    points = in.points;
    std::vector<double> scalarBuffer;
    status = tvKernelBridge::runKernel(this, "tvMultiresBuild", [&]() {
      tvKernelBridge::viewScalars(scalars, 0, in.scalars, scalarBuffer);
      result = tetviz::refineDelaunay(in, options, monitor);
    });
  }
  else
  {
    auto* grid = vtkUnstructuredGrid::SafeDownCast(input);
    if (!grid)
    {
      vtkErrorMacro("tvMultiresBuild: decimation needs a tetrahedral vtkUnstructuredGrid (got a "
        << input->GetClassName() << "); tetrahedralize it first (tvTetrahedralize) or refine");
      return 0;
    }
    try
    {
      tvKernelBridge::makeMeshView(grid, scalars, 0, bridge);
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro("tvMultiresBuild: " << e.what());
      return 0;
    }
    if (!bridge.allTets())
    {
      vtkErrorMacro("tvMultiresBuild: decimation needs tetrahedra only: "
        << tvKernelBridge::describeNonTetCells(grid, bridge.nonTetCells)
        << "; tetrahedralize it first (tvTetrahedralize)");
      return 0;
    }
    points = bridge.view.points;
    // From the full resolution up, in the decimation's geometric phases of
    // accuracy (the fine levels are not a prefix of a coarse-bound run).
    options.maxError = options.maxWarping = 0.0;
    options.historyError = options.historyWarping = limit / 100.0;
    status = tvKernelBridge::runKernel(
      this, "tvMultiresBuild", [&]() { result = tetviz::decimateEdgeCollapse(bridge.view, options, monitor); });
  }
  if (status != tvKernelBridge::KernelStatus::Ok)
  {
    return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
  }
  tetviz::HistoricalModel model;
  status = tvKernelBridge::runKernel(
    this, "tvMultiresBuild", [&]() { model = tetviz::buildHistoricalModel(result.history); });
  if (status != tvKernelBridge::KernelStatus::Ok)
  {
    return 0;
  }
  this->UpdateProgress(0.9);

  // The model: every input point, every tet of the history but the flat ones.
  const tetviz::Id nt = model.numberOfTets();
  std::vector<char> keep(static_cast<std::size_t>(nt), 1);
  vtkIdType flat = 0;
  for (tetviz::Id t = 0; t < nt && refine; ++t)
  {
    const auto& c = model.tets[t];
    if (tetviz::orientationExact(points[c[0]], points[c[1]], points[c[2]], points[c[3]]) == 0)
    {
      keep[t] = 0;
      ++flat;
    }
  }
  if (flat > 0)
  {
    vtkWarningMacro("tvMultiresBuild: " << flat << " tetrahedra of zero volume (on coincident points of the input) "
                                        << "left out of the model");
  }
  output->Initialize();
  auto* pointSet = vtkPointSet::SafeDownCast(input);
  if (pointSet && pointSet->GetPoints())
  {
    output->SetPoints(pointSet->GetPoints());
  }
  else
  {
    output->SetPoints(tvKernelBridge::newPoints(pointBuffer));
  }
  output->GetPointData()->ShallowCopy(input->GetPointData());
  double range[2];
  scalars->GetRange(range, 0);
  const vtkIdType written = tvMultiresModel::setModel(
    output, model, keep, scalars->GetName() ? scalars->GetName() : "", range[0], range[1], n, this->CompactModel != 0);
  tvKernelBridge::addFieldValue(output->GetFieldData(), "tvSeconds", result.seconds);
  tvMultiresModel::addString(output->GetFieldData(), "tvDataFingerprint", tvMultiresModel::dataFingerprint(input, scalars));
  this->NumberOfModelTetrahedra = written;
  this->NumberOfSteps = model.numberOfSteps;
  this->Seconds = result.seconds;
  this->UpdateProgress(1.0);
  return 1;
}
