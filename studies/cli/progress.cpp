#include "studies/cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace hmco::cli {

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

Progress::Progress(std::int64_t total_runs, bool quiet)
    : total_(total_runs), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

std::string Progress::line(std::int64_t runs_done, std::int64_t env_steps) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? env_steps / elapsed : 0.0;
  const double share = total_ > 0 ? static_cast<double>(runs_done) / total_ : 1.0;
  const std::string eta = runs_done > 0 ? format_duration(elapsed * (1.0 - share) / share) : "?";
  char buf[160];
  std::snprintf(buf, sizeof buf, "hmco: %lld/%lld runs (%.1f%%), %.3g env-steps/s, elapsed %s, ETA %s",
                static_cast<long long>(runs_done), static_cast<long long>(total_), 100.0 * share, rate,
                format_duration(elapsed).c_str(), eta.c_str());
  return buf;
}

void Progress::update(std::int64_t runs_done, std::int64_t env_steps) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const auto interval = tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(10000);
  if (now - last_ < interval) return;
  last_ = now;
  if (tty_) std::fprintf(stderr, "\r%s\033[K", line(runs_done, env_steps).c_str());
  else std::fprintf(stderr, "%s\n", line(runs_done, env_steps).c_str());
}

void Progress::finish(std::int64_t runs_done, std::int64_t env_steps) {
  if (quiet_) return;
  std::fprintf(stderr, tty_ ? "\r%s\033[K\n" : "%s\n", line(runs_done, env_steps).c_str());
}

}  // namespace hmco::cli
