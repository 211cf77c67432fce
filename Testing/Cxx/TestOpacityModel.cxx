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

