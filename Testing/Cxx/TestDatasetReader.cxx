// tvDatasetReader on every real dataset (grid sizes, array types and ranges
// against the values documented in ../shared/data/README.md), on raw files
// written here with known contents, and on the error paths: missing file,
// unknown extension, random bytes and truncated files of every format give
// an ErrorEvent and an empty output, never a crash or an empty success.
#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkStructuredPoints.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>
#include <unistd.h>

namespace
{
using Messages = tvtest::Messages;

/// The point dimensions of an image or structured grid, comparable in one EXPECT_EQ.
using Dims = std::array<int, 3>;
template <class Grid>
Dims dimsOf(Grid* g)
{
  Dims d{};
  g->GetDimensions(d.data());
  return d;
}

struct ReadResult
{
  vtkSmartPointer<tvDatasetReader> reader;
  vtkSmartPointer<Messages> messages;
  vtkDataSet* output = nullptr;
};

ReadResult read(const std::string& file, void (*configure)(tvDatasetReader*) = nullptr)
{
  ReadResult r;
  r.reader = vtkSmartPointer<tvDatasetReader>::New();
  r.messages = vtkSmartPointer<Messages>::New();
  r.messages->observe(r.reader);
  r.reader->SetFileName(file.c_str());
  if (configure)
  {
    configure(r.reader);
  }
  r.reader->Update();
  r.output = r.reader->GetOutput();
  return r;
}

/// An error was reported and the output is there but empty.
void expectFailure(const ReadResult& r, const std::string& fragment)
{
  EXPECT_FALSE(r.messages->Errors.empty()) << "no error reported";
  EXPECT_TRUE(r.messages->errorContains(fragment)) << "expected '" << fragment << "' in:\n" << r.messages->all();
  ASSERT_NE(r.output, nullptr);
  EXPECT_EQ(r.output->GetNumberOfPoints(), 0);
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes)
{
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<unsigned char> readBytes(const std::string& path, std::size_t max = SIZE_MAX)
{
  std::ifstream f(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (b.size() > max)
    b.resize(max);
  return b;
}

std::vector<unsigned char> randomBytes(std::size_t n, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> d(0, 255);
  std::vector<unsigned char> b(n);
  for (auto& c : b)
    c = static_cast<unsigned char>(d(gen));
  return b;
}

std::string scratch(const std::string& name)
{
  return tvtest::outputDir() + "/" + name;
}
} // namespace

// ------------------------------------------------------------------ formats and names

TEST(DatasetReader, FormatFromExtension)
{
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("a/bluntfinxyz.bin"), tvDatasetReader::PLOT3D_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("grid.XYZ"), tvDatasetReader::PLOT3D_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("x.vtk"), tvDatasetReader::LEGACY_VTK_FORMAT);
  for (const char* f : { "x.vti", "x.vtu", "x.vtp", "x.vts", "x.vtr", "x.pvti" })
    EXPECT_EQ(tvDatasetReader::GetFormatFromFileName(f), tvDatasetReader::XML_VTK_FORMAT) << f;
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("n.SLC"), tvDatasetReader::SLC_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("Bucky.raw"), tvDatasetReader::RAW_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("x.nrrd"), tvDatasetReader::UNKNOWN_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName("noext"), tvDatasetReader::UNKNOWN_FORMAT);
  EXPECT_EQ(tvDatasetReader::GetFormatFromFileName(nullptr), tvDatasetReader::UNKNOWN_FORMAT);
  EXPECT_STREQ(tvDatasetReader::GetFormatName(tvDatasetReader::PLOT3D_FORMAT), "PLOT3D");
}

TEST(DatasetReader, DefaultQFileName)
{
  EXPECT_EQ(tvDatasetReader::DefaultQFileName("/d/bluntfinxyz.bin"), "/d/bluntfinq.bin");
  EXPECT_EQ(tvDatasetReader::DefaultQFileName("postxyz.bin"), "postq.bin");
  EXPECT_EQ(tvDatasetReader::DefaultQFileName("/xyz/grid.xyz"), "/xyz/grid.q");
  EXPECT_EQ(tvDatasetReader::DefaultQFileName("/xyz/grid.bin"), "");
}

