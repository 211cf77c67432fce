// tvTetraRefine: simplification by Delaunay refinement (see the header).
#include "tvTetraRefine.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/mesh/Geometry.h"

#include "tetviz/simplify/Refinement.h"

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
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <vector>

vtkStandardNewMacro(tvTetraRefine);

tvTetraRefine::tvTetraRefine()
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void tvTetraRefine::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaximumError: " << this->MaximumError << "%\n";
  os << indent << "MaximumWarping: " << this->MaximumWarping << "%\n";
  os << indent << "Blocks: " << this->Blocks[0] << " " << this->Blocks[1] << " " << this->Blocks[2] << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

int tvTetraRefine::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int tvTetraRefine::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->AchievedError = this->AchievedWarping = this->Seconds = 0.0;
  this->NumberOfVertices = this->NumberOfTetrahedra = 0;
  if (!input || !output)
  {
    vtkErrorMacro("tvTetraRefine: no input");
    return 0;
  }
  if (!(this->MaximumError >= 0.0) || !(this->MaximumWarping >= 0.0) || !std::isfinite(this->MaximumError) ||
    !std::isfinite(this->MaximumWarping))
  {
    vtkErrorMacro("tvTetraRefine: MaximumError and MaximumWarping must be finite percentages >= 0 (got "
      << this->MaximumError << ", " << this->MaximumWarping << ")");
    return 0;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  const auto scalarInput = tvKernelBridge::checkScalarInput(this, "tvTetraRefine", input, scalars, 0, "to refine by");
  if (scalarInput != tvKernelBridge::ScalarInput::Ok)
  {
    return scalarInput == tvKernelBridge::ScalarInput::EmptyPiece ? 1 : 0; // an empty piece: empty output
  }
  const vtkIdType n = input->GetNumberOfPoints();

  // domain, grid and points
  tetviz::RefinementInput in;
  std::vector<double> pointBuffer;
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
    in.domain = tetviz::RefinementDomain::Curvilinear; // not affine in (i,j,k) in general
    rg->GetDimensions(dims);
  }
  else
  {
    in.domain = tetviz::RefinementDomain::Scattered;
  }
  in.gridDims = { { dims[0], dims[1], dims[2] } };
  tvKernelBridge::viewDataSetPoints(input, in.points, pointBuffer);
  std::vector<double> scalarBuffer;
  tetviz::SimplifyOptions options;
  options.maxError = this->MaximumError / 100.0;
  options.maxWarping = this->MaximumWarping / 100.0;
  options.recordHistory = false;
  tetviz::SimplifiedMesh result;
  const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this, 0.0, 0.95);
  const bool blocks = this->Blocks[0] > 1 || this->Blocks[1] > 1 || this->Blocks[2] > 1;
  const auto status = tvKernelBridge::runKernel(this, "tvTetraRefine", [&]() {
    tvKernelBridge::viewScalars(scalars, 0, in.scalars, scalarBuffer);
    if (blocks)
    {
      tetviz::BlockDecomposition b;
      b.blocks = { { this->Blocks[0], this->Blocks[1], this->Blocks[2] } };
      b.threads = this->NumberOfThreads;
      result = tetviz::refineDelaunayInBlocks(in, options, b, monitor);
    }
    else
    {
      result = tetviz::refineDelaunay(in, options, monitor);
    }
  });
  if (status != tvKernelBridge::KernelStatus::Ok)
  {
    return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
  }

  // output: the used points, renumbered; every point array gathered
  const std::vector<tetviz::Id>& used = result.vertices;
  const vtkIdType nv = static_cast<vtkIdType>(used.size());
  std::vector<tetviz::Id> newId(static_cast<std::size_t>(n), -1);
  std::vector<double> xyz(static_cast<std::size_t>(3 * nv));
  for (vtkIdType v = 0; v < nv; ++v)
  {
    newId[static_cast<std::size_t>(used[static_cast<std::size_t>(v)])] = v;
    for (int c = 0; c < 3; ++c)
      xyz[static_cast<std::size_t>(3 * v + c)] = in.points.coord(used[static_cast<std::size_t>(v)], c);
  }
  // A grid whose physical points coincide (Blunt Fin's grid lines (i,0,0)
  // and (i,1,0)) gives tets that are flat in physical space once both copies
  // are vertices; the input's own tets there are flat too. They hold no
  // volume: RemoveFlatTetrahedra (default on) leaves them out, with a warning.
  std::vector<tetviz::Id> tets;
  tets.reserve(4 * result.tets.size());
  vtkIdType flat = 0;
  for (const auto& t : result.tets)
  {
    if (this->RemoveFlatTetrahedra &&
      tetviz::orientationExact(in.points[t[0]], in.points[t[1]], in.points[t[2]], in.points[t[3]]) == 0)
    {
      ++flat;
      continue;
    }
    for (tetviz::Id id : t)
      tets.push_back(newId[static_cast<std::size_t>(id)]);
  }
  if (flat > 0)
  {
    vtkWarningMacro("tvTetraRefine: " << flat << " tetrahedra of zero volume (on coincident points of the input) "
                                      << "left out of the output");
  }
  this->NumberOfFlatTetrahedraRemoved = flat;
  output->SetPoints(tvKernelBridge::newPoints(xyz));
  tvKernelBridge::setTets(output, tets);
  tvKernelBridge::gatherAttributes(input->GetPointData(), output->GetPointData(), used.data(), nv);
  output->GetPointData()->AddArray(tvKernelBridge::newIdArray("tvInputPointId", used));

  this->AchievedError = result.maxError;
  this->AchievedWarping = result.maxWarping;
  this->NumberOfVertices = nv;
  this->NumberOfTetrahedra = static_cast<vtkIdType>(tets.size() / 4);
  this->Seconds = result.seconds;
  vtkFieldData* fd = output->GetFieldData();
  tvKernelBridge::addFieldValue(fd, "tvMaxError", result.maxError);
  tvKernelBridge::addFieldValue(fd, "tvMaxWarping", result.maxWarping);
  tvKernelBridge::addFieldValue(fd, "tvMaxErrorPercent", 100.0 * result.maxError);
  tvKernelBridge::addFieldValue(fd, "tvMaxWarpingPercent", 100.0 * result.maxWarping);
  tvKernelBridge::addFieldValue(fd, "tvNumberOfVertices", static_cast<double>(nv));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfTetrahedra", static_cast<double>(tets.size() / 4));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfFlatTetrahedraRemoved", static_cast<double>(flat));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfInputPoints", static_cast<double>(n));
  tvKernelBridge::addFieldValue(fd, "tvSeconds", result.seconds);
  this->UpdateProgress(1.0);
  return 1;
}
