// Direct volume rendering end to end (issue 5): tvProjectedTetrahedraMapper
// against tvReferenceVolumeRenderer on an analytic dataset, Blunt Fin
// (6 tets per hexahedron), BuckyBall and Post at 256x256 (RMSE <= 1/255 and
// max error <= 4/255 on the 8-bit channels; comparison images written to the
// test output folder); the same bytes with 1 and 2 threads; the camera inside
// the mesh; an opacity peak between colour nodes; a low-opacity long path;
// non-tetrahedral cells and bad input; and the in-window path under X (the
// image drawn in a render window equals the offscreen image composited over
// the opaque geometry, clipped by its depth buffer; plus a regression image
// compared with vtkImageDifference).
#include "tvTestCamera.h"
#include "tvTestData.h"
#include "tvTestImages.h"
#include "tvTestMeshes.h"
#include "tvTestMessages.h"

#include "tvPowerDiagramSort.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"
#include "tvTetrahedralize.h"

#include <vtkActor.h>
#include <vtkAppendFilter.h>
#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace
{
using tvtest::Messages;

bool warned(const Messages& m, const std::string& what)
{
  for (const auto& w : m.Warnings)
    if (w.find(what) != std::string::npos)
      return true;
  return false;
}

/// A camera looking at `bounds` from (azimuth, elevation) degrees, the
/// bounding sphere filling the view scaled by `zoom`.
void frame(vtkCamera* cam, const double b[6], double azimuth, double elevation, double zoom = 1.0)
{
  const double r = tvtest::boundsRadius(b);
  tvtest::frameBounds(cam, b, azimuth, elevation, zoom, r);
  cam->SetParallelScale(r / zoom);
  cam->SetClippingRange(0.01 * r, 100 * r);
}

/// A property with colour and opacity nodes at the given scalars (fractions
/// of the range), colours from blue to white to red.
vtkSmartPointer<vtkVolumeProperty> makeProperty(const double range[2], double unitDistance,
  const std::vector<std::pair<double, double>>& opacity)
{
  vtkNew<vtkColorTransferFunction> c;
  const double lo = range[0], w = range[1] - range[0];
  c->AddRGBPoint(lo, 0.05, 0.2, 0.9);
  c->AddRGBPoint(lo + 0.35 * w, 0.2, 0.9, 0.6);
  c->AddRGBPoint(lo + 0.6 * w, 1.0, 0.95, 0.8);
  c->AddRGBPoint(lo + w, 0.9, 0.15, 0.05);
  vtkNew<vtkPiecewiseFunction> o;
  for (const auto& n : opacity)
    o->AddPoint(lo + n.first * w, n.second);
  return tvtest::linearProperty(c, o, unitDistance);
}

double diagonal(vtkDataSet* ds) { return tvtest::diagonalOf(ds); }

using Diff = tvtest::ImageDiff;

/// 8-bit RGBA difference of two images made by the renderers ("RGBA8").
Diff compare(vtkImageData* a, vtkImageData* b) { return tvtest::compareRGBA8(a, b); }

/// Writes the image composited over black, and a difference image (x16).
void writeImages(const std::string& name, vtkImageData* pt, vtkImageData* ref)
{
  auto toPng = [](vtkImageData* img, const std::string& file) { tvtest::writeRGBA8Png(img, file); };
  const std::string dir = tvtest::outputDir();
  toPng(pt, dir + "/" + name + "-pt.png");
  toPng(ref, dir + "/" + name + "-reference.png");
  vtkNew<vtkImageData> diff;
  int dims[3];
  pt->GetDimensions(dims);
  diff->SetDimensions(dims[0], dims[1], 1);
  diff->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* qa = vtkUnsignedCharArray::SafeDownCast(pt->GetPointData()->GetArray("RGBA8"));
  auto* qb = vtkUnsignedCharArray::SafeDownCast(ref->GetPointData()->GetArray("RGBA8"));
  auto* out = static_cast<unsigned char*>(diff->GetScalarPointer());
  for (vtkIdType p = 0; p < qa->GetNumberOfTuples(); ++p)
  {
    int e = 0;
    for (int c = 0; c < 4; ++c)
      e = std::max(e, std::abs(int(qa->GetValue(4 * p + c)) - int(qb->GetValue(4 * p + c))));
    out[3 * p + 0] = static_cast<unsigned char>(std::min(255, 16 * e));
    out[3 * p + 1] = static_cast<unsigned char>(qb->GetValue(4 * p + 3) / 4);
    out[3 * p + 2] = 0;
  }
  vtkNew<vtkPNGWriter> w;
  w->SetFileName((dir + "/" + name + "-diff.png").c_str());
  w->SetInputData(diff);
  w->Write();
}

struct Scene
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkSmartPointer<vtkVolumeProperty> property;
  vtkSmartPointer<vtkCamera> camera;
  bool attenuation = false; // OpacityModel ATTENUATION (tau = a / u) on both renderers
};

