// Generator of the tetrahedron-splitting tables (generate_split_tables.cpp):
// the exact blocks, shared by its two source files.
//   split_tables_blocks.cpp   a block's points on the reference tetrahedron
//                             (rational), its Delaunay tetrahedralization,
//                             internal facets, depth orderings, boundary faces,
//                             and the exact volume checks
//   generate_split_tables.cpp the 81 + 625 configurations, their validation on
//                             random values, the C++ text, main
#pragma once

#include <CGAL/Exact_rational.h>

#include <array>
#include <string>
#include <vector>

namespace splitgen
{
using Q = CGAL::Exact_rational;
using QP = std::array<Q, 3>;
using Tet = std::array<int, 4>;

/// Prints the message and exits with status 1.
[[noreturn]] void fail(const std::string& what);

/// Vertex i of the reference tetrahedron (1,1,1), (-1,1,-1), (1,-1,-1), (-1,-1,1) (positive).
QP refPoint(int i);
/// 6 * signed volume of (a, b, c, d).
Q det6(const QP& a, const QP& b, const QP& c, const QP& d);
int sign(const Q& q);

// The polygon corners of a three-value case (mt::casePolygon).
struct Polygon
{
  int size = 0;
  int corners[4] = { -1, -1, -1, -1 };
  int faceVertex = -1;
  int cls = 0;
};

Polygon polygonOf(int c81);
/// The three-value case (0..80) of the values s for the value q.
int case81(const Q s[4], const Q& q);

// A block's vertices: table index -> position.
struct PointSet
{
  std::vector<int> ids;
  std::vector<QP> pts;
  void add(int id, const QP& p)
  {
    this->ids.push_back(id);
    this->pts.push_back(p);
  }
};

/// The block of the tet between lo and hi (closed; null = unbounded) for values s.
PointSet blockPoints(const Q s[4], const Q* lo, int loBase, const Q* hi, int hiBase);

struct Facet
{
  int v[3];
  int from, to;
};

struct Block
{
  std::vector<Tet> tets;
  std::vector<Facet> facets;
  std::vector<int> orders; // (1 << facets) * tets
  std::vector<std::vector<int>> faces; // boundary polygons, cyclic, outward (right-hand rule)
  int cyclicPatterns = 0;
  bool operator<(const Block& o) const
  {
    if (this->tets != o.tets)
      return this->tets < o.tets;
    return false;
  }
};

/// The block's Delaunay tetrahedralization (exact, CGAL), internal facets,
/// orderings for every facet pattern and boundary faces.
Block makeBlock(const PointSet& ps);

/// The conforming (pulling) decompositions of the block checked for every
/// vertex; returns the largest number of tets over the vertices.
int checkPulling(const Block& b, const PointSet& ps, const std::string& where);
/// Sum of 6*volume over a block's tets for the values s; fails on a non-positive tet.
Q blockVolume6(const Block& b, const PointSet& ps, const std::string& where);
/// Sum of 6*volume over a block's tets; false when one is not positive.
bool volume6(const Block& b, const PointSet& ps, Q& sum);

} // namespace splitgen
