// tvTetraRefine (thesis 5.3, 5.3.1): the output is a valid conforming tet
// mesh (exact orientation of every tet > 0 in physical space, every face
// shared by at most two tets, boundary faces on the grid's boundary), every
// input point located in it with VTK's own cell locator and interpolated
// there is within the error bound (and, curvilinear, its warped image within
// the warping bound), the point data are carried, and bad input gives one
// clear error.
#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvTetraRefine.h"

#include "tetviz/mesh/Geometry.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkTetra.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace
{
using tetviz::Vec3;

Vec3 pt(vtkPoints* p, vtkIdType i)
{
  double x[3];
  p->GetPoint(i, x);
  return { x[0], x[1], x[2] };
}

double field(vtkDataSet* out, const char* name)
{
  vtkDataArray* a = out->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetTuple1(0) : -1.0;
}

/// Positive exact orientation of every tet, no face of more than two tets;
/// returns the faces of one tet.
std::map<std::array<vtkIdType, 3>, int> checkCells(vtkUnstructuredGrid* g)
{
  std::map<std::array<vtkIdType, 3>, int> faces;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(g->GetCellType(c), VTK_TETRA);
    const vtkIdType* ids;
    vtkIdType n;
    g->GetCellPoints(c, n, ids);
    EXPECT_EQ(tetviz::orientationExact(pt(g->GetPoints(), ids[0]), pt(g->GetPoints(), ids[1]),
                pt(g->GetPoints(), ids[2]), pt(g->GetPoints(), ids[3])),
      1)
      << "cell " << c;
    for (int f = 0; f < 4; ++f)
    {
      std::array<vtkIdType, 3> k = { ids[tetviz::kTetFace[f][0]], ids[tetviz::kTetFace[f][1]],
        ids[tetviz::kTetFace[f][2]] };
      std::sort(k.begin(), k.end());
      ++faces[k];
    }
  }
  for (const auto& kv : faces)
    EXPECT_LE(kv.second, 2);
  return faces;
}

/// Max error (fraction of the range) of the input points located in the output by VTK.
double measuredError(vtkDataSet* in, vtkUnstructuredGrid* out, const char* name)
{
  vtkNew<vtkStaticCellLocator> loc;
  loc->SetDataSet(out);
  loc->BuildLocator();
  vtkDataArray* fin = in->GetPointData()->GetArray(name);
  vtkDataArray* fout = out->GetPointData()->GetArray(name);
  double range[2];
  fin->GetRange(range, 0);
  double worst = 0;
  vtkNew<vtkGenericCell> cell;
  for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
  {
    double x[3], pc[3], w[4];
    in->GetPoint(i, x);
    const vtkIdType c = loc->FindCell(x, 1e-10, cell, pc, w);
    EXPECT_GE(c, 0) << "point " << i << " outside the simplified mesh";
    if (c < 0)
      continue;
    double v = 0;
    for (int k = 0; k < 4; ++k)
      v += w[k] * fout->GetTuple1(cell->GetPointId(k));
    worst = std::max(worst, std::fabs(v - fin->GetTuple1(i)) / (range[1] - range[0]));
  }
  return worst;
}

vtkSmartPointer<vtkImageData> c60()
{
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  r->Update();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->ShallowCopy(r->GetOutput());
  return img;
}

/// A 270-degree shell, 9 x 17 x 6 points, with two point arrays.
vtkSmartPointer<vtkStructuredGrid> shell()
{
  auto g = vtkSmartPointer<vtkStructuredGrid>::New();
  const int ni = 9, nj = 17, nk = 6;
  g->SetDimensions(ni, nj, nk);
  vtkNew<vtkPoints> p;
  vtkNew<vtkDoubleArray> f, id;
  f->SetName("f");
  id->SetName("index");
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const double r = 1.0 + 0.6 * i / (ni - 1.0), t = 4.7 * j / (nj - 1.0);
        const double x = r * std::cos(t), y = r * std::sin(t), z = 0.25 * k;
        p->InsertNextPoint(x, y, z);
        f->InsertNextValue(std::sin(2 * x) * std::cos(1.5 * y) + 0.5 * z);
        id->InsertNextValue(p->GetNumberOfPoints() - 1);
      }
  g->SetPoints(p);
  g->GetPointData()->SetScalars(f);
  g->GetPointData()->AddArray(id);
  return g;
}
} // namespace

