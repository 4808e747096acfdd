#pragma once
// What the reliability tests run and compare: the study files and the paces they run at, the
// `hmco run` command line, the uninterrupted reference result and a complete run journal (each
// computed once per build of hmco and shared), progress read from a journal with
// results::scan_journal (safe while `hmco run` appends to it: it sees a consistent prefix), the
// bit-for-bit comparison of two result files, and a small tmpfs for real disk-full tests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "tests/reliability/child_process.hpp"
#include "tests/sanitized.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {

// ---- studies and how fast they run ----

struct Study {
  std::string toml;
  std::int64_t runs = 0;
};

// 2 cells × 60 replicates of a short joystick study (about 1 s in Release on 2 threads). Under a
// sanitizer, quick_study.toml: the same runs, each shorter, so that a sanitized hmco (15-30x slower)
// goes through it at about the Release pace; the slowest pace below falls back to a slower study.
inline Study small_study() {
#ifdef HMCO_SANITIZED
  return {std::string(hmco::test::source_dir()) + "/tests/reliability/data/quick_study.toml", 120};
#else
  return {std::string(hmco::test::source_dir()) + "/tests/reliability/data/small_study.toml", 120};
#endif
}
// The same study with 150 replicates, for a machine so fast that the small one ends before a test
// can act on it while it runs.
inline Study long_study() { return {std::string(hmco::test::source_dir()) + "/tests/reliability/data/long_study.toml", 300}; }

// A study and the --threads/--lanes it runs with (the result never depends on them).
struct Pace {
  Study study;
  std::vector<std::string> args;
};

// Every run in flight at once, 2 threads: the quickest way through the study.
inline Pace fast() { return {small_study(), {"--threads", "2"}}; }

// Paces at which runs finish one after another over seconds, slowest last. A test that must act
// while the study runs (signal it, contend for its output, read its journal) and finds the study
// already finished retries at the next pace, so it never depends on how fast the machine is.
// The slowest pace runs the long study; under a sanitizer, small_study.toml, which a sanitized hmco
// already runs 15-30x slower than Release runs the long one.
inline std::vector<Pace> steady_paces() {
#ifdef HMCO_SANITIZED
  const Study slowest{std::string(hmco::test::source_dir()) + "/tests/reliability/data/small_study.toml", 120};
#else
  const Study slowest = long_study();
#endif
  return {{small_study(), {"--threads", "2", "--lanes", "4"}},
          {small_study(), {"--threads", "1", "--lanes", "1"}},
          {slowest, {"--threads", "1", "--lanes", "1"}}};
}

// `hmco run <study> -o <out> <pace> -q --checkpoint-runs 10 --checkpoint-seconds <s> <extra...>`.
// The default checkpoint_seconds (1000) makes the journal syncs count-triggered only: one when the
// journal is created, one after every 10 appended runs, one when it is closed, so the n-th
// journal_sync fault always falls at the same run.
inline std::vector<std::string> hmco_run(const Pace& pace, const fs::path& out, const std::vector<std::string>& extra = {},
                                         const std::string& checkpoint_seconds = "1000") {
  std::vector<std::string> argv{hmco::test::hmco_exe(), "run", pace.study.toml, "-o", out.string()};
  argv.insert(argv.end(), pace.args.begin(), pace.args.end());
  for (const char* a : {"-q", "--checkpoint-runs", "10", "--checkpoint-seconds"}) argv.emplace_back(a);
  argv.push_back(checkpoint_seconds);
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// The command an interrupted or failed run printed after "resume with:" ("" if none).
inline std::string printed_resume_command(const std::string& err) {
  const std::size_t at = err.find("resume with:\n");
  if (at == std::string::npos) return {};
  std::string cmd = err.substr(at + 13);
  const std::size_t start = cmd.find_first_not_of(' ');
  if (start == std::string::npos) return {};
  cmd = cmd.substr(start);
  return cmd.substr(0, cmd.find('\n'));
}

// ---- the output directory ----

// `dir`/o/out.h5, in a directory of its own so a test can list everything the run left there.
inline fs::path output_in(const fs::path& dir) {
  fs::create_directories(dir / "o");
  return dir / "o" / "out.h5";
}

inline fs::path journal_of(const fs::path& out) { return out.string() + ".partial"; }

// The names in `dir`, sorted.
inline std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// ---- journals ----

// Finished runs in the journal now; −1 if it cannot be read (not created yet, header incomplete).
inline std::int64_t journal_runs(const fs::path& journal) {
  try {
    return results::scan_journal(journal.string()).runs_done;
  } catch (const std::exception&) {
    return -1;
  }
}

// Polls the journal of `writer` until it holds at least `runs` runs; false if the writer exited
// first (or the safety timeout passed).
inline bool wait_for_journal_runs(const fs::path& journal, std::int64_t runs, Child& writer) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds());
  while (writer.running() && std::chrono::steady_clock::now() < deadline) {
    if (journal_runs(journal) >= runs) return true;
    sleep_ms(5);
  }
  return false;
}

