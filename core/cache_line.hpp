// Memory that one thread writes while others run, on cache lines of its own. With the
// default allocator, two threads' buffers allocated one after the other share the line at
// their seam (and a buffer can share a line with data another thread reads at every sample):
// each write then takes the line from the other core. With 2 threads this made every piece
// of an objective evaluation about 35 % slower than on 1 (bench/README.md, "Per-thread
// buffers on lines of their own").
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace omnitraj {

inline constexpr std::size_t kCacheLine = 128;

// Allocates on whole cache lines: the block starts on a line and its size is rounded up to a
// whole number of lines, so nothing else lives on its lines.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}

  static std::size_t bytes(std::size_t n) {
    return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine;
  }
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(bytes(n), std::align_val_t{kCacheLine}));
  }
  void deallocate(T* p, std::size_t) noexcept {
    ::operator delete(p, std::align_val_t{kCacheLine});
  }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const noexcept {
    return false;
  }
};

template <class T>
using LineVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace omnitraj