/// Renders with the mapper (offscreen) and the reference; returns the
/// difference after writing the images.
Diff renderBoth(const std::string& name, const Scene& s, int size, tvProjectedTetrahedraMapper* mapper = nullptr,
  vtkSmartPointer<vtkImageData>* ptOut = nullptr)
{
  vtkSmartPointer<tvProjectedTetrahedraMapper> m = mapper;
  if (!m)
    m = vtkSmartPointer<tvProjectedTetrahedraMapper>::New();
  m->SetInputData(s.grid);
  m->SetOpacityModel(s.attenuation ? tvProjectedTetrahedraMapper::ATTENUATION : tvProjectedTetrahedraMapper::ACCUMULATED);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  vtkNew<vtkImageData> pt;
  EXPECT_EQ(m->RenderToImage(s.camera, vol, size, size, pt), 1);
  vtkNew<tvReferenceVolumeRenderer> ref;
  ref->SetInputData(s.grid);
  ref->SetCamera(s.camera);
  ref->SetVolumeProperty(s.property);
  ref->SetOpacityModel(s.attenuation ? tvReferenceVolumeRenderer::ATTENUATION : tvReferenceVolumeRenderer::ACCUMULATED);
  ref->SetSize(size, size);
  ref->Update();
  writeImages(name, pt, ref->GetOutput());
  const Diff d = compare(pt, ref->GetOutput());
  std::printf("%s %dx%d: PT %.3f s (sort %.3f s, %lld fragments, %lld order violations on %lld px), "
              "reference %.2f s; rmse %.3f/255 (covered %.3f/255), max %.0f/255, >2/255 %.3f%% of %lld covered px\n",
    name.c_str(), size, size, m->GetLastRenderTime(), m->GetLastSortTime(),
    static_cast<long long>(m->GetLastNumberOfFragments()), static_cast<long long>(m->GetLastNumberOfOrderViolations()),
    static_cast<long long>(m->GetLastNumberOfPixelsWithViolations()), ref->GetLastRenderTime(), 255 * d.rmse,
    255 * d.rmseCovered, 255 * d.maxErr, 100 * d.above2, static_cast<long long>(d.covered));
  if (ptOut)
  {
    *ptOut = vtkSmartPointer<vtkImageData>::New();
    (*ptOut)->DeepCopy(pt);
  }
  return d;
}


Scene analyticScene()
{
  Scene s;
  s.grid = tvtest::analyticGrid();
  double range[2];
  s.grid->GetPointData()->GetScalars()->GetRange(range);
  s.property = makeProperty(range, 0.15, { { 0.0, 0.0 }, { 0.2, 0.6 }, { 0.35, 0.05 }, { 0.6, 0.9 }, { 0.75, 0.1 }, { 1.0, 1.0 } });
  s.camera = vtkSmartPointer<vtkCamera>::New();
  double b[6];
  s.grid->GetBounds(b);
  frame(s.camera, b, 35, 25, 1.1);
  return s;
}
} // namespace

TEST(VolumeRendering, AnalyticDatasetMatchesReference)
{
  const Scene s = analyticScene();
  const Diff d = renderBoth("analytic", s, 256);
  EXPECT_LE(d.rmse, 1.0 / 255);
  EXPECT_LE(d.rmseCovered, 1.0 / 255);
  EXPECT_LE(d.maxErr, 4.0 / 255);
  EXPECT_GT(d.covered, 20000);
  // Parallel projection too.
  Scene p = s;
  p.camera = vtkSmartPointer<vtkCamera>::New();
  p.camera->DeepCopy(s.camera);
  p.camera->ParallelProjectionOn();
  const Diff dp = renderBoth("analytic-parallel", p, 256);
  EXPECT_LE(dp.rmseCovered, 1.0 / 255);
  EXPECT_LE(dp.maxErr, 4.0 / 255);
}

