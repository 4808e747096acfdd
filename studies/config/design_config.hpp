#pragma once
// The [design] table of a study file: a sampling design over numeric keys, each point a cell
// (analysis/results/FORMAT.md §4.3; the keys for users: DESIGN.md "Designs"). The defaults and
// ranges are design_config.cpp's constants, which the checks and their messages read.
//
//   [design]
//   method = "sobol"     # grid | sobol | saltelli | lhs | random | morris
//   samples = 256        # N
//   seed = 1             # scrambling, lhs, random and morris draws
//   scramble = false     # sobol, saltelli
//   levels = 4           # morris
//   [design.ranges]
//   "learning.alpha0" = { low = 0.05, high = 2.0, scale = "log" }
//
// A [sweep] next to it crosses with it: cell = sweep_cell · P + design point.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "engine/options.hpp"
#include "studies/config/design_points.hpp"
#include "studies/config/key_schema.hpp"

namespace hmco::config {

struct DesignFactor {
  std::string key;              // user path, e.g. "agents.machine.sigma"
  const KeySpec* spec = nullptr;  // nullptr in a study read without its scenario (study_shape.cpp)
  double low = 0, high = 1;
  bool log = false;             // scale = "log": uniform in log(value)
  bool integer = false;         // an integer key: the value rounded to the nearest (halves away from 0)
};

struct DesignConfig {
  DesignDraws draws;
  std::vector<DesignFactor> factors;  // in [design.ranges] key order
  std::int64_t points = 1;            // P per sweep cell
  std::string method_name() const;
};

// The [design] table checked against the scenario kind's keys and the sweep (`swept` = the [sweep]
// keys): nullopt without one. ConfigError naming the key and its allowed values for an unknown key
// or method, samples or levels out of range, a range that is not { low, high[, scale] } with
// low < high, a log scale with low <= 0, a key that is unknown, not numeric, not sweepable or also
// in [sweep], more than kMaxDesignFactors factors, or more points than limits::kMaxCells.
// `kind` = nullopt: a resolved config read without its scenario (keys taken as they are, integer
// keys known by their value in the config).
std::optional<DesignConfig> read_design(const toml::table& root, std::optional<ScenarioKind> kind,
                                        const std::vector<std::string>& swept);

// Writes the defaults of the keys the method uses (seed, scramble, levels, each range's scale) into
// the tree, so the resolved config states them.
void fill_design_defaults(toml::table& root, const DesignConfig& design);

// The design's value of every factor at every point, in the key's units: P values per factor.
// Integer keys hold TOML integers, the others floats.
std::vector<toml::array> design_values(const DesignConfig& design);

}  // namespace hmco::config
