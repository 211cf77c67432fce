// libFuzzer harness of the kernel's multires stream reader (issue 13): the
// bytes are one .tvstream (plain or compact layout, docs/MULTIRES_STREAM.md)
// read by tetviz::readModelStream; what it accepts goes on into the uniform
// level-of-detail structure and one extraction. Nothing may crash, hang,
// trip ASan/UBSan or allocate without bound; tetviz::Error is the accepted
// way to refuse an input. The corpus (corpus/model_stream/) holds small
// streams of both layouts and damaged ones (cut inside a chunk, chunk bytes
// changed with the checksum made to match, a wrong record count).
#include "tetviz/multires/HistoricalModel.h"
#include "tetviz/multires/ModelStream.h"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try
  {
    const tetviz::StreamedModel s = tetviz::readModelStream(in);
    tetviz::LevelOfDetail lod;
    lod.build(s.model);
    std::vector<tetviz::Id> out;
    lod.extract(0.0, out);
    for (tetviz::Id t : out)
      for (tetviz::Id v : s.model.tets[t])
        if (v < 0 || v >= static_cast<tetviz::Id>(s.scalars.size()))
          __builtin_trap(); // the reader let a vertex out of range through
  }
  catch (const tetviz::Error&)
  {
  }
  return 0;
}
