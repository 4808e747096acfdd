// The bandit as a plugin (engine/scenarios/plugin.hpp): libhmco_bandit.so, which `hmco --plugin`
// loads and registers; tests/plugins runs it through hmco run, summarize and hmco.load.
#include "engine/scenarios/plugin.hpp"
#include "tests/scenarios/gaussian_bandit.hpp"

HMCO_PLUGIN(hmco::testing::bandit_registration);
