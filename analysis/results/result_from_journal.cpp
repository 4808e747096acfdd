#include "analysis/results/result_from_journal.hpp"

#include <stdexcept>
#include <utility>

#include "analysis/results/record_check.hpp"

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"

namespace hmco::results {
namespace {

// "params: the header says 2, the config 1" for the first length that differs; "" if none.
std::string shape_difference(const RecordShape& header, const RecordShape& study) {
  const std::pair<const char*, std::int64_t RecordShape::*> lengths[] = {
      {"runs", &RecordShape::runs},       {"replicates", &RecordShape::replicates}, {"trace rows", &RecordShape::updates},
      {"params", &RecordShape::params},   {"agents", &RecordShape::agents},         {"episodes", &RecordShape::episodes}};
  for (const auto& [name, length] : lengths)
    if (header.*length != study.*length)
      return std::string(name) + ": the header says " + std::to_string(header.*length) + ", the config " +
             std::to_string(study.*length);
  const auto names = [](const RecordShape& s) {
    std::string text;
    for (const OutputColumn& c : s.outputs) text += (text.empty() ? "" : " ") + c.name + (c.per_update ? "(update)" : "");
    return "[" + text + "]";
  };
  if (names(header) != names(study))
    return "scenario outputs: the header says " + names(header) + ", the config " + names(study);
  return "";
}

std::string without_prefix(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : text;
}

}  // namespace

std::int64_t write_result_from_journal(const std::string& journal_path, const JournalScan& scan, const Study& study,
                                       const RunMetadata& meta, const std::string& out_path, bool complete,
                                       const std::atomic<bool>* stop, FileId* created,
                                       const PrecisionCells* precision) {
  // The journal's records were read against its header's shape; the file is written in the
  // study's. They must be one shape, or the journal is not this study's (or its header is forged).
  if (const std::string difference = shape_difference(scan.header.shape, record_shape(study)); !difference.empty())
    throw FormatError(journal_path + ": the journal's header does not fit its study config (" + difference +
                      "): the journal is damaged or not this study's");
  ResultWriter writer(out_path, study, meta, precision);
  std::vector<std::int64_t> cell_first;
  if (precision) cell_first = precision->first_runs();
  else writer.expect_runs(scan.header.first_run, scan.header.end_run);
  JournalReader journal(journal_path, scan);
  std::int64_t written = 0;
  for (const RunOffset& at : records_by_run(scan)) {  // run order: the writer's blocks fill one by one
    if (stop != nullptr && stop->load()) throw std::runtime_error("interrupted while writing " + out_path);
    RunRecord record = journal.read(at.offset);
    if (precision) {  // the journal's index cell · max_replicates + replicate becomes the file's row
      const auto cell = static_cast<std::size_t>(record.spec.cell);
      if (record.spec.replicate >= precision->replicates[cell])
        throw FormatError(journal_path + ": holds replicate " + std::to_string(record.spec.replicate) + " of cell " +
                          std::to_string(cell) + ", beyond the " + std::to_string(precision->replicates[cell]) +
                          " runs its precision rule gave it: the journal is damaged or not this study's");
      record.spec.run = cell_first[cell] + record.spec.replicate;
    }
    try {
      writer.write(std::move(record));
    } catch (const std::invalid_argument& e) {  // cannot happen for a checked shape; never an internal message
      throw FormatError(journal_path + ": the record at byte " + std::to_string(at.offset) +
                        " does not fit the study: " + without_prefix(e.what(), "ResultWriter: "));
    }
    ++written;
  }
  writer.finish(meta, !complete);
  if (created != nullptr) *created = writer.file_id();
  return written;
}

}  // namespace hmco::results
