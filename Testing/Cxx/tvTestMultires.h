// Shared helpers of the multires VTK tests (TestMultires*.cxx): the
// synthetic image, models built by refinement or decimation, a model through
// a .vtu file, the output's tets over input point ids, the conformity check,
// the data as arrays, the filter's own errors.
#pragma once

#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvMultiresBuild.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "tetviz/Core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace tvtestmr
{
/// The synthetic n^3 image of the multires tests on [0,1]^3: scalars "f" =
/// sin(3x) cos(2y) + z^2/2 + 0.3xy, plus `noise` times a deterministic
/// pseudo-random value in [0,1) per point (no collapse of zero error then);
/// with `second`, a second point array "g" = x + 2y.
inline vtkSmartPointer<vtkImageData> image(int n, double noise = 0.0, bool second = false)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, n);
  img->SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1));
  vtkNew<vtkDoubleArray> f, g;
  f->SetName("f");
  g->SetName("g");
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i)
  {
    double p[3];
    img->GetPoint(i, p);
    double v = std::sin(3.0 * p[0]) * std::cos(2.0 * p[1]) + 0.5 * p[2] * p[2] + 0.3 * p[0] * p[1];
    if (noise != 0.0)
    {
      const double r = std::sin(12.9898 * i + 78.233) * 43758.5453;
      v += noise * (r - std::floor(r));
    }
    f->InsertNextValue(v);
    g->InsertNextValue(p[0] + 2 * p[1]);
  }
  img->GetPointData()->SetScalars(f);
  if (second)
    img->GetPointData()->AddArray(g);
  return img;
}

inline vtkSmartPointer<vtkUnstructuredGrid> throughFile(vtkUnstructuredGrid* g, const std::string& name)
{
  const std::string file = tvtest::outputDir() + "/" + name;
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(g);
  w->SetFileName(file.c_str());
  EXPECT_EQ(w->Write(), 1);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(r->GetOutput());
  return out;
}

/// The output of `build` (updated here), through outputDir()/file when a file
/// name is given.
inline vtkSmartPointer<vtkUnstructuredGrid> builtModel(tvMultiresBuild* build, const std::string& file)
{
  build->Update();
  if (!file.empty())
    return throughFile(build->GetOutput(), file);
  auto model = vtkSmartPointer<vtkUnstructuredGrid>::New();
  model->ShallowCopy(build->GetOutput());
  return model;
}

/// The model of a refinement history of `input` (tvMultiresBuild's default
/// method and limit); through outputDir()/file when a file name is given.
inline vtkSmartPointer<vtkUnstructuredGrid> refinementModel(vtkDataSet* input, const std::string& file = "")
{
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(input);
  return builtModel(build, file);
}

/// The model of a decimation history of the tet mesh `mesh` down to `limit` %.
inline vtkSmartPointer<vtkUnstructuredGrid> decimationModel(
  vtkDataSet* mesh, double limit, const std::string& file = "")
{
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(mesh);
  build->SetMethodToDecimate();
  build->SetLimitError(limit);
  return builtModel(build, file);
}

using Tets = std::vector<std::array<tetviz::Id, 4>>;

/// The output's tets over input point ids (tvInputPoint for a model read
/// from a stream, else the model point = the input point).
inline Tets modelTets(vtkUnstructuredGrid* level)
{
  vtkDataArray* ids = level->GetPointData()->GetArray("tvInputPoint");
  if (!ids)
    ids = level->GetPointData()->GetArray("tvModelPoint");
  EXPECT_NE(ids, nullptr);
  Tets tets;
  if (!ids)
    return tets;
  for (vtkIdType c = 0; c < level->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* p;
    level->GetCellPoints(c, n, p);
    EXPECT_EQ(n, 4);
    std::array<tetviz::Id, 4> t;
    for (int k = 0; k < 4; ++k)
      t[k] = static_cast<tetviz::Id>(ids->GetTuple1(p[k]));
    tets.push_back(t);
  }
  return tets;
}

/// Conforming: positive tets; each face in one or two tets; the boundary
/// faces closed (each of their edges in exactly two); volume (when > 0).
inline void expectConforming(const Tets& tets, const std::vector<double>& xyz, double volume)
{
  std::map<std::array<tetviz::Id, 3>, int> faces;
  double total = 0;
  for (const auto& t : tets)
  {
    const double* a = &xyz[3 * t[0]];
    double e[3][3];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        e[k][j] = xyz[3 * t[k + 1] + j] - a[j];
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    EXPECT_GT(det, 0.0);
    total += det / 6.0;
    static const int F[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    for (const auto& f : F)
    {
      std::array<tetviz::Id, 3> key{ t[f[0]], t[f[1]], t[f[2]] };
      std::sort(key.begin(), key.end());
      ++faces[key];
    }
  }
  std::map<std::pair<tetviz::Id, tetviz::Id>, int> edges;
  for (const auto& f : faces)
  {
    EXPECT_LE(f.second, 2) << "face in more than two tets";
    if (f.second == 1)
      for (int k = 0; k < 3; ++k)
      {
        const tetviz::Id a = f.first[k], b = f.first[(k + 1) % 3];
        ++edges[{ std::min(a, b), std::max(a, b) }];
      }
  }
  EXPECT_FALSE(edges.empty());
  for (const auto& e : edges)
    EXPECT_EQ(e.second, 2) << "boundary edge " << e.first.first << "-" << e.first.second;
  if (volume > 0)
    EXPECT_NEAR(total, volume, 1e-9);
}

struct Data
{
  std::vector<double> xyz, f;
};

inline Data dataOf(vtkDataSet* d)
{
  Data out;
  out.xyz.resize(3 * d->GetNumberOfPoints());
  out.f.resize(d->GetNumberOfPoints());
  for (vtkIdType i = 0; i < d->GetNumberOfPoints(); ++i)
  {
    d->GetPoint(i, out.xyz.data() + 3 * i);
    out.f[i] = d->GetPointData()->GetScalars()->GetTuple1(i);
  }
  return out;
}

/// The filter's own errors (not the executive's "returned failure").
inline int ownErrors(const tvtest::Messages& log)
{
  return static_cast<int>(std::count_if(log.Errors.begin(), log.Errors.end(),
    [](const std::string& e) { return e.find("returned failure") == std::string::npos; }));
}
} // namespace tvtestmr
