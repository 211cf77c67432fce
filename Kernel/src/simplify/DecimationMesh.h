// TetViz kernel, private: the mutable mesh of the edge-collapse decimation
// (thesis 5.4): vertex stars, tets with alive flags and boundary-face flags,
// per-tet buckets of the removed data with their maximum error and warping,
// and the tentative evaluation / commit of one collapse v -> w.
#pragma once
#include "tetviz/mesh/Geometry.h"
#include "tetviz/simplify/Simplification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <utility>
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
  double dist2 = 0.0; ///< squared distance to the boundary (outside)
};

/// A uniform grid over the data's bounding box: the boundary faces (lazily
/// removed: an entry tet * 4 + face is valid while the tet is alive and the
/// face flagged) and the outside data (valid while outside).
struct Grid
{
  Vec3 lo{ { 0, 0, 0 } };
  double h = 1.0;
  std::array<int, 3> n{ { 1, 1, 1 } };
  std::vector<std::vector<Id>> faces, data;
  void setup(const Vec3& lo, const Vec3& hi, double cells);
  int cell(double x, int axis) const
  {
    const int c = static_cast<int>(std::floor((x - this->lo[axis]) / this->h));
    return c < 0 ? 0 : (c >= this->n[axis] ? this->n[axis] - 1 : c);
  }
  std::size_t index(int i, int j, int k) const
  {
    return (static_cast<std::size_t>(k) * this->n[1] + j) * this->n[0] + i;
  }
  /// Calls f(cell index) for every cell overlapping the box [a, b].
  template <class F>
  void forBox(const Vec3& a, const Vec3& b, F&& f) const
  {
    const int i0 = cell(a[0], 0), i1 = cell(b[0], 0), j0 = cell(a[1], 1), j1 = cell(b[1], 1);
    const int k0 = cell(a[2], 2), k1 = cell(b[2], 2);
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          f(this->index(i, j, k));
  }
};

/// The closest boundary face of a point. Faces whose distances differ by no
/// more than floating-point noise (relative kTie, absolute `slack`) are ties:
/// the measure (another closest-point computation) may pick any of them, so
/// the larger error is kept (e.g. a datum in a slot midway between its walls).
struct Nearest
{
  static constexpr double kTie = 1e-12;
  double dist2 = 1e300;
  double error = 0.0;
  Id ref = 0; ///< >= 0 new tet of the trial, < 0 existing tet -(ref + 1)
  double slack = 0.0; ///< absolute distance below which two distances tie
  /// The largest squared distance that ties with the best one.
  double reach2() const
  {
    if (this->dist2 >= 1e300)
    {
      return 1e300;
    }
    const double r = (std::sqrt(this->dist2) + this->slack) / (1.0 - kTie);
    return r * r;
  }
  bool ties(double d2) const
  {
    if (this->dist2 >= 1e300)
    {
      return false;
    }
    const double a = std::sqrt(d2), b = std::sqrt(this->dist2);
    return std::fabs(a - b) <= kTie * std::max(a, b) + this->slack;
  }
  void offer(double d2, double e, Id r)
  {
    if (this->ties(d2))
    {
      if (e > this->error)
      {
        this->error = e, this->ref = r;
      }
      this->dist2 = std::min(this->dist2, d2);
    }
    else if (d2 < this->dist2)
    {
      this->dist2 = d2, this->error = e, this->ref = r;
    }
  }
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
  std::vector<Id> dying; ///< oldTets, sorted
  /// Faces that are on the boundary after the collapse and not before (a, b,
  /// c, ref; ref >= 0: new tet, < 0: existing tet -(ref + 1)).
  std::vector<std::array<Id, 4>> freshFaces;
  /// Existing tets whose data change (lose or gain data), sorted.
  std::vector<Id> affected;
  double maxError = 0.0;
  double maxWarping = 0.0;
  /// The bounds of the evaluation: the relocation stops at the first datum
  /// above one of them (maxError / maxWarping are then lower bounds).
  double limitError = 1e300;
  double limitWarping = 1e300;
  /// Geometry: the tet of star(v) that would flip or go flat (the refusal
  /// holds while it is alive). Exceeded by the error at v alone (one
  /// placement): the tet of star(v) whose moved copy holds v (that error is
  /// the same while it is alive: exactly when v is strictly inside, up to
  /// rounding when v is on its boundary, see witnessStrict).
  Id witness = -1;
  bool witnessStrict = false;
  void clear()
  {
    this->oldTets.clear();
    this->newTets.clear();
    this->newFrom.clear();
    this->newFlags.clear();
    this->existingFlags.clear();
    this->placements.clear();
    this->dying.clear();
    this->freshFaces.clear();
    this->affected.clear();
    this->maxError = this->maxWarping = 0.0;
    this->witness = -1;
    this->witnessStrict = false;
  }
};

