#include "tvDatasetReader.h"

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataReader.h"
#include "vtkDataSetReader.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkImageReader2.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkRectilinearGrid.h"
#include "vtkRectilinearGridReader.h"
#include "vtkSLCReader.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridReader.h"
#include "vtkStructuredPointsReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLGenericDataObjectReader.h"
#include "vtkXMLReader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

vtkStandardNewMacro(tvDatasetReader);

namespace
{
namespace fs = std::filesystem;

/// A read failure; the message becomes the reader's error.
struct ReadFailure : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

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

/// Collects the error and warning events of a VTK object (and of its
/// executive), which stops VTK from printing them.
class MessageCatcher : public vtkCommand
{
public:
  static MessageCatcher* New() { return new MessageCatcher; }
  void Execute(vtkObject* caller, unsigned long event, void* callData) override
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
  void Watch(vtkAlgorithm* alg)
  {
    alg->AddObserver(vtkCommand::ErrorEvent, this);
    alg->AddObserver(vtkCommand::WarningEvent, this);
    alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, this);
    alg->GetExecutive()->AddObserver(vtkCommand::WarningEvent, this);
  }
  /// Throws ReadFailure with every error message when there was any.
  void ThrowIfErrors(const std::string& what) const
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
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
  bool Failed = false; // the executive reported a failed request
};

/// Bytes a legacy binary file needs at least for the arrays read from it.
std::uintmax_t legacyPayloadLowerBound(vtkDataSet* ds)
{
  std::uintmax_t bytes = 0;
  auto add = [&bytes](vtkAbstractArray* a) {
    if (!a || !vtkDataArray::SafeDownCast(a))
    {
      return;
    }
    const std::uintmax_t n = static_cast<std::uintmax_t>(a->GetNumberOfValues());
    if (a->GetDataType() == VTK_BIT)
    {
      bytes += (n + 7) / 8;
      return;
    }
    // 64-bit integers may be stored as 32-bit ones: count 4 bytes.
    const int size = a->GetDataTypeSize();
    const bool integral = a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE;
    bytes += n * static_cast<std::uintmax_t>(integral ? std::min(size, 4) : size);
  };
  if (auto* ps = vtkPointSet::SafeDownCast(ds))
  {
    if (ps->GetPoints())
    {
      add(ps->GetPoints()->GetData());
    }
  }
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds))
  {
    add(rg->GetXCoordinates());
    add(rg->GetYCoordinates());
    add(rg->GetZCoordinates());
  }
  for (vtkDataSetAttributes* attrs : { static_cast<vtkDataSetAttributes*>(ds->GetPointData()),
         static_cast<vtkDataSetAttributes*>(ds->GetCellData()) })
  {
    for (int i = 0; i < attrs->GetNumberOfArrays(); ++i)
    {
      add(attrs->GetAbstractArray(i));
    }
  }
  if (auto* ug = vtkUnstructuredGrid::SafeDownCast(ds))
  {
    bytes += 4u * static_cast<std::uintmax_t>(ug->GetNumberOfCells()); // cell types
    if (ug->GetCells())
    {
      bytes += 4u * static_cast<std::uintmax_t>(ug->GetCells()->GetNumberOfConnectivityIds());
    }
  }
  if (auto* pd = vtkPolyData::SafeDownCast(ds))
  {
    for (vtkCellArray* ca : { pd->GetVerts(), pd->GetLines(), pd->GetPolys(), pd->GetStrips() })
    {
      if (ca)
      {
        bytes += 4u * static_cast<std::uintmax_t>(ca->GetNumberOfConnectivityIds());
      }
    }
  }
  return bytes;
}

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
struct tvDatasetReader::Internals
{
  vtkSmartPointer<vtkDataSet> Data; // result of the last read (null: failed)
  std::string Error;                // message of the last failed read
  bool Valid = false;               // a read was attempted since the last RequestData
  vtkTimeStamp ReadTime;

