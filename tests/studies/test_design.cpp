// [design] tables (studies/config/design_config.hpp): the cells a design expands to, crossed with a
// [sweep], its values within [design.ranges], the resolved config reloading to the same study, and
// every bad input rejected with a message naming the key and what is allowed.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/limits.hpp"
#include "studies/config/design_sobol.hpp"
#include "studies/config/study_shape.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

const std::string kJoy = "[scenario]\nkind = \"joystick\"\n";

std::string sobol_study(const std::string& extra = "") {
  return kJoy + "[study]\nreplicates = 2\n[design]\nmethod = \"sobol\"\nsamples = 8\n" + extra +
         "[design.ranges]\n\"learning.alpha0\" = { low = 0.05, high = 2.0, scale = \"log\" }\n"
         "\"scenario.twist_deg\" = { low = 0.0, high = 180.0 }\n\"learning.n_min\" = { low = 2, high = 9 }\n";
}

const SweepAxis& axis(const Study& s, const std::string& key) {
  for (const SweepAxis& a : s.axes)
    if (a.key == key) return a;
  throw std::runtime_error("no axis " + key);
}

TEST(Design, SobolPointsAreCellsWithTheirValuesMapped) {
  const Study s = load(sobol_study());
  ASSERT_EQ(s.cells.size(), 8u);
  ASSERT_TRUE(s.design.has_value());
  EXPECT_EQ(s.design->method, "sobol");
  EXPECT_EQ(s.design->points, 8);
  EXPECT_EQ(s.design->first_factor, 0u);
  EXPECT_EQ(s.num_runs(), 16);
  // Factors in [design.ranges] key order, named as sweep axes are.
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.axes[0].variable, "alpha0");
  EXPECT_EQ(s.axes[1].variable, "n_min");
  EXPECT_EQ(s.axes[2].variable, "twist_deg");
  const std::vector<double> u = sobol_points(3, 8, false, 1);
  for (std::size_t c = 0; c < 8; ++c) {
    EXPECT_EQ(s.cell_index[c], (std::vector<int>{int(c), int(c), int(c)}));
    const double alpha = s.axes[0].numbers[c], twist = s.axes[2].numbers[c], n_min = s.axes[1].numbers[c];
    EXPECT_DOUBLE_EQ(alpha, 0.05 * std::exp(u[c * 3] * std::log(2.0 / 0.05))) << "log scale";
    EXPECT_DOUBLE_EQ(twist, 180.0 * u[c * 3 + 2]) << "linear scale";
    EXPECT_EQ(n_min, std::round(2 + 7 * u[c * 3 + 1])) << "an integer key is rounded";
    EXPECT_DOUBLE_EQ(s.cells[c].learning.alpha0, alpha);
    EXPECT_EQ(s.cells[c].learning.n_min, static_cast<int>(n_min));
  }
  EXPECT_EQ(s.axes[0].numbers[0], 0.05) << "u = 0 maps to low exactly";
}

TEST(Design, CrossesWithTheSweepDesignPointFastest) {
  const Study s = load(sobol_study() + "[sweep]\n\"learning.update\" = [\"lm\", \"sga\"]\n\"learning.gamma\" = [0.5, 0.7, 0.9]\n");
  ASSERT_TRUE(s.design.has_value());
  const std::int64_t P = 8;
  ASSERT_EQ(s.cells.size(), static_cast<std::size_t>(2 * 3 * P));
  EXPECT_EQ(s.design->first_factor, 2u);
  const Study alone = load(sobol_study());
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    const std::size_t sweep_cell = c / P, point = c % P;
    EXPECT_EQ(s.cell_index[c][0], static_cast<int>(sweep_cell / 2)) << "gamma (3 values, slowest)";
    EXPECT_EQ(s.cell_index[c][1], static_cast<int>(sweep_cell % 2)) << "update (2 values)";
    for (std::size_t i = 2; i < s.axes.size(); ++i) EXPECT_EQ(s.cell_index[c][i], static_cast<int>(point));
    EXPECT_DOUBLE_EQ(s.cells[c].learning.alpha0, alone.cells[point].learning.alpha0);
  }
  const std::string plan = plan_text(s);
  EXPECT_NE(plan.find("cells: 48 (6 sweep cells × 8 design points)"), std::string::npos) << plan;
  EXPECT_NE(plan.find("design sobol (fastest): 8 points per sweep cell"), std::string::npos) << plan;
}

