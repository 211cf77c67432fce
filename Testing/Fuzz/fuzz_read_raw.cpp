// libFuzzer harness of the .raw reader path (issue 16): a raw volume read as
// `tetviz info v.raw [--raw-type T] [--raw-dims X Y Z]` reads it
// (fuzz_reader.h).
//
// Input layout: byte 0: --raw-type (modulo 8: uint8 int8 uint16 int16 uint32
// int32 float32 float64), byte 1: odd = --raw-dims given as the next three
// little-endian uint16 values (0 to 65535: declared sizes past the file
// included), even = dimensions inferred from the size; the rest is the file.
#include "fuzz_reader.h"

#include "vtkType.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 2)
    return 0;
  static const int types[] = { VTK_UNSIGNED_CHAR, VTK_SIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_SHORT, VTK_UNSIGNED_INT,
    VTK_INT, VTK_FLOAT, VTK_DOUBLE };
  tvfuzz::Options o;
  o.rawType = types[data[0] % 8];
  const bool dims = data[1] & 1;
  data += 2;
  size -= 2;
  if (dims)
  {
    if (size < 6)
      return 0;
    for (int i = 0; i < 3; ++i)
      o.rawDims[i] = data[2 * i] | data[2 * i + 1] << 8;
    if (!o.rawDims[0] && !o.rawDims[1] && !o.rawDims[2])
      o.rawDims[0] = 1; // (0,0,0) would mean "infer"
    data += 6;
    size -= 6;
  }
  tvfuzz::readThrough(tvfuzz::writeFile("input.raw", data, size), o);
  return 0;
}
