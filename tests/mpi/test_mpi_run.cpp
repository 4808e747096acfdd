// `mpirun -n P hmco run` (a build with MPI): one result file, dataset for dataset the one-process file,
// for P = 1, 2, 3 and any --threads; SIGTERM mid-study (to mpirun, and to every rank as a scheduler
// sends it) keeps the finished runs and prints the resume command; a rank killed mid-study is
// reported and the finished runs are kept; --resume with another P completes the uninterrupted file;
// a precision study's rounds are dealt to the ranks and give the one-process file.
//
// The reference is the one-process run of the same binary (tests/reliability/study_fixtures.hpp),
// compared with compare_results (every variable) and h5diff (every dataset; root attributes such
// as wall time, threads and the command line are provenance and excluded). Nothing here is timed:
// the studies are acted on once their journal holds some runs, and every wait is the reliability
// tests' safety net, scaled by HMCO_TEST_TIMEOUT_SCALE.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/reliability/study_fixtures.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

// mpirun for P ranks on this machine: more ranks than cores allowed, threads not pinned to one
// core (a rank with --threads 2 would otherwise share one), and root allowed (CI containers).
// Stopping a job, Open MPI's mpirun sends SIGCONT, waits odls_base_sigkill_timeout seconds, sends
// SIGTERM, waits as long again and sends SIGKILL; the default 1 s is raised to 2 s so a loaded
// machine does not cut rank 0's checkpoint short (DESIGN.md "Scaling out").
std::vector<std::string> mpirun(int ranks) {
  std::vector<std::string> argv{HMCO_MPIEXEC, "--oversubscribe", "--bind-to", "none", "-n", std::to_string(ranks)};
  if (geteuid() == 0) argv.insert(argv.begin() + 1, "--allow-run-as-root");
  return argv;
}

const std::vector<std::string> kMpiEnv{"OMPI_MCA_odls_base_sigkill_timeout=2",
                                       "OMPI_MCA_rmaps_base_oversubscribe=1"};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The processes mpirun started (its direct children) and the MPI rank of each.
std::vector<std::pair<pid_t, int>> ranks_of(pid_t mpirun_pid) {
  std::vector<std::pair<pid_t, int>> out;
  const fs::path tasks = "/proc/" + std::to_string(mpirun_pid) + "/task";
  std::error_code ignored;
  for (const auto& task : fs::directory_iterator(tasks, ignored)) {
    std::istringstream children(read_text(task.path() / "children"));
    pid_t child = 0;
    while (children >> child) {
      const std::string env = read_text("/proc/" + std::to_string(child) + "/environ");
      const std::string key = std::string("OMPI_COMM_WORLD_RANK=");
      std::size_t at = 0;
      for (std::size_t start = 0; start < env.size(); start = at + 1) {
        at = env.find('\0', start);
        if (at == std::string::npos) at = env.size();
        if (env.compare(start, key.size(), key) == 0) out.emplace_back(child, std::stoi(env.substr(start + key.size(), at - start - key.size())));
      }
    }
  }
  return out;
}

// `hmco run` of the printed resume command's arguments, under mpirun with `ranks` ranks.
std::vector<std::string> resume_under_mpirun(const std::string& printed, int ranks) {
  std::istringstream words(printed);
  std::vector<std::string> argv = mpirun(ranks);
  std::string w;
  while (words >> w) argv.push_back(w);  // the test's paths have no spaces or quotes
  // More lanes than the interrupted run had: quicker, and the result does not depend on them.
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == "--lanes") argv[i + 1] = "32";
  return argv;
}

// ---- identity: P ranks × T threads give the one-process file ----

struct Layout {
  int ranks;
  std::vector<std::string> engine;  // --threads / --lanes of each rank
  std::vector<std::string> env;     // extra environment
};

void PrintTo(const Layout& l, std::ostream* os) {
  *os << l.ranks << " ranks";
  for (const std::string& a : l.engine) *os << " " << a;
  for (const std::string& e : l.env) *os << " " << e;
}

