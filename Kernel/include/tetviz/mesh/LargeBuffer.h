// TetViz kernel: storage for large scratch arrays (a frame's records, a hash
// table over millions of faces): not value-initialized, so that nothing
// touches it before the code that fills it (in parallel, where that code is
// parallel), and on Linux backed by transparent huge pages where the system
// allows them (madvise(MADV_HUGEPAGE), the "madvise" setting of
// /sys/kernel/mm/transparent_hugepage/enabled): a first touch then costs a
// page fault per 2 MiB instead of one per 4 KiB. Page faults are what a first
// frame of a large mesh spent a third of its time in (README.md, "Session 15").
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace tetviz
{
namespace detail
{
/// At least `bytes` bytes aligned for any type, huge-page backed where
/// possible (Linux, at least kLargeBufferHugeBytes); `token` and `length`
/// are what largeFree needs.
void* largeAllocate(std::size_t bytes, void*& token, std::size_t& length);
void largeFree(void* token, std::size_t length) noexcept;
constexpr std::size_t kLargeBufferHugeBytes = std::size_t(4) << 20;
} // namespace detail

/// An array of trivial T of a size set by reserve(): the contents after a
/// reserve() that grows it are unspecified (never read them before writing).
template <class T>
class LargeBuffer
{
  static_assert(std::is_trivially_default_constructible<T>::value && std::is_trivially_destructible<T>::value,
    "LargeBuffer holds trivial types only");

public:
  LargeBuffer() = default;
  LargeBuffer(const LargeBuffer&) = delete;
  LargeBuffer& operator=(const LargeBuffer&) = delete;
  LargeBuffer(LargeBuffer&& o) noexcept { this->swap(o); }
  LargeBuffer& operator=(LargeBuffer&& o) noexcept
  {
    LargeBuffer(std::move(o)).swap(*this);
    return *this;
  }
  ~LargeBuffer() { this->release(); }

  /// Room for n elements (kept when it already has it; else the old storage
  /// is freed first: never both at once).
  void reserve(std::size_t n)
  {
    if (n <= this->Size)
      return;
    this->release();
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
      throw std::bad_alloc();
    this->Data = static_cast<T*>(detail::largeAllocate(n * sizeof(T), this->Token, this->Length));
    this->Size = n;
  }
  void release() noexcept
  {
    if (this->Token)
      detail::largeFree(this->Token, this->Length);
    this->Data = nullptr;
    this->Token = nullptr;
    this->Size = this->Length = 0;
  }
  void swap(LargeBuffer& o) noexcept
  {
    std::swap(this->Data, o.Data);
    std::swap(this->Token, o.Token);
    std::swap(this->Size, o.Size);
    std::swap(this->Length, o.Length);
  }
  T* data() const { return this->Data; }
  std::size_t size() const { return this->Size; }
  T& operator[](std::size_t i) const { return this->Data[i]; }

private:
  T* Data = nullptr;
  void* Token = nullptr;
  std::size_t Size = 0, Length = 0;
};

} // namespace tetviz
