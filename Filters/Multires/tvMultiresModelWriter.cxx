// tvMultiresModelWriter: the progressive model stream (see the header).
#include "tvMultiresModelWriter.h"

#include "tvKernelBridgeInternal.h"
#include "tvMultiresModelInternal.h"

#include "tetviz/multires/ModelStream.h"
#include "tetviz/multires/SelectiveRefinement.h"

#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>

#include <cstdio>
#include <fstream>

vtkStandardNewMacro(tvMultiresModelWriter);

void tvMultiresModelWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "Compact: " << this->Compact << "\n";
  os << indent << "ChunkBytes: " << this->ChunkBytes << "\n";
}

int tvMultiresModelWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

void tvMultiresModelWriter::WriteData()
{
  this->BytesWritten = this->NumberOfFragments = this->NumberOfChunks = this->NumberOfExplicitTets = 0;
  auto* input = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!input)
  {
    vtkErrorMacro("tvMultiresModelWriter: no input");
    return;
  }
  if (this->FileName.empty())
  {
    vtkErrorMacro("tvMultiresModelWriter: no FileName");
    return;
  }
  tvMultiresModel::History h;
  const std::string missing = tvMultiresModel::readHistory(input, h);
  if (!missing.empty())
  {
    vtkErrorMacro("tvMultiresModelWriter: the input is not a multiresolution model: " << missing);
    return;
  }
  auto* name = vtkStringArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("tvScalarArray"));
  const std::string scalarName = name && name->GetNumberOfValues() > 0 ? name->GetValue(0) : std::string();
  vtkDataArray* scalars =
    scalarName.empty() ? input->GetPointData()->GetScalars() : input->GetPointData()->GetArray(scalarName.c_str());
  if (!scalars)
  {
    vtkErrorMacro("tvMultiresModelWriter: the model has no scalar array '" << scalarName << "'");
    return;
  }
  tvKernelBridge::MeshBridge bridge;
  try
  {
    tvKernelBridge::makeMeshView(input, scalars, 0, bridge);
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro("tvMultiresModelWriter: " << e.what());
    return;
  }
  if (!bridge.allTets())
  {
    vtkErrorMacro("tvMultiresModelWriter: the input has cells that are not tetrahedra");
    return;
  }
  std::vector<tetviz::Id> inputIds;
  if (vtkDataArray* ids = input->GetPointData()->GetArray("tvInputPoint"))
  {
    inputIds = tvMultiresModel::idValues(ids);
  }
  tetviz::ModelStreamInfo info;
  info.refinement = h.refinement;
  info.scalarRange = tvMultiresModel::fieldValue(input, "tvRange", 0.0);
  info.diagonal = tvMultiresModel::fieldValue(input, "tvDiagonal", 0.0);
  info.numberOfInputPoints = static_cast<tetviz::Id>(
    tvMultiresModel::fieldValue(input, "tvNumberOfInputPoints", static_cast<double>(input->GetNumberOfPoints())));
  info.scalarName = scalarName.empty() && scalars->GetName() ? scalars->GetName() : scalarName;
  info.dataFingerprint = tvMultiresModel::stringValue(input, "tvDataFingerprint");
  const std::string temp = this->FileName + ".tmp-tvstream";
  try
  {
    const tetviz::FragmentDag dag = tetviz::buildFragmentDag(h.createdBy.data(), h.destroyedBy.data(),
      static_cast<tetviz::Id>(h.createdBy.size()), h.stepAccuracy, h.refinement);
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out)
    {
      throw tetviz::Error("cannot open " + temp + " for writing");
    }
    tetviz::ModelStreamOptions options;
    tetviz::ModelStreamStats stats;
    options.compact = this->Compact;
    options.chunkBytes = static_cast<std::size_t>(this->ChunkBytes);
    options.stats = &stats;
    this->BytesWritten = static_cast<vtkIdType>(tetviz::writeModelStream(out, bridge.view.points, bridge.view.scalars,
      bridge.view.tets, dag, h.stepAccuracy, info, inputIds.empty() ? nullptr : inputIds.data(), options));
    this->NumberOfChunks = static_cast<vtkIdType>(stats.chunks);
    this->NumberOfExplicitTets = static_cast<vtkIdType>(stats.explicitTets);
    out.close();
    if (!out || std::rename(temp.c_str(), this->FileName.c_str()) != 0)
    {
      throw tetviz::Error("cannot write " + this->FileName);
    }
    this->NumberOfFragments = dag.numberOfFragments();
  }
  catch (const tetviz::Error& e)
  {
    std::remove(temp.c_str());
    this->BytesWritten = 0;
    vtkErrorMacro("tvMultiresModelWriter: " << e.what());
  }
}