/// A real-data scene: the grid's scalar range mapped by the opacity nodes
/// (relative positions), unit distance diagonal / unitDivisor, camera framed
/// at (azimuth, elevation, zoom); rendered at 256^2 by the mapper and the
/// reference, which must agree.
void expectMatchesReference(const char* name, Scene& s, double unitDivisor,
  const std::vector<std::pair<double, double>>& opacity, double azimuth, double elevation, double zoom)
{
  double range[2];
  s.grid->GetPointData()->GetScalars()->GetRange(range);
  s.property = makeProperty(range, diagonal(s.grid) / unitDivisor, opacity);
  s.camera = vtkSmartPointer<vtkCamera>::New();
  double b[6];
  s.grid->GetBounds(b);
  frame(s.camera, b, azimuth, elevation, zoom);
  const Diff d = renderBoth(name, s, 256);
  EXPECT_LE(d.rmse, 1.0 / 255);
  EXPECT_LE(d.maxErr, 4.0 / 255);
  EXPECT_GT(d.covered, 10000);
}

TEST(VolumeRendering, BluntFinMatchesReference)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  Scene s;
  s.grid = tvtest::tetMesh(f, 6);
  ASSERT_TRUE(s.grid);
  ASSERT_EQ(s.grid->GetNumberOfCells(), 224874);
  expectMatchesReference("bluntfin", s, 40, { { 0.0, 0.0 }, { 0.12, 0.02 }, { 0.2, 0.25 }, { 0.3, 0.05 }, { 0.55, 0.6 }, { 1.0, 0.9 } }, 30, 20, 1.2);
}

TEST(VolumeRendering, BuckyBallMatchesReference)
{
  std::string f = TV_REQUIRE_DATA("Bucky.raw");
  Scene s;
  s.attenuation = true; // written for tau = a / u (a node of 1.0)
  s.grid = tvtest::tetMesh(f, 6);
  ASSERT_TRUE(s.grid);
  expectMatchesReference("bucky", s, 30, { { 0.0, 0.0 }, { 0.25, 0.0 }, { 0.4, 0.3 }, { 0.5, 0.02 }, { 0.7, 0.7 }, { 1.0, 1.0 } }, -25, 30, 1.3);
}

TEST(VolumeRendering, EmbeddedC60MatchesReference)
{
  // The embedded synthetic C60 density (Data/c60.vti; the shared Bucky.raw
  // holds a linear ramp, not the C60 density).
  auto ds = tvtest::readDataset(tvtest::embeddedData("c60.vti"));
  ASSERT_TRUE(ds);
  Scene s;
  s.grid = tvtest::tetrahedralize(ds, 6);
  expectMatchesReference("c60", s, 25, { { 0.0, 0.0 }, { 0.2, 0.0 }, { 0.35, 0.4 }, { 0.5, 0.05 }, { 0.75, 0.8 }, { 1.0, 1.0 } }, 20, 35, 1.2);
}

TEST(VolumeRendering, PostMatchesReference)
{
  std::string f = TV_REQUIRE_DATA("postxyz.bin");
  Scene s;
  s.grid = tvtest::tetMesh(f, 6, 153); // velocity magnitude
  ASSERT_TRUE(s.grid);
  ASSERT_EQ(s.grid->GetNumberOfCells(), 616050);
  expectMatchesReference("post", s, 30, { { 0.0, 0.0 }, { 0.15, 0.0 }, { 0.3, 0.15 }, { 0.45, 0.02 }, { 0.7, 0.5 }, { 1.0, 0.8 } }, 40, 25, 1.1);
}

