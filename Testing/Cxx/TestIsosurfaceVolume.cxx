// Isosurfaces inside the volume and Discontinuous Transfer Functions (issue 6,
// thesis chapter 4), end to end: tvProjectedTetrahedraMapper splitting the
// crossed tetrahedra on the fly against tvReferenceVolumeRenderer evaluating
// the DTF exactly, on the embedded C60 field (Data/c60.vti), the real
// Bucky.raw (a ramp, see shared/data) and Blunt Fin: isosurfaces (shaded,
// semi-transparent) in a volume, and a DTF with two jumps. The split
// rendering is within RMSE 1/255 of the reference; the trivial rendering
// (facet behind / in front of its tetrahedron, the DTF at the vertices of a
// tetrahedron crossed by a jump) is measured, printed and asserted worse.
// Plus tvDiscontinuousTransferFunction's evaluation and its VTK round trip.
#include "tvTestCamera.h"
#include "tvTestData.h"
#include "tvTestImages.h"
#include "tvTestMeshes.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#if __has_include("tvTetraSplit.h")
#include "tvTetraSplit.h"
#define TV_HAVE_TETRA_SPLIT 1
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace
{
using tvtest::diagonalOf;

void frameCamera(vtkCamera* cam, vtkDataSet* ds, double azimuth, double elevation, double zoom)
{
  double b[6];
  ds->GetBounds(b);
  tvtest::frameBounds(cam, b, azimuth, elevation, zoom); // the bounding sphere: half the diagonal
}

/// A volume property with low-opacity colour ramps over the range.
vtkSmartPointer<vtkVolumeProperty> volumeProperty(const double range[2], double unit, double opacityScale)
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> c;
  const double lo = range[0], w = range[1] - range[0];
  c->AddRGBPoint(lo, 0.1, 0.2, 0.8);
  c->AddRGBPoint(lo + 0.4 * w, 0.3, 0.8, 0.5);
  c->AddRGBPoint(lo + w, 0.9, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(lo, 0.0);
  o->AddPoint(lo + 0.15 * w, 0.05 * opacityScale);
  o->AddPoint(lo + 0.5 * w, 0.4 * opacityScale);
  o->AddPoint(lo + w, 0.8 * opacityScale);
  p->SetColor(c);
  p->SetScalarOpacity(o);
  p->SetScalarOpacityUnitDistance(unit);
  return p;
}

using Diff = tvtest::ImageDiff;

Diff compare(vtkImageData* a, vtkImageData* b) { return tvtest::compareRGBA8(a, b); }

void writePng(vtkImageData* img, const std::string& name)
{
  tvtest::writeRGBA8Png(img, tvtest::outputDir() + "/" + name + ".png");
}

struct Result
{
  Diff split, behind, front;
  vtkIdType crossed = 0, pieces = 0, triangles = 0, localViolations = 0;
};

/// The reference image of a view (written as NAME-reference.png when a name
/// is given).
vtkSmartPointer<tvReferenceVolumeRenderer> reference(vtkUnstructuredGrid* grid, vtkVolumeProperty* property,
  vtkCamera* camera, tvDiscontinuousTransferFunction* dtf, int size, const std::string& name = "")
{
  auto ref = vtkSmartPointer<tvReferenceVolumeRenderer>::New();
  ref->SetInputData(grid);
  ref->SetOpacityModelToAttenuation(); // this file's functions are attenuations (values up to 3)
  ref->SetCamera(camera);
  ref->SetVolumeProperty(property);
  ref->SetDiscontinuousTransferFunction(dtf);
  ref->SetSize(size, size);
  ref->Update();
  if (!name.empty())
    writePng(ref->GetOutput(), name + "-reference");
  return ref;
}

/// The embedded C60 field, 6 tets per voxel, and its scalar range.
vtkSmartPointer<vtkUnstructuredGrid> c60Grid(double range[2])
{
  auto ds = tvtest::readDataset(tvtest::embeddedData("c60.vti"));
  EXPECT_TRUE(ds);
  if (!ds)
    return nullptr;
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvtest::tetrahedralize(ds, 6);
  grid->GetPointData()->GetScalars()->GetRange(range);
  return grid;
}

/// Mapper in the three modes against the reference, for one DTF.
Result renderCase(const std::string& name, vtkUnstructuredGrid* grid, vtkVolumeProperty* property, vtkCamera* camera,
  tvDiscontinuousTransferFunction* dtf, int size = 256)
{
  Result r;
  auto ref = reference(grid, property, camera, dtf, size, name);
  vtkNew<tvProjectedTetrahedraMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetOpacityModelToAttenuation();
  mapper->SetDiscontinuousTransferFunction(dtf);
  // The centroid sort (the k-buffer repairs its local errors): fast to set
  // up on every mesh; the splitting is independent of the global sort.
  vtkNew<vtkCellCenterDepthSort> sort;
  mapper->SetVisibilitySort(sort);
  mapper->SetOrderRepair(64);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(property);
  const int modes[3] = { tvProjectedTetrahedraMapper::SPLIT, tvProjectedTetrahedraMapper::TRIVIAL_FACET_BEHIND,
    tvProjectedTetrahedraMapper::TRIVIAL_FACET_IN_FRONT };
  const char* names[3] = { "split", "trivial-behind", "trivial-front" };
  Diff* out[3] = { &r.split, &r.behind, &r.front };
  double seconds[3] = { 0, 0, 0 };
  for (int m = 0; m < 3; ++m)
  {
    mapper->SetDiscontinuityRendering(modes[m]);
    vtkNew<vtkImageData> img;
    EXPECT_EQ(mapper->RenderToImage(camera, vol, size, size, img), 1);
    writePng(img, name + "-" + names[m]);
    *out[m] = compare(img, ref->GetOutput());
    seconds[m] = mapper->GetLastRenderTime();
    if (m == 0)
    {
      r.crossed = mapper->GetLastNumberOfTetrahedraCrossed();
      r.pieces = mapper->GetLastNumberOfSplitPieces();
      r.triangles = mapper->GetLastNumberOfIsosurfaceTriangles();
      r.localViolations = mapper->GetLastNumberOfLocalOrderViolations();
    }
  }
  const vtkIdType violations = mapper->GetLastNumberOfOrderViolations();
  std::printf("%s %dx%d, %lld tets: %lld crossed -> %lld pieces, %lld isosurface triangles; RMSE vs reference: "
              "split %.3f/255 (max %.0f/255, %.3f s), trivial facet behind %.3f/255 (%.3f s), in front %.3f/255; "
              "reference %.2f s; %lld order violations of the global sort\n",
    name.c_str(), size, size, static_cast<long long>(grid->GetNumberOfCells()), static_cast<long long>(r.crossed),
    static_cast<long long>(r.pieces), static_cast<long long>(r.triangles), 255 * r.split.rmse, 255 * r.split.maxErr,
    seconds[0], 255 * r.behind.rmse, seconds[1], 255 * r.front.rmse, ref->GetLastRenderTime(),
    static_cast<long long>(violations));
  return r;
}

/// `margin`: how much worse the trivial rendering must at least be (a
/// facet misplaced inside its own tet costs little where the cells are thin
/// and the volume transparent; a jump applied at the vertices costs a lot).
void expectGood(const Result& r, double margin)
{
  EXPECT_GT(r.split.covered, 5000);
  EXPECT_LE(r.split.rmse, 1.0 / 255);
  EXPECT_GT(r.crossed, 0);
  EXPECT_GT(r.pieces, r.crossed);
  EXPECT_EQ(r.localViolations, 0);
  // The trivial rendering is measurably worse.
  EXPECT_GT(r.behind.rmse, r.split.rmse + margin);
  EXPECT_GT(r.front.rmse, r.split.rmse + margin);
}

/// Isosurfaces at fractions of the range, shaded, semi-transparent.
vtkSmartPointer<tvDiscontinuousTransferFunction> isosurfaces(const double range[2], double f1, double f2)
{
  auto d = vtkSmartPointer<tvDiscontinuousTransferFunction>::New();
  const double w = range[1] - range[0];
  d->AddIsosurface(range[0] + f1 * w, 0.95, 0.85, 0.3, 0.55);
  d->AddIsosurface(range[0] + f2 * w, 0.9, 0.2, 0.2, 0.8);
  d->ShadingOn();
  d->SetSpecular(0.15);
  return d;
}

/// A DTF with two jumps (the opacity and colour change sharply) and a
/// surface on the second one.
vtkSmartPointer<tvDiscontinuousTransferFunction> twoJumps(const double range[2], double f1, double f2, double opacity)
{
  auto d = vtkSmartPointer<tvDiscontinuousTransferFunction>::New();
  const double w = range[1] - range[0];
  const double l1[4] = { 0.1, 0.3, 0.9, 0.02 * opacity }, r1[4] = { 1.0, 0.8, 0.1, 0.6 * opacity };
  d->AddJump(range[0] + f1 * w, l1, r1);
  const double l2[4] = { 0.9, 0.5, 0.1, 0.9 * opacity }, v2[4] = { 1.0, 1.0, 1.0, 0.5 },
               r2[4] = { 0.2, 0.9, 0.3, 0.05 * opacity };
  d->AddDiscontinuity(range[0] + f2 * w, l2, v2, r2);
  return d;
}
} // namespace

