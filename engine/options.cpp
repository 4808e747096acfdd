#include "engine/options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/scenarios/registry.hpp"
#include "engine/scenarios/joystick_human.hpp"
#include "engine/scenarios/seesaw_human.hpp"

namespace hmco {

// ---- Number texts -------------------------------------------------------------------------------

// Bounds as people write them: 100000 not 1e+05, 1e12 not 1000000000000.
std::string bound_text(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (v == std::floor(v) && std::fabs(v) < 1e6) return std::to_string(static_cast<long long>(v));
  const double e = std::log10(std::fabs(v));
  if (e == std::floor(e) && e >= 6) return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(e));
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string interval_text(const Interval& r) {
  // An infinite end is never included, whatever the flag says.
  return std::string(r.lo_open || std::isinf(r.lo) ? "(" : "[") + bound_text(r.lo) + ", " + bound_text(r.hi) +
         (r.hi_open || std::isinf(r.hi) ? ")" : "]");
}

std::string float_literal(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- The range rules ----------------------------------------------------------------------------

// The scenario kinds a rule applies to: all, or one built-in kind. A scenario registered elsewhere
// brings its own rules (ScenarioRegistration::check).
enum class For { kAll, kJoystick, kSeesaw };

bool applies(For scope, ScenarioKind kind) {
  switch (scope) {
    case For::kAll: return true;
    case For::kJoystick: return kind == ScenarioKind::kJoystick;
    case For::kSeesaw: return kind == ScenarioKind::kSeesaw;
  }
  return false;
}

constexpr Interval closed(double lo, double hi) { return {lo, hi, false, false}; }   // [lo, hi]
constexpr Interval open_lo(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
constexpr Interval open_hi(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)

using CellField = double (*)(const CellOptions&);

// The cell's [human] options (engine/scenarios/seesaw_human.hpp); the defaults for a fixed human.
const SeesawHumanOptions& human_of(const CellOptions& c) {
  static const SeesawHumanOptions kFixed;
  const SeesawHumanOptions* h = c.registered.get<SeesawHumanOptions>();
  return h ? *h : kFixed;
}
// The cell's joystick [human] options (engine/scenarios/joystick_human.hpp); the defaults for a fixed human.
const JoystickHumanOptions& aim_human_of(const CellOptions& c) {
  static const JoystickHumanOptions kFixed;
  const JoystickHumanOptions* h = c.registered.get<JoystickHumanOptions>();
  return h ? *h : kFixed;
}
using AgentField = double (*)(const AgentOptions&);

// One numeric option: its range and where it lives. A rule with neither field is per learned
// parameter (agents.*.init.*) and is checked with the agent's parameter layout.
struct Rule {
  OptionRange option;
  For scope;
  CellField cell;
  AgentField agent;
};

// Ranges follow the user contract (DESIGN.md "Study config", engine/MODEL.md §8); key-schema order.
const Rule kRules[] = {
    {{"scenario.horizon", closed(1, 1e6), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.horizon); }, nullptr},
    {{"scenario.dt", open_lo(0, 1)}, For::kAll, [](const CellOptions& c) { return c.learning.dt; }, nullptr},
    {{"scenario.screen", open_lo(0, 1e9)}, For::kJoystick, [](const CellOptions& c) { return c.joystick.screen; },
     nullptr},
    {{"scenario.twist_deg", closed(-3600, 3600), kDegToRad}, For::kJoystick,
     [](const CellOptions& c) { return c.joystick.twist_rad; }, nullptr},
    {{"scenario.twist_deg_end", closed(-3600, 3600), kDegToRad}, For::kJoystick,
     [](const CellOptions& c) { return c.joystick.twist_end_rad; }, nullptr},
    {{"scenario.reach_radius", open_lo(0, 1e9)}, For::kJoystick,
     [](const CellOptions& c) { return c.joystick.reach_radius; }, nullptr},
    {{"scenario.human_noise_deg", open_hi(0, 180), kDegToRad}, For::kJoystick,
     [](const CellOptions& c) { return c.joystick.human_noise_rad; }, nullptr},
    {{"scenario.twist_change_deg", closed(-3600, 3600), kDegToRad}, For::kJoystick,
     [](const CellOptions& c) { return c.joystick.twist_change_rad; }, nullptr},
    {{"scenario.twist_change_update", closed(1, 100000), 1.0, true}, For::kJoystick,
     [](const CellOptions& c) { return double(c.joystick.twist_change_update); }, nullptr},
    {{"scenario.twist_change_span", closed(1, 100000), 1.0, true}, For::kJoystick,
     [](const CellOptions& c) { return double(c.joystick.twist_change_span); }, nullptr},
    {{"scenario.inertia", open_lo(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return c.seesaw.inertia; },
     nullptr},
    {{"scenario.human_kp", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return c.seesaw.human_kp; },
     nullptr},
    {{"scenario.human_kd", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return c.seesaw.human_kd; },
     nullptr},
    {{"scenario.human_noise", closed(0, 1e6)}, For::kSeesaw,
     [](const CellOptions& c) { return c.seesaw.human_noise; }, nullptr},
    {{"scenario.angle0_max", closed(0, 3.14159)}, For::kSeesaw,
     [](const CellOptions& c) { return c.seesaw.angle0_max; }, nullptr},
    {{"scenario.angle0", closed(-3.14159, 3.14159)}, For::kSeesaw,
     [](const CellOptions& c) { return c.seesaw.angle0; }, nullptr},
    {{"scenario.fall_angle", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return c.seesaw.fall_angle; },
     nullptr},

    {{"agents.*.rbf_grid", closed(1, 32), 1.0, true}, For::kJoystick, nullptr,
     [](const AgentOptions& a) { return double(a.rbf_grid); }},
    {{"agents.*.rbf_support", closed(0, 32), 1.0, true}, For::kJoystick, nullptr,
     [](const AgentOptions& a) { return a.rbf_support; }},
    {{"agents.*.sigma", open_lo(0, 1e6)}, For::kAll, nullptr, [](const AgentOptions& a) { return a.sigma; }},
    {{"agents.*.sigma_min", open_lo(0, 1e6)}, For::kAll, nullptr, [](const AgentOptions& a) { return a.sigma_min; }},
    {{"agents.*.sigma_decay", open_lo(0, 1)}, For::kAll, nullptr, [](const AgentOptions& a) { return a.sigma_decay; }},
    {{"agents.*.init.theta_deg", closed(-3600, 3600), kDegToRad}, For::kJoystick, nullptr, nullptr},
    {{"agents.*.init.kp", closed(-1e6, 1e6)}, For::kSeesaw, nullptr, nullptr},
    {{"agents.*.init.kd", closed(-1e6, 1e6)}, For::kSeesaw, nullptr, nullptr},

    {{"learning.gamma", open_hi(0, 1)}, For::kAll, [](const CellOptions& c) { return c.learning.gamma; }, nullptr},
    {{"learning.alpha0", open_lo(0, 1e12)}, For::kAll, [](const CellOptions& c) { return c.learning.alpha0; },
     nullptr},
    {{"learning.alpha_power", open_lo(0, 10)}, For::kAll,
     [](const CellOptions& c) { return c.learning.alpha_power; }, nullptr},
    {{"learning.lm_lambda0", closed(0, 1e12)}, For::kAll, [](const CellOptions& c) { return c.learning.lm_lambda0; },
     nullptr},
    {{"learning.lm_lambda_decay", open_lo(0, 1)}, For::kAll,
     [](const CellOptions& c) { return c.learning.lm_lambda_decay; }, nullptr},
    {{"learning.n_min", closed(2, 1e7), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.n_min); }, nullptr},
    {{"learning.n_max", closed(2, 1e7), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.n_max); }, nullptr},
    {{"learning.grad_rel_tol", closed(0, 1e6)}, For::kAll,
     [](const CellOptions& c) { return c.learning.grad_rel_tol; }, nullptr},
    {{"learning.grad_abs_tol", closed(0, 1e12)}, For::kAll,
     [](const CellOptions& c) { return c.learning.grad_abs_tol; }, nullptr},
    {{"learning.max_updates", closed(1, 100000), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.max_updates); }, nullptr},
    {{"learning.max_episodes", closed(1, 1e12), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.max_episodes); }, nullptr},
    {{"learning.theta_tol", open_lo(0, 1e12)}, For::kAll, [](const CellOptions& c) { return c.learning.theta_tol; },
     nullptr},
    {{"learning.patience", closed(1, 1e6), 1.0, true}, For::kAll,
     [](const CellOptions& c) { return double(c.learning.patience); }, nullptr},
    {{"learning.theta_abs_max", open_lo(0, 1e300)}, For::kAll,
     [](const CellOptions& c) { return c.learning.theta_abs_max; }, nullptr},

    // [human] (engine/MODEL.md §6.4): the seesaw's adapting human, in CellOptions::registered.
    {{"human.retention", open_lo(0, 1)}, For::kSeesaw, [](const CellOptions& c) { return human_of(c).retention; },
     nullptr},
    {{"human.rate", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return human_of(c).rate; }, nullptr},
    {{"human.kp_min", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return human_of(c).kp_min; },
     nullptr},
    {{"human.kp_max", closed(0, 1e6)}, For::kSeesaw, [](const CellOptions& c) { return human_of(c).kp_max; },
     nullptr},
    // The joystick's adapting human (two-state model): retentions and rates in [0, 1].
    {{"human.retention_fast", closed(0, 1)}, For::kJoystick,
     [](const CellOptions& c) { return aim_human_of(c).retention_fast; }, nullptr},
    {{"human.rate_fast", closed(0, 1)}, For::kJoystick, [](const CellOptions& c) { return aim_human_of(c).rate_fast; },
     nullptr},
    {{"human.retention_slow", closed(0, 1)}, For::kJoystick,
     [](const CellOptions& c) { return aim_human_of(c).retention_slow; }, nullptr},
    {{"human.rate_slow", closed(0, 1)}, For::kJoystick, [](const CellOptions& c) { return aim_human_of(c).rate_slow; },
     nullptr},
    {{"human.x0_deg", closed(-3600, 3600), kDegToRad}, For::kJoystick,
     [](const CellOptions& c) { return aim_human_of(c).x0_rad; }, nullptr},
};

