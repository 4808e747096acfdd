// `hmco summarize` (analysis/summary): small result files written with the ResultWriter from
// hand-chosen θ traces, and every reported number checked against values worked out by hand in
// the comments (NumPy's linear quantiles, Student-t CI, Wilson interval, wrapped error, winding
// numbers, settle updates/episodes of engine/MODEL.md §5a). Broken files must give exit code 2 and a message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "analysis/summary/statistics.hpp"
#include "analysis/summary/summarize.hpp"
#include "analysis/results/file_checksum.hpp"
#include "tests/analysis/crafted_files.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::summary {
namespace {

using ::testing::HasSubstr;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Student-t 0.975 quantiles (tables; scipy.stats.t.ppf(0.975, dof)).
constexpr double kT975Dof2 = 4.302652729911275;
constexpr double kT975Dof3 = 3.182446305284263;

// One run as the test states it: status and its θ trace (rows × params, display units) with the
// episodes of each loop (row 0 = 0).
struct HandRun {
  Status status;
  std::vector<std::vector<double>> rows;
  std::vector<std::int32_t> loops;
};

AgentOptions agent(const std::string& name, std::vector<std::string> params, std::vector<std::string> units) {
  AgentOptions a;
  a.name = name;
  a.init.assign(params.size(), 0.0);
  a.param_names = std::move(params);
  a.param_units = std::move(units);
  return a;
}

// A study with `cells` identical cells (4 updates at most) of the given agents and config text.
Study hand_study(ScenarioKind kind, std::vector<AgentOptions> agents, int cells, int replicates,
                 std::vector<SweepAxis> axes, const std::string& toml) {
  Study s;
  s.name = "hand";
  s.streams = Streams::kPaired;
  s.replicates = replicates;
  s.axes = std::move(axes);
  for (int c = 0; c < cells; ++c) {
    s.cell_index.push_back(s.axes.empty() ? std::vector<int>{} : std::vector<int>{c});
    CellOptions cell;
    cell.scenario = kind;
    cell.learning.max_updates = 4;
    cell.agents = agents;
    s.cells.push_back(cell);
  }
  s.resolved_toml = toml;
  return s;
}

RunRecord hand_record(const Study& study, std::int64_t run, const HandRun& h, double scale) {
  RunRecord rec;
  rec.spec = study.run_spec(run);
  rec.status = h.status;
  rec.rows = static_cast<int>(h.rows.size());
  rec.n_updates = rec.rows - 1;
  for (const auto& row : h.rows)
    for (double v : row) rec.theta.push_back(v * scale);
  rec.loop_episodes = h.loops;
  for (std::int32_t e : h.loops) rec.n_episodes += e;
  rec.n_steps = 50 * rec.n_episodes;
  rec.theta_final.assign(rec.theta.end() - static_cast<std::ptrdiff_t>(h.rows.back().size()), rec.theta.end());
  rec.outputs.resize(study_run_outputs(study).size());  // the scenario's outputs, none recorded (NaN)
  return rec;
}

// Writes the runs given (index → run); with `finish` false the file stays `.partial` and the runs
// not given are pending. Returns the path to read.
std::string write_hand(const std::filesystem::path& path, const Study& study, const std::vector<HandRun>& runs,
                       double scale, bool finish = true) {
  results::ResultWriter writer(path.string(), study, results::testing::sample_metadata());
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].status != Status::kPending)
      writer.write(hand_record(study, static_cast<std::int64_t>(r), runs[r], scale));
  writer.finish(results::testing::sample_metadata(), /*allow_missing=*/!finish);
  return path.string();
}

// ---------------------------------------------------------------------------------------------
// Joystick: 2 cells β = {10°, 50°} (from the sweep axis; the config's twist_deg = 0 must lose),
// 5 replicates; angles stored in rad, given and reported in degrees.
SweepAxis twist_axis() {
  SweepAxis a;
  a.key = "scenario.twist_deg";
  a.variable = "twist_deg";
  a.numbers = {10.0, 50.0};
  a.labels = {"10", "50"};
  return a;
}
const char* kJoystickToml =
    "[study]\nname = \"hand\"\n[scenario]\nkind = \"joystick\"\ntwist_deg = 0.0\ntwist_field = \"uniform\"\n"
    "[[agents]]\nname = \"machine\"\n";

