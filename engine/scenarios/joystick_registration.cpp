// The joystick's registration (engine/scenarios/registry.hpp): its kind, keys, builders and rules.
// Its options are JoystickOptions; their ranges and screen rules are in engine/options.cpp.
#include <limits>

#include "engine/scenarios/joystick.hpp"
#include "engine/scenarios/joystick_human.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/study_builders.hpp"

namespace hmco {
namespace {

using VT = ValueType;

std::unique_ptr<Scenario> make(Lanes* lanes) { return std::make_unique<JoystickScenario>(lanes); }

void build(const ConfigValues& t, CellOptions* cell) {
  JoystickOptions& j = cell->joystick;
  j.screen = t.number("scenario.screen");
  j.twist_rad = t.number("scenario.twist_deg") * kDegToRad;
  j.twist_field = t.enum_at<TwistField>("scenario.twist_field");
  j.twist_end_rad = t.number("scenario.twist_deg_end") * kDegToRad;
  j.start = t.enum_at<StartMode>("scenario.start");
  const std::vector<double> pos = t.numbers("scenario.start_pos");
  j.start_x = pos.at(0);
  j.start_y = pos.at(1);
  j.reach_radius = t.number("scenario.reach_radius");
  j.human_noise_rad = t.number("scenario.human_noise_deg") * kDegToRad;
  j.twist_change_rad = t.number("scenario.twist_change_deg") * kDegToRad;
  j.twist_change_update = static_cast<int>(t.number("scenario.twist_change_update"));
  j.twist_change_span = static_cast<int>(t.number("scenario.twist_change_span"));
  // The adapting human (engine/MODEL.md §6.4): only a cell whose human adapts carries options, so a
  // study without [human] (or with adapt = "none") builds exactly the cells it built before.
  JoystickHumanOptions h;
  h.adapt = t.enum_at<JoystickAdapt>("human.adapt");
  if (h.adapt == JoystickAdapt::kNone) return;
  h.retention_fast = t.number("human.retention_fast");
  h.rate_fast = t.number("human.rate_fast");
  h.retention_slow = t.number("human.retention_slow");
  h.rate_slow = t.number("human.rate_slow");
  h.x0_rad = t.number("human.x0_deg") * kDegToRad;
  cell->registered = AnyOptions(h);
}

// The adapting human's enum, for studies built in code too (its ranges are engine/options.cpp's).
std::optional<OptionViolation> check(const CellOptions& cell) {
  const JoystickHumanOptions* h = cell.registered.get<JoystickHumanOptions>();
  if (h && !is_named(h->adapt)) return OptionViolation{"human.adapt", "human.adapt is not a known mode"};
  return std::nullopt;
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  a->policy = t.enum_at<PolicyFamily>(prefix + ".policy");
  a->rbf_grid = static_cast<int>(t.number(prefix + ".rbf_grid"));
  a->rbf_support = t.number(prefix + ".rbf_support");
  const int params = a->policy == PolicyFamily::kRotation ? 1 : a->rbf_grid * a->rbf_grid;
  const double init = t.number(prefix + ".init.theta_deg") * kDegToRad;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  if (t.has(prefix + ".bounds.theta_deg")) {
    const std::vector<double> box = t.numbers(prefix + ".bounds.theta_deg");
    lo = box.at(0) * kDegToRad;
    hi = box.at(1) * kDegToRad;
  }
  a->init.assign(params, init);
  a->lower.assign(params, lo);
  a->upper.assign(params, hi);
  describe_parameters(a);
}

// rbf_grid belongs to the rbf family: a grid given to a rotation agent is a mistake in the file.
std::optional<OptionViolation> check_config(const ConfigValues& t, std::span<const std::string> agents) {
  for (const std::string& prefix : agents) {
    PolicyFamily policy = AgentOptions{}.policy;
    if (t.has(prefix + ".policy")) policy = t.enum_at<PolicyFamily>(prefix + ".policy");
    if (policy != PolicyFamily::kRbf && t.has(prefix + ".rbf_support") && t.number(prefix + ".rbf_support") != 0)
      return OptionViolation{prefix + ".rbf_support", prefix + ".rbf_support is only used with " + prefix +
                                                          ".policy = \"" + std::string(to_string(PolicyFamily::kRbf)) +
                                                          "\" (this agent's policy is \"" +
                                                          std::string(to_string(policy)) + "\")"};
    if (policy == PolicyFamily::kRbf || !t.has(prefix + ".rbf_grid") || t.number(prefix + ".rbf_grid") == 1) continue;
    return OptionViolation{prefix + ".rbf_grid", prefix + ".rbf_grid is only used with " + prefix + ".policy = \"" +
                                                     std::string(to_string(PolicyFamily::kRbf)) +
                                                     "\" (this agent's policy is \"" + std::string(to_string(policy)) +
                                                     "\")"};
  }
  return std::nullopt;
}

// twist_deg_end = twist_deg, start_pos = the screen centre.
void derive_defaults(ConfigValues& t, const std::set<std::string>& swept) {
  if (!t.has("scenario.twist_deg_end") && !swept.count("scenario.twist_deg"))
    t.copy("scenario.twist_deg", "scenario.twist_deg_end");
  if (!t.has("scenario.start_pos") && !swept.count("scenario.screen")) {
    const double half = t.number("scenario.screen") / 2;
    t.set_numbers("scenario.start_pos", {half, half});
  }
}

}  // namespace

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for this table only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
ScenarioRegistration joystick_registration() {
  ScenarioRegistration r;
  r.name = "joystick";
  r.reference = "engine/MODEL.md §6.1";
  r.make = &make;
  // No check beyond engine/options.cpp. JoystickScenario steers with the first agent only: a study
  // with more agents is valid (tests/engine/test_options.cpp builds one) but its other agents get
  // no score. What several joystick machines would mean is a model question (engine/MODEL.md §6.1).
  r.check = &check;
  r.build = &build;
  r.build_agent = &build_agent;
  r.check_config = &check_config;
  r.derive_defaults = &derive_defaults;
  r.keys = {
      {.path = "scenario.screen", .def = "70.0", .doc = "side L of the square screen; thesis §5.1.2"},
      {.path = "scenario.twist_deg", .def = "0.0", .doc = "joystick twist β [deg] (at x = 0 for linear_x)"},
      {.path = "scenario.twist_field", .type = VT::kEnum, .choices = choices_of<TwistField>(), .def = "\"uniform\"",
       .doc = "how β varies over the screen (engine/MODEL.md §6.1)"},
      {.path = "scenario.twist_deg_end", .def_doc = "twist_deg",
       .doc = "β at x = L (linear_x) or at the corners (vortex) [deg]"},
      {.path = "scenario.start", .type = VT::kEnum, .choices = choices_of<StartMode>(), .def = "\"fixed\"",
       .doc = "episode start: fixed cursor, random cursor and target, or carry over"},
      {.path = "scenario.start_pos", .type = VT::kNumberPair, .lo = 0,
       .hi = find_option_range("scenario.screen")->range.hi,  // per value; the rule [0, screen] is is_valid's
       .def_doc = "centre [screen/2, screen/2]", .range_doc = "[x, y] each in [0, screen]",
       .doc = "fixed start cursor position"},
      {.path = "scenario.reach_radius", .def = "1.0", .range_doc = "({lo}, screen]",
       .doc = "target reached within this distance; chosen here"},
      {.path = "scenario.human_noise_deg", .def = "0.0",
       .doc = "human direction noise η_max [deg], η ~ U(−η_max, η_max); thesis §6.3"},
      {.path = "scenario.twist_change_deg", .def = "0.0",
       .doc = "task change: β shifts by this much [deg] after update twist_change_update (engine/MODEL.md §6.5); "
              "0 = a stationary task"},
      {.path = "scenario.twist_change_update", .type = VT::kInt, .def = "1",
       .range_doc = "[{lo}, max_updates − 1] when twist_change_deg ≠ 0",
       .doc = "the update after which the task change starts (engine/MODEL.md §6.5)"},
      {.path = "scenario.twist_change_span", .type = VT::kInt, .def = "1",
       .doc = "updates over which the change is reached: 1 = a step, more = a linear drift"},
      {.path = "agents.*.policy", .type = VT::kEnum,
       .choices = choices_of(std::span<const PolicyFamily>(kJoystickPolicies)), .def = "\"rotation\"",
       .sweepable = false, .doc = "policy family: one angle θ, or an n×n RBF grid of angles"},
      {.path = "agents.*.rbf_grid", .type = VT::kInt, .def = "1", .sweepable = false,
       .doc = "n of the RBF grid (H = n²); only with policy = \"rbf\""},
      {.path = "agents.*.rbf_support", .type = VT::kInt, .def = "0", .sweepable = false,
       .doc = "compact support of the RBF features [grid spacings]: a step touches only the centres within it "
              "(engine/MODEL.md §6.1); 0 = dense; only with policy = \"rbf\""},
      {.path = "agents.*.init.theta_deg", .def = "0.0", .doc = "initial θ [deg], every parameter; chosen here (0°)"},
      {.path = "agents.*.bounds.theta_deg", .type = VT::kNumberPair, .ordered = true, .def_doc = "none",
       .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on every θ [deg]"},
      // [human] — the adapting human (engine/MODEL.md §6.4); "none" = the fixed human of §6.1.
      {.path = "human.adapt", .type = VT::kEnum, .choices = choices_of<JoystickAdapt>(), .def = "\"none\"",
       .doc = "human adaptation to the twist after every episode (Smith et al. 2006): none, one_state (slow "
              "process only) or two_state; the human aims with −x, x = x_f + x_s, x_i ← A_i x_i + B_i e_n"},
      {.path = "human.retention_fast", .def = "0.59", .doc = "A_f, per-episode retention of the fast process; Smith et al. 2006"},
      {.path = "human.rate_fast", .def = "0.21",
       .doc = "B_f, learning rate of the fast process (per rad of mean direction error); Smith et al. 2006; "
              "unused with one_state"},
      {.path = "human.retention_slow", .def = "0.992", .doc = "A_s, per-episode retention of the slow process; Smith et al. 2006"},
      {.path = "human.rate_slow", .def = "0.02", .doc = "B_s, learning rate of the slow process; Smith et al. 2006"},
      {.path = "human.x0_deg", .def = "0.0", .doc = "initial compensation x [deg], held by the slow process; chosen here"},
  };
  return r;
}
#pragma GCC diagnostic pop

}  // namespace hmco
