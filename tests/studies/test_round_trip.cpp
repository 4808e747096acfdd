// resolved_toml is complete: reloading it gives the identical Study (cells, axes, study fields).
// The shipped thesis presets load, and their resolved configs round-trip too.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/scenarios/joystick/joystick_options.hpp"
#include "study_test_util.hpp"
#include "tests/test_paths.hpp"

namespace hmco::config::testing {
namespace {

void expect_same_study(const Study& a, const Study& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.streams, b.streams);
  EXPECT_EQ(a.replicates, b.replicates);
  ASSERT_EQ(a.axes.size(), b.axes.size());
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    EXPECT_EQ(a.axes[i].key, b.axes[i].key);
    EXPECT_EQ(a.axes[i].variable, b.axes[i].variable);
    EXPECT_EQ(a.axes[i].numeric, b.axes[i].numeric);
    EXPECT_EQ(a.axes[i].numbers, b.axes[i].numbers);
    EXPECT_EQ(a.axes[i].labels, b.axes[i].labels);
  }
  EXPECT_EQ(a.cell_index, b.cell_index);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t c = 0; c < a.cells.size(); ++c) EXPECT_EQ(dump(a.cells[c]), dump(b.cells[c])) << "cell " << c;
  EXPECT_EQ(a.resolved_toml, b.resolved_toml);
}

void expect_round_trip(const Study& s) {
  const Study again = load_study_text(s.resolved_toml, {}, "resolved.toml");
  expect_same_study(s, again);
}

TEST(StudyRoundTrip, JoystickWithSweepsAndOverrides) {
  const Study s = load(R"(
[study]
name = "rt"
description = "round \"trip\""
replicates = 5
streams = "paired"
[scenario]
kind = "joystick"
twist_deg = 10
dt = 0.016666666666666666
[[agents]]
name = "machine"
sigma = 0.1
bounds = { theta_deg = [-720, 720] }
[learning]
alpha0 = 0.9
[sweep]
"scenario.twist_deg" = [10, 50.5, 120]
"agents.machine.sigma" = [0.1, 0.3]
"scenario.screen" = [40, 70]
)", {"learning.gamma=0.8", "agents.machine.init.theta_deg=1e-3"});
  EXPECT_EQ(s.cells.size(), 12u);
  expect_round_trip(s);
}

TEST(StudyRoundTrip, ResolvedTomlHasEveryDefault) {
  const Study s = load(kJoystickMinimal);
  for (const char* line : {"gamma = 0.85", "dt = 0.016666666666666666", "horizon = 50", "screen = 70.0",
                           "start_pos = [35.0, 35.0]", "sigma_min = 0.001", "init = { theta_deg = 0.0 }",
                           "name = \"test\"", "episodes = false", "max_episodes = 1000000"})
    EXPECT_NE(s.resolved_toml.find(line), std::string::npos) << line << "\n" << s.resolved_toml;
  expect_round_trip(s);
}

TEST(StudyRoundTrip, Seesaw) {
  const Study s = load(R"(
[scenario]
kind = "seesaw"
human_kp = 0
[[agents]]
name = "m1"
learns = ["kp"]
init = { kp = 1 }
bounds = { kp = [1, 250] }
[[agents]]
name = "m2"
learns = ["kd"]
bounds = { kd = [1, inf] }
[sweep]
"agents.m1.sigma" = [1, 2]
"agents.m2.sigma" = [1, 2]
)");
  EXPECT_EQ(s.cells[0].agents[1].upper, std::vector<double>{INFINITY});
  expect_round_trip(s);
}

class ThesisPreset : public ::testing::TestWithParam<const char*> {};

TEST_P(ThesisPreset, LoadsAndRoundTrips) {
  const std::string path = std::string(hmco::test::source_dir()) + "/studies/thesis/" + GetParam() + ".toml";
  const Study s = load_study_file(path, {});
  EXPECT_EQ(s.name, GetParam());
  EXPECT_EQ(s.replicates, 100);
  EXPECT_EQ(s.streams, Streams::kPaired);
  for (const CellOptions& c : s.cells) {
    EXPECT_EQ(joystick_options(c).screen, 70.0);
    EXPECT_EQ(c.learning.gamma, 0.85);
    EXPECT_EQ(c.learning.alpha0, 0.9);
    EXPECT_EQ(c.learning.dt, 1.0 / 60.0);
    EXPECT_EQ(c.agents.at(0).sigma, 0.1);
  }
  expect_round_trip(s);
}

INSTANTIATE_TEST_SUITE_P(Presets, ThesisPreset,
                         ::testing::Values("joystick_beta10", "joystick_beta50", "joystick_beta120"));

TEST(ThesisPresets, TwistAndStartPerFigure) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const std::string dir = std::string(hmco::test::source_dir()) + "/studies/thesis/";
  const Study b10 = load_study_file(dir + "joystick_beta10.toml", {});
  ASSERT_EQ(b10.cells.size(), 2u);
  EXPECT_EQ(joystick_options(b10.cells[0]).start, StartMode::kFixed);
  EXPECT_EQ(joystick_options(b10.cells[1]).start, StartMode::kRandom);
  EXPECT_DOUBLE_EQ(joystick_options(b10.cells[0]).twist_rad, 10 * kDeg);
  const Study b50 = load_study_file(dir + "joystick_beta50.toml", {});
  ASSERT_EQ(b50.cells.size(), 1u);
  EXPECT_DOUBLE_EQ(joystick_options(b50.cells[0]).twist_rad, 50 * kDeg);
  const Study b120 = load_study_file(dir + "joystick_beta120.toml", {});
  EXPECT_DOUBLE_EQ(joystick_options(b120.cells[0]).twist_rad, 120 * kDeg);
}

}  // namespace
}  // namespace hmco::config::testing
