// tvDatasetReader's VTK readers: legacy .vtk files through the vtkDataReader
// subclass their header names (all attributes, truncated binary files
// detected), and VTK XML files through the reader
// vtkXMLGenericDataObjectReader picks (composite files rejected).
#include "tvDatasetReaderInternal.h"

#include "vtkAbstractArray.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataReader.h"
#include "vtkDataSetReader.h"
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

/// Version 5 files: "CELLS n m" (also VERTICES, LINES, POLYGONS,
/// TRIANGLE_STRIPS) is followed by "OFFSETS <type>" with n values and
/// "CONNECTIVITY <type>" with m values. VTK 9.1 leaks the cell array when a
/// value does not parse (found by fuzz_read_vtk); this walks both sections
/// with bounds first: integers, offsets from 0, never decreasing, ending at m
/// (the ids against the points are checked after the read).
void checkLegacyV5CellSections(const std::string& file, const std::string& b, bool binary)
{
  static const char* const keys[] = { "CELLS ", "VERTICES ", "LINES ", "POLYGONS ", "TRIANGLE_STRIPS " };
  for (const char* key : keys)
  {
    const std::string k = std::string("\n") + key;
    const std::string section = std::string(key).substr(0, std::strlen(key) - 1);
    for (std::size_t at = b.find(k); at != std::string::npos; at = b.find(k, at + 1))
    {
      long long n = -1, m = -1;
      if (std::sscanf(b.c_str() + at + k.size(), "%lld %lld", &n, &m) != 2)
        continue;
      if (n < 0 || m < 0)
        throw ReadFailure(file + " is corrupt: " + section + " " + std::to_string(n) + " " + std::to_string(m));
      std::size_t p = b.find('\n', at + 1);
      if (p == std::string::npos)
        throw ReadFailure(file + " is truncated in its " + section + " section");
      long long previous = 0;
      // calls f(i, value) for the count values of the named array that follows
      auto walk = [&](const char* name, long long count, auto&& f) {
        while (p < b.size() && std::isspace(static_cast<unsigned char>(b[p])))
          ++p;
        const std::size_t len = std::strlen(name);
        if (b.compare(p, len, name) != 0)
          throw ReadFailure(file + " is corrupt: no " + name + " array in its " + section + " section");
        const std::size_t eol = b.find('\n', p);
        if (eol == std::string::npos)
          throw ReadFailure(file + " is truncated in its " + section + " section");
        const std::string type = tvDatasetReaderDetail::lower(b.substr(p + len, eol - p - len));
        const int size = type.find("vtktypeint64") != std::string::npos ? 8
          : type.find("vtktypeint32") != std::string::npos             ? 4
                                                                         : 0;
        if (size == 0)
          throw ReadFailure(file + " is corrupt: " + name + " of type '" + type + "' in its " + section + " section");
        p = eol + 1;
        if (binary)
        {
          if (static_cast<long double>(b.size() - p) < static_cast<long double>(count) * size)
            throw ReadFailure(file + " is truncated in the " + name + " array of its " + section + " section");
          for (long long i = 0; i < count; ++i, p += size)
          {
            std::uint64_t v = 0;
            for (int q = 0; q < size; ++q)
              v = (v << 8) | static_cast<unsigned char>(b[p + q]);
            f(i, size == 8 ? static_cast<long long>(v) : static_cast<long long>(static_cast<std::int32_t>(v)));
          }
          return;
        }
        const char* end = b.c_str() + b.size();
        for (long long i = 0; i < count; ++i)
        {
          const char* q = b.c_str() + p;
          while (q < end && std::isspace(static_cast<unsigned char>(*q)))
            ++q;
          char* stop = nullptr;
          const long long v = std::strtoll(q, &stop, 10);
          if (stop == q || (stop < end && !std::isspace(static_cast<unsigned char>(*stop))))
            throw ReadFailure(file + " is corrupt: value " + std::to_string(i) + " of the " + name + " array of its " +
              section + " section is not an integer");
          p = static_cast<std::size_t>(stop - b.c_str());
          f(i, v);
        }
      };
      walk("OFFSETS", n, [&](long long i, long long v) {
        if ((i == 0 && v != 0) || v < previous || v > m || (i == n - 1 && v != m))
          throw ReadFailure(file + " is corrupt: offset " + std::to_string(i) + " (" + std::to_string(v) + ") of its " +
            section + " section: offsets go from 0 up to " + std::to_string(m));
        previous = v;
      });
      if (n == 0 && m != 0)
        throw ReadFailure(file + " is corrupt: its " + section + " section has no offsets for " + std::to_string(m) + " ids");
      walk("CONNECTIVITY", m, [](long long, long long) {});
    }
  }
}

