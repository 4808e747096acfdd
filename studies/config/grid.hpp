#pragma once
// Sweep grid expansion: the cartesian product of the [sweep] axes (first axis slowest, last
// fastest), one resolved and checked CellOptions per cell, and each axis' result-file variable.
#include <atomic>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "engine/limits.hpp"
#include "engine/study.hpp"
#include "studies/config/design_config.hpp"
#include "studies/config/validate.hpp"

namespace hmco::config {

inline constexpr std::int64_t kMaxCells = limits::kMaxCells;

// Result-file variable of each axis: the key without its section ("scenario.twist_deg" →
// "twist_deg", "agents.machine.sigma" → "machine_sigma"), or the whole path with '_' when that
// collides with a reserved result name or another axis ("learning.update" → "learning_update").
std::vector<std::string> axis_variables(const std::vector<AxisDef>& axes);

// The number of cells the axes expand to, times the design's `points` per sweep cell;
// ConfigError("sweep") beyond kMaxCells (counted before anything is expanded, with the product kept
// below the limit so it cannot overflow).
std::int64_t grid_cells(const std::vector<AxisDef>& axes, std::int64_t points = 1);

// Fills study->axes, cell_index, cells (and design) from the defaults-filled `base` tree: the sweep
// axes, then the design's factors (`design` may be null), cell = sweep_cell · P + design point. A cell
// that breaks a cross-field rule throws ConfigError naming the cell's axis values. Linear in the
// cells: each cell is built from a copy of `base` without its [sweep] and [design] tables. When
// `stop` becomes true (a signal), throws LoadInterrupted (study_loader.hpp) between cells.
void expand_grid(const toml::table& base, ScenarioKind kind, const std::vector<AxisDef>& axes,
                 const DesignConfig* design, Study* study, const std::atomic<bool>* stop = nullptr);

// The StudyDesign (engine/study.hpp) the Study keeps of `design`, its factors from axis `first_factor` on.
StudyDesign study_design(const DesignConfig& design, std::size_t first_factor);

}  // namespace hmco::config
