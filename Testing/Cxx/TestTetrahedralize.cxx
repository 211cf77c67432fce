// tvTetrahedralize end to end, and the kernel bridge (tvKernelBridgeInternal.h).
//
// Structured inputs (this file): tet counts of the real grids (Blunt Fin,
// Post: README), conformity (every face shared by at most 2 tets, internal
// faces by exactly 2, boundary triangles = 2 per boundary quad of the
// hexahedral grid), each hexahedron exactly tiled by its tets (their boundary
// is the 6 quads of the hex, each split by one diagonal, and their signed
// volume equals the volume of that polyhedron computed from the hex corners
// alone), point data passed through unchanged (same array objects, same
// points), cell data copied from the source hex, positive tets and exact
// gradients of a linear field on an image, left-handed grids flipped,
// blanking honoured.
// Unstructured inputs (TestTetrahedralizeCells.cxx): hand-built hex + wedge +
// pyramid + tets sharing faces and a permuted-id hexahedral block split
// conformingly, tets untouched, lower-dimensional cells dropped with a
// warning. Point clouds (TestTetrahedralizePoints.cxx): Delaunay (locally
// Delaunay, hull volume against vtkDelaunay3D). The kernel bridge:
// TestTetrahedralizeKernelBridge.cxx.
#include "tvTestTetrahedralize.h"

#include "tvTestData.h"

#include "tvDatasetReader.h"

#include "../../Filters/Mesh/tvKernelBridgeInternal.h"

#include "tetviz/mesh/Validation.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkTrivialProducer.h>

#include <cmath>
#include <iostream>
#include <map>
#include <vector>
#include <array>
#include <algorithm>
#include <set>

using namespace tvtest::tetra;

namespace
{
/// Every hexahedron of `grid` (VTK_HEXAHEDRON corner order from the structured
/// grid) is exactly tiled by the tets whose tvSourceCell is that hex: the
/// tets' boundary faces are 12 triangles splitting the hex's 6 quads by one
/// diagonal each, and their signed volume equals (+ or - for a flipped grid)
/// the volume of the polyhedron of those 12 triangles computed from the hex
/// corners (divergence theorem), within 1e-9 relative.
struct Tiling
{
  Id hexes = 0;       // hexes with tets
  Id badBoundary = 0; // hexes whose tets' boundary is not 2 triangles per quad
  Id badVolume = 0;
  double tetVolume = 0.0;    // sum of signed tet volumes
  double tetAbsVolume = 0.0; // sum of |tet volume|
  double hexVolume = 0.0;    // sum of polyhedral hex volumes (sign: hex orientation)
  double hexAbsVolume = 0.0;
};

Tiling checkHexTiling(vtkDataSet* grid, vtkUnstructuredGrid* out, bool flipped)
{
  static const int quads[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 }, { 0, 3, 2, 1 },
    { 4, 5, 6, 7 } };
  Tiling r;
  vtkPoints* pts = out->GetPoints();
  const auto tets = tetsOf(out);
  vtkIdTypeArray* src = sourceCells(out);
  const vtkIdType nHex = grid->GetNumberOfCells();
  std::vector<std::vector<Id>> byHex(static_cast<std::size_t>(nHex));
  for (Id t = 0; t < static_cast<Id>(tets.size()); ++t)
    byHex[src->GetValue(t)].push_back(t);
  double bounds[6];
  out->GetBounds(bounds);
  const double L = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) + (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  vtkNew<vtkIdList> hex;
  for (vtkIdType c = 0; c < nHex; ++c)
  {
    if (byHex[c].empty())
      continue;
    ++r.hexes;
    grid->GetCellPoints(c, hex);
    std::map<Tri, int> count;
    double tv = 0.0, tabs = 0.0;
    for (Id t : byHex[c])
    {
      const double v = signedVolume(pts, tets[t]);
      tv += v;
      tabs += std::abs(v);
      for (int f = 0; f < 4; ++f)
      {
        Tri tri;
        int k = 0;
        for (int q = 0; q < 4; ++q)
          if (q != f)
            tri[k++] = tets[t][q];
        std::sort(tri.begin(), tri.end());
        ++count[tri];
      }
    }
    int boundary = 0;
    for (const auto& kv : count)
      boundary += kv.second == 1;
    bool ok = boundary == 12;
    double hv = 0.0;
    for (const auto& q : quads)
    {
      const Id a = hex->GetId(q[0]), b = hex->GetId(q[1]), cc = hex->GetId(q[2]), d = hex->GetId(q[3]);
      auto has = [&](Id x, Id y, Id z) {
        Tri tri = { x, y, z };
        std::sort(tri.begin(), tri.end());
        auto it = count.find(tri);
        return it != count.end() && it->second == 1;
      };
      // Outward triangles (cyclic order of the quad), volume of the cone from the origin.
      auto cone = [&](Id x, Id y, Id z) {
        return tetviz::dot(point(pts, x), tetviz::cross(point(pts, y), point(pts, z))) / 6.0;
      };
      if (has(a, b, cc) && has(a, cc, d))
        hv += cone(a, b, cc) + cone(a, cc, d);
      else if (has(a, b, d) && has(b, cc, d))
        hv += cone(a, b, d) + cone(b, cc, d);
      else
        ok = false;
    }
    // (VTK's hex faces are listed with outward normals for a positive hex.)
    if (!ok)
    {
      ++r.badBoundary;
      continue;
    }
    const double expected = flipped ? -hv : hv;
    if (std::abs(tv - expected) > 1e-9 * std::max(tabs, std::abs(hv)) + 1e-13 * L * L * L)
      ++r.badVolume;
    r.tetVolume += tv;
    r.tetAbsVolume += tabs;
    r.hexVolume += hv;
    r.hexAbsVolume += std::abs(hv);
  }
  return r;
}

