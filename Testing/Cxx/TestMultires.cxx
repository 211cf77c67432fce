// tvMultiresBuild / tvMultiresExtract (thesis 6.2): on a synthetic 9^3 image
// (refinement) and its tetrahedralization (decimation), the model written to
// .vtu and read back extracts, at every tried accuracy, exactly the mesh the
// plain refinement (tvTetraRefine) gives at that accuracy (compared tet by
// tet through the corners' coordinates), and the decimation levels are within
// their accuracy measured at every datum (tetviz::measureAccuracy); the
// extracted mesh uses only its own points and carries the point data; the
// search structure is built once across SetError calls and again when the
// model changes; the tet budget stays within N; bad input gives one clear
// error each. The model's file size is printed next to the full mesh's.
#include "tvTestData.h"
#include "tvTestMeshes.h"
#include "tvTestMultires.h"
#include "tvTestMessages.h"

#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvTetraRefine.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include "tetviz/simplify/Accuracy.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace
{
/// The shared test image with its second point array "g" (carried to the levels).
vtkSmartPointer<vtkImageData> image(int n)
{
  return tvtestmr::image(n, 0.0, true);
}

using Tet = std::array<std::array<double, 3>, 4>;

std::vector<Tet> tetsOf(vtkUnstructuredGrid* g)
{
  std::vector<Tet> out;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    g->GetCellPoints(c, n, ids);
    Tet t;
    for (int k = 0; k < 4; ++k)
      g->GetPoint(ids[k], t[k].data());
    std::sort(t.begin(), t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

long fileSize(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0 ? static_cast<long>(s.st_size) : -1;
}

/// Extracts at every error and compares with the plain simplification.
template <class Plain>
void expectLevelsEqualPlainRuns(vtkUnstructuredGrid* model, vtkDataSet* input, const std::vector<double>& errors)
{
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  for (double e : errors)
  {
    ex->SetError(e);
    ex->Update();
    vtkUnstructuredGrid* level = ex->GetOutput();
    vtkNew<Plain> plain;
    plain->SetInputData(input);
    plain->SetMaximumError(e);
    plain->SetMaximumWarping(e);
    plain->Update();
    EXPECT_GT(level->GetNumberOfCells(), 0);
    EXPECT_EQ(tetsOf(level), tetsOf(plain->GetOutput())) << "error " << e << "%";
    // the used points only, with the point data
    std::vector<char> used(static_cast<size_t>(level->GetNumberOfPoints()), 0);
    for (vtkIdType c = 0; c < level->GetNumberOfCells(); ++c)
    {
      vtkIdType n;
      const vtkIdType* ids;
      level->GetCellPoints(c, n, ids);
      for (int k = 0; k < 4; ++k)
        used[ids[k]] = 1;
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), level->GetNumberOfPoints());
    EXPECT_EQ(ex->GetNumberOfOutputVertices(), level->GetNumberOfPoints());
    vtkDataArray* g = level->GetPointData()->GetArray("g");
    ASSERT_NE(g, nullptr);
    for (vtkIdType p = 0; p < level->GetNumberOfPoints(); ++p)
      EXPECT_NEAR(g->GetTuple1(p), level->GetPoint(p)[0] + 2 * level->GetPoint(p)[1], 1e-12);
    EXPECT_NE(level->GetPointData()->GetScalars(), nullptr);
  }
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 1);
}
} // namespace

TEST(Multires, RefinementModelLevelsAreTheRefinementRunToTheirAccuracy)
{
  auto img = image(9);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(img);
  build->SetMethodToRefine();
  build->Update();
  vtkUnstructuredGrid* m = build->GetOutput();
  ASSERT_GT(build->GetNumberOfSteps(), 50);
  EXPECT_EQ(m->GetNumberOfPoints(), img->GetNumberOfPoints());
  EXPECT_EQ(m->GetNumberOfCells(), build->GetNumberOfModelTetrahedra());
  ASSERT_NE(m->GetCellData()->GetArray("tvBorn"), nullptr);
  ASSERT_NE(m->GetFieldData()->GetAbstractArray("tvMultiresMethod"), nullptr);
  EXPECT_EQ(m->GetFieldData()->GetArray("tvFinestError")->GetTuple1(0), 0.0);
  const std::string file = tvtest::outputDir() + "/multires_refine_model.vtu";
  auto model = tvtestmr::throughFile(m, "multires_refine_model.vtu");
  auto full = tvtest::tetrahedralize(img, 6);
  const std::string fullFile = tvtest::outputDir() + "/multires_refine_full.vtu";
  tvtestmr::throughFile(full, "multires_refine_full.vtu");
  std::printf("refinement model of a 9^3 image: %lld tets ever, %ld bytes (.vtu); full mesh %lld tets, %ld bytes\n",
    static_cast<long long>(m->GetNumberOfCells()), fileSize(file), static_cast<long long>(full->GetNumberOfCells()),
    fileSize(fullFile));
  expectLevelsEqualPlainRuns<tvTetraRefine>(model, img, { 0.0, 0.5, 1.0, 2.0, 3.5, 5.0, 10.0, 30.0 });
}

