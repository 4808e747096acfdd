#include "studies/cli/stored_study.hpp"

#include <toml++/toml.h>

#include "analysis/results/result_reader.hpp"
#include "engine/scenarios/registry.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/study_shape.hpp"

namespace hmco::cli {
namespace {

// The config names a scenario, and not one registered in this process.
bool unregistered_scenario(const std::string& config_toml, const std::string& path) {
  try {
    const toml::table root = config::parse_toml(config_toml, path);
    const toml::node* kind = root.at_path("scenario.kind").node();
    ScenarioKind registered{};
    return kind != nullptr && kind->is_string() && !parse(kind->as_string()->get(), &registered);
  } catch (const config::ConfigError&) {
    return false;
  }
}

}  // namespace

Study stored_study(const std::string& config_toml, const std::string& path, const char* holder,
                   const ParamLayout* params) {
  const std::string prefix = path + ": the study config stored in the " + holder + " does not load: ";
  try {
    return config::load_study_text(config_toml, {}, path);
  } catch (const config::ConfigError& e) {
    if (params == nullptr || !unregistered_scenario(config_toml, path)) throw results::FormatError(prefix + e.what());
  }
  try {  // a scenario this process does not have: its shape, without its code
    Study s = config::study_shape(config_toml, params->names, params->units, path);
    s.unregistered_outputs = params->outputs;  // its declared outputs, as the file describes them
    return s;
  } catch (const config::ConfigError& e) {
    throw results::FormatError(prefix + e.what() + " (its scenario is not loaded: read as a study of an unknown scenario)");
  }
}

}  // namespace hmco::cli