/// Sum of the volumes of the trilinear hexahedra of a structured grid:
/// integral of det J over each cell by the 2x2x2 Gauss rule (exact: det J is
/// of degree <= 2 in each parametric variable).
double trilinearVolume(vtkStructuredGrid* sg)
{
  static const int corner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
    { 1, 1, 1 }, { 0, 1, 1 } };
  const double g[2] = { 0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0) };
  vtkNew<vtkIdList> hex;
  double total = 0.0;
  for (vtkIdType c = 0; c < sg->GetNumberOfCells(); ++c)
  {
    sg->GetCellPoints(c, hex);
    double x[8][3];
    for (int v = 0; v < 8; ++v)
      sg->GetPoint(hex->GetId(v), x[v]);
    for (double r : g)
      for (double s : g)
        for (double t : g)
        {
          double J[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } }; // J[a][d] = dx_a / du_d
          for (int v = 0; v < 8; ++v)
          {
            const double u[3] = { r, s, t };
            double w[3], dw[3];
            for (int d = 0; d < 3; ++d)
            {
              w[d] = corner[v][d] ? u[d] : 1.0 - u[d];
              dw[d] = corner[v][d] ? 1.0 : -1.0;
            }
            const double dN[3] = { dw[0] * w[1] * w[2], w[0] * dw[1] * w[2], w[0] * w[1] * dw[2] };
            for (int a = 0; a < 3; ++a)
              for (int d = 0; d < 3; ++d)
                J[a][d] += x[v][a] * dN[d];
          }
          const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
            J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) + J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
          total += det / 8.0;
        }
  }
  return total;
}

vtkSmartPointer<vtkStructuredGrid> readPlot3D(const std::string& xyz, int function = 100)
{
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(xyz.c_str());
  reader->SetScalarFunctionNumber(function);
  reader->Update();
  auto sg = vtkSmartPointer<vtkStructuredGrid>::New();
  if (auto* out = vtkStructuredGrid::SafeDownCast(reader->GetOutput()))
    sg->ShallowCopy(out);
  return sg;
}

