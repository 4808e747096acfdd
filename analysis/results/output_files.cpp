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
#include "analysis/results/file_identity.hpp"

namespace hmco::results {
namespace fs = std::filesystem;
namespace {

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
  return {final_path, final_path + std::string(kJournalSuffix), final_path + std::string(kBuildingSuffix),
          final_path + std::string(kLockSuffix)};
}

std::string output_of_journal(const std::string& journal) {
  const std::size_t n = kJournalSuffix.size();
  return journal.size() > n && journal.ends_with(kJournalSuffix) ? journal.substr(0, journal.size() - n) : journal;
}

namespace {

// Why the file a lock was taken on belongs to something else ("" if it is a lock file): only a
// regular file with one name, empty (just created, or its holder died before writing) or holding a
// holder's description, is ever truncated and rewritten as a lock.
std::string not_a_lock_file(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "it is not a regular file";
  if (st.st_nlink != 1)
    return "it has " + std::to_string(st.st_nlink) + " names (hard links): the file is also something else";
  const std::string text = read_all_fd(fd);
  if (!text.empty() && text.rfind("pid ", 0) != 0) return "it holds something other than the description of a lock holder";
  return "";
}

}  // namespace

OutputLock::OutputLock(const std::string& lock_path, const std::string& command_line) : path_(lock_path) {
  const std::string output = lock_path.substr(0, lock_path.size() - kLockSuffix.size());
  for (int attempt = 0; attempt < 100; ++attempt) {
    struct stat before {};
    if (::lstat(lock_path.c_str(), &before) == 0 && !S_ISREG(before.st_mode))
      throw UsageError(lock_path + " is not a lock file hmco made (it is not a regular file); hmco does not touch it: "
                       "remove it or write the output " + output + " somewhere else");
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
    if (fd < 0) throw UsageError(lock_path + ": cannot create the output's lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = error == EWOULDBLOCK ? describe_holder(read_all_fd(fd)) : "";
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw UsageError("the output " + output + " is in use by " + holder + "; wait for it to finish or stop it first");
      throw UsageError(lock_path + ": cannot lock: " + std::strerror(error));
    }
    // The previous holder may have removed the file between our open and our lock: then we locked
    // an unlinked inode and must try again with the file now at the path.
    if (file_id_of(fd) == file_id(lock_path, false)) {
      if (const std::string why = not_a_lock_file(fd); !why.empty()) {
        ::close(fd);
        throw UsageError(lock_path + " is not a lock file hmco made (" + why + "); hmco does not touch it: remove "
                         "it or write the output " + output + " somewhere else");
      }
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
      id_ = file_id_of(fd);
      return;
    }
    ::close(fd);
  }
  throw UsageError(lock_path + ": the lock file keeps changing; another process is fighting over this output");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  remove_if_same(path_, id_);  // while still holding the lock (see the constructor's re-check)
  ::close(fd_);
}

bool OutputLock::held() const { return fd_ >= 0 && file_id(path_, false) == id_; }

std::string lock_holder(const std::string& lock_path) {
  // O_NONBLOCK: a FIFO at the name must not hang the question (it is no lock: nobody holds it).
  const int fd = ::open(lock_path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return {};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return {};
  }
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

}  // namespace hmco::results