TEST(Multires, DecimationModelLevelsAreWithinTheirAccuracy)
{
  auto img = image(7);
  auto mesh = tvtest::tetrahedralize(img, 6);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(mesh);
  build->SetMethodToDecimate();
  build->SetLimitError(10.0);
  build->Update();
  vtkUnstructuredGrid* m = build->GetOutput();
  ASSERT_GT(build->GetNumberOfSteps(), 50);
  const std::string file = tvtest::outputDir() + "/multires_decimate_model.vtu";
  auto model = tvtestmr::throughFile(m, "multires_decimate_model.vtu");
  const std::string fullFile = tvtest::outputDir() + "/multires_decimate_full.vtu";
  tvtestmr::throughFile(mesh, "multires_decimate_full.vtu");
  std::printf("decimation model of a 7^3 grid (to 10%%): %lld tets ever, %ld bytes (.vtu); full mesh %lld tets, %ld "
              "bytes\n",
    static_cast<long long>(m->GetNumberOfCells()), fileSize(file), static_cast<long long>(mesh->GetNumberOfCells()),
    fileSize(fullFile));
  // The levels are within their accuracy, measured at every datum by the
  // kernel (tvModelPoint: the input point of each output point).
  const tvtestmr::Data data = tvtestmr::dataOf(mesh);
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  vtkIdType previous = -1;
  for (double e : { 0.0, 0.5, 1.0, 2.0, 4.0, 7.0, 10.0 })
  {
    ex->SetError(e);
    ex->Update();
    vtkUnstructuredGrid* level = ex->GetOutput();
    ASSERT_NE(level->GetPointData()->GetArray("tvModelPoint"), nullptr);
    const tetviz::AccuracyReport a = tetviz::measureAccuracy(
      tetviz::PointsView(data.xyz.data(), mesh->GetNumberOfPoints()),
      tetviz::ScalarView(data.f.data(), mesh->GetNumberOfPoints()), tvtestmr::modelTets(level));
    EXPECT_LE(a.maxError, e / 100.0 + 1e-12) << e;
    EXPECT_LE(a.maxWarping, e / 100.0 + 1e-12) << e;
    if (previous >= 0)
      EXPECT_LE(level->GetNumberOfCells(), previous) << e;
    previous = level->GetNumberOfCells();
  }
  EXPECT_LT(previous, mesh->GetNumberOfCells() / 3);
}

TEST(Multires, SearchStructureIsKeptBudgetIsMetAndBadInputIsAnError)
{
  auto img = image(7);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(img);
  build->Update();
  auto model = vtkSmartPointer<vtkUnstructuredGrid>::New();
  model->DeepCopy(build->GetOutput());
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  vtkIdType previous = -1;
  for (double e : { 20.0, 10.0, 5.0, 2.0, 1.0, 0.0 })
  {
    ex->SetError(e);
    ex->Update();
    EXPECT_GE(ex->GetNumberOfOutputTetrahedra(), previous) << e; // finer: at least as many tets here
    previous = ex->GetNumberOfOutputTetrahedra();
  }
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 1);
  ex->SetError(3.0);
  ex->Update();
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 1);
  // A change of the intervals or of the model rebuilds it.
  model->GetCellData()->GetArray("tvBorn")->Modified();
  ex->Update();
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 2);
  model->Modified();
  ex->SetError(1.0);
  ex->Update();
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 3);

  // Budget: the finest level within N, and no finer level is within N.
  const vtkIdType full = previous;
  for (vtkIdType n : { vtkIdType(10), full / 3, full / 2, full })
  {
    ex->SetError(0.0);
    ex->SetMaximumNumberOfTets(n);
    ex->Update();
    EXPECT_LE(ex->GetNumberOfOutputTetrahedra(), n);
    const double mu = ex->GetLevelError();
    if (mu > 0)
    {
      vtkNew<tvMultiresExtract> finer;
      finer->SetInputData(model);
      finer->SetError(100.0 * std::nextafter(mu, 0.0));
      finer->Update();
      EXPECT_GT(finer->GetNumberOfOutputTetrahedra(), n) << n;
    }
  }
  ex->SetMaximumNumberOfTets(0);

  tvtest::Messages* log = tvtest::Messages::New();
  ex->SetError(101.0);
  log->observe(ex);
  ex->Update();
  EXPECT_TRUE(log->hasError("out of range")) << log->all();
  log->Errors.clear();
  ex->SetError(-1.0);
  ex->Modified();
  ex->Update();
  EXPECT_TRUE(log->hasError("out of range")) << log->all();
  log->Errors.clear();
  ex->SetError(1.0);
  ex->SetInputData(tvtest::tetrahedralize(img, 6));
  ex->Update();
  EXPECT_TRUE(log->hasError("not a multiresolution model")) << log->all();
  log->Errors.clear();
  vtkNew<tvMultiresBuild> bad;
  log->observe(bad);
  bad->SetInputData(img);
  bad->SetMethodToDecimate();
  bad->Update();
  EXPECT_TRUE(log->hasError("decimation needs a tetrahedral")) << log->all();
  log->Delete();
}
