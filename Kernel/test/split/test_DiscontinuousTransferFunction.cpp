// Discontinuous Transfer Functions (thesis 4.3): evaluation (limits, point
// values, block functions), the colour error Q(sigma) of 4.3.1 against a
// brute-force maximum, and the reference renderer evaluating a DTF exactly
// on a slab (closed form: two media, a surface between them, shaded and
// unshaded).
#include "tetviz/split/DiscontinuousTransferFunction.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/render/ReferenceRenderer.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace tetviz;

namespace
{
TransferFunction ramp()
{
  TransferFunction tf;
  tf.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  tf.addColor(0.0, 0.0, 0.0, 1.0);
  tf.addColor(1.0, 1.0, 0.0, 0.0);
  tf.addOpacity(0.0, 0.0);
  tf.addOpacity(0.5, 2.0);
  tf.addOpacity(1.0, 0.0);
  return tf;
}

Camera topCamera(double x0, double x1, double y0, double y1)
{
  Camera c;
  c.parallelProjection = true;
  c.position = { 0.5 * (x0 + x1), 0.5 * (y0 + y1), 5.0 };
  c.focalPoint = { 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0 };
  c.viewUp = { 0, 1, 0 };
  c.parallelScale = 0.45 * (y1 - y0);
  c.nearClip = 0.1;
  c.farClip = 10.0;
  return c;
}
} // namespace

TEST(DiscontinuousTransferFunction, LimitsPointValuesAndBlocks)
{
  DiscontinuousTransferFunction f;
  f.setBase(ramp());
  f.addJump(0.25, Rgba{ 0.1, 0.2, 0.3, 0.4 }, Rgba{ 0.9, 0.8, 0.7, 3.0 });
  f.addIsosurface(0.75, Rgba{ 1.0, 1.0, 1.0, 0.5 });
  f.compile();
  ASSERT_EQ(f.numberOfDiscontinuities(), 2);
  ASSERT_EQ(f.numberOfBlocks(), 3);
  EXPECT_EQ(f.blockOf(0.1), 0);
  EXPECT_EQ(f.blockOf(0.25), 1);
  EXPECT_EQ(f.blockOf(0.5), 1);
  EXPECT_EQ(f.blockOf(0.75), 2);
  // At the jump.
  EXPECT_DOUBLE_EQ(f.leftLimit(0.25).a, 0.4);
  EXPECT_DOUBLE_EQ(f.rightLimit(0.25).a, 3.0);
  EXPECT_DOUBLE_EQ(f.value(0.25).a, 0.0); // a jump has no surface
  // Block 0: from the base's node at 0 to the left limit at 0.25.
  EXPECT_NEAR(f.value(0.125).a, 0.2, 1e-15);
  EXPECT_NEAR(f.value(0.125).r, 0.05, 1e-15);
  // Block 1: from the right limit at 0.25 through the base node (0.5, 2) to
  // the isosurface's limits, which are the base's there (1.0 at 0.75).
  EXPECT_NEAR(f.value(0.375).a, 2.5, 1e-15);
  EXPECT_NEAR(f.value(0.5).a, 2.0, 1e-15);
  EXPECT_NEAR(f.leftLimit(0.75).a, 1.0, 1e-15);
  EXPECT_NEAR(f.rightLimit(0.75).a, 1.0, 1e-15);
  EXPECT_NEAR(f.leftLimit(0.75).r, 0.75, 1e-15);
  EXPECT_DOUBLE_EQ(f.value(0.75).a, 0.5);
  EXPECT_TRUE(f.hasSurfaces());
  EXPECT_FALSE(f.surfacesOnly());
  // Continuity inside every block and the base beyond the last one.
  for (double x : { 0.8, 0.9, 1.0, 1.5 })
  {
    EXPECT_NEAR(f.value(x).a, ramp().opacity(x), 1e-14);
    EXPECT_NEAR(f.value(x).r, ramp().color(x)[0], 1e-14);
  }
  // A surface opacity above 1 is refused.
  DiscontinuousTransferFunction bad;
  bad.setBase(ramp());
  bad.addIsosurface(0.5, Rgba{ 1, 1, 1, 1.5 });
  EXPECT_THROW(bad.compile(), Error);
  // Only surfaces.
  TransferFunction zero;
  zero.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  zero.addColor(0, 1, 1, 1);
  zero.addOpacity(0, 0);
  DiscontinuousTransferFunction iso;
  iso.setBase(zero);
  iso.addIsosurface(0.3, Rgba{ 1, 0, 0, 0.5 });
  iso.compile();
  EXPECT_TRUE(iso.surfacesOnly());
}