// ------------------------------------------------------------------ real data

TEST(DatasetReader, BuckyRawIsA32CubeOfBytes)
{
  std::string f = TV_REQUIRE_DATA("Bucky.raw");
  auto r = read(f);
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* img = vtkImageData::SafeDownCast(r.output);
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(dimsOf(img), (Dims{ 32, 32, 32 }));
  vtkDataArray* s = img->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->GetDataType(), VTK_UNSIGNED_CHAR);
  EXPECT_STREQ(s->GetName(), "scalars");
  EXPECT_EQ(s->GetRange()[0], 1.0);
  EXPECT_EQ(s->GetRange()[1], 248.0);
  // The values are the file's bytes in order (x fastest).
  const auto bytes = readBytes(f);
  ASSERT_EQ(bytes.size(), 32768u);
  for (vtkIdType i : { 0, 1, 31, 32, 1024, 16383, 20000, 32767 })
    EXPECT_EQ(s->GetComponent(i, 0), bytes[i]) << i;
}

TEST(DatasetReader, IronProtLegacyStructuredPoints)
{
  std::string f = TV_REQUIRE_DATA("ironProt.vtk");
  auto r = read(f);
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* img = vtkImageData::SafeDownCast(r.output);
  ASSERT_NE(img, nullptr);
  int dims[3];
  img->GetDimensions(dims);
  EXPECT_EQ(dims[0] * dims[1] * dims[2], 68 * 68 * 68);
  EXPECT_EQ(dims[0], 68);
  ASSERT_NE(img->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(img->GetPointData()->GetScalars()->GetDataType(), VTK_UNSIGNED_CHAR);
  EXPECT_GT(img->GetPointData()->GetScalars()->GetRange()[1], 0.0);
}

TEST(DatasetReader, NeghipSLC)
{
  std::string f = TV_REQUIRE_DATA("neghip.slc");
  auto r = read(f);
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* img = vtkImageData::SafeDownCast(r.output);
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(dimsOf(img), (Dims{ 66, 66, 66 }));
  ASSERT_NE(img->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(img->GetPointData()->GetScalars()->GetDataType(), VTK_UNSIGNED_CHAR);
}

TEST(DatasetReader, HydrogenXML)
{
  std::string f = TV_REQUIRE_DATA("hydrogen.vti");
  auto r = read(f);
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* img = vtkImageData::SafeDownCast(r.output);
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(dimsOf(img), (Dims{ 64, 64, 64 }));
  vtkDataArray* s = img->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->GetDataType(), VTK_FLOAT);
  EXPECT_GE(s->GetRange()[0], 0.0);
  EXPECT_LE(s->GetRange()[1], 1.0);
}

TEST(DatasetReader, TetraMeshLegacyUnstructured)
{
  std::string f = TV_REQUIRE_DATA("tetraMesh.vtk");
  auto r = read(f);
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* ug = vtkUnstructuredGrid::SafeDownCast(r.output);
  ASSERT_NE(ug, nullptr);
  EXPECT_EQ(ug->GetNumberOfPoints(), 55);
  EXPECT_EQ(ug->GetNumberOfCells(), 160);
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
    ASSERT_EQ(ug->GetCellType(c), VTK_TETRA) << c;
  ASSERT_NE(ug->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(ug->GetPointData()->GetScalars()->GetDataType(), VTK_INT);
}

TEST(DatasetReader, BluntFinPLOT3DDensity)
{
  std::string f = TV_REQUIRE_DATA("bluntfinxyz.bin");
  auto r = read(f); // q file derived: bluntfinq.bin; scalar function 100
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  EXPECT_TRUE(r.messages->Warnings.empty()) << r.messages->all();
  auto* sg = vtkStructuredGrid::SafeDownCast(r.output);
  ASSERT_NE(sg, nullptr);
  EXPECT_EQ(dimsOf(sg), (Dims{ 40, 32, 32 }));
  EXPECT_EQ(sg->GetNumberOfPoints(), 40960);
  EXPECT_EQ(sg->GetNumberOfCells(), 37479);
  vtkDataArray* s = sg->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  EXPECT_STREQ(s->GetName(), "Density");
  EXPECT_NEAR(s->GetRange()[0], 0.1926, 1e-4);
  EXPECT_NEAR(s->GetRange()[1], 4.9775, 1e-4);
}

TEST(DatasetReader, PostPLOT3DVelocityMagnitudeWithIBlank)
{
  std::string f = TV_REQUIRE_DATA("postxyz.bin");
  auto r = read(f, [](tvDatasetReader* rd) { rd->SetScalarFunctionNumber(153); });
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* sg = vtkStructuredGrid::SafeDownCast(r.output);
  ASSERT_NE(sg, nullptr);
  EXPECT_EQ(dimsOf(sg), (Dims{ 38, 76, 38 }));
  EXPECT_EQ(sg->GetNumberOfPoints(), 109744);
  EXPECT_EQ(sg->GetNumberOfCells(), 102675);
  vtkDataArray* s = sg->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  EXPECT_STREQ(s->GetName(), "VelocityMagnitude");
  EXPECT_GE(s->GetRange()[0], 0.0);
  EXPECT_GT(s->GetRange()[1], 1.0);
  // AutoDetectFormat found the IBlank array (values 1 and -1: no blanked point).
  vtkDataArray* ib = sg->GetPointData()->GetArray("IBlank");
  ASSERT_NE(ib, nullptr);
  EXPECT_EQ(ib->GetRange()[0], -1.0);
  EXPECT_EQ(ib->GetRange()[1], 1.0);
  // Density is constant 1 on Post (README); selectable by name.
  ASSERT_NE(sg->GetPointData()->GetArray("Density"), nullptr);
  EXPECT_EQ(sg->GetPointData()->GetArray("Density")->GetRange()[0], 1.0);
  EXPECT_EQ(sg->GetPointData()->GetArray("Density")->GetRange()[1], 1.0);
}

TEST(DatasetReader, ExplicitQFileNameAndScalarArrayName)
{
  std::string f = TV_REQUIRE_DATA("postxyz.bin");
  const std::string q = TV_REQUIRE_DATA("postq.bin");
  auto r = read(f, [](tvDatasetReader* rd) {
    rd->SetScalarFunctionNumber(110); // pressure
    rd->SetScalarArrayName("StagnationEnergy");
  });
  (void)q;
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  ASSERT_NE(r.output->GetPointData()->GetScalars(), nullptr);
  EXPECT_STREQ(r.output->GetPointData()->GetScalars()->GetName(), "StagnationEnergy");
  EXPECT_NE(r.output->GetPointData()->GetArray("Pressure"), nullptr);

  // Explicit QFileName on a grid file whose name has no "xyz".
  const std::string link = scratch("gridonly.bin");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(f.c_str(), link.c_str()), 0);
  auto r2 = read(link, [](tvDatasetReader* rd) {
    rd->SetQFileName(tvtest::realData("postq.bin").c_str());
    rd->SetScalarFunctionNumber(153);
  });
  ASSERT_TRUE(r2.messages->Errors.empty()) << r2.messages->all();
  ASSERT_NE(r2.output->GetPointData()->GetScalars(), nullptr);
  EXPECT_STREQ(r2.output->GetPointData()->GetScalars()->GetName(), "VelocityMagnitude");

  // No QFileName and nothing to derive: the grid only, with a warning.
  auto r3 = read(link);
  ASSERT_TRUE(r3.messages->Errors.empty()) << r3.messages->all();
  EXPECT_FALSE(r3.messages->Warnings.empty());
  EXPECT_EQ(r3.output->GetNumberOfPoints(), 109744);
  EXPECT_EQ(r3.output->GetPointData()->GetArray("Density"), nullptr);
}

TEST(DatasetReader, FeedsTetrahedralize)
{
  std::string f = TV_REQUIRE_DATA("Bucky.raw");
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(f.c_str());
  vtkNew<tvTetrahedralize> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->Update();
  EXPECT_EQ(tets->GetOutput()->GetNumberOfCells(), 31 * 31 * 31 * 6);
  EXPECT_EQ(tets->GetOutput()->GetNumberOfPoints(), 32768);
  // Changing the file re-reads and the pipeline follows (a real dataset:
  // skipped with a message without it, failed under CI=true).
  std::string g = TV_REQUIRE_DATA("neghip.slc");
  reader->SetFileName(g.c_str());
  tets->SetTetsPerHex(5);
  tets->Update();
  EXPECT_EQ(tets->GetOutput()->GetNumberOfCells(), 65 * 65 * 65 * 5);
}

// ------------------------------------------------------------------ raw volumes written here

TEST(DatasetReader, RawWithExplicitDimensionsTypeAndByteOrder)
{
  // 4x3x2 unsigned shorts, big-endian, after a 7-byte header.
  const int nx = 4, ny = 3, nz = 2;
  std::vector<unsigned char> bytes(7, 0xAB);
  for (int i = 0; i < nx * ny * nz; ++i)
  {
    const unsigned v = 1000u + 37u * static_cast<unsigned>(i);
    bytes.push_back(static_cast<unsigned char>(v >> 8));
    bytes.push_back(static_cast<unsigned char>(v & 0xFF));
  }
  const std::string f = scratch("ushort_be.raw");
  writeBytes(f, bytes);
  auto r = read(f, [](tvDatasetReader* rd) {
    rd->SetRawDimensions(4, 3, 2);
    rd->SetRawScalarType(VTK_UNSIGNED_SHORT);
    rd->SetRawHeaderSize(7);
    rd->RawBigEndianOn();
    rd->SetRawSpacing(0.5, 1.0, 2.0);
    rd->SetRawOrigin(1.0, 2.0, 3.0);
  });
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  auto* img = vtkImageData::SafeDownCast(r.output);
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(dimsOf(img), (Dims{ nx, ny, nz }));
  vtkDataArray* s = img->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->GetDataType(), VTK_UNSIGNED_SHORT);
  for (vtkIdType i = 0; i < nx * ny * nz; ++i)
    EXPECT_EQ(s->GetComponent(i, 0), 1000.0 + 37.0 * static_cast<double>(i)) << i;
  double p[3];
  img->GetPoint(nx * ny * nz - 1, p);
  EXPECT_DOUBLE_EQ(p[0], 1.0 + 0.5 * (nx - 1));
  EXPECT_DOUBLE_EQ(p[1], 2.0 + 1.0 * (ny - 1));
  EXPECT_DOUBLE_EQ(p[2], 3.0 + 2.0 * (nz - 1));
}

