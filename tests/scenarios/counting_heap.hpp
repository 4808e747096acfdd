#pragma once
// Heap bytes this process has in use, counted by malloc, calloc, realloc, posix_memalign,
// aligned_alloc, memalign and free themselves (counting_heap.cpp interposes them over glibc's, in
// the program that links it): what a block of code really allocates, tcache and bins aside.
// −1 in a sanitizer build (its allocator is the sanitizer's, not interposed).
#include <cstdint>

namespace hmco::test {

std::int64_t counted_heap_bytes();

}  // namespace hmco::test