TEST(DiscontinuousTransferFunction, ColorErrorBoundsTheWeightedErrorTightly)
{
  DiscontinuousTransferFunction f;
  f.setBase(ramp());
  f.compile();
  // Tet scalars across the opacity kink at 0.5: brute force over random
  // barycentric points against the analytic maximum over the breakpoints.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    double s[4];
    for (double& v : s)
      v = u(rng);
    double where = 0;
    const double q = f.colorError(s, &where);
    Rgba vv[4];
    for (int i = 0; i < 4; ++i)
      vv[i] = f.vertexValue(s[i]);
    double brute = 0, diffMax = 0, weightMax = 0;
    auto w = [](double a) { return -std::expm1(-std::max(a, 0.0)); };
    for (int k = 0; k < 20000; ++k)
    {
      double l[4], sum = 0;
      for (double& x : l)
      {
        x = -std::log(1 - u(rng));
        sum += x;
      }
      double sc = 0;
      Rgba I;
      for (int i = 0; i < 4; ++i)
      {
        const double b = l[i] / sum;
        sc += b * s[i];
        I.r += b * vv[i].r;
        I.g += b * vv[i].g;
        I.b += b * vv[i].b;
        I.a += b * vv[i].a;
      }
      const Rgba T = f.value(sc);
      const double d = std::max(std::max(std::fabs(T.r - I.r), std::fabs(T.g - I.g)),
        std::max(std::fabs(T.b - I.b), std::fabs(T.a - I.a)));
      brute = std::max(brute, d * std::max(w(T.a), w(I.a)));
      diffMax = std::max(diffMax, d);
      weightMax = std::max(weightMax, std::max(w(T.a), w(I.a)));
    }
    const double lo = std::min(std::min(s[0], s[1]), std::min(s[2], s[3]));
    const double hi = std::max(std::max(s[0], s[1]), std::max(s[2], s[3]));
    if (!(lo < 0.5 && hi > 0.5))
    {
      EXPECT_EQ(q, 0.0) << "no breakpoint inside the tet's range";
      continue;
    }
    EXPECT_EQ(where, 0.5);
    EXPECT_GE(q + 1e-12, brute);                  // an upper bound of the weighted error
    EXPECT_GE(q + 1e-12, diffMax * weightMax);    // of each factor's maximum
    EXPECT_LE(q, diffMax * weightMax * 1.05 + 1e-3); // which the samples approach
  }
}

