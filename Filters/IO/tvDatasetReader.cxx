#include "tvDatasetReader.h"

#include "tvDatasetReaderInternal.h"

// header-only private bridge of TetViz::FiltersMesh (VTK and kernel headers only)
#include "../Mesh/tvKernelBridgeInternal.h"

#include "vtkAlgorithm.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

vtkStandardNewMacro(tvDatasetReader);

namespace tvDatasetReaderDetail
{
namespace fs = std::filesystem;

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string extensionOf(const char* fileName)
{
  return fileName ? lower(fs::path(fileName).extension().string()) : std::string();
}

bool isRegularFile(const std::string& f)
{
  std::error_code ec;
  return fs::is_regular_file(f, ec);
}

std::uintmax_t fileSize(const std::string& f)
{
  std::error_code ec;
  const auto s = fs::file_size(f, ec);
  return ec ? 0 : s;
}

//------------------------------------------------------------------------------
void MessageCatcher::Execute(vtkObject* caller, unsigned long event, void* callData)
{
  std::string text = callData ? static_cast<const char*>(callData) : "";
  // "ERROR: In file, line N\nvtkClass (0x...): message\n\n" -> "message"
  const std::size_t p = text.find("): ");
  if (p != std::string::npos)
  {
    text = text.substr(p + 3);
  }
  // Messages may quote file contents: keep them printable and short.
  for (char& c : text)
  {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x80 || (u < 0x20 && c != '\n'))
    {
      c = '?';
    }
  }
  if (text.size() > 400)
  {
    text = text.substr(0, 400) + "...";
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
  {
    text.pop_back();
  }
  const bool isError = event == vtkCommand::ErrorEvent;
  // The executive's "Algorithm X returned failure for request: <dump>" only
  // says that the reader failed: count it, do not repeat it.
  if (isError && vtkExecutive::SafeDownCast(caller) && text.find("returned failure") != std::string::npos)
  {
    this->Failed = true;
    return;
  }
  auto& list = isError ? this->Errors : this->Warnings;
  if (std::find(list.begin(), list.end(), text) == list.end())
  {
    list.push_back(text);
  }
}

void MessageCatcher::Watch(vtkAlgorithm* alg)
{
  alg->AddObserver(vtkCommand::ErrorEvent, this);
  alg->AddObserver(vtkCommand::WarningEvent, this);
  alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, this);
  alg->GetExecutive()->AddObserver(vtkCommand::WarningEvent, this);
}

void MessageCatcher::ThrowIfErrors(const std::string& what) const
{
  if (this->Errors.empty() && !this->Failed)
  {
    return;
  }
  std::string msg = what;
  if (this->Errors.empty())
  {
    msg += " the reader reported a failure";
  }
  for (const auto& e : this->Errors)
  {
    msg += "\n  " + e;
  }
  throw ReadFailure(msg);
}
} // namespace tvDatasetReaderDetail

namespace
{
namespace fs = std::filesystem;
using tvDatasetReaderDetail::extensionOf;
using tvDatasetReaderDetail::isRegularFile;
using tvDatasetReaderDetail::lower;
using tvDatasetReaderDetail::ReadFailure;

std::string pointArrayNames(vtkDataSet* ds)
{
  std::string names;
  vtkPointData* pd = ds->GetPointData();
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    const char* n = pd->GetArrayName(i);
    names += (i ? ", " : "") + std::string(n ? n : "(unnamed)");
  }
  return names.empty() ? std::string("none") : names;
}
} // namespace

//------------------------------------------------------------------------------
void tvDatasetReader::Internals::ForwardWarnings(tvDatasetReader* self, const MessageCatcher& catcher)
{
  for (const auto& w : catcher.Warnings)
  {
    vtkWarningWithObjectMacro(self, << w);
  }
}

//------------------------------------------------------------------------------
tvDatasetReader::tvDatasetReader()
  : RawScalarType(VTK_UNSIGNED_CHAR)
  , Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

tvDatasetReader::~tvDatasetReader()
{
  this->SetFileName(nullptr);
  this->SetQFileName(nullptr);
  this->SetScalarArrayName(nullptr);
}

