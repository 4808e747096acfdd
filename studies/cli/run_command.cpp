// `hmco run`: validate the study, run it on the engine's worker threads, and stream every finished
// run to the one writer thread (this thread).
//
// Data safety (analysis/results/output_files.hpp, run_journal.hpp):
// - The output is owned: the lock OUT.h5.lock is taken before any file is looked at or touched, so
//   a second `hmco run` (or `--overwrite`) on the same output is refused, naming the first.
// - Every finished run is appended at once to the journal OUT.h5.partial (append-only, one CRC'd
//   record per run) and made durable (fdatasync) at least every --checkpoint-seconds and every
//   --checkpoint-runs runs; a crash or a full disk can lose only the runs not yet appended.
// - When every run is in the journal, the result file is written once from it as OUT.h5.building,
//   checksummed, and renamed to OUT.h5; only then is the journal deleted.
// - SIGINT/SIGTERM: no new run starts, runs in flight are dropped, the journal is synced, the exact
//   resume command is printed, exit 130. A second signal exits at once (_Exit(130)): the journal
//   is valid up to its last whole record either way.
// - --resume: the journal is read back (its damaged tail, if any, cut off) and appended to; only the
//   runs not in it are computed. A run depends only on (config, seed, run index), so the resumed
//   file equals an uninterrupted run.
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>


#include <optional>

#include "analysis/results/fault_injection.hpp"
#include "analysis/results/output_files.hpp"
#include "analysis/results/result_from_journal.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "engine/runner.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/record_queue.hpp"
#include "studies/cli/resource_bounds.hpp"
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

void inject_journal_remove_fault() { results::inject_fault("journal_remove"); }

}  // namespace

