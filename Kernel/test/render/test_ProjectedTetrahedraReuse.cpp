// The projected-tetrahedra renderer reuses the last frame's projection pass
// and binning (ProjectedTetrahedraOptions::reuseProjection) only when they
// would compute the same: the frame that reuses them gives the bytes, counts
// and violation mask of a fresh renderer, and any change they depend on (the
// camera, the image size, the order, the transfer function, the scalars, the
// model matrix, a DTF frame in between) makes the renderer project again.
#include "tetviz/render/ProjectedTetrahedra.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace tetviz;

namespace
{
using tvtest::field;
using tvtest::sameBytes;

VolumeRenderSettings settings()
{
  VolumeRenderSettings s = tvtest::boxViewSettings(71, 63);
  TransferFunction& tf = s.transferFunction;
  tf.addOpacity(-1.0, 0.0);
  tf.addOpacity(0.0, 0.6);
  tf.addOpacity(0.2, 0.1);
  tf.addOpacity(0.9, 0.8);
  tf.addOpacity(1.6, 0.4);
  s.unitDistance = 0.7;
  return s;
}

/// One frame of a fresh renderer (no reuse possible).
VolumeImage freshFrame(const TetMesh& m, const VolumeRenderSettings& s, const std::vector<Id>& order, int repair,
  ProjectedTetrahedraStats* st = nullptr, std::vector<std::uint8_t>* mask = nullptr)
{
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  pt.options().orderRepair = repair;
  VolumeImage img = pt.render(s, order.data(), static_cast<Id>(order.size()));
  if (st)
    *st = pt.lastStats();
  if (mask)
    *mask = pt.violationMask();
  return img;
}

} // namespace

TEST(ProjectedTetrahedraReuse, SameFrameTwiceReusesAndGivesTheSameBytes)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 5, 6, 4 };
  const TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  for (bool parallel : { false, true })
  {
    for (int repair : { 0, 4 })
    {
      VolumeRenderSettings s = settings();
      s.camera.parallelProjection = parallel;
      s.camera.parallelScale = 0.9;
      // A centroid order (with violations for the k-buffer to repair).
      const std::vector<Id> order = centroidDepthOrder(m.view(), s.camera);
      ProjectedTetrahedraStats want;
      std::vector<std::uint8_t> wantMask;
      const VolumeImage ref = freshFrame(m, s, order, repair, &want, &wantMask);
      ASSERT_GT(want.fragments, 2000);

      ProjectedTetrahedraRenderer pt;
      pt.setMesh(m.view());
      pt.options().orderRepair = repair;
      VolumeImage img;
      pt.render(s, order.data(), static_cast<Id>(order.size()), img);
      EXPECT_FALSE(pt.lastStats().projectionReused);
      for (int frame = 0; frame < 2; ++frame)
      {
        pt.render(s, order.data(), static_cast<Id>(order.size()), img);
        const ProjectedTetrahedraStats& st = pt.lastStats();
        EXPECT_TRUE(st.projectionReused) << "parallel " << parallel << " repair " << repair;
        EXPECT_TRUE(sameBytes(img, ref)) << "parallel " << parallel << " repair " << repair;
        EXPECT_EQ(pt.violationMask(), wantMask);
        EXPECT_EQ(st.fragments, want.fragments);
        EXPECT_EQ(st.pieces, want.pieces);
        EXPECT_EQ(st.tetsDrawn, want.tetsDrawn);
        EXPECT_EQ(st.tetsCulled, want.tetsCulled);
        EXPECT_EQ(st.tetsTransparent, want.tetsTransparent);
        EXPECT_EQ(st.classCounts, want.classCounts);
        EXPECT_EQ(st.tetRecordBytes, want.tetRecordBytes);
        EXPECT_EQ(st.orderViolations, want.orderViolations);
        EXPECT_EQ(st.orderRepairs, want.orderRepairs);
      }
      // Off: projects again, the same bytes.
      pt.options().reuseProjection = false;
      pt.render(s, order.data(), static_cast<Id>(order.size()), img);
      EXPECT_FALSE(pt.lastStats().projectionReused);
      EXPECT_TRUE(sameBytes(img, ref));
    }
  }
}

