// A complete structural scan of a legacy VTK file (issue 16), run before
// VTK's legacy readers see it. VTK 9.1's vtkDataReader trusts what it reads:
// a count that does not match the data, a token that does not parse, a
// failed section it goes on reading after (with its stream closed) or a
// binary block shorter than declared made it crash, hang or allocate past
// memory. This scanner walks the file as vtkDataReader and its dataset
// subclasses read it, section by section, and refuses any file that would
// feed them outside their assumptions.
//
// Accepted: the five dataset types (STRUCTURED_POINTS, STRUCTURED_GRID,
// RECTILINEAR_GRID, POLYDATA, UNSTRUCTURED_GRID), ASCII and BINARY, cell
// sections in the layout of the file's version (before 5: "n size" then
// "npts id ..." records; 5 and later: OFFSETS / CONNECTIVITY arrays), dataset
// FIELD data, POINT_DATA / CELL_DATA with SCALARS (+ LOOKUP_TABLE), VECTORS,
// NORMALS, TENSORS, TENSORS6, TEXTURE_COORDINATES, GLOBAL_IDS, PEDIGREE_IDS,
// EDGE_FLAGS (point data), COLOR_SCALARS, LOOKUP_TABLE, FIELD, and the
// METADATA blocks (COMPONENT_NAMES, INFORMATION) VTK's writer adds after an
// array. Checked: every keyword (exactly, case-insensitive), every count
// (an integer in range, no overflow, matching the point / cell counts the
// geometry gives), every ASCII value (a number in the grammar and range of
// its type, as std::istream reads it: no NaN, inf, hex or trailing junk),
// every binary block against the bytes left, every cell record and offset,
// every point id against the point count, every cell type (polyhedra refused:
// VTK parses their face streams unchecked).
// String and utf8_string FIELD arrays are walked as VTK reads them;
// INFORMATION keys with a lone number as DATA are accepted when the caller's
// lookup (VTK's vtkInformationKeyLookup) says the key holds one number, or a
// string vector (then that many lines follow).
// Refused although VTK may read them: variant arrays, string arrays outside
// FIELD data (VTK's attribute readers fail on them), other data type names
// than VTK 9.1's numeric ones, keywords VTK matches only by prefix,
// duplicated geometry sections, a lone number as the DATA of a key the
// lookup does not know.
//
// Plain C++ (no VTK include): the file's bytes in, a tvlegacy::Invalid
// naming the section and the line (ASCII) or byte (binary) out.
#ifndef tvLegacyScanInternal_h
#define tvLegacyScanInternal_h

#include <cstddef>
#include <stdexcept>
#include <string>

namespace tvlegacy
{
/// What the file breaks: "<section>: <what> (line L)" or "(byte B)".
struct Invalid : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

struct Summary
{
  int major = 0, minor = 0; ///< the version as vtkDataReader reads it
  bool binary = false;
  std::string dataset;  ///< lower case: polydata, unstructured_grid, ...
  long long points = 0; ///< the point count the geometry gives
  long long cells = 0;  ///< the cell count
};

/// How vtkDataReader::ReadInformation reads the DATA of a key (found by its
/// NAME and LOCATION): one number (double, integer, id, unsigned long keys),
/// a count and that many numbers on the line (double / integer vectors), a
/// string, a count and that many lines (string vectors).
enum class KeyKind
{
  Unknown, Number, NumberVector, String, StringVector
};
using KeyLookup = KeyKind (*)(const std::string& name, const std::string& location);

/// Walks the whole file; throws Invalid on the first problem. `lookup`
/// (may be null: every key unknown) gives the kind of an INFORMATION key.
Summary scan(const std::string& bytes, KeyLookup lookup = nullptr);

namespace detail
{
/// The numeric type names VTK 9.1's vtkDataReader::ReadArray knows.
enum class Kind
{
  Bit, Char, UChar, Short, UShort, Int, UInt, Long, ULong, IdType, Int64, UInt64, Float, Double, Other
};
Kind kindOf(const std::string& lowerCaseName);
/// Bytes per value in a binary file (bits are packed, handled apart).
int fileBytes(Kind k);
/// What std::istream skips as white space.
bool blank(char c);
std::string lower(std::string s);
/// A token as it may be shown in a message (printable, at most 32 characters).
std::string shown(const char* s, std::size_t n);
/// [+-]?digits: what std::istream reads as a decimal integer.
bool integerToken(const char* s, const char* e);
/// [+-]?(d+(.d*)?|.d+)([eE][+-]?d+)?: what std::istream reads as a float
/// (no nan, inf or hexadecimal: those make the stream fail).
bool decimalToken(const char* s, const char* e);
} // namespace detail
} // namespace tvlegacy

#endif
