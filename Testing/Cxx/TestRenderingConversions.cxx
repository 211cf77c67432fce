// The pieces the volume mapper and the reference renderer share, tested
// against VTK itself so that an error there cannot pass every comparison
// between the two (issue 18):
// - the transfer function as converted from a vtkVolumeProperty, against
//   vtkColorTransferFunction::GetColor and vtkPiecewiseFunction::GetValue at
//   many points, in every colour space, with midpoints/sharpness and a log
//   scale;
// - the camera conversion and the pixel rays, against rays built from
//   vtkCamera's composite projection matrix (perspective and parallel,
//   non-square windows).
#include "tvVolumeRenderingInternal.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace
{

struct Case
{
  std::string name;
  int space = VTK_CTF_RGB;
  bool midpoints = false; // midpoint/sharpness off the linear default
  bool log10 = false;
};

void fill(vtkColorTransferFunction* ctf, vtkPiecewiseFunction* op, const Case& c)
{
  ctf->SetColorSpace(c.space);
  if (c.log10)
  {
    ctf->SetScaleToLog10();
  }
  const double mid = c.midpoints ? 0.3 : 0.5, sharp = c.midpoints ? 0.4 : 0.0;
  ctf->AddRGBPoint(1.0, 0.1, 0.2, 0.9, mid, sharp);
  ctf->AddRGBPoint(3.0, 0.9, 0.9, 0.2, mid, sharp);
  ctf->AddRGBPoint(7.0, 0.8, 0.1, 0.1, mid, sharp);
  ctf->AddRGBPoint(10.0, 0.2, 0.7, 0.3, mid, sharp);
  op->AddPoint(1.0, 0.0, mid, sharp);
  op->AddPoint(4.0, 0.6, mid, sharp);
  op->AddPoint(6.0, 0.1, mid, sharp);
  op->AddPoint(10.0, 0.9, mid, sharp);
}

} // namespace

TEST(RenderingConversions, TransferFunctionMatchesVTKInEveryColourSpace)
{
  const Case cases[] = {
    { "RGB", VTK_CTF_RGB, false, false },
    { "RGB midpoints", VTK_CTF_RGB, true, false },
    { "RGB log10", VTK_CTF_RGB, false, true },
    { "HSV", VTK_CTF_HSV, false, false },
    { "Lab", VTK_CTF_LAB, false, false },
    { "Lab CIEDE2000", VTK_CTF_LAB_CIEDE2000, false, false },
    { "Diverging", VTK_CTF_DIVERGING, false, false },
    { "Diverging midpoints", VTK_CTF_DIVERGING, true, false },
    { "Step", VTK_CTF_STEP, false, false },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkColorTransferFunction> ctf;
    vtkNew<vtkPiecewiseFunction> op;
    fill(ctf, op, c);
    vtkNew<vtkVolumeProperty> prop;
    prop->SetColor(ctf);
    prop->SetScalarOpacity(op);
    prop->SetScalarOpacityUnitDistance(0.7);
    const tvVolumeInternal::PropertyConversion conv = tvVolumeInternal::convertProperty(prop);
    EXPECT_EQ(conv.unitDistance, 0.7);
    const bool linear = c.space == VTK_CTF_RGB && !c.midpoints && !c.log10;
    EXPECT_EQ(conv.exact, linear) << c.name;
    // Linear functions are the same function; sampled ones are within 1/4 of
    // an 8-bit level (the images are compared in 8-bit units).
    const double tol = linear ? 1e-12 : 0.25 / 255;
    double worstColor = 0.0, worstOpacity = 0.0, worstAt = 0.0;
    const int n = 4000;
    for (int i = 0; i <= n; ++i)
    {
      const double s = 0.5 + 10.0 * i / n; // past both ends too (clamping)
      // Step changes colour at a node: the value at the node itself is a
      // matter of convention, so the nodes are left out there.
      if (c.space == VTK_CTF_STEP && (std::abs(s - 3.0) < 1e-9 || std::abs(s - 7.0) < 1e-9 || std::abs(s - 1.0) < 1e-9))
      {
        continue;
      }
      double v[3];
      ctf->GetColor(s, v);
      const auto k = conv.tf.color(s);
      for (int ch = 0; ch < 3; ++ch)
      {
        if (std::abs(k[ch] - v[ch]) > worstColor)
        {
          worstColor = std::abs(k[ch] - v[ch]);
          worstAt = s;
        }
      }
      worstOpacity = std::max(worstOpacity, std::abs(conv.tf.opacity(s) - op->GetValue(s)));
    }
    EXPECT_LE(worstColor, tol) << c.name << ": colour off VTK's by " << worstColor << " at " << worstAt;
    EXPECT_LE(worstOpacity, c.midpoints ? 0.25 / 255 : 1e-12) << c.name << ": opacity off VTK's by " << worstOpacity;
  }
}

