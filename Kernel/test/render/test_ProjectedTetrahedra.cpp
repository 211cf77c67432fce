// The projected-tetrahedra renderer: classification, closed forms (single
// tetrahedron, slab), agreement with the reference renderer on analytic
// meshes, near-plane clipping, opaque depth, order repair and violations,
// determinism over thread counts, bad input.
#include "tetviz/render/ProjectedTetrahedra.h"
#include "tetviz/render/ReferenceRenderer.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

using namespace tetviz;

namespace
{
using tvtest::unitTet;
using tvtest::topCamera;
using tvtest::field;
VolumeImage renderPT(const TetMesh& m, const VolumeRenderSettings& s, const std::vector<Id>& order,
  ProjectedTetrahedraStats* stats = nullptr, int repair = 4)
{
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  pt.options().orderRepair = repair;
  VolumeImage img = pt.render(s, order.data(), static_cast<Id>(order.size()));
  if (stats)
    *stats = pt.lastStats();
  return img;
}

VolumeImage renderRef(const TetMesh& m, const VolumeRenderSettings& s)
{
  ReferenceRenderer r;
  r.setMesh(m.view());
  return r.render(s);
}

/// A smooth field on a box with a transfer function of several nodes of both
/// kinds, opacity nodes between colour nodes.
VolumeRenderSettings richSettings()
{
  VolumeRenderSettings s = tvtest::boxViewSettings(64, 56);
  TransferFunction& tf = s.transferFunction;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addOpacity(-1.0, 0.0);
  tf.addOpacity(0.0, 2.5);
  tf.addOpacity(0.2, 0.3);
  tf.addOpacity(0.9, 4.0);
  tf.addOpacity(1.2, 0.1);
  tf.addOpacity(1.6, 1.5);
  s.unitDistance = 0.7;
  return s;
}

void expectClose(const VolumeImage& a, const VolumeImage& b, double rmse, double maxErr)
{
  const ImageDifference d = compareImages(a, b);
  EXPECT_LE(d.rmseCovered, rmse);
  EXPECT_LE(d.maxError, maxErr);
  EXPECT_GT(d.coveredPixels, 0u);
  std::printf("PT vs reference: rmse(covered) %.3g/255, max %.3g/255, >2/255 %.3g%%, covered %zu px\n",
    255 * d.rmseCovered, 255 * d.maxError, 100 * d.fractionAbove2Covered, d.coveredPixels);
}
} // namespace

TEST(ProjectedTetrahedra, ClassifiesProjections)
{
  // Regular-ish tet seen from several directions, eye-space face signs and
  // silhouettes compared with the convex hull of the projected corners.
  const double px1[4] = { 0, 4, 0, 1 }, py1[4] = { 0, 0, 4, 1 };
  int sil[4], count;
  // Class 1: vertex 3 inside triangle (0,1,2): face 3 faces one way, the others the other.
  const int fs1[4] = { -1, -1, -1, 1 };
  EXPECT_EQ(classifyProjection(fs1, px1, py1, sil, count), ProjectionClass::Class1);
  EXPECT_EQ(count, 3);
  std::sort(sil, sil + 3);
  EXPECT_EQ(sil[0], 0);
  EXPECT_EQ(sil[2], 2);
  const int fs2[4] = { 1, -1, 1, -1 };
  EXPECT_EQ(classifyProjection(fs2, px1, py1, sil, count), ProjectionClass::Class2);
  EXPECT_EQ(count, 4);
  // The silhouette alternates between the two crossing edges {1,3} and {0,2}.
  EXPECT_EQ(sil[0], 1);
  EXPECT_EQ(sil[1], 0);
  EXPECT_EQ(sil[2], 3);
  EXPECT_EQ(sil[3], 2);
  // Class 3: face 3 edge-on, vertex 1 on the edge 0-2 in projection.
  const double px3[4] = { 0, 1, 2, 1 }, py3[4] = { 0, 0, 0, 2 };
  const int fs3[4] = { 1, -1, 1, 0 };
  EXPECT_EQ(classifyProjection(fs3, px3, py3, sil, count), ProjectionClass::Class3);
  EXPECT_EQ(count, 3);
  std::sort(sil, sil + 3);
  EXPECT_EQ(sil[0], 0);
  EXPECT_EQ(sil[1], 2);
  EXPECT_EQ(sil[2], 3);
  const int fs4[4] = { 0, 0, 1, -1 };
  EXPECT_EQ(classifyProjection(fs4, px3, py3, sil, count), ProjectionClass::Class4);
  const int fs5[4] = { 0, 0, 0, 1 };
  EXPECT_EQ(classifyProjection(fs5, px3, py3, sil, count), ProjectionClass::Degenerate);
  EXPECT_EQ(count, 0);
}

