#pragma once
// hmco._core.design_indices: the sensitivity estimators of analysis/sensitivity (design_indices.hpp)
// for hmco.sensitivity (analysis/python/hmco/sensitivity.py), so Python and `hmco sensitivity` share
// one implementation.
#include <pybind11/pybind11.h>

namespace hmco::python {

void add_sensitivity(pybind11::module_& m);

}  // namespace hmco::python
