// Global operator new/delete and (glibc) malloc-family replacements that count calls while
// counting is on (see alloc_counter.hpp). One definition per executable: link the OBJECT
// library ztrack_alloc_counter.
// Under AddressSanitizer (preset host-asan) the replacements would bypass ASan's allocator
// (memory from ASan's interceptors freed by __libc_free): there the counter is ASan's own
// allocation hook instead, which sees every malloc/calloc/realloc/new that reaches its allocator.
#include "alloc_counter.hpp"

#include <cstdio>
#include <cstdlib>
#include <new>

namespace {
volatile long g_allocations = 0;
volatile bool g_counting = false;
void note_allocation() {
  if (g_counting) g_allocations = g_allocations + 1;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                          void (*free_hook)(const volatile void*));
namespace {
void asan_malloc_hook(const volatile void*, std::size_t) { note_allocation(); }
void asan_free_hook(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook);
}  // namespace
#endif

namespace ztrack_test {

void alloc_counting_start() {
  g_allocations = 0;
  g_counting = true;
}

long alloc_counting_stop() {
  g_counting = false;
  return g_allocations;
}

long alloc_count() { return g_allocations; }

bool alloc_counter_self_test() {
#if defined(__SANITIZE_ADDRESS__)
  if (g_hooks_installed == 0) {
    std::printf("FAIL: AddressSanitizer refused the allocation hooks\n");
    return false;
  }
#endif
  alloc_counting_start();
  int* volatile probe = new int[16];
  const long n_new = alloc_counting_stop();
  delete[] probe;
  if (n_new == 0) {
    std::printf("FAIL: the allocation counter did not see operator new\n");
    return false;
  }
  struct alignas(64) Wide {
    char bytes[64];
  };
  alloc_counting_start();
  Wide* volatile wide = new Wide;
  const long n_aligned = alloc_counting_stop();
  delete wide;
  if (n_aligned == 0) {
    std::printf("FAIL: the allocation counter did not see over-aligned operator new\n");
    return false;
  }
#if defined(__GLIBC__)
  alloc_counting_start();
  void* volatile raw = std::malloc(64);
  const long n_malloc = alloc_counting_stop();
  std::free(raw);
  if (n_malloc == 0) {
    std::printf("FAIL: the allocation counter did not see malloc\n");
    return false;
  }
#endif
  return true;
}

}  // namespace ztrack_test

#if !defined(__SANITIZE_ADDRESS__)
#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  note_allocation();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

void* operator new(std::size_t n) {
  note_allocation();
  void* p = std::malloc(n ? n : 1);
  if (!p) std::abort();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// Over-aligned new (alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__): counted too; storage from
// std::aligned_alloc, whose size must be a multiple of the alignment.
namespace {
void* aligned_new(std::size_t n, std::align_val_t al) noexcept {
  note_allocation();
  const std::size_t a = static_cast<std::size_t>(al);
  return std::aligned_alloc(a, ((n ? n : 1) + a - 1) / a * a);
}
}  // namespace
void* operator new(std::size_t n, std::align_val_t al) {
  void* p = aligned_new(n, al);
  if (!p) std::abort();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept { return aligned_new(n, al); }
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return aligned_new(n, al);
}
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif  // __SANITIZE_ADDRESS__
