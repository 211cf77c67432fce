// TetViz kernel: visibility ordering of the cells of a tetrahedral complex
// (thesis chapter 3): the per-frame power-diagram sort, the MPVO topological
// sort with its non-convex extension and cycle breaking, and checkers that
// count visibility violations of any order.
//
// Power sort. With the power spheres of a lifting (PowerLifting.h), the power
// of the eye e with respect to the sphere of cell s is
//     pow(e, s) = |e - c_s|^2 - r_s^2 = |e|^2 - (a_s . e + b_s),
// where z = a_s . x + b_s (a_s = 2 c_s, b_s = r_s^2 - |c_s|^2) is the plane of
// lifted s. For two face-adjacent cells the difference of their powers
// vanishes on the plane of the shared face and the cell on the eye's side has
// the smaller power (the lifting is convex across the face): back to front is
// decreasing power, i.e. increasing a_s . e + b_s, the lifted plane evaluated
// at the eye. For a parallel projection with direction of projection d (from
// the eye into the scene) the eye is e0 - lambda d, lambda -> infinity:
//     a_s . (e0 - lambda d) + b_s = -lambda (a_s . d) + O(1),
// so back to front is increasing -a_s . d = -2 c_s . d (the limit of the power
// function; the O(1) term only matters when d is parallel to a face, where
// either order is right). The spheres are the whole per-frame state, and any
// subset of the cells sorts correctly with its parent's spheres (thesis
// Corollary 1).
#pragma once

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/LargeBuffer.h"
#include "tetviz/mesh/MeshView.h"

#include <cstdint>
#include <vector>

namespace tetviz
{

/// A viewpoint: perspective (the eye position) or parallel (the direction of
/// projection, from the eye into the scene).
struct View
{
  bool parallel = false;
  Vec3 eye{ 0.0, 0.0, 0.0 };
  Vec3 direction{ 0.0, 0.0, -1.0 };

  static View perspective(const Vec3& eye)
  {
    View v;
    v.eye = eye;
    return v;
  }
  static View orthographic(const Vec3& direction)
  {
    View v;
    v.parallel = true;
    v.direction = direction;
    return v;
  }
};

enum class SortDirection
{
  BackToFront,
  FrontToBack
};

/// Per-frame power-diagram sort. Thread-safe for concurrent sort() calls only
/// with distinct workspaces (the member workspace is used by sort()).
class PowerSort
{
public:
  /// spheres: 4 doubles per cell (centre x, y, z, squared radius), in any
  /// common frame (e.g. LiftingResult::spheres, or a subset of them).
  void setSpheres(const double* spheres, Id numberOfCells);
  void setSpheres(const std::vector<double>& spheres) { this->setSpheres(spheres.data(), static_cast<Id>(spheres.size() / 4)); }
  Id size() const { return static_cast<Id>(this->Planes.size() / 4); }

  /// Writes the cell ids 0..size()-1 in visibility order into order[0..size()).
  void sort(const View& view, SortDirection direction, Id* order);
  void sort(const View& view, SortDirection direction, std::vector<Id>& order)
  {
    order.resize(static_cast<size_t>(this->size()));
    this->sort(view, direction, order.data());
  }
  /// The sort key of every cell (increasing back to front), for inspection.
  void keys(const View& view, std::vector<double>& out) const;

private:
  // Lifted planes in a local frame (x' = (x - Origin) / Scale): a'x, a'y, a'z, b' per cell.
  std::vector<double> Planes;
  Vec3 Origin{ 0, 0, 0 };
  double Scale = 1.0;
  // Workspace.
  std::vector<std::uint64_t> KeyA, KeyB;
  std::vector<std::uint32_t> IdA, IdB;
};

/// Radix sort of doubles (ascending, stable): ids[i] are permuted with keys.
/// Exposed for the benchmark and tests.
void radixSortDoubles(std::vector<double>& keys, std::vector<std::uint32_t>& ids);

/// Topological (MPVO) visibility sort, Williams 1992: the face-adjacency graph
/// oriented by the eye, visited depth first (behind cells first, so the
/// post-order is back to front). Non-convex extension (Williams's MPVONC):
/// the depth-first visits start from the cells with a boundary face, in
/// decreasing distance of their centroid to the eye, so parts connected only
/// through empty space come out in depth order as far as centroids tell.
/// A back edge met in the visit is a cycle; it is broken (ignored) and counted.
class MPVOSort
{
public:
  /// Builds the face planes and adjacency (or uses `adjacency` when given).
  void setMesh(const MeshView& mesh, const FaceAdjacency* adjacency = nullptr, const Monitor& m = silentMonitor());
  Id size() const { return this->NumberOfCells; }

