#pragma once
// The Python exceptions of hmco (analysis/python/hmco/errors.py), raised from C++: the classes live
// in Python so that `import hmco` and `except hmco.ConfigError` work without this module built.
#include <pybind11/pybind11.h>

#include <string>

#include "studies/config/config_error.hpp"

namespace hmco::python {

// Sets hmco.errors.ConfigError(what, key) as the Python error and throws error_already_set.
[[noreturn]] void raise_config_error(const config::ConfigError& e);
// Sets hmco.errors.UsageError(message) as the Python error and throws error_already_set.
[[noreturn]] void raise_usage_error(const std::string& message);
// Sets hmco.errors.FormatError(message) (a result file hmco.load refuses) and throws error_already_set.
[[noreturn]] void raise_format_error(const std::string& message);

}  // namespace hmco::python