// Byte offsets of the run records, in file order.
inline std::vector<std::int64_t> record_offsets(const results::JournalScan& scan) {
  std::vector<std::int64_t> offsets;
  for (const results::RunOffset& r : scan.records) offsets.push_back(r.offset);
  std::sort(offsets.begin(), offsets.end());
  return offsets;
}

// ---- shared results, computed once per build of hmco ----

inline fs::path shared_dir() {
  const fs::path root = fs::path(hmco::test::binary_dir()) / "tests" / "reliability" / "scratch";
  fs::create_directories(root);
  return root;
}

// A name that changes whenever hmco is rebuilt.
inline std::string build_stamp() {
  return std::to_string(fs::last_write_time(hmco::test::hmco_exe()).time_since_epoch().count()) + "-" +
         std::to_string(fs::file_size(hmco::test::hmco_exe()));
}

// Makes `path` once: `make(tmp)` writes it under a temporary name, then it is renamed into place, so
// parallel tests never see half of it.
template <class Make>
fs::path shared_file(const fs::path& path, Make make) {
  if (fs::exists(path)) return path;
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(getpid());
  make(tmp);
  if (fs::exists(tmp)) fs::rename(tmp, path);
  return path;
}

// The uninterrupted result of `study`.
inline fs::path reference_result(const Study& study = small_study()) {
  const fs::path root = shared_dir();
  const std::string stem = fs::path(study.toml).stem().string();
  return shared_file(root / ("reference-" + stem + "-" + build_stamp() + ".h5"), [&](const fs::path& tmp) {
    const fs::path work = root / ("reference-work-" + std::to_string(getpid()));
    fs::create_directories(work);
    const Outcome o = run(hmco_run({study, {"--threads", "2"}}, work / "ref.h5"), work, "reference");
    ASSERT_EQ(o.code, 0) << o.err;
    fs::rename(work / "ref.h5", tmp);
    fs::remove_all(work);
  });
}

// A journal holding every run of the small study, as a run leaves it when it dies after the last
// append (made by failing the creation of the result file).
inline fs::path complete_journal() {
  const fs::path root = shared_dir();
  return shared_file(root / ("complete-journal-" + build_stamp() + ".partial"), [&](const fs::path& tmp) {
    const fs::path work = root / ("journal-work-" + std::to_string(getpid()));
    fs::create_directories(work);
    const Outcome o = run(hmco_run(fast(), work / "j.h5"), work, "journal", {"HMCO_TEST_FAULT=h5_create:1"});
    ASSERT_EQ(o.code, 1) << o.err;
    fs::rename(work / "j.h5.partial", tmp);
    fs::remove_all(work);
  });
}

