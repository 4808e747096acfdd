#pragma once
// The writer thread's loop of `hmco run`: every finished run from the engine's queue is appended to
// the journal at once; the appended runs are made durable (fdatasync) when the checkpoint is due.
#include <atomic>
#include <cstdint>
#include <string>

#include "analysis/results/run_journal.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/record_queue.hpp"

namespace hmco::cli {

// A sync is due when runs are unsynced and either `runs` of them wait or `seconds` have passed.
struct CheckpointPolicy {
  double seconds = 5.0;
  std::int64_t runs = 1000;
  bool due(std::int64_t unsynced, double seconds_since_sync) const {
    return unsynced > 0 && (unsynced >= runs || seconds_since_sync >= seconds);
  }
};

struct AppendOutcome {
  std::int64_t done = 0;   // runs in the journal, those there before included
  std::int64_t steps = 0;  // env-steps of the runs appended now
  std::string failure;     // why appending stopped early (the journal could not be written); empty if not
};

// Until the queue drains: append, index the record in `scan`, sync when due, show progress. A
// failure to write sets `stop` and closes the queue (the engine then stops dispatching).
AppendOutcome append_finished_runs(RecordQueue& queue, results::JournalWriter& journal, results::JournalScan* scan,
                                   CheckpointPolicy checkpoint, ProgressSink& progress, std::atomic<bool>& stop,
                                   std::int64_t already_done);

}  // namespace hmco::cli