std::vector<HandRun> joystick_runs() {
  using S = Status;
  return {
      // cell 0, β = 10°
      {S::kConverged, {{0}, {5}, {11}, {10.2}, {10.5}}, {0, 20, 30, 40, 50}},    // dev 10.5 5.5 .5 .3 0 → u* 2, 50 ep
      {S::kConverged, {{0}, {9}}, {0, 100}},                                      // u* 1, 100 ep
      {S::kMaxUpdates, {{0}, {200}, {350}, {371}, {370}}, {0, 10, 10, 10, 10}},   // dev … 20 1 0 → u* 3, 30 ep
      {S::kBudget, {{0}, {13}, {20}, {13}, {13}}, {0, 5, 5, 5, 5}},               // back at u 1, left at 2 → u* 3, 15 ep
      {S::kDiverged, {{0}, {1e7}}, {0, 100}},                                     // excluded from all statistics
      // cell 1, β = 50°: d = θ − β = 0, −360, 720, 179, −181
      {S::kMaxUpdates, {{0}, {50}}, {0, 10}},
      {S::kMaxUpdates, {{0}, {-310}}, {0, 10}},
      {S::kMaxUpdates, {{0}, {770}}, {0, 10}},
      {S::kMaxUpdates, {{0}, {229}}, {0, 10}},
      {S::kMaxUpdates, {{0}, {-131}}, {0, 10}},
  };
}

std::vector<CellSummary> joystick_summary(const std::filesystem::path& dir) {
  const Study study = hand_study(ScenarioKind::kJoystick, {agent("machine", {"theta"}, {"rad"})}, 2, 5,
                                 {twist_axis()}, kJoystickToml);
  const std::string path = write_hand(dir / "joystick.h5", study, joystick_runs(), kRadPerDeg);
  return summarize(results::read_results(path));
}

TEST(Summarize, JoystickStatusCountsAndThetaStatistics) {
  const std::vector<CellSummary> cells = joystick_summary(results::testing::scratch_dir());
  ASSERT_EQ(cells.size(), 2u);
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.axis_names, std::vector<std::string>{"twist_deg"});
  EXPECT_EQ(c.axis_values, std::vector<std::string>{"10"});
  EXPECT_EQ(c.runs, 5);
  EXPECT_EQ(c.converged, 2);
  EXPECT_EQ(c.max_updates, 1);
  EXPECT_EQ(c.budget, 1);
  EXPECT_EQ(c.diverged, 1);
  EXPECT_EQ(c.pending, 0);
  ASSERT_EQ(c.params.size(), 1u);
  EXPECT_EQ(c.params[0].name, "machine.theta");
  EXPECT_EQ(c.params[0].units, "deg");
  EXPECT_TRUE(c.params[0].angle);
  // θ_final [deg] without the diverged run: {10.5, 9, 370, 13}; sorted {9, 10.5, 13, 370}.
  const Location& t = c.params[0].theta_final;
  const double tol = 1e-9;
  EXPECT_EQ(t.n, 4);
  EXPECT_NEAR(t.mean, 100.625, tol);
  EXPECT_NEAR(t.median, 11.75, tol);                 // (10.5 + 13) / 2
  EXPECT_NEAR(t.q1, 10.125, tol);                    // position 0.75: 9 + 0.75·1.5
  EXPECT_NEAR(t.q3, 102.25, tol);                    // position 2.25: 13 + 0.25·357
  EXPECT_NEAR(t.iqr, 92.125, tol);
  // s² = Σ(x − 100.625)² / 3 = 96758.6875 / 3; half-width t(0.975, 3)·s/√4.
  const double half = kT975Dof3 * std::sqrt(96758.6875 / 3) / 2;
  EXPECT_NEAR(t.ci_low, 100.625 - half, 1e-7);
  EXPECT_NEAR(t.ci_high, 100.625 + half, 1e-7);
}