TEST(IsosurfaceVolume, DiscontinuousTransferFunctionObject)
{
  vtkNew<tvDiscontinuousTransferFunction> d;
  d->AddBaseColor(0.0, 0.0, 0.0, 1.0);
  d->AddBaseColor(1.0, 1.0, 0.0, 0.0);
  d->AddBaseOpacity(0.0, 0.0);
  d->AddBaseOpacity(1.0, 2.0);
  const double l[4] = { 0.2, 0.2, 0.2, 0.1 }, v[4] = { 1, 1, 1, 0.5 }, r[4] = { 0.8, 0.1, 0.1, 3.0 };
  d->AddDiscontinuity(0.5, l, v, r);
  d->AddIsosurface(0.25, 0.0, 1.0, 0.0, 1.0);
  ASSERT_EQ(d->GetNumberOfDiscontinuities(), 2);
  EXPECT_EQ(d->GetDiscontinuityValue(0), 0.25);
  double q[4];
  ASSERT_EQ(d->GetValue(0.5, q), 1);
  EXPECT_EQ(q[3], 0.5);
  d->GetLeftLimit(0.5, q);
  EXPECT_EQ(q[3], 0.1);
  d->GetRightLimit(0.5, q);
  EXPECT_EQ(q[3], 3.0);
  d->GetValue(0.75, q); // halfway from the right limit (3.0) to the base node (2.0)
  EXPECT_NEAR(q[3], 2.5, 1e-12);
  double il[4], iv[4], ir[4];
  ASSERT_EQ(d->GetDiscontinuity(0, il, iv, ir), 1);
  EXPECT_NEAR(il[3], 0.5, 1e-12); // an isosurface's limits are the base's
  EXPECT_NEAR(ir[0], 0.25, 1e-12);
  EXPECT_EQ(iv[1], 1.0);
  // Round trip through VTK's functions (jumps as close node pairs).
  vtkNew<vtkColorTransferFunction> c;
  vtkNew<vtkPiecewiseFunction> o;
  d->SetJumpWidth(1e-6);
  ASSERT_EQ(d->ConvertToVTK(c, o), 1);
  EXPECT_NEAR(o->GetValue(0.5 - 0.5e-6), 0.1, 1e-5);
  EXPECT_NEAR(o->GetValue(0.5 + 0.5e-6), 3.0, 1e-5);
  vtkNew<tvDiscontinuousTransferFunction> back;
  ASSERT_EQ(back->BuildFromVTK(c, o, 1e-5), 1);
  ASSERT_EQ(back->GetNumberOfDiscontinuities(), 2);
  EXPECT_NEAR(back->GetDiscontinuityValue(1), 0.5, 1e-12);
  for (double x : { 0.1, 0.4, 0.6, 0.9 })
  {
    double a[4], b[4];
    d->GetValue(x, a);
    back->GetValue(x, b);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(a[k], b[k], 1e-5) << "x " << x << " channel " << k;
  }
  back->GetRightLimit(0.5, q);
  EXPECT_NEAR(q[3], 3.0, 1e-12);
}

