// TetViz kernel: large scratch storage (tetviz/mesh/LargeBuffer.h).
#include "tetviz/mesh/LargeBuffer.h"

#include <cstdint>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

// Under AddressSanitizer, the heap always (ASan checks the bounds of heap
// blocks, not of mappings).
#if defined(__SANITIZE_ADDRESS__)
#define TETVIZ_LARGE_BUFFER_HEAP_ONLY 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TETVIZ_LARGE_BUFFER_HEAP_ONLY 1
#endif
#endif
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(TETVIZ_LARGE_BUFFER_HEAP_ONLY)
#define TETVIZ_LARGE_BUFFER_MAPPED 1
#endif

namespace tetviz
{
namespace detail
{
#if defined(TETVIZ_LARGE_BUFFER_MAPPED)
namespace
{
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::uintptr_t kMapped = 1; // token tag: the storage came from mmap
} // namespace
#endif

void* largeAllocate(std::size_t bytes, void*& token, std::size_t& length)
{
#if defined(TETVIZ_LARGE_BUFFER_MAPPED)
  if (bytes >= kLargeBufferHugeBytes)
  {
    // A mapping one huge page longer, so that the storage can start on a
    // huge-page boundary; the hint is advice only (a system without
    // transparent huge pages keeps 4 KiB pages, the storage is the same).
    length = bytes + kHugePage;
    void* p = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
      throw std::bad_alloc();
    const std::uintptr_t a = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
    madvise(reinterpret_cast<void*>(a), bytes, MADV_HUGEPAGE);
    token = reinterpret_cast<void*>(reinterpret_cast<std::uintptr_t>(p) | kMapped);
    return reinterpret_cast<void*>(a);
  }
#endif
  length = bytes;
  void* p = ::operator new(bytes > 0 ? bytes : 1);
  token = p;
  return p;
}

void largeFree(void* token, std::size_t length) noexcept
{
#if defined(TETVIZ_LARGE_BUFFER_MAPPED)
  const std::uintptr_t t = reinterpret_cast<std::uintptr_t>(token);
  if (t & kMapped)
  {
    munmap(reinterpret_cast<void*>(t & ~kMapped), length);
    return;
  }
#endif
  (void)length;
  ::operator delete(token);
}

} // namespace detail
} // namespace tetviz
