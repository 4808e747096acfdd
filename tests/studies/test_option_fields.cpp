// The study file is the options' descriptions (engine/fields.hpp) and nothing else: defaults are the
// members' initialisers, every key reaches its member and back, every range rejects one past its
// bounds naming the key and the range, `hmco keys` lists each described field once, and no member
// of a described struct lacks its line. Checks for any scenario: option_field_checks.hpp.
#include <gtest/gtest.h>

#include <utility>

#include "engine/scenarios/joystick/joystick_human.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_human.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "option_field_checks.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

constexpr ScenarioKind kBuiltIns[] = {ScenarioKind::kJoystick, ScenarioKind::kSeesaw};

TEST(OptionFields, DefaultsAreTheInitialisers) {
  for (ScenarioKind kind : kBuiltIns) expect_defaults_are_the_initialisers(kind);
}

TEST(OptionFields, StructsRoundTripThroughToml) {
  for (ScenarioKind kind : kBuiltIns) expect_structs_round_trip(kind);
}

TEST(OptionFields, EveryKeyReachesItsMember) {
  for (ScenarioKind kind : kBuiltIns) expect_cell_round_trips(kind);
}

TEST(OptionFields, OnePastEachBoundIsRejectedNamingTheKeyAndRange) {
  for (ScenarioKind kind : kBuiltIns) expect_one_past_each_bound_is_rejected(kind);
}

TEST(OptionFields, KeyTableListsEveryKeyOnce) { expect_key_table_lists_every_key_once(); }

// A registration's default of a shared option is the key table's default for its kind, and what a
// study of that kind gets (the seesaw's horizon 120, sigma 1.0, gamma 0.95).
TEST(OptionFields, KindDefaultsReachTheTableAndTheCell) {
  const KeySpec& horizon = *find_key_any("scenario.horizon");
  EXPECT_EQ(default_text(horizon), "joystick 50, seesaw 120");
  EXPECT_EQ(default_text(*find_key_any("learning.gamma")), "joystick 0.85, seesaw 0.95");
  EXPECT_EQ(default_text(*find_key_any("learning.alpha0")), "0.9") << "the same for every kind: once";
  EXPECT_EQ(load(kSeesawMinimal).cells[0].learning.horizon, default_cell(ScenarioKind::kSeesaw).learning.horizon);
  EXPECT_NE(default_cell(ScenarioKind::kSeesaw).learning.horizon, LearningOptions{}.horizon);
}

// The default of a derived key names the initialiser it starts from.
TEST(OptionFields, DerivedDefaultsSayTheirInitialiser) {
  EXPECT_EQ(default_text(*find_key_any("agents.*.sigma_min")), "min(" + float_literal(AgentOptions{}.sigma_min) + ", sigma)");
  EXPECT_EQ(default_text(*find_key_any("agents.*.bounds.theta_deg")), "none");
}

// ---- Every member of a described struct has its line -------------------------------------------

// The number of members of an aggregate of scalars: the most initialisers T{...} takes.
struct AnyScalar {
  template <class T>
  operator T() const;
};
template <class T, class... A>
constexpr std::size_t member_count() {
  if constexpr (requires { T{A{}..., AnyScalar{}}; }) return member_count<T, A..., AnyScalar>();
  else return sizeof...(A);
}

// The members that the fields of the group holding `key` read.
std::size_t described_members(ScenarioKind kind, std::string_view key) {
  for (const OptionsGroup* g : options_of(kind))
    for (const Field& f : g->fields)
      if (f.key == key) {
        std::size_t n = 0;
        for (const Field& each : g->fields) n += static_cast<std::size_t>(each.members);
        return n;
      }
  ADD_FAILURE() << key << " is described in no group of " << kind_name(kind);
  return 0;
}

TEST(OptionFields, EveryMemberOfADescribedStructHasItsLine) {
  using K = ScenarioKind;
  EXPECT_EQ(member_count<LearningOptions>(), described_members(K::kJoystick, "learning.gamma"));
  EXPECT_EQ(member_count<JoystickOptions>(), described_members(K::kJoystick, "scenario.screen"));
  EXPECT_EQ(member_count<SeesawOptions>(), described_members(K::kSeesaw, "scenario.inertia"));
  EXPECT_EQ(member_count<JoystickHumanOptions>(), described_members(K::kJoystick, "human.retention_fast"));
  EXPECT_EQ(member_count<SeesawHumanOptions>(), described_members(K::kSeesaw, "human.retention"));
  // The counter counts: a struct of three scalars has three members.
  struct Three {
    double a;
    int b;
    bool c;
  };
  EXPECT_EQ(member_count<Three>(), 3u);
}

// Degrees convert exactly both ways: a value a study file writes reads back as the same text.
TEST(OptionFields, DegreesRoundTripAsWritten) {
  const Field& twist = *find_field(ScenarioKind::kJoystick, "scenario.twist_deg");
  for (double deg : {0.0, -0.0, 10.0, 50.0, 120.0, 0.1, -3600.0, 3600.0, 1e-300, 33.333333333333336})
    EXPECT_EQ(float_literal(twist.to_config(deg * twist.to_engine())), float_literal(deg)) << deg;
}

}  // namespace
}  // namespace hmco::config::testing
