// VTK XML cell arrays checked before VTK reads them (issue 16): VTK's
// vtkXMLUnstructuredDataReader reads the offsets of a Cells (or Verts,
// Lines, Strips, Polys) section first and sizes the connectivity array it
// allocates from the last offset; a damaged offset made it allocate
// terabytes (found by fuzz_read_vtu). Here the offsets are decoded from the
// file (ASCII, inline base64, appended raw or base64; uncompressed, or
// compressed by any of VTK's compressors: the blocks are decompressed by
// the compressor the file names, as VTK does) and must be one per cell,
// never negative, never decreasing, and the last one at most the number of
// ids the connectivity array holds (its decompressed size, from its
// compression header). The point ids themselves are not used while VTK
// reads; checkDataSet checks them after the read, before anything else
// does.
#include "tvDatasetReaderInternal.h"

#include "vtkCommand.h"
#include "vtkDataCompressor.h"
#include "vtkLZ4DataCompressor.h"
#include "vtkLZMADataCompressor.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkZLibDataCompressor.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace tvDatasetReaderDetail
{
namespace
{
std::string attr(const std::string& tag, const char* name)
{
  const std::string key = std::string(" ") + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos)
    return std::string();
  const std::size_t s = at + key.size();
  const std::size_t e = tag.find('"', s);
  return e == std::string::npos ? std::string() : tag.substr(s, e - s);
}

int typeSize(const std::string& t)
{
  if (t == "Int8" || t == "UInt8")
    return 1;
  if (t == "Int16" || t == "UInt16")
    return 2;
  if (t == "Int32" || t == "UInt32")
    return 4;
  if (t == "Int64" || t == "UInt64")
    return 8;
  return 0;
}

int b64(char c)
{
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

/// Decodes `bytes` bytes of base64 text starting at b[at] (whitespace skipped);
/// returns where the text stopped; false when the text is short or invalid.
bool decode64(const std::string& b, std::size_t& at, std::size_t end, std::uint64_t bytes, std::vector<unsigned char>& out)
{
  out.clear();
  const std::uint64_t chars = (bytes + 2) / 3 * 4;
  std::uint32_t acc = 0;
  int n = 0;
  std::uint64_t used = 0;
  while (used < chars)
  {
    if (at >= end)
      return false;
    const char c = b[at++];
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t')
      continue;
    ++used;
    const int v = c == '=' ? 0 : b64(c);
    if (v < 0)
      return false;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    if (++n == 4)
    {
      for (int k = 2; k >= 0; --k)
        if (out.size() < bytes)
          out.push_back(static_cast<unsigned char>((acc >> (8 * k)) & 0xff));
      acc = 0;
      n = 0;
    }
  }
  return true;
}

std::int64_t value(const unsigned char* q, int size, bool isSigned)
{
  std::uint64_t u = 0;
  for (int k = size - 1; k >= 0; --k)
    u = (u << 8) | q[k]; // little endian
  if (isSigned && size < 8 && (u >> (8 * size - 1)))
    return static_cast<std::int64_t>(u) - (std::int64_t(1) << (8 * size));
  return static_cast<std::int64_t>(u);
}

struct Array
{
  bool known = false;         // decoded (or counted)
  std::uint64_t count = 0;    // values in the file
  std::vector<std::int64_t> values; // offsets only
};

/// Swallows what a compressor reports on a damaged block (vtkErrorMacro would
/// print it): the failure is the ReadFailure thrown below.
class QuietCompressor : public vtkCommand
{
public:
  static QuietCompressor* New() { return new QuietCompressor; }
  void Execute(vtkObject*, unsigned long, void*) override {}
};

/// The compressor VTK's vtkXMLReader::SetupCompressor makes for the name in
/// the file (null: a name VTK does not know, left to VTK's own error).
vtkSmartPointer<vtkDataCompressor> makeCompressor(const std::string& name)
{
  vtkSmartPointer<vtkDataCompressor> c;
  if (name == "vtkZLibDataCompressor")
    c = vtkSmartPointer<vtkZLibDataCompressor>::New();
  else if (name == "vtkLZ4DataCompressor")
    c = vtkSmartPointer<vtkLZ4DataCompressor>::New();
  else if (name == "vtkLZMADataCompressor")
    c = vtkSmartPointer<vtkLZMADataCompressor>::New();
  if (c)
  {
    vtkNew<QuietCompressor> quiet;
    c->AddObserver(vtkCommand::ErrorEvent, quiet);
    c->AddObserver(vtkCommand::WarningEvent, quiet);
  }
  return c;
}

/// One compressed array as VTK's vtkXMLDataParser::ReadCompressionHeader and
/// ReadBlock take it: the header (block count, block size, size of a partial
/// last block, then each block's compressed size; header_type words), then
/// the blocks one after the other. Raw in appended raw data; base64 (header
/// and blocks encoded as two runs) otherwise. `total` becomes the
/// uncompressed size the header announces; when `need` > 0 the blocks
/// holding its first `need` bytes are decompressed into `out`. False when the
/// header does not fit the file (checkXMLAppendedHeaders reports that).
bool readCompressed(const std::string& file, const std::string& b, std::size_t at, std::size_t stop, bool raw,
  int hsize, vtkDataCompressor* compressor, std::uint64_t need, const std::string& where, std::uint64_t& total,
  std::vector<unsigned char>& out)
{
  auto header = [&](std::uint64_t words, std::vector<unsigned char>& h) -> bool {
    const std::uint64_t n = words * static_cast<std::uint64_t>(hsize);
    if (!raw)
      return decode64(b, at, stop, n, h);
    if (at > stop || stop - at < n)
      return false;
    h.assign(b.begin() + at, b.begin() + at + n);
    at += n;
    return true;
  };
  std::vector<unsigned char> h;
  if (!header(3, h))
    return false;
  const std::uint64_t blocks = static_cast<std::uint64_t>(value(h.data(), hsize, false));
  const std::uint64_t blockSize = static_cast<std::uint64_t>(value(h.data() + hsize, hsize, false));
  const std::uint64_t last = static_cast<std::uint64_t>(value(h.data() + 2 * hsize, hsize, false));
  if ((blocks == 0 && last != 0) || (blocks > 0 && (blockSize == 0 || last > blockSize)) ||
    blocks > (stop - at) / hsize || (blocks > 0 && blockSize > ~std::uint64_t(0) / blocks))
    return false;
  if (!header(blocks, h))
    return false;
  std::vector<std::uint64_t> sizes(blocks);
  std::uint64_t compressed = 0;
  for (std::uint64_t k = 0; k < blocks; ++k)
  {
    sizes[k] = static_cast<std::uint64_t>(value(h.data() + k * hsize, hsize, false));
    if (sizes[k] > stop - at - compressed)
      return false;
    compressed += sizes[k];
  }
  total = blocks == 0 ? 0 : (blocks - 1) * blockSize + (last != 0 ? last : blockSize);
  out.clear();
  if (need == 0 || blocks == 0)
    return true;
  // what VTK itself allocates for these blocks, before this allocates them
  checkMemory(file, double(blocks) * double(blockSize), "the uncompressed blocks its arrays announce");
  std::vector<unsigned char> text;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(b.data() + at);
  if (!raw)
  {
    if (!decode64(b, at, stop, compressed, text))
      return false;
    data = text.data();
  }
  // one block buffer, not zero-filled (as VTK's ReadBlock), then at most
  // `need` bytes kept
  std::unique_ptr<unsigned char[]> block;
  std::uint64_t capacity = 0, from = 0;
  for (std::uint64_t k = 0; k < blocks && out.size() < need; ++k)
  {
    const std::uint64_t size = k + 1 == blocks && last != 0 ? last : blockSize;
    if (size > capacity)
    {
      block.reset(new unsigned char[size]);
      capacity = size;
    }
    if (compressor->Uncompress(data + from, sizes[k], block.get(), size) != size)
      throw ReadFailure(where + "compressed block " + std::to_string(k) + " of " + std::to_string(blocks) + " (" +
        std::to_string(sizes[k]) + " bytes) does not decompress to the " + std::to_string(size) +
        " bytes its header announces");
    out.insert(out.end(), block.get(), block.get() + std::min<std::uint64_t>(size, need - out.size()));
    from += sizes[k];
  }
  return true;
}
} // namespace

void checkXMLCellArrays(const std::string& file, const std::string& b)
{
  const std::size_t app = b.find("<AppendedData");
  const std::string head = b.substr(0, app);
  const std::size_t vtkFile = head.find("<VTKFile");
  if (vtkFile == std::string::npos)
    return;
  const std::string fileTag = head.substr(vtkFile, head.find('>', vtkFile) - vtkFile);
  if (fileTag.find("BigEndian") != std::string::npos)
    return; // not this machine's byte order: left to VTK
  const std::string compressorName = attr(fileTag, "compressor");
  vtkSmartPointer<vtkDataCompressor> compressor;
  if (!compressorName.empty() && !(compressor = makeCompressor(compressorName)))
    return; // a compressor VTK does not know: VTK refuses the file
  const int hsize = attr(fileTag, "header_type") == "UInt64" ? 8 : 4;
  bool appended64 = false;
  std::size_t start = 0, end = b.size();
  if (app != std::string::npos)
  {
    const std::size_t tagEnd = b.find('>', app);
    appended64 = b.substr(app, tagEnd - app).find("\"base64\"") != std::string::npos;
    start = b.find('_', tagEnd) + 1;
    const std::size_t close = b.rfind("</AppendedData>");
    if (close != std::string::npos && close > start)
      end = close;
  }
  double cells[5] = { 0, 0, 0, 0, 0 }; // Cells, Verts, Lines, Strips, Polys
  static const char* const sections[5] = { "Cells", "Verts", "Lines", "Strips", "Polys" };
  static const char* const counts[5] = { "NumberOfCells", "NumberOfVerts", "NumberOfLines", "NumberOfStrips",
    "NumberOfPolys" };
  for (std::size_t lt = head.find("<Piece"); lt != std::string::npos; lt = head.find("<Piece", lt + 1))
  {
    const std::string tag = head.substr(lt, head.find('>', lt) - lt);
    for (int k = 0; k < 5; ++k)
      cells[k] = std::strtod(attr(tag, counts[k]).c_str(), nullptr);
    const std::size_t pieceEnd = head.find("</Piece>", lt);
    for (int k = 0; k < 5; ++k)
    {
      const std::size_t s = head.find(std::string("<") + sections[k] + ">", lt);
      if (s == std::string::npos || (pieceEnd != std::string::npos && s > pieceEnd))
        continue;
      const std::size_t e = head.find(std::string("</") + sections[k] + ">", s);
      Array conn, offs;
      for (std::size_t a = head.find("<DataArray", s); a != std::string::npos && (e == std::string::npos || a < e);
           a = head.find("<DataArray", a + 1))
      {
        const std::size_t close = head.find('>', a);
        if (close == std::string::npos)
          return;
        const std::string dtag = head.substr(a, close - a);
        const std::string name = attr(dtag, "Name");
        if (name != "connectivity" && name != "offsets")
          continue;
        Array& arr = name == "offsets" ? offs : conn;
        const int size = typeSize(attr(dtag, "type"));
        const std::string type = attr(dtag, "type");
        if (size == 0)
          return; // left to VTK (it refuses other types)
        const bool isSigned = type[0] == 'I';
        const std::string format = attr(dtag, "format");
        std::vector<unsigned char> bytes;
        if (format == "ascii")
        {
          const std::size_t textEnd = head.find('<', close);
          const char* q = head.c_str() + close + 1;
          const char* qe = head.c_str() + (textEnd == std::string::npos ? head.size() : textEnd);
          while (q < qe)
          {
            char* stop = nullptr;
            const long long v = std::strtoll(q, &stop, 10);
            if (stop == q)
              break;
            q = stop;
            ++arr.count;
            if (&arr == &offs)
              arr.values.push_back(v);
          }
          arr.known = true;
          continue;
        }
        std::size_t at = 0, stop = 0;
        bool raw = false;
        if (format == "binary" && head[close - 1] != '/')
        {
          at = close + 1;
          stop = head.find('<', at);
          stop = stop == std::string::npos ? head.size() : stop;
        }
        else if (!attr(dtag, "offset").empty() && app != std::string::npos)
        {
          at = start + std::strtoull(attr(dtag, "offset").c_str(), nullptr, 10);
          stop = end;
          raw = !appended64;
        }
        else
          continue;
        std::uint64_t n = 0;
        if (compressor)
        {
          // offsets: as many bytes as the cells need decompressed (bounded by
          // the declared sizes, checked against the memory budget before);
          // connectivity: its size from the header
          const double c = cells[k] > 0 ? std::min(cells[k], 1e15) : 0.0;
          const std::uint64_t need = &arr == &offs ? static_cast<std::uint64_t>(c) * size : 0;
          const std::string where = file + " is corrupt: the " + sections[k] + " section's " + name + " array's ";
          if (!readCompressed(file, b, at, stop, raw, hsize, compressor, need, where, n, bytes))
            return; // reported by checkXMLAppendedHeaders
          if (&arr == &offs)
            n = std::min<std::uint64_t>(n, bytes.size());
        }
        else if (raw)
        {
          if (at > stop || stop - at < static_cast<std::size_t>(hsize))
            return; // reported by checkXMLAppendedHeaders
          n = static_cast<std::uint64_t>(value(reinterpret_cast<const unsigned char*>(b.data() + at), hsize, false));
          at += hsize;
          if (n > stop - at)
            return;
          bytes.assign(b.begin() + at, b.begin() + at + n);
        }
        else
        {
          std::vector<unsigned char> h;
          if (!decode64(b, at, stop, hsize, h))
            return;
          n = static_cast<std::uint64_t>(value(h.data(), hsize, false));
          if (n > stop - at || !decode64(b, at, stop, n, bytes))
            return;
        }
        arr.count = n / size;
        arr.known = true;
        if (&arr == &offs)
          for (std::uint64_t i = 0; i < arr.count; ++i)
            arr.values.push_back(value(bytes.data() + i * size, size, isSigned));
      }
      if (!offs.known || !conn.known)
        continue;
      const std::string where = file + " is corrupt: the " + sections[k] + " section's ";
      if (static_cast<double>(offs.count) < cells[k])
        throw ReadFailure(where + "offsets array holds " + std::to_string(offs.count) + " values for " +
          std::to_string(static_cast<long long>(cells[k])) + " cells");
      std::int64_t previous = 0;
      for (std::size_t i = 0; i < offs.values.size() && static_cast<double>(i) < cells[k]; ++i)
      {
        const std::int64_t v = offs.values[i];
        if (v < previous)
          throw ReadFailure(where + "offset " + std::to_string(i) + " (" + std::to_string(v) + ") is " +
            (v < 0 ? "negative" : "smaller than the one before"));
        if (static_cast<std::uint64_t>(v) > conn.count)
          throw ReadFailure(where + "offset " + std::to_string(i) + " (" + std::to_string(v) +
            ") is past the connectivity array's " + std::to_string(conn.count) + " ids");
        previous = v;
      }
    }
  }
}
} // namespace tvDatasetReaderDetail