const OptionRange& range_of(std::string_view key) {
  const OptionRange* r = find_option_range(key);
  if (!r) std::abort();  // a key of this file that is not in kRules: a programming error
  return *r;
}

// ---- Messages -----------------------------------------------------------------------------------

// An engine value in the units of its config key. Degrees come back from radians with 15
// significant digits, so 20° shows as 20.0, not 19.999999999999996.
std::string value_text(double engine_value, const OptionRange& r) {
  if (r.integer) return std::to_string(static_cast<long long>(engine_value));
  double x = engine_value / r.to_engine;
  if (r.to_engine != 1.0 && std::isfinite(x)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", x);
    x = std::strtod(buf, nullptr);
  }
  return float_literal(x);
}

// The range in engine units: bound × to_engine, the same product the config layer forms, so every
// value the config accepted is accepted here.
bool in_range(const OptionRange& r, double engine_value) {
  if (r.to_engine == 1.0) return r.range.contains(engine_value);
  return Interval{r.range.lo * r.to_engine, r.range.hi * r.to_engine, r.range.lo_open, r.range.hi_open}.contains(
      engine_value);
}

// Appended, not "\"" + …: GCC 12 raises a false -Wrestrict on the latter.
std::string quoted(std::string_view s) {
  std::string out = "\"";
  out += s;
  out += '"';
  return out;
}

