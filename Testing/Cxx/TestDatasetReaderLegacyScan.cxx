// The structural scan of legacy .vtk files and the XML cell-array check
// (issue 16) through tvDatasetReader: the files VTK's own writers produce
// (the read_vtk fuzz seeds: every dataset type, ASCII and binary, 4.2 and
// 5.1) read; each damage VTK 9.1's legacy reader would crash, hang or
// allocate on is refused with an error naming its section.
#include "tvTestData.h"
#include "tvTestMessages.h"

#include "tvDatasetReader.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerKey.h>
#include <vtkInformationStringKey.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <fstream>
#include <iterator>
#include <string>

namespace
{
std::string corpus(const std::string& harness, const std::string& name)
{
  return tvtest::embeddedData("../Testing/Fuzz/corpus/" + harness + "/" + name);
}

std::string slurp(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Replaces the first `from` of s by `to` (the test fails when absent).
std::string replaced(std::string s, const std::string& from, const std::string& to)
{
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the seed";
  if (at != std::string::npos)
    s.replace(at, from.size(), to);
  return s;
}

/// Reads `bytes` as a file named `name`; returns the errors ("" when none)
/// and the number of points of the output.
std::string readError(const std::string& name, const std::string& bytes, vtkIdType* points = nullptr)
{
  const std::string path = tvtest::outputDir() + "/" + name;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  vtkNew<tvDatasetReader> reader;
  vtkNew<tvtest::Messages> m;
  m->observe(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (points)
    *points = reader->GetOutput() ? reader->GetOutput()->GetNumberOfPoints() : -1;
  return m->Errors.empty() ? std::string() : m->all();
}

/// The cells tvDatasetReader reads from `bytes` ("offsets | connectivity"; "" when the read fails).
std::string cellsOf(const std::string& name, const std::string& bytes)
{
  const std::string path = tvtest::outputDir() + "/" + name;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  vtkNew<tvDatasetReader> reader;
  vtkNew<tvtest::Messages> m;
  m->observe(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* ug = vtkUnstructuredGrid::SafeDownCast(reader->GetOutput());
  EXPECT_EQ(m->all(), "");
  if (!ug || !ug->GetCells() || ug->GetNumberOfCells() == 0)
    return std::string();
  std::string s;
  for (vtkDataArray* a : { ug->GetCells()->GetOffsetsArray(), ug->GetCells()->GetConnectivityArray() })
  {
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      s += std::to_string(static_cast<long long>(a->GetTuple1(i))) + " ";
    s += "| ";
  }
  return s;
}

/// A binary 5.1 file with its OFFSETS and CONNECTIVITY blocks (big-endian
/// vtktypeint64 as VTK writes them) rewritten as `type` of `bytes` bytes each.
std::string binaryCellsAs(std::string s, const std::string& type, int bytes)
{
  for (const char* key : { "OFFSETS vtktypeint64\n", "CONNECTIVITY vtktypeint64\n" })
  {
    const std::size_t at = s.find(key);
    EXPECT_NE(at, std::string::npos);
    if (at == std::string::npos)
      return s;
    const std::string k(key);
    const std::size_t data = at + k.size();
    const std::size_t count = std::string(key)[0] == 'O' ? 4 : 16; // the seed: 4 offsets, 16 ids
    std::string block;
    for (std::size_t i = 0; i < count; ++i)
      block += s.substr(data + 8 * i + (8 - bytes), bytes); // the low bytes of each big-endian value
    const std::string head = k.substr(0, k.find(' ') + 1) + type + "\n";
    s.replace(at, k.size() + 8 * count, head + block);
  }
  return s;
}

/// `pd` written by VTK's own legacy writer to `path`, ASCII or binary.
bool writtenByVTK(vtkPolyData* pd, const std::string& path, bool binary)
{
  vtkNew<vtkPolyDataWriter> w;
  w->SetInputData(pd);
  w->SetFileName(path.c_str());
  if (binary)
    w->SetFileTypeToBinary();
  else
    w->SetFileTypeToASCII();
  return w->Write() == 1;
}

void expectRefused(const std::string& name, const std::string& bytes, const std::string& fragment)
{
  SCOPED_TRACE(name);
  vtkIdType points = -1;
  const std::string error = readError(name, bytes, &points);
  EXPECT_NE(error.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << error;
  EXPECT_EQ(points, 0);
}
} // namespace

TEST(DatasetReaderLegacyScan, VTKWrittenFilesRead)
{
  for (const char* seed : { "seed-points-ascii-v42.vtk", "seed-points-bin-v42.vtk", "seed-poly-ascii-v42.vtk",
         "seed-poly-ascii-v51.vtk", "seed-poly-bin-v42.vtk", "seed-poly-bin-v51.vtk", "seed-rgrid-ascii-v42.vtk",
         "seed-rgrid-bin-v42.vtk", "seed-sgrid-ascii-v42.vtk", "seed-sgrid-bin-v42.vtk", "seed-ugrid-ascii-v42.vtk",
         "seed-ugrid-ascii-v51.vtk", "seed-ugrid-bin-v42.vtk", "seed-ugrid-bin-v51.vtk" })
  {
    SCOPED_TRACE(seed);
    vtkIdType points = 0;
    EXPECT_EQ(readError(seed, slurp(corpus("read_vtk", seed)), &points), "");
    EXPECT_GT(points, 0);
  }
}

TEST(DatasetReaderLegacyScan, VersionAsVTKReadsIt)
{
  // "Version; 5.1" is version 0 for VTK (sscanf after the 22-character
  // prefix): its 5.1 cell sections are old-format ones, refused by their count
  const std::string s = slurp(corpus("read_vtk", "seed-poly-ascii-v51.vtk"));
  expectRefused("semicolon.vtk", replaced(s, "Version 5.1", "Version; 5.1"), "VERTICES");
  // the same file with its version read right is fine
  EXPECT_EQ(readError("v51.vtk", s), "");
}

TEST(DatasetReaderLegacyScan, AsciiTokensAndCounts)
{
  const std::string u = slurp(corpus("read_vtk", "seed-ugrid-ascii-v42.vtk"));
  expectRefused("nan.vtk", replaced(u, "0 0 0 1 0 0", "0 nan 0 1 0 0"), "POINTS: value 1 is 'nan', not a number");
  expectRefused("hex.vtk", replaced(u, "0 0 0 1 0 0", "0 0x1 0 1 0 0"), "not a number");
  expectRefused("types.vtk", replaced(u, "CELL_TYPES 3\n10\n10\n12", "CELL_TYPES 2\n10\n10"),
    "CELL_TYPES gives 2 types for 3 cells");
  expectRefused("polyhedron.vtk", replaced(u, "10\n10\n12", "10\n42\n12"), "polyhedra");
  expectRefused("typesize.vtk", replaced(u, "10\n10\n12", "10\n12\n12"), "cell 1 of type 12 has 4 points");
  expectRefused("id.vtk", replaced(u, "4 1 2 3 4", "4 1 2 3 99"), "point id 99 but there are 13 points");
  expectRefused("npts.vtk", replaced(u, "4 1 2 3 4", "9 1 2 3 4"), "CELLS");
  expectRefused("keyword.vtk", replaced(u, "CELL_DATA 3", "CELL_DAT 3"), "CELL_DAT: unexpected keyword");
  expectRefused("tuples.vtk", replaced(u, "POINT_DATA 13", "POINT_DATA 12"), "POINT_DATA: 12 tuples");
  expectRefused("lut.vtk", replaced(u, "LOOKUP_TABLE default\n", "LOOKUP_TABL default\n"), "LOOKUP_TABLE");
  // a run of 256 blanks after an array makes vtkDataReader::ReadArray loop forever
  expectRefused("blanks.vtk", replaced(u, "2 1 1 \n", "2 1 1" + std::string(300, ' ') + "\n"), "256 blanks");
  const std::string v5 = slurp(corpus("read_vtk", "seed-ugrid-ascii-v51.vtk"));
  expectRefused("offsets.vtk", replaced(v5, "0 4 8 16", "0 4 17 16"), "CELLS OFFSETS: offset 2 is 17");
  expectRefused("conntype.vtk", replaced(v5, "CONNECTIVITY vtktypeint64", "CONNECTIVITY vtktypeint32"),
    "CELLS CONNECTIVITY");
}

TEST(DatasetReaderLegacyScan, BinaryBlocks)
{
  const std::string u = slurp(corpus("read_vtk", "seed-ugrid-bin-v51.vtk"));
  expectRefused("cut.vtk", u.substr(0, u.find("CELLS") + 40), "binary block");
  // a "FIELD" token inside the binary points of a structured grid: VTK 9.1's
  // first pass over the file parses it as field data and crashes on the result
  std::string g = slurp(corpus("read_vtk", "seed-sgrid-bin-v42.vtk"));
  const std::size_t at = g.find('\n', g.find("POINTS 12 float")) + 1;
  g.replace(at, 12, " FIELD Fiel\n");
  expectRefused("sgridfield.vtk", g, "'field' token");
}

TEST(DatasetReaderLegacyScan, XMLOffsetsAgainstConnectivity)
{
  // offsets damaged so that VTK would size the connectivity from 2.8e14
  expectRefused("offsets.vtu", slurp(corpus("read_vtu", "crash-connectivity-from-offsets")),
    "Cells section's offset 2 (277076930199568) is past the connectivity array's 16 ids");
}

TEST(DatasetReaderLegacyScan, CellArrayTypesVTKReads)
{
  // vtkCellArray::SetData takes int, long, vtkIdType or vtktypeint64 arrays
  // of one class: each such file reads as the vtktypeint64 one VTK wrote
  const std::string v5 = slurp(corpus("read_vtk", "seed-ugrid-ascii-v51.vtk"));
  const std::string want = cellsOf("cells-int64.vtk", v5);
  ASSERT_EQ(want, "0 4 8 16 | 0 1 2 3 1 2 3 4 5 6 7 8 9 10 11 12 | ");
  for (const char* type : { "int", "long", "vtkIdType", "LONG" })
  {
    SCOPED_TRACE(type);
    const std::string t = std::string(type);
    std::string f = replaced(v5, "OFFSETS vtktypeint64", "OFFSETS " + t);
    f = replaced(f, "CONNECTIVITY vtktypeint64", "CONNECTIVITY " + t);
    EXPECT_EQ(cellsOf("cells-" + t + ".vtk", f), want);
  }
  // VTK refuses two different classes ("must have the same type") and other types
  expectRefused("cells-int-long.vtk", replaced(v5, "OFFSETS vtktypeint64", "OFFSETS int"),
    "CELLS CONNECTIVITY: the type must be the OFFSETS' type");
  std::string f = replaced(v5, "OFFSETS vtktypeint64", "OFFSETS long");
  expectRefused("cells-long-id.vtk", replaced(f, "CONNECTIVITY vtktypeint64", "CONNECTIVITY vtkIdType"),
    "the type must be the OFFSETS' type");
  f = replaced(v5, "OFFSETS vtktypeint64", "OFFSETS short");
  expectRefused("cells-short.vtk", replaced(f, "CONNECTIVITY vtktypeint64", "CONNECTIVITY short"),
    "CELLS OFFSETS: the type must be int, long, vtkIdType or vtktypeint64");
  // binary: int and vtkIdType are 4 bytes in the file, long 8
  const std::string b5 = slurp(corpus("read_vtk", "seed-ugrid-bin-v51.vtk"));
  EXPECT_EQ(cellsOf("cells-bin-int64.vtk", b5), want);
  EXPECT_EQ(cellsOf("cells-bin-int.vtk", binaryCellsAs(b5, "int", 4)), want);
  EXPECT_EQ(cellsOf("cells-bin-idtype.vtk", binaryCellsAs(b5, "vtkIdType", 4)), want);
  EXPECT_EQ(cellsOf("cells-bin-long.vtk", binaryCellsAs(b5, "long", 8)), want);
}

TEST(DatasetReaderLegacyScan, StringFieldArraysVTKWrote)
{
  // a string array in the point data, written by VTK's vtkPolyDataWriter
  // (ASCII: one %-escaped line per value; binary: lengths of 1, 2 and 4
  // bytes), reads back equal
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkStringArray> names;
  names->SetName("names");
  const std::string values[5] = { "a b", "x%y\tz", "", std::string(70, 'q'), std::string(20000, 'r') };
  for (int i = 0; i < 5; ++i)
  {
    pts->InsertNextPoint(i, 0, 0);
    names->InsertNextValue(values[i]);
  }
  pd->SetPoints(pts);
  pd->GetPointData()->AddArray(names);
  for (bool binary : { false, true })
  {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string path = tvtest::outputDir() + "/strings-" + (binary ? "bin" : "ascii") + ".vtk";
    ASSERT_TRUE(writtenByVTK(pd, path, binary));
    const std::string file = slurp(path);
    vtkNew<tvDatasetReader> reader;
    vtkNew<tvtest::Messages> m;
    m->observe(reader);
    reader->SetFileName(path.c_str());
    reader->Update();
    ASSERT_EQ(m->all(), "");
    auto* read = vtkStringArray::SafeDownCast(reader->GetOutput()->GetPointData()->GetAbstractArray("names"));
    ASSERT_NE(read, nullptr);
    ASSERT_EQ(read->GetNumberOfValues(), 5);
    for (int i = 0; i < 5; ++i)
      EXPECT_EQ(read->GetValue(i), values[i]) << i;
    // damaged: cut inside the strings; (binary) a length past the end
    expectRefused(std::string("strings-cut-") + (binary ? "bin" : "ascii") + ".vtk",
      file.substr(0, file.find("names 1 5 string") + 40), "FIELD array names");
    if (binary)
    {
      std::string f = file;
      // the 4th string's 2-byte length (after 1+3, 1+5 and 1+0 bytes) made a
      // 4-byte one: 0x3f467171 bytes
      const std::size_t at = f.find("names 1 5 string\n") + 17 + 11;
      ASSERT_EQ(static_cast<unsigned char>(f[at]), 0x80u);
      f[at] = static_cast<char>(0x7f);
      expectRefused("strings-length.vtk", f, "string 3 of 1061581169 bytes");
    }
  }
}

TEST(DatasetReaderLegacyScan, InformationKeysVTKWrote)
{
  // an array with GUI_HIDE (an integer key: "DATA 1") and UNITS_LABEL (a
  // string key) written by vtkPolyDataWriter reads back with both keys
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (int i = 0; i < 3; ++i)
  {
    pts->InsertNextPoint(i, 0, 0);
    s->InsertNextValue(i);
  }
  vtkAbstractArray::GUI_HIDE()->Set(s->GetInformation(), 1);
  vtkDataArray::UNITS_LABEL()->Set(s->GetInformation(), "m/s");
  pd->SetPoints(pts);
  pd->GetPointData()->AddArray(s);
  for (bool binary : { false, true })
  {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string path = tvtest::outputDir() + "/info-" + (binary ? "bin" : "ascii") + ".vtk";
    ASSERT_TRUE(writtenByVTK(pd, path, binary));
    const std::string file = slurp(path);
    ASSERT_NE(file.find("NAME GUI_HIDE LOCATION vtkAbstractArray\nDATA 1\n"), std::string::npos);
    vtkNew<tvDatasetReader> reader;
    vtkNew<tvtest::Messages> m;
    m->observe(reader);
    reader->SetFileName(path.c_str());
    reader->Update();
    ASSERT_EQ(m->all(), "");
    vtkAbstractArray* a = reader->GetOutput()->GetPointData()->GetAbstractArray("s");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(vtkAbstractArray::GUI_HIDE()->Get(a->GetInformation()), 1);
    ASSERT_NE(vtkDataArray::UNITS_LABEL()->Get(a->GetInformation()), nullptr);
    EXPECT_EQ(std::string(vtkDataArray::UNITS_LABEL()->Get(a->GetInformation())), "m/s");
    // a lone number for a key VTK does not know stays refused (it may be a
    // vector key's count: VTK reserves that many values)
    expectRefused(std::string("info-unknown-") + (binary ? "bin" : "ascii") + ".vtk",
      replaced(file, "NAME GUI_HIDE LOCATION vtkAbstractArray", "NAME NO_SUCH_KEY LOCATION vtkAbstractArray"),
      "a DATA line VTK reads by the key's type");
  }
}
