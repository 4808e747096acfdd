#include "tests/analysis/sample_results.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include "engine/scenarios/registry.hpp"

namespace hmco::results::testing {

// The sample's scenario: nothing to simulate, only the declared outputs of both shapes, one of them
// present in some cells only (engine/scenarios/run_output.hpp).
static ScenarioRegistration sample_registration() {
  ScenarioRegistration r;
  r.name = "sample_outputs";
  r.reference = "tests/analysis/sample_results.hpp";
  r.outputs = {
      {.name = "zeta", .shape = OutputShape::kUpdate, .source = OutputSource::kStepMean, .slot = 0, .units = "1",
       .long_name = "a per-update sample output", .present = nullptr, .schema2_name = {}},
      {.name = "level_final", .shape = OutputShape::kRun, .source = OutputSource::kState, .slot = 0, .units = "m",
       .long_name = "a per-run sample output of the recording cells",
       .present = [](const CellOptions& c) { return c.record_episodes; }, .schema2_name = {}},
  };
  return r;
}
static const ScenarioKind kSampleKind = register_scenario(&sample_registration);

static AgentOptions agent(const char* name, std::vector<std::string> params, std::vector<std::string> units) {
  AgentOptions a;
  a.name = name;
  a.init.assign(params.size(), 0.0);
  a.param_names = std::move(params);
  a.param_units = std::move(units);
  return a;
}

hmco::Study sample_study(bool record_episodes) {
  Study s;
  s.name = "sample";
  s.seed = 42;
  s.streams = Streams::kPaired;
  s.replicates = 3;
  SweepAxis twist;
  twist.key = "scenario.twist_deg";
  twist.variable = "twist_deg";
  twist.numbers = {10.0, 50.0};
  twist.labels = {"10", "50"};
  SweepAxis start;
  start.key = "scenario.start";
  start.variable = "start";
  start.numeric = false;
  start.labels = {"fixed", "random"};
  s.axes = {twist, start};
  s.cell_index = {{0, 0}, {0, 1}, {1, 0}, {1, 1}};
  for (int c = 0; c < 4; ++c) {
    CellOptions cell;
    cell.scenario = kSampleKind;
    cell.learning.max_updates = 4;
    cell.learning.sync = true;
    cell.learning.n_max = 2;
    cell.agents = {agent("machine", {"theta", "w1"}, {"rad", "1"}), agent("human", {"kd"}, {"N m s/rad"})};
    cell.record_episodes = record_episodes && c < 3;
    s.cells.push_back(cell);
  }
  s.resolved_toml = "[study]\nname = \"sample\"\nseed = 42\n";
  return s;
}

hmco::RunRecord sample_record(const hmco::Study& study, std::int64_t run) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int params = study.num_params(), agents = study.num_agents();
  const double r = static_cast<double>(run);
  RunRecord rec;
  rec.spec = study.run_spec(run);
  rec.rows = 1 + static_cast<int>(run % 5);
  constexpr Status kCycle[] = {Status::kConverged, Status::kMaxUpdates, Status::kBudget};
  rec.status = run == 7 ? Status::kDiverged : kCycle[run % 3];
  rec.n_updates = rec.rows - 1;
  rec.n_episodes = 2 * rec.n_updates;
  rec.n_steps = 50 * rec.n_episodes;
  rec.n_skipped = static_cast<std::int32_t>(run % 2);
  for (int u = 0; u < rec.rows; ++u) {
    for (int p = 0; p < params; ++p) {
      rec.theta.push_back(100 * r + 10 * u + p + 0.5);
      rec.grad.push_back(u == 0 ? nan : -(100 * r + 10 * u + p) - 0.25);
    }
    rec.return_mean.push_back(u == 0 ? nan : r + 0.25 * u);
    rec.loop_episodes.push_back(u == 0 ? 0 : 2);
    for (int a = 0; a < agents; ++a) rec.sigma.push_back(0.1 * (a + 1) + 0.01 * u + 1e-4 * r);
  }
  // The outputs in the study's order (zeta, then level_final where a cell records episodes).
  rec.outputs.resize(study_run_outputs(study).size());
  if (const int z = output_index(study, "zeta"); z >= 0 && run % 2 == 1)
    for (int u = 0; u < rec.rows; ++u) rec.outputs[static_cast<std::size_t>(z)].push_back(0.5 + 0.1 * u);
  if (const int l = output_index(study, "level_final");
      l >= 0 && study.cells[static_cast<std::size_t>(rec.spec.cell)].record_episodes)
    rec.outputs[static_cast<std::size_t>(l)] = {r + 0.75};
  if (study.cells[static_cast<std::size_t>(rec.spec.cell)].record_episodes)
    for (std::int64_t i = 0; i < rec.n_episodes; ++i) rec.episode_returns.push_back(r + 0.5 * static_cast<double>(i) + 0.125);
  rec.theta_final.assign(rec.theta.end() - params, rec.theta.end());
  return rec;
}

RunMetadata sample_metadata() {
  RunMetadata m;
  m.version = "0.1.0-test";
  m.git_commit = "0123456789ab";
  m.command_line = "hmco run sample.toml -o sample.h5";
  m.threads = 2;
  m.lanes = 16;
  return m;
}

std::vector<std::int64_t> shuffled_runs(std::int64_t runs, std::uint64_t seed) {
  std::vector<std::int64_t> order(static_cast<std::size_t>(runs));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

}  // namespace hmco::results::testing
