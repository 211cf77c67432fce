// The reference volume renderer against closed forms: a single tetrahedron,
// a slab of constant extinction (perspective, oblique rays), a camera inside
// the mesh, a non-convex mesh, degenerate tetrahedra and duplicated points,
// and determinism over thread counts.
#include "tetviz/render/ReferenceRenderer.h"

#include "VolumeTestUtil.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

using namespace tetviz;

namespace
{
using tvtest::unitTet;
using tvtest::topCamera;
} // namespace

TEST(ReferenceRenderer, SingleTetrahedronClosedForm)
{
  TetMesh m = unitTet();
  ReferenceRenderer r;
  r.setMesh(m.view());
  VolumeRenderSettings s;
  s.camera = topCamera();
  s.width = s.height = 48;
  s.unitDistance = 0.5;
  const double a0 = 0.4, a1 = 2.0; // opacity a(s) = a0 + a1 s
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1.0, 0.5, 0.25);
  s.transferFunction.addOpacity(0.0, a0);
  s.transferFunction.addOpacity(1.0, a0 + a1);
  const VolumeImage img = r.render(s);
  const PixelRays rays(s.camera, s.width, s.height);
  int inside = 0;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      const double x = o[0], y = o[1];
      const bool in = x > 0 && y > 0 && x + y < 1;
      const float* p = img.pixel(i, j);
      if (!in)
      {
        EXPECT_EQ(p[3], 0.0f);
        continue;
      }
      ++inside;
      // The ray runs down from z = L = 1 - x - y to 0, s = z.
      const double L = 1 - x - y;
      const double T = std::exp(-(a0 * L + 0.5 * a1 * L * L) / s.unitDistance);
      EXPECT_NEAR(p[3], 1 - T, 2e-6);
      EXPECT_NEAR(p[0], 1.0 * (1 - T), 2e-6);
      EXPECT_NEAR(p[1], 0.5 * (1 - T), 2e-6);
      EXPECT_EQ(img.segments[static_cast<std::size_t>(j) * s.width + i], 1);
    }
  EXPECT_GT(inside, 400);
}

TEST(ReferenceRenderer, SlabOfConstantExtinctionInPerspective)
{
  // along any ray through the top and bottom faces T = exp(-tau * 0.2 / |cos|)
  const TetMesh m = tvtest::slabMesh();
  ReferenceRenderer r;
  r.setMesh(m.view());
  const VolumeRenderSettings s = tvtest::slabSettings();
  const VolumeImage img = r.render(s);
  int checked = 0;
  EXPECT_LT(tvtest::slabMaxError(img, s, checked), 2e-6);
  EXPECT_GT(checked, 300);
  EXPECT_GT(r.lastStats().maxSegmentsPerPixel, 2);
}

TEST(ReferenceRenderer, CameraInsideTheMesh)
{
  // Camera at the centre of the box [-1,1]^3 looking along +x: every ray runs
  // from the near plane (depth 0.05) to the wall x = 1.
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 4, 4, 4 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, [](double, double, double) { return 1.0; });
  ReferenceRenderer r;
  r.setMesh(m.view());
  VolumeRenderSettings s;
  s.camera.position = { 0.01, 0.02, -0.03 };
  s.camera.focalPoint = { 1, 0.02, -0.03 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 60;
  s.camera.nearClip = 0.05;
  s.camera.farClip = 100;
  s.width = s.height = 40;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1, 1, 1);
  s.transferFunction.addOpacity(0.0, 0.7);
  const VolumeImage img = r.render(s);
  const PixelRays rays(s.camera, s.width, s.height);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      // Exit depth: first wall hit.
      double tExit = HUGE_VAL;
      for (int k = 0; k < 3; ++k)
      {
        if (d[k] > 0)
          tExit = std::min(tExit, (1 - o[k]) / d[k]);
        if (d[k] < 0)
          tExit = std::min(tExit, (-1 - o[k]) / d[k]);
      }
      const double L = (tExit - 0.05) * norm(d);
      EXPECT_NEAR(img.pixel(i, j)[3], -std::expm1(-0.7 * L), 2e-6);
    }
}

