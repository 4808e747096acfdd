#pragma once
// The steps `hmco run` is made of, shared by the one-process run (run_command.cpp) and the MPI run
// (studies/mpi/mpi_run.cpp, whose rank 0 owns the output exactly as one process does): load and
// check, take the output and open its journal (prepare_run), and once the engine has stopped,
// publish the result file or report the early stop with the resume command (finish_run).
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/run_metadata.hpp"
#include "engine/runner.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/journal_appender.hpp"
#include "studies/cli/precision_rounds.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/run_journal_setup.hpp"

namespace hmco::cli {

// A message of the run (one or more lines, no final newline): to args.report, else to stderr.
void say(const RunArgs& args, const std::string& message);

// The study of `args` (its file or text, --set, --seed); CommandError(kExitUsage) for a config error.
Study load_study(const RunArgs& args);
// --threads/--lanes/--checkpoint-* in range; CommandError(kExitUsage) else.
void check_numbers(const RunArgs& args);
// The message of an exception from the engine (std::bad_alloc named as out of memory).
std::string what_of(const std::exception_ptr& error);

// What the writer saw of the engine: the runs appended, the engine's error, its numbers.
struct Outcome {
  AppendOutcome appended;
  std::exception_ptr engine_error;  // the engine threw (e.g. out of memory)
  EngineSummary summary;
};

// One output, owned: its study, files and claim (the lock), the open journal and the runs still to
// compute.
struct RunSetup {
  Study study;
  ShardRange shard;
  std::string output;
  results::OutputFiles files;
  std::unique_ptr<results::OutputClaim> claim;
  std::string how_to_resume;
  results::RunMetadata meta;
  RunJournal journal;
  std::vector<std::int64_t> runs;  // not in the journal yet, ascending (a precision study: its first round)
  // A precision study's rule (precision_rounds.hpp), fed the journal's runs; null for a fixed study.
  std::unique_ptr<PrecisionRounds> precision;
};

// Everything before the engine starts; CommandError with the message and exit code.
RunSetup prepare_run(const RunArgs& args);

// Why the finished runs cannot be said to be safe in the journal ("" when they are): it must still
// be the file this run wrote (not removed or replaced) and read back with every run of its index.
// Every message that tells the user the runs are safe checks this first.
std::string journal_unsafe(const RunSetup& setup);

// The study ended (every run appended) or stopped early: publish the result file, or report the
// stop and print the resume command. Returns the exit code. `resources` ends the success line
// ("2 threads, 512 lanes").
int finish_run(const RunArgs& args, RunSetup& setup, Outcome& out, const std::string& resources);

// Runs `runs` on the engine's threads while this thread appends each finished one to the journal,
// showing progress on `progress`. Stops early when stop_flag() is set. With `precision` (a precision
// study), `runs` is its first round, and rounds follow until precision->next_runs() is empty.
Outcome compute_and_append(const RunArgs& args, const Study& study, const std::vector<std::int64_t>& runs,
                           RunJournal& journal, ShardRange shard, ProgressSink& progress,
                           PrecisionRounds* precision = nullptr);

// prepare_run, compute_and_append, finish_run: the whole run in this process, with progress on
// `progress` (nullptr: on stderr unless args.quiet). Returns the exit code; CommandError as
// prepare_run. hmco.run (studies/python) calls this with its own sink and stop poll.
int run_in_process(const RunArgs& args, ProgressSink* progress);

// `hmco run` in this one process (what run_command does when not launched by MPI): the stop
// signals installed, run_in_process, a CommandError printed.
int run_one_process(const RunArgs& args);

}  // namespace hmco::cli