TEST(VolumeRendering, SameBytesWithOneAndTwoThreads)
{
  const Scene s = analyticScene();
  vtkSmartPointer<vtkImageData> a, b;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    vtkNew<tvProjectedTetrahedraMapper> m;
    m->SetInputData(s.grid);
    vtkNew<vtkVolume> vol;
    vol->SetMapper(m);
    vol->SetProperty(s.property);
    a = vtkSmartPointer<vtkImageData>::New();
    ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, a), 1);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    vtkNew<tvProjectedTetrahedraMapper> m;
    m->SetInputData(s.grid);
    vtkNew<vtkVolume> vol;
    vol->SetMapper(m);
    vol->SetProperty(s.property);
    b = vtkSmartPointer<vtkImageData>::New();
    ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, b), 1);
  }
  auto* fa = vtkFloatArray::SafeDownCast(a->GetPointData()->GetArray("RGBA"));
  auto* fb = vtkFloatArray::SafeDownCast(b->GetPointData()->GetArray("RGBA"));
  ASSERT_TRUE(fa && fb);
  ASSERT_EQ(fa->GetNumberOfValues(), fb->GetNumberOfValues());
  EXPECT_EQ(std::memcmp(fa->GetPointer(0), fb->GetPointer(0), sizeof(float) * fa->GetNumberOfValues()), 0);
}

TEST(VolumeRendering, RedrawOfTheSameViewReusesTheProjection)
{
  // ReuseProjection (default on): the second frame of the same view reuses
  // the projection pass and gives the same bytes; off, or after the camera
  // moved, the frame projects again.
  Scene s = analyticScene();
  vtkNew<tvProjectedTetrahedraMapper> m;
  // MPVO without the background lifting: the same order every frame (the
  // default sort switches to the power order once its lifting is done, a new
  // order that projects again)
  vtkNew<tvPowerDiagramSort> sort;
  sort->SetMethod(tvPowerDiagramSort::MPVO);
  sort->BackgroundLiftingOff();
  m->SetVisibilitySort(sort);
  m->SetInputData(s.grid);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  EXPECT_EQ(m->GetReuseProjection(), 1);
  auto bytesOf = [](vtkImageData* img) {
    auto* f = vtkFloatArray::SafeDownCast(img->GetPointData()->GetArray("RGBA"));
    return f ? std::vector<float>(f->GetPointer(0), f->GetPointer(0) + f->GetNumberOfValues()) : std::vector<float>();
  };
  vtkNew<vtkImageData> a, b, c, d;
  ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, a), 1);
  EXPECT_EQ(m->GetLastProjectionReused(), 0);
  ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, b), 1);
  EXPECT_EQ(m->GetLastProjectionReused(), 1);
  // The kernel's steps of the reused frame: no projection, no binning; the
  // four within the kernel's time (LastRenderTime also holds the call).
  EXPECT_EQ(m->GetLastProjectionTime(), 0.0);
  EXPECT_EQ(m->GetLastBinningTime(), 0.0);
  EXPECT_GT(m->GetLastTileTime(), 0.0);
  EXPECT_LE(m->GetLastSetupTime() + m->GetLastTileTime(), m->GetLastRenderTime());
  m->ReuseProjectionOff();
  ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, c), 1);
  EXPECT_EQ(m->GetLastProjectionReused(), 0);
  EXPECT_GT(m->GetLastProjectionTime(), 0.0);
  EXPECT_GT(m->GetLastBinningTime(), 0.0);
  EXPECT_LE(m->GetLastSetupTime() + m->GetLastProjectionTime() + m->GetLastBinningTime() + m->GetLastTileTime(),
    m->GetLastRenderTime());
  const std::vector<float> fa = bytesOf(a), fb = bytesOf(b), fc = bytesOf(c);
  ASSERT_FALSE(fa.empty());
  EXPECT_EQ(fa.size(), fb.size());
  EXPECT_TRUE(std::memcmp(fa.data(), fb.data(), sizeof(float) * fa.size()) == 0);
  EXPECT_TRUE(fc.size() == fa.size() && std::memcmp(fa.data(), fc.data(), sizeof(float) * fa.size()) == 0);
  m->ReuseProjectionOn();
  s.camera->Azimuth(5.0);
  ASSERT_EQ(m->RenderToImage(s.camera, vol, 200, 160, d), 1);
  EXPECT_EQ(m->GetLastProjectionReused(), 0);
  const std::vector<float> fd = bytesOf(d);
  ASSERT_EQ(fd.size(), fa.size());
  EXPECT_FALSE(std::memcmp(fa.data(), fd.data(), sizeof(float) * fa.size()) == 0);
}