class MpiIdentity : public ::testing::TestWithParam<Layout> {};

TEST_P(MpiIdentity, SameDatasetsAsOneProcess) {
  const Layout& layout = GetParam();
  const fs::path dir = scratch_dir();
  const fs::path out = output_in(dir);
  std::vector<std::string> argv = joined(mpirun(layout.ranks), {hmco::test::hmco_exe(), "run", small_study().toml, "-o", out.string(), "-q"});
  argv = joined(argv, layout.engine);
  const Outcome o = run(argv, dir, "mpirun", joined(kMpiEnv, layout.env));
  ASSERT_TRUE(exited_cleanly(o));
  ASSERT_EQ(o.code, 0) << o.err;
  expect_identical(out, dir);
  EXPECT_EQ(files_in(out.parent_path()), std::vector<std::string>{"out.h5"});  // no journal, building or lock left
}

INSTANTIATE_TEST_SUITE_P(
    Mpi, MpiIdentity,
    ::testing::Values(Layout{1, {"--threads", "2"}, {}}, Layout{2, {"--threads", "1", "--lanes", "8"}, {}},
                      Layout{2, {"--threads", "2", "--lanes", "16"}, {}}, Layout{2, {"--threads", "1"}, {}},
                      Layout{3, {"--threads", "1", "--lanes", "4"}, {}},
                      Layout{3, {"--threads", "2", "--lanes", "8"}, {}},
                      Layout{3, {"--threads", "1", "--lanes", "4"}, {"HMCO_MPI_COORDINATOR_COMPUTES=0"}}),
    [](const ::testing::TestParamInfo<Layout>& info) {
      std::string name = "P" + std::to_string(info.param.ranks);
      for (std::size_t i = 0; i + 1 < info.param.engine.size(); i += 2)
        name += "_" + info.param.engine[i].substr(2) + info.param.engine[i + 1];
      if (!info.param.env.empty()) name += "_writer_only";
      return name;
    });

// A precision study ([study.precision]): rank 0 deals each round's batches once the last round's runs
// are back (studies/cli/precision_rounds.hpp); the file is the one-process file.
TEST(MpiPrecision, SameDatasetsAsOneProcess) {
  const fs::path dir = scratch_dir(), ref = dir / "ref.h5";
  const std::string study = std::string(hmco::test::source_dir()) + "/tests/reliability/data/precision_study.toml";
  ASSERT_EQ(run({hmco::test::hmco_exe(), "run", study, "-o", ref.string(), "-q", "--threads", "2"}, dir, "ref").code, 0);
  for (const Layout& layout : {Layout{2, {"--threads", "1", "--lanes", "4"}, {}}, Layout{3, {"--threads", "1"}, {}},
                               Layout{3, {"--threads", "1", "--lanes", "3"}, {"HMCO_MPI_COORDINATOR_COMPUTES=0"}}}) {
    SCOPED_TRACE(::testing::PrintToString(layout));
    const fs::path out = output_in(dir / ("P" + std::to_string(layout.ranks) + std::to_string(layout.env.size())));
    const Outcome o = run(joined(joined(mpirun(layout.ranks), {hmco::test::hmco_exe(), "run", study, "-o", out.string(), "-q"}),
                                 layout.engine),
                          dir, "mpirun", joined(kMpiEnv, layout.env));
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(compare_results(ref, out), "");
    EXPECT_EQ(h5diff_datasets(ref, out, dir), "");
    EXPECT_EQ(files_in(out.parent_path()), std::vector<std::string>{"out.h5"});
  }
}

// ---- stopping mid-study ----

// The long study at four times its replicates (1200 runs), so that it is still running when mpirun
// passes a signal on (odls_base_sigkill_timeout after it gets one), and its one-process result.
const std::vector<std::string> kLonger{"--set", "study.replicates=600"};