TEST(ProjectedTetrahedra, ViewAlongAnEdgeAndAFaceGivesDegenerateClasses)
{
  // Looking exactly along the edge 0-3 (z axis) of the unit tet: class 4 for
  // a perspective eye on that line; along the plane of face 2 (y = 0): class 3.
  TetMesh m = unitTet();
  VolumeRenderSettings s;
  s.camera.position = { 0, 0, 3 };
  s.camera.focalPoint = { 0, 0, 0 };
  s.camera.viewUp = { 0, 1, 0 };
  s.camera.nearClip = 0.1;
  s.camera.farClip = 10;
  s.width = s.height = 16;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0, 1, 1, 1);
  s.transferFunction.addOpacity(0, 1);
  ProjectedTetrahedraStats st;
  renderPT(m, s, { 0 }, &st);
  EXPECT_EQ(st.classCounts[4], 1);
  s.camera.position = { 0.3, 0.0, 3 };
  s.camera.focalPoint = { 0.3, 0.5, 0 };
  renderPT(m, s, { 0 }, &st);
  EXPECT_EQ(st.classCounts[3], 1);
  s.camera.position = { 0.2, 0.2, 3 };
  s.camera.focalPoint = { 0.2, 0.2, 0 };
  renderPT(m, s, { 0 }, &st);
  EXPECT_EQ(st.classCounts[1], 1);
}

TEST(ProjectedTetrahedra, SingleTetrahedronClosedForm)
{
  TetMesh m = unitTet();
  VolumeRenderSettings s;
  s.camera = topCamera();
  s.width = s.height = 48;
  s.unitDistance = 0.5;
  const double a0 = 0.4, a1 = 2.0;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1.0, 0.5, 0.25);
  s.transferFunction.addOpacity(0.0, a0);
  s.transferFunction.addOpacity(1.0, a0 + a1);
  const VolumeImage img = renderPT(m, s, { 0 });
  const PixelRays rays(s.camera, s.width, s.height);
  int inside = 0;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      const double x = o[0], y = o[1];
      const float* p = img.pixel(i, j);
      if (!(x > 0 && y > 0 && x + y < 1))
      {
        EXPECT_EQ(p[3], 0.0f);
        continue;
      }
      ++inside;
      const double L = 1 - x - y;
      const double T = std::exp(-(a0 * L + 0.5 * a1 * L * L) / s.unitDistance);
      EXPECT_NEAR(p[3], 1 - T, 1e-6);
      EXPECT_NEAR(p[0], 1 - T, 1e-6);
      EXPECT_NEAR(p[2], 0.25 * (1 - T), 1e-6);
    }
  EXPECT_GT(inside, 400);
}

