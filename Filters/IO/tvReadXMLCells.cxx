// VTK XML cell arrays checked before VTK reads them (issue 16): VTK's
// vtkXMLUnstructuredDataReader reads the offsets of a Cells (or Verts,
// Lines, Strips, Polys) section first and sizes the connectivity array it
// allocates from the last offset; a damaged offset made it allocate
// terabytes (found by fuzz_read_vtu). Here the offsets are decoded from the
// file (ASCII, inline base64, appended raw or base64; uncompressed files)
// and must be one per cell, never negative, never decreasing, and the last
// one at most the number of ids the connectivity array holds. Compressed
// files are not decoded here (their arrays' declared sizes are bounded by
// the memory budget, tvReadLimits.cxx).
#include "tvDatasetReaderInternal.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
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
} // namespace

void checkXMLCellArrays(const std::string& file, const std::string& b)
{
  const std::size_t app = b.find("<AppendedData");
  const std::string head = b.substr(0, app);
  const std::size_t vtkFile = head.find("<VTKFile");
  if (vtkFile == std::string::npos)
    return;
  const std::string fileTag = head.substr(vtkFile, head.find('>', vtkFile) - vtkFile);
  if (!attr(fileTag, "compressor").empty() || fileTag.find("BigEndian") != std::string::npos)
    return; // compressed (not decoded here) or not this machine's byte order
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
        if (raw)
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
