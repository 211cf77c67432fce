// Compressed VTK XML cell arrays through tvDatasetReader (issue 16): files
// written by VTK's own vtkXMLUnstructuredGridWriter with each of its
// compressors (zlib, LZ4, LZMA), appended raw, appended base64 and inline
// binary, 32- and 64-bit headers and ids, several compressed blocks per
// array. The valid ones read back equal; the damaged ones (offsets written
// damaged by the same writer, a compressed block altered afterwards, an id
// past the points) are refused with an error naming what is wrong, before
// VTK sizes the connectivity from a damaged last offset (which made it
// allocate 800 GB, std::bad_alloc, an ASan abort).
#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvDatasetReader.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace
{
constexpr vtkIdType kPoints = 200;
constexpr vtkIdType kCells = 300;

/// kCells tetrahedra over kPoints random points (ids random, distinct per cell).
vtkSmartPointer<vtkUnstructuredGrid> makeGrid()
{
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("s");
  for (vtkIdType i = 0; i < kPoints; ++i)
  {
    points->InsertNextPoint(u(rng), u(rng), u(rng));
    scalars->InsertNextValue(u(rng));
  }
  vtkNew<vtkCellArray> cells;
  std::uniform_int_distribution<vtkIdType> id(0, kPoints - 4);
  for (vtkIdType c = 0; c < kCells; ++c)
  {
    const vtkIdType a = id(rng);
    const vtkIdType ids[4] = { a, a + 1, a + 2, a + 3 };
    cells->InsertNextCell(4, ids);
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(VTK_TETRA, cells);
  grid->GetPointData()->SetScalars(scalars);
  return grid;
}

struct Flavour
{
  int compressor; // vtkXMLWriter::ZLIB, LZ4, LZMA
  int mode;       // vtkXMLWriter::Appended (raw or base64), Binary (inline)
  bool base64;    // appended data encoded
  bool header64;  // header_type UInt64
  bool ids64;     // offsets/connectivity Int64
  std::string name() const
  {
    static const char* const c[] = { "none", "zlib", "lz4", "lzma" };
    return std::string(c[compressor]) + (mode == vtkXMLWriter::Binary ? "-inline" : base64 ? "-base64" : "-raw") +
      (header64 ? "-h64" : "-h32") + (ids64 ? "-id64" : "-id32");
  }
};

std::vector<Flavour> flavours()
{
  std::vector<Flavour> all;
  for (int c : { vtkXMLWriter::ZLIB, vtkXMLWriter::LZ4, vtkXMLWriter::LZMA })
    for (int m : { 0, 1, 2 })
      for (int bits : { 0, 1, 2, 3 })
        all.push_back({ c, m == 2 ? int(vtkXMLWriter::Binary) : int(vtkXMLWriter::Appended), m == 1,
          (bits & 1) != 0, (bits & 2) != 0 });
  return all;
}

std::string slurp(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Writes grid with VTK's writer in the given flavour (blocks of 256 bytes:
/// several per array) and returns the file's path. Compression level 1: the
/// reader reads every level alike, and VTK's LZMA at its default level 5
/// allocates and clears a 94 MiB encoder for every 256-byte block (under
/// ASan, which maps fresh pages for each, that made this file's tests take
/// 12 minutes).
std::string write(vtkUnstructuredGrid* grid, const Flavour& f, const std::string& tag)
{
  const std::string path = tvtest::outputDir() + "/xmlcompressed-" + tag + "-" + f.name() + ".vtu";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(grid);
  w->SetFileName(path.c_str());
  w->SetCompressorType(f.compressor);
  w->SetBlockSize(256);
  w->SetCompressionLevel(1);
  w->SetDataMode(f.mode);
  w->SetEncodeAppendedData(f.base64);
  if (f.header64)
    w->SetHeaderTypeToUInt64();
  else
    w->SetHeaderTypeToUInt32();
  if (f.ids64)
    w->SetIdTypeToInt64();
  else
    w->SetIdTypeToInt32();
  EXPECT_EQ(w->Write(), 1) << path;
  return path;
}

/// Reads path; returns the errors ("" when none) and the output.
std::string read(const std::string& path, vtkSmartPointer<vtkDataSet>* out = nullptr)
{
  vtkNew<tvDatasetReader> reader;
  vtkNew<tvtest::Messages> m;
  m->observe(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (out)
    *out = reader->GetOutput();
  return m->Errors.empty() ? std::string() : m->all();
}

void expectRefused(const std::string& path, const std::string& fragment)
{
  SCOPED_TRACE(path);
  vtkSmartPointer<vtkDataSet> out;
  const std::string error = read(path, &out);
  EXPECT_NE(error.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << error;
  EXPECT_TRUE(!out || out->GetNumberOfPoints() == 0);
}

/// The grid with offset `which` (0-based, the end of that cell) set to v.
vtkSmartPointer<vtkUnstructuredGrid> withOffset(vtkIdType which, vtkIdType v)
{
  auto grid = makeGrid();
  grid->GetCells()->GetOffsetsArray()->SetTuple1(which + 1, static_cast<double>(v));
  return grid;
}

/// Position in the file of the first compressed block of the appended raw
/// array named `name`, and that block's compressed size.
bool firstBlock(const std::string& b, const std::string& name, bool header64, std::size_t& at, std::size_t& size)
{
  const std::size_t tag = b.find("Name=\"" + name + "\"");
  const std::size_t off = b.find("offset=\"", tag);
  const std::size_t data = b.find('_', b.find("<AppendedData"));
  if (tag == std::string::npos || off == std::string::npos || data == std::string::npos)
    return false;
  const std::size_t h = data + 1 + std::strtoull(b.c_str() + off + 8, nullptr, 10);
  const int w = header64 ? 8 : 4;
  auto word = [&](int i) {
    std::uint64_t v = 0;
    for (int k = w - 1; k >= 0; --k)
      v = (v << 8) | static_cast<unsigned char>(b[h + i * w + k]);
    return v;
  };
  const std::uint64_t blocks = word(0);
  if (blocks < 2)
    return false;
  size = static_cast<std::size_t>(word(3));
  at = h + (3 + blocks) * w;
  return at + size <= b.size();
}
} // namespace

TEST(DatasetReaderXMLCompressed, VTKWrittenFilesReadBackEqual)
{
  const auto grid = makeGrid();
  for (const Flavour& f : flavours())
  {
    SCOPED_TRACE(f.name());
    vtkSmartPointer<vtkDataSet> out;
    ASSERT_EQ(read(write(grid, f, "valid"), &out), "");
    auto* ug = vtkUnstructuredGrid::SafeDownCast(out);
    ASSERT_NE(ug, nullptr);
    ASSERT_EQ(ug->GetNumberOfCells(), kCells);
    ASSERT_EQ(ug->GetNumberOfPoints(), kPoints);
    vtkDataArray* o0 = grid->GetCells()->GetOffsetsArray();
    vtkDataArray* c0 = grid->GetCells()->GetConnectivityArray();
    vtkDataArray* o1 = ug->GetCells()->GetOffsetsArray();
    vtkDataArray* c1 = ug->GetCells()->GetConnectivityArray();
    ASSERT_EQ(o1->GetNumberOfTuples(), o0->GetNumberOfTuples());
    ASSERT_EQ(c1->GetNumberOfTuples(), c0->GetNumberOfTuples());
    int differ = 0;
    for (vtkIdType i = 0; i < o0->GetNumberOfTuples(); ++i)
      differ += o0->GetTuple1(i) != o1->GetTuple1(i);
    for (vtkIdType i = 0; i < c0->GetNumberOfTuples(); ++i)
      differ += c0->GetTuple1(i) != c1->GetTuple1(i);
    EXPECT_EQ(differ, 0);
  }
}

TEST(DatasetReaderXMLCompressed, DamagedOffsetsRefusedBeforeVTKAllocates)
{
  for (const Flavour& f : flavours())
  {
    SCOPED_TRACE(f.name());
    // the last offset: VTK would allocate the connectivity from it (int64: 800 GB)
    const vtkIdType huge = f.ids64 ? vtkIdType(100000000000) : vtkIdType(2000000000);
    expectRefused(write(withOffset(kCells - 1, huge), f, "last"),
      "the Cells section's offset " + std::to_string(kCells - 1) + " (" + std::to_string(huge) +
        ") is past the connectivity array's " + std::to_string(4 * kCells) + " ids");
    // an offset in a middle block smaller than the one before
    expectRefused(write(withOffset(150, 7), f, "decreasing"), "offset 150 (7) is smaller than the one before");
    expectRefused(write(withOffset(0, -4), f, "negative"), "offset 0 (-4) is negative");
  }
}

TEST(DatasetReaderXMLCompressed, DamagedBlocks)
{
  const auto grid = makeGrid();
  for (const Flavour& f : flavours())
  {
    if (f.mode != vtkXMLWriter::Appended || f.base64 || f.compressor == vtkXMLWriter::LZ4)
      continue; // raw appended data, a compressor with a check (LZ4 blocks have none)
    SCOPED_TRACE(f.name());
    const std::string good = slurp(write(grid, f, "block"));
    std::size_t at = 0, size = 0;
    // the last byte of the offsets' first block (zlib: its Adler-32; xz: the
    // stream footer) changed: refused by the offsets check
    ASSERT_TRUE(firstBlock(good, "offsets", f.header64, at, size));
    std::string bad = good;
    bad[at + size - 1] = static_cast<char>(bad[at + size - 1] ^ 0x5a);
    const std::string path = tvtest::outputDir() + "/xmlcompressed-badblock-" + f.name() + ".vtu";
    std::ofstream(path, std::ios::binary) << bad;
    expectRefused(path, "the Cells section's offsets array's compressed block 0 of ");
    // the same in the connectivity: VTK's own decompression fails (VTK checks
    // it) and the read is refused with VTK's error
    ASSERT_TRUE(firstBlock(good, "connectivity", f.header64, at, size));
    bad = good;
    bad[at + size - 1] = static_cast<char>(bad[at + size - 1] ^ 0x5a);
    const std::string path2 = tvtest::outputDir() + "/xmlcompressed-badconn-" + f.name() + ".vtu";
    std::ofstream(path2, std::ios::binary) << bad;
    expectRefused(path2, "connectivity");
  }
}

TEST(DatasetReaderXMLCompressed, IdPastThePointsRefused)
{
  for (const Flavour& f : flavours())
  {
    SCOPED_TRACE(f.name());
    auto grid = makeGrid();
    grid->GetCells()->GetConnectivityArray()->SetTuple1(4 * 123 + 2, kPoints + 7);
    expectRefused(write(grid, f, "id"), "cell 123 references point " + std::to_string(kPoints + 7));
  }
}