TEST(DatasetReader, RawCubeInferredForOtherTypes)
{
  // 3^3 floats, little-endian: inferred 3x3x3.
  std::vector<unsigned char> bytes;
  for (int i = 0; i < 27; ++i)
  {
    const float v = 0.25f * static_cast<float>(i);
    const auto* c = reinterpret_cast<const unsigned char*>(&v);
    bytes.insert(bytes.end(), c, c + 4); // the machine is little-endian (x86-64)
  }
  const std::string f = scratch("float_cube.raw");
  writeBytes(f, bytes);
  auto r = read(f, [](tvDatasetReader* rd) { rd->SetRawScalarType(VTK_FLOAT); });
  ASSERT_TRUE(r.messages->Errors.empty()) << r.messages->all();
  ASSERT_EQ(r.output->GetNumberOfPoints(), 27);
  EXPECT_EQ(r.output->GetPointData()->GetScalars()->GetComponent(26, 0), 6.5);
}

// ------------------------------------------------------------------ error paths

TEST(DatasetReaderErrors, MissingFileAndNoFileName)
{
  expectFailure(read(scratch("does-not-exist.vtk")), "file not found");
  auto r = read("");
  expectFailure(r, "no FileName");
}

TEST(DatasetReaderErrors, UnknownExtension)
{
  const std::string f = scratch("data.foo");
  writeBytes(f, randomBytes(100, 1));
  expectFailure(read(f), "unknown file extension '.foo'");
}

