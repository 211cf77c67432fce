// TetViz kernel: the historical multiresolution model (thesis 6.2) and its
// uniform level-of-detail extraction.
//
// Every tetrahedron that ever existed during a simplification (a History of
// tetviz/simplify/Simplification.h) is given its life interval of accuracy
// [born, dies): the accuracies mu at which it belongs to the level of detail.
// A level of detail at mu is the set of tets with born <= mu < dies, one
// query of the kernel's interval tree (tetviz/contour/IntervalTree.h) in
// O(log h + k).
//
// Accuracy of a step: max(errorAfter, warpingAfter) (fractions), made
// monotone along the history (running minimum for a refinement, running
// maximum for a decimation), A_k for step k. With c the step that created a
// tet (-1: initial mesh) and r the step that destroyed it (n: never):
//  - decimation (fine -> coarse): [A_c, A_r), A_{-1} = 0, A_n = +inf: from the
//    error after the step that created it to the error after the one that
//    destroyed it;
//  - refinement (coarse -> fine): [A_{r-1}, A_{c-1}), A_{-2} = +inf and
//    born = 0 when r = n: the mesh after step k is the level for
//    A_k <= mu < A_{k-1}, so a tet lives from the error before the step that
//    destroyed it (the error of the finest mesh holding it) to the error
//    before the step that created it.
// So the extraction at mu is exactly historyMesh(history, historyStepsFor(
// history, mu, mu)) (the simplification run to mu), for any mu >= 0. A tet
// with an empty interval (created and destroyed at the same accuracy) is in
// the model but in no uniform level.
#pragma once
#include "tetviz/Core.h"
#include "tetviz/contour/IntervalTree.h"
#include "tetviz/simplify/Simplification.h"

#include <array>
#include <vector>

namespace tetviz
{

struct HistoricalModel
{
  /// Every tet that ever existed (History::tets), over input point ids.
  std::vector<std::array<Id, 4>> tets;
  /// Life interval of accuracy, fractions: alive for born <= mu < dies
  /// (dies = +inf: never destroyed).
  std::vector<double> born;
  std::vector<double> dies;
  /// Step that created / destroyed each tet (-1: initial mesh / never).
  std::vector<Id> createdBy;
  std::vector<Id> destroyedBy;
  bool refinement = true;
  double scalarRange = 0.0;
  double diagonal = 0.0;
  /// Accuracy range of the levels: the finest and the coarsest level of the
  /// history (fractions).
  double finest = 0.0;
  double coarsest = 0.0;
  Id numberOfSteps = 0;
  /// Measured accuracy of the history's meshes, as recorded (max of the
  /// error and the warping, not made monotone): [0] before step 0 (0 for a
  /// decimation), [k + 1] after step k.
  std::vector<double> stepAccuracy;
  Id numberOfTets() const { return static_cast<Id>(this->tets.size()); }
};

/// The historical model of `history`. Throws tetviz::Error on an
/// inconsistent history (a tet created or removed twice, ids out of range).
HistoricalModel buildHistoricalModel(const History& history);

/// The life intervals from the per-tet history arrays and the step
/// accuracies alone (what buildHistoricalModel computes; a model file can
/// leave tvBorn/tvDies out and have them back from this). born/dies: count
/// values each. Throws tetviz::Error on a step out of range.
void intervalsFromHistory(const Id* createdBy, const Id* destroyedBy, Id count, const std::vector<double>& stepAccuracy,
  bool refinement, double* born, double* dies);

/// The history a model was built from, back from its per-tet arrays (the
/// tets, createdBy, destroyedBy) and its stepAccuracy: steps with their
/// removed/created tets and errorBefore/errorAfter = the step accuracies
/// (warping 0, the accuracies already hold it). buildHistoricalModel of it
/// gives the same intervals. Throws tetviz::Error on inconsistent arrays.
History historyOfModel(const std::vector<std::array<Id, 4>>& tets, const Id* createdBy, const Id* destroyedBy,
  const std::vector<double>& stepAccuracy, bool refinement, double scalarRange = 0.0, double diagonal = 0.0);

/// Uniform level-of-detail extraction over life intervals: built once, then
/// every query costs O(log h + k). Queries are read-only (concurrent-safe).
class LevelOfDetail
{
public:
  LevelOfDetail() = default;
  /// born/dies: count intervals as in HistoricalModel (NaN or born >= dies:
  /// the tet is in no level). Throws tetviz::Error on NaN-free bad input.
  void build(const double* born, const double* dies, Id count, const Monitor& m = silentMonitor());
  void build(const HistoricalModel& model, const Monitor& m = silentMonitor());
  void clear();
  bool empty() const { return this->Tree.empty(); }

  /// Ids of the tets alive at mu (born <= mu < dies), in tree order.
  /// Throws tetviz::Error when mu < 0 or is NaN.
  void extract(double mu, std::vector<Id>& out) const;
  /// How many tets are alive at mu.
  Id count(double mu) const;
  /// Calls f(const Id* ids, Id n) per contiguous run of alive tet ids.
  template <class F>
  void visit(double mu, F&& f) const
  {
    checkAccuracy(mu);
    this->Tree.visit(mu, std::forward<F>(f));
  }

  /// The finest (smallest) accuracy mu >= 0 whose level has at most
  /// maxTets tets; throws tetviz::Error when no level is that small.
  double finestWithin(Id maxTets) const;

  /// Number of tets in the model (alive or not at any level).
  Id numberOfTets() const { return this->Count; }
  std::size_t memoryBytes() const;
  const IntervalTree& tree() const { return this->Tree; }

  static void checkAccuracy(double mu);

private:
  IntervalTree Tree;
  Id Count = 0;
  /// The level's tet count is constant between consecutive breakpoints
  /// (distinct born/dies values): Counts[i] for mu in [Breaks[i], Breaks[i+1]).
  std::vector<double> Breaks;
  std::vector<Id> Counts;
};

} // namespace tetviz
