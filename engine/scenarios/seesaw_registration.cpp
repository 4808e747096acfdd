// The seesaw's registration (engine/scenarios/registry.hpp): its kind, keys, builders, rules and
// the ζ statistic. Its options are SeesawOptions; their ranges and gain-layout rules are in
// engine/options.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "engine/scenarios/registry.hpp"
#include "engine/scenarios/seesaw.hpp"
#include "engine/scenarios/seesaw_human.hpp"
#include "engine/study_builders.hpp"

namespace hmco {
namespace {

using VT = ValueType;

constexpr Gain kDefaultLearns[] = {Gain::kKd};  // agents.*.learns when the file does not say

std::unique_ptr<Scenario> make(Lanes* lanes) { return std::make_unique<SeesawScenario>(lanes); }

std::string_view learns_literal() {
  std::string out = "[";
  for (Gain g : kDefaultLearns) {
    out += out.size() > 1 ? ", \"" : "\"";
    out += to_string(g);
    out += '"';
  }
  out += ']';
  return intern(std::move(out));
}

void build(const ConfigValues& t, CellOptions* cell) {
  SeesawOptions& s = cell->seesaw;
  s.inertia = t.number("scenario.inertia");
  s.human_kp = t.number("scenario.human_kp");
  s.human_kd = t.number("scenario.human_kd");
  s.human_noise = t.number("scenario.human_noise");
  s.start = t.enum_at<StartMode>("scenario.start");
  s.angle0_max = t.number("scenario.angle0_max");
  s.angle0 = t.number("scenario.angle0");
  s.fall_angle = t.number("scenario.fall_angle");
  // The adapting human (engine/MODEL.md §6.4): only a cell whose human adapts carries options, so a
  // study without [human] (or with adapt = "none") builds exactly the cells it built before.
  SeesawHumanOptions h;
  h.adapt = t.enum_at<HumanAdapt>("human.adapt");
  if (h.adapt == HumanAdapt::kNone) return;
  h.retention = t.number("human.retention");
  h.rate = t.number("human.rate");
  h.kp_min = t.number("human.kp_min");
  h.kp_max = t.number("human.kp_max");
  cell->registered = AnyOptions(h);
}

// The adapting human's cross-field rules, for studies built in code too (hmco::is_valid calls it
// after the shared rules, which hold the [human] ranges: engine/options.cpp).
std::optional<OptionViolation> check(const CellOptions& cell) {
  const SeesawHumanOptions* h = cell.registered.get<SeesawHumanOptions>();
  if (!h) return std::nullopt;
  if (!is_named(h->adapt)) return OptionViolation{"human.adapt", "human.adapt is not a known mode"};
  if (!(h->kp_min <= h->kp_max))
    return OptionViolation{"human.kp_min", "human.kp_min = " + bound_text(h->kp_min) + " exceeds human.kp_max = " +
                                               bound_text(h->kp_max) + ": allowed kp_min ≤ kp_max"};
  if (cell.seesaw.human_kp < h->kp_min || cell.seesaw.human_kp > h->kp_max)
    return OptionViolation{"scenario.human_kp", "scenario.human_kp must lie in [human.kp_min, human.kp_max] when the human adapts"};
  return std::nullopt;
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  a->policy = PolicyFamily::kGains;
  a->exploration = t.enum_at<Exploration>(prefix + ".exploration");
  const std::string learns_key = prefix + ".learns";
  std::vector<Gain> learned;
  for (const std::string& name : t.texts(learns_key)) {
    Gain gain{};
    if (!parse(name, &gain)) throw std::logic_error(learns_key + " names an unknown gain (internal: not validated)");
    learned.push_back(gain);
  }
  // Gains in table order (kp, kd): AgentOptions::learns is ascending whatever the file's order.
  for (const EnumName<Gain>& gain : kGainNames) {
    const std::string name(gain.name), bounds_key = prefix + ".bounds." + name;
    const double init = t.number(prefix + ".init." + name);
    if (std::find(learned.begin(), learned.end(), gain.value) != learned.end()) {
      double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
      if (t.has(bounds_key)) {
        const std::vector<double> box = t.numbers(bounds_key);
        lo = box.at(0);
        hi = box.at(1);
      }
      a->learns.push_back(static_cast<int>(gain.value));
      a->init.push_back(init);
      a->lower.push_back(lo);
      a->upper.push_back(hi);
      continue;
    }
    if (t.has(bounds_key)) {  // a file rule: the engine has no box for a gain it does not learn
      throw OptionError({bounds_key, bounds_key + " is set but " + learns_key + " = " + t.literal(learns_key) +
                                         " does not learn " + name + ": bounds are allowed only for learned gains"});
    }
    (gain.value == Gain::kKp ? a->fixed_kp : a->fixed_kd) = init;
  }
  describe_parameters(a);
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
      for (Gain g : kDefaultLearns) learns.emplace_back(to_string(g));
      source += " (default " + std::string(learns_literal()) + ")";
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

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for this table only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
ScenarioRegistration seesaw_registration() {
  ScenarioRegistration r;
  r.name = "seesaw";
  r.reference = "engine/MODEL.md §6.2";
  r.make = &make;
  r.records_zeta = true;  // the damping ratio of the applied gains (engine/MODEL.md §6.2)
  r.check = &check;
  r.build = &build;
  r.build_agent = &build_agent;
  r.check_config = &check_config;
  r.defaults = {{"scenario.horizon", "120"}, {"agents.*.sigma", "1.0"}, {"learning.gamma", "0.95"}};
  r.keys = {
      {.path = "scenario.inertia", .def = "1.0", .doc = "J [kg m²]; thesis §5.2.2"},
      {.path = "scenario.human_kp", .def = "10.0", .doc = "fixed human stiffness k_ph [N m/rad]; thesis §5.2.2"},
      {.path = "scenario.human_kd", .def = "0.0", .doc = "fixed human damping k_dh [N m s/rad]; thesis §5.2.2"},
      {.path = "scenario.human_noise", .def = "0.0", .doc = "human torque noise U(−a, a) [N m]; chosen here"},
      {.path = "scenario.start", .type = VT::kEnum, .choices = choices_of(std::span<const StartMode>(kSeesawStartModes)),
       .def = "\"random\"", .doc = "episode start: φ ~ U(−angle0_max, angle0_max) or φ = angle0"},
      {.path = "scenario.angle0_max", .def = "0.5", .doc = "random start bound [rad]; chosen here"},
      {.path = "scenario.angle0", .def = "0.5", .doc = "fixed start angle [rad]"},
      {.path = "scenario.fall_angle", .def = "0.0", .doc = "episode ends when |φ| exceeds this [rad]; 0 = never"},
      {.path = "agents.*.learns", .type = VT::kGainList, .choices = choices_of<Gain>(), .def = learns_literal(),
       .sweepable = false, .doc = "gains this agent learns; the others stay at init"},
      {.path = "agents.*.exploration", .type = VT::kEnum, .choices = choices_of<Exploration>(), .def = "\"action\"",
       .doc = "Gaussian noise on the torque (Eq. 5.11) or on the gains"},
      {.path = "agents.*.init.kp", .def = "0.0", .doc = "initial (learned) or fixed k_p [N m/rad]"},
      {.path = "agents.*.init.kd", .def = "1.0", .doc = "initial (learned) or fixed k_d [N m s/rad]; chosen here (k_dm = 1)"},
      {.path = "agents.*.bounds.kp", .type = VT::kNumberPair, .ordered = true, .def_doc = "none",
       .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on a learned k_p"},
      {.path = "agents.*.bounds.kd", .type = VT::kNumberPair, .ordered = true, .def_doc = "none",
       .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on a learned k_d (thesis: [1, 250])"},
      // [human] — the adapting human (engine/MODEL.md §6.4); "none" = the fixed human of §6.2.
      {.path = "human.adapt", .type = VT::kEnum, .choices = choices_of<HumanAdapt>(), .def = "\"none\"",
       .doc = "human adaptation after every episode: none (fixed gains) or error_effort, "
              "k_ph ← clamp(f·k_ph + g·E_n, kp_min, kp_max), E_n = mean |φ| (Emken et al. 2007)"},
      {.path = "human.retention", .def = "0.95",
       .doc = "f, per-episode retention of k_ph (1 − f = effort-saving forgetting); chosen here"},
      {.path = "human.rate", .def = "5.0",
       .doc = "g [N m/rad per rad], error gain; chosen here: k_ph = 10 is the fixed point at the thesis start "
              "(g·E/(1 − f) with E ≈ 0.1 rad at k_dm = 1)"},
      {.path = "human.kp_min", .def = "0.0", .doc = "lower clamp of the adapting k_ph [N m/rad]"},
      {.path = "human.kp_max", .def = "1000.0", .doc = "upper clamp of the adapting k_ph [N m/rad]"},
  };
  return r;
}
#pragma GCC diagnostic pop

}  // namespace hmco