TEST(DatasetReaderErrors, RandomBytesInEveryFormat)
{
  const auto junk = randomBytes(5000, 42);
  for (const char* name : { "junk.vtk", "junk.vti", "junk.vtu", "junk.slc", "junk.xyz" })
  {
    SCOPED_TRACE(name);
    const std::string f = scratch(name);
    writeBytes(f, junk);
    auto r = read(f);
    expectFailure(r, "");
  }
}

TEST(DatasetReaderErrors, TruncatedRaw)
{
  const std::string f = scratch("truncated.raw");
  writeBytes(f, randomBytes(32767, 7));
  // Not a cube: the dimensions cannot be inferred.
  expectFailure(read(f), "cannot infer the dimensions");
  // With the dimensions given: the size check says truncated.
  expectFailure(read(f, [](tvDatasetReader* rd) { rd->SetRawDimensions(32, 32, 32); }), "truncated");
  // Bad scalar type.
  expectFailure(read(f, [](tvDatasetReader* rd) { rd->SetRawScalarType(VTK_STRING); }), "RawScalarType");
}

TEST(DatasetReaderErrors, TruncatedRealFiles)
{
  struct Case
  {
    const char* source;
    const char* copy;
    std::size_t bytes;
  };
  const Case cases[] = {
    { "ironProt.vtk", "trunc_ironProt.vtk", 150000 },  // legacy binary
    { "tetraMesh.vtk", "trunc_tetraMesh.vtk", 2000 },  // legacy ASCII
    { "hydrogen.vti", "trunc_hydrogen.vti", 150000 },  // XML appended
    { "neghip.slc", "trunc_neghip.slc", 100000 },      // SLC
    { "Bucky.raw", "trunc_Bucky.raw", 30000 },         // raw
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.source);
    std::string f = TV_REQUIRE_DATA(c.source);
    const std::string t = scratch(c.copy);
    writeBytes(t, readBytes(f, c.bytes));
    expectFailure(read(t), "");
  }
}

