// NormalMode::TriangleAverage (vtkContour3DLinearGrid's normals): against a
// brute-force average of the unit normals of the output triangles computed
// here, the same bits on the full scan, the tree path, the direct scan, any
// grain and any thread count, unit length, and along the field gradient (the
// VertexGradients normal) on smooth fields.
#include "MarchingTetrahedraTestUtil.h"

#include "tetviz/contour/IntervalTree.h"

#include <tbb/global_control.h>

#include <cstring>
#include <random>

namespace
{
using namespace mttest;

// The brute force: per vertex, the unit normals of its triangles in
// REVERSE triangle order (another summation order than the kernel's), with
// (p1-p0) x (p2-p0) (another formula), normalized.
std::vector<double> bruteTriangleAverage(const Isosurface& iso)
{
  const Id nV = iso.numberOfPoints();
  std::vector<double> sum(static_cast<std::size_t>(3 * nV), 0.0);
  for (Id t = iso.numberOfTriangles() - 1; t >= 0; --t)
  {
    const Vec3 p0 = vertex(iso, iso.triangles[3 * t]);
    const Vec3 p1 = vertex(iso, iso.triangles[3 * t + 1]);
    const Vec3 p2 = vertex(iso, iso.triangles[3 * t + 2]);
    const Vec3 a = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
    const Vec3 b = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
    Vec3 n = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0.0)
      continue;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        sum[3 * iso.triangles[3 * t + r] + c] += n[c] / len;
  }
  for (Id v = 0; v < nV; ++v)
  {
    double* s = &sum[3 * v];
    const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    if (len > 0)
      s[0] /= len, s[1] /= len, s[2] /= len;
  }
  return sum;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every property on one mesh and set of isovalues.
void checkCase(const MtCase& s, const std::vector<double>& values, const char* name)
{
  SCOPED_TRACE(name);
  const MeshView mv = s.mesh.view();
  MarchingTetrahedraOptions tri;
  tri.normalMode = NormalMode::TriangleAverage;
  // the reference: the full scan with the gradients set (ignored for normals)
  const Isosurface ref = s.run(values, true, tri);
  ASSERT_GT(ref.numberOfTriangles(), 0);
  ASSERT_EQ(ref.normals.size(), ref.points.size());

  // brute force, unit length
  const std::vector<double> brute = bruteTriangleAverage(ref);
  Id zero = 0;
  for (Id v = 0; v < ref.numberOfPoints(); ++v)
  {
    const double* n = &ref.normals[3 * v];
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(n[c], brute[3 * v + c], 1e-12) << "vertex " << v;
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0.0)
      ++zero;
    else
      ASSERT_NEAR(len, 1.0, 1e-12) << "vertex " << v;
  }
  EXPECT_EQ(zero, 0) << "every vertex of a smooth surface has a non-degenerate triangle";

  // along the gradient: dot > 0 with the VertexGradients normal (same vertices)
  const Isosurface grad = s.run(values, true);
  ASSERT_EQ(grad.triangles, ref.triangles);
  ASSERT_EQ(grad.normals.size(), ref.normals.size());
  double worst = 1.0;
  for (Id v = 0; v < ref.numberOfPoints(); ++v)
  {
    double d = 0;
    for (int c = 0; c < 3; ++c)
      d += ref.normals[3 * v + c] * grad.normals[3 * v + c];
    worst = std::min(worst, d);
  }
  EXPECT_GT(worst, 0.0) << "a triangle-average normal points against the gradient";
  // and the two modes really differ (the test would not see a mode ignored)
  EXPECT_FALSE(sameBits(grad.normals, ref.normals));

  // no gradients needed: the same bits without them
  MarchingTetrahedra noGrad(mv, s.edges, &s.adjacency);
  noGrad.setOptions(tri);
  EXPECT_TRUE(sameBits(noGrad.extract(values).normals, ref.normals));

  // tree path, direct scan, grains, thread counts: the same bits
  IntervalTree tree;
  tree.build(mv);
  for (int threads : { 1, 2, 4 })
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    for (Id grain : { Id(1), Id(7), Id(2048) })
    {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << " grain " << grain);
      MarchingTetrahedraOptions o = tri;
      o.grainSize = grain;
      MarchingTetrahedra mt(mv, s.edges, &s.adjacency);
      mt.setOptions(o);
      const Isosurface viaTree = mt.extract(values, tree);
      EXPECT_EQ(viaTree.triangles, ref.triangles);
      EXPECT_TRUE(sameBits(viaTree.normals, ref.normals)) << "tree path";
      EXPECT_TRUE(sameBits(mt.extract(values).normals, ref.normals)) << "full scan";
      DirectExtractOptions d;
      d.mt = o;
      d.normals = true;
      const Isosurface direct = extractDirect(mv, values, d);
      EXPECT_EQ(direct.triangles, ref.triangles);
      EXPECT_TRUE(sameBits(direct.normals, ref.normals)) << "direct scan";
      d.gradients = &s.gradients; // ignored in this mode
      EXPECT_TRUE(sameBits(extractDirect(mv, values, d).normals, ref.normals)) << "direct, gradients given";
    }
  }
}

TEST(MarchingTetrahedraNormals, TriangleAverageSphere)
{
  const MtCase s = kuhnGrid(16, -1.0, 1.0, [](double x, double y, double z) { return x * x + y * y + z * z; });
  checkCase(s, { 0.3, 0.55 }, "sphere");
}

TEST(MarchingTetrahedraNormals, TriangleAverageJitteredMixedOrientation)
{
  MtCase s = kuhnGrid(14, -1.0, 1.0, [](double, double, double) { return 0.0; });
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  const double h = 2.0 / 13.0;
  for (Id p = 0; p < s.mesh.numberOfPoints(); ++p)
  {
    double* x = &s.mesh.points[3 * p];
    for (int c = 0; c < 3; ++c)
      x[c] += jitter(rng) * h;
    s.mesh.scalars[p] = std::sin(2.0 * x[0]) + x[1] * x[1] - 0.5 * x[2];
  }
  for (Id t = 0; t < s.mesh.numberOfTets(); t += 3)
    std::swap(s.mesh.tets[4 * t], s.mesh.tets[4 * t + 1]);
  s.finish();
  checkCase(s, { -0.2, 0.4 }, "jittered");
}

// A planar isosurface (linear field): every triangle has the plane's normal,
// so must every vertex.
TEST(MarchingTetrahedraNormals, TriangleAveragePlane)
{
  const MtCase s = kuhnGrid(8, -1.0, 1.0, [](double x, double y, double z) { return x + 0.3 * y + 0.1 * z; });
  MarchingTetrahedraOptions tri;
  tri.normalMode = NormalMode::TriangleAverage;
  const Isosurface ref = s.run({ 0.05 }, true, tri);
  ASSERT_GT(ref.numberOfPoints(), 0);
  const double g[3] = { 1.0, 0.3, 0.1 };
  const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  for (Id v = 0; v < ref.numberOfPoints(); ++v)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(ref.normals[3 * v + c], g[c] / gl, 1e-9) << "vertex " << v;
}

} // namespace
