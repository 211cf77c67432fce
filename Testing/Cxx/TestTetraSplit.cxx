// tvTetraSplit (thesis chapter 4): the explicitly split mesh. Volume conserved
// (in total and per source cell), every piece within one interval between
// consecutive values, a valid conforming mesh (tvMeshQuality: no inverted or
// zero-volume tets, no non-manifold face; the boundary of the split mesh is
// the boundary of the input), the facets' area per value equal to the
// isosurface of tvIntervalTreeContour, and clear errors.
#include "tvTestData.h"
#include "tvTestMeshes.h"
#include "tvTestMessages.h"

#include "tvIntervalTreeContour.h"
#include "tvMeshQuality.h"
#include "tvTetraSplit.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace
{
using tetviz::Vec3;

vtkSmartPointer<vtkUnstructuredGrid> c60Tets()
{
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(tvtest::embeddedData("c60.vti").c_str());
  r->Update();
  return tvtest::tetrahedralize(r->GetOutput(), 6);
}

Vec3 point(vtkPoints* p, vtkIdType i)
{
  double x[3];
  p->GetPoint(i, x);
  return { x[0], x[1], x[2] };
}

double tetVolume(vtkUnstructuredGrid* g, vtkIdType c)
{
  const vtkIdType* ids;
  vtkIdType n;
  g->GetCellPoints(c, n, ids);
  vtkPoints* p = g->GetPoints();
  return tetviz::signedVolume(point(p, ids[0]), point(p, ids[1]), point(p, ids[2]), point(p, ids[3]));
}

// Area of the boundary faces (faces of one tet only) of a tetrahedral grid.
double boundaryArea(vtkUnstructuredGrid* g)
{
  const vtkIdType nc = g->GetNumberOfCells();
  std::vector<tetviz::Id> tets(static_cast<std::size_t>(4 * nc));
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const vtkIdType* ids;
    vtkIdType n;
    g->GetCellPoints(c, n, ids);
    for (int k = 0; k < 4; ++k)
      tets[4 * c + k] = ids[k];
  }
  const tetviz::TetsView tv(tets.data(), nc);
  const tetviz::FaceAdjacency adj = tetviz::buildFaceAdjacency(tv, g->GetNumberOfPoints());
  double area = 0;
  for (const tetviz::FaceRef& f : tetviz::boundaryFaces(adj))
  {
    const tetviz::Id* v = tv[f.tet];
    const Vec3 a = point(g->GetPoints(), v[tetviz::kTetFace[f.face][0]]);
    const Vec3 b = point(g->GetPoints(), v[tetviz::kTetFace[f.face][1]]);
    const Vec3 c = point(g->GetPoints(), v[tetviz::kTetFace[f.face][2]]);
    area += 0.5 * tetviz::norm(tetviz::cross(tetviz::sub(b, a), tetviz::sub(c, a)));
  }
  return area;
}

double polygonArea(vtkPolyData* pd, vtkIdType c)
{
  const vtkIdType* ids;
  vtkIdType n;
  pd->GetCellPoints(c, n, ids);
  Vec3 sum{ 0, 0, 0 };
  const Vec3 o = point(pd->GetPoints(), ids[0]);
  for (vtkIdType k = 1; k + 1 < n; ++k)
    sum = tetviz::add(sum,
      tetviz::cross(tetviz::sub(point(pd->GetPoints(), ids[k]), o), tetviz::sub(point(pd->GetPoints(), ids[k + 1]), o)));
  return 0.5 * tetviz::norm(sum);
}

