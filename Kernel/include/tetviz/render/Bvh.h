// TetViz kernel: a bounding volume hierarchy over axis-aligned boxes (one per
// primitive, e.g. per tetrahedron), for finding every primitive a ray may
// cross. Median split on the longest axis of the box centres, leaves of at
// most `leafSize` primitives; the build is deterministic. Queries are
// conservative: the boxes are padded by a relative 1e-9 of the scene size,
// so a primitive touched by the ray is never missed because of rounding (the
// caller does the exact primitive test).
#pragma once

#include "tetviz/Core.h"
#include "tetviz/mesh/Geometry.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace tetviz
{

struct Aabb
{
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL };
  double hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  void extend(const Vec3& p)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = p[k] < lo[k] ? p[k] : lo[k];
      hi[k] = p[k] > hi[k] ? p[k] : hi[k];
    }
  }
  void extend(const Aabb& b)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = b.lo[k] < lo[k] ? b.lo[k] : lo[k];
      hi[k] = b.hi[k] > hi[k] ? b.hi[k] : hi[k];
    }
  }
  bool empty() const { return !(lo[0] <= hi[0]); }
};

class Bvh
{
public:
  /// Builds the hierarchy over boxes[i] (primitive i). Empty boxes are left
  /// out (never reported).
  void build(const std::vector<Aabb>& boxes, int leafSize = 4);

  std::size_t numberOfNodes() const { return this->Nodes.size(); }
  std::size_t numberOfPrimitives() const { return this->Prims.size(); }
  const Aabb& bounds() const { return this->Root; }

  /// Calls visit(primitive) for every primitive whose (padded) box meets the
  /// ray o + t d for t in [t0, t1].
  template <class F>
  void intersectRay(const Vec3& o, const Vec3& d, double t0, double t1, F&& visit) const
  {
    if (this->Nodes.empty())
    {
      return;
    }
    double inv[3];
    for (int k = 0; k < 3; ++k)
    {
      inv[k] = 1.0 / d[k]; // +-inf for a zero component
    }
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
      const Node& n = this->Nodes[stack[--top]];
      if (!hit(n, o, d, inv, t0, t1))
      {
        continue;
      }
      if (n.count > 0)
      {
        for (std::int32_t k = 0; k < n.count; ++k)
        {
          visit(this->Prims[n.first + k]);
        }
      }
      else
      {
        // Children: left = this + 1, right = n.first.
        const std::int32_t self = static_cast<std::int32_t>(&n - this->Nodes.data());
        if (top + 2 <= 128)
        {
          stack[top++] = n.first;
          stack[top++] = self + 1;
        }
      }
    }
  }

private:
  struct Node
  {
    double lo[3], hi[3];
    std::int32_t first; // leaf: first primitive slot; inner: right child
    std::int32_t count; // leaf: number of primitives (> 0); inner: 0
  };

  static bool hit(const Node& n, const Vec3& o, const Vec3& d, const double inv[3], double t0, double t1)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (d[k] == 0.0)
      {
        if (o[k] < n.lo[k] || o[k] > n.hi[k])
        {
          return false;
        }
        continue;
      }
      double ta = (n.lo[k] - o[k]) * inv[k];
      double tb = (n.hi[k] - o[k]) * inv[k];
      if (ta > tb)
      {
        const double t = ta;
        ta = tb;
        tb = t;
      }
      t0 = ta > t0 ? ta : t0;
      t1 = tb < t1 ? tb : t1;
      if (t0 > t1)
      {
        return false;
      }
    }
    return true;
  }

  std::int32_t buildNode(std::vector<std::int32_t>& ids, std::int32_t begin, std::int32_t end,
    const std::vector<Aabb>& boxes, const std::vector<Vec3>& centres, int leafSize, int depth);

  std::vector<Node> Nodes;
  std::vector<Id> Prims;
  Aabb Root;
  double Pad = 0.0;
};

} // namespace tetviz
