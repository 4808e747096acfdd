#include "engine/scenarios/run_output.hpp"

#include <algorithm>

#include "engine/scenarios/registry.hpp"
#include "engine/study.hpp"

namespace hmco {

std::string run_outputs_problem(const std::vector<RunOutput>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const RunOutput& o = outputs[i];
    const std::string who = "output " + std::to_string(i) + " ('" + std::string(o.name) + "')";
    if (o.name.empty()) return who + " has no name";
    for (std::size_t j = 0; j < i; ++j)
      if (outputs[j].name == o.name) return who + " is declared twice";
    if (o.slot < 0) return who + ": slot " + std::to_string(o.slot) + ", allowed >= 0";
    if (o.source == OutputSource::kStepMean && o.shape != OutputShape::kUpdate)
      return who + ": a loop mean of a per-step quantity is per update (OutputShape::kUpdate)";
  }
  return "";
}

std::vector<const RunOutput*> study_run_outputs(const Study& study) {
  std::vector<const RunOutput*> out;
  if (study.cells.empty() || study.unregistered_outputs) return out;
  const ScenarioRegistration* reg = find_scenario(study.cells.front().scenario);
  if (reg == nullptr) return out;
  for (const RunOutput& o : reg->outputs)
    if (o.present == nullptr ||
        std::any_of(study.cells.begin(), study.cells.end(), [&](const CellOptions& c) { return o.present(c); }))
      out.push_back(&o);
  return out;
}

OutputColumn output_column(const RunOutput& o) {
  return {std::string(o.name), o.shape == OutputShape::kUpdate, std::string(o.units), std::string(o.long_name)};
}

std::vector<OutputColumn> study_output_columns(const Study& study) {
  if (study.unregistered_outputs) return *study.unregistered_outputs;
  std::vector<OutputColumn> out;
  for (const RunOutput* o : study_run_outputs(study)) out.push_back(output_column(*o));
  return out;
}

int output_index(const Study& study, std::string_view name) {
  const std::vector<const RunOutput*> all = study_run_outputs(study);
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i]->name == name) return static_cast<int>(i);
  return -1;
}

int step_output_slots(const std::vector<RunOutput>& outputs) {
  int n = 0;
  for (const RunOutput& o : outputs)
    if (o.source == OutputSource::kStepMean) n = std::max(n, o.slot + 1);
  return n;
}

}  // namespace hmco
