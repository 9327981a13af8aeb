// Counting replacements of the global operator new/delete and, on glibc, malloc/calloc/
// realloc, for tests that check that a hot loop allocates nothing. Include it in exactly ONE
// file of a test binary (it defines the replacements). Eigen allocates with std::malloc, not
// operator new, so malloc itself is wrapped; on glibc the program's definitions replace the
// library's and forward to its internal entry points. Under a sanitizer (which owns the
// allocator) nothing is replaced and OMNITRAJ_COUNTS_NEW / OMNITRAJ_COUNTS_MALLOC stay undefined.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_news{0};     // operator new calls
std::atomic<long> g_mallocs{0};  // malloc, calloc and realloc calls
}  // namespace

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define OMNITRAJ_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define OMNITRAJ_SANITIZED 1
#endif

#if !defined(OMNITRAJ_SANITIZED)
#define OMNITRAJ_COUNTS_NEW 1
// Every replaceable allocating form is counted (the aligned ones too, for over-aligned types).
void* operator new(std::size_t size) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t align) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GLIBC__)
#define OMNITRAJ_COUNTS_MALLOC 1
// glibc lets the program's malloc replace the library's; these forward to its own.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif
#endif

