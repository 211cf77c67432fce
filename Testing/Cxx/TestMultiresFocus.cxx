// tvMultiresExtract's variable resolution (thesis 6.3) on a synthetic 13^3
// image (refinement model) and its tetrahedralization (decimation model),
// written to .vtu and read back: a focus extraction is conforming (every
// face in at most two tets, every boundary edge in exactly two boundary
// faces, positive tets filling the domain's volume for refinement), every
// datum inside the sphere is within the focus accuracy and every other within
// the uniform one (measured at every datum, tetviz::measureAccuracyPerDatum),
// it has fewer tets than the uniform fine level and more than the coarse one;
// with a budget the output fits; the DAG is built once across calls; a focus
// radius <= 0, a focus accuracy out of range and a model without its history
// arrays are one clear error each.
#include "tvTestData.h"
#include "tvTestMeshes.h"
#include "tvTestMessages.h"
#include "tvTestMultires.h"

#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvMultiresModelReader.h"
#include "tvMultiresModelWriter.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "tetviz/simplify/Accuracy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <vector>

using namespace tvtestmr;

namespace
{
/// Worst error/warping at the data inside and outside the sphere.
void worst(const Data& d, const Tets& tets, const double c[3], double r, double& in, double& out)
{
  const tetviz::Id n = static_cast<tetviz::Id>(d.f.size());
  std::vector<double> err, warp;
  tetviz::measureAccuracyPerDatum(
    tetviz::PointsView(d.xyz.data(), n), tetviz::ScalarView(d.f.data(), n), tets, err, warp);
  in = out = 0;
  for (tetviz::Id i = 0; i < n; ++i)
  {
    const double* p = &d.xyz[3 * i];
    const double d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]);
    double& w = d2 <= r * r ? in : out;
    w = std::max({ w, err[i], warp[i] });
  }
}

void checkFocus(vtkUnstructuredGrid* model, const Data& data, double volume, double fine, double coarse)
{
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  const double c[3] = { 0.3, 0.4, 0.5 };
  const double r = 0.3;
  ex->SetError(100 * fine);
  ex->Update();
  const vtkIdType uniformFine = ex->GetNumberOfOutputTetrahedra();
  ex->SetError(100 * coarse);
  ex->Update();
  const vtkIdType uniformCoarse = ex->GetNumberOfOutputTetrahedra();
  double coarseIn, coarseOut;
  worst(data, modelTets(ex->GetOutput()), c, r, coarseIn, coarseOut);
  EXPECT_GT(coarseIn, fine) << "the coarse level is already fine inside: the test would prove nothing";

  ex->SetFocusCenter(c[0], c[1], c[2]);
  ex->SetFocusRadius(r);
  ex->SetFocusError(100 * fine);
  ex->Update();
  vtkUnstructuredGrid* level = ex->GetOutput();
  const Tets tets = modelTets(level);
  ASSERT_FALSE(tets.empty());
  expectConforming(tets, data.xyz, volume);
  double in, out;
  worst(data, tets, c, r, in, out);
  EXPECT_LE(in, fine + 1e-12);
  EXPECT_LE(out, coarse + 1e-12);
  const vtkIdType k = ex->GetNumberOfOutputTetrahedra();
  EXPECT_LT(k, uniformFine);
  EXPECT_GT(k, uniformCoarse);
  EXPECT_GT(ex->GetNumberOfAppliedFragments(), 0);
  EXPECT_EQ(ex->GetFocusLevelError(), fine);
  EXPECT_NE(level->GetFieldData()->GetArray("tvFocusError"), nullptr);
  std::printf("focus extraction: %lld tets (uniform %g %%: %lld, %g %%: %lld), worst inside %g, outside %g\n",
    static_cast<long long>(k), 100 * fine, static_cast<long long>(uniformFine), 100 * coarse,
    static_cast<long long>(uniformCoarse), in, out);

  // the center moves: the DAG is kept (one build for the tree, one for the DAG)
  ex->SetFocusCenter(0.7, 0.6, 0.5);
  ex->Update();
  expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 2);

  // budget: fits, and coarsens (a raised accuracy) only when it must
  ex->SetFocusCenter(c[0], c[1], c[2]);
  for (vtkIdType n : { (k + uniformCoarse) / 2, k })
  {
    ex->SetMaximumNumberOfTets(n);
    ex->Update();
    EXPECT_LE(ex->GetNumberOfOutputTetrahedra(), n);
    EXPECT_GT(ex->GetNumberOfOutputTetrahedra(), 0);
    expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
    if (n == k)
      EXPECT_EQ(ex->GetNumberOfOutputTetrahedra(), k);
    else
      EXPECT_GT(ex->GetFocusLevelError(), fine);
  }
}
} // namespace

