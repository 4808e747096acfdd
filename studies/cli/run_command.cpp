// `hmco run`: validate the study, run it on the engine's worker threads, and stream every finished
// run to the one writer thread (this thread) that owns the HDF5 file.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "analysis/results/result_writer.hpp"
#include "engine/runner.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/record_queue.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signals{0};

extern "C" void on_signal(int) {
  // First signal: stop dispatching new runs and close cleanly. Second: leave at once.
  if (g_signals.fetch_add(1) >= 1) std::_Exit(kExitInterrupted);
  g_stop.store(true);
}

}  // namespace

int run_command(const RunArgs& args) {
  std::vector<std::string> overrides = args.overrides;
  if (args.seed >= 0) overrides.push_back("study.seed=" + std::to_string(args.seed));
  Study study;
  try {
    study = config::load_study_file(args.study_path, overrides);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco run: %s\n", e.what());
    return kExitUsage;
  }
  const std::string output = args.output.empty() ? study.name + ".h5" : args.output;
  if (std::filesystem::exists(output) && !args.overwrite) {
    std::fprintf(stderr, "hmco run: %s exists; pass --overwrite to replace it\n", output.c_str());
    return kExitUsage;
  }
  if (args.threads < 0 || args.lanes < 0) {
    std::fprintf(stderr, "hmco run: --threads and --lanes must be ≥ 0 (0 = automatic)\n");
    return kExitUsage;
  }

  results::RunMetadata meta;
  meta.version = HMCO_VERSION;
  meta.git_commit = HMCO_GIT_COMMIT;
  meta.command_line = args.command_line;
  std::unique_ptr<results::ResultWriter> writer;
  try {
    writer = std::make_unique<results::ResultWriter>(output, study, meta);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco run: cannot create the result file: %s\n", e.what());
    return kExitFailure;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::vector<std::int64_t> runs(study.num_runs());
  for (std::int64_t r = 0; r < study.num_runs(); ++r) runs[r] = r;
  RecordQueue queue(4096);
  EngineSummary summary;
  const EngineOptions options{args.threads, args.lanes};
  std::thread compute([&] {
    run_study(study, runs, options, [&](RunRecord&& rec) { queue.push(std::move(rec)); }, &g_stop, &summary);
    queue.producers_done();
  });

  Progress progress(study.num_runs(), args.quiet);
  std::int64_t done = 0, steps = 0;
  std::string failure;
  RunRecord rec;
  while (!queue.drained()) {
    if (!queue.pop_for(&rec, std::chrono::milliseconds(200))) {
      progress.update(done, steps);
      continue;
    }
    const std::int64_t run_steps = rec.n_steps;
    try {
      writer->write(std::move(rec));
    } catch (const std::exception& e) {
      failure = e.what();
      g_stop.store(true);
      queue.close();
      break;
    }
    ++done;
    steps += run_steps;
    progress.update(done, steps);
  }
  compute.join();
  progress.finish(done, steps);
  if (!failure.empty()) {
    std::fprintf(stderr, "hmco run: writing %s failed: %s\n", writer->partial_path().c_str(), failure.c_str());
    return kExitFailure;
  }
  if (g_stop.load()) {
    try {
      writer->flush();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hmco run: %s\n", e.what());
    }
    std::fprintf(stderr, "hmco run: interrupted after %lld of %lld runs; partial results in %s\n",
                 static_cast<long long>(done), static_cast<long long>(study.num_runs()),
                 writer->partial_path().c_str());
    return kExitInterrupted;
  }
  meta.threads = summary.threads_used;
  meta.lanes = summary.lanes_used;
  meta.wall_seconds = summary.wall_seconds;
  meta.env_steps = summary.env_steps;
  try {
    writer->finish(meta);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco run: finishing %s failed: %s\n", output.c_str(), e.what());
    return kExitFailure;
  }
  if (!args.quiet)
    std::fprintf(stderr, "hmco run: wrote %s (%lld runs, %.3g env-steps in %.2f s = %.3g env-steps/s, %d threads, %d lanes)\n",
                 output.c_str(), static_cast<long long>(done), static_cast<double>(summary.env_steps),
                 summary.wall_seconds, summary.env_steps / std::max(1e-9, summary.wall_seconds),
                 summary.threads_used, summary.lanes_used);
  return kExitOk;
}

}  // namespace hmco::cli
