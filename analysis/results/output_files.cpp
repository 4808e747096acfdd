#include "analysis/results/output_files.hpp"

#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "analysis/results/fault_injection.hpp"

namespace hmco::results {
namespace fs = std::filesystem;
namespace {

constexpr const char* kJournalSuffix = ".partial";
constexpr const char* kBuildingSuffix = ".building";
constexpr const char* kLockSuffix = ".lock";
constexpr std::size_t kLongestSuffix = 9;  // ".building"

// The directory must exist and be a directory; the file name (plus `suffix_room`) must fit NAME_MAX.
void check_place(const std::string& path, std::size_t suffix_room) {
  if (path.empty()) throw UsageError("the output path is empty");
  if (path.size() + suffix_room >= PATH_MAX)
    throw UsageError(path.substr(0, 80) + "...: the path is longer than the " + std::to_string(PATH_MAX) + "-byte limit");
  const std::string name = fs::path(path).filename().string();
  if (name.empty() || name == "." || name == "..") throw UsageError(path + ": names a directory, not a file");
  if (name.size() + suffix_room > NAME_MAX)
    throw UsageError(path + ": the file name has " + std::to_string(name.size()) + " bytes; with the '" +
                     std::string(kBuildingSuffix) + "' of the file written before it is complete it must stay within " +
                     std::to_string(NAME_MAX - suffix_room) + " bytes");
  const std::string dir = parent_directory(path);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0)
    throw UsageError(path + ": its directory " + dir + " cannot be used: " + std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) throw UsageError(path + ": " + dir + " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(path + ": cannot write in " + dir + ": " + std::strerror(errno));
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw UsageError(path + ": is a directory");
  } else if (errno != ENOENT) {
    throw UsageError(path + ": " + std::strerror(errno));
  }
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0 && errno == ELOOP) throw UsageError(path + ": " + std::strerror(ELOOP));
}

std::string read_all_fd(int fd) {
  std::string text;
  char buffer[4096];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
    if (n <= 0 || text.size() > 65536) break;
    text.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
  return text;
}

std::string describe_holder(const std::string& text) {
  std::string pid, command;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    if (line.rfind("pid ", 0) == 0) pid = line.substr(4);
    if (line.rfind("command ", 0) == 0) command = line.substr(8);
    at = end + 1;
  }
  if (pid.empty()) return "another process";
  return "process " + pid + (command.empty() ? "" : " (" + command + ")");
}

[[noreturn]] void io_failure(const std::string& path, const std::string& what, int error = errno) {
  throw std::system_error(error, std::generic_category(), path + ": " + what);
}

}  // namespace

std::string parent_directory(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

bool path_exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

OutputFiles output_file_names(const std::string& final_path) {
  return {final_path, final_path + kJournalSuffix, final_path + kBuildingSuffix, final_path + kLockSuffix};
}

OutputFiles output_files(const std::string& final_path) {
  check_place(final_path, kLongestSuffix);
  return output_file_names(final_path);
}

std::string output_of_journal(const std::string& journal) {
  const std::size_t n = std::strlen(kJournalSuffix);
  return journal.size() > n && journal.ends_with(kJournalSuffix) ? journal.substr(0, journal.size() - n) : journal;
}

void check_output_path(const std::string& path, bool overwrite) {
  check_place(path, kLongestSuffix);
  if (path_exists(path) && !overwrite) throw UsageError(path + " exists; pass --overwrite to replace it");
}

void check_not_an_input(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    for (const std::string& taken : {input, input + kJournalSuffix, input + kBuildingSuffix}) {
      std::error_code error;
      const bool same = fs::exists(output, error) && fs::exists(taken, error) && fs::equivalent(output, taken, error);
      const bool same_name = fs::weakly_canonical(output, error) == fs::weakly_canonical(taken, error);
      if (same || same_name)
        throw UsageError(output + " is " + (taken == input ? "an input of this command (" + input + ")"
                                                            : "a working file of the input " + input) +
                         "; write the output somewhere else");
    }
    // The output must not be the journal whose result is an input either (x.h5 vs x.h5.partial).
    if (output_of_journal(input) != input && output == output_of_journal(input))
      throw UsageError(output + " is the result file of the input journal " + input + "; write the output somewhere else");
  }
}

