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
// Every path is checked before any work starts (a directory, a missing parent, a file name too long
// for the longest of these names, a symlink loop) and refused with the path and the reason.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hmco::results {

// A path or file that cannot be used as asked (exit code 2: bad usage): the message names it.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OutputFiles {
  std::string final_path, journal, building, lock;
};

// The names of the files of output `final_path` (no checks: also for readers of a journal).
OutputFiles output_file_names(const std::string& final_path);
// The same, for an output about to be written: throws UsageError if any of them cannot be created.
OutputFiles output_files(const std::string& final_path);
// The output a journal path `OUT.h5.partial` belongs to (`OUT.h5`); `journal` itself otherwise.
std::string output_of_journal(const std::string& journal);

// The directory `path` is in ("." for a bare file name).
std::string parent_directory(const std::string& path);
// True if something (a file, a directory, a dangling symlink) is at `path`; symlinks not followed.
bool path_exists(const std::string& path);

// Checks that a plain output file (CSV, a simulation) can be written at `path`: its directory
// exists, its name fits, it is not a directory, and it exists only if `overwrite`. UsageError else.
void check_output_path(const std::string& path, bool overwrite);

// UsageError if `output` is one of `inputs` (the same file by any name: links, symlinks, `.`/`..`)
// or an input's journal / building file.
void check_not_an_input(const std::string& output, const std::vector<std::string>& inputs);

// Holds the exclusive lock of one output for its lifetime; released (and the lock file removed) by
// the destructor, or by the kernel if the process dies.
class OutputLock {
 public:
  // Throws UsageError naming the holder if another process owns the output.
  OutputLock(const std::string& lock_path, const std::string& command_line);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// "" if nobody holds `lock_path`; else e.g. "process 4242 (hmco run s.toml -o o.h5)".
std::string lock_holder(const std::string& lock_path);

// Renames the closed, checksummed file `building` to `final_path` atomically — replacing an
// existing file only if `overwrite` — and makes the rename durable. UsageError if final_path exists
// and !overwrite; std::runtime_error on I/O failure (`building` is then left for the caller).
void publish(const std::string& building, const std::string& final_path, bool overwrite);

// Writes `content` to `path` through a temporary file in the same directory and an atomic rename,
// so a reader sees the old file or the whole new one. Same rules as check_output_path.
void write_file_atomically(const std::string& path, const std::string& content, bool overwrite);

// The same for content written piece by piece (too large to hold in memory): `write(temporary)`
// must create `temporary` exclusively (a fresh name in the directory of `path`; nothing is there)
// and fill it; the file is then fsynced and published as above. Whatever fails, `write` throwing
// included, `temporary` is deleted. The caller checks `path` first (check_output_path or its own).
void write_file_via(const std::string& path, bool overwrite, const std::function<void(const std::string&)>& write);

// Deletes `path` if it exists (a symlink itself, never its target); throws on other failures.
void remove_file(const std::string& path);

// The same, ignoring every failure (for clean-up on error paths).
void remove_file_quietly(const std::string& path) noexcept;

// Makes a directory entry change (create, rename, unlink) in the directory of `path` durable.
void sync_parent_directory(const std::string& path);

}  // namespace hmco::results
