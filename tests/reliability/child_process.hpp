#pragma once
// Helpers of the reliability tests: run the `hmco` program (HMCO_EXE) as a child process with its
// stderr captured, signal it, wait for it with a timeout; a scratch directory per test; and a
// bit-for-bit comparison of two result files (C++ reader + h5diff on every dataset).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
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

#include "analysis/results/result_reader.hpp"

namespace hmco::reliability {

namespace fs = std::filesystem;

inline fs::path scratch_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(HMCO_BINARY_DIR) / "tests" / "reliability" / "scratch" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string study_file() { return std::string(HMCO_SOURCE_DIR) + "/tests/reliability/data/small_study.toml"; }

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Child {
  pid_t pid = -1;
  fs::path stderr_path;
};

// Starts argv (argv[0] = program path) in `cwd` with `env` (NAME=VALUE) added; stdout and stderr
// go to `cwd`/<log>.out / .err.
inline Child spawn(const std::vector<std::string>& argv, const fs::path& cwd, const std::string& log,
                   const std::vector<std::string>& env = {}) {
  Child c;
  c.stderr_path = cwd / (log + ".err");
  const std::string out_path = (cwd / (log + ".out")).string(), err_path = c.stderr_path.string();
  c.pid = fork();
  if (c.pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    unsetenv("HDF5_USE_FILE_LOCKING");  // the child sees the default, as a user would
    for (const std::string& e : env) putenv(strdup(e.c_str()));
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(126);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return c;
}

// Exit code, or 128 + signal number when killed by a signal; −1 on timeout (the child is killed).
inline int wait_for(const Child& c, double timeout_seconds = 60) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (std::chrono::steady_clock::now() > deadline) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

struct Outcome {
  int code = -1;
  std::string err;
};

inline Outcome run(const std::vector<std::string>& argv, const fs::path& cwd, const std::string& log,
                   const std::vector<std::string>& env = {}, double timeout_seconds = 60) {
  const Child c = spawn(argv, cwd, log, env);
  Outcome o;
  o.code = wait_for(c, timeout_seconds);
  o.err = read_text(c.stderr_path);
  return o;
}

// `hmco run <small study> -o <output> --threads 2 --lanes 4 <checkpoint flags> <extra...>`;
// checkpoints every 10 runs and every `checkpoint_seconds` (large = count-triggered only, which
// makes the runs saved before an injected failure a known multiple of 10).
inline std::vector<std::string> hmco_run(const std::string& output, const std::vector<std::string>& extra = {},
                                         const std::string& checkpoint_seconds = "0.2") {
  std::vector<std::string> argv{HMCO_EXE, "run", study_file(), "-o", output, "--threads", "2", "--lanes", "4",
                                "--checkpoint-seconds", checkpoint_seconds, "--checkpoint-runs", "10", "-q"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// The uninterrupted run of the small study, computed once per build of hmco and shared by the tests
// (each ctest process; written under a temporary name and renamed, so parallel tests never see half a file).
inline fs::path reference_result() {
  const fs::path root = fs::path(HMCO_BINARY_DIR) / "tests" / "reliability" / "scratch";
  fs::create_directories(root);
  const auto stamp = fs::last_write_time(HMCO_EXE).time_since_epoch().count();
  const fs::path ref = root / ("reference-" + std::to_string(stamp) + "-" + std::to_string(fs::file_size(HMCO_EXE)) + ".h5");
  if (fs::exists(ref)) return ref;
  const fs::path tmp = root / ("reference-tmp-" + std::to_string(getpid()) + ".h5");
  fs::remove(tmp);
  const Outcome o = run({HMCO_EXE, "run", study_file(), "-o", tmp.string(), "--threads", "2", "-q", "--overwrite"}, root,
                        "reference-" + std::to_string(getpid()));
  EXPECT_EQ(o.code, 0) << o.err;
  fs::rename(tmp, ref);
  return ref;
}

// Runs marked done in a (possibly still growing) result file; −1 if it cannot be read right now.
inline std::int64_t done_runs(const fs::path& path) {
  // The writer holds HDF5 1.10's lock on the file; a test may read it anyway (HDF5 reads the
  // variable at every open).
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  try {
    const results::ResultFile f = results::read_results(path.string(), {false, false});
    std::int64_t n = 0;
    for (hmco::Status s : f.status) n += s != hmco::Status::kPending;
    return n;
  } catch (const std::exception&) {
    return -1;
  }
}

// Polls until the file holds at least `runs` finished runs; false on timeout.
inline bool wait_for_done_runs(const fs::path& path, std::int64_t runs, double timeout_seconds = 30) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(path) && done_runs(path) >= runs) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

template <class T>
std::string compare_array(const char* name, const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return std::string(name) + ": sizes differ";
  if (!a.empty() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) != 0) {
    std::size_t i = 0;
    while (std::memcmp(&a[i], &b[i], sizeof(T)) == 0) ++i;
    return std::string(name) + ": first difference at flat index " + std::to_string(i);
  }
  return {};
}

// "" if the two files hold bit-identical variables (every per-run, per-cell, per-param array);
// otherwise what differs. Attributes such as created_utc and wall_seconds are allowed to differ.
inline std::string compare_results(const fs::path& a_path, const fs::path& b_path) {
  const results::ResultFile a = results::read_results(a_path.string()), b = results::read_results(b_path.string());
  std::string d;
  const auto add = [&](const std::string& s) {
    if (!s.empty()) d += s + "\n";
  };
  if (a.runs != b.runs || a.updates != b.updates || a.params != b.params || a.cells != b.cells) add("dimensions differ");
  if (a.config_toml != b.config_toml) add("config_toml differs");
  std::vector<std::int8_t> sa, sb;
  for (auto s : a.status) sa.push_back(static_cast<std::int8_t>(s));
  for (auto s : b.status) sb.push_back(static_cast<std::int8_t>(s));
  add(compare_array("status", sa, sb));
  add(compare_array("cell", a.cell, b.cell));
  add(compare_array("replicate", a.replicate, b.replicate));
  add(compare_array("n_updates", a.n_updates, b.n_updates));
  add(compare_array("n_skipped_loops", a.n_skipped_loops, b.n_skipped_loops));
  add(compare_array("n_episodes", a.n_episodes, b.n_episodes));
  add(compare_array("n_steps", a.n_steps, b.n_steps));
  add(compare_array("theta_final", a.theta_final, b.theta_final));
  add(compare_array("theta", a.theta, b.theta));
  add(compare_array("grad", a.grad, b.grad));
  add(compare_array("return_mean", a.return_mean, b.return_mean));
  add(compare_array("zeta", a.zeta, b.zeta));
  add(compare_array("sigma", a.sigma, b.sigma));
  add(compare_array("n_loop_episodes", a.n_loop_episodes, b.n_loop_episodes));
  add(compare_array("episode_return", a.episode_return, b.episode_return));
  if (a.param_names != b.param_names) add("param_name differs");
  return d;
}

// h5diff on every dataset of `a` (object by object, so root attributes such as created_utc are not
// compared). "" when identical or when h5diff is not installed.
inline std::string h5diff_datasets(const fs::path& a, const fs::path& b, const fs::path& cwd) {
  if (!fs::exists("/usr/bin/h5diff") || !fs::exists("/usr/bin/h5ls")) return {};
  const Outcome list = run({"/usr/bin/h5ls", a.string()}, cwd, "h5ls");
  const std::string names = read_text(cwd / "h5ls.out");
  std::istringstream lines(names);
  std::string d, line;
  int compared = 0;
  while (std::getline(lines, line)) {
    const std::string name = line.substr(0, line.find(' '));
    if (name.empty()) continue;
    const Outcome o = run({"/usr/bin/h5diff", a.string(), b.string(), "/" + name, "/" + name}, cwd, "h5diff");
    ++compared;
    if (o.code != 0) d += "h5diff /" + name + ": exit " + std::to_string(o.code) + " " + read_text(cwd / "h5diff.out") + "\n";
  }
  if (list.code != 0 || compared < 10) d += "h5ls listed only " + std::to_string(compared) + " datasets\n";
  return d;
}

}  // namespace hmco::reliability