TEST(MultiresFocus, RefinementModelFocusIsConformingAndWithinBothBounds)
{
  auto img = image(13);
  auto model = refinementModel(img, "multires_focus_refine.vtu");
  ASSERT_NE(model->GetFieldData()->GetArray("tvStepAccuracy"), nullptr);
  checkFocus(model, dataOf(img), 1.0, 0.003, 0.06);
}

TEST(MultiresFocus, DecimationModelFocusIsConformingAndWithinBothBounds)
{
  auto mesh = tvtest::tetrahedralize(image(9), 6);
  auto model = decimationModel(mesh, 10.0, "multires_focus_decimate.vtu");
  checkFocus(model, dataOf(mesh), -1.0, 0.003, 0.06);
}

TEST(MultiresFocus, BadFocusIsAnError)
{
  auto model = refinementModel(image(7));
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  tvtest::Messages* log = tvtest::Messages::New();
  log->observe(ex);
  ex->SetFocusCenter(0.5, 0.5, 0.5);
  for (double r : { 0.0, -1.0 })
  {
    ex->SetFocusRadius(r);
    ex->Update();
    EXPECT_TRUE(log->hasError("focus radius")) << log->all();
    EXPECT_EQ(ownErrors(*log), 1) << log->all();
    log->Errors.clear();
  }
  ex->SetFocusRadius(0.2);
  for (double e : { -0.5, 101.0 })
  {
    ex->SetFocusError(e);
    ex->Update();
    EXPECT_TRUE(log->hasError("focus accuracy")) << log->all();
    EXPECT_EQ(ownErrors(*log), 1) << log->all();
    log->Errors.clear();
  }
  ex->SetFocusError(0.5);
  ex->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  EXPECT_GT(ex->GetNumberOfOutputTetrahedra(), 0);
  // a model without its history arrays: a uniform level still works, a focus does not
  model->GetFieldData()->RemoveArray("tvStepAccuracy");
  model->Modified();
  ex->FocusOff();
  ex->Update();
  EXPECT_TRUE(log->Errors.empty()) << log->all();
  ex->FocusOn();
  ex->Update();
  EXPECT_TRUE(log->hasError("needs the model's history")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  log->Delete();
}

namespace
{
std::string bytesOf(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void putBytes(const std::string& file, const std::string& bytes)
{
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Every value of every point, cell and field array and every cell's corners,
/// in order: the two reads give the same model.
void expectSameModel(vtkUnstructuredGrid* a, vtkUnstructuredGrid* b)
{
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(a->GetPoint(i)[k], b->GetPoint(i)[k]);
  vtkNew<vtkIdList> ca, cb;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellPoints(c, ca);
    b->GetCellPoints(c, cb);
    ASSERT_EQ(ca->GetNumberOfIds(), cb->GetNumberOfIds());
    for (vtkIdType k = 0; k < ca->GetNumberOfIds(); ++k)
      ASSERT_EQ(ca->GetId(k), cb->GetId(k)) << "cell " << c;
  }
  for (auto [fa, fb] : { std::pair<vtkFieldData*, vtkFieldData*>{ a->GetPointData(), b->GetPointData() },
         { a->GetCellData(), b->GetCellData() }, { a->GetFieldData(), b->GetFieldData() } })
  {
    ASSERT_EQ(fa->GetNumberOfArrays(), fb->GetNumberOfArrays());
    for (int i = 0; i < fa->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* x = fa->GetArray(i);
      if (!x)
        continue;
      const std::string n = x->GetName() ? x->GetName() : "";
      if (n == "tvStreamVersion")
        continue; // 2 and 3
      vtkDataArray* y = fb->GetArray(n.c_str());
      ASSERT_NE(y, nullptr) << n;
      ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << n;
      for (vtkIdType v = 0; v < x->GetNumberOfValues(); ++v)
      {
        const double p = x->GetTuple(v / x->GetNumberOfComponents())[v % x->GetNumberOfComponents()];
        const double q = y->GetTuple(v / y->GetNumberOfComponents())[v % y->GetNumberOfComponents()];
        ASSERT_TRUE(p == q || (std::isnan(p) && std::isnan(q))) << n << "[" << v << "]: " << p << " vs " << q;
      }
    }
  }
}

void checkStream(vtkUnstructuredGrid* model, const Data& data, double volume, const std::string& name, bool compact)
{
  SCOPED_TRACE(compact ? "compact layout" : "plain layout");
  const std::string file = tvtest::outputDir() + "/" + (compact ? "compact_" : "") + name;
  vtkNew<tvMultiresModelWriter> w;
  w->SetInputData(model);
  w->SetFileName(file.c_str());
  w->SetCompact(compact);
  w->SetChunkBytes(8192); // chunks of up to 8 KiB raw: many prefixes
  ASSERT_EQ(w->Write(), 1);
  const std::string bytes = bytesOf(file);
  ASSERT_EQ(static_cast<vtkIdType>(bytes.size()), w->GetBytesWritten());
  std::printf("%s: model .vtu of %lld tets, %s stream %zu bytes, %lld fragments, %lld chunks, %lld tets explicit\n",
    name.c_str(), static_cast<long long>(model->GetNumberOfCells()), compact ? "compact" : "plain", bytes.size(),
    static_cast<long long>(w->GetNumberOfFragments()), static_cast<long long>(w->GetNumberOfChunks()),
    static_cast<long long>(w->GetNumberOfExplicitTets()));

  // the whole stream: the same uniform levels
  vtkNew<tvMultiresModelReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  EXPECT_TRUE(r->GetComplete());
  EXPECT_EQ(r->GetVersion(), compact ? 3 : 2);
  EXPECT_EQ(r->GetNumberOfFragmentsRead(), w->GetNumberOfFragments());
  if (compact)
  {
    // the same model as the plain layout gives
    const std::string plain = tvtest::outputDir() + "/plain_" + name;
    vtkNew<tvMultiresModelWriter> pw;
    pw->SetInputData(model);
    pw->SetFileName(plain.c_str());
    pw->CompactOff();
    ASSERT_EQ(pw->Write(), 1);
    EXPECT_LT(w->GetBytesWritten() * 3, pw->GetBytesWritten());
    vtkNew<tvMultiresModelReader> pr;
    pr->SetFileName(plain.c_str());
    pr->Update();
    EXPECT_EQ(pr->GetVersion(), 2);
    expectSameModel(pr->GetOutput(), r->GetOutput());
  }
  vtkNew<tvMultiresExtract> a, b;
  a->SetInputData(model);
  b->SetInputConnection(r->GetOutputPort());
  for (double e : { 0.0, 0.5, 2.0, 6.0 })
  {
    a->SetError(e);
    b->SetError(e);
    a->Update();
    b->Update();
    Tets ta = modelTets(a->GetOutput()), tb = modelTets(b->GetOutput());
    for (Tets* t : { &ta, &tb })
    {
      for (auto& c : *t)
        std::sort(c.begin(), c.end());
      std::sort(t->begin(), t->end());
    }
    EXPECT_EQ(ta, tb) << "level " << e << " %";
  }

  // prefixes
  const std::string cut = tvtest::outputDir() + "/cut_" + name;
  int loaded = 0;
  vtkIdType lastFragments = -1;
  for (int k = 1; k <= 15; ++k)
  {
    putBytes(cut, bytes.substr(0, bytes.size() * k / 16));
    vtkNew<tvMultiresModelReader> pr;
    tvtest::Messages* log = tvtest::Messages::New();
    log->observe(pr);
    pr->SetFileName(cut.c_str());
    pr->Update();
    if (!log->Errors.empty())
    {
      EXPECT_EQ(loaded, 0) << "a cut after a loaded prefix is an error: " << log->all();
      EXPECT_EQ(ownErrors(*log), 1) << log->all();
      log->Delete();
      continue;
    }
    log->Delete();
    ++loaded;
    EXPECT_FALSE(pr->GetComplete());
    EXPECT_GE(pr->GetNumberOfFragmentsRead(), lastFragments);
    lastFragments = pr->GetNumberOfFragmentsRead();
    vtkNew<tvMultiresExtract> ex;
    ex->SetInputConnection(pr->GetOutputPort());
    SCOPED_TRACE("cut at " + std::to_string(k) + "/16, " + std::to_string(lastFragments) + " fragments");
    for (double e : { 0.0, 2.0 })
    {
      ex->SetError(e);
      ex->Update();
      ASSERT_GT(ex->GetNumberOfOutputTetrahedra(), 0);
      expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
    }
    ex->SetFocusCenter(0.3, 0.4, 0.5);
    ex->SetFocusRadius(0.3);
    ex->SetFocusError(0.3);
    ex->SetError(6.0);
    ex->Update();
    ASSERT_GT(ex->GetNumberOfOutputTetrahedra(), 0);
    expectConforming(modelTets(ex->GetOutput()), data.xyz, volume);
  }
  EXPECT_GE(loaded, 12);

  // a damaged record
  std::string bad = bytes;
  bad[bytes.size() / 2] ^= 0x21;
  putBytes(cut, bad);
  vtkNew<tvMultiresModelReader> dr;
  tvtest::Messages* log = tvtest::Messages::New();
  log->observe(dr);
  dr->SetFileName(cut.c_str());
  dr->Update();
  EXPECT_TRUE(log->hasError("damaged record at byte")) << log->all();
  EXPECT_EQ(ownErrors(*log), 1) << log->all();
  EXPECT_EQ(dr->GetOutput()->GetNumberOfCells(), 0);
  log->Delete();
}
} // namespace

TEST(MultiresStream, RefinementStreamPrefixesLoadAndExtract)
{
  auto img = image(11);
  const auto model = refinementModel(img);
  checkStream(model, dataOf(img), 1.0, "multires_refine.tvstream", false);
  checkStream(model, dataOf(img), 1.0, "multires_refine.tvstream", true);
}

TEST(MultiresStream, DecimationStreamPrefixesLoadAndExtract)
{
  auto mesh = tvtest::tetrahedralize(image(8), 6);
  const auto model = decimationModel(mesh, 10.0);
  checkStream(model, dataOf(mesh), -1.0, "multires_decimate.tvstream", false);
  checkStream(model, dataOf(mesh), -1.0, "multires_decimate.tvstream", true);
}

TEST(MultiresStream, MissingFileAndNotAModelAreErrors)
{
  vtkNew<tvMultiresModelReader> r;
  tvtest::Messages* log = tvtest::Messages::New();
  log->observe(r);
  r->SetFileName((tvtest::outputDir() + "/no_such.tvstream").c_str());
  r->Update();
  EXPECT_TRUE(log->hasError("cannot open")) << log->all();
  log->Errors.clear();
  const std::string junk = tvtest::outputDir() + "/junk.tvstream";
  putBytes(junk, std::string(100, 'x'));
  r->SetFileName(junk.c_str());
  r->Update();
  EXPECT_TRUE(log->hasError("not a TetViz model stream")) << log->all();
  log->Delete();
  vtkNew<tvMultiresModelWriter> w;
  tvtest::Messages* wlog = tvtest::Messages::New();
  w->AddObserver(vtkCommand::ErrorEvent, wlog);
  w->SetInputData(tvtest::tetrahedralize(image(4), 6));
  w->SetFileName(junk.c_str());
  w->Write();
  EXPECT_TRUE(wlog->hasError("not a multiresolution model")) << wlog->all();
  wlog->Delete();
}

namespace
{
/// tvNeighbors against VTK's own GetCellNeighbors on the output.
void expectNeighborsAsVtk(vtkUnstructuredGrid* level)
{
  vtkDataArray* nb = level->GetCellData()->GetArray("tvNeighbors");
  ASSERT_NE(nb, nullptr);
  ASSERT_EQ(nb->GetNumberOfComponents(), 4);
  ASSERT_EQ(nb->GetNumberOfTuples(), level->GetNumberOfCells());
  level->BuildLinks();
  vtkNew<vtkIdList> facePts, cells;
  vtkIdType boundary = 0;
  for (vtkIdType c = 0; c < level->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* p;
    level->GetCellPoints(c, n, p);
    for (int f = 0; f < 4; ++f)
    {
      facePts->Reset();
      for (int k = 0; k < 4; ++k)
        if (k != f)
          facePts->InsertNextId(p[k]);
      level->GetCellNeighbors(c, facePts, cells);
      ASSERT_LE(cells->GetNumberOfIds(), 1);
      const vtkIdType expected = cells->GetNumberOfIds() == 1 ? cells->GetId(0) : -1;
      ASSERT_EQ(static_cast<vtkIdType>(nb->GetComponent(c, f)), expected) << "cell " << c << " face " << f;
      boundary += expected < 0;
    }
  }
  EXPECT_GT(boundary, 0);
}
} // namespace

TEST(MultiresAdjacency, NeighborsFromTheModelAreVtksCellNeighbors)
{
  auto img = image(11);
  vtkNew<tvMultiresBuild> build;
  build->SetInputData(img);
  build->Update();
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputConnection(build->GetOutputPort());
  ex->ComputeFaceAdjacencyOn();
  for (double e : { 0.0, 1.0, 5.0 })
  {
    ex->SetError(e);
    ex->Update();
    SCOPED_TRACE("uniform " + std::to_string(e));
    expectNeighborsAsVtk(ex->GetOutput());
  }
  ex->SetFocusCenter(0.2, 0.3, 0.4);
  ex->SetFocusRadius(0.3);
  ex->SetFocusError(0.2);
  ex->Update();
  SCOPED_TRACE("focus");
  expectNeighborsAsVtk(ex->GetOutput());
  EXPECT_EQ(ex->GetNumberOfSearchStructureBuilds(), 3); // tree, rings, DAG: once each
}

TEST(MultiresCompact, CompactModelGivesTheSameLevels)
{
  auto img = image(11);
  vtkNew<tvMultiresBuild> full, compact;
  full->SetInputData(img);
  compact->SetInputData(img);
  compact->CompactModelOn();
  full->Update();
  compact->Update();
  vtkUnstructuredGrid* c = compact->GetOutput();
  EXPECT_EQ(c->GetCellData()->GetArray("tvBorn"), nullptr);
  EXPECT_EQ(c->GetCellData()->GetArray("tvDies"), nullptr);
  ASSERT_NE(c->GetCellData()->GetArray("tvCreatedBy"), nullptr);
  EXPECT_EQ(c->GetCellData()->GetArray("tvCreatedBy")->GetDataTypeSize(), 4);
  // through an LZMA-compressed .vtu with 32-bit ids
  const std::string file = tvtest::outputDir() + "/multires_compact.vtu";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(c);
  w->SetFileName(file.c_str());
  w->SetCompressorTypeToLZMA();
  w->SetIdTypeToInt32();
  ASSERT_EQ(w->Write(), 1);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  vtkNew<tvMultiresExtract> a, b;
  a->SetInputConnection(full->GetOutputPort());
  b->SetInputConnection(r->GetOutputPort());
  auto canonical = [](vtkUnstructuredGrid* g) {
    Tets t = modelTets(g);
    for (auto& x : t)
      std::sort(x.begin(), x.end());
    std::sort(t.begin(), t.end());
    return t;
  };
  for (double e : { 0.0, 0.3, 1.0, 4.0, 20.0 })
  {
    a->SetError(e);
    b->SetError(e);
    a->Update();
    b->Update();
    EXPECT_GT(a->GetOutput()->GetNumberOfCells(), 0);
    EXPECT_EQ(canonical(a->GetOutput()), canonical(b->GetOutput())) << e;
  }
  for (tvMultiresExtract* x : { a.Get(), b.Get() })
  {
    x->SetFocusCenter(0.5, 0.5, 0.5);
    x->SetFocusRadius(0.25);
    x->SetFocusError(0.1);
    x->Update();
  }
  EXPECT_EQ(canonical(a->GetOutput()), canonical(b->GetOutput()));
}
