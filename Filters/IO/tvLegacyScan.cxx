// The structural scan of legacy VTK files (tvLegacyScanInternal.h): the
// file is walked the way VTK 9.1's vtkDataReader reads it (istream >> for
// tokens and numbers, getline of up to 255 characters before a binary
// block, big-endian binary data, the METADATA peek after every array).
#include "tvLegacyScanInternal.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace tvlegacy
{
namespace
{
using namespace detail;

class Scanner
{
public:
  Scanner(const std::string& bytes, KeyLookup keys) : b(bytes), lookup(keys) {}
  Summary run();

private:
  const std::string& b;
  KeyLookup lookup;
  std::size_t p = 0;
  Summary out;
  std::string where; // the section being read
  bool v5 = false;   // OFFSETS / CONNECTIVITY cell sections
  // point ids: the largest seen and where (checked against the points at the end)
  long long maxId = -1;
  std::size_t maxIdAt = 0;
  std::string maxIdWhere;
  long long polyCells = 0;
  std::vector<long long> cellSizes; // unstructured grid, for CELL_TYPES
  bool haveCells = false, haveTypes = false, havePoints = false, haveDims = false;
  long long dims[3] = { 0, 0, 0 };
  long long typesCount = -1;

  [[noreturn]] void fail(std::size_t at, const std::string& what) const
  {
    std::string pos;
    if (out.binary)
      pos = "byte " + std::to_string(at);
    else
    {
      long long line = 1;
      for (std::size_t i = 0; i < at && i < b.size(); ++i)
        line += b[i] == '\n';
      pos = "line " + std::to_string(line);
    }
    throw Invalid((where.empty() ? std::string() : where + ": ") + what + " (" + pos + ")");
  }

  /// The next whitespace-separated token (as istream >> reads it); false at
  /// the end of the file.
  bool next(const char*& s, const char*& e)
  {
    while (p < b.size() && blank(b[p]))
      ++p;
    if (p >= b.size())
      return false;
    s = b.data() + p;
    while (p < b.size() && !blank(b[p]))
      ++p;
    e = b.data() + p;
    return true;
  }

  /// A keyword, name or type token (VTK reads at most 255 characters).
  std::string word(const std::string& what)
  {
    const char *s, *e;
    if (!next(s, e))
      fail(b.size(), "the file ends where " + what + " was expected");
    if (e - s > 255)
      fail(s - b.data(), what + " is longer than 255 characters");
    return std::string(s, e);
  }

  long long integer(const std::string& what, long long lo, long long hi)
  {
    const char *s, *e;
    if (!next(s, e))
      fail(b.size(), "the file ends where " + what + " was expected");
    return integerValue(s, e, what, lo, hi);
  }

  long long integerValue(const char* s, const char* e, const std::string& what, long long lo, long long hi)
  {
    if (!integerToken(s, e))
      fail(s - b.data(), what + " is '" + shown(s, e - s) + "', not an integer");
    errno = 0;
    char* stop = nullptr;
    const long long v = std::strtoll(s, &stop, 10);
    if (errno == ERANGE || v < lo || v > hi)
      fail(s - b.data(), what + " " + shown(s, e - s) + " is out of range [" + std::to_string(lo) + ", " +
        std::to_string(hi) + "]");
    return v;
  }

  double real(const std::string& what)
  {
    const char *s, *e;
    if (!next(s, e))
      fail(b.size(), "the file ends where " + what + " was expected");
    if (!decimalToken(s, e))
      fail(s - b.data(), what + " is '" + shown(s, e - s) + "', not a number");
    const double v = std::strtod(s, nullptr);
    if (!std::isfinite(v))
      fail(s - b.data(), what + " " + shown(s, e - s) + " is out of range");
    return v;
  }

  static long long product(long long a, long long c)
  {
    long long r = 0;
    return __builtin_mul_overflow(a, c, &r) ? -1 : r;
  }

  Kind dataType(const std::string& what)
  {
    const std::size_t at = p;
    const std::string t = lower(word(what));
    const Kind k = kindOf(t);
    if (k == Kind::Other)
    {
      const bool text = t == "string" || t == "utf8_string";
      fail(at, what + " '" + shown(t.data(), t.size()) +
          (text ? "': VTK reads string arrays as FIELD arrays only"
                : t == "variant" ? "': variant arrays are not supported" : "' is not a VTK data type"));
    }
    return k;
  }

  /// vtkDataReader's "suck up newline" before a binary block: getline(256).
  void newline()
  {
    std::size_t q = p;
    while (q < b.size() && b[q] != '\n' && q - p < 255)
    {
      if (!blank(b[q]))
        fail(q, "unexpected '" + shown(b.data() + q, 1) + "' after the header of a binary block");
      ++q;
    }
    if (q >= b.size() || b[q] != '\n')
      fail(q, "no end of line before the binary block");
    p = q + 1;
  }

  /// One array as vtkDataReader::ReadArray reads it: count = tuples x
  /// components values; onValue(i, v) sees the integer values when given.
  template <class F>
  void array(Kind k, long long tuples, long long comps, F&& onValue, bool alwaysNewline = false,
    bool metadataAfter = true, double lo = -std::numeric_limits<double>::max(),
    double hi = std::numeric_limits<double>::max())
  {
    const long long count = product(tuples, comps);
    if (tuples < 0 || comps < 0 || count < 0)
      fail(p, "the array size " + std::to_string(tuples) + " x " + std::to_string(comps) + " overflows");
    if (out.binary)
    {
      if (count > 0 || alwaysNewline)
        newline();
      const long long size = k == Kind::Bit ? (count + 7) / 8 : product(count, fileBytes(k));
      if (size < 0 || static_cast<unsigned long long>(size) > b.size() - p)
        fail(p, "the binary block of " + std::to_string(count) + " values needs " +
            (size < 0 ? std::string("too many") : std::to_string(size)) + " bytes, " + std::to_string(b.size() - p) +
            " are left");
      if (k != Kind::Bit && k != Kind::Float && k != Kind::Double)
      {
        const int n = fileBytes(k);
        const bool sign = k == Kind::Char || k == Kind::Short || k == Kind::Int || k == Kind::IdType ||
          k == Kind::Long || k == Kind::Int64;
        for (long long i = 0; i < count; ++i)
        {
          const unsigned char* q = reinterpret_cast<const unsigned char*>(b.data() + p + i * n);
          unsigned long long u = 0;
          for (int j = 0; j < n; ++j)
            u = (u << 8) | q[j];
          long long v = static_cast<long long>(u);
          if (sign && n < 8 && (u >> (8 * n - 1)))
            v = static_cast<long long>(u) - (1LL << (8 * n));
          onValue(i, v, p + i * n);
        }
      }
      p += static_cast<std::size_t>(size);
    }
    else
    {
      for (long long i = 0; i < count; ++i)
      {
        const char *s, *e;
        if (!next(s, e))
          fail(b.size(), "the file ends after " + std::to_string(i) + " of the " + std::to_string(count) + " values");
        const std::string what = "value " + std::to_string(i);
        switch (k)
        {
          case Kind::Float:
          case Kind::Double:
          {
            if (!decimalToken(s, e))
              fail(s - b.data(), what + " is '" + shown(s, e - s) + "', not a number");
            const double v = k == Kind::Float ? double(std::strtof(s, nullptr)) : std::strtod(s, nullptr);
            if (!std::isfinite(v) || v < lo || v > hi)
              fail(s - b.data(), what + " " + shown(s, e - s) + " is out of range");
            break;
          }
          case Kind::Short: onValue(i, integerValue(s, e, what, -32768, 32767), s - b.data()); break;
          case Kind::UShort: onValue(i, integerValue(s, e, what, 0, 65535), s - b.data()); break;
          case Kind::Bit:
          case Kind::Long:
          case Kind::Int64: onValue(i, integerValue(s, e, what, LLONG_MIN, LLONG_MAX), s - b.data()); break;
          case Kind::ULong:
          case Kind::UInt64: onValue(i, integerValue(s, e, what, 0, LLONG_MAX), s - b.data()); break;
          case Kind::UInt: onValue(i, integerValue(s, e, what, 0, 4294967295LL), s - b.data()); break;
          default: // char, unsigned char (read through an int), int, vtkIdType (as int)
            onValue(i, integerValue(s, e, what, INT_MIN, INT_MAX), s - b.data());
        }
      }
    }
    if (metadataAfter)
      metadata(comps);
  }

  void array(Kind k, long long tuples, long long comps)
  {
    array(k, tuples, comps, [](long long, long long, std::size_t) {});
  }

  std::string line()
  {
    const std::size_t e = b.find('\n', p);
    std::string l = b.substr(p, (e == std::string::npos ? b.size() : e) - p);
    p = e == std::string::npos ? b.size() : e + 1;
    if (!l.empty() && l.back() == '\r')
      l.pop_back();
    return l;
  }

  /// After each array VTK pops blank lines (a run of 256 blanks without an
  /// end of line makes it loop forever) and peeks at the line start for
  /// "METADATA": component names, then INFORMATION keys, to a blank line.
  void metadata(long long comps)
  {
    std::size_t pos = p, q = p;
    for (; q < b.size(); ++q)
    {
      if (b[q] == '\n')
        pos = q + 1;
      else if (b[q] != ' ' && b[q] != '\r')
        break;
      else if (q - pos >= 255)
        fail(q, "a run of 256 blanks after an array (VTK's reader loops on it)");
    }
    if (b.size() - pos < 8 || lower(b.substr(pos, 8)) != "metadata")
      return;
    p = pos;
    const std::string saved = where;
    where += " METADATA";
    line();
    while (p < b.size())
    {
      const std::size_t at = p;
      const std::string l = lower(line());
      if (l.empty())
        break;
      if (l.compare(0, 15, "component_names") == 0)
      {
        for (long long i = 0; i < comps; ++i)
        {
          if (p >= b.size())
            fail(p, "the file ends in the component names");
          line();
        }
      }
      else if (l.compare(0, 11, "information") == 0)
      {
        int keys = 0;
        if (std::sscanf(l.c_str(), "information %d", &keys) != 1 || keys < 0 || keys > 1000)
          fail(at, "an INFORMATION line without a valid key count");
        for (int k = 0; k < keys; ++k)
        {
          const std::size_t nameAt = p;
          const std::string name = line();
          if (name.compare(0, 5, "NAME ") != 0 || p >= b.size())
            fail(nameAt, "INFORMATION key " + std::to_string(k) + " has no NAME line");
          const std::size_t dataAt = p;
          const std::string data = line();
          char* s = const_cast<char*>(data.c_str());
          if (data.compare(0, 5, "DATA ") != 0)
            fail(dataAt, "INFORMATION key " + std::to_string(k) + " has no DATA line");
          std::vector<std::string> tokens;
          for (char* t = std::strtok(s + 5, " \t\r"); t; t = std::strtok(nullptr, " \t\r"))
            tokens.emplace_back(t);
          const char* t0 = tokens.empty() ? "" : tokens[0].c_str();
          const bool lead = !tokens.empty() && integerToken(t0, t0 + tokens[0].size());
          char keyName[256] = "", location[256] = "";
          const KeyKind kind = lookup && std::sscanf(name.c_str(), "NAME %255s LOCATION %255s", keyName, location) == 2
            ? lookup(keyName, location)
            : KeyKind::Unknown;
          if (kind == KeyKind::Number && tokens.size() == 1 && decimalToken(t0, t0 + tokens[0].size()))
            continue; // "DATA v" of a one-number key
          if (kind == KeyKind::StringVector && lead && tokens.size() == 1)
          {
            const long long n = std::atoll(t0);
            if (n < 0 || n > 1000000)
              fail(dataAt, "INFORMATION key " + std::to_string(k) + ": a string vector of " + tokens[0] + " values");
            for (long long i = 0; i < n; ++i)
            {
              if (p >= b.size())
                fail(p, "INFORMATION key " + std::to_string(k) + ": the file ends in its strings");
              line();
            }
            continue;
          }
          if (tokens.empty() || (lead && tokens.size() == 1 && std::atoll(t0) != 0))
            fail(dataAt, "INFORMATION key " + std::to_string(k) + ": a DATA line VTK reads by the key's type");
          if (lead && tokens.size() > 1 && std::strtoll(t0, nullptr, 10) != static_cast<long long>(tokens.size()) - 1)
            fail(dataAt, "INFORMATION key " + std::to_string(k) + ": DATA announces " + tokens[0] + " values, " +
                std::to_string(tokens.size() - 1) + " follow");
          for (std::size_t i = 1; lead && i < tokens.size(); ++i)
            if (!decimalToken(tokens[i].c_str(), tokens[i].c_str() + tokens[i].size()))
              fail(dataAt, "INFORMATION key " + std::to_string(k) + ": DATA value '" + tokens[i] + "' is not a number");
        }
      }
    }
    where = saved;
  }

  void ids(long long v, std::size_t at)
  {
    if (v < 0)
      fail(at, "point id " + std::to_string(v) + " is negative");
    if (v > maxId)
    {
      maxId = v;
      maxIdAt = at;
      maxIdWhere = where;
    }
  }

  /// CELLS / VERTICES / LINES / POLYGONS / TRIANGLE_STRIPS in the file's
  /// layout; returns the number of cells (and their sizes in cellSizes).
  long long cells(bool keepSizes)
  {
    if (!v5)
    {
      const long long n = integer("the cell count", 0, INT_MAX);
      const long long size = integer("the size", 0, INT_MAX);
      if (size < n)
        fail(p, "the size " + std::to_string(size) + " is smaller than the cell count " + std::to_string(n));
      long long cell = 0, left = 0; // ids left in the current cell
      array(Kind::Int, size, 1,
        [&](long long i, long long v, std::size_t at) {
          if (left > 0)
          {
            --left;
            ids(v, at);
            return;
          }
          if (cell == n)
            fail(at, "the " + std::to_string(n) + " cells end at value " + std::to_string(i) + " of " +
                std::to_string(size));
          if (v < 0 || v > size - i - 1)
            fail(at, "cell " + std::to_string(cell) + " has " + std::to_string(v) + " points, past the section's " +
                std::to_string(size) + " values");
          if (keepSizes)
            cellSizes.push_back(v);
          left = v;
          ++cell;
        },
        true, false);
      if (cell != n || left != 0)
        fail(p, "the section holds " + std::to_string(cell) + " cells, " + std::to_string(n) + " announced");
      return n;
    }
    const long long n = integer("the offset count", LLONG_MIN, LLONG_MAX);
    const long long m = integer("the connectivity size", 0, LLONG_MAX);
    if (n < 1)
    {
      if (m != 0)
        fail(p, "no offsets for " + std::to_string(m) + " connectivity ids");
      return 0;
    }
    const std::string section = where;
    // VTK 9.1's vtkDataReader::ReadCells reads both arrays with ReadArray and
    // hands them to vtkCellArray::SetData, which takes 32- and 64-bit integer
    // arrays of one class: int, long, vtkIdType or vtktypeint64 (what VTK
    // writes), the same for both (int with long, long with vtkIdType: "must
    // have the same type"); vtktypeint32 is not a type ReadArray knows.
    const auto header = [&](const char* key, Kind want) {
      where = section + " " + key;
      const std::size_t at = p;
      if (lower(word(std::string("the ") + key + " keyword")) != lower(key))
        fail(at, std::string("no ") + key + " array");
      const std::size_t typeAt = p;
      const Kind k = dataType("the type");
      if (k != Kind::Int && k != Kind::Long && k != Kind::IdType && k != Kind::Int64)
        fail(typeAt, "the type must be int, long, vtkIdType or vtktypeint64 (vtkCellArray takes no other)");
      if (want != Kind::Other && k != want)
        fail(typeAt, "the type must be the OFFSETS' type (vtkCellArray takes one type for both)");
      return k;
    };
    const Kind type = header("OFFSETS", Kind::Other);
    long long previous = 0;
    array(type, n, 1, [&](long long i, long long v, std::size_t at) {
      if ((i == 0 && v != 0) || v < previous || v > m || (i == n - 1 && v != m))
        fail(at, "offset " + std::to_string(i) + " is " + std::to_string(v) + ": offsets go from 0, never decreasing, to " +
            std::to_string(m));
      if (keepSizes && i > 0)
        cellSizes.push_back(v - previous);
      previous = v;
    });
    header("CONNECTIVITY", type);
    array(type, m, 1, [&](long long, long long v, std::size_t at) { ids(v, at); });
    where = section;
    return n - 1;
  }

  /// FIELD name n, then n arrays "name components tuples type" (or NULL_ARRAY).
  void field(long long tuples)
  {
    const std::string saved = where;
    word("the field name");
    const long long n = integer("the array count", 0, INT_MAX);
    for (long long i = 0; i < n; ++i)
    {
      where = saved + (saved.empty() ? "" : ", ") + "FIELD array " + std::to_string(i);
      const std::string name = word("the array name");
      if (name == "NULL_ARRAY")
        continue;
      where = saved + (saved.empty() ? "" : ", ") + "FIELD array " + shown(name.data(), name.size());
      const long long comps = integer("the component count", 1, INT_MAX);
      const std::size_t at = p;
      const long long nt = integer("the tuple count", 0, LLONG_MAX);
      if (tuples >= 0 && nt != tuples)
        fail(at, std::to_string(nt) + " tuples, " + std::to_string(tuples) + " expected");
      const std::size_t typeAt = p;
      const std::string type = lower(word("the type"));
      if (type == "string" || type == "utf8_string")
      {
        strings(nt, comps);
        continue;
      }
      p = typeAt;
      array(dataType("the type"), nt, comps);
    }
    where = saved;
  }

  /// A string (or utf8_string) FIELD array as VTK 9.1's ReadArray reads it.
  /// ASCII: the rest of the header line, then one line per value (%XX
  /// escapes decoded within the line). Binary: the end-of-line getline, then
  /// per value a big-endian length whose two top bits give its size (11: 6
  /// bits in 1 byte, 10: 14 bits in 2, 01: 30 bits in 4; 00, 8 bytes, is
  /// misread by VTK 9.1, which swaps only 4 of them) and that many bytes;
  /// VTK allocates the length before it reads, so it must fit in the file.
  void strings(long long tuples, long long comps)
  {
    const long long count = product(tuples, comps);
    if (tuples < 0 || comps < 0 || count < 0)
      fail(p, "the array size " + std::to_string(tuples) + " x " + std::to_string(comps) + " overflows");
    if (out.binary)
    {
      newline();
      for (long long i = 0; i < count; ++i)
      {
        if (p >= b.size())
          fail(p, "the file ends after " + std::to_string(i) + " of the " + std::to_string(count) + " strings");
        const unsigned char first = static_cast<unsigned char>(b[p]);
        const int size = (first >> 6) == 3 ? 1 : (first >> 6) == 2 ? 2 : (first >> 6) == 1 ? 4 : 0;
        if (size == 0)
          fail(p, "string " + std::to_string(i) + " has an 8-byte length (VTK 9.1 misreads it)");
        if (b.size() - p < static_cast<std::size_t>(size))
          fail(p, "string " + std::to_string(i) + ": the file ends inside its length");
        unsigned long long length = first & 0x3f;
        for (int k = 1; k < size; ++k)
          length = (length << 8) | static_cast<unsigned char>(b[p + k]);
        p += size;
        if (length > b.size() - p)
          fail(p, "string " + std::to_string(i) + " of " + std::to_string(length) + " bytes, " +
              std::to_string(b.size() - p) + " are left");
        p += static_cast<std::size_t>(length);
      }
    }
    else
    {
      line(); // the rest of the header line
      for (long long i = 0; i < count; ++i)
      {
        if (p >= b.size())
          fail(p, "the file ends after " + std::to_string(i) + " of the " + std::to_string(count) + " strings");
        line();
      }
    }
    metadata(comps);
  }

  /// VTK 9.1's vtkStructuredGridReader::ReadMetaDataSimple reads every
  /// token of the file, binary blocks included, and parses FIELD data at any
  /// token starting with "field" (a null result is dereferenced): each such
  /// token must start a FIELD section VTK can read.
  void structuredGridFirstPass(std::size_t start)
  {
    const std::size_t end = p;
    p = start;
    const char *s, *e;
    while (next(s, e))
    {
      for (const char* c = s; c < e; c += 255) // istream >> of width 256
      {
        const std::size_t n = std::min<std::ptrdiff_t>(e - c, 255);
        if (n >= 5 && lower(std::string(c, 5)) == "field")
        {
          where = "FIELD data at a 'field' token (VTK's structured grid reader parses each one, binary blocks included)";
          p = (c - b.data()) + n;
          field(-1);
          break;
        }
      }
    }
    p = end;
  }

  void attributes(std::string key);
  void header();
  void geometry(const std::string& key, std::size_t at);
};

void Scanner::header()
{
  // vtkDataReader::ReadHeader: 255 characters of the first line, the 22
  // characters of the prefix, the version as sscanf("%d.%d") reads what follows
  const std::size_t e = b.find('\n');
  std::string first = b.substr(0, std::min<std::size_t>(e == std::string::npos ? b.size() : e, 255));
  if (!first.empty() && first.back() == '\r')
    first.pop_back();
  where = "the header";
  if (first.compare(0, 22, "# vtk DataFile Version") != 0)
    fail(0, "the first line does not start with '# vtk DataFile Version'");
  if (std::sscanf(first.c_str() + 22, "%d.%d", &out.major, &out.minor) != 2)
    out.major = out.minor = 0;
  v5 = out.major >= 5;
  if (e == std::string::npos)
    fail(b.size(), "no title line");
  p = e + 1;
  line(); // the title
  const std::size_t at = p;
  const std::string mode = lower(word("ASCII or BINARY"));
  if (mode != "ascii" && mode != "binary")
    fail(at, "the file type is '" + shown(mode.data(), mode.size()) + "', not ASCII or BINARY");
  out.binary = mode == "binary";
  const std::size_t dat = p;
  if (lower(word("the DATASET keyword")) != "dataset")
    fail(dat, "no DATASET keyword (only dataset files are read)");
  const std::size_t tat = p;
  out.dataset = lower(word("the dataset type"));
  if (out.dataset != "structured_points" && out.dataset != "structured_grid" && out.dataset != "rectilinear_grid" &&
    out.dataset != "polydata" && out.dataset != "unstructured_grid")
    fail(tat, "the dataset type '" + shown(out.dataset.data(), out.dataset.size()) + "' is not supported");
}

void Scanner::geometry(const std::string& key, std::size_t at)
{
  const std::string& ds = out.dataset;
  const bool structured = ds == "structured_points" || ds == "structured_grid" || ds == "rectilinear_grid";
  where = shown(b.data() + at, key.size()); // as the file spells it
  auto once = [&](bool& seen) {
    if (seen)
      fail(at, "a second " + key + " section");
    seen = true;
  };
  if (key == "field")
  {
    where = "dataset FIELD";
    field(-1);
  }
  else if (key == "dimensions" && structured)
  {
    once(haveDims);
    long long pts = 1;
    for (long long& d : dims)
    {
      d = integer("a dimension", 0, INT_MAX);
      pts = pts < 0 ? -1 : product(pts, d);
    }
    if (pts < 0)
      fail(at, "the dimensions overflow");
    if (havePoints && ds != "structured_points")
      fail(at, "DIMENSIONS after the points");
    out.points = pts;
    out.cells = pts == 0 ? 0 : 1;
    for (long long d : dims)
      if (d > 1)
        out.cells *= d - 1;
  }
  else if ((key == "spacing" || key == "aspect_ratio" || key == "origin") && ds == "structured_points")
  {
    for (int i = 0; i < 3; ++i)
      real("a " + key + " value");
  }
  else if (key == "points" && (ds == "structured_grid" || ds == "polydata" || ds == "unstructured_grid"))
  {
    once(havePoints);
    const long long n = integer("the point count", 0, LLONG_MAX);
    const std::size_t typeAt = p;
    const Kind k = dataType("the type");
    if (k == Kind::Bit)
      fail(typeAt, "bit points");
    if (ds == "structured_grid" && (!haveDims || n != out.points))
      fail(at, std::to_string(n) + " points, the DIMENSIONS give " + (haveDims ? std::to_string(out.points) : "none"));
    array(k, n, 3);
    out.points = n;
  }
  else if ((key == "x_coordinates" || key == "y_coordinates" || key == "z_coordinates") && ds == "rectilinear_grid")
  {
    const int axis = key[0] - 'x';
    const long long n = integer("the coordinate count", 0, INT_MAX);
    if (!haveDims || n != dims[axis])
      fail(at, std::to_string(n) + " coordinates, the DIMENSIONS give " + (haveDims ? std::to_string(dims[axis]) : "none"));
    const std::size_t typeAt = p;
    const Kind k = dataType("the type");
    if (k == Kind::Bit)
      fail(typeAt, "bit coordinates");
    array(k, n, 1);
  }
  else if (ds == "polydata" && (key == "vertices" || key == "lines" || key == "polygons" || key == "triangle_strips"))
  {
    polyCells += cells(false);
    out.cells = polyCells;
  }
  else if (ds == "unstructured_grid" && key == "cells")
  {
    once(haveCells);
    out.cells = cells(true);
  }
  else if (ds == "unstructured_grid" && key == "cell_types")
  {
    once(haveTypes);
    typesCount = integer("the cell type count", 0, INT_MAX);
    std::vector<unsigned char> types;
    array(Kind::Int, typesCount, 1,
      [&](long long i, long long v, std::size_t vat) {
        // VTK_POLYHEDRON (42): SetCells parses a face stream from the ids unchecked
        if (v < 0 || v > 255 || v == 42)
          fail(vat, "cell type " + std::to_string(i) + " is " + std::to_string(v) +
              (v == 42 ? " (polyhedra are not supported)" : ", not a VTK cell type"));
        types.push_back(static_cast<unsigned char>(v));
      },
      true, false);
    if (haveCells && typesCount == static_cast<long long>(cellSizes.size()))
    {
      // fixed-size cell types against their record (VTK indexes their points unchecked)
      static const int size[36] = { -1, 1, -1, 2, -1, 3, -1, -1, 4, 4, 4, 8, 8, 6, 5, 10, 12, -1, -1, -1, -1, 3, 6, 8,
        10, 20, 15, 13, 9, 27, 6, 12, 18, 24, 7, 4 };
      for (std::size_t c = 0; c < types.size(); ++c)
        if (types[c] < 36 && size[types[c]] >= 0 && size[types[c]] != cellSizes[c])
          fail(at, "cell " + std::to_string(c) + " of type " + std::to_string(types[c]) + " has " +
              std::to_string(cellSizes[c]) + " points, its type has " + std::to_string(size[types[c]]));
    }
  }
  else
  {
    fail(at, "unexpected keyword in a " + ds + " dataset");
  }
}

void Scanner::attributes(std::string key)
{
  for (;;)
  {
    const bool pointData = key == "point_data";
    const std::string section = pointData ? "POINT_DATA" : "CELL_DATA";
    where = section;
    const std::size_t at = p;
    const long long n = integer("the tuple count", 0, LLONG_MAX);
    const long long expected = pointData ? out.points : out.cells;
    if (n != expected)
      fail(at, std::to_string(n) + " tuples, the dataset has " + std::to_string(expected) +
          (pointData ? " points" : " cells"));
    for (;;)
    {
      where = section;
      const char *s, *e;
      if (!next(s, e))
        return;
      if (e - s > 255)
        fail(s - b.data(), "a keyword longer than 255 characters");
      const std::size_t kat = s - b.data();
      const std::string k = lower(std::string(s, e));
      if (k == "point_data" || k == "cell_data")
      {
        key = k;
        break;
      }
      where = section + " " + shown(s, e - s);
      if (k == "scalars")
      {
        word("the array name");
        const Kind type = dataType("the type");
        long long comps = 1;
        std::size_t cat = p;
        std::string t = lower(word("LOOKUP_TABLE or a component count"));
        if (t != "lookup_table")
        {
          comps = integerValue(t.data(), t.data() + t.size(), "LOOKUP_TABLE or a component count", 1, INT_MAX);
          cat = p;
          t = lower(word("LOOKUP_TABLE"));
        }
        if (t != "lookup_table")
          fail(cat, "no LOOKUP_TABLE after the scalars' header");
        word("the lookup table name");
        array(type, n, comps);
      }
      else if (k == "vectors" || k == "normals" || k == "tensors" || k == "tensors6" || k == "global_ids" ||
        k == "pedigree_ids" || (k == "edge_flags" && pointData))
      {
        word("the array name");
        const Kind type = dataType("the type");
        array(type, n, k == "tensors" ? 9 : k == "tensors6" ? 6 : (k == "vectors" || k == "normals") ? 3 : 1);
      }
      else if (k == "texture_coordinates")
      {
        word("the array name");
        const long long dim = integer("the dimension", 1, 3);
        array(dataType("the type"), n, dim);
      }
      else if (k == "color_scalars")
      {
        word("the array name");
        const long long comps = integer("the component count", 1, INT_MAX);
        // binary: unsigned chars; ASCII: floats in [0, 1] (VTK casts 255 v + 0.5)
        array(out.binary ? Kind::UChar : Kind::Float, n, comps, [](long long, long long, std::size_t) {}, false, true,
          0.0, 1.0);
      }
      else if (k == "lookup_table")
      {
        word("the table name");
        const long long size = integer("the table size", 0, INT_MAX);
        array(out.binary ? Kind::UChar : Kind::Float, size, 4, [](long long, long long, std::size_t) {}, true, false,
          0.0, 1.0);
      }
      else if (k == "field")
      {
        field(n);
      }
      else
      {
        fail(kat, "unexpected keyword '" + shown(s, e - s) + "'");
      }
    }
  }
}

Summary Scanner::run()
{
  header();
  if (out.dataset == "structured_grid")
    structuredGridFirstPass(p);
  for (;;)
  {
    where.clear();
    const char *s, *e;
    if (!next(s, e))
      break;
    const std::size_t at = s - b.data();
    if (e - s > 255)
      fail(at, "a keyword longer than 255 characters");
    const std::string key = lower(std::string(s, e));
    if (key == "point_data" || key == "cell_data")
    {
      attributes(key);
      break;
    }
    geometry(key, at);
  }
  where.clear();
  if (haveCells != haveTypes)
    fail(b.size(), haveCells ? "CELLS without CELL_TYPES" : "CELL_TYPES without CELLS");
  if (haveTypes && typesCount != out.cells)
    fail(b.size(), "CELL_TYPES gives " + std::to_string(typesCount) + " types for " + std::to_string(out.cells) + " cells");
  if (maxId >= out.points)
  {
    where = maxIdWhere;
    fail(maxIdAt, "point id " + std::to_string(maxId) + " but there are " + std::to_string(out.points) + " points");
  }
  return out;
}
} // namespace

Summary scan(const std::string& bytes, KeyLookup lookup)
{
  Scanner s(bytes, lookup);
  return s.run();
}
} // namespace tvlegacy