TEST(DiscontinuousTransferFunction, ReferenceRendererSlabClosedForm)
{
  // A slab z in [0, 1] with s = z seen from above (parallel rays down -z):
  // medium 2 (above d) first over 1 - d, the surface at z = d, then medium 1.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 4, 4, 5 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, [](double, double, double z) { return z; });
  const double d = 0.37;
  const double c1[3] = { 0.9, 0.3, 0.1 }, c2[3] = { 0.1, 0.5, 0.8 }, cs[3] = { 0.2, 0.9, 0.4 };
  const double a1 = 1.7, a2 = 0.6, as = 0.45;
  TransferFunction base;
  base.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  base.addColor(5.0, 0.5, 0.5, 0.5); // beyond the data: the blocks inside are the limits only
  base.addOpacity(5.0, 0.0);
  DiscontinuousTransferFunction f;
  f.setBase(base);
  // Constant media on both sides: the jump's limits and the blocks' ends.
  f.addDiscontinuity(-1.0, Rgba{ 0, 0, 0, 0 }, Rgba{ 0, 0, 0, 0 }, Rgba{ c1[0], c1[1], c1[2], a1 });
  f.addDiscontinuity(d, Rgba{ c1[0], c1[1], c1[2], a1 }, Rgba{ cs[0], cs[1], cs[2], as },
    Rgba{ c2[0], c2[1], c2[2], a2 });
  f.addDiscontinuity(2.0, Rgba{ c2[0], c2[1], c2[2], a2 }, Rgba{ 0, 0, 0, 0 }, Rgba{ 0, 0, 0, 0 });
  f.compile();
  const std::vector<double> grads = vertexGradients(m.view());

  for (int shaded = 0; shaded < 2; ++shaded)
  {
    ReferenceRenderer r;
    r.setMesh(m.view());
    VolumeRenderSettings s;
    s.camera = topCamera(0, 1, 0, 1);
    s.width = s.height = 16;
    s.unitDistance = 1.0;
    s.dtf = &f;
    s.shading.enabled = shaded != 0;
    s.shading.ambient = 0.2;
    s.shading.diffuse = 0.5;
    s.shading.specular = 0.1;
    s.gradients = grads.data();
    const VolumeImage img = r.render(s);
    // Gradient (0,0,1) along the ray: |n.l| = 1.
    double sc[3];
    for (int k = 0; k < 3; ++k)
      sc[k] = shaded ? cs[k] * (0.2 + 0.5) + 0.1 : cs[k];
    const double T2 = std::exp(-a2 * (1 - d)), T1 = std::exp(-a1 * d);
    int inside = 0;
    for (int j = 0; j < s.height; ++j)
      for (int i = 0; i < s.width; ++i)
      {
        const float* p = img.pixel(i, j);
        if (p[3] == 0.0f)
          continue;
        ++inside;
        for (int k = 0; k < 3; ++k)
        {
          const double e = c2[k] * (1 - T2) + T2 * (as * sc[k] + (1 - as) * c1[k] * (1 - T1));
          EXPECT_NEAR(p[k], e, 2e-6) << "pixel " << i << "," << j << " channel " << k;
        }
        EXPECT_NEAR(p[3], 1 - T2 * (1 - as) * T1, 2e-6);
      }
    EXPECT_GT(inside, 100);
  }
}

// ---------------------------------------------------------------- the projected-tetrahedra renderer

#include "tetviz/render/ProjectedTetrahedra.h"

#include <tbb/global_control.h>

#include <cstring>

