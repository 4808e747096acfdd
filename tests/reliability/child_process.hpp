#pragma once
// Child processes for the reliability tests: start a program (usually this build's hmco, test_paths.hpp) with its stdout and
// stderr captured in files, ask whether it still runs, signal it, wait for it with a generous
// timeout; plus a scratch directory per test.
//
// Timeouts are only a safety net against a hung child, never a performance check: they are
// kTimeoutSeconds (240 s) times HMCO_TEST_TIMEOUT_SCALE (default 1), so a loaded machine or a
// sanitizer build (3–10× slower children) does not make a test fail.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "tests/test_paths.hpp"

extern char** environ;

namespace hmco::reliability {

namespace fs = std::filesystem;

// Starts argv (argv[0] = program path) in `cwd` with `env` (NAME=VALUE, replacing NAME) added to
// this process's environment, its file descriptors set up by `actions` (dup2/open/close of the
// child's own). posix_spawn, not fork: a sanitized test process has gigabytes of shadow memory
// mapped, and copying its page tables made each fork cost 50 ms (ASan) to 250 ms (TSan) of CPU;
// posix_spawn's child shares the parent's memory until it execs. Returns the pid, or −1 with errno
// set when the program could not be started (the caller reports it as exit 127).
inline pid_t spawn_in(const std::vector<std::string>& argv, const fs::path& cwd, const std::vector<std::string>& env,
                      posix_spawn_file_actions_t* actions, const posix_spawnattr_t* attr = nullptr) {
  std::vector<std::string> vars;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view var(*e), name = var.substr(0, var.find('='));
    bool replaced = false;
    for (const std::string& add : env) replaced = replaced || add.substr(0, add.find('=')) == name;
    if (!replaced) vars.emplace_back(var);
  }
  vars.insert(vars.end(), env.begin(), env.end());
  std::vector<char*> args, envp;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (std::string& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_addchdir_np(actions, cwd.c_str());
  pid_t pid = -1;
  const int error = posix_spawn(&pid, args[0], actions, attr, args.data(), envp.data());
  if (error != 0) {
    errno = error;
    return -1;
  }
  return pid;
}

inline double timeout_seconds() {
  const char* scale = std::getenv("HMCO_TEST_TIMEOUT_SCALE");
  const double s = scale != nullptr ? std::atof(scale) : 1.0;
  return 240.0 * (s > 0 ? s : 1.0);
}

inline void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty directory for the current test (a tmpfs a crashed run left mounted there is
// detached first).
inline fs::path scratch_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = fs::path(hmco::test::binary_dir()) / "tests" / "reliability" / "scratch" / name;
  std::error_code ignored;
  if (geteuid() == 0 && fs::is_directory(dir, ignored))
    for (const auto& entry : fs::directory_iterator(dir, ignored))
      if (entry.path().filename().string().starts_with("mnt")) umount2(entry.path().c_str(), MNT_DETACH);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Outcome {
  int code = -1;    // exit code; 128 + signal when killed by one; −1 on timeout
  std::string err;  // stderr
  std::string out;  // stdout
};

class Child {
 public:
  // Starts argv (argv[0] = program path) in `cwd` with `env` (NAME=VALUE) added; stdout and stderr
  // go to `cwd`/<log>.out and .err.
  Child(const std::vector<std::string>& argv, const fs::path& cwd, const std::string& log,
        const std::vector<std::string>& env = {})
      : out_path_(cwd / (log + ".out")), err_path_(cwd / (log + ".err")) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_ = spawn_in(argv, cwd, env, &actions);
    if (pid_ < 0) {
      code_ = 127;
      std::ofstream(err_path_) << "cannot start " << argv.at(0) << ": " << std::strerror(errno) << "\n";
    }
    posix_spawn_file_actions_destroy(&actions);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (running()) {
      kill(pid_, SIGKILL);
      wait();
    }
  }

  pid_t pid() const { return pid_; }

  // True while the process has not exited (it is reaped, and its code kept, once it has).
  bool running() {
    if (code_ != kRunning) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }

  void signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);  // never kill(−1, …): that signals every process we may signal
  }

  // Waits for the exit (killing the child after timeout_seconds()) and returns what it did.
  Outcome wait() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds());
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        int status = 0;
        waitpid(pid_, &status, 0);
        code_ = -1;
        break;
      }
      sleep_ms(5);
    }
    return {code_, read_text(err_path_), read_text(out_path_)};
  }

 private:
  static constexpr int kRunning = -1000;
  pid_t pid_ = -1;
  int code_ = kRunning;
  fs::path out_path_, err_path_;
};

// Runs argv to its end.
inline Outcome run(const std::vector<std::string>& argv, const fs::path& cwd, const std::string& log,
                   const std::vector<std::string>& env = {}) {
  Child c(argv, cwd, log, env);
  return c.wait();
}

// `cmd` run by /bin/sh, as a user pastes it.
inline Outcome run_shell(const std::string& cmd, const fs::path& cwd, const std::string& log) {
  return run({"/bin/sh", "-c", cmd}, cwd, log);
}

// The process ended on its own: no signal, no timeout, no sanitizer report.
inline ::testing::AssertionResult exited_cleanly(const Outcome& o) {
  if (o.code < 0) return ::testing::AssertionFailure() << "timed out after " << timeout_seconds() << " s\n" << o.err;
  if (o.code > 128 && o.code != 130)
    return ::testing::AssertionFailure() << "killed by signal " << o.code - 128 << " (" << strsignal(o.code - 128)
                                         << ")\n" << o.err;
  if (o.err.find("Sanitizer") != std::string::npos || o.err.find("runtime error:") != std::string::npos)
    return ::testing::AssertionFailure() << "sanitizer report:\n" << o.err;
  return ::testing::AssertionSuccess();
}

}  // namespace hmco::reliability
