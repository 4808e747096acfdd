// One definition per key, enum name and rule: the key schema (studies/config/key_schema.cpp) and the
// engine's structs and tables (engine/options.hpp) must agree, so changing one side only fails here.
//  - defaults: a study with no settings builds exactly the default-constructed CellOptions (every
//    field, via the structs' operator==), apart from the documented seesaw overrides and the layout;
//  - ranges: every numeric key's range is the engine's (hmco::option_ranges);
//  - choices: every enum key allows exactly its enum's names, and each lands as parse() says.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>

#include "engine/scenarios/joystick_human.hpp"
#include "engine/scenarios/seesaw_human.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/value_check.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

// The schema's default literal of a key for a scenario kind, as a TOML value.
toml::table default_value(std::string_view path, ScenarioKind kind) {
  const KeySpec* spec = find_key(path, kind);
  EXPECT_NE(spec, nullptr) << path;
  const std::string_view literal = spec ? default_literal(*spec, kind) : std::string_view();
  EXPECT_FALSE(literal.empty()) << path;
  return toml::parse("v = " + std::string(literal));
}

// The cell layout comes from the policy family and the init keys (no struct default to compare).
void copy_layout(const AgentOptions& from, AgentOptions* to) {
  to->learns = from.learns;
  to->init = from.init;
  to->lower = from.lower;
  to->upper = from.upper;
  to->param_names = from.param_names;
  to->param_units = from.param_units;
}

TEST(SchemaDefaults, JoystickDefaultsAreTheStructDefaults) {
  const Study s = load(kJoystickMinimal);
  ASSERT_EQ(s.cells.size(), 1u);
  const CellOptions& built = s.cells[0];
  ASSERT_EQ(built.agents.size(), 1u);

  CellOptions expected;  // CellOptions{}.scenario is the joystick
  expected.agents.emplace_back();
  copy_layout(built.agents[0], &expected.agents[0]);
  EXPECT_EQ(dump(built), dump(expected));
  EXPECT_TRUE(built.joystick == expected.joystick);
  EXPECT_TRUE(built.learning == expected.learning);
  EXPECT_TRUE(built.agents[0] == expected.agents[0]);
  EXPECT_TRUE(built == expected) << "a field outside dump() differs";

  // The study-level defaults are Study's.
  EXPECT_EQ(s.seed, Study{}.seed);
  EXPECT_EQ(s.streams, Study{}.streams);
  EXPECT_EQ(s.replicates, Study{}.replicates);
  // The layout defaults: one rotation parameter at init.theta_deg, no box.
  EXPECT_EQ(built.agents[0].init,
            std::vector<double>{number_of(*default_value("agents.*.init.theta_deg", ScenarioKind::kJoystick).get("v")) *
                                kDegToRad});
}

// Setters of the fields whose seesaw default differs (KeySpec::def_seesaw), from the schema literal.
const std::map<std::string, std::function<void(CellOptions&, const toml::node&)>>& seesaw_overrides() {
  static const std::map<std::string, std::function<void(CellOptions&, const toml::node&)>> m = {
      {"scenario.horizon", [](CellOptions& c, const toml::node& v) { c.learning.horizon = int(number_of(v)); }},
      {"learning.gamma", [](CellOptions& c, const toml::node& v) { c.learning.gamma = number_of(v); }},
      {"agents.*.sigma", [](CellOptions& c, const toml::node& v) { c.agents[0].sigma = number_of(v); }},
  };
  return m;
}

TEST(SchemaDefaults, SeesawDefaultsAreTheStructDefaultsAndTheSeesawOverrides) {
  const Study s = load(kSeesawMinimal);
  ASSERT_EQ(s.cells.size(), 1u);
  const CellOptions& built = s.cells[0];
  ASSERT_EQ(built.agents.size(), 1u);

  CellOptions expected;
  expected.scenario = ScenarioKind::kSeesaw;
  expected.agents.emplace_back();
  expected.agents[0].policy = PolicyFamily::kGains;  // a seesaw agent's family (no key)
  copy_layout(built.agents[0], &expected.agents[0]);
  for (const KeySpec& spec : key_schema()) {
    if (spec.def_seesaw.empty() || !in_scope(spec, ScenarioKind::kSeesaw)) continue;
    const auto it = seesaw_overrides().find(std::string(spec.path));
    ASSERT_NE(it, seesaw_overrides().end()) << spec.path << " has a seesaw default: add it to seesaw_overrides()";
    it->second(expected, *default_value(spec.path, ScenarioKind::kSeesaw).get("v"));
  }
  EXPECT_EQ(dump(built), dump(expected));
  EXPECT_TRUE(built.seesaw == expected.seesaw);
  EXPECT_TRUE(built.learning == expected.learning);
  EXPECT_TRUE(built.agents[0] == expected.agents[0]);
  EXPECT_TRUE(built == expected) << "a field outside dump() differs";

  // The layout defaults: learns = ["kd"] from init.kd; kp fixed at init.kp = AgentOptions::fixed_kp.
  std::vector<int> learns;
  const toml::table learns_default = default_value("agents.*.learns", ScenarioKind::kSeesaw);
  for (const toml::node& g : *learns_default.get("v")->as_array()) {
    Gain gain{};
    ASSERT_TRUE(parse(g.as_string()->get(), &gain));
    learns.push_back(static_cast<int>(gain));
  }
  EXPECT_EQ(built.agents[0].learns, learns);
  EXPECT_EQ(built.agents[0].init,
            std::vector<double>{number_of(*default_value("agents.*.init.kd", ScenarioKind::kSeesaw).get("v"))});
}

