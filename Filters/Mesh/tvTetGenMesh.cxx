#include "tvTetGenMesh.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/mesh/TetGenMesher.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCleanPolyData.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkStringArray.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#include <string>
#include <vector>

vtkStandardNewMacro(tvTetGenMesh);

namespace bridge = tvKernelBridge;

//------------------------------------------------------------------------------
tvTetGenMesh::tvTetGenMesh()
{
  this->SetNumberOfInputPorts(2);
}

//------------------------------------------------------------------------------
tvTetGenMesh::~tvTetGenMesh() = default;

//------------------------------------------------------------------------------
void tvTetGenMesh::SetSourceData(vtkDataObject* source)
{
  this->SetInputData(1, source);
}

//------------------------------------------------------------------------------
void tvTetGenMesh::SetSourceConnection(vtkAlgorithmOutput* algOutput)
{
  this->SetInputConnection(1, algOutput);
}

//------------------------------------------------------------------------------
int tvTetGenMesh::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  }
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

//------------------------------------------------------------------------------
int tvTetGenMesh::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkDataSet* source = inputVector[1]->GetNumberOfInformationObjects() > 0
    ? vtkDataSet::GetData(inputVector[1])
    : nullptr;
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("missing input or output");
    return 0;
  }
  output->Initialize();
  if (input->GetNumberOfPolys() + input->GetNumberOfStrips() == 0)
  {
    vtkErrorMacro("the input surface has no polygons: a closed triangulated surface is needed");
    return 0;
  }

  // Triangles only, coincident points merged.
  vtkNew<vtkPolyData> surfaceIn;
  surfaceIn->CopyStructure(input);
  vtkNew<vtkTriangleFilter> triangulate;
  triangulate->SetInputData(surfaceIn);
  triangulate->PassVertsOff();
  triangulate->PassLinesOff();
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(triangulate->GetOutputPort());
  clean->PointMergingOn();
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(this->MergeTolerance);
  clean->ConvertPolysToLinesOff(); // degenerate triangles are dropped
  clean->ConvertLinesToPointsOff();
  clean->ConvertStripsToPolysOff();
  clean->Update();
  vtkPolyData* surface = clean->GetOutput();
  this->UpdateProgress(0.05);
  if (this->GetAbortExecute())
  {
    return 1;
  }

  std::vector<tetviz::Id> triangles;
  triangles.reserve(static_cast<std::size_t>(3 * surface->GetNumberOfPolys()));
  {
    auto it = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType npts = 0;
      const vtkIdType* pts = nullptr;
      it->GetCurrentCell(npts, pts);
      if (npts == 3)
      {
        triangles.insert(triangles.end(), pts, pts + 3);
      }
    }
  }
  tetviz::SurfaceView view;
  std::vector<double> pointBuffer;
  bridge::viewPoints(surface->GetPoints(), view.points, pointBuffer);
  view.triangles = triangles.data();
  view.numberOfTriangles = static_cast<tetviz::Id>(triangles.size() / 3);

  tetviz::TetGenOptions options;
  options.radiusEdgeRatio = this->RadiusEdgeRatio;
  options.maxVolume = this->MaxVolume;
  tetviz::TetGenResult result;
  const tetviz::Monitor monitor = bridge::makeMonitor(this, 0.05, source ? 0.8 : 0.95);
  const auto status =
    bridge::runKernel(this, "TetGen meshing", [&]() { result = tetviz::tetgenMesh(view, options, monitor); });
  if (status != bridge::KernelStatus::Ok || this->GetAbortExecute())
  {
    output->Initialize();
    return status == bridge::KernelStatus::Failed ? 0 : 1;
  }

  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (bridge::runKernel(this, "TetGen output", [&]() { grid = bridge::toUnstructuredGrid(result.mesh); }) !=
    bridge::KernelStatus::Ok)
  {
    output->Initialize();
    return 0;
  }
  output->ShallowCopy(grid);
  result.mesh = tetviz::TetMesh(); // release the copy early

  vtkNew<vtkStringArray> switches;
  switches->SetName(SwitchesArrayName());
  switches->InsertNextValue(result.switches);
  output->GetFieldData()->AddArray(switches);
  vtkNew<vtkIdTypeArray> surfacePoints;
  surfacePoints->SetName(SurfacePointsArrayName());
  surfacePoints->InsertNextValue(static_cast<vtkIdType>(result.inputPoints));
  output->GetFieldData()->AddArray(surfacePoints);

  if (source)
  {
    this->UpdateProgress(0.8);
    // Sample the source at the output points.
    vtkNew<vtkPolyData> probePoints;
    probePoints->SetPoints(output->GetPoints());
    vtkSmartPointer<vtkDataSet> sourceCopy = vtk::TakeSmartPointer(source->NewInstance());
    sourceCopy->ShallowCopy(source);
    vtkNew<vtkProbeFilter> probe;
    probe->SetInputData(probePoints);
    probe->SetSourceData(sourceCopy);
    probe->PassPointArraysOff();
    probe->PassCellArraysOff();
    probe->PassFieldArraysOff();
    probe->Update();
    vtkDataSet* probed = probe->GetOutput();
    if (!probed || probed->GetNumberOfPoints() != output->GetNumberOfPoints())
    {
      vtkErrorMacro("probing the source dataset failed");
      output->Initialize();
      return 0;
    }
    output->GetPointData()->ShallowCopy(probed->GetPointData());
    vtkDataArray* mask = output->GetPointData()->GetArray(probe->GetValidPointMaskArrayName());
    if (mask)
    {
      vtkIdType outside = 0;
      for (vtkIdType i = 0; i < mask->GetNumberOfTuples(); ++i)
      {
        outside += mask->GetComponent(i, 0) == 0.0 ? 1 : 0;
      }
      if (outside > 0)
      {
        vtkWarningMacro(<< outside << " of " << mask->GetNumberOfTuples()
                        << " mesh points are outside the source dataset: their interpolated values are 0 "
                           "(see the point-data array "
                        << probe->GetValidPointMaskArrayName() << ")");
      }
    }
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void tvTetGenMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RadiusEdgeRatio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "MaxVolume: " << this->MaxVolume << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
}