/// The whole structured-grid contract on one grid and one split.
void checkStructuredSplit(vtkStructuredGrid* sg, int tetsPerHex, Id expectedTets)
{
  SCOPED_TRACE(std::to_string(tetsPerHex) + " tets per hex");
  tetviz::Timer timer;
  auto r = tetrahedralize(sg, tetsPerHex);
  const double ms = timer.milliseconds();
  ASSERT_TRUE(r.messages->Errors.empty());
  vtkUnstructuredGrid* out = r.output;
  ASSERT_EQ(out->GetNumberOfCells(), expectedTets);
  EXPECT_EQ(method(out), "structured-split");
  std::cout << "  tvTetrahedralize " << tetsPerHex << "-split of " << sg->GetNumberOfCells() << " hexahedra: " << ms
            << " ms\n";

  // Same points (the vtkPoints object itself), same point data arrays, plus
  // the grid index of every point.
  EXPECT_EQ(out->GetPoints(), sg->GetPoints());
  ASSERT_EQ(out->GetPointData()->GetNumberOfArrays(), sg->GetPointData()->GetNumberOfArrays() + 1);
  for (int i = 0; i < sg->GetPointData()->GetNumberOfArrays(); ++i)
    EXPECT_EQ(out->GetPointData()->GetAbstractArray(sg->GetPointData()->GetArrayName(i)),
      sg->GetPointData()->GetAbstractArray(i));
  EXPECT_EQ(out->GetPointData()->GetScalars(), sg->GetPointData()->GetScalars());
  {
    int gd[3];
    sg->GetDimensions(gd);
    auto* index = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray(tvTetrahedralize::GridIndexArrayName()));
    ASSERT_NE(index, nullptr);
    ASSERT_EQ(index->GetNumberOfComponents(), 3);
    ASSERT_EQ(index->GetNumberOfTuples(), sg->GetNumberOfPoints());
    Id wrong = 0;
    for (vtkIdType p = 0; p < sg->GetNumberOfPoints(); ++p)
    {
      const Id i = index->GetTypedComponent(p, 0), j = index->GetTypedComponent(p, 1), k = index->GetTypedComponent(p, 2);
      wrong += (i + gd[0] * (j + Id(gd[1]) * k) == p && i < gd[0] && j < gd[1] && k < gd[2]) ? 0 : 1;
    }
    EXPECT_EQ(wrong, 0);
    auto* dimsArray = vtkIntArray::SafeDownCast(out->GetFieldData()->GetAbstractArray(tvTetrahedralize::GridDimensionsArrayName()));
    ASSERT_NE(dimsArray, nullptr);
    ASSERT_EQ(dimsArray->GetNumberOfValues(), 3);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(dimsArray->GetValue(c), gd[c]);
    EXPECT_EQ(fieldInt(out, tvTetrahedralize::TetsPerHexArrayName()), tetsPerHex);
  }

  // Conformity.
  const auto tets = tetsOf(out);
  const FaceStats fs = faceStats(tets);
  int d[3];
  sg->GetDimensions(d);
  const Id ci = d[0] - 1, cj = d[1] - 1, ck = d[2] - 1;
  EXPECT_EQ(fs.overShared, 0);
  EXPECT_EQ(fs.degenerate, 0);
  EXPECT_EQ(fs.boundary, 2 * 2 * (ci * cj + cj * ck + ci * ck));
  EXPECT_EQ(4 * expectedTets, fs.boundary + 2 * fs.internal);

  // Each hex tiled exactly; totals.
  const int flipped = fieldInt(out, tvTetrahedralize::OrientationFlippedArrayName());
  ASSERT_TRUE(flipped == 0 || flipped == 1);
  const Tiling t = checkHexTiling(sg, out, flipped == 1);
  EXPECT_EQ(t.hexes, ci * cj * ck);
  EXPECT_EQ(t.badBoundary, 0);
  EXPECT_EQ(t.badVolume, 0);
  EXPECT_GT(t.tetVolume, 0.0);
  EXPECT_NEAR(t.tetVolume, std::abs(t.hexVolume), 1e-9 * t.tetAbsVolume);
  EXPECT_NEAR(t.tetAbsVolume, t.hexAbsVolume, 1e-9 * t.hexAbsVolume + (t.tetAbsVolume - t.tetVolume));

  // Against the trilinear hexahedra's volumes (no decomposition): equal up to
  // the non-planarity of the faces, which is at rounding level on the grids
  // tested here (measured 1e-12 on Blunt Fin, 7e-14 on Post).
  const double trilinear = trilinearVolume(sg);
  std::cout << "  " << tetsPerHex << "-split: " << expectedTets << " tets, flipped " << flipped
            << ", sum vol " << t.tetVolume << ", sum |vol| " << t.tetAbsVolume << ", trilinear hex volume "
            << trilinear << " (rel diff " << std::abs(t.tetVolume - std::abs(trilinear)) / std::abs(trilinear)
            << ")\n";
  EXPECT_NEAR(t.tetVolume, std::abs(trilinear), 1e-9 * std::abs(trilinear));

  // Cell data: the source hex of each tet, 5 or 6 tets per hex.
  vtkIdTypeArray* src = sourceCells(out);
  ASSERT_NE(src, nullptr);
  std::vector<int> per(static_cast<std::size_t>(ci * cj * ck), 0);
  for (vtkIdType i = 0; i < src->GetNumberOfValues(); ++i)
    ++per[src->GetValue(i)];
  EXPECT_TRUE(std::all_of(per.begin(), per.end(), [&](int n) { return n == tetsPerHex; }));
  if (vtkDataArray* ghost = out->GetCellData()->GetArray(vtkDataSetAttributes::GhostArrayName()))
  {
    EXPECT_EQ(ghost->GetNumberOfTuples(), expectedTets);
  }
}