TEST(VolumeRendering, CameraInsideTheMesh)
{
  Scene s = analyticScene();
  s.camera = vtkSmartPointer<vtkCamera>::New();
  s.camera->SetPosition(0.45, 0.4, 0.5);
  s.camera->SetFocalPoint(1.0, 0.7, 0.6);
  s.camera->SetViewUp(0, 0, 1);
  s.camera->SetViewAngle(70);
  vtkNew<tvProjectedTetrahedraMapper> m;
  vtkSmartPointer<vtkImageData> pt;
  const Diff d = renderBoth("inside", s, 160, m, &pt);
  EXPECT_LE(d.rmseCovered, 1.0 / 255);
  EXPECT_LE(d.maxErr, 4.0 / 255);
  EXPECT_GT(m->GetLastNumberOfTetrahedraClipped(), 0);
  // Every pixel sees some volume.
  auto* q = vtkUnsignedCharArray::SafeDownCast(pt->GetPointData()->GetArray("RGBA8"));
  vtkIdType empty = 0;
  for (vtkIdType p = 0; p < q->GetNumberOfTuples(); ++p)
    empty += q->GetValue(4 * p + 3) == 0;
  EXPECT_EQ(empty, 0);
}

TEST(VolumeRendering, OpacityPeakBetweenColourNodes)
{
  // Colour nodes only at the ends of the range, opacity peaks between them
  // (VTK's integrators ignore these: their images are black).
  Scene s = analyticScene();
  s.attenuation = true; // opacities 2.0 and 1.5: attenuations
  double range[2];
  s.grid->GetPointData()->GetScalars()->GetRange(range);
  s.property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(range[0], 1, 0.2, 0);
  c->AddRGBPoint(range[1], 0, 0.4, 1);
  vtkNew<vtkPiecewiseFunction> o;
  const double w = range[1] - range[0];
  o->AddPoint(range[0], 0);
  o->AddPoint(range[0] + 0.3 * w, 2.0);
  o->AddPoint(range[0] + 0.45 * w, 0);
  o->AddPoint(range[0] + 0.7 * w, 1.5);
  o->AddPoint(range[1], 0);
  s.property->SetColor(c);
  s.property->SetScalarOpacity(o);
  s.property->SetScalarOpacityUnitDistance(0.3);
  vtkSmartPointer<vtkImageData> pt;
  const Diff d = renderBoth("opacity-peaks", s, 160, nullptr, &pt);
  EXPECT_LE(d.rmseCovered, 1.0 / 255);
  EXPECT_LE(d.maxErr, 4.0 / 255);
  double r[2];
  pt->GetPointData()->GetArray("RGBA")->GetRange(r, 3);
  EXPECT_GT(r[1], 0.5);
}

