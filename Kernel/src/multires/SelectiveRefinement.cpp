// TetViz kernel: the fragments and their dependency DAG
// (tetviz/multires/SelectiveRefinement.h).
#include "tetviz/multires/SelectiveRefinement.h"

#include <cmath>
#include <sstream>

namespace tetviz
{

namespace
{
/// CSR of the tets by fragment: key[t] in [-1, nf), -1 skipped.
void bucket(const std::vector<Id>& key, Id nf, std::vector<Id>& start, std::vector<Id>& items)
{
  start.assign(static_cast<std::size_t>(nf + 1), 0);
  for (Id f : key)
  {
    if (f >= 0)
    {
      ++start[f + 1];
    }
  }
  for (Id f = 0; f < nf; ++f)
  {
    start[f + 1] += start[f];
  }
  items.resize(static_cast<std::size_t>(start[nf]));
  std::vector<Id> next(start.begin(), start.end() - 1);
  for (Id t = 0; t < static_cast<Id>(key.size()); ++t)
  {
    if (key[t] >= 0)
    {
      items[next[key[t]]++] = t;
    }
  }
}
} // namespace

FragmentDag buildFragmentDag(const Id* createdBy, const Id* destroyedBy, Id numberOfTets,
  const std::vector<double>& stepAccuracy, bool refinement)
{
  if (stepAccuracy.empty())
  {
    throw Error("multires: no step accuracies (a model needs at least the accuracy of its initial mesh)");
  }
  if (numberOfTets < 0 || (numberOfTets > 0 && (!createdBy || !destroyedBy)))
  {
    throw Error("multires: bad history arrays");
  }
  const Id n = static_cast<Id>(stepAccuracy.size()) - 1;
  for (Id k = 0; k <= n; ++k)
  {
    if (!(stepAccuracy[k] >= 0.0))
    {
      std::ostringstream e;
      e << "multires: step accuracy " << stepAccuracy[k] << " at " << k << " (must be >= 0)";
      throw Error(e.str());
    }
  }
  FragmentDag d;
  d.refinement = refinement;
  d.numberOfTets = numberOfTets;
  d.producer.resize(static_cast<std::size_t>(numberOfTets));
  d.consumer.resize(static_cast<std::size_t>(numberOfTets));
  d.tetError.resize(static_cast<std::size_t>(numberOfTets));

  // Range minimum over stepAccuracy (sparse table): the meshes holding a tet
  // created by step c (-1: initial) and destroyed by step r (n: never) are
  // those after steps c .. r-1, stepAccuracy[c + 1 .. r].
  const Id len = n + 1;
  std::vector<std::vector<double>> table(1, stepAccuracy);
  for (Id w = 1; 2 * w <= len; w *= 2)
  {
    const std::vector<double>& prev = table.back();
    std::vector<double> next(static_cast<std::size_t>(len - 2 * w + 1));
    for (Id i = 0; i + 2 * w <= len; ++i)
    {
      next[i] = std::min(prev[i], prev[i + w]);
    }
    table.push_back(std::move(next));
  }
  auto rangeMin = [&table](Id a, Id b) { // inclusive, a <= b
    int level = 0;
    while ((Id(2) << level) <= b - a + 1)
    {
      ++level;
    }
    const Id w = Id(1) << level;
    return std::min(table[level][a], table[level][b - w + 1]);
  };

  for (Id t = 0; t < numberOfTets; ++t)
  {
    const Id c = createdBy[t], r = destroyedBy[t];
    if (c < -1 || c >= n || r < -1 || r >= n || (r >= 0 && r <= c))
    {
      std::ostringstream e;
      e << "multires: tet " << t << " created by step " << c << " and destroyed by step " << r << " (the model has "
        << n << " steps)";
      throw Error(e.str());
    }
    if (refinement)
    {
      d.producer[t] = c;
      d.consumer[t] = r;
    }
    else
    {
      d.producer[t] = r < 0 ? -1 : n - 1 - r;
      d.consumer[t] = c < 0 ? -1 : n - 1 - c;
    }
    if (d.producer[t] < 0)
    {
      d.roots.push_back(t);
    }
    d.tetError[t] = rangeMin(c + 1, r < 0 ? n : r);
  }
  bucket(d.consumer, n, d.lowerStart, d.lower);
  bucket(d.producer, n, d.upperStart, d.upper);
  // the distinct parents of each fragment
  d.parentStart.assign(static_cast<std::size_t>(n + 1), 0);
  d.parents.clear();
  for (Id g = 0; g < n; ++g)
  {
    const std::size_t first = d.parents.size();
    for (Id i = d.lowerStart[g]; i < d.lowerStart[g + 1]; ++i)
    {
      const Id p = d.producer[d.lower[i]];
      if (p >= 0 && std::find(d.parents.begin() + static_cast<std::ptrdiff_t>(first), d.parents.end(), p) ==
          d.parents.end())
      {
        d.parents.push_back(p);
      }
    }
    d.parentStart[g + 1] = static_cast<Id>(d.parents.size());
  }
  d.accuracies = stepAccuracy;
  std::sort(d.accuracies.begin(), d.accuracies.end());
  d.accuracies.erase(std::unique(d.accuracies.begin(), d.accuracies.end()), d.accuracies.end());
  return d;
}

FragmentDag buildFragmentDag(const HistoricalModel& model)
{
  return buildFragmentDag(
    model.createdBy.data(), model.destroyedBy.data(), model.numberOfTets(), model.stepAccuracy, model.refinement);
}

std::size_t FragmentDag::memoryBytes() const
{
  return sizeof(Id) *
    (this->producer.capacity() + this->consumer.capacity() + this->lowerStart.capacity() + this->lower.capacity() +
      this->upperStart.capacity() + this->upper.capacity() + this->roots.capacity() + this->parentStart.capacity() +
      this->parents.capacity()) +
    sizeof(double) * (this->tetError.capacity() + this->accuracies.capacity());
}

} // namespace tetviz
