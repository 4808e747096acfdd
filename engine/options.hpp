#pragma once
// The resolved, typed settings of one study cell: everything the engine needs to simulate a run.
// Plain structs with a default on every field (Ceres-style). The study layer (studies/config) fills
// them from TOML; is_valid (below) holds every range and cross-field rule, and both the config layer
// and run_study apply it, so a study built in code is held to the same rules as a study file.
// Angles are radians here; the config speaks degrees (`*_deg`). Defaults say where they come from.
//
// Each struct is described field by field (key, range, unit, meaning; engine/fields.hpp) in
// engine/option_fields.cpp, a scenario's in its registration: the key table, the study-file reader
// and the range rules read those descriptions, and a member's initialiser is its default.
//
// Every enum has one name table next to it (engine/enum_names.hpp): to_string, parse and the
// descriptions' choices read it. A new value is added to the enum and to its table, nowhere else.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/any_options.hpp"
#include "engine/enum_names.hpp"
#include "engine/fields.hpp"
#include "engine/limits.hpp"

namespace hmco {

// The scenario of a cell. Its name table is the scenario registry's (engine/scenarios/registry.hpp):
// the two built-ins have these values, a scenario registered elsewhere gets the next one.
enum class ScenarioKind : int { kJoystick = 0, kSeesaw = 1 };
std::span<const EnumName<ScenarioKind>> enum_names(ScenarioKind);  // engine/scenarios/registry.cpp

enum class StartMode { kFixed, kRandom, kContinue };            // engine/MODEL.md §6.1/§6.2 `start`
inline constexpr EnumName<StartMode> kStartModeNames[] = {
    {StartMode::kFixed, "fixed"}, {StartMode::kRandom, "random"}, {StartMode::kContinue, "continue"}};
constexpr std::span<const EnumName<StartMode>> enum_names(StartMode) { return kStartModeNames; }

// The policy families of the built-in scenarios (one angle, an RBF field of angles, controller
// gains); each scenario's registration says which an agent of it may have.
enum class PolicyFamily { kRotation, kRbf, kGains };
inline constexpr EnumName<PolicyFamily> kPolicyFamilyNames[] = {
    {PolicyFamily::kRotation, "rotation"}, {PolicyFamily::kRbf, "rbf"}, {PolicyFamily::kGains, "gains"}};
constexpr std::span<const EnumName<PolicyFamily>> enum_names(PolicyFamily) { return kPolicyFamilyNames; }

// How the rbf family's Gaussian features are evaluated (engine/MODEL.md §6.1): one exponential per
// centre (exact, the default), or a product recurrence from the nearest centre, three exponentials
// per axis, within a stated bound of the exact features (not the same bits).
enum class RbfFeatures { kExact, kRecurrence };
inline constexpr EnumName<RbfFeatures> kRbfFeaturesNames[] = {{RbfFeatures::kExact, "exact"},
                                                              {RbfFeatures::kRecurrence, "recurrence"}};
constexpr std::span<const EnumName<RbfFeatures>> enum_names(RbfFeatures) { return kRbfFeaturesNames; }

enum class Exploration { kAction, kGain };                      // of a gains agent, engine/MODEL.md §6.2
inline constexpr EnumName<Exploration> kExplorationNames[] = {{Exploration::kAction, "action"},
                                                              {Exploration::kGain, "gain"}};
constexpr std::span<const EnumName<Exploration>> enum_names(Exploration) { return kExplorationNames; }

enum class UpdateRule { kSga, kLm, kNatural };                  // engine/MODEL.md §4
inline constexpr EnumName<UpdateRule> kUpdateRuleNames[] = {
    {UpdateRule::kSga, "sga"}, {UpdateRule::kLm, "lm"}, {UpdateRule::kNatural, "natural"}};
constexpr std::span<const EnumName<UpdateRule>> enum_names(UpdateRule) { return kUpdateRuleNames; }

enum class AlphaSchedule { kHarmonic, kConstant, kPower };      // engine/MODEL.md §4
inline constexpr EnumName<AlphaSchedule> kAlphaScheduleNames[] = {{AlphaSchedule::kHarmonic, "harmonic"},
                                                                  {AlphaSchedule::kConstant, "constant"},
                                                                  {AlphaSchedule::kPower, "power"}};
constexpr std::span<const EnumName<AlphaSchedule>> enum_names(AlphaSchedule) { return kAlphaScheduleNames; }

enum class ReturnKind { kDiscounted, kThesis };                 // engine/MODEL.md §2
inline constexpr EnumName<ReturnKind> kReturnKindNames[] = {{ReturnKind::kDiscounted, "discounted"},
                                                            {ReturnKind::kThesis, "thesis"}};
constexpr std::span<const EnumName<ReturnKind>> enum_names(ReturnKind) { return kReturnKindNames; }

enum class Streams { kIndependent, kPaired };                   // engine/MODEL.md §2a
inline constexpr EnumName<Streams> kStreamsNames[] = {{Streams::kIndependent, "independent"},
                                                      {Streams::kPaired, "paired"}};
constexpr std::span<const EnumName<Streams>> enum_names(Streams) { return kStreamsNames; }

// One learning agent: a Gaussian policy N(μ_θ, Σ·I) and its own estimator and update state.
struct AgentOptions {
  std::string name = "machine";
  PolicyFamily policy = PolicyFamily::kRotation;
  int rbf_grid = 1;                 // n for the n×n RBF grid (H = n²)
  double rbf_support = 0.0;         // compact support radius of the RBF features [grid spacings]; 0 = dense (config: an integer)
  RbfFeatures rbf_features = RbfFeatures::kExact;  // how the RBF features are evaluated
  Exploration exploration = Exploration::kAction;  // gains family only
  std::vector<int> learns;          // gains family: gains learned (0 = kp, 1 = kd), ascending
  double fixed_kp = 0.0;            // gains family: gains this agent applies but does not learn
  double fixed_kd = 0.0;
  double sigma = 0.1;               // exploration variance Σ (not std); thesis §5.1.2
  double sigma_min = 1e-3;          // floor of the decayed Σ; chosen here
  double sigma_decay = 1.0;         // Σ ← max(Σ_min, Σ·decay) after each update; 1 = constant
  std::vector<double> init;         // initial θ, engine units, one per parameter
  std::vector<double> lower;        // box [lower, upper] per parameter (±inf = none)
  std::vector<double> upper;
  std::vector<std::string> param_names;  // e.g. "theta", "w3", "kd"
  std::vector<std::string> param_units;  // e.g. "rad", "N m s/rad"

