// Shared by the TestTetrahedralize*.cxx files: a tvTetrahedralize run with
// its messages, the tets of an output, face statistics (boundary, internal,
// over-shared faces, degenerate tets), the arrays tvTetrahedralize adds, and
// the hand-built mixed-cell grid.
#pragma once

#include "tvTestMessages.h"

#include "tvTetrahedralize.h"

#include "tetviz/mesh/Geometry.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace tvtest
{
namespace tetra
{
using tetviz::Id;
using Tri = std::array<Id, 3>;

using Messages = tvtest::Messages;

struct Run
{
  vtkSmartPointer<tvTetrahedralize> filter;
  vtkSmartPointer<Messages> messages;
  vtkUnstructuredGrid* output = nullptr;
};

inline Run tetrahedralize(vtkDataSet* input, int tetsPerHex = 6)
{
  Run r;
  r.filter = vtkSmartPointer<tvTetrahedralize>::New();
  r.messages = vtkSmartPointer<Messages>::New();
  r.messages->observe(r.filter);
  r.filter->SetTetsPerHex(tetsPerHex);
  r.filter->SetInputData(input);
  r.filter->Update();
  r.output = r.filter->GetOutput();
  return r;
}

inline std::vector<std::array<Id, 4>> tetsOf(vtkUnstructuredGrid* ug)
{
  std::vector<std::array<Id, 4>> tets(static_cast<std::size_t>(ug->GetNumberOfCells()));
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(ug->GetCellType(c), VTK_TETRA);
    vtkIdType n;
    const vtkIdType* p;
    ug->GetCellPoints(c, n, p);
    EXPECT_EQ(n, 4);
    for (int k = 0; k < 4; ++k)
      tets[c][k] = p[k];
  }
  return tets;
}

inline tetviz::Vec3 point(vtkPoints* pts, Id i)
{
  double x[3];
  pts->GetPoint(i, x);
  return { x[0], x[1], x[2] };
}

inline double signedVolume(vtkPoints* pts, const std::array<Id, 4>& t)
{
  return tetviz::signedVolume(point(pts, t[0]), point(pts, t[1]), point(pts, t[2]), point(pts, t[3]));
}

struct FaceStats
{
  Id boundary = 0;
  Id internal = 0;
  Id overShared = 0; // faces of more than 2 tets
  Id degenerate = 0; // tets with a repeated id
};

inline FaceStats faceStats(const std::vector<std::array<Id, 4>>& tets)
{
  std::vector<Tri> faces;
  faces.reserve(tets.size() * 4);
  FaceStats s;
  for (const auto& t : tets)
  {
    std::array<Id, 4> u = t;
    std::sort(u.begin(), u.end());
    if (std::adjacent_find(u.begin(), u.end()) != u.end())
      ++s.degenerate;
    for (int f = 0; f < 4; ++f)
    {
      Tri tri;
      int k = 0;
      for (int v = 0; v < 4; ++v)
        if (v != f)
          tri[k++] = u[v];
      faces.push_back(tri);
    }
  }
  std::sort(faces.begin(), faces.end());
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i;
    while (j < faces.size() && faces[j] == faces[i])
      ++j;
    const std::size_t m = j - i;
    if (m == 1)
      ++s.boundary;
    else if (m == 2)
      ++s.internal;
    else
      ++s.overShared;
    i = j;
  }
  return s;
}

inline vtkIdTypeArray* sourceCells(vtkUnstructuredGrid* ug)
{
  return vtkIdTypeArray::SafeDownCast(ug->GetCellData()->GetArray(tvTetrahedralize::SourceCellArrayName()));
}

inline int fieldInt(vtkDataSet* ds, const char* name)
{
  auto* a = vtkDataArray::SafeDownCast(ds->GetFieldData()->GetAbstractArray(name));
  return a ? static_cast<int>(a->GetComponent(0, 0)) : -999;
}

inline std::string method(vtkDataSet* ds)
{
  auto* a = vtkStringArray::SafeDownCast(ds->GetFieldData()->GetAbstractArray(tvTetrahedralize::MethodArrayName()));
  return a && a->GetNumberOfValues() ? a->GetValue(0) : std::string();
}

/// hex [0,1]^3 (0..7), pyramid on its top (apex 8), wedge on its x=1 face
/// (9, 10), a tet on the wedge's y=0 triangle (11), a tet on a pyramid
/// triangle (12); plus a triangle and a vertex (dropped).
inline vtkSmartPointer<vtkUnstructuredGrid> mixedGrid(bool withLowerDim)
{
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  const double p[13][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 },
    { 0, 1, 1 }, { 0.5, 0.5, 1.5 }, { 2, 0, 0.5 }, { 2, 1, 0.5 }, { 1.3, -0.7, 0.5 }, { 0.5, -0.5, 1.3 } };
  for (const auto& x : p)
    pts->InsertNextPoint(x);
  ug->SetPoints(pts);
  ug->Allocate(8);
  const vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  const vtkIdType pyr[5] = { 4, 5, 6, 7, 8 };
  // wedge: triangle (1,5,9) at y=0 and (2,6,10) at y=1
  const vtkIdType wedge[6] = { 1, 5, 9, 2, 6, 10 };
  const vtkIdType tet1[4] = { 1, 9, 5, 11 };
  const vtkIdType tet2[4] = { 4, 8, 5, 12 };
  ug->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  if (withLowerDim)
  {
    const vtkIdType tri[3] = { 0, 1, 11 };
    ug->InsertNextCell(VTK_TRIANGLE, 3, tri);
  }
  ug->InsertNextCell(VTK_PYRAMID, 5, pyr);
  ug->InsertNextCell(VTK_WEDGE, 6, wedge);
  ug->InsertNextCell(VTK_TETRA, 4, tet1);
  if (withLowerDim)
  {
    const vtkIdType v[1] = { 12 };
    ug->InsertNextCell(VTK_VERTEX, 1, v);
  }
  ug->InsertNextCell(VTK_TETRA, 4, tet2);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (vtkIdType i = 0; i < ug->GetNumberOfPoints(); ++i)
    f->InsertNextValue(3.0 * i + 0.5);
  ug->GetPointData()->SetScalars(f);
  vtkNew<vtkIntArray> c;
  c->SetName("cellIndex");
  for (vtkIdType i = 0; i < ug->GetNumberOfCells(); ++i)
    c->InsertNextValue(static_cast<int>(100 + i));
  ug->GetCellData()->AddArray(c);
  return ug;
}
} // namespace tetra
} // namespace tvtest
