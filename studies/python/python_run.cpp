#include "studies/python/python_run.hpp"

#include <mutex>

#include "studies/cli/command_error.hpp"
#include "studies/cli/run_steps.hpp"
#include "studies/cli/stop_signals.hpp"
#include "studies/config/cli_numbers.hpp"
#include "studies/python/python_progress.hpp"

namespace py = pybind11;

namespace hmco::python {
namespace {

// The decimal text of an integer argument (any size: the range check reads the text); TypeError
// for anything that is not an integer (a bool neither).
std::string int_text(const py::object& value, const char* name) {
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    throw py::type_error(std::string(name) + " must be an int, not " + py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  return py::str(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()))).cast<std::string>();
}

// The text of a real-number argument (an int or a float).
std::string real_text(const py::object& value, const char* name) {
  if (!PyBool_Check(value.ptr()) && PyIndex_Check(value.ptr())) return int_text(value, name);
  if (PyBool_Check(value.ptr()) || !PyFloat_Check(value.ptr()))
    throw py::type_error(std::string(name) + " must be a number, not " + py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  return py::repr(value).cast<std::string>();
}

// The option checks main.cpp makes for hmco run, in its words (hmco.run's names for the options).
std::string take_numbers(const PythonNumbers& n, cli::RunArgs* a) {
  std::int64_t threads = 0, lanes = 0, runs = 0;
  double seconds = 0;
  for (const std::string& m :
       {config::parse_int_arg("threads", int_text(n.threads, "threads"), 0, cli::kMaxThreads, &threads),
        config::parse_int_arg("lanes", int_text(n.lanes, "lanes"), 0, cli::kMaxLanes, &lanes),
        config::parse_number_arg("checkpoint_seconds", real_text(n.checkpoint_seconds, "checkpoint_seconds"), 0,
                                 cli::kMaxCheckpointSeconds, true, false, &seconds),
        config::parse_int_arg("checkpoint_runs", int_text(n.checkpoint_runs, "checkpoint_runs"), 1,
                              cli::kMaxCheckpointRuns, &runs, "[1, 1e12]")})
    if (!m.empty()) return m;
  a->threads = static_cast<int>(threads);
  a->lanes = static_cast<int>(lanes);
  a->checkpoint_seconds = seconds;
  a->checkpoint_runs = runs;
  return "";
}

std::mutex g_one_run;

}  // namespace

RunResult run_study_file(cli::RunArgs args, const PythonNumbers& numbers, py::object progress) {
  RunResult result;
  if (const std::string problem = take_numbers(numbers, &args); !problem.empty()) {
    result.code = cli::kExitUsage;
    result.messages.push_back("hmco run: " + problem);
    result.pending = py::none();
    return result;
  }
  std::vector<std::string> messages;
  args.report = [&messages](const std::string& m) { messages.push_back(m); };
  std::atomic<bool>& stop = cli::stop_flag();
  PythonProgress sink(std::move(progress), stop);  // destroyed with the GIL held, after the release below
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> one_run(g_one_run);  // taken without the GIL: no deadlock with a waiter
    stop.store(false);  // this process's earlier run may have been interrupted
    try {
      result.code = cli::run_in_process(args, &sink);
    } catch (const cli::CommandError& e) {
      result.code = e.exit_code();
      messages.push_back("hmco run: " + std::string(e.what()));
    } catch (const std::exception& e) {  // what main() would report
      result.code = cli::kExitFailure;
      messages.push_back("hmco: " + std::string(e.what()));
    }
    stop.store(false);
  }
  result.messages = std::move(messages);
  result.pending = sink.pending();
  return result;
}

}  // namespace hmco::python