fs::path longer_reference() {
  const fs::path root = shared_dir();
  return shared_file(root / ("reference-mpi-longer-" + build_stamp() + ".h5"), [&](const fs::path& tmp) {
    const fs::path work = root / ("reference-mpi-work-" + std::to_string(getpid()));
    fs::create_directories(work);
    const Outcome o = run(joined({hmco::test::hmco_exe(), "run", long_study().toml, "-o", (work / "ref.h5").string(), "-q",
                                  "--threads", "2"}, kLonger), work, "reference");
    ASSERT_EQ(o.code, 0) << o.err;
    fs::rename(work / "ref.h5", tmp);
    fs::remove_all(work);
  });
}

// The longer study under `ranks` ranks, one lane and one thread each (runs finish one after another), acted on once
// its journal holds `min_runs` runs. nullopt if it ended first (a machine too fast to catch it).
struct Caught {
  Outcome outcome;
  std::int64_t seen = 0;
};
std::optional<Caught> act_mid_study(const fs::path& dir, const fs::path& out, int ranks,
                                    const std::function<void(Child&)>& act, std::int64_t min_runs = 20) {
  const std::vector<std::string> argv =
      joined(joined(mpirun(ranks), {hmco::test::hmco_exe(), "run", long_study().toml, "-o", out.string(), "--threads", "1", "--lanes",
                                    "1", "-q", "--checkpoint-runs", "10", "--checkpoint-seconds", "0.2"}),
             kLonger);
  Child child(argv, dir, "interrupted", kMpiEnv);
  if (!wait_for_journal_runs(journal_of(out), min_runs, child)) {
    const Outcome o = child.wait();
    if (o.code == 0) return std::nullopt;
    return Caught{o, -1};
  }
  Caught c;
  c.seen = journal_runs(journal_of(out));
  act(child);
  c.outcome = child.wait();
  if (c.outcome.code == 0) return std::nullopt;
  return c;
}

// The interrupted study left a journal with at least the runs seen, rank 0 said so and printed the
// resume command; resuming it with `resume_ranks` ranks gives the uninterrupted file.
void expect_kept_and_resumable(const Caught& c, const fs::path& dir, const fs::path& out, int resume_ranks) {
  ASSERT_GE(c.seen, 20) << c.outcome.err;
  EXPECT_NE(c.outcome.err.find("interrupted after"), std::string::npos) << c.outcome.err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(journal_of(out))) << c.outcome.err;
  EXPECT_GE(journal_runs(journal_of(out)), c.seen);
  const std::string printed = printed_resume_command(c.outcome.err);
  ASSERT_NE(printed.find("--resume"), std::string::npos) << c.outcome.err;
  const Outcome resumed = run(resume_under_mpirun(printed, resume_ranks), dir, "resumed", kMpiEnv);
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("already done"), std::string::npos) << resumed.err;
  const fs::path ref = longer_reference();
  EXPECT_EQ(compare_results(ref, out), "");
  EXPECT_EQ(h5diff_datasets(ref, out, dir), "");
  EXPECT_EQ(files_in(out.parent_path()), std::vector<std::string>{"out.h5"});
}

// SIGTERM to mpirun (Ctrl-C, or a scheduler signalling the launcher): mpirun passes SIGTERM to every
// rank; rank 0 checkpoints and exits 130 with the resume command. (mpirun's own exit code is Open
// MPI's: 1 for a job it was told to stop.) Resumed with 2 ranks instead of 3.
TEST(MpiInterrupt, SigtermToMpirunKeepsRunsAndResumesWithOtherRankCount) {
  const fs::path dir = scratch_dir();
  const fs::path out = output_in(dir);
  const std::optional<Caught> c = act_mid_study(dir, out, 3, [](Child& mpi) { mpi.signal(SIGTERM); });
  if (!c) GTEST_SKIP() << "the study ended before it could be signalled";
  ASSERT_TRUE(exited_cleanly(c->outcome));
  EXPECT_NE(c->outcome.code, 0);
  expect_kept_and_resumable(*c, dir, out, 2);
}

