// The joystick's registration (engine/scenarios/registry.hpp): its kind, its options described
// field by field (keys, ranges, units, meanings; engine/fields.hpp), builders, its cross-field rules
// (start and reach inside the screen, a task change that leaves an update) and study-file rules.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/scenarios/joystick/joystick.hpp"
#include "engine/scenarios/joystick/joystick_human.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/policy/rbf_field.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/study_builders.hpp"

namespace hmco {
namespace {

std::unique_ptr<Scenario> make(Lanes* lanes) { return std::make_unique<JoystickScenario>(lanes); }

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for the descriptions only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

constexpr Interval kScreenRange = open_lo(0, 1e9);  // scenario.screen; each start_pos value within it too
constexpr Interval kAngleRange = closed(-3600, 3600);  // every angle key [deg]

// [scenario]: JoystickOptions (joystick_options.hpp).
const FieldList<JoystickOptions>& joystick_fields() {
  using J = JoystickOptions;
  static const FieldList<J> fields = {
      field<&J::screen>({.key = "scenario.screen", .unit = "units", .range = kScreenRange,
                         .meaning = "side L of the square screen; thesis §5.1.2"}),
      field<&J::twist_rad>({.key = "scenario.twist_deg", .unit = "deg", .range = kAngleRange,
                            .meaning = "joystick twist β (at x = 0 for linear_x)"}),
      field<&J::twist_field>({.key = "scenario.twist_field", .meaning = "how β varies over the screen (engine/MODEL.md §6.1)"}),
      field<&J::twist_end_rad>({.key = "scenario.twist_deg_end", .unit = "deg", .range = kAngleRange,
                                .default_doc = "twist_deg",
                                .meaning = "β at x = L (linear_x) or at the corners (vortex)"}),
      field<&J::start>({.key = "scenario.start",
                        .meaning = "episode start: fixed cursor, random cursor and target, or carry over"}),
      pair_field<&J::start_x, &J::start_y>({.key = "scenario.start_pos", .unit = "units",
                                            .range = closed(0, kScreenRange.hi),  // the rule [0, screen] is is_valid's
                                            .range_doc = "[x, y] each in [0, screen]",
                                            .default_doc = "centre [screen/2, screen/2]",
                                            .meaning = "fixed start cursor position"}),
      field<&J::reach_radius>({.key = "scenario.reach_radius", .unit = "units", .range = open_lo(0, 1e9),
                               .range_doc = "({lo}, screen]", .meaning = "target reached within this distance; chosen here"}),
      field<&J::human_noise_rad>({.key = "scenario.human_noise_deg", .unit = "deg", .range = open_hi(0, 180),
                                  .meaning = "human direction noise η_max, η ~ U(−η_max, η_max); thesis §6.3"}),
      field<&J::twist_change_rad>({.key = "scenario.twist_change_deg", .unit = "deg", .range = kAngleRange,
                                   .meaning = "task change: β shifts by this much after update twist_change_update "
                                              "(engine/MODEL.md §6.5); 0 = a stationary task"}),
      field<&J::twist_change_update>({.key = "scenario.twist_change_update", .range = closed(1, 100000),
                                      .range_doc = "[{lo}, max_updates − 1] when twist_change_deg ≠ 0",
                                      .meaning = "the update after which the task change starts (engine/MODEL.md §6.5)"}),
      field<&J::twist_change_span>({.key = "scenario.twist_change_span", .range = closed(1, 100000),
                                    .meaning = "updates over which the change is reached: 1 = a step, more = a linear "
                                               "drift"}),
  };
  return fields;
}

// The joystick's keys of an agent's policy (AgentOptions members; a seesaw agent has none of them).
const FieldList<AgentOptions>& policy_fields() {
  using A = AgentOptions;
  static const FieldList<A> fields = {
      field<&A::policy>({.key = "agents.*.policy", .sweepable = false,
                         .meaning = "policy family: one angle θ, or an n×n RBF grid of angles"},
                        std::span<const PolicyFamily>(kJoystickPolicies)),
      field<&A::rbf_grid>({.key = "agents.*.rbf_grid", .range = closed(1, kRbfMaxWindow), .sweepable = false,
                           .meaning = "n of the RBF grid (H = n²); only with policy = \"rbf\""}),
      field<&A::rbf_support>({.key = "agents.*.rbf_support", .unit = "grid spacings", .range = closed(0, 32),
                              .integer = true, .sweepable = false,
                              .meaning = "compact support of the RBF features: a step touches only the centres "
                                         "within it (engine/MODEL.md §6.1); 0 = dense; only with policy = \"rbf\""}),
      field<&A::rbf_features>({.key = "agents.*.rbf_features", .sweepable = false,
                               .meaning = "RBF features by one exponential per centre, or by a product recurrence "
                                          "(3 per axis) within a stated bound of them, not the same bits "
                                          "(engine/MODEL.md §6.1); only with policy = \"rbf\""}),
  };
  return fields;
}

// An agent's parameters as the study file states them; build_agent gives every θ of the family
// this init and box.
struct AgentParams {
  double init_rad = 0.0;            // initial θ of every parameter [rad]; chosen here (0°)
  std::array<double, 2> bounds_rad{-std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::infinity()};  // box on every θ [rad]; none

