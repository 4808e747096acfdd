#include "analysis/results/output_claim.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace hmco::results {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kWorkingSuffixes[] = {kJournalSuffix, kBuildingSuffix, kLockSuffix};
constexpr std::size_t kLongestSuffix = kBuildingSuffix.size();

[[noreturn]] void io_failure(const std::string& path, const std::string& what, int error = errno) {
  throw std::system_error(error, std::generic_category(), path + ": " + what);
}

std::string shown_output(const std::string& option, const std::string& path) {
  const std::string p = path.empty() ? "\"\"" : path;
  if (option.empty()) return p;
  return option.back() == '=' ? option + p : option + " " + p;
}

// What kind of non-regular file `st` is, for a refusal.
std::string kind_of(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device";
  return "not a regular file";
}

// The command line of this process (for the lock's holder description when the caller has none).
std::string this_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  for (char& c : text)
    if (c == '\0') c = ' ';
  return text;
}

// The directory must exist and be writable, the file name (plus the longest working suffix) must
// fit NAME_MAX, and the path must not be a directory or another non-regular file.
void check_place(const std::string& path, const std::string& shown) {
  if (path.empty()) throw UsageError(shown + ": the output path is empty");
  if (path.size() + kLongestSuffix >= PATH_MAX)
    throw UsageError(shown.substr(0, 80) + "...: the path is longer than the " + std::to_string(PATH_MAX) + "-byte limit");
  const std::string name = fs::path(path).filename().string();
  if (name.empty() || name == "." || name == "..") throw UsageError(shown + ": names a directory, not a file");
  if (name.size() + kLongestSuffix > NAME_MAX)
    throw UsageError(shown + ": the file name has " + std::to_string(name.size()) + " bytes; with the '" +
                     std::string(kBuildingSuffix) + "' of the file written before it is complete it must stay within " +
                     std::to_string(NAME_MAX - kLongestSuffix) + " bytes");
  const std::string dir = parent_directory(path);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) throw UsageError(shown + ": the directory " + dir + " does not exist");
    throw UsageError(shown + ": its directory " + dir + " cannot be used: " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) throw UsageError(shown + ": " + dir + " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0) throw UsageError(shown + ": cannot write in " + dir + ": " + std::strerror(errno));
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw UsageError(shown + ": is a directory");
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) throw UsageError(shown + " exists and is not a regular file");
  } else if (errno != ENOENT) {
    throw UsageError(shown + ": " + std::strerror(errno));
  }
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0 && errno == ELOOP) throw UsageError(shown + ": " + std::strerror(ELOOP));
}

// True if `a` and `b` are one file: the same identity (either may be a link to the other), or, for
// names where nothing is yet, the same path once `.`, `..` and symlinked directories are resolved.
bool same_file(const std::string& a, const std::string& b) {
  const FileId fa = file_id(a, true), fb = file_id(b, true);
  if (fa.present && fa == fb) return true;
  const FileId la = file_id(a, false), lb = file_id(b, false);
  if (la.present && la == lb) return true;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}

// No file of the output is an input (so neither is the result file of an input journal: its
// journal would be).
void check_not_an_input(const OutputFiles& files, const std::string& shown, const std::vector<OutputInput>& inputs) {
  for (const OutputInput& input : inputs) {
    const std::string role = input.role.empty() ? "an input of this command" : input.role;
    for (const std::string& mine : {files.final_path, files.journal, files.building, files.lock}) {
      if (!same_file(mine, input.path)) continue;
      if (mine == files.final_path)
        throw UsageError(shown + " is " + role + " (" + input.path + "); write the output somewhere else");
      throw UsageError(shown + ": its working file " + mine + " is " + role + " (" + input.path +
                       "); write the output somewhere else");
    }
  }
}

// The names a chain of symlinks at `path` leads through, dangling ones included (at most 40, the
// kernel's limit).
std::vector<std::string> link_targets(const std::string& path) {
  std::vector<std::string> names;
  fs::path at = path;
  std::error_code error;
  for (int hop = 0; hop < 40 && fs::is_symlink(fs::symlink_status(at, error)); ++hop) {
    const fs::path target = fs::read_symlink(at, error);
    if (error) break;
    at = target.is_absolute() ? target : at.parent_path() / target;
    names.push_back(at.string());
  }
  return names;
}

// The output is not another output's working file, by its name or a name a symlink leads to.
void check_not_a_working_file(const std::string& path, const std::string& shown) {
  std::vector<std::string> names{path};
  for (const std::string& target : link_targets(path)) names.push_back(target);
  for (const std::string& name : names) {
    const std::string suffix = working_file_suffix(fs::path(name).filename().string());
    if (suffix.empty()) continue;
    const std::string owner = name.substr(0, name.size() - suffix.size());
    const std::string what = suffix == kJournalSuffix    ? "the run journal"
                             : suffix == kBuildingSuffix ? "the unfinished file"
                                                         : "the lock";
    const std::string holder = lock_holder(owner + std::string(kLockSuffix));
    std::string all;
    for (std::string_view s : kWorkingSuffixes) all += (all.empty() ? "" : ", ") + std::string(s);
    throw UsageError(shown + (name == path ? "" : " (a symlink to " + name + ")") + " has the name of " + what +
                     " of the output " + owner + (holder.empty() ? "" : ", in use by " + holder) +
                     "; no command writes onto an output's working file (" + all +
                     "), not even with --overwrite: choose another name" +
                     (suffix == kJournalSuffix && holder.empty()
                          ? " (to continue that journal: hmco run ... -o " + owner + " --resume)"
                          : ""));
  }
}

}  // namespace