namespace
{
struct DtfScene
{
  TetMesh mesh;
  std::vector<double> gradients;
  DiscontinuousTransferFunction dtf;
  VolumeRenderSettings settings;
  std::vector<Id> order;
};

/// An analytic field on a 10^3 Kuhn grid, a perspective camera, a DTF with
/// two jumps and two shaded semi-transparent isosurfaces (one on a jump).
DtfScene dtfScene(bool parallel)
{
  DtfScene sc;
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 10, 10, 10 };
  sc.mesh = tvtest::boxMesh(lo, hi, n, [](double x, double y, double z) {
    return std::sin(3 * x) * std::cos(2 * y) + z * z;
  });
  sc.gradients = vertexGradients(sc.mesh.view());
  TransferFunction base;
  base.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  base.addColor(-1.0, 0.1, 0.2, 0.9);
  base.addColor(0.5, 0.2, 0.9, 0.5);
  base.addColor(2.0, 0.9, 0.2, 0.1);
  base.addOpacity(-1.0, 0.2);
  base.addOpacity(0.3, 1.5);
  base.addOpacity(2.0, 0.5);
  sc.dtf.setBase(base);
  sc.dtf.addJump(0.1, Rgba{ 0.2, 0.4, 0.8, 0.3 }, Rgba{ 1.0, 0.9, 0.2, 4.0 });
  sc.dtf.addIsosurface(0.55, Rgba{ 0.9, 0.9, 0.9, 0.6 });
  sc.dtf.addDiscontinuity(0.9, Rgba{ 0.3, 0.9, 0.3, 2.5 }, Rgba{ 1.0, 0.3, 0.3, 0.8 }, Rgba{ 0.1, 0.1, 0.1, 0.1 });
  sc.dtf.compile();
  VolumeRenderSettings& s = sc.settings;
  s.camera.position = { 2.6, 1.9, 2.3 };
  s.camera.focalPoint = { 0.5, 0.5, 0.5 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.parallelProjection = parallel;
  s.camera.parallelScale = 0.9;
  s.camera.nearClip = 0.5;
  s.camera.farClip = 8.0;
  s.width = 96;
  s.height = 80;
  s.unitDistance = 0.4;
  s.dtf = &sc.dtf;
  s.shading.enabled = true;
  s.shading.specular = 0.2;
  s.gradients = sc.gradients.data();
  sc.order = tvtest::mpvoOrder(sc.mesh.view(), s.camera);
  return sc;
}

VolumeImage renderDtf(const DtfScene& sc, DtfRendering mode, ProjectedTetrahedraStats* stats = nullptr)
{
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(sc.mesh.view());
  pt.options().dtfRendering = mode;
  pt.options().c1Threshold = 0.01;
  pt.options().c1Budget = 50;
  VolumeImage img = pt.render(sc.settings, sc.order.data(), static_cast<Id>(sc.order.size()));
  if (stats)
    *stats = pt.lastStats();
  return img;
}
} // namespace

TEST(DtfRendering, SplitMatchesTheReferenceTrivialDoesNot)
{
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    const DtfScene sc = dtfScene(parallel != 0);
    ReferenceRenderer ref;
    ref.setMesh(sc.mesh.view());
    const VolumeImage truth = ref.render(sc.settings);
    ProjectedTetrahedraStats st;
    const VolumeImage split = renderDtf(sc, DtfRendering::Split, &st);
    const ImageDifference d = compareImages(split, truth);
    EXPECT_GT(d.coveredPixels, 3000u);
    EXPECT_LE(d.rmse, 0.5 / 255) << "parallel " << parallel;
    EXPECT_LE(d.maxError, 2.0 / 255);
    EXPECT_GT(st.tetsCrossed, 100);
    EXPECT_GT(st.splitPieces, 2 * st.tetsCrossed); // every crossed tet is at least 2 pieces
    EXPECT_GT(st.surfaceFragments, 1000);
    EXPECT_EQ(st.localOrderViolations, 0) << "orderSplit's local order, checked per pixel";
    EXPECT_EQ(st.orderViolations, 0);
    EXPECT_GT(st.c1Candidates, 0);
    EXPECT_LE(st.c1Split, 50);
    const ImageDifference behind = compareImages(renderDtf(sc, DtfRendering::TrivialFacetBehind), truth);
    const ImageDifference front = compareImages(renderDtf(sc, DtfRendering::TrivialFacetInFront), truth);
    std::printf("DTF %s: split rmse %.3f/255 max %.0f/255; trivial (facet behind) rmse %.3f/255, (in front) "
                "%.3f/255; %lld crossed tets -> %lld pieces\n",
      parallel ? "parallel" : "perspective", 255 * d.rmse, 255 * d.maxError, 255 * behind.rmse, 255 * front.rmse,
      static_cast<long long>(st.tetsCrossed), static_cast<long long>(st.splitPieces));
    EXPECT_GT(behind.rmse, 4 * std::max(d.rmse, 0.25 / 255));
    EXPECT_GT(front.rmse, 4 * std::max(d.rmse, 0.25 / 255));
  }
}