TEST(ProjectedTetrahedraReuse, AnyChangeProjectsAgain)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 5, 4, 4 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  const VolumeRenderSettings base = settings();
  const std::vector<Id> order = tvtest::mpvoOrder(m.view(), base.camera);

  // Each variant: the frame after a frame of `base` must equal a fresh
  // renderer's frame of the variant, and must not claim reuse.
  struct Variant
  {
    const char* what;
    VolumeRenderSettings s;
    std::vector<Id> order;
    const double* model = nullptr;
  };
  std::vector<Variant> variants;
  {
    Variant v{ "camera moved by one ulp", base, order };
    v.s.camera.position[0] = std::nextafter(v.s.camera.position[0], 10.0);
    variants.push_back(v);
  }
  {
    Variant v{ "view angle", base, order };
    v.s.camera.viewAngle = 36;
    variants.push_back(v);
  }
  {
    Variant v{ "image size", base, order };
    v.s.width = 70;
    variants.push_back(v);
  }
  {
    Variant v{ "order without its last tet", base, order };
    v.order.pop_back();
    variants.push_back(v);
  }
  {
    Variant v{ "order with two tets swapped", base, order };
    std::swap(v.order[10], v.order[11]);
    variants.push_back(v);
  }
  {
    Variant v{ "transfer function opacity", base, order };
    v.s.transferFunction.addOpacity(0.5, 0.05); // a new node in the middle
    variants.push_back(v);
  }
  {
    Variant v{ "opacity model", base, order };
    v.s.transferFunction.setOpacityModel(OpacityModel::Attenuation);
    variants.push_back(v);
  }
  static const double shift[16] = { 1, 0, 0, 0.05, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  {
    Variant v{ "model matrix", base, order };
    v.model = shift;
    variants.push_back(v);
  }
  for (const Variant& v : variants)
  {
    ProjectedTetrahedraRenderer fresh;
    fresh.setMesh(m.view());
    fresh.setModelMatrix(v.model);
    const VolumeImage want = fresh.render(v.s, v.order.data(), static_cast<Id>(v.order.size()));
    ProjectedTetrahedraRenderer pt;
    pt.setMesh(m.view());
    VolumeImage img;
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    ASSERT_TRUE(pt.lastStats().projectionReused);
    pt.setModelMatrix(v.model);
    pt.render(v.s, v.order.data(), static_cast<Id>(v.order.size()), img);
    EXPECT_FALSE(pt.lastStats().projectionReused) << v.what;
    EXPECT_TRUE(sameBytes(img, want)) << v.what;
    EXPECT_EQ(pt.lastStats().fragments, fresh.lastStats().fragments) << v.what;
  }

  // The scalars changed in place (the same view): projects again.
  {
    ProjectedTetrahedraRenderer pt;
    pt.setMesh(m.view());
    VolumeImage img;
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    for (auto& sc : m.scalars)
      sc = 1.3 - sc;
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    EXPECT_FALSE(pt.lastStats().projectionReused);
    const VolumeImage want = freshFrame(m, base, order, 4);
    EXPECT_TRUE(sameBytes(img, want)) << "scalars changed";
    for (auto& sc : m.scalars)
      sc = 1.3 - sc;
  }
  // A new mesh (setMesh) projects again, even with the same points.
  {
    ProjectedTetrahedraRenderer pt;
    pt.setMesh(m.view());
    VolumeImage img;
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    pt.setMesh(m.view());
    pt.render(base, order.data(), static_cast<Id>(order.size()), img);
    EXPECT_FALSE(pt.lastStats().projectionReused);
  }
}

// The frame's time by step (ProjectedTetrahedraStats::setupSeconds ...
// tileSeconds): the four add up to the frame's seconds, each is a measured
// interval (>= 0), and a frame that reuses the projection pass and the
// binning reports exactly 0 for both (they did not run) while a frame that
// projects does not.
TEST(ProjectedTetrahedraReuse, StepTimesAddUpAndReusedStepsAreZero)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 6, 5, 5 };
  const TetMesh m = tvtest::boxMesh(lo, hi, n, field);
  const VolumeRenderSettings s = settings();
  const std::vector<Id> order = tvtest::mpvoOrder(m.view(), s.camera);
  ProjectedTetrahedraRenderer pt;
  pt.setMesh(m.view());
  VolumeImage img;
  for (int frame = 0; frame < 3; ++frame)
  {
    pt.options().reuseProjection = frame != 2;
    pt.render(s, order.data(), static_cast<Id>(order.size()), img);
    const ProjectedTetrahedraStats& st = pt.lastStats();
    ASSERT_GT(st.fragments, 1000);
    EXPECT_EQ(st.projectionReused, frame == 1) << "frame " << frame;
    const double parts[4] = { st.setupSeconds, st.projectionSeconds, st.binningSeconds, st.tileSeconds };
    double sum = 0.0;
    for (double p : parts)
    {
      EXPECT_GE(p, 0.0) << "frame " << frame;
      sum += p;
    }
    EXPECT_NEAR(sum, st.seconds, 1e-12 + 1e-12 * st.seconds) << "frame " << frame;
    EXPECT_GT(st.tileSeconds, 0.0) << "frame " << frame;
    if (st.projectionReused)
    {
      EXPECT_EQ(st.projectionSeconds, 0.0);
      EXPECT_EQ(st.binningSeconds, 0.0);
    }
    else
    {
      EXPECT_GT(st.projectionSeconds, 0.0) << "frame " << frame;
      EXPECT_GT(st.binningSeconds, 0.0) << "frame " << frame;
    }
  }
}
