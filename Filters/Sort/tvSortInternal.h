// TetViz::FiltersSort private helpers: the lifting of a VTK tetrahedral grid
// and its storage as arrays (header-only, private to the module).
#pragma once

#include "tvKernelBridgeInternal.h"

#include "tetviz/PowerLifting.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>

#include <string>

namespace tvSort
{
/// Names of the arrays a lifting is stored in.
constexpr const char* kSphereArray = "PowerSphere";     // cell data, 4 components: cx, cy, cz, r2
constexpr const char* kWeightArray = "PowerWeight";     // point data, 1 component
constexpr const char* kStatusArray = "PowerProjectivity"; // field data, 3 ints: local, global, certified
constexpr const char* kMessageArray = "PowerLiftingMessage"; // field data, 1 string

inline int code(tetviz::Projectivity p) { return static_cast<int>(p); }

inline vtkSmartPointer<vtkDoubleArray> sphereArray(const std::vector<double>& spheres, const char* name = kSphereArray)
{
  auto a = tvKernelBridge::newDoubleArray(name, spheres, 4);
  a->SetComponentName(0, "cx");
  a->SetComponentName(1, "cy");
  a->SetComponentName(2, "cz");
  a->SetComponentName(3, "r2");
  return a;
}

/// The spheres stored on a grid as cell data `name` (4 components, one tuple
/// per cell), converted to doubles; false when absent or malformed.
inline bool storedSpheres(vtkDataSet* grid, const char* name, std::vector<double>& out)
{
  if (!grid || !name)
    return false;
  vtkDataArray* a = grid->GetCellData()->GetArray(name);
  if (!a || a->GetNumberOfComponents() != 4 || a->GetNumberOfTuples() != grid->GetNumberOfCells())
    return false;
  const vtkIdType n = a->GetNumberOfTuples();
  out.resize(static_cast<size_t>(4 * n));
  for (vtkIdType i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c)
      out[4 * i + c] = a->GetComponent(i, c);
  return true;
}

/// Stored projectivity codes (local, global, certified), or false.
inline bool storedStatus(vtkDataSet* grid, int codes[3], std::string* message = nullptr)
{
  if (!grid || !grid->GetFieldData())
    return false;
  vtkIntArray* a = vtkIntArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray(kStatusArray));
  if (!a || a->GetNumberOfValues() < 3)
    return false;
  for (int k = 0; k < 3; ++k)
    codes[k] = a->GetValue(k);
  if (message)
  {
    vtkStringArray* s = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray(kMessageArray));
    *message = s && s->GetNumberOfValues() > 0 ? s->GetValue(0) : std::string();
  }
  return true;
}

/// Adds the lifting's arrays to `grid` (whose cells are the lifted tets).
inline void storeLifting(vtkUnstructuredGrid* grid, const tetviz::LiftingResult& L)
{
  if (!L.spheres.empty())
    grid->GetCellData()->AddArray(sphereArray(L.spheres));
  if (!L.weights.empty())
    grid->GetPointData()->AddArray(tvKernelBridge::newDoubleArray(kWeightArray, L.weights));
  auto st = vtkSmartPointer<vtkIntArray>::New();
  st->SetName(kStatusArray);
  st->SetNumberOfValues(3);
  st->SetValue(0, code(L.projectivity));
  st->SetValue(1, code(L.global));
  st->SetValue(2, L.certified ? 1 : 0);
  grid->GetFieldData()->AddArray(st);
  auto msg = vtkSmartPointer<vtkStringArray>::New();
  msg->SetName(kMessageArray);
  msg->InsertNextValue(L.message);
  grid->GetFieldData()->AddArray(msg);
}
} // namespace tvSort
