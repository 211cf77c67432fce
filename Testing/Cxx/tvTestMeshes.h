// Shared test inputs: the real datasets read and tetrahedralized, and the
// embedded analytic field. Each loader returns null when the data are absent
// (callers use TV_REQUIRE_DATA first).
#pragma once

#include "tvTestData.h"

#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>

namespace tvtest
{
inline vtkSmartPointer<vtkDataSet> readDataset(const std::string& file, int function = -1)
{
  vtkNew<tvDatasetReader> r;
  r->SetFileName(file.c_str());
  if (function >= 0)
    r->SetScalarFunctionNumber(function);
  r->Update();
  vtkDataSet* ds = vtkDataSet::SafeDownCast(r->GetOutputDataObject(0));
  if (!ds)
    return nullptr;
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

inline vtkSmartPointer<vtkUnstructuredGrid> tetrahedralize(vtkDataSet* ds, int perHex = 6)
{
  vtkNew<tvTetrahedralize> t;
  t->SetInputData(ds);
  t->SetTetsPerHex(perHex);
  t->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(t->GetOutput());
  return out;
}

/// Reads and tetrahedralizes a dataset file (full path).
inline vtkSmartPointer<vtkUnstructuredGrid> tetMesh(const std::string& file, int perHex = 6, int function = -1)
{
  auto ds = readDataset(file, function);
  return ds ? tetrahedralize(ds, perHex) : nullptr;
}
/// The embedded analytic dataset: a 24^3 box, f = sin(3x) cos(2y) + z^2,
/// tetrahedralized (6 per hexahedron).
inline vtkSmartPointer<vtkUnstructuredGrid> analyticGrid(int n = 24)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(n, n, n);
  img->SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1));
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1), z = double(k) / (n - 1);
        f->SetValue(i + n * (j + n * k), std::sin(3 * x) * std::cos(2 * y) + z * z);
      }
  img->GetPointData()->SetScalars(f);
  return tetrahedralize(img, 6);
}
} // namespace tvtest
