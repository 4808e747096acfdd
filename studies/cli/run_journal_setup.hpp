#pragma once
// The steps of `hmco run` before the engine starts: which runs this process owns (--shard), what
// may be done with the output's files, and the run journal — created, or reopened by --resume after
// checking it belongs to this very study. Each throws CommandError with the message and exit code.
#include <cstdint>
#include <optional>
#include <string>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"
#include "studies/cli/commands.hpp"

namespace hmco::cli {

struct ShardRange {
  std::int64_t first = 0, end = 0;  // runs [first, end)
  std::int64_t runs() const { return end - first; }
};

// --shard I/N: runs [I·R/N, (I+1)·R/N) of the study's R runs; empty: all of them. With `unit` > 1
// (a precision study: max_replicates, the runs of one cell) the split is by whole units, so every
// cell's batches stay in one shard: runs [u·(I·K/N), u·((I+1)·K/N)) of its K = R/u cells.
ShardRange shard_range(const std::string& shard, std::int64_t study_runs, std::int64_t unit = 1);

// Refuses what would discard a journal without --overwrite, or resume none, or resume through a
// link (output_claim.hpp refused an existing result file without --overwrite). Call with the
// output claimed.
void check_output_state(const RunArgs& args, const results::OutputFiles& files);

struct RunJournal {
  results::JournalScan scan;                   // its index: the runs already in it
  std::optional<results::JournalWriter> writer;
};

// --resume: the journal read back (a damaged tail cut off), checked against this study and shard;
// otherwise a new journal. Removes a half-written OUT.h5.building first. The journal is
// registered with the claim as this run's.
RunJournal open_run_journal(const RunArgs& args, const Study& study, results::OutputClaim& claim,
                            const results::RunMetadata& meta, ShardRange shard, const std::string& how_to_resume);

}  // namespace hmco::cli
