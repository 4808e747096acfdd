// config::study_shape (studies/config/study_shape.hpp): the study a resolved config describes
// without its scenario's code, with the file's parameter layout — what `hmco summarize` and
// `hmco merge` check a plugin's file against when the plugin is not loaded. On studies whose real
// study is known (built-ins, the reach example linked in), the shape is the study as far as a file
// shows it: every file written from the real study matches it, and the file written from the shape
// holds the same data; a config that lacks a key, or a layout its agents do not follow, is refused
// naming the key; a file whose config was replaced does not match.
#include <gtest/gtest.h>

#include <mutex>

#include "analysis/results/result_records.hpp"
#include "analysis/results/result_writer.hpp"
#include "analysis/results/study_match.hpp"
#include "engine/runner.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/study_shape.hpp"
#include "tests/plugins/reach_linked.hpp"
#include "tests/reliability/study_fixtures.hpp"

namespace hmco::reliability {
namespace {

results::RunMetadata meta() {
  results::RunMetadata m;
  m.version = m.git_commit = "test";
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

// The shape with the file's scenario outputs, as stored_study (studies/cli/stored_study.cpp) gives it.
hmco::Study shape_of(const hmco::Study& study) {
  hmco::Study shape = config::study_shape(study.resolved_toml, study.param_names(), study.param_units(), "shape");
  shape.unregistered_outputs = study_output_columns(study);
  return shape;
}

// The real study's file matches the shape, the shape has the real study's run specs, and the
// file written again from the shape (its records copied, as hmco merge does) holds the same data.
void expect_shape_holds(const hmco::Study& study) {
  const fs::path dir = scratch_dir(), first = dir / "first.h5", again = dir / "again.h5";
  write(study, first);
  const hmco::Study shape = shape_of(study);
  results::ReadOptions read;
  read.traces = read.episodes = false;
  const results::ResultFile f = results::read_results(first.string(), read);
  EXPECT_EQ(results::study_mismatch(f, study), "") << "the real study";
  EXPECT_EQ(results::study_mismatch(f, shape), "") << "its shape";
  ASSERT_EQ(shape.num_runs(), study.num_runs());
  for (std::int64_t r = 0; r < study.num_runs(); ++r) {
    const RunSpec x = shape.run_spec(r), y = study.run_spec(r);
    EXPECT_EQ(std::tie(x.run, x.cell, x.replicate, x.stream_id), std::tie(y.run, y.cell, y.replicate, y.stream_id));
  }
  {
    results::ResultWriter writer(again.string(), shape, meta());
    results::for_each_record(first.string(), shape, [&](RunRecord&& rec) { writer.write(std::move(rec)); });
    writer.finish(meta());
  }
  EXPECT_EQ(compare_results(first, again), "");
  EXPECT_EQ(h5diff_datasets(first, again, dir), "");
}

TEST(StudyShape, ASeesawDuoWithANumericAndALabelAxisAndEpisodes) {
  expect_shape_holds(config::load_study_text(R"(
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
"learning.max_updates" = [3, 5]
)", {}, "duo.toml"));
}

TEST(StudyShape, AJoystickStudyWithPairedStreamsAndEpisodeBudgets) {
  expect_shape_holds(config::load_study_text(R"(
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
update_on_nmax = false
[record]
episodes = true
[sweep]
"scenario.twist_deg" = [10, 40, 70]
"learning.max_episodes" = [30, 80]
)", {}, "paired.toml"));
}

TEST(StudyShape, ThePluginExampleAsAStudyOfAnUnknownScenario) {
  expect_shape_holds(testing::reach_study({"study.replicates=3", "learning.max_updates=4", "learning.n_min=5",
                                           "learning.n_max=20"}));
}

std::string shape_error(const std::string& config, const std::vector<std::string>& names,
                        const std::vector<std::string>& units) {
  try {
    config::study_shape(config, names, units, "crafted");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyShape, ARefusedConfigOrLayoutNamesWhat) {
  const hmco::Study study = testing::reach_study();
  const std::vector<std::string> names = study.param_names(), units = study.param_units();
  ASSERT_EQ(shape_error(study.resolved_toml, names, units), "");
  std::string lacking = study.resolved_toml;
  lacking.erase(lacking.find("n_max = "), lacking.find('\n', lacking.find("n_max = ")) - lacking.find("n_max = "));
  EXPECT_NE(shape_error(lacking, names, units).find("learning.n_max is missing (a resolved config states every key)"),
            std::string::npos)
      << shape_error(lacking, names, units);
  std::string typed = study.resolved_toml;
  typed.replace(typed.find("replicates = 16"), 15, "replicates = \"16\"");
  EXPECT_NE(shape_error(typed, names, units).find("study.replicates = \"16\" is not an integer"), std::string::npos);
  EXPECT_NE(shape_error(study.resolved_toml, {"other.stiffness", "other.damping"}, units)
                .find("not <agent>.<parameter> of the agents in [[agents]] order: none for agent \"machine\""),
            std::string::npos);
  EXPECT_NE(shape_error(study.resolved_toml, {"machine.stiffness", "stray.x"}, units).find("\"stray.x\" belongs to none"),
            std::string::npos);
  EXPECT_NE(shape_error("[study\n", names, units).find("TOML syntax error"), std::string::npos);
}

// A file whose stored config was replaced by another study's does not match the other's shape.
TEST(StudyShape, AFileDoesNotMatchTheShapeOfAnotherConfig) {
  const fs::path dir = scratch_dir(), path = dir / "reach.h5";
  const hmco::Study study = testing::reach_study({"study.replicates=2", "learning.max_updates=3", "learning.n_min=5",
                                                  "learning.n_max=10"});
  write(study, path);
  results::ReadOptions read;
  read.traces = read.episodes = false;
  const results::ResultFile f = results::read_results(path.string(), read);
  for (const auto& [override, what] : std::vector<std::pair<std::string, std::string>>{
           {"study.replicates=3", "dimension 'run'"},
           {"learning.max_updates=4", "dimension 'update'"},
           {"study.seed=8", "root attribute 'seed'"},
           {"sweep.\"scenario.human_delay\"=[0.05, 0.1, 0.2]", "sweep axis 'human_delay'"}}) {
    const hmco::Study other = testing::reach_study({"study.replicates=2", "learning.max_updates=3", "learning.n_min=5",
                                                    "learning.n_max=10", override});
    const std::string m = results::study_mismatch(f, shape_of(other));
    EXPECT_NE(m.find(what), std::string::npos) << override << ": " << m;
  }
}

}  // namespace
}  // namespace hmco::reliability
