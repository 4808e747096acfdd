#pragma once
// The design stored in a result file (analysis/results/FORMAT.md, designs): root attributes
// design_method, design_factors, design_samples, design_levels (morris) and the per-cell variables
// design_point and one per factor (a float64 over `cell`, like a sweep axis).
#include <string>

#include "analysis/results/result_reader.hpp"
#include "analysis/sensitivity/design_indices.hpp"

namespace hmco::sensitivity {

// Reads the design of `file` (already read and checked by read_results from file.path). libhdf5
// parses the file: call it where read_results may be called (a reader process). Throws DesignError
// when the file has no design ("made without a [design] table") or a design attribute or variable
// is missing or of the wrong shape.
Design read_design(const results::ResultFile& file);

}  // namespace hmco::sensitivity