TEST(Summarize, JoystickWrappedErrorWindingAndWilson) {
  const std::vector<CellSummary> cells = joystick_summary(results::testing::scratch_dir());
  ASSERT_EQ(cells.size(), 2u);
  const CellSummary& a = cells[0];
  EXPECT_EQ(a.optimum, Optimum::kTwist);
  EXPECT_DOUBLE_EQ(a.optimum_value, 10.0);           // from the axis, not the config's 0
  // wrap(θ − 10): {0.5, −1, 0 (k = +1), 3}; median of {−1, 0, 0.5, 3} = 0.25.
  EXPECT_NEAR(a.error.median, 0.25, 1e-9);
  EXPECT_EQ(a.winding_zero, 3);
  EXPECT_EQ(a.winding_plus_one, 1);
  EXPECT_EQ(a.winding_minus_one, 0);
  EXPECT_EQ(a.winding_other, 0);
  // Within 2°: 3 of the 4 kept runs (the diverged run is in no statistic). Wilson 95 %:
  // centre (k + z²/2)/(n + z²), half z/(n + z²)·√(k(n−k)/n + z²/4), z = 1.959963985:
  // [0.3006418426, 0.9544127392].
  EXPECT_EQ(a.within.hits, 3);
  EXPECT_EQ(a.within.n, 4);
  EXPECT_DOUBLE_EQ(a.within.p, 0.75);
  EXPECT_NEAR(a.within.low, 0.3006418426, 1e-9);
  EXPECT_NEAR(a.within.high, 0.9544127392, 1e-9);

  const CellSummary& b = cells[1];
  EXPECT_DOUBLE_EQ(b.optimum_value, 50.0);
  // d = {0, −360, 720, 179, −181} → k = {0, −1, 2, 0, −1}, wrap = {0, 0, 0, 179, 179}.
  EXPECT_EQ(b.winding_zero, 2);
  EXPECT_EQ(b.winding_plus_one, 0);
  EXPECT_EQ(b.winding_minus_one, 2);
  EXPECT_EQ(b.winding_other, 1);
  EXPECT_NEAR(b.error.median, 0.0, 1e-9);
  EXPECT_NEAR(b.error.q3, 179.0, 1e-9);
  EXPECT_EQ(b.within.hits, 3);
  EXPECT_EQ(b.within.n, 5);
}

TEST(Summarize, JoystickSettleUpdatesAndEpisodes) {
  const std::vector<CellSummary> cells = joystick_summary(results::testing::scratch_dir());
  ASSERT_EQ(cells.size(), 2u);
  // u* = {2, 1, 3, 3} → median 2.5, q1 1.75, q3 3; episodes {50, 100, 30, 15} → median 40,
  // q1 15 + 0.75·15 = 26.25, q3 50 + 0.25·50 = 62.5.
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.settle_updates.n, 4);
  EXPECT_DOUBLE_EQ(c.settle_updates.median, 2.5);
  EXPECT_DOUBLE_EQ(c.settle_updates.q1, 1.75);
  EXPECT_DOUBLE_EQ(c.settle_updates.q3, 3.0);
  EXPECT_DOUBLE_EQ(c.settle_episodes.median, 40.0);
  EXPECT_DOUBLE_EQ(c.settle_episodes.q1, 26.25);
  EXPECT_DOUBLE_EQ(c.settle_episodes.q3, 62.5);
  EXPECT_DOUBLE_EQ(c.settle_episodes.iqr, 36.25);
  // Cell 1: one update each, every run left θ = 0 → u* = 1, 10 episodes.
  EXPECT_DOUBLE_EQ(cells[1].settle_updates.median, 1.0);
  EXPECT_DOUBLE_EQ(cells[1].settle_episodes.median, 10.0);
}

