// The interposer of counting_heap.hpp: each allocation function forwards to glibc's (its exported
// __libc_* entry points) and adds the block's usable size to a counter; free subtracts it.
#include "tests/scenarios/counting_heap.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

#include "tests/sanitized.hpp"

#if !defined(HMCO_SANITIZED) && defined(__GLIBC__)
#include <malloc.h>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<std::int64_t> in_use{0};

void* counted(void* p) {
  if (p != nullptr) in_use.fetch_add(static_cast<std::int64_t>(malloc_usable_size(p)), std::memory_order_relaxed);
  return p;
}
void uncount(void* p) {
  if (p != nullptr) in_use.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(p)), std::memory_order_relaxed);
}

}  // namespace

extern "C" {
void* malloc(std::size_t n) { return counted(__libc_malloc(n)); }
void* calloc(std::size_t n, std::size_t size) { return counted(__libc_calloc(n, size)); }
void* realloc(void* p, std::size_t n) {
  uncount(p);
  void* q = __libc_realloc(p, n);
  if (q == nullptr && n != 0) return counted(p), nullptr;  // p is still allocated
  return counted(q);
}
void free(void* p) {
  uncount(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) { return counted(__libc_memalign(alignment, n)); }
void* aligned_alloc(std::size_t alignment, std::size_t n) { return counted(__libc_memalign(alignment, n)); }
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = counted(p);
  return 0;
}
}

std::int64_t hmco::test::counted_heap_bytes() { return in_use.load(std::memory_order_relaxed); }

#else

std::int64_t hmco::test::counted_heap_bytes() { return -1; }

#endif
