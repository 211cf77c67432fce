// TetViz kernel: the level of detail that fits a frame-time budget while the
// camera moves (thesis 6.1: coarse levels for interaction, the full
// resolution when the view stops).
//
// The rendering cost is calibrated from the last `window` frames rendered
// (their tets t, seconds s and, when the renderer reports them, pixel
// fragments F: the per-pixel work of a ray-integrating mapper such as
// tvProjectedTetrahedraMapper, which falls much more slowly than the tets):
//  - without fragments: seconds per tet = (sum of s) / (sum of t), the cost
//    of t tets p(t) = t * that;
//  - with fragments (every frame of the window has them): the fragments of a
//    level, F(t) = k t^alpha, fitted in log-log space over the window (alpha
//    in [0.2, 1], fitted once the window's tets spread by 1.5x; before, the
//    last alpha fitted, at first 1/3: a ray crosses ~ t^(1/3) tets of a
//    uniform level), and the seconds s = b t + c F (b, c >= 0) fitted
//    to the frames by least squares on the relative residuals. When that fit
//    is ill-conditioned or not positive (tets and fragments moved together),
//    p(t) = max(b1 t, c1 F(t)) of the two one-term fits: the conservative
//    one both ways (the tet term for more tets, the fragment term for fewer).
// A safety factor covers what the model does not (the view changes the
// fragments, the machine's load the seconds): the largest ratio of measured
// to predicted seconds over the window's frames (>= 1, at most maxSafety;
// frames that left the window are forgotten with their spread). A moving
// frame gets the most tets t with safety p(t) <= margin * budget, never more
// than maxGrowth times the most tets calibrated (extrapolation is unsure) and
// never fewer than minimumTets. Under an exact cost model the safety is 1 and
// the count converges to the one whose cost is the budget. No clock is read
// here: the caller measures its frames (or a test injects a cost model).
//
// The view of the next frame (a turntable changes the fragments of one level
// by 2.6x on Blunt Fin) is known to the caller: with the geometric estimate E
// of a level's fragments in that view (tetviz/multires/FragmentEstimate.h),
// recorded with every frame, the measured fragments are F = r E with r the
// median ratio of the window, and the next frame is chosen by
// tetsForMovingFrame(anchorTets, anchorEstimate): a level of anchorTets tets
// estimated at anchorEstimate in the next view gives F(t) = r anchorEstimate
// (t / anchorTets)^alpha there (the caller extracts the level it gets and asks
// again: tvMultiresLevelOfDetail). The safety factor then compares each
// frame's seconds with b t + c r E of its own estimate.
#pragma once
#include "tetviz/Core.h"

#include <deque>

namespace tetviz
{

struct FrameBudgetOptions
{
  double budgetSeconds = 0.1; ///< seconds allowed to a frame while moving (> 0)
  Id initialTets = 20000;     ///< tets of the first moving frame (nothing measured yet)
  Id minimumTets = 1;         ///< never fewer (the coarsest level is used anyway when finer ones do not fit)
  int window = 4;             ///< frames of the calibration (>= 1)
  double margin = 1.0;        ///< fraction of the budget aimed at (0, 1]
  double maxGrowth = 2.0;     ///< a moving frame has at most this times the most tets calibrated (>= 1)
  double maxSafety = 2.0;     ///< cap of the safety factor (>= 1; 1: no safety factor)
};

class FrameBudget
{
public:
  /// Throws tetviz::Error when budgetSeconds <= 0 or not finite, window < 1,
  /// margin outside (0, 1], initialTets < 1, maxGrowth or maxSafety < 1.
  explicit FrameBudget(const FrameBudgetOptions& options = {});

  /// The most tets of the next frame while the camera moves.
  Id tetsForMovingFrame() const;

  /// The most tets of the next frame in a view where a level of `anchorTets`
  /// tets is estimated at `anchorEstimate` fragments (see above); the same as
  /// tetsForMovingFrame() until the calibration uses fragments and estimates.
  Id tetsForMovingFrame(Id anchorTets, double anchorEstimate) const;

  /// A frame rendered: its tets, its seconds (>= 0), its pixel fragments
  /// (< 0: not reported) and the geometric estimate of its fragments made for
  /// its view before it was rendered (< 0: none). Frames of 0 tets are ignored.
  void record(Id tets, double seconds, double fragments = -1.0, double estimate = -1.0);

  /// The predicted seconds of a frame of `tets` tets (the cost model times
  /// the safety factor); 0 before any frame.
  double predictedSeconds(Id tets) const;
  /// The predicted seconds of a level of `tets` tets whose fragments in the
  /// next view are estimated at `estimate` (safety included; without
  /// estimates in the calibration, predictedSeconds(tets)).
  double predictedSeconds(Id tets, double estimate) const;
  /// Measured fragments per estimated fragment (median of the window; 1 before any).
  double fragmentRatio() const { return this->model.ratio; }
  /// True when the calibration uses the estimates (every frame of the window has one).
  bool usesEstimates() const { return this->model.estimates; }
  /// Seconds per tet of the calibration (sum of seconds / sum of tets); 0 before any frame.
  double secondsPerTet() const;
  /// The safety factor of the calibration (1 before any frame).
  double safety() const;
  /// True when the calibration uses the fragment term (every frame of the window reported fragments).
  bool usesFragments() const;
  int framesRecorded() const { return this->recorded; }
  const FrameBudgetOptions& options() const { return this->opts; }

  /// Forget the calibration (e.g. the image size or the transfer function changed).
  void reset();

private:
  FrameBudgetOptions opts;
  struct Frame
  {
    Id tets;
    double seconds;
    double fragments;
    double estimate;
  };
  std::deque<Frame> frames;
  int recorded = 0;
  // the cost model of the window (refit at every record)
  struct Model
  {
    bool fragments = false;
    double perTet = 0;            // b (or the seconds per tet without fragments)
    double perFragment = 0;       // c
    double k = 0, alpha = 1.0 / 3; // F(t) = k t^alpha
    bool conservative = false;    // p(t) = max(b1 t, c1 F(t))
    double b1 = 0, c1 = 0;
    double safety = 1;
    bool estimates = false; // every frame of the window has fragments and an estimate
    double ratio = 1;       // r: measured / estimated fragments
  } model;
  double lastAlpha = 1.0 / 3;
  void fit();
  double cost(double tets) const; // the model without the safety factor
  double costWith(double tets, double fragments) const; // the same with the fragments given
  template <class Cost>
  Id largestFitting(const Cost& cost) const; // the most tets whose safety * cost(t) fits (FrameBudget.cpp)
};

} // namespace tetviz