TEST(Summarize, TableAndCsvShowTheNumbers) {
  const std::vector<CellSummary> cells = joystick_summary(results::testing::scratch_dir());
  const std::string table = format_table(cells, {}, "study hand");
  EXPECT_THAT(table, HasSubstr("study hand"));
  EXPECT_THAT(table, HasSubstr("Student-t"));
  EXPECT_THAT(table, HasSubstr("machine.theta mean [deg]"));
  EXPECT_THAT(table, HasSubstr("11.75"));                  // median θ_final of cell 0
  EXPECT_THAT(table, HasSubstr("[-185.14, 386.39]"));      // its t-interval: 100.625 ∓ 285.769
  EXPECT_THAT(table, HasSubstr("75.0% [30.1, 95.4]"));     // within 2° of cell 0
  EXPECT_THAT(table, HasSubstr("2.5 (1.25)"));             // settle updates median (IQR)
  // Aligned columns: the header and both rows (last column right-aligned) are equally wide.
  auto code_points = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
    return n;
  };
  std::istringstream lines(table);
  std::string line;
  std::vector<std::string> rows_seen;
  while (std::getline(lines, line))
    if (line.rfind("cell", 0) == 0 || line.rfind("   0", 0) == 0 || line.rfind("   1", 0) == 0) rows_seen.push_back(line);
  ASSERT_EQ(rows_seen.size(), 3u) << table;
  EXPECT_EQ(code_points(rows_seen[1]), code_points(rows_seen[0])) << table;
  EXPECT_EQ(code_points(rows_seen[2]), code_points(rows_seen[0])) << table;

  const std::string csv = format_csv(cells);
  std::istringstream rows(csv);
  std::string header, row0;
  std::getline(rows, header);
  std::getline(rows, row0);
  EXPECT_EQ(header.rfind("cell,twist_deg,runs,converged,max_updates,budget,diverged,pending,machine.theta_units,", 0), 0u);
  EXPECT_THAT(header, HasSubstr("within_share,within_low,within_high"));
  EXPECT_EQ(row0.rfind("0,10,5,2,1,1,1,0,deg,4,100.625,11.75,10.125,102.25,92.125,", 0), 0u) << row0;
  // The bands used close the row: 2° (angles), 5 % + 0.1 (gains).
  EXPECT_THAT(header, ::testing::EndsWith(",settle_angle_tol_deg,settle_gain_rel,settle_gain_abs"));
  EXPECT_THAT(row0, ::testing::EndsWith(",2,0.05,0.1")) << row0;
}

