// tvDatasetReader's VTK readers: legacy .vtk files through the vtkDataReader
// subclass their header names (all attributes, truncated binary files
// detected), and VTK XML files through the reader
// vtkXMLGenericDataObjectReader picks (composite files rejected).
#include "tvDatasetReaderInternal.h"
#include "tvLegacyScanInternal.h"

#include "vtkAbstractArray.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataReader.h"
#include "vtkDataSetReader.h"
#include "vtkInformationDoubleKey.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationIdTypeKey.h"
#include "vtkInformationIntegerKey.h"
#include "vtkInformationIntegerVectorKey.h"
#include "vtkInformationKeyLookup.h"
#include "vtkInformationStringKey.h"
#include "vtkInformationStringVectorKey.h"
#include "vtkInformationUnsignedLongKey.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkRectilinearGrid.h"
#include "vtkRectilinearGridReader.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGridReader.h"
#include "vtkStructuredPointsReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLGenericDataObjectReader.h"
#include "vtkXMLReader.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using tvDatasetReaderDetail::fileSize;
using tvDatasetReaderDetail::ReadFailure;

namespace
{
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

/// The kind of an INFORMATION key as vtkDataReader::ReadInformation tells
/// it: the key VTK's lookup finds for the name and location, by its class.
tvlegacy::KeyKind informationKeyKind(const std::string& name, const std::string& location)
{
  vtkInformationKey* key = vtkInformationKeyLookup::Find(name, location);
  if (!key)
    return tvlegacy::KeyKind::Unknown;
  if (vtkInformationDoubleKey::SafeDownCast(key) || vtkInformationIntegerKey::SafeDownCast(key) ||
    vtkInformationIdTypeKey::SafeDownCast(key) || vtkInformationUnsignedLongKey::SafeDownCast(key))
    return tvlegacy::KeyKind::Number;
  if (vtkInformationDoubleVectorKey::SafeDownCast(key) || vtkInformationIntegerVectorKey::SafeDownCast(key))
    return tvlegacy::KeyKind::NumberVector;
  if (vtkInformationStringKey::SafeDownCast(key))
    return tvlegacy::KeyKind::String;
  if (vtkInformationStringVectorKey::SafeDownCast(key))
    return tvlegacy::KeyKind::StringVector;
  return tvlegacy::KeyKind::Unknown;
}

/// Legacy files: the whole structure is walked first (tvLegacyScan.cxx:
/// every section, count, token, binary block and cell record as VTK's
/// readers take them, issue 16), then the declared sizes are checked against
/// the memory budget (tvReadLimits.cxx).
void checkLegacyStructure(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tvlegacy::Summary summary;
  try
  {
    summary = tvlegacy::scan(b, informationKeyKind);
  }
  catch (const tvlegacy::Invalid& e)
  {
    throw ReadFailure(file + " is corrupt: " + e.what());
  }
  tvDatasetReaderDetail::checkLegacyDeclaredSizes(file, b, summary.binary);
}
/// The sizes of a compressed array's header: VTK divides by the block size
/// and, with no block, computes a negative total from a partial last block
/// (a crash in vtkXMLDataParser::ReadBlock, found by fuzz_read_vti); its
/// decompression buffer is one block and the array all of them.
void checkBlockSizes(const std::string& file, const std::string& where, unsigned long long blocks,
  unsigned long long blockSize, unsigned long long lastBlock)
{
  if ((blocks == 0 && lastBlock != 0) || (blocks > 0 && (blockSize == 0 || lastBlock > blockSize)))
  {
    throw ReadFailure(where + " announce " + std::to_string(blocks) + " blocks of " + std::to_string(blockSize) +
      " bytes, the last of " + std::to_string(lastBlock));
  }
  tvDatasetReaderDetail::checkMemory(file, double(blocks) * double(blockSize), "the uncompressed blocks its arrays announce");
}

/// VTK XML files with appended data (raw or base64): VTK trusts each array's header
/// (block count and sizes of compressed data, byte count otherwise) and a
/// damaged count makes it allocate and loop for billions of blocks (a hang)
/// or read past the file. Each appended array's header is checked against
/// the bytes actually present first (issue 16).
void checkXMLAppendedHeaders(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tvDatasetReaderDetail::checkXMLDeclaredSizes(file, b);
  tvDatasetReaderDetail::checkXMLCellArrays(file, b);
  const std::size_t app = b.find("<AppendedData");
  bool base64 = false;
  std::size_t start = 0, end = 0;
  if (app != std::string::npos)
  {
    const std::size_t tagEnd = b.find('>', app);
    if (tagEnd == std::string::npos)
    {
      throw ReadFailure(file + " is corrupt: unterminated AppendedData element");
    }
    base64 = b.substr(app, tagEnd - app).find("\"base64\"") != std::string::npos;
    const std::size_t underscore = b.find('_', tagEnd);
    if (underscore == std::string::npos)
    {
      throw ReadFailure(file + " is corrupt: no start of the appended data");
    }
    start = underscore + 1;
    end = b.rfind("</AppendedData>");
    if (end == std::string::npos || end < start)
    {
      end = b.size(); // cut short: the arrays must fit in what is left
    }
  }
  const std::string head = b.substr(0, app);
  const std::size_t vtkFile = head.find("<VTKFile");
  const std::string fileTag =
    vtkFile == std::string::npos ? std::string() : head.substr(vtkFile, head.find('>', vtkFile) - vtkFile);
  const bool compressed = fileTag.find("compressor=") != std::string::npos;
  const std::size_t hsize = fileTag.find("header_type=\"UInt64\"") != std::string::npos ? 8 : 4;
  // bytes -> characters in the file (base64: 4 characters per 3 bytes)
  auto chars = [base64](unsigned long long bytes) { return base64 ? (bytes + 2) / 3 * 4 : bytes; };
  // word i of a header that starts at character `at` (the caller checked it is in the file)
  auto word = [&](std::size_t at, unsigned long long i, bool b64) -> unsigned long long {
    unsigned char w[8] = { 0 };
    if (!b64)
    {
      for (std::size_t k = 0; k < hsize; ++k)
        w[k] = static_cast<unsigned char>(b[at + i * hsize + k]);
    }
    else
    {
      auto val = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : 0;
      };
      for (std::size_t k = 0; k < hsize; ++k)
      {
        const unsigned long long byte = i * hsize + k; // byte index in the decoded header
        const std::size_t q = at + static_cast<std::size_t>(byte / 3 * 4);
        const unsigned long triple = (static_cast<unsigned long>(val(b[q])) << 18) |
          (static_cast<unsigned long>(val(b[q + 1])) << 12) | (static_cast<unsigned long>(val(b[q + 2])) << 6) |
          static_cast<unsigned long>(val(b[q + 3]));
        w[k] = static_cast<unsigned char>((triple >> (16 - 8 * (byte % 3))) & 0xff);
      }
    }
    unsigned long long v = 0;
    for (std::size_t k = 0; k < hsize; ++k)
      v |= static_cast<unsigned long long>(w[k]) << (8 * k); // little endian
    return v;
  };
  if (fileTag.find("BigEndian") != std::string::npos)
  {
    return; // not written on this machine's byte order; left to VTK
  }
  if (compressed)
  {
    // inline binary arrays of a compressed file: base64 text, the header
    // (block count, sizes) encoded on its own, then the blocks
    auto c64 = [](unsigned long long bytes) { return (bytes + 2) / 3 * 4; };
    for (std::size_t at = head.find("<DataArray"); at != std::string::npos; at = head.find("<DataArray", at + 1))
    {
      const std::size_t close = head.find('>', at);
      if (close == std::string::npos)
        break;
      const std::string tag = head.substr(at, close - at);
      if (tag.find("format=\"binary\"") == std::string::npos || head[close - 1] == '/')
        continue;
      std::string name = "?";
      const std::size_t n = tag.find("Name=\"");
      if (n != std::string::npos)
        name = tag.substr(n + 6, tag.find('"', n + 6) - n - 6);
      const std::string where = file + " is corrupt: the compressed data of array '" + name + "'";
      std::size_t p = close + 1;
      while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p])))
        ++p;
      const std::size_t stop = head.find('<', p);
      const unsigned long long left = (stop == std::string::npos ? head.size() : stop) - p; // characters
      if (left == 0)
        continue; // an empty array
      if (left < c64(3 * hsize))
        throw ReadFailure(where + " have no compression header");
      const unsigned long long blocks = word(p, 0, true);
      if (blocks > left / hsize || c64((3 + blocks) * hsize) > left)
        throw ReadFailure(where + " announce " + std::to_string(blocks) + " compressed blocks, more than the file holds");
      checkBlockSizes(file, where, blocks, word(p, 1, true), word(p, 2, true));
      unsigned long long total = 0;
      for (unsigned long long k = 0; k < blocks; ++k)
        total += word(p, 3 + k, true);
      if (total > left || c64(total) > left - c64((3 + blocks) * hsize))
        throw ReadFailure(where + " announce " + std::to_string(total) + " compressed bytes, more than the file holds");
    }
  }
  if (app == std::string::npos)
  {
    return;
  }
  for (std::size_t at = head.find("<DataArray"); at != std::string::npos; at = head.find("<DataArray", at + 1))
  {
    const std::size_t close = head.find('>', at);
    const std::string tag = head.substr(at, close == std::string::npos ? std::string::npos : close - at);
    // every array with an offset is read from the appended data, whatever
    // its format attribute says (a damaged "dormat" crashed VTK's ReadBlock)
    const std::size_t o = tag.find(" offset=\"") == std::string::npos ? std::string::npos : tag.find(" offset=\"") + 1;
    if (o == std::string::npos)
    {
      continue;
    }
    const unsigned long long offset = std::strtoull(tag.c_str() + o + 8, nullptr, 10);
    std::string name = "?";
    const std::size_t n = tag.find("Name=\"");
    if (n != std::string::npos)
    {
      name = tag.substr(n + 6, tag.find('"', n + 6) - n - 6);
    }
    const std::string where = file + " is corrupt: the appended data of array '" + name + "'";
    const unsigned long long left = offset < end - start ? end - start - offset : 0; // characters
    if (left < chars(hsize))
    {
      throw ReadFailure(where + " start past the end of the data");
    }
    const std::size_t p = start + static_cast<std::size_t>(offset);
    if (!compressed)
    {
      const unsigned long long bytes = word(p, 0, base64);
      if (chars(bytes) > left)
      {
        throw ReadFailure(where + " announce " + std::to_string(bytes) + " bytes, more than the file holds");
      }
      continue;
    }
    if (left < chars(3 * hsize))
    {
      throw ReadFailure(where + " have no compression header");
    }
    const unsigned long long blocks = word(p, 0, base64);
    if (blocks > left / hsize || chars((3 + blocks) * hsize) > left)
    {
      throw ReadFailure(where + " announce " + std::to_string(blocks) + " compressed blocks, more than the file holds");
    }
    checkBlockSizes(file, where, blocks, word(p, 1, base64), word(p, 2, base64));
    const unsigned long long headerChars = chars((3 + blocks) * hsize);
    unsigned long long total = 0;
    for (unsigned long long k = 0; k < blocks; ++k)
    {
      total += word(p, 3 + k, base64);
    }
    if (total > left || chars(total) > left - headerChars)
    {
      throw ReadFailure(where + " announce " + std::to_string(total) + " compressed bytes, more than the file holds");
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadLegacy(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  checkLegacyStructure(file);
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
  checkXMLAppendedHeaders(file);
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
