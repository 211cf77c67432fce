// TetViz kernel: conforming tetrahedralization of a structured (regular or
// curvilinear) grid of hexahedra.
//
// Six tets per hexahedron: the Kuhn (Freudenthal) split, every tet sharing the
// main diagonal v0-v6; every face diagonal is translation invariant, so
// neighbouring cells agree. Five tets per hexahedron: a central tet and four
// corner tets, the two mirror templates alternating in a checkerboard on
// (i+j+k) parity, so the face diagonals of neighbours agree.
// Points are numbered i + ni*(j + nj*k) (VTK's structured order); cells are
// emitted in VTK's cell order, 5 or 6 consecutive tets per cell.
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <array>
#include <vector>

namespace tetviz
{

enum class HexSplit
{
  Five = 5,
  Six = 6
};

/// Tetrahedra (4 ids each) of the grid with point dimensions dims (each >= 2
/// for a 3D grid; a dimension of 1 gives no cells). Tets are positive for a
/// right-handed grid (x along i, y along j, z along k). `cellMask`, when not
/// empty, says which hexahedra (VTK cell order) to split (others are skipped,
/// e.g. blanked cells); `sourceCell` receives the hexahedron of each tet.
/// `parity` (0 or 1) is the (i+j+k) parity of the grid's first cell in a
/// larger grid: a sub-grid (a piece of a parallel run, whose first cell is
/// at index offset (a, b, c) of the whole grid) split with parity (a+b+c)&1
/// gets the 5-tet templates of the whole grid's cells, so the union of the
/// pieces' tets is the whole grid's split (6 tets: no effect, Kuhn's split
/// is translation invariant).
std::vector<Id> splitStructuredGrid(const std::array<Id, 3>& dims, HexSplit split,
  const std::vector<unsigned char>& cellMask = {}, std::vector<Id>* sourceCell = nullptr,
  const Monitor& m = silentMonitor(), int parity = 0);

/// Number of tetrahedra splitStructuredGrid gives for these arguments.
Id numberOfStructuredTets(const std::array<Id, 3>& dims, HexSplit split, const std::vector<unsigned char>& cellMask = {});

/// The same split written into caller-owned memory (e.g. a vtkCellArray's
/// connectivity, so nothing is copied afterwards): `tets` holds
/// 4 * numberOfStructuredTets ids, `sourceCell` (may be null) one per tet.
void splitStructuredGridInto(const std::array<Id, 3>& dims, HexSplit split, const std::vector<unsigned char>& cellMask,
  Id* tets, Id* sourceCell, const Monitor& m = silentMonitor(), int parity = 0);

/// Heights, one per grid point (VTK's structured order), of a lifting of the
/// split in index space: the tets of splitStructuredGrid(dims, split) are
/// exactly the lower facets of the points (i, j, k, h) (thesis 3.3.4), with
/// every bend strictly positive. Six tets (Kuhn, diagonal v0-v6):
/// h = |v|^2 + sum_{a<b} (v_a - v_b)^2, the quadratic form whose Delaunay
/// triangulation of the integer lattice is the Freudenthal one; five tets:
/// h = |v|^2 + [i+j+k even] / 2 (the even corners raised, so the central tet
/// on the odd vertices is a lower facet). For a grid whose points are an
/// affine image of the lattice these heights lift the tet mesh; for a smooth
/// curvilinear grid they are a start that leaves only the faces distorted
/// most to repair (LiftingOptions::startHeights).
std::vector<double> structuredLiftingHeights(const std::array<Id, 3>& dims, HexSplit split);

/// Splits one hexahedron given by its 8 point ids in VTK_HEXAHEDRON order.
/// `parity` chooses the 5-tet template (0 or 1). Appends to `out`.
void splitHexahedron(const Id hex[8], HexSplit split, int parity, std::vector<Id>& out);

} // namespace tetviz
