#pragma once
// Counting global allocation functions for an allocation test (tests/sim/rhs_allocation_test.cpp,
// tests/models/snake_articulated_allocation_test.cpp): operator new / new[] / delete / delete[] (all the usual
// variants) and malloc / calloc / realloc / free (glibc: forwarded to __libc_malloc & co). The
// second is needed because Eigen allocates its dynamic-size temporaries with std::malloc, not with
// operator new. Counting is switched on only around the calls under test (eelab::counted).
//
// Include this header in exactly ONE translation unit of a test executable of its own: it
// replaces the process-wide allocation functions. AddressSanitizer intercepts malloc itself, so
// such executables are left out of sanitizer builds (see tests/models/CMakeLists.txt).

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0}, g_malloc_calls{0}, g_free_calls{0};

inline void count(std::atomic<long>& c) {
  if (g_counting.load(std::memory_order_relaxed)) c.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  count(g_malloc_calls);
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  count(g_malloc_calls);
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  count(g_malloc_calls);
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p) count(g_free_calls);
  __libc_free(p);
}
}

namespace {
void* counted_new(std::size_t n) {
  count(g_new_calls);
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) {
  count(g_new_calls);
  void* p = __libc_memalign(static_cast<std::size_t>(al), n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void counted_delete(void* p) noexcept {
  if (p) count(g_free_calls);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void operator delete(void* p) noexcept { counted_delete(p); }
void operator delete[](void* p) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_delete(p); }

namespace eelab {

struct Counts {
  long news = 0, mallocs = 0, frees = 0;
  long allocations() const { return news + mallocs; }
};

// Runs f with counting on and returns what it allocated.
template <class F>
Counts counted(F&& f) {
  g_new_calls = g_malloc_calls = g_free_calls = 0;
  g_counting = true;
  f();
  g_counting = false;
  return {g_new_calls.load(), g_malloc_calls.load(), g_free_calls.load()};
}

}  // namespace eelab