TEST(DatasetReaderErrors, PLOT3DMisuse)
{
  std::string xyz = TV_REQUIRE_DATA("postxyz.bin");
  std::string q = TV_REQUIRE_DATA("postq.bin");
  // A .q extension is the solution file.
  const std::string qlink = scratch("post.q");
  ::unlink(qlink.c_str());
  ASSERT_EQ(::symlink(q.c_str(), qlink.c_str()), 0);
  expectFailure(read(qlink), "solution (q) file");
  // The solution file given as the grid.
  expectFailure(read(q), "PLOT3D");
  // A missing explicit QFileName.
  expectFailure(read(xyz, [](tvDatasetReader* rd) { rd->SetQFileName("/nonexistent/q.bin"); }),
    "solution file not found");
  // A truncated solution file.
  const std::string tq = scratch("trunc_postq.bin");
  writeBytes(tq, readBytes(q, 300000));
  const std::string tqName = tq;
  auto r = vtkSmartPointer<tvDatasetReader>::New();
  vtkNew<Messages> m;
  m->observe(r);
  r->SetFileName(xyz.c_str());
  r->SetQFileName(tqName.c_str());
  r->Update();
  EXPECT_FALSE(m->Errors.empty());
  ASSERT_NE(r->GetOutput(), nullptr);
  EXPECT_EQ(r->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(DatasetReaderErrors, MissingScalarArrayName)
{
  std::string f = TV_REQUIRE_DATA("hydrogen.vti");
  expectFailure(read(f, [](tvDatasetReader* rd) { rd->SetScalarArrayName("nope"); }), "probability_density");
}

TEST(DatasetReaderErrors, RecoversAfterAFailure)
{
  std::string f = TV_REQUIRE_DATA("tetraMesh.vtk");
  vtkNew<tvDatasetReader> reader;
  vtkNew<Messages> m;
  m->observe(reader);
  reader->SetFileName(scratch("missing.vtk").c_str());
  reader->Update();
  EXPECT_EQ(m->Errors.size(), 2u) << m->all(); // the reader's and the executive's
  ASSERT_NE(reader->GetOutput(), nullptr);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
  m->Errors.clear();
  reader->SetFileName(f.c_str());
  reader->Update();
  EXPECT_TRUE(m->Errors.empty()) << m->all();
  ASSERT_NE(vtkUnstructuredGrid::SafeDownCast(reader->GetOutput()), nullptr);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 160);
  // Unchanged reader: no second read, same output.
  vtkDataSet* out = reader->GetOutput();
  reader->Update();
  EXPECT_EQ(reader->GetOutput(), out);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 160);
}
