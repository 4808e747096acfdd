#pragma once
// One fully resolved study tree (defaults filled, sweep values applied) → the engine's typed
// CellOptions, checked by hmco::is_valid (engine/options.hpp): the rules that involve several keys
// (n_min ≤ n_max, init within bounds, …) are the engine's, the same ones run_study applies. The
// shared structs are read here by their descriptions (engine/option_fields.cpp), the scenario's
// structs and each agent's parameter layout by the scenario's registration (ScenarioRegistration::
// build / build_agent). Degrees become radians on the way; nothing downstream sees a `*_deg` value.
#include <toml++/toml.h>

#include "engine/options.hpp"

namespace hmco::config {

using hmco::kMaxNaturalParams;  // defined with the rules, in engine/options.hpp
using hmco::kMaxParams;

// Throws ConfigError for a violated cross-field constraint (hmco::find_violation), naming the key.
CellOptions build_cell(const toml::table& cell, ScenarioKind kind);

}  // namespace hmco::config
