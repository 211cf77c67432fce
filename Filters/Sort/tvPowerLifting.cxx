#include "tvPowerLifting.h"

#include "tvSortInternal.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>

vtkStandardNewMacro(tvPowerLifting);

tvPowerLifting::tvPowerLifting() = default;
tvPowerLifting::~tvPowerLifting() = default;

int tvPowerLifting::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->Projectivity = this->GlobalProjectivity = 0;
  this->Certified = this->Delaunay = false;
  this->Seconds = 0.0;
  this->Message.clear();
  if (!input)
  {
    vtkErrorMacro("no input");
    return 0;
  }
  output->ShallowCopy(input);
  tetviz::LiftingResult L;
  const auto status = tvKernelBridge::runKernel(this, "lifting", [&]() {
    tvKernelBridge::MeshBridge bridge;
    tvKernelBridge::makeMeshView(input, nullptr, 0, bridge);
    if (!bridge.allTets())
      throw tetviz::Error(tvKernelBridge::describeNonTetCells(input, bridge.nonTetCells) +
        "; the lifting needs tetrahedra only (run tvTetrahedralize first)");
    tetviz::LiftingOptions o;
    o.nonConvex = this->NonConvex;
    o.timeLimit = this->TimeLimit;
    tvSort::gridOrigin(input, o.grid); // split from a structured grid: smooth-basis start
    L = tetviz::computeLifting(bridge.view, o, tvKernelBridge::makeMonitor(this));
  });
  if (status == tvKernelBridge::KernelStatus::Failed)
    return 0;
  if (status == tvKernelBridge::KernelStatus::Aborted)
  {
    output->Initialize();
    return 1;
  }
  tvSort::storeLifting(output, L);
  this->Projectivity = tvSort::code(L.projectivity);
  this->GlobalProjectivity = tvSort::code(L.global);
  this->Certified = L.certified;
  this->Delaunay = L.delaunay;
  this->Seconds = L.stats.secondsTotal;
  this->Message = L.message;
  if (L.projectivity == tetviz::Projectivity::NotProjective)
    vtkWarningMacro(<< "the mesh is not projective: " << L.message);
  return 1;
}

void tvPowerLifting::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NonConvex: " << this->NonConvex << "\n";
  os << indent << "TimeLimit: " << this->TimeLimit << "\n";
  os << indent << "Projectivity: " << this->Projectivity << " (global " << this->GlobalProjectivity
     << ", certified " << this->Certified << ")\n";
  os << indent << "Message: " << this->Message << "\n";
}