template <NamedEnum E>
std::string choices_text(std::span<const E> allowed) {
  std::string out;
  for (E e : allowed) out += (out.empty() ? "" : ", ") + quoted(to_string(e));
  return out;
}

template <NamedEnum E>
std::string choices_text() {
  std::string out;
  for (const EnumName<E>& n : enum_names(E{})) out += (out.empty() ? "" : ", ") + quoted(n.name);
  return out;
}

template <NamedEnum E>
std::string enum_text(E e) {
  return is_named(e) ? quoted(to_string(e)) : std::to_string(static_cast<long long>(e));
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

Result check_range(const Where& where, std::string_view tail, double engine_value, const OptionRange& r) {
  if (in_range(r, engine_value)) return std::nullopt;
  const std::string key = where.key(tail);
  return violation(key, key + " = " + value_text(engine_value, r) + " is out of range: allowed " +
                            interval_text(r.range));
}

// An enum field: a named value, and one of `allowed` (a subset of the table) when given.
template <NamedEnum E>
Result check_enum(const Where& where, std::string_view tail, E value, std::span<const E> allowed = {}) {
  bool ok = is_named(value);
  if (ok && !allowed.empty()) {
    ok = false;
    for (E a : allowed) ok = ok || a == value;
  }
  if (ok) return std::nullopt;
  const std::string key = where.key(tail);
  return violation(key, key + " = " + enum_text(value) + " is not an allowed value: allowed " +
                            (allowed.empty() ? choices_text<E>() : choices_text(allowed)));
}

// "(0" / "[2": the lower end of a range, for a rule whose upper end is another field.
std::string lower_end(const OptionRange& r) {
  std::string out = r.range.lo_open || std::isinf(r.range.lo) ? "(" : "[";
  out += bound_text(r.range.lo);
  return out;
}

std::string pair_text(double a, double b, const OptionRange& r) {
  std::string out = "[";
  out += value_text(a, r);
  out += ", ";
  out += value_text(b, r);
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
  if (auto v = check_enum(cell, "scenario.kind", c.scenario)) return v;
  for (const Rule& rule : kRules) {
    if (!rule.cell || !applies(rule.scope, c.scenario)) continue;
    if (auto v = check_range(cell, rule.option.key, rule.cell(c), rule.option)) return v;
  }
  if (c.scenario == ScenarioKind::kJoystick) {
    const JoystickOptions& j = c.joystick;
    if (auto v = check_enum(cell, "scenario.twist_field", j.twist_field)) return v;
    if (auto v = check_enum(cell, "scenario.start", j.start)) return v;
    static const OptionRange& screen = range_of("scenario.screen");
    const Interval on_screen = closed(0, j.screen);
    if (!on_screen.contains(j.start_x) || !on_screen.contains(j.start_y)) {
      return violation("scenario.start_pos", "scenario.start_pos = " + pair_text(j.start_x, j.start_y, screen) +
                                                 " lies outside the screen: allowed [x, y] each in [0, "
                                                 "scenario.screen = " + value_text(j.screen, screen) + "]");
    }
    if (j.reach_radius > j.screen) {
      static const OptionRange& reach = range_of("scenario.reach_radius");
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
  } else if (c.scenario == ScenarioKind::kSeesaw) {
    if (auto v = check_enum(cell, "scenario.start", c.seesaw.start, std::span<const StartMode>(kSeesawStartModes)))
      return v;
  }
  return std::nullopt;
}

Result check_learning(const LearningOptions& l) {
  const Where cell;
  if (auto v = check_enum(cell, "learning.return", l.return_kind)) return v;
  if (auto v = check_enum(cell, "learning.alpha_schedule", l.alpha_schedule)) return v;
  if (auto v = check_enum(cell, "learning.update", l.update)) return v;
  if (l.n_min > l.n_max) {
    static const OptionRange& n_min = range_of("learning.n_min");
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

// The range rule and the config keys of learned parameter h (theta_deg, or the gain it learns).
const OptionRange& param_range(const AgentOptions& a, std::size_t h) {
  static const OptionRange& theta = range_of("agents.*.init.theta_deg");
  static const OptionRange& kp = range_of("agents.*.init.kp");
  static const OptionRange& kd = range_of("agents.*.init.kd");
  if (a.policy != PolicyFamily::kGains) return theta;
  return static_cast<Gain>(a.learns[h]) == Gain::kKp ? kp : kd;
}

std::string param_config_name(const AgentOptions& a, std::size_t h) {
  if (a.policy != PolicyFamily::kGains) return "theta_deg";
  return std::string(to_string(static_cast<Gain>(a.learns[h])));
}

Result check_agent(const CellOptions& c, const AgentOptions& a, std::size_t index) {
  const Where where{&a, index};
  const bool joystick = c.scenario == ScenarioKind::kJoystick;
  const bool seesaw = c.scenario == ScenarioKind::kSeesaw;
  if (joystick) {
    if (auto v = check_enum(where, ".policy", a.policy, std::span<const PolicyFamily>(kJoystickPolicies))) return v;
  } else if (seesaw) {
    if (a.policy != PolicyFamily::kGains) {
      const std::string key = where.key(".policy");
      return violation(key, key + " = " + enum_text(a.policy) + " is not allowed in a seesaw study: allowed " +
                                quoted(to_string(PolicyFamily::kGains)) + " (the learned controller gains)");
    }
    if (auto v = check_enum(where, ".exploration", a.exploration)) return v;
  }
  for (const Rule& rule : kRules) {
    if (!rule.agent || !applies(rule.scope, c.scenario)) continue;
    if (auto v = check_range(where, rule.option.key, rule.agent(a), rule.option)) return v;
  }
  if (a.sigma_min > a.sigma) {
    static const OptionRange& sigma = range_of("agents.*.sigma");
    const std::string prefix = agent_key(a, index);
    static const OptionRange& sigma_min = range_of("agents.*.sigma_min");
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
    static const OptionRange unbounded{"agents.*.init", {}};
    const OptionRange& range = joystick || seesaw ? param_range(a, h) : unbounded;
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
    static const OptionRange& kp = range_of("agents.*.init.kp");
    static const OptionRange& kd = range_of("agents.*.init.kd");
    if (!learns_gain(a, Gain::kKp))
      if (auto v = check_range(where, ".init.kp", a.fixed_kp, kp)) return v;
    if (!learns_gain(a, Gain::kKd))
      if (auto v = check_range(where, ".init.kd", a.fixed_kd, kd)) return v;
  }
  return std::nullopt;
}

}  // namespace

std::span<const OptionRange> option_ranges() {
  static const std::vector<OptionRange> ranges = [] {
    std::vector<OptionRange> out;
    for (const Rule& r : kRules) out.push_back(r.option);
    return out;
  }();
  return ranges;
}

const OptionRange* find_option_range(std::string_view key) {
  for (const OptionRange& r : option_ranges())
    if (r.key == key) return &r;
  return nullptr;
}

std::optional<OptionViolation> find_violation(const CellOptions& c) {
  if (auto v = check_scenario(c)) return v;
  if (auto v = check_learning(c.learning)) return v;
  if (c.agents.empty()) return violation("agents", "agents is empty: allowed at least one agent");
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
