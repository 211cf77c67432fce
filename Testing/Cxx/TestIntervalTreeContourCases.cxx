// tvIntervalTreeContour on degenerate inputs (integer data, isovalues at
// the field's extrema) against validity checks (no zero-area or duplicated
// triangles, watertight away from the boundary, consistent orientation),
// and the filter's contract: tree reuse, output arrays, errors.
#include "tvTestContour.h"

#include "tvIntervalTree.h"

#include "tetviz/mesh/Geometry.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMath.h>

#include <map>
#include <utility>

using namespace tvtest::contour;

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
    std::string g = TV_REQUIRE_DATA("tetraMesh.vtk");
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

TEST(IntervalTreeContour, DirectFirstRequestSameAsTreePath)
{
  // the lazy first requests (tetviz::extractDirect, nothing built) against the
  // tree path (everything built): the same points, triangles, normals and
  // source cells on c60, with and without normals and attributes
  auto g = c60Tets();
  for (bool normals : { false, true })
  {
    vtkNew<tvIntervalTreeContour> lazy, built;
    for (tvIntervalTreeContour* c : { lazy.GetPointer(), built.GetPointer() })
    {
      c->SetInputData(g);
      c->SetComputeNormals(normals);
      c->SetInterpolateAttributes(normals);
      c->SetValue(0, 0.3);
      c->SetValue(1, 0.6);
    }
    built->SetLazyBuildIsovalues(0);
    lazy->SetLazyBuildIsovalues(4);
    lazy->Update();
    built->Update();
    EXPECT_TRUE(lazy->GetLastExtractionWasDirect());
    EXPECT_FALSE(built->GetLastExtractionWasDirect());
    EXPECT_EQ(lazy->GetNumberOfSearchBuilds(), 0);
    EXPECT_EQ(built->GetNumberOfSearchBuilds(), 1);
    vtkPolyData* a = lazy->GetOutput();
    vtkPolyData* b = built->GetOutput();
    ASSERT_GT(a->GetNumberOfPolys(), 0);
    ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
    ASSERT_EQ(a->GetNumberOfPolys(), b->GetNumberOfPolys());
    for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
    {
      double p[3], q[3];
      a->GetPoint(i, p);
      b->GetPoint(i, q);
      ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << "point " << i;
    }
    vtkDataArray* ca = a->GetPolys()->GetConnectivityArray();
    vtkDataArray* cb = b->GetPolys()->GetConnectivityArray();
    ASSERT_EQ(ca->GetNumberOfTuples(), cb->GetNumberOfTuples());
    for (vtkIdType i = 0; i < ca->GetNumberOfTuples(); ++i)
      ASSERT_EQ(ca->GetComponent(i, 0), cb->GetComponent(i, 0));
    for (const char* name : { "tvSourceCell", "tvContourIndex" })
    {
      vtkDataArray* x = a->GetCellData()->GetArray(name);
      vtkDataArray* y = b->GetCellData()->GetArray(name);
      ASSERT_TRUE(x && y) << name;
      for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
        ASSERT_EQ(x->GetComponent(i, 0), y->GetComponent(i, 0)) << name;
    }
    if (normals)
    {
      vtkDataArray* x = a->GetPointData()->GetNormals();
      vtkDataArray* y = b->GetPointData()->GetNormals();
      ASSERT_TRUE(x && y);
      for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(x->GetComponent(i, k), y->GetComponent(i, k));
    }
    // past the threshold the lazy filter builds once and keeps the tree
    for (int k = 0; k < 3; ++k)
    {
      lazy->SetValue(0, 0.2 + 0.1 * k);
      lazy->Update();
    }
    EXPECT_FALSE(lazy->GetLastExtractionWasDirect());
    EXPECT_EQ(lazy->GetNumberOfSearchBuilds(), 1);
  }
}

TEST(IntervalTreeContour, AutomaticLazyBuildIsSkiRental)
{
  // the default rule: direct scans while their total time is below the
  // predicted build time (BuildSecondsPerTet x tets), then one build
  auto g = c60Tets();
  vtkNew<tvIntervalTreeContour> never, first, now;
  EXPECT_EQ(never->GetLazyBuildIsovalues(), -1);
  never->SetBuildSecondsPerTet(1e6); // a build predicted to cost ages: never pays off here
  first->SetBuildSecondsPerTet(0.0); // free: built on the first request
  for (tvIntervalTreeContour* c : { never.GetPointer(), first.GetPointer() })
  {
    c->SetInputData(g);
    for (int k = 0; k < 12; ++k)
    {
      c->SetValue(0, 0.1 + 0.05 * k);
      c->Update();
      ASSERT_GT(c->GetOutput()->GetNumberOfPolys(), 0);
    }
  }
  EXPECT_EQ(never->GetNumberOfSearchBuilds(), 0);
  EXPECT_TRUE(never->GetLastExtractionWasDirect());
  EXPECT_GT(never->GetDirectScanSeconds(), 0.0);
  EXPECT_EQ(first->GetNumberOfSearchBuilds(), 1);
  EXPECT_FALSE(first->GetLastExtractionWasDirect());
  EXPECT_EQ(first->GetDirectScanSeconds(), 0.0);
  // with a prediction of what the scans already cost, the next request builds
  now->SetInputData(g);
  now->SetBuildSecondsPerTet(1e6);
  now->SetValue(0, 0.4);
  now->Update();
  EXPECT_TRUE(now->GetLastExtractionWasDirect());
  // half of what the scan cost (x / n * n can round above x: the exact share was flaky)
  now->SetBuildSecondsPerTet(0.5 * now->GetDirectScanSeconds() / g->GetNumberOfCells());
  now->SetValue(0, 0.5);
  now->Update();
  EXPECT_FALSE(now->GetLastExtractionWasDirect());
  EXPECT_EQ(now->GetNumberOfSearchBuilds(), 1);
}
