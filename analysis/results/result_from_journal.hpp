#pragma once
// The result file of a run journal: the one place where `hmco run` turns its journal into the
// finished HDF5 file, and where `hmco summarize` takes a snapshot of an unfinished run.
#include <atomic>
#include <cstdint>
#include <string>

#include "analysis/results/file_identity.hpp"
#include "analysis/results/precision_cells.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// Writes every intact run of `journal_path` (found by `scan`), in run order, into a new result file
// at `out_path` (which must not exist) and stamps its checksum. `complete`: every run of the
// journal's range must be there (else std::runtime_error); otherwise missing runs stay pending.
// `stop` (may be null) is polled between runs: when it turns true the build is abandoned and
// std::runtime_error("interrupted") thrown. On any failure the file it created at `out_path` is
// deleted; the journal is only read. Returns the number of runs written; `*created` (if not null)
// is the file written.
// A precision study's journal holds its runs at cell · max_replicates + replicate; `precision` (its
// cells' runs, required for such a study) places them in the ragged file (FORMAT.md §4.4), and every
// record of the journal must then be one of them.
std::int64_t write_result_from_journal(const std::string& journal_path, const JournalScan& scan,
                                       const hmco::Study& study, const RunMetadata& meta,
                                       const std::string& out_path, bool complete,
                                       const std::atomic<bool>* stop = nullptr, FileId* created = nullptr,
                                       const PrecisionCells* precision = nullptr);

}  // namespace hmco::results