  bool operator==(const AgentParams&) const = default;
};

const FieldList<AgentParams>& param_fields() {
  static const FieldList<AgentParams> fields = {
      field<&AgentParams::init_rad>({.key = "agents.*.init.theta_deg", .unit = "deg", .range = kAngleRange,
                                     .meaning = "initial θ, every parameter; chosen here (0°)"}),
      field<&AgentParams::bounds_rad>({.key = "agents.*.bounds.theta_deg", .unit = "deg",
                                       .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .default_doc = "none",
                                       .ordered = true, .optional = true, .meaning = "box on every θ"}),
  };
  return fields;
}

// [human]: the adapting human (engine/MODEL.md §6.4); "none" = the fixed human of §6.1.
const FieldList<JoystickHumanOptions>& human_fields() {
  using H = JoystickHumanOptions;
  static const FieldList<H> fields = {
      field<&H::adapt>({.key = "human.adapt",
                        .meaning = "human adaptation to the twist after every episode (Smith et al. 2006): none, "
                                   "one_state (slow process only) or two_state; the human aims with −x, x = x_f + "
                                   "x_s, x_i ← A_i x_i + B_i e_n"}),
      field<&H::retention_fast>({.key = "human.retention_fast", .range = closed(0, 1),
                                 .meaning = "A_f, per-episode retention of the fast process; Smith et al. 2006"}),
      field<&H::rate_fast>({.key = "human.rate_fast", .range = closed(0, 1),
                            .meaning = "B_f, learning rate of the fast process (per rad of mean direction error); "
                                       "Smith et al. 2006; unused with one_state"}),
      field<&H::retention_slow>({.key = "human.retention_slow", .range = closed(0, 1),
                                 .meaning = "A_s, per-episode retention of the slow process; Smith et al. 2006"}),
      field<&H::rate_slow>({.key = "human.rate_slow", .range = closed(0, 1),
                            .meaning = "B_s, learning rate of the slow process; Smith et al. 2006"}),
      field<&H::x0_rad>({.key = "human.x0_deg", .unit = "deg", .range = kAngleRange,
                         .meaning = "initial compensation x, held by the slow process; chosen here"}),
  };
  return fields;
}

#pragma GCC diagnostic pop

void build(const ConfigValues& t, CellOptions* cell) {
  t.read(joystick_fields(), &joystick_options(*cell));
  // The adapting human (engine/MODEL.md §6.4): only a cell whose human adapts carries options, so a
  // study without [human] (or with adapt = "none") builds exactly the cells it built before.
  JoystickHumanOptions h;
  t.read(human_fields(), &h);
  if (h.adapt != JoystickAdapt::kNone) cell->registered.set(h);
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  t.read(policy_fields(), a, prefix);
  AgentParams p;
  t.read(param_fields(), &p, prefix);
  const int params = a->policy == PolicyFamily::kRotation ? 1 : a->rbf_grid * a->rbf_grid;
  a->init.assign(params, p.init_rad);
  a->lower.assign(params, p.bounds_rad[0]);
  a->upper.assign(params, p.bounds_rad[1]);
  describe_parameters(a);
}

// rbf_grid belongs to the rbf family: a grid given to a rotation agent (other than the default) is a
// mistake in the file.
std::optional<OptionViolation> check_config(const ConfigValues& t, std::span<const std::string> agents) {
  for (const std::string& prefix : agents) {
    const AgentOptions defaults;  // an agent's defaults: a rotation policy, no grid
    PolicyFamily policy = defaults.policy;
    if (t.has(prefix + ".policy")) policy = t.enum_at<PolicyFamily>(prefix + ".policy");
    // The rbf family's own keys, given (other than their defaults) to an agent of another family.
    const bool support_given = t.has(prefix + ".rbf_support") && t.number(prefix + ".rbf_support") != defaults.rbf_support;
    const bool features_given =
        t.has(prefix + ".rbf_features") && t.enum_at<RbfFeatures>(prefix + ".rbf_features") != defaults.rbf_features;
    for (const auto& [given, key] : {std::pair{support_given, ".rbf_support"}, std::pair{features_given, ".rbf_features"}})
      if (policy != PolicyFamily::kRbf && given)
        return OptionViolation{prefix + key, prefix + key + " is only used with " + prefix + ".policy = \"" +
                                                 std::string(to_string(PolicyFamily::kRbf)) +
                                                 "\" (this agent's policy is \"" + std::string(to_string(policy)) + "\")"};
    if (policy == PolicyFamily::kRbf || !t.has(prefix + ".rbf_grid") ||
        t.number(prefix + ".rbf_grid") == defaults.rbf_grid)
      continue;
    return OptionViolation{prefix + ".rbf_grid", prefix + ".rbf_grid is only used with " + prefix + ".policy = \"" +
                                                     std::string(to_string(PolicyFamily::kRbf)) +
                                                     "\" (this agent's policy is \"" + std::string(to_string(policy)) +
                                                     "\")"};
  }
  return std::nullopt;
}

// The rules across its fields and the learning loop's, for studies built in code too (hmco::is_valid
// calls it after the descriptions' ranges and choices).
std::optional<OptionViolation> check(const CellOptions& c) {
  const JoystickOptions& j = joystick_options(c);
  static const Field& screen = *joystick_fields().find("scenario.screen");
  const Interval on_screen = closed(0, j.screen);
  if (!on_screen.contains(j.start_x) || !on_screen.contains(j.start_y)) {
    return OptionViolation{"scenario.start_pos", "scenario.start_pos = " + option_pair_text(j.start_x, j.start_y, screen) +
                                                     " lies outside the screen: allowed [x, y] each in [0, "
                                                     "scenario.screen = " + option_value_text(j.screen, screen) + "]"};
  }
  if (j.reach_radius > j.screen) {
    static const Field& reach = *joystick_fields().find("scenario.reach_radius");
    return OptionViolation{"scenario.reach_radius", "scenario.reach_radius = " + option_value_text(j.reach_radius, reach) +
                                                        " exceeds the screen: allowed " + option_lower_end(reach) +
                                                        ", scenario.screen = " + option_value_text(j.screen, screen) + "]"};
  }
  // A change after the last update would never be learned, and its run judged against a task it
  // never saw: the change must leave at least one policy update after it.
  if (j.twist_change_rad != 0.0 && j.twist_change_update >= c.learning.max_updates) {
    return OptionViolation{"scenario.twist_change_update",
                           "scenario.twist_change_update = " + std::to_string(j.twist_change_update) +
                               " leaves no policy update after the task change (scenario.twist_change_deg ≠ 0): "
                               "allowed [1, learning.max_updates − 1 = " + std::to_string(c.learning.max_updates - 1) +
                               "]"};
  }
  return std::nullopt;
}

// One θ (rotation) or an n×n grid of them (rbf), each with the range of init.theta_deg.
std::size_t agent_params(const AgentOptions& a) {
  return a.policy == PolicyFamily::kRbf ? static_cast<std::size_t>(a.rbf_grid) * static_cast<std::size_t>(a.rbf_grid)
                                        : std::size_t{1};
}

ParamRule param_rule(const AgentOptions&, std::size_t) {
  static const Field& theta = *param_fields().find("agents.*.init.theta_deg");
  return {&theta, "theta_deg"};
}

// What JoystickScenario allocates for a block (`hmco plan`): its per-lane state (joystick_state.hpp)
// and, for compact rbf features, the runner's copy of its score rows (BlockRunner::loop_rows_: lanes × n,
// lo and hi, engine/policy/score_rows.hpp).
ScenarioMemory memory(const CellOptions& first) {
  ScenarioMemory m = lane_state_memory<JoystickState, JoystickScenario>(first);
  const JoystickShape shape(first);
  if (shape.compact) m.lane_arrays.insert(m.lane_arrays.end(), 2, LaneAllocation{4 * std::int64_t{shape.grid}, 0});
  return m;
}

// Fewer lanes than kDefaultLanesPerThread for a dense rbf policy whose per-lane n×n state (weights,
// score, buffered features) would outgrow a 384 KiB share of the core's L2 — every step reads each
// lane's weights, and a block bigger than the cache streams them from L3 (measured at H = 1024: 16
// lanes 440 ns per env-step, 128 lanes 520). Compact rbf features count W, z and the five loop sums
// (8·7·H bytes): a step touches only its packed window, but every episode's fold, clears and
// re-packs visit those rows (measured, R = 3 in the thesis study of β = 10°: H = 256 16 lanes 82.6
// ns per env-step, 96 lanes 97.5; H = 4096 8 lanes 329, 32 lanes 378). At least 8 lanes (one
// AVX-512 vector), a multiple of 8.
int preferred_lanes(const CellOptions& cell) {
  constexpr std::int64_t kCacheBytes = 384 * 1024;
  std::int64_t lane_bytes = 0;
  for (const AgentOptions& agent : cell.agents)
    if (agent.policy == PolicyFamily::kRbf && agent.rbf_grid > 1) {
      const std::int64_t n = agent.rbf_grid, h = n * n;
      lane_bytes = std::max(lane_bytes, agent.rbf_support == 0.0
                                            ? 8 * (2 * h + kRbfScoreBatch * 2 * n)  // W, z, step_features
                                            : 8 * 7 * h);  // compact: W, z and the five loop sums' rows
    }
  if (lane_bytes == 0) return kDefaultLanesPerThread;
  return static_cast<int>(std::clamp<std::int64_t>(kCacheBytes / lane_bytes / 8 * 8, 8, kDefaultLanesPerThread));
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

ScenarioRegistration joystick_registration() {
  ScenarioRegistration r;
  r.name = "joystick";
  r.reference = "engine/MODEL.md §6.1";
  r.make = &make;
  // JoystickScenario steers with
  // the first agent only: a study with more agents is valid (tests/engine/test_options.cpp builds
  // one) but its other agents get no score. What several joystick machines would mean is a model
  // question (engine/MODEL.md §6.1).
  r.check = &check;
  r.agent_params = &agent_params;
  r.param_rule = &param_rule;
  r.memory = &memory;
  r.preferred_lanes = &preferred_lanes;
  r.options = {registered_group(joystick_fields()), agent_group(policy_fields()),
               layout_group(param_fields()), registered_group(human_fields())};
  r.build = &build;
  r.build_agent = &build_agent;
  r.check_config = &check_config;
  r.derive_defaults = &derive_defaults;
  // Its per-run outputs (engine/scenarios/run_output.hpp): the adapting human's compensation x. A
  // schema-2 file stored it under the seesaw's names human_kp / human_kp_final (FORMAT.md).
  const auto adapts = [](const CellOptions& c) { return joystick_human(c) != nullptr; };
  r.outputs = {
      {.name = "human_x", .shape = OutputShape::kUpdate, .source = OutputSource::kState,
       .slot = JoystickScenario::kHumanXState, .units = "rad",
       .long_name = "compensation x = x_f + x_s of the adapting human after the update (human.adapt, "
                    "engine/MODEL.md 6.4; NaN for a fixed human)",
       .present = adapts, .schema2_name = "human_kp"},
      {.name = "human_x_final", .shape = OutputShape::kRun, .source = OutputSource::kState,
       .slot = JoystickScenario::kHumanXState, .units = "rad",
       .long_name = "compensation x = x_f + x_s of the adapting human at the end of the run (NaN for a fixed human)",
       .present = adapts, .schema2_name = "human_kp_final"},
  };
  return r;
}

}  // namespace hmco
