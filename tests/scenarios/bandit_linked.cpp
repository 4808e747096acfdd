// The bandit linked into a test program: registered at static initialisation, as a scenario
// compiled into hmco itself would be (engine/scenarios/registry.hpp).
#include "tests/scenarios/gaussian_bandit.hpp"

namespace hmco::testing {

const ScenarioKind kBandit = register_scenario(&bandit_registration);

}  // namespace hmco::testing
