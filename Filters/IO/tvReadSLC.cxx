// tvDatasetReader's SLC reader (vtkSLCReader), behind a check of the file's
// structure: vtkSLCReader trusts the header dimensions and the run-length
// encoded slices (a damaged slice makes it write past its buffers), so the
// whole file is walked first the way vtkSLCReader reads it (issue 16).
#include "tvDatasetReaderInternal.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSLCReader.h"
#include "vtkSmartPointer.h"

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using tvDatasetReaderDetail::ReadFailure;

namespace
{
/// fscanf-like scanning of the SLC header over the file's bytes.
struct Scanner
{
  const std::vector<unsigned char>& b;
  std::size_t p = 0;
  const std::string& file;

  [[noreturn]] void fail(const std::string& what) const
  {
    throw ReadFailure(file + " is not a valid SLC file: " + what + " (at byte " + std::to_string(p) + ")");
  }
  void skipSpace()
  {
    while (p < b.size() && std::isspace(b[p]))
      ++p;
  }
  long long integer(const char* what)
  {
    skipSpace();
    std::size_t q = p;
    if (q < b.size() && (b[q] == '-' || b[q] == '+'))
      ++q;
    const std::size_t digits = q;
    while (q < b.size() && std::isdigit(b[q]) && q - digits < 12)
      ++q;
    if (q == digits)
      fail(std::string("no ") + what);
    const long long v = std::strtoll(std::string(b.begin() + p, b.begin() + q).c_str(), nullptr, 10);
    p = q;
    return v;
  }
  double real(const char* what)
  {
    skipSpace();
    std::size_t q = p;
    while (q < b.size() && q - p < 64 && (std::isdigit(b[q]) || b[q] == '.' || b[q] == '-' || b[q] == '+' ||
             b[q] == 'e' || b[q] == 'E'))
      ++q;
    if (q == p)
      fail(std::string("no ") + what);
    p = q;
    return 0.0;
  }
  void literal(char c, const char* what)
  {
    skipSpace();
    if (p >= b.size() || b[p] != c)
      fail(std::string("missing ") + what);
    ++p;
  }
};

void checkSLC(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Scanner s{ bytes, 0, file };
  if (s.integer("magic number") != 11111)
    s.fail("wrong magic number");
  long long d[3];
  for (auto& v : d)
  {
    v = s.integer("dimension");
    if (v < 1 || v > (1 << 20))
      s.fail("dimension " + std::to_string(v) + " out of range");
  }
  const long long bits = s.integer("bits per voxel");
  if (bits != 8)
    s.fail(std::to_string(bits) + " bits per voxel (8 expected)");
  for (int c = 0; c < 3; ++c)
    s.real("voxel spacing");
  s.integer("unit type");
  s.integer("data origin");
  s.integer("data modification");
  const long long compression = s.integer("compression");
  if (compression != 0 && compression != 1)
    s.fail("unknown compression " + std::to_string(compression));
  const long long iw = s.integer("icon width"), ih = s.integer("icon height");
  if (iw < 0 || ih < 0 || iw * ih > 1 << 26)
    s.fail("bad icon size");
  s.literal('X', "X after the icon size");
  if (bytes.size() - s.p < static_cast<std::size_t>(3 * iw * ih))
    s.fail("the file ends inside the icon");
  s.p += static_cast<std::size_t>(3 * iw * ih);
  const long long plane = d[0] * d[1];
  // resource limit: vtkSLCReader allocates the volume (and one slice) first
  tvDatasetReaderDetail::checkMemory(file, double(plane) * double(d[2]) + double(plane),
    "the " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + " voxels its header declares");
  if (compression == 0)
  {
    // uncompressed: the whole volume must be in the file
    if (static_cast<long double>(bytes.size() - s.p) < static_cast<long double>(plane) * d[2])
      throw ReadFailure(file + " is truncated: " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
        std::to_string(d[2]) + " voxels need " + std::to_string(plane * d[2]) + " bytes after the header, the file has " +
        std::to_string(bytes.size() - s.p));
    return;
  }
  for (long long z = 0; z < d[2]; ++z)
  {
    const long long size = s.integer("compressed slice size");
    s.literal('X', "X after the slice size");
    if (size < 0 || static_cast<std::size_t>(size) > bytes.size() - s.p)
      throw ReadFailure(file + " is truncated or corrupt: slice " + std::to_string(z) + " of " +
        std::to_string(d[2]) + " needs " + std::to_string(size) + " bytes, " + std::to_string(bytes.size() - s.p) +
        " are left");
    // run-length decoding as vtkSLCReader does it, with bounds
    const unsigned char* r = bytes.data() + s.p;
    const unsigned char* end = r + size;
    long long out = 0;
    for (;;)
    {
      if (r >= end)
        throw ReadFailure(file + " is corrupt: slice " + std::to_string(z) + " has no end-of-slice marker");
      const unsigned char v = *r++;
      const int run = v & 0x7f;
      if (run == 0)
        break;
      const long long need = (v & 0x80) ? run : 1;
      if (end - r < need)
        throw ReadFailure(file + " is corrupt: slice " + std::to_string(z) + " runs past its " +
          std::to_string(size) + " bytes");
      r += need;
      out += run;
      if (out > plane)
        throw ReadFailure(file + " is corrupt: slice " + std::to_string(z) + " decodes to more than " +
          std::to_string(plane) + " voxels");
    }
    if (out != plane)
      throw ReadFailure(file + " is corrupt: slice " + std::to_string(z) + " decodes to " + std::to_string(out) +
        " voxels, not " + std::to_string(plane));
    s.p += static_cast<std::size_t>(size);
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadSLC(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  checkSLC(file);
  vtkNew<vtkSLCReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the SLC reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}
