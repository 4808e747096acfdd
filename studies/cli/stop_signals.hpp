#pragma once
// SIGINT/SIGTERM during `hmco run`: the first signal sets stop_flag() (no new run starts, the
// journal is synced, exit 130 with the resume command); a second one exits at once with 130 —
// the journal is valid up to its last whole record either way.
#include <atomic>

namespace hmco::cli {

void install_stop_signals();
std::atomic<bool>& stop_flag();

}  // namespace hmco::cli