//------------------------------------------------------------------------------
int tvDatasetReader::GetFormatFromFileName(const char* fileName)
{
  const std::string ext = extensionOf(fileName);
  if (ext == ".bin" || ext == ".xyz" || ext == ".q")
  {
    return PLOT3D_FORMAT;
  }
  if (ext == ".vtk")
  {
    return LEGACY_VTK_FORMAT;
  }
  static const char* const xml[] = { ".vti", ".vtu", ".vtp", ".vts", ".vtr", ".pvti", ".pvtu", ".pvtp", ".pvts",
    ".pvtr" };
  for (const char* x : xml)
  {
    if (ext == x)
    {
      return XML_VTK_FORMAT;
    }
  }
  if (ext == ".slc")
  {
    return SLC_FORMAT;
  }
  if (ext == ".raw")
  {
    return RAW_FORMAT;
  }
  return UNKNOWN_FORMAT;
}

const char* tvDatasetReader::GetFormatName(int format)
{
  switch (format)
  {
    case PLOT3D_FORMAT:
      return "PLOT3D";
    case LEGACY_VTK_FORMAT:
      return "legacy VTK";
    case XML_VTK_FORMAT:
      return "VTK XML";
    case SLC_FORMAT:
      return "SLC";
    case RAW_FORMAT:
      return "raw";
    default:
      return "unknown";
  }
}

std::string tvDatasetReader::DefaultQFileName(const std::string& xyzFileName)
{
  const fs::path p(xyzFileName);
  std::string base = p.filename().string();
  const std::size_t at = lower(base).rfind("xyz");
  if (at == std::string::npos)
  {
    return std::string();
  }
  base.replace(at, 3, "q");
  return (p.parent_path() / base).string();
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::Read(tvDatasetReader* self)
{
  if (!self->FileName || !*self->FileName)
  {
    throw ReadFailure("no FileName set");
  }
  const std::string file = self->FileName;
  if (!isRegularFile(file))
  {
    throw ReadFailure("file not found: " + file);
  }
  vtkSmartPointer<vtkDataSet> data;
  switch (GetFormatFromFileName(self->FileName))
  {
    case PLOT3D_FORMAT:
      data = this->ReadPLOT3D(self);
      break;
    case LEGACY_VTK_FORMAT:
      data = this->ReadLegacy(self);
      break;
    case XML_VTK_FORMAT:
      data = this->ReadXML(self);
      break;
    case SLC_FORMAT:
      data = this->ReadSLC(self);
      break;
    case RAW_FORMAT:
      data = this->ReadRaw(self);
      break;
    default:
    {
      const std::string ext = extensionOf(self->FileName);
      throw ReadFailure("unknown file extension '" + ext + "' of " + file +
        " (supported: PLOT3D .bin .xyz, legacy .vtk, XML .vti .vtu .vtp .vts .vtr, .slc, .raw)");
    }
  }
  if (!data || data->GetNumberOfPoints() == 0)
  {
    throw ReadFailure(file + " gave an empty dataset (no points): the file is corrupt or not a " +
      GetFormatName(GetFormatFromFileName(self->FileName)) + " dataset");
  }
  // What VTK's readers accept is not always safe to index: check cell arrays,
  // ids, coordinates and array sizes before any filter sees them (issue 16).
  try
  {
    tvKernelBridge::checkDataSet(data);
  }
  catch (const tetviz::InputError& e)
  {
    const std::string what = e.what();
    const std::size_t n = std::strlen(tetviz::kInputErrorPrefix);
    throw ReadFailure(file + " is corrupt: " + (what.rfind(tetviz::kInputErrorPrefix, 0) == 0 ? what.substr(n) : what));
  }
  if (self->ScalarArrayName && *self->ScalarArrayName)
  {
    if (!data->GetPointData()->GetArray(self->ScalarArrayName))
    {
      throw ReadFailure(std::string("no point array named '") + self->ScalarArrayName + "' in " + file +
        " (point arrays: " + pointArrayNames(data) + ")");
    }
    data->GetPointData()->SetActiveScalars(self->ScalarArrayName);
  }
  return data;
}

//------------------------------------------------------------------------------
bool tvDatasetReader::ReadIfNeeded()
{
  Internals& in = *this->Internal;
  if (in.Valid && in.ReadTime.GetMTime() > this->GetMTime())
  {
    return in.Data != nullptr;
  }
  in.Data = nullptr;
  in.Error.clear();
  try
  {
    in.Data = in.Read(this);
  }
  catch (const std::exception& e)
  {
    in.Data = nullptr;
    in.Error = e.what();
  }
  in.Valid = true;
  in.ReadTime.Modified();
  return in.Data != nullptr;
}

//------------------------------------------------------------------------------
int tvDatasetReader::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int tvDatasetReader::RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* current = outInfo->Get(vtkDataObject::DATA_OBJECT());
  vtkSmartPointer<vtkDataObject> wanted;
  if (this->ReadIfNeeded())
  {
    vtkDataSet* data = this->Internal->Data;
    if (!current || std::strcmp(current->GetClassName(), data->GetClassName()) != 0)
    {
      wanted.TakeReference(data->NewInstance());
    }
  }
  else if (!current)
  {
    // The read failed: RequestData reports it; meanwhile an empty placeholder.
    wanted = vtkSmartPointer<vtkUnstructuredGrid>::New();
  }
  if (wanted)
  {
    outInfo->Set(vtkDataObject::DATA_OBJECT(), wanted);
  }
  return 1;
}

