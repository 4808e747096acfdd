// `hmco run`: validate the study, run it on the engine's worker threads, and stream every finished
// run to the one writer thread (this thread).
//
// Data safety (analysis/results/output_claim.hpp, run_journal.hpp):
// - The output is claimed: checked against the study file and other outputs' working files, and
//   locked (OUT.h5.lock) before any file is looked at or touched, so a second `hmco run` (or
//   `--overwrite`) on the same output is refused, naming the first. Only files this run created
//   are published or deleted, and a message says runs are safe only after reading them back.
// - Every finished run is appended at once to the journal OUT.h5.partial (append-only, one CRC'd
//   record per run) and made durable (fdatasync) at least every --checkpoint-seconds and every
//   --checkpoint-runs runs; a crash or a full disk can lose only the runs not yet appended.
// - When every run is in the journal, the result file is written once from it as OUT.h5.building,
//   checksummed, and renamed to OUT.h5; only then is the journal deleted.
// - SIGINT/SIGTERM (stop_signals.hpp): no new run starts, runs in flight are dropped, the journal
//   is synced, the exact resume command is printed, exit 130.
// - --resume (run_journal_setup.hpp): the journal is read back (its damaged tail, if any, cut off)
//   and appended to; only the runs not in it are computed. A run depends only on (config, seed, run
//   index), so the resumed file equals an uninterrupted run.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <thread>

#include "analysis/results/fault_injection.hpp"
#include "analysis/results/output_files.hpp"
#include "analysis/results/result_from_journal.hpp"
#include "analysis/results/result_reader.hpp"
#include "engine/limits.hpp"
#include "engine/runner.hpp"
#include "studies/cli/command_error.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/journal_appender.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/record_queue.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/cli/resume_hint.hpp"
#include "studies/cli/run_journal_setup.hpp"
#include "studies/cli/run_steps.hpp"
#include "studies/cli/stop_signals.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/cli/build_info.hpp"

