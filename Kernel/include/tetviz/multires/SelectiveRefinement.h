// TetViz kernel: variable-resolution extraction from the historical model
// (thesis 6.3, the Multiresolution Simplicial Model).
//
// Fragments. Read coarse to fine, the history is a sequence of fragments,
// each replacing a set of tets (its lower tets) with another (its upper tets)
// over the same region boundary: a refinement step k is fragment k (lower =
// the tets it removed, upper = those it created); a decimation step k (an
// edge collapse) undone is fragment n-1-k (lower = the tets it created, upper
// = those it removed). Every tet has the fragment that produces it (-1: it is
// in the coarsest mesh, a root) and the one that consumes it (-1: it is in
// the finest mesh, a leaf). Fragment g depends on f when g consumes a tet f
// produced: the dependency DAG.
//
// Any set of fragments closed under dependency (with every fragment, the ones
// it depends on) gives a conforming mesh: the tets whose producer is in the
// set (or roots) and whose consumer is not (or leaves); it is the mesh the
// history's replacements build when the set is applied in history order.
//
// Selective refinement: from the coarsest mesh, a tet t that the acceptance
// function rejects (error(t) > threshold(t)) has its consumer fragment
// applied, with every fragment it depends on first (recursively), until every
// tet is accepted or a leaf. The result is the smallest closed set whose mesh
// has every tet accepted (the minimal one is unique: the intersection of two
// such sets is one), so a larger threshold never applies more fragments.
//
// error(t): an upper bound of the field error and warping at the data in t
// (fraction): the smallest measured accuracy (max of the error and the
// warping, as the simplification records them after each step) over the
// meshes of the history that contain t; a datum located in t has an error
// at most error(t) in every mesh holding t, hence in an extracted one.
#pragma once
#include "tetviz/Core.h"
#include "tetviz/multires/HistoricalModel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

namespace tetviz
{

struct FragmentDag
{
  bool refinement = true; ///< the history's direction (fragments are always coarse -> fine)
  Id numberOfTets = 0;
  /// Per tet: producing / consuming fragment (-1: root / leaf).
  std::vector<Id> producer, consumer;
  /// Per fragment f: lower tets lower[lowerStart[f] .. lowerStart[f+1]), upper likewise.
  std::vector<Id> lowerStart, lower, upperStart, upper;
  /// The coarsest mesh.
  std::vector<Id> roots;
  /// Per tet: upper bound of the error at the data it holds (fraction).
  std::vector<double> tetError;
  /// The distinct step accuracies, ascending (the only values tetError takes).
  std::vector<double> accuracies;
  /// Per fragment g: the distinct fragments it depends on,
  /// parents[parentStart[g] .. parentStart[g+1]) (what visitParents visits,
  /// without repeats, in one contiguous run).
  std::vector<Id> parentStart, parents;
  Id numberOfFragments() const { return static_cast<Id>(this->lowerStart.empty() ? 0 : this->lowerStart.size() - 1); }
  /// The fragments g depends on (producers of its lower tets), with repeats.
  template <class F>
  void visitParents(Id g, F&& f) const
  {
    for (Id i = this->lowerStart[g]; i < this->lowerStart[g + 1]; ++i)
    {
      if (this->producer[this->lower[i]] >= 0)
      {
        f(this->producer[this->lower[i]]);
      }
    }
  }
  std::size_t memoryBytes() const;
};

/// The fragments and their DAG from per-tet history arrays: createdBy /
/// destroyedBy the step that created / destroyed each tet (-1: initial mesh /
/// never), stepAccuracy[0] the accuracy before step 0 (refinement; 0 for a
/// decimation, whose initial mesh is exact) and stepAccuracy[k + 1] the one
/// after step k (n + 1 values for n steps). Throws tetviz::Error on
/// inconsistent arrays (a step out of range, a tet destroyed before it is
/// created, a negative or NaN accuracy).
FragmentDag buildFragmentDag(const Id* createdBy, const Id* destroyedBy, Id numberOfTets,
  const std::vector<double>& stepAccuracy, bool refinement);
FragmentDag buildFragmentDag(const HistoricalModel& model);

/// Selective refinement over a FragmentDag (the DAG must outlive it). Keeps
/// its work arrays between extractions (an extraction costs the fragments it
/// applies and the tets they touch, not the model's size).
class SelectiveRefinement
{
public:
  explicit SelectiveRefinement(const FragmentDag& dag)
    : Dag(&dag)
    , Alive(static_cast<std::size_t>(dag.numberOfTets), 0)
    , Applied(static_cast<std::size_t>(dag.numberOfFragments()), 0)
  {
  }