// Everything the split must satisfy, for a grid and sorted distinct values.
void checkSplit(vtkUnstructuredGrid* in, const std::vector<double>& values, const char* what)
{
  SCOPED_TRACE(what);
  vtkNew<tvTetraSplit> split;
  split->SetInputData(in);
  for (std::size_t i = 0; i < values.size(); ++i)
    split->SetValue(static_cast<int>(i), values[i]);
  vtkNew<tvtest::Messages> messages;
  messages->observe(split);
  split->Update();
  ASSERT_TRUE(messages->Errors.empty()) << messages->all();
  vtkUnstructuredGrid* out = split->GetOutput();
  vtkPolyData* facets = split->GetFacetsOutput();
  ASSERT_NE(facets, nullptr);
  const vtkIdType nIn = in->GetNumberOfCells(), nOut = out->GetNumberOfCells();
  EXPECT_GT(split->GetNumberOfSplitTets(), 0);
  EXPECT_EQ(nOut, split->GetNumberOfPieces());
  EXPECT_GT(nOut, nIn);

  // volume: in total and per source cell
  auto* source = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("tvSourceCell"));
  auto* block = vtkIntArray::SafeDownCast(out->GetCellData()->GetArray("tvBlock"));
  ASSERT_NE(source, nullptr);
  ASSERT_NE(block, nullptr);
  std::vector<double> perSource(static_cast<std::size_t>(nIn), 0.0);
  double total = 0, totalIn = 0;
  for (vtkIdType c = 0; c < nOut; ++c)
  {
    const vtkIdType s = source->GetValue(c);
    ASSERT_GE(s, 0);
    ASSERT_LT(s, nIn);
    const double v = tetVolume(out, c);
    perSource[s] += v;
    total += v;
  }
  int badSource = 0;
  for (vtkIdType c = 0; c < nIn; ++c)
  {
    const double v = tetVolume(in, c);
    totalIn += v;
    badSource += std::fabs(perSource[c] - v) > 1e-9 * std::fabs(v) ? 1 : 0;
  }
  EXPECT_EQ(badSource, 0);
  EXPECT_NEAR(total, totalIn, 1e-10 * std::fabs(totalIn));

  // every piece within its interval (the output point scalars, interpolated)
  vtkDataArray* sc = out->GetPointData()->GetScalars();
  ASSERT_NE(sc, nullptr);
  double range[2];
  in->GetPointData()->GetScalars()->GetRange(range);
  // tolerances of the arrays' precision (float scalars and points are rounded)
  const bool floatScalars = in->GetPointData()->GetScalars()->GetDataType() == VTK_FLOAT;
  const bool floatPoints = in->GetPoints()->GetDataType() == VTK_FLOAT;
  const double eps = (floatScalars ? 1e-6 : 1e-12) * (range[1] - range[0]);
  const int n = static_cast<int>(values.size());
  int outside = 0, wrongBlock = 0;
  for (vtkIdType c = 0; c < nOut; ++c)
  {
    const vtkIdType* ids;
    vtkIdType np;
    out->GetCellPoints(c, np, ids);
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 4; ++k)
    {
      lo = std::min(lo, sc->GetComponent(ids[k], 0));
      hi = std::max(hi, sc->GetComponent(ids[k], 0));
    }
    const int b = block->GetValue(c);
    if (b < 0 || b > n)
    {
      ++wrongBlock;
      continue;
    }
    if ((b > 0 && lo < values[b - 1] - eps) || (b < n && hi > values[b] + eps))
      ++outside;
  }
  EXPECT_EQ(wrongBlock, 0);
  EXPECT_EQ(outside, 0);

  // a valid mesh: no inverted, flat or repeated-vertex piece (except pieces of a flat input tet), no
  // non-manifold face, every point used, no duplicated point the input did not have
  vtkNew<tvMeshQuality> qIn;
  qIn->SetInputData(in);
  qIn->Update();
  vtkNew<tvMeshQuality> q;
  q->SetInputData(out);
  q->Update();
  EXPECT_EQ(q->GetNumberOfInvertedTets(), 0) << q->GetSummary();
  EXPECT_EQ(q->GetNumberOfRepeatedVertexTets(), 0) << q->GetSummary();
  EXPECT_EQ(q->GetNumberOfNonManifoldFaces(), 0) << q->GetSummary();
  EXPECT_EQ(q->GetNumberOfUnusedPoints(), qIn->GetNumberOfUnusedPoints()) << q->GetSummary();
  if (qIn->GetNumberOfDuplicatePoints() == 0) // (edges between duplicated input points give duplicated edge points)
    EXPECT_EQ(q->GetNumberOfDuplicatePoints(), 0) << q->GetSummary();
  int flatFromSolid = 0;
  for (vtkIdType c = 0; c < nOut; ++c)
  {
    const vtkIdType* ids;
    vtkIdType np;
    out->GetCellPoints(c, np, ids);
    vtkPoints* p = out->GetPoints();
    if (tetviz::orientationExact(point(p, ids[0]), point(p, ids[1]), point(p, ids[2]), point(p, ids[3])) != 0)
      continue;
    in->GetCellPoints(source->GetValue(c), np, ids);
    vtkPoints* pin = in->GetPoints();
    flatFromSolid +=
      tetviz::orientationExact(point(pin, ids[0]), point(pin, ids[1]), point(pin, ids[2]), point(pin, ids[3])) != 0;
  }
  EXPECT_EQ(flatFromSolid, 0) << "flat pieces of tets of positive volume";
  if (qIn->GetNumberOfZeroVolumeTets() == 0)
    EXPECT_EQ(q->GetNumberOfZeroVolumeTets(), 0) << q->GetSummary();
  // conforming: the split mesh has the input's boundary (a face cut differently by two tets would add
  // internal boundary faces)
  EXPECT_NEAR(boundaryArea(out), boundaryArea(in), 1e-9 * boundaryArea(in));

  // the facets: per value the area of the isosurface (tvIntervalTreeContour, an independent extraction)
  vtkNew<tvIntervalTreeContour> contour;
  contour->SetInputData(in);
  for (std::size_t i = 0; i < values.size(); ++i)
    contour->SetValue(static_cast<int>(i), values[i]);
  contour->ComputeNormalsOff();
  contour->Update();
  vtkPolyData* iso = contour->GetOutput();
  auto* isoIndex = vtkIntArray::SafeDownCast(iso->GetCellData()->GetArray("tvContourIndex"));
  auto* facetIndex = vtkIntArray::SafeDownCast(facets->GetCellData()->GetArray("tvContourIndex"));
  ASSERT_NE(isoIndex, nullptr);
  ASSERT_NE(facetIndex, nullptr);
  std::vector<double> isoArea(values.size(), 0.0), facetArea(values.size(), 0.0);
  for (vtkIdType c = 0; c < iso->GetNumberOfCells(); ++c)
    isoArea[isoIndex->GetValue(c)] += polygonArea(iso, c);
  for (vtkIdType c = 0; c < facets->GetNumberOfCells(); ++c)
    facetArea[facetIndex->GetValue(c)] += polygonArea(facets, c);
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    EXPECT_GT(facetArea[j], 0) << "value " << values[j];
    EXPECT_NEAR(facetArea[j], isoArea[j], (floatPoints ? 1e-6 : 1e-9) * std::max(1.0, isoArea[j]))
      << "value " << values[j];
  }
  // facet points lie on their value
  int offValue = 0;
  vtkDataArray* fsc = facets->GetPointData()->GetScalars();
  ASSERT_NE(fsc, nullptr);
  for (vtkIdType c = 0; c < facets->GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids;
    vtkIdType np;
    facets->GetCellPoints(c, np, ids);
    for (vtkIdType k = 0; k < np; ++k)
      offValue += std::fabs(fsc->GetComponent(ids[k], 0) - values[facetIndex->GetValue(c)]) > eps ? 1 : 0;
  }
  EXPECT_EQ(offValue, 0);
}

