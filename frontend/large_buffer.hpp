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

template <class T>
class LargeBuffer {
 public:
  // At least n elements, uninitialised (the previous contents when it did not grow).
  T* reserve(std::size_t n) {
    if (n > capacity_) {
      constexpr std::size_t kHuge = std::size_t{2} << 20;
      const std::size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
      void* p = std::aligned_alloc(kHuge, bytes);
      if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without it the buffer still works
#endif
      data_.reset(static_cast<T*>(p));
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

}  // namespace omnitraj