  /// The mesh of the smallest dependency-closed fragment set in which every
  /// tet t has tetError[t] <= threshold(t) or is a leaf: its tet ids in
  /// `out`. Returns their number. [lowest, highest]: bounds the caller
  /// guarantees for every threshold(t) (a tet whose error is within
  /// `lowest` is accepted, one over `highest` refined, without calling
  /// threshold; the default bounds call it for every candidate).
  template <class Threshold>
  Id extract(Threshold&& threshold, std::vector<Id>& out, double lowest = -HUGE_VAL, double highest = HUGE_VAL)
  {
    const FragmentDag& d = *this->Dag;
    const std::uint32_t e = this->nextEpoch();
    out.clear();
    this->Touched.clear();
    this->Work.clear();
    this->LastApplied = 0;
    for (Id t : d.roots)
    {
      this->Alive[t] = e;
      this->Touched.push_back(t);
      this->Work.push_back(t);
    }
    while (!this->Work.empty())
    {
      const Id t = this->Work.back();
      this->Work.pop_back();
      const Id f = d.consumer[t];
      if (f < 0 || this->Alive[t] != e || this->Applied[f] == e)
      {
        continue;
      }
      const double err = d.tetError[t];
      if (err <= lowest || (err <= highest && err <= threshold(t)))
      {
        continue;
      }
      this->apply(f, e);
    }
    for (Id t : this->Touched)
    {
      if (this->Alive[t] == e)
      {
        out.push_back(t);
      }
    }
    return static_cast<Id>(out.size());
  }

  /// Tet budget: the extraction with thresholds max(threshold(t), m) for the
  /// smallest m in {0} + dag.accuracies such that it has at most maxTets tets
  /// (a binary search over m: the result fits and the next smaller m does
  /// not). Returns m (0: the threshold fits as is). Throws tetviz::Error when
  /// even the coarsest mesh has more than maxTets tets.
  template <class Threshold>
  double extractWithin(Threshold&& threshold, Id maxTets, std::vector<Id>& out, double lowest = -HUGE_VAL,
    double highest = HUGE_VAL)
  {
    const FragmentDag& d = *this->Dag;
    if (this->extract(threshold, out, lowest, highest) <= maxTets)
    {
      return 0.0;
    }
    if (static_cast<Id>(d.roots.size()) > maxTets)
    {
      std::ostringstream s;
      s << "multires: no mesh of the model has at most " << maxTets << " tets (the coarsest has " << d.roots.size()
        << ")";
      throw Error(s.str());
    }
    auto raised = [&threshold](double m) { return [&threshold, m](Id t) { return std::max(double(threshold(t)), m); }; };
    // invariant: m = accuracies[lo] (or 0 for lo = -1) exceeds, accuracies[hi] fits
    // (the largest accuracy accepts every tet: the coarsest mesh).
    Id lo = -1, hi = static_cast<Id>(d.accuracies.size()) - 1;
    while (hi - lo > 1)
    {
      const Id mid = lo + (hi - lo) / 2;
      const double m = d.accuracies[mid];
      if (this->extract(raised(m), out, std::max(lowest, m), std::max(highest, m)) <= maxTets)
      {
        hi = mid;
      }
      else
      {
        lo = mid;
      }
    }
    const double m = d.accuracies[hi];
    this->extract(raised(m), out, std::max(lowest, m), std::max(highest, m));
    return m;
  }

  /// Fragments applied by the last extraction.
  Id appliedFragments() const { return this->LastApplied; }

private:
  std::uint32_t nextEpoch()
  {
    if (++this->Epoch == 0)
    {
      std::fill(this->Alive.begin(), this->Alive.end(), 0);
      std::fill(this->Applied.begin(), this->Applied.end(), 0);
      this->Epoch = 1;
    }
    return this->Epoch;
  }

  /// Applies f after every fragment it depends on (iteratively: the DAG can
  /// be as deep as the history is long).
  void apply(Id f, std::uint32_t e)
  {
    const FragmentDag& d = *this->Dag;
    this->Stack.clear();
    this->Stack.push_back(f);
    while (!this->Stack.empty())
    {
      const Id g = this->Stack.back();
      if (this->Applied[g] == e)
      {
        this->Stack.pop_back();
        continue;
      }
      bool ready = true;
      for (Id i = d.parentStart[g]; i < d.parentStart[g + 1]; ++i)
      {
        const Id p = d.parents[i];
        if (this->Applied[p] != e)
        {
          this->Stack.push_back(p);
          ready = false;
        }
      }
      if (!ready)
      {
        continue;
      }
      this->Stack.pop_back();
      this->Applied[g] = e;
      ++this->LastApplied;
      for (Id i = d.lowerStart[g]; i < d.lowerStart[g + 1]; ++i)
      {
        this->Alive[d.lower[i]] = 0;
      }
      for (Id i = d.upperStart[g]; i < d.upperStart[g + 1]; ++i)
      {
        const Id t = d.upper[i];
        this->Alive[t] = e;
        this->Touched.push_back(t);
        this->Work.push_back(t);
      }
    }
  }

  const FragmentDag* Dag;
  std::vector<std::uint32_t> Alive, Applied;
  std::uint32_t Epoch = 0;
  std::vector<Id> Work, Stack, Touched;
  Id LastApplied = 0;
};

} // namespace tetviz