// The renderer computes its segments in batches of pixels, four or eight
// lanes at a time: the ray interval, the cut at the transfer function's
// breakpoints (per group of lanes, only the pieces its segments meet), the pieces in
// front-to-back order whether the scalar rises or falls along the ray, and
// the weights from the two series tiers or the quadrature beyond. Every
// pixel of a single tet must equal the reference's adaptive integral.
TEST(ProjectedTetrahedra, EveryPixelOfATetMatchesTheReference)
{
  TetMesh m;
  m.addPoint(0, 0, 0);
  m.addPoint(1, 0, 0);
  m.addPoint(0, 1, 0);
  m.addPoint(0.3, 0.2, 1);
  m.addTet(0, 1, 2, 3);
  VolumeRenderSettings s;
  s.camera.position = { 1.9, -1.2, 2.4 };
  s.camera.focalPoint = { 0.35, 0.3, 0.3 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 40;
  s.camera.nearClip = 0.1;
  s.camera.farClip = 20;
  s.width = 121;
  s.height = 93;
  // 14 opacity and 6 colour nodes on [0, 1]: 19 pieces.
  TransferFunction& tf = s.transferFunction;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  for (int k = 0; k <= 5; ++k)
    tf.addColor(0.2 * k, 0.5 + 0.5 * std::sin(3.0 * k), 0.5 + 0.5 * std::cos(2.0 * k), 0.1 * k);
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  for (int k = 0; k <= 13; ++k)
    tf.addOpacity(k / 13.0 + (k % 3 == 1 ? 0.013 : 0.0) * (k < 13), (k % 2 ? 1.6 : 0.25) + 0.05 * k);
  struct Case
  {
    double scalars[4];
    int minPieces; // pieces the tet's range spans
  };
  // Scalar ranges over 3-4 pieces, over all 19, and a constant one (flat
  // segments).
  const Case cases[] = { { { 0.31, 0.52, 0.40, 0.36 }, 3 }, { { 0.0, 1.0, 0.45, 0.8 }, 19 },
    { { 0.5, 0.5, 0.5, 0.5 }, 1 } };
  int batchedMulti = 0;
  for (const Case& c : cases)
  {
    m.scalars.assign(c.scalars, c.scalars + 4);
    // Optical depths per piece from ~0.005 (first series tier) through 0.06-0.5
    // (second) to several units (quadrature).
    for (double unit : { 60.0, 2.5, 0.12 })
    {
      s.unitDistance = unit;
      ReferenceRenderer ref;
      ref.setMesh(m.view());
      ref.setTolerance(1e-10);
      const VolumeImage r = ref.render(s);
      ProjectedTetrahedraStats st;
      const VolumeImage p = renderPT(m, s, { 0 }, &st);
      ASSERT_GT(st.fragments, 500);
      if (c.minPieces > 1)
        EXPECT_GT(st.pieces, st.fragments) << "unit " << unit;
      batchedMulti += c.minPieces > 1 && c.minPieces <= 8;
      double worst = 0.0, alpha = 0.0;
      for (std::size_t k = 0; k < p.rgba.size(); ++k)
      {
        worst = std::max(worst, std::fabs(static_cast<double>(p.rgba[k]) - r.rgba[k]));
        if (k % 4 == 3)
          alpha = std::max(alpha, static_cast<double>(r.rgba[k]));
      }
      // Both images are stored in float: 2e-7 is a few float ulps of 1.
      EXPECT_LE(worst, 2e-7) << "scalars " << c.scalars[0] << ".. unit " << unit;
      std::printf("tet over %d pieces, unit distance %g: %lld fragments, %lld pieces, max opacity %.3f, "
                  "max |PT - reference| %.2g\n",
        c.minPieces, unit, static_cast<long long>(st.fragments), static_cast<long long>(st.pieces), alpha, worst);
    }
  }
  EXPECT_GT(batchedMulti, 0);
}

TEST(ProjectedTetrahedra, SlabOfConstantExtinctionInPerspective)
{
  const TetMesh m = tvtest::slabMesh();
  const VolumeRenderSettings s = tvtest::slabSettings();
  const VolumeImage img = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera));
  int checked = 0;
  EXPECT_LT(tvtest::slabMaxError(img, s, checked), 1e-6);
  EXPECT_GT(checked, 300);
}

