// Shared by the reader fuzz harnesses fuzz_read_<format>.cpp (issue 16): the
// fuzzer's bytes are written to a file of the format's extension in a private
// temporary folder and read through tvDatasetReader the way the CLI reads a
// file (tvcli::read: the structure checks that shield VTK's readers, VTK's
// reader, tvKernelBridge::checkDataSet), then tetrahedralized as every CLI
// command that works on tets does (tvTetrahedralize). A read may fail; it must
// never crash, trip ASan/UBSan, hang, or allocate past the memory budget.
//
// The harnesses set TETVIZ_MEMORY_LIMIT_MB=512 (unless already set): the
// readers refuse a file whose declared sizes need more (docs/RELIABILITY.md),
// which keeps them under libFuzzer's -rss_limit_mb / -malloc_limit_mb.
#ifndef tetviz_fuzz_reader_h
#define tetviz_fuzz_reader_h

#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include "vtkDataSet.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkOutputWindow.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace tvfuzz
{
/// The private folder the inputs are written to (removed at exit).
inline const std::string& workDir()
{
  static const std::string dir = [] {
    vtkObject::GlobalWarningDisplayOff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    setenv("TETVIZ_MEMORY_LIMIT_MB", "512", 0);
    std::string t = (std::filesystem::temp_directory_path() / "tetviz-fuzz-XXXXXX").string();
    if (!mkdtemp(t.data()))
    {
      std::perror("mkdtemp");
      std::abort();
    }
    static std::string keep = t;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return t;
  }();
  return dir;
}

/// Writes bytes to workDir()/name and returns the path.
inline std::string writeFile(const std::string& name, const std::uint8_t* data, std::size_t size)
{
  const std::string path = workDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// CLI options a harness may vary (tetviz ... --raw-dims --raw-type --function).
struct Options
{
  std::string qfile;
  int function = -2; // -2: not given (the reader's default, 100); -1: none
  int rawDims[3] = { 0, 0, 0 };
  int rawType = -1;
};

/// tvcli::read + tvcli::toTets on the file.
inline void readThrough(const std::string& file, const Options& o = Options())
{
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(file.c_str());
  if (!o.qfile.empty())
    reader->SetQFileName(o.qfile.c_str());
  if (o.function != -2)
    reader->SetScalarFunctionNumber(o.function);
  if (o.rawDims[0] || o.rawDims[1] || o.rawDims[2])
    reader->SetRawDimensions(o.rawDims[0], o.rawDims[1], o.rawDims[2]);
  if (o.rawType >= 0)
    reader->SetRawScalarType(o.rawType);
  reader->Update();
  vtkDataSet* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds || ds->GetNumberOfPoints() == 0)
    return;
  // Keep one execution short: a small file may describe a large grid
  // legitimately (an image of 10^6 voxels holds no per-voxel bytes).
  if (ds->GetNumberOfCells() > 20000 || ds->GetNumberOfPoints() > 50000)
    return;
  vtkNew<tvTetrahedralize> tet;
  tet->SetInputData(ds);
  tet->Update();
}

/// One input as one file with the given extension.
inline int fuzzOneFile(const std::uint8_t* data, std::size_t size, const char* extension)
{
  readThrough(writeFile(std::string("input") + extension, data, size));
  return 0;
}
} // namespace tvfuzz

#endif
