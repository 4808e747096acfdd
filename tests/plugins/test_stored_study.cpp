// results::stored_study (analysis/results/stored_study.hpp): the study a result file describes,
// rebuilt from the file alone — what `hmco merge` uses for a scenario it does not have. Checked on
// files of built-in studies, whose real study is known: the same shape, names, axes, streams and
// run specs, and the file written again from it holds the same data; a file it cannot describe
// (an adapting human's variables) is refused naming the path.
#include <gtest/gtest.h>

#include "analysis/results/record_check.hpp"
#include "analysis/results/result_records.hpp"
#include "analysis/results/result_writer.hpp"
#include "analysis/results/stored_study.hpp"
#include "engine/runner.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/reliability/study_fixtures.hpp"

namespace hmco::reliability {
namespace {

results::RunMetadata meta() {
  results::RunMetadata m;
  m.version = "test";
  m.git_commit = "test";
  return m;
}

void write(const hmco::Study& study, const fs::path& path) {
  results::ResultWriter writer(path.string(), study, meta());
  std::vector<std::int64_t> runs(static_cast<std::size_t>(study.num_runs()));
  for (std::int64_t r = 0; r < study.num_runs(); ++r) runs[static_cast<std::size_t>(r)] = r;
  std::mutex mutex;
  EngineSummary summary;
  run_study(study, runs, EngineOptions{2, 8}, [&](RunRecord&& rec) {
    const std::lock_guard<std::mutex> lock(mutex);
    writer.write(std::move(rec));
  }, nullptr, &summary);
  writer.finish(meta());
}

// Writes `study`'s file, rebuilds the study from it, writes the file again from that study and the
// first file's records, and compares.
void expect_rebuilt(const hmco::Study& study) {
  const fs::path dir = scratch_dir(), first = dir / "first.h5", again = dir / "again.h5";
  write(study, first);
  results::ReadOptions read;
  read.traces = read.episodes = false;
  const hmco::Study s = results::stored_study(results::read_results(first.string(), read));
  const results::RecordShape a = results::record_shape(study), b = results::record_shape(s);
  EXPECT_EQ(std::tie(a.runs, a.replicates, a.updates, a.params, a.agents, a.episodes),
            std::tie(b.runs, b.replicates, b.updates, b.params, b.agents, b.episodes));
  EXPECT_EQ(s.param_names(), study.param_names());
  EXPECT_EQ(s.param_units(), study.param_units());
  EXPECT_EQ(s.agent_names(), study.agent_names());
  EXPECT_EQ(std::tie(s.name, s.seed, s.streams, s.replicates, s.resolved_toml),
            std::tie(study.name, study.seed, study.streams, study.replicates, study.resolved_toml));
  ASSERT_EQ(s.axes.size(), study.axes.size());
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    EXPECT_EQ(std::tie(s.axes[i].key, s.axes[i].variable, s.axes[i].numeric),
              std::tie(study.axes[i].key, study.axes[i].variable, study.axes[i].numeric));
    for (std::size_t c = 0; c < study.cells.size(); ++c) {
      const int want = study.cell_index[c][i], got = s.cell_index[c][i];
      if (study.axes[i].numeric) EXPECT_EQ(s.axes[i].numbers[got], study.axes[i].numbers[want]);
      else EXPECT_EQ(s.axes[i].labels[got], study.axes[i].labels[want]);
    }
  }
  for (std::int64_t r = 0; r < study.num_runs(); ++r) {
    const RunSpec x = s.run_spec(r), y = study.run_spec(r);
    EXPECT_EQ(std::tie(x.run, x.cell, x.replicate, x.stream_id), std::tie(y.run, y.cell, y.replicate, y.stream_id));
  }
  {
    results::ResultWriter writer(again.string(), s, meta());
    results::for_each_record(first.string(), s, [&](RunRecord&& rec) { writer.write(std::move(rec)); });
    writer.finish(meta());
  }
  EXPECT_EQ(compare_results(first, again), "");
  EXPECT_EQ(h5diff_datasets(first, again, dir), "");
}

TEST(StoredStudy, ASeesawDuoWithANumericAndALabelAxisAndEpisodes) {
  expect_rebuilt(config::load_study_text(R"(
[study]
name = "duo"
replicates = 3
[scenario]
kind = "seesaw"
[[agents]]
name = "m1"
learns = ["kp"]
exploration = "gain"
[[agents]]
name = "m2"
learns = ["kd"]
[learning]
n_min = 5
n_max = 10
max_updates = 4
[record]
episodes = true
[sweep]
"scenario.human_kp" = [5.0, 10.0]
"agents.m2.exploration" = ["action", "gain"]
)", {}, "duo.toml"));
}

TEST(StoredStudy, AJoystickStudyWithPairedStreams) {
  expect_rebuilt(config::load_study_text(R"(
[study]
name = "paired"
replicates = 4
streams = "paired"
[scenario]
kind = "joystick"
[[agents]]
name = "machine"
[learning]
n_min = 5
n_max = 10
max_updates = 5
[sweep]
"scenario.twist_deg" = [10, 40, 70]
)", {}, "paired.toml"));
}

TEST(StoredStudy, AFileWithAnAdaptingHumanIsRefusedNamingIt) {
  const fs::path dir = scratch_dir(), path = dir / "human.h5";
  write(config::load_study_text("[study]\nreplicates = 2\n[scenario]\nkind = \"seesaw\"\n[[agents]]\nname = \"machine\"\n"
                                "[learning]\nn_min = 5\nn_max = 10\nmax_updates = 3\n[human]\nadapt = \"error_effort\"\n",
                                {}, "human.toml"),
        path);
  results::ReadOptions read;
  read.traces = read.episodes = false;
  try {
    results::stored_study(results::read_results(path.string(), read));
    ADD_FAILURE() << "not refused";
  } catch (const results::FormatError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": it holds an adapting human's variables, which only a built-in "
                                                     "scenario writes");
  }
}

}  // namespace
}  // namespace hmco::reliability