TEST(Design, PointCountsOfEveryMethod) {
  const std::string ranges = "[design.ranges]\n\"learning.alpha0\" = { low = 0.1, high = 1 }\n"
                             "\"learning.gamma\" = { low = 0.1, high = 0.9 }\n\"scenario.twist_deg\" = { low = 0, high = 90 }\n";
  const struct { const char* method; std::size_t cells; } cases[] = {
      {"sobol", 10}, {"lhs", 10}, {"random", 10}, {"saltelli", 10 * 5}, {"morris", 10 * 4}};
  for (const auto& c : cases) {
    const Study s = load(kJoy + "[design]\nmethod = \"" + c.method + "\"\nsamples = 10\n" + ranges);
    EXPECT_EQ(s.cells.size(), c.cells) << c.method;
    EXPECT_EQ(s.design->points, static_cast<std::int64_t>(c.cells)) << c.method;
    for (const SweepAxis& a : s.axes)
      for (double v : a.numbers) {
        EXPECT_GE(v, a.key == "learning.alpha0" ? 0.1 : a.key == "learning.gamma" ? 0.1 : 0.0) << c.method;
        EXPECT_LE(v, a.key == "learning.alpha0" ? 1.0 : a.key == "learning.gamma" ? 0.9 : 90.0) << c.method;
      }
  }
  const Study grid = load(kJoy + "[design]\nmethod = \"grid\"\n[sweep]\n\"learning.gamma\" = [0.5, 0.6]\n");
  EXPECT_FALSE(grid.design.has_value()) << "grid is the plain [sweep]";
  EXPECT_EQ(grid.cells.size(), 2u);
}

// Design points are a pure function of the config: two loads, and the stored config reloaded, give
// the same cells; the stored config states the defaults (seed, scramble, levels, scale).
TEST(Design, PointsAreAFunctionOfTheConfigAndTheStoredConfigReloads) {
  for (const std::string& method : {"sobol", "saltelli", "lhs", "random", "morris"}) {
    const std::string text = kJoy + "[design]\nmethod = \"" + method + "\"\nsamples = 6\nseed = 3\n" +
                             "[design.ranges]\n\"learning.alpha0\" = { low = 0.1, high = 1, scale = \"log\" }\n"
                             "\"learning.n_max\" = { low = 20, high = 80 }\n";
    const Study a = load(text), b = load(text);
    const Study again = load_study_text(a.resolved_toml, {}, "stored.toml");
    ASSERT_EQ(a.cells.size(), again.cells.size()) << method;
    for (std::size_t c = 0; c < a.cells.size(); ++c) {
      EXPECT_EQ(dump(a.cells[c]), dump(b.cells[c])) << method << " cell " << c;
      EXPECT_EQ(dump(a.cells[c]), dump(again.cells[c])) << method << " cell " << c;
    }
    for (std::size_t i = 0; i < a.axes.size(); ++i) EXPECT_EQ(a.axes[i].numbers, again.axes[i].numbers) << method;
    EXPECT_EQ(again.resolved_toml, a.resolved_toml) << method;
    EXPECT_NE(a.resolved_toml.find("seed = 3"), std::string::npos);
    EXPECT_NE(a.resolved_toml.find("scale = \"linear\""), std::string::npos) << a.resolved_toml;
    // The shape the stored config gives without the scenario's code (studies/config/study_shape.hpp).
    const Study shape = study_shape(a.resolved_toml, a.param_names(), a.param_units(), "stored.toml");
    ASSERT_EQ(shape.cells.size(), a.cells.size());
    ASSERT_TRUE(shape.design.has_value());
    EXPECT_EQ(shape.design->points, a.design->points);
    for (std::size_t i = 0; i < a.axes.size(); ++i) {
      EXPECT_EQ(shape.axes[i].variable, a.axes[i].variable);
      EXPECT_EQ(shape.axes[i].numbers, a.axes[i].numbers) << method << " " << a.axes[i].key;
    }
    EXPECT_EQ(shape.cell_index, a.cell_index);
    for (std::size_t c = 0; c < a.cells.size(); ++c) EXPECT_EQ(shape.cells[c].learning.n_max, a.cells[c].learning.n_max);
  }
  EXPECT_NE(load(sobol_study("scramble = true\n")).axes[0].numbers, load(sobol_study()).axes[0].numbers);
  EXPECT_NE(load(sobol_study("scramble = true\nseed = 2\n")).axes[0].numbers,
            load(sobol_study("scramble = true\n")).axes[0].numbers);
}