// ---------------------------------------------------------------------------------------------
// Seesaw, one machine learning k_d: k_ph = 10, k_dh = 1, J = 2, the machine's fixed k_p = 8 →
// k_d* = 2√((10 + 8)·2) − 1 = 11.
TEST(Summarize, SeesawCriticalDampingShareAndSettle) {
  const char* toml =
      "[scenario]\nkind = \"seesaw\"\nhuman_kp = 10.0\nhuman_kd = 1.0\ninertia = 2.0\n"
      "[[agents]]\nname = \"machine\"\nlearns = [\"kd\"]\ninit = { kp = 8.0, kd = 1.0 }\n";
  const Study study = hand_study(ScenarioKind::kSeesaw, {agent("machine", {"kd"}, {"N m s/rad"})}, 1, 4, {}, toml);
  using S = Status;
  const std::vector<HandRun> runs = {
      {S::kMaxUpdates, {{1}, {5}, {11}, {11.5}}, {0, 100, 100, 100}},  // tol .05·11.5 + .1 = .675 → u* 2
      {S::kMaxUpdates, {{1}, {9.8}}, {0, 100}},                        // u* 1
      {S::kConverged, {{1}, {12}, {12}}, {0, 100, 100}},               // u* 1
      {S::kPending, {}, {}},                                           // not written
  };
  const std::string path = write_hand(results::testing::scratch_dir() / "seesaw.h5", study, runs, 1.0, false);
  const std::vector<CellSummary> cells = summarize(results::read_results(path));
  ASSERT_EQ(cells.size(), 1u);
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.runs, 4);
  EXPECT_EQ(c.pending, 1);
  EXPECT_EQ(c.max_updates, 2);
  EXPECT_EQ(c.converged, 1);
  EXPECT_EQ(c.params[0].units, "N m s/rad");
  EXPECT_FALSE(c.params[0].angle);
  // k_d = {11.5, 9.8, 12}: mean 11.1, s² = (.16 + 1.69 + .81)/2 = 1.33, t(0.975, 2).
  const Location& t = c.params[0].theta_final;
  EXPECT_NEAR(t.mean, 11.1, 1e-12);
  EXPECT_NEAR(t.median, 11.5, 1e-12);
  EXPECT_NEAR(t.ci_high - t.mean, kT975Dof2 * std::sqrt(1.33 / 3), 1e-9);
  EXPECT_EQ(c.optimum, Optimum::kCriticalDamping);
  EXPECT_NEAR(c.optimum_value, 11.0, 1e-12);
  // Errors {0.5, −1.2, 1.0}: within 10 % of 11 (|e| ≤ 1.1) → 2 of 3; median 0.5.
  EXPECT_NEAR(c.error.median, 0.5, 1e-12);
  EXPECT_EQ(c.within.hits, 2);
  EXPECT_EQ(c.within.n, 3);
  EXPECT_EQ(c.winding_zero + c.winding_plus_one + c.winding_minus_one + c.winding_other, 0);
  // u* = {2, 1, 1}, episodes {200, 100, 100}.
  EXPECT_DOUBLE_EQ(c.settle_updates.median, 1.0);
  EXPECT_DOUBLE_EQ(c.settle_updates.q3, 1.5);
  EXPECT_DOUBLE_EQ(c.settle_episodes.median, 100.0);
  EXPECT_DOUBLE_EQ(c.settle_episodes.q3, 150.0);
}

// Duo (engine/MODEL.md §6.3): machine m1 learns k_p, m2 learns k_d, no human, J = 1: the error is the distance
// along k_d to the manifold K_d = 2√K_p.
TEST(Summarize, DuoDistanceToCriticalManifold) {
  const char* toml =
      "[scenario]\nkind = \"seesaw\"\nhuman_kp = 0.0\nhuman_kd = 0.0\ninertia = 1.0\n"
      "[[agents]]\nname = \"m1\"\nlearns = [\"kp\"]\ninit = { kp = 1.0, kd = 0.0 }\n"
      "[[agents]]\nname = \"m2\"\nlearns = [\"kd\"]\ninit = { kp = 0.0, kd = 1.0 }\n";
  const Study study = hand_study(ScenarioKind::kSeesaw,
                                 {agent("m1", {"kp"}, {"N m/rad"}), agent("m2", {"kd"}, {"N m s/rad"})}, 1, 2, {}, toml);
  using S = Status;
  const std::vector<HandRun> runs = {
      {S::kMaxUpdates, {{1, 1}, {16, 8}}, {0, 50}},    // 2√16 = 8: on the manifold
      {S::kMaxUpdates, {{1, 1}, {25, 12}}, {0, 50}},   // 2√25 = 10: 2 above, outside 10 %
  };
  const std::string path = write_hand(results::testing::scratch_dir() / "duo.h5", study, runs, 1.0);
  const std::vector<CellSummary> cells = summarize(results::read_results(path));
  ASSERT_EQ(cells.size(), 1u);
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.optimum, Optimum::kCriticalManifold);
  EXPECT_TRUE(std::isnan(c.optimum_value));
  EXPECT_NEAR(c.error.mean, 1.0, 1e-12);              // errors {0, 2}
  EXPECT_EQ(c.within.hits, 1);
  EXPECT_EQ(c.within.n, 2);
}

