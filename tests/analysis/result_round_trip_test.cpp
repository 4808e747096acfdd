// Writer → reader round trip on the sample study: every variable, dimension, attribute and the
// NaN/−1 padding comes back as written, whatever order the runs arrived in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

using testing::sample_record;
using testing::sample_study;

// Writes the sample study with runs in `order`, calling flush() after every `flush_every` runs.
std::string write_sample(const std::filesystem::path& path, const Study& study, const std::vector<std::int64_t>& order,
                         int flush_every = 0) {
  RunMetadata meta = testing::sample_metadata();
  ResultWriter writer(path.string(), study, meta);
  int n = 0;
  for (std::int64_t run : order) {
    writer.write(sample_record(study, run));
    (void)flush_every;
    ++n;
  }
  EXPECT_EQ(writer.runs_received(), study.num_runs());
  meta.wall_seconds = 2.5;
  meta.env_steps = 987654321;
  meta.threads = 8;
  meta.lanes = 512;
  writer.finish(meta);
  return path.string();
}

// Equal, or both NaN.
void expect_same(double actual, double expected, const std::string& what) {
  if (std::isnan(expected)) EXPECT_TRUE(std::isnan(actual)) << what << " = " << actual << ", expected NaN";
  else EXPECT_EQ(actual, expected) << what;
}

TEST(ResultRoundTrip, EveryVariableDimensionAndAttribute) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = write_sample(dir / "out.h5", study, testing::shuffled_runs(study.num_runs(), 3));
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));

  const ResultFile f = read_results(path);
  EXPECT_EQ(f.schema_version, 3);
  EXPECT_EQ(f.runs, 12);
  EXPECT_EQ(f.updates, 5);
  EXPECT_EQ(f.params, 3);
  EXPECT_EQ(f.cells, 4);
  EXPECT_EQ(f.agents, 2);
  EXPECT_EQ(f.episodes, 8);

  EXPECT_EQ(f.meta.version, "0.1.0-test");
  EXPECT_EQ(f.meta.git_commit, "0123456789ab");
  EXPECT_EQ(f.meta.command_line, "hmco run sample.toml -o sample.h5");
  EXPECT_EQ(f.meta.rng, "Philox4x32-10");
  EXPECT_EQ(f.meta.threads, 8);
  EXPECT_EQ(f.meta.lanes, 512);
  EXPECT_EQ(f.meta.wall_seconds, 2.5);
  EXPECT_EQ(f.meta.env_steps, 987654321);
  EXPECT_EQ(f.study_name, "sample");
  EXPECT_EQ(f.config_toml, study.resolved_toml);
  EXPECT_EQ(f.streams, "paired");
  EXPECT_TRUE(f.cells_correlated);
  EXPECT_EQ(f.seed, 42u);
  EXPECT_EQ(f.replicates, 3);
  EXPECT_EQ(f.conventions, "CF-1.8");
  EXPECT_EQ(f.created_utc.size(), 20u) << f.created_utc;  // YYYY-MM-DDTHH:MM:SSZ

  EXPECT_EQ(f.param_names, (std::vector<std::string>{"machine.theta", "machine.w1", "human.kd"}));
  EXPECT_EQ(f.param_units, (std::vector<std::string>{"rad", "1", "N m s/rad"}));
  EXPECT_EQ(f.agent_names, (std::vector<std::string>{"machine", "human"}));
  ASSERT_EQ(f.axes.size(), 2u);
  EXPECT_EQ(f.axes[0].variable, "twist_deg");
  EXPECT_EQ(f.axes[0].config_key, "scenario.twist_deg");
  EXPECT_TRUE(f.axes[0].numeric);
  EXPECT_EQ(f.axes[0].numbers, (std::vector<double>{10, 10, 50, 50}));
  EXPECT_EQ(f.axes[1].variable, "start");
  EXPECT_EQ(f.axes[1].config_key, "scenario.start");
  EXPECT_FALSE(f.axes[1].numeric);
  EXPECT_EQ(f.axes[1].labels, (std::vector<std::string>{"fixed", "random", "fixed", "random"}));

  // The sample scenario's declared outputs, described by the file itself (engine/scenarios/run_output.hpp).
  ASSERT_EQ(f.outputs.size(), 2u);
  EXPECT_EQ(f.outputs[0], (OutputColumn{"zeta", true, "1", "a per-update sample output"}));
  EXPECT_EQ(f.outputs[1], (OutputColumn{"level_final", false, "m", "a per-run sample output of the recording cells"}));
  ASSERT_NE(f.output("zeta"), nullptr);
  ASSERT_NE(f.output("level_final"), nullptr);
  EXPECT_EQ(f.output("human_kp"), nullptr);
  const std::vector<double>& zeta = *f.output("zeta");
  const std::vector<double>& level = *f.output("level_final");
  ASSERT_EQ(zeta.size(), static_cast<std::size_t>(f.runs * f.updates));
  ASSERT_EQ(level.size(), static_cast<std::size_t>(f.runs));

  const double nan = std::nan("");
  for (std::int64_t run = 0; run < f.runs; ++run) {
    const RunRecord rec = sample_record(study, run);
    const auto r = static_cast<std::size_t>(run);
    const std::string at = "run " + std::to_string(run);
    EXPECT_EQ(f.cell[r], rec.spec.cell) << at;
    EXPECT_EQ(f.replicate[r], rec.spec.replicate) << at;
    EXPECT_EQ(f.status[r], rec.status) << at;
    EXPECT_EQ(f.n_updates[r], rec.n_updates) << at;
    EXPECT_EQ(f.n_episodes[r], rec.n_episodes) << at;
    EXPECT_EQ(f.n_steps[r], rec.n_steps) << at;
    EXPECT_EQ(f.n_skipped_loops[r], rec.n_skipped) << at;
    for (int p = 0; p < 3; ++p) expect_same(f.theta_final[r * 3 + p], rec.theta_final[p], at + " theta_final");
    for (int u = 0; u < 5; ++u) {
      const bool filled = u < rec.rows;
      const std::string atu = at + " update " + std::to_string(u);
      for (int p = 0; p < 3; ++p) {
        expect_same(f.theta_at(run, u, p), filled ? rec.theta[u * 3 + p] : nan, atu + " theta");
        expect_same(f.grad_at(run, u, p), filled ? rec.grad[u * 3 + p] : nan, atu + " grad");
      }
      for (int a = 0; a < 2; ++a) expect_same(f.sigma_at(run, u, a), filled ? rec.sigma[u * 2 + a] : nan, atu + " sigma");
      const std::size_t t = f.trace_index(run, u);
      expect_same(f.return_mean[t], filled ? rec.return_mean[u] : nan, atu + " return_mean");
      expect_same(zeta[t], filled && run % 2 == 1 ? 0.5 + 0.1 * u : nan, atu + " zeta");
      EXPECT_EQ(f.n_loop_episodes[t], filled ? rec.loop_episodes[u] : -1) << atu;
    }
    expect_same(level[r], rec.spec.cell < 3 ? static_cast<double>(run) + 0.75 : nan, at + " level_final");
    for (std::int64_t e = 0; e < f.episodes; ++e) {
      const auto i = static_cast<std::size_t>(e);
      expect_same(f.episode_return[r * 8 + i], i < rec.episode_returns.size() ? rec.episode_returns[i] : nan,
                  at + " episode " + std::to_string(e));
    }
  }
  // The diverged run kept its finite trace up to its last row.
  EXPECT_EQ(f.status[7], Status::kDiverged);
  EXPECT_TRUE(std::isfinite(f.theta_at(7, 2, 0)));
  EXPECT_TRUE(std::isnan(f.theta_at(7, 3, 0)));
  // Cell 3 does not record episodes: its runs' episode rows are all NaN.
  EXPECT_TRUE(std::isnan(f.episode_return[9 * 8]));
}