TEST(DtfRendering, VertexColorsLoseTheKinksUnlessSplitAtThem)
{
  // Thesis 4.3 / 4.3.1: with colours taken at the vertices only, a kink of
  // the function inside a tetrahedron is lost (the colour error Q); split at
  // the kink, every piece sees a linear function and the vertex colours are
  // exact again. One kink per block (0.5 in the block above the jump at
  // 0.1), so splitting every candidate at its worst breakpoint must give the
  // reference image, and splitting some of them must land in between.
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    DtfScene sc = dtfScene(parallel != 0);
    TransferFunction base;
    base.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
    base.addColor(-1.0, 0.1, 0.2, 0.9);
    base.addColor(0.5, 1.0, 0.9, 0.1);
    base.addColor(2.0, 0.2, 0.3, 0.4);
    base.addOpacity(-1.0, 0.3);
    base.addOpacity(0.5, 6.0);
    base.addOpacity(2.0, 0.2);
    sc.dtf = DiscontinuousTransferFunction();
    sc.dtf.setBase(base);
    sc.dtf.addDiscontinuity(0.1, Rgba{ 0.2, 0.4, 0.8, 0.3 }, Rgba{ 0.9, 0.9, 0.9, 0.5 }, Rgba{ 1.0, 0.5, 0.2, 3.0 });
    sc.dtf.compile();
    sc.settings.dtf = &sc.dtf;
    ReferenceRenderer ref;
    ref.setMesh(sc.mesh.view());
    const VolumeImage truth = ref.render(sc.settings);

    auto render = [&](double threshold, Id budget, ProjectedTetrahedraStats& st) {
      ProjectedTetrahedraRenderer pt;
      pt.setMesh(sc.mesh.view());
      pt.options().dtfRendering = DtfRendering::VertexColors;
      pt.options().c1Threshold = threshold;
      pt.options().c1Budget = budget;
      VolumeImage img = pt.render(sc.settings, sc.order.data(), static_cast<Id>(sc.order.size()));
      st = pt.lastStats();
      return img;
    };
    ProjectedTetrahedraStats none, all, half, exact;
    const ImageDifference dNone = compareImages(render(-1.0, -1, none), truth);
    const ImageDifference dAll = compareImages(render(0.0, -1, all), truth);
    ASSERT_GT(all.c1Candidates, 20);
    EXPECT_EQ(all.c1Split, all.c1Candidates);
    EXPECT_EQ(none.c1Split, 0);
    const Id budget = all.c1Candidates / 2;
    const ImageDifference dHalf = compareImages(render(0.0, budget, half), truth);
    EXPECT_EQ(half.c1Candidates, all.c1Candidates);
    EXPECT_EQ(half.c1Split, budget);
    // The split mode integrates the function exactly: the same image as the
    // vertex colours with every kink split.
    ProjectedTetrahedraRenderer pt;
    pt.setMesh(sc.mesh.view());
    const ImageDifference dSplit =
      compareImages(pt.render(sc.settings, sc.order.data(), static_cast<Id>(sc.order.size())), truth);
    std::printf("vertex colours (%s): rmse %.3f/255 without C1 splitting, %.3f/255 with the %lld worst of %lld "
                "split, %.3f/255 with all split (max %.1f/255, %.1f/255 without); exact split mode %.3f/255; max Q %.3f\n",
      parallel ? "parallel" : "perspective", 255 * dNone.rmse, 255 * dHalf.rmse, static_cast<long long>(budget),
      static_cast<long long>(all.c1Candidates), 255 * dAll.rmse, 255 * dAll.maxError, 255 * dNone.maxError,
      255 * dSplit.rmse,
      all.c1MaxError);
    EXPECT_GT(dNone.rmse, 0.5 / 255) << "the kinks must be visible without C1 splitting";
    EXPECT_GT(dNone.maxError, 4.0 / 255);
    EXPECT_LE(dAll.rmse, 0.5 / 255);
    EXPECT_LE(dAll.rmse, 0.1 * dNone.rmse);
    EXPECT_LE(dAll.maxError, 2.0 / 255);
    EXPECT_LT(dHalf.rmse, dNone.rmse);
    EXPECT_GT(dHalf.rmse, dAll.rmse);
    EXPECT_EQ(all.localOrderViolations, 0);
    EXPECT_EQ(all.orderViolations, 0);
    // A threshold above the largest error splits nothing: the same bytes as
    // no C1 splitting.
    ProjectedTetrahedraStats above;
    const VolumeImage imgAbove = render(all.c1MaxError * 1.01, -1, above);
    EXPECT_EQ(above.c1Candidates, 0);
    EXPECT_EQ(compareImages(imgAbove, render(-1.0, -1, none)).maxError, 0.0);
  }
}

