// tvProjectedTetrahedraMapper and tvReferenceVolumeRenderer in both optical
// models (OpacityModel ACCUMULATED, the vtkVolumeProperty rule, and
// ATTENUATION) against closed-form answers (issue 15).
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

// The optical model vtkVolumeProperty documents (issue 15): one tetrahedron
// (0,0,0),(1,0,0),(0,1,0),(0,0,1), colour (0.2, 0.6, 1), opacity a = 0.5, unit
// distance u = 0.5, the central ray along -z through (0.25, 0.25) crosses
// L = 0.5: ACCUMULATED gives the opacity 1 - (1 - a)^(L/u) = 0.5, so exactly
// half the colour (25.5 / 76.5 / 127.5 in 8-bit units); ATTENUATION gives
// 1 - exp(-a L / u). Mapper and reference, perspective and parallel.
TEST(OpacityModel, OneTetrahedronClosedForm)
{
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  pts->InsertNextPoint(0, 0, 1);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(pts);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int k = 0; k < 4; ++k)
    f->InsertNextValue(k);
  grid->GetPointData()->SetScalars(f);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(0, 0.2, 0.6, 1.0);
  c->AddRGBPoint(3, 0.2, 0.6, 1.0);
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(0, 0.5);
  o->AddPoint(3, 0.5);
  property->SetColor(c);
  property->SetScalarOpacity(o);
  property->SetScalarOpacityUnitDistance(0.5);
  const int size = 33; // the centre pixel's ray is the view axis
  const vtkIdType centre = (size / 2) * size + size / 2;
  for (bool parallel : { false, true })
  {
    for (bool attenuation : { false, true })
    {
      struct
      {
        vtkSmartPointer<vtkCamera> camera;
      } s;
      s.camera = vtkSmartPointer<vtkCamera>::New();
      s.camera->SetPosition(0.25, 0.25, 4.0);
      s.camera->SetFocalPoint(0.25, 0.25, 0.0);
      s.camera->SetViewUp(0, 1, 0);
      s.camera->SetViewAngle(20);
      s.camera->SetParallelProjection(parallel);
      s.camera->SetParallelScale(0.6);
      vtkNew<tvProjectedTetrahedraMapper> mapper;
      mapper->SetInputData(grid);
      mapper->SetOpacityModel(attenuation ? tvProjectedTetrahedraMapper::ATTENUATION : tvProjectedTetrahedraMapper::ACCUMULATED);
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(property);
      vtkNew<vtkImageData> pt;
      ASSERT_EQ(mapper->RenderToImage(s.camera, volume, size, size, pt), 1);
      vtkNew<tvReferenceVolumeRenderer> ref;
      ref->SetInputData(grid);
      ref->SetCamera(s.camera);
      ref->SetVolumeProperty(property);
      ref->SetOpacityModel(attenuation ? tvReferenceVolumeRenderer::ATTENUATION : tvReferenceVolumeRenderer::ACCUMULATED);
      ref->SetSize(size, size);
      ref->SetTolerance(1e-10);
      ref->Update();
      const double alpha = attenuation ? -std::expm1(-0.5 * 0.5 / 0.5) : 0.5;
      const double rgb[3] = { 0.2, 0.6, 1.0 };
      auto* a = vtkFloatArray::SafeDownCast(pt->GetPointData()->GetArray("RGBA"));
      auto* b = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetArray("RGBA"));
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->GetComponent(centre, 3), alpha, 1e-6) << parallel << attenuation;
      EXPECT_NEAR(b->GetComponent(centre, 3), alpha, 1e-6) << parallel << attenuation;
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(a->GetComponent(centre, k), rgb[k] * alpha, 1e-6) << parallel << attenuation << k;
        EXPECT_NEAR(b->GetComponent(centre, k), rgb[k] * alpha, 1e-6) << parallel << attenuation << k;
      }
      if (!attenuation)
      {
        // 25.5 / 76.5 / 127.5 in 8-bit units.
        EXPECT_NEAR(255 * a->GetComponent(centre, 0), 25.5, 1e-3);
        EXPECT_NEAR(255 * a->GetComponent(centre, 1), 76.5, 1e-3);
        EXPECT_NEAR(255 * a->GetComponent(centre, 2), 127.5, 1e-3);
      }
    }
  }
}


namespace
{
/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the recurrence).
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w)
{
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i)
  {
    long double z = std::cos(3.141592653589793238462643383279L * (i + 0.75L) / (n + 0.5L)), pp = 0;
    for (int it = 0; it < 100; ++it)
    {
      long double p1 = 1, p2 = 0;
      for (int j = 0; j < n; ++j)
      {
        const long double p3 = p2;
        p2 = p1;
        p1 = ((2.0L * j + 1) * z * p2 - j * p3) / (j + 1);
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      const long double dz = p1 / pp;
      z -= dz;
      if (std::fabs(static_cast<double>(dz)) < 1e-19)
        break;
    }
    x[i] = static_cast<double>(0.5L * (1 - z));
    w[i] = static_cast<double>(1.0L / ((1 - z * z) * pp * pp));
  }
}
} // namespace

