#include "engine/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/option_groups.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco {

namespace {

// ---- Messages -----------------------------------------------------------------------------------

// The range in engine units: bound × to_engine, the same product the config layer forms, so every
// value the config accepted is accepted here.
bool in_range(const Field& f, double engine_value) {
  const double k = f.to_engine();
  if (k == 1.0) return f.range.contains(engine_value);
  return Interval{f.range.lo * k, f.range.hi * k, f.range.lo_open, f.range.hi_open}.contains(engine_value);
}


std::string choices_text(std::span<const EnumChoice> choices) {
  std::string out;
  for (const EnumChoice& c : choices) out += (out.empty() ? "" : ", ") + quoted(c.name);
  return out;
}


// An enum value as the message shows it: its name, or the integer of a value outside the table.
std::string enum_text(const Field& f, std::int64_t value) {
  const std::string_view name = f.name_of(value);
  return name.empty() ? std::to_string(static_cast<long long>(value)) : quoted(name);
}

using Result = std::optional<OptionViolation>;

Result violation(std::string key, std::string message) { return OptionViolation{std::move(key), std::move(message)}; }

// Where a field lives: a cell key, or below an agent. Keys are built only for a violation, so a
// valid cell costs no allocation (run_study checks up to 10^6 cells).
struct Where {
  const AgentOptions* agent = nullptr;
  std::size_t index = 0;

  // `tail` is the whole key of a cell field ("learning.gamma") or the part after the agent
  // (".sigma", or "agents.*.sigma" with its "agents.*" dropped).
  std::string key(std::string_view tail) const {
    if (!agent) return std::string(tail);
    if (tail.substr(0, 8) == "agents.*") tail.remove_prefix(8);
    return agent_key(*agent, index) + std::string(tail);
  }
};

Result check_range(const Where& where, std::string_view tail, double engine_value, const Field& f) {
  return range_violation(where.key(tail), engine_value, f);
}

// The rule a description states for one field: numbers within the range, enums among the allowed
// values. A pair's rule involves other fields (start inside the screen, lo ≤ hi): its owner's.
Result check_field(const Where& where, const Field& f, const void* options) {
  switch (f.type) {
    case FieldType::kFloat:
    case FieldType::kInt:
      return check_range(where, f.key, field_number(f.get(options)), f);
    case FieldType::kEnum: {
      const std::int64_t value = std::get<std::int64_t>(f.get(options));
      if (f.allows(value)) return std::nullopt;
      const std::string key = where.key(f.key);
      return violation(key, key + " = " + enum_text(f, value) + " is not an allowed value: allowed " +
                                choices_text(f.allowed));
    }
    default:
      return std::nullopt;
  }
}

// Every described rule of the groups the cell keeps, in description order: the cell's groups, or
// (with `agent`) the agent's.
Result check_groups(std::span<const OptionsGroup> groups, const CellOptions& c, const AgentOptions* agent,
                    const Where& where) {
  static const AgentOptions kNoAgent;
  for (const OptionsGroup& g : groups) {
    if (!g.kept || g.per_agent != (agent != nullptr)) continue;
    const void* options = g.in(c, agent ? *agent : kNoAgent);
    for (const Field& f : g.fields)
      if (auto v = check_field(where, f, options)) return v;
  }
  return std::nullopt;
}

// The groups of the cell's registration (none for an unregistered kind).
std::span<const OptionsGroup> registered_options(const CellOptions& c) {
  const ScenarioRegistration* r = find_scenario(c.scenario);
  return r ? std::span<const OptionsGroup>(r->options) : std::span<const OptionsGroup>();
}

// ---- The rules, by section ----------------------------------------------------------------------

Result check_scenario(const CellOptions& c) {
  const Where cell;
  if (auto v = check_groups(shared_options(), c, nullptr, cell)) return v;  // scenario.kind first
  if (auto v = check_groups(registered_options(c), c, nullptr, cell)) return v;
  return std::nullopt;
}

Result check_learning(const LearningOptions& l) {
  if (l.n_min > l.n_max) {
    static const Field& n_min = *learning_fields().find("learning.n_min");
    return violation("learning.n_min", "learning.n_min = " + std::to_string(l.n_min) + " exceeds learning.n_max = " +
                                           std::to_string(l.n_max) + ": allowed n_min in " + option_lower_end(n_min) +
                                           ", n_max]");
  }
  return std::nullopt;
}

// The number of learned parameters of the agent: its registration's count of its layout, else its init's.
std::size_t agent_params(const ScenarioRegistration* r, const AgentOptions& a) {
  return r && r->agent_params ? r->agent_params(a) : a.init.size();
}

Result check_agent(const CellOptions& c, const AgentOptions& a, std::size_t index) {
  const Where where{&a, index};
  const ScenarioRegistration* r = find_scenario(c.scenario);
  if (r && r->check_agent)
    if (auto v = r->check_agent(c, a, agent_key(a, index))) return v;
  if (auto v = check_groups(shared_options(), c, &a, where)) return v;
  if (auto v = check_groups(registered_options(c), c, &a, where)) return v;
  if (a.sigma_min > a.sigma) {
    static const Field& sigma = *agent_fields().find("agents.*.sigma");
    static const Field& sigma_min = *agent_fields().find("agents.*.sigma_min");
    const std::string prefix = agent_key(a, index);
    return violation(prefix + ".sigma_min", prefix + ".sigma_min = " + option_value_text(a.sigma_min, sigma_min) +
                                                " exceeds " + prefix + ".sigma = " + option_value_text(a.sigma, sigma) +
                                                ": allowed " + option_lower_end(sigma_min) + ", sigma]");
  }

  // The parameter layout: one init, box, name and unit per parameter of the family.
  const std::size_t params = agent_params(r, a);
  if (a.init.size() != params) {
    const std::string key = where.key(".init");
    return violation(key, key + " has " + std::to_string(a.init.size()) + " values: the " +
                              std::string(to_string(a.policy)) + " policy of this agent has " +
                              std::to_string(params) + " parameters");
  }
  if (a.lower.size() != params || a.upper.size() != params) {
    const std::string key = where.key(".bounds");
    return violation(key, key + " has " + std::to_string(a.lower.size()) + " lower and " +
                              std::to_string(a.upper.size()) + " upper bounds for " + std::to_string(params) +
                              " parameters: allowed one box per parameter (±inf = none)");
  }
  if (a.param_names.size() != params || a.param_units.size() != params) {
    const std::string key = where.key(".param_names");
    return violation(key, key + " has " + std::to_string(a.param_names.size()) + " names and " +
                              std::to_string(a.param_units.size()) + " units for " + std::to_string(params) +
                              " parameters (hmco::describe_parameters fills them)");
  }
  for (std::size_t h = 0; h < params; ++h) {
    const double init = a.init[h], lo = a.lower[h], hi = a.upper[h];
    // The registration's range rule and config name of the parameter, else none and its param_name;
    // the box is shared.
    static const Field unbounded = [] {
      Field f;
      f.key = "agents.*.init";
      return f;
    }();
    const ParamRule rule = r && r->param_rule ? r->param_rule(a, h) : ParamRule{&unbounded, a.param_names[h]};
    const Field& range = *rule.range;
    const bool box_ok = lo <= hi;  // false for NaN too
    if (in_range(range, init) && box_ok && init >= lo && init <= hi) continue;
    if (auto v = check_range(where, ".init." + rule.name, init, range)) return v;
    const std::string bounds = where.key(".bounds." + rule.name);
    if (!box_ok) {
      return violation(bounds, bounds + " = " + option_pair_text(lo, hi, range) +
                                   " has lo > hi: allowed [lo, hi], lo ≤ hi (±inf allowed)");
    }
    const std::string key = where.key(".init." + rule.name);
    return violation(key, key + " = " + option_value_text(init, range) + " lies outside " + bounds + " = " +
                              option_pair_text(lo, hi, range) + ": allowed init within the bounds");
  }
  return std::nullopt;
}

}  // namespace

