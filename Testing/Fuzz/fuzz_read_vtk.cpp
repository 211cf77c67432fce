// libFuzzer harness of the .vtk reader path (issue 16): the bytes are one
// .vtk file read as `tetviz` reads it (fuzz_reader.h).
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  return tvfuzz::fuzzOneFile(data, size, ".vtk");
}
