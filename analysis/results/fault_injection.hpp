#pragma once
// Test-only fault injection for the file-writing paths. The `hmco` program (studies/cli/main.cpp)
// passes the environment variable HMCO_TEST_FAULT=<point>:<n> to configure_fault_injection(); the
// library itself reads no environment. Then the n-th time (1-based) the writing code reaches
// `point`, inject_fault(point) throws the error a full disk gives (ENOSPC) before that operation
// touches any file. Points: journal_create, journal_append, journal_sync, h5_create, h5_write,
// h5_flush, h5_close, stamp, publish, journal_remove. The reliability tests walk every point to prove
// that a failure at any of them exits 1, keeps every finished run and resumes to the uninterrupted
// file. Never set outside tests.
#include <string>

namespace hmco::results {

// "<point>:<n>", or empty to switch injection off. Call before any writing starts.
void configure_fault_injection(const std::string& spec);

// Throws std::system_error(ENOSPC) naming `point` when the configured fault selects this occurrence.
void inject_fault(const char* point);

}  // namespace hmco::results