vtkSmartPointer<vtkImageData> linearImage(double sx = 0.5, double sy = 1.0, double sz = 2.0)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(1, 4, -1, 1, 0, 4); // 4x3x5 points, offset extent
  img->SetOrigin(0.25, -1.0, 3.0);
  img->SetSpacing(sx, sy, sz);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(img->GetNumberOfPoints());
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i)
  {
    double x[3];
    img->GetPoint(i, x);
    f->SetValue(i, 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2]);
  }
  img->GetPointData()->SetScalars(f);
  vtkNew<vtkIntArray> cellIndex;
  cellIndex->SetName("cellIndex");
  cellIndex->SetNumberOfTuples(img->GetNumberOfCells());
  for (vtkIdType c = 0; c < img->GetNumberOfCells(); ++c)
    cellIndex->SetValue(c, static_cast<int>(10 * c + 3));
  img->GetCellData()->AddArray(cellIndex);
  return img;
}

void checkLinearImage(vtkImageData* img, int tetsPerHex, int expectFlipped)
{
  SCOPED_TRACE(std::to_string(tetsPerHex) + " tets per hex");
  auto r = tetrahedralize(img, tetsPerHex);
  ASSERT_TRUE(r.messages->Errors.empty());
  vtkUnstructuredGrid* out = r.output;
  ASSERT_EQ(out->GetNumberOfCells(), img->GetNumberOfCells() * tetsPerHex);
  EXPECT_EQ(fieldInt(out, tvTetrahedralize::OrientationFlippedArrayName()), expectFlipped);
  ASSERT_EQ(out->GetNumberOfPoints(), img->GetNumberOfPoints());
  EXPECT_EQ(out->GetPoints()->GetDataType(), VTK_DOUBLE);
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    img->GetPoint(i, a);
    out->GetPoint(i, b);
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(a[k], b[k], 1e-12) << i;
  }
  EXPECT_EQ(out->GetPointData()->GetScalars(), img->GetPointData()->GetScalars());
  auto* f = out->GetPointData()->GetScalars();
  vtkPoints* pts = out->GetPoints();
  const auto tets = tetsOf(out);
  double volume = 0.0;
  for (const auto& t : tets)
  {
    std::array<tetviz::Vec3, 4> p = { point(pts, t[0]), point(pts, t[1]), point(pts, t[2]), point(pts, t[3]) };
    ASSERT_EQ(tetviz::orientationExact(p[0], p[1], p[2], p[3]), 1);
    std::array<double, 4> v;
    for (int k = 0; k < 4; ++k)
      v[k] = f->GetComponent(t[k], 0);
    tetviz::Vec3 g;
    ASSERT_TRUE(tetviz::tetGradient(p, v, g));
    EXPECT_NEAR(g[0], 2.0, 1e-9);
    EXPECT_NEAR(g[1], -3.0, 1e-9);
    EXPECT_NEAR(g[2], 0.5, 1e-9);
    volume += signedVolume(pts, t);
  }
  const double* s = img->GetSpacing();
  EXPECT_NEAR(volume, std::abs(s[0] * s[1] * s[2]) * img->GetNumberOfCells(), 1e-12);
  const FaceStats fs = faceStats(tets);
  EXPECT_EQ(fs.overShared, 0);
  EXPECT_EQ(fs.boundary, 2 * 2 * (3 * 2 + 2 * 4 + 3 * 4));
  // Cell data copied from the source voxel.
  auto* ci = vtkIntArray::SafeDownCast(out->GetCellData()->GetArray("cellIndex"));
  ASSERT_NE(ci, nullptr);
  vtkIdTypeArray* src = sourceCells(out);
  ASSERT_NE(src, nullptr);
  for (vtkIdType t = 0; t < out->GetNumberOfCells(); ++t)
    ASSERT_EQ(ci->GetValue(t), 10 * src->GetValue(t) + 3);
}
} // namespace

