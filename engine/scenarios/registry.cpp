#include "engine/scenarios/registry.hpp"

#include <cstdio>
#include <cstdlib>

namespace hmco {

// The built-in scenarios, defined next to their code (engine/scenarios/<name>_registration.cpp).
ScenarioRegistration joystick_registration();
ScenarioRegistration seesaw_registration();

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "hmco: scenario registry: %s\n", what.c_str());
  std::abort();
}

// What static initialisers have registered: only function pointers, so registering touches no other
// file's static data (whose initialisation order is unspecified). Kinds are the indices.
struct Pending {
  std::vector<ScenarioRegistration (*)()> describe{&joystick_registration,   // ScenarioKind::kJoystick
                                                   &seesaw_registration};    // ScenarioKind::kSeesaw
  bool sealed = false;                                                       // the registry has been read
};

Pending& pending() {
  static Pending p;
  return p;
}

// The registrations, built on first read (thread-safe: a function-local static).
struct Registry {
  std::vector<ScenarioRegistration> entries;  // indexed by kind
  std::vector<EnumName<ScenarioKind>> names;  // the ScenarioKind name table
};

const Registry& registry() {
  static const Registry r = [] {
    Pending& p = pending();
    p.sealed = true;
    Registry out;
    for (std::size_t i = 0; i < p.describe.size(); ++i) {
      ScenarioRegistration reg = p.describe[i]();
      const auto kind = static_cast<ScenarioKind>(i);
      for (const EnumName<ScenarioKind>& n : out.names)
        if (n.name == reg.name) fail("scenario \"" + std::string(reg.name) + "\" registered twice");
      if (const std::string problem = run_outputs_problem(reg.outputs); !problem.empty())
        fail("scenario \"" + std::string(reg.name) + "\": " + problem);
      out.names.push_back({kind, reg.name});
      out.entries.push_back(std::move(reg));
    }
    return out;
  }();
  return r;
}

}  // namespace

std::string try_register_scenario(ScenarioRegistration (*describe)(), ScenarioKind* kind) {
  Pending& p = pending();
  if (p.sealed) return "the scenario registry has already been read in this process";
  const std::string name(describe().name);
  if (name.empty()) return "its registration has no name";
  if (const std::string problem = run_outputs_problem(describe().outputs); !problem.empty())
    return "its per-run outputs: " + problem;
  for (ScenarioRegistration (*other)() : p.describe)
    if (other().name == name) return "a scenario named \"" + name + "\" is already registered";
  p.describe.push_back(describe);
  *kind = static_cast<ScenarioKind>(p.describe.size() - 1);
  return "";
}

ScenarioKind register_scenario(ScenarioRegistration (*describe)()) {
  Pending& p = pending();
  if (p.sealed) fail("a scenario registered after the registry was first read (register at namespace scope)");
  p.describe.push_back(describe);
  return static_cast<ScenarioKind>(p.describe.size() - 1);
}

std::span<const ScenarioRegistration> scenarios() { return registry().entries; }

const ScenarioRegistration* find_scenario(ScenarioKind kind) {
  const std::span<const ScenarioRegistration> all = scenarios();
  const auto i = static_cast<std::size_t>(kind);
  return static_cast<int>(kind) >= 0 && i < all.size() ? &all[i] : nullptr;
}

std::span<const EnumName<ScenarioKind>> enum_names(ScenarioKind) { return registry().names; }

std::unique_ptr<Scenario> make_scenario(ScenarioKind kind, Lanes* lanes) {
  const ScenarioRegistration* r = find_scenario(kind);
  if (!r || !r->make) throw std::invalid_argument("make_scenario: unknown scenario kind");
  return r->make(lanes);
}

}  // namespace hmco
