#include "analysis/results/reader_process.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>

#include "analysis/results/result_reader.hpp"

namespace hmco::results {
namespace {

// Frames on the pipe: a tag byte, the payload length (u64, native order: both ends are one
// program), the payload. Every frame but kMessage ends the child's part.
enum Tag : unsigned char { kMessage = 'M', kDone = 'D', kFormatError = 'F', kOtherError = 'E' };
constexpr std::size_t kHeaderBytes = 9;
constexpr std::size_t kReadPiece = std::size_t{1} << 20;  // a claimed length is trusted only as bytes arrive
constexpr std::size_t kStderrShown = 200;                 // of what the dying child wrote to stderr
constexpr int kPipeBytes = 1 << 20;  // fewer hand-overs between the processes than the default 64 KiB
constexpr int kHeapTopPad = 64 << 20;

// Writes all of [data, data + size); false if the parent is gone.
bool write_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void send_frame(int fd, Tag tag, std::string_view payload) {
  unsigned char header[kHeaderBytes];
  header[0] = tag;
  const std::uint64_t length = payload.size();
  std::memcpy(header + 1, &length, sizeof length);
  if (!write_all(fd, header, sizeof header) || !write_all(fd, payload.data(), payload.size())) ::_exit(1);
}

// Reads exactly `size` bytes; false at end of file (the child ended) before all of them.
bool read_all(int fd, void* out, std::size_t size) {
  auto* p = static_cast<unsigned char*>(out);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The child's side: nothing of it may return into the parent's code, so it ends with _exit (no
// atexit handlers, no flush of the parent's stdio buffers or of HDF5 files the parent has open).
[[noreturn]] void child_main(pid_t parent, int out, int err, const std::function<void(const SendToParent&)>& work) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with the parent
  if (::getppid() != parent) ::_exit(1);  // the parent died before that took effect
  // A crash must end the child with its signal: no handler of the parent's (a fuzzer's, a
  // sanitizer's) may catch it, write files or continue.
  for (const int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP, SIGSYS}) ::signal(s, SIG_DFL);
  ::signal(SIGINT, SIG_IGN);  // Ctrl-C is the parent's to handle
  ::signal(SIGPIPE, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);  // a crafted file leaves no core dump behind
  if (err >= 0) ::dup2(err, STDERR_FILENO);
  // Freed record and chunk buffers stay in the heap instead of going back to the kernel and
  // faulting in again for the next run (glibc trims the heap top above 128 KiB by default).
  ::mallopt(M_TOP_PAD, kHeapTopPad);
  try {
    work([out](std::string_view message) { send_frame(out, kMessage, message); });
    send_frame(out, kDone, {});
  } catch (const FormatError& e) {
    send_frame(out, kFormatError, e.what());
  } catch (const std::bad_alloc&) {
    send_frame(out, kOtherError, "out of memory");
  } catch (const std::exception& e) {
    send_frame(out, kOtherError, e.what());
  } catch (...) {
    send_frame(out, kOtherError, "unknown error");
  }
  ::_exit(0);
}

// Closes a descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// The first line the child wrote to stderr before it died (glibc's "double free detected", a
// sanitizer's summary), for the message.
std::string first_stderr_line(int err) {
  if (err < 0) return "";
  char text[kStderrShown + 1] = {};
  const ssize_t n = ::pread(err, text, kStderrShown, 0);
  if (n <= 0) return "";
  std::string line(text, static_cast<std::size_t>(n));
  line = line.substr(0, line.find('\n'));
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return line;
}

std::string how_it_ended(int status, int err) {
  std::string how;
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const char* name = ::sigdescr_np(s);
    how = "signal " + std::to_string(s) + (name ? std::string(", ") + name : "");
  } else if (WIFEXITED(status)) {
    how = "exit status " + std::to_string(WEXITSTATUS(status));
  } else {
    how = "wait status " + std::to_string(status);
  }
  const std::string said = first_stderr_line(err);
  return said.empty() ? how : how + ": " + said;
}

// Signals that end the child from outside (an interrupt, the OOM killer, kill): not the file's fault.
bool sent_from_outside(int status) {
  if (!WIFSIGNALED(status)) return false;
  const int s = WTERMSIG(status);
  return s == SIGKILL || s == SIGTERM || s == SIGINT || s == SIGHUP || s == SIGQUIT;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

void in_reader_process(const std::string& path, const std::function<void(const SendToParent&)>& work,
                       const std::function<void(std::string_view message)>& receive) {
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0)
    throw std::runtime_error(path + ": cannot start the process that reads it: pipe: " + std::strerror(errno));
  Fd in{ends[0]}, out{ends[1]};
  ::fcntl(out.fd, F_SETPIPE_SZ, kPipeBytes);  // best effort: a smaller pipe only costs time
  Fd err{::memfd_create("hmco-reader-stderr", MFD_CLOEXEC)};  // the child's stderr, for the message
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(path + ": cannot start the process that reads it: fork: " + std::strerror(errno));
  if (pid == 0) {
    ::close(in.fd);
    child_main(parent, out.fd, err.fd, work);
  }
  ::close(out.fd);
  out.fd = -1;

  Tag end = kMessage;
  std::string payload, end_text;
  try {
    for (unsigned char header[kHeaderBytes]; read_all(in.fd, header, sizeof header);) {
      std::uint64_t length = 0;
      std::memcpy(&length, header + 1, sizeof length);
      payload.clear();
      bool whole = true;
      while (payload.size() < length && whole) {
        const std::size_t piece =
            static_cast<std::size_t>(std::min<std::uint64_t>(length - payload.size(), kReadPiece));
        const std::size_t at = payload.size();
        payload.resize(at + piece);
        whole = read_all(in.fd, payload.data() + at, piece);
      }
      if (!whole) break;  // the child died in the middle of a frame
      const Tag tag = static_cast<Tag>(header[0]);
      if (tag == kMessage) {
        receive(payload);
        continue;
      }
      end = tag;
      end_text = payload;
      break;
    }
  } catch (...) {
    ::kill(pid, SIGKILL);
    wait_for(pid);
    throw;
  }
  const int status = wait_for(pid);
  switch (end) {
    case kDone: return;
    case kFormatError: throw FormatError(end_text);
    case kOtherError: throw std::runtime_error(end_text);
    default: break;
  }
  if (sent_from_outside(status))
    throw std::runtime_error(path + ": the process reading it was stopped (" + how_it_ended(status, err.fd) + ")");
  throw FormatError(path + ": libhdf5 failed while parsing the file (" + how_it_ended(status, err.fd) +
                    "): its HDF5 structure is malformed although its checksum matches, so it is not a file hmco "
                    "wrote (it was changed and re-stamped, or crafted)");
}

}  // namespace hmco::results
