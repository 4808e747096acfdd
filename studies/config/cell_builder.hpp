#pragma once
// One fully resolved study tree (defaults filled, sweep values applied) → the engine's typed
// CellOptions, with the checks that involve several keys (n_min ≤ n_max, init within bounds, …).
// Degrees become radians here; nothing downstream sees a `*_deg` value.
#include <toml++/toml.h>

#include "engine/options.hpp"

namespace hmco::config {

inline constexpr int kMaxParams = 4096;         // total learned parameters of a cell
inline constexpr int kMaxNaturalParams = 256;   // natural update factorises an H×H Fisher per update

// Throws ConfigError for a violated cross-field constraint, naming the keys involved.
CellOptions build_cell(const toml::table& cell, ScenarioKind kind);

}  // namespace hmco::config
