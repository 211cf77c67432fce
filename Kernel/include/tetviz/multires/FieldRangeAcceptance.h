// TetViz kernel: the range-based acceptance of selective refinement (thesis
// 6.5): fine where the transfer function makes the field visible, coarse
// elsewhere.
//
// The important scalars. ScalarRangeSet is a union of closed intervals of
// the scalar axis; visibleRanges() gives the closure of the scalars a
// transfer function shows:
// - a continuous one (TransferFunction): where its opacity exceeds a
//   threshold (default 0: non-zero; the opacity is piecewise linear between
//   the nodes, constant beyond them with clamping, 0 without);
// - a discontinuous one (DiscontinuousTransferFunction, thesis 4.3): where
//   one of its blocks' opacity exceeds the threshold (over the block's
//   interval), plus the point of every C0 discontinuity (a jump, or a surface
//   of positive opacity): the thesis's "important values are the ones where
//   the DTF has a C0 discontinuity; the lowest importance to the values mapped
//   to a high transparency".
// Where the opacity is zero (or below the threshold) nothing is drawn, so the
// colour's variation there does not count.
//
// The acceptance (FieldRangeThreshold): a tet t of the model with vertex
// scalars in [lo, hi] and error bound e(t) (FragmentDag::tetError, a
// fraction of the scalar range R) holds data whose values lie in
// [lo - e(t) R, hi + e(t) R] (a datum located in t differs from the linear
// interpolation in t, a value in [lo, hi], by at most e(t) R). When that
// interval meets the important set, the threshold of t is the fine accuracy
// (the smaller of fine and coarse), else the coarse one. So in the selective
// refinement every datum whose value the transfer function shows is within
// the fine accuracy (or the model's finest), every other within the coarse
// one, and the mesh is conforming (SelectiveRefinement).
#pragma once
#include "tetviz/Core.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/multires/SelectiveRefinement.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace tetviz
{

class TransferFunction;
class DiscontinuousTransferFunction;

/// A union of closed scalar intervals (bounds may be +-infinity).
class ScalarRangeSet
{
public:
  /// Adds [lo, hi] (lo <= hi; NaN bounds throw tetviz::Error).
  void add(double lo, double hi);
  /// True when [lo, hi] meets the set.
  bool intersects(double lo, double hi) const
  {
    // the first interval whose upper end is >= lo
    auto it = std::lower_bound(this->I.begin(), this->I.end(), lo,
      [](const std::pair<double, double>& a, double v) { return a.second < v; });
    return it != this->I.end() && it->first <= hi;
  }
  bool contains(double s) const { return this->intersects(s, s); }
  bool empty() const { return this->I.empty(); }
  /// The disjoint intervals, ascending.
  const std::vector<std::pair<double, double>>& intervals() const { return this->I; }

private:
  std::vector<std::pair<double, double>> I; // disjoint, ascending (merged at every add)
};

/// The scalars where the opacity of `tf` exceeds `opacityThreshold` (closure).
/// Throws tetviz::Error when it has no opacity node.
ScalarRangeSet visibleRanges(const TransferFunction& tf, double opacityThreshold = 0.0);
/// The scalars a DTF shows: its blocks' opacity above the threshold and its
/// C0 discontinuities (see above). The DTF must be compiled.
ScalarRangeSet visibleRanges(const DiscontinuousTransferFunction& dtf, double opacityThreshold = 0.0);

/// The range acceptance over a model's tets (see above): `scalars` the model
/// points' values, `range` R (what the error fractions refer to).
struct FieldRangeThreshold
{
  const FragmentDag* dag = nullptr;
  const TetsView* tets = nullptr;
  const double* scalars = nullptr;
  double range = 0.0;
  const ScalarRangeSet* important = nullptr;
  double fine = 0.0, coarse = 0.0;

  /// True when the data of t may have an important value.
  bool isImportant(Id t) const
  {
    const Id* v = (*this->tets)[t];
    double lo = this->scalars[v[0]], hi = lo;
    for (int k = 1; k < 4; ++k)
    {
      lo = std::min(lo, this->scalars[v[k]]);
      hi = std::max(hi, this->scalars[v[k]]);
    }
    const double pad = this->dag->tetError[t] * this->range;
    return this->important->intersects(lo - pad, hi + pad);
  }
  double operator()(Id t) const { return this->isImportant(t) ? std::min(this->fine, this->coarse) : this->coarse; }
};

} // namespace tetviz
