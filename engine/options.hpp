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
// The start modes of a seesaw (nothing carries over between its episodes), the default first.
inline constexpr StartMode kSeesawStartModes[] = {StartMode::kRandom, StartMode::kFixed};

enum class TwistField { kUniform, kLinearX, kVortex };          // engine/MODEL.md §6.1 `twist_field`
inline constexpr EnumName<TwistField> kTwistFieldNames[] = {
    {TwistField::kUniform, "uniform"}, {TwistField::kLinearX, "linear_x"}, {TwistField::kVortex, "vortex"}};
constexpr std::span<const EnumName<TwistField>> enum_names(TwistField) { return kTwistFieldNames; }

enum class PolicyFamily { kRotation, kRbf, kGains };            // joystick families; seesaw gains
inline constexpr EnumName<PolicyFamily> kPolicyFamilyNames[] = {
    {PolicyFamily::kRotation, "rotation"}, {PolicyFamily::kRbf, "rbf"}, {PolicyFamily::kGains, "gains"}};
constexpr std::span<const EnumName<PolicyFamily>> enum_names(PolicyFamily) { return kPolicyFamilyNames; }
// The families a joystick agent may have (`agents.*.policy`); a seesaw agent is always kGains.
inline constexpr PolicyFamily kJoystickPolicies[] = {PolicyFamily::kRotation, PolicyFamily::kRbf};

enum class Exploration { kAction, kGain };                      // seesaw, engine/MODEL.md §6.2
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

// A seesaw controller gain. Its value is the index AgentOptions::learns holds (0 = kp, 1 = kd), and
// its name is the parameter's name (`agents.*.learns`, `init.kp`, the result file's param_name).
enum class Gain { kKp = 0, kKd = 1 };
inline constexpr EnumName<Gain> kGainNames[] = {{Gain::kKp, "kp"}, {Gain::kKd, "kd"}};
constexpr std::span<const EnumName<Gain>> enum_names(Gain) { return kGainNames; }

// Joystick, indirect shared control (engine/MODEL.md §6.1, thesis §5.1).
struct JoystickOptions {
  double screen = 70.0;             // side L of the square screen [units]; thesis §5.1.2
  double twist_rad = 0.0;           // joystick twist β (uniform field) or β at x = 0 [rad]
  TwistField twist_field = TwistField::kUniform;
  double twist_end_rad = 0.0;       // β at x = L for `linear_x`; vortex: β at the screen corners [rad]
  StartMode start = StartMode::kFixed;
  double start_x = 35.0;            // fixed start cursor [units]; default the centre
  double start_y = 35.0;
  double reach_radius = 1.0;        // target reached when ‖q − p'‖ ≤ this [units]; chosen here
  double human_noise_rad = 0.0;     // η ~ U(−η_max, η_max) on the human's direction [rad]; thesis §6.3
  // A task that changes (engine/MODEL.md §6.5): after the run's t-th policy update β is shifted by
  // twist_change_rad · clamp((t − twist_change_update + 1) / twist_change_span, 0, 1).
  double twist_change_rad = 0.0;    // Δβ [rad]; 0 = a stationary task (default)
  int twist_change_update = 1;      // u: the first update after which the shift applies
  int twist_change_span = 1;        // D: updates over which Δβ is reached (1 = a step, more = a drift)

  bool operator==(const JoystickOptions&) const = default;  // field by field (tests)
};

// Seesaw, direct shared control (engine/MODEL.md §6.2, thesis §5.2).
struct SeesawOptions {
  double inertia = 1.0;             // J [kg m²]; thesis §5.2.2
  double human_kp = 10.0;           // fixed human stiffness k_ph; thesis §5.2.2
  double human_kd = 0.0;            // fixed human damping k_dh; thesis §5.2.2
  double human_noise = 0.0;         // human torque noise U(−a, a) [N m]; chosen here
  StartMode start = StartMode::kRandom;
  double angle0_max = 0.5;          // random start φ ~ U(−a, a) [rad]; chosen here
  double angle0 = 0.5;              // fixed start φ [rad]
  double fall_angle = 0.0;          // episode ends when |φ| > this [rad]; 0 = never

  bool operator==(const SeesawOptions&) const = default;  // field by field (tests)
};

// One learning agent: a Gaussian policy N(μ_θ, Σ·I) and its own estimator and update state.
struct AgentOptions {
  std::string name = "machine";
  PolicyFamily policy = PolicyFamily::kRotation;
  int rbf_grid = 1;                 // n for the n×n RBF grid (H = n²)
  double rbf_support = 0.0;         // compact support radius of the RBF features [grid spacings]; 0 = dense (config: an integer)
  Exploration exploration = Exploration::kAction;  // seesaw only
  std::vector<int> learns;          // seesaw: gains learned, as Gain values (0 = kp, 1 = kd), ascending
  double fixed_kp = 0.0;            // seesaw: gains this agent applies but does not learn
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
  int horizon = 50;                 // K steps per episode; joystick 50, seesaw 120: chosen here
  double dt = 1.0 / 60.0;           // Δt [s]; thesis §5.1.2
  double gamma = 0.85;              // discount; thesis §5.1.2 (seesaw 0.95)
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
  ScenarioKind scenario = ScenarioKind::kJoystick;
  JoystickOptions joystick;
  SeesawOptions seesaw;
  AnyOptions registered;            // options of a scenario registered outside this header (its own type)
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
// init within its box, n_min ≤ n_max, sigma_min ≤ sigma, start and reach inside the screen, the
// parameter limits). Otherwise false, with the message of the first violation in *why (if given).
bool is_valid(const CellOptions& options, std::string* why);

}  // namespace hmco