TEST(TetraRefine, C60WithinTheError)
{
  auto img = c60();
  vtkNew<tvTetraRefine> r;
  r->SetInputData(img);
  r->SetMaximumError(2.0);
  int progress = 0;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&progress);
  cb->SetCallback([](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
  r->AddObserver(vtkCommand::ProgressEvent, cb);
  r->Update();
  vtkUnstructuredGrid* out = r->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 0);
  EXPECT_LT(out->GetNumberOfPoints(), img->GetNumberOfPoints());
  EXPECT_GT(progress, 1);
  checkCells(out);
  const double e = measuredError(img, out, "density");
  EXPECT_LE(e, 0.02 * (1 + 1e-9));
  EXPECT_NEAR(e, field(out, "tvMaxError"), 1e-6);
  EXPECT_NEAR(field(out, "tvMaxErrorPercent"), 100 * field(out, "tvMaxError"), 1e-12);
  EXPECT_EQ(field(out, "tvMaxWarping"), 0.0);
  EXPECT_EQ(field(out, "tvNumberOfVertices"), out->GetNumberOfPoints());
  EXPECT_EQ(field(out, "tvNumberOfTetrahedra"), out->GetNumberOfCells());
  // the carried point data are the input's at tvInputPointId
  vtkDataArray* src = out->GetPointData()->GetArray("tvInputPointId");
  ASSERT_NE(src, nullptr);
  vtkDataArray* d = out->GetPointData()->GetArray("density");
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const vtkIdType s = static_cast<vtkIdType>(src->GetTuple1(i));
    double x[3], y[3];
    img->GetPoint(s, x);
    out->GetPoint(i, y);
    ASSERT_EQ(d->GetTuple1(i), img->GetPointData()->GetArray("density")->GetTuple1(s));
    ASSERT_TRUE(x[0] == y[0] && x[1] == y[1] && x[2] == y[2]);
  }
  std::printf("[          ] c60 at 2%%: %lld vertices, %lld tets, error %.4f%%, %.2f s\n",
    static_cast<long long>(out->GetNumberOfPoints()), static_cast<long long>(out->GetNumberOfCells()), 100 * e,
    r->GetSeconds());
}

TEST(TetraRefine, CurvilinearWithinBothBoundsAlsoInBlocks)
{
  auto g = shell();
  for (int blocks : { 1, 2 })
  {
    vtkNew<tvTetraRefine> r;
    r->SetInputData(g);
    r->SetMaximumError(1.0);
    r->SetMaximumWarping(1.0);
    r->SetBlocks(blocks, blocks, 1);
    r->SetNumberOfThreads(2);
    r->Update();
    vtkUnstructuredGrid* out = r->GetOutput();
    ASSERT_GT(out->GetNumberOfCells(), 0);
    const auto faces = checkCells(out);
    // boundary faces lie on the grid's boundary (in (i,j,k), through "index")
    vtkDataArray* idx = out->GetPointData()->GetArray("index");
    ASSERT_NE(idx, nullptr);
    for (const auto& kv : faces)
    {
      if (kv.second != 1)
        continue;
      bool on = false;
      int ijk[3][3];
      for (int v = 0; v < 3; ++v)
      {
        const int id = static_cast<int>(idx->GetTuple1(kv.first[v]));
        ijk[v][0] = id % 9;
        ijk[v][1] = (id / 9) % 17;
        ijk[v][2] = id / (9 * 17);
      }
      const int top[3] = { 8, 16, 5 };
      for (int a = 0; a < 3; ++a)
        on = on || (ijk[0][a] == ijk[1][a] && ijk[1][a] == ijk[2][a] && (ijk[0][a] == 0 || ijk[0][a] == top[a]));
      EXPECT_TRUE(on) << "a boundary face inside the domain (blocks " << blocks << ")";
    }
    EXPECT_LE(field(out, "tvMaxError"), 0.01);
    EXPECT_LE(field(out, "tvMaxWarping"), 0.01);
    EXPECT_GT(field(out, "tvMaxWarping"), 0.0);
    EXPECT_LT(out->GetNumberOfPoints(), g->GetNumberOfPoints());
  }
}

