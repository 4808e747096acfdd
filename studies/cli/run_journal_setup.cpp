#include "studies/cli/run_journal_setup.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <sstream>

#include "analysis/results/result_reader.hpp"
#include "studies/cli/command_error.hpp"
#include "studies/cli/run_steps.hpp"

namespace hmco::cli {
namespace {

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

// Why the journal cannot be continued by this study and shard; empty when it can.
std::string resume_mismatch(const results::JournalHeader& h, const Study& study, const results::RecordShape& shape,
                            ShardRange shard, const std::string& shard_arg) {
  if (h.hmco_version != HMCO_VERSION)
    return "it was written by hmco " + h.hmco_version + ", this is hmco " HMCO_VERSION " (results could differ)";
  if (h.config_toml != study.resolved_toml)
    return "it was started with another study config (the same study file, --set and --seed are needed): " +
           first_difference(h.config_toml, study.resolved_toml);
  if (h.shape.runs != shape.runs || h.shape.updates != shape.updates || h.shape.params != shape.params ||
      h.shape.agents != shape.agents || h.shape.episodes != shape.episodes)
    return "its study shape differs from this study's";
  if (h.first_run != shard.first || h.end_run != shard.end)
    return (h.shard.empty() ? std::string("it holds the whole study, not a shard; resume it without --shard")
                            : "it is shard " + h.shard + "; resume it with --shard " + h.shard) +
           (shard_arg.empty() ? "" : " instead of --shard " + shard_arg);
  return "";
}

RunJournal resume_journal(const RunArgs& args, const Study& study, results::OutputClaim& claim, ShardRange shard) {
  const results::OutputFiles& files = claim.files();
  RunJournal j;
  try {
    j.scan = results::scan_journal(files.journal);
  } catch (const results::FormatError& e) {
    throw CommandError(kExitUsage, "--resume: cannot resume from " + files.journal + ": " + e.what() +
                                       "\nhmco run: to discard it and start over, run without --resume and with "
                                       "--overwrite");
  }
  const std::string mismatch = resume_mismatch(j.scan.header, study, results::record_shape(study), shard, args.shard);
  if (!mismatch.empty())
    throw CommandError(kExitUsage, "--resume: cannot resume " + files.journal + ": " + mismatch);
  const results::JournalScan& scan = j.scan;
  if (!scan.tail_problem.empty())
    say(args, "hmco run: --resume: " + files.journal + ": reading stopped at " + scan.tail_problem + "; the " +
                  std::to_string(scan.file_bytes - scan.valid_bytes) +
                  " bytes from there on are cut off and the runs they held computed again");
  j.writer.emplace(results::JournalWriter::reopen(files.journal, scan));
  claim.created(files.journal, j.writer->file_id());  // taken over: this run appends to it from now on
  say(args, "hmco run: resuming " + files.journal + ": " + std::to_string(scan.runs_done) + " of " +
                std::to_string(shard.runs()) + " runs already done, computing the other " +
                std::to_string(shard.runs() - scan.runs_done));  // even with --quiet: say what resumed
  return j;
}

RunJournal new_journal(const Study& study, results::OutputClaim& claim, const results::RunMetadata& meta,
                       ShardRange shard) {
  const results::OutputFiles& files = claim.files();
  RunJournal j;
  // --overwrite discards an old journal, nothing else that has its name (a symlink is removed,
  // never followed).
  struct stat st {};
  if (::lstat(files.journal.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
      !results::is_journal(files.journal))
    throw CommandError(kExitUsage, files.journal + " exists and is not an hmco run journal; --overwrite discards only "
                                   "a journal: move that file away, or write the output somewhere else");
  claim.remove_leftover(files.journal);
  results::JournalHeader header;
  header.hmco_version = meta.version;
  header.git_commit = meta.git_commit;
  header.command_line = meta.command_line;
  header.shard = meta.shard;
  header.config_toml = study.resolved_toml;
  header.shape = results::record_shape(study);
  header.first_run = shard.first;
  header.end_run = shard.end;
  j.writer.emplace(results::JournalWriter::create(files.journal, header));
  claim.created(files.journal, j.writer->file_id());
  j.scan.header = header;
  return j;
}

}  // namespace

ShardRange shard_range(const std::string& shard, std::int64_t study_runs, std::int64_t unit) {
  if (shard.empty()) return {0, study_runs};
  const std::int64_t units = study_runs / unit;
  long long index = -1, count = 0;
  char tail = 0;
  if (std::sscanf(shard.c_str(), "%lld/%lld%c", &index, &count, &tail) != 2 || count < 1 || index < 0 ||
      index >= count || count > units)
    throw CommandError(kExitUsage, "--shard " + shard + ": expected I/N with 0 ≤ I < N ≤ " + std::to_string(units) +
                                       (unit > 1 ? " (the study's cells: a precision study is split by cell)"
                                                 : " (the study's runs)"));
  return {unit * (units * index / count), unit * (units * (index + 1) / count)};
}

void check_output_state(const RunArgs& args, const results::OutputFiles& files) {
  const auto exists = results::path_exists;
  if (!args.resume && !args.overwrite && exists(files.journal))
    throw CommandError(kExitUsage, files.journal + " exists (the journal of an interrupted run of this output); pass "
                                   "--resume to continue it, or --overwrite to discard it and start over");
  if (args.resume && !exists(files.journal))
    throw CommandError(kExitUsage,
                       "--resume: no journal " + files.journal + " to resume; run without --resume to start");
  // Appending through a second name would change a file that is also something else (another
  // output's journal, a copy kept elsewhere).
  struct stat st {};
  if (args.resume && ::lstat(files.journal.c_str(), &st) == 0 && (S_ISLNK(st.st_mode) || st.st_nlink != 1))
    throw CommandError(kExitUsage, "--resume: " + files.journal +
                                       (S_ISLNK(st.st_mode) ? " is a symbolic link"
                                                            : " has " + std::to_string(st.st_nlink) + " names (hard links)") +
                                       "; hmco appends only to a journal that is this output's file alone: put the "
                                       "journal itself there, or start over with --overwrite");
}

RunJournal open_run_journal(const RunArgs& args, const Study& study, results::OutputClaim& claim,
                            const results::RunMetadata& meta, ShardRange shard, const std::string& how_to_resume) {
  const results::OutputFiles& files = claim.files();
  try {
    claim.remove_leftover(files.building);  // a result file left half-written by a killed run
    return args.resume ? resume_journal(args, study, claim, shard) : new_journal(study, claim, meta, shard);
  } catch (const CommandError&) {
    throw;
  } catch (const results::UsageError& e) {
    throw CommandError(kExitUsage, e.what());
  } catch (const std::exception& e) {
    if (args.resume)
      throw CommandError(kExitFailure, std::string(e.what()) + "\nhmco run: " + files.journal +
                                           " is unchanged; once the problem is fixed, resume with:\n  " + how_to_resume);
    throw CommandError(kExitFailure, "cannot start the study: " + std::string(e.what()) +
                                         "\nhmco run: nothing was written; once the problem is fixed, run the same "
                                         "command again");
  }
}

}  // namespace hmco::cli
