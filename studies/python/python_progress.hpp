#pragma once
// The progress sink of hmco.run. The writer loop of `hmco run` (studies/cli/journal_appender.cpp)
// calls it at least every 200 ms with the GIL released; at most every 100 ms it takes the GIL to
// run Python's signal handlers (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt there) and the
// Python callback. An exception from either sets the run's stop request — the engine then stops as
// on SIGINT for the CLI — and is kept for hmco.run to raise once the journal is safe.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <cstdint>

#include "studies/cli/progress.hpp"

namespace hmco::python {

class PythonProgress : public cli::ProgressSink {
 public:
  // `callback(runs_done, env_steps, final)` or None; `stop` is the engine's stop request.
  PythonProgress(pybind11::object callback, std::atomic<bool>& stop) : callback_(std::move(callback)), stop_(stop) {}
  void update(std::int64_t runs_done, std::int64_t env_steps) override { poll(runs_done, env_steps, false); }
  void finish(std::int64_t runs_done, std::int64_t env_steps) override { poll(runs_done, env_steps, true); }
  // The exception that stopped the run (KeyboardInterrupt, or one from the callback), or None.
  // Read and destroyed with the GIL held.
  pybind11::object pending() const { return pending_; }

 private:
  void poll(std::int64_t runs_done, std::int64_t env_steps, bool final);
  pybind11::object callback_;
  std::atomic<bool>& stop_;
  pybind11::object pending_ = pybind11::none();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace hmco::python
