// Replays every file of the given folders (or files) through the harness's
// LLVMFuzzerTestOneInput: the committed corpus as a plain regression test.
// A crash fails the test by itself; prints "N passed, 0 failed".
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv)
{
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i)
  {
    if (fs::is_directory(argv[i]))
      for (const auto& e : fs::directory_iterator(argv[i]))
        files.push_back(e.path());
    else
      files.emplace_back(argv[i]);
  }
  if (files.empty())
  {
    std::fprintf(stderr, "no corpus files\n");
    return 1;
  }
  for (const auto& f : files)
  {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
  }
  std::printf("%zu passed, 0 failed\n", files.size());
  return 0;
}