// A cell whose runs all diverged has no statistic: NaN in the struct, "n/a" in table and CSV.
TEST(Summarize, AllDivergedCellPrintsNa) {
  const Study study = hand_study(ScenarioKind::kJoystick, {agent("machine", {"theta"}, {"rad"})}, 1, 2, {},
                                 "[scenario]\nkind = \"joystick\"\ntwist_deg = 120.0\n");
  using S = Status;
  const std::vector<HandRun> runs = {{S::kDiverged, {{0}, {1e9}}, {0, 10}}, {S::kDiverged, {{0}, {-1e9}}, {0, 10}}};
  const std::string path = write_hand(results::testing::scratch_dir() / "diverged.h5", study, runs, kRadPerDeg);
  const std::vector<CellSummary> cells = summarize(results::read_results(path));
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].diverged, 2);
  EXPECT_EQ(cells[0].params[0].theta_final.n, 0);
  EXPECT_TRUE(std::isnan(cells[0].params[0].theta_final.mean));
  EXPECT_DOUBLE_EQ(cells[0].optimum_value, 120.0);    // no axis: the config's twist
  EXPECT_EQ(cells[0].within.n, 0);
  EXPECT_TRUE(std::isnan(cells[0].within.p));
  EXPECT_EQ(cells[0].error.n, 0);
  EXPECT_TRUE(std::isnan(cells[0].error.median));
  EXPECT_EQ(cells[0].settle_updates.n, 0);
  const std::string table = format_table(cells);
  EXPECT_THAT(table, HasSubstr("n/a"));
  EXPECT_THAT(table, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(format_csv(cells), ::testing::Not(HasSubstr("nan")));
}

// Half turns (engine/MODEL.md §6.1, summarize.hpp): k = ⌈(d − 180)/360⌉, so d = 180 → k = 0, wrap 180;
// d = −180 → k = −1, wrap 180; d = 540 → k = 1, wrap 180; the next double above 180 → k = 1, wrap
// just above −180. θ is stored in rad: each angle is the double whose degrees are exactly β + d.
TEST(Summarize, HalfTurnsRoundDown) {
  constexpr double kBeta = 10.0, kDegPerRad = 180.0 / std::numbers::pi;
  auto rad_for = [&](double d) {  // a double x with x·(180/π) − β == d exactly
    double x = (kBeta + d) / kDegPerRad;
    for (int i = 0; i < 64 && x * kDegPerRad - kBeta != d; ++i)
      x = std::nextafter(x, x * kDegPerRad - kBeta < d ? HUGE_VAL : -HUGE_VAL);
    EXPECT_EQ(x * kDegPerRad - kBeta, d) << d;
    return x;
  };
  const double above = std::nextafter(180.0, 200.0);
  const Study study = hand_study(ScenarioKind::kJoystick, {agent("machine", {"theta"}, {"rad"})}, 1, 4, {},
                                 "[scenario]\nkind = \"joystick\"\ntwist_deg = 10.0\n");
  using S = Status;
  std::vector<HandRun> runs;
  for (double d : {180.0, -180.0, 540.0, above}) runs.push_back({S::kMaxUpdates, {{0}, {rad_for(d)}}, {0, 10}});
  const std::string path = write_hand(results::testing::scratch_dir() / "half.h5", study, runs, 1.0);
  const std::vector<CellSummary> cells = summarize(results::read_results(path));
  ASSERT_EQ(cells.size(), 1u);
  const CellSummary& c = cells[0];
  EXPECT_EQ(c.winding_zero, 1);       // d = 180
  EXPECT_EQ(c.winding_minus_one, 1);  // d = −180
  EXPECT_EQ(c.winding_plus_one, 2);   // d = 540 and d just above 180
  EXPECT_EQ(c.winding_other, 0);
  // wraps {180, 180, 180, above − 360 (just above −180)}: median 180, mean of the four.
  EXPECT_EQ(c.error.median, 180.0);
  EXPECT_GT(above - 360.0, -180.0);
  EXPECT_DOUBLE_EQ(c.error.mean, ((above - 360.0) + 180.0 + 180.0 + 180.0) / 4);
  EXPECT_EQ(c.within.hits, 0);
}

