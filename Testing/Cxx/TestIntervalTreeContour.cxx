// Issue 3 end to end: tvIntervalTree and tvIntervalTreeContour against brute
// force, against VTK's vtkContour3DLinearGrid on the same tetrahedral meshes,
// and against validity checks (no degenerate or duplicated triangles,
// watertight away from the domain boundary, consistent orientation).
// This file: the tree against brute force, the surface against VTK's.
// TestIntervalTreeContourCases.cxx: degenerate cases, the filter's contract.
// TestIntervalTreeContourExact.cxx: exact areas, several values at once.
#include "tvTestContour.h"

#include "tvIntervalTree.h"

#include <vtkContour3DLinearGrid.h>
#include <vtkContourGrid.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkMath.h>
#include <vtkStaticPointLocator.h>

#include <random>

using namespace tvtest::contour;

namespace
{
vtkSmartPointer<vtkPolyData> vtkContour(vtkUnstructuredGrid* g, double v, vtkScalarTree* tree = nullptr)
{
  vtkNew<vtkContour3DLinearGrid> c;
  c->SetInputData(g);
  c->SetValue(0, v);
  if (tree)
  {
    c->UseScalarTreeOn();
    c->SetScalarTree(tree);
  }
  c->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(c->GetOutput());
  return out;
}

std::vector<Mesh> comparisonMeshes(bool needRealData, bool& skipped)
{
  std::vector<Mesh> meshes;
  meshes.push_back({ "c60 (analytic)", c60Tets() });
  skipped = false;
  const std::string bf = tvtest::realData("bluntfinxyz.bin");
  const std::string post = tvtest::realData("postxyz.bin");
  const std::string bucky = tvtest::realData("Bucky.raw");
  if (bf.empty() || post.empty() || bucky.empty())
  {
    skipped = needRealData;
    return meshes;
  }
  meshes.push_back({ "Blunt Fin 5-tet", tvtest::tetMesh(bf, 5) });
  meshes.push_back({ "Blunt Fin 6-tet", tvtest::tetMesh(bf, 6) });
  meshes.push_back({ "Post 6-tet", tvtest::tetMesh(post, 6, 153) });
  meshes.push_back({ "BuckyBall 6-tet", tvtest::tetMesh(bucky, 6) });
  return meshes;
}

} // namespace

// ------------------------------------------------------------------ tree

TEST(IntervalTreeContour, TreeQueryEqualsBruteForceOnEveryDataset)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  std::string p = TV_REQUIRE_DATA("postxyz.bin");
  std::string b = TV_REQUIRE_DATA("Bucky.raw");
  bool skipped = false;
  for (auto& m : comparisonMeshes(true, skipped))
  {
    vtkUnstructuredGrid* g = m.grid;
    ASSERT_GT(g->GetNumberOfCells(), 0) << m.name;
    vtkNew<tvIntervalTree> tree;
    tree->SetDataSet(g);
    tree->BuildTree();
    vtkDataArray* s = g->GetPointData()->GetScalars();
    const vtkIdType nc = g->GetNumberOfCells();
    std::vector<double> lo(nc), hi(nc);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < nc; ++c)
    {
      g->GetCellPoints(c, ids);
      lo[c] = hi[c] = s->GetComponent(ids->GetId(0), 0);
      for (int k = 1; k < 4; ++k)
      {
        lo[c] = std::min(lo[c], s->GetComponent(ids->GetId(k), 0));
        hi[c] = std::max(hi[c], s->GetComponent(ids->GetId(k), 0));
      }
    }
    double range[2];
    s->GetRange(range, 0);
    std::vector<double> qs = { range[0], range[1] };
    std::mt19937 rng(42);
    std::uniform_int_distribution<vtkIdType> pick(0, g->GetNumberOfPoints() - 1);
    for (int i = 0; i < 8; ++i)
      qs.push_back(s->GetComponent(pick(rng), 0)); // exactly a data value
    for (double q : isovalues(g, 8))
      qs.push_back(q);
    for (double q : qs)
    {
      std::vector<vtkIdType> expected;
      for (vtkIdType c = 0; c < nc; ++c)
        if (lo[c] <= q && q <= hi[c])
          expected.push_back(c);
      tree->GetActiveCells(q, ids);
      std::vector<vtkIdType> got(ids->GetPointer(0), ids->GetPointer(0) + ids->GetNumberOfIds());
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << m.name << " q=" << q;
      // the batch API hands out the same cells
      vtkIdType total = 0;
      const vtkIdType nb = tree->GetNumberOfCellBatches(q);
      for (vtkIdType b = 0; b < nb; ++b)
      {
        vtkIdType n = 0;
        tree->GetCellBatch(b, n);
        EXPECT_LE(n, tree->GetBatchSize());
        total += n;
      }
      EXPECT_EQ(total, static_cast<vtkIdType>(expected.size()));
    }
    EXPECT_EQ(tree->GetNumberOfBuilds(), 1) << "the tree is built once per mesh and field";
    EXPECT_EQ(tree->GetNumberOfIntervals(), nc);
  }
}

