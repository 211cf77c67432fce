// libFuzzer harness of the PLOT3D reader path (issue 16): the bytes are a
// grid (xyz) file and a solution (q) file, read as `tetviz info grid.bin
// --q q.bin --function F` reads them (fuzz_reader.h).
//
// Input layout: bytes 0-3: length L of the grid file (little endian, taken
// modulo the bytes left), byte 4: scalar function (0 = density 100,
// 1 = pressure 110, 2 = velocity magnitude 153, 3 = none), then L bytes of
// grid file, the rest the q file (none when empty: the grid only).
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 5)
    return 0;
  const std::uint32_t l32 = std::uint32_t(data[0]) | std::uint32_t(data[1]) << 8 | std::uint32_t(data[2]) << 16 |
    std::uint32_t(data[3]) << 24;
  static const int functions[] = { 100, 110, 153, -1 };
  tvfuzz::Options o;
  o.function = functions[data[4] % 4];
  data += 5;
  size -= 5;
  const std::size_t l = size ? l32 % (size + 1) : 0;
  const std::string xyz = tvfuzz::writeFile("inputxyz.bin", data, l);
  // the q file is given explicitly (as --q) or, when empty, absent: the
  // reader then looks for inputq.bin and reads the grid only
  const std::string q = tvfuzz::workDir() + "/inputq.bin";
  std::remove(q.c_str());
  if (size > l)
    o.qfile = tvfuzz::writeFile("solution.q", data + l, size - l);
  tvfuzz::readThrough(xyz, o);
  return 0;
}
