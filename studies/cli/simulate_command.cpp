// `hmco simulate`: a deterministic rollout (no exploration, no human noise) of a study's cell with
// given learned parameters, for time-response figures (thesis Figs. 5.13, 5.19): the columns the
// cell's scenario gives (ScenarioRegistration::rollout). CSV to stdout or -o FILE
// (.csv or .h5, analysis/results/rollout_file.hpp). The output is claimed before any work
// (analysis/results/output_claim.hpp: a directory, a missing directory, a too-long name, the study
// file itself, another output's working file, an existing file without --overwrite are refused,
// exit 2); the file appears only complete (written as OUT.building, then published atomically).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/rollout_file.hpp"
#include "engine/scenarios/registry.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/cli_numbers.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

// "kd=6.32" or "machine.kd=6.32" → column of the cell's parameter layout. The value must be finite
// and inside the parameter's box (agents.<name>.bounds.<gain> when the config has one) and the
// range of agents.<name>.init.<gain>, so a rollout never starts from gains a run could not have.
bool assign_param(const CellOptions& cell, const std::string& text, std::vector<double>* theta, std::string* error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    *error = "--param " + config::shown(text) + ": expected NAME=VALUE (e.g. kd=6.32)";
    return false;
  }
  const std::string name = text.substr(0, eq);
  struct Param {
    const AgentOptions* agent;
    std::size_t j;  // index within the agent
  };
  std::vector<Param> params;
  std::vector<std::string> names;
  for (const AgentOptions& a : cell.agents)
    for (std::size_t j = 0; j < a.param_names.size(); ++j) {
      params.push_back({&a, j});
      names.push_back(a.name + "." + a.param_names[j]);
    }
  int found = -1, matches = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name || params[i].agent->param_names[params[i].j] == name) {
      found = static_cast<int>(i);
      ++matches;
    }
  }
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  if (matches != 1) {
    *error = "--param " + config::shown(name) + (matches == 0 ? " is not a learned parameter" : " is ambiguous") +
             "; parameters: " + known;
    return false;
  }
  const Param& p = params[static_cast<std::size_t>(found)];
  const std::string gain = p.agent->param_names[p.j];
  const std::string prefix = "agents." + p.agent->name;
  const config::KeySpec* init_spec = config::find_key("agents.*.init." + gain, cell.scenario);
  double lo = init_spec ? init_spec->lo : -config::kInf, hi = init_spec ? init_spec->hi : config::kInf;
  std::string source = "the range of " + prefix + ".init." + gain;
  const double box_lo = p.agent->lower[p.j], box_hi = p.agent->upper[p.j];
  if (box_lo > -config::kInf || box_hi < config::kInf) {
    lo = std::max(lo, box_lo);
    hi = std::min(hi, box_hi);
    source = prefix + ".bounds." + gain + " within " + source;
  }
  const std::string range = config::interval_text(lo, hi, false, false) + " (" + source + ")";
  double value = 0;
  *error = config::parse_number_arg("--param " + config::shown(name) + " =", text.substr(eq + 1), lo, hi, false,
                                    false, &value, range);
  if (!error->empty()) return false;
  (*theta)[static_cast<std::size_t>(found)] = value;
  return true;
}

}  // namespace

int simulate_command(const SimulateArgs& args) {
  std::unique_ptr<results::OutputClaim> claim;
  if (args.output) {
    try {
      claim = std::make_unique<results::OutputClaim>(results::OutputRequest{
          *args.output, "-o", {{args.study_path, "the study file itself"}}, args.overwrite, ""});
    } catch (const results::UsageError& e) {
      std::fprintf(stderr, "hmco simulate: %s\n", e.what());
      return kExitUsage;
    }
  }
  Study study;
  try {
    study = config::load_study_file(args.study_path, args.overrides);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "hmco simulate: %s\n", e.what());
    return kExitUsage;
  }
  if (args.cell < 0 || args.cell >= static_cast<int>(study.cells.size())) {
    std::fprintf(stderr, "hmco simulate: --cell %d is out of range: allowed [0, %zu] (the study's cells)\n", args.cell,
                 study.cells.size() - 1);
    return kExitUsage;
  }
  const CellOptions& cell = study.cells[args.cell];
  const ScenarioRegistration* scenario = find_scenario(cell.scenario);
  if (!scenario || !scenario->rollout) {
    std::string with;
    for (const ScenarioRegistration& r : scenarios())
      if (r.rollout) with += (with.empty() ? "\"" : ", \"") + std::string(r.name) + "\"";
    std::fprintf(stderr, "hmco simulate: scenario \"%s\" has no deterministic time response (scenarios with one: %s)\n",
                 scenario ? std::string(scenario->name).c_str() : "?", with.c_str());
    return kExitUsage;
  }
  std::vector<double> theta;
  for (const AgentOptions& a : cell.agents) theta.insert(theta.end(), a.init.begin(), a.init.end());
  for (const std::string& p : args.params) {
    std::string error;
    if (!assign_param(cell, p, &theta, &error)) {
      std::fprintf(stderr, "hmco simulate: %s\n", error.c_str());
      return kExitUsage;
    }
  }
  const int steps = args.steps > 0 ? args.steps : cell.learning.horizon;
  const Rollout rollout =
      scenario->rollout(cell, theta, steps, args.angle0_set ? std::optional<double>(args.angle0) : std::nullopt);
  if (!claim) {
    errno = 0;
    if (!results::write_rollout_csv(stdout, rollout)) {
      if (errno == EPIPE) return kExitOk;  // the reader closed the pipe (`| head`): it wanted no more
      std::fprintf(stderr, "hmco simulate: cannot write the CSV to stdout%s\n",
                   errno ? (std::string(": ") + std::strerror(errno)).c_str() : "");
      return kExitFailure;
    }
    return kExitOk;
  }
  try {
    results::write_rollout_file(*claim, rollout);
  } catch (const results::UsageError& e) {  // the output appeared since the claim looked
    std::fprintf(stderr, "hmco simulate: %s\n", e.what());
    return kExitUsage;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "hmco simulate: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace hmco::cli