//------------------------------------------------------------------------------
int tvDatasetReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!this->ReadIfNeeded())
  {
    return 1; // reported by RequestData
  }
  vtkDataSet* data = this->Internal->Data;
  int ext[6];
  bool structured = true;
  if (auto* img = vtkImageData::SafeDownCast(data))
  {
    img->GetExtent(ext);
    outInfo->Set(vtkDataObject::ORIGIN(), img->GetOrigin(), 3);
    outInfo->Set(vtkDataObject::SPACING(), img->GetSpacing(), 3);
  }
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(data))
  {
    rg->GetExtent(ext);
  }
  else if (auto* sg = vtkStructuredGrid::SafeDownCast(data))
  {
    sg->GetExtent(ext);
  }
  else
  {
    structured = false;
  }
  if (structured)
  {
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext, 6);
  }
  return 1;
}

//------------------------------------------------------------------------------
int tvDatasetReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkDataSet* output = vtkDataSet::GetData(outputVector);
  const bool ok = this->ReadIfNeeded();
  Internals& in = *this->Internal;
  if (!ok || !output)
  {
    if (output)
    {
      output->Initialize();
    }
    vtkErrorMacro(<< (ok ? std::string("no output data object") : in.Error));
    in.Valid = false;
    return 0;
  }
  if (std::strcmp(output->GetClassName(), in.Data->GetClassName()) != 0)
  {
    vtkErrorMacro("internal error: output is a " << output->GetClassName() << ", the file holds a "
                                                  << in.Data->GetClassName());
    in.Valid = false;
    return 0;
  }
  output->ShallowCopy(in.Data);
  // The output holds the data now; drop ours (a later request re-reads).
  in.Data = nullptr;
  in.Valid = false;
  return 1;
}

//------------------------------------------------------------------------------
void tvDatasetReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Format: " << GetFormatName(this->GetFormat()) << "\n";
  os << indent << "QFileName: " << (this->QFileName ? this->QFileName : "(derived)") << "\n";
  os << indent << "ScalarFunctionNumber: " << this->ScalarFunctionNumber << "\n";
  os << indent << "ScalarArrayName: " << (this->ScalarArrayName ? this->ScalarArrayName : "(none)") << "\n";
  os << indent << "RawDimensions: " << this->RawDimensions[0] << " " << this->RawDimensions[1] << " "
     << this->RawDimensions[2] << "\n";
  os << indent << "RawScalarType: " << this->RawScalarType << "\n";
  os << indent << "RawNumberOfComponents: " << this->RawNumberOfComponents << "\n";
  os << indent << "RawHeaderSize: " << this->RawHeaderSize << "\n";
  os << indent << "RawBigEndian: " << this->RawBigEndian << "\n";
  os << indent << "RawSpacing: " << this->RawSpacing[0] << " " << this->RawSpacing[1] << " " << this->RawSpacing[2]
     << "\n";
  os << indent << "RawOrigin: " << this->RawOrigin[0] << " " << this->RawOrigin[1] << " " << this->RawOrigin[2]
     << "\n";
}
