#include "analysis/results/result_from_journal.hpp"

#include <stdexcept>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"

namespace hmco::results {

std::int64_t write_result_from_journal(const std::string& journal_path, const JournalScan& scan, const Study& study,
                                       const RunMetadata& meta, const std::string& out_path, bool complete,
                                       const std::atomic<bool>* stop, FileId* created) {
  if (record_shape(study).runs != scan.header.shape.runs)
    throw FormatError(journal_path + ": the journal does not belong to this study (run counts differ)");
  ResultWriter writer(out_path, study, meta);
  writer.expect_runs(scan.header.first_run, scan.header.end_run);
  JournalReader journal(journal_path, scan);
  std::int64_t written = 0;
  for (std::int64_t run = scan.header.first_run; run < scan.header.end_run; ++run) {
    const std::int64_t offset = scan.offsets[static_cast<std::size_t>(run)];
    if (offset < 0) continue;
    if (stop != nullptr && stop->load()) throw std::runtime_error("interrupted while writing " + out_path);
    writer.write(journal.read(offset));
    ++written;
  }
  writer.finish(meta, !complete);
  if (created != nullptr) *created = writer.file_id();
  return written;
}

}  // namespace hmco::results
