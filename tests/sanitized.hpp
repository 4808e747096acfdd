#pragma once
// HMCO_SANITIZED is defined when this test (and so the hmco it starts) is built with AddressSanitizer
// or ThreadSanitizer: gcc says so by __SANITIZE_*__, clang by __has_feature. Such a process reserves
// terabytes of shadow address space, so an address-space cap (ulimit -v) cannot be applied to it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HMCO_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define HMCO_SANITIZED 1
#endif
#endif