// ---------------------------------------------------------------------------------------------
TEST(SummaryStatistics, QuantilesTIntervalAndWilsonAgreeWithReferences) {
  // numpy.quantile([1, 2, 4, 8, 16], [.25, .5, .75]) = [2, 4, 8]; of [3, 1, 2, 10] = [1.75, 2.5, 4.75].
  const Location a = locate({16, 1, 8, 2, 4}, 0.95);
  EXPECT_DOUBLE_EQ(a.q1, 2.0);
  EXPECT_DOUBLE_EQ(a.median, 4.0);
  EXPECT_DOUBLE_EQ(a.q3, 8.0);
  const Location b = locate({3, 1, 2, 10}, 0.95);
  EXPECT_DOUBLE_EQ(b.q1, 1.75);
  EXPECT_DOUBLE_EQ(b.median, 2.5);
  EXPECT_DOUBLE_EQ(b.q3, 4.75);
  // scipy.stats.t.ppf: 0.975 at dof 1, 3, 30; 0.995 at dof 10 from mpmath.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174698, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 3), kT975Dof3, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0422724563012373, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.995, 10), 3.1692726726169512, 1e-9);  // mpmath, 30 digits (scipy: …667176)
  EXPECT_NEAR(student_t_quantile(0.025, 3), -kT975Dof3, 1e-9);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(1e-6), -4.753424308822899, 1e-10);
  // One value: median but no interval; identical values: zero-width interval.
  const Location one = locate({5}, 0.95);
  EXPECT_DOUBLE_EQ(one.median, 5.0);
  EXPECT_TRUE(std::isnan(one.ci_low));
  const Location same = locate({2, 2, 2}, 0.95);
  EXPECT_DOUBLE_EQ(same.ci_low, 2.0);
  EXPECT_DOUBLE_EQ(same.ci_high, 2.0);
  // Wilson: 0 of 10 → [0, 0.2775328]; 10 of 10 → [0.7224672, 1]; n = 0 → NaN.
  const Share none = wilson(0, 10, 0.95);
  EXPECT_NEAR(none.low, 0.0, 1e-15);
  EXPECT_NEAR(none.high, 0.27753279986, 1e-9);
  EXPECT_NEAR(wilson(10, 10, 0.95).low, 1 - 0.27753279986, 1e-9);
  EXPECT_TRUE(std::isnan(wilson(0, 0, 0.95).p));
}

TEST(SummaryStatistics, OptionsAreValidated) {
  SummaryOptions o;
  o.confidence = 1.0;
  EXPECT_THAT([&] { validate(o); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("SummaryOptions.confidence")));
}

// ---------------------------------------------------------------------------------------------
// summarize_command: 0 with a table on stdout and the CSV written; 2 with a clear message for a
// file of another schema version, a truncated file or a missing file.
// The sample study's shape (sample_results.hpp: 4 cells of twist_deg and start, 3 replicates, 5
// trace rows) as a config, so that the file matches the config it stores, as summarize requires.
const char* kSampleToml = R"([study]
name = "sample"
seed = 42
replicates = 3
streams = "paired"
[scenario]
kind = "joystick"
[learning]
max_updates = 4
n_min = 2
n_max = 2
sync = true
[[agents]]
name = "machine"
[sweep]
"scenario.twist_deg" = [10, 50]
"scenario.start" = ["fixed", "random"]
)";

std::string valid_file(const std::filesystem::path& dir) {
  const Study study = config::load_study_text(kSampleToml, {}, "sample.toml");
  const std::string path = (dir / "sample.h5").string();
  results::ResultWriter writer(path, study, results::testing::sample_metadata());
  for (std::int64_t r = 0; r < study.num_runs(); ++r) writer.write(results::testing::sample_record(study, r));
  writer.finish(results::testing::sample_metadata());
  return path;
}

