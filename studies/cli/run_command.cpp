// `hmco run`: validate the study, run it on the engine's worker threads, and stream every finished
// run to the one writer thread (this thread) that owns the HDF5 file.
//
// Reliability (issue 6):
// - The writer checkpoints (ResultWriter CheckpointPolicy): finished runs reach OUT.h5.partial at
//   least every --checkpoint-seconds and every --checkpoint-runs runs, data before the status that
//   marks them done; a crash loses at most the runs since the last checkpoint.
// - SIGINT/SIGTERM: no new run starts, runs in flight are dropped, the finished ones are flushed,
//   the exact resume command is printed, exit 130. A second signal exits at once (_Exit(130)),
//   leaving the .partial file of the last checkpoint.
// - --resume: the old .partial file is moved aside to OUT.h5.partial.prev, its readable finished runs
//   are copied into a fresh .partial (result_salvage.hpp), only the remaining runs are computed.
//   The .prev file is deleted once the copy is flushed; if it is still there, the previous resume
//   died while copying and .prev (not the half-built .partial) is the file to resume from.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_salvage.hpp"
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

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A word as a POSIX shell reads it back (single quotes unless it is plainly safe).
std::string shell_quote(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of(
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+=./:,@%") == std::string::npos;
  if (safe) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The command that continues this study: same study, output and overrides, plus --resume.
std::string resume_command(const RunArgs& args, const std::string& output) {
  std::string program = args.command_line.substr(0, args.command_line.find(' '));
  if (program.empty()) program = "hmco";
  std::string cmd = shell_quote(program) + " run " + shell_quote(args.study_path) + " -o " + shell_quote(output);
  for (const std::string& o : args.overrides) cmd += " --set " + shell_quote(o);
  if (args.seed >= 0) cmd += " --seed " + std::to_string(args.seed);
  if (args.threads > 0) cmd += " --threads " + std::to_string(args.threads);
  if (args.lanes > 0) cmd += " --lanes " + std::to_string(args.lanes);
  if (!args.shard.empty()) cmd += " --shard " + args.shard;
  return cmd + " --resume";
}

// The first line where two texts differ, for the config-mismatch message.
std::string first_difference(const std::string& stored, const std::string& now) {
  std::istringstream a(stored), b(now);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la)), more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return "(they differ only in line endings)";
    if (!more_a) la = "(end of text)";
    if (!more_b) lb = "(end of text)";
    if (la != lb) return "line " + std::to_string(line) + ": partial file has `" + la + "`, this study has `" + lb + "`";
  }
}

// Where a resumed study's old finished runs are read from (see the file comment); empty = none.
std::string resume_source(const std::string& partial, const std::string& previous) {
  if (std::filesystem::exists(previous)) return previous;
  if (std::filesystem::exists(partial)) return partial;
  return {};
}

}  // namespace

