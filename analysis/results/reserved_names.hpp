#pragma once
// The names the result file uses for its own dimensions and variables, taken from the schema's
// tables (schema.hpp), so a new per-run variable is reserved the moment it has its row. A study's
// sweep-axis variable must use none of them: the writer and the reader refuse such a file, and the
// config layer (studies/config/grid.cpp) names a clashing axis by its whole key instead.
// Header-only and constexpr on purpose: hmco_config does not link hmco_results (nor HDF5), and
// schema.hpp, which this builds on, needs nothing but the standard library for its tables.
#include <array>
#include <string_view>

#include "analysis/results/schema.hpp"

namespace hmco::results {

// Every dimension, every per-run variable (its name and its HDF5 dataset name), the string
// variables, design_point and the precision study's cell variables. Names may repeat (most variables have name == h5_name).
inline constexpr auto kReservedNames = [] {
  std::array<std::string_view, kNumDims + 2 * kNumRunVars + 4 + std::size(kPrecisionCellVariables)> names{};
  std::size_t n = 0;
  for (std::string_view d : kDimNames) names[n++] = d;
  for (const RunVariable& v : kRunVariables) {
    names[n++] = v.name;
    names[n++] = v.h5_name;
  }
  for (std::string_view s : {kParamName, kParamUnits, kAgentName, kDesignPoint}) names[n++] = s;
  for (std::string_view s : kPrecisionCellVariables) names[n++] = s;
  return names;
}();

// True if `name` is taken by the schema: one of kReservedNames, or NetCDF-4's `_nc4_non_coord_` prefix.
constexpr bool is_reserved_name(std::string_view name) {
  for (std::string_view reserved : kReservedNames)
    if (name == reserved) return true;
  return name.starts_with(kNonCoordPrefix);
}

}  // namespace hmco::results