  vtkSmartPointer<vtkDataSet> Read(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadPLOT3D(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadLegacy(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadXML(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadSLC(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadRaw(tvDatasetReader* self);
  static void ForwardWarnings(tvDatasetReader* self, const MessageCatcher& catcher);
};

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
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadPLOT3D(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  if (extensionOf(self->FileName) == ".q")
  {
    throw ReadFailure(file +
      " is a PLOT3D solution (q) file: set FileName to the grid (xyz) file and QFileName to this one");
  }
  std::string q = self->QFileName ? self->QFileName : "";
  if (!q.empty())
  {
    if (!isRegularFile(q))
    {
      throw ReadFailure("PLOT3D solution file not found: " + q);
    }
  }
  else
  {
    q = DefaultQFileName(file);
    if (q.empty() || !isRegularFile(q))
    {
      vtkWarningWithObjectMacro(self, << "no PLOT3D solution file " << (q.empty() ? "(no 'xyz' in the name)" : q)
                                      << " for " << file << ": reading the grid only");
      q.clear();
    }
  }

  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(file.c_str());
  if (!q.empty())
  {
    reader->SetQFileName(q.c_str());
  }
  reader->AutoDetectFormatOn();
  reader->SetScalarFunctionNumber(self->ScalarFunctionNumber);
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the PLOT3D reader failed on " + file + (q.empty() ? "" : " + " + q) + ":");
  ForwardWarnings(self, *catcher);

  vtkMultiBlockDataSet* mb = reader->GetOutput();
  if (!mb || mb->GetNumberOfBlocks() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " holds no grid");
  }
  if (mb->GetNumberOfBlocks() > 1)
  {
    vtkWarningWithObjectMacro(
      self, << file << " holds " << mb->GetNumberOfBlocks() << " grids: only the first is read");
  }
  auto* grid = vtkStructuredGrid::SafeDownCast(mb->GetBlock(0));
  if (!grid || grid->GetNumberOfPoints() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " gave an empty first grid");
  }
  if (!q.empty() && self->ScalarFunctionNumber >= 0 && !grid->GetPointData()->GetScalars())
  {
    throw ReadFailure("the PLOT3D reader computed no scalars for function number " +
      std::to_string(self->ScalarFunctionNumber) + " on " + q);
  }
  vtkSmartPointer<vtkStructuredGrid> out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->ShallowCopy(grid);
  return out;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadLegacy(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  // The type is in the header; vtkDataSetReader's own sub-readers would not
  // let us see their errors, so the matching reader is created here.
  vtkNew<vtkDataSetReader> probe;
  probe->SetFileName(file.c_str());
  vtkNew<MessageCatcher> probeCatcher;
  probeCatcher->Watch(probe);
  const int type = probe->ReadOutputType();
  probeCatcher->ThrowIfErrors(file + " is not a readable legacy VTK file:");
  vtkSmartPointer<vtkDataReader> reader;
  switch (type)
  {
    case VTK_POLY_DATA:
      reader = vtkSmartPointer<vtkPolyDataReader>::New();
      break;
    case VTK_STRUCTURED_POINTS:
    case VTK_IMAGE_DATA:
      reader = vtkSmartPointer<vtkStructuredPointsReader>::New();
      break;
    case VTK_STRUCTURED_GRID:
      reader = vtkSmartPointer<vtkStructuredGridReader>::New();
      break;
    case VTK_RECTILINEAR_GRID:
      reader = vtkSmartPointer<vtkRectilinearGridReader>::New();
      break;
    case VTK_UNSTRUCTURED_GRID:
      reader = vtkSmartPointer<vtkUnstructuredGridReader>::New();
      break;
    default:
      throw ReadFailure(file + " is not a legacy VTK dataset file (unrecognized or unsupported DATASET type)");
  }
  reader->SetFileName(file.c_str());
  reader->ReadAllScalarsOn();
  reader->ReadAllVectorsOn();
  reader->ReadAllNormalsOn();
  reader->ReadAllTensorsOn();
  reader->ReadAllColorScalarsOn();
  reader->ReadAllTCoordsOn();
  reader->ReadAllFieldsOn();
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the legacy VTK reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds)
  {
    throw ReadFailure(file + " gave no dataset");
  }
  // Truncated binary data only raise a generic warning inside VTK: compare the
  // bytes the arrays need with the file size.
  if (reader->GetFileType() == VTK_BINARY)
  {
    const std::uintmax_t need = legacyPayloadLowerBound(ds);
    const std::uintmax_t have = fileSize(file);
    if (have < need)
    {
      throw ReadFailure(file + " is truncated: its arrays need at least " + std::to_string(need) +
        " bytes, the file has " + std::to_string(have));
    }
  }
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadXML(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  // The generic reader finds the type; the actual reader is created here so
  // that its errors are observed too (the generic one's inner reader is not).
  vtkNew<vtkXMLGenericDataObjectReader> probe;
  vtkNew<MessageCatcher> probeCatcher;
  probeCatcher->Watch(probe);
  bool parallel = false;
  const int type = probe->ReadOutputType(file.c_str(), parallel);
  probeCatcher->ThrowIfErrors(file + " is not a readable VTK XML file:");
  vtkSmartPointer<vtkXMLReader> reader = vtkXMLGenericDataObjectReader::CreateReader(type, parallel);
  if (!reader || type < 0)
  {
    throw ReadFailure(file + " is not a VTK XML dataset file (unrecognized type)");
  }
  reader->SetFileName(file.c_str());
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the VTK XML reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  vtkDataObject* obj = reader->GetOutputDataObject(0);
  auto* ds = vtkDataSet::SafeDownCast(obj);
  if (!ds)
  {
    throw ReadFailure(file + " holds " + (obj ? obj->GetClassName() : std::string("nothing")) +
      ", not a single vtkDataSet");
  }
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadSLC(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  vtkNew<vtkSLCReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the SLC reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadRaw(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  vtkNew<vtkImageData> probe;
  const int typeSize = vtkDataArray::GetDataTypeSize(self->RawScalarType);
  if (typeSize <= 0 || self->RawScalarType == VTK_BIT || self->RawScalarType == VTK_STRING ||
    self->RawScalarType > VTK_UNSIGNED_LONG_LONG)
  {
    throw ReadFailure("RawScalarType " + std::to_string(self->RawScalarType) + " is not a numeric VTK type");
  }
  const std::uintmax_t voxelBytes = static_cast<std::uintmax_t>(typeSize) * self->RawNumberOfComponents;
  const std::uintmax_t size = fileSize(file);
  const std::uintmax_t header = static_cast<std::uintmax_t>(self->RawHeaderSize);
  if (size <= header)
  {
    throw ReadFailure(file + " has " + std::to_string(size) + " bytes: nothing after the " +
      std::to_string(header) + "-byte header");
  }
  int dims[3] = { self->RawDimensions[0], self->RawDimensions[1], self->RawDimensions[2] };
  if (dims[0] == 0 && dims[1] == 0 && dims[2] == 0)
  {
    const std::uintmax_t data = size - header;
    const std::uintmax_t count = data / voxelBytes;
    std::uintmax_t n = static_cast<std::uintmax_t>(std::llround(std::cbrt(static_cast<double>(count))));
    bool cube = false;
    for (std::uintmax_t c = (n > 0 ? n - 1 : 0); c <= n + 1 && !cube; ++c)
    {
      if (c * c * c == count)
      {
        n = c;
        cube = true;
      }
    }
    if (data % voxelBytes != 0 || !cube || n < 1)
    {
      throw ReadFailure("cannot infer the dimensions of the raw volume " + file + ": " + std::to_string(data) +
        " bytes of " + std::to_string(voxelBytes) + "-byte voxels is not a cube n^3 (set RawDimensions)");
    }
    dims[0] = dims[1] = dims[2] = static_cast<int>(n);
  }
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    throw ReadFailure("RawDimensions must be positive (or all 0 to infer a cube)");
  }
  const std::uintmax_t need =
    header + voxelBytes * static_cast<std::uintmax_t>(dims[0]) * dims[1] * static_cast<std::uintmax_t>(dims[2]);
  if (size < need)
  {
    throw ReadFailure("the raw volume " + file + " is truncated: " + std::to_string(dims[0]) + "x" +
      std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " voxels need " + std::to_string(need) +
      " bytes, the file has " + std::to_string(size));
  }
  if (size > need)
  {
    vtkWarningWithObjectMacro(self, << file << " has " << (size - need) << " bytes after the " << dims[0] << "x"
                                    << dims[1] << "x" << dims[2] << " voxels; they are ignored");
  }

  vtkNew<vtkImageReader2> reader;
  reader->SetFileName(file.c_str());
  reader->SetFileDimensionality(3);
  reader->SetDataScalarType(self->RawScalarType);
  reader->SetNumberOfScalarComponents(self->RawNumberOfComponents);
  reader->SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1);
  reader->SetHeaderSize(static_cast<unsigned long>(header));
  reader->SetDataSpacing(self->RawSpacing);
  reader->SetDataOrigin(self->RawOrigin);
  if (self->RawBigEndian)
  {
    reader->SetDataByteOrderToBigEndian();
  }
  else
  {
    reader->SetDataByteOrderToLittleEndian();
  }
  reader->FileLowerLeftOn();
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the raw reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(reader->GetOutput());
  if (vtkDataArray* scalars = out->GetPointData()->GetScalars())
  {
    scalars->SetName("scalars"); // vtkImageReader2 calls it "ImageFile"
  }
  return out;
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
