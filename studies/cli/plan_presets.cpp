// `hmco plan` (the expanded grid and its memory/disk bounds, before any work) and `hmco presets`
// (the studies shipped).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "studies/cli/commands.hpp"
#include "studies/cli/plan_report.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/cli/stop_signals.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

// How to size a cluster job (MPI ranks, or shards): the work, what one rank needs, and how to turn
// the work into time with a rate measured on the cluster's own cores.
std::string job_sizing_text(const Study& study) {
  const double steps = env_step_bound(study);
  const ResourceBounds one = resource_bounds(study, 1, 0);
  char buf[1024];
  if (study.precise()) {  // one process only, for now (run_command.cpp)
    std::snprintf(buf, sizeof buf,
                  "sizing a job (mpirun -n P hmco run ... --threads T, or --shard I/N + hmco merge; shards split the "
                  "cells):\n"
                  "  work: at most %lld runs (cells × max_replicates), ≤ %.3g env-steps (upper bounds: cells stop "
                  "when precise enough, runs that converge stop early)\n",
                  static_cast<long long>(study.num_runs()), steps);
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "sizing a job (mpirun -n P hmco run ... --threads T, or --shard I/N + hmco merge):\n"
                "  work: %lld runs, ≤ %.3g env-steps (an upper bound: runs that converge stop early)\n"
                "  each extra rank with --threads 1: memory ≤ %s (engine and its record queue); only rank 0 writes "
                "files\n"
                "  time ≤ env-steps / (env-steps/s per core × cores); measure the rate on the cluster's cores with a "
                "short run, e.g. --set study.replicates=2 (its last line prints env-steps/s)\n",
                static_cast<long long>(study.num_runs()), steps,
                human_bytes(one.engine_bytes + one.queue_bytes).c_str());
  return buf;
}

}  // namespace

double env_step_bound(const Study& study) {
  double steps = 0;
  for (const CellOptions& cell : study.cells)
    steps += static_cast<double>(study.replicates) * static_cast<double>(config::episode_bound(cell)) *
             cell.learning.horizon;
  return steps;
}

std::string working_directory() {
  std::error_code error;
  const std::filesystem::path here = std::filesystem::current_path(error);
  return error ? "." : here.string();
}

std::string plan_report(const Study& study, const std::string& directory) {
  // What `hmco run` with its default threads and lanes would need, against what the output
  // directory and this machine have now.
  const ResourceBounds bounds = resource_bounds(study, 0, 0);
  return config::plan_text(study) +
         resource_plan_text(bounds, available_memory_bytes(), available_disk_bytes(directory), directory) +
         job_sizing_text(study);
}

int plan_command(const std::string& study_path, const std::vector<std::string>& overrides) {
  install_stop_signals();  // SIGINT/SIGTERM end a long expansion with exit 130
  try {
    const Study study = config::load_study_file(study_path, overrides, &stop_flag());
    std::fputs(plan_report(study, working_directory()).c_str(), stdout);
    return kExitOk;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco plan: %s\n", e.what());
    return kExitUsage;
  } catch (const config::LoadInterrupted& e) {
    std::fprintf(stderr, "hmco plan: %s\n", e.what());
    return kExitInterrupted;
  }
}

int presets_command(const std::string& presets_dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const char* group : {"thesis", "sweeps", "beyond"}) {
    const fs::path dir = fs::path(presets_dir) / group;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "hmco presets: no studies found under %s\n", presets_dir.c_str());
    return kExitFailure;
  }
  for (const fs::path& f : files) {
    std::string summary;
    try {
      const Study s = config::load_study_file(f.string(), {});
      char buf[96];
      std::snprintf(buf, sizeof buf, "%zu cells × %d replicates = %lld runs", s.cells.size(), s.replicates,
                    static_cast<long long>(s.num_runs()));
      summary = buf;
    } catch (const config::ConfigError& e) {
      summary = std::string("INVALID: ") + e.what();
    }
    std::printf("%-48s %s\n", fs::relative(f, presets_dir).string().c_str(), summary.c_str());
  }
  return kExitOk;
}

}  // namespace hmco::cli
