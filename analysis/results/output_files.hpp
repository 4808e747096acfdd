#pragma once
// The files that make up one output, who owns them, and how a finished file is put in place.
//
// An output OUT.h5 is owned by exactly one process at a time: whoever holds the exclusive lock on
// OUT.h5.lock (flock, so it dies with its process; the holder's pid and command line are written
// into the lock file so a refusal can name it). A command takes the lock before it looks at,
// creates, truncates or deletes any file of the output:
//   OUT.h5           the finished result file, only ever created by an atomic rename
//   OUT.h5.partial   the run journal of an unfinished `hmco run` (run_journal.hpp)
//   OUT.h5.building  the result file while it is written; deleted on failure, renamed when done
//   OUT.h5.lock      the lock
// A command takes an output through output_claim.hpp, which checks the path and the command's
// inputs first; this file holds the mechanisms (names, lock, publish) the claim is made of.
#include <stdexcept>
#include <string>
#include <string_view>

#include "analysis/results/file_identity.hpp"

namespace hmco::results {

// A path or file that cannot be used as asked (exit code 2: bad usage): the message names it.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The working files of an output OUT are OUT + these suffixes (".building" is the longest).
inline constexpr std::string_view kJournalSuffix = ".partial", kBuildingSuffix = ".building", kLockSuffix = ".lock";

struct OutputFiles {
  std::string final_path, journal, building, lock;
};

// The names of the files of output `final_path` (no checks: output_claim.hpp checks them).
OutputFiles output_file_names(const std::string& final_path);
// The output a journal path `OUT.h5.partial` belongs to (`OUT.h5`); `journal` itself otherwise.
std::string output_of_journal(const std::string& journal);

// The directory `path` is in ("." for a bare file name).
std::string parent_directory(const std::string& path);
// True if something (a file, a directory, a dangling symlink) is at `path`; symlinks not followed.
bool path_exists(const std::string& path);

// Holds the exclusive lock of one output for its lifetime; released (and the lock file removed) by
// the destructor, or by the kernel if the process dies.
class OutputLock {
 public:
  // Throws UsageError naming the holder if another process owns the output, and — before writing
  // anything into it — if the file at `lock_path` is not a lock file (a regular file with one name
  // that is empty or holds a holder's description): then it belongs to something else.
  OutputLock(const std::string& lock_path, const std::string& command_line);
  ~OutputLock();  // removes the lock file only while it is still the one locked
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  // True while the file at the lock's path is the one this object locked (nobody removed or
  // replaced it: only then does the lock still keep other commands out).
  bool held() const;

 private:
  std::string path_;
  int fd_ = -1;
  FileId id_;
};

// "" if nobody holds `lock_path`; else e.g. "process 4242 (hmco run s.toml -o o.h5)".
std::string lock_holder(const std::string& lock_path);

// Renames the closed, checksummed file `building` to `final_path` atomically — replacing an
// existing file only if `overwrite` — and makes the rename durable. UsageError if final_path exists
// and !overwrite; std::runtime_error on I/O failure (`building` is then left for the caller).
void publish(const std::string& building, const std::string& final_path, bool overwrite);

// Makes a directory entry change (create, rename, unlink) in the directory of `path` durable.
void sync_parent_directory(const std::string& path);

}  // namespace hmco::results
