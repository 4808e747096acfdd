#pragma once
// Progress of a long study on stderr: runs done / total, env-steps/s, ETA. On a terminal one line
// redrawn a few times a second; otherwise (logs, CI) a plain line every `plain_interval`.
#include <chrono>
#include <cstdint>
#include <string>

namespace hmco::cli {

class Progress {
 public:
  Progress(std::int64_t total_runs, bool quiet);
  // Called often; prints only when due.
  void update(std::int64_t runs_done, std::int64_t env_steps);
  // The closing line (always printed unless quiet).
  void finish(std::int64_t runs_done, std::int64_t env_steps);

 private:
  std::string line(std::int64_t runs_done, std::int64_t env_steps) const;
  std::int64_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

}  // namespace hmco::cli
