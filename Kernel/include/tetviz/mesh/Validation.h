// TetViz kernel: validation and repair of a tetrahedral complex.
// Every finding is reported in one structured result; repair never changes a
// mesh silently: it says what it did in a RepairReport.
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace tetviz
{

struct ValidationOptions
{
  bool checkDuplicatePoints = true;
  bool checkFaces = true;
  bool checkScalars = true;
};

struct ValidationReport
{
  Id numberOfPoints = 0;
  Id numberOfTets = 0;
  /// Input cells that are not tetrahedra (filled by the caller that knows the
  /// cell types, e.g. the VTK layer; the kernel only sees tetrahedra).
  std::vector<Id> nonTetCells;
  /// Tets whose point ids are out of range (they are skipped by every other check).
  std::vector<Id> badIndexTets;
  /// Tets with a repeated point id (combinatorially degenerate).
  std::vector<Id> repeatedVertexTets;
  /// Exact orientation is zero (coplanar corners), repeated ids excluded.
  std::vector<Id> zeroVolumeTets;
  /// Exact orientation is negative.
  std::vector<Id> invertedTets;
  /// (point, representative): point has exactly the position of representative < point.
  std::vector<std::pair<Id, Id>> duplicatePoints;
  /// Faces shared by more than two tetrahedra (sorted point-id triples).
  std::vector<std::array<Id, 3>> nonManifoldFaces;
  /// Points that no tetrahedron uses.
  std::vector<Id> unusedPoints;
  /// Points whose scalar is NaN or infinite.
  std::vector<Id> nonFiniteScalars;
  Id boundaryFaces = 0;
  Id internalFaces = 0;
  double totalVolume = 0.0; // signed sum

  /// True when nothing at all was found.
  bool clean() const;
  /// True when the complex can be used by the algorithms (only findings that
  /// every algorithm tolerates: duplicates, unused points, zero volume).
  bool usable() const;
  /// Human-readable multi-line summary.
  std::string summary() const;
};

ValidationReport validate(const MeshView& mesh, const ValidationOptions& options = {},
  const Monitor& m = silentMonitor());

struct RepairOptions
{
  bool reorientInverted = true;
  bool dropZeroVolume = false;      // coplanar tets
  bool dropRepeatedVertex = true;   // tets with a repeated point id
};

struct RepairReport
{
  Id reoriented = 0;
  Id droppedZeroVolume = 0;
  Id droppedRepeatedVertex = 0;
  /// For each output tet, the input tet it came from.
  std::vector<Id> sourceTet;
  std::string summary() const;
};

/// Returns a repaired copy (points and scalars copied, tets rewritten).
/// Inverted tets get two vertices swapped so every tet is positive; when every
/// tet of the mesh is inverted (a left-handed grid) they are all reoriented
/// the same way, so the result is consistent.
TetMesh repair(const MeshView& mesh, const RepairOptions& options, RepairReport& report,
  const Monitor& m = silentMonitor());

} // namespace tetviz