// ------------------------------------------------------------------ structured, synthetic

TEST(Tetrahedralize, ImageWithLinearFieldAllPositiveExactGradient)
{
  auto img = linearImage();
  checkLinearImage(img, 5, 0);
  checkLinearImage(img, 6, 0);
}

TEST(Tetrahedralize, LeftHandedImageIsFlipped)
{
  auto img = linearImage(-0.5, 1.0, 2.0);
  checkLinearImage(img, 5, 1);
  checkLinearImage(img, 6, 1);
}

TEST(Tetrahedralize, ImageDirectionMatrix)
{
  auto img = linearImage();
  vtkNew<vtkMatrix3x3> rot; // a rotation about z, then the points are still right-handed
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double m[9] = { c, -s, 0, s, c, 0, 0, 0, 1 };
  rot->DeepCopy(m);
  img->SetDirectionMatrix(rot);
  auto r = tetrahedralize(img, 6);
  ASSERT_EQ(r.output->GetNumberOfPoints(), img->GetNumberOfPoints());
  int ext[6];
  img->GetExtent(ext);
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i)
  {
    const int ni = ext[1] - ext[0] + 1, nj = ext[3] - ext[2] + 1;
    const int ijk[3] = { ext[0] + static_cast<int>(i % ni), ext[2] + static_cast<int>((i / ni) % nj),
      ext[4] + static_cast<int>(i / (ni * nj)) };
    double a[3], b[3];
    img->TransformIndexToPhysicalPoint(ijk, a);
    r.output->GetPoint(i, b);
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(a[k], b[k], 1e-12);
  }
  EXPECT_EQ(fieldInt(r.output, tvTetrahedralize::OrientationFlippedArrayName()), 0);
}

