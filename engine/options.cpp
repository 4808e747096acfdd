#include "engine/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/option_groups.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco {

namespace {

// ---- Messages -----------------------------------------------------------------------------------

// The field of `key` in a cell of `kind`: the rules below name keys of the built-in scenarios, whose
// registrations describe them, so a missing one is a programming error.
const Field& field_of(ScenarioKind kind, std::string_view key) {
  const Field* f = find_field(kind, key);
  if (!f) std::abort();
  return *f;
}

// An engine value in the units of its config key. Degrees come back from radians with 15
// significant digits, so 20° shows as 20.0, not 19.999999999999996.
std::string value_text(double engine_value, const Field& f) {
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

// The range in engine units: bound × to_engine, the same product the config layer forms, so every
// value the config accepted is accepted here.
bool in_range(const Field& f, double engine_value) {
  const double k = f.to_engine();
  if (k == 1.0) return f.range.contains(engine_value);
  return Interval{f.range.lo * k, f.range.hi * k, f.range.lo_open, f.range.hi_open}.contains(engine_value);
}

// Appended, not "\"" + …: GCC 12 raises a false -Wrestrict on the latter.
std::string quoted(std::string_view s) {
  std::string out = "\"";
  out += s;
  out += '"';
  return out;
}

std::string choices_text(std::span<const EnumChoice> choices) {
  std::string out;
  for (const EnumChoice& c : choices) out += (out.empty() ? "" : ", ") + quoted(c.name);
  return out;
}

template <NamedEnum E>
std::string choices_text() {
  std::string out;
  for (const EnumName<E>& n : enum_names(E{})) out += (out.empty() ? "" : ", ") + quoted(n.name);
  return out;
}

// An enum value as the message shows it: its name, or the integer of a value outside the table.
std::string enum_text(const Field& f, std::int64_t value) {
  const std::string_view name = f.name_of(value);
  return name.empty() ? std::to_string(static_cast<long long>(value)) : quoted(name);
}

using Result = std::optional<OptionViolation>;

Result violation(std::string key, std::string message) { return OptionViolation{std::move(key), std::move(message)}; }

std::string agent_key(const AgentOptions& a, std::size_t index) {
  return a.name.empty() ? "agents[" + std::to_string(index) + "]" : "agents." + a.name;
}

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
  if (in_range(f, engine_value)) return std::nullopt;
  const std::string key = where.key(tail);
  return violation(key, key + " = " + value_text(engine_value, f) + " is out of range: allowed " +
                            interval_text(f.range));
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

// "(0" / "[2": the lower end of a range, for a rule whose upper end is another field.
std::string lower_end(const Field& f) {
  std::string out = f.range.lo_open || std::isinf(f.range.lo) ? "(" : "[";
  out += bound_text(f.range.lo);
  return out;
}

std::string pair_text(double a, double b, const Field& f) {
  std::string out = "[";
  out += value_text(a, f);
  out += ", ";
  out += value_text(b, f);
  out += ']';
  return out;
}

std::string learns_text(const std::vector<int>& learns) {
  std::string out = "[";
  for (std::size_t i = 0; i < learns.size(); ++i) {
    const Gain g = static_cast<Gain>(learns[i]);
    out += (i ? ", " : "") + (is_named(g) ? quoted(to_string(g)) : std::to_string(learns[i]));
  }
  return out + "]";
}

// ---- The rules, by section ----------------------------------------------------------------------

Result check_scenario(const CellOptions& c) {
  const Where cell;
  if (auto v = check_groups(shared_options(), c, nullptr, cell)) return v;  // scenario.kind first
  if (auto v = check_groups(registered_options(c), c, nullptr, cell)) return v;
  if (c.scenario == ScenarioKind::kJoystick) {
    const JoystickOptions& j = c.joystick;
    static const Field& screen = field_of(ScenarioKind::kJoystick, "scenario.screen");
    const Interval on_screen = closed(0, j.screen);
    if (!on_screen.contains(j.start_x) || !on_screen.contains(j.start_y)) {
      return violation("scenario.start_pos", "scenario.start_pos = " + pair_text(j.start_x, j.start_y, screen) +
                                                 " lies outside the screen: allowed [x, y] each in [0, "
                                                 "scenario.screen = " + value_text(j.screen, screen) + "]");
    }
    if (j.reach_radius > j.screen) {
      static const Field& reach = field_of(ScenarioKind::kJoystick, "scenario.reach_radius");
      return violation("scenario.reach_radius", "scenario.reach_radius = " + value_text(j.reach_radius, reach) +
                                                    " exceeds the screen: allowed " + lower_end(reach) +
                                                    ", scenario.screen = " + value_text(j.screen, screen) + "]");
    }
    // A change after the last update would never be learned, and its run judged against a task it
    // never saw: the change must leave at least one policy update after it.
    if (j.twist_change_rad != 0.0 && j.twist_change_update >= c.learning.max_updates) {
      return violation("scenario.twist_change_update",
                       "scenario.twist_change_update = " + std::to_string(j.twist_change_update) +
                           " leaves no policy update after the task change (scenario.twist_change_deg ≠ 0): "
                           "allowed [1, learning.max_updates − 1 = " + std::to_string(c.learning.max_updates - 1) +
                           "]");
    }
  }
  return std::nullopt;
}

Result check_learning(const LearningOptions& l) {
  if (l.n_min > l.n_max) {
    static const Field& n_min = *learning_fields().find("learning.n_min");
    return violation("learning.n_min", "learning.n_min = " + std::to_string(l.n_min) + " exceeds learning.n_max = " +
                                           std::to_string(l.n_max) + ": allowed n_min in " + lower_end(n_min) +
                                           ", n_max]");
  }
  return std::nullopt;
}

// The number of learned parameters the agent's family gives it (a registered scenario's agent: its init).
std::size_t family_params(ScenarioKind kind, const AgentOptions& a) {
  if (kind != ScenarioKind::kJoystick && kind != ScenarioKind::kSeesaw) return a.init.size();
  switch (a.policy) {
    case PolicyFamily::kRotation: return 1;
    case PolicyFamily::kRbf: return static_cast<std::size_t>(a.rbf_grid) * static_cast<std::size_t>(a.rbf_grid);
    case PolicyFamily::kGains: return a.learns.size();
  }
  return 0;
}

bool learns_gain(const AgentOptions& a, Gain g) {
  for (int i : a.learns)
    if (i == static_cast<int>(g)) return true;
  return false;
}

// The layout of a seesaw agent's learned gains: non-empty, each a gain, ascending, once each.
Result check_learns(const Where& where, const AgentOptions& a) {
  bool ok = !a.learns.empty();
  for (std::size_t i = 0; ok && i < a.learns.size(); ++i)
    ok = is_named(static_cast<Gain>(a.learns[i])) && (i == 0 || a.learns[i] > a.learns[i - 1]);
  if (ok) return std::nullopt;
  const std::string key = where.key(".learns");
  if (a.learns.empty())
    return violation(key, key + " = [] is empty: allowed non-empty list of unique " + choices_text<Gain>());
  return violation(key, key + " = " + learns_text(a.learns) + " must list each gain once, in the order " +
                            choices_text<Gain>() + " (AgentOptions::learns holds gain indices, ascending)");
}

const Field& theta_field() {
  static const Field& f = field_of(ScenarioKind::kJoystick, "agents.*.init.theta_deg");
  return f;
}
const Field& gain_field(Gain g) {
  static const Field& kp = field_of(ScenarioKind::kSeesaw, "agents.*.init.kp");
  static const Field& kd = field_of(ScenarioKind::kSeesaw, "agents.*.init.kd");
  return g == Gain::kKp ? kp : kd;
}

// The range rule and the config keys of learned parameter h (theta_deg, or the gain it learns).
const Field& param_field(const AgentOptions& a, std::size_t h) {
  if (a.policy != PolicyFamily::kGains) return theta_field();
  return gain_field(static_cast<Gain>(a.learns[h]));
}

std::string param_config_name(const AgentOptions& a, std::size_t h) {
  if (a.policy != PolicyFamily::kGains) return "theta_deg";
  return std::string(to_string(static_cast<Gain>(a.learns[h])));
}

Result check_agent(const CellOptions& c, const AgentOptions& a, std::size_t index) {
  const Where where{&a, index};
  const bool joystick = c.scenario == ScenarioKind::kJoystick;
  const bool seesaw = c.scenario == ScenarioKind::kSeesaw;
  if (seesaw && a.policy != PolicyFamily::kGains) {
    const std::string key = where.key(".policy");
    const std::string policy =
        is_named(a.policy) ? quoted(to_string(a.policy)) : std::to_string(static_cast<int>(a.policy));
    return violation(key, key + " = " + policy + " is not allowed in a seesaw study: allowed " +
                              quoted(to_string(PolicyFamily::kGains)) + " (the learned controller gains)");
  }
  if (auto v = check_groups(shared_options(), c, &a, where)) return v;
  if (auto v = check_groups(registered_options(c), c, &a, where)) return v;
  if (a.sigma_min > a.sigma) {
    static const Field& sigma = *agent_fields().find("agents.*.sigma");
    static const Field& sigma_min = *agent_fields().find("agents.*.sigma_min");
    const std::string prefix = agent_key(a, index);
    return violation(prefix + ".sigma_min", prefix + ".sigma_min = " + value_text(a.sigma_min, sigma_min) +
                                                " exceeds " + prefix + ".sigma = " + value_text(a.sigma, sigma) +
                                                ": allowed " + lower_end(sigma_min) + ", sigma]");
  }

  // The parameter layout: one init, box, name and unit per parameter of the family.
  if (seesaw)
    if (auto v = check_learns(where, a)) return v;
  const std::size_t params = family_params(c.scenario, a);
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
    // A registered scenario's own check holds the range of its parameters; the box is shared.
    static const Field unbounded = [] {
      Field f;
      f.key = "agents.*.init";
      return f;
    }();
    const Field& range = joystick || seesaw ? param_field(a, h) : unbounded;
    const bool box_ok = lo <= hi;  // false for NaN too
    if (in_range(range, init) && box_ok && init >= lo && init <= hi) continue;
    const std::string name = joystick || seesaw ? param_config_name(a, h) : a.param_names[h];
    if (auto v = check_range(where, ".init." + name, init, range)) return v;
    const std::string bounds = where.key(".bounds." + name);
    if (!box_ok) {
      return violation(bounds, bounds + " = " + pair_text(lo, hi, range) +
                                   " has lo > hi: allowed [lo, hi], lo ≤ hi (±inf allowed)");
    }
    const std::string key = where.key(".init." + name);
    return violation(key, key + " = " + value_text(init, range) + " lies outside " + bounds + " = " +
                              pair_text(lo, hi, range) + ": allowed init within the bounds");
  }
  if (seesaw) {  // the gains it applies but does not learn
    if (!learns_gain(a, Gain::kKp))
      if (auto v = check_range(where, ".init.kp", a.fixed_kp, gain_field(Gain::kKp))) return v;
    if (!learns_gain(a, Gain::kKd))
      if (auto v = check_range(where, ".init.kd", a.fixed_kd, gain_field(Gain::kKd))) return v;
  }
  return std::nullopt;
}

}  // namespace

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