namespace {

// Everything that ends the writer loop early, with what to tell the user.
struct Stop {
  std::string failure;                // the journal could not be written
  std::exception_ptr engine_error;    // the engine threw (e.g. out of memory)
};

std::string what_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::bad_alloc&) {
    return "out of memory (std::bad_alloc) in the engine; reduce --lanes or the study's size";
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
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
  if (args.threads < 0 || args.lanes < 0) {
    std::fprintf(stderr, "hmco run: --threads and --lanes must be ≥ 0 (0 = automatic)\n");
    return kExitUsage;
  }
  if (!(args.checkpoint_seconds > 0) || args.checkpoint_runs < 1) {
    std::fprintf(stderr, "hmco run: --checkpoint-seconds must be > 0 and --checkpoint-runs ≥ 1\n");
    return kExitUsage;
  }
  const std::string output = args.output.empty() ? study.name + ".h5" : args.output;
  results::OutputFiles files;
  std::unique_ptr<results::OutputLock> lock;
  try {
    files = results::output_files(output);
    lock = std::make_unique<results::OutputLock>(files.lock, args.command_line);
  } catch (const results::UsageError& e) {
    std::fprintf(stderr, "hmco run: %s\n", e.what());
    return kExitUsage;
  }
  // From here on this process owns every file of the output.
  const auto exists = results::path_exists;
  if (exists(files.final_path) && !args.overwrite) {
    std::fprintf(stderr, "hmco run: %s exists; pass --overwrite to replace it\n", files.final_path.c_str());
    return kExitUsage;
  }
  if (!args.resume && !args.overwrite && exists(files.journal)) {
    std::fprintf(stderr,
                 "hmco run: %s exists (the journal of an interrupted run of this output); pass --resume to "
                 "continue it, or --overwrite to discard it and start over\n",
                 files.journal.c_str());
    return kExitUsage;
  }
  if (args.resume && !exists(files.journal)) {
    std::fprintf(stderr, "hmco run: --resume: no journal %s to resume; run without --resume to start\n",
                 files.journal.c_str());
    return kExitUsage;
  }
  const std::string how_to_resume = resume_command(args, output);
  if (!args.ignore_resource_limits) {
    const std::string dir = results::parent_directory(output);
    const std::string refusal = check_resources(resource_bounds(study, args.threads, args.lanes),
                                                available_memory_bytes(), available_disk_bytes(dir), dir);
    if (!refusal.empty()) {
      std::fprintf(stderr, "hmco run: %s\n", refusal.c_str());
      return kExitUsage;
    }
  }

  results::RunMetadata meta;
  meta.version = HMCO_VERSION;
  meta.git_commit = HMCO_GIT_COMMIT;
  meta.command_line = args.command_line;
  meta.shard = args.shard;
  const results::RecordShape shape = results::record_shape(study);
  results::JournalScan scan;
  std::optional<results::JournalWriter> journal;
  try {
    results::remove_file(files.building);  // a result file left half-written by a killed run
    if (args.resume) {
      try {
        scan = results::scan_journal(files.journal);
      } catch (const results::FormatError& e) {
        std::fprintf(stderr, "hmco run: --resume: cannot resume from %s: %s\nhmco run: to discard it and start "
                     "over, run without --resume and with --overwrite\n", files.journal.c_str(), e.what());
        return kExitUsage;
      }
      const results::JournalHeader& h = scan.header;
      std::string mismatch;
      if (h.hmco_version != HMCO_VERSION)
        mismatch = "it was written by hmco " + h.hmco_version + ", this is hmco " HMCO_VERSION " (results could differ)";
      else if (h.config_toml != study.resolved_toml)
        mismatch = "it was started with another study config (the same study file, --set and --seed are needed): " +
                   first_difference(h.config_toml, study.resolved_toml);
      else if (h.shape.runs != shape.runs || h.shape.updates != shape.updates || h.shape.params != shape.params ||
               h.shape.agents != shape.agents || h.shape.episodes != shape.episodes)
        mismatch = "its study shape differs from this study's";
      else if (h.first_run != shard_first || h.end_run != shard_end)
        mismatch = (h.shard.empty() ? std::string("it holds the whole study, not a shard; resume it without --shard")
                                    : "it is shard " + h.shard + "; resume it with --shard " + h.shard) +
                   (args.shard.empty() ? "" : " instead of --shard " + args.shard);
      if (!mismatch.empty()) {
        std::fprintf(stderr, "hmco run: --resume: cannot resume %s: %s\n", files.journal.c_str(), mismatch.c_str());
        return kExitUsage;
      }
      if (!scan.tail_problem.empty())
        std::fprintf(stderr, "hmco run: --resume: %s: reading stopped at %s; the %lld bytes from there on are cut off "
                     "and the runs they held computed again\n", files.journal.c_str(), scan.tail_problem.c_str(),
                     static_cast<long long>(scan.file_bytes - scan.valid_bytes));
      journal.emplace(results::JournalWriter::reopen(files.journal, scan));
      std::fprintf(stderr, "hmco run: resuming %s: %lld of %lld runs already done, computing the other %lld\n",
                   files.journal.c_str(), static_cast<long long>(scan.runs_done), static_cast<long long>(shard_runs),
                   static_cast<long long>(shard_runs - scan.runs_done));  // even with --quiet: say what resumed
    } else {
      results::remove_file(files.journal);  // --overwrite: a symlink is removed, never followed
      results::JournalHeader header;
      header.hmco_version = meta.version;
      header.git_commit = meta.git_commit;
      header.command_line = meta.command_line;
      header.shard = meta.shard;
      header.config_toml = study.resolved_toml;
      header.shape = shape;
      header.first_run = shard_first;
      header.end_run = shard_end;
      journal.emplace(results::JournalWriter::create(files.journal, header));
      scan.header = header;
      scan.offsets.assign(static_cast<std::size_t>(shape.runs), -1);
    }
  } catch (const std::exception& e) {
    if (args.resume)
      std::fprintf(stderr, "hmco run: %s\nhmco run: %s is unchanged; once the problem is fixed, resume with:\n  %s\n",
                   e.what(), files.journal.c_str(), how_to_resume.c_str());
    else
      std::fprintf(stderr, "hmco run: cannot start the study: %s\nhmco run: nothing was written; once the problem is "
                   "fixed, run the same command again\n", e.what());
    return kExitFailure;
  }

  std::vector<std::int64_t> runs;
  for (std::int64_t r = shard_first; r < shard_end; ++r)
    if (scan.offsets[static_cast<std::size_t>(r)] < 0) runs.push_back(r);
  const std::int64_t already = shard_runs - static_cast<std::int64_t>(runs.size());
  RecordQueue queue(kRecordQueueCapacity);
  EngineSummary summary;
  Stop stop;
  const EngineOptions options{args.threads, args.lanes};
  std::thread compute([&] {
    try {
      run_study(study, runs, options, [&](RunRecord&& rec) { queue.push(std::move(rec)); }, &g_stop, &summary);
    } catch (...) {
      stop.engine_error = std::current_exception();
      g_stop.store(true);
    }
    queue.producers_done();
  });

  Progress progress(shard_runs, args.quiet);
  std::int64_t done = already, steps = 0, unsynced = 0;
  auto last_sync = std::chrono::steady_clock::now();
  const auto sync_if_due = [&] {
    if (unsynced == 0) return;
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_sync).count();
    if (unsynced < args.checkpoint_runs && since < args.checkpoint_seconds) return;
    journal->sync();
    unsynced = 0;
    last_sync = std::chrono::steady_clock::now();
  };
  RunRecord rec;
  while (!queue.drained()) {
    try {
      if (!queue.pop_for(&rec, std::chrono::milliseconds(200))) {
        sync_if_due();
        progress.update(done, steps);
        continue;
      }
      const std::int64_t run_steps = rec.n_steps;
      // The scan stays the journal's index, so the result file is built without reading it twice.
      scan.offsets[static_cast<std::size_t>(rec.spec.run)] = journal->append(rec);
      ++scan.runs_done;
      ++done;
      ++unsynced;
      steps += run_steps;
      sync_if_due();
    } catch (const std::exception& e) {
      stop.failure = e.what();
      g_stop.store(true);
      queue.close();
      break;
    }
    progress.update(done, steps);
  }
  compute.join();
  progress.finish(done, steps);
  meta.threads = summary.threads_used;
  meta.lanes = summary.lanes_used;
  meta.wall_seconds = scan.progress.wall_seconds + summary.wall_seconds;
  meta.env_steps = scan.progress.env_steps + summary.env_steps;
  if (!stop.failure.empty() || stop.engine_error || g_stop.load()) {
    // Keep what was spent, then make every appended run durable.
    try {
      if (!journal->failed()) journal->append_progress({summary.wall_seconds, summary.env_steps, meta.threads, meta.lanes});
      journal->close();
    } catch (const std::exception& e) {
      if (stop.failure.empty()) stop.failure = e.what();
    }
    if (!stop.failure.empty() || stop.engine_error) {
      std::fprintf(stderr, "hmco run: %s\nhmco run: the %lld finished runs before the failure are safe in %s; once "
                   "the problem is fixed (e.g. disk space freed), resume with:\n  %s\n",
                   stop.engine_error ? what_of(stop.engine_error).c_str() : ("writing " + files.journal + " failed: " +
                                                                              stop.failure).c_str(),
                   static_cast<long long>(done), files.journal.c_str(), how_to_resume.c_str());
      return kExitFailure;
    }
    std::fprintf(stderr, "hmco run: interrupted after %lld of %lld runs; finished runs saved in %s\nhmco run: resume with:\n  %s\n",
                 static_cast<long long>(done), static_cast<long long>(shard_runs), files.journal.c_str(),
                 how_to_resume.c_str());
    return kExitInterrupted;
  }
  // Every run is in the journal: write the result file from it, publish it, then drop the journal.
  try {
    journal->close();
    if (scan.runs_done != shard_runs)
      throw std::runtime_error(files.journal + ": holds " + std::to_string(scan.runs_done) + " of " +
                               std::to_string(shard_runs) + " runs after the study ended");
    results::write_result_from_journal(files.journal, scan, study, meta, files.building, true, &g_stop);
    results::publish(files.building, files.final_path, args.overwrite);
  } catch (const results::UsageError& e) {
    results::remove_file_quietly(files.building);
    std::fprintf(stderr, "hmco run: %s\nhmco run: the finished runs are safe in %s\n", e.what(), files.journal.c_str());
    return kExitUsage;
  } catch (const std::exception& e) {
    results::remove_file_quietly(files.building);
    const bool interrupted = g_stop.load();
    std::fprintf(stderr, "hmco run: %s %s: %s\nhmco run: all %lld runs are safe in %s; %s, resume with:\n  %s\n",
                 interrupted ? "interrupted while writing" : "writing", files.final_path.c_str(), e.what(),
                 static_cast<long long>(shard_runs), files.journal.c_str(),
                 interrupted ? "to write the result file" : "once the problem is fixed (e.g. disk space freed)",
                 how_to_resume.c_str());
    return interrupted ? kExitInterrupted : kExitFailure;
  }
  try {
    inject_journal_remove_fault();
    results::remove_file(files.journal);
    results::sync_parent_directory(files.journal);
  } catch (const std::exception& e) {
    // The result file is complete and in place; only a stale journal is left.
    std::fprintf(stderr, "hmco run: warning: %s is complete, but its journal could not be deleted (%s); delete %s\n",
                 files.final_path.c_str(), e.what(), files.journal.c_str());
  }
  if (!args.quiet)
    std::fprintf(stderr, "hmco run: wrote %s (%lld runs, %.3g env-steps in %.2f s = %.3g env-steps/s, %d threads, %d lanes)\n",
                 output.c_str(), static_cast<long long>(done), static_cast<double>(summary.env_steps),
                 summary.wall_seconds, summary.env_steps / std::max(1e-9, summary.wall_seconds),
                 summary.threads_used, summary.lanes_used);
  return kExitOk;
}

}  // namespace hmco::cli
