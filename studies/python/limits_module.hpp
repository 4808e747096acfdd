#pragma once
// The text of analysis/python/hmco/limits.py, generated from the study limits (engine/limits.hpp):
// hmco.load must check them without the native module, so the package carries them as a generated
// file, and tests/python/test_limits.py requires it to equal this text (hmco._core.limits_module()).
#include <string>

namespace hmco::python {

std::string limits_module_text();

}  // namespace hmco::python