TEST(ProjectedTetrahedra, MatchesReferenceOnAnalyticMeshes)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 6, 5, 7 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  for (bool parallel : { false, true })
  {
    VolumeRenderSettings s = richSettings();
    s.camera.parallelProjection = parallel;
    s.camera.parallelScale = 0.9;
    const VolumeImage ref = renderRef(m, s);
    const VolumeImage pt = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera));
    expectClose(pt, ref, 1.0 / 255, 1.0 / 255);
    // Segment counts agree except on rays grazing edges.
    std::size_t same = 0;
    for (std::size_t k = 0; k < pt.segments.size(); ++k)
      same += pt.segments[k] == ref.segments[k];
    EXPECT_GT(same, pt.segments.size() * 95 / 100);
  }
  // A jittered (irregular, still convex and conforming) mesh.
  TetMesh j = m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jit(-0.04, 0.04);
  for (Id p = 0; p < j.numberOfPoints(); ++p)
    for (int c = 0; c < 3; ++c)
    {
      double& x = j.points[3 * p + c];
      if (x > 1e-9 && x < 1 - 1e-9)
        x += jit(rng);
    }
  VolumeRenderSettings s = richSettings();
  const VolumeImage ref = renderRef(j, s);
  const VolumeImage pt = renderPT(j, s, tvtest::mpvoOrder(j.view(), s.camera));
  expectClose(pt, ref, 1.0 / 255, 1.0 / 255);
}

TEST(ProjectedTetrahedra, TransparentTetsAreSkippedExactly)
{
  // Opacity 0 below s = 0.4 and in (0.9, 1.2): the tets whose whole scalar
  // range falls there are skipped, and the image is still the reference's.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 6, 6, 6 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  VolumeRenderSettings s = richSettings();
  TransferFunction& tf = s.transferFunction;
  tf.clear();
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addColor(-1.0, 0.1, 0.2, 1.0);
  tf.addColor(1.6, 1.0, 0.4, 0.0);
  tf.addOpacity(0.4, 0.0);
  tf.addOpacity(0.6, 3.0);
  tf.addOpacity(0.9, 0.0);
  tf.addOpacity(1.2, 0.0);
  tf.addOpacity(1.5, 2.0);
  tf.compile();
  EXPECT_EQ(tf.maxOpacityOver(-1.0, 0.4), 0.0);
  EXPECT_EQ(tf.maxOpacityOver(0.95, 1.1), 0.0);
  EXPECT_DOUBLE_EQ(tf.maxOpacityOver(0.3, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(tf.maxOpacityOver(0.0, 2.0), 3.0);
  ProjectedTetrahedraStats st;
  const VolumeImage pt = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera), &st);
  EXPECT_GT(st.tetsTransparent, 100);
  const VolumeImage ref = renderRef(m, s);
  expectClose(pt, ref, 1.0 / 255, 1.0 / 255);
}

TEST(ProjectedTetrahedra, CameraInsideTheMeshClipsAtTheNearPlane)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 4, 4, 4 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  VolumeRenderSettings s = richSettings();
  s.camera.position = { 0.01, 0.02, -0.03 };
  s.camera.focalPoint = { 1, 0.3, -0.03 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 70;
  s.camera.nearClip = 0.05;
  s.camera.farClip = 100;
  ProjectedTetrahedraStats st;
  const VolumeImage pt = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera), &st);
  EXPECT_GT(st.tetsNearClipped, 0);
  const VolumeImage ref = renderRef(m, s);
  expectClose(pt, ref, 1.0 / 255, 1.0 / 255);
  // Every pixel sees the volume.
  for (std::size_t k = 0; k < pt.pixels(); ++k)
    EXPECT_GT(pt.rgba[4 * k + 3], 0.0f);
  // Constant field: closed form from the near plane to the wall.
  TetMesh c = tvtest::boxMesh(lo, hi, n, [](double, double, double) { return 0.0; });
  VolumeRenderSettings k = s;
  k.transferFunction.clear();
  k.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  k.transferFunction.addColor(0, 1, 1, 1);
  k.transferFunction.addOpacity(0, 0.7);
  k.unitDistance = 1;
  const VolumeImage img = renderPT(c, k, tvtest::mpvoOrder(c.view(), k.camera));
  const PixelRays rays(k.camera, k.width, k.height);
  for (int jj = 0; jj < k.height; ++jj)
    for (int ii = 0; ii < k.width; ++ii)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, ii, jj, o, d);
      double tExit = HUGE_VAL;
      for (int a = 0; a < 3; ++a)
      {
        if (d[a] > 0)
          tExit = std::min(tExit, (1 - o[a]) / d[a]);
        if (d[a] < 0)
          tExit = std::min(tExit, (-1 - o[a]) / d[a]);
      }
      EXPECT_NEAR(img.pixel(ii, jj)[3], -std::expm1(-0.7 * (tExit - 0.05) * norm(d)), 1e-6);
    }
}

