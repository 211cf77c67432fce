#include "tetviz/mesh/Gradient.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace tetviz
{

std::vector<double> vertexGradients(const MeshView& mesh, const GradientOptions& options, const Monitor& m)
{
  if (!mesh.hasScalars())
  {
    throw Error("vertex gradients need a scalar field");
  }
  mesh.checkIndices();
  const Id np = mesh.numberOfPoints();
  const Id nt = mesh.numberOfTets();
  // Per-tet gradient (once), then a gather over each vertex star: no atomics,
  // deterministic for any number of threads.
  std::vector<double> tg(static_cast<size_t>(3 * nt), 0.0);
  std::vector<unsigned char> ok(static_cast<size_t>(nt), 0);
  const Id block = 1 << 16;
  for (Id b0 = 0; b0 < nt; b0 += block)
  {
    m.checkAbort();
    m.report(0.5 * static_cast<double>(b0) / static_cast<double>(nt), "tet gradients");
    tbb::parallel_for(tbb::blocked_range<Id>(b0, std::min(nt, b0 + block), 1024), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        const Id* v = mesh.tets[t];
        const auto p = mesh.corners(t);
        const std::array<double, 4> f = { mesh.scalars[v[0]], mesh.scalars[v[1]], mesh.scalars[v[2]],
          mesh.scalars[v[3]] };
        Vec3 g;
        if (tetGradient(p, f, g))
        {
          if (options.normalizeTetGradients)
          {
            const double n = norm(g);
            if (n > 0)
              g = scale(g, 1.0 / n);
          }
          tg[3 * t] = g[0];
          tg[3 * t + 1] = g[1];
          tg[3 * t + 2] = g[2];
          ok[t] = 1;
        }
      }
    });
  }
  const VertexStars stars = buildVertexStars(mesh.tets, np);
  std::vector<double> out(static_cast<size_t>(3 * np), 0.0);
  for (Id b0 = 0; b0 < np; b0 += block)
  {
    m.checkAbort();
    m.report(0.5 + 0.5 * static_cast<double>(b0) / static_cast<double>(np), "vertex gradients");
    tbb::parallel_for(tbb::blocked_range<Id>(b0, std::min(np, b0 + block), 1024), [&](const tbb::blocked_range<Id>& r) {
      for (Id v = r.begin(); v != r.end(); ++v)
      {
        double w = 0.0, g[3] = { 0, 0, 0 };
        for (const Id* it = stars.begin(v); it != stars.end(v); ++it)
        {
          const Id t = *it;
          if (!ok[t])
            continue;
          const Id* q = mesh.tets[t];
          int k = 0;
          while (q[k] != v)
            ++k;
          const auto p = mesh.corners(t);
          const double a = solidAngle(p[k], p[(k + 1) % 4], p[(k + 2) % 4], p[(k + 3) % 4]);
          w += a;
          for (int c = 0; c < 3; ++c)
            g[c] += a * tg[3 * t + c];
        }
        if (w > 0)
        {
          for (int c = 0; c < 3; ++c)
            out[3 * v + c] = g[c] / w;
        }
      }
    });
  }
  m.report(1.0, "vertex gradients");
  return out;
}

} // namespace tetviz
