// TetViz VTK layer, private: the kernel -> VTK half of the bridge
// (newPoints, newTetCells, setTets, addFieldValue, newDoubleArray,
// newIdArray, toUnstructuredGrid) and tuple gathering (copyTuples,
// gatherAttributes). Included by tvKernelBridgeInternal.h, which defines the
// types this relies on (Id, VtkInt64, asKernelIds): include that header.
#pragma once

#include "tvKernelBridgeInternal.h"

namespace tvKernelBridge
{

// ------------------------------------------------------------------ kernel -> VTK

/// Double-precision vtkPoints holding a copy of `xyz` (3 per point).
inline vtkSmartPointer<vtkPoints> newPoints(const double* xyz, Id n)
{
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  if (n > 0)
  {
    std::memcpy(vtkDoubleArray::SafeDownCast(pts->GetData())->GetPointer(0), xyz,
      static_cast<std::size_t>(3 * n) * sizeof(double));
  }
  return pts;
}
inline vtkSmartPointer<vtkPoints> newPoints(const std::vector<double>& xyz)
{
  return newPoints(xyz.data(), static_cast<Id>(xyz.size() / 3));
}

/// A vtkCellArray of `n` tetrahedra (4 ids each, copied) in 64-bit storage, so
/// that viewTets() on the result is zero-copy.
inline vtkSmartPointer<vtkCellArray> newTetCells(const Id* tets, Id n)
{
  auto conn = vtkSmartPointer<vtkCellArray::ArrayType64>::New();
  conn->SetNumberOfValues(4 * n);
  if (n > 0)
  {
    std::memcpy(asKernelIds(conn->GetPointer(0)), tets, static_cast<std::size_t>(4 * n) * sizeof(Id));
  }
  auto offsets = vtkSmartPointer<vtkCellArray::ArrayType64>::New();
  offsets->SetNumberOfValues(n + 1);
  VtkInt64* off = offsets->GetPointer(0);
  vtkSMPTools::For(0, n + 1, [off](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      off[i] = 4 * i;
    }
  });
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  return cells;
}
inline vtkSmartPointer<vtkCellArray> newTetCells(const std::vector<Id>& tets)
{
  return newTetCells(tets.data(), static_cast<Id>(tets.size() / 4));
}

/// Replaces the cells of `grid` by the tets (copied), all VTK_TETRA.
inline void setTets(vtkUnstructuredGrid* grid, const std::vector<Id>& tets)
{
  grid->SetCells(VTK_TETRA, newTetCells(tets));
}

/// A named double array holding a copy of `values` (numComponents per tuple).
/// Adds a one-value double array `name` to field data (the figures a filter
/// reports: achieved error, counts, seconds).
inline void addFieldValue(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

inline vtkSmartPointer<vtkDoubleArray> newDoubleArray(const char* name, const std::vector<double>& values, int numComponents = 1)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(numComponents);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / numComponents));
  if (!values.empty())
  {
    std::memcpy(a->GetPointer(0), values.data(), values.size() * sizeof(double));
  }
  return a;
}

/// A named vtkIdTypeArray holding a copy of `values`.
inline vtkSmartPointer<vtkIdTypeArray> newIdArray(const char* name, const Id* values, Id n)
{
  auto a = vtkSmartPointer<vtkIdTypeArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(n);
  vtkIdType* out = a->GetPointer(0);
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      out[i] = static_cast<vtkIdType>(values[i]);
    }
  });
  return a;
}
inline vtkSmartPointer<vtkIdTypeArray> newIdArray(const char* name, const std::vector<Id>& values)
{
  return newIdArray(name, values.data(), static_cast<Id>(values.size()));
}

/// An unstructured grid of the owned mesh: double points, VTK_TETRA cells,
/// and the scalars (when present) as the active point scalars `scalarName`.
inline vtkSmartPointer<vtkUnstructuredGrid> toUnstructuredGrid(const tetviz::TetMesh& mesh, const char* scalarName = "scalars")
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(newPoints(mesh.points));
  setTets(grid, mesh.tets);
  if (!mesh.scalars.empty())
  {
    if (static_cast<Id>(mesh.scalars.size()) != mesh.numberOfPoints())
    {
      throw tetviz::Error("TetMesh has " + std::to_string(mesh.scalars.size()) + " scalars for " +
        std::to_string(mesh.numberOfPoints()) + " points");
    }
    grid->GetPointData()->SetScalars(newDoubleArray(scalarName, mesh.scalars));
  }
  return grid;
}

// ------------------------------------------------------------------ tuple gathering

namespace detail
{
struct GatherWorker
{
  template <class ArrayT>
  void operator()(ArrayT* src, vtkDataArray* dstArray, const Id* ids, vtkIdType n) const
  {
    ArrayT* dst = static_cast<ArrayT*>(dstArray); // NewInstance of src: same class
    const auto in = vtk::DataArrayTupleRange(src);
    auto out = vtk::DataArrayTupleRange(dst);
    vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType t = b; t < e; ++t)
      {
        out[t] = in[ids[t]];
      }
    });
  }
};
} // namespace detail

/// A new array of the class of `src` whose tuple t is src's tuple ids[t]
/// (name and component names kept). Parallel for data arrays.
inline vtkSmartPointer<vtkAbstractArray> copyTuples(vtkAbstractArray* src, const Id* ids, vtkIdType n)
{
  vtkSmartPointer<vtkAbstractArray> dst;
  dst.TakeReference(src->NewInstance());
  dst->SetName(src->GetName());
  dst->SetNumberOfComponents(src->GetNumberOfComponents());
  dst->CopyComponentNames(src);
  dst->SetNumberOfTuples(n);
  auto* srcData = vtkDataArray::SafeDownCast(src);
  auto* dstData = vtkDataArray::SafeDownCast(dst);
  if (srcData && dstData && vtkArrayDispatch::Dispatch::Execute(srcData, detail::GatherWorker{}, dstData, ids, n))
  {
    return dst;
  }
  for (vtkIdType t = 0; t < n; ++t)
  {
    dst->SetTuple(t, ids[t], src);
  }
  return dst;
}

/// Fills `out` with the arrays of `in` gathered through ids (tuple t of every
/// output array is tuple ids[t] of the input array); the active attributes
/// (scalars, vectors, ghost array, ...) are kept.
inline void gatherAttributes(vtkDataSetAttributes* in, vtkDataSetAttributes* out, const Id* ids, vtkIdType n)
{
  out->Initialize();
  for (int i = 0; i < in->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = in->GetAbstractArray(i);
    if (!a)
    {
      continue;
    }
    const int idx = out->AddArray(copyTuples(a, ids, n));
    const int attr = in->IsArrayAnAttribute(i);
    if (attr >= 0)
    {
      out->SetActiveAttribute(idx, attr);
    }
  }
}

} // namespace tvKernelBridge