// A change on one side only must fail the tests above: here, the schema's default is replaced.
TEST(SchemaDefaults, AChangedSchemaDefaultIsNoticed) {
  const Study s = load(kJoystickMinimal, {"learning.patience=4"});
  CellOptions expected;
  expected.agents.emplace_back();
  copy_layout(s.cells[0].agents[0], &expected.agents[0]);
  EXPECT_FALSE(s.cells[0] == expected);
  expected.learning.patience = 4;
  EXPECT_TRUE(s.cells[0] == expected);
}

// ---- Ranges -------------------------------------------------------------------------------------

TEST(SchemaRanges, NumericKeysTakeTheEngineRange) {
  const std::set<std::string_view> study_level = {"study.replicates", "study.seed"};  // Study, not CellOptions
  std::set<std::string_view> seen;
  for (const KeySpec& spec : key_schema()) {
    if (spec.type != ValueType::kInt && spec.type != ValueType::kFloat) continue;
    if (study_level.count(spec.path)) continue;
    const OptionRange* r = find_option_range(spec.path);
    ASSERT_NE(r, nullptr) << spec.path << ": a numeric option needs its range in hmco::option_ranges";
    seen.insert(spec.path);
    EXPECT_EQ(spec.lo, r->range.lo) << spec.path;
    EXPECT_EQ(spec.hi, r->range.hi) << spec.path;
    EXPECT_EQ(spec.lo_open, r->range.lo_open) << spec.path;
    EXPECT_EQ(spec.hi_open, r->range.hi_open) << spec.path;
    EXPECT_EQ(spec.type == ValueType::kInt, r->integer) << spec.path;
    EXPECT_EQ(r->to_engine != 1.0, spec.path.find("_deg") != std::string_view::npos) << spec.path;
  }
  for (const OptionRange& r : option_ranges())
    EXPECT_TRUE(seen.count(r.key)) << r.key << " is in hmco::option_ranges but not a numeric schema key";
}

TEST(SchemaRanges, RangeDocsNameTheEngineBounds) {
  EXPECT_EQ(allowed_text(*find_key_any("learning.n_min")), "[2, n_max]");
  EXPECT_EQ(allowed_text(*find_key_any("learning.n_max")), "[n_min, 1e7]");
  EXPECT_EQ(allowed_text(*find_key_any("scenario.reach_radius")), "(0, screen]");
  EXPECT_EQ(allowed_text(*find_key_any("agents.*.sigma_min")), "(0, sigma]");
  const KeySpec& start_pos = *find_key("scenario.start_pos", ScenarioKind::kJoystick);
  EXPECT_EQ(start_pos.hi, find_option_range("scenario.screen")->range.hi);
}

// ---- Choices ------------------------------------------------------------------------------------

template <NamedEnum E>
std::vector<std::string> names_of(std::span<const E> values) {
  std::vector<std::string> out;
  for (E e : values) out.emplace_back(to_string(e));
  return out;
}

template <NamedEnum E>
std::vector<std::string> all_names() {
  std::vector<std::string> out;
  for (const EnumName<E>& n : enum_names(E{})) out.emplace_back(n.name);
  return out;
}

struct EnumKey {
  ScenarioKind kind;                                      // a study of this kind knows the key
  std::vector<std::string> names;                         // the allowed names, in the schema's order
  std::function<std::string(const Study&)> loaded;        // the value the study got, by name
};