TEST(Tetrahedralize, RectilinearGridKeepsFloatPrecision)
{
  vtkNew<vtkRectilinearGrid> rg;
  rg->SetDimensions(3, 4, 2);
  vtkNew<vtkFloatArray> x, y, z;
  for (float v : { 0.0f, 0.5f, 2.0f })
    x->InsertNextValue(v);
  for (float v : { -1.0f, 0.0f, 1.0f, 3.0f })
    y->InsertNextValue(v);
  for (float v : { 0.0f, 0.25f })
    z->InsertNextValue(v);
  rg->SetXCoordinates(x);
  rg->SetYCoordinates(y);
  rg->SetZCoordinates(z);
  auto r = tetrahedralize(rg, 5);
  ASSERT_EQ(r.output->GetNumberOfCells(), 2 * 3 * 1 * 5);
  EXPECT_EQ(r.output->GetPoints()->GetDataType(), VTK_FLOAT);
  for (vtkIdType i = 0; i < rg->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    rg->GetPoint(i, a);
    r.output->GetPoint(i, b);
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[1], b[1]);
    EXPECT_EQ(a[2], b[2]);
  }
  double vol = 0.0;
  for (const auto& t : tetsOf(r.output))
    vol += signedVolume(r.output->GetPoints(), t);
  EXPECT_NEAR(vol, 2.0 * 4.0 * 0.25, 1e-12);
}

TEST(Tetrahedralize, AffineStructuredGridTiledExactly)
{
  // A skewed (affine) 5x4x3 grid: planar faces, exact volumes; left-handed
  // variant by reversing i.
  for (int mirror = 0; mirror < 2; ++mirror)
  {
    SCOPED_TRACE(mirror ? "left-handed" : "right-handed");
    vtkNew<vtkStructuredGrid> sg;
    sg->SetDimensions(5, 4, 3);
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i)
        {
          const double u = mirror ? 4 - i : i;
          pts->InsertNextPoint(1.0 * u + 0.3 * j + 0.1 * k, 0.2 * u + 0.9 * j, -0.2 * j + 1.3 * k);
        }
    sg->SetPoints(pts);
    vtkNew<vtkDoubleArray> f;
    f->SetName("x");
    for (vtkIdType i = 0; i < sg->GetNumberOfPoints(); ++i)
      f->InsertNextValue(sg->GetPoint(i)[0]);
    sg->GetPointData()->SetScalars(f);
    const double det = 1.0 * 0.9 * 1.3 - 0.3 * 0.2 * 1.3 + 0.1 * (0.2 * -0.2 - 0.0); // |A|, A = [[1,.3,.1],[.2,.9,0],[0,-.2,1.3]]
    for (int n : { 5, 6 })
    {
      checkStructuredSplit(sg, n, 4 * 3 * 2 * n);
      auto r = tetrahedralize(sg, n);
      EXPECT_EQ(fieldInt(r.output, tvTetrahedralize::OrientationFlippedArrayName()), mirror);
      double vol = 0.0;
      for (const auto& t : tetsOf(r.output))
      {
        const double v = signedVolume(r.output->GetPoints(), t);
        EXPECT_GT(v, 0.0);
        vol += v;
      }
      EXPECT_NEAR(vol, 24.0 * std::abs(det), 1e-12);
    }
  }
}