TEST(Design, SetOverridesDesignKeys) {
  const Study s = load(sobol_study(), {"design.samples=16", "design.ranges.\"learning.gamma\"={ low = 0.2, high = 0.8 }"});
  EXPECT_EQ(s.cells.size(), 16u);
  EXPECT_EQ(s.axes.size(), 4u);
  // One value for a factor's key replaces the factor, as it replaces a sweep axis.
  const Study fixed = load(sobol_study(), {"learning.n_min=5"});
  EXPECT_EQ(fixed.axes.size(), 2u);
  for (const CellOptions& c : fixed.cells) EXPECT_EQ(c.learning.n_min, 5);
}

struct BadDesign {
  const char* name;
  std::string toml;
  std::vector<std::string> must_contain;
};
void PrintTo(const BadDesign& bad, std::ostream* os) { *os << bad.name; }

std::string design(const std::string& body, const std::string& ranges = "\"learning.alpha0\" = { low = 0.1, high = 1 }\n") {
  return kJoy + "[design]\n" + body + "[design.ranges]\n" + ranges;
}

std::vector<BadDesign> bad_designs() {
  const std::string ok = "method = \"sobol\"\nsamples = 8\n";
  return {
      {"unknown_method", design("method = \"halton\"\nsamples = 8\n"),
       {"design.method = \"halton\"", "\"grid\", \"sobol\", \"saltelli\", \"lhs\", \"random\", \"morris\""}},
      {"missing_method", design("samples = 8\n"), {"design.method is required"}},
      {"missing_samples", design("method = \"lhs\"\n"), {"design.samples is required", "[1, 1000000]"}},
      {"samples_zero", design("method = \"lhs\"\nsamples = 0\n"), {"design.samples = 0", "[1, 1000000]"}},
      {"samples_too_many", design("method = \"lhs\"\nsamples = 1000001\n"), {"design.samples = 1000001", "[1, 1000000]"}},
      {"samples_float", design("method = \"lhs\"\nsamples = 8.0\n"), {"design.samples = 8.0", "not an integer"}},
      {"saltelli_beyond_cells", design("method = \"saltelli\"\nsamples = 400000\n"),
       {"design.samples = 400000", "1200000", "allowed at most 1000000", "[1, 333333]"}},
      {"sweep_times_points_beyond_cells",
       design("method = \"lhs\"\nsamples = 600000\n") + "[sweep]\n\"learning.gamma\" = [0.5, 0.6]\n",
       {"sweep", "600000 design points", "1000000"}},
      {"seed_negative", design(ok + "seed = -1\n"), {"design.seed = -1", "[0, 9223372036854775807]"}},
      {"unknown_design_key", design(ok + "sampels = 3\n"), {"design.sampels", "not a known key", "samples"}},
      {"scramble_with_lhs", design("method = \"lhs\"\nsamples = 8\nscramble = true\n"),
       {"design.scramble", "\"sobol\" or \"saltelli\""}},
      {"scramble_not_bool", design(ok + "scramble = 1\n"), {"design.scramble = 1", "true or false"}},
      {"levels_with_sobol", design(ok + "levels = 4\n"), {"design.levels", "\"morris\" only"}},
      {"levels_odd", design("method = \"morris\"\nsamples = 8\nlevels = 5\n"), {"design.levels = 5", "even", "[2, 1000]"}},
      {"levels_too_many", design("method = \"morris\"\nsamples = 8\nlevels = 1002\n"), {"design.levels = 1002", "[2, 1000]"}},
      {"grid_with_samples", kJoy + "[design]\nmethod = \"grid\"\nsamples = 8\n", {"design.samples", "method = \"grid\""}},
      {"no_ranges", kJoy + "[design]\n" + ok, {"design.ranges is required"}},
      {"low_equals_high", design(ok, "\"learning.alpha0\" = { low = 1, high = 1 }\n"),
       {"design.ranges.\"learning.alpha0\"", "low = 1 must be below high = 1"}},
      {"low_above_high", design(ok, "\"learning.alpha0\" = { low = 2, high = 1 }\n"), {"low = 2 must be below high = 1"}},
      {"log_low_zero", design(ok, "\"scenario.twist_deg\" = { low = 0, high = 10, scale = \"log\" }\n"),
       {"design.ranges.\"scenario.twist_deg\"", "needs low > 0", "low = 0"}},
      {"log_low_negative", design(ok, "\"scenario.twist_deg\" = { low = -5, high = 10, scale = \"log\" }\n"),
       {"needs low > 0"}},
      {"unknown_scale", design(ok, "\"learning.alpha0\" = { low = 0.1, high = 1, scale = \"ln\" }\n"),
       {"design.ranges.\"learning.alpha0\".scale = \"ln\"", "\"linear\", \"log\""}},
      {"missing_high", design(ok, "\"learning.alpha0\" = { low = 0.1 }\n"), {"design.ranges.\"learning.alpha0\".high is required"}},
      {"unknown_range_key", design(ok, "\"learning.alpha0\" = { low = 0.1, high = 1, step = 2 }\n"),
       {"design.ranges.\"learning.alpha0\".step", "low, high, scale"}},
      {"range_not_table", design(ok, "\"learning.alpha0\" = [0.1, 1]\n"), {"design.ranges.\"learning.alpha0\"", "not a range"}},
      {"bound_not_number", design(ok, "\"learning.alpha0\" = { low = \"a\", high = 1 }\n"),
       {"design.ranges.\"learning.alpha0\".low", "not a finite number"}},
      {"bound_outside_key_range", design(ok, "\"learning.gamma\" = { low = 0.5, high = 1.5 }\n"),
       {"design.ranges.\"learning.gamma\".high", "learning.gamma = 1.5", "[0, 1)"}},
      {"integer_key_float_bound", design(ok, "\"learning.n_min\" = { low = 2.5, high = 9 }\n"),
       {"design.ranges.\"learning.n_min\".low", "integer"}},
      {"unknown_key", design(ok, "\"scenario.twist\" = { low = 0, high = 1 }\n"),
       {"design.ranges.\"scenario.twist\"", "not a known key"}},
      {"other_kinds_key", design(ok, "\"scenario.inertia\" = { low = 0.5, high = 1 }\n"),
       {"design.ranges.\"scenario.inertia\"", "not a key of a joystick study"}},
      {"not_numeric", design(ok, "\"learning.update\" = { low = 0, high = 1 }\n"),
       {"design.ranges.\"learning.update\"", "numeric", "[sweep]"}},
      {"not_sweepable", design(ok, "\"study.replicates\" = { low = 1, high = 5 }\n"),
       {"design.ranges.\"study.replicates\"", "cannot be a design factor"}},
      {"unknown_agent", design(ok, "\"agents.robot.sigma\" = { low = 0.1, high = 1 }\n"),
       {"design.ranges.\"agents.robot.sigma\"", "no agent \"robot\""}},
      {"also_swept", design(ok) + "[sweep]\n\"learning.alpha0\" = [0.5, 0.9]\n",
       {"design.ranges.\"learning.alpha0\"", "also a [sweep] axis"}},
      {"unquoted_key", design(ok, "learning.alpha0 = { low = 0.1, high = 1 }\n"),
       {"design.ranges.learning is not a key path", "in quotes"}},
      {"design_not_table", "design = 3\n" + kJoy, {"design", "must be a table"}},
  };
}