// SIGTERM to every rank (what Slurm does at the time limit or scancel: it signals every task): all
// ranks stop in order and mpirun exits 130. Resumed with 3 ranks instead of 2.
TEST(MpiInterrupt, SigtermToEveryRankExits130AndResumesWithOtherRankCount) {
  const fs::path dir = scratch_dir();
  const fs::path out = output_in(dir);
  const std::optional<Caught> c = act_mid_study(dir, out, 2, [](Child& mpi) {
    for (const auto& [pid, rank] : ranks_of(mpi.pid())) kill(pid, SIGTERM);
  });
  if (!c) GTEST_SKIP() << "the study ended before it could be signalled";
  ASSERT_TRUE(exited_cleanly(c->outcome));
  EXPECT_EQ(c->outcome.code, 130) << c->outcome.err;
  expect_kept_and_resumable(*c, dir, out, 3);
}

// A worker rank killed (SIGKILL) mid-study: mpirun reports it and stops the others; rank 0 keeps
// every finished run in the journal; resuming with 2 ranks completes the uninterrupted file.
TEST(MpiRankKilled, FinishedRunsKeptAndResumeCompletes) {
  const fs::path dir = scratch_dir();
  const fs::path out = output_in(dir);
  bool killed = false;
  const std::optional<Caught> c = act_mid_study(dir, out, 3, [&](Child& mpi) {
    for (const auto& [pid, rank] : ranks_of(mpi.pid()))
      if (rank == 1) killed = kill(pid, SIGKILL) == 0;
  });
  if (!c) GTEST_SKIP() << "the study ended before a rank could be killed";
  ASSERT_TRUE(killed);
  EXPECT_NE(c->outcome.code, 0);
  EXPECT_NE(c->outcome.err.find("rank 1"), std::string::npos) << c->outcome.err;  // mpirun names the dead rank
  expect_kept_and_resumable(*c, dir, out, 2);
}

// ---- scenario plugins (studies/cli/plugins.hpp) ----

// Every rank loads the plugin from its own command line (or from HMCO_PLUGINS, which mpirun passes
// on with -x) and the file is the one-process file; ranks that lack it refuse the study (exit 2).
TEST(MpiPlugin, EveryRankLoadsItAndTheFileIsTheOneProcessFile) {
  const fs::path dir = scratch_dir();
  const std::string plugin = (fs::path(hmco::test::binary_dir()) / "plugins" / "libhmco_reach.so").string();
  const std::string study = std::string(hmco::test::source_dir()) + "/examples/scenarios/reach/reach.toml";
  const std::vector<std::string> small{"--set", "study.replicates=4", "--set", "learning.max_updates=6",
                                       "--set", "learning.n_max=60", "-q", "--threads", "1"};
  const fs::path ref = dir / "ref.h5";
  ASSERT_EQ(run(joined({hmco::test::hmco_exe(), "--plugin", plugin, "run", study, "-o", ref.string()}, small), dir, "ref").code, 0);
  for (int ranks : {2, 3}) {
    const fs::path out = dir / ("p" + std::to_string(ranks) + ".h5");
    const Outcome o = run(joined(joined(mpirun(ranks), {hmco::test::hmco_exe(), "--plugin", plugin, "run", study, "-o",
                                                        out.string()}), small),
                          dir, "mpirun", kMpiEnv);
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(compare_results(ref, out), "") << ranks << " ranks";
  }
  const fs::path env_out = dir / "env.h5";
  const Outcome env = run(joined(joined(mpirun(2), {"-x", "HMCO_PLUGINS", hmco::test::hmco_exe(), "run", study, "-o",
                                                    env_out.string()}), small),
                          dir, "env", joined(kMpiEnv, {"HMCO_PLUGINS=" + plugin}));
  ASSERT_EQ(env.code, 0) << env.err;
  EXPECT_EQ(compare_results(ref, env_out), "");
  const Outcome none = run(joined(joined(mpirun(2), {hmco::test::hmco_exe(), "run", study, "-o", (dir / "none.h5").string()}),
                                  small),
                           dir, "none", kMpiEnv);
  EXPECT_EQ(none.code, 2) << none.err;
  EXPECT_NE(none.err.find("--plugin PATH or HMCO_PLUGINS"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace hmco::reliability