TEST(Tetrahedralize, PiecesOfTheWholeExtentGiveTheSerialTets)
{
  // A parallel run's pieces: sub-extents of a curvilinear grid (neighbours
  // sharing a point layer, odd and even offsets along every axis), each
  // tetrahedralized on its own with WHOLE_EXTENT in its information. The
  // union of their tets, as sets of corner coordinates, is the serial split
  // of the whole grid (5 tets: the templates' parity is the whole grid's);
  // tvGridIndex is the index in the whole grid, tvGridDimensions its size.
  const int whole[6] = { 0, 5, 0, 4, 0, 6 };
  vtkNew<vtkStructuredGrid> sg;
  sg->SetExtent(const_cast<int*>(whole));
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int k = 0; k <= whole[5]; ++k)
    for (int j = 0; j <= whole[3]; ++j)
      for (int i = 0; i <= whole[1]; ++i)
        pts->InsertNextPoint(i + 0.1 * std::sin(j + 2.0 * k), j + 0.05 * i * k, k + 0.1 * std::cos(i - j));
  sg->SetPoints(pts);
  using Corners = std::array<double, 12>;
  auto tetSet = [](vtkUnstructuredGrid* g) {
    std::multiset<Corners> out;
    for (const auto& t : tetsOf(g))
    {
      std::array<std::array<double, 3>, 4> c;
      for (int v = 0; v < 4; ++v)
        g->GetPoint(t[v], c[v].data());
      std::sort(c.begin(), c.end());
      Corners key;
      for (int v = 0; v < 4; ++v)
        std::copy(c[v].begin(), c[v].end(), key.begin() + 3 * v);
      out.insert(key);
    }
    return out;
  };
  // 2 x 2 x 3 pieces: cuts at i = 3, j = 2, k = 1 and 4.
  const std::vector<std::array<int, 2>> cuts[3] = { { { 0, 3 }, { 3, 5 } }, { { 0, 2 }, { 2, 4 } },
    { { 0, 1 }, { 1, 4 }, { 4, 6 } } };
  for (int n : { 5, 6 })
  {
    SCOPED_TRACE(n);
    const auto serial = tetSet(tetrahedralize(sg, n).output);
    ASSERT_EQ(serial.size(), size_t(5 * 4 * 6 * n));
    std::multiset<Corners> pieces;
    int nPieces = 0;
    for (const auto& ci : cuts[0])
      for (const auto& cj : cuts[1])
        for (const auto& ck : cuts[2])
        {
          int sub[6] = { ci[0], ci[1], cj[0], cj[1], ck[0], ck[1] };
          vtkNew<vtkStructuredGrid> piece;
          piece->DeepCopy(sg);
          piece->Crop(sub);
          vtkNew<vtkTrivialProducer> producer;
          producer->SetOutput(piece);
          producer->SetWholeExtent(const_cast<int*>(whole));
          vtkNew<tvTetrahedralize> tet;
          tet->SetTetsPerHex(n);
          tet->SetInputConnection(producer->GetOutputPort());
          tet->Update();
          vtkUnstructuredGrid* out = tet->GetOutput();
          const auto got = tetSet(out);
          pieces.insert(got.begin(), got.end());
          ++nPieces;
          auto* index = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray(tvTetrahedralize::GridIndexArrayName()));
          auto* dims = vtkIntArray::SafeDownCast(out->GetFieldData()->GetArray(tvTetrahedralize::GridDimensionsArrayName()));
          ASSERT_TRUE(index && dims);
          for (int c = 0; c < 3; ++c)
            EXPECT_EQ(dims->GetValue(c), whole[2 * c + 1] + 1);
          for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
          {
            const int* ijk = index->GetPointer(3 * p);
            EXPECT_EQ(sg->FindPoint(out->GetPoint(p)), ijk[0] + 6 * (ijk[1] + 5 * ijk[2]));
          }
        }
    EXPECT_EQ(nPieces, 12);
    EXPECT_EQ(pieces, serial);
  }
}

TEST(Tetrahedralize, BlankedCellsAreSkipped)
{
  vtkNew<vtkStructuredGrid> sg;
  sg->SetDimensions(5, 5, 5);
  vtkNew<vtkPoints> pts;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        pts->InsertNextPoint(i, j, k);
  sg->SetPoints(pts);
  sg->BlankPoint(2 + 5 * 2 + 25 * 2); // the centre: its 8 cells
  sg->BlankCell(0);                   // a corner cell
  Id visible = 0;
  for (vtkIdType c = 0; c < sg->GetNumberOfCells(); ++c)
    visible += sg->IsCellVisible(c) ? 1 : 0;
  ASSERT_EQ(visible, 64 - 9);
  for (int n : { 5, 6 })
  {
    auto r = tetrahedralize(sg, n);
    EXPECT_EQ(r.output->GetNumberOfCells(), visible * n);
    vtkIdTypeArray* src = sourceCells(r.output);
    for (vtkIdType t = 0; t < src->GetNumberOfValues(); ++t)
      ASSERT_TRUE(sg->IsCellVisible(src->GetValue(t)));
    const FaceStats fs = faceStats(tetsOf(r.output));
    EXPECT_EQ(fs.overShared, 0);
    // Boundary: outer 96 quads minus the corner cell's 3 plus its 3 inner
    // faces, plus the 24 quads around the hole: 120 quads.
    EXPECT_EQ(fs.boundary, 2 * 120);
  }
}

