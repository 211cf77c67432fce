// The scanner of legacy VTK files (tvLegacyScan.cxx: the file's header,
// geometry and attribute sections; tvLegacyScanFields.cxx: the arrays'
// METADATA, FIELD data and string arrays). Private to TetViz::IO.
#pragma once

#include "tvLegacyScanInternal.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace tvlegacy
{
namespace detail
{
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
  void metadata(long long comps);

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
  void field(long long tuples);

  /// A string (or utf8_string) FIELD array as VTK 9.1's ReadArray reads it.
  /// ASCII: the rest of the header line, then one line per value (%XX
  /// escapes decoded within the line). Binary: the end-of-line getline, then
  /// per value a big-endian length whose two top bits give its size (11: 6
  /// bits in 1 byte, 10: 14 bits in 2, 01: 30 bits in 4; 00, 8 bytes, is
  /// misread by VTK 9.1, which swaps only 4 of them) and that many bytes;
  /// VTK allocates the length before it reads, so it must fit in the file.
  void strings(long long tuples, long long comps);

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
} // namespace detail
} // namespace tvlegacy
