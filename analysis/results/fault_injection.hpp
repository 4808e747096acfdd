#pragma once
// Test-only fault injection for the file-writing paths. With the environment variable
//     HMCO_TEST_FAULT=<point>:<n>
// the n-th time (1-based) the writing code reaches `point`, inject_fault(point) throws the error a
// full disk gives (ENOSPC), before that operation touches any file. Points: journal_create,
// journal_append, journal_sync, h5_create, h5_write, h5_flush, h5_close, stamp, publish (rename),
// journal_remove. The reliability tests walk every point to prove that a failure at any of them
// exits 1, keeps every finished run and resumes to the uninterrupted file. Never set it outside tests.
namespace hmco::results {

// Throws std::system_error(ENOSPC) naming `point` when HMCO_TEST_FAULT selects this occurrence.
void inject_fault(const char* point);

}  // namespace hmco::results
