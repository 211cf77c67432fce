// tvTetrahedralize on unstructured inputs: hand-built hex + wedge + pyramid +
// tets sharing faces and a permuted-id hexahedral block split conformingly,
// tets untouched (a tet grid passes through without a copy),
// lower-dimensional cells dropped with a warning.
#include "tvTestTetrahedralize.h"

#include "tvTestData.h"

#include "tvDatasetReader.h"

#include <vtkPointData.h>

#include <cmath>
#include <iostream>
#include <numeric>
#include <random>

using namespace tvtest::tetra;

// ------------------------------------------------------------------ unstructured

TEST(Tetrahedralize, MixedCellsSplitConformingly)
{
  for (bool lower : { false, true })
  {
    SCOPED_TRACE(lower ? "with a triangle and a vertex" : "3D cells only");
    auto ug = mixedGrid(lower);
    auto r = tetrahedralize(ug);
    ASSERT_TRUE(r.messages->Errors.empty());
    EXPECT_EQ(r.messages->Warnings.size(), lower ? 1u : 0u);
    vtkUnstructuredGrid* out = r.output;
    EXPECT_EQ(method(out), "cell-split");
    EXPECT_EQ(out->GetPoints(), ug->GetPoints());
    EXPECT_EQ(out->GetPointData()->GetScalars(), ug->GetPointData()->GetScalars());
    const auto tets = tetsOf(out);
    const FaceStats fs = faceStats(tets);
    EXPECT_EQ(fs.overShared, 0);
    EXPECT_EQ(fs.degenerate, 0);
    // hex 4 free quads (8), pyramid 3 free triangles, wedge 1 triangle + 2
    // quads (5), the two tets 3 each.
    EXPECT_EQ(fs.boundary, 8 + 3 + 5 + 3 + 3);
    EXPECT_EQ(4 * static_cast<Id>(tets.size()), fs.boundary + 2 * fs.internal);
    // Volume: hex 1 + pyramid 1/6 + wedge 1/2 + the two tets.
    vtkPoints* pts = out->GetPoints();
    const double t1 = std::abs(tetviz::signedVolume(point(pts, 1), point(pts, 9), point(pts, 5), point(pts, 11)));
    const double t2 = std::abs(tetviz::signedVolume(point(pts, 4), point(pts, 8), point(pts, 5), point(pts, 12)));
    double vol = 0.0;
    vtkIdTypeArray* src = sourceCells(out);
    auto* ci = vtkIntArray::SafeDownCast(out->GetCellData()->GetArray("cellIndex"));
    ASSERT_NE(ci, nullptr);
    for (std::size_t t = 0; t < tets.size(); ++t)
    {
      const double v = signedVolume(pts, tets[t]);
      const vtkIdType s = src->GetValue(static_cast<vtkIdType>(t));
      const int type = ug->GetCellType(s);
      EXPECT_EQ(ci->GetValue(static_cast<vtkIdType>(t)), 100 + s);
      if (type == VTK_TETRA)
      {
        // untouched: same ids in the same order
        vtkIdType n;
        const vtkIdType* p;
        ug->GetCellPoints(s, n, p);
        for (int k = 0; k < 4; ++k)
          EXPECT_EQ(tets[t][k], p[k]);
      }
      else
      {
        EXPECT_GT(v, 0.0) << "split tets are positive";
      }
      vol += std::abs(v);
    }
    EXPECT_NEAR(vol, 1.0 + 1.0 / 6.0 + 0.5 + t1 + t2, 1e-12);
    // Source order kept.
    for (vtkIdType t = 1; t < src->GetNumberOfValues(); ++t)
      EXPECT_LE(src->GetValue(t - 1), src->GetValue(t));
  }
}

TEST(Tetrahedralize, PermutedHexBlockConforming)
{
  // 3x3x3 affine hexahedra as VTK_HEXAHEDRON cells whose point ids are a
  // random permutation (fixed seed): the ordered triangulator's diagonals
  // depend on the ids only, so the split must still be conforming.
  const int n = 4; // points per side
  std::vector<vtkIdType> perm(n * n * n);
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 gen(12345);
  std::shuffle(perm.begin(), perm.end(), gen);
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        pts->SetPoint(perm[i + n * (j + n * k)], i + 0.25 * j, j + 0.1 * k, k - 0.2 * i);
  ug->SetPoints(pts);
  auto id = [&](int i, int j, int k) { return perm[i + n * (j + n * k)]; };
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
      {
        const vtkIdType h[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, h);
      }
  auto r = tetrahedralize(ug);
  ASSERT_TRUE(r.messages->Errors.empty());
  const auto tets = tetsOf(r.output);
  const FaceStats fs = faceStats(tets);
  EXPECT_EQ(fs.overShared, 0);
  EXPECT_EQ(fs.degenerate, 0);
  EXPECT_EQ(fs.boundary, 2 * 6 * 9);
  double vol = 0.0;
  for (const auto& t : tets)
  {
    const double v = signedVolume(r.output->GetPoints(), t);
    EXPECT_GT(v, 0.0);
    vol += v;
  }
  // det [[1,.25,0],[0,1,.1],[-.2,0,1]] = 1 - 0.25 * (0 + 0.02) = 0.995
  EXPECT_NEAR(vol, 27.0 * 0.995, 1e-12);
  std::cout << "  permuted hex block: " << tets.size() << " tets for 27 hexahedra\n";
}

TEST(Tetrahedralize, AllTetGridPassesThroughWithoutCopy)
{
  std::string f = TV_REQUIRE_DATA("tetraMesh.vtk");
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(f.c_str());
  reader->Update();
  auto* ug = vtkUnstructuredGrid::SafeDownCast(reader->GetOutput());
  ASSERT_NE(ug, nullptr);
  auto r = tetrahedralize(ug);
  EXPECT_EQ(method(r.output), "pass-through");
  EXPECT_EQ(r.output->GetNumberOfCells(), 160);
  EXPECT_EQ(r.output->GetPoints(), ug->GetPoints());
  EXPECT_EQ(r.output->GetCells(), ug->GetCells()); // the same connectivity object
  EXPECT_EQ(r.output->GetPointData()->GetScalars(), ug->GetPointData()->GetScalars());
  vtkIdTypeArray* src = sourceCells(r.output);
  ASSERT_NE(src, nullptr);
  for (vtkIdType t = 0; t < 160; ++t)
    EXPECT_EQ(src->GetValue(t), t);
  EXPECT_EQ(ug->GetCellData()->GetArray(tvTetrahedralize::SourceCellArrayName()), nullptr)
    << "the input is not modified";
}
