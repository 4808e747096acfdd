// `hmco summarize FILE [--csv OUT] [--overwrite]`: the per-cell table of a result file
// (analysis/summary) on stdout, optionally as CSV.
//
// FILE may be a finished result file or the journal `OUT.h5.partial` of a run that is unfinished or
// still running: a journal is append-only, so reading it while `hmco run` appends gives a consistent
// set of finished runs; they are written to a temporary snapshot result file (the same code that
// writes the final file) and summarized from there. A result file is untrusted: it is read,
// checked against the study its own config_toml loads to (analysis/results/study_match.hpp) and
// summarized in a reader process (analysis/results/reader_process.hpp), which sends back only the
// table and the CSV, so a crafted file is an error (exit 2), never a crash. The CSV output is
// claimed before anything is read (analysis/results/output_claim.hpp: never the input, another
// output's working file, or an existing file without --overwrite) and written atomically.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/reader_process.hpp"
#include "analysis/results/result_from_journal.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/study_match.hpp"
#include "analysis/summary/summarize.hpp"
#include "studies/cli/checked_result.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/cli/stored_study.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

// A temporary directory removed with everything in it when the object goes.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/hmco-snapshot-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary directory in " + pattern.substr(0, pattern.size() - 22));
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// What summarize prints and writes.
struct Tables {
  std::string table, csv;
};

Tables tables_of(const results::ResultFile& file, const std::string& path, const std::string& note, bool csv) {
  const std::vector<summary::CellSummary> cells = summary::summarize(file);
  std::int64_t finished = 0;
  for (Status st : file.status) finished += st != Status::kPending;
  // A precision study's cells have runs of their own (FORMAT.md §4.4).
  const std::string shape =
      file.precision ? std::to_string(file.cells) + " cells, each until the 95% CI of " + file.precision->metric +
                           " has half-width ≤ " + bound_text(file.precision->half_width) + " (at most " +
                           std::to_string(file.replicates) + " replicates)"
                     : std::to_string(file.cells) + " cells × " + std::to_string(file.replicates) + " replicates";
  const std::string title =
      "study " + file.study_name + ": " + shape + ", " + std::to_string(finished) + "/" + std::to_string(file.runs) + " runs finished (" + path + ")" +
      (file.cells_correlated ? "; streams paired: cells share noise per replicate (correlated)" : "") +
      (note.empty() ? "" : "\n" + note);
  return {summary::format_table(cells, {}, title), csv ? summary::format_csv(cells) : std::string()};
}

// Reads the journal `path` as a result file with its finished runs (the rest pending) and summarizes
// it. The snapshot is written here from the checked records, so libhdf5 only parses hmco's own output.
Tables journal_tables(const std::string& path, const results::ReadOptions& read, bool csv) {
  const results::JournalScan scan = results::scan_journal(path);
  // The snapshot is a result file of the whole study: held in memory, it must fit (a small journal
  // of a huge study, or one whose header claims a huge study, is refused before anything is made).
  if (read.max_bytes >= 0) {
    const std::int64_t need = results::read_bytes(scan.header.shape, read);
    if (need > read.max_bytes)
      throw results::TooLargeError(path + ": a summary of its study (" + std::to_string(scan.header.shape.runs) +
                                   " runs) needs " + human_bytes(need) + " of memory, " +
                                   human_bytes(read.max_bytes) + " available");
  }
  Study study = stored_study(scan.header.config_toml, path, "journal", nullptr);
  // A precision study's journal keeps max_replicates slots per cell (FORMAT.md §4.4): its snapshot is
  // that fixed layout, the runs not computed (yet, or ever) pending.
  study.precision_max_replicates = 0;
  results::RunMetadata meta;
  meta.version = scan.header.hmco_version;
  meta.git_commit = scan.header.git_commit;
  meta.command_line = scan.header.command_line;
  meta.shard = scan.header.shard;
  meta.wall_seconds = scan.progress.wall_seconds;
  meta.env_steps = scan.env_steps;
  const ScratchDir scratch;
  const std::string snapshot = scratch.path() + "/snapshot.h5";
  results::write_result_from_journal(path, scan, study, meta, snapshot, false);
  results::ResultFile file = results::read_results(snapshot, read);
  file.path = path;
  const std::string holder = results::lock_holder(results::output_file_names(results::output_of_journal(path)).lock);
  const std::string note = "unfinished: " + std::to_string(scan.runs_done) + " of " +
                           std::to_string(scan.header.end_run - scan.header.first_run) + " runs in the journal" +
                           (holder.empty() ? " (no process is writing it; finish it with `hmco run ... --resume`)"
                                           : ", being written by " + holder);
  return tables_of(file, path, note, csv);
}

// A result file, read, checked against its own config and summarized in a reader process.
Tables result_tables(const std::string& path, const results::ReadOptions& read, bool csv) {
  Tables out;
  int received = 0;
  results::in_reader_process(
      path,
      [&](const results::SendToParent& send) {
        const results::ResultFile file = read_checked_result(path, read);
        const Tables t = tables_of(file, path, "", csv);
        send(t.table);
        send(t.csv);
      },
      [&](std::string_view message) { (received++ == 0 ? out.table : out.csv) = message; });
  return out;
}

}  // namespace

int summarize_command(const std::string& path, const std::optional<std::string>& csv_path, bool overwrite) {
  std::unique_ptr<results::OutputClaim> csv;
  try {
    if (csv_path) csv = std::make_unique<results::OutputClaim>(results::OutputRequest{*csv_path, "--csv", {{path, ""}}, overwrite, ""});
  } catch (const results::UsageError& e) {
    std::cerr << "hmco summarize: " << e.what() << '\n';
    return kExitUsage;
  }
  Tables tables;
  try {
    results::ReadOptions read;
    read.episodes = false;
    read.max_bytes = available_memory_bytes();  // −1 (unknown): not bounded
    tables = results::is_journal(path) ? journal_tables(path, read, csv != nullptr)
                                       : result_tables(path, read, csv != nullptr);
  } catch (const results::FormatError& e) {
    std::cerr << "hmco summarize: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "hmco summarize: " << path << ": " << e.what() << '\n';
    return kExitFailure;
  }
  std::cout << tables.table;
  std::cout.flush();  // a reader that closed stdout (`| head`) just stops reading: not an error
  if (csv) {
    try {
      csv->write(tables.csv);
    } catch (const results::UsageError& e) {
      std::cerr << "hmco summarize: --csv " << e.what() << '\n';
      return kExitUsage;
    } catch (const std::exception& e) {
      std::cerr << "hmco summarize: cannot write " << *csv_path << ": " << e.what() << '\n';
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace hmco::cli