  struct Stats
  {
    Id cyclesBroken = 0;   // back edges met (each closes a cycle; ignored)
    Id facesOnPlane = 0;   // internal faces whose plane contains the eye (unconstrained)
    Id roots = 0;          // depth-first visits started
  };
  void sort(const View& view, SortDirection direction, Id* order, Stats* stats = nullptr);
  void sort(const View& view, SortDirection direction, std::vector<Id>& order, Stats* stats = nullptr)
  {
    order.resize(static_cast<size_t>(this->size()));
    this->sort(view, direction, order.data(), stats);
  }

private:
  Id NumberOfCells = 0;
  // Internal faces (numbered in the order of their first cell, the one of
  // smaller id): plane n.x = off with n pointing from the first cell into
  // the second (double), and the face's points for exact ties.
  Id NumberOfFaces = 0;
  // (LargeBuffer: filled in parallel, on huge pages where the system has them)
  LargeBuffer<double> FacePlane;   // 4 per face
  LargeBuffer<Id> FacePoints;      // 4 per face: the three corners, then the first cell's fourth
  std::vector<double> Points;      // copy of the coordinates (3 per point)
  LargeBuffer<Id> CellFace;        // 4 per cell: internal face id or -1
  LargeBuffer<Id> CellNbr;         // 4 per cell: the cell across face f, or -1
  std::vector<Id> BoundaryCells;   // cells with a boundary face
  std::vector<double> Centroids;   // 3 per boundary cell
  // Workspace.
  std::vector<signed char> Side;   // per face: +1 eye on the first cell's side, -1 second, 0 on the plane
  // Per cell: bit f set when the cell across face f is behind it (from
  // Side), so that the depth-first visit reads one cell's line and its
  // neighbours' colours, not every face's cells and side.
  std::vector<unsigned char> Behind;
  std::vector<unsigned char> Color;
  std::vector<std::pair<Id, int>> Stack;
  std::vector<std::pair<double, Id>> RootOrder;
};

/// Visibility violations between face-adjacent cells: for every internal face
/// of the mesh whose two cells are both in `order` (back to front; a subset of
/// the cells is allowed), the cell on the eye's side of the face plane (exact
/// orientation for a perspective view) must come later. Faces of zero-volume
/// cells, and faces whose plane contains the eye, are not counted.
struct FaceViolations
{
  Id faces = 0;       // internal faces checked
  Id violations = 0;
  Id onPlane = 0;     // eye on the face plane (either order is right)
  Id degenerate = 0;  // faces with a zero-volume cell (not checked)
  double fraction() const { return this->faces ? static_cast<double>(this->violations) / static_cast<double>(this->faces) : 0.0; }
};
FaceViolations countFaceViolations(const MeshView& mesh, const FaceAdjacency& adjacency, const View& view,
  const Id* order, Id count);

/// Ray-sampled check for occlusions of any kind (also between cells that are
/// not face-adjacent, through concavities or holes): rays from the eye (or
/// along the direction of projection) through random points of random cells;
/// along each ray the cells crossed, sorted by entry distance, must appear in
/// back-to-front order (the nearer later). Each distinct ordered pair is
/// counted once.
struct RayViolations
{
  Id rays = 0;
  Id pairs = 0;                 // distinct consecutive pairs met along rays
  Id violations = 0;
  Id nonAdjacentPairs = 0;      // of which the two cells share no face
  Id nonAdjacentViolations = 0;
};
RayViolations countRayViolations(const MeshView& mesh, const FaceAdjacency& adjacency, const View& view,
  const Id* order, Id count, Id numberOfRays, std::uint64_t seed = 1);

} // namespace tetviz
