// tvDatasetReader's resource limits (issue 16): the sizes a file's header
// declares are checked before VTK allocates for them. Two checks per array:
// - the file must be long enough for what is declared (a lower bound on the
//   bytes the values take: binary = the type's size, ASCII = 2 characters
//   per value but the last), whenever the values are stored uncompressed;
// - what VTK will allocate for the declared sizes must fit in the memory
//   budget (tetviz::memoryBudget(): TETVIZ_MEMORY_LIMIT_MB or the physical
//   memory), compressed data included.
// So a header claiming 10^12 points is refused with a message instead of
// an allocation that takes the machine down.
#include "tvDatasetReaderInternal.h"

#include "tetviz/mesh/MemoryBudget.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace tvDatasetReaderDetail
{
void checkMemory(const std::string& file, double bytes, const std::string& what)
{
  try
  {
    tetviz::checkMemoryBudget(bytes, what);
  }
  catch (const tetviz::InputError& e)
  {
    const std::string m = e.what();
    const std::size_t n = std::strlen(tetviz::kInputErrorPrefix);
    throw ReadFailure(file + " is too large: " + (m.rfind(tetviz::kInputErrorPrefix, 0) == 0 ? m.substr(n) : m));
  }
}

namespace
{
/// Size in memory of a legacy type name (0: not a numeric type, not checked).
int legacyTypeSize(std::string t)
{
  t = lower(t);
  if (t == "bit")
    return 1; // stored as bits; 1 byte is an upper bound for memory
  if (t == "char" || t == "unsigned_char" || t == "vtktypeint8" || t == "vtktypeuint8")
    return 1;
  if (t == "short" || t == "unsigned_short" || t == "vtktypeint16" || t == "vtktypeuint16")
    return 2;
  if (t == "int" || t == "unsigned_int" || t == "float" || t == "vtktypeint32" || t == "vtktypeuint32")
    return 4;
  if (t == "long" || t == "unsigned_long" || t == "double" || t == "vtkidtype" || t == "vtktypeint64" ||
    t == "vtktypeuint64")
    return 8;
  return 0;
}

/// Bytes a legacy file stores per value of type t at least (binary: long may
/// be written as 4 bytes, bit as 1/8).
double legacyFileBytes(const std::string& t, bool binary)
{
  if (!binary)
    return 2.0; // a digit and a separator (the last value has none)
  const std::string l = lower(t);
  if (l == "bit")
    return 0.125;
  const int s = legacyTypeSize(l);
  return l == "long" || l == "unsigned_long" || l == "vtkidtype" ? 4.0 : s;
}

struct LegacyScan
{
  const std::string& file;
  const std::string& b;
  bool binary;
  double memory = 0.0; // bytes VTK allocates for the declared sizes

  /// count values of type `type` start after the line ending at eol.
  void values(double count, const std::string& type, std::size_t eol, const std::string& what, double memSize = 0)
  {
    const double left = eol == std::string::npos ? 0.0 : double(b.size() - eol - 1);
    const double perValue = type.empty() ? (binary ? 1.0 : 2.0) : legacyFileBytes(type, binary);
    const double need = binary ? count * perValue : 2.0 * count - 1.0;
    if (count > 0 && need > left)
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.0f", count);
      throw ReadFailure(file + " is truncated or corrupt: its " + what + " declares " + buf + " values, " +
        std::to_string(static_cast<unsigned long long>(left)) + " bytes are left");
    }
    const int s = type.empty() ? 1 : legacyTypeSize(type);
    this->memory += count * (memSize > 0 ? memSize : (s > 0 ? s : 8));
  }
};
} // namespace

