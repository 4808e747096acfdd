#pragma once
// The result file's per-run variables (analysis/results/schema.hpp) as Python rows, so that hmco.io's
// table (analysis/python/hmco/_run_schema.py) is generated from the C++ one, not retyped.
#include <pybind11/pybind11.h>

namespace hmco::python {

// [{name, h5_name, dims, kind ("i"/"f"), size (bytes), fill (None, -1 or NaN), optional, long_name,
//   units}] in schema order.
pybind11::list run_variables();
// The built-in scenarios' outputs that a schema-2 file held under another name (RunOutput::schema2_name).
pybind11::list schema2_outputs();
// The variables over `cell` a precision study's file adds (analysis/results/schema.hpp).
pybind11::tuple precision_cell_variables();

}  // namespace hmco::python
