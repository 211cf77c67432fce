// TetViz::FiltersSort private helpers: the lifting of a VTK tetrahedral grid
// and its storage as arrays (header-only, private to the module).
#pragma once

#include "tvKernelBridgeInternal.h"
#include "tvTetrahedralize.h"

#include "tetviz/sort/PowerLifting.h"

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

/// The structured grid a tet grid was split from, as tvTetrahedralize
/// records it (point array tvGridIndex, field data tvGridDimensions and
/// tvTetsPerHex); false (and `out` invalid) when absent or malformed.
inline bool gridOrigin(vtkDataSet* grid, tetviz::StructuredGridOrigin& out)
{
  out = tetviz::StructuredGridOrigin();
  if (!grid || !grid->GetFieldData())
    return false;
  vtkDataArray* dims = grid->GetFieldData()->GetArray(tvTetrahedralize::GridDimensionsArrayName());
  vtkDataArray* split = grid->GetFieldData()->GetArray(tvTetrahedralize::TetsPerHexArrayName());
  vtkDataArray* index = grid->GetPointData()->GetArray(tvTetrahedralize::GridIndexArrayName());
  if (!dims || dims->GetNumberOfValues() != 3 || !split || split->GetNumberOfValues() != 1 || !index ||
    index->GetNumberOfComponents() != 3 || index->GetNumberOfTuples() != grid->GetNumberOfPoints())
    return false;
  const int tph = static_cast<int>(split->GetComponent(0, 0));
  if (tph != 5 && tph != 6)
    return false;
  tetviz::StructuredGridOrigin g;
  for (int c = 0; c < 3; ++c)
    g.dims[c] = static_cast<tetviz::Id>(dims->GetComponent(c, 0));
  g.split = tph == 5 ? tetviz::HexSplit::Five : tetviz::HexSplit::Six;
  if (!g.valid())
    return false;
  const vtkIdType n = index->GetNumberOfTuples();
  g.gridIndex.resize(static_cast<size_t>(3 * n));
  for (vtkIdType p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c)
    {
      const double v = index->GetComponent(p, c);
      if (!(v >= 0 && v < static_cast<double>(g.dims[c])))
        return false;
      g.gridIndex[3 * p + c] = static_cast<int>(v);
    }
  out = std::move(g);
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