// ------------------------------------------------------------------ vs VTK

TEST(IntervalTreeContour, SurfaceEqualsVtkContour3DLinearGrid)
{
  bool skipped = false;
  auto meshes = comparisonMeshes(true, skipped);
  for (auto& m : meshes)
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = withDoublePoints(m.grid);
    makeDoubleScalars(g);
    double bounds[6];
    g->GetBounds(bounds);
    const double diag = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) + (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    for (double q : isovalues(g, 10))
    {
      vtkSmartPointer<vtkPolyData> ours = tvContour(g, { q });
      vtkSmartPointer<vtkPolyData> theirs = vtkContour(g, q);
      const SurfaceFigures a = figures(ours), b = figures(theirs);
      EXPECT_EQ(a.zeroArea, 0) << m.name << " q=" << q;
      EXPECT_EQ(a.triangles, b.triangles) << m.name << " q=" << q << " (VTK degenerate: " << b.degenerate << ")";
      // VTK 9.1 interpolates with a float parameter t (vtkContour3DLinearGrid's
      // fast path and its EdgeTuple<.., float> merged path), so its vertices
      // carry ~6e-8 relative error along the edge: that, not our surface,
      // bounds how close the areas can be. 1e-9 relative holds against an
      // exact double evaluation (see AreaMatchesExactEvaluation).
      EXPECT_NEAR(a.area / b.area, 1.0, 2e-8)
        << m.name << " q=" << q;
      vtkNew<vtkStaticPointLocator> loc;
      loc->SetDataSet(theirs);
      loc->BuildLocator();
      double worst = 0.0;
      for (vtkIdType i = 0; i < ours->GetNumberOfPoints(); ++i)
      {
        double x[3], y[3];
        ours->GetPoint(i, x);
        theirs->GetPoint(loc->FindClosestPoint(x), y);
        worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(x, y)));
      }
      EXPECT_LE(worst, 1e-6 * diag) << m.name << " q=" << q;
    }
  }
  if (skipped)
  {
    // c60 ran; the real meshes are required like in every other real-data
    // test (skipped with a message, failed under CI=true).
    std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
    std::string p = TV_REQUIRE_DATA("postxyz.bin");
    std::string b = TV_REQUIRE_DATA("Bucky.raw");
  }
}

TEST(IntervalTreeContour, PlugsIntoVtkContour3DLinearGridAndContourGrid)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = withDoublePoints(c60Tets());
  makeDoubleScalars(g);
  for (double q : isovalues(g, 5))
  {
    vtkNew<tvIntervalTree> tree;
    const SurfaceFigures scan = figures(vtkContour(g, q));
    const SurfaceFigures withTree = figures(vtkContour(g, q, tree));
    EXPECT_EQ(scan.triangles + scan.degenerate, withTree.triangles + withTree.degenerate) << q;
    EXPECT_NEAR(scan.area, withTree.area, 1e-9 * scan.area);

    // serial traversal through vtkContourGrid
    vtkNew<vtkContourGrid> cg;
    cg->SetInputData(g);
    cg->SetValue(0, q);
    cg->Update();
    const SurfaceFigures plain = figures(cg->GetOutput());
    vtkNew<tvIntervalTree> tree2;
    vtkNew<vtkContourGrid> cgt;
    cgt->SetInputData(g);
    cgt->SetValue(0, q);
    cgt->UseScalarTreeOn();
    cgt->SetScalarTree(tree2);
    cgt->Update();
    const SurfaceFigures traversed = figures(cgt->GetOutput());
    EXPECT_EQ(plain.triangles, traversed.triangles) << q;
    EXPECT_NEAR(plain.area, traversed.area, 1e-9 * plain.area);
  }
}