TEST(DtfRendering, MirroringModelMatrixOnTheSplitPath)
{
  // A mirroring model matrix (det < 0: x negated, rotated, scaled,
  // translated) flips the handedness of every tet and of the split pieces:
  // rendering the mesh through the matrix must equal rendering the
  // transformed points, and the reference on them, in every DTF mode that
  // splits (the shading normals go through M^-T).
  const double M[16] = { 0, -1.2, 0, 0.3, -1, 0, 0, 0.2, 0, 0, 0.9, -0.1, 0, 0, 0, 1 };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    DtfScene sc = dtfScene(parallel != 0);
    TetMesh t = sc.mesh;
    for (Id p = 0; p < t.numberOfPoints(); ++p)
    {
      const double x = sc.mesh.points[3 * p], y = sc.mesh.points[3 * p + 1], z = sc.mesh.points[3 * p + 2];
      t.points[3 * p] = M[0] * x + M[1] * y + M[2] * z + M[3];
      t.points[3 * p + 1] = M[4] * x + M[5] * y + M[6] * z + M[7];
      t.points[3 * p + 2] = M[8] * x + M[9] * y + M[10] * z + M[11];
    }
    VolumeRenderSettings direct = sc.settings;
    direct.camera.focalPoint = { 0.3 - 0.6, 0.2 - 0.5, -0.1 + 0.45 };
    direct.camera.position = { direct.camera.focalPoint[0] + 2.1, direct.camera.focalPoint[1] - 1.7,
      direct.camera.focalPoint[2] + 1.9 };
    // The same gradients carried by M^-T (recomputing them on the
    // transformed mesh would change the solid-angle weights).
    std::vector<double> tg(sc.gradients.size());
    for (std::size_t p = 0; p + 2 < tg.size(); p += 3)
    {
      const double gx = sc.gradients[p], gy = sc.gradients[p + 1], gz = sc.gradients[p + 2];
      tg[p] = -gy / 1.2;
      tg[p + 1] = -gx;
      tg[p + 2] = gz / 0.9;
    }
    direct.gradients = tg.data();
    const std::vector<Id> order = tvtest::mpvoOrder(t.view(), direct.camera);
    ReferenceRenderer ref;
    ref.setMesh(t.view());
    const VolumeImage truth = ref.render(direct);
    VolumeRenderSettings viaMatrix = direct;
    viaMatrix.gradients = sc.gradients.data();
    for (DtfRendering mode : { DtfRendering::Split, DtfRendering::VertexColors })
    {
      ProjectedTetrahedraRenderer a;
      a.setMesh(t.view());
      a.options().dtfRendering = mode;
      a.options().c1Threshold = 0.0;
      const VolumeImage imgDirect = a.render(direct, order.data(), static_cast<Id>(order.size()));
      const ProjectedTetrahedraStats sa = a.lastStats();
      ProjectedTetrahedraRenderer b;
      b.setMesh(sc.mesh.view());
      b.setModelMatrix(M);
      b.options().dtfRendering = mode;
      b.options().c1Threshold = 0.0;
      const VolumeImage imgMatrix = b.render(viaMatrix, order.data(), static_cast<Id>(order.size()));
      const ProjectedTetrahedraStats sb = b.lastStats();
      const ImageDifference dm = compareImages(imgMatrix, imgDirect);
      const ImageDifference dr = compareImages(imgMatrix, truth);
      std::printf("mirrored, %s, %s: matrix vs points rmse %.4f/255 max %.2f/255; vs reference rmse %.3f/255\n",
        parallel ? "parallel" : "perspective", mode == DtfRendering::Split ? "split" : "vertex colours",
        255 * dm.rmse, 255 * dm.maxError, 255 * dr.rmse);
      EXPECT_GT(dr.coveredPixels, 2000u);
      EXPECT_GT(sb.tetsCrossed, 100);
      EXPECT_EQ(sb.tetsCrossed, sa.tetsCrossed);
      EXPECT_EQ(sb.c1Split, sa.c1Split);
      EXPECT_EQ(sb.localOrderViolations, 0);
      EXPECT_LE(dm.rmse, 0.05 / 255);
      EXPECT_LE(dm.maxError, 1.0 / 255);
      if (mode == DtfRendering::Split) // (vertex colours keep the kinks a tet has besides its worst one)
      {
        EXPECT_LE(dr.rmse, 0.5 / 255);
        EXPECT_LE(dr.maxError, 2.0 / 255);
      }
    }
  }
}