TEST(ProjectedTetrahedra, OpaqueDepthClipsSegments)
{
  // Slab seen from the top (parallel); an opaque plane at depth 5 - 0.1
  // (z = 0.1) halfway through: T = exp(-tau 0.1) on the left half only.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 0.2 };
  const int n[3] = { 4, 4, 2 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, [](double, double, double) { return 0.5; });
  VolumeRenderSettings s;
  s.camera = topCamera();
  s.width = s.height = 32;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1, 1, 1);
  s.transferFunction.addOpacity(0.0, 2.0);
  std::vector<float> depth(static_cast<std::size_t>(s.width) * s.height, HUGE_VALF);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width / 2; ++i)
      depth[static_cast<std::size_t>(j) * s.width + i] = 4.9f;
  s.opaqueDepth = depth.data();
  const VolumeImage img = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera));
  const VolumeImage ref = renderRef(m, s);
  expectClose(img, ref, 0.5 / 255, 1.0 / 255);
  const PixelRays rays(s.camera, s.width, s.height);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      if (!(o[0] > 0 && o[0] < 1 && o[1] > 0 && o[1] < 1))
        continue;
      const double L = i < s.width / 2 ? 0.2 - (5.0 - 4.9f) : 0.2;
      EXPECT_NEAR(img.pixel(i, j)[3], -std::expm1(-2.0 * L), 1e-6);
    }
}

TEST(ProjectedTetrahedra, LowOpacityLongPath)
{
  // A 1 x 1 x 60 column seen end-on, opacity 3e-4 (below 1/255): alpha =
  // 1 - exp(-0.018) = 4.6/255, which per-vertex 8-bit opacity would lose.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 60 };
  const int n[3] = { 2, 2, 40 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, [](double, double, double z) { return z / 60; });
  VolumeRenderSettings s;
  s.camera.parallelProjection = true;
  s.camera.position = { 0.5, 0.5, 70 };
  s.camera.focalPoint = { 0.5, 0.5, 0 };
  s.camera.viewUp = { 0, 1, 0 };
  s.camera.parallelScale = 0.6;
  s.camera.nearClip = 1;
  s.camera.farClip = 100;
  s.width = s.height = 24;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1, 0.5, 0);
  s.transferFunction.addColor(1.0, 1, 0.5, 0);
  s.transferFunction.addOpacity(0.0, 3e-4);
  s.transferFunction.addOpacity(1.0, 3e-4);
  const VolumeImage img = renderPT(m, s, tvtest::mpvoOrder(m.view(), s.camera));
  const PixelRays rays(s.camera, s.width, s.height);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      if (!(o[0] > 0 && o[0] < 1 && o[1] > 0 && o[1] < 1))
        continue;
      EXPECT_NEAR(img.pixel(i, j)[3], -std::expm1(-3e-4 * 60), 1e-7);
      EXPECT_NEAR(img.pixel(i, j)[1], 0.5 * -std::expm1(-3e-4 * 60), 1e-7);
    }
  const auto q = img.toRGBA8();
  EXPECT_EQ(q[4 * (12 * 24 + 12) + 3], 5); // round(255 * 0.01784)
}

