// TetViz kernel: table-driven splitting of a tetrahedron by parallel
// isosurfaces, and the local visibility order of the pieces (thesis chapter 4:
// 4.1.1 splitting, 4.1.2 sorting the decomposition, 4.2 multiple isosurfaces,
// 4.2.1 depth sorting, 4.2.2 building the table; vertex classification of
// section 2.2).
//
// Inside one tetrahedron the field is linear, so every isosurface is a planar
// convex polygon (the Marching Tetrahedra facet of MarchingTetrahedra.h, same
// three-value classification and corner conventions) and several isosurfaces
// are parallel planes. They cut the tetrahedron into convex blocks; every
// block is decomposed into tetrahedra over the tet's vertices and the
// isosurface vertices, without any new vertex (thesis Figure 4.1).
//
// Tables (generated, never typed: Kernel/tools/generate_split_tables.cpp
// writes Kernel/src/split/generated/TetSplitTables.inc, and the ctest
// kernel.split_tables.regenerate checks the checked-in file byte for byte):
//  - single isosurface (thesis 4.1.1): one row per three-value case
//    (0..80, mt::caseIndex numbering: c_i = 0 below, 1 equal, 2 above, case =
//    sum c_i 3^i): the block below and the block above the value, as
//    tetrahedra over indices 0..3 (tet vertices) and 4..7 (corner k of the
//    isosurface polygon is index 4+k; a corner that is a tet vertex, grey in
//    the thesis's terms, is referenced by its tet index 0..3 instead), their
//    internal facets and the 2^f depth orderings;
//  - two isosurfaces (thesis 4.2): one row per five-value configuration
//    (0..624, c_i = 0 below both, 1 on the first, 2 between, 3 on the second,
//    4 above both; config = sum c_i 5^i): the inner block between the two
//    values, over indices 0..3, 4..7 (first isosurface's polygon corners),
//    8..11 (second's), up to six tetrahedra. Rows are filled where both
//    values bound the inner block with a facet of positive area: 194
//    configurations where both values cross the tet (a vertex below both and
//    one above both: 5^4 - 2*4^4 + 3^4), plus 8 where one value lies on a face
//    (three vertices on q1 and the fourth above q2, or three on q2 and the
//    fourth below q1): 202. The thesis counts 198 (4.2, footnote 3): its
//    class-5 rule (2.2) emits a face facet only when the fourth vertex is above
//    the value, which keeps the first 4 of those 8 and drops the other 4.
//    splitTetrahedron uses the 194 (a value touching a face does not cut).
// Each block is built on the regular tetrahedron with rational vertices
// (1,1,1), (-1,1,-1), (1,-1,-1), (-1,-1,1) (positive) with the class values of
// its configuration (0, 1, 2 for one value 1; 0..4 for the values 1 and 3),
// and tetrahedralized by CGAL's Delaunay triangulation with exact rational
// arithmetic (cospherical ties broken by CGAL's symbolic perturbation,
// deterministic); the generator checks that every tetrahedron has positive
// volume, that the volumes sum to the block's volume, and that the same
// decomposition stays valid for random values of the same configuration (so
// it is valid for every tetrahedron and every value of that configuration, not
// only the reference one). For 4 configurations (two vertices below both
// values, two above both: the inner block is a combinatorial cube) the
// class-value Delaunay has 7 tetrahedra; they are triangulated on the first
// perturbed values of the same configuration whose Delaunay has at most six.
// Up to 3 tetrahedra per single-isosurface block, 6 per inner block; up to 2
// and 6 internal facets.
//
// The Delaunay decomposition of a block depends on the tet's local vertex
// numbering (the ties are broken on the reference tet), so two tets sharing a
// face may cut it differently: fine for the on-the-fly path (each tet's pieces
// are drawn in its own slot of the global order), not for an explicit mesh:
// splitTetrahedronConforming decomposes the same blocks by a global vertex
// order instead (from the blocks' faces, also in the table).
//
// Depth orderings (thesis 4.1.2): for internal facet i of a block (the common
// triangle of two of its tetrahedra, stored oriented so that its normal
// points, in a positive tetrahedron, from tetrahedron `from` into `to`), bit i
// of the pattern is set when the eye is strictly on the normal's side. The
// table gives, for every pattern, a back-to-front order of the block's
// tetrahedra consistent with every facet (a topological order of the 2^f
// oriented adjacency graphs; acyclic: thesis Theorem 4). Patterns whose graph
// has a cycle (784 of the 5617) are ones no viewpoint produces; they get a
// deterministic order anyway (near-degenerate views).
//
// Degenerate values (a vertex exactly on a value): no piece of zero volume and
// no facet of zero area is ever produced (three-value classification). A value
// that only touches the tet in a vertex or an edge gives nothing; a value on
// which a whole face lies (MT class 5) gives a facet with onFace set, which
// the two tets of that face both report: a mesh draws it once by
// faceFacetOwner (the thesis rule of MarchingTetrahedra.h, plus the face
// adjacency when known). A tet whose four values are equal is one piece, no
// facet.
#pragma once