TEST(Tetrahedralize, FlatStructuredInputGivesNoTetsAndAWarning)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(4, 4, 1);
  auto r = tetrahedralize(img);
  EXPECT_TRUE(r.messages->Errors.empty());
  EXPECT_EQ(r.messages->Warnings.size(), 1u);
  EXPECT_EQ(r.output->GetNumberOfCells(), 0);
  EXPECT_EQ(r.output->GetNumberOfPoints(), 16);
}

TEST(Tetrahedralize, InvalidTetsPerHexRejected)
{
  vtkNew<tvTetrahedralize> f;
  vtkNew<Messages> m;
  f->AddObserver(vtkCommand::ErrorEvent, m);
  f->SetTetsPerHex(4);
  EXPECT_EQ(f->GetTetsPerHex(), 6);
  EXPECT_EQ(m->Errors.size(), 1u);
  f->SetTetsPerHexToFive();
  EXPECT_EQ(f->GetTetsPerHex(), 5);
}

TEST(Tetrahedralize, AbortLeavesAnEmptyOutput)
{
  auto img = linearImage();
  vtkNew<tvTetrahedralize> f;
  vtkNew<Messages> m;
  m->observe(f);
  f->SetInputData(img);
  vtkNew<vtkCallbackCommand> abort;
  abort->SetCallback([](vtkObject* caller, unsigned long, void*, void*) {
    static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
  });
  f->AddObserver(vtkCommand::ProgressEvent, abort);
  f->Update();
  EXPECT_TRUE(m->Errors.empty());
  EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), 0);
}

// ------------------------------------------------------------------ structured, real data

TEST(Tetrahedralize, BluntFinCountsConformityVolume)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  auto sg = readPlot3D(f);
  ASSERT_EQ(sg->GetNumberOfCells(), 37479);
  checkStructuredSplit(sg, 5, 187395);
  checkStructuredSplit(sg, 6, 224874);
}

TEST(Tetrahedralize, PostCountsConformityVolume)
{
  std::string f = TV_REQUIRE_DATA("postxyz.bin");
  auto sg = readPlot3D(f, 153);
  ASSERT_EQ(sg->GetNumberOfCells(), 102675);
  ASSERT_NE(sg->GetPointData()->GetArray("IBlank"), nullptr); // AutoDetectFormat saw the IBlank
  checkStructuredSplit(sg, 5, 513375);
  checkStructuredSplit(sg, 6, 616050);
}

TEST(Tetrahedralize, BluntFinKernelValidation)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  auto sg = readPlot3D(f);
  auto r = tetrahedralize(sg, 6);
  tvKernelBridge::MeshBridge b;
  tvKernelBridge::makeMeshView(r.output, r.output->GetPointData()->GetScalars(), 0, b);
  EXPECT_TRUE(b.zeroCopyPoints);
  EXPECT_TRUE(b.zeroCopyTets);
  EXPECT_TRUE(b.zeroCopyScalars);
  const tetviz::ValidationReport rep = tetviz::validate(b.view);
  std::cout << rep.summary() << "\n";
  EXPECT_TRUE(rep.badIndexTets.empty());
  EXPECT_TRUE(rep.repeatedVertexTets.empty());
  EXPECT_TRUE(rep.nonManifoldFaces.empty());
  EXPECT_TRUE(rep.unusedPoints.empty());
  EXPECT_EQ(rep.boundaryFaces, 2 * 2 * (39 * 31 + 31 * 31 + 39 * 31));
  EXPECT_GT(rep.totalVolume, 0.0);
}
