// Issue 18: tvIntervalTreeContour's NormalMode TRIANGLE_AVERAGE against
// VTK's own normals (vtkContour3DLinearGrid, MergePointsOn + ComputeNormalsOn)
// on the same tetrahedral meshes and isovalues, on the first-request path
// (direct scan) and on the tree path; and the filter's contract (default mode,
// PrintSelf, the mode changes the output).
//
// Each of our points is matched to VTK's by position (vtkStaticPointLocator).
// A vertex's normal is compared where its incident triangles are the same
// as VTK's (as sets of matched point ids, VTK's repeated-id triangles, which
// contribute a zero normal there, left out): then both are the normalized sum
// of the same unit triangle normals. Findings (VTK 9.1):
//  - VTK's triangles, hence its normals, point towards DECREASING field;
//    TetViz's towards increasing field (thesis; the VertexGradients normals
//    and the triangle winding agree). So ours are compared with minus VTK's.
//  - VTK interpolates with a float t (~6e-8 relative along the edge) and sums
//    float normals: on well-shaped triangles that is < 1e-6 rad, on slivers
//    (position error / triangle height) up to ~1e-3 rad. Bounds: every
//    compared vertex within kAngleAll, at least 80% within kAngleMost.
//  - VTK splits many quadrilaterals along the other diagonal (its case table,
//    its local vertex order): about half the vertices (a fifth on Post) have
//    VTK's incident triangles; at least a tenth must, or the comparison says
//    nothing.
// VTK's own normals are also checked to be the unweighted mean of its unit
// triangle normals (not area-weighted): the weighting TRIANGLE_AVERAGE copies.
#include "tvTestContour.h"

#include <vtkContour3DLinearGrid.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkMath.h>
#include <vtkStaticPointLocator.h>

#include <map>
#include <sstream>

using namespace tvtest::contour;

namespace
{
vtkSmartPointer<vtkPolyData> vtkNormalsContour(vtkUnstructuredGrid* g, double q)
{
  vtkNew<vtkContour3DLinearGrid> c;
  c->SetInputData(g);
  c->SetValue(0, q);
  c->MergePointsOn();
  c->ComputeNormalsOn();
  c->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(c->GetOutput());
  return out;
}

vtkSmartPointer<vtkPolyData> ourContour(vtkUnstructuredGrid* g, double q, int lazy, bool& direct)
{
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(g);
  c->SetValue(0, q);
  c->SetNormalModeToTriangleAverage();
  c->SetLazyBuildIsovalues(lazy);
  c->Update();
  direct = c->GetLastExtractionWasDirect();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(c->GetOutput());
  return out;
}

double angle(const double a[3], const double b[3])
{
  double x[3];
  vtkMath::Cross(a, b, x);
  return std::atan2(vtkMath::Norm(x), vtkMath::Dot(a, b));
}

constexpr double kAngleAll = 5e-3;  // rad: VTK's float t on slivers (seen: 8e-4; see the file comment)
constexpr double kAngleMost = 1e-6; // rad: on well-shaped triangles

struct Comparison
{
  vtkIdType points = 0, sameTriangles = 0;
  double worst = 0.0, vtkSelfWorst = 0.0;
  vtkIdType close = 0;
};

Comparison compare(vtkPolyData* ours, vtkPolyData* theirs, double diag, const std::string& what)
{
  Comparison r;
  r.points = ours->GetNumberOfPoints();
  vtkDataArray* on = ours->GetPointData()->GetNormals();
  vtkDataArray* tn = theirs->GetPointData()->GetNormals();
  EXPECT_TRUE(on && tn) << what;
  if (!on || !tn)
    return r;
  vtkNew<vtkStaticPointLocator> loc;
  loc->SetDataSet(theirs);
  loc->BuildLocator();
  std::vector<vtkIdType> match(static_cast<size_t>(r.points));
  for (vtkIdType i = 0; i < r.points; ++i)
  {
    double x[3], y[3];
    ours->GetPoint(i, x);
    match[i] = loc->FindClosestPoint(x);
    theirs->GetPoint(match[i], y);
    EXPECT_LE(std::sqrt(vtkMath::Distance2BetweenPoints(x, y)), 1e-6 * diag) << what << " point " << i;
  }
  // incident triangles of every point, as sorted triples of VTK point ids
  using Tri = std::array<vtkIdType, 3>;
  auto incidence = [](vtkPolyData* pd, const std::vector<vtkIdType>* map) {
    std::vector<std::vector<Tri>> inc(static_cast<size_t>(pd->GetNumberOfPoints()));
    auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* p;
      it->GetCurrentCell(n, p);
      if (n != 3)
        continue;
      Tri t = { p[0], p[1], p[2] };
      Tri m = t;
      if (map)
        for (auto& v : m)
          v = (*map)[v];
      std::sort(m.begin(), m.end());
      if (m[0] == m[1] || m[1] == m[2])
        continue; // VTK's null triangles: zero normal, no contribution
      for (vtkIdType v : t)
        inc[v].push_back(m);
    }
    for (auto& l : inc)
      std::sort(l.begin(), l.end());
    return inc;
  };
  const auto ourInc = incidence(ours, &match);
  const auto vtkInc = incidence(theirs, nullptr);
  for (vtkIdType i = 0; i < r.points; ++i)
  {
    if (ourInc[i].empty() || ourInc[i] != vtkInc[match[i]])
      continue;
    ++r.sameTriangles;
    double a[3], b[3];
    on->GetTuple(i, a);
    tn->GetTuple(match[i], b);
    EXPECT_NEAR(vtkMath::Norm(a), 1.0, 1e-6) << what << " point " << i;
    const double e = 3.141592653589793 - angle(a, b); // ours against minus VTK's
    r.worst = std::max(r.worst, e);
    r.close += e < kAngleMost;
    EXPECT_LT(e, kAngleAll) << what << " point " << i;
  }
  // VTK's normals: the unweighted mean of its own unit triangle normals
  std::vector<double> sum(static_cast<size_t>(3 * theirs->GetNumberOfPoints()), 0.0);
  {
    auto it = vtk::TakeSmartPointer(theirs->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* p;
      it->GetCurrentCell(n, p);
      double x0[3], x1[3], x2[3], u[3], v[3], c[3];
      theirs->GetPoint(p[0], x0);
      theirs->GetPoint(p[1], x1);
      theirs->GetPoint(p[2], x2);
      vtkMath::Subtract(x1, x0, u);
      vtkMath::Subtract(x2, x0, v);
      vtkMath::Cross(u, v, c);
      if (vtkMath::Normalize(c) == 0.0)
        continue;
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          sum[3 * p[k] + d] += c[d];
    }
  }
  for (vtkIdType j = 0; j < theirs->GetNumberOfPoints(); ++j)
  {
    double* m = &sum[3 * j];
    if (vtkMath::Normalize(m) == 0.0)
      continue;
    double b[3];
    tn->GetTuple(j, b);
    r.vtkSelfWorst = std::max(r.vtkSelfWorst, angle(m, b));
  }
  EXPECT_LT(r.vtkSelfWorst, 1e-5) << what << ": VTK's normals are not the mean of its unit triangle normals";
  return r;
}

} // namespace