#include "tetviz/mesh/Geometry.h"
#include "tetviz/sort/VisibilitySort.h"

#include <cstdint>
#include <vector>

namespace tetviz
{

/// A vertex of a split tetrahedron: a tet vertex (a == b, 0..3) or the point of tet edge (a,b) at parameter t
/// (position (1-t) p_a + t p_b) where the field equals values[value].
/// Edge points have a < b (local vertex indices), t in (0,1) and t = (values[value] - s[a]) / (s[b] - s[a]).
/// A tet vertex has t = 0 and value = the index of the value it lies on, or -1.
struct SplitVertex
{
  int a = 0, b = 0;
  double t = 0;
  int value = -1;
};
/// A piece: a tet over SplitResult::vertices (positively oriented when the input tet is), in block `block`
/// (block k lies between values[k-1] and values[k]; block 0 below values[0], block n above values[n-1]).
/// A tet with a NaN scalar is one piece with block -1.
struct SplitPiece
{
  int v[4];
  int block;
};
/// An isosurface polygon on values[value]: 3 or 4 vertices, convex, cyclic, normal along increasing field
/// (right-hand rule, when the input tet is positively oriented; reversed in a negative one).
/// onFace: it lies on a face of the tetrahedron (face index in `face`, opposite vertex numbering as kTetFace).
struct SplitFacet
{
  int v[4];
  int count;
  int value;
  bool onFace;
  int face;
};
/// A block of a split tetrahedron (what orderSplit needs): pieces [firstPiece, firstPiece + count) are the tets
/// of table block `table` (split::blockById) in the table's order; table -1: a single piece (the whole tet).
struct SplitBlockRef
{
  int table;
  int firstPiece;
  int count;
  int block;
};
struct SplitResult
{
  /// vertices[0..3] are always the tet's four vertices; edge points follow, value by value.
  std::vector<SplitVertex> vertices;
  /// Pieces in block order (ascending block index).
  std::vector<SplitPiece> pieces;
  /// Facets in ascending value order (a facet on a face at the tet's minimum first, at its maximum last).
  std::vector<SplitFacet> facets;
  /// Blocks in ascending order (one per block with pieces).
  std::vector<SplitBlockRef> blocks;
  void clear();
};
/// Splits a tetrahedron with scalars s[4] by the ascending values[0..n) (n >= 0; n == 0 or no crossing: one piece).
/// Topology only, from the tables (any number of parallel isosurfaces: outer blocks from the 81-case table,
/// inner blocks from the 625-case table). No allocation when `out` is reused.
/// Values must be non-decreasing; a value equal to the previous one adds nothing (no empty block, no second
/// facet). NaN values are ignored.
void splitTetrahedron(const double s[4], const double* values, int n, SplitResult& out);
/// Conforming variant, for explicit meshes (tvTetraSplit): the same blocks, vertices, facets and block indices as
/// splitTetrahedron, but every block is decomposed by the pulling triangulation of a global vertex order (the cone
/// from the block's smallest vertex over the block faces not containing it, each face fanned from its smallest
/// vertex; the faces come from the table) instead of the table's Delaunay decomposition. The triangulation of a
/// face then depends on the face alone, so two tets sharing a face cut it the same way (a conforming mesh), and
/// pulling triangulations are regular (acyclic from every viewpoint). Order: tet vertices by pointIds[i], before
/// every edge point; edge points by (edgeIds[k] of their local edge kTetEdge[k], value index). At most six tets
/// per block (the generator checks it). SplitBlockRef::table is -2: no table order (orderSplit is for
/// splitTetrahedron's results).
void splitTetrahedronConforming(const double s[4], const double* values, int n, const Id pointIds[4],
  const Id edgeIds[6], SplitResult& out);
/// Items of a split tetrahedron in visibility order for a viewpoint (View and SortDirection from VisibilitySort.h),
/// given the positions of the tet's 4 vertices: blocks ordered by the side of the (parallel) isosurface planes the
/// eye is on (thesis 4.2.1), pieces inside a block by the table's orderings from the internal facets' orientations,
/// each isosurface facet between the two blocks it separates (a facet on a face of the tet: before every piece
/// when the eye is inside that face's half-space, after them otherwise).
struct SplitItem
{
  int kind;
  int index;
}; // kind 0: pieces[index], 1: facets[index]
void orderSplit(const SplitResult& r, const Vec3 p[4], const View& view, SortDirection direction, std::vector<SplitItem>& out);
/// Positions helper.
Vec3 splitVertexPosition(const SplitVertex& v, const Vec3 p[4]);

/// Which of the tets sharing a face facet (SplitFacet::onFace) draws it, so a mesh draws it once; the rule of
/// MarchingTetrahedra.h (thesis 2.2, class 5). `fourth` is the classification of the vertex opposite the face
/// in the tet across it (0 below the facet's value, 1 on it, 2 above; -1: no tet across, a boundary face;
/// -2: unknown / non-manifold), `self` and `other` the two tets' ids (for the extremum tie). Without adjacency
/// (fourth == -2) the thesis rule: the tet whose opposite vertex is above the value.
bool faceFacetOwner(const double s[4], const double* values, const SplitFacet& f, int fourth, Id self, Id other);

/// The generated tables, read-only (for tests and tools).
namespace split
{
constexpr int kMaxBlockTets = 6;
/// One block of a table row: tets over block indices (0..3 tet vertices, 4..7 first isosurface's polygon corners,
/// 8..11 second's), internal facets (with the two tets they separate), and for every pattern p in [0, 2^facets)
/// order(p)[0..tets) the back-to-front order.
struct Block
{
  int tetCount = 0;
  int facetCount = 0;
  const std::uint8_t (*tets)[4] = nullptr;
  const std::uint8_t (*facets)[5] = nullptr; // a, b, c, from, to
  const std::uint8_t* orders = nullptr;     // (1 << facetCount) * tetCount entries
  const std::uint8_t* order(int pattern) const { return this->orders + pattern * this->tetCount; }
};
/// Single-isosurface table, case 0..80 (mt::caseIndex); side 0: below the value, 1: above. Empty block: tetCount 0.
Block singleBlock(int caseIndex, int side);
/// Isosurface polygon of a case (the MarchingTetrahedra facet before its class-5 decision): corner codes
/// 0..5 = point on local edge kTetEdge[k], 6..9 = tet vertex code-6. Returns the corner count (0, 3 or 4).
int casePolygon(int caseIndex, int corners[4]);
/// A block of the pool by id (SplitBlockRef::table).
Block blockById(int id);
/// The boundary faces of pool block `id` (outward, right-hand rule, cyclic): faces[i] points to
/// [size, v0, v1, ...]; returns the number of faces.
int blockFaces(int id, const std::uint8_t* faces[8]);
/// Two-isosurface table, configuration 0..624 (sum c_i 5^i); the inner block (empty for most configurations).
Block innerBlock(int config);
/// Five-value configuration of s for values q1 <= q2 (-1 when a value is NaN).
int configIndex(const double s[4], double q1, double q2);
/// Table statistics as the generator found them.
struct Stats
{
  int singleCasesWithTwoBlocks;   // 81-case rows with a block on both sides
  int innerConfigurations;        // 625-case rows with an inner block (both values cross strictly)
  int innerWithFaceFacets;        // ... plus rows where one value lies on a face (inner block = whole tet side)
  int innerThesisRule;            // ... counting a face facet only when the thesis class-5 rule emits it
  int maxSingleTets, maxInnerTets, maxSingleFacets, maxInnerFacets;
};
Stats tableStats();
} // namespace split

} // namespace tetviz
