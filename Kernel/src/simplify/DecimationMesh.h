// TetViz kernel, private: the mutable mesh of the edge-collapse decimation
// (thesis 5.4): vertex stars, tets with alive flags and boundary-face flags,
// per-tet buckets of the removed data with their maximum error and warping,
// and the tentative evaluation / commit of one collapse v -> w.
#pragma once
#include "tetviz/mesh/Geometry.h"
#include "tetviz/simplify/Simplification.h"

#include <array>
#include <cstdint>
#include <queue>
#include <vector>

namespace tetviz
{
namespace decimation
{

using Tet = std::array<Id, 4>;

/// Max of values attached to ids (a tet's error): every change pushes the new
/// value; stale entries (dead tet, value changed) are dropped when on top.
class LazyMax
{
public:
  void push(double value, Id id) { this->Heap.push({ value, id }); }
  template <class Valid>
  double top(const Valid& valid)
  {
    while (!this->Heap.empty() && !valid(this->Heap.top().second, this->Heap.top().first))
    {
      this->Heap.pop();
    }
    return this->Heap.empty() ? 0.0 : this->Heap.top().first;
  }
  std::size_t size() const { return this->Heap.size(); }

private:
  std::priority_queue<std::pair<double, Id>> Heap;
};

/// Where one datum goes after a collapse: new tet `target` (index into
/// Trial::newTets) or, when target < 0, existing tet -(target + 1).
struct Placement
{
  Id datum;
  Id target;
  double error;
  double warping;
  bool outside; ///< projected on the boundary (not inside the mesh)
};

/// A collapse v -> w evaluated without changing the mesh.
struct Trial
{
  Id v = -1;
  Id w = -1;
  std::vector<Id> oldTets;  ///< star(v)
  std::vector<Tet> newTets; ///< star(v) tets without w, v moved to w
  std::vector<Id> newFrom;  ///< the old tet each new tet comes from
  std::vector<std::uint8_t> newFlags; ///< boundary-face flags of the new tets
  /// Boundary collapses: new boundary flags of the tets of star(w) that stay
  /// (sorted by tet id).
  std::vector<std::pair<Id, std::uint8_t>> existingFlags;
  std::vector<Placement> placements;
  /// Boundary collapses: the alive tets around w that stay (sorted), their
  /// boundary flags after the collapse, and those whose data change with
  /// their new maximum error over the data they keep.
  std::vector<Id> region;
  std::vector<std::uint8_t> regionFlags;
  std::vector<std::pair<Id, std::array<double, 2>>> affected;
  double maxError = 0.0;
  double maxWarping = 0.0;
  void clear()
  {
    this->oldTets.clear();
    this->newTets.clear();
    this->newFrom.clear();
    this->newFlags.clear();
    this->existingFlags.clear();
    this->placements.clear();
    this->region.clear();
    this->regionFlags.clear();
    this->affected.clear();
    this->maxError = this->maxWarping = 0.0;
  }
};

enum class TrialResult
{
  Topology,  ///< refused by the link condition or a boundary rule
  Geometry,  ///< a tet would flip or degenerate
  Located,   ///< valid; data relocated, maxError / maxWarping filled
};

class Mesh
{
public:
  // Input (read-only after setup).
  std::vector<Vec3> P;
  std::vector<double> F;
  double invRange = 1.0; ///< 1 / scalar range (1 when the range is 0)
  double invDiag = 1.0;  ///< 1 / bounding-box diagonal

  // Every tet that ever existed (input point ids, positive), and its state.
  std::vector<Tet> tets;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint8_t> bflags; ///< bit f: face f (opposite local vertex f) is on the boundary
  std::vector<std::vector<Id>> bucket; ///< removed data related to the tet
  std::vector<double> tetError, tetWarping;
  /// Per datum (input point): its error and warping where it is placed, and
  /// whether it is outside the mesh (projected on the boundary).
  std::vector<double> datumError, datumWarping;
  std::vector<std::uint8_t> datumOutside;
  std::vector<std::vector<Id>> star; ///< alive tets around each vertex
  std::vector<std::uint8_t> vertexAlive;
  std::vector<std::uint8_t> boundaryVertex; ///< v has a boundary face (kept up to date by commit)
  std::vector<Id> component;      ///< boundary component of a boundary vertex (-1: interior)
  std::vector<Id> componentSize;  ///< vertices left on each boundary component
  LazyMax errorMax, warpingMax;
  Id aliveTets = 0;
  Id aliveVertices = 0;

  /// Builds stars, boundary flags and boundary components from `tets`.
  void build(const Monitor& monitor);

  double meshError()
  {
    return this->errorMax.top([this](Id t, double e) { return this->alive[t] && this->tetError[t] == e; });
  }
  double meshWarping()
  {
    return this->warpingMax.top([this](Id t, double e) { return this->alive[t] && this->tetWarping[t] == e; });
  }

  bool isBoundaryVertex(Id v) const { return this->boundaryVertex[v] != 0; }
  bool computeBoundaryVertex(Id v) const;
  /// Distinct vertices adjacent to v; `boundaryOnly`: only those joined to v
  /// by a boundary edge.
  void neighbours(Id v, bool boundaryOnly, std::vector<Id>& out) const;
  /// Distance from v to the plane fitting its boundary neighbours (area-
  /// weighted normal of its boundary faces through their centroid), fraction
  /// of the diagonal; 0 for an interior vertex.
  double boundaryPlaneDistance(Id v) const;

  /// Evaluates v -> w: the boundary rules, the geometric test, relocation of
  /// the data of star(v) (and v) into the new tets, projections on the new
  /// boundary for data that fall outside. The link condition, the most costly
  /// test, is left to linkCondition(), called only for a collapse whose error
  /// is within the bound.
  TrialResult evaluate(Id v, Id w, Trial& trial);
  /// The link condition Lk(v) n Lk(w) = Lk(vw) on the complex coned over its
  /// boundary.
  bool linkCondition(Id v, Id w);
  /// Applies an evaluated trial. Returns the ids of the created tets in
  /// `created`, and the existing tets whose data changed in `touched`.
  void commit(const Trial& trial, std::vector<Id>& created, std::vector<Id>& touched);

private:
  // scratch
  std::vector<Id> Lv, Lw, Le;
  std::vector<std::array<Id, 2>> LvE, LwE, LeE, Tmp2;
  std::vector<std::array<Id, 3>> LvT, LwT, Tmp3;
  std::vector<Id> TmpV;
  std::vector<std::array<Id, 4>> Faces; ///< (a, b, c, target) boundary faces around w after the trial
  std::vector<std::array<double, 6>> Boxes; ///< bounding boxes of the new tets
};

/// Closest point of p on triangle (a, b, c): returns it and its barycentric
/// weights (u for a, v for b, w for c).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double bary[3]);

} // namespace decimation
} // namespace tetviz