TEST(RenderingConversions, GrayTransferFunctionMatchesVTK)
{
  vtkNew<vtkPiecewiseFunction> gray, op;
  gray->AddPoint(0.0, 0.1);
  gray->AddPoint(2.0, 0.9, 0.2, 0.5);
  gray->AddPoint(5.0, 0.3);
  op->AddPoint(0.0, 0.2);
  op->AddPoint(5.0, 0.7);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(gray);
  prop->SetScalarOpacity(op);
  const auto conv = tvVolumeInternal::convertProperty(prop);
  EXPECT_FALSE(conv.exact);
  double worst = 0.0;
  for (int i = 0; i <= 2000; ++i)
  {
    const double s = -0.5 + 6.0 * i / 2000;
    const auto k = conv.tf.color(s);
    const double g = gray->GetValue(s);
    worst = std::max({ worst, std::abs(k[0] - g), std::abs(k[1] - g), std::abs(k[2] - g) });
    EXPECT_NEAR(conv.tf.opacity(s), op->GetValue(s), 1e-12);
  }
  EXPECT_LE(worst, 0.25 / 255);
}

namespace
{
/// World point of normalized device coordinates (x, y, z) for vtkCamera's
/// composite projection at aspect w/h (z = -1 near, +1 far).
tetviz::Vec3 unproject(vtkCamera* cam, double aspect, double x, double y, double z)
{
  vtkNew<vtkMatrix4x4> inv;
  inv->DeepCopy(cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1));
  inv->Invert();
  const double in[4] = { x, y, z, 1.0 };
  double out[4];
  inv->MultiplyPoint(in, out);
  return { out[0] / out[3], out[1] / out[3], out[2] / out[3] };
}

double distanceToLine(const tetviz::Vec3& p, const tetviz::Vec3& o, const tetviz::Vec3& d)
{
  const tetviz::Vec3 q = tetviz::sub(p, o);
  const double t = tetviz::dot(q, d) / tetviz::dot(d, d);
  return tetviz::norm(tetviz::sub(q, tetviz::scale(d, t)));
}
} // namespace

TEST(RenderingConversions, PixelRaysMatchVTKsProjection)
{
  for (bool parallel : { false, true })
  {
    for (const auto& size : { std::array<int, 2>{ 320, 200 }, std::array<int, 2>{ 200, 320 }, std::array<int, 2>{ 64, 64 } })
    {
      vtkNew<vtkCamera> cam;
      cam->SetPosition(3.0, -2.0, 7.0);
      cam->SetFocalPoint(0.2, 0.4, -0.3);
      cam->SetViewUp(0.1, 1.0, 0.2);
      cam->SetViewAngle(37.0);
      cam->SetParallelProjection(parallel);
      cam->SetParallelScale(2.5);
      cam->SetClippingRange(1.5, 20.0);
      cam->OrthogonalizeViewUp();
      const int w = size[0], h = size[1];
      const tetviz::PixelRays rays(tvVolumeInternal::toKernelCamera(cam), w, h);
      const double scaleOfScene = 20.0;
      double worst = 0.0;
      for (int j = 0; j < h; j += 7)
      {
        for (int i = 0; i < w; i += 7)
        {
          // Pixel centre (i + 1/2, j + 1/2) in VTK's viewport.
          const double x = 2.0 * (i + 0.5) / w - 1.0, y = 2.0 * (j + 0.5) / h - 1.0;
          const tetviz::Vec3 pn = unproject(cam, double(w) / h, x, y, -1.0);
          const tetviz::Vec3 pf = unproject(cam, double(w) / h, x, y, 1.0);
          tetviz::Vec3 o, d;
          rays.ray(i + 0.5, j + 0.5, o, d);
          worst = std::max({ worst, distanceToLine(pn, o, d), distanceToLine(pf, o, d) });
          // The ray parameter is the depth along the view direction: the
          // near and far points are at t = near and t = far.
          const tetviz::Vec3 f = rays.forward();
          EXPECT_NEAR(tetviz::dot(tetviz::sub(pn, rays.origin()), f), 1.5, 1e-9);
          EXPECT_NEAR(tetviz::dot(tetviz::sub(pf, rays.origin()), f), 20.0, 1e-8);
          EXPECT_NEAR(tetviz::dot(d, f), 1.0, 1e-12);
        }
      }
      EXPECT_LE(worst, 1e-10 * scaleOfScene) << (parallel ? "parallel " : "perspective ") << w << "x" << h;
    }
  }
}
