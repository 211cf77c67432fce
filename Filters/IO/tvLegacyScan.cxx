// The structural scan of legacy VTK files (tvLegacyScanInternal.h): the
// file's header, geometry and attribute sections (the scanner class:
// tvLegacyScanScanner.h; METADATA, FIELD and string arrays:
// tvLegacyScanFields.cxx). The file is walked the way VTK 9.1's vtkDataReader reads it (istream >> for
// tokens and numbers, getline of up to 255 characters before a binary
// block, big-endian binary data, the METADATA peek after every array).
#include "tvLegacyScanScanner.h"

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
namespace detail
{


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
} // namespace detail

Summary scan(const std::string& bytes, KeyLookup lookup)
{
  detail::Scanner s(bytes, lookup);
  return s.run();
}
} // namespace tvlegacy
