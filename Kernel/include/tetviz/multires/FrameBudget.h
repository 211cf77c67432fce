// TetViz kernel: the level of detail that fits a frame-time budget while the
// camera moves (thesis 6.1: coarse levels for interaction, the full
// resolution when the view stops).
//
// The rendering cost is calibrated from the frames rendered so far: seconds
// per tet = (sum of their seconds) / (sum of their tets) over the last
// `window` frames. Under a linear cost s = a + b t (a per-frame overhead, b
// per tet) the tets it allows, t' = budget / (s / t), converge to the count
// whose cost is the budget ((budget - a) / b): a frame over the budget
// lowers the next one's tets, one under it raises them. No clock is read
// here: the caller measures its frames (or a test injects a cost model).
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
};

class FrameBudget
{
public:
  /// Throws tetviz::Error when budgetSeconds <= 0 or not finite, window < 1,
  /// margin outside (0, 1] or initialTets < 1.
  explicit FrameBudget(const FrameBudgetOptions& options = {});

  /// The most tets of the next frame while the camera moves.
  Id tetsForMovingFrame() const;

  /// A frame rendered: its tets and its seconds (>= 0). Frames of 0 tets are ignored.
  void record(Id tets, double seconds);

  /// Seconds per tet of the calibration; 0 before any frame.
  double secondsPerTet() const;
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
  };
  std::deque<Frame> frames;
  int recorded = 0;
};

} // namespace tetviz