std::vector<double> valuesIn(vtkUnstructuredGrid* g, std::initializer_list<double> fractions)
{
  double r[2];
  g->GetPointData()->GetScalars()->GetRange(r);
  std::vector<double> v;
  for (double f : fractions)
    v.push_back(r[0] + f * (r[1] - r[0]));
  return v;
}
} // namespace

TEST(TetraSplit, C60ThreeValues)
{
  auto g = c60Tets();
  ASSERT_TRUE(g && g->GetNumberOfCells() > 0);
  checkSplit(g, valuesIn(g, { 0.2, 0.45, 0.7 }), "c60, three values");
}

TEST(TetraSplit, C60ValuesOnVertexScalars)
{
  // values exactly equal to point scalars: degenerate classes 3, 4, 5 everywhere the value passes a point
  auto g = c60Tets();
  vtkDataArray* s = g->GetPointData()->GetScalars();
  std::vector<double> v = { s->GetComponent(g->GetNumberOfPoints() / 3, 0), s->GetComponent(g->GetNumberOfPoints() / 2, 0) };
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  checkSplit(g, v, "c60, values on point scalars");
}

TEST(TetraSplit, IntegerFieldWithPlateaus)
{
  // a Kuhn grid with integer scalars: whole faces and tets on a value (class 5, constant tets)
  vtkNew<vtkImageData> img;
  img->SetDimensions(6, 6, 6);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfValues(216);
  for (int k = 0, i = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int x = 0; x < 6; ++x, ++i)
        f->SetValue(i, static_cast<double>((x + 2 * j + k) / 3 % 3));
  img->GetPointData()->SetScalars(f);
  auto g = tvtest::tetrahedralize(img, 6);
  checkSplit(g, { 0.5, 1.0, 2.0 }, "integer field");
}

