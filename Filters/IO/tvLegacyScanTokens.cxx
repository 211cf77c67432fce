// Token helpers of the legacy scan (tvLegacyScan.cxx): the data type names
// of VTK 9.1's vtkDataReader::ReadArray, and the number grammar std::istream
// accepts.
#include "tvLegacyScanInternal.h"

#include <cstdio>
#include <string>

namespace tvlegacy
{
namespace detail
{
Kind kindOf(const std::string& t)
{
  static const struct { const char* name; Kind kind; } names[] = { { "bit", Kind::Bit }, { "char", Kind::Char },
    { "unsigned_char", Kind::UChar }, { "short", Kind::Short }, { "unsigned_short", Kind::UShort },
    { "int", Kind::Int }, { "unsigned_int", Kind::UInt }, { "long", Kind::Long },
    { "unsigned_long", Kind::ULong }, { "vtkidtype", Kind::IdType }, { "vtktypeint64", Kind::Int64 },
    { "vtktypeuint64", Kind::UInt64 }, { "float", Kind::Float }, { "double", Kind::Double } };
  for (const auto& n : names)
    if (t == n.name)
      return n.kind;
  return Kind::Other;
}

/// Bytes per value in a binary file (bits: packed, handled apart).
int fileBytes(Kind k)
{
  switch (k)
  {
    case Kind::Char: case Kind::UChar: return 1;
    case Kind::Short: case Kind::UShort: return 2;
    case Kind::Int: case Kind::UInt: case Kind::IdType: case Kind::Float: return 4;
    default: return 8; // long (LP64), 64-bit types, double
  }
}

bool blank(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

std::string lower(std::string s)
{
  for (char& c : s)
    if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
  return s;
}

/// A token as it may be shown in a message (printable, at most 32 characters).
std::string shown(const char* s, std::size_t n)
{
  std::string out;
  for (std::size_t i = 0; i < n && i < 32; ++i)
  {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 32 && c < 127)
      out += static_cast<char>(c);
    else
    {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return n > 32 ? out + "..." : out;
}

/// [+-]?digits, what std::istream reads for an integer (decimal).
bool integerToken(const char* s, const char* e)
{
  if (s < e && (*s == '+' || *s == '-'))
    ++s;
  if (s == e)
    return false;
  for (; s < e; ++s)
    if (*s < '0' || *s > '9')
      return false;
  return true;
}

/// [+-]?(d+(.d*)?|.d+)([eE][+-]?d+)?, what std::istream reads for a float
/// (no nan, inf or hexadecimal: those make the stream fail).
bool decimalToken(const char* s, const char* e)
{
  auto digits = [&e](const char*& q) {
    const char* q0 = q;
    while (q < e && *q >= '0' && *q <= '9')
      ++q;
    return q > q0;
  };
  if (s < e && (*s == '+' || *s == '-'))
    ++s;
  bool mantissa = digits(s);
  if (s < e && *s == '.')
  {
    ++s;
    mantissa = digits(s) || mantissa;
  }
  if (!mantissa)
    return false;
  if (s < e && (*s == 'e' || *s == 'E'))
  {
    ++s;
    if (s < e && (*s == '+' || *s == '-'))
      ++s;
    if (!digits(s))
      return false;
  }
  return s == e;
}

} // namespace detail
} // namespace tvlegacy
