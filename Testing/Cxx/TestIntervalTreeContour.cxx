// Issue 3 end to end: tvIntervalTree and tvIntervalTreeContour against brute
// force, against VTK's vtkContour3DLinearGrid on the same tetrahedral meshes,
// and against validity checks (no degenerate or duplicated triangles,
// watertight away from the domain boundary, consistent orientation).
#include "tvTestMeshes.h"

#include "tvIntervalTree.h"
#include "tetviz/mesh/Geometry.h"
#include "tvIntervalTreeContour.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkImageData.h>
#include <vtkCellData.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkMath.h>
#include <vtkContour3DLinearGrid.h>
#include <vtkContourGrid.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace
{
struct Mesh
{
  std::string name;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
};

vtkSmartPointer<vtkUnstructuredGrid> c60Tets()
{
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  r->Update();
  return tvtest::tetrahedralize(r->GetOutput(), 6);
}

/// A copy of the grid with double points (both filters then work in double).
vtkSmartPointer<vtkUnstructuredGrid> withDoublePoints(vtkUnstructuredGrid* g)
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

/// Double scalars named "s" as the active scalars (vtkContour3DLinearGrid
/// handles only int, unsigned int, float and double).
void makeDoubleScalars(vtkUnstructuredGrid* g)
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

std::array<double, 3> P(vtkPoints* p, vtkIdType i)
{
  std::array<double, 3> x;
  p->GetPoint(i, x.data());
  return x;
}

double triArea(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c)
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
SurfaceFigures figures(vtkPolyData* pd)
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

vtkSmartPointer<vtkPolyData> tvContour(vtkUnstructuredGrid* g, const std::vector<double>& values, bool normals = true)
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
std::vector<double> isovalues(vtkUnstructuredGrid* g, int n)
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
    std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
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

// ------------------------------------------------------------------ degenerate cases

namespace
{
/// Validity of an isosurface: no zero-area or duplicated triangles, every
/// edge used twice except on the mesh boundary (or, for the non-manifold
/// extremum of thesis Figure 2.4, an even number of times), and adjacent
/// triangles traversing a shared edge in opposite directions when exactly
/// two share it. Vertices are compared by position.
void checkSurface(vtkPolyData* pd, vtkUnstructuredGrid* mesh, const std::string& what)
{
  vtkPoints* p = pd->GetPoints();
  // canonical vertex ids by exact position
  std::map<std::array<double, 3>, vtkIdType> canon;
  std::vector<vtkIdType> cid(static_cast<size_t>(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
    cid[i] = canon.emplace(P(p, i), static_cast<vtkIdType>(canon.size())).first->second;
  EXPECT_EQ(canon.size(), static_cast<size_t>(pd->GetNumberOfPoints())) << what << ": duplicated vertices";

  // positions on the mesh boundary faces (planar check: a vertex lies in a
  // boundary triangle)
  std::set<std::array<vtkIdType, 3>> tris;
  std::map<std::pair<vtkIdType, vtkIdType>, int> directed;
  std::map<std::pair<vtkIdType, vtkIdType>, int> undirected;
  const vtkIdType* ids;
  vtkIdType n;
  vtkIdType zeroArea = 0, dup = 0;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    ASSERT_EQ(n, 3);
    const vtkIdType a = cid[ids[0]], b = cid[ids[1]], c = cid[ids[2]];
    if (triArea(P(p, ids[0]), P(p, ids[1]), P(p, ids[2])) == 0.0 || a == b || b == c || a == c)
      ++zeroArea;
    std::array<vtkIdType, 3> key = { a, b, c };
    std::sort(key.begin(), key.end());
    if (!tris.insert(key).second)
      ++dup;
    const vtkIdType v[3] = { a, b, c };
    for (int k = 0; k < 3; ++k)
    {
      ++directed[{ v[k], v[(k + 1) % 3] }];
      ++undirected[{ std::min(v[k], v[(k + 1) % 3]), std::max(v[k], v[(k + 1) % 3]) }];
    }
  }
  EXPECT_EQ(zeroArea, 0) << what;
  EXPECT_EQ(dup, 0) << what;

  // boundary of the domain: the isosurface may end there.
  double b[6];
  mesh->GetBounds(b);
  auto onBox = [&](const std::array<double, 3>& x) {
    for (int k = 0; k < 3; ++k)
      if (x[k] == b[2 * k] || x[k] == b[2 * k + 1])
        return true;
    return false;
  };
  std::vector<std::array<double, 3>> pos(canon.size());
  for (const auto& kv : canon)
    pos[kv.second] = kv.first;
  vtkIdType open = 0, flipped = 0;
  for (const auto& e : undirected)
  {
    const bool boundary = onBox(pos[e.first.first]) && onBox(pos[e.first.second]);
    if (e.second % 2 == 1 && !boundary)
      ++open;
    if (e.second == 2)
    {
      const int forward = directed.count(e.first) ? directed[e.first] : 0;
      if (forward != 1)
        ++flipped;
    }
  }
  EXPECT_EQ(open, 0) << what << ": edges used an odd number of times away from the domain boundary";
  EXPECT_EQ(flipped, 0) << what << ": neighbouring triangles with inconsistent orientation";
}

/// Every triangle's normal agrees with the gradient of its source tet.
void checkOrientation(vtkPolyData* pd, vtkUnstructuredGrid* mesh, const std::string& what)
{
  vtkIdTypeArray* src = vtkIdTypeArray::SafeDownCast(pd->GetCellData()->GetArray("tvSourceCell"));
  ASSERT_NE(src, nullptr);
  vtkDataArray* s = mesh->GetPointData()->GetScalars();
  vtkNew<vtkIdList> tet;
  vtkIdType bad = 0, i = 0;
  const vtkIdType* ids;
  vtkIdType n;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++i)
  {
    it->GetCurrentCell(n, ids);
    const auto a = P(pd->GetPoints(), ids[0]), b = P(pd->GetPoints(), ids[1]), c = P(pd->GetPoints(), ids[2]);
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double nrm[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    mesh->GetCellPoints(src->GetValue(i), tet);
    double x[4][3], f[4];
    for (int k = 0; k < 4; ++k)
    {
      mesh->GetPoint(tet->GetId(k), x[k]);
      f[k] = s->GetComponent(tet->GetId(k), 0);
    }
    std::array<tetviz::Vec3, 4> px;
    std::array<double, 4> fx;
    for (int k = 0; k < 4; ++k)
    {
      px[k] = { x[k][0], x[k][1], x[k][2] };
      fx[k] = f[k];
    }
    tetviz::Vec3 grad;
    if (!tetviz::tetGradient(px, fx, grad))
      continue;
    const double gs = grad[0] * nrm[0] + grad[1] * nrm[1] + grad[2] * nrm[2];
    if (gs < 0)
      ++bad;
  }
  EXPECT_EQ(bad, 0) << what << ": triangles whose normal points against the field gradient";
}

/// The level set at an extremum q, as faces: the mesh faces whose three
/// vertices take the value q, each once, that separate the level set from
/// where the field differs from q: faces with at least one adjacent tet that
/// is not entirely at q. Faces inside a flat region (between two tets at q)
/// and the flat region's faces on the domain boundary are not interfaces, as
/// an isosurface is never capped at the domain boundary.
vtkIdType facesAtValue(vtkUnstructuredGrid* g, double q)
{
  vtkDataArray* s = g->GetPointData()->GetScalars();
  std::map<std::array<vtkIdType, 3>, std::vector<bool>> faces; // face -> "adjacent tet is flat"
  vtkNew<vtkIdList> ids;
  static const int F[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    g->GetCellPoints(c, ids);
    bool flat = true;
    for (int k = 0; k < 4; ++k)
      flat = flat && s->GetComponent(ids->GetId(k), 0) == q;
    for (const auto& f : F)
    {
      std::array<vtkIdType, 3> k = { ids->GetId(f[0]), ids->GetId(f[1]), ids->GetId(f[2]) };
      if (s->GetComponent(k[0], 0) == q && s->GetComponent(k[1], 0) == q && s->GetComponent(k[2], 0) == q)
      {
        std::sort(k.begin(), k.end());
        faces[k].push_back(flat);
      }
    }
  }
  vtkIdType n = 0;
  for (const auto& f : faces)
    n += std::find(f.second.begin(), f.second.end(), false) != f.second.end();
  return n;
}
} // namespace

TEST(IntervalTreeContour, DegenerateCasesOnIntegerData)
{
  std::string bucky = TV_REQUIRE_DATA("Bucky.raw");
  std::string tm = TV_REQUIRE_DATA("tetraMesh.vtk");
  struct Case
  {
    std::string name;
    vtkSmartPointer<vtkUnstructuredGrid> g;
    std::vector<double> values;
  };
  std::vector<Case> cases;
  cases.push_back({ "BuckyBall", tvtest::tetMesh(bucky, 6), { 2, 16, 64, 100, 128, 200 } });
  auto tmesh = tvtest::tetMesh(tm, 6);
  double r[2];
  tmesh->GetPointData()->GetScalars()->GetRange(r, 0);
  std::vector<double> tv;
  for (double v = r[0]; v <= r[1]; v += std::max(1.0, std::floor((r[1] - r[0]) / 6)))
    tv.push_back(v);
  cases.push_back({ "tetraMesh", tmesh, tv });
  for (auto& c : cases)
  {
    ASSERT_GT(c.g->GetNumberOfCells(), 0) << c.name;
    for (double q : c.values)
    {
      vtkSmartPointer<vtkPolyData> pd = tvContour(c.g, { q });
      const std::string what = c.name + " q=" + std::to_string(q);
      checkSurface(pd, c.g, what);
      checkOrientation(pd, c.g, what);
    }
  }
}

TEST(IntervalTreeContour, IsovaluesAtTheFieldMinimumAndMaximum)
{
  std::vector<Mesh> meshes;
  meshes.push_back({ "c60", c60Tets() });
  const std::string bucky = tvtest::realData("Bucky.raw");
  const std::string tm = tvtest::realData("tetraMesh.vtk");
  if (!bucky.empty())
    meshes.push_back({ "BuckyBall", tvtest::tetMesh(bucky, 6) });
  if (!tm.empty())
    meshes.push_back({ "tetraMesh", tvtest::tetMesh(tm, 6) });
  for (auto& m : meshes)
  {
    double r[2];
    m.grid->GetPointData()->GetScalars()->GetRange(r, 0);
    for (double q : { r[0], r[1] })
    {
      vtkSmartPointer<vtkPolyData> pd = tvContour(m.grid, { q });
      // the level set at an extremum is the union of the mesh faces whose
      // three vertices take that value (plus edges and points, which have
      // no area): each such face exactly once
      EXPECT_EQ(pd->GetNumberOfPolys(), facesAtValue(m.grid, q)) << m.name << " q=" << q;
      checkSurface(pd, m.grid, m.name + " extremum");
    }
  }
  if (bucky.empty() || tm.empty())
  {
    std::string f = TV_REQUIRE_DATA("Bucky.raw");
  }
}

TEST(IntervalTreeContour, TreeKeptWhileOnlyValuesChange)
{
  auto g = c60Tets();
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(g);
  c->SetValue(0, 0.2);
  c->Update();
  const vtkIdType first = c->GetOutput()->GetNumberOfPolys();
  EXPECT_GT(first, 0);
  c->SetValue(0, 0.5);
  c->SetValue(1, 0.8);
  c->Update();
  EXPECT_EQ(c->GetNumberOfTreeBuilds(), 1);
  // the same surfaces as two separate single-value runs
  vtkSmartPointer<vtkPolyData> a = tvContour(g, { 0.5 }), b = tvContour(g, { 0.8 });
  EXPECT_EQ(c->GetOutput()->GetNumberOfPolys(), a->GetNumberOfPolys() + b->GetNumberOfPolys());
  // the full scan gives the same output as the tree
  c->UseIntervalTreeOff();
  c->Update();
  EXPECT_EQ(c->GetOutput()->GetNumberOfPolys(), a->GetNumberOfPolys() + b->GetNumberOfPolys());
  // a modified field rebuilds
  g->GetPointData()->GetScalars()->Modified();
  c->UseIntervalTreeOn();
  c->Update();
  EXPECT_EQ(c->GetNumberOfTreeBuilds(), 2);
}

TEST(IntervalTreeContour, OutputArraysNormalsAndInterpolation)
{
  auto g = c60Tets();
  const double q = 0.4;
  vtkSmartPointer<vtkPolyData> pd = tvContour(g, { q });
  ASSERT_GT(pd->GetNumberOfPolys(), 0);
  vtkDataArray* s = pd->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    ASSERT_NEAR(s->GetComponent(i, 0), q, 1e-6) << "interpolated scalar at vertex " << i;
  vtkDataArray* n = pd->GetPointData()->GetNormals();
  ASSERT_NE(n, nullptr);
  for (vtkIdType i = 0; i < n->GetNumberOfTuples(); ++i)
  {
    double v[3];
    n->GetTuple(i, v);
    ASSERT_NEAR(vtkMath::Norm(v), 1.0, 1e-5);
  }
  // vertex normals point the same way as the triangle normals (both along the gradient)
  vtkIdType agree = 0, total = 0;
  const vtkIdType* ids;
  vtkIdType np;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    it->GetCurrentCell(np, ids);
    const auto a = P(pd->GetPoints(), ids[0]), b = P(pd->GetPoints(), ids[1]), c = P(pd->GetPoints(), ids[2]);
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double tn[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    double vn[3];
    n->GetTuple(ids[0], vn);
    agree += vtkMath::Dot(tn, vn) > 0;
    ++total;
  }
  // Vertex normals interpolate the solid-angle-weighted gradients, so near
  // critical points a few may differ from the facet's own normal; a flipped
  // orientation would make almost all disagree.
  EXPECT_GT(static_cast<double>(agree), 0.98 * static_cast<double>(total));
  EXPECT_NE(pd->GetCellData()->GetArray("tvSourceCell"), nullptr);
  EXPECT_NE(pd->GetCellData()->GetArray("tvContourIndex"), nullptr);
}

TEST(IntervalTreeContour, BadInputGivesClearErrors)
{
  // no scalars
  auto g = c60Tets();
  auto bare = vtkSmartPointer<vtkUnstructuredGrid>::New();
  bare->ShallowCopy(g);
  bare->GetPointData()->Initialize();
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(bare);
  c->SetValue(0, 0.5);
  int errors = 0;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&errors);
  cb->SetCallback([](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
  c->AddObserver(vtkCommand::ErrorEvent, cb);
  c->Update();
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(c->GetOutput()->GetNumberOfPoints(), 0);

  // image data input: tetrahedralized with a warning, same surface as the explicit path
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  vtkNew<tvIntervalTreeContour> ci;
  ci->SetInputConnection(r->GetOutputPort());
  ci->SetValue(0, 0.5);
  int warnings = 0;
  vtkNew<vtkCallbackCommand> wb;
  wb->SetClientData(&warnings);
  wb->SetCallback([](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
  ci->AddObserver(vtkCommand::WarningEvent, wb);
  ci->Update();
  EXPECT_EQ(warnings, 1);
  EXPECT_EQ(ci->GetOutput()->GetNumberOfPolys(), tvContour(g, { 0.5 })->GetNumberOfPolys());
}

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
