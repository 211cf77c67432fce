// Large scratch storage (tetviz/mesh/LargeBuffer.h): small and huge-page
// sizes hold what is written (every element, read back), keep their storage
// when asked for less, grow on request, move, release; the huge-page path
// starts on a 2 MiB boundary on Linux.
#include "tetviz/mesh/LargeBuffer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

using tetviz::LargeBuffer;

namespace
{
// The huge-page path is the library's on Linux, but for AddressSanitizer's
// builds (the heap only: LargeBuffer.cpp).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kHeapOnly = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kHeapOnly = true;
#else
constexpr bool kHeapOnly = false;
#endif
#else
constexpr bool kHeapOnly = false;
#endif

void fillAndCheck(LargeBuffer<std::uint64_t>& b)
{
  ASSERT_NE(b.data(), nullptr);
  for (std::size_t i = 0; i < b.size(); ++i)
    b[i] = i * 2654435761u + 7;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    bad += b[i] != i * 2654435761u + 7;
  EXPECT_EQ(bad, 0u);
}
} // namespace

TEST(LargeBuffer, SmallAndHugeSizesHoldTheirContents)
{
  for (std::size_t n : { std::size_t(1), std::size_t(1000), (std::size_t(24) << 20) / 8 + 3 })
  {
    LargeBuffer<std::uint64_t> b;
    EXPECT_EQ(b.size(), 0u);
    b.reserve(n);
    EXPECT_EQ(b.size(), n);
    fillAndCheck(b);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % alignof(std::uint64_t), 0u);
#if defined(__linux__)
    if (!kHeapOnly && n * 8 >= tetviz::detail::kLargeBufferHugeBytes)
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % (std::uintptr_t(2) << 20), 0u);
#endif
  }
}

TEST(LargeBuffer, ReserveKeepsGrowsMovesAndReleases)
{
  LargeBuffer<std::uint64_t> b;
  b.reserve(1 << 20); // 8 MiB: the huge-page path
  std::uint64_t* p = b.data();
  b[12345] = 99;
  b.reserve(1000); // less: the same storage, the same contents
  EXPECT_EQ(b.data(), p);
  EXPECT_EQ(b.size(), std::size_t(1) << 20);
  EXPECT_EQ(b[12345], 99u);
  b.reserve((1 << 20) + 1); // more: new storage of the new size
  EXPECT_EQ(b.size(), (std::size_t(1) << 20) + 1);
  fillAndCheck(b);
  LargeBuffer<std::uint64_t> c(std::move(b));
  EXPECT_EQ(b.size(), 0u);
  EXPECT_EQ(b.data(), nullptr);
  EXPECT_EQ(c.size(), (std::size_t(1) << 20) + 1);
  EXPECT_EQ(c[5], std::uint64_t(5) * 2654435761u + 7);
  b = std::move(c);
  EXPECT_EQ(b.size(), (std::size_t(1) << 20) + 1);
  b.release();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_EQ(b.data(), nullptr);
  b.release(); // twice: nothing
  b.reserve(10);
  fillAndCheck(b);
}
