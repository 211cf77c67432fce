// Shared test inputs: the real datasets read and tetrahedralized, and the
// embedded analytic field. Each loader returns null when the data are absent
// (callers use TV_REQUIRE_DATA first).
#pragma once

#include "tvTestData.h"

#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include <vtkDataSet.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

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
} // namespace tvtest