std::string option_value_text(double engine_value, const Field& f) {
  if (f.type == FieldType::kInt) return std::to_string(static_cast<long long>(engine_value));
  const double k = f.to_engine();
  double x = engine_value / k;
  if (k != 1.0 && std::isfinite(x)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", x);
    x = std::strtod(buf, nullptr);
  }
  return float_literal(x);
}

std::string option_pair_text(double a, double b, const Field& f) {
  std::string out = "[";
  out += option_value_text(a, f);
  out += ", ";
  out += option_value_text(b, f);
  out += ']';
  return out;
}

std::string option_lower_end(const Field& f) {
  std::string out = f.range.lo_open || std::isinf(f.range.lo) ? "(" : "[";
  out += bound_text(f.range.lo);
  return out;
}

std::optional<OptionViolation> range_violation(const std::string& key, double engine_value, const Field& f) {
  if (in_range(f, engine_value)) return std::nullopt;
  return violation(key, key + " = " + option_value_text(engine_value, f) + " is out of range: allowed " +
                            interval_text(f.range));
}

std::string agent_key(const AgentOptions& a, std::size_t index) {
  return a.name.empty() ? "agents[" + std::to_string(index) + "]" : "agents." + a.name;
}

std::optional<OptionViolation> find_violation(const CellOptions& c) {
  if (auto v = check_scenario(c)) return v;
  if (auto v = check_learning(c.learning)) return v;
  if (c.agents.empty()) return violation("agents", "agents is empty: allowed at least one agent");
  if (c.agents.size() > static_cast<std::size_t>(kMaxAgents))
    return violation("agents", "agents: " + std::to_string(c.agents.size()) + " agents: allowed at most " +
                                   std::to_string(kMaxAgents));
  for (std::size_t i = 0; i < c.agents.size(); ++i)
    if (auto v = check_agent(c, c.agents[i], i)) return v;
  const int params = total_params(c);
  if (params > kMaxParams) {
    return violation("agents", "agents: " + std::to_string(params) + " learned parameters in total: allowed at most " +
                                   std::to_string(kMaxParams));
  }
  if (c.learning.update == UpdateRule::kNatural && params > kMaxNaturalParams) {
    std::string other_rules;
    for (const EnumName<UpdateRule>& n : kUpdateRuleNames)
      if (n.value != UpdateRule::kNatural) other_rules += (other_rules.empty() ? "" : ", ") + quoted(n.name);
    return violation("learning.update", "learning.update = " + quoted(to_string(UpdateRule::kNatural)) +
                                            " needs at most " + std::to_string(kMaxNaturalParams) +
                                            " parameters in total, this study has " + std::to_string(params) +
                                            ": allowed " + other_rules + " here");
  }
  if (const ScenarioRegistration* r = find_scenario(c.scenario); r && r->check) return r->check(c);
  return std::nullopt;
}

bool is_valid(const CellOptions& options, std::string* why) {
  const std::optional<OptionViolation> v = find_violation(options);
  if (v && why) *why = v->message;
  return !v;
}

}  // namespace hmco