enum class TrialResult
{
  Topology,  ///< refused by the link condition or a boundary rule
  Geometry,  ///< a tet would flip or degenerate
  Located,   ///< valid; data relocated, maxError / maxWarping filled (within the limits)
  Exceeded,  ///< a relocated datum is above a limit; maxError / maxWarping are lower bounds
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
  std::vector<double> datumDist2; ///< squared distance to the boundary (outside data)
  std::vector<Id> datumTet;        ///< tet whose bucket holds the datum (-1: a vertex)
  std::vector<std::uint8_t> datumInGrid;
  double maxOutsideDist = 0.0; ///< upper bound of the distance of every outside datum
  Grid grid;
  std::vector<std::vector<Id>> star; ///< alive tets around each vertex
  std::vector<std::uint8_t> vertexAlive;
  std::vector<std::uint8_t> boundaryVertex; ///< v has a boundary face (kept up to date by commit)
  /// Bumped by commit whenever the tets of star(v), their order or their
  /// boundary flags change: what depends on star(v) only (its neighbours,
  /// the geometric test of a collapse of v, the error at v itself) is still
  /// valid while it stays the same.
  std::vector<std::uint32_t> starVersion;
  std::vector<Id> component;      ///< boundary component of a boundary vertex (-1: interior)
  std::vector<Id> componentSize;  ///< vertices left on each boundary component
  LazyMax errorMax, warpingMax;
  Id aliveTets = 0;
  Id aliveVertices = 0;

  /// Builds stars, boundary flags and boundary components from `tets`.
  void build(const Monitor& monitor);
  /// After build: the grid of boundary faces, and the data that are not
  /// vertices (`extra`, e.g. merged coincident points) placed in the mesh.
  void setupLocation(const std::vector<std::pair<Id, Id>>& extra); ///< (datum, coincident vertex)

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
  /// The relocation stops at the first datum whose error or warping is above
  /// limitError / limitWarping (TrialResult::Exceeded).
  TrialResult evaluate(Id v, Id w, Trial& trial, double limitError = 1e300, double limitWarping = 1e300);
  /// The link condition Lk(v) n Lk(w) = Lk(vw) on the complex coned over its
  /// boundary.
  bool linkCondition(Id v, Id w);
  /// For an evaluated collapse of a boundary vertex: whether the mesh after it
  /// would overlap itself (a moved boundary face meets another boundary face
  /// other than along shared vertices / edges, or a boundary face through v
  /// flips its normal); DecimationOverlap.cpp.
  bool foldsBoundary(const Trial& trial);
  /// After foldsBoundary() returned true: the existing boundary face (tet * 4
  /// + face) a moved face meets, or -1 when the fold is within the trial's
  /// own faces (a flipped face through v, two faces of the new star): the
  /// refusal then holds while star(v) and star(w) stay the same, and that
  /// face, if any, stays alive and on the boundary.
  Id foldWitness = -1;
  /// Applies an evaluated trial. Returns the ids of the created tets in
  /// `created`, and the existing tets whose data changed in `touched`.
  void commit(const Trial& trial, std::vector<Id>& created, std::vector<Id>& touched);

private:
  /// The error at v after the trial when v lies in a new tet (the first new
  /// tet that contains it, as relocate() places it; then also its placement
  /// in trial.placements, maxError set); -1 when v lies in none.
  double vertexError(Trial& trial) const;
  /// The relocation part of evaluate() (DecimationLocate.cpp).
  TrialResult relocate(Trial& trial, bool vBoundary);
  /// Closest face of the boundary after the trial (the whole boundary).
  Nearest nearest(const Vec3& q, double value, const Trial& trial);
  /// An empty Nearest with the tie slack of this mesh (1e-14 of the diagonal).
  Nearest emptyNearest() const
  {
    Nearest n;
    n.slack = 1e-14 / this->invDiag;
    return n;
  }
  std::uint8_t trialFlags(Id t, const Trial& trial) const;
  void addGridFace(Id t, int f);
  void offerFace(const Vec3& q, double value, const Id* abc, Id ref, Nearest& best) const;
  std::vector<std::uint32_t> FaceStamp, DatumStamp;
  mutable std::vector<std::uint32_t> NbrStamp; ///< neighbours(): vertices seen
  mutable std::uint32_t NbrTick = 0;
  std::uint32_t Stamp = 0, TrialStamp = 0;
  // scratch
  std::vector<Id> Lv, Lw, Le;
  std::vector<std::array<Id, 2>> LvE, LwE, LeE, Tmp2;
  std::vector<std::array<Id, 3>> LvT, LwT, Tmp3;
  std::vector<Id> TmpV;
  std::vector<std::array<double, 6>> Boxes; ///< bounding boxes of the new tets
};

/// Closest point of p on triangle (a, b, c): returns it and its barycentric
/// weights (u for a, v for b, w for c).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double bary[3]);

} // namespace decimation
} // namespace tetviz