// `out`'s journal holding the first `runs` records of the complete journal (as if killed then).
inline fs::path journal_with_runs(const fs::path& out, std::int64_t runs) {
  const fs::path journal = journal_of(out);
  fs::copy_file(complete_journal(), journal, fs::copy_options::overwrite_existing);
  const std::vector<std::int64_t> offsets = record_offsets(results::scan_journal(journal.string()));
  if (runs < static_cast<std::int64_t>(offsets.size()))
    fs::resize_file(journal, static_cast<std::uintmax_t>(offsets[static_cast<std::size_t>(runs)]));
  return journal;
}

// ---- comparing result files ----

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
// Both files are read with every check of read_results, the whole-file checksum first.
inline std::string compare_results(const fs::path& a_path, const fs::path& b_path) {
  results::ResultFile a, b;
  try {
    a = results::read_results(a_path.string());
    b = results::read_results(b_path.string());
  } catch (const std::exception& e) {
    return std::string("unreadable: ") + e.what();
  }
  std::string d;
  const auto add = [&](const std::string& s) {
    if (!s.empty()) d += s + "\n";
  };
  if (a.runs != b.runs || a.updates != b.updates || a.params != b.params || a.cells != b.cells) add("dimensions differ");
  if (a.config_toml != b.config_toml) add("config_toml differs");
  if (a.meta.shard != b.meta.shard) add("shard differs");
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
  if (a.outputs != b.outputs) add("scenario outputs differ");
  else
    for (std::size_t o = 0; o < a.outputs.size(); ++o) add(compare_array(a.outputs[o].name.c_str(), a.output_values[o], b.output_values[o]));
  add(compare_array("sigma", a.sigma, b.sigma));
  add(compare_array("n_loop_episodes", a.n_loop_episodes, b.n_loop_episodes));
  add(compare_array("episode_return", a.episode_return, b.episode_return));
  if (a.param_names != b.param_names) add("param_name differs");
  return d;
}

// h5diff of every dataset with its attributes (root attributes such as created_utc excluded); ""
// when identical or when h5diff is not installed. One h5diff call where it knows
// --exclude-attribute (HDF5 ≥ 1.10.6), else one call per dataset.
inline std::string h5diff_datasets(const fs::path& a, const fs::path& b, const fs::path& cwd) {
  if (!fs::exists("/usr/bin/h5diff") || !fs::exists("/usr/bin/h5ls")) return {};
  const Outcome whole = run({"/usr/bin/h5diff", "--exclude-attribute", "/", a.string(), b.string()}, cwd, "h5diff");
  if (whole.code == 0) return {};
  if (whole.code == 1) return "h5diff: " + whole.out.substr(0, 2000);
  const Outcome list = run({"/usr/bin/h5ls", a.string()}, cwd, "h5ls");
  std::istringstream lines(list.out);
  std::string d, line;
  int compared = 0;
  while (std::getline(lines, line)) {
    const std::string name = line.substr(0, line.find(' '));
    if (name.empty()) continue;
    const Outcome o = run({"/usr/bin/h5diff", a.string(), b.string(), "/" + name, "/" + name}, cwd, "h5diff");
    ++compared;
    if (o.code != 0) d += "h5diff /" + name + ": exit " + std::to_string(o.code) + " " + o.out.substr(0, 500) + "\n";
  }
  if (list.code != 0 || compared < 10) d += "h5ls listed only " + std::to_string(compared) + " datasets\n";
  return d;
}

// `out` exists and equals the uninterrupted result of its study, variable for variable.
inline void expect_identical(const fs::path& out, const fs::path& cwd, const Study& study = small_study()) {
  ASSERT_TRUE(fs::exists(out)) << out;
  const fs::path ref = reference_result(study);
  EXPECT_EQ(compare_results(ref, out), "");
  EXPECT_EQ(h5diff_datasets(ref, out, cwd), "");
}

// ---- a small file system (root only) ----

// A tmpfs of `size` (mount(8) syntax, e.g. "128k") mounted on `dir` for the lifetime of the object.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = geteuid() == 0 && mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  bool resize(const std::string& size) {
    return mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT, ("size=" + size).c_str()) == 0;
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

}  // namespace hmco::reliability
