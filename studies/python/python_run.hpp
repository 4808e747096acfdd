#pragma once
// hmco._core.run: `hmco run` from Python, through the CLI's own steps (studies/cli/run_steps.hpp:
// prepare_run, the engine with the journal writer, finish_run), so a file from hmco.run has every
// data-safety guarantee of `hmco run` and the same bytes.
#include <pybind11/pybind11.h>

#include "studies/cli/commands.hpp"

namespace hmco::python {

struct RunResult {
  int code = 0;                          // the exit code `hmco run` would give (cli/commands.hpp)
  std::vector<std::string> messages;     // what `hmco run` would print on stderr, in order
  pybind11::object pending;              // the exception that stopped the run (KeyboardInterrupt), or None
};

// The numeric arguments of hmco.run as Python gave them (any int, float or object): checked here
// against the CLI's ranges, so an out-of-range value is exit code 2 with the CLI's message (hmco's
// UsageError), not a failed conversion at the binding.
struct PythonNumbers {
  pybind11::object threads, lanes, checkpoint_seconds, checkpoint_runs;
};

// Runs with the GIL released. `progress(runs_done, env_steps, final)` or None is called from this
// thread with the GIL held. One run at a time per process: they share the CLI's stop request.
// TypeError (raised) for a number argument of the wrong type.
RunResult run_study_file(cli::RunArgs args, const PythonNumbers& numbers, pybind11::object progress);

}  // namespace hmco::python