TEST(ProjectedTetrahedra, OrderRepairAndViolationsAreReported)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 5, 5, 5 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  VolumeRenderSettings s = richSettings();
  const VolumeImage ref = renderRef(m, s);
  std::vector<Id> exact = tvtest::mpvoOrder(m.view(), s.camera);
  ProjectedTetrahedraStats st;
  renderPT(m, s, exact, &st, 0);
  EXPECT_EQ(st.orderViolations, 0);
  // The centroid order is wrong in places: without repair, violations are
  // counted; with a k-buffer of 8 most are repaired and the image is close.
  std::vector<Id> approx = centroidDepthOrder(m.view(), s.camera);
  renderPT(m, s, approx, &st, 0);
  const Id raw = st.orderViolations;
  EXPECT_GT(raw, 0);
  const VolumeImage fixed = renderPT(m, s, approx, &st, 8);
  EXPECT_LT(st.orderViolations, raw);
  EXPECT_GT(st.orderRepairs, 0);
  expectClose(fixed, ref, 1.0 / 255, 4.0 / 255);
  // Front to back instead of back to front: nearly everything is a violation.
  std::vector<Id> reversed(exact.rbegin(), exact.rend());
  renderPT(m, s, reversed, &st, 0);
  EXPECT_GT(st.orderViolations, st.fragments / 2);
  EXPECT_GT(st.pixelsWithViolations, 0);
}

TEST(ProjectedTetrahedra, SameBytesWithOneAndTwoThreads)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 6, 6, 6 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  VolumeRenderSettings s = richSettings();
  s.width = 150;
  s.height = 130;
  const std::vector<Id> order = centroidDepthOrder(m.view(), s.camera);
  VolumeImage a, b;
  ProjectedTetrahedraStats sa, sb;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    a = renderPT(m, s, order, &sa);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    b = renderPT(m, s, order, &sb);
  }
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(sa.fragments, sb.fragments);
  EXPECT_EQ(sa.orderViolations, sb.orderViolations);
}

TEST(ProjectedTetrahedra, BinningInChunksKeepsEveryTileFrontToBack)
{
  // 82,944 tets: the binning splits the order into several chunks (at least
  // 16,384 tets each) counted and filled in parallel. With the exact order
  // and no k-buffer every pixel's segments must arrive front to back (no
  // violation: a tile list out of order would show), every covered pixel
  // must get its segments (the reference's count), and the image must be
  // the reference's; small tiles, so that tets span several.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 24, 24, 24 };
  const TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  ASSERT_GT(m.numberOfTets(), 4 * 16384);
  VolumeRenderSettings s = richSettings();
  const VolumeImage ref = renderRef(m, s);
  const std::vector<Id> exact = tvtest::mpvoOrder(m.view(), s.camera);
  for (int tile : { 32, 8 })
  {
    ProjectedTetrahedraRenderer pt;
    pt.setMesh(m.view());
    pt.options().orderRepair = 0;
    pt.options().tileSize = tile;
    const VolumeImage img = pt.render(s, exact.data(), static_cast<Id>(exact.size()));
    const ProjectedTetrahedraStats& st = pt.lastStats();
    EXPECT_EQ(st.orderViolations, 0) << "tiles of " << tile;
    EXPECT_EQ(st.tetsDrawn + st.tetsCulled + st.tetsTransparent + st.tetsDegenerate, m.numberOfTets());
    std::size_t same = 0;
    for (std::size_t k = 0; k < img.segments.size(); ++k)
      same += img.segments[k] == ref.segments[k];
    EXPECT_GT(same, img.segments.size() * 95 / 100) << "tiles of " << tile;
    expectClose(img, ref, 1.0 / 255, 1.0 / 255);
    // The same check sees a list out of order: the order reversed.
    std::vector<Id> reversed(exact.rbegin(), exact.rend());
    pt.render(s, reversed.data(), static_cast<Id>(reversed.size()));
    EXPECT_GT(pt.lastStats().orderViolations, pt.lastStats().fragments / 2);
  }
}