TEST(TetraRefine, ScatteredPoints)
{
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> p;
  vtkNew<vtkFloatArray> f;
  f->SetName("f");
  unsigned s = 7;
  auto u = [&s]() { return (s = s * 1103515245u + 12345u) / 4294967296.0; };
  for (int i = 0; i < 400; ++i)
  {
    const double x = u(), y = u(), z = u();
    p->InsertNextPoint(x, y, z);
    f->InsertNextValue(static_cast<float>(std::sin(4 * x) + y * z));
  }
  pd->SetPoints(p);
  pd->GetPointData()->SetScalars(f);
  vtkNew<tvTetraRefine> r;
  r->SetInputData(pd);
  r->SetMaximumError(3.0);
  r->Update();
  vtkUnstructuredGrid* out = r->GetOutput();
  ASSERT_GT(out->GetNumberOfCells(), 0);
  checkCells(out);
  EXPECT_LE(measuredError(pd, out, "f"), 0.03 * (1 + 1e-9));
}

TEST(TetraRefine, BadInputIsOneClearError)
{
  auto img = c60();
  {
    vtkNew<vtkImageData> bare;
    bare->SetDimensions(4, 4, 4);
    vtkNew<tvTetraRefine> r;
    vtkNew<tvtest::Messages> m;
    m->observe(r);
    r->SetInputData(bare);
    r->Update();
    EXPECT_TRUE(m->hasError("no point scalars")) << m->all();
    EXPECT_EQ(r->GetOutput()->GetNumberOfCells(), 0);
  }
  {
    auto nan = vtkSmartPointer<vtkImageData>::New();
    nan->DeepCopy(img);
    nan->GetPointData()->GetScalars()->SetTuple1(100, std::nan(""));
    vtkNew<tvTetraRefine> r;
    vtkNew<tvtest::Messages> m;
    m->observe(r);
    r->SetInputData(nan);
    r->Update();
    EXPECT_TRUE(m->hasError("NaN")) << m->all();
  }
  {
    vtkNew<tvTetraRefine> r;
    vtkNew<tvtest::Messages> m;
    m->observe(r);
    r->SetInputData(img);
    r->SetMaximumError(-1);
    r->Update();
    EXPECT_TRUE(m->hasError(">= 0")) << m->all();
    m->Errors.clear();
    r->SetMaximumError(1.0);
    r->SetMaximumWarping(HUGE_VAL); // not a percentage: one error, as tvTetraDecimate says
    r->Update();
    EXPECT_TRUE(m->hasError("finite percentages")) << m->all();
    EXPECT_EQ(r->GetOutput()->GetNumberOfCells(), 0);
  }
  {
    // scalars with fewer values than points (a damaged array): one error naming it
    auto shortScalars = vtkSmartPointer<vtkImageData>::New();
    shortScalars->DeepCopy(img);
    shortScalars->GetPointData()->GetScalars()->SetNumberOfTuples(img->GetNumberOfPoints() - 5);
    vtkNew<tvTetraRefine> r;
    vtkNew<tvtest::Messages> m;
    m->observe(r);
    r->SetInputData(shortScalars);
    r->Update();
    EXPECT_TRUE(m->hasError("values for")) << m->all();
    EXPECT_EQ(r->GetOutput()->GetNumberOfCells(), 0);
  }
}
