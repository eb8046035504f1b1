// HugePageAllocator: large buffers are separate 2 MB-aligned mappings (on
// Linux), small ones come from operator new; either way a std::vector with
// it keeps its contents through growth, copies, swaps and shrinking.
#include "Common/HugePageAllocator.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

namespace
{
using namespace cvt;

TEST(HugePageAllocator, LargeBuffersAreAlignedToHugePages)
{
  const std::size_t n = hugepages::HugePageThreshold / sizeof(double) * 5 + 3; // not a multiple of 2 MB
  HugePageVector<double> v(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % hugepages::PageSize, 0u);
#endif
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_EQ(v[i], 0.0) << i; // value-initialised, like std::vector
    v[i] = 0.5 * static_cast<double>(i);
  }
  EXPECT_EQ(v.back(), 0.5 * static_cast<double>(n - 1));
}

TEST(HugePageAllocator, VectorsKeepTheirContentsAcrossGrowthCopiesAndSwaps)
{
  // From below the threshold (operator new) to far above it (mapped) and back.
  HugePageVector<int> v(1000);
  std::iota(v.begin(), v.end(), 0);
  const std::size_t large = 3 * hugepages::PageSize / sizeof(int) + 17;
  v.resize(large, -1);
  for (std::size_t i = 0; i < 1000; ++i)
  {
    ASSERT_EQ(v[i], static_cast<int>(i));
  }
  EXPECT_EQ(v[1000], -1);
  EXPECT_EQ(v.back(), -1);
  HugePageVector<int> copy = v;
  EXPECT_TRUE(copy == v);
  HugePageVector<int> small(10, 7);
  small.swap(copy);
  EXPECT_EQ(small.size(), large);
  EXPECT_EQ(small[999], 999);
  EXPECT_EQ(copy.size(), 10u);
  EXPECT_EQ(copy[9], 7);
  v.resize(5);
  v.shrink_to_fit(); // back to operator new
  EXPECT_EQ(v.size(), 5u);
  EXPECT_EQ(v[4], 4);
  v.reserve(large); // mapped again
  EXPECT_GE(v.capacity(), large);
  EXPECT_EQ(v[3], 3);
}

TEST(HugePageAllocator, AllocatorsCompareEqualAndRejectOverflow)
{
  HugePageAllocator<double> a;
  HugePageAllocator<int> b(a);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a != b);
  EXPECT_THROW(a.allocate(static_cast<std::size_t>(-1) / sizeof(double) + 1), std::bad_alloc);
}
} // namespace
