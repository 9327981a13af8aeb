// Uninitialised storage for per-cell search state, backed by transparent huge pages where
// Linux offers them (madvise) and kept by the thread between searches. The search touches a
// few hundred thousand cells scattered over a grid of millions: with fresh 4 KiB pages, the
// page faults of its first touches cost as much as the search itself (measured on the
// paper's maps), with huge pages or reused pages they vanish.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace omnitraj {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

// `bytes` rounded up to whole huge pages (bytes at most size_t(-1) - kHugePage).
inline std::size_t whole_huge_pages(std::size_t bytes) {
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

// At least `bytes` (rounded up to whole huge pages, the size in *whole), aligned to a huge
// page and advised to be backed by them; std::free releases it. Throws std::bad_alloc.
inline void* allocate_huge_pages(std::size_t bytes, std::size_t* whole) {
  if (bytes > std::size_t(-1) - kHugePage) throw std::bad_alloc();
  *whole = whole_huge_pages(bytes);
  void* p = std::aligned_alloc(kHugePage, *whole);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, *whole, MADV_HUGEPAGE);  // advice only: without it the memory still works
#endif
  return p;
}

// The last huge-page block a thread released, kept for its next allocation of the same size
// (the next grid of a map of the same size): its pages stay mapped, so the writes that fill
// the next grid fault nothing. On this project's virtual machines the faults of a fresh 2 MB
// grid (the kernel clearing its pages) took about a sixth of building it. One block of at most
// 256 MiB per thread, freed at the thread's end; a block given back after that (by an object
// destroyed later, e.g. a static one) is freed at once.
struct HugeBlockCache {
  void* block = nullptr;
  std::size_t size = 0;
  bool closed = false;  // the thread is ending
};
inline HugeBlockCache& huge_block_cache() {
  // The cache is trivially destructible, so it stays usable after the guard has run.
  thread_local HugeBlockCache cache;
  struct Guard {
    ~Guard() {
      std::free(cache.block);
      cache = HugeBlockCache{nullptr, 0, true};
    }
  };
  thread_local Guard guard;  // registered when control first passes here
  return cache;
}

// allocate_huge_pages() for arrays that come and go: a block of the cached size is the cached
// one.
inline void* take_huge_pages(std::size_t bytes, std::size_t* whole) {
  HugeBlockCache& cache = huge_block_cache();
  if (cache.block && bytes <= std::size_t(-1) - kHugePage &&
      whole_huge_pages(bytes) == cache.size) {
    *whole = cache.size;
    void* p = cache.block;
    cache.block = nullptr;
    return p;
  }
  return allocate_huge_pages(bytes, whole);
}
// Gives back a block of take_huge_pages() (whole bytes): kept if it is small enough.
inline void give_back_huge_pages(void* p, std::size_t whole) {
  HugeBlockCache& cache = huge_block_cache();
  if (cache.closed || whole > (std::size_t{256} << 20)) {
    std::free(p);
    return;
  }
  std::free(cache.block);
  cache.block = p;
  cache.size = whole;
}

template <class T>
class LargeBuffer {
 public:
  // At least n elements, uninitialised (the previous contents when it did not grow).
  T* reserve(std::size_t n) {
    if (n > capacity_) {
      if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
      std::size_t bytes = 0;
      data_.reset(static_cast<T*>(allocate_huge_pages(n * sizeof(T), &bytes)));
      capacity_ = bytes / sizeof(T);
    }
    return data_.get();
  }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t capacity_ = 0;
};

// A std::allocator for large arrays that are written at once when made (the occupancy
// grid): from 1 MiB on, huge pages as LargeBuffer's, so that the first writes fault once per
// 2 MiB instead of once per 4 KiB page (on the paper's 1.9 MB grid, about 460 faults, which
// took about half as long as rasterising it on this project's virtual machine); below that,
// plain malloc.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T) - kHugePage) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    std::size_t whole = 0;
    if (bytes >= kHugePage / 2) return static_cast<T*>(take_huge_pages(bytes, &whole));
    void* p = std::malloc(bytes > 0 ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kHugePage / 2)
      give_back_huge_pages(p, whole_huge_pages(bytes));
    else
      std::free(p);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

}  // namespace omnitraj