  bool operator==(const AgentOptions&) const = default;  // field by field (tests)
};

// Algorithm 3's loops and the update rule (engine/MODEL.md §3–§5).
struct LearningOptions {
  int horizon = 50;                 // K steps per episode; chosen here (a registration may change it)
  double dt = 1.0 / 60.0;           // Δt [s]; thesis §5.1.2
  double gamma = 0.85;              // discount; thesis §5.1.2 (a registration may change it)
  ReturnKind return_kind = ReturnKind::kDiscounted;
  double alpha0 = 0.9;              // α_0; thesis §5.1.2
  AlphaSchedule alpha_schedule = AlphaSchedule::kHarmonic;  // thesis "α_t = 1/t"
  double alpha_power = 0.6;         // κ of the `power` schedule α_0 / t^κ; chosen here
  UpdateRule update = UpdateRule::kLm;  // Algorithm 3 line 29
  double lm_lambda0 = 0.1;          // λ_1 of the LM rule (and natural-gradient damping); chosen here
  double lm_lambda_decay = 0.9;     // λ_t = λ_1·decay^(t−1); chosen here
  int n_min = 10;                   // episodes before the gradient may count as converged; chosen here
  int n_max = 100;                  // episodes per co-adaptation loop at most; chosen here
  double grad_rel_tol = 0.1;        // converged when se_h ≤ rel·|g_h| + abs for all h; chosen here
  double grad_abs_tol = 0.0;
  bool update_on_nmax = true;       // engine/MODEL.md §3: update with the n_max estimate (false = thesis-literal)
  int max_updates = 100;            // M; chosen here
  std::int64_t max_episodes = 1000000;  // per-run episode budget (bounds skipped loops); chosen here
  double theta_tol = 1e-3;          // θ converged when max|Δθ| ≤ tol ...
  int patience = 3;                 // ... for this many consecutive updates; chosen here
  double theta_abs_max = 1e6;       // |θ_h| above this = diverged; chosen here
  bool sync = false;                // several agents: update together when all loops ended

