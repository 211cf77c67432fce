// tvMultiresExtract: uniform level-of-detail extraction (see the header).
#include "tvMultiresExtract.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/multires/HistoricalModel.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(tvMultiresExtract);

struct tvMultiresExtract::Cache
{
  vtkUnstructuredGrid* input = nullptr;
  vtkMTimeType mtime = 0;
  tvKernelBridge::MeshBridge bridge;
  tetviz::LevelOfDetail lod;
  std::vector<tetviz::Id> newId; // -1, or the output id of a model point (reset after each use)
  std::vector<tetviz::Id> ids, used, tets;
};

tvMultiresExtract::tvMultiresExtract()
  : State(new Cache)
{
}

tvMultiresExtract::~tvMultiresExtract() = default;

void tvMultiresExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Error: " << this->Error << " %\n";
  os << indent << "MaximumNumberOfTets: " << this->MaximumNumberOfTets << "\n";
}

int tvMultiresExtract::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

int tvMultiresExtract::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->LevelError = this->ExtractSeconds = 0.0;
  this->NumberOfOutputTetrahedra = this->NumberOfOutputVertices = 0;
  if (!input || !output)
  {
    vtkErrorMacro("tvMultiresExtract: no input");
    return 0;
  }
  if (!(this->Error >= 0.0 && this->Error <= 100.0))
  {
    vtkErrorMacro("tvMultiresExtract: accuracy " << this->Error << " % out of range [0, 100]");
    return 0;
  }
  if (this->MaximumNumberOfTets < 0)
  {
    vtkErrorMacro("tvMultiresExtract: MaximumNumberOfTets " << this->MaximumNumberOfTets << " < 0");
    return 0;
  }
  if (input->GetNumberOfPoints() == 0 && input->GetNumberOfCells() == 0)
  {
    // An empty piece (a rank without data under MPI): an empty output, no error.
    return 1;
  }
  Cache& c = *this->State;
  vtkDataArray* born = input->GetCellData()->GetArray("tvBorn");
  vtkDataArray* dies = input->GetCellData()->GetArray("tvDies");
  const vtkMTimeType mtime = std::max(
    input->GetMTime(), std::max(born ? born->GetMTime() : 0, dies ? dies->GetMTime() : 0));
  if (c.input != input || c.mtime != mtime || c.lod.empty())
  {
    c.input = nullptr;
    c.lod.clear();
    if (!born || !dies || born->GetNumberOfTuples() != input->GetNumberOfCells() ||
      dies->GetNumberOfTuples() != input->GetNumberOfCells())
    {
      vtkErrorMacro("tvMultiresExtract: the input is not a multiresolution model (no tvBorn/tvDies cell arrays; "
                    "build one with tvMultiresBuild or `tetviz multires build`)");
      return 0;
    }
    try
    {
      tvKernelBridge::makeMeshView(input, nullptr, 0, c.bridge);
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro("tvMultiresExtract: " << e.what());
      return 0;
    }
    if (!c.bridge.allTets())
    {
      vtkErrorMacro("tvMultiresExtract: the input is not a multiresolution model (it has cells that are not "
                    "tetrahedra: "
        << tvKernelBridge::describeNonTetCells(input, c.bridge.nonTetCells) << ")");
      return 0;
    }
    const vtkIdType nc = input->GetNumberOfCells();
    std::vector<double> b(static_cast<std::size_t>(nc)), d(static_cast<std::size_t>(nc));
    for (vtkIdType i = 0; i < nc; ++i)
    {
      b[i] = born->GetComponent(i, 0);
      d[i] = dies->GetComponent(i, 0);
      if (d[i] >= VTK_DOUBLE_MAX)
        d[i] = std::numeric_limits<double>::infinity();
    }
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      c.lod.build(b.data(), d.data(), nc, tvKernelBridge::makeMonitor(this, 0.0, 0.5));
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
    }
    c.newId.assign(static_cast<std::size_t>(input->GetNumberOfPoints()), -1);
    c.input = input;
    c.mtime = mtime;
    ++this->NumberOfSearchStructureBuilds;
  }

  const auto start = std::chrono::steady_clock::now();
  double mu = this->Error / 100.0;
  if (this->MaximumNumberOfTets > 0)
  {
    double budget = 0.0;
    const auto status = tvKernelBridge::runKernel(
      this, "tvMultiresExtract", [&]() { budget = c.lod.finestWithin(this->MaximumNumberOfTets); });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      return 0;
    }
    mu = std::max(mu, budget);
  }
  const tetviz::TetsView& modelTets = c.bridge.view.tets;
  c.ids.clear();
  c.lod.visit(mu, [&c](const tetviz::Id* ids, tetviz::Id k) { c.ids.insert(c.ids.end(), ids, ids + k); });
  const std::size_t k = c.ids.size();
  c.tets.resize(4 * k);
  c.used.clear();
  for (std::size_t i = 0; i < k; ++i)
  {
    const tetviz::Id* t = modelTets[c.ids[i]];
    for (int j = 0; j < 4; ++j)
    {
      tetviz::Id& id = c.newId[static_cast<std::size_t>(t[j])];
      if (id < 0)
      {
        id = static_cast<tetviz::Id>(c.used.size());
        c.used.push_back(t[j]);
      }
      c.tets[4 * i + j] = id;
    }
  }
  for (tetviz::Id p : c.used)
  {
    c.newId[static_cast<std::size_t>(p)] = -1;
  }
  const vtkIdType nu = static_cast<vtkIdType>(c.used.size());
  output->Initialize();
  vtkNew<vtkPoints> points;
  points->SetData(
    vtkDataArray::SafeDownCast(tvKernelBridge::copyTuples(input->GetPoints()->GetData(), c.used.data(), nu)));
  output->SetPoints(points);
  tvKernelBridge::setTets(output, c.tets);
  tvKernelBridge::gatherAttributes(input->GetPointData(), output->GetPointData(), c.used.data(), nu);
  output->GetPointData()->AddArray(tvKernelBridge::newIdArray("tvModelPoint", c.used.data(), nu));
  this->ExtractSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  vtkFieldData* fd = output->GetFieldData();
  tvKernelBridge::addFieldValue(fd, "tvError", mu);
  tvKernelBridge::addFieldValue(fd, "tvErrorPercent", 100.0 * mu);
  tvKernelBridge::addFieldValue(fd, "tvNumberOfVertices", static_cast<double>(nu));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfTetrahedra", static_cast<double>(k));
  this->LevelError = mu;
  this->NumberOfOutputTetrahedra = static_cast<vtkIdType>(k);
  this->NumberOfOutputVertices = nu;
  this->UpdateProgress(1.0);
  return 1;
}
