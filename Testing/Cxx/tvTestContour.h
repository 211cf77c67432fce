// Shared by the TestIntervalTreeContour*.cxx files: the embedded c60 field
// tetrahedralized, surface figures (triangle count, degenerate triangles,
// area) and the tvIntervalTreeContour run the tests compare against.
#pragma once

#include "tvTestMeshes.h"

#include "tvIntervalTreeContour.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace tvtest
{
namespace contour
{
/// Double scalars named "s" as the active scalars (vtkContour3DLinearGrid
/// handles only int, unsigned int, float and double).
inline void makeDoubleScalars(vtkUnstructuredGrid* g)
{
  vtkDataArray* in = g->GetPointData()->GetScalars();
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(in->GetNumberOfTuples());
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
    s->SetValue(i, in->GetComponent(i, 0));
  g->GetPointData()->AddArray(s);
  g->GetPointData()->SetActiveScalars("s");
}

struct Mesh
{
  std::string name;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
};

inline vtkSmartPointer<vtkUnstructuredGrid> c60Tets()
{
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  r->Update();
  return tvtest::tetrahedralize(r->GetOutput(), 6);
}

/// A copy of the grid with double points (both filters then work in double).
inline vtkSmartPointer<vtkUnstructuredGrid> withDoublePoints(vtkUnstructuredGrid* g)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(g);
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  p->SetNumberOfPoints(g->GetNumberOfPoints());
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
    p->SetPoint(i, g->GetPoint(i));
  out->SetPoints(p);
  return out;
}

inline std::array<double, 3> P(vtkPoints* p, vtkIdType i)
{
  std::array<double, 3> x;
  p->GetPoint(i, x.data());
  return x;
}

inline double triArea(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

struct SurfaceFigures
{
  vtkIdType triangles = 0;  // non-degenerate
  vtkIdType degenerate = 0; // zero or negligible area
  vtkIdType zeroArea = 0;   // exactly zero area (coincident or collinear corners)
  double area = 0.0;
};

/// Triangle count and area; a triangle counts as degenerate when two corners
/// coincide or its area is below 1e-12 of the squared bounding-box diagonal
/// (VTK keeps zero-area triangles, and rounding makes some of them tiny
/// instead of zero).
inline SurfaceFigures figures(vtkPolyData* pd)
{
  double bb[6];
  pd->GetBounds(bb);
  const double diag2 = (bb[1] - bb[0]) * (bb[1] - bb[0]) + (bb[3] - bb[2]) * (bb[3] - bb[2]) + (bb[5] - bb[4]) * (bb[5] - bb[4]);
  SurfaceFigures f;
  vtkPoints* p = pd->GetPoints();
  const vtkIdType* ids;
  vtkIdType n;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    const auto a = P(p, ids[0]), b = P(p, ids[1]), c = P(p, ids[2]);
    const double area = triArea(a, b, c);
    if (a == b || b == c || a == c || area == 0.0)
      ++f.zeroArea;
    if (a == b || b == c || a == c || area <= 1e-12 * diag2)
    {
      ++f.degenerate;
      continue;
    }
    ++f.triangles;
    f.area += area;
  }
  return f;
}

inline vtkSmartPointer<vtkPolyData> tvContour(vtkUnstructuredGrid* g, const std::vector<double>& values, bool normals = true)
{
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(g);
  for (size_t i = 0; i < values.size(); ++i)
    c->SetValue(static_cast<int>(i), values[i]);
  c->SetComputeNormals(normals);
  c->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(c->GetOutput());
  return out;
}

/// Isovalues spread over the range (quantiles of the point values, nudged
/// off the data values so the comparison with VTK's two-value
/// classification is not about degenerate cases).
inline std::vector<double> isovalues(vtkUnstructuredGrid* g, int n)
{
  vtkDataArray* s = g->GetPointData()->GetScalars();
  std::vector<double> v(static_cast<size_t>(s->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    v[i] = s->GetComponent(i, 0);
  std::sort(v.begin(), v.end());
  std::set<double> distinct(v.begin(), v.end());
  std::vector<double> out;
  for (int k = 1; k <= n; ++k)
  {
    double q = v[static_cast<size_t>((v.size() - 1) * k / (n + 1))];
    auto it = distinct.upper_bound(q);
    if (it != distinct.end())
      q = 0.5 * (q + *it); // halfway to the next data value
    out.push_back(q);
  }
  return out;
}
} // namespace contour
} // namespace tvtest