TEST(TetraSplit, RealDataBluntFin)
{
  std::string file = TV_REQUIRE_DATA("bluntfinxyz.bin");
  auto g = tvtest::tetMesh(file, 6);
  ASSERT_TRUE(g && g->GetNumberOfCells() > 0);
  checkSplit(g, valuesIn(g, { 0.3, 0.5 }), "Blunt Fin");
}

TEST(TetraSplit, Errors)
{
  // missing scalars
  {
    auto g = c60Tets();
    vtkNew<vtkUnstructuredGrid> bare;
    bare->ShallowCopy(g);
    bare->GetPointData()->Initialize();
    vtkNew<tvTetraSplit> split;
    split->SetInputData(bare);
    split->SetValue(0, 0.5);
    vtkNew<tvtest::Messages> m;
    m->observe(split);
    split->Update();
    EXPECT_TRUE(m->errorContains("no point scalars")) << m->all();
  }
  // a hexahedron
  {
    vtkNew<vtkUnstructuredGrid> hex;
    vtkNew<vtkPoints> p;
    for (int i = 0; i < 8; ++i)
      p->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    hex->SetPoints(p);
    const vtkIdType ids[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    hex->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    vtkNew<vtkDoubleArray> s;
    s->SetName("s");
    for (int i = 0; i < 8; ++i)
      s->InsertNextValue(i);
    hex->GetPointData()->SetScalars(s);
    vtkNew<tvTetraSplit> split;
    split->SetInputData(hex);
    split->SetValue(0, 3.5);
    vtkNew<tvtest::Messages> m;
    m->observe(split);
    split->Update();
    EXPECT_TRUE(m->errorContains("tetrahedra only")) << m->all();
    EXPECT_TRUE(m->errorContains("tvTetrahedralize")) << m->all();
  }
}

TEST(TetraSplit, NoValuesCopiesTheMesh)
{
  auto g = c60Tets();
  vtkNew<tvTetraSplit> split;
  split->SetInputData(g);
  split->SetNumberOfContours(0); // (vtkContourValues starts with one value, 0)
  split->Update();
  EXPECT_EQ(split->GetOutput()->GetNumberOfCells(), g->GetNumberOfCells());
  EXPECT_EQ(split->GetOutput()->GetNumberOfPoints(), g->GetNumberOfPoints());
  EXPECT_EQ(split->GetFacetsOutput()->GetNumberOfCells(), 0);
}
