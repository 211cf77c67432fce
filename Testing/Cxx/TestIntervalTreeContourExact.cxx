// tvIntervalTreeContour against exact references: the area of the surface
// against the exact cross-sections of the tets, and several contour values
// in one run against one run per value.
#include "tvTestContour.h"

#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkMath.h>

using namespace tvtest::contour;

namespace
{
/// Exact-in-double area of the level set f = q inside one tet (q off the
/// vertex values): the convex cross-section through the cut edges.
double crossSectionArea(const double x[4][3], const double f[4], double q)
{
  static const int E[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  std::vector<std::array<double, 3>> pts;
  for (const auto& e : E)
  {
    const double a = f[e[0]] - q, b = f[e[1]] - q;
    if ((a < 0) != (b < 0))
    {
      const double t = a / (a - b);
      pts.push_back({ x[e[0]][0] + t * (x[e[1]][0] - x[e[0]][0]), x[e[0]][1] + t * (x[e[1]][1] - x[e[0]][1]),
        x[e[0]][2] + t * (x[e[1]][2] - x[e[0]][2]) });
    }
  }
  if (pts.size() < 3)
    return 0.0;
  std::array<double, 3> c = { 0, 0, 0 };
  for (const auto& p : pts)
    for (int k = 0; k < 3; ++k)
      c[k] += p[k] / static_cast<double>(pts.size());
  if (pts.size() == 3)
    return triArea(pts[0], pts[1], pts[2]);
  // quad: the two triangles over the diagonal that splits it into a convex pair
  // = half the norm of the cross product of the diagonals, for the right pairing
  double best = 0.0;
  const int pairings[3][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 1, 3, 2 } };
  for (const auto& o : pairings)
  {
    // cyclic order o: area = 0.5 |(p2 - p0) x (p3 - p1)|
    const auto& p0 = pts[o[0]];
    const auto& p1 = pts[o[1]];
    const auto& p2 = pts[o[2]];
    const auto& p3 = pts[o[3]];
    const double d1[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
    const double d2[3] = { p3[0] - p1[0], p3[1] - p1[1], p3[2] - p1[2] };
    double n[3];
    vtkMath::Cross(d1, d2, n);
    best = std::max(best, 0.5 * vtkMath::Norm(n)); // the convex order has the largest
  }
  return best;
}
} // namespace

TEST(IntervalTreeContour, AreaMatchesExactEvaluation)
{
  std::vector<Mesh> meshes;
  meshes.push_back({ "c60", c60Tets() });
  const std::string bf = tvtest::realData("bluntfinxyz.bin");
  if (!bf.empty())
    meshes.push_back({ "Blunt Fin 6-tet", tvtest::tetMesh(bf, 6) });
  for (auto& m : meshes)
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = withDoublePoints(m.grid);
    vtkDataArray* s = g->GetPointData()->GetScalars();
    vtkNew<vtkIdList> ids;
    for (double q : isovalues(g, 6))
    {
      double exact = 0.0;
      for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
      {
        g->GetCellPoints(c, ids);
        double x[4][3], f[4];
        for (int k = 0; k < 4; ++k)
        {
          g->GetPoint(ids->GetId(k), x[k]);
          f[k] = s->GetComponent(ids->GetId(k), 0);
        }
        exact += crossSectionArea(x, f, q);
      }
      const SurfaceFigures ours = figures(tvContour(g, { q }, false));
      EXPECT_NEAR(ours.area / exact, 1.0, 1e-9) << m.name << " q=" << q;
    }
  }
  if (bf.empty())
  {
    std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  }
}

// Several contour values in one execution: the output arrays grow value by
// value (the kernel writes straight into them), and every block must equal
// the surface of that value alone: points, normals, triangles, source cells.
TEST(IntervalTreeContour, SeveralValuesEqualSingleValueRuns)
{
  auto g = c60Tets();
  const std::vector<double> values = { 0.15, 0.4, 0.62, 0.8 };
  vtkSmartPointer<vtkPolyData> all = tvContour(g, values);
  auto* index = vtkIntArray::SafeDownCast(all->GetCellData()->GetArray("tvContourIndex"));
  auto* source = vtkIdTypeArray::SafeDownCast(all->GetCellData()->GetArray("tvSourceCell"));
  ASSERT_NE(index, nullptr);
  ASSERT_NE(source, nullptr);
  vtkIdType cell = 0, pointBase = 0;
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    vtkSmartPointer<vtkPolyData> one = tvContour(g, { values[j] });
    ASSERT_GT(one->GetNumberOfPolys(), 0);
    auto* oneSource = vtkIdTypeArray::SafeDownCast(one->GetCellData()->GetArray("tvSourceCell"));
    const vtkIdType* ids;
    const vtkIdType* oneIds;
    vtkIdType n, oneN;
    for (vtkIdType c = 0; c < one->GetNumberOfPolys(); ++c, ++cell)
    {
      ASSERT_LT(cell, all->GetNumberOfPolys());
      ASSERT_EQ(index->GetValue(cell), static_cast<int>(j));
      ASSERT_EQ(source->GetValue(cell), oneSource->GetValue(c));
      all->GetCellPoints(cell, n, ids);
      one->GetCellPoints(c, oneN, oneIds);
      ASSERT_EQ(n, 3);
      ASSERT_EQ(oneN, 3);
      for (int k = 0; k < 3; ++k)
      {
        ASSERT_EQ(ids[k], pointBase + oneIds[k]);
        ASSERT_EQ(P(all->GetPoints(), ids[k]), P(one->GetPoints(), oneIds[k]));
        double a[3], b[3];
        all->GetPointData()->GetNormals()->GetTuple(ids[k], a);
        one->GetPointData()->GetNormals()->GetTuple(oneIds[k], b);
        ASSERT_EQ(a[0], b[0]);
        ASSERT_EQ(a[1], b[1]);
        ASSERT_EQ(a[2], b[2]);
      }
    }
    pointBase += one->GetNumberOfPoints();
  }
  EXPECT_EQ(cell, all->GetNumberOfPolys());
  EXPECT_EQ(pointBase, all->GetNumberOfPoints());
  EXPECT_EQ(all->GetPolys()->GetOffsetsArray()->GetNumberOfValues(), all->GetNumberOfPolys() + 1);
}