TEST(ReferenceRenderer, NonConvexMeshDegenerateTetsAndDuplicatePoints)
{
  // Two boxes with a gap between them along the view direction (rays leave
  // the mesh and enter again), a zero-volume tet, and a tet made of copies of
  // existing points: the image equals the closed form of the two slabs.
  const double lo1[3] = { 0, 0, 0 }, hi1[3] = { 1, 1, 0.3 };
  const double lo2[3] = { 0, 0, 0.6 }, hi2[3] = { 1, 1, 1.0 };
  const int n[3] = { 3, 3, 2 };
  auto f = [](double, double, double) { return 2.0; };
  TetMesh a = tvtest::boxMesh(lo1, hi1, n, f);
  TetMesh b = tvtest::boxMesh(lo2, hi2, n, f);
  TetMesh m = a;
  const Id off = m.numberOfPoints();
  m.points.insert(m.points.end(), b.points.begin(), b.points.end());
  m.scalars.insert(m.scalars.end(), b.scalars.begin(), b.scalars.end());
  for (Id v : b.tets)
    m.tets.push_back(v + off);
  // Degenerate: four coplanar points on the top of the lower box (three of
  // them duplicate existing corners).
  {
    const Id c = m.addPoint(1.0 / 3, 1.0 / 3, 0.3);
    const Id p0 = m.addPoint(0, 0, 0.3), p1 = m.addPoint(1, 0, 0.3), p2 = m.addPoint(0, 1, 0.3);
    m.scalars.insert(m.scalars.end(), { 99.0, 99.0, 99.0, 99.0 });
    m.addTet(p0, p1, p2, c);
  }
  // A tet with two coincident corners (a duplicated point).
  const Id dup = m.addPoint(0.5, 0.5, 0.5);
  const Id dup2 = m.addPoint(0.5, 0.5, 0.5);
  const Id q = m.addPoint(0.6, 0.5, 0.5), w = m.addPoint(0.5, 0.6, 0.45);
  m.scalars.insert(m.scalars.end(), { 99.0, 99.0, 99.0, 99.0 });
  m.addTet(dup, dup2, q, w);

  ReferenceRenderer r;
  r.setMesh(m.view());
  EXPECT_EQ(r.numberOfDegenerateTets(), 2);
  VolumeRenderSettings s;
  s.camera = topCamera();
  s.width = s.height = 32;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0.0, 1, 1, 1);
  s.transferFunction.addOpacity(0.0, 0.0);
  s.transferFunction.addOpacity(10.0, 5.0); // a(2) = 1
  const VolumeImage img = r.render(s);
  const PixelRays rays(s.camera, s.width, s.height);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
    {
      Vec3 o, d;
      tvtest::pixelRay(rays, i, j, o, d);
      const bool in = o[0] > 0 && o[0] < 1 && o[1] > 0 && o[1] < 1;
      const double expect = in ? -std::expm1(-(0.3 + 0.4)) : 0.0;
      EXPECT_NEAR(img.pixel(i, j)[3], expect, 2e-6) << i << " " << j;
      if (in)
        EXPECT_GE(img.segments[static_cast<std::size_t>(j) * s.width + i], 4);
    }
}

TEST(ReferenceRenderer, SameBytesWithOneAndTwoThreads)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  const int n[3] = { 4, 5, 3 };
  TetMesh m = tvtest::boxMesh(lo, hi, n, [](double x, double y, double z) { return std::sin(3 * x) + y * z; });
  VolumeRenderSettings s;
  s.camera.position = { 2.5, 1.7, 2.0 };
  s.camera.focalPoint = { 0.5, 0.5, 0.5 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.nearClip = 0.1;
  s.camera.farClip = 20;
  s.width = s.height = 40;
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(-1, 0, 0, 1);
  s.transferFunction.addColor(0.5, 0, 1, 0);
  s.transferFunction.addColor(2, 1, 0, 0);
  s.transferFunction.addOpacity(-1, 0.1);
  s.transferFunction.addOpacity(0.8, 3.0);
  s.transferFunction.addOpacity(2, 0.5);
  VolumeImage a, b;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    ReferenceRenderer r;
    r.setMesh(m.view());
    a = r.render(s);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    ReferenceRenderer r;
    r.setMesh(m.view());
    b = r.render(s);
  }
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  EXPECT_EQ(a.segments, b.segments);
}

TEST(ReferenceRenderer, BadInputIsAnError)
{
  TetMesh m = unitTet();
  m.scalars.clear();
  ReferenceRenderer r;
  EXPECT_THROW(r.setMesh(m.view()), Error);
  TetMesh ok = unitTet();
  r.setMesh(ok.view());
  VolumeRenderSettings s;
  s.camera = topCamera();
  EXPECT_THROW(r.render(s), Error); // empty transfer function
  s.transferFunction.setOpacityModel(OpacityModel::Attenuation); // written for tau = a / u
  s.transferFunction.addColor(0, 1, 1, 1);
  s.transferFunction.addOpacity(0, 1);
  s.camera.focalPoint = s.camera.position;
  EXPECT_THROW(r.render(s), Error);
}