std::string working_file_suffix(const std::string& name) {
  for (std::string_view s : kWorkingSuffixes)
    if (name.size() > s.size() && name.ends_with(s)) return std::string(s);
  return "";
}

OutputClaim::OutputClaim(const OutputRequest& request)
    : overwrite_(request.overwrite), shown_(shown_output(request.option, request.path)) {
  check_place(request.path, shown_);
  files_ = output_file_names(request.path);
  check_not_an_input(files_, shown_, request.inputs);
  check_not_a_working_file(request.path, shown_);
  lock_ = std::make_unique<OutputLock>(files_.lock,
                                       request.command_line.empty() ? this_command_line() : request.command_line);
  // From here on this process owns every file of the output; look at them again, under the lock.
  for (const std::string& working : {files_.journal, files_.building}) {
    struct stat st {};
    if (::lstat(working.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw UsageError(shown_ + ": its working file " + working + " exists and is " + kind_of(st) +
                       ", not a file hmco wrote; hmco does not delete it: remove it, or write the output somewhere else");
  }
  struct stat st {};
  if (::lstat(files_.final_path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw UsageError(shown_ + " exists and is " + kind_of(st) + ", not a regular file");
    if (!overwrite_) throw UsageError(shown_ + " exists; pass --overwrite to replace it");
  }
}

OutputClaim::~OutputClaim() = default;

void OutputClaim::created(const std::string& path, const FileId& id) { created_[path] = id; }

bool OutputClaim::ours(const std::string& path) const {
  const auto it = created_.find(path);
  return it != created_.end() && it->second.present && file_id(path, false) == it->second;
}

bool OutputClaim::discard(const std::string& path) noexcept {
  const auto it = created_.find(path);
  if (it == created_.end()) return false;
  const bool removed = remove_if_same(path, it->second);
  created_.erase(it);
  return removed;
}

void OutputClaim::remove_created(const std::string& path) {
  if (!ours(path))
    throw std::runtime_error(path + " is not deleted: it is no longer the file this command wrote there "
                                    "(something removed or replaced it)");
  if (::unlink(path.c_str()) != 0) io_failure(path, "cannot delete");
  created_.erase(path);
}

void OutputClaim::remove_leftover(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw UsageError(path + " is " + kind_of(st) + ", not a file hmco wrote; hmco does not delete it");
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) io_failure(path, "cannot delete");
}

void OutputClaim::publish() {
  if (!lock_->held())
    throw std::runtime_error(files_.lock + " was removed or replaced while this command held it, so another command "
                             "may own " + files_.final_path + " now: the result is not published");
  if (!ours(files_.building))
    throw std::runtime_error(files_.building + " is no longer the file this command wrote (something removed or "
                             "replaced it): the result is not published");
  results::publish(files_.building, files_.final_path, overwrite_);
  created_.erase(files_.building);
}

void OutputClaim::write(const std::string& content) {
  write_via([&](const std::string& building) {
    const int fd = ::open(building.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) io_failure(building, "cannot create");
    const auto fail = [&](const char* what) {
      const int error = errno;
      ::close(fd);
      io_failure(files_.final_path, what, error);
    };
    for (std::size_t done = 0; done < content.size();) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail("cannot write");
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) io_failure(files_.final_path, "cannot write (close)");
  });
}

void OutputClaim::write_via(const std::function<void(const std::string& building)>& write) {
  const std::string& building = files_.building;
  remove_leftover(building);
  try {
    write(building);
    // `write` created it exclusively under this claim's lock: the file there now is the one written.
    created(building, file_id(building, false));
    const int fd = ::open(building.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) io_failure(files_.final_path, "cannot write (open for fsync)");
    const bool synced = ::fsync(fd) == 0;
    const int error = errno;
    ::close(fd);
    if (!synced) io_failure(files_.final_path, "cannot write (fsync)", error);
    publish();
  } catch (...) {
    if (created_.count(building) == 0) created(building, file_id(building, false));  // `write` failed half way
    discard(building);
    throw;
  }
}

void write_file_atomically(const std::string& path, const std::string& content, bool overwrite) {
  OutputClaim claim({path, "", {}, overwrite, ""});
  claim.write(content);
}

void write_file_via(const std::string& path, bool overwrite, const std::function<void(const std::string&)>& write) {
  OutputClaim claim({path, "", {}, overwrite, ""});
  claim.write_via(write);
}

}  // namespace hmco::results
