#pragma once
// The scenario registry: one registration per scenario says everything the engine and the config
// layer know about it, so neither names a concrete scenario (EnvPool-style: one header, one
// registration per environment). A scenario is its files plus
//   const ScenarioKind kMine = register_scenario(&mine_registration);   // at namespace scope
// in one of them (tests/scenarios/gaussian_bandit.cpp is a complete small example). The
// built-in scenarios (engine/scenarios/<name>/) are listed in registry.cpp instead, because the
// linker drops an object file of a static library that nothing references.
//
// A scenario built outside the tree is a plugin instead (engine/scenarios/plugin.hpp): the program
// loads it before the registry's first read and registers it through try_register_scenario.
//
// Registration happens during static initialisation and records only the function; the registry
// calls every such function on its first read (after main has started, so a registration may use
// any other static data), and is read-only and safe to read from any thread after that.
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/option_groups.hpp"
#include "engine/rollout.hpp"
#include "engine/scenarios/config_values.hpp"
#include "engine/scenarios/lane_state.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/scenarios/scenario.hpp"

namespace hmco {

// Lanes per thread when neither the user nor a scenario asks for fewer (engine/runner.hpp).
inline constexpr int kDefaultLanesPerThread = 256;

// The range rule and config name of one learned parameter of an agent (ScenarioRegistration::param_rule):
// `range` in engine units, `name` as in `agents.<agent>.init.<name>`.
struct ParamRule {
  const Field* range = nullptr;
  std::string name;
};

struct ScenarioRegistration {
  // ---- Identity ----
  std::string_view name;            // scenario.kind in study and result files: a string literal, never changed
  std::string_view reference;       // where its model is written down, for `hmco keys` ("engine/MODEL.md §6.1")

  // ---- Engine ----
  // The scenario over a block of lanes shaped for the study (Lanes must outlive it).
  std::unique_ptr<Scenario> (*make)(Lanes* lanes) = nullptr;
  // Its per-run outputs (engine/scenarios/run_output.hpp): name, shape, units, long_name, how the
  // runner obtains each and for which cells it exists. The result file stores those some cell has.
  std::vector<RunOutput> outputs;
  // Rules of a cell beyond the shared ones (hmco::is_valid calls it last): the first violation.
  std::optional<OptionViolation> (*check)(const CellOptions& cell) = nullptr;
  // Rules of one agent (hmco::is_valid calls it before the agent's described rules); `key` is the
  // agent's key for the message ("agents.machine", hmco::agent_key).
  std::optional<OptionViolation> (*check_agent)(const CellOptions& cell, const AgentOptions& agent,
                                                const std::string& key) = nullptr;
  // The agent's learned parameters: how many its layout has (nullptr: its init's size), and the
  // range rule and config name of parameter h (nullptr: none, and its param_names[h]).
  std::size_t (*agent_params)(const AgentOptions& agent) = nullptr;
  ParamRule (*param_rule)(const AgentOptions& agent, std::size_t h) = nullptr;

  // ---- Options ----
  // Its options structs, each described field by field (engine/fields.hpp) and where the cell keeps
  // it (engine/option_groups.hpp): its keys, their ranges, defaults and meanings. In `hmco keys`,
  // `scenario.*` keys follow the shared scenario keys, `human.*` keys the [learning] keys,
  // `agents.*.init.*` / `.bounds.*` keys the shared agent keys and other `agents.*` keys precede them.
  std::vector<OptionsGroup> options;
  // Its defaults of shared options where they are not the structs' initialisers (a longer
  // horizon): applied to a default cell and agent (hmco::default_cell, default_agent).
  void (*defaults)(CellOptions* cell, AgentOptions* agent) = nullptr;

  // ---- Config ----
  // config → engine options: the scenario's structs into the cell (ConfigValues::read), and the
  // agent `prefix` ("agents.machine") into its parameter layout (policy, init, box, names and
  // units). Throw OptionError for a broken study-file rule.
  void (*build)(const ConfigValues& config, CellOptions* cell) = nullptr;
  void (*build_agent)(const ConfigValues& config, const std::string& prefix, AgentOptions* agent) = nullptr;
  // Study-file rules the engine cannot see (before defaults are filled; `agents` are the prefixes).
  std::optional<OptionViolation> (*check_config)(const ConfigValues& config,
                                                 std::span<const std::string> agents) = nullptr;
  // Defaults that follow other keys, filled unless their source key is in `swept` (then per cell).
  void (*derive_defaults)(ConfigValues& config, const std::set<std::string>& swept) = nullptr;

  // ---- Rollout ----
  // `hmco simulate`: a deterministic rollout of `cell` for `steps` steps with the learned parameters
  // `theta` (the study's `param` layout), no exploration and no noise; from the start angle `start`
  // (`--angle0`, within scenario.angle0's range) or, without it, the cell's own start. nullptr: the
  // scenario has no deterministic time response.
  Rollout (*rollout)(const CellOptions& cell, const std::vector<double>& theta, int steps,
                     std::optional<double> start) = nullptr;

  // ---- Resources ----
  // What make() allocates for a block shaped by `first` (the study's first cell), for `hmco plan`
  // (studies/cli/resource_bounds.cpp adds each allocation's malloc overhead): its per-lane state's
  // table (engine/scenarios/lane_state.hpp, lane_state_memory) and what else it allocates. Every
  // scenario must say.
  ScenarioMemory (*memory)(const CellOptions& first) = nullptr;
  // Lanes per thread it runs best with for `cell` when none are asked for (default_lanes_per_thread,
  // engine/runner.hpp, takes the fewest over a study's cells; at most kDefaultLanesPerThread).
  // nullptr: kDefaultLanesPerThread.
  int (*preferred_lanes)(const CellOptions& cell) = nullptr;
};

// Adds the scenario that `describe` returns; returns its kind (the built-ins first, in registry.cpp's
// order, later registrations get the next values). Aborts when called
// after the registry was first read, and (on that read) on a name registered twice.
ScenarioKind register_scenario(ScenarioRegistration (*describe)());

// register_scenario for a plugin loader (studies/cli/plugins.hpp), which must not abort: "" and
// *kind set on success, else why not — the registry has already been read, the scenario has no
// name, or its name is taken (the taken name's registration is not called again on the first read).
std::string try_register_scenario(ScenarioRegistration (*describe)(), ScenarioKind* kind);

// Every registered scenario, indexed by its kind's value.
std::span<const ScenarioRegistration> scenarios();
// The registration of `kind`, or nullptr for a value nothing registered.
const ScenarioRegistration* find_scenario(ScenarioKind kind);

}  // namespace hmco