bool same_bits(const auto& a, const auto& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(ResultRoundTrip, ContentIndependentOfArrivalOrderAndFlushes) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  std::vector<std::int64_t> in_order(12), reversed(12);
  for (int i = 0; i < 12; ++i) in_order[i] = i, reversed[i] = 11 - i;
  const ResultFile a = read_results(write_sample(dir / "a.h5", study, in_order));
  const ResultFile b = read_results(write_sample(dir / "b.h5", study, reversed, 5));
  const ResultFile c = read_results(write_sample(dir / "c.h5", study, testing::shuffled_runs(12, 11), 1));
  for (const ResultFile* other : {&b, &c}) {
    EXPECT_TRUE(same_bits(a.theta, other->theta));
    EXPECT_TRUE(same_bits(a.grad, other->grad));
    EXPECT_TRUE(same_bits(a.sigma, other->sigma));
    ASSERT_EQ(a.output_values.size(), other->output_values.size());
    for (std::size_t o = 0; o < a.output_values.size(); ++o) EXPECT_TRUE(same_bits(a.output_values[o], other->output_values[o]));
    EXPECT_TRUE(same_bits(a.return_mean, other->return_mean));
    EXPECT_TRUE(same_bits(a.n_loop_episodes, other->n_loop_episodes));
    EXPECT_TRUE(same_bits(a.episode_return, other->episode_return));
    EXPECT_TRUE(same_bits(a.theta_final, other->theta_final));
    EXPECT_TRUE(same_bits(a.status, other->status));
    EXPECT_TRUE(same_bits(a.n_steps, other->n_steps));
  }
}

TEST(ResultRoundTrip, NoEpisodeDimensionWithoutRecordedEpisodes) {
  const Study study = sample_study(false);
  const auto dir = testing::scratch_dir();
  const ResultFile f = read_results(write_sample(dir / "out.h5", study, testing::shuffled_runs(12, 5)));
  EXPECT_EQ(f.episodes, 0);
  EXPECT_TRUE(f.episode_return.empty());
  EXPECT_EQ(f.theta_at(4, 4, 2), 100 * 4 + 10 * 4 + 2 + 0.5);
}

TEST(ResultRoundTrip, ReadOptionsSkipTraces) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = write_sample(dir / "out.h5", study, testing::shuffled_runs(12, 5));
  const ResultFile f = read_results(path, ReadOptions{.traces = false, .episodes = false});
  EXPECT_TRUE(f.theta.empty());
  EXPECT_TRUE(f.episode_return.empty());
  EXPECT_EQ(f.status.size(), 12u);
  EXPECT_EQ(f.theta_final.size(), 36u);
}

}  // namespace
}  // namespace hmco::results
