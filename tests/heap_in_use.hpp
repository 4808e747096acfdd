#pragma once
// Heap bytes in use by this process (glibc's main arena + mmapped blocks), for tests that hold a
// memory bound against what is really allocated; −1 where glibc's allocator is absent or replaced
// (AddressSanitizer and ThreadSanitizer bring their own, which mallinfo2 does not see).
#include <cstdint>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "tests/sanitized.hpp"

namespace hmco::test {

inline std::int64_t heap_in_use() {
#if defined(HMCO_SANITIZED)
  return -1;
#elif defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 m = mallinfo2();
  return static_cast<std::int64_t>(m.uordblks + m.hblkhd);
#else
  return -1;
#endif
}

}  // namespace hmco::test