/// Legacy files before version 5 store a cell array as one int array
/// "npts id id ... npts id ..." of the size the section header gives, and
/// VTK walks it (vtkCellArray::AppendLegacyFormat) trusting every npts: a
/// damaged count makes it read and write past its buffers. This walks each
/// CELLS / VERTICES / LINES / POLYGONS / TRIANGLE_STRIPS section first, with
/// bounds (issue 16). Version 5 files (OFFSETS / CONNECTIVITY) are checked
/// after the read (tvKernelBridge::checkDataSet).
void checkLegacyCellSections(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.compare(0, 20, "# vtk DataFile Versi") != 0)
  {
    return; // VTK refuses the file itself
  }
  // The version as vtkDataReader reads it: the fifth word "major.minor"; when
  // that does not parse VTK reads the file as an old version (a damaged
  // "Version\x895.1" made it walk 5.1 offsets as 4.2 cells: a SEGV in
  // vtkCellArray::AppendLegacyFormat, found by fuzz_read_vtk)
  int major = 0, minor = 0;
  const std::string first = b.substr(0, std::min<std::size_t>(b.find('\n'), 256));
  if (std::sscanf(first.c_str(), "%*s %*s %*s %*s %d.%d", &major, &minor) != 2)
  {
    major = 0;
  }
  // third line: ASCII or BINARY
  std::size_t l1 = b.find('\n');
  std::size_t l2 = l1 == std::string::npos ? l1 : b.find('\n', l1 + 1);
  if (l2 == std::string::npos)
  {
    return;
  }
  // the next word (VTK skips blank lines: ironProt.vtk has one before BINARY)
  std::size_t w = l2 + 1;
  while (w < b.size() && std::isspace(static_cast<unsigned char>(b[w])))
    ++w;
  std::size_t we = w;
  while (we < b.size() && !std::isspace(static_cast<unsigned char>(b[we])))
    ++we;
  const std::string mode = tvDatasetReaderDetail::lower(b.substr(w, we - w));
  const bool binary = mode.find("binary") != std::string::npos;
  // every version: the declared sizes against the file length and the memory budget
  tvDatasetReaderDetail::checkLegacyDeclaredSizes(file, b, binary);
  if (major >= 5)
  {
    checkLegacyV5CellSections(file, b, binary);
    return; // the ids of version 5 cell arrays are checked after the read
  }
  static const char* const keys[] = { "CELLS ", "VERTICES ", "LINES ", "POLYGONS ", "TRIANGLE_STRIPS " };
  for (const char* key : keys)
  {
    const std::string k = std::string("\n") + key;
    for (std::size_t at = b.find(k); at != std::string::npos; at = b.find(k, at + 1))
    {
      long long n = -1, size = -1;
      if (std::sscanf(b.c_str() + at + k.size(), "%lld %lld", &n, &size) != 2)
      {
        continue;
      }
      const std::string section = std::string(key).substr(0, std::strlen(key) - 1);
      if (n < 0 || size < 0 || size < n)
      {
        throw ReadFailure(file + " is corrupt: " + section + " " + std::to_string(n) + " " + std::to_string(size));
      }
      const std::size_t eol = b.find('\n', at + 1);
      if (eol == std::string::npos)
      {
        throw ReadFailure(file + " is truncated in its " + section + " section");
      }
      std::vector<long long> v;
      v.reserve(static_cast<std::size_t>(std::min<long long>(size, 1 << 24)));
      if (binary)
      {
        if (static_cast<long double>(b.size() - eol - 1) < 4.0L * size)
        {
          throw ReadFailure(file + " is truncated: its " + section + " section needs " + std::to_string(4 * size) +
            " bytes, " + std::to_string(b.size() - eol - 1) + " are left");
        }
        const auto* q = reinterpret_cast<const unsigned char*>(b.data() + eol + 1);
        for (long long i = 0; i < size; ++i, q += 4)
        {
          v.push_back(static_cast<std::int32_t>((std::uint32_t(q[0]) << 24) | (std::uint32_t(q[1]) << 16) |
            (std::uint32_t(q[2]) << 8) | std::uint32_t(q[3])));
        }
      }
      else
      {
        const char* q = b.c_str() + eol + 1;
        const char* end = b.c_str() + b.size();
        for (long long i = 0; i < size; ++i)
        {
          while (q < end && std::isspace(static_cast<unsigned char>(*q)))
            ++q;
          char* stop = nullptr;
          const long long x = std::strtoll(q, &stop, 10);
          if (stop == q)
          {
            throw ReadFailure(file + " is corrupt: its " + section + " section has " + std::to_string(i) +
              " integers, " + std::to_string(size) + " announced");
          }
          v.push_back(x);
          q = stop;
        }
      }
      long long pos = 0;
      for (long long c = 0; c < n; ++c)
      {
        if (pos >= size || v[pos] < 0 || v[pos] > size - pos - 1)
        {
          throw ReadFailure(file + " is corrupt: " + section + " cell " + std::to_string(c) + " has " +
            (pos < size ? std::to_string(v[pos]) : std::string("no")) + " point count past the section's " +
            std::to_string(size) + " values");
        }
        pos += 1 + v[pos];
      }
      if (pos != size)
      {
        throw ReadFailure(file + " is corrupt: the " + std::to_string(n) + " cells of its " + section +
          " section hold " + std::to_string(pos) + " values, " + std::to_string(size) + " announced");
      }
    }
  }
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
  checkLegacyCellSections(file);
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
