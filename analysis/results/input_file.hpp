#pragma once
// Opening an input — a study file, a result file, a journal — as a regular file, or refusing it.
// Never a wait: open(2) of a FIFO for reading blocks until some process opens it for writing, and
// reading a FIFO, a terminal or a device may never end. The file is opened with O_NONBLOCK (which
// returns at once for a FIFO), checked with fstat on the descriptor itself (so nothing swapped in
// between a stat and the open can slip through), and only then made blocking again for reading.
// Header-only and POSIX-only, so the config layer (which links neither hmco_results nor HDF5) opens
// its study files the same way.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace hmco::results {

class InputFile {
 public:
  explicit InputFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      error_ = errno;
      problem_ = error_ == ENOENT ? "no such file" : std::string("cannot open the file (") + std::strerror(error_) + ")";
      return;
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      error_ = errno;
      problem_ = std::string("cannot read the file (") + std::strerror(error_) + ")";
    } else if (!S_ISREG(st.st_mode)) {
      problem_ = S_ISDIR(st.st_mode) ? "not a regular file (a directory)" : "not a regular file";
    } else {
      size_ = static_cast<std::int64_t>(st.st_size);
      const int flags = ::fcntl(fd_, F_GETFL);
      if (flags >= 0 && ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK) == 0) return;
      error_ = errno;
      problem_ = std::string("cannot read the file (") + std::strerror(error_) + ")";
    }
    ::close(fd_);
    fd_ = -1;
  }
  ~InputFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  // Why it could not be used: "no such file", "not a regular file", "cannot open the file (…)".
  const std::string& problem() const { return problem_; }
  bool missing() const { return error_ == ENOENT; }
  int error() const { return error_; }   // errno of a failed open/fstat; 0 for "not a regular file"
  std::int64_t size() const { return size_; }  // at open

  // Hands the descriptor over (the caller closes it).
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
  int error_ = 0;
  std::int64_t size_ = 0;
  std::string problem_;
};

}  // namespace hmco::results
