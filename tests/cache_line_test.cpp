// CacheLineAllocator (core/cache_line.hpp): every block starts on a line and takes whole
// lines, so that no two blocks (two threads' buffers) ever share one.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "core/cache_line.hpp"

namespace omnitraj {
namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// The first and the last line a block's elements occupy.
template <class V>
std::pair<std::uintptr_t, std::uintptr_t> lines_of(const V& v) {
  return {address(v.data()) / kCacheLine, (address(v.data() + v.size()) - 1) / kCacheLine};
}

TEST(CacheLine, BlocksStartOnALineAndTakeWholeLines) {
  EXPECT_EQ(CacheLineAllocator<double>::bytes(1), kCacheLine);
  EXPECT_EQ(CacheLineAllocator<double>::bytes(kCacheLine / sizeof(double)), kCacheLine);
  EXPECT_EQ(CacheLineAllocator<double>::bytes(kCacheLine / sizeof(double) + 1), 2 * kCacheLine);
  EXPECT_EQ(CacheLineAllocator<int>::bytes(0), 0u);
  // Odd sizes one after the other, as two threads' samplers allocate theirs.
  std::vector<LineVector<double>> blocks;
  for (std::size_t n : {1, 3, 17, 5, 64, 2, 9}) blocks.emplace_back(n, 1.0);
  for (std::size_t a = 0; a < blocks.size(); ++a) {
    EXPECT_EQ(address(blocks[a].data()) % kCacheLine, 0u) << a;
    const auto [a0, a1] = lines_of(blocks[a]);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (a == b) continue;
      const auto [b0, b1] = lines_of(blocks[b]);
      EXPECT_TRUE(a1 < b0 || b1 < a0) << "blocks " << a << " and " << b << " share a line";
    }
  }
}

TEST(CacheLine, VectorsGrowCopyAndCompareAsUsual) {
  LineVector<int> v;
  for (int i = 0; i < 1000; ++i) v.push_back(i);
  LineVector<int> w = v;
  EXPECT_EQ(w, v);
  EXPECT_EQ(address(w.data()) % kCacheLine, 0u);
  w.clear();
  w.shrink_to_fit();
  EXPECT_TRUE(w.empty());
}

}  // namespace
}  // namespace omnitraj