  bool operator==(const LearningOptions&) const = default;  // field by field (tests)
};

// Everything one cell of a study needs; all cells of a study share the parameter layout.
struct CellOptions {
  ScenarioKind scenario{};          // the first registered scenario by default
  AnyOptions registered;            // the scenario's own options structs, one box per type
  LearningOptions learning;
  std::vector<AgentOptions> agents;
  bool record_episodes = false;     // keep every episode's return (large)

  bool operator==(const CellOptions&) const = default;  // field by field (tests)
};

// The total number of learned parameters of a cell (the `param` dimension).
int total_params(const CellOptions& cell);

// The study's size limits are engine/limits.hpp's; these two as the engine's int.
inline constexpr int kMaxParams = static_cast<int>(limits::kMaxParams);  // total learned parameters of a cell
inline constexpr int kMaxAgents = static_cast<int>(limits::kMaxAgents);  // agents of a cell
inline constexpr int kMaxNaturalParams = 256;   // natural update factorises an H×H Fisher per update

// The descriptions of the shared structs (engine/option_fields.cpp): scenario.kind and record.episodes,
// [learning] with scenario.horizon and scenario.dt, and an agent's name and exploration variance.
const FieldList<CellOptions>& cell_fields();
const FieldList<LearningOptions>& learning_fields();
const FieldList<AgentOptions>& agent_fields();

// ---- Validation (Ceres-style: one validator naming the field, its value and the violated bound) ----

// The first rule a cell violates: the offending field as its config key (agents by name, or
// "agents[i]" when unnamed) and a message that starts with that key, names the value and the bound:
//   "learning.gamma = 1.0 is out of range: allowed [0, 1)"
//   "learning.n_min = 50 exceeds learning.n_max = 20: allowed n_min in [2, n_max]"
struct OptionViolation {
  std::string key;
  std::string message;
};
std::optional<OptionViolation> find_violation(const CellOptions& options);

// True when `options` satisfies every rule (ranges, enum values, the parameter layout of each agent,
// init within its box, n_min ≤ n_max, sigma_min ≤ sigma, the parameter limits, and the rules of the
// cell's registration). Otherwise false, with the message of the first violation in *why (if given).
bool is_valid(const CellOptions& options, std::string* why);

// For a registration's rules (ScenarioRegistration::check, check_agent), so its messages read like
// the shared ones. An engine value in the units of its config key (degrees with 15 significant
// digits: 20° shows as 20.0):
std::string option_value_text(double engine_value, const Field& f);
// "[a, b]" of two such values:
std::string option_pair_text(double a, double b, const Field& f);
// "(0" / "[2": the lower end of f's range, for a rule whose upper end is another field:
std::string option_lower_end(const Field& f);
// `key = value is out of range: allowed …` when engine_value lies outside f's range, else nullopt:
std::optional<OptionViolation> range_violation(const std::string& key, double engine_value, const Field& f);
// A key's config name for an agent: "agents.<name>", or "agents[i]" when unnamed.
std::string agent_key(const AgentOptions& agent, std::size_t index);

}  // namespace hmco