// Every enum-valued key (a new one must be added here) and where its value lands.
std::map<std::string, EnumKey> enum_keys() {
  using K = ScenarioKind;
  const auto cell = [](const Study& s) -> const CellOptions& { return s.cells.at(0); };
  return {
      {"study.streams",
       {K::kJoystick, all_names<Streams>(), [](const Study& s) { return std::string(to_string(s.streams)); }}},
      {"scenario.kind", {K::kJoystick, all_names<ScenarioKind>(), [=](const Study& s) {
                           return std::string(to_string(cell(s).scenario));
                         }}},
      {"scenario.twist_field", {K::kJoystick, all_names<TwistField>(), [=](const Study& s) {
                                  return std::string(to_string(cell(s).joystick.twist_field));
                                }}},
      {"scenario.start/joystick", {K::kJoystick, all_names<StartMode>(), [=](const Study& s) {
                                     return std::string(to_string(cell(s).joystick.start));
                                   }}},
      {"scenario.start/seesaw",
       {K::kSeesaw, names_of(std::span<const StartMode>(kSeesawStartModes)),
        [=](const Study& s) { return std::string(to_string(cell(s).seesaw.start)); }}},
      {"agents.*.policy",
       {K::kJoystick, names_of(std::span<const PolicyFamily>(kJoystickPolicies)),
        [=](const Study& s) { return std::string(to_string(cell(s).agents.at(0).policy)); }}},
      {"agents.*.exploration", {K::kSeesaw, all_names<Exploration>(), [=](const Study& s) {
                                  return std::string(to_string(cell(s).agents.at(0).exploration));
                                }}},
      {"learning.return", {K::kJoystick, all_names<ReturnKind>(), [=](const Study& s) {
                             return std::string(to_string(cell(s).learning.return_kind));
                           }}},
      {"learning.alpha_schedule", {K::kJoystick, all_names<AlphaSchedule>(), [=](const Study& s) {
                                     return std::string(to_string(cell(s).learning.alpha_schedule));
                                   }}},
      {"learning.update", {K::kJoystick, all_names<UpdateRule>(), [=](const Study& s) {
                             return std::string(to_string(cell(s).learning.update));
                           }}},
      {"human.adapt/seesaw", {K::kSeesaw, all_names<HumanAdapt>(), [=](const Study& s) {  // engine/MODEL.md §6.4
                                const SeesawHumanOptions* h = cell(s).registered.get<SeesawHumanOptions>();
                                return std::string(to_string(h ? h->adapt : HumanAdapt::kNone));
                              }}},
      {"human.adapt/joystick", {K::kJoystick, all_names<JoystickAdapt>(), [=](const Study& s) {
                                  const JoystickHumanOptions* h = cell(s).registered.get<JoystickHumanOptions>();
                                  return std::string(to_string(h ? h->adapt : JoystickAdapt::kNone));
                                }}},
  };
}

std::string enum_key_id(const KeySpec& spec) {
  std::string id(spec.path);
  if (spec.scope != Scope::kAll && find_key(spec.path, ScenarioKind::kJoystick) &&
      find_key(spec.path, ScenarioKind::kSeesaw))
    id += spec.scope == Scope::kJoystick ? "/joystick" : "/seesaw";
  return id;
}

TEST(SchemaChoices, EveryEnumKeyAllowsExactlyItsEnumsNames) {
  const auto keys = enum_keys();
  std::set<std::string> seen;
  for (const KeySpec& spec : key_schema()) {
    if (spec.type != ValueType::kEnum) continue;
    const std::string id = enum_key_id(spec);
    const auto it = keys.find(id);
    ASSERT_NE(it, keys.end()) << id << ": add the enum key to enum_keys()";
    seen.insert(id);
    EXPECT_EQ(choice_list(spec), it->second.names) << id;
  }
  for (const auto& [id, key] : keys) EXPECT_TRUE(seen.count(id)) << id << " is no enum key of the schema";
  // The gain list is the Gain table.
  EXPECT_EQ(choice_list(*find_key_any("agents.*.learns")), all_names<Gain>());
}

TEST(SchemaChoices, EveryChoiceLandsAsItsEnumValue) {
  for (const auto& [id, key] : enum_keys()) {
    const std::string path = id.substr(0, id.find('/'));
    std::string user_path = path;
    if (user_path.rfind("agents.*.", 0) == 0) user_path = "agents.machine." + user_path.substr(9);
    for (const std::string& name : key.names) {
      const std::string base = key.kind == ScenarioKind::kJoystick ? kJoystickMinimal : kSeesawMinimal;
      const Study s = load(base, {user_path + "=\"" + name + "\""});
      EXPECT_EQ(key.loaded(s), name) << id;
    }
  }
}

TEST(SchemaChoices, KindNameIsTheTableName) {
  EXPECT_STREQ(kind_name(ScenarioKind::kJoystick), "joystick");
  EXPECT_STREQ(kind_name(ScenarioKind::kSeesaw), "seesaw");
}

}  // namespace
}  // namespace hmco::config::testing
