#pragma once
// The one way a command gets to write a file: `hmco run` (and --resume, hmco.run), `hmco merge -o`,
// `hmco summarize --csv` and `hmco simulate -o` each claim their output here before any work, and
// every file they then create, replace or delete goes through the claim. Taking the claim checks,
// and refuses with UsageError (exit 2) naming the path and why, even with --overwrite:
//   - the path itself: not empty, its directory usable, its name short enough for OUT.building, not
//     a directory or another non-regular file;
//   - no file of the output (OUT and its OUT.partial, OUT.building, OUT.lock) is one of the
//     command's inputs — the same file by identity (file_identity.hpp), under any spelling, through
//     a symlink or a hard link (so OUT is not the result file of an input journal OUT.partial);
//   - OUT is not itself another output's working file: a name ending in .partial, .building or
//     .lock (also after resolving a symlink) is never an output;
//   - then the output's lock (output_files.hpp OutputLock): a second command on the same output is
//     refused naming the first; under the lock, an existing OUT is replaced only with --overwrite,
//     and an OUT.partial or OUT.building that is not a regular file (a directory, a FIFO) is refused
//     rather than deleted.
// While held, the claim deletes or publishes only files this process created (by identity), so a
// file another process put under one of its names is never removed or passed off as the output.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/results/file_identity.hpp"
#include "analysis/results/output_files.hpp"

namespace hmco::results {

struct OutputInput {
  std::string path;
  std::string role;  // how a refusal names it: "the study file itself", "an input of this command"
};

struct OutputRequest {
  std::string path;
  std::string option;                // how the command names the output ("-o", "--csv", "out="); starts refusals
  std::vector<OutputInput> inputs;   // every file the command reads (absent ones are skipped)
  bool overwrite = false;            // an existing OUT may be replaced
  std::string command_line;          // recorded in the lock, named by a refused second command
};

// The suffix of another output's working file that `name` ends with, or "" (e.g. "x.h5.partial").
std::string working_file_suffix(const std::string& name);

class OutputClaim {
 public:
  // All the checks above, then the lock; UsageError on any refusal (nothing created or changed).
  explicit OutputClaim(const OutputRequest& request);
  ~OutputClaim();  // releases the lock
  OutputClaim(const OutputClaim&) = delete;
  OutputClaim& operator=(const OutputClaim&) = delete;

  const OutputFiles& files() const { return files_; }
  bool overwrite() const { return overwrite_; }

  // A working file this process just created or took over (by the identity of its descriptor);
  // only such files are deleted or published.
  void created(const std::string& path, const FileId& id);
  // True while `path` is the file registered for it.
  bool ours(const std::string& path) const;
  // Deletes `path` if it is ours (quietly, for error paths); true if it was deleted.
  bool discard(const std::string& path) noexcept;
  // Deletes `path`, which must be ours; std::runtime_error if it is not (it is left alone) or the
  // unlink fails.
  void remove_created(const std::string& path);
  // Deletes a working file of this output left by an owner that died (OUT.building of a killed run;
  // OUT.partial discarded with --overwrite): a regular file or a symlink (the link, never its target).
  void remove_leftover(const std::string& path);

  // Renames OUT.building, which must be ours and closed, to OUT (replacing OUT only with
  // --overwrite), while the lock is still this claim's. UsageError if OUT appeared meanwhile;
  // std::runtime_error otherwise (OUT.building is then left for the caller to discard).
  void publish();

  // A plain output written whole: `content` into OUT.building, fsynced and published; on any
  // failure OUT.building is deleted and OUT is as it was.
  void write(const std::string& content);
  // The same for content written piece by piece: write(building) must create `building`
  // exclusively (nothing is there when it is called) and fill it.
  void write_via(const std::function<void(const std::string& building)>& write);

 private:
  OutputFiles files_;
  bool overwrite_ = false;
  std::string shown_;  // "-o PATH"
  std::unique_ptr<OutputLock> lock_;
  std::map<std::string, FileId> created_;
};

// write() / write_via() of a claim on `path` with no inputs (a caller that reads no file).
void write_file_atomically(const std::string& path, const std::string& content, bool overwrite);
void write_file_via(const std::string& path, bool overwrite, const std::function<void(const std::string&)>& write);

}  // namespace hmco::results
