// tvMultiresModelReader: the progressive model stream (see the header).
#include "tvMultiresModelReader.h"

#include "tvKernelBridgeInternal.h"
#include "tvMultiresModelInternal.h"

#include "tetviz/multires/ModelStream.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>

#include <algorithm>
#include <fstream>

vtkStandardNewMacro(tvMultiresModelReader);

tvMultiresModelReader::tvMultiresModelReader()
{
  this->SetNumberOfInputPorts(0);
}

void tvMultiresModelReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}

int tvMultiresModelReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->Complete = false;
  this->NumberOfFragmentsRead = this->NumberOfFragmentsInFile = this->BytesRead = 0;
  this->Version = 0;
  output->Initialize();
  std::ifstream in(this->FileName, std::ios::binary);
  if (!in)
  {
    vtkErrorMacro("tvMultiresModelReader: cannot open '" << this->FileName << "'");
    return 0;
  }
  tetviz::StreamedModel s;
  try
  {
    s = tetviz::readModelStream(in);
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro("tvMultiresModelReader: " << this->FileName << ": " << e.what());
    return 0;
  }
  const vtkIdType nv = static_cast<vtkIdType>(s.scalars.size());
  output->SetPoints(tvKernelBridge::newPoints(s.points));
  auto scalars = tvKernelBridge::newDoubleArray(s.info.scalarName.empty() ? "scalars" : s.info.scalarName.c_str(),
    s.scalars);
  output->GetPointData()->SetScalars(scalars);
  output->GetPointData()->AddArray(tvKernelBridge::newIdArray("tvInputPoint", s.inputIds.data(), nv));
  double lo = 0.0, hi = 0.0;
  if (nv > 0)
  {
    lo = *std::min_element(s.scalars.begin(), s.scalars.end());
    hi = *std::max_element(s.scalars.begin(), s.scalars.end());
  }
  tvMultiresModel::setModel(output, s.model, {}, scalars->GetName(), lo, hi, s.info.numberOfInputPoints);
  vtkFieldData* fd = output->GetFieldData();
  if (!s.info.dataFingerprint.empty())
  {
    tvMultiresModel::addString(fd, "tvDataFingerprint", s.info.dataFingerprint);
  }
  tvKernelBridge::addFieldValue(fd, "tvStreamComplete", s.complete ? 1.0 : 0.0);
  tvKernelBridge::addFieldValue(fd, "tvStreamFragments", static_cast<double>(s.fragmentsRead));
  tvKernelBridge::addFieldValue(fd, "tvStreamFragmentsInFile", static_cast<double>(s.fragmentsInFile));
  tvKernelBridge::addFieldValue(fd, "tvStreamVersion", static_cast<double>(s.version));
  this->Complete = s.complete;
  this->NumberOfFragmentsRead = s.fragmentsRead;
  this->NumberOfFragmentsInFile = s.fragmentsInFile;
  this->BytesRead = static_cast<vtkIdType>(s.bytesRead);
  this->Version = static_cast<int>(s.version);
  return 1;
}
