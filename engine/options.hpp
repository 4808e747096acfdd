#pragma once
// The resolved, typed settings of one study cell: everything the engine needs to simulate a run.
// Plain structs with a default on every field (Ceres-style). The study layer (studies/config) fills
// them from TOML and validates ranges there; the engine trusts them. Angles are radians here; the
// config speaks degrees (`*_deg`). Defaults say where they come from.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hmco {

enum class ScenarioKind { kJoystick, kSeesaw };
enum class StartMode { kFixed, kRandom, kContinue };            // SPEC §6.1/§6.2 `start`
enum class TwistField { kUniform, kLinearX, kVortex };          // SPEC §6.1 `twist_field`
enum class PolicyFamily { kRotation, kRbf, kGains };            // joystick families; seesaw gains
enum class Exploration { kAction, kGain };                      // seesaw, SPEC §6.2
enum class UpdateRule { kSga, kLm, kNatural };                  // SPEC §4
enum class AlphaSchedule { kHarmonic, kConstant, kPower };      // SPEC §4
enum class ReturnKind { kDiscounted, kThesis };                 // SPEC §2
enum class Streams { kIndependent, kPaired };                   // SPEC §2a

// Joystick, indirect shared control (SPEC §6.1, thesis §5.1).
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
};

// Seesaw, direct shared control (SPEC §6.2, thesis §5.2).
struct SeesawOptions {
  double inertia = 1.0;             // J [kg m²]; thesis §5.2.2
  double human_kp = 10.0;           // fixed human stiffness k_ph; thesis §5.2.2
  double human_kd = 0.0;            // fixed human damping k_dh; thesis §5.2.2
  double human_noise = 0.0;         // human torque noise U(−a, a) [N m]; chosen here
  StartMode start = StartMode::kRandom;
  double angle0_max = 0.5;          // random start φ ~ U(−a, a) [rad]; chosen here
  double angle0 = 0.5;              // fixed start φ [rad]
  double fall_angle = 0.0;          // episode ends when |φ| > this [rad]; 0 = never
};

// One learning agent: a Gaussian policy N(μ_θ, Σ·I) and its own estimator and update state.
struct AgentOptions {
  std::string name = "machine";
  PolicyFamily policy = PolicyFamily::kRotation;
  int rbf_grid = 1;                 // n for the n×n RBF grid (H = n²)
  Exploration exploration = Exploration::kAction;  // seesaw only
  std::vector<int> learns;          // seesaw: gain indices learned (0 = kp, 1 = kd), ascending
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
};

// Algorithm 3's loops and the update rule (SPEC §3–§5).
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
  bool update_on_nmax = true;       // SPEC §3: update with the n_max estimate (false = thesis-literal)
  int max_updates = 100;            // M; chosen here
  std::int64_t max_episodes = 1000000;  // per-run episode budget (bounds skipped loops); chosen here
  double theta_tol = 1e-3;          // θ converged when max|Δθ| ≤ tol ...
  int patience = 3;                 // ... for this many consecutive updates; chosen here
  double theta_abs_max = 1e6;       // |θ_h| above this = diverged; chosen here
  bool sync = false;                // several agents: update together when all loops ended
};

// Everything one cell of a study needs; all cells of a study share the parameter layout.
struct CellOptions {
  ScenarioKind scenario = ScenarioKind::kJoystick;
  JoystickOptions joystick;
  SeesawOptions seesaw;
  LearningOptions learning;
  std::vector<AgentOptions> agents;
  bool record_episodes = false;     // keep every episode's return (large)
};

// The total number of learned parameters of a cell (the `param` dimension).
int total_params(const CellOptions& cell);

}  // namespace hmco