OutputLock::OutputLock(const std::string& lock_path, const std::string& command_line) : path_(lock_path) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) throw UsageError(lock_path + ": cannot create the output's lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = error == EWOULDBLOCK ? describe_holder(read_all_fd(fd)) : "";
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw UsageError("the output " + lock_path.substr(0, lock_path.size() - std::strlen(kLockSuffix)) +
                         " is in use by " + holder + "; wait for it to finish or stop it first");
      throw UsageError(lock_path + ": cannot lock: " + std::strerror(error));
    }
    // The previous holder may have removed the file between our open and our lock: then we locked
    // an unlinked inode and must try again with the file now at the path.
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::lstat(lock_path.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      char stamp[32];
      const std::time_t t = std::time(nullptr);
      std::tm tm{};
      gmtime_r(&t, &tm);
      std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
      const std::string text = "pid " + std::to_string(::getpid()) + "\ncommand " + command_line.substr(0, 2000) +
                               "\nsince " + stamp + "\n";
      if (::ftruncate(fd, 0) == 0) {
        const ssize_t ignored = ::pwrite(fd, text.data(), text.size(), 0);
        (void)ignored;  // the holder's description is a courtesy; the lock is what protects
      }
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw UsageError(lock_path + ": the lock file keeps changing; another process is fighting over this output");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock (see the constructor's re-check)
  ::close(fd_);
}

std::string lock_holder(const std::string& lock_path) {
  const int fd = ::open(lock_path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return {};
  std::string holder;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK) holder = describe_holder(read_all_fd(fd));
  ::close(fd);
  return holder;
}

void sync_parent_directory(const std::string& path) {
  const std::string dir = parent_directory(path);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // durability of the entry is best effort where the directory cannot be opened
  ::fsync(fd);
  ::close(fd);
}

void publish(const std::string& building, const std::string& final_path, bool overwrite) {
  inject_fault("publish");
  if (overwrite) {
    if (::rename(building.c_str(), final_path.c_str()) != 0) io_failure(final_path, "cannot rename " + building + " to it");
  } else if (::renameat2(AT_FDCWD, building.c_str(), AT_FDCWD, final_path.c_str(), RENAME_NOREPLACE) != 0) {
    if (errno == EEXIST) throw UsageError(final_path + " appeared meanwhile; pass --overwrite to replace it");
    if (errno != EINVAL && errno != ENOSYS) io_failure(final_path, "cannot rename " + building + " to it");
    // A file system without RENAME_NOREPLACE: link() refuses an existing name just as well.
    if (::link(building.c_str(), final_path.c_str()) != 0) {
      if (errno == EEXIST) throw UsageError(final_path + " appeared meanwhile; pass --overwrite to replace it");
      io_failure(final_path, "cannot link " + building + " to it");
    }
    ::unlink(building.c_str());
  }
  sync_parent_directory(final_path);
}

void write_file_atomically(const std::string& path, const std::string& content, bool overwrite) {
  check_output_path(path, overwrite);
  const std::string temporary = path + kBuildingSuffix;
  remove_file(temporary);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) io_failure(temporary, "cannot create");
  const auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    io_failure(path, what, error);
  };
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot write");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot write (fsync)");
  if (::close(fd) != 0) {
    ::unlink(temporary.c_str());
    io_failure(path, "cannot write (close)");
  }
  try {
    publish(temporary, path, overwrite);
  } catch (...) {
    ::unlink(temporary.c_str());
    throw;
  }
}

void write_file_via(const std::string& path, bool overwrite, const std::function<void(const std::string&)>& write) {
  // mkstemp finds a fresh name without a lock (write_file_atomically's fixed name needs the caller
  // to own the output); the name is freed again so that `write` can create it exclusively itself.
  std::string temporary = (fs::path(parent_directory(path)) / ".hmco-building-XXXXXX").string();
  const int reserved = ::mkstemp(temporary.data());
  if (reserved < 0) io_failure(path, "cannot create a temporary file in " + parent_directory(path));
  ::close(reserved);
  ::unlink(temporary.c_str());
  try {
    write(temporary);
    const int fd = ::open(temporary.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) io_failure(path, "cannot write (open for fsync)");
    const bool synced = ::fsync(fd) == 0;
    const int error = errno;
    ::close(fd);
    if (!synced) io_failure(path, "cannot write (fsync)", error);
    publish(temporary, path, overwrite);
  } catch (...) {
    ::unlink(temporary.c_str());
    throw;
  }
}

void remove_file(const std::string& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) io_failure(path, "cannot delete");
}

void remove_file_quietly(const std::string& path) noexcept { ::unlink(path.c_str()); }

}  // namespace hmco::results