void checkLegacyDeclaredSizes(const std::string& file, const std::string& b, bool binary)
{
  LegacyScan scan{ file, b, binary };
  double tuples = -1; // of the current POINT_DATA / CELL_DATA section
  std::string attributes;
  for (std::size_t at = b.find('\n'); at != std::string::npos && at + 1 < b.size(); at = b.find('\n', at + 1))
  {
    const char* line = b.c_str() + at + 1;
    if (!std::isupper(static_cast<unsigned char>(*line)))
      continue;
    const std::size_t eol = b.find('\n', at + 1);
    const std::string text = b.substr(at + 1, std::min<std::size_t>(eol == std::string::npos ? b.size() : eol, at + 1 + 256) - at - 1);
    std::istringstream in(text);
    std::string key;
    in >> key;
    double n = -1, m = -1;
    std::string name, type;
    if (key == "POINTS" && (in >> n >> type) && n >= 0)
    {
      scan.values(3 * n, type, eol, "POINTS section");
    }
    else if ((key == "X_COORDINATES" || key == "Y_COORDINATES" || key == "Z_COORDINATES") && (in >> n >> type) && n >= 0)
    {
      scan.values(n, type, eol, key + " section");
    }
    else if (key == "CELL_TYPES" && (in >> n) && n >= 0)
    {
      scan.values(n, "int", eol, "CELL_TYPES section", 1);
    }
    else if ((key == "CELLS" || key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS") &&
      (in >> n >> m) && n >= 0 && m >= 0)
    {
      // before version 5: n cells in m ints (walked by checkLegacyCellSections);
      // version 5: n offsets and m connectivity ids follow (OFFSETS / CONNECTIVITY)
      scan.values(m, "int", eol, key + " section", 8);
      scan.memory += 8 * n;
    }
    else if ((key == "POINT_DATA" || key == "CELL_DATA") && (in >> n) && n >= 0)
    {
      tuples = n;
      attributes = key;
    }
    else if (tuples >= 0 && (key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "TENSORS" ||
               key == "TENSORS6" || key == "GLOBAL_IDS" || key == "PEDIGREE_IDS") && (in >> name >> type))
    {
      double comps = key == "VECTORS" || key == "NORMALS" ? 3 : key == "TENSORS" ? 9 : key == "TENSORS6" ? 6 : 1;
      double c = 0;
      if (key == "SCALARS" && (in >> c) && c >= 1)
        comps = c;
      scan.values(tuples * comps, type, eol, attributes + " " + key + " " + name);
    }
    else if (tuples >= 0 && key == "TEXTURE_COORDINATES" && (in >> name >> m >> type) && m >= 0)
    {
      scan.values(tuples * m, type, eol, attributes + " " + key + " " + name);
    }
    else if (tuples >= 0 && key == "COLOR_SCALARS" && (in >> name >> m) && m >= 0)
    {
      scan.values(tuples * m, binary ? "unsigned_char" : "float", eol, attributes + " COLOR_SCALARS " + name, 4);
    }
    else if (key == "LOOKUP_TABLE" && (in >> name >> n) && n >= 0)
    {
      scan.values(4 * n, binary ? "unsigned_char" : "float", eol, "LOOKUP_TABLE " + name, 4);
    }
    else if (key == "FIELD")
    {
      // VTK 9.1's structured grid reader dereferences a null field when the
      // FIELD line or an array header does not parse (found by fuzz_read_vtk)
      if (!(in >> name >> n) || n < 0)
        throw ReadFailure(file + " is corrupt: a FIELD line without its array count");
      // n arrays "name components tuples type" follow, each with its values
      std::size_t p = eol;
      for (double i = 0; i < n && p != std::string::npos && p + 1 < b.size(); ++i)
      {
        std::size_t q = p + 1;
        while (q < b.size() && std::isspace(static_cast<unsigned char>(b[q])))
          ++q;
        const std::size_t e = b.find('\n', q);
        std::istringstream a(b.substr(q, std::min<std::size_t>(e == std::string::npos ? b.size() : e, q + 256) - q));
        std::string an, at2;
        double comps = -1, nt = -1;
        if (!(a >> an) || an == "METADATA")
          break; // metadata: not checked past this point
        if (!(a >> comps >> nt >> at2) || comps < 0 || nt < 0)
          throw ReadFailure(file + " is corrupt: FIELD array " + std::to_string(static_cast<long long>(i)) +
            " has no valid 'name components tuples type' header");
        if (legacyTypeSize(at2) == 0)
        {
          const std::string t = lower(at2);
          if (t != "string" && t != "utf8_string" && t != "variant")
            throw ReadFailure(file + " is corrupt: FIELD array " + an + " has the unknown type '" + at2 + "'");
          break; // strings: not checked past this point
        }
        scan.values(comps * nt, at2, e, "FIELD array " + an);
        // skip the values to the next array header
        if (binary)
        {
          const double skip = comps * nt * legacyFileBytes(at2, true);
          p = e + static_cast<std::size_t>(skip) + 1;
          if (p >= b.size())
            break;
          p = b.find('\n', p - 1);
        }
        else
        {
          std::size_t r = e;
          for (double v = 0; v < comps * nt && r < b.size(); ++v)
          {
            while (r < b.size() && std::isspace(static_cast<unsigned char>(b[r])))
              ++r;
            const std::size_t r0 = r;
            while (r < b.size() && !std::isspace(static_cast<unsigned char>(b[r])))
              ++r;
            // a value that does not parse makes VTK's ReadFieldData fail, and
            // vtkStructuredGridReader::ReadMetaDataSimple dereferences the null
            // result (found by fuzz_read_vtk)
            const std::string token = b.substr(r0, std::min<std::size_t>(r - r0, 64));
            char* stop = nullptr;
            std::strtod(token.c_str(), &stop);
            if (r > r0 && (stop == token.c_str() || *stop != '\0'))
              throw ReadFailure(file + " is corrupt: value " + std::to_string(static_cast<long long>(v)) +
                " of FIELD array " + an + " is not a number");
          }
          p = r < b.size() ? b.find('\n', r) : std::string::npos;
        }
      }
    }
  }
  checkMemory(file, scan.memory, "the arrays its header declares");
}

namespace
{
/// The value of attribute `name` in a tag ("" when absent).
std::string attribute(const std::string& tag, const char* name)
{
  const std::string key = std::string(" ") + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos)
    return std::string();
  const std::size_t start = at + key.size();
  const std::size_t end = tag.find('"', start);
  return tag.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

double number(const std::string& s, double fallback)
{
  if (s.empty())
    return fallback;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? fallback : v;
}

int xmlTypeSize(const std::string& t)
{
  if (t == "Int8" || t == "UInt8")
    return 1;
  if (t == "Int16" || t == "UInt16")
    return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32")
    return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64")
    return 8;
  return 0; // String, Bit, unknown: not checked
}
} // namespace

void checkXMLDeclaredSizes(const std::string& file, const std::string& b)
{
  const std::size_t app = b.find("<AppendedData");
  const std::string head = b.substr(0, app);
  bool appendedBase64 = false;
  if (app != std::string::npos)
  {
    const std::size_t e = b.find('>', app);
    appendedBase64 = b.substr(app, e == std::string::npos ? 64 : e - app).find("\"base64\"") != std::string::npos;
  }
  bool compressed = false;
  double memory = 0, fileBytes = 0;
  double points = 0, cells = 0, counts[4] = { 0, 0, 0, 0 }, dims[3] = { 0, 0, 0 };
  std::string section;
  int coordinate = 0;
  for (std::size_t lt = head.find('<'); lt != std::string::npos; lt = head.find('<', lt + 1))
  {
    const std::size_t gt = head.find('>', lt);
    const std::string tag = head.substr(lt, gt == std::string::npos ? std::string::npos : gt - lt);
    std::size_t ne = 1;
    while (ne < tag.size() && (std::isalnum(static_cast<unsigned char>(tag[ne])) || tag[ne] == '/'))
      ++ne;
    const std::string name = tag.substr(1, ne - 1);
    if (name == "VTKFile")
    {
      compressed = !attribute(tag, "compressor").empty();
    }
    else if (name == "Piece")
    {
      const std::string extent = attribute(tag, "Extent");
      if (!extent.empty())
      {
        double e[6] = { 0, 0, 0, 0, 0, 0 };
        std::istringstream in(extent);
        for (double& v : e)
          in >> v;
        points = cells = 1;
        for (int d = 0; d < 3; ++d)
        {
          dims[d] = std::max(0.0, e[2 * d + 1] - e[2 * d] + 1);
          points *= dims[d];
          cells *= std::max(1.0, dims[d] - 1);
        }
      }
      else
      {
        points = std::max(0.0, number(attribute(tag, "NumberOfPoints"), 0));
        const char* const kinds[4] = { "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys" };
        cells = std::max(0.0, number(attribute(tag, "NumberOfCells"), 0));
        for (int k = 0; k < 4; ++k)
        {
          counts[k] = std::max(0.0, number(attribute(tag, kinds[k]), 0));
          cells += counts[k];
        }
      }
    }
    else if (name == "PointData" || name == "CellData" || name == "Points" || name == "Cells" || name == "Verts" ||
      name == "Lines" || name == "Strips" || name == "Polys" || name == "Coordinates" || name == "FieldData")
    {
      section = name;
      coordinate = 0;
    }
    else if (!name.empty() && name[0] == '/' && name.substr(1) == section)
    {
      section.clear();
    }
    else if (name == "DataArray")
    {
      const int size = xmlTypeSize(attribute(tag, "type"));
      const std::string arrayName = attribute(tag, "Name");
      double tuples = -1;
      if (section == "PointData" || section == "Points")
        tuples = points;
      else if (section == "CellData")
        tuples = cells;
      else if (section == "Cells" && (arrayName == "offsets" || arrayName == "types"))
        tuples = cells;
      else if (section == "Verts" || section == "Lines" || section == "Strips" || section == "Polys")
      {
        const int k = section == "Verts" ? 0 : section == "Lines" ? 1 : section == "Strips" ? 2 : 3;
        tuples = arrayName == "offsets" ? counts[k] : -1;
      }
      else if (section == "Coordinates")
        tuples = dims[std::min(coordinate++, 2)];
      else if (section == "FieldData")
        tuples = number(attribute(tag, "NumberOfTuples"), -1);
      const double comps = std::max(1.0, number(attribute(tag, "NumberOfComponents"), 1));
      if (tuples < 0 || size == 0)
        continue;
      const double bytes = tuples * comps * size;
      memory += bytes;
      const std::string format = attribute(tag, "format");
      if (format == "ascii")
        fileBytes += std::max(0.0, 2 * tuples * comps - 1);
      else if (!compressed)
        fileBytes += (format == "binary" || appendedBase64) ? bytes / 3 * 4 : bytes;
    }
  }
  if (fileBytes > double(b.size()))
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f", fileBytes);
    throw ReadFailure(file + " is truncated or corrupt: the sizes its header declares need at least " + buf +
      " bytes of data, the file has " + std::to_string(b.size()));
  }
  checkMemory(file, memory, "the arrays its header declares");
}
} // namespace tvDatasetReaderDetail