// A linear scalar through a ramp (issue 15), through VTK's functions: the same
// tetrahedron with f = 0, 1, 2, 3 at its corners; the central ray enters at
// z = 0.5 and leaves at z = 0, with f = 0.75 + 3 z linear along it (from 2.25
// to 0.75, L = 0.5). Colour ramp (0.2, 0.6, 1) -> (1, 0.4, 0.1) and opacity
// ramp 0 -> aMax over [0, 3]. The exact answer: the optical depth in closed
// form (ACCUMULATED: the antiderivative of -ln(1 - a); ATTENUATION: a
// quadratic), the colour int C tau exp(-D) by a 200-point Gauss-Legendre
// rule. The reference (VTK's GetColor / GetValue, adaptive quadrature) to
// 1e-6; the mapper within its stated chord bound (ACCUMULATED) or 1e-6.
TEST(OpacityModel, LinearScalarThroughARampAgainstGaussLegendre)
{
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  pts->InsertNextPoint(0, 0, 1);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(pts);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int k = 0; k < 4; ++k)
    f->InsertNextValue(k);
  grid->GetPointData()->SetScalars(f);
  std::vector<double> gx, gw;
  gaussLegendre(200, gx, gw);
  const double C0[3] = { 0.2, 0.6, 1.0 }, C1[3] = { 1.0, 0.4, 0.1 };
  const double u = 0.25, L = 0.5;
  const int size = 33;
  const vtkIdType centre = (size / 2) * size + size / 2;
  for (double aMax : { 0.5, 0.95 })
  {
    auto property = vtkSmartPointer<vtkVolumeProperty>::New();
    vtkNew<vtkColorTransferFunction> c;
    c->AddRGBPoint(0, C0[0], C0[1], C0[2]);
    c->AddRGBPoint(3, C1[0], C1[1], C1[2]);
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(0, 0.0);
    o->AddPoint(3, aMax);
    property->SetColor(c);
    property->SetScalarOpacity(o);
    property->SetScalarOpacityUnitDistance(u);
    for (bool attenuation : { false, true })
    {
      // Along the ray, t from the entry: s = 2.25 - 3 t, a = aMax s / 3.
      auto aAt = [&](double t) { return aMax * (2.25 - 3 * t) / 3; };
      auto depth = [&](double t) {
        if (attenuation)
          return aMax / (3 * u) * (2.25 * t - 1.5 * t * t);
        const double b0 = 1 - aAt(0), k = aMax; // 1 - a = b0 + k t
        auto F = [](double y) { return y * std::log(y) - y; };
        return -(F(b0 + k * t) - F(b0)) / k / u;
      };
      double I[3] = { 0, 0, 0 };
      for (int i = 0; i < 200; ++i)
      {
        const double t = gx[i] * L, s = 2.25 - 3 * t, a = aAt(t);
        const double tau = (attenuation ? a : -std::log1p(-a)) / u;
        for (int k = 0; k < 3; ++k)
          I[k] += gw[i] * L * (C0[k] + (C1[k] - C0[k]) * s / 3) * tau * std::exp(-depth(t));
      }
      const double alpha = -std::expm1(-depth(L));
      const double bound = attenuation ? 1e-6 : 1e-3 / std::exp(1.0) + 1e-5 * L / u;
      for (bool parallel : { false, true })
      {
        vtkNew<vtkCamera> camera;
        camera->SetPosition(0.25, 0.25, 4.0);
        camera->SetFocalPoint(0.25, 0.25, 0.0);
        camera->SetViewUp(0, 1, 0);
        camera->SetViewAngle(20);
        camera->SetParallelProjection(parallel);
        camera->SetParallelScale(0.6);
        vtkNew<tvProjectedTetrahedraMapper> mapper;
        mapper->SetInputData(grid);
        mapper->SetOpacityModel(
          attenuation ? tvProjectedTetrahedraMapper::ATTENUATION : tvProjectedTetrahedraMapper::ACCUMULATED);
        vtkNew<vtkVolume> volume;
        volume->SetMapper(mapper);
        volume->SetProperty(property);
        vtkNew<vtkImageData> pt;
        ASSERT_EQ(mapper->RenderToImage(camera, volume, size, size, pt), 1);
        vtkNew<tvReferenceVolumeRenderer> ref;
        ref->SetInputData(grid);
        ref->SetCamera(camera);
        ref->SetVolumeProperty(property);
        ref->SetOpacityModel(
          attenuation ? tvReferenceVolumeRenderer::ATTENUATION : tvReferenceVolumeRenderer::ACCUMULATED);
        ref->SetSize(size, size);
        ref->SetTolerance(1e-10);
        ref->Update();
        auto* a = vtkFloatArray::SafeDownCast(pt->GetPointData()->GetArray("RGBA"));
        auto* b = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetArray("RGBA"));
        ASSERT_TRUE(a && b);
        const std::string what = "aMax " + std::to_string(aMax) + (attenuation ? " attenuation" : " accumulated") +
          (parallel ? " parallel" : " perspective");
        EXPECT_NEAR(b->GetComponent(centre, 3), alpha, 1e-6) << what;
        EXPECT_NEAR(a->GetComponent(centre, 3), alpha, bound) << what;
        for (int k = 0; k < 3; ++k)
        {
          EXPECT_NEAR(b->GetComponent(centre, k), I[k], 1e-6) << what << " channel " << k;
          EXPECT_NEAR(a->GetComponent(centre, k), I[k], 2 * bound) << what << " channel " << k;
        }
      }
    }
  }
}
