#include "studies/cli/journal_appender.hpp"

#include <chrono>

namespace hmco::cli {

AppendOutcome append_finished_runs(RecordQueue& queue, results::JournalWriter& journal, results::JournalScan* scan,
                                   CheckpointPolicy checkpoint, ProgressSink& progress, std::atomic<bool>& stop,
                                   std::int64_t already_done) {
  AppendOutcome out;
  out.done = already_done;
  std::int64_t unsynced = 0;
  auto last_sync = std::chrono::steady_clock::now();
  const auto sync_if_due = [&] {
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_sync).count();
    if (!checkpoint.due(unsynced, since)) return;
    journal.sync();
    unsynced = 0;
    last_sync = std::chrono::steady_clock::now();
  };
  RunRecord rec;
  while (!queue.drained()) {
    try {
      if (!queue.pop_for(&rec, std::chrono::milliseconds(200))) {
        sync_if_due();
        progress.update(out.done, out.steps);
        continue;
      }
      const std::int64_t run_steps = rec.n_steps;
      // The scan stays the journal's index, so the result file is built without reading it twice.
      scan->records.push_back({rec.spec.run, journal.append(rec)});
      ++scan->runs_done;
      ++out.done;
      ++unsynced;
      out.steps += run_steps;
      sync_if_due();
    } catch (const std::exception& e) {
      out.failure = e.what();
      stop.store(true);
      queue.close();
      break;
    }
    progress.update(out.done, out.steps);
  }
  return out;
}

}  // namespace hmco::cli
