// TetViz kernel: replay of a simplification history (tetviz/simplify/Simplification.h).
#include "tetviz/simplify/Simplification.h"

#include <sstream>

namespace tetviz
{

std::vector<std::array<Id, 4>> historyMesh(const History& history, Id steps)
{
  if (steps < 0 || steps > static_cast<Id>(history.steps.size()))
  {
    std::ostringstream s;
    s << "history: step " << steps << " out of range [0, " << history.steps.size() << "]";
    throw Error(s.str());
  }
  const Id nt = static_cast<Id>(history.tets.size());
  std::vector<unsigned char> alive(static_cast<size_t>(nt), 0);
  auto set = [&](Id t, unsigned char value) {
    if (t < 0 || t >= nt)
    {
      throw Error("history: tet id " + std::to_string(t) + " out of range");
    }
    alive[t] = value;
  };
  for (Id t : history.initial)
  {
    set(t, 1);
  }
  for (Id k = 0; k < steps; ++k)
  {
    for (Id t : history.steps[k].removed)
    {
      set(t, 0);
    }
    for (Id t : history.steps[k].created)
    {
      set(t, 1);
    }
  }
  std::vector<std::array<Id, 4>> out;
  for (Id t = 0; t < nt; ++t)
  {
    if (alive[t])
    {
      out.push_back(history.tets[t]);
    }
  }
  return out;
}

Id historyStepsFor(const History& history, double maxError, double maxWarping)
{
  const Id n = static_cast<Id>(history.steps.size());
  if (history.refinement && n > 0 && history.steps[0].errorBefore <= maxError &&
    history.steps[0].warpingBefore <= maxWarping)
  {
    return 0;
  }
  for (Id k = 0; k < n; ++k)
  {
    const HistoryStep& s = history.steps[k];
    const bool within = s.errorAfter <= maxError && s.warpingAfter <= maxWarping;
    if (history.refinement && within)
    {
      return k + 1;
    }
    if (!history.refinement && !within)
    {
      return k;
    }
  }
  return n;
}

} // namespace tetviz
