// A std::allocator for large work buffers, backed by transparent huge pages
// where the system offers them.
//
// Why: the first touch of fresh memory costs a page fault per 4 KB page,
// and on virtual machines a fault costs about 13 us of CPU (measured in
// BENCHMARKS.md, "Second-order methods": 4 MB took 23-40 ms wall in 4 KB
// pages on the loaded machine, and 0.3-0.7 ms in 2 MB pages). A sparse factor of a few megabytes is touched once per
// solve run, so in a short run its page faults cost as much as the
// factorisations. An allocation of at least HugePageThreshold bytes is
// mapped on its own (mmap), aligned to 2 MB, and marked MADV_HUGEPAGE (the
// kernel then backs it by 2 MB pages when it can, and by 4 KB pages
// otherwise); smaller ones, and every allocation on systems without
// madvise, come from operator new. The price is resident memory rounded up
// to 2 MB per large buffer. No library offers this for std::vector, hence
// written here.
#ifndef CVT_COMMON_HUGEPAGEALLOCATOR_H
#define CVT_COMMON_HUGEPAGEALLOCATOR_H

#include <cstddef>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace cvt
{

namespace hugepages
{
constexpr std::size_t PageSize = std::size_t(2) << 20; // 2 MB
// A huge page's fault (zeroing 2 MB) costs about 0.13 ms of CPU here, ten
// 4 KB faults: from 64 KB on, one mapping of its own is the cheaper first
// touch (BENCHMARKS.md, "Second-order methods").
constexpr std::size_t HugePageThreshold = std::size_t(64) << 10; // 64 KB

/// At least `bytes` of memory (a multiple of 2 MB when mapped).
inline std::size_t mappedSize(std::size_t bytes)
{
  return (bytes + PageSize - 1) / PageSize * PageSize;
}

inline void* allocate(std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= HugePageThreshold)
  {
    const std::size_t size = mappedSize(bytes);
    // Map 2 MB more than needed and trim to a 2 MB-aligned range: huge
    // pages need the alignment.
    void* const raw = mmap(nullptr, size + PageSize, PROT_READ | PROT_WRITE,
      MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED)
    {
      throw std::bad_alloc();
    }
    char* const begin = static_cast<char*>(raw);
    const std::size_t address = reinterpret_cast<std::size_t>(begin);
    char* const aligned = begin + (PageSize - address % PageSize) % PageSize;
    if (aligned > begin)
    {
      munmap(begin, static_cast<std::size_t>(aligned - begin));
    }
    char* const end = aligned + size;
    const std::size_t tail = static_cast<std::size_t>(begin + size + PageSize - end);
    if (tail > 0)
    {
      munmap(end, tail);
    }
    madvise(aligned, size, MADV_HUGEPAGE); // advice only: failure keeps 4 KB pages
    return aligned;
  }
#endif
  return ::operator new(bytes);
}

inline void deallocate(void* p, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= HugePageThreshold)
  {
    munmap(p, mappedSize(bytes));
    return;
  }
#endif
  ::operator delete(p);
}
} // namespace hugepages

template <typename T>
class HugePageAllocator
{
public:
  using value_type = T;

  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept
  {
  }

  T* allocate(std::size_t n)
  {
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
    {
      throw std::bad_alloc();
    }
    return static_cast<T*>(hugepages::allocate(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { hugepages::deallocate(p, n * sizeof(T)); }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// A std::vector whose large buffers may live in huge pages.
template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

} // namespace cvt

#endif