namespace hmco::cli {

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

void say(const RunArgs& args, const std::string& message) {
  if (args.report) args.report(message);
  else std::fprintf(stderr, "%s\n", message.c_str());
}

Study load_study(const RunArgs& args) {
  std::vector<std::string> overrides = args.overrides;
  if (args.seed >= 0) overrides.push_back("study.seed=" + std::to_string(args.seed));
  const std::atomic<bool>* stop = &stop_flag();  // a long sweep expansion stops at SIGINT/SIGTERM
  try {
    if (!args.study_text.empty()) return config::load_study_text(args.study_text, overrides, args.study_path, stop);
    return config::load_study_file(args.study_path, overrides, stop);
  } catch (const config::ConfigError& e) {
    throw CommandError(kExitUsage, e.what());
  } catch (const config::LoadInterrupted& e) {
    throw CommandError(kExitInterrupted, std::string(e.what()) + "; nothing was written");
  }
}

void check_numbers(const RunArgs& args) {
  // The journal and the result file store the command line; every reader refuses a longer text.
  if (args.command_line.size() > static_cast<std::size_t>(limits::kMaxTextBytes))
    throw CommandError(kExitUsage, "the command line is " + std::to_string(args.command_line.size()) +
                                       " bytes: allowed at most " + std::to_string(limits::kMaxTextBytes) +
                                       " (16 MiB; it is stored in the result file)");
  if (args.threads < 0 || args.lanes < 0)
    throw CommandError(kExitUsage, "--threads and --lanes must be ≥ 0 (0 = automatic)");
  if (!(args.checkpoint_seconds > 0) || args.checkpoint_runs < 1)
    throw CommandError(kExitUsage, "--checkpoint-seconds must be > 0 and --checkpoint-runs ≥ 1");
}

namespace {

// Refuses a study (or shard) whose memory or disk bound exceeds what is available
// (--ignore-resource-limits).
void check_resources_for(const RunArgs& args, const Study& study, ShardRange shard, const std::string& output) {
  if (args.ignore_resource_limits) return;
  const std::string dir = results::parent_directory(output);
  const std::string refusal = check_resources(resource_bounds(study, args.threads, args.lanes, shard.runs()),
                                              available_memory_bytes(), available_disk_bytes(dir), dir);
  if (!refusal.empty()) throw CommandError(kExitUsage, refusal);
}

}  // namespace

namespace {

// The precision rule's rounds (precision_rounds.hpp) on the engine, one run_study per round; the
// engine's numbers summed over them.
void run_rounds(const Study& study, std::vector<std::int64_t> runs, const EngineOptions& options,
                PrecisionRounds& precision, RecordQueue& queue, std::atomic<bool>& stop, EngineSummary* total) {
  while (!runs.empty() && !stop.load()) {
    EngineSummary round;
    run_study(study, runs, options, [&](RunRecord&& rec) {
      precision.add(rec);
      queue.push(std::move(rec));
    }, &stop, &round);
    total->threads_used = std::max(total->threads_used, round.threads_used);
    total->lanes_used = std::max(total->lanes_used, round.lanes_used);
    total->runs_done += round.runs_done;
    total->env_steps += round.env_steps;
    total->wall_seconds += round.wall_seconds;
    total->interrupted = round.interrupted;
    if (round.interrupted) return;
    runs = precision.next_runs();
  }
}

}  // namespace

Outcome compute_and_append(const RunArgs& args, const Study& study, const std::vector<std::int64_t>& runs,
                           RunJournal& journal, ShardRange shard, ProgressSink& progress, PrecisionRounds* precision) {
  std::atomic<bool>& stop = stop_flag();
  Outcome out;
  RecordQueue queue(kRecordQueueCapacity);
  const EngineOptions options{args.threads, args.lanes};
  std::thread compute([&] {
    try {
      if (precision) run_rounds(study, runs, options, *precision, queue, stop, &out.summary);
      else run_study(study, runs, options, [&](RunRecord&& rec) { queue.push(std::move(rec)); }, &stop, &out.summary);
    } catch (...) {
      out.engine_error = std::current_exception();
      stop.store(true);
    }
    queue.producers_done();
  });
  const std::int64_t already = precision ? journal.scan.runs_done : shard.runs() - static_cast<std::int64_t>(runs.size());
  out.appended = append_finished_runs(queue, *journal.writer, &journal.scan,
                                      {args.checkpoint_seconds, args.checkpoint_runs}, progress, stop, already);
  compute.join();
  progress.finish(out.appended.done, out.appended.steps);
  return out;
}

namespace {

// What replaces "the runs are safe in OUT.partial" when journal_unsafe() says they are not.
std::string not_safe(const std::string& unsafe) {
  return "the finished runs are not safe: " + unsafe + "; the study has to be run again";
}

// The study stopped early (signal, engine error, journal write failure): keep the time spent, make
// every appended run durable, and say how to continue.
int report_early_stop(const RunArgs& args, RunSetup& s, Outcome& out) {
  std::string& failure = out.appended.failure;
  RunJournal& journal = s.journal;
  try {
    if (!journal.writer->failed())
      journal.writer->append_progress({out.summary.wall_seconds, out.summary.env_steps, s.meta.threads, s.meta.lanes});
    journal.writer->close();
  } catch (const std::exception& e) {
    if (failure.empty()) failure = e.what();
  }
  const std::int64_t done = out.appended.done;
  const std::string unsafe = journal_unsafe(s);
  const std::string cause =
      out.engine_error ? what_of(out.engine_error)
      : !failure.empty() ? "writing " + s.files.journal + " failed: " + failure
                         : "interrupted after " + std::to_string(done) + " of " + std::to_string(s.shard.runs()) + " runs";
  if (!unsafe.empty()) {
    say(args, "hmco run: " + cause + "\nhmco run: " + not_safe(unsafe));
    return kExitFailure;
  }
  if (!failure.empty() || out.engine_error) {
    say(args, "hmco run: " + cause + "\nhmco run: the " + std::to_string(done) +
                  " finished runs before the failure are safe in " + s.files.journal +
                  "; once the problem is fixed (e.g. disk space freed), resume with:\n  " + s.how_to_resume);
    return kExitFailure;
  }
  say(args, "hmco run: " + cause + "; finished runs saved in " + s.files.journal + "\nhmco run: resume with:\n  " +
                s.how_to_resume);
  return kExitInterrupted;
}

// Every run is in the journal: write the result file from it, publish it, then drop the journal.
int publish_result(const RunArgs& args, RunSetup& s) {
  std::atomic<bool>& stop = stop_flag();
  const results::OutputFiles& files = s.files;
  results::OutputClaim& claim = *s.claim;
  try {
    s.journal.writer->close();
    const std::int64_t expected = s.precision ? s.precision->runs_kept() : s.shard.runs();
    if (s.journal.scan.runs_done != expected)
      throw std::runtime_error(files.journal + ": holds " + std::to_string(s.journal.scan.runs_done) + " of " +
                               std::to_string(expected) + " runs after the study ended");
    if (!claim.ours(files.journal))
      throw std::runtime_error(files.journal + " is no longer the journal this run wrote (something removed or "
                               "replaced it)");
    results::FileId built;
    results::write_result_from_journal(files.journal, s.journal.scan, s.study, s.meta, files.building, true, &stop,
                                       &built, s.precision ? &s.precision->outcome() : nullptr);
    claim.created(files.building, built);
    claim.publish();
  } catch (const results::UsageError& e) {
    claim.discard(files.building);
    const std::string unsafe = journal_unsafe(s);
    say(args, "hmco run: " + std::string(e.what()) + "\nhmco run: " +
                  (unsafe.empty() ? "the finished runs are safe in " + files.journal : not_safe(unsafe)));
    return unsafe.empty() ? kExitUsage : kExitFailure;
  } catch (const std::exception& e) {
    claim.discard(files.building);
    const bool interrupted = stop.load();
    const std::string unsafe = journal_unsafe(s);
    say(args, std::string("hmco run: ") + (interrupted ? "interrupted while writing " : "writing ") + files.final_path +
                  ": " + e.what() + "\nhmco run: " +
                  (unsafe.empty() ? "all " + std::to_string(s.shard.runs()) + " runs are safe in " + files.journal + "; " +
                                        (interrupted ? "to write the result file"
                                                     : "once the problem is fixed (e.g. disk space freed)") +
                                        ", resume with:\n  " + s.how_to_resume
                                  : not_safe(unsafe)));
    return interrupted && unsafe.empty() ? kExitInterrupted : kExitFailure;
  }
  try {
    results::inject_fault("journal_remove");
    claim.remove_created(files.journal);
    results::sync_parent_directory(files.journal);
  } catch (const std::exception& e) {
    // The result file is complete and in place; only a stale journal is left.
    say(args, "hmco run: warning: " + files.final_path + " is complete, but its journal could not be deleted (" +
                  e.what() + "); delete " + files.journal);
  }
  return kExitOk;
}

}  // namespace

std::string journal_unsafe(const RunSetup& s) {
  const std::string& journal = s.files.journal;
  if (!s.claim || !s.claim->ours(journal))
    return journal + " is no longer the journal this run wrote (something removed or replaced it)";
  try {
    const results::JournalScan now = results::scan_journal(journal);
    if (now.runs_done != s.journal.scan.runs_done)
      return journal + " reads back with " + std::to_string(now.runs_done) + " runs, not the " +
             std::to_string(s.journal.scan.runs_done) + " this run wrote";
  } catch (const std::exception& e) {
    return "reading " + journal + " back failed: " + e.what();
  }
  return "";
}

RunSetup prepare_run(const RunArgs& args) {
  RunSetup s;
  s.study = load_study(args);
  s.shard = shard_range(args.shard, s.study.num_runs(), s.study.precise() ? s.study.replicates : 1);
  check_numbers(args);
  s.output = args.output ? *args.output : s.study.name + ".h5";
  try {
    std::vector<results::OutputInput> inputs;
    if (args.study_text.empty()) inputs.push_back({args.study_path, "the study file itself"});
    s.claim = std::make_unique<results::OutputClaim>(
        results::OutputRequest{s.output, args.output_option, inputs, args.overwrite, args.command_line});
    s.files = s.claim->files();
  } catch (const results::UsageError& e) {
    throw CommandError(kExitUsage, e.what());
  }
  // From here on this process owns every file of the output.
  check_output_state(args, s.files);
  s.how_to_resume = args.resume_hint.empty() ? resume_command(args, s.output) : args.resume_hint;
  check_resources_for(args, s.study, s.shard, s.output);

  s.meta.version = HMCO_VERSION;
  s.meta.git_commit = git_commit();
  s.meta.command_line = args.command_line;
  s.meta.shard = args.shard;
  RunJournal journal = open_run_journal(args, s.study, *s.claim, s.meta, s.shard, s.how_to_resume);
  s.journal.scan = std::move(journal.scan);
  s.journal.writer.emplace(std::move(*journal.writer));  // a JournalWriter moves, but is not assigned
  // The shard's runs that are not in the journal yet (its records are within the shard, each once).
  const std::vector<results::RunOffset> done = results::records_by_run(s.journal.scan);
  auto next_done = done.begin();
  for (std::int64_t r = s.shard.first; r < s.shard.end; ++r) {
    if (next_done != done.end() && next_done->run == r) {
      ++next_done;
      continue;
    }
    s.runs.push_back(r);
  }
  if (s.study.precise()) {  // the rule takes the journal's runs, then names its first round
    const std::int64_t stride = s.study.replicates;
    s.precision = std::make_unique<PrecisionRounds>(s.study, s.shard.first / stride, s.shard.end / stride);
    results::JournalReader reader(s.files.journal, s.journal.scan);
    for (const results::RunOffset& at : done) s.precision->add(reader.read(at.offset));
    s.runs = s.precision->next_runs();
  }
  return s;
}

int finish_run(const RunArgs& args, RunSetup& s, Outcome& out, const std::string& resources) {
  const EngineSummary& summary = out.summary;
  s.meta.threads = summary.threads_used;
  s.meta.lanes = summary.lanes_used;
  s.meta.wall_seconds = s.journal.scan.progress.wall_seconds + summary.wall_seconds;
  s.meta.env_steps = s.journal.scan.progress.env_steps + summary.env_steps;
  if (!out.appended.failure.empty() || out.engine_error || stop_flag().load())
    return report_early_stop(args, s, out);
  const int code = publish_result(args, s);
  if (code == kExitOk && !args.quiet) {
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, " (%lld runs, %.3g env-steps in %.2f s = %.3g env-steps/s, ",
                  static_cast<long long>(out.appended.done), static_cast<double>(summary.env_steps),
                  summary.wall_seconds, summary.env_steps / std::max(1e-9, summary.wall_seconds));
    say(args, "hmco run: wrote " + s.output + numbers + resources + ")");
  }
  return code;
}

int run_in_process(const RunArgs& args, ProgressSink* progress) {
  RunSetup s = prepare_run(args);
  Progress on_stderr(s.shard.runs(), args.quiet);
  Outcome out = compute_and_append(args, s.study, s.runs, s.journal, s.shard, progress ? *progress : on_stderr,
                                   s.precision.get());
  const std::string resources = std::to_string(out.summary.threads_used) + " threads, " +
                                std::to_string(out.summary.lanes_used) + " lanes";
  return finish_run(args, s, out, resources);
}

int run_one_process(const RunArgs& args) {
  install_stop_signals();
  try {
    return run_in_process(args, nullptr);
  } catch (const CommandError& e) {
    std::fprintf(stderr, "hmco run: %s\n", e.what());
    return e.exit_code();
  }
}

}  // namespace hmco::cli
