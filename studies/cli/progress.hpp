#pragma once
// Progress of a long study on stderr: runs done / total, env-steps/s, ETA. On a terminal one line
// redrawn a few times a second; otherwise (logs, CI) a plain line every `plain_interval`.
#include <chrono>
#include <cstdint>
#include <string>

namespace hmco::cli {

// Where the writer loop reports the runs appended: stderr for the CLI (Progress), a Python callback
// for hmco.run (studies/python). update() is called on the writer thread at least every 200 ms
// (journal_appender.cpp), so a sink may also poll for a stop there.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // Called often; a sink shows it only when due.
  virtual void update(std::int64_t runs_done, std::int64_t env_steps) = 0;
  // Once, when the engine has stopped.
  virtual void finish(std::int64_t runs_done, std::int64_t env_steps) = 0;
};

class Progress : public ProgressSink {
 public:
  Progress(std::int64_t total_runs, bool quiet);
  // Called often; prints only when due.
  void update(std::int64_t runs_done, std::int64_t env_steps) override;
  // The closing line (always printed unless quiet).
  void finish(std::int64_t runs_done, std::int64_t env_steps) override;

 private:
  std::string line(std::int64_t runs_done, std::int64_t env_steps) const;
  std::int64_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

}  // namespace hmco::cli
