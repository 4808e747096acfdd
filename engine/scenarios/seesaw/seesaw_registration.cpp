// The seesaw's registration (engine/scenarios/registry.hpp): its kind, its options described field by
// field (keys, ranges, units, meanings; engine/fields.hpp), builders, rules (the gain layout of an
// agent among them) and the ζ statistic.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

#include "engine/scenarios/registry.hpp"
#include "engine/scenarios/seesaw/seesaw.hpp"
#include "engine/scenarios/seesaw/seesaw_human.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "engine/scenarios/seesaw/seesaw_simulate.hpp"
#include "engine/study_builders.hpp"

namespace hmco {
namespace {

std::unique_ptr<Scenario> make(Lanes* lanes) { return std::make_unique<SeesawScenario>(lanes); }

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for the descriptions only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

// [scenario]: SeesawOptions (seesaw_options.hpp).
const FieldList<SeesawOptions>& seesaw_fields() {
  using S = SeesawOptions;
  static const FieldList<S> fields = {
      field<&S::inertia>({.key = "scenario.inertia", .unit = "kg m²", .range = open_lo(0, 1e6),
                          .meaning = "J, the beam's inertia; thesis §5.2.2"}),
      field<&S::human_kp>({.key = "scenario.human_kp", .unit = "N m/rad", .range = closed(0, 1e6),
                           .meaning = "fixed human stiffness k_ph; thesis §5.2.2"}),
      field<&S::human_kd>({.key = "scenario.human_kd", .unit = "N m s/rad", .range = closed(0, 1e6),
                           .meaning = "fixed human damping k_dh; thesis §5.2.2"}),
      field<&S::human_noise>({.key = "scenario.human_noise", .unit = "N m", .range = closed(0, 1e6),
                              .meaning = "human torque noise U(−a, a); chosen here"}),
      field<&S::start>({.key = "scenario.start", .meaning = "episode start: φ ~ U(−angle0_max, angle0_max) or φ = angle0"},
                       std::span<const StartMode>(kSeesawStartModes)),
      field<&S::angle0_max>({.key = "scenario.angle0_max", .unit = "rad", .range = closed(0, 3.14159),
                             .meaning = "random start bound; chosen here"}),
      field<&S::angle0>({.key = "scenario.angle0", .unit = "rad", .range = closed(-3.14159, 3.14159),
                         .meaning = "fixed start angle"}),
      field<&S::fall_angle>({.key = "scenario.fall_angle", .unit = "rad", .range = closed(0, 1e6),
                             .meaning = "episode ends when |φ| exceeds this; 0 = never"}),
  };
  return fields;
}

// The seesaw's key of an agent's exploration (an AgentOptions member).
const FieldList<AgentOptions>& exploration_fields() {
  static const FieldList<AgentOptions> fields = {
      field<&AgentOptions::exploration>({.key = "agents.*.exploration",
                                         .meaning = "Gaussian noise on the torque (Eq. 5.11) or on the gains"}),
  };
  return fields;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// An agent's gains as the study file states them; build_agent turns them into the learned
// parameters (init, box) and the fixed gains of AgentOptions.
struct AgentGains {
  std::vector<Gain> learns{Gain::kKd};  // the gains it learns; the others stay at their init
  double init_kp = 0.0;             // initial (learned) or fixed k_p [N m/rad]
  double init_kd = 1.0;             // initial (learned) or fixed k_d [N m s/rad]; chosen here (k_dm = 1)
  std::array<double, 2> bounds_kp{-kInf, kInf};  // box on a learned k_p; none
  std::array<double, 2> bounds_kd{-kInf, kInf};  // box on a learned k_d; none

  bool operator==(const AgentGains&) const = default;
};

const FieldList<AgentGains>& gain_fields() {
  using G = AgentGains;
  static const FieldList<G> fields = {
      field<&G::learns>({.key = "agents.*.learns", .sweepable = false,
                         .meaning = "gains this agent learns; the others stay at init"}),
      field<&G::init_kp>({.key = "agents.*.init.kp", .unit = "N m/rad", .range = closed(-1e6, 1e6),
                          .meaning = "initial (learned) or fixed k_p"}),
      field<&G::init_kd>({.key = "agents.*.init.kd", .unit = "N m s/rad", .range = closed(-1e6, 1e6),
                          .meaning = "initial (learned) or fixed k_d; chosen here (k_dm = 1)"}),
      field<&G::bounds_kp>({.key = "agents.*.bounds.kp", .unit = "N m/rad", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)",
                            .default_doc = "none", .ordered = true, .optional = true, .meaning = "box on a learned k_p"}),
      field<&G::bounds_kd>({.key = "agents.*.bounds.kd", .unit = "N m s/rad",
                            .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .default_doc = "none", .ordered = true,
                            .optional = true, .meaning = "box on a learned k_d (thesis: [1, 250])"}),
  };
  return fields;
}

// [human]: the adapting human (engine/MODEL.md §6.4); "none" = the fixed human of §6.2.
const FieldList<SeesawHumanOptions>& human_fields() {
  using H = SeesawHumanOptions;
  static const FieldList<H> fields = {
      field<&H::adapt>({.key = "human.adapt",
                        .meaning = "human adaptation after every episode: none (fixed gains) or error_effort, k_ph ← "
                                   "clamp(f·k_ph + g·E_n, kp_min, kp_max), E_n = mean |φ| (Emken et al. 2007)"}),
      field<&H::retention>({.key = "human.retention", .range = open_lo(0, 1),
                            .meaning = "f, per-episode retention of k_ph (1 − f = effort-saving forgetting); chosen "
                                       "here"}),
      field<&H::rate>({.key = "human.rate", .unit = "N m/rad per rad", .range = closed(0, 1e6),
                       .meaning = "g, error gain; chosen here: k_ph = 10 is the fixed point at the thesis start "
                                  "(g·E/(1 − f) with E ≈ 0.1 rad at k_dm = 1)"}),
      field<&H::kp_min>({.key = "human.kp_min", .unit = "N m/rad", .range = closed(0, 1e6),
                         .meaning = "lower clamp of the adapting k_ph"}),
      field<&H::kp_max>({.key = "human.kp_max", .unit = "N m/rad", .range = closed(0, 1e6),
                         .meaning = "upper clamp of the adapting k_ph"}),
  };
  return fields;
}

#pragma GCC diagnostic pop

// A seesaw's defaults of shared options (thesis §5.2.2 and chosen here): a longer episode, a larger
// exploration variance and a longer discount horizon than the joystick's.
void defaults(CellOptions* cell, AgentOptions* agent) {
  cell->learning.horizon = 120;
  cell->learning.gamma = 0.95;
  agent->sigma = 1.0;
}

void build(const ConfigValues& t, CellOptions* cell) {
  t.read(seesaw_fields(), &seesaw_options(*cell));
  // The adapting human (engine/MODEL.md §6.4): only a cell whose human adapts carries options, so a
  // study without [human] (or with adapt = "none") builds exactly the cells it built before.
  SeesawHumanOptions h;
  t.read(human_fields(), &h);
  if (h.adapt != HumanAdapt::kNone) cell->registered.set(h);
}

// The adapting human's cross-field rules, for studies built in code too (hmco::is_valid calls it
// after the rules of the descriptions, which hold the [human] ranges and choices).
std::optional<OptionViolation> check(const CellOptions& cell) {
  const SeesawHumanOptions* h = cell.registered.get<SeesawHumanOptions>();
  if (!h) return std::nullopt;
  if (!(h->kp_min <= h->kp_max))
    return OptionViolation{"human.kp_min", "human.kp_min = " + bound_text(h->kp_min) + " exceeds human.kp_max = " +
                                               bound_text(h->kp_max) + ": allowed kp_min ≤ kp_max"};
  const SeesawOptions& o = seesaw_options(cell);
  if (o.human_kp < h->kp_min || o.human_kp > h->kp_max)
    return OptionViolation{"scenario.human_kp", "scenario.human_kp must lie in [human.kp_min, human.kp_max] when the human adapts"};
  return std::nullopt;
}


std::string learns_text(const std::vector<int>& learns) {
  std::string out = "[";
  for (std::size_t i = 0; i < learns.size(); ++i) {
    const Gain g = static_cast<Gain>(learns[i]);
    out += (i ? ", " : "") + (is_named(g) ? quoted(to_string(g)) : std::to_string(learns[i]));
  }
  return out + "]";
}

bool learns_gain(const AgentOptions& a, Gain g) {
  return std::find(a.learns.begin(), a.learns.end(), static_cast<int>(g)) != a.learns.end();
}

const Field& gain_field(Gain g) {
  static const Field& kp = *gain_fields().find("agents.*.init.kp");
  static const Field& kd = *gain_fields().find("agents.*.init.kd");
  return g == Gain::kKp ? kp : kd;
}

// An agent of the gains family; its learned gains non-empty, each a gain, ascending, once each; the
// gains it applies but does not learn within the range of their init.
std::optional<OptionViolation> check_agent(const CellOptions&, const AgentOptions& a, const std::string& agent) {
  if (a.policy != PolicyFamily::kGains) {
    const std::string key = agent + ".policy";
    const std::string policy =
        is_named(a.policy) ? quoted(to_string(a.policy)) : std::to_string(static_cast<int>(a.policy));
    return OptionViolation{key, key + " = " + policy + " is not allowed in a seesaw study: allowed " +
                                    quoted(to_string(PolicyFamily::kGains)) + " (the learned controller gains)"};
  }
  bool ok = !a.learns.empty();
  for (std::size_t i = 0; ok && i < a.learns.size(); ++i)
    ok = is_named(static_cast<Gain>(a.learns[i])) && (i == 0 || a.learns[i] > a.learns[i - 1]);
  if (!ok) {
    const std::string key = agent + ".learns";
    if (a.learns.empty())
      return OptionViolation{key, key + " = [] is empty: allowed non-empty list of unique " + choices_text<Gain>()};
    return OptionViolation{key, key + " = " + learns_text(a.learns) + " must list each gain once, in the order " +
                                    choices_text<Gain>() + " (AgentOptions::learns holds gain indices, ascending)"};
  }
  if (!learns_gain(a, Gain::kKp))
    if (auto v = range_violation(agent + ".init.kp", a.fixed_kp, gain_field(Gain::kKp))) return v;
  if (!learns_gain(a, Gain::kKd))
    if (auto v = range_violation(agent + ".init.kd", a.fixed_kd, gain_field(Gain::kKd))) return v;
  return std::nullopt;
}

// One parameter per learned gain, with the range of its init.
std::size_t agent_params(const AgentOptions& a) { return a.learns.size(); }

ParamRule param_rule(const AgentOptions& a, std::size_t h) {
  const Gain g = static_cast<Gain>(a.learns[h]);
  return {&gain_field(g), std::string(to_string(g))};
}

// What SeesawScenario's constructor and start_run allocate for a block (`hmco plan`).
ScenarioMemory memory(const CellOptions& first) {
  ScenarioMemory m = lane_state_memory<SeesawState, SeesawScenario>(first);  // seesaw_state.hpp
  // kernel_.agents, reserved once.
  m.block_allocations.push_back(static_cast<std::int64_t>(first.agents.size() * sizeof(SeesawAgentArrays)));
  return m;
}

// The time response of given gains (thesis Figs. 5.13, 5.19) from φ = start, ω = 0; without a start,
// scenario.angle0 (fixed starts) or angle0_max (random starts).
Rollout rollout(const CellOptions& cell, const std::vector<double>& theta, int steps, std::optional<double> start) {
  const SeesawOptions& o = seesaw_options(cell);
  const double angle0 = start ? *start : o.start == StartMode::kFixed ? o.angle0 : o.angle0_max;
  return rollout_columns(simulate_seesaw(cell, theta, steps, angle0));
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  t.read(exploration_fields(), a, prefix);
  AgentGains g;
  t.read(gain_fields(), &g, prefix);
  a->policy = PolicyFamily::kGains;
  const std::string learns_key = prefix + ".learns";
  // Gains in table order (kp, kd): AgentOptions::learns is ascending whatever the file's order.
  for (const EnumName<Gain>& gain : kGainNames) {
    const bool kp = gain.value == Gain::kKp;
    const std::string name(gain.name), bounds_key = prefix + ".bounds." + name;
    const double init = kp ? g.init_kp : g.init_kd;
    if (std::find(g.learns.begin(), g.learns.end(), gain.value) != g.learns.end()) {
      const std::array<double, 2>& box = kp ? g.bounds_kp : g.bounds_kd;
      a->learns.push_back(static_cast<int>(gain.value));
      a->init.push_back(init);
      a->lower.push_back(box[0]);
      a->upper.push_back(box[1]);
      continue;
    }
    if (t.has(bounds_key)) {  // a file rule: the engine has no box for a gain it does not learn
      throw OptionError({bounds_key, bounds_key + " is set but " + learns_key + " = " + t.literal(learns_key) +
                                         " does not learn " + name + ": bounds are allowed only for learned gains"});
    }
    (kp ? a->fixed_kp : a->fixed_kd) = init;
  }
  describe_parameters(a);
}

// ["kd"]: gain names as the study file writes the list.
std::string learns_literal(const std::vector<std::string>& names) {
  std::string out = "[";
  for (const std::string& name : names) {
    out += out.size() > 1 ? ", \"" : "\"";
    out += name;
    out += '"';
  }
  return out + "]";
}

// The gains of several agents sum, so each gain has one learner.
std::optional<OptionViolation> check_config(const ConfigValues& t, std::span<const std::string> agents) {
  std::map<std::string, std::string> learner_of;  // gain → agent that learns it
  for (const std::string& prefix : agents) {
    std::string source = prefix + ".learns";
    std::vector<std::string> learns;
    if (t.has(prefix + ".learns")) {
      learns = t.texts(prefix + ".learns");
    } else {
      for (Gain g : AgentGains{}.learns) learns.emplace_back(to_string(g));
      source += " (default " + learns_literal(learns) + ")";
    }
    for (const std::string& gain : learns) {
      if (auto [it, fresh] = learner_of.emplace(gain, prefix); !fresh) {
        return OptionViolation{prefix + ".learns", source + ": gain \"" + gain + "\" is also learned by " +
                                                       it->second + " (overlapping learns: each gain has one learner)"};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

ScenarioRegistration seesaw_registration() {
  ScenarioRegistration r;
  r.name = "seesaw";
  r.reference = "engine/MODEL.md §6.2";
  r.make = &make;
  // Its per-run outputs (engine/scenarios/run_output.hpp); the schema-2 names are the variables
  // that held them before scenarios declared outputs (analysis/results/FORMAT.md).
  const auto adapts = [](const CellOptions& c) { return seesaw_human(c) != nullptr; };
  r.outputs = {
      {.name = "zeta", .shape = OutputShape::kUpdate, .source = OutputSource::kStepMean,
       .slot = SeesawScenario::kZetaSlot, .units = "1",
       .long_name = "mean damping ratio of the applied gains over the loop's steps (engine/MODEL.md 6.2)",
       .schema2_name = "zeta"},
      {.name = "human_kp", .shape = OutputShape::kUpdate, .source = OutputSource::kState,
       .slot = SeesawScenario::kHumanKpState, .units = "N m/rad",
       .long_name = "stiffness k_ph of the adapting human after the update (human.adapt, engine/MODEL.md 6.4; NaN "
                    "for a fixed human)",
       .present = adapts, .schema2_name = "human_kp"},
      {.name = "human_kp_final", .shape = OutputShape::kRun, .source = OutputSource::kState,
       .slot = SeesawScenario::kHumanKpState, .units = "N m/rad",
       .long_name = "stiffness k_ph of the adapting human at the end of the run (NaN for a fixed human)",
       .present = adapts, .schema2_name = "human_kp_final"},
  };
  r.check = &check;
  r.check_agent = &check_agent;
  r.agent_params = &agent_params;
  r.param_rule = &param_rule;
  r.memory = &memory;
  r.rollout = &rollout;
  r.options = {registered_group(seesaw_fields()), layout_group(gain_fields()),
               agent_group(exploration_fields()), registered_group(human_fields())};
  r.defaults = &defaults;
  r.build = &build;
  r.build_agent = &build_agent;
  r.check_config = &check_config;
  return r;
}

}  // namespace hmco