TEST(SummarizeCommand, PrintsTableAndWritesCsv) {
  const auto dir = results::testing::scratch_dir();
  const std::string path = valid_file(dir);
  const std::string csv = (dir / "out.csv").string();
  ::testing::internal::CaptureStdout();
  const int rc = cli::summarize_command(path, csv, false);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  EXPECT_THAT(out, HasSubstr("study sample: 4 cells × 3 replicates, 12/12 runs finished"));
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("cell,start,twist_deg,runs,", 0), 0u) << header;  // axes in key order
}

int command_exit(const std::string& path, std::string* err) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int rc = cli::summarize_command(path, std::nullopt, false);
  ::testing::internal::GetCapturedStdout();
  *err = ::testing::internal::GetCapturedStderr();
  return rc;
}

TEST(SummarizeCommand, OtherSchemaVersionExits2) {
  const std::string path = valid_file(results::testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t a = H5Aopen(file, "hmco_schema_version", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const int version = 7;
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &version), 0);
  ASSERT_GE(H5Aclose(a), 0);
  ASSERT_GE(H5Fclose(file), 0);
  results::stamp_file_checksum(path);
  std::string err;
  EXPECT_EQ(command_exit(path, &err), 2);
  EXPECT_THAT(err, HasSubstr("hmco summarize: " + path + ": hmco result schema version 7, this build reads versions 2 to 3"));
}

TEST(SummarizeCommand, TruncatedFileExits2) {
  const auto dir = results::testing::scratch_dir();
  const std::string path = valid_file(dir);
  const std::string cut = (dir / "truncated.h5").string();
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 4096u);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  std::string err;
  EXPECT_EQ(command_exit(cut, &err), 2);
  EXPECT_THAT(err, HasSubstr("hmco summarize: " + cut + ": "));
  EXPECT_THAT(err, HasSubstr("truncated"));
}

TEST(SummarizeCommand, CsvNeverReplacesTheInputOrAnExistingFile) {
  const auto dir = results::testing::scratch_dir();
  const std::string path = valid_file(dir);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(cli::summarize_command(path, path, true), 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("is an input of this command"));
  EXPECT_NO_THROW(results::read_results(path));
  const std::string csv = (dir / "t.csv").string();
  std::ofstream(csv) << "mine";
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(cli::summarize_command(path, csv, false), 2);
  ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("exists; pass --overwrite"));
  std::ifstream in(csv);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "mine");
}

TEST(SummarizeCommand, MissingFileExits2) {
  const std::string path = (results::testing::scratch_dir() / "absent.h5").string();
  std::string err;
  EXPECT_EQ(command_exit(path, &err), 2);
  EXPECT_THAT(err, HasSubstr(path + ": no such file"));
}

// β comes from the file: a huge twist is not judged (no winding number of 1e300°), a non-finite one
// is refused by the reader; neither reaches undefined behaviour (the fuzzer found both). The command
// refuses both, the huge one as a sweep value its config does not have.
TEST(SummarizeCommand, HugeOrNonFiniteTwistInTheFile) {
  for (const double twist : {1e300, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const std::string path = valid_file(results::testing::scratch_dir());
    ASSERT_NO_THROW(results::testing::overwrite_element(path, "twist_deg", 0, twist));
    std::string err;
    const int rc = command_exit(path, &err);
    EXPECT_EQ(rc, 2);
    if (std::isfinite(twist)) {
      EXPECT_THAT(err, HasSubstr("does not match its own config_toml"));
      EXPECT_THAT(err, HasSubstr("sweep axis 'twist_deg' is [1.0000000000000001e+300, 50, 10, 50] in the file but [10, 50, 10, 50]"));
      const std::vector<CellSummary> cells = summarize(results::read_results(path));
      EXPECT_TRUE(std::isnan(cells[0].error.median));
    } else {
      EXPECT_THAT(err, HasSubstr("non-finite"));
    }
  }
}

}  // namespace
}  // namespace hmco::summary