TEST(IsosurfaceVolume, EmbeddedC60)
{
  double range[2];
  vtkSmartPointer<vtkUnstructuredGrid> grid = c60Grid(range);
  ASSERT_TRUE(grid);
  auto property = volumeProperty(range, diagonalOf(grid) / 25, 1.0);
  vtkNew<vtkCamera> cam;
  frameCamera(cam, grid, 20, 35, 1.2);
  expectGood(renderCase("c60-iso", grid, property, cam, isosurfaces(range, 0.27, 0.5)), 0.1 / 255);
  expectGood(renderCase("c60-dtf", grid, property, cam, twoJumps(range, 0.2, 0.45, 1.0)), 2.0 / 255);
}

TEST(IsosurfaceVolume, BuckyBall)
{
  // The shared Bucky.raw holds a linear ramp (see shared/data/README.md and
  // Data/README.md): planar isosurfaces crossing every column of cells.
  std::string f = TV_REQUIRE_DATA("Bucky.raw");
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvtest::tetMesh(f, 6);
  ASSERT_TRUE(grid);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  auto property = volumeProperty(range, diagonalOf(grid) / 30, 1.0);
  vtkNew<vtkCamera> cam;
  frameCamera(cam, grid, -25, 30, 1.3);
  expectGood(renderCase("bucky-iso", grid, property, cam, isosurfaces(range, 0.15, 0.3)), 0.1 / 255);
  expectGood(renderCase("bucky-dtf", grid, property, cam, twoJumps(range, 0.27, 0.6, 1.0)), 2.0 / 255);
}