class BadDesignTest : public ::testing::TestWithParam<BadDesign> {};

TEST_P(BadDesignTest, RejectedNamingTheKey) {
  const BadDesign& bad = GetParam();
  try {
    load(bad.toml);
    FAIL() << "accepted:\n" << bad.toml;
  } catch (const ConfigError& e) {
    for (const std::string& part : bad.must_contain) EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
        << "missing \"" << part << "\" in: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(All, BadDesignTest, ::testing::ValuesIn(bad_designs()),
                         [](const ::testing::TestParamInfo<BadDesign>& info) { return std::string(info.param.name); });

TEST(Design, TooManyFactorsNamesTheLimit) {
  // 33 numeric keys of a joystick study with four agents: more factors than the Sobol' table covers.
  std::string agents, ranges;
  for (int a = 0; a < 12; ++a) {
    const std::string name = "m" + std::to_string(a);
    agents += "[[agents]]\nname = \"" + name + "\"\n";
    for (const char* k : {"sigma", "sigma_decay", "sigma_min"})
      ranges += "\"agents." + name + "." + k + "\" = { low = 0.1, high = 0.5 }\n";
  }
  try {
    load(kJoy + agents + "[learning]\nsync = true\n[design]\nmethod = \"sobol\"\nsamples = 4\n[design.ranges]\n" + ranges);
    FAIL() << "accepted 36 factors";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed at most 32"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("design.ranges"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hmco::config::testing