int run_command(const RunArgs& args) {
  install_signal_handlers();
  std::vector<std::string> overrides = args.overrides;
  if (args.seed >= 0) overrides.push_back("study.seed=" + std::to_string(args.seed));
  Study study;
  try {
    study = config::load_study_file(args.study_path, overrides);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco run: %s\n", e.what());
    return kExitUsage;
  }
  // --shard I/N: this process computes runs [I·R/N, (I+1)·R/N) only (hmco merge joins the files).
  std::int64_t shard_first = 0, shard_end = study.num_runs();
  if (!args.shard.empty()) {
    long long index = -1, count = 0;
    char tail = 0;
    if (std::sscanf(args.shard.c_str(), "%lld/%lld%c", &index, &count, &tail) != 2 || count < 1 || index < 0 ||
        index >= count || count > study.num_runs()) {
      std::fprintf(stderr, "hmco run: --shard %s: expected I/N with 0 ≤ I < N ≤ %lld (the study's runs)\n",
                   args.shard.c_str(), static_cast<long long>(study.num_runs()));
      return kExitUsage;
    }
    shard_first = study.num_runs() * index / count;
    shard_end = study.num_runs() * (index + 1) / count;
  }
  const std::int64_t shard_runs = shard_end - shard_first;
  const std::string output = args.output.empty() ? study.name + ".h5" : args.output;
  const std::string partial = output + ".partial", previous = partial + ".prev";
  if (std::filesystem::exists(output) && !args.overwrite) {
    std::fprintf(stderr, "hmco run: %s exists; pass --overwrite to replace it\n", output.c_str());
    return kExitUsage;
  }
  if (args.threads < 0 || args.lanes < 0) {
    std::fprintf(stderr, "hmco run: --threads and --lanes must be ≥ 0 (0 = automatic)\n");
    return kExitUsage;
  }
  if (!(args.checkpoint_seconds > 0) || args.checkpoint_runs < 1) {
    std::fprintf(stderr, "hmco run: --checkpoint-seconds must be > 0 and --checkpoint-runs ≥ 1\n");
    return kExitUsage;
  }
  if (!args.resume && !args.overwrite && (std::filesystem::exists(partial) || std::filesystem::exists(previous))) {
    std::fprintf(stderr,
                 "hmco run: %s exists (an interrupted run of this output); pass --resume to continue it or "
                 "--overwrite to start over\n",
                 partial.c_str());
    return kExitUsage;
  }

  if (!args.resume) {
    // --overwrite starts over: a stale .prev must not be taken for this run's by a later --resume.
    std::error_code ignored;
    std::filesystem::remove(previous, ignored);
  }

  // --resume: check the old file before touching anything.
  std::string source;
  results::PartialInfo old;
  if (args.resume) {
    source = resume_source(partial, previous);
    if (source.empty()) {
      std::fprintf(stderr, "hmco run: --resume: no partial result file %s to resume; run without --resume to start\n",
                   partial.c_str());
      return kExitUsage;
    }
    try {
      old = results::inspect_partial(source);
    } catch (const results::FormatError& e) {
      std::fprintf(stderr, "hmco run: --resume: cannot resume from %s: %s\nhmco run: start over with --overwrite (without --resume)\n",
                   source.c_str(), e.what());
      return kExitUsage;
    }
    if (old.version != HMCO_VERSION) {
      std::fprintf(stderr, "hmco run: --resume: %s was written by hmco %s, this is hmco %s; results could differ, "
                   "so it cannot be resumed (start over with --overwrite)\n",
                   source.c_str(), old.version.c_str(), HMCO_VERSION);
      return kExitUsage;
    }
    if (old.config_toml != study.resolved_toml) {
      std::fprintf(stderr, "hmco run: --resume: %s was started with another study config (same study file, --set "
                   "and --seed are needed): %s\n",
                   source.c_str(), first_difference(old.config_toml, study.resolved_toml).c_str());
      return kExitUsage;
    }
    if (source == partial) {
      std::error_code error;
      std::filesystem::rename(partial, previous, error);
      if (error) {
        std::fprintf(stderr, "hmco run: --resume: cannot move %s aside: %s\n", partial.c_str(), error.message().c_str());
        return kExitFailure;
      }
      source = previous;
    }
  }

  results::RunMetadata meta;
  meta.version = HMCO_VERSION;
  meta.git_commit = HMCO_GIT_COMMIT;
  meta.command_line = args.command_line;
  meta.shard = args.shard;
  std::unique_ptr<results::ResultWriter> writer;
  try {
    writer = std::make_unique<results::ResultWriter>(
        output, study, meta, results::CheckpointPolicy{args.checkpoint_seconds, args.checkpoint_runs});
    writer->expect_runs(shard_first, shard_end);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco run: cannot create the result file: %s\n", e.what());
    return kExitFailure;
  }
  const std::string how_to_resume = resume_command(args, output);

  // Copy the finished runs of the old file, then drop it.
  std::int64_t old_steps = 0;
  if (args.resume) {
    results::SalvageReport report;
    try {
      report = results::salvage_runs(source, study, [&](RunRecord&& rec) {
        writer->write(std::move(rec));
        writer->checkpoint_if_due();
      });
      writer->flush();
    } catch (const results::FormatError& e) {
      std::fprintf(stderr, "hmco run: --resume: cannot resume from %s: %s\n", source.c_str(), e.what());
      return kExitUsage;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hmco run: --resume: copying the finished runs of %s failed: %s\nhmco run: %s is kept; "
                   "fix the problem and resume with:\n  %s\n",
                   source.c_str(), e.what(), source.c_str(), how_to_resume.c_str());
      return kExitFailure;
    }
    std::error_code error;
    std::filesystem::remove(previous, error);
    old_steps = report.env_steps;
    for (const std::string& p : report.problems) std::fprintf(stderr, "hmco run: --resume: unreadable, recomputed: %s\n", p.c_str());
    std::fprintf(stderr, "hmco run: resuming %s: %lld of %lld runs already done%s, computing the other %lld\n",
                   partial.c_str(), static_cast<long long>(report.runs_done), static_cast<long long>(shard_runs),
                   report.runs_unreadable > 0 ? (" (" + std::to_string(report.runs_unreadable) + " unreadable)").c_str() : "",
                   static_cast<long long>(shard_runs - report.runs_done));  // even with --quiet: say what resumed
  }

  std::vector<std::int64_t> runs;
  for (std::int64_t r = shard_first; r < shard_end; ++r)
    if (!writer->received(r)) runs.push_back(r);
  const std::int64_t already = shard_runs - static_cast<std::int64_t>(runs.size());
  RecordQueue queue(4096);
  EngineSummary summary;
  const EngineOptions options{args.threads, args.lanes};
  std::thread compute([&] {
    run_study(study, runs, options, [&](RunRecord&& rec) { queue.push(std::move(rec)); }, &g_stop, &summary);
    queue.producers_done();
  });

  Progress progress(shard_runs, args.quiet);
  std::int64_t done = already, steps = 0;
  std::string failure;
  RunRecord rec;
  const auto fail_writing = [&](const std::exception& e) {
    failure = e.what();
    g_stop.store(true);
    queue.close();
  };
  while (!queue.drained()) {
    if (!queue.pop_for(&rec, std::chrono::milliseconds(200))) {
      try {
        writer->checkpoint_if_due();
      } catch (const std::exception& e) {
        fail_writing(e);
        break;
      }
      progress.update(done, steps);
      continue;
    }
    const std::int64_t run_steps = rec.n_steps;
    try {
      writer->write(std::move(rec));
    } catch (const std::exception& e) {
      fail_writing(e);
      break;
    }
    ++done;
    steps += run_steps;
    progress.update(done, steps);
  }
  compute.join();
  progress.finish(done, steps);
  meta.threads = summary.threads_used;
  meta.lanes = summary.lanes_used;
  meta.wall_seconds = old.wall_seconds + summary.wall_seconds;
  meta.env_steps = old_steps + summary.env_steps;
  if (!failure.empty()) {
    std::fprintf(stderr,
                 "hmco run: writing %s failed: %s\nhmco run: the runs of the last checkpoint are kept in %s; "
                 "once the problem is fixed (e.g. disk space freed), resume with:\n  %s\n",
                 partial.c_str(), failure.c_str(), partial.c_str(), how_to_resume.c_str());
    return kExitFailure;
  }
  if (g_stop.load()) {
    bool saved = true;
    try {
      writer->write_progress(meta);
      writer->flush();
    } catch (const std::exception& e) {
      saved = false;
      std::fprintf(stderr, "hmco run: %s\n", e.what());
    }
    std::fprintf(stderr, "hmco run: interrupted after %lld of %lld runs; %s in %s\nhmco run: resume with:\n  %s\n",
                 static_cast<long long>(done), static_cast<long long>(shard_runs),
                 saved ? "finished runs saved" : "the runs of the last checkpoint are", partial.c_str(),
                 how_to_resume.c_str());
    return kExitInterrupted;
  }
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