TEST(IsosurfaceVolume, BluntFin)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvtest::tetMesh(f, 6);
  ASSERT_TRUE(grid);
  ASSERT_EQ(grid->GetNumberOfCells(), 224874);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  auto property = volumeProperty(range, diagonalOf(grid) / 40, 1.0);
  vtkNew<vtkCamera> cam;
  frameCamera(cam, grid, 30, 20, 1.2);
  expectGood(renderCase("bluntfin-iso", grid, property, cam, isosurfaces(range, 0.1, 0.4)), 0.1 / 255);
  expectGood(renderCase("bluntfin-dtf", grid, property, cam, twoJumps(range, 0.15, 0.35, 1.0)), 2.0 / 255);
}

TEST(IsosurfaceVolume, VertexColorsWithC1Splitting)
{
  // Thesis 4.3 / 4.3.1 on the embedded C60 field: colours taken at the
  // vertices (VERTEX_COLORS) lose the kinks of the transfer function inside
  // a tetrahedron; splitting the tetrahedra of largest colour error Q at
  // their worst breakpoint, within a budget, brings the image towards the
  // reference, the more the larger the budget.
  double range[2];
  vtkSmartPointer<vtkUnstructuredGrid> grid = c60Grid(range);
  ASSERT_TRUE(grid);
  auto property = volumeProperty(range, diagonalOf(grid) / 25, 3.0);
  vtkNew<vtkCamera> cam;
  frameCamera(cam, grid, 20, 35, 1.2);
  auto dtf = twoJumps(range, 0.2, 0.45, 1.0);
  const int size = 192;
  auto ref = reference(grid, property, cam, dtf, size);
  vtkNew<tvProjectedTetrahedraMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetOpacityModelToAttenuation();
  mapper->SetDiscontinuousTransferFunction(dtf);
  vtkNew<vtkCellCenterDepthSort> sort;
  mapper->SetVisibilitySort(sort);
  mapper->SetOrderRepair(64);
  mapper->SetDiscontinuityRenderingToVertexColors();
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(property);
  auto run = [&](double threshold, vtkIdType budget, const char* png) {
    mapper->SetC1Threshold(threshold);
    mapper->SetC1Budget(budget);
    vtkNew<vtkImageData> img;
    EXPECT_EQ(mapper->RenderToImage(cam, vol, size, size, img), 1);
    writePng(img, png);
    return compare(img, ref->GetOutput());
  };
  const Diff none = run(-1.0, -1, "c60-vertex-colors");
  EXPECT_EQ(mapper->GetLastNumberOfC1Split(), 0);
  const Diff all = run(0.0, -1, "c60-vertex-colors-c1-all");
  const vtkIdType candidates = mapper->GetLastNumberOfC1Candidates();
  ASSERT_GT(candidates, 1000);
  EXPECT_EQ(mapper->GetLastNumberOfC1Split(), candidates);
  const double maxQ = mapper->GetLastMaximumColorError();
  const Diff quarter = run(0.0, candidates / 4, "c60-vertex-colors-c1-quarter");
  EXPECT_EQ(mapper->GetLastNumberOfC1Split(), candidates / 4);
  EXPECT_EQ(mapper->GetLastNumberOfC1Candidates(), candidates);
  // The threshold alone: only the tets with Q above a tenth of the largest.
  const Diff tenth = run(0.1 * maxQ, -1, "c60-vertex-colors-c1-tenth");
  const vtkIdType aboveTenth = mapper->GetLastNumberOfC1Candidates();
  EXPECT_LT(aboveTenth, candidates);
  EXPECT_EQ(mapper->GetLastNumberOfC1Split(), aboveTenth);
  mapper->SetDiscontinuityRenderingToSplit();
  const Diff exact = run(-1.0, -1, "c60-split-exact");
  std::printf("c60 %dx%d vertex colours, RMSE vs reference: %.3f/255 (max %.0f/255) without C1 splitting; "
              "%.3f/255 with the %lld worst of %lld tets split; %.3f/255 with the %lld above Q %.3f; %.3f/255 "
              "(max %.0f/255) with all split; the exact split mode %.3f/255\n",
    size, size, 255 * none.rmse, 255 * none.maxErr, 255 * quarter.rmse, static_cast<long long>(candidates / 4),
    static_cast<long long>(candidates), 255 * tenth.rmse, static_cast<long long>(aboveTenth), 0.1 * maxQ,
    255 * all.rmse, 255 * all.maxErr, 255 * exact.rmse);
  EXPECT_GT(none.rmse, 2 * all.rmse);
  EXPECT_LT(quarter.rmse, none.rmse);
  EXPECT_GT(quarter.rmse, all.rmse);
  EXPECT_LT(tenth.rmse, none.rmse);
  EXPECT_LE(exact.rmse, 1.0 / 255);
}

