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

// The option checks main.cpp makes for hmco run, in its words (hmco.run's names for the options).
std::string option_problem(const cli::RunArgs& a) {
  std::int64_t v = 0;
  double x = 0;
  for (const std::string& m :
       {config::parse_int_arg("threads", std::to_string(a.threads), 0, cli::kMaxThreads, &v),
        config::parse_int_arg("lanes", std::to_string(a.lanes), 0, cli::kMaxLanes, &v),
        config::parse_number_arg("checkpoint_seconds", std::to_string(a.checkpoint_seconds), 0,
                                 cli::kMaxCheckpointSeconds, true, false, &x),
        config::parse_int_arg("checkpoint_runs", std::to_string(a.checkpoint_runs), 1, cli::kMaxCheckpointRuns, &v,
                              "[1, 1e12]")})
    if (!m.empty()) return m;
  return "";
}

std::mutex g_one_run;

}  // namespace

RunResult run_study_file(cli::RunArgs args, py::object progress) {
  RunResult result;
  if (const std::string problem = option_problem(args); !problem.empty()) {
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