TEST(ProjectedTetrahedra, ModelMatrixEqualsTransformedPoints)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 3, 3, 3 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  // Rotation about z by 90 degrees, scale 1.5 in x, translation.
  const double M[16] = { 0, -1, 0, 0.2, 1.5, 0, 0, -0.1, 0, 0, 1, 0.3, 0, 0, 0, 1 };
  TetMesh t = m;
  for (Id p = 0; p < t.numberOfPoints(); ++p)
  {
    const double x = m.points[3 * p], y = m.points[3 * p + 1], z = m.points[3 * p + 2];
    t.points[3 * p] = M[0] * x + M[1] * y + M[2] * z + M[3];
    t.points[3 * p + 1] = M[4] * x + M[5] * y + M[6] * z + M[7];
    t.points[3 * p + 2] = M[8] * x + M[9] * y + M[10] * z + M[11];
  }
  VolumeRenderSettings s = richSettings();
  const std::vector<Id> order = tvtest::mpvoOrder(t.view(), s.camera);
  const VolumeImage direct = renderPT(t, s, order);
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  pt.setModelMatrix(M);
  const VolumeImage viaMatrix = pt.render(s, order.data(), static_cast<Id>(order.size()));
  expectClose(viaMatrix, direct, 0.1 / 255, 1.0 / 255);
}

TEST(ProjectedTetrahedra, BadInputIsAnError)
{
  TetMesh m = unitTet();
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  VolumeRenderSettings s;
  s.camera = topCamera();
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0, 1, 1, 1);
  s.transferFunction.addOpacity(0, 1);
  const Id dupl[2] = { 0, 0 };
  EXPECT_THROW(pt.render(s, dupl, 2), Error);
  const Id bad[1] = { 5 };
  EXPECT_THROW(pt.render(s, bad, 1), Error);
  EXPECT_THROW(pt.render(s, nullptr, 1), Error);
  // An empty order draws nothing.
  const VolumeImage img = pt.render(s, nullptr, 0);
  EXPECT_EQ(*std::max_element(img.rgba.begin(), img.rgba.end()), 0.0f);
  TetMesh noScalars = unitTet();
  noScalars.scalars.clear();
  ProjectedTetrahedraRenderer p2;
  EXPECT_THROW(p2.setMesh(noScalars.view()), Error);
}

namespace
{
/// Renders the box mesh with richSettings (perspective or parallel) and
/// the given options.
VolumeImage renderRich(const TetMesh& m, bool parallel, const ProjectedTetrahedraOptions& o,
  ProjectedTetrahedraStats* st = nullptr)
{
  VolumeRenderSettings s = richSettings();
  s.width = 97;
  s.height = 83;
  s.camera.parallelProjection = parallel;
  s.camera.parallelScale = 0.9;
  const std::vector<Id> order = tvtest::mpvoOrder(m.view(), s.camera);
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  pt.options() = o;
  VolumeImage img = pt.render(s, order.data(), static_cast<Id>(order.size()));
  if (st)
    *st = pt.lastStats();
  return img;
}

TetMesh richBox()
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 5, 6, 4 };
  return tvtest::boxMesh(lo, hi, n, field);
}
} // namespace

// The projection pass hands each tet's set-up to the tiles (TetRecord): the
// same planes, footprint and pieces as a tile computes, so the same bytes;
// also when the records would exceed maxTetRecordBytes (not kept then).
TEST(ProjectedTetrahedra, TetRecordsChangeNoByte)
{
  const TetMesh m = richBox();
  for (bool parallel : { false, true })
  {
    for (int repair : { 0, 4 })
    {
      ProjectedTetrahedraOptions on, off, capped;
      on.orderRepair = off.orderRepair = capped.orderRepair = repair;
      off.tetRecords = false;
      capped.maxTetRecordBytes = 1000; // fewer bytes than the mesh's records: the tiles set up the tets
      ProjectedTetrahedraStats sa, sb, sc;
      const VolumeImage a = renderRich(m, parallel, on, &sa);
      const VolumeImage b = renderRich(m, parallel, off, &sb);
      const VolumeImage c = renderRich(m, parallel, capped, &sc);
      ASSERT_GT(sa.fragments, 3000);
      EXPECT_GT(sa.tetRecordBytes, 1000u);
      EXPECT_EQ(sb.tetRecordBytes, 0u);
      EXPECT_EQ(sc.tetRecordBytes, 0u);
      EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
        << "parallel " << parallel << " repair " << repair;
      EXPECT_EQ(std::memcmp(a.rgba.data(), c.rgba.data(), a.rgba.size() * sizeof(float)), 0)
        << "capped, parallel " << parallel << " repair " << repair;
      EXPECT_EQ(a.segments, b.segments);
      EXPECT_EQ(sa.fragments, sb.fragments);
      EXPECT_EQ(sa.pieces, sb.pieces);
    }
  }
}