TEST(IntervalTreeContourNormals, TriangleAverageEqualsVtkContour3DLinearGridNormals)
{
  std::vector<Mesh> meshes;
  meshes.push_back({ "c60 (analytic)", c60Tets() });
  const std::string bf = tvtest::realData("bluntfinxyz.bin");
  const std::string post = tvtest::realData("postxyz.bin");
  if (!bf.empty())
    meshes.push_back({ "Blunt Fin 6-tet", tvtest::tetMesh(bf, 6) });
  if (!post.empty())
    meshes.push_back({ "Post 6-tet", tvtest::tetMesh(post, 6, 153) });
  for (auto& m : meshes)
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = withDoublePoints(m.grid);
    makeDoubleScalars(g);
    double bounds[6];
    g->GetBounds(bounds);
    const double diag = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) + (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    for (double q : isovalues(g, 4))
    {
      vtkSmartPointer<vtkPolyData> theirs = vtkNormalsContour(g, q);
      for (int lazy : { -1, 0 })
      {
        bool direct = false;
        vtkSmartPointer<vtkPolyData> ours = ourContour(g, q, lazy, direct);
        EXPECT_EQ(direct, lazy != 0);
        std::ostringstream what;
        what << m.name << " q=" << q << (direct ? " direct" : " tree");
        const Comparison c = compare(ours, theirs, diag, what.str());
        ASSERT_GT(c.points, 0) << what.str();
        EXPECT_GT(c.sameTriangles, c.points / 10) << what.str();
        EXPECT_GE(c.close, c.sameTriangles * 8 / 10) << what.str();
        std::cout << what.str() << ": " << c.points << " points, " << c.sameTriangles
                  << " with VTK's incident triangles, " << c.close << " of them within " << kAngleMost
                  << " rad of minus VTK's normal, worst " << c.worst << " rad; VTK against the mean of its unit "
                  << "triangle normals: worst " << c.vtkSelfWorst << " rad\n";
      }
    }
  }
}

TEST(IntervalTreeContourNormals, ModeContract)
{
  vtkNew<tvIntervalTreeContour> c;
  EXPECT_EQ(c->GetNormalMode(), tvIntervalTreeContour::VERTEX_GRADIENTS);
  std::ostringstream os;
  c->Print(os);
  EXPECT_NE(os.str().find("NormalMode: VertexGradients"), std::string::npos);
  c->SetNormalModeToTriangleAverage();
  EXPECT_EQ(c->GetNormalMode(), tvIntervalTreeContour::TRIANGLE_AVERAGE);
  std::ostringstream os2;
  c->Print(os2);
  EXPECT_NE(os2.str().find("NormalMode: TriangleAverage"), std::string::npos);
  c->SetNormalMode(7);
  EXPECT_EQ(c->GetNormalMode(), tvIntervalTreeContour::TRIANGLE_AVERAGE) << "clamped";

  // the modes give the same surface, different normals, both unit and along
  // the gradient (dot > 0)
  vtkSmartPointer<vtkUnstructuredGrid> g = c60Tets();
  const double q = isovalues(g, 3)[1];
  c->SetInputData(g);
  c->SetValue(0, q);
  c->Update();
  vtkNew<vtkPolyData> tri;
  tri->DeepCopy(c->GetOutput());
  const vtkMTimeType before = c->GetMTime();
  c->SetNormalModeToVertexGradients();
  EXPECT_GT(c->GetMTime(), before);
  c->Update();
  vtkPolyData* grad = c->GetOutput();
  ASSERT_EQ(tri->GetNumberOfPoints(), grad->GetNumberOfPoints());
  ASSERT_GT(tri->GetNumberOfPoints(), 0);
  vtkDataArray* a = tri->GetPointData()->GetNormals();
  vtkDataArray* b = grad->GetPointData()->GetNormals();
  ASSERT_TRUE(a && b);
  double differ = 0;
  for (vtkIdType i = 0; i < tri->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    a->GetTuple(i, x);
    b->GetTuple(i, y);
    EXPECT_GT(vtkMath::Dot(x, y), 0.0) << i;
    differ = std::max(differ, angle(x, y));
  }
  EXPECT_GT(differ, 1e-3) << "the mode changes the normals";
}
