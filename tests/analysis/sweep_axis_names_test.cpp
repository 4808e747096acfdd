// A sweep axis never takes a name the result file uses itself: the config layer (grid.cpp) checks
// the schema's list (reserved_names.hpp), so a new per-run variable is avoided as soon as it has its
// schema row. Built against hmco_config alone: the config layer needs no hmco_results for it.
#include <gtest/gtest.h>

#include "analysis/results/reserved_names.hpp"
#include "studies/config/grid.hpp"

namespace hmco::config {
namespace {

TEST(SweepAxisNames, ASchemaNameAsShortNameFallsBackToTheWholeKey) {
  for (std::string_view name : results::kReservedNames) {
    const std::string key = "scenario." + std::string(name);
    const std::vector<std::string> variables = axis_variables({AxisDef{key}});
    ASSERT_EQ(variables.size(), 1u);
    EXPECT_EQ(variables[0], "scenario_" + std::string(name)) << key;
    EXPECT_FALSE(results::is_reserved_name(variables[0])) << key;
  }
}

TEST(SweepAxisNames, OtherAxesKeepTheirShortNames) {
  const std::vector<std::string> variables =
      axis_variables({AxisDef{"scenario.twist_deg"}, AxisDef{"agents.machine.sigma"}, AxisDef{"learning.update"}});
  EXPECT_EQ(variables, (std::vector<std::string>{"twist_deg", "machine_sigma", "learning_update"}));
}

}  // namespace
}  // namespace hmco::config
