// TetViz kernel: NormalMode::TriangleAverage, the vertex normals that
// vtkContour3DLinearGrid (MergePoints + ComputeNormals) computes: each
// triangle's unit normal (p2-p1) x (p0-p1), as vtkTriangle::ComputeNormal,
// zero for a zero-area triangle; at each vertex the sum of the unit normals of
// its triangles (unweighted: VTK averages unit normals, not area-weighted
// ones), normalized (zero stays zero, as vtkMath::Normalize). VTK sums in
// float over its cell links (ascending triangle id); here in double, in
// ascending triangle order too.
//
// Cost O(triangles + vertices): the triangle normals in parallel over fixed
// ranges, the accumulation serially in triangle order (so the result is
// bitwise the same for any thread count), the normalization in parallel.
// Scratch: 24 bytes per triangle (+ 24 per vertex for float output), kept by
// the calling thread between calls up to 64 MiB each.
#include "MarchingTetrahedraInternal.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

namespace tetviz
{
namespace mtdetail
{

namespace
{
template <class P>
void triangleNormals(const P* X, const Id* tri, Id vertexBase, Id nTri, double* tn)
{
  constexpr Id kGrain = 8192;
  const Id nRanges = (nTri + kGrain - 1) / kGrain;
  forChunks(nRanges, [&](Id r) {
    const Id end = std::min(nTri, (r + 1) * kGrain);
    for (Id i = r * kGrain; i < end; ++i)
    {
      const Id* t = tri + 3 * i;
      const P* p0 = X + 3 * (t[0] - vertexBase);
      const P* p1 = X + 3 * (t[1] - vertexBase);
      const P* p2 = X + 3 * (t[2] - vertexBase);
      double a[3], b[3];
      for (int c = 0; c < 3; ++c)
      {
        a[c] = static_cast<double>(p2[c]) - static_cast<double>(p1[c]);
        b[c] = static_cast<double>(p0[c]) - static_cast<double>(p1[c]);
      }
      double n[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (len != 0.0)
      {
        n[0] /= len, n[1] /= len, n[2] /= len;
      }
      tn[3 * i] = n[0], tn[3 * i + 1] = n[1], tn[3 * i + 2] = n[2];
    }
  });
}
} // namespace

void triangleAverageNormals(const IsosurfaceBlock& blk, Id nTri, Id nV)
{
  if (nV <= 0 || (!blk.normals && !blk.normalsFloat))
  {
    return;
  }
  thread_local std::vector<double> triN, acc;
  triN.resize(static_cast<std::size_t>(3 * nTri));
  if (blk.points)
  {
    triangleNormals(blk.points, blk.triangles, blk.vertexBase, nTri, triN.data());
  }
  else
  {
    triangleNormals(blk.pointsFloat, blk.triangles, blk.vertexBase, nTri, triN.data());
  }
  double* sum = blk.normals;
  if (!sum)
  {
    acc.resize(static_cast<std::size_t>(3 * nV));
    sum = acc.data();
  }
  std::fill(sum, sum + 3 * nV, 0.0);
  const Id* tri = blk.triangles;
  const double* tn = triN.data();
  for (Id i = 0; i < nTri; ++i)
  {
    for (int r = 0; r < 3; ++r)
    {
      double* s = sum + 3 * (tri[3 * i + r] - blk.vertexBase);
      s[0] += tn[3 * i], s[1] += tn[3 * i + 1], s[2] += tn[3 * i + 2];
    }
  }
  constexpr Id kGrain = 16384;
  const Id nRanges = (nV + kGrain - 1) / kGrain;
  forChunks(nRanges, [&](Id r) {
    const Id end = std::min(nV, (r + 1) * kGrain);
    for (Id v = r * kGrain; v < end; ++v)
    {
      const double* s = sum + 3 * v;
      const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      const double d = len != 0.0 ? len : 1.0;
      const double o[3] = { s[0] / d, s[1] / d, s[2] / d };
      if (blk.normals)
      {
        blk.normals[3 * v] = o[0], blk.normals[3 * v + 1] = o[1], blk.normals[3 * v + 2] = o[2];
      }
      else
      {
        for (int c = 0; c < 3; ++c)
          blk.normalsFloat[3 * v + c] = static_cast<float>(o[c]);
      }
    }
  });
  // The buffers are the calling thread's scratch (fresh pages are dear);
  // large ones are not kept.
  constexpr std::size_t kKeepBytes = std::size_t(64) << 20;
  for (std::vector<double>* b : { &triN, &acc })
  {
    if (b->capacity() * sizeof(double) > kKeepBytes)
    {
      std::vector<double>().swap(*b);
    }
  }
}

} // namespace mtdetail
} // namespace tetviz
