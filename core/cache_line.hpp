// Memory that one thread writes while others run, on cache lines of its own. With the
// default allocator, two threads' buffers allocated one after the other share the line at
// their seam, and a buffer can share a line with data another thread reads at every sample:
// each write then takes the line from the other core. In one period on this project's VM the
// pieces of an evaluation cost 25 to 60 % more with 2 threads than with 1 while both threads
// ran; in another, old and new layouts timed alike (bench/README.md, "Where the 2-thread time
// goes"), so this guards against where the heap happens to put things.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace omnitraj {

// Two 64-byte lines: the L2 prefetchers of x86 cores fetch lines in aligned pairs, so a
// neighbour on the pair's other line interferes too (64-byte blocks measured no change).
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
