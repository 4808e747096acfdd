#include "tests/plugins/reach_linked.hpp"

#include "studies/config/study_loader.hpp"
#include "tests/test_paths.hpp"

namespace hmco::testing {

const ScenarioKind kReach = register_scenario(&reach::reach_registration);

Study reach_study(const std::vector<std::string>& overrides) {
  return config::load_study_file(std::string(hmco::test::source_dir()) + "/examples/scenarios/reach/reach.toml",
                                 overrides);
}

}  // namespace hmco::testing