TEST(DtfRendering, SurfacesOnlyMatchTheReference)
{
  // Several transparent isosurfaces without volume (thesis 2.2.3): the
  // facets of every tet in the +/- order.
  DtfScene sc = dtfScene(false);
  TransferFunction none;
  none.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  none.addColor(0.0, 1, 1, 1);
  none.addOpacity(0.0, 0.0);
  DiscontinuousTransferFunction iso;
  iso.setBase(none);
  iso.addIsosurface(0.2, Rgba{ 0.2, 0.4, 1.0, 0.4 });
  iso.addIsosurface(0.5, Rgba{ 0.2, 1.0, 0.3, 0.5 });
  iso.addIsosurface(0.8, Rgba{ 1.0, 0.3, 0.2, 0.6 });
  iso.compile();
  ASSERT_TRUE(iso.surfacesOnly());
  sc.settings.dtf = &iso;
  ReferenceRenderer ref;
  ref.setMesh(sc.mesh.view());
  const VolumeImage truth = ref.render(sc.settings);
  ProjectedTetrahedraStats st;
  const VolumeImage img = renderDtf(sc, DtfRendering::Split, &st);
  const ImageDifference d = compareImages(img, truth);
  EXPECT_GT(d.coveredPixels, 2000u);
  EXPECT_LE(d.rmse, 0.5 / 255);
  EXPECT_LE(d.maxError, 2.0 / 255);
  EXPECT_GT(st.surfaceFragments, 2000);
}

TEST(DtfRendering, SameBytesWithOneAndTwoThreads)
{
  const DtfScene sc = dtfScene(false);
  VolumeImage a, b;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    a = renderDtf(sc, DtfRendering::Split);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    b = renderDtf(sc, DtfRendering::Split);
  }
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), sizeof(float) * a.rgba.size()), 0);
}

TEST(DtfRendering, NoDtfIsUnchangedAndAContinuousDtfIsThePlainFunction)
{
  // A DTF whose only discontinuity is an isosurface of opacity 0 splits the
  // crossed tets, yet renders the plain transfer function (to rounding).
  DtfScene sc = dtfScene(false);
  DiscontinuousTransferFunction plain;
  plain.setBase(sc.dtf.base());
  plain.addIsosurface(0.55, Rgba{ 1, 1, 1, 0.0 });
  plain.compile();
  VolumeRenderSettings s = sc.settings;
  s.dtf = nullptr;
  s.transferFunction = sc.dtf.base();
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(sc.mesh.view());
  const VolumeImage a = pt.render(s, sc.order.data(), static_cast<Id>(sc.order.size()));
  s.dtf = &plain;
  const VolumeImage b = pt.render(s, sc.order.data(), static_cast<Id>(sc.order.size()));
  EXPECT_GT(pt.lastStats().tetsCrossed, 100);
  double maxDiff = 0;
  for (std::size_t k = 0; k < a.rgba.size(); ++k)
    maxDiff = std::max(maxDiff, static_cast<double>(std::fabs(a.rgba[k] - b.rgba[k])));
  EXPECT_LE(maxDiff, 1e-5);
}
