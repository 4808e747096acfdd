#pragma once
// The example scenario of examples/scenarios/reach linked into a test program (reach_linked.cpp
// registers it at static initialisation, as a scenario compiled into hmco would be), and the
// study of its folder with a few overrides.
#include <string>
#include <vector>

#include "examples/scenarios/reach/reach.hpp"

namespace hmco::testing {

extern const ScenarioKind kReach;

// examples/scenarios/reach/reach.toml with `overrides` (--set key=value).
Study reach_study(const std::vector<std::string>& overrides = {});

}  // namespace hmco::testing