TEST(VolumeRendering, LowOpacityLongPath)
{
  // Opacity 4e-4 everywhere (0.1/255: lost in 8 bits per vertex), seen along
  // the long axis of a 1 x 1 x 40 column: alpha = 1 - exp(-4e-4 * 40 / u).
  vtkNew<vtkImageData> img;
  img->SetDimensions(3, 3, 41);
  img->SetSpacing(0.5, 0.5, 1.0);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(3 * 3 * 41);
  for (vtkIdType k = 0; k < f->GetNumberOfTuples(); ++k)
    f->SetValue(k, 1.0);
  img->GetPointData()->SetScalars(f);
  Scene s;
  s.attenuation = true; // the closed form below is tau = a / u's
  s.grid = tvtest::tetrahedralize(img, 6);
  s.property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(0, 1, 1, 1);
  c->AddRGBPoint(2, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(0, 4e-4);
  o->AddPoint(2, 4e-4);
  s.property->SetColor(c);
  s.property->SetScalarOpacity(o);
  s.property->SetScalarOpacityUnitDistance(0.5);
  s.camera = vtkSmartPointer<vtkCamera>::New();
  s.camera->ParallelProjectionOn();
  s.camera->SetPosition(0.5, 0.5, 60);
  s.camera->SetFocalPoint(0.5, 0.5, 0);
  s.camera->SetViewUp(0, 1, 0);
  s.camera->SetParallelScale(0.8);
  vtkSmartPointer<vtkImageData> pt;
  const Diff d = renderBoth("low-opacity", s, 64, nullptr, &pt);
  EXPECT_LE(d.maxErr, 1.0 / 255);
  auto* rgba = vtkFloatArray::SafeDownCast(pt->GetPointData()->GetArray("RGBA"));
  const double expect = -std::expm1(-4e-4 * 40 / 0.5); // 0.0769 = 19.6/255
  const vtkIdType centre = 32 * 64 + 32;
  EXPECT_NEAR(rgba->GetComponent(centre, 3), expect, 1e-6);
  EXPECT_NEAR(rgba->GetComponent(centre, 0), expect, 1e-6);
}

TEST(VolumeRendering, NonTetrahedralCellsAreTetrahedralizedOrRefused)
{
  // An unstructured grid of hexahedra (voxels) from the analytic image.
  vtkNew<vtkImageData> img;
  img->SetDimensions(8, 8, 8);
  img->SetSpacing(1.0 / 7, 1.0 / 7, 1.0 / 7);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(512);
  for (int k = 0; k < 512; ++k)
    f->SetValue(k, (k % 8) / 7.0 + (k / 64) / 14.0);
  img->GetPointData()->SetScalars(f);
  vtkNew<vtkAppendFilter> toUG;
  toUG->AddInputData(img);
  toUG->Update();
  vtkUnstructuredGrid* hexes = toUG->GetOutput();
  ASSERT_NE(hexes->GetCellType(0), VTK_TETRA);
  Scene s = analyticScene();
  s.grid = hexes;
  vtkNew<tvProjectedTetrahedraMapper> m;
  vtkNew<Messages> msg;
  msg->observe(m);
  m->SetInputData(hexes);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  vtkNew<vtkImageData> out;
  EXPECT_EQ(m->RenderToImage(s.camera, vol, 64, 64, out), 1);
  EXPECT_TRUE(warned(*msg, "tetrahedralized"));
  // Same image as the tetrahedralized grid's.
  Scene t = s;
  t.grid = tvtest::tetrahedralize(hexes, 6);
  vtkSmartPointer<vtkImageData> ref;
  renderBoth("hexes", t, 64, nullptr, &ref);
  EXPECT_EQ(compare(out, ref).maxErr, 0.0);
  // Refused when asked to.
  m->TetrahedralizeNonTetCellsOff();
  m->Modified();
  hexes->Modified();
  EXPECT_EQ(m->RenderToImage(s.camera, vol, 64, 64, out), 0);
  EXPECT_TRUE(msg->hasError("not tetrahedra"));
}

TEST(VolumeRendering, BadInputGivesClearErrors)
{
  Scene s = analyticScene();
  vtkNew<Messages> msg;
  // No scalars.
  vtkNew<vtkUnstructuredGrid> bare;
  bare->ShallowCopy(s.grid);
  bare->GetPointData()->Initialize();
  vtkNew<tvProjectedTetrahedraMapper> m;
  msg->observe(m);
  m->SetInputData(bare);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  vtkNew<vtkImageData> out;
  EXPECT_EQ(m->RenderToImage(s.camera, vol, 32, 32, out), 0);
  EXPECT_TRUE(msg->hasError("no point scalars"));
  // Empty mesh.
  vtkNew<vtkUnstructuredGrid> empty;
  m->SetInputData(empty);
  EXPECT_EQ(m->RenderToImage(s.camera, vol, 32, 32, out), 0);
  EXPECT_TRUE(msg->hasError("no cells"));
  // Reference: no camera.
  vtkNew<tvReferenceVolumeRenderer> ref;
  msg->observe(ref);
  ref->SetInputData(s.grid);
  ref->SetVolumeProperty(s.property);
  ref->Update();
  EXPECT_TRUE(msg->hasError("no camera"));
}

namespace
{
bool haveDisplay()
{
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

/// Grabs the window's RGB image.
vtkSmartPointer<vtkImageData> grab(vtkRenderWindow* win)
{
  vtkNew<vtkWindowToImageFilter> w2i;
  w2i->SetInput(win);
  w2i->SetInputBufferTypeToRGB();
  w2i->ReadFrontBufferOff();
  w2i->Update();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->DeepCopy(w2i->GetOutput());
  return img;
}
} // namespace

TEST(VolumeRendering, InWindowRespectsOpaqueGeometry)
{
  if (!haveDisplay())
  {
    if (tvtest::inCI())
      FAIL() << "no X display in CI (run the suite through scripts/xvfb.sh)";
    GTEST_SKIP() << "no X display (DISPLAY unset): run under Xvfb";
  }
  const Scene s = analyticScene();
  const int W = 220, H = 180;
  const double bg[3] = { 0.1, 0.15, 0.2 };
  // An opaque sphere inside the volume.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.5, 0.45, 0.55);
  sphere->SetRadius(0.22);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(pm);
  actor->GetProperty()->SetColor(0.9, 0.8, 0.2);

  vtkNew<vtkRenderWindow> win;
  win->SetSize(W, H);
  win->SetMultiSamples(0);
  win->OffScreenRenderingOn();
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(bg[0], bg[1], bg[2]);
  win->AddRenderer(ren);
  ren->AddActor(actor);
  ren->GetActiveCamera()->DeepCopy(s.camera);
  vtkNew<tvProjectedTetrahedraMapper> m;
  m->SetInputData(s.grid);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  ren->AddVolume(vol);
  ren->ResetCameraClippingRange(); // with the volume: the range of both renders
  vtkCamera* cam = ren->GetActiveCamera();
  double range[2];
  cam->GetClippingRange(range);

  // 1. Geometry only: its image and depth buffer.
  vol->VisibilityOff();
  win->Render();
  auto geometry = grab(win);
  vtkNew<vtkFloatArray> z;
  win->GetZbufferData(0, 0, W - 1, H - 1, z);

  // 2. The volume shown too: what the window shows.
  vol->VisibilityOn();
  win->Render();
  auto shown = grab(win);

  // 3. Expected: the offscreen image with the same camera, clipped by the
  //    sphere's depth, composited over the geometry image.
  vtkNew<vtkFloatArray> depth;
  depth->SetNumberOfValues(static_cast<vtkIdType>(W) * H);
  for (int k = 0; k < W * H; ++k)
  {
    const double w = z->GetValue(k);
    if (w >= 1.0)
    {
      depth->SetValue(k, HUGE_VALF);
      continue;
    }
    const double ndc = 2 * w - 1;
    depth->SetValue(k, static_cast<float>(2 * range[1] * range[0] / ((range[1] + range[0]) - ndc * (range[1] - range[0]))));
  }
  vtkNew<tvProjectedTetrahedraMapper> m2;
  m2->SetInputData(s.grid);
  m2->AutoClippingRangeOff();
  vtkNew<vtkVolume> vol2;
  vol2->SetMapper(m2);
  vol2->SetProperty(s.property);
  vtkNew<vtkImageData> off;
  ASSERT_EQ(m2->RenderToImage(cam, vol2, W, H, off, depth), 1);
  auto* rgba = vtkFloatArray::SafeDownCast(off->GetPointData()->GetArray("RGBA"));
  auto* g = vtkUnsignedCharArray::SafeDownCast(geometry->GetPointData()->GetScalars());
  auto* w = vtkUnsignedCharArray::SafeDownCast(shown->GetPointData()->GetScalars());
  ASSERT_TRUE(rgba && g && w);
  int maxErr = 0;
  vtkIdType sphereCovered = 0, volumeOverSphere = 0;
  for (vtkIdType p = 0; p < W * H; ++p)
  {
    const double a = rgba->GetComponent(p, 3);
    for (int c = 0; c < 3; ++c)
    {
      const double expect = rgba->GetComponent(p, c) + (1 - a) * g->GetValue(3 * p + c) / 255.0;
      maxErr = std::max(maxErr, std::abs(int(std::floor(255 * expect + 0.5)) - int(w->GetValue(3 * p + c))));
    }
    if (z->GetValue(p) < 1.0)
    {
      ++sphereCovered;
      volumeOverSphere += a > 0.05;
    }
  }
  EXPECT_LE(maxErr, 2) << "window image vs offscreen image composited over the geometry";
  {
    // The expected image, for inspection next to the window's.
    vtkNew<vtkImageData> e;
    e->SetDimensions(W, H, 1);
    e->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* out = static_cast<unsigned char*>(e->GetScalarPointer());
    for (vtkIdType p = 0; p < W * H; ++p)
    {
      const double a = rgba->GetComponent(p, 3);
      for (int c = 0; c < 3; ++c)
      {
        const double v = rgba->GetComponent(p, c) + (1 - a) * g->GetValue(3 * p + c) / 255.0;
        out[3 * p + c] = static_cast<unsigned char>(std::min(255.0, std::floor(255 * v + 0.5)));
      }
    }
    vtkNew<vtkPNGWriter> wr;
    wr->SetFileName((tvtest::outputDir() + "/TestVolumeRenderingWindow-expected.png").c_str());
    wr->SetInputData(e);
    wr->Write();
  }
  EXPECT_GT(sphereCovered, 1000);
  EXPECT_GT(volumeOverSphere, 100); // the volume in front of the sphere shows over it
  // The part of the volume behind the sphere is hidden: clipping by depth
  // changes the image where the sphere is.
  vtkNew<vtkImageData> unclipped;
  ASSERT_EQ(m2->RenderToImage(cam, vol2, W, H, unclipped), 1);
  auto* u = vtkFloatArray::SafeDownCast(unclipped->GetPointData()->GetArray("RGBA"));
  vtkIdType changed = 0;
  for (vtkIdType p = 0; p < W * H; ++p)
    changed += std::fabs(u->GetComponent(p, 3) - rgba->GetComponent(p, 3)) > 0.02;
  EXPECT_GT(changed, 500);

  // Regression image (baseline committed in Testing/Data/Baseline).
  const std::string dir = tvtest::outputDir();
  {
    vtkNew<vtkPNGWriter> wr;
    wr->SetFileName((dir + "/TestVolumeRenderingWindow.png").c_str());
    wr->SetInputData(shown);
    wr->Write();
  }
  const std::string baseline = std::string(TETVIZ_EMBEDDED_DATA_DIR) + "/../Testing/Data/Baseline/TestVolumeRenderingWindow.png";
  if (!tvtest::fileExists(baseline))
  {
    ADD_FAILURE() << "baseline missing: " << baseline << " (the image of this run is " << dir
                  << "/TestVolumeRenderingWindow.png)";
    return;
  }
  vtkNew<vtkPNGReader> rd;
  rd->SetFileName(baseline.c_str());
  vtkNew<vtkImageDifference> diff;
  diff->SetInputData(shown);
  diff->SetImageConnection(rd->GetOutputPort());
  diff->Update();
  EXPECT_LT(diff->GetThresholdedError(), 10.0) << "vtkImageDifference against " << baseline;
}

TEST(VolumeRendering, InWindowCameraInsideIsNotBlack)
{
  if (!haveDisplay())
  {
    if (tvtest::inCI())
      FAIL() << "no X display in CI (run the suite through scripts/xvfb.sh)";
    GTEST_SKIP() << "no X display (DISPLAY unset): run under Xvfb";
  }
  const Scene s = analyticScene();
  vtkNew<vtkRenderWindow> win;
  win->SetSize(120, 100);
  win->OffScreenRenderingOn();
  vtkNew<vtkRenderer> ren;
  win->AddRenderer(ren);
  vtkNew<tvProjectedTetrahedraMapper> m;
  m->SetInputData(s.grid);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.property);
  ren->AddVolume(vol);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0.45, 0.4, 0.5);
  cam->SetFocalPoint(1.0, 0.7, 0.6);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(70);
  ren->ResetCameraClippingRange();
  win->Render();
  auto img = grab(win);
  auto* q = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  vtkIdType lit = 0;
  for (vtkIdType p = 0; p < q->GetNumberOfTuples(); ++p)
    lit += q->GetValue(3 * p) + q->GetValue(3 * p + 1) + q->GetValue(3 * p + 2) > 6;
  EXPECT_GT(lit, q->GetNumberOfTuples() * 9 / 10);
  EXPECT_GT(m->GetLastNumberOfTetrahedraClipped(), 0);
}
