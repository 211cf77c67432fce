#include "tetviz/render/Bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tetviz
{

void Bvh::build(const std::vector<Aabb>& boxes, int leafSize)
{
  this->Nodes.clear();
  this->Prims.clear();
  this->Root = Aabb();
  if (boxes.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
  {
    throw Error("Bvh: too many primitives");
  }
  leafSize = std::max(1, leafSize);
  std::vector<std::int32_t> ids;
  ids.reserve(boxes.size());
  std::vector<Vec3> centres(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
  {
    if (boxes[i].empty())
    {
      continue;
    }
    ids.push_back(static_cast<std::int32_t>(i));
    this->Root.extend(boxes[i]);
    for (int k = 0; k < 3; ++k)
    {
      centres[i][k] = 0.5 * (boxes[i].lo[k] + boxes[i].hi[k]);
    }
  }
  if (ids.empty())
  {
    return;
  }
  double size = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    size = std::max(size, std::max(std::fabs(this->Root.lo[k]), std::fabs(this->Root.hi[k])));
    size = std::max(size, this->Root.hi[k] - this->Root.lo[k]);
  }
  this->Pad = 1e-9 * (size > 0.0 ? size : 1.0);
  this->Nodes.reserve(2 * ids.size() / leafSize + 1);
  this->Prims.reserve(ids.size());
  this->buildNode(ids, 0, static_cast<std::int32_t>(ids.size()), boxes, centres, leafSize, 0);
}

std::int32_t Bvh::buildNode(std::vector<std::int32_t>& ids, std::int32_t begin, std::int32_t end,
  const std::vector<Aabb>& boxes, const std::vector<Vec3>& centres, int leafSize, int depth)
{
  const std::int32_t index = static_cast<std::int32_t>(this->Nodes.size());
  this->Nodes.push_back(Node());
  Aabb box, cbox;
  for (std::int32_t k = begin; k < end; ++k)
  {
    box.extend(boxes[ids[k]]);
    cbox.extend(centres[ids[k]]);
  }
  {
    Node& n = this->Nodes[index];
    for (int k = 0; k < 3; ++k)
    {
      n.lo[k] = box.lo[k] - this->Pad;
      n.hi[k] = box.hi[k] + this->Pad;
    }
  }
  int axis = 0;
  double extent = cbox.hi[0] - cbox.lo[0];
  for (int k = 1; k < 3; ++k)
  {
    if (cbox.hi[k] - cbox.lo[k] > extent)
    {
      extent = cbox.hi[k] - cbox.lo[k];
      axis = k;
    }
  }
  // Depth is bounded (median splits halve the range: ~log2 n levels); the
  // traversal stack holds 128 entries.
  if (end - begin <= leafSize || depth >= 60)
  {
    Node& n = this->Nodes[index];
    n.first = static_cast<std::int32_t>(this->Prims.size());
    n.count = end - begin;
    for (std::int32_t k = begin; k < end; ++k)
    {
      this->Prims.push_back(ids[k]);
    }
    return index;
  }
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end, [&](std::int32_t a, std::int32_t b) {
    const double ca = centres[a][axis], cb = centres[b][axis];
    return ca < cb || (ca == cb && a < b);
  });
  this->buildNode(ids, begin, mid, boxes, centres, leafSize, depth + 1);
  const std::int32_t right = this->buildNode(ids, mid, end, boxes, centres, leafSize, depth + 1);
  Node& n = this->Nodes[index];
  n.first = right;
  n.count = 0;
  return index;
}

} // namespace tetviz