// Eight AVX-512 lanes, four AVX2 ones, four baseline ones: the same segments
// and pieces; the colours equal up to the rounding of fused multiply-adds.
TEST(ProjectedTetrahedra, SameImageOnEveryInstructionSet)
{
  const TetMesh m = richBox();
  const int best = projectedTetrahedraInstructionSet();
  std::printf("lanes' instruction set of this CPU: %d (2 AVX-512, 1 AVX2, 0 baseline)\n", best);
  EXPECT_EQ(projectedTetrahedraInstructionSet(0), 0);
  EXPECT_LE(projectedTetrahedraInstructionSet(2), best);
  for (bool parallel : { false, true })
  {
    ProjectedTetrahedraOptions o;
    o.instructionSet = 0;
    ProjectedTetrahedraStats s0;
    const VolumeImage base = renderRich(m, parallel, o, &s0);
    ASSERT_GT(s0.fragments, 3000);
    for (int isa = 1; isa <= best; ++isa)
    {
      o.instructionSet = isa;
      ProjectedTetrahedraStats si;
      const VolumeImage img = renderRich(m, parallel, o, &si);
      EXPECT_EQ(img.segments, base.segments) << "instruction set " << isa;
      EXPECT_EQ(si.fragments, s0.fragments);
      EXPECT_EQ(si.pieces, s0.pieces);
      double worst = 0.0;
      for (std::size_t k = 0; k < img.rgba.size(); ++k)
        worst = std::max(worst, std::fabs(static_cast<double>(img.rgba[k]) - base.rgba[k]));
      // A few float ulps of 1 (the doubles differ in their last bits).
      EXPECT_LE(worst, 3e-7) << "instruction set " << isa << " parallel " << parallel;
    }
  }
}

// The buffers kept from frame to frame (records, eye points, tile state,
// the image) carry nothing over: a renderer that drew another size, another
// camera and another mesh draws the same bytes as a fresh one.
TEST(ProjectedTetrahedra, KeptBuffersCarryNothingOver)
{
  const TetMesh m = richBox();
  VolumeRenderSettings s = richSettings();
  s.width = 90;
  s.height = 70;
  const std::vector<Id> order = tvtest::mpvoOrder(m.view(), s.camera);
  ProjectedTetrahedraRenderer fresh;
  fresh.setMesh(m.view());
  const VolumeImage want = fresh.render(s, order.data(), static_cast<Id>(order.size()));

  const double lo[3] = { -0.5, 0, 0 }, hi[3] = { 1.5, 1, 1.2 };
  const int n[3] = { 7, 3, 5 };
  const TetMesh other = tvtest::boxMesh(lo, hi, n, field);
  ProjectedTetrahedraRenderer used;
  VolumeImage img;
  used.setMesh(other.view());
  VolumeRenderSettings big = richSettings();
  big.width = 130;
  big.height = 120;
  big.camera.position = { -1.5, 2.2, 1.4 };
  const std::vector<Id> otherOrder = tvtest::mpvoOrder(other.view(), big.camera);
  used.render(big, otherOrder.data(), static_cast<Id>(otherOrder.size()), img);
  used.setMesh(m.view());
  used.render(s, order.data(), static_cast<Id>(order.size()), img);
  ASSERT_EQ(img.rgba.size(), want.rgba.size());
  EXPECT_EQ(std::memcmp(img.rgba.data(), want.rgba.data(), want.rgba.size() * sizeof(float)), 0);
  EXPECT_EQ(img.segments, want.segments);
  // A copy of the renderer starts with its own buffers.
  ProjectedTetrahedraRenderer copy = used;
  const VolumeImage again = copy.render(s, order.data(), static_cast<Id>(order.size()));
  EXPECT_EQ(std::memcmp(again.rgba.data(), want.rgba.data(), want.rgba.size() * sizeof(float)), 0);
}
