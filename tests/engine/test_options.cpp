// engine/options: the enums' name tables (to_string / parse, no fall-through) and hmco::is_valid:
// every range and choice a description states (engine/fields.hpp), at each finite bound (just
// inside, just outside), set through the descriptions' own setters, and every cross-field rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/option_groups.hpp"
#include "engine/options.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick_builders.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "engine/study_builders.hpp"
#include "tests/engine/option_values.hpp"

namespace hmco {
namespace {

using testing::other_value;
using testing::same_value;
using testing::user_key;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Names --------------------------------------------------------------------------------------

template <NamedEnum E>
void expect_table_round_trips(const char* enum_name) {
  SCOPED_TRACE(enum_name);
  std::set<std::string_view> names;
  std::set<int> values;
  int expected_value = 0;
  for (const EnumName<E>& n : enum_names(E{})) {
    EXPECT_EQ(to_string(n.value), n.name);
    E parsed = static_cast<E>(-1);
    ASSERT_TRUE(parse(n.name, &parsed)) << n.name;
    EXPECT_EQ(parsed, n.value) << n.name;
    EXPECT_TRUE(is_named(n.value));
    EXPECT_TRUE(names.insert(n.name).second) << "duplicate name " << n.name;
    EXPECT_TRUE(values.insert(static_cast<int>(n.value)).second) << "duplicate value of " << n.name;
    // Table order is the enum's: every value 0..N-1 has a name (a gap means a missing row).
    EXPECT_EQ(static_cast<int>(n.value), expected_value++) << n.name;
  }
  EXPECT_FALSE(names.empty());
}

template <NamedEnum E>
void expect_unknown_names_fail(const char* enum_name) {
  SCOPED_TRACE(enum_name);
  const std::string first(enum_names(E{})[0].name);
  for (const std::string& bad : {std::string(), std::string("bogus"), " " + first, first + " ", first + "x",
                                 first.substr(0, first.size() - 1), std::string(1, static_cast<char>(std::toupper(
                                                                                       first[0]))) + first.substr(1),
                                 first + std::string(1, '\0')}) {
    const E sentinel = enum_names(E{}).back().value;
    E value = sentinel;
    EXPECT_FALSE(parse(bad, &value)) << "'" << bad << "'";
    EXPECT_EQ(value, sentinel) << "parse must leave the value unchanged on failure: '" << bad << "'";
  }
  const E cast = static_cast<E>(99);
  EXPECT_EQ(to_string(cast), "unknown");
  EXPECT_FALSE(is_named(cast));
}

#define HMCO_FOR_EACH_ENUM(CHECK)                                                                              \
  CHECK<ScenarioKind>("ScenarioKind");                                                                         \
  CHECK<StartMode>("StartMode");                                                                               \
  CHECK<TwistField>("TwistField");                                                                             \
  CHECK<PolicyFamily>("PolicyFamily");                                                                         \
  CHECK<Exploration>("Exploration");                                                                           \
  CHECK<UpdateRule>("UpdateRule");                                                                             \
  CHECK<AlphaSchedule>("AlphaSchedule");                                                                       \
  CHECK<ReturnKind>("ReturnKind");                                                                             \
  CHECK<Streams>("Streams");                                                                                   \
  CHECK<Gain>("Gain")

TEST(OptionNames, EveryTableRoundTrips) { HMCO_FOR_EACH_ENUM(expect_table_round_trips); }

TEST(OptionNames, UnknownNamesFailWithoutFallThrough) { HMCO_FOR_EACH_ENUM(expect_unknown_names_fail); }

// The names are the study-file and result-file format: a changed name breaks every existing file.
TEST(OptionNames, NamesAreTheFileFormat) {
  EXPECT_EQ(to_string(ScenarioKind::kJoystick), "joystick");
  EXPECT_EQ(to_string(ScenarioKind::kSeesaw), "seesaw");
  EXPECT_EQ(to_string(StartMode::kFixed), "fixed");
  EXPECT_EQ(to_string(StartMode::kRandom), "random");
  EXPECT_EQ(to_string(StartMode::kContinue), "continue");
  EXPECT_EQ(to_string(TwistField::kUniform), "uniform");
  EXPECT_EQ(to_string(TwistField::kLinearX), "linear_x");
  EXPECT_EQ(to_string(TwistField::kVortex), "vortex");
  EXPECT_EQ(to_string(PolicyFamily::kRotation), "rotation");
  EXPECT_EQ(to_string(PolicyFamily::kRbf), "rbf");
  EXPECT_EQ(to_string(PolicyFamily::kGains), "gains");
  EXPECT_EQ(to_string(Exploration::kAction), "action");
  EXPECT_EQ(to_string(Exploration::kGain), "gain");
  EXPECT_EQ(to_string(UpdateRule::kSga), "sga");
  EXPECT_EQ(to_string(UpdateRule::kLm), "lm");
  EXPECT_EQ(to_string(UpdateRule::kNatural), "natural");
  EXPECT_EQ(to_string(AlphaSchedule::kHarmonic), "harmonic");
  EXPECT_EQ(to_string(AlphaSchedule::kConstant), "constant");
  EXPECT_EQ(to_string(AlphaSchedule::kPower), "power");
  EXPECT_EQ(to_string(ReturnKind::kDiscounted), "discounted");
  EXPECT_EQ(to_string(ReturnKind::kThesis), "thesis");
  EXPECT_EQ(to_string(Streams::kIndependent), "independent");
  EXPECT_EQ(to_string(Streams::kPaired), "paired");
  EXPECT_EQ(to_string(Gain::kKp), "kp");
  EXPECT_EQ(to_string(Gain::kKd), "kd");
  EXPECT_EQ(static_cast<int>(Gain::kKp), 0);  // AgentOptions::learns indices
  EXPECT_EQ(static_cast<int>(Gain::kKd), 1);
}

TEST(OptionNames, ParseAndToStringAreConstexpr) {
  static_assert(to_string(UpdateRule::kNatural) == "natural");
  static_assert([] {
    TwistField f = TwistField::kUniform;
    return parse("vortex", &f) && f == TwistField::kVortex && !parse("Vortex", &f) && f == TwistField::kVortex;
  }());
  SUCCEED();
}

TEST(OptionNames, SubsetsAreNamedAndDistinct) {
  EXPECT_EQ(std::size(kSeesawStartModes), 2u);
  EXPECT_EQ(kSeesawStartModes[0], SeesawOptions{}.start);  // the default first
  EXPECT_NE(kSeesawStartModes[0], kSeesawStartModes[1]);
  for (StartMode m : kSeesawStartModes) EXPECT_TRUE(is_named(m));
  EXPECT_EQ(kJoystickPolicies[0], AgentOptions{}.policy);
  EXPECT_NE(kJoystickPolicies[0], kJoystickPolicies[1]);
  for (PolicyFamily p : kJoystickPolicies) EXPECT_NE(p, PolicyFamily::kGains);
}

// ---- Number texts -------------------------------------------------------------------------------

TEST(OptionTexts, BoundsIntervalsAndFloats) {
  EXPECT_EQ(bound_text(1e6), "1e6");
  EXPECT_EQ(bound_text(100000), "100000");
  EXPECT_EQ(bound_text(-kInf), "-inf");
  EXPECT_EQ(bound_text(3.14159), "3.14159");
  EXPECT_EQ(interval_text(Interval{0, 1, false, true}), "[0, 1)");
  EXPECT_EQ(interval_text(Interval{0, kInf, false, false}), "[0, inf)");
  EXPECT_EQ(interval_text(Interval{0, 1e12, true, false}), "(0, 1e12]");
  EXPECT_EQ(float_literal(70), "70.0");
  EXPECT_EQ(float_literal(0.1), "0.1");
  EXPECT_EQ(float_literal(1e300), "1e+300");
  EXPECT_EQ(float_literal(kNaN), "nan");
  EXPECT_EQ(float_literal(-kInf), "-inf");
}

TEST(OptionTexts, IntervalContains) {
  const Interval closed{0, 1}, half_open{0, 1, false, true}, open_lo{0, 1, true, false};
  EXPECT_TRUE(closed.contains(0));
  EXPECT_TRUE(closed.contains(1));
  EXPECT_FALSE(half_open.contains(1));
  EXPECT_FALSE(open_lo.contains(0));
  EXPECT_FALSE(closed.contains(kNaN));
  EXPECT_TRUE(Interval{}.contains(kInf));  // unbounded, ±inf included (bounds boxes)
}

// ---- is_valid: base cells -----------------------------------------------------------------------

CellOptions joystick_cell() {
  CellOptions c;
  c.scenario = ScenarioKind::kJoystick;
  c.agents.push_back(joystick_agent("machine", 0.0, 0.1));
  return c;
}

CellOptions seesaw_cell() {  // learns kd; kp is a fixed gain (fixed_kp)
  CellOptions c;
  c.scenario = ScenarioKind::kSeesaw;
  c.learning.horizon = 120;
  c.learning.gamma = 0.95;
  c.agents.push_back(seesaw_agent("machine", {1}, 1.0, 0.0, 1.0));
  return c;
}

std::string violation_key(const CellOptions& c) {
  const std::optional<OptionViolation> v = find_violation(c);
  return v ? v->key : "";
}

std::string violation_message(const CellOptions& c) {
  std::string why;
  EXPECT_FALSE(is_valid(c, &why));
  return why;
}

#define EXPECT_VALID(cell)                                                                                     \
  do {                                                                                                         \
    std::string why_;                                                                                          \
    EXPECT_TRUE(is_valid(cell, &why_)) << why_;                                                                \
  } while (0)

TEST(OptionValidity, BuiltCellsAreValid) {
  EXPECT_VALID(joystick_cell());
  EXPECT_VALID(seesaw_cell());
  CellOptions rbf = joystick_cell();
  rbf.agents[0] = joystick_agent("machine", 0.3, 0.1, 5);
  EXPECT_VALID(rbf);
  CellOptions duo = seesaw_cell();
  duo.agents = {seesaw_agent("m1", {0}, 1.0, 5.0, 0.0, Exploration::kGain), seesaw_agent("m2", {1}, 2.0, 0.0, 2.0)};
  EXPECT_VALID(duo);
  EXPECT_TRUE(is_valid(duo, nullptr));
}

TEST(OptionValidity, WhyIsUntouchedOnSuccessAndSetOnFailure) {
  std::string why = "unchanged";
  EXPECT_TRUE(is_valid(joystick_cell(), &why));
  EXPECT_EQ(why, "unchanged");
  CellOptions c = joystick_cell();
  c.learning.gamma = 1.0;
  EXPECT_FALSE(is_valid(c, &why));
  EXPECT_EQ(why, "learning.gamma = 1.0 is out of range: allowed [0, 1)");
  EXPECT_FALSE(is_valid(c, nullptr));
}

TEST(OptionValidity, ADefaultCellHasNoAgents) {
  EXPECT_EQ(violation_key(CellOptions{}), "agents");
  EXPECT_EQ(violation_message(CellOptions{}), "agents is empty: allowed at least one agent");
}

// ---- is_valid: every described rule, from the descriptions --------------------------------------

// The built-in kinds and a valid cell of each: the fields' setters (hmco::set_option) change one
// option of it at a time.
CellOptions cell_of(ScenarioKind kind) { return kind == ScenarioKind::kJoystick ? joystick_cell() : seesaw_cell(); }
constexpr ScenarioKind kKinds[] = {ScenarioKind::kJoystick, ScenarioKind::kSeesaw};

// The setters reach the member the getter reads, for every field a cell keeps; a parameter layout,
// which the cell does not keep, has none.
TEST(OptionFields, EverySetterChangesWhatItsGetterReads) {
  for (ScenarioKind kind : kKinds) {
    for (const OptionsGroup* g : options_of(kind)) {
      for (const Field& f : g->fields) {
        if (f.key == "scenario.kind") continue;  // changes the kind, and with it which fields there are
        CellOptions c = cell_of(kind);
        const std::optional<FieldValue> before = get_option(c, f.key);
        ASSERT_TRUE(before) << f.key;
        const FieldValue changed = other_value(f, *before);
        ASSERT_FALSE(same_value(changed, *before)) << f.key;
        EXPECT_EQ(set_option(&c, f.key, changed), g->kept) << f.key;
        if (g->kept) {
          EXPECT_TRUE(same_value(*get_option(c, f.key), changed)) << f.key;
        }
      }
    }
  }
  CellOptions c = joystick_cell();
  EXPECT_FALSE(set_option(&c, "learning.gama", 0.5));
  EXPECT_FALSE(set_option(&c, "scenario.inertia", 2.0)) << "a seesaw key in a joystick cell";
  EXPECT_FALSE(set_option(&c, "agents.*.sigma", 0.5, 1)) << "no second agent";
  EXPECT_FALSE(set_option(&c, "learning.max_updates", 2.5)) << "an integer member";
  EXPECT_FALSE(set_option(&c, "learning.gamma", std::string("x")));
}

// Values at each finite bound in engine units: {value, inside?}. Integers step by 1, floats by one ulp.
std::vector<std::pair<double, bool>> probes(const Field& f) {
  std::vector<std::pair<double, bool>> out;
  const bool integer = f.type == FieldType::kInt;
  const auto step = [&](double x, double toward) {
    return integer ? x + (toward > x ? 1 : -1) : std::nextafter(x, toward);
  };
  if (std::isfinite(f.range.lo)) {
    const double lo = f.range.lo * f.to_engine();
    out.push_back({lo, !f.range.lo_open});
    out.push_back({step(lo, kInf), true});
    out.push_back({step(lo, -kInf), false});
  }
  if (std::isfinite(f.range.hi)) {
    const double hi = f.range.hi * f.to_engine();
    out.push_back({hi, !f.range.hi_open});
    out.push_back({step(hi, -kInf), true});
    out.push_back({step(hi, kInf), false});
  }
  if (!integer) {
    out.push_back({kNaN, false});
    out.push_back({kInf, false});
    out.push_back({-kInf, false});
  }
  return out;
}

// Every range a description states holds for studies built in code: one past a bound is rejected
// with a message naming the key, the value and the range; at and inside the bound the range rule
// passes (another rule may still name the key: n_min = 1e7 exceeds n_max).
TEST(OptionRanges, EachBoundJustInsideAndJustOutside) {
  int checked = 0;
  for (ScenarioKind kind : kKinds) {
    for (const OptionsGroup* g : options_of(kind)) {
      if (!g->kept) continue;
      for (const Field& f : g->fields) {
        if (f.type != FieldType::kFloat && f.type != FieldType::kInt) continue;
        ++checked;
        for (const auto& [value, in] : probes(f)) {
          CellOptions c = cell_of(kind);
          ASSERT_TRUE(set_option(&c, f.key, f.type == FieldType::kInt ? FieldValue(static_cast<std::int64_t>(value))
                                                                      : FieldValue(value)))
              << f.key << " = " << value;
          const std::optional<OptionViolation> v = find_violation(c);
          const bool out_of_range = v && v->key == user_key(f.key) &&
                                    v->message.find(" is out of range: allowed ") != std::string::npos;
          EXPECT_EQ(out_of_range, !in) << f.key << " = " << value << " (engine units): " << (v ? v->message : "valid");
          if (!in && v) {
            EXPECT_EQ(v->key, user_key(f.key)) << v->message;
            EXPECT_EQ(v->message.rfind(user_key(f.key) + " = ", 0), 0u) << v->message;
            EXPECT_NE(v->message.find("is out of range: allowed " + interval_text(f.range)), std::string::npos)
                << v->message;
          }
        }
      }
    }
  }
  EXPECT_GE(checked, 40) << "the built-in descriptions hold some 45 numeric fields";
}

// Every enum a cell keeps takes exactly its allowed values: each is accepted, a value outside the
// table and a named value outside the subset are rejected naming the key and the choices.
TEST(OptionChoices, EveryEnumFieldTakesExactlyItsAllowedValues) {
  for (ScenarioKind kind : kKinds) {
    for (const OptionsGroup* g : options_of(kind)) {
      if (!g->kept) continue;
      for (const Field& f : g->fields) {
        if (f.type != FieldType::kEnum || f.key == "scenario.kind") continue;
        std::string choices;
        for (const EnumChoice& a : f.allowed)
          choices += (choices.empty() ? "\"" : ", \"") + std::string(a.name) + "\"";
        for (const EnumChoice& n : f.names) {
          CellOptions c = cell_of(kind);
          ASSERT_TRUE(set_option(&c, f.key, n.value)) << f.key;
          const std::optional<OptionViolation> v = find_violation(c);
          const bool rejected =
              v && v->key == user_key(f.key) && v->message.find("not an allowed value") != std::string::npos;
          EXPECT_EQ(rejected, !f.allows(n.value)) << f.key << " = " << n.name << ": " << (v ? v->message : "valid");
          if (rejected) {
            EXPECT_EQ(v->message,
                      user_key(f.key) + " = \"" + std::string(n.name) + "\" is not an allowed value: allowed " + choices);
          }
        }
        CellOptions c = cell_of(kind);
        ASSERT_TRUE(set_option(&c, f.key, std::int64_t{99})) << f.key;
        EXPECT_EQ(violation_message(c), user_key(f.key) + " = 99 is not an allowed value: allowed " + choices);
      }
    }
  }
}

TEST(OptionRanges, DegreesAreShownInDegrees) {
  CellOptions c = joystick_cell();
  joystick_options(c).twist_rad = 3700 * kDegToRad;
  EXPECT_EQ(violation_message(c), "scenario.twist_deg = 3700.0 is out of range: allowed [-3600, 3600]");
  c = joystick_cell();
  joystick_options(c).human_noise_rad = 180 * kDegToRad;
  EXPECT_EQ(violation_message(c), "scenario.human_noise_deg = 180.0 is out of range: allowed [0, 180)");
  // Any degree value the config accepts passes: the bound is converted exactly as the value is.
  c = joystick_cell();
  joystick_options(c).twist_rad = 3600 * kDegToRad;
  joystick_options(c).twist_end_rad = -3600 * kDegToRad;
  c.agents[0].init = {3600 * kDegToRad};
  EXPECT_VALID(c);
}

TEST(OptionRanges, IntegersAreShownAsIntegers) {
  CellOptions c = joystick_cell();
  c.learning.horizon = 0;
  EXPECT_EQ(violation_message(c), "scenario.horizon = 0 is out of range: allowed [1, 1e6]");
  c = joystick_cell();
  c.learning.max_episodes = 1000000000001;
  EXPECT_EQ(violation_message(c), "learning.max_episodes = 1000000000001 is out of range: allowed [1, 1e12]");
}

TEST(OptionRanges, UnnamedAgentsAreAddressedByIndex) {
  CellOptions c = joystick_cell();
  c.agents[0].name.clear();
  c.agents[0].sigma = 0;
  EXPECT_EQ(violation_key(c), "agents[0].sigma");
}

// ---- is_valid: cross-field and layout rules ------------------------------------------------------

TEST(OptionRules, NMinAtMostNMax) {
  CellOptions c = joystick_cell();
  c.learning.n_min = c.learning.n_max = 10;
  EXPECT_VALID(c);
  c.learning.n_min = 11;
  EXPECT_EQ(violation_key(c), "learning.n_min");
  EXPECT_EQ(violation_message(c), "learning.n_min = 11 exceeds learning.n_max = 10: allowed n_min in [2, n_max]");
}

TEST(OptionRules, SigmaMinAtMostSigma) {
  CellOptions c = joystick_cell();
  c.agents[0].sigma_min = c.agents[0].sigma;
  EXPECT_VALID(c);
  c.agents[0].sigma = 0.1;
  c.agents[0].sigma_min = std::nextafter(0.1, 1.0);
  EXPECT_EQ(violation_key(c), "agents.machine.sigma_min");
  c.agents[0].sigma_min = 0.2;
  EXPECT_EQ(violation_message(c),
            "agents.machine.sigma_min = 0.2 exceeds agents.machine.sigma = 0.1: allowed (0, sigma]");
}

TEST(OptionRules, StartInsideTheScreen) {
  for (int axis = 0; axis < 2; ++axis) {
    auto at = [&](double v) {
      CellOptions c = joystick_cell();
      (axis == 0 ? joystick_options(c).start_x : joystick_options(c).start_y) = v;
      return c;
    };
    EXPECT_VALID(at(70.0));
    EXPECT_VALID(at(0.0));
    EXPECT_EQ(violation_key(at(std::nextafter(70.0, kInf))), "scenario.start_pos");
    EXPECT_EQ(violation_key(at(std::nextafter(0.0, -kInf))), "scenario.start_pos");
    EXPECT_EQ(violation_key(at(kNaN)), "scenario.start_pos");
  }
  CellOptions c = joystick_cell();
  joystick_options(c).start_x = 80;
  joystick_options(c).start_y = 10;
  EXPECT_EQ(violation_message(c), "scenario.start_pos = [80.0, 10.0] lies outside the screen: allowed [x, y] each "
                                  "in [0, scenario.screen = 70.0]");
}

TEST(OptionRules, ReachRadiusAtMostTheScreen) {
  CellOptions c = joystick_cell();
  joystick_options(c).reach_radius = 70.0;
  EXPECT_VALID(c);
  joystick_options(c).reach_radius = std::nextafter(70.0, kInf);
  EXPECT_EQ(violation_key(c), "scenario.reach_radius");
  joystick_options(c).reach_radius = 80;
  EXPECT_EQ(violation_message(c),
            "scenario.reach_radius = 80.0 exceeds the screen: allowed (0, scenario.screen = 70.0]");
}

TEST(OptionRules, InitWithinItsBox) {
  CellOptions c = joystick_cell();
  AgentOptions& a = c.agents[0];
  a.lower = {-10 * kDegToRad};
  a.upper = {10 * kDegToRad};
  for (double init : {-10 * kDegToRad, 0.0, 10 * kDegToRad}) {
    a.init = {init};
    EXPECT_VALID(c);
  }
  a.init = {std::nextafter(10 * kDegToRad, kInf)};
  EXPECT_EQ(violation_key(c), "agents.machine.init.theta_deg");
  a.init = {std::nextafter(-10 * kDegToRad, -kInf)};
  EXPECT_EQ(violation_key(c), "agents.machine.init.theta_deg");
  a.init = {20 * kDegToRad};
  EXPECT_EQ(violation_message(c), "agents.machine.init.theta_deg = 20.0 lies outside agents.machine.bounds.theta_deg "
                                  "= [-10.0, 10.0]: allowed init within the bounds");
}

TEST(OptionRules, BoxLoAtMostHi) {
  CellOptions c = seesaw_cell();
  AgentOptions& a = c.agents[0];
  a.lower = {1.0};
  a.upper = {1.0};
  EXPECT_VALID(c);
  a.upper = {std::nextafter(1.0, 0.0)};
  EXPECT_EQ(violation_key(c), "agents.machine.bounds.kd");
  EXPECT_NE(violation_message(c).find("has lo > hi"), std::string::npos);
  a.upper = {kNaN};
  EXPECT_EQ(violation_key(c), "agents.machine.bounds.kd");
  a.lower = {-kInf};
  a.upper = {kInf};
  EXPECT_VALID(c);
}

TEST(OptionRules, LearnedKpIsNamedKp) {
  CellOptions c = seesaw_cell();
  c.agents[0] = seesaw_agent("m", {0, 1}, 1.0, 2e6, 1.0);
  EXPECT_EQ(violation_key(c), "agents.m.init.kp");
  c.agents[0] = seesaw_agent("m", {0}, 1.0, 0.0, -2e6);  // kd fixed out of range
  EXPECT_EQ(violation_key(c), "agents.m.init.kd");
  c.agents[0] = seesaw_agent("m", {0}, 1.0, 0.0, -1e6);
  EXPECT_VALID(c);
}

TEST(OptionRules, TotalParameterLimits) {
  CellOptions c = joystick_cell();
  c.agents.clear();
  for (const char* name : {"a", "b", "c", "d"}) c.agents.push_back(joystick_agent(name, 0.0, 0.1, 32));
  ASSERT_EQ(total_params(c), kMaxParams);
  EXPECT_VALID(c);
  c.agents.push_back(joystick_agent("e", 0.0, 0.1));
  EXPECT_EQ(violation_key(c), "agents");
  EXPECT_EQ(violation_message(c), "agents: 4097 learned parameters in total: allowed at most 4096");

  CellOptions natural = joystick_cell();
  natural.learning.update = UpdateRule::kNatural;
  natural.agents[0] = joystick_agent("machine", 0.0, 0.1, 16);  // 256
  EXPECT_VALID(natural);
  natural.agents[0] = joystick_agent("machine", 0.0, 0.1, 17);  // 289
  EXPECT_EQ(violation_message(natural), "learning.update = \"natural\" needs at most 256 parameters in total, this "
                                        "study has 289: allowed \"sga\", \"lm\" here");
  natural.learning.update = UpdateRule::kLm;
  EXPECT_VALID(natural);
}

TEST(OptionRules, EnumValuesMustBeNamedAndAllowedForTheScenario) {
  CellOptions c = joystick_cell();
  joystick_options(c).twist_field = static_cast<TwistField>(7);
  EXPECT_EQ(violation_message(c),
            "scenario.twist_field = 7 is not an allowed value: allowed \"uniform\", \"linear_x\", \"vortex\"");
  c = joystick_cell();
  c.learning.update = static_cast<UpdateRule>(-1);
  EXPECT_EQ(violation_key(c), "learning.update");
  c = joystick_cell();
  c.scenario = static_cast<ScenarioKind>(2);
  EXPECT_EQ(violation_key(c), "scenario.kind");

  c = joystick_cell();
  joystick_options(c).start = StartMode::kContinue;
  EXPECT_VALID(c);
  CellOptions s = seesaw_cell();
  seesaw_options(s).start = StartMode::kFixed;
  EXPECT_VALID(s);
  seesaw_options(s).start = StartMode::kContinue;
  EXPECT_EQ(violation_message(s),
            "scenario.start = \"continue\" is not an allowed value: allowed \"random\", \"fixed\"");

  c = joystick_cell();
  c.agents[0].policy = PolicyFamily::kGains;
  EXPECT_EQ(violation_message(c),
            "agents.machine.policy = \"gains\" is not an allowed value: allowed \"rotation\", \"rbf\"");
  s = seesaw_cell();
  s.agents[0].policy = PolicyFamily::kRotation;
  EXPECT_EQ(violation_key(s), "agents.machine.policy");
  s = seesaw_cell();
  s.agents[0].exploration = static_cast<Exploration>(5);
  EXPECT_EQ(violation_key(s), "agents.machine.exploration");
}

TEST(OptionRules, SeesawLearnsEachGainOnceAscending) {
  for (const std::vector<int>& ok : {std::vector<int>{0}, {1}, {0, 1}}) {
    CellOptions c = seesaw_cell();
    c.agents[0] = seesaw_agent("machine", ok, 1.0, 0.0, 1.0);
    EXPECT_VALID(c);
  }
  for (const std::vector<int>& bad : {std::vector<int>{}, {1, 0}, {1, 1}, {2}, {-1}}) {
    CellOptions c = seesaw_cell();
    c.agents[0] = seesaw_agent("machine", bad, 1.0, 0.0, 1.0);
    EXPECT_EQ(violation_key(c), "agents.machine.learns") << violation_message(c);
  }
  CellOptions c = seesaw_cell();
  c.agents[0] = seesaw_agent("machine", {}, 1.0, 0.0, 1.0);
  EXPECT_EQ(violation_message(c),
            "agents.machine.learns = [] is empty: allowed non-empty list of unique \"kp\", \"kd\"");
}

TEST(OptionRules, ParameterLayoutMatchesTheFamily) {
  CellOptions c = joystick_cell();
  c.agents[0].init = {0.0, 0.0};
  EXPECT_EQ(violation_key(c), "agents.machine.init");
  c = joystick_cell();
  c.agents[0].upper.clear();
  EXPECT_EQ(violation_key(c), "agents.machine.bounds");
  c = joystick_cell();
  c.agents[0].param_names.clear();
  EXPECT_EQ(violation_key(c), "agents.machine.param_names");
  c = joystick_cell();
  c.agents[0].policy = PolicyFamily::kRbf;  // rbf_grid 1: one parameter, as the rotation family
  EXPECT_VALID(c);
  c.agents[0].rbf_grid = 2;  // 4 parameters, the layout still has 1
  EXPECT_EQ(violation_key(c), "agents.machine.init");
  CellOptions s = seesaw_cell();
  s.agents[0].learns = {0, 1};  // two gains, one init
  EXPECT_EQ(violation_key(s), "agents.machine.init");
}

// ---- A scenario's boxes (CellOptions::registered, engine/any_options.hpp) ------------------------

TEST(ScenarioBoxes, ABoxOfDefaultsEqualsNoBox) {
  CellOptions none, defaults;
  joystick_options(defaults);  // the mutable read makes a box of JoystickOptions{}
  ASSERT_NE(defaults.registered.get<JoystickOptions>(), nullptr);
  EXPECT_EQ(none.registered.get<JoystickOptions>(), nullptr);
  EXPECT_EQ(none, defaults);
  EXPECT_EQ(defaults, none);
  joystick_options(defaults).screen = 10.0;
  EXPECT_NE(none, defaults);
  EXPECT_NE(defaults, none);
}

TEST(ScenarioBoxes, OneBoxPerTypeEachSetAndComparedOnItsOwn) {
  CellOptions a, b;
  joystick_options(a).screen = 10.0;
  seesaw_options(a).inertia = 2.0;
  seesaw_options(b).inertia = 2.0;  // the other order
  joystick_options(b).screen = 10.0;
  EXPECT_EQ(a, b);
  JoystickOptions j;
  j.screen = 20.0;
  a.registered.set(j);  // replaces the joystick's box only
  EXPECT_EQ(joystick_options(std::as_const(a)).screen, 20.0);
  EXPECT_EQ(seesaw_options(std::as_const(a)).inertia, 2.0);
  EXPECT_NE(a, b);
  seesaw_options(b).inertia = 3.0;
  joystick_options(b).screen = 20.0;
  EXPECT_NE(a, b);  // equal joysticks, different seesaws
}

TEST(ScenarioBoxes, ChangingACopyLeavesTheOriginal) {
  CellOptions original;
  joystick_options(original).screen = 10.0;
  const JoystickOptions* shared = original.registered.get<JoystickOptions>();
  CellOptions copy = original;
  EXPECT_EQ(copy.registered.get<JoystickOptions>(), shared);  // copying a cell shares its boxes
  joystick_options(copy).screen = 20.0;
  EXPECT_EQ(joystick_options(std::as_const(original)).screen, 10.0);
  EXPECT_EQ(original.registered.get<JoystickOptions>(), shared);
  EXPECT_EQ(joystick_options(std::as_const(copy)).screen, 20.0);
}

// The built-ins' cross-field rules are their registrations' (engine/scenarios/<name>/), reached
// through hmco::is_valid like any scenario's.
TEST(ScenarioBoxes, BuiltInRulesAreTheirRegistrations) {
  const ScenarioRegistration* joystick = find_scenario(ScenarioKind::kJoystick);
  const ScenarioRegistration* seesaw = find_scenario(ScenarioKind::kSeesaw);
  ASSERT_TRUE(joystick && seesaw);
  CellOptions c = joystick_cell();
  joystick_options(c).start_x = 80.0;
  ASSERT_TRUE(joystick->check);
  const std::optional<OptionViolation> v = joystick->check(c);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->key, "scenario.start_pos");
  EXPECT_EQ(violation_key(c), "scenario.start_pos");
  CellOptions s = seesaw_cell();
  s.agents[0].learns.clear();
  ASSERT_TRUE(seesaw->check_agent);
  const std::optional<OptionViolation> w = seesaw->check_agent(s, s.agents[0], agent_key(s.agents[0], 0));
  ASSERT_TRUE(w);
  EXPECT_EQ(w->key, "agents.machine.learns");
  EXPECT_EQ(seesaw->agent_params(s.agents[0]), 0u);
  EXPECT_EQ(joystick->agent_params(joystick_agent("m", 0.0, 0.1, 3)), 9u);
}

// ---- run_study applies it -----------------------------------------------------------------------

TEST(OptionValidity, RunStudyRefusesAnInvalidCellBeforeAnyWork) {
  Study study = single_cell_study(joystick_cell(), 2);
  study.cells.push_back(study.cells[0]);
  study.cell_index = {{}, {}};
  study.cells[1].learning.gamma = 1.0;
  const std::vector<std::int64_t> runs{0, 1, 2, 3};
  int records = 0;
  EngineSummary summary;
  try {
    run_study(study, runs, EngineOptions{1, 1}, [&](RunRecord&&) { ++records; }, nullptr, &summary);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "run_study: cell 1: learning.gamma = 1.0 is out of range: allowed [0, 1)");
  }
  EXPECT_EQ(records, 0);

  study.cells[1].learning.gamma = std::nextafter(1.0, 0.0);
  study.cells[0].learning.max_updates = study.cells[1].learning.max_updates = 1;
  run_study(study, runs, EngineOptions{1, 1}, [&](RunRecord&&) { ++records; }, nullptr, &summary);
  EXPECT_EQ(records, 4);
}

}  // namespace
}  // namespace hmco