#ifdef TV_HAVE_TETRA_SPLIT
TEST(IsosurfaceVolume, OnTheFlySplitEqualsTheExplicitlySplitMesh)
{
  // The mapper splitting on the fly, and tvTetraSplit's explicitly split
  // mesh (cut at the same values) rendered by the same mapper: in the split
  // mesh no tetrahedron is crossed inside any more (the values lie on piece
  // vertices and faces), so every piece is rendered as a plain tetrahedron
  // with its block's function; the surfaces are composited where the rays
  // reach them on the pieces' faces.
  auto ds = tvtest::readDataset(tvtest::embeddedData("c60.vti"));
  ASSERT_TRUE(ds);
  vtkSmartPointer<vtkUnstructuredGrid> grid = tvtest::tetrahedralize(ds, 6);
  // Double scalars, so that the split mesh's new points carry the values
  // exactly (float32 would round them off the discontinuities).
  {
    vtkNew<vtkDoubleArray> d;
    d->DeepCopy(grid->GetPointData()->GetScalars());
    d->SetName("density");
    grid->GetPointData()->SetScalars(d);
  }
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  auto property = volumeProperty(range, diagonalOf(grid) / 25, 1.0);
  vtkNew<vtkCamera> cam;
  frameCamera(cam, grid, 20, 35, 1.2);
  auto dtf = twoJumps(range, 0.2, 0.45, 1.0);
  // Unshaded: the vertex gradients of the split mesh are not those of the
  // original one (its new points average the pieces around them).
  dtf->AddIsosurface(range[0] + 0.7 * (range[1] - range[0]), 0.9, 0.2, 0.2, 0.8);

  vtkNew<tvTetraSplit> split;
  split->SetInputData(grid);
  for (int i = 0; i < dtf->GetNumberOfDiscontinuities(); ++i)
    split->SetValue(i, dtf->GetDiscontinuityValue(i));
  split->GenerateFacetsOff();
  split->Update();
  vtkUnstructuredGrid* pieces = split->GetSplitOutput();
  ASSERT_GT(pieces->GetNumberOfCells(), grid->GetNumberOfCells());

  auto render = [&](vtkUnstructuredGrid* g, vtkImageData* img, tvProjectedTetrahedraMapper* m) {
    m->SetInputData(g);
    m->SetOpacityModelToAttenuation();
    m->SetDiscontinuousTransferFunction(dtf);
    vtkNew<vtkCellCenterDepthSort> sort;
    m->SetVisibilitySort(sort);
    m->SetOrderRepair(64);
    vtkNew<vtkVolume> vol;
    vol->SetMapper(m);
    vol->SetProperty(property);
    EXPECT_EQ(m->RenderToImage(cam, vol, 256, 256, img), 1);
    EXPECT_EQ(m->GetLastNumberOfOrderViolations(), 0);
  };
  vtkNew<vtkImageData> onTheFly, explicitMesh;
  vtkNew<tvProjectedTetrahedraMapper> m1, m2;
  render(grid, onTheFly, m1);
  render(pieces, explicitMesh, m2);
  // On the split mesh the only "crossed" tets are the pieces that end on a
  // value (each gives one piece, no interior crossing).
  EXPECT_EQ(m2->GetLastNumberOfSplitPieces(), m2->GetLastNumberOfTetrahedraCrossed());
  const Diff d = compare(onTheFly, explicitMesh);
  auto* fa = vtkFloatArray::SafeDownCast(onTheFly->GetPointData()->GetArray("RGBA"));
  auto* fb = vtkFloatArray::SafeDownCast(explicitMesh->GetPointData()->GetArray("RGBA"));
  double maxFloat = 0;
  for (vtkIdType k = 0; k < fa->GetNumberOfValues(); ++k)
    maxFloat = std::max(maxFloat, std::fabs(double(fa->GetValue(k)) - double(fb->GetValue(k))));
  std::printf("on the fly (%lld tets, %lld crossed -> %lld pieces) vs tvTetraSplit (%lld tets): rmse %.4f/255, "
              "max %.0f/255, max float difference %.2e\n",
    static_cast<long long>(grid->GetNumberOfCells()), static_cast<long long>(m1->GetLastNumberOfTetrahedraCrossed()),
    static_cast<long long>(m1->GetLastNumberOfSplitPieces()), static_cast<long long>(pieces->GetNumberOfCells()),
    255 * d.rmse, 255 * d.maxErr, maxFloat);
  EXPECT_GT(d.covered, 10000);
  EXPECT_LE(d.rmse, 0.05 / 255);
  EXPECT_LE(d.maxErr, 1.0 / 255);
}
#endif
